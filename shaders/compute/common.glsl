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

// The four parts of a tile's list, in list order, each a word of the tile's counts
// (TILE_COUNT_WORDS) and the same word of its offsets (TILE_OFFSET_WORDS): where the part
// starts — for a small part, where its records go at their ranks; for a large part, the
// cursor bin_scatter advances. binning.glsl, bin_record.
const uint TILE_PART_SMALL_FRONT = 0u;
const uint TILE_PART_LARGE_FRONT = 1u;
const uint TILE_PART_SMALL_BACK = 2u;
const uint TILE_PART_LARGE_BACK = 3u;

// Entries in a tile's list: the sum of its parts' counts.
uint list_length(uvec4 part_counts) {
    return part_counts.x + part_counts.y + part_counts.z + part_counts.w;
}
// A record's bin entry (TriRecord.bin): x holds the first tile of its tile range (low
// BIN_OVERLAP_SHIFT bits: a frame has at most 2^23 pixels, so fewer than 2^22 tiles), which of
// a small record's 2×2 tiles it overlaps (4 bits), BIN_FRONT, BIN_LARGE and its depth level
// (depth_level, 4 bits); y, z, w a small record's rank in each of those tiles, 24 bits each
// (a chunk has fewer than 2^24 records: src/raster/frame_loop.rs, MAX_CHUNK_TRIANGLES).
const uint BIN_OVERLAP_SHIFT = 22u;
const uint BIN_TILE_MASK = (1u << BIN_OVERLAP_SHIFT) - 1u;
const uint BIN_FRONT = 1u << 26u;
const uint BIN_LARGE = 1u << 27u;
const uint BIN_LEVEL_SHIFT = 28u;
const uint BIN_RANK_MASK = 0xFFFFFFu;

// A tile-list entry: the record's index (below 2^24) and its depth level above it, so that
// raster can tell a batch of records that lie behind everything its tile keeps without
// reading them.
const uint LIST_RECORD_MASK = 0xFFFFFFu;
const uint LIST_LEVEL_SHIFT = 24u;

// Depth levels: the frame's depth window (`window` = clip_range.zw: its lowest depth and
// levels per unit depth, from the scene's bounds, src/raster/depth_window.rs) cut into
// DEPTH_LEVELS levels, level floor((z - low) * scale) clamped. Any window will do: the level
// is a non-decreasing function of z, so a record whose level exceeds the level of the
// farthest depth a tile keeps lies behind it (raster.comp); the window only decides how often
// that is seen.
uint depth_level(float z, vec2 window) {
    float level = floor((z - window.x) * window.y);
    // (A NaN is level 0: such a record is never skipped.)
    return (level >= 0.0) ? uint(min(level, float(DEPTH_LEVELS - 1u))) : 0u;
}

// Edge e covers sample P (subpixel units) when edge_a[e] * P.x + edge_b[e] * P.y + edge_c_e >= 0.
struct TriRecord {
    ivec4 edge_a;            // A of the three edges, w: original triangle id
    ivec4 edge_b;            // B of the three edges, w: flags
    ivec2 origin;            // vertex 0, snapped (subpixel units): the depth plane's origin
    vec3 depth;              // z at vertex 0, dz/dx, dz/dy (per pixel)
    ivec4 bbox;              // min x, min y, max x, max y (pixels, inclusive)
    int64_t edge_c0;         // C of the three edges (the top-left rule's bias folded in), which
    int64_t edge_c1;         // the buffer does not hold: load_record rebuilds them from the
    int64_t edge_c2;         // stored vertices and the edges' A and B (edge_value)
    uint depth_level;        // in registers only: depth_level of a bound below its depths (set_up)
    uvec4 bin;               // where bin_scatter lists the record (bin_record, binning.glsl)
};
// In the record buffer a record is three uvec4 (48 bytes: RECORD_TEXELS of record_texels): the
// three snapped vertices, the id, the depth plane, and the box in 16-bit halves with the
// front-facing flag in the top bit (store_record). An edge's A and B are the differences of
// its vertices, the same integers setup computed, so load_record rebuilds them. The bin
// entries follow all records' geometry, one uvec4 each: bin_scatter reads them alone, 16 bytes
// a record in a row, where a bin entry inside each record would be a line of its own.
const uint RECORD_TEXELS = 3u;
// The front-facing flag's bit in the record's last word, above the box's last coordinate
// (below 2^14: images up to 16384 pixels a side).
const uint RECORD_FRONT_BIT = 31u;

