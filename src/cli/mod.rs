//! The command-line interface: argument definitions, scene assembly, output writing.

pub mod args;
pub mod bench;
pub mod render;

pub use args::{Cli, Command};

use crate::gpu::DeviceSelector;
use crate::RendererConfig;

/// The device and validation flags shared by `render` and `bench`.
pub(crate) fn renderer_config(device: Option<&str>, validation: bool) -> RendererConfig {
    RendererConfig {
        device: device.map(DeviceSelector::parse).unwrap_or_default(),
        validation,
    }
}
