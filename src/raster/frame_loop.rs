//! One frame on the GPU: allocate the buffers, record the passes into a command buffer,
//! run it, grow and re-run when a tile-list or piece buffer overflowed, read back.
//!
//! A scene whose buffers would exceed the device's `maxStorageBufferRange` is rendered in
//! chunks of triangles (src/raster/chunks.rs): every chunk is rasterized into the one
//! visibility buffer (nearest triangle wins across chunks as within one), then every chunk
//! shades the pixels its triangles won. One chunk — the common case — is one submission.

use super::buffers::FrameBuffers;
use super::buffers::{BufferCache, BufferKey};
use super::chunks::{self, Chunk};
use super::constants::*;
use super::kernels::{KernelId, SpecValues};
use super::layout::{
    GpuFrameParams, GpuUniformBlock, GpuVertexIn, TRI_RECORD_SIZE, VERTEX_OUT_SIZE,
};
use super::passes::{self, shade::ShadeTiles};
use super::scene_data::SceneData;
use super::stats::FrameStats;
use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions, NO_DEPTH, NO_TRIANGLE};
use crate::gpu::{GpuContext, KernelCache, PassTiming, Recorder, Timestamps};

/// The passes a frame timed pass by pass reports, in order (the names `passes::*` give
/// `Recorder::end_pass`).
pub const COMPUTE_PASSES: [&str; 8] = [
    "clear",
    "vertex",
    "setup",
    "clip",
    "bin_scan",
    "bin_scatter",
    "raster",
    "shade",
];
/// Timestamp slots: the frame's first, then one after each of [`COMPUTE_PASSES`].
const PASS_SLOTS: u32 = COMPUTE_PASSES.len() as u32 + 1;
/// At most this many re-runs after growing an overflowing buffer.
const MAX_RETRIES: u32 = 4;
/// Times a frame is split into smaller chunks because a raster workgroup had more to walk
/// than [`RASTER_BATCH_BUDGET`] in one batch of tiles (each time the chunks at least halve).
const MAX_RECHUNKS: u32 = 24;
/// Smallest piece capacity (clipped triangles) of a frame.
const MIN_PIECES: u32 = 256;

/// Piece capacity for `triangles`; grows when a frame reports it needed more.
fn initial_pieces(triangles: u32) -> u32 {
    (triangles / 16).max(MIN_PIECES)
}

/// Initial tile-list capacity; grows to what a frame reports it needed.
fn initial_list_entries(triangles: u32, tiles: u32) -> u32 {
    triangles
        .saturating_mul(3)
        .max(tiles.saturating_mul(2))
        .max(1 << 16)
}

/// Most triangles of one chunk on any device: a triangle clipped against the near and far
/// planes and the guard band leaves at most seven pieces besides its own (empty) record, so a
/// chunk has fewer than 2^24 records, and a record's rank in a tile's count fits the 24 bits
/// its bin entry keeps for it (`binning.glsl`, `bin_record`).
const MAX_CHUNK_TRIANGLES: u32 = (1 << 21) - 1;

/// Most triangles one chunk may hold so that its records (with the initial piece
/// capacity) fit in one storage buffer of `limit` bytes.
fn chunk_triangle_limit(limit: u64) -> u32 {
    let records = limit / TRI_RECORD_SIZE;
    let triangles = records * 16 / 17;
    u32::try_from(triangles.saturating_sub(u64::from(MIN_PIECES)))
        .unwrap_or(u32::MAX)
        .min(MAX_CHUNK_TRIANGLES)
}

/// The part of the scene one submission works on.
struct ChunkView<'a> {
    triangle_base: u32,
    vertices: &'a [GpuVertexIn],
    /// Empty when the scene has no vertex colours.
    vertex_colors: &'a [[f32; 4]],
    /// Empty when the scene needs no texture coordinates.
    uvs: &'a [[f32; 2]],
    indices: &'a [u32],
    /// Empty when no kernel reads polygons.
    polygons: &'a [u32],
}

impl ChunkView<'_> {
    fn triangles(&self) -> u32 {
        (self.indices.len() / 3) as u32
    }

    fn vertex_count(&self) -> u32 {
        self.vertices.len() as u32
    }
}