int64_t edge_c(TriRecord rec, int e) {
    return e == 0 ? rec.edge_c0 : (e == 1 ? rec.edge_c1 : rec.edge_c2);
}

// Whether the edge with coefficients (a, b) = (-dy, dx) is a top or a left edge (RULES §4):
// pixel centres on it are covered.
bool top_left_edge(int a, int b) {
    return a > 0 || (a == 0 && b > 0);
}

// Snapped vertex i (0..2) of the record: edge e runs from vertex e to vertex e + 1, so each
// vertex is the one before plus that edge's (dx, dy) = (B, -A).
ivec2 record_vertex(TriRecord rec, int i) {
    ivec2 v = rec.origin;
    if (i >= 1) {
        v += ivec2(rec.edge_b.x, -rec.edge_a.x);
    }
    if (i >= 2) {
        v += ivec2(rec.edge_b.y, -rec.edge_a.y);
    }
    return v;
}

// Edge (a, b) from vertex v, at subpixel point (x, y): a (x - v.x) + b (y - v.y), less one
// unless the edge is top or left. Setup's C is this at (0, 0); the differences fit in 32 bits
// (points and vertices lie within the guard band), the products are widening multiplies.
int64_t edge_value(int a, int b, ivec2 v, int x, int y) {
    return int64_t(a) * int64_t(x - v.x) + int64_t(b) * int64_t(y - v.y) - int64_t(top_left_edge(a, b) ? 0 : 1);
}

// Read-only views of storage buffers (declared below) as uniform texel buffers (src/gpu/texel.rs): the
// per-item inputs that lanes read at addresses of their own are fetched through these.
// (On llvmpipe a storage-buffer load with a per-lane address is a loop over the lanes with a
// bounds-checked branch per component; a texel fetch gathers without branches.)
layout(binding = TEXEL_VERTICES_OUT) uniform samplerBuffer vertex_out_texels;    // 4 texels a vertex
layout(binding = TEXEL_RECORDS) uniform usamplerBuffer record_texels;       // RECORD_TEXELS a record, then the bin entries
layout(binding = TEXEL_INDICES) uniform usamplerBuffer index_texels;   // a triangle's three indices a texel
layout(binding = TEXEL_TILE_LISTS) uniform usamplerBuffer tile_list_texels;
layout(binding = TEXEL_VISIBILITY) uniform usamplerBuffer visibility_texels;   // (id, depth bits)
layout(binding = TEXEL_VERTICES_IN) uniform usamplerBuffer vertex_in_texels;    // 2 texels a vertex
layout(binding = TEXEL_MATERIALS) uniform samplerBuffer material_texels;      // 3 texels a material
layout(binding = TEXEL_INSTANCES) uniform samplerBuffer instance_texels;      // 9 texels an instance
layout(binding = TEXEL_FLAT_COLORS) uniform samplerBuffer flat_colour_texels;
layout(binding = TEXEL_VERTEX_COLORS) uniform samplerBuffer vertex_colour_texels;   // 1 texel a vertex
layout(binding = TEXEL_POLYGONS) uniform usamplerBuffer polygon_texels;   // see load_polygon
// Binning results read once per workgroup (constants.rs, TEXEL_ACTIVE_TILES).
layout(binding = TEXEL_ACTIVE_TILES) uniform usamplerBuffer active_tile_texels;
layout(binding = TEXEL_TILE_COUNTS) uniform usamplerBuffer tile_count_texels;
layout(binding = TEXEL_TILE_OFFSETS) uniform usamplerBuffer tile_offset_texels;
layout(binding = TEXEL_RASTER_DISPATCH) uniform usamplerBuffer raster_dispatch_texels;
layout(binding = TEXEL_RGBA8) uniform usamplerBuffer rgba8_texels;

// Entry `group` of bin_scan's active-tile list as the tile's column and row, or false past
// the list (a dispatch split over y has a last row longer than the list; raster's workgroups
// walk RASTER_TILES_PER_GROUP entries each, shade's one).
bool active_tile_of_group(uint group, out uvec2 tile_xy) {
    uint packed = texelFetch(active_tile_texels, int(group)).x;
    tile_xy = uvec2(packed & ((1u << ACTIVE_TILE_ROW_SHIFT) - 1u), packed >> ACTIVE_TILE_ROW_SHIFT);
    return group < texelFetch(raster_dispatch_texels, int(ACTIVE_TILE_COUNT_WORD)).x;
}

