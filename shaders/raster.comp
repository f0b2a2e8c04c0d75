#version 460
// Raster: one workgroup per TILE_SIZE² tile, one invocation per pixel. Each pixel walks its
// tile's list, tests the three integer edge functions at its centre (top-left rule folded
// into C), interpolates depth, and keeps the smallest (depth, triangle id) key: nearest wins,
// the lower id wins a tie, whatever order the list is in. Result: the visibility buffer.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#include "common.glsl"

layout(local_size_x = TILE_SIZE, local_size_y = TILE_SIZE) in;

void main() {
    uint tile = gl_WorkGroupID.y * params.tiles_x + gl_WorkGroupID.x;
    uint px = gl_GlobalInvocationID.x;
    uint py = gl_GlobalInvocationID.y;
    bool in_image = px < params.width && py < params.height;

    uint offset = tile_offsets[tile];
    uint count = tile_counts[tile];
    count = (offset < params.list_capacity) ? min(count, params.list_capacity - offset) : 0u;

    const int64_t scale = int64_t(1u << SUBPIXEL_BITS);
    int64_t sample_x = int64_t(px) * scale + scale / 2;
    int64_t sample_y = int64_t(py) * scale + scale / 2;
    float centre_x = float(px) + 0.5;
    float centre_y = float(py) + 0.5;
    int ipx = int(px);
    int ipy = int(py);

    uint64_t best = EMPTY_KEY;
    uint front_hits = 0u;
    uint back_hits = 0u;
    for (uint k = 0u; k < count; k++) {
        uint r = tile_lists[offset + k];
        ivec4 bbox = records[r].bbox;
        if (ipx < bbox.x || ipx > bbox.z || ipy < bbox.y || ipy > bbox.w) {
            continue;
        }
        ivec4 a = records[r].edge_a;
        ivec4 b = records[r].edge_b;
        int64_t e0 = int64_t(a.x) * sample_x + int64_t(b.x) * sample_y + records[r].edge_c0;
        int64_t e1 = int64_t(a.y) * sample_x + int64_t(b.y) * sample_y + records[r].edge_c1;
        int64_t e2 = int64_t(a.z) * sample_x + int64_t(b.z) * sample_y + records[r].edge_c2;
        if (i64_negative(e0 | e1 | e2)) {
            continue;
        }
        vec4 plane = records[r].depth;
        float origin_y = records[r].depth_origin_y;
        float depth = plane.x + plane.y * (centre_x - plane.w) + plane.z * (centre_y - origin_y);
        depth = clamp(depth, 0.0, 1.0);
        uint depth_bits = floatBitsToUint(depth) & 0x7FFFFFFFu;
        uint64_t key = (uint64_t(depth_bits) << 32) | uint64_t(uint(a.w));
        best = min(best, key);
        if (COUNT_COVERAGE) {
            if ((uint(b.w) & RECORD_FRONT_FACING) != 0u) {
                front_hits++;
            } else {
                back_hits++;
            }
        }
    }
    uint covered = subgroupAdd((in_image && best != EMPTY_KEY) ? 1u : 0u);
    if (subgroupElect() && covered != 0u) {
        atomicAdd(counters[COUNTER_PIXELS_COVERED], covered);
    }
    if (!in_image) {
        return;
    }
    uint pixel = py * params.width + px;
    visibility[pixel] = best;
    if (COUNT_COVERAGE) {
        coverage[pixel] = uvec2(front_hits, back_hits);
    }
}
