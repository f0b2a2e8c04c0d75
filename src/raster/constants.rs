// The host–kernel contract: constants, descriptor bindings and specialization-constant ids
// shared by the host and the GLSL shaders. This file is also `include!`d by build.rs, which
// hands every entry of `GLSL_DEFINES` (as `uint` literals) and of `GLSL_LAYOUT_IDS` (as
// plain integers, for `layout(binding = …)` / `layout(constant_id = …)`) to glslang as a
// `#define`, so each value is written exactly once.

/// Edge of a square screen tile in pixels; one raster workgroup owns one tile.
pub const TILE_SIZE: u32 = 8;
/// Depth levels of a frame's depth window (`depth_window.rs`; `common.glsl`, `depth_level`):
/// four bits of a record's bin entry and of its tile-list entries.
pub const DEPTH_LEVELS: u32 = 16;
/// Invocations per workgroup of the one-dimensional kernels (vertex, setup, binning).
pub const LINEAR_GROUP_SIZE: u32 = 64;
/// Most workgroups of the clipping kernel, which stride over the list of triangles to
/// clip: setup adds one to the clip pass's indirect dispatch (`CLIP_DISPATCH_WORD`) for
/// every `LINEAR_GROUP_SIZE` triangles it lists, up to this many, so a frame with nothing
/// to clip launches none.
pub const CLIP_MAX_GROUPS: u32 = 256;
/// Active tiles one raster workgroup rasterizes one after another: what a workgroup reads
/// alike (its frame parameters from the uniform block, which llvmpipe reads as a gather per
/// lane) and the cost of starting it are paid once for that many tiles.
pub const RASTER_TILES_PER_GROUP: u32 = 8;
/// Words of the indirect-dispatch buffer: bin_scan's raster workgroup counts (x, y, z), the
/// number of active tiles (`ACTIVE_TILE_COUNT_WORD`), then shade's (x, y, z, one tile each,
/// from `SHADE_DISPATCH_WORD`) and a word of padding; then the clip pass's (x, y, z, from
/// `CLIP_DISPATCH_WORD`: the clear pass sets (0, 1, 1), setup counts x up) and padding.
pub const DISPATCH_WORDS: u32 = 12;
/// Word of that buffer holding the number of active tiles.
pub const ACTIVE_TILE_COUNT_WORD: u32 = 3;
/// First word of shade's dispatch arguments in that buffer.
pub const SHADE_DISPATCH_WORD: u32 = 4;
/// Byte offset of shade's dispatch arguments in that buffer.
pub const SHADE_DISPATCH_OFFSET: u64 = 4 * SHADE_DISPATCH_WORD as u64;
/// First word of the clip pass's dispatch arguments in that buffer.
pub const CLIP_DISPATCH_WORD: u32 = 8;
/// Byte offset of the clip pass's dispatch arguments in that buffer.
pub const CLIP_DISPATCH_OFFSET: u64 = 4 * CLIP_DISPATCH_WORD as u64;
/// bin_scan lists each active tile as `column | row << ACTIVE_TILE_ROW_SHIFT` (a tile's
/// column and row are below 2^16 on images up to 16384 pixels on a side), so that raster
/// and shade need no division (a per-lane loop of scalar divides on a CPU device).
pub const ACTIVE_TILE_ROW_SHIFT: u32 = 16;
/// Words a tile has in the tile-counts buffer: a tile's list has four parts, its small
/// front-facing records, its large front-facing ones, its small back-facing ones and its large
/// back-facing ones (a small record spans at most 2×2 tiles; `binning.glsl`, `bin_record`).
/// The front-facing records come first, so that raster has usually covered the tile before it
/// reaches the back faces behind them, and can skip those without testing their pixels.
pub const TILE_COUNT_WORDS: u32 = 4;
/// Words a tile has in the tile-offsets buffer: where each part of its list starts (the list's
/// start first; the large parts' words are bin_scatter's cursors, advanced atomically; a small
/// record goes at its part's start plus the rank setup's count gave it).
pub const TILE_OFFSET_WORDS: u32 = 4;
// The kernels read a tile's counts and offsets as one RGBA32 texel each.
const _: () = assert!(TILE_COUNT_WORDS == 4 && TILE_OFFSET_WORDS == 4);
/// Invocations of the single prefix-sum workgroup. Few: lavapipe runs one workgroup on one
/// thread whatever its size, and the scan's serial step walks one partial sum per invocation
/// (with 1024 it was half of the pass at 1280×720: docs/PERFORMANCE.md, twelfth round).
pub const SCAN_GROUP_SIZE: u32 = 64;
/// Subpixel bits of the snapped vertex positions (lavapipe's `subPixelPrecisionBits`).
pub const SUBPIXEL_BITS: u32 = 8;
/// Guard band: clip-space `|x|, |y| <= GUARD_BAND * w` needs no clipping.
pub const GUARD_BAND: u32 = 4;

