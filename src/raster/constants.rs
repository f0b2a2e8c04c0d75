// Constants shared by the host and the GLSL kernels. This file is also `include!`d by
// build.rs, which hands every entry of `GLSL_DEFINES` to glslang as a `#define`, so each
// value is written exactly once.

/// Edge of a square screen tile in pixels; one raster workgroup owns one tile.
pub const TILE_SIZE: u32 = 8;
/// Invocations per workgroup of the one-dimensional kernels (vertex, setup, binning).
pub const LINEAR_GROUP_SIZE: u32 = 64;
/// Workgroups of the clipping kernel, which stride over the list of triangles to clip.
pub const CLIP_GROUPS: u32 = 32;
/// Invocations of the single prefix-sum workgroup.
pub const SCAN_GROUP_SIZE: u32 = 1024;
/// Subpixel bits of the snapped vertex positions (lavapipe's `subPixelPrecisionBits`).
pub const SUBPIXEL_BITS: u32 = 8;
/// Guard band: clip-space `|x|, |y| <= GUARD_BAND * w` needs no clipping.
pub const GUARD_BAND: u32 = 4;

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
pub const COUNTER_SLOTS: u32 = 9;

/// Bits of `GpuFrameParams::frame_flags`.
/// Shade writes the background colour at uncovered pixels of the tiles it visits.
pub const FRAME_WRITE_BACKGROUND: u32 = 1;
/// Shade visits every tile of the image (chunked frames, whose active-tile list is the
/// last chunk's, and frames that keep the float image); otherwise only the tiles of the
/// active list bin_scan wrote, and the host fills the rest of the image with the background.
pub const FRAME_SHADE_ALL_TILES: u32 = 2;
/// Raster starts from the nearest triangle an earlier chunk left in the visibility buffer
/// (otherwise from the empty key, and the buffer need not be cleared).
pub const FRAME_MERGE_VISIBILITY: u32 = 4;

/// Every constant above, as handed to GLSL.
pub const GLSL_DEFINES: &[(&str, u32)] = &[
    ("TILE_SIZE", TILE_SIZE),
    ("LINEAR_GROUP_SIZE", LINEAR_GROUP_SIZE),
    ("SCAN_GROUP_SIZE", SCAN_GROUP_SIZE),
    ("CLIP_GROUPS", CLIP_GROUPS),
    ("SUBPIXEL_BITS", SUBPIXEL_BITS),
    ("GUARD_BAND", GUARD_BAND),
    ("COUNTER_PIECES", COUNTER_PIECES),
    ("COUNTER_LIST_ENTRIES", COUNTER_LIST_ENTRIES),
    ("COUNTER_CULLED_ZERO_AREA", COUNTER_CULLED_ZERO_AREA),
    ("COUNTER_CULLED_BACK", COUNTER_CULLED_BACK),
    ("COUNTER_CULLED_OFFSCREEN", COUNTER_CULLED_OFFSCREEN),
    ("COUNTER_CLIPPED", COUNTER_CLIPPED),
    ("COUNTER_TILES_TOUCHED", COUNTER_TILES_TOUCHED),
    ("COUNTER_PIXELS_COVERED", COUNTER_PIXELS_COVERED),
    ("COUNTER_CULLED_NO_SAMPLE", COUNTER_CULLED_NO_SAMPLE),
    ("COUNTER_SLOTS", COUNTER_SLOTS),
    ("FRAME_WRITE_BACKGROUND", FRAME_WRITE_BACKGROUND),
    ("FRAME_SHADE_ALL_TILES", FRAME_SHADE_ALL_TILES),
    ("FRAME_MERGE_VISIBILITY", FRAME_MERGE_VISIBILITY),
];
