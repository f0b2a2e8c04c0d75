// Tile tests shared by setup (which counts the records of each tile as it writes them) and
// bin_scatter (which lists them). What the tile loops read from the uniform block is read
// before them: llvmpipe reads a uniform block as a gather with a bounds check per lane, and
// inside a loop that also stores to memory it reads it again in every iteration.
#extension GL_EXT_control_flow_attributes : require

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

// Adds the record to the count of every tile it overlaps (bin_scan turns the counts into
// list offsets). Setup and the clip pass call it with the record they just wrote, still in
// registers: counting there spares a pass that would reload every record.
void count_tiles(TriRecord rec) {
    if (rec.bbox.x > rec.bbox.z) {
        return;
    }
    ivec4 tiles = tile_range(rec);
    uint tiles_x = params.tiles_x;
    for (int ty = tiles.y; ty <= tiles.w; ty++) {
        for (int tx = tiles.x; tx <= tiles.z; tx++) {
            if (tile_overlaps(rec, uint(tx), uint(ty))) {
                atomicAdd(tile_counts[uint(ty) * tiles_x + uint(tx)], 1u);
            }
        }
    }
}