impl FrameBuffers {
    /// Writes one chunk's frame parameters and, unless `geometry_resident` says the
    /// buffers already hold them, its vertices, vertex colours and indices.
    fn upload(
        &self,
        params: &GpuFrameParams,
        data: &SceneData,
        chunk: &ChunkView<'_>,
        geometry_resident: bool,
    ) -> Result<()> {
        let block = GpuUniformBlock::new(params, &data.materials, &data.lights);
        self.params.write(bytemuck::bytes_of(&block))?;
        if geometry_resident {
            return Ok(());
        }
        self.vertices_in
            .write(bytemuck::cast_slice(chunk.vertices))?;
        if !chunk.vertex_colors.is_empty() {
            self.vertex_colors
                .write(bytemuck::cast_slice(chunk.vertex_colors))?;
        }
        if !chunk.polygons.is_empty() {
            self.polygons.write(bytemuck::cast_slice(chunk.polygons))?;
        }
        if !chunk.uvs.is_empty() {
            self.uvs.write(bytemuck::cast_slice(chunk.uvs))?;
        }
        self.indices
            .write(bytemuck::cast_slice(&index_texels(chunk.indices)))
    }
}

/// The index buffer's contents: each triangle's three indices padded to one 16-byte texel
/// (`load_triangle` in `common.glsl` fetches a triangle's corners with one texel fetch).
fn index_texels(indices: &[u32]) -> Vec<[u32; 4]> {
    indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2], 0])
        .collect()
}

/// Per-pass GPU times summed over the submissions of a frame.
fn add_timings(total: &mut Vec<PassTiming>, more: Vec<PassTiming>) {
    for t in more {
        match total.iter_mut().find(|p| p.name == t.name) {
            Some(p) => p.nanoseconds += t.nanoseconds,
            None => total.push(t),
        }
    }
}

/// The kernels `record_geometry` dispatches, in its order, each with the spec it is given
/// (`prepare_kernels` builds them ahead; tests/pipelines.rs counts them).
const GEOMETRY_KERNELS: [KernelId; 6] = [
    KernelId::Vertex,
    KernelId::Setup,
    KernelId::SetupClip,
    KernelId::BinScan,
    KernelId::BinScatter,
    KernelId::Raster,
];

/// Records vertex, setup, binning and raster for the uploaded chunk.
fn record_geometry(
    rec: &mut Recorder<'_>,
    spec: SpecValues,
    p: &GpuFrameParams,
    buffers: &FrameBuffers,
) -> Result<()> {
    passes::vertex::record(rec, spec, p.num_vertices)?;
    passes::setup::record(rec, spec, p.num_triangles)?;
    passes::setup::record_clip(rec, spec, &buffers.raster_dispatch)?;
    passes::binning::record(rec, spec, p.num_triangles.saturating_add(p.piece_capacity))?;
    passes::raster::record(rec, spec, &buffers.raster_dispatch)
}

/// Builds the pipelines a one-chunk frame records (record_geometry's, and shade's when it
/// is a pass of its own) together, before recording asks for them one by one: the first
/// frame of a process spends most of its time building them.
fn prepare_kernels(kernels: &mut KernelCache, spec: SpecValues, shade_pass: bool) -> Result<()> {
    let mut wanted: Vec<(KernelId, SpecValues)> =
        GEOMETRY_KERNELS.iter().map(|&k| (k, spec)).collect();
    if shade_pass {
        wanted.push((KernelId::Shade, spec));
    }
    kernels.prepare(&wanted)
}

/// How one submission treats the image: which tiles shade visits and what is cleared.
#[derive(Clone, Copy)]
struct ImagePlan {
    /// Shade every tile (else only bin_scan's active tiles; `read_frame` copies those and
    /// fills the rest of the image with the background).
    shade_all_tiles: bool,
    /// Clear the visibility buffer up front (chunked frames merge into it; a read-back
    /// visibility, and shade visiting every tile, need the empty key outside the active
    /// tiles).
    clear_visibility: bool,
    /// Raster shades its tiles itself and shade is not launched (`SPEC_SHADE_IN_RASTER`):
    /// a frame of one chunk whose visibility is not read back and whose image outside the
    /// active tiles is the background. Frames timed pass by pass keep shade as a pass of
    /// its own (the same image), so that its time can be told from raster's.
    shade_in_raster: bool,
}

