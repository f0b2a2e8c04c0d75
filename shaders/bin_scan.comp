#version 460
// Binning, step 2: one workgroup; exclusive prefix sum of the tile counts into tile offsets
// (and the scatter cursors), total list length into the counters, tiles touched.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(local_size_x = SCAN_GROUP_SIZE) in;

shared uint partial[SCAN_GROUP_SIZE];

void main() {
    uint lid = gl_LocalInvocationIndex;
    uint tile_total = params.tiles_x * params.tiles_y;
    uint per_thread = (tile_total + SCAN_GROUP_SIZE - 1u) / SCAN_GROUP_SIZE;
    uint begin = min(lid * per_thread, tile_total);
    uint end = min(begin + per_thread, tile_total);
    uint sum = 0u;
    uint touched = 0u;
    for (uint t = begin; t < end; t++) {
        uint c = tile_counts[t];
        sum += c;
        touched += (c != 0u) ? 1u : 0u;
    }
    partial[lid] = sum;
    if (touched != 0u) {
        atomicAdd(counters[COUNTER_TILES_TOUCHED], touched);
    }
    barrier();
    if (lid == 0u) {
        uint running = 0u;
        for (uint i = 0u; i < SCAN_GROUP_SIZE; i++) {
            uint s = partial[i];
            partial[i] = running;
            running += s;
        }
        counters[COUNTER_LIST_ENTRIES] = running;
    }
    barrier();
    uint running = partial[lid];
    for (uint t = begin; t < end; t++) {
        tile_offsets[t] = running;
        tile_cursors[t] = running;
        running += tile_counts[t];
    }
}
