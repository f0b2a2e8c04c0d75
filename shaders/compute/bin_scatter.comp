#version 460
// Binning, step 3: one invocation per triangle record (dealt to the workgroups in blocks,
// common.glsl: dealt_invocation_index); writes the record index into the list
// of every tile it overlaps (bin_scan set the start of each of the list's four parts: small
// front-facing records, large front-facing, small back-facing, large back-facing; common.glsl).
// A small record (at most 2×2 tiles) goes where its bin entry says: the part's start plus the
// rank setup's count gave it in that tile (binning.glsl, bin_record), with no tile test and no
// atomic. A large one is tested against its tiles and listed at its part's cursor, which it
// advances atomically. The result does not depend on the order within a list (raster keeps
// the minimum (depth, triangle id) key), but raster is faster with the front faces first: it
// skips the records that lie behind everything it has kept, and those are mostly back faces.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "common.glsl"
#include "binning.glsl"

layout(local_size_x = LINEAR_GROUP_SIZE) in;

void main() {
    uint r = dealt_invocation_index();   // the records spread over the launch's workgroups
    if (r >= record_count()) {
        return;
    }
    uint tiles_x = params.tiles_x;             // read once (binning.glsl)
    uint list_capacity = params.list_capacity;
    uvec4 bin = load_bin_entry(r);
    bool front = (bin.x & BIN_FRONT) != 0u;
    uint first_tile = bin.x & BIN_TILE_MASK;
    uint overlapped = (bin.x >> BIN_OVERLAP_SHIFT) & 15u;
    // The list entry: the record and its depth level (common.glsl).
    uint entry = r | ((bin.x >> BIN_LEVEL_SHIFT) << LIST_LEVEL_SHIFT);
    [[unroll]] for (uint k = 0u; k < 4u; k++) {
        if ((overlapped & (1u << k)) != 0u) {
            uint tile = first_tile + (k & 1u) + (k >> 1u) * tiles_x;
            uvec4 starts = texelFetch(tile_offset_texels, int(tile));
            uint slot = starts[front ? TILE_PART_SMALL_FRONT : TILE_PART_SMALL_BACK] + bin_rank(bin, k);
            if (slot < list_capacity) {
                tile_lists[slot] = entry;
            }
        }
    }
    // (llvmpipe runs this under a mask also when no lane of the row has a large record, as on
    // most rows of a dense mesh: the record's load is most of what a small record costs.)
    if ((bin.x & BIN_LARGE) != 0u) {
        TriRecord rec = load_record(r);
        ivec4 tiles = tile_range(rec);
        uint cursor_word = front ? TILE_PART_LARGE_FRONT : TILE_PART_LARGE_BACK;
        // A few tiles of a row per iteration, as setup counts them (binning.glsl).
        for (int ty = tiles.y; ty <= tiles.w; ty++) {
            for (int tx0 = tiles.x; tx0 <= tiles.z; tx0 += LARGE_RECORD_TILES_PER_STEP) {
                [[unroll]] for (int i = 0; i < LARGE_RECORD_TILES_PER_STEP; i++) {
                    int tx = tx0 + i;
                    if (tx <= tiles.z && tile_overlaps(rec, uint(tx), uint(ty))) {
                        uint tile = uint(ty) * tiles_x + uint(tx);
                        uint slot = atomicAdd(tile_offsets[tile][cursor_word], 1u);
                        if (slot < list_capacity) {
                            tile_lists[slot] = entry;
                        }
                    }
                }
            }
        }
    }
}