impl ImagePlan {
    fn new(chunked: bool, options: &RenderOptions) -> Self {
        let shade_all_tiles = chunked || options.keep_linear;
        // Shade reads the visibility of every tile it visits, also those raster never
        // wrote (the buffer would hold a previous frame's keys, or zeros: triangle 0).
        let clear_visibility =
            chunked || options.keep_linear || options.keep_visibility || options.keep_geometry;
        ImagePlan {
            shade_all_tiles,
            clear_visibility,
            shade_in_raster: !shade_all_tiles && !clear_visibility && !options.time_passes,
        }
    }

    fn shade_tiles<'a>(&self, p: &GpuFrameParams, buffers: &'a FrameBuffers) -> ShadeTiles<'a> {
        if self.shade_all_tiles {
            ShadeTiles::All {
                tiles_x: p.tiles_x,
                tiles_y: p.tiles_y,
            }
        } else {
            ShadeTiles::Active(&buffers.raster_dispatch)
        }
    }
}

/// Image pixels per triangle from which shade reads a pixel's triangle once for a run of rows
/// (`SPEC_REUSE_ROW_TRIANGLES`): a tile's worth, where a triangle spans a tile's rows on
/// average. (Measured: on the 120-triangle sphere at 1280×720 the reuse saves a fifth of the
/// frame; on the 200k torus at 1920×1080, 10 pixels a triangle, the test per row costs 3 %.)
const ROW_REUSE_PIXELS_PER_TRIANGLE: u64 = (TILE_SIZE * TILE_SIZE) as u64;

/// Whether shading reuses a pixel's triangle for the rows below it by default, in a frame of
/// `pixels` and `triangles`: from [`ROW_REUSE_PIXELS_PER_TRIANGLE`] pixels a triangle.
pub fn reuses_row_triangles(pixels: u64, triangles: u64) -> bool {
    pixels >= ROW_REUSE_PIXELS_PER_TRIANGLE * triangles.max(1)
}

