//! Scene description: camera, lights, materials, depth cue, meshes, and their loaders.
//!
//! - [`load`](mod@load): any supported mesh file → placed meshes and materials ([`load_model`]).
//! - [`formats`]: PLY, STL, OFF and glTF readers and the format detection.
//! - [`obj`]: Wavefront OBJ/MTL files → meshes and materials ([`load_obj`]).
//! - [`normals`]: computed (area-weighted, welded, optionally creased) vertex normals.
//! - [`shapes`]: analytic meshes (UV sphere, plane, quad).
//! - [`procedural`]: tessellated plane, grid and tube; meshes written inline in a scene file.
//! - [`framing`]: scene bounds and an automatic camera ([`auto_camera`]).
//! - [`file`]: the TOML scene format ([`load_scene_file`]).
//! - [`mesh_scene`]: a default scene around one OBJ file ([`load_mesh_scene`]).
//! - [`overrides`]: `--color`, `--specular`, `--shininess`, `--light` ([`SceneOverrides`]).
//! - [`demo`]: the built-in flat / Gouraud / Phong demo ([`demo_scene`]).
//! - [`validate`](mod@validate): the invariants every backend relies on ([`validate()`]).

mod camera;
pub use camera::clip_planes;
pub mod demo;
pub mod file;
pub mod formats;
pub mod framing;
pub mod load;
pub mod mesh_scene;
pub mod normals;
pub mod obj;
pub mod overrides;
pub mod procedural;
pub mod shapes;
pub mod texture;
pub mod types;
pub mod validate;

pub use demo::{demo_scene, DEMO_SIZE};
pub use file::{load_scene_file, parse_scene, LoadedScene, DEFAULT_IMAGE_SIZE};
pub use framing::{
    auto_camera, box_corners, frame_camera, turntable_azimuth, world_bounds, Framing, UpAxis, View,
};
pub use load::{load_model, LoadedModel, LoadedPart};
pub use mesh_scene::{default_lights, load_mesh_scene, load_mesh_scene_with, MeshSceneOptions};
pub use obj::{load_obj, LoadedObj};
pub use overrides::{parse_light, SceneOverrides};
pub use types::*;
pub use validate::validate;
