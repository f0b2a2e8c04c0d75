#version 460
// Binning, step 3: one invocation per triangle record; writes the record index into the list
// of every tile it overlaps, at the tile's offset, which it advances (bin_scan set it to the
// list's start; raster reads end - count). Order within a list does not matter: raster keeps
// the minimum (depth, triangle id) key.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "binning.glsl"

layout(local_size_x = LINEAR_GROUP_SIZE) in;

void main() {
    uint r = linear_invocation_index();
    if (r >= record_count()) {
        return;
    }
    TriRecord rec = load_record(r);
    if (rec.bbox.x > rec.bbox.z) {
        return;
    }
    ivec4 tiles = tile_range(rec);
    uint tiles_x = params.tiles_x;             // read once (binning.glsl)
    uint list_capacity = params.list_capacity;
    for (int ty = tiles.y; ty <= tiles.w; ty++) {
        for (int tx = tiles.x; tx <= tiles.z; tx++) {
            if (tile_overlaps(rec, uint(tx), uint(ty))) {
                uint slot = atomicAdd(tile_offsets[uint(ty) * tiles_x + uint(tx)], 1u);
                if (slot < list_capacity) {
                    tile_lists[slot] = r;
                }
            }
        }
    }
}
