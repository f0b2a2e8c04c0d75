//! The command-line interface: argument definitions, scene assembly, output writing.

pub mod args;
pub mod bench;
pub mod gallery;
pub mod render;

pub use args::{Cli, Command};

use crate::gpu::DeviceSelector;
use crate::BackendConfig;

/// The device and validation flags shared by `render` and `bench`.
pub(crate) fn backend_config(device: Option<&str>, validation: bool) -> BackendConfig {
    BackendConfig {
        device: device.map(DeviceSelector::parse).unwrap_or_default(),
        validation,
    }
}