/// Lights the uniform block carries after the frame parameters (`GpuUniformBlock`): a
/// scene with at most this many reads them from there (a gather without branches on
/// lavapipe, where the storage buffer is a loop over the lanes).
pub const MAX_UNIFORM_LIGHTS: u32 = 16;

/// Slots of the counters buffer (statistics and overflow detection).
pub const COUNTER_PIECES: u32 = 0;
pub const COUNTER_LIST_ENTRIES: u32 = 1;
pub const COUNTER_CULLED_ZERO_AREA: u32 = 2;
pub const COUNTER_CULLED_BACK: u32 = 3;
pub const COUNTER_CULLED_OFFSCREEN: u32 = 4;
pub const COUNTER_CLIPPED: u32 = 5;
pub const COUNTER_TILES_TOUCHED: u32 = 6;
pub const COUNTER_PIXELS_COVERED: u32 = 7;
/// Triangles (or pieces) too small to contain any pixel centre.
pub const COUNTER_CULLED_NO_SAMPLE: u32 = 8;
/// The most budget units one batch of raster's active tiles took (an `atomicMax` per
/// workgroup; [`RASTER_TILE_UNITS`]): llvmpipe stops a kernel's loops once they have run 65,535
/// iterations in all (per SIMD row), silently, so a workgroup past [`RASTER_RECORD_BUDGET`]
/// may have stopped early. A workgroup takes batches while it has used at most
/// [`RASTER_BATCH_BUDGET`], so where every batch stays within that budget every workgroup
/// stays within twice it; otherwise the frame is rendered again in smaller chunks
/// (`frame_loop.rs`). The largest
/// batch, not the workgroup's total, is reported, so that the decision does not depend on how
/// the batches fell to the workgroups.
pub const COUNTER_RASTER_RECORDS: u32 = 9;
/// Tile-list entries raster passed over by their depth level, without reading their records
/// (`depth_window.rs`).
pub const COUNTER_PASSED_OVER: u32 = 10;
/// The next batch of active tiles a raster workgroup takes (bin_scan sets it to 0; each
/// workgroup adds 1 for every batch it asks for), so that the batches go to whichever of
/// lavapipe's threads is free: each runs a fixed share of the workgroups, and on a shared
/// machine one core may be much slower than the other for a while.
pub const COUNTER_RASTER_NEXT_BATCH: u32 = 11;
pub const COUNTER_SLOTS: u32 = 12;
/// Budget units a raster workgroup may use: one a tile-list entry it walks (about 1.6 loop
/// iterations each: the batch, ballot and record loops; measured where the cap cut a
/// 70,000-record tile, and at most one more for every eight since, the loop that passes over
/// hidden batches) and [`RASTER_TILE_UNITS`] a tile, so 32,000 stay well under llvmpipe's
/// 65,535 iterations.
pub const RASTER_RECORD_BUDGET: u32 = 32_000;
/// Budget units a tile costs besides its entries: the rows' shading loops (at most two
/// iterations a row) and the tile's own loops.
pub const RASTER_TILE_UNITS: u32 = 16;
/// A raster workgroup asks for another batch of tiles only while it has used at most this
/// many budget units, and a frame is rendered in smaller chunks when one batch takes more.
pub const RASTER_BATCH_BUDGET: u32 = RASTER_RECORD_BUDGET / 2;
/// Raster workgroups bin_scan launches beyond the budget's need when they take their batches
/// from a counter (`SPEC_GRAB_RASTER_BATCHES`): every workgroup but the last takes more than
/// [`RASTER_BATCH_BUDGET`] units, so `units / RASTER_BATCH_BUDGET + 1` finish the frame; the
/// rest give each of up to 32 device threads a workgroup to start (more threads than that
/// would only wait: the image is the same).
pub const RASTER_SPARE_GROUPS: u32 = 32;