/// Whether this frame's shading reuses a pixel's triangle for the rows below it: as the
/// options say, or [`reuses_row_triangles`] for the frame's pixels and its chunks' triangles.
fn reuse_row_triangles(
    base: &GpuFrameParams,
    views: &[ChunkView<'_>],
    options: &RenderOptions,
) -> bool {
    options.reuse_row_triangles.unwrap_or_else(|| {
        let triangles: u64 = views.iter().map(|v| u64::from(v.triangles())).sum();
        reuses_row_triangles(u64::from(base.width) * u64::from(base.height), triangles)
    })
}

/// The background as shade.comp packs it: `floor(255 clamp(c, 0, 1) + 0.5)`, alpha 255.
fn packed_background(p: &GpuFrameParams) -> u32 {
    let channel = |c: f32| (c.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as u32;
    channel(p.background[0])
        | (channel(p.background[1]) << 8)
        | (channel(p.background[2]) << 16)
        | (255 << 24)
}

/// Clears the per-frame buffers; for the first chunk also the visibility (when the plan
/// needs it) and the coverage counts. (The image outside the tiles shade visits is never
/// written on the GPU: `read_frame` fills it with the background.) The vertex pass that
/// follows touches none of them, so the barrier after it orders both.
fn record_clear(
    rec: &mut Recorder<'_>,
    buffers: &FrameBuffers,
    first: bool,
    plan: ImagePlan,
    options: &RenderOptions,
) -> Result<()> {
    rec.fill(&buffers.counters, 0);
    rec.fill(&buffers.tile_counts, 0);
    // No clip workgroups until setup lists a triangle.
    rec.update(&buffers.raster_dispatch, CLIP_DISPATCH_OFFSET, &[0, 1, 1]);
    if first {
        if plan.clear_visibility {
            rec.fill(&buffers.visibility, u32::MAX);
        }
        if options.count_coverage {
            rec.fill(&buffers.coverage, 0);
        }
    }
    rec.end_pass_unordered("clear")
}

/// What the submissions of one attempt at a frame found.
struct Attempt {
    timings: Vec<PassTiming>,
    /// Counter slots summed over the chunks' geometry submissions.
    counters: Vec<u64>,
    /// The largest piece and list demand of any chunk.
    pieces_needed: u32,
    entries_needed: u32,
    /// The most tile-list entries a raster workgroup of any chunk walked.
    raster_records: u32,
}

impl Attempt {
    fn new() -> Self {
        Attempt {
            timings: Vec::new(),
            counters: vec![0; COUNTER_SLOTS as usize],
            pieces_needed: 0,
            entries_needed: 0,
            raster_records: 0,
        }
    }

    fn add_counters(&mut self, counters: &[u32]) {
        for (total, c) in self.counters.iter_mut().zip(counters) {
            *total += u64::from(*c);
        }
        self.pieces_needed = self.pieces_needed.max(counters[COUNTER_PIECES as usize]);
        self.entries_needed = self
            .entries_needed
            .max(counters[COUNTER_LIST_ENTRIES as usize]);
        self.raster_records = self
            .raster_records
            .max(counters[COUNTER_RASTER_RECORDS as usize]);
    }

    fn overflowed(&self, p: &GpuFrameParams) -> bool {
        self.pieces_needed > p.piece_capacity || self.entries_needed > p.list_capacity
    }
}

/// Starts a chunk's command buffer (its parameters and geometry uploaded), with a timestamp
/// after every pass when `options` asks for pass times.
fn begin_chunk<'a>(
    ctx: &'a GpuContext,
    kernels: &'a mut KernelCache,
    buffers: &FrameBuffers,
    options: &RenderOptions,
) -> Result<Recorder<'a>> {
    let timestamps = if options.time_passes {
        Timestamps::EachPass
    } else {
        Timestamps::FrameOnly
    };
    Recorder::begin(
        ctx,
        kernels,
        &buffers.bindings(),
        &buffers.texel_views(),
        PASS_SLOTS,
        timestamps,
    )
}

