//! The only module that calls Vulkan (through `ash`): RAII owners for every object,
//! device choice, buffers, compute kernels, command recording and timestamp queries.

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
pub use graphics::{GraphicsDraw, GraphicsEngine, GraphicsImages, GRAPHICS_BINDING_COUNT};
pub use kernel::{KernelCache, KernelId, SpecValues, BINDING_COUNT, TEXEL_BINDINGS};
pub use recorder::{PassTiming, Recorder};
pub use texel::{TexelFormat, TexelView};
