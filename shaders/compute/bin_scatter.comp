#version 460
// Binning, step 3: one invocation per triangle record; writes the record index into the list
// of every tile it overlaps: a front-facing record at the tile's front cursor, which it
// advances from the list's start, a back-facing one below the back cursor, which it moves
// down from the list's end (bin_scan set both; raster reads the list from its start). The
// result does not depend on the order within a list (raster keeps the minimum (depth,
// triangle id) key), but raster is faster with the front faces first: it skips the records
// that lie behind everything it has kept, and those are mostly back faces.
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
    // Front-facing records fill the list from its start, back-facing ones from its end.
    bool front = (uint(rec.edge_b.w) & RECORD_FRONT_FACING) != 0u;
    uint cursor_word = front ? 0u : 1u;
    uint step = front ? 1u : 0xFFFFFFFFu;
    for (int ty = tiles.y; ty <= tiles.w; ty++) {
        for (int tx = tiles.x; tx <= tiles.z; tx++) {
            if (tile_overlaps(rec, uint(tx), uint(ty))) {
                uint tile = uint(ty) * tiles_x + uint(tx);
                uint cursor = atomicAdd(tile_offsets[TILE_OFFSET_WORDS * tile + cursor_word], step);
                uint slot = front ? cursor : cursor - 1u;
                if (slot < list_capacity) {
                    tile_lists[slot] = r;
                }
            }
        }
    }
}