/// Runs every submission of one attempt; stops early when a chunk overflowed.
fn run_attempt(
    ctx: &GpuContext,
    kernels: &mut KernelCache,
    data: &SceneData,
    base: &GpuFrameParams,
    views: &[ChunkView<'_>],
    buffers: &FrameBuffers,
    options: &RenderOptions,
) -> Result<Attempt> {
    let grab_batches = options
        .grab_raster_batches
        .unwrap_or_else(|| ctx.is_cpu_device());
    let spec = data
        .features
        .spec_values()
        .with(
            SPEC_REUSE_ROW_TRIANGLES,
            u32::from(reuse_row_triangles(base, views, options)),
        )
        .with(SPEC_GRAB_RASTER_BATCHES, u32::from(grab_batches));
    let mut attempt = Attempt::new();
    let plan = ImagePlan::new(views.len() > 1, options);
    let chunk_params = |view: &ChunkView<'_>| {
        let mut frame_flags = 0;
        if view.triangle_base == 0 {
            frame_flags |= FRAME_WRITE_BACKGROUND;
        }
        if plan.shade_all_tiles {
            frame_flags |= FRAME_SHADE_ALL_TILES;
        }
        GpuFrameParams {
            triangle_base: view.triangle_base,
            num_vertices: view.vertex_count(),
            num_triangles: view.triangles(),
            shade_begin: view.triangle_base,
            shade_end: view.triangle_base + view.triangles(),
            frame_flags,
            ..*base
        }
    };
    if let [view] = views {
        // One chunk: the whole frame is one command buffer.
        let p = chunk_params(view);
        let geometry_spec = if plan.shade_in_raster {
            spec.with(SPEC_SHADE_IN_RASTER, 1)
        } else {
            spec
        };
        prepare_kernels(kernels, geometry_spec, !plan.shade_in_raster)?;
        let resident = buffers.resident_geometry == Some(data.geometry_id());
        buffers.upload(&p, data, view, resident)?;
        let mut rec = begin_chunk(ctx, kernels, buffers, options)?;
        record_clear(&mut rec, buffers, true, plan, options)?;
        record_geometry(&mut rec, geometry_spec, &p, buffers)?;
        if !plan.shade_in_raster {
            passes::shade::record(&mut rec, spec, plan.shade_tiles(&p, buffers))?;
        }
        attempt.timings = rec.submit_and_wait()?;
        attempt.add_counters(&buffers.counters.read::<u32>(COUNTER_SLOTS as usize)?);
        return Ok(attempt);
    }
    // Several chunks: rasterize them all into the visibility buffer ...
    let spec = spec.with(SPEC_CHUNKED, 1);
    for (k, view) in views.iter().enumerate() {
        let p = chunk_params(view);
        buffers.upload(&p, data, view, false)?;
        let mut rec = begin_chunk(ctx, kernels, buffers, options)?;
        record_clear(&mut rec, buffers, k == 0, plan, options)?;
        record_geometry(&mut rec, spec, &p, buffers)?;
        add_timings(&mut attempt.timings, rec.submit_and_wait()?);
        let mut counters = buffers.counters.read::<u32>(COUNTER_SLOTS as usize)?;
        counters[COUNTER_PIXELS_COVERED as usize] = 0;
        attempt.add_counters(&counters);
        if attempt.overflowed(&p) {
            return Ok(attempt);
        }
    }
    // ... then let each chunk shade the pixels its triangles won (vertex outputs and flat
    // colours are recomputed for it).
    let flat = spec.get(SPEC_SHADING_MASK) & (1 << crate::scene::ShadingModel::Flat.index()) != 0;
    for view in views {
        let p = chunk_params(view);
        buffers.upload(&p, data, view, false)?;
        let mut rec = begin_chunk(ctx, kernels, buffers, options)?;
        rec.fill(&buffers.counters, 0);
        rec.end_pass_unordered("clear")?; // the vertex pass does not touch the counters
        passes::vertex::record(&mut rec, spec, p.num_vertices)?;
        if flat {
            // The flat colours again, without the records and counts raster already used.
            let colours_only = spec.with(SPEC_FLAT_COLOURS_ONLY, 1);
            passes::setup::record(&mut rec, colours_only, p.num_triangles)?;
        }
        passes::shade::record(&mut rec, spec, plan.shade_tiles(&p, buffers))?;
        add_timings(&mut attempt.timings, rec.submit_and_wait()?);
        let counters = buffers.counters.read::<u32>(COUNTER_SLOTS as usize)?;
        attempt.counters[COUNTER_PIXELS_COVERED as usize] +=
            u64::from(counters[COUNTER_PIXELS_COVERED as usize]);
    }
    Ok(attempt)
}

/// Renders `data` and returns the frame with its statistics. `max_chunk_triangles`
/// lowers the chunk size below what the device's buffer limit allows (tests use it).
pub fn run_frame(
    ctx: &GpuContext,
    kernels: &mut KernelCache,
    data: &SceneData,
    options: &RenderOptions,
    max_chunk_triangles: Option<u32>,
    cache: &mut BufferCache,
) -> Result<(Frame, FrameStats)> {
    let start = std::time::Instant::now();
    let limit = ctx.info.max_storage_buffer_range;
    let mut max_triangles =
        chunk_triangle_limit(limit).min(max_chunk_triangles.unwrap_or(u32::MAX));
    let max_vertices = u32::try_from(limit / VERTEX_OUT_SIZE).unwrap_or(u32::MAX);
    let mut rechunks = 0;
    loop {
        let owned: Vec<Chunk>;
        let views: Vec<ChunkView<'_>> = if data.params.num_triangles <= max_triangles
            && data.params.num_vertices <= max_vertices
        {
            vec![ChunkView {
                triangle_base: 0,
                vertices: &data.vertices,
                vertex_colors: &data.vertex_colors,
                uvs: &data.uvs,
                indices: &data.indices,
                polygons: &data.polygons,
            }]
        } else {
            owned = chunks::split(
                &data.vertices,
                (&data.vertex_colors, &data.uvs),
                &data.indices,
                &data.polygons,
                max_triangles,
                max_vertices,
            );
            owned
                .iter()
                .map(|c| ChunkView {
                    triangle_base: c.triangle_base,
                    vertices: &c.vertices,
                    vertex_colors: &c.vertex_colors,
                    uvs: &c.uvs,
                    indices: &c.indices,
                    polygons: &c.polygons,
                })
                .collect()
        };
        match render_views(ctx, kernels, data, options, cache, &views, start)? {
            ViewsRendered::Frame(done) => return Ok(*done),
            ViewsRendered::ListsTooLong {
                raster_records,
                per_chunk,
            } => {
                // A raster workgroup walked more entries than llvmpipe's cap on loop
                // iterations lets it finish (COUNTER_RASTER_RECORDS): the image may miss
                // triangles. Chunks of fewer triangles give shorter lists; each retry at least
                // halves them.
                rechunks += 1;
                let per_chunk = u64::from(per_chunk);
                if rechunks > MAX_RECHUNKS || per_chunk <= 1 {
                    return Err(Error::internal(
                        "a tile's triangle list stayed too long for one raster workgroup after \
                         splitting the scene into smaller chunks",
                    ));
                }
                let fitting =
                    per_chunk * u64::from(RASTER_BATCH_BUDGET) / (2 * u64::from(raster_records));
                max_triangles = u32::try_from(fitting.clamp(1, per_chunk / 2)).unwrap_or(1);
            }
        }
    }
}

