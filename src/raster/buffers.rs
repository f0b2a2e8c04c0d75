//! The GPU buffers of one frame: one named field per descriptor binding of
//! `constants.rs`, allocated for the largest chunk of a frame.

use super::constants::*;
use super::layout::{
    GpuFrameParams, GpuUniformBlock, GpuVertexIn, INDEX_TEXEL_SIZE, TRI_RECORD_SIZE,
    VERTEX_OUT_SIZE,
};
use super::scene_data::SceneData;
use crate::error::Result;
use crate::frame::RenderOptions;
use crate::gpu::{Buffer, GpuContext, MemoryUse, TexelFormat, TexelView};

/// `count` elements of `size` bytes, at least one element.
fn bytes(count: u64, size: u64) -> u64 {
    count.max(1) * size
}

/// What decides the sizes of a frame's buffers: frames with equal keys reuse one set
/// (allocating them anew every frame costs the allocation and, on a CPU device, the first
/// touch of every page inside the passes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct BufferKey {
    vertices: u32,
    triangles: u32,
    pieces: u32,
    list_entries: u32,
    width: u32,
    height: u32,
    instances: usize,
    materials: usize,
    lights: usize,
    keep_linear: bool,
    keep_visibility: bool,
    count_coverage: bool,
    keep_geometry: bool,
    vertex_colors: bool,
    /// `TEXEL_POLYGONS` words (0: the placeholder).
    polygon_words: u32,
    uvs: bool,
    surface_words: usize,
}

impl BufferKey {
    /// True when buffers made for `self` serve a frame that wants `wanted`: the same sizes,
    /// and piece and tile-list capacities at least as large (a frame that had to grow them
    /// keeps the grown ones for the next frame).
    fn serves(&self, wanted: &BufferKey) -> bool {
        BufferKey {
            pieces: wanted.pieces,
            list_entries: wanted.list_entries,
            ..*self
        } == *wanted
            && self.pieces >= wanted.pieces
            && self.list_entries >= wanted.list_entries
    }

    /// Clipped pieces the buffers hold.
    pub fn piece_capacity(&self) -> u32 {
        self.pieces
    }

    /// Tile-list entries the buffers hold.
    pub fn list_capacity(&self) -> u32 {
        self.list_entries
    }

    pub fn new(data: &SceneData, p: &GpuFrameParams, options: &RenderOptions) -> Self {
        BufferKey {
            vertices: p.num_vertices,
            triangles: p.num_triangles,
            pieces: p.piece_capacity,
            list_entries: p.list_capacity,
            width: p.width,
            height: p.height,
            instances: data.instances.len(),
            materials: data.materials.len(),
            lights: data.lights.len(),
            keep_linear: options.keep_linear,
            keep_visibility: options.keep_visibility,
            count_coverage: options.count_coverage,
            keep_geometry: options.keep_geometry,
            vertex_colors: data.features.vertex_colors,
            polygon_words: u32::try_from(data.polygons.len()).unwrap_or(u32::MAX),
            uvs: !data.uvs.is_empty(),
            surface_words: data.surfaces.len(),
        }
    }
}

/// The buffers of the last frame, kept for the next one with the same [`BufferKey`].
#[derive(Default)]
pub struct BufferCache(Option<(BufferKey, FrameBuffers)>);

impl BufferCache {
    /// Buffers for a frame that wants `wanted` (made from `p`): the kept ones when they
    /// serve it, with the scene's small inputs rewritten, or new ones; with the key they
    /// were made for (its capacities may exceed the wanted ones).
    pub(super) fn take(
        &mut self,
        ctx: &GpuContext,
        wanted: BufferKey,
        data: &SceneData,
        p: &GpuFrameParams,
        options: &RenderOptions,
    ) -> Result<(BufferKey, FrameBuffers)> {
        match self.0.take() {
            Some((kept, buffers)) if kept.serves(&wanted) => {
                buffers
                    .instances
                    .write(bytemuck::cast_slice(&data.instances))?;
                buffers
                    .materials
                    .write(bytemuck::cast_slice(&data.materials))?;
                buffers.lights.write(bytemuck::cast_slice(&data.lights))?;
                if !data.surfaces.is_empty() {
                    buffers
                        .surfaces
                        .write(bytemuck::cast_slice(&data.surfaces))?;
                }
                Ok((kept, buffers))
            }
            _ => Ok((wanted, FrameBuffers::allocate(ctx, data, p, options)?)),
        }
    }

