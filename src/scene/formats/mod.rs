//! Mesh file formats besides OBJ, and the choice between them.
//!
//! - [`detect`]: the format from the extension, confirmed by the content.
//! - [`ply`]: PLY, ASCII and binary little/big endian (hand-written reader).
//! - [`stl`]: STL, ASCII and binary, welded into shared vertices (hand-written reader).
//! - [`off`]: OFF and COFF (hand-written reader).
//! - [`gltf`](mod@gltf): glTF 2.0 `.gltf` / `.glb` (the `gltf` crate).
//! - [`raw`]: what the hand-written readers produce, and its conversion into a
//!   [`Mesh`](crate::scene::Mesh).
//!
//! Every reader works on bytes already in memory, never allocates from a count it has
//! not checked against the bytes left, and reports errors naming the file and the line
//! (text formats) or byte offset (binary formats).

mod detect;
pub mod gltf;
pub mod off;
pub mod ply;
pub mod raw;
pub mod stl;
mod text;

pub use detect::{detect, has_mesh_extension, Format, SUPPORTED};
pub use raw::RawMesh;
