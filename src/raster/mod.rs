//! Host side of the compute rasterizer: the `#[repr(C)]` mirrors of the GLSL structs, the
//! scene → buffer conversion, one small module per pass, and the frame loop.

mod buffers;
mod chunks;
pub mod constants;
mod depth_window;
mod frame_loop;
mod hidden_back_faces;
pub mod kernels;
pub mod layout;
pub mod passes;
pub mod scene_data;
mod stats;

pub use buffers::BufferCache;
pub use frame_loop::{reuses_row_triangles, run_frame, COMPUTE_PASSES};
pub use kernels::{KernelId, SpecValues};
pub use scene_data::{SceneData, SceneFeatures};
pub use stats::FrameStats;