    /// Keeps `buffers` for the next frame.
    pub(super) fn keep(&mut self, key: BufferKey, buffers: FrameBuffers) {
        self.0 = Some((key, buffers));
    }
}

/// Every buffer the kernels bind, by what it holds.
pub(super) struct FrameBuffers {
    pub params: Buffer,
    pub vertices_in: Buffer,
    pub instances: Buffer,
    pub materials: Buffer,
    pub lights: Buffer,
    pub indices: Buffer,
    /// One vec4 a vertex with vertex colours, else a placeholder.
    pub vertex_colors: Buffer,
    /// The polygons of the chunk's triangles (`TEXEL_POLYGONS`), or a placeholder.
    pub polygons: Buffer,
    pub vertices_out: Buffer,
    pub records: Buffer,
    pub flat_colors: Buffer,
    pub counters: Buffer,
    pub tile_counts: Buffer,
    pub tile_offsets: Buffer,
    pub tile_lists: Buffer,
    pub visibility: Buffer,
    pub rgba8: Buffer,
    pub linear: Buffer,
    pub coverage: Buffer,
    pub active_tiles: Buffer,
    pub raster_dispatch: Buffer,
    pub clip_list: Buffer,
    /// The [`SceneData::geometry_id`] whose vertices, indices and vertex colours the
    /// upload buffers hold in full (a one-chunk frame wrote them); `None` when unknown.
    pub resident_geometry: Option<u64>,
    /// One vec2 a vertex when the scene's colour maps need texture coordinates, else a
    /// placeholder.
    pub uvs: Buffer,
    /// The colour-map table and texture texels, else a placeholder.
    pub surfaces: Buffer,
    /// Normal and view depth per pixel with `keep_geometry`, else a placeholder.
    pub geometry: Buffer,
}

