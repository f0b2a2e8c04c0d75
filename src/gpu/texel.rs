//! Uniform texel buffer views: a storage buffer read through the texture path.
//!
//! On llvmpipe a storage-buffer load whose address differs per lane is a loop over the lanes
//! with a bounds-checked branch per component, while a texel fetch gathers whole texels
//! without branches; kernels read their big per-item inputs (vertices, triangle records,
//! tile lists, visibility) through such views and write through the storage bindings.

use super::buffer::Buffer;
use ash::vk;

/// Texel formats a view may have (each a core format for uniform texel buffers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexelFormat {
    Rgba32Float,
    Rgba32Uint,
    Rg32Float,
    Rg32Uint,
    R32Uint,
}

impl TexelFormat {
    pub(super) fn vk(self) -> vk::Format {
        match self {
            TexelFormat::Rgba32Float => vk::Format::R32G32B32A32_SFLOAT,
            TexelFormat::Rgba32Uint => vk::Format::R32G32B32A32_UINT,
            TexelFormat::Rg32Float => vk::Format::R32G32_SFLOAT,
            TexelFormat::Rg32Uint => vk::Format::R32G32_UINT,
            TexelFormat::R32Uint => vk::Format::R32_UINT,
        }
    }

    /// Bytes of one texel.
    pub fn bytes(self) -> u64 {
        match self {
            TexelFormat::Rgba32Float | TexelFormat::Rgba32Uint => 16,
            TexelFormat::Rg32Uint | TexelFormat::Rg32Float => 8,
            TexelFormat::R32Uint => 4,
        }
    }
}

/// `buffer` viewed as texels of `format` at uniform-texel-buffer binding `binding`.
#[derive(Clone, Copy)]
pub struct TexelView<'a> {
    pub binding: u32,
    pub buffer: &'a Buffer,
    pub format: TexelFormat,
}
