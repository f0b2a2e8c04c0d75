//! tileshade: offscreen triangle-mesh rendering with the classic illumination model,
//! rasterized by a chain of Vulkan compute kernels.
//!
//! See `docs/RULES.md` for the exact rules every backend follows.

pub mod error;
pub mod frame;
pub mod gpu;
pub mod raster;
pub mod reference;
mod renderer;
pub mod scene;

pub use error::{Error, Result};
pub use frame::{Frame, RenderOptions, NO_TRIANGLE};
pub use raster::FrameStats;
pub use renderer::{Renderer, RendererConfig};
pub use scene::{
    Camera, DepthCue, Interpolation, Light, LightKind, Material, Mesh, MeshInstance, Scene,
    ShadingModel,
};