impl FrameBuffers {
    /// Buffers for chunks of up to `p.num_vertices` vertices and `p.num_triangles`
    /// triangles; the vertex and index buffers are filled per chunk by the frame loop.
    pub fn allocate(
        ctx: &GpuContext,
        data: &SceneData,
        p: &GpuFrameParams,
        options: &RenderOptions,
    ) -> Result<Self> {
        let pixels = u64::from(p.width) * u64::from(p.height);
        let tiles = u64::from(p.tiles_x) * u64::from(p.tiles_y);
        let records = u64::from(p.num_triangles) + u64::from(p.piece_capacity);
        let device_only =
            |what: &str, size: u64| Buffer::checked(ctx, what, size, MemoryUse::DeviceOnly);
        // An output the options do not ask for is a minimal placeholder the kernels never
        // write.
        let output = |keep: bool, what: &str, size: u64| {
            if keep {
                Buffer::checked(ctx, what, size, MemoryUse::Readback)
            } else {
                device_only(what, 16)
            }
        };
        Ok(FrameBuffers {
            // Written by every chunk's upload (`frame_loop`), before any pass reads it.
            params: Buffer::checked(
                ctx,
                "the frame parameters",
                std::mem::size_of::<GpuUniformBlock>() as u64,
                MemoryUse::Upload,
            )?,
            vertices_in: Buffer::checked(
                ctx,
                "the vertices",
                bytes(
                    u64::from(p.num_vertices),
                    std::mem::size_of::<GpuVertexIn>() as u64,
                ),
                MemoryUse::Upload,
            )?,
            instances: Buffer::checked_with_data(ctx, "the instances", &data.instances)?,
            materials: Buffer::checked_with_data(ctx, "the materials", &data.materials)?,
            lights: Buffer::checked_with_data(ctx, "the lights", &data.lights)?,
            indices: Buffer::checked(
                ctx,
                "the indices",
                bytes(u64::from(p.num_triangles), INDEX_TEXEL_SIZE),
                MemoryUse::Upload,
            )?,
            vertex_colors: if data.features.vertex_colors {
                Buffer::checked(
                    ctx,
                    "the vertex colours",
                    bytes(u64::from(p.num_vertices), 16),
                    MemoryUse::Upload,
                )?
            } else {
                device_only("the vertex colours (none)", 16)?
            },
            // A chunk's words are never more than the scene's (each of its polygons once).
            polygons: if !data.polygons.is_empty() {
                Buffer::checked(
                    ctx,
                    "the polygons",
                    bytes(data.polygons.len() as u64, 4),
                    MemoryUse::Upload,
                )?
            } else {
                device_only("the polygons (none)", 16)?
            },
            vertices_out: device_only(
                "the vertex outputs",
                bytes(u64::from(p.num_vertices), VERTEX_OUT_SIZE),
            )?,
            records: device_only("the triangle records", bytes(records, TRI_RECORD_SIZE))?,
            flat_colors: device_only("the flat colours", bytes(u64::from(p.num_triangles), 16))?,
            counters: Buffer::checked(
                ctx,
                "the counters",
                u64::from(COUNTER_SLOTS) * 4,
                MemoryUse::Readback,
            )?,
            tile_counts: device_only(
                "the tile counts",
                bytes(tiles * u64::from(TILE_COUNT_WORDS), 4),
            )?,
            tile_offsets: device_only(
                "the tile offsets",
                bytes(tiles * u64::from(TILE_OFFSET_WORDS), 4),
            )?,
            tile_lists: device_only("the tile lists", bytes(u64::from(p.list_capacity), 4))?,
            visibility: Buffer::checked(
                ctx,
                "the visibility buffer",
                bytes(pixels, 8),
                if options.keep_visibility || options.keep_geometry {
                    MemoryUse::Readback
                } else {
                    MemoryUse::DeviceOnly
                },
            )?,
            // Image order, or (a shading raster) tile by tile in the active list's order:
            // room for every tile's TILE_SIZE² words either way.
            rgba8: Buffer::checked(
                ctx,
                "the image",
                bytes(pixels.max(tiles * u64::from(TILE_SIZE * TILE_SIZE)), 4),
                MemoryUse::Readback,
            )?,
            linear: output(options.keep_linear, "the float image", bytes(pixels, 16))?,
            coverage: output(
                options.count_coverage,
                "the coverage counts",
                bytes(pixels, 8),
            )?,
            // Read back too: the host copies only the active tiles of the image.
            active_tiles: Buffer::checked(
                ctx,
                "the active tile list",
                bytes(tiles, 4),
                MemoryUse::Readback,
            )?,
            raster_dispatch: Buffer::checked(
                ctx,
                "the raster and shade dispatch arguments",
                u64::from(DISPATCH_WORDS) * 4,
                MemoryUse::Readback,
            )?,
            clip_list: device_only(
                "the list of triangles to clip",
                bytes(u64::from(p.num_triangles), 4),
            )?,
            resident_geometry: None,
            uvs: if data.uvs.is_empty() {
                device_only("the texture coordinates (none)", 16)?
            } else {
                Buffer::checked(
                    ctx,
                    "the texture coordinates",
                    bytes(u64::from(p.num_vertices), 8),
                    MemoryUse::Upload,
                )?
            },
            surfaces: if data.surfaces.is_empty() {
                device_only("the textures (none)", 16)?
            } else {
                Buffer::checked_with_data(ctx, "the textures", &data.surfaces)?
            },
            geometry: output(
                options.keep_geometry,
                "the depth and normal image",
                bytes(pixels, 16),
            )?,
        })
    }

