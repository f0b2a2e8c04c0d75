// Tile tests shared by setup (which counts the records of each tile as it writes them) and
// bin_scatter (which lists them). What the tile loops read from the uniform block is read
// before them: llvmpipe reads a uniform block as a gather with a bounds check per lane, and
// inside a loop that also stores to memory it reads it again in every iteration.
#extension GL_EXT_control_flow_attributes : require

// Tiles of a row a large record's tile loops test per iteration. llvmpipe ends a kernel's loops
// once they have run 65,535 iterations in all (per SIMD row of invocations), silently: a loop
// of one tile per iteration stopped halfway through the tiles of a triangle covering a
// 3840×2160 frame (129,600 tiles). Three a step keep a record's tile loops to rows ×
// (columns / 3 + 1) iterations, under 48,000 for any frame lavapipe takes in one piece (at
// most 2^23 pixels, `Backend::max_frame_pixels`; 43,470 at 3840×2160). Not more: fact 1 of
// docs/PERFORMANCE.md runs one iteration of the loop, masked, on every row of small records
// too. The clip pass, whose invocation counts up to seven pieces of one triangle one after
// another, and which only clipped triangles reach, defines a larger step before including
// this file.
#ifndef LARGE_RECORD_TILES_PER_STEP
#define LARGE_RECORD_TILES_PER_STEP 3
#endif

// True when some pixel centre of tile (tile_x, tile_y) may lie inside the record's triangle:
// the tile must meet the pixel bounding box, and for each edge the largest edge value over
// the tile's pixel centres (found at one corner) must be non-negative.
bool tile_overlaps(TriRecord rec, uint tile_x, uint tile_y) {
    int x0 = int(tile_x * TILE_SIZE);
    int y0 = int(tile_y * TILE_SIZE);
    int x1 = x0 + int(TILE_SIZE) - 1;
    int y1 = y0 + int(TILE_SIZE) - 1;
    if (x1 < rec.bbox.x || x0 > rec.bbox.z || y1 < rec.bbox.y || y0 > rec.bbox.w) {
        return false;
    }
    const int scale = int(1u << SUBPIXEL_BITS);
    const int half_px = scale / 2;
    bool overlaps = true;
    [[unroll]] for (int e = 0; e < 3; e++) {
        int a = rec.edge_a[e];
        int b = rec.edge_b[e];
        // Subpixel corner coordinates of the tile fit in 32 bits (images up to 16384 pixels),
        // so each product is a widening multiply of two 32-bit values.
        int px = (a > 0 ? x1 : x0) * scale + half_px;
        int py = (b > 0 ? y1 : y0) * scale + half_px;
        overlaps = overlaps && !i64_negative(int64_t(a) * int64_t(px) + int64_t(b) * int64_t(py) + edge_c(rec, e));
    }
    return overlaps;
}

// Tile range of the record's bounding box.
ivec4 tile_range(TriRecord rec) {
    return ivec4(rec.bbox.x / int(TILE_SIZE), rec.bbox.y / int(TILE_SIZE),
        rec.bbox.z / int(TILE_SIZE), rec.bbox.w / int(TILE_SIZE));
}

// Counts the record in every tile it overlaps (bin_scan turns the counts into list offsets)
// and returns its bin entry (TriRecord.bin), which tells bin_scatter where to list it. Setup
// and the clip pass call it with the record they are about to write, still in registers:
// counting there spares a pass that would reload every record.
//
// A tile's list holds its small front-facing records, its large front-facing ones, its small
// back-facing ones and its large back-facing ones, in that order (TILE_COUNT_WORDS counts).
// A small record (a tile range of at most 2×2 tiles: most triangles of a dense mesh) keeps
// the rank its count's atomic returned in each of its tiles, so bin_scatter writes it at
// the part's start plus that rank: no tile test and no atomic again. A large one is tested
// and placed by bin_scatter as before, at a cursor it advances atomically.
uvec4 bin_record(TriRecord rec) {
    if (rec.bbox.x > rec.bbox.z) {
        return uvec4(0u);   // covers nothing: no tiles, not large
    }
    ivec4 tiles = tile_range(rec);
    uint tiles_x = params.tiles_x;
    bool front = (uint(rec.edge_b.w) & RECORD_FRONT_FACING) != 0u;
    uint first_tile = uint(tiles.y) * tiles_x + uint(tiles.x);
    uint facing = (front ? BIN_FRONT : 0u) | (rec.depth_level << BIN_LEVEL_SHIFT);
    if (tiles.z - tiles.x <= 1 && tiles.w - tiles.y <= 1) {
        uint word = front ? TILE_PART_SMALL_FRONT : TILE_PART_SMALL_BACK;
        uint overlapped = 0u;
        uint rank[4] = uint[4](0u, 0u, 0u, 0u);
        [[unroll]] for (uint k = 0u; k < 4u; k++) {
            int tx = tiles.x + int(k & 1u);
            int ty = tiles.y + int(k >> 1u);
            if (tx <= tiles.z && ty <= tiles.w && tile_overlaps(rec, uint(tx), uint(ty))) {
                uint tile = uint(ty) * tiles_x + uint(tx);
                rank[k] = atomicAdd(tile_counts[TILE_COUNT_WORDS * tile + word], 1u) & BIN_RANK_MASK;
                overlapped |= 1u << k;
            }
        }
        return uvec4(first_tile | (overlapped << BIN_OVERLAP_SHIFT) | facing,
            rank[0] | (rank[1] << 24u), (rank[1] >> 8u) | (rank[2] << 16u), (rank[2] >> 16u) | (rank[3] << 8u));
    }
    uint word = front ? TILE_PART_LARGE_FRONT : TILE_PART_LARGE_BACK;
    for (int ty = tiles.y; ty <= tiles.w; ty++) {
        for (int tx0 = tiles.x; tx0 <= tiles.z; tx0 += LARGE_RECORD_TILES_PER_STEP) {
            [[unroll]] for (int i = 0; i < LARGE_RECORD_TILES_PER_STEP; i++) {
                int tx = tx0 + i;
                if (tx <= tiles.z && tile_overlaps(rec, uint(tx), uint(ty))) {
                    atomicAdd(tile_counts[TILE_COUNT_WORDS * (uint(ty) * tiles_x + uint(tx)) + word], 1u);
                }
            }
        }
    }
    return uvec4(first_tile | facing | BIN_LARGE, 0u, 0u, 0u);
}

// Rank k (0..3: the tile range's columns then rows) of a small record's bin entry.
uint bin_rank(uvec4 bin, uint k) {
    if (k == 0u) {
        return bin.y & BIN_RANK_MASK;
    }
    if (k == 1u) {
        return (bin.y >> 24u) | ((bin.z & 0xFFFFu) << 8u);
    }
    if (k == 2u) {
        return (bin.z >> 16u) | ((bin.w & 0xFFu) << 16u);
    }
    return bin.w >> 8u;
}
