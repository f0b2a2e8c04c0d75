#version 460
// Binning, step 2: one workgroup; exclusive prefix sum of the tile counts into the starts of
// the non-empty tiles' lists, with the start of each of a list's four parts (small and large
// front-facing records, small and large back-facing ones: common.glsl), total list length
// into the counters; the list of non-empty tiles, in tile order, and the indirect-dispatch
// arguments of raster and shade. (Only listed tiles' words are written: nothing reads an
// empty tile's.)
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#include "common.glsl"
#include "raster_batches.glsl"

layout(local_size_x = SCAN_GROUP_SIZE) in;

shared uint partial[SCAN_GROUP_SIZE];
shared uint partial_active[SCAN_GROUP_SIZE];

// The most workgroups a dispatch may have along x on every device.
const uint MAX_GROUPS_X = 65535u;

// Indirect-dispatch arguments at word `at` for `groups` workgroups, split over y past the x
// limit (raster and shade skip the last row's workgroups beyond the list).
void write_dispatch(uint at, uint groups) {
    uint groups_x = min(groups, MAX_GROUPS_X);
    raster_dispatch[at] = groups_x;
    raster_dispatch[at + 1u] = (groups_x == 0u) ? 1u : (groups + groups_x - 1u) / groups_x;
    raster_dispatch[at + 2u] = 1u;
}

void main() {
    uint lid = gl_LocalInvocationIndex;
    uint tiles_x = params.tiles_x;   // read once: a uniform-block read is a gather on llvmpipe
    uint tile_total = tiles_x * params.tiles_y;
    uint per_thread = (tile_total + SCAN_GROUP_SIZE - 1u) / SCAN_GROUP_SIZE;
    uint begin = min(lid * per_thread, tile_total);
    uint end = min(begin + per_thread, tile_total);
    uint sum = 0u;
    uint touched = 0u;
    for (uint t = begin; t < end; t++) {
        uint c = list_length(texelFetch(tile_count_texels, int(t)));
        sum += c;
        touched += (c != 0u) ? 1u : 0u;
    }
    partial[lid] = sum;
    partial_active[lid] = touched;
    barrier();
    if (lid == 0u) {
        uint running = 0u;
        uint running_active = 0u;
        for (uint i = 0u; i < SCAN_GROUP_SIZE; i++) {
            uint s = partial[i];
            partial[i] = running;
            running += s;
            uint a = partial_active[i];
            partial_active[i] = running_active;
            running_active += a;
        }
        counters[COUNTER_LIST_ENTRIES] = running;
        counters[COUNTER_TILES_TOUCHED] = running_active;
        counters[COUNTER_RASTER_NEXT_BATCH] = 0u;   // raster's workgroups take batches from 0
        uint raster_groups = raster_tile_batches(running_active);
        if (raster_grabs_batches()) {
            // Each workgroup but the last takes more than RASTER_BATCH_BUDGET units (an entry
            // one, a tile RASTER_TILE_UNITS), so these finish the list.
            uint raster_units = running + running_active * RASTER_TILE_UNITS;
            raster_groups = min(raster_groups, raster_units / RASTER_BATCH_BUDGET + RASTER_SPARE_GROUPS);
        }
        write_dispatch(0u, raster_groups);
        write_dispatch(SHADE_DISPATCH_WORD, running_active);
        raster_dispatch[ACTIVE_TILE_COUNT_WORD] = running_active;
        raster_dispatch[SHADE_DISPATCH_WORD + 3u] = 0u;
    }
    barrier();
    uint running = partial[lid];
    uint active_slot = partial_active[lid];
    // The active list holds tile coordinates (src/raster/constants.rs, ACTIVE_TILE_ROW_SHIFT).
    uint tile_x = begin % tiles_x;
    uint tile_y = begin / tiles_x;
    for (uint t = begin; t < end; t++) {
        uvec4 parts = texelFetch(tile_count_texels, int(t));
        uint c = list_length(parts);
        if (c != 0u) {
            // Only listed tiles are read: where each part of the list starts (the large
            // parts' words are bin_scatter's cursors).
            uint front_large = running + parts.x;
            uint back_small = front_large + parts.y;
            tile_offsets[t] = uvec4(running, front_large, back_small, back_small + parts.z);
            active_tiles[active_slot++] = tile_x | (tile_y << ACTIVE_TILE_ROW_SHIFT);
        }
        running += c;
        tile_x++;
        if (tile_x == tiles_x) {
            tile_x = 0u;
            tile_y++;
        }
    }
}
