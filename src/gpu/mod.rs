//! The only module that calls Vulkan (through `ash`): RAII owners for every object,
//! device choice, buffers, pipelines, command recording and timestamp queries. It knows
//! Vulkan, not kernels: the compute backend names its kernels in `src/raster/kernels.rs`.

mod buffer;
mod context;
mod graphics;
mod keep_awake;
mod kernel;
mod recorder;
mod submission;
mod texel;
mod validation;

pub use buffer::{Buffer, MemoryUse};
pub use context::{list_devices, DeviceInfo, DeviceSelector, GpuContext};
pub use graphics::{GraphicsDraw, GraphicsEngine, GraphicsImages, GraphicsShaders};
pub use keep_awake::{core_keeper_threads, KEEP_CORES_AWAKE_ENV};
pub use kernel::{Kernel, KernelCache};
pub use recorder::{PassTiming, Recorder, Timestamps, WHOLE_FRAME};
pub use texel::{TexelFormat, TexelView};

/// The binding of every descriptor set that holds the frame's parameter block, bound as a
/// uniform buffer; the other buffer bindings are storage buffers. (On llvmpipe a
/// uniform-buffer load at an offset every lane shares is one scalar load and a broadcast; a
/// storage-buffer load is a loop over the lanes with a branch per component, even when every
/// lane reads the same word, and the kernels read the parameters everywhere.)
pub const UNIFORM_BLOCK_BINDING: u32 = 0;

/// The descriptor type of buffer binding `binding` (see [`UNIFORM_BLOCK_BINDING`]).
fn buffer_descriptor_type(binding: u32) -> ash::vk::DescriptorType {
    if binding == UNIFORM_BLOCK_BINDING {
        ash::vk::DescriptorType::UNIFORM_BUFFER
    } else {
        ash::vk::DescriptorType::STORAGE_BUFFER
    }
}

/// Maps the failure of the Vulkan call named `call` to [`crate::Error::Vulkan`]: the one way
/// this module reports a `vk::Result`.
fn vk_err(call: &'static str) -> impl Fn(ash::vk::Result) -> crate::Error {
    move |result| crate::Error::Vulkan { call, result }
}
