//! tileshade: offscreen triangle-mesh rendering with the classic illumination model,
//! rasterized by a chain of Vulkan compute kernels.
//!
//! See `docs/RULES.md` for the exact rules every backend follows.

pub mod analytic;
pub mod bench;
pub mod cli;
pub mod error;
pub mod frame;
pub mod gpu;
mod graphics_backend;
pub mod metrics;
pub mod png_file;
pub mod raster;
pub mod reference;
mod renderer;
pub mod scene;

pub use error::{Error, Result};
pub use frame::{Frame, RenderOptions, NO_TRIANGLE};
pub use graphics_backend::{GraphicsRenderer, GraphicsStats};
pub use raster::FrameStats;
pub use renderer::{Renderer, RendererConfig};
pub use scene::{
    Camera, DepthCue, Interpolation, Light, LightKind, Material, Mesh, MeshInstance, Scene,
    ShadingModel,
};
