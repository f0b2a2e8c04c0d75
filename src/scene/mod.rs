//! Scene description: camera, lights, materials, depth cue, meshes, and their loaders.

mod camera;
pub mod types;

pub use types::*;
