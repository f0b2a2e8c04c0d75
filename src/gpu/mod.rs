//! The only module that calls Vulkan (through `ash`): RAII owners for every object,
//! device choice, buffers, pipelines, command recording and timestamp queries. It knows
//! Vulkan, not kernels: the compute backend names its kernels in `src/raster/kernels.rs`.

mod buffer;
mod context;
mod graphics;
mod kernel;
mod recorder;
mod submission;
mod texel;
mod validation;

pub use buffer::{Buffer, MemoryUse};
pub use context::{list_devices, DeviceInfo, DeviceSelector, GpuContext};
pub use graphics::{GraphicsDraw, GraphicsEngine, GraphicsImages, GraphicsShaders};
pub use kernel::{Kernel, KernelCache};
pub use recorder::{PassTiming, Recorder};
pub use texel::{TexelFormat, TexelView};

/// Maps the failure of the Vulkan call named `call` to [`crate::Error::Vulkan`]: the one way
/// this module reports a `vk::Result`.
fn vk_err(call: &'static str) -> impl Fn(ash::vk::Result) -> crate::Error {
    move |result| crate::Error::Vulkan { call, result }
}
