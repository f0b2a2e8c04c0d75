// Shared declarations of every compute kernel: the std430 structs mirrored in
// src/raster/layout.rs, the descriptor bindings (the scene inputs from
// common/scene_inputs.glsl), the specialization constants, and small helpers.
// Constants written in upper case without a definition here (TILE_SIZE, COUNTER_*, ...)
// come from src/raster/constants.rs through build.rs.

#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : enable

#include "types.glsl"

const uint RECORD_FRONT_FACING = 1u;
const uint64_t EMPTY_KEY = 0xFFFFFFFFFFFFFFFFul;

struct VertexOut {
    vec4 clip;
    vec4 world_rel;          // xyz: camera-relative world position, w: view depth
    vec4 normal_world;       // xyz: unit normal, w: material index (as float bits)
    vec4 gouraud;            // lit colour at the vertex (Gouraud only)
};

// Edge e covers sample P (subpixel units) when edge_a[e] * P.x + edge_b[e] * P.y + edge_c_e >= 0.
struct TriRecord {
    ivec4 edge_a;            // A of the three edges, w: original triangle id
    ivec4 edge_b;            // B of the three edges, w: flags
    vec4 depth;              // z at vertex 0, dz/dx, dz/dy (per pixel), x of vertex 0 (pixels)
    ivec4 bbox;              // min x, min y, max x, max y (pixels, inclusive)
    int64_t edge_c0;         // C of the three edges (the top-left rule's bias folded in)
    int64_t edge_c1;
    int64_t edge_c2;
    float depth_origin_y;    // y of vertex 0 (pixels)
    uint pad;
};

int64_t edge_c(TriRecord rec, int e) {
    return e == 0 ? rec.edge_c0 : (e == 1 ? rec.edge_c1 : rec.edge_c2);
}

#include "scene_inputs.glsl"
layout(std430, binding = BINDING_VERTICES_OUT) buffer VertexOutBuf { VertexOut vertices_out[]; };
layout(std430, binding = BINDING_RECORDS) buffer RecordBuf { TriRecord records[]; };
layout(std430, binding = BINDING_FLAT_COLORS) buffer FlatColorBuf { vec4 flat_colors[]; };
layout(std430, binding = BINDING_COUNTERS) buffer CounterBuf { uint counters[]; };
layout(std430, binding = BINDING_TILE_COUNTS) buffer TileCountBuf { uint tile_counts[]; };
layout(std430, binding = BINDING_TILE_OFFSETS) buffer TileOffsetBuf { uint tile_offsets[]; };
layout(std430, binding = BINDING_TILE_CURSORS) buffer TileCursorBuf { uint tile_cursors[]; };
layout(std430, binding = BINDING_TILE_LISTS) buffer TileListBuf { uint tile_lists[]; };
layout(std430, binding = BINDING_VISIBILITY) buffer VisibilityBuf { uint64_t visibility[]; };
layout(std430, binding = BINDING_RGBA8) buffer Rgba8Buf { uint rgba8[]; };
layout(std430, binding = BINDING_LINEAR) buffer LinearBuf { vec4 linear_rgb[]; };
layout(std430, binding = BINDING_COVERAGE) buffer CoverageBuf { uvec2 coverage[]; };
// Tiles with a non-empty list, in tile order, written by bin_scan; raster runs one
// workgroup per entry (an indirect dispatch), so empty tiles cost nothing.
layout(std430, binding = BINDING_ACTIVE_TILES) buffer ActiveTileBuf { uint active_tiles[]; };
// vkCmdDispatchIndirect arguments of the raster pass (x, y, z) and the active tile count.
layout(std430, binding = BINDING_RASTER_DISPATCH) buffer RasterDispatchBuf { uint raster_dispatch[4]; };

// Sign tests of 64-bit integers through their high and low words. (Mesa 22.3's lavapipe
// mis-handles a 64-bit comparison whose result selects 32-bit values, so kernels never
// compare 64-bit integers directly.)
bool i64_negative(int64_t v) { return unpackInt2x32(v).y < 0; }
bool i64_zero(int64_t v) { ivec2 words = unpackInt2x32(v); return (words.x | words.y) == 0; }

// Index of this invocation in a one-dimensional launch that may be split over x and y.
uint linear_invocation_index() {
    return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * LINEAR_GROUP_SIZE
        + gl_LocalInvocationIndex;
}

// Number of triangle records the binning passes look at: originals plus clipped pieces.
uint record_count() {
    return params.num_triangles + min(counters[COUNTER_PIECES], params.piece_capacity);
}