/// Bits of `GpuFrameParams::frame_flags`.
/// Shade writes the background colour at uncovered pixels of the tiles it visits.
pub const FRAME_WRITE_BACKGROUND: u32 = 1;
/// Shade visits every tile of the image (chunked frames, whose active-tile list is the
/// last chunk's, and frames that keep the float image); otherwise only the tiles of the
/// active list bin_scan wrote, and the host fills the rest of the image with the background.
pub const FRAME_SHADE_ALL_TILES: u32 = 2;

/// Descriptor bindings of set 0 (`shaders/common/scene_inputs.glsl` declares the scene
/// inputs 0..6, which the graphics shaders share; `shaders/compute/common.glsl` the rest).
pub const BINDING_PARAMS: u32 = 0;
pub const BINDING_VERTICES_IN: u32 = 1;
pub const BINDING_INSTANCES: u32 = 2;
pub const BINDING_MATERIALS: u32 = 3;
pub const BINDING_LIGHTS: u32 = 4;
pub const BINDING_INDICES: u32 = 5;
/// Per-vertex colours (one `vec4` a vertex) when a mesh has them (`SPEC_VERTEX_COLORS`),
/// otherwise a 16-byte placeholder no shader reads.
pub const BINDING_VERTEX_COLORS: u32 = 6;
pub const BINDING_VERTICES_OUT: u32 = 7;
pub const BINDING_RECORDS: u32 = 8;
pub const BINDING_FLAT_COLORS: u32 = 9;
pub const BINDING_COUNTERS: u32 = 10;
pub const BINDING_TILE_COUNTS: u32 = 11;
pub const BINDING_TILE_OFFSETS: u32 = 12;
pub const BINDING_TILE_LISTS: u32 = 13;
pub const BINDING_VISIBILITY: u32 = 14;
pub const BINDING_RGBA8: u32 = 15;
pub const BINDING_LINEAR: u32 = 16;
pub const BINDING_COVERAGE: u32 = 17;
pub const BINDING_ACTIVE_TILES: u32 = 18;
pub const BINDING_RASTER_DISPATCH: u32 = 19;
/// Triangles setup found crossing a clip plane, for setup_clip.
pub const BINDING_CLIP_LIST: u32 = 20;
/// Per-vertex texture coordinates (`vec2` a vertex) when some textured or checker
/// material is on a mesh with UVs, otherwise a placeholder.
pub const BINDING_UVS: u32 = 21;
/// The colour maps (`SPEC_TEXTURED`, `SPEC_CHECKER`): `SURFACE_TEXELS_PER_MATERIAL`
/// `uvec4`s a material (docs/ARCHITECTURE.md), then the textures' RGBA8 texels, one `u32`
/// each; otherwise a placeholder.
pub const BINDING_SURFACES: u32 = 22;
/// Per-pixel geometry outputs (`SPEC_KEEP_GEOMETRY`): one `vec4` a pixel, xyz the
/// world-space shading normal, w the view depth; otherwise a 16-byte placeholder.
pub const BINDING_GEOMETRY: u32 = 23;
/// Bindings of the compute kernels.
pub const BINDING_COUNT: u32 = 24;