    /// The buffers in binding order: `bindings()[BINDING_X]` is the buffer of `BINDING_X`.
    pub fn bindings(&self) -> [&Buffer; BINDING_COUNT as usize] {
        let mut all = [&self.params; BINDING_COUNT as usize];
        all[BINDING_PARAMS as usize] = &self.params;
        all[BINDING_VERTICES_IN as usize] = &self.vertices_in;
        all[BINDING_INSTANCES as usize] = &self.instances;
        all[BINDING_MATERIALS as usize] = &self.materials;
        all[BINDING_LIGHTS as usize] = &self.lights;
        all[BINDING_INDICES as usize] = &self.indices;
        all[BINDING_VERTEX_COLORS as usize] = &self.vertex_colors;
        all[BINDING_VERTICES_OUT as usize] = &self.vertices_out;
        all[BINDING_RECORDS as usize] = &self.records;
        all[BINDING_FLAT_COLORS as usize] = &self.flat_colors;
        all[BINDING_COUNTERS as usize] = &self.counters;
        all[BINDING_TILE_COUNTS as usize] = &self.tile_counts;
        all[BINDING_TILE_OFFSETS as usize] = &self.tile_offsets;
        all[BINDING_TILE_LISTS as usize] = &self.tile_lists;
        all[BINDING_VISIBILITY as usize] = &self.visibility;
        all[BINDING_RGBA8 as usize] = &self.rgba8;
        all[BINDING_LINEAR as usize] = &self.linear;
        all[BINDING_COVERAGE as usize] = &self.coverage;
        all[BINDING_ACTIVE_TILES as usize] = &self.active_tiles;
        all[BINDING_RASTER_DISPATCH as usize] = &self.raster_dispatch;
        all[BINDING_CLIP_LIST as usize] = &self.clip_list;
        all[BINDING_UVS as usize] = &self.uvs;
        all[BINDING_SURFACES as usize] = &self.surfaces;
        all[BINDING_GEOMETRY as usize] = &self.geometry;
        all
    }

    /// The read-only texel views of `shaders/compute/common.glsl`: `texel_views()[i]` is
    /// bound at `BINDING_COUNT + i`, each the `TEXEL_X` binding of `constants.rs`.
    pub fn texel_views(&self) -> [TexelView<'_>; TEXEL_BINDING_COUNT as usize] {
        fn view(binding: u32, buffer: &Buffer, format: TexelFormat) -> TexelView<'_> {
            TexelView {
                binding,
                buffer,
                format,
            }
        }
        let views = [
            view(
                TEXEL_VERTICES_OUT,
                &self.vertices_out,
                TexelFormat::Rgba32Float,
            ),
            view(TEXEL_RECORDS, &self.records, TexelFormat::Rgba32Uint),
            view(TEXEL_INDICES, &self.indices, TexelFormat::Rgba32Uint),
            view(TEXEL_TILE_LISTS, &self.tile_lists, TexelFormat::R32Uint),
            view(TEXEL_VISIBILITY, &self.visibility, TexelFormat::Rg32Uint),
            view(
                TEXEL_VERTICES_IN,
                &self.vertices_in,
                TexelFormat::Rgba32Uint,
            ),
            view(TEXEL_MATERIALS, &self.materials, TexelFormat::Rgba32Float),
            view(TEXEL_INSTANCES, &self.instances, TexelFormat::Rgba32Float),
            view(
                TEXEL_FLAT_COLORS,
                &self.flat_colors,
                TexelFormat::Rgba32Float,
            ),
            view(
                TEXEL_VERTEX_COLORS,
                &self.vertex_colors,
                TexelFormat::Rgba32Float,
            ),
            view(TEXEL_POLYGONS, &self.polygons, TexelFormat::R32Uint),
            view(TEXEL_UVS, &self.uvs, TexelFormat::Rg32Float),
            view(TEXEL_SURFACE_TABLE, &self.surfaces, TexelFormat::Rgba32Uint),
            view(TEXEL_TEXTURE_TEXELS, &self.surfaces, TexelFormat::R32Uint),
            view(TEXEL_ACTIVE_TILES, &self.active_tiles, TexelFormat::R32Uint),
            view(
                TEXEL_TILE_COUNTS,
                &self.tile_counts,
                TexelFormat::Rgba32Uint,
            ),
            view(
                TEXEL_TILE_OFFSETS,
                &self.tile_offsets,
                TexelFormat::Rgba32Uint,
            ),
            view(
                TEXEL_RASTER_DISPATCH,
                &self.raster_dispatch,
                TexelFormat::R32Uint,
            ),
            view(TEXEL_RGBA8, &self.rgba8, TexelFormat::R32Uint),
        ];
        debug_assert!(views
            .iter()
            .enumerate()
            .all(|(i, v)| v.binding == BINDING_COUNT + i as u32));
        views
    }

    /// Bytes of all the frame's buffers.
    pub fn total_bytes(&self) -> u64 {
        self.bindings().iter().map(|b| b.size()).sum::<u64>() + self.polygons.size()
    }
}