/// How rendering one split of the scene into chunks ended.
enum ViewsRendered {
    Frame(Box<(Frame, FrameStats)>),
    /// A batch of raster's tiles took `raster_records` budget units, more than
    /// [`RASTER_BATCH_BUDGET`], with chunks of at most `per_chunk` triangles.
    ListsTooLong {
        raster_records: u32,
        per_chunk: u32,
    },
}

/// Renders the chunks `views` of `data`, growing the piece and list buffers and running again
/// while they overflow; `start` is when the frame began (its wall time).
fn render_views(
    ctx: &GpuContext,
    kernels: &mut KernelCache,
    data: &SceneData,
    options: &RenderOptions,
    cache: &mut BufferCache,
    views: &[ChunkView<'_>],
    start: std::time::Instant,
) -> Result<ViewsRendered> {
    let mut capacity = data.params;
    capacity.num_vertices = views.iter().map(ChunkView::vertex_count).max().unwrap_or(0);
    capacity.num_triangles = views.iter().map(ChunkView::triangles).max().unwrap_or(0);
    capacity.piece_capacity = initial_pieces(capacity.num_triangles);
    capacity.list_capacity =
        initial_list_entries(capacity.num_triangles, capacity.tiles_x * capacity.tiles_y);
    let mut retries = 0;
    loop {
        let upload_start = std::time::Instant::now();
        let wanted = BufferKey::new(data, &capacity, options);
        let (key, mut buffers) = cache.take(ctx, wanted, data, &capacity, options)?;
        capacity.piece_capacity = key.piece_capacity();
        capacity.list_capacity = key.list_capacity();
        let upload_seconds = upload_start.elapsed().as_secs_f64();
        let attempt = run_attempt(ctx, kernels, data, &capacity, views, &buffers, options)?;
        // A one-chunk frame left the whole geometry in the upload buffers; chunks
        // overwrite each other.
        buffers.resident_geometry = (views.len() == 1).then_some(data.geometry_id());
        if attempt.overflowed(&capacity) {
            retries += 1;
            if retries > MAX_RETRIES {
                return Err(Error::internal(
                    "tile lists kept overflowing after growing them",
                ));
            }
            let pieces = attempt.pieces_needed;
            if pieces > capacity.piece_capacity {
                capacity.piece_capacity = pieces.saturating_add(pieces / 4);
                // More pieces mean more list entries on the next run too.
                capacity.list_capacity = capacity.list_capacity.saturating_mul(2);
            }
            let entries = attempt.entries_needed;
            capacity.list_capacity = capacity
                .list_capacity
                .max(entries.saturating_add(entries / 4));
            continue;
        }
        if attempt.raster_records > RASTER_BATCH_BUDGET {
            cache.keep(key, buffers);
            return Ok(ViewsRendered::ListsTooLong {
                raster_records: attempt.raster_records,
                per_chunk: capacity.num_triangles,
            });
        }
        let readback_start = std::time::Instant::now();
        let plan = ImagePlan::new(views.len() > 1, options);
        let frame = read_frame(&buffers, &capacity, plan, options)?;
        let readback_seconds = readback_start.elapsed().as_secs_f64();
        let count = |slot: u32| attempt.counters[slot as usize];
        let p = &data.params;
        let stats = FrameStats {
            device: ctx.info.name.clone(),
            width: p.width,
            height: p.height,
            passes: attempt.timings,
            triangles_in: u64::from(p.num_triangles),
            chunks: views.len() as u32,
            triangles_clipped: count(COUNTER_CLIPPED),
            clipped_pieces: count(COUNTER_PIECES),
            culled_zero_area: count(COUNTER_CULLED_ZERO_AREA),
            culled_back_facing: count(COUNTER_CULLED_BACK),
            hidden_back_faces_culled: data.hidden_back_faces_culled,
            culled_off_screen: count(COUNTER_CULLED_OFFSCREEN),
            culled_no_pixel_centre: count(COUNTER_CULLED_NO_SAMPLE),
            tiles_total: u64::from(p.tiles_x) * u64::from(p.tiles_y),
            tiles_touched: count(COUNTER_TILES_TOUCHED),
            tile_list_entries: count(COUNTER_LIST_ENTRIES),
            entries_passed_over: count(COUNTER_PASSED_OVER),
            pixels_shaded: count(COUNTER_PIXELS_COVERED),
            retries,
            wall_seconds: start.elapsed().as_secs_f64(),
            upload_seconds,
            readback_seconds,
            gpu_buffer_bytes: buffers.total_bytes(),
            texture_bytes: data.texture_bytes,
        };
        cache.keep(key, buffers);
        return Ok(ViewsRendered::Frame(Box::new((frame, stats))));
    }
}

/// The 8-bit image: the whole buffer when shade visited every tile; otherwise the
/// background, with the active tiles (the only ones shade or a shading raster wrote) put
/// in.
fn read_rgba8(buffers: &FrameBuffers, p: &GpuFrameParams, plan: ImagePlan) -> Result<Vec<u8>> {
    let (width, height) = (p.width as usize, p.height as usize);
    // The kernels pack R | G << 8 | B << 16 | A << 24: in little-endian memory that is
    // already the byte order R, G, B, A.
    let mut rgba8 = if plan.shade_all_tiles {
        buffers.rgba8.mapped_bytes(4 * width * height)?.to_vec()
    } else {
        let background = packed_background(p).to_ne_bytes(); // as the kernels store it
        let mut rgba8 = background.repeat(width * height);
        let active = buffers
            .raster_dispatch
            .read::<u32>(DISPATCH_WORDS as usize)?[ACTIVE_TILE_COUNT_WORD as usize]
            as usize;
        let tiles = buffers.active_tiles.read::<u32>(active)?;
        let active_tiles = ActiveTiles {
            colours: &buffers.rgba8,
            tiles: &tiles,
            width,
            height,
        };
        if plan.shade_in_raster {
            active_tiles.place_tile_columns(&mut rgba8)?;
        } else {
            active_tiles.copy_image_rows(&mut rgba8)?;
        }
        rgba8
    };
    if cfg!(target_endian = "big") {
        rgba8.chunks_exact_mut(4).for_each(<[u8]>::reverse);
    }
    Ok(rgba8)
}

/// The pixel origin of an active-list entry (column | row << ACTIVE_TILE_ROW_SHIFT).
fn active_tile_origin(packed: u32) -> (usize, usize) {
    let tile = TILE_SIZE as usize;
    let x0 = (packed & ((1 << ACTIVE_TILE_ROW_SHIFT) - 1)) as usize * tile;
    let y0 = (packed >> ACTIVE_TILE_ROW_SHIFT) as usize * tile;
    (x0, y0)
}

/// The active tiles of a frame and where their colours are, for the host to put them into
/// the image.
struct ActiveTiles<'a> {
    colours: &'a crate::gpu::Buffer,
    tiles: &'a [u32],
    width: usize,
    height: usize,
}