/// Uniform-texel-buffer views (src/gpu/texel.rs) of storage bindings, after them: the
/// per-item inputs kernels read at per-lane addresses (`shaders/compute/common.glsl`).
pub const TEXEL_VERTICES_OUT: u32 = 24;
pub const TEXEL_RECORDS: u32 = 25;
pub const TEXEL_INDICES: u32 = 26;
pub const TEXEL_TILE_LISTS: u32 = 27;
pub const TEXEL_VISIBILITY: u32 = 28;
pub const TEXEL_VERTICES_IN: u32 = 29;
pub const TEXEL_MATERIALS: u32 = 30;
pub const TEXEL_INSTANCES: u32 = 31;
pub const TEXEL_FLAT_COLORS: u32 = 32;
pub const TEXEL_VERTEX_COLORS: u32 = 33;
/// `BINDING_UVS` as `rg32f`.
pub const TEXEL_UVS: u32 = 34;
/// The material table at the start of `BINDING_SURFACES`, as `rgba32ui`.
pub const TEXEL_SURFACE_TABLE: u32 = 35;
/// `BINDING_SURFACES` as `r32ui`: the texels (a texture's offset counts these).
pub const TEXEL_TEXTURE_TEXELS: u32 = 36;
/// The polygons of the chunk's triangles (`shaders/compute/common.glsl`, `load_polygon`):
/// two words per triangle — the start of its polygon's corners after those pairs and its
/// corner count, 0 for a triangle that is no part of a flat or scanline polygon of more
/// than three corners — then the corner lists (vertex indices), when
/// `SPEC_POLYGON_FLAT` or `SPEC_SCANLINE`; otherwise a 16-byte placeholder.
pub const TEXEL_POLYGONS: u32 = 37;
/// The binning results raster and shade read once per workgroup, at an address every lane
/// shares (on llvmpipe a storage-buffer load is a loop over the lanes even then): the
/// active tiles, the tile counts and offsets, and `BINDING_RASTER_DISPATCH`.
pub const TEXEL_ACTIVE_TILES: u32 = 38;
pub const TEXEL_TILE_COUNTS: u32 = 39;
pub const TEXEL_TILE_OFFSETS: u32 = 40;
pub const TEXEL_RASTER_DISPATCH: u32 = 41;
/// `BINDING_RGBA8` as `r32ui`: read by a shading raster only to bring the lines a tile's
/// colours go to into the cache before it stores them (`shaders/compute/raster.comp`).
pub const TEXEL_RGBA8: u32 = 42;
/// Number of texel-view bindings (numbered from `BINDING_COUNT`).
pub const TEXEL_BINDING_COUNT: u32 = 19;
/// Bindings of the graphics shaders: the scene inputs only.
pub const SCENE_INPUT_BINDING_COUNT: u32 = 7;

/// Specialization-constant ids (`shaders/common/types.glsl`).
pub const SPEC_SHADING_MASK: u32 = 0;
pub const SPEC_NUM_LIGHTS: u32 = 1;
pub const SPEC_HAS_ATTENUATION: u32 = 2;
pub const SPEC_HAS_SPECULAR: u32 = 3;
pub const SPEC_HAS_DEPTH_CUE: u32 = 4;
pub const SPEC_AFFINE: u32 = 5;
pub const SPEC_COUNT_COVERAGE: u32 = 6;
pub const SPEC_KEEP_LINEAR: u32 = 7;
pub const SPEC_CULL_BACK: u32 = 8;
pub const SPEC_ONE_MATERIAL: u32 = 9;
/// Some mesh has per-vertex colours (`BINDING_VERTEX_COLORS` holds them).
pub const SPEC_VERTEX_COLORS: u32 = 10;
/// Some flat-shaded mesh has polygons of more than three corners: setup lights each once
/// (`TEXEL_POLYGONS`).
pub const SPEC_POLYGON_FLAT: u32 = 11;
/// Some Gouraud or Phong mesh in scanline polygon mode has polygons of more than three
/// corners: shade interpolates them along the scan line (`shaders/compute/scanline.glsl`).
pub const SPEC_SCANLINE: u32 = 12;
/// Some material with a texture is on a mesh with texture coordinates.
pub const SPEC_TEXTURED: u32 = 13;
/// Some material is a procedural checker.
pub const SPEC_CHECKER: u32 = 14;
/// The camera is orthographic (`Camera::ortho_height`).
pub const SPEC_ORTHOGRAPHIC: u32 = 15;

