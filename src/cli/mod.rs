//! The command-line interface: argument definitions, scene assembly, output writing.

pub mod args;
mod batch;
pub mod batch_args;
pub mod bench;
pub mod gallery;
mod inputs;
mod plan;
mod progress;
pub mod render;
pub mod stats_json;
mod template;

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
