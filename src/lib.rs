//! tileshade: offscreen triangle-mesh rendering with the classic illumination model,
//! rasterized by a chain of Vulkan compute kernels.
//!
//! See `docs/RULES.md` for the exact rules every backend follows.
//!
//! On a CPU Vulkan device (lavapipe) the first context starts one idle-priority thread per
//! core that spins while a frame is in flight (and 50 ms after), so that the cores do not
//! halt between the frame's dispatches; `TILESHADE_KEEP_CORES_AWAKE=0` in the environment
//! turns it off (`gpu::KEEP_CORES_AWAKE_ENV`).

pub mod analytic;
pub mod atomic_file;
pub mod backend;
#[cfg(feature = "cli")]
pub mod bench;
#[cfg(feature = "cli")]
pub mod cli;
pub mod error;
pub mod frame;
#[cfg(feature = "cli")]
pub mod gallery;
pub mod gpu;
pub mod metrics;
pub mod outputs;
pub mod png_file;
pub mod raster;
pub mod reference;
pub mod scene;
pub mod shaders;
#[cfg(feature = "cli")]
pub mod text;

pub use backend::{
    Backend, BackendConfig, BackendKind, BackendStats, ComputeBackend, GraphicsStats,
    ReferenceBackend, RenderStats, ViewOutcome, VkGraphicsBackend,
};
pub use error::{Error, Result};
pub use frame::{Frame, RenderOptions, NO_TRIANGLE};
pub use raster::FrameStats;
pub use scene::{
    Camera, DepthCue, Interpolation, Light, LightKind, Material, Mesh, MeshInstance, Scene,
    ShadingModel,
};