// Polygons of more than three corners (docs/RULES.md §7, §8): some flat mesh has them (setup
// lights each once), some Gouraud / Phong mesh in scanline mode has them (shade).
layout(constant_id = SPEC_POLYGON_FLAT) const bool POLYGON_FLAT = false;
layout(constant_id = SPEC_SCANLINE) const bool SCANLINE = false;

layout(binding = TEXEL_UVS) uniform samplerBuffer uv_texels;                     // (u, v) a vertex
layout(binding = TEXEL_SURFACE_TABLE) uniform usamplerBuffer surface_table_texels;   // SURFACE_TEXELS_PER_MATERIAL a material
layout(binding = TEXEL_TEXTURE_TEXELS) uniform usamplerBuffer texture_texels;     // RGBA8 texels

VertexOut load_vertex_out(uint i) {
    int t = int(4u * i);
    VertexOut v;
    v.clip = texelFetch(vertex_out_texels, t);
    v.world_rel = texelFetch(vertex_out_texels, t + 1);
    v.normal_world = texelFetch(vertex_out_texels, t + 2);
    v.gouraud = texelFetch(vertex_out_texels, t + 3);
    return v;
}

vec4 load_clip(uint i) {
    return texelFetch(vertex_out_texels, int(4u * i));
}

// The record's geometry: all but its bin entry (load_bin_entry).
TriRecord load_record(uint r) {
    int t = int(RECORD_TEXELS * r);
    TriRecord rec;
    ivec4 v01 = ivec4(texelFetch(record_texels, t));
    uvec4 v2_id_z = texelFetch(record_texels, t + 1);
    uvec4 rest = texelFetch(record_texels, t + 2);
    ivec2 v0 = v01.xy;
    ivec2 v1 = v01.zw;
    ivec2 v2 = ivec2(v2_id_z.xy);
    // Edge e from vertex e to vertex e + 1: (A, B) = (-dy, dx), as setup set them up.
    rec.edge_a = ivec4(v0.y - v1.y, v1.y - v2.y, v2.y - v0.y, int(v2_id_z.z));
    rec.edge_b = ivec4(v1.x - v0.x, v2.x - v1.x, v0.x - v2.x, int(rest.w >> RECORD_FRONT_BIT));
    rec.origin = v0;
    rec.depth = vec3(uintBitsToFloat(v2_id_z.w), uintBitsToFloat(rest.xy));
    uint box_y1 = rest.w & ~(1u << RECORD_FRONT_BIT);
    rec.bbox = ivec4(rest.z & 0xFFFFu, box_y1 & 0xFFFFu, rest.z >> 16u, box_y1 >> 16u);
    rec.edge_c0 = edge_value(rec.edge_a.x, rec.edge_b.x, v0, 0, 0);
    rec.edge_c1 = edge_value(rec.edge_a.y, rec.edge_b.y, v1, 0, 0);
    rec.edge_c2 = edge_value(rec.edge_a.z, rec.edge_b.z, v2, 0, 0);
    rec.bin = uvec4(0u);
    return rec;
}

// The triangle's corners: one 16-byte texel (the host pads each triple with a word), which
// llvmpipe fetches as a row of vector loads; three one-word fetches were three gathers, slow
// on some CPUs (AMD's Zen 3).
uvec3 load_triangle(uint tri) {
    return texelFetch(index_texels, int(tri)).xyz;
}

VertexIn load_vertex_in(uint i) {
    uvec4 a = texelFetch(vertex_in_texels, int(2u * i));
    uvec4 b = texelFetch(vertex_in_texels, int(2u * i + 1u));
    VertexIn v;
    v.position_object = uintBitsToFloat(a.xyz);
    v.instance = a.w;
    v.normal_object = uintBitsToFloat(b.xyz);
    v.material = b.w;
    return v;
}

uint instance_of_vertex(uint i) {
    return texelFetch(vertex_in_texels, int(2u * i)).w;
}

Material load_material(uint m) {
    int t = int(3u * m);
    Material mat;
    mat.ambient = texelFetch(material_texels, t);
    mat.diffuse = texelFetch(material_texels, t + 1);
    mat.specular = texelFetch(material_texels, t + 2);
    return mat;
}