/// Shade writes the per-pixel geometry outputs (`BINDING_GEOMETRY`).
pub const SPEC_KEEP_GEOMETRY: u32 = 16;
/// The frame is a window (screen tile) of a larger image (`GpuFrameParams::image_window`).
pub const SPEC_WINDOWED: u32 = 17;
/// Setup computes the flat colours and nothing else: the shade phase of a chunked frame,
/// which needs a chunk's flat colours again but not its records or tile counts.
pub const SPEC_FLAT_COLOURS_ONLY: u32 = 18;
/// The frame is drawn in several chunks (`SPEC_CHUNKED`): raster starts from the nearest
/// triangle an earlier chunk left in the visibility buffer, and shade counts the pixels it
/// lights (`COUNTER_PIXELS_COVERED`), one atomic per subgroup. In a frame of one chunk raster
/// starts from the empty key (the buffer need not be cleared) and counts the covered pixels,
/// one atomic per workgroup of tiles. (A constant, not a frame flag: llvmpipe runs a branch's body under a
/// mask even when no lane takes it, so the merge's per-lane loads and shade's subgroup
/// count cost every one-chunk frame; and on a CPU device the threads' atomics on that one
/// counter bounce its cache line between cores, so per workgroup is 64 times cheaper than per row.)
pub const SPEC_CHUNKED: u32 = 19;
/// Raster shades each tile it has rasterized, from the keys in its registers, and shade is
/// not launched (a one-chunk frame whose visibility nobody reads and whose image outside
/// the active tiles is the background: `frame_loop.rs`, `ImagePlan::shade_in_raster`). The
/// visibility's store and load, shade's launch per tile and its read of the frame
/// parameters, material and lights per tile go; the image is the same.
pub const SPEC_SHADE_IN_RASTER: u32 = 20;
/// Shade (or raster shading its tiles) reads a pixel's triangle once for a run of rows of the
/// tile column: while every lane's next pixel lies on the triangle it holds, the loaded
/// corners serve the next row (`shade_tile_column`). Worth it where triangles span many rows
/// (`frame_loop.rs`, `reuse_row_triangles`); on small triangles the check per row costs more
/// than the loads it saves.
pub const SPEC_REUSE_ROW_TRIANGLES: u32 = 21;
/// Raster's workgroups take their batches of active tiles from a counter
/// (`COUNTER_RASTER_NEXT_BATCH`) until their loop budget is half used, and bin_scan launches
/// only as many as that needs (`RASTER_SPARE_GROUPS` more): a CPU device's threads each run a
/// fixed share of a dispatch's workgroups, so one that finishes its share early would
/// otherwise wait for the other, and every workgroup launched costs its start even with
/// nothing to do. Off on a GPU, which wants many workgroups in flight. The same image.
pub const SPEC_GRAB_RASTER_BATCHES: u32 = 22;
/// Number of specialization constants.
pub const SPEC_COUNT: u32 = 23;

/// `uvec4`s of one material's entry in `BINDING_SURFACES`: diffuse texture (texel offset,
/// width, height, present), ambient texture (likewise), checker (present, size, world x and
/// z offsets as float bits), checker colour 0 and colour 1 (rgb as float bits).
pub const SURFACE_TEXELS_PER_MATERIAL: u32 = 5;

