#version 460
// Binning, step 1: one invocation per triangle record; counts the records of each tile.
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
    for (int ty = tiles.y; ty <= tiles.w; ty++) {
        for (int tx = tiles.x; tx <= tiles.z; tx++) {
            if (tile_overlaps(rec, uint(tx), uint(ty))) {
                atomicAdd(tile_counts[uint(ty) * params.tiles_x + uint(tx)], 1u);
            }
        }
    }
}