impl ActiveTiles<'_> {
    /// Copies the tiles of an image shade wrote in its own layout into `rgba8`.
    fn copy_image_rows(&self, rgba8: &mut [u8]) -> Result<()> {
        let (width, height) = (self.width, self.height);
        let image = self.colours.mapped_bytes(4 * width * height)?;
        let tile = TILE_SIZE as usize;
        for &packed in self.tiles {
            let (x0, y0) = active_tile_origin(packed);
            let row_bytes = 4 * tile.min(width.saturating_sub(x0));
            for y in y0..(y0 + tile).min(height) {
                let at = 4 * (y * width + x0);
                rgba8[at..at + row_bytes].copy_from_slice(&image[at..at + row_bytes]);
            }
        }
        Ok(())
    }

    /// Puts the tiles a shading raster wrote by active slot into `rgba8`: slot s holds its
    /// tile's TILE_SIZE columns one after another, each its TILE_SIZE rows top to bottom
    /// (raster.comp, `column_word`); rows and columns past the image's edge are left out.
    fn place_tile_columns(&self, rgba8: &mut [u8]) -> Result<()> {
        let tile = TILE_SIZE as usize;
        let slot_bytes = 4 * tile * tile;
        let words = self.colours.mapped_bytes(slot_bytes * self.tiles.len())?;
        for (&packed, slot_words) in self.tiles.iter().zip(words.chunks_exact(slot_bytes)) {
            let (x0, y0) = active_tile_origin(packed);
            let columns = slot_words.chunks_exact(4 * tile);
            for (x, column) in (x0..self.width).zip(columns) {
                for (y, colour) in (y0..self.height).zip(column.chunks_exact(4)) {
                    let at = 4 * (y * self.width + x);
                    rgba8[at..at + 4].copy_from_slice(colour);
                }
            }
        }
        Ok(())
    }
}