/// Every constant above, as handed to GLSL.
pub const GLSL_DEFINES: &[(&str, u32)] = &[
    ("TILE_SIZE", TILE_SIZE),
    ("DEPTH_LEVELS", DEPTH_LEVELS),
    ("LINEAR_GROUP_SIZE", LINEAR_GROUP_SIZE),
    ("SCAN_GROUP_SIZE", SCAN_GROUP_SIZE),
    ("TILE_COUNT_WORDS", TILE_COUNT_WORDS),
    ("TILE_OFFSET_WORDS", TILE_OFFSET_WORDS),
    ("RASTER_TILES_PER_GROUP", RASTER_TILES_PER_GROUP),
    ("DISPATCH_WORDS", DISPATCH_WORDS),
    ("ACTIVE_TILE_COUNT_WORD", ACTIVE_TILE_COUNT_WORD),
    ("SHADE_DISPATCH_WORD", SHADE_DISPATCH_WORD),
    ("ACTIVE_TILE_ROW_SHIFT", ACTIVE_TILE_ROW_SHIFT),
    ("CLIP_MAX_GROUPS", CLIP_MAX_GROUPS),
    ("CLIP_DISPATCH_WORD", CLIP_DISPATCH_WORD),
    ("SUBPIXEL_BITS", SUBPIXEL_BITS),
    ("GUARD_BAND", GUARD_BAND),
    ("MAX_UNIFORM_LIGHTS", MAX_UNIFORM_LIGHTS),
    ("COUNTER_PIECES", COUNTER_PIECES),
    ("COUNTER_LIST_ENTRIES", COUNTER_LIST_ENTRIES),
    ("COUNTER_CULLED_ZERO_AREA", COUNTER_CULLED_ZERO_AREA),
    ("COUNTER_CULLED_BACK", COUNTER_CULLED_BACK),
    ("COUNTER_CULLED_OFFSCREEN", COUNTER_CULLED_OFFSCREEN),
    ("COUNTER_CLIPPED", COUNTER_CLIPPED),
    ("COUNTER_TILES_TOUCHED", COUNTER_TILES_TOUCHED),
    ("COUNTER_PIXELS_COVERED", COUNTER_PIXELS_COVERED),
    ("COUNTER_CULLED_NO_SAMPLE", COUNTER_CULLED_NO_SAMPLE),
    ("COUNTER_RASTER_RECORDS", COUNTER_RASTER_RECORDS),
    ("COUNTER_PASSED_OVER", COUNTER_PASSED_OVER),
    ("COUNTER_RASTER_NEXT_BATCH", COUNTER_RASTER_NEXT_BATCH),
    ("COUNTER_SLOTS", COUNTER_SLOTS),
    ("RASTER_TILE_UNITS", RASTER_TILE_UNITS),
    ("RASTER_BATCH_BUDGET", RASTER_BATCH_BUDGET),
    ("RASTER_SPARE_GROUPS", RASTER_SPARE_GROUPS),
    ("FRAME_WRITE_BACKGROUND", FRAME_WRITE_BACKGROUND),
    ("FRAME_SHADE_ALL_TILES", FRAME_SHADE_ALL_TILES),
    ("SURFACE_TEXELS_PER_MATERIAL", SURFACE_TEXELS_PER_MATERIAL),
];