Instance load_instance(uint i) {
    int t = int(9u * i);
    Instance inst;
    inst.object_to_world_rel = mat4(texelFetch(instance_texels, t), texelFetch(instance_texels, t + 1),
        texelFetch(instance_texels, t + 2), texelFetch(instance_texels, t + 3));
    inst.normal_to_world = mat4(texelFetch(instance_texels, t + 4), texelFetch(instance_texels, t + 5),
        texelFetch(instance_texels, t + 6), texelFetch(instance_texels, t + 7));
    inst.info = floatBitsToUint(texelFetch(instance_texels, t + 8));
    return inst;
}

#define LOAD_MATERIAL(i) load_material(i)
#define LOAD_VERTEX_IN(i) load_vertex_in(i)
#define LOAD_INSTANCE(i) load_instance(i)
#define LOAD_VERTEX_COLOR(i) texelFetch(vertex_colour_texels, int(i)).xyz

// The uniform block carries the first material and lights (scene_inputs.glsl).
#define SCENE_UNIFORM_TAIL 1
#define SCENE_FIRST_MATERIAL uniform_first_material
#define SCENE_LIGHT(i) ((NUM_LIGHTS <= MAX_UNIFORM_LIGHTS) ? uniform_lights[i] : lights[i])
#include "scene_inputs.glsl"
layout(std430, binding = BINDING_VERTICES_OUT) buffer VertexOutBuf { VertexOut vertices_out[]; };
// The records as uvec4s: RECORD_TEXELS of geometry a record, then the bin entries (store_record).
layout(std430, binding = BINDING_RECORDS) buffer RecordBuf { uvec4 record_words[]; };

// The first uvec4 of the bin entries in the record buffer: after the geometry of the
// chunk's records (its triangles and its pieces' capacity; the buffer holds at least as many
// records, src/raster/layout.rs, TRI_RECORD_SIZE).
uint bin_entries_start() {
    return RECORD_TEXELS * (params.num_triangles + params.piece_capacity);
}

// The record's bin entry, what bin_scatter reads of a small record (binning.glsl).
uvec4 load_bin_entry(uint r) {
    return texelFetch(record_texels, int(bin_entries_start() + r));
}

// Writes `rec` as record r (load_record and load_bin_entry read it back): its bin entry always,
// its geometry only when `kept` (nothing reads the geometry of a record that covers nothing: no
// tile lists it and bin_scatter loads only large ones, so setup leaves it out for the triangles
// it culls, and llvmpipe's store loop skips their lanes). The box's coordinates are pixels of
// the image, below 2^14 (images up to 16384 pixels a side), so each fits a 16-bit half and the
// last half's top bit is free for the front-facing flag.
void store_record(uint r, TriRecord rec, bool kept) {
    record_words[bin_entries_start() + r] = rec.bin;
    if (!kept) {
        return;
    }
    uint w = RECORD_TEXELS * r;
    uvec2 v1 = uvec2(record_vertex(rec, 1));
    uvec2 v2 = uvec2(record_vertex(rec, 2));
    record_words[w] = uvec4(uvec2(rec.origin), v1);
    record_words[w + 1u] = uvec4(v2, uint(rec.edge_a.w), floatBitsToUint(rec.depth.x));
    uvec4 box = uvec4(rec.bbox);
    uint front = uint(rec.edge_b.w) & RECORD_FRONT_FACING;
    record_words[w + 2u] = uvec4(floatBitsToUint(rec.depth.yz), box.x | (box.z << 16u),
        box.y | (box.w << 16u) | (front << RECORD_FRONT_BIT));
}
layout(std430, binding = BINDING_FLAT_COLORS) buffer FlatColorBuf { vec4 flat_colors[]; };
layout(std430, binding = BINDING_COUNTERS) buffer CounterBuf { uint counters[]; };
layout(std430, binding = BINDING_TILE_COUNTS) buffer TileCountBuf { uint tile_counts[]; };   // TILE_COUNT_WORDS a tile
// Where each of a tile's TILE_OFFSET_WORDS list parts starts, one uvec4 a tile (bin_scan writes a
// tile's four with one store: llvmpipe stores lane by lane, one step per store a lane).
layout(std430, binding = BINDING_TILE_OFFSETS) buffer TileOffsetBuf { uvec4 tile_offsets[]; };
layout(std430, binding = BINDING_TILE_LISTS) buffer TileListBuf { uint tile_lists[]; };
layout(std430, binding = BINDING_VISIBILITY) buffer VisibilityBuf { uint64_t visibility[]; };
layout(std430, binding = BINDING_RGBA8) buffer Rgba8Buf { uint rgba8[]; };
layout(std430, binding = BINDING_LINEAR) buffer LinearBuf { vec4 linear_rgb[]; };
layout(std430, binding = BINDING_COVERAGE) buffer CoverageBuf { uvec2 coverage[]; };
layout(std430, binding = BINDING_GEOMETRY) buffer GeometryBuf { vec4 geometry_out[]; };   // normal, view depth
// Tiles with a non-empty list, in tile order, as column | row << ACTIVE_TILE_ROW_SHIFT, written by bin_scan;
// raster runs one workgroup per entry (an indirect dispatch), so empty tiles cost nothing.
layout(std430, binding = BINDING_ACTIVE_TILES) buffer ActiveTileBuf { uint active_tiles[]; };
// vkCmdDispatchIndirect arguments of the raster pass (x, y, z), the active tile count, then
// those of shade (src/raster/constants.rs, DISPATCH_WORDS).
layout(std430, binding = BINDING_RASTER_DISPATCH) buffer RasterDispatchBuf { uint raster_dispatch[DISPATCH_WORDS]; };
// Triangles setup found crossing a clip plane, for setup_clip (COUNTER_CLIPPED of them).
layout(std430, binding = BINDING_CLIP_LIST) buffer ClipListBuf { uint clip_list[]; };


