// Tile tests shared by the two binning kernels.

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
    for (int e = 0; e < 3; e++) {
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