/// Binding numbers and specialization-constant ids, as handed to GLSL layout qualifiers.
pub const GLSL_LAYOUT_IDS: &[(&str, u32)] = &[
    ("BINDING_PARAMS", BINDING_PARAMS),
    ("BINDING_VERTICES_IN", BINDING_VERTICES_IN),
    ("BINDING_INSTANCES", BINDING_INSTANCES),
    ("BINDING_MATERIALS", BINDING_MATERIALS),
    ("BINDING_LIGHTS", BINDING_LIGHTS),
    ("BINDING_INDICES", BINDING_INDICES),
    ("BINDING_VERTEX_COLORS", BINDING_VERTEX_COLORS),
    ("BINDING_VERTICES_OUT", BINDING_VERTICES_OUT),
    ("BINDING_RECORDS", BINDING_RECORDS),
    ("BINDING_FLAT_COLORS", BINDING_FLAT_COLORS),
    ("BINDING_COUNTERS", BINDING_COUNTERS),
    ("BINDING_TILE_COUNTS", BINDING_TILE_COUNTS),
    ("BINDING_TILE_OFFSETS", BINDING_TILE_OFFSETS),
    ("BINDING_TILE_LISTS", BINDING_TILE_LISTS),
    ("BINDING_VISIBILITY", BINDING_VISIBILITY),
    ("BINDING_RGBA8", BINDING_RGBA8),
    ("BINDING_LINEAR", BINDING_LINEAR),
    ("BINDING_COVERAGE", BINDING_COVERAGE),
    ("BINDING_ACTIVE_TILES", BINDING_ACTIVE_TILES),
    ("BINDING_RASTER_DISPATCH", BINDING_RASTER_DISPATCH),
    ("BINDING_CLIP_LIST", BINDING_CLIP_LIST),
    ("BINDING_UVS", BINDING_UVS),
    ("BINDING_SURFACES", BINDING_SURFACES),
    ("BINDING_GEOMETRY", BINDING_GEOMETRY),
    ("TEXEL_VERTICES_OUT", TEXEL_VERTICES_OUT),
    ("TEXEL_RECORDS", TEXEL_RECORDS),
    ("TEXEL_INDICES", TEXEL_INDICES),
    ("TEXEL_TILE_LISTS", TEXEL_TILE_LISTS),
    ("TEXEL_VISIBILITY", TEXEL_VISIBILITY),
    ("TEXEL_VERTICES_IN", TEXEL_VERTICES_IN),
    ("TEXEL_MATERIALS", TEXEL_MATERIALS),
    ("TEXEL_INSTANCES", TEXEL_INSTANCES),
    ("TEXEL_FLAT_COLORS", TEXEL_FLAT_COLORS),
    ("TEXEL_VERTEX_COLORS", TEXEL_VERTEX_COLORS),
    ("TEXEL_POLYGONS", TEXEL_POLYGONS),
    ("TEXEL_ACTIVE_TILES", TEXEL_ACTIVE_TILES),
    ("TEXEL_TILE_COUNTS", TEXEL_TILE_COUNTS),
    ("TEXEL_TILE_OFFSETS", TEXEL_TILE_OFFSETS),
    ("TEXEL_RASTER_DISPATCH", TEXEL_RASTER_DISPATCH),
    ("TEXEL_RGBA8", TEXEL_RGBA8),
    ("TEXEL_UVS", TEXEL_UVS),
    ("TEXEL_SURFACE_TABLE", TEXEL_SURFACE_TABLE),
    ("TEXEL_TEXTURE_TEXELS", TEXEL_TEXTURE_TEXELS),
    ("SPEC_SHADING_MASK", SPEC_SHADING_MASK),
    ("SPEC_NUM_LIGHTS", SPEC_NUM_LIGHTS),
    ("SPEC_HAS_ATTENUATION", SPEC_HAS_ATTENUATION),
    ("SPEC_HAS_SPECULAR", SPEC_HAS_SPECULAR),
    ("SPEC_HAS_DEPTH_CUE", SPEC_HAS_DEPTH_CUE),
    ("SPEC_AFFINE", SPEC_AFFINE),
    ("SPEC_COUNT_COVERAGE", SPEC_COUNT_COVERAGE),
    ("SPEC_KEEP_LINEAR", SPEC_KEEP_LINEAR),
    ("SPEC_CULL_BACK", SPEC_CULL_BACK),
    ("SPEC_ONE_MATERIAL", SPEC_ONE_MATERIAL),
    ("SPEC_VERTEX_COLORS", SPEC_VERTEX_COLORS),
    ("SPEC_POLYGON_FLAT", SPEC_POLYGON_FLAT),
    ("SPEC_SCANLINE", SPEC_SCANLINE),
    ("SPEC_TEXTURED", SPEC_TEXTURED),
    ("SPEC_CHECKER", SPEC_CHECKER),
    ("SPEC_ORTHOGRAPHIC", SPEC_ORTHOGRAPHIC),
    ("SPEC_KEEP_GEOMETRY", SPEC_KEEP_GEOMETRY),
    ("SPEC_WINDOWED", SPEC_WINDOWED),
    ("SPEC_FLAT_COLOURS_ONLY", SPEC_FLAT_COLOURS_ONLY),
    ("SPEC_CHUNKED", SPEC_CHUNKED),
    ("SPEC_SHADE_IN_RASTER", SPEC_SHADE_IN_RASTER),
    ("SPEC_REUSE_ROW_TRIANGLES", SPEC_REUSE_ROW_TRIANGLES),
    ("SPEC_GRAB_RASTER_BATCHES", SPEC_GRAB_RASTER_BATCHES),
];