uint shading_model_of_instance(uint i) {
    return floatBitsToUint(texelFetch(instance_texels, int(9u * i + 8u)).x);
}

// Sign tests of 64-bit integers through their high and low words. (Mesa 22.3's lavapipe
// mis-handles a 64-bit comparison whose result selects 32-bit values, so kernels never
// compare 64-bit integers directly.)
bool i64_negative(int64_t v) { return unpackInt2x32(v).y < 0; }

// Index of this workgroup in a dispatch split over x and y.
uint linear_workgroup_index() {
    return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
}

// Index of this invocation in a one-dimensional launch of LINEAR_GROUP_SIZE items per
// workgroup (a kernel whose invocations walk several items each gets its first item).
uint linear_invocation_index() {
    return linear_workgroup_index() * LINEAR_GROUP_SIZE + gl_LocalInvocationIndex;
}

// Like linear_invocation_index, but dealing blocks of RECORD_BLOCK consecutive items to the
// workgroups in turn: block b to workgroup b mod G (of the G launched), as its row b / G. A
// launch sized for more items than a frame has (bin_scatter's: the triangles plus the clip
// pieces' capacity) is filled from its first workgroups otherwise, and lavapipe gives each of
// its threads a contiguous share of a dispatch's workgroups: on a small scene every record
// fell in the first thread's share. A bijection of the launch's invocations either way
// (LINEAR_GROUP_SIZE, 64, is a multiple of RECORD_BLOCK).
const uint RECORD_BLOCK = 8u;
uint dealt_invocation_index() {
    uint groups = gl_NumWorkGroups.x * gl_NumWorkGroups.y;
    uint block = (gl_LocalInvocationIndex / RECORD_BLOCK) * groups + linear_workgroup_index();
    return block * RECORD_BLOCK + gl_LocalInvocationIndex % RECORD_BLOCK;
}

// Number of triangle records the binning passes look at: originals plus clipped pieces.
uint record_count() {
    return params.num_triangles + min(counters[COUNTER_PIECES], params.piece_capacity);
}

// The polygon of chunk triangle `tri`: (first corner's texel, corner count); count 0 when
// the triangle is no part of such a polygon. Corner k is the vertex
// texelFetch(polygon_texels, first + k).x.
uvec2 load_polygon(uint tri) {
    uint first = texelFetch(polygon_texels, int(2u * tri)).x;
    uint count = texelFetch(polygon_texels, int(2u * tri + 1u)).x;
    return uvec2(2u * params.num_triangles + first, count);
}

uint polygon_corner(uvec2 polygon, uint k) {
    return texelFetch(polygon_texels, int(polygon.x + k)).x;
}