fn read_frame(
    buffers: &FrameBuffers,
    p: &GpuFrameParams,
    plan: ImagePlan,
    options: &RenderOptions,
) -> Result<Frame> {
    let pixels = p.width as usize * p.height as usize;
    let rgba8 = read_rgba8(buffers, p, plan)?;
    let linear_rgb = if options.keep_linear {
        let v: Vec<[f32; 4]> = buffers.linear.read(pixels)?;
        Some(v.into_iter().map(|c| [c[0], c[1], c[2]]).collect())
    } else {
        None
    };
    let ids = if options.keep_visibility || options.keep_geometry {
        let keys: Vec<u64> = buffers.visibility.read(pixels)?;
        Some(
            keys.into_iter()
                .map(|k| {
                    if k == u64::MAX {
                        NO_TRIANGLE
                    } else {
                        (k & 0xFFFF_FFFF) as u32
                    }
                })
                .collect::<Vec<u32>>(),
        )
    } else {
        None
    };
    let (depth_view, normal_world) = match (&ids, options.keep_geometry) {
        (Some(ids), true) => {
            let geometry = read_geometry(buffers, ids)?;
            (Some(geometry.0), Some(geometry.1))
        }
        _ => (None, None),
    };
    let visibility = ids.filter(|_| options.keep_visibility);
    let coverage = if options.count_coverage {
        Some(buffers.coverage.read::<[u32; 2]>(pixels)?)
    } else {
        None
    };
    Ok(Frame {
        width: p.width,
        height: p.height,
        rgba8,
        linear_rgb,
        visibility,
        coverage,
        depth_view,
        normal_world,
    })
}

/// The view depths and normals shade wrote; uncovered pixels (which shade never visits,
/// so the buffer holds an earlier frame's values there) get [`NO_DEPTH`] and zero.
fn read_geometry(buffers: &FrameBuffers, ids: &[u32]) -> Result<(Vec<f32>, Vec<[f32; 3]>)> {
    let geometry: Vec<[f32; 4]> = buffers.geometry.read(ids.len())?;
    Ok(geometry
        .iter()
        .zip(ids)
        .map(|(g, &id)| {
            if id == NO_TRIANGLE {
                (NO_DEPTH, [0.0; 3])
            } else {
                (g[3], [g[0], g[1], g[2]])
            }
        })
        .unzip())
}
