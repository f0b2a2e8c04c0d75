#version 460
// Raster: one workgroup per batch of RASTER_TILES_PER_GROUP non-empty TILE_SIZE² tiles (or, on a
// CPU device, fewer workgroups that take batch after batch from a counter while their loop
// budget lasts: raster_batches.glsl), the tiles rasterized one after another with the frame
// parameters read once (an indirect dispatch over the list bin_scan wrote; empty tiles cost
// nothing), TILE_SIZE invocations: invocation lx owns the column x = lx of the tile and keeps
// its TILE_SIZE pixels' nearest (depth, id) in registers.
//
// The subgroup walks the tile's list a subgroup-width at a time: every lane loads one
// record and turns it into tile-local 32-bit edge equations (an edge that is non-negative
// over the whole tile is dropped) — once per tile, not once per row of pixels; records whose
// box misses the subgroup's columns are dropped by a ballot; then every lane tests the rest
// against the pixel centres of its column, the records travelling between lanes by subgroup
// shuffles. (On llvmpipe one subgroup is one SIMD row of 8 lanes and branches run under a
// mask: putting a whole tile in one subgroup's registers makes the 64-bit per-record work
// happen once per tile and keeps the inner loop to a few vector operations per row.)
// For a pixel (lx, ly) of the tile
//     E = 256 (A lx + B ly + q) + r,  0 <= r < 256,  so  E >= 0  <=>  A lx + B ly + q >= 0.
// The three edge tests alone decide coverage (the pixel box only drops records for a subgroup
// narrower than the tile). Depth is interpolated from the tile origin; the smallest (depth,
// triangle id) wins, so the result does not depend on the order of the list. Records that lie
// behind everything the tile keeps are not tested (bin_scatter lists the back faces last),
// and whole batches of them, told by the depth level in their list entries, are not read.
// With SHADE_IN_RASTER the workgroup then shades the tile's pixels from the keys in its
// registers (shade_pixel.glsl) instead of storing them for shade, and writes their colours
// tile by tile in the order of the active list: slot s of the list holds its tile's TILE_SIZE²
// words, column by column, each column's rows top to bottom (the host puts them in place:
// src/raster/frame_loop.rs, ActiveTiles::place_tile_columns). A tile's colours are then four whole lines
// and the tiles of a batch follow one another, where in the image's own layout each row of a
// tile is half a line of its own.
//
// Why 32 bits suffice: setup clips to the guard band (|x|, |y| <= GUARD_BAND w), so on
// images up to 16384 pixels wide every vertex lies within 2^24 subpixel units of the image
// and |A| + |B| <= 2^25. Binning only hands a tile records whose three edges reach a pixel
// centre of the tile, so an edge that is not dropped changes sign over the tile, hence
// |q| <= (TILE_SIZE - 1)(|A| + |B|) and every sum below stays under 2^31.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_EXT_control_flow_attributes : require
#include "common.glsl"
#include "lanes.glsl"
#include "raster_batches.glsl"

// With SHADE_IN_RASTER raster also does shade's work for the pixels of its tiles.
layout(constant_id = SPEC_SHADE_IN_RASTER) const bool SHADE_IN_RASTER = false;
#include "group_uniforms.glsl"   // read once per workgroup when it shades
#include "lighting.glsl"
#include "surface.glsl"
#include "geometry_out.glsl"
#include "shade_pixel.glsl"

layout(local_size_x = TILE_SIZE) in;

const int SCALE = int(1u << SUBPIXEL_BITS);
// Relative margin of the hidden-record test: the rows' depths are within a few units in the
// last place (2^-24) of the plane's largest term.
const float DEPTH_SKIP_MARGIN = 1.0 / 1048576.0;
// Tile-local form (A, B, q) of the edge (a, b) from vertex v, (0, 0, 0) when the edge is
// non-negative at every pixel centre of the tile.
// origin_x, origin_y: subpixel coordinates of the tile's first pixel centre (< 2^23, so
// 32-bit: each product below is of two sign-extended 32-bit values, a single widening
// multiply on a CPU without 64-bit vector multiplies).
ivec3 local_edge(int a, int b, ivec2 v, int origin_x, int origin_y) {
    int64_t e_origin = edge_value(a, b, v, origin_x, origin_y);
    int64_t reach = int64_t(SCALE) * int64_t(TILE_SIZE - 1u);
    int64_t e_min = e_origin + (a < 0 ? int64_t(a) * reach : int64_t(0)) + (b < 0 ? int64_t(b) * reach : int64_t(0));
    if (!i64_negative(e_min)) {
        return ivec3(0);
    }
    int64_t q = e_origin >> SUBPIXEL_BITS;   // floor: the remainder is in [0, 256)
    return ivec3(a, b, int(q));
}

// The nearest (depth, triangle id) of each pixel of this invocation's column: the visibility
// key (common.glsl: depth bits in the high word, id in the low) as two 32-bit words, the depth
// bits as a signed integer (non-negative: the sign bit is cleared) and EMPTY_DEPTH while no
// triangle covers the pixel. The smaller pair is the nearer triangle, and of two at the same
// depth the one with the smaller id, as the 64-bit key's minimum; on a CPU without 64-bit
// vector compares (AVX2) that minimum is emulated, the pair's two 32-bit compares are not.
// And its front / back coverage counts (COUNT_COVERAGE).
const int EMPTY_DEPTH = 0x7FFFFFFF;
const int EMPTY_ID = 0x7FFFFFFF;   // above every triangle id (below 2^31)
int best_depth[TILE_SIZE];
int best_id[TILE_SIZE];
uint front_hits[TILE_SIZE];
uint back_hits[TILE_SIZE];

// The visibility key's words (id, depth bits) of a kept pair: all ones while no triangle
// covers the pixel (EMPTY_KEY).
uvec2 key_words_of(int id, int depth) {
    return (id == EMPTY_ID) ? uvec2(0xFFFFFFFFu) : uvec2(id, depth);
}

// The visibility key of row ly of the column.
uint64_t tile_key(uint ly) {
    return packUint2x32(key_words_of(best_id[ly], best_depth[ly]));
}

// The farthest depth the column's pixels keep, as the key's depth bits, the largest over the
// subgroup: all ones while one of them is empty (and with coverage counts, which test every
// record).
uint kept_far_bits(bool column_in_image, uint rows) {
    if (COUNT_COVERAGE) {
        return 0xFFFFFFFFu;
    }
    uint far_bits = 0u;
    [[unroll]] for (uint ly = 0u; ly < TILE_SIZE; ly++) {
        uint kept = (best_id[ly] == EMPTY_ID) ? 0xFFFFFFFFu : uint(best_depth[ly]);
        far_bits = max(far_bits, (column_in_image && ly < rows) ? kept : 0u);
    }
    return lanes_max(far_bits);
}

// The list entry of this lane in the batch at `base` of the tile's list (0 past its end), and
// whether its record may win a pixel by its depth level.
uint batch_entry(uint offset, uint base, uint count, uint level_far, out bool may_win) {
    uint lane = gl_SubgroupInvocationID;
    uint left = count - min(base, count);
    uint entry = (lane < left) ? texelFetch(tile_list_texels, int(offset + base + lane)).x : 0u;
    may_win = lane < left && (entry >> LIST_LEVEL_SHIFT) <= level_far;
    return entry;
}

// The depth level of the far depth bits: above every level while a pixel is empty.
uint far_level(uint far_bits, vec2 depth_window) {
    return (far_bits == 0xFFFFFFFFu) ? DEPTH_LEVELS : depth_level(uintBitsToFloat(far_bits), depth_window);
}

// The next batch of active tiles for this workgroup, the same in all its lanes (one atomic for
// the subgroup, which holds the whole workgroup).
uint grab_raster_batch() {
    uint batch = 0u;
    if (subgroupElect()) {
        batch = atomicAdd(counters[COUNTER_RASTER_NEXT_BATCH], 1u);
    }
    return lanes_max(batch);
}

void main() {
    // Read once for the workgroup's tiles (from the uniform block itself: `params` names the
    // workgroup's copy, which only a shading raster reads).
    FrameParams frame = uniform_params();
    uint tiles_x = frame.tiles_x;
    uint image_width = frame.width;
    uint image_height = frame.height;
    uint list_capacity = frame.list_capacity;
    if (SHADE_IN_RASTER) {
        read_group_uniforms();
    }
    // The workgroup's batches of RASTER_TILES_PER_GROUP active tiles: handed out by a counter
    // as workgroups ask for them (raster_batches.glsl), so that a thread of lavapipe (which runs
    // a fixed share of the workgroups) that finishes early takes over the other's batches, or
    // batch g for workgroup g.
    bool grab_batches = raster_grabs_batches();
    uint tile_batches = raster_tile_batches(texelFetch(raster_dispatch_texels, int(ACTIVE_TILE_COUNT_WORD)).x);
    // Covered pixels of this invocation's columns over the workgroup's tiles, added to the
    // frame's count once per workgroup (every atomic on that one counter is a round trip of
    // its cache line between the cores).
    uint covered = 0u;
    // Budget units (src/raster/constants.rs, RASTER_BATCH_BUDGET) of the batches this workgroup
    // has rasterized, and the most one of them took, reported for llvmpipe's cap on loop
    // iterations (COUNTER_RASTER_RECORDS): a workgroup asks for another batch only while it
    // has used at most RASTER_BATCH_BUDGET, so it stays under twice that.
    uint units = 0u;
    uint batch_units_max = 0u;
    // Entries it passed over by their depth level (COUNTER_PASSED_OVER).
    uint passed = 0u;
    uint image_lines = 0u;
    for (;;) {
        uint tile_batch = grab_batches ? grab_raster_batch() : linear_workgroup_index();
        if (tile_batch >= tile_batches) {
            break;
        }
        uint first_slot = tile_batch * RASTER_TILES_PER_GROUP;   // in the active-tile list
        // Tile-list entries this batch walks.
        uint walked = 0u;
        for (uint slot = 0u; slot < RASTER_TILES_PER_GROUP; slot++) {
            uvec2 tile_xy;
            if (!active_tile_of_group(first_slot + slot, tile_xy)) {
                break;
            }
            uint tile_x = tile_xy.x;
            uint tile_y = tile_xy.y;
            uint tile = tile_y * tiles_x + tile_x;
            int lx = int(gl_LocalInvocationID.x);
            uint px = tile_x * TILE_SIZE + uint(lx);
            uint py0 = tile_y * TILE_SIZE;
            // Rows of the tile inside the image (the last tile row may be cut by the image edge).
            uint rows = min(TILE_SIZE, image_height - py0);
            bool column_in_image = px < image_width;
            int tile_x0 = int(tile_x * TILE_SIZE);
            int tile_y0 = int(py0);
            int origin_x = tile_x0 * SCALE + SCALE / 2;
            int origin_y = tile_y0 * SCALE + SCALE / 2;
            float origin_fx = float(tile_x0) + 0.5;
            float origin_fy = float(tile_y0) + 0.5;
            // Where this invocation's column of the tile has its colours (SHADE_IN_RASTER).
            uint column_word = ((first_slot + slot) * TILE_SIZE + uint(lx)) * TILE_SIZE;
            if (SHADE_IN_RASTER) {
                // Lane lx reads the first word of its column: the four lines the tile's colours
                // go to come into the cache while its records are tested.
                image_lines ^= texelFetch(rgba8_texels, int(column_word)).x;
            }

            [[unroll]] for (uint ly = 0u; ly < TILE_SIZE; ly++) {
                best_depth[ly] = EMPTY_DEPTH;
                best_id[ly] = EMPTY_ID;
                front_hits[ly] = 0u;
                back_hits[ly] = 0u;
                if (CHUNKED && column_in_image && ly < rows) {
                    // Earlier chunks of a chunked frame left their nearest triangle here (the
                    // buffer starts cleared to the empty key). A frame of one chunk starts from the
                    // empty key: its buffer is not cleared, and only tiles raster wrote are read.
                    uint pixel = (py0 + ly) * image_width + px;
                    uvec2 kept = unpackUint2x32(visibility[pixel]);
                    bool kept_empty = empty_key(kept);
                    best_depth[ly] = kept_empty ? EMPTY_DEPTH : int(kept.y);
                    best_id[ly] = kept_empty ? EMPTY_ID : int(kept.x);
                    if (COUNT_COVERAGE) {
                        uvec2 hits = coverage[pixel];
                        front_hits[ly] = hits.x;
                        back_hits[ly] = hits.y;
                    }
                }
            }

            uint count = list_length(texelFetch(tile_count_texels, int(tile)));
            uint offset = texelFetch(tile_offset_texels, int(tile)).x;
            count = (offset < list_capacity) ? min(count, list_capacity - offset) : 0u;
            walked += count;

            // The columns of this subgroup, for the ballot; its width (a subgroup may be wider than
            // the workgroup on a GPU, or narrower on a 128-bit CPU). A subgroup at least a tile wide
            // holds the whole workgroup, and the reductions fold away.
            bool whole_tile = gl_SubgroupSize >= TILE_SIZE;
            int group_x0 = whole_tile ? 0 : subgroupMin(lx);
            int group_x1 = whole_tile ? int(TILE_SIZE) - 1 : subgroupMax(lx);
            uint lane = gl_SubgroupInvocationID;
            uint lanes = min(gl_SubgroupSize, TILE_SIZE);

            vec2 depth_window = frame.clip_range.zw;
            // The farthest depth the subgroup's pixels keep so far (kept_far_bits) and its depth
            // level (common.glsl, depth_level): a record whose nearest point on the tile lies
            // beyond it cannot win a pixel, and neither can one whose level lies above it.
            uint far_bits = kept_far_bits(column_in_image, rows);
            uint level_far = far_level(far_bits, depth_window);
            // The list entries of the first batch, and whether each may win a pixel by its level.
            bool may_win;
            uint entry = batch_entry(offset, 0u, count, level_far, may_win);
            uint base = 0u;
            while (base < count) {
                uint batch = min(lanes, count - base);
                ivec4 m_edge0 = ivec4(0);    // A, B, q of edge 0, packed local box (x0 | y0<<8 | x1<<16 | y1<<24)
                ivec4 m_edge12 = ivec4(0);   // A, B, q of edge 1, A of edge 2
                ivec4 m_edge2 = ivec4(0);    // B, q of edge 2, triangle id, flags
                vec4 m_depth = vec4(0.0);    // z at the tile's first pixel centre, dz/dx, dz/dy
                bool relevant = false;
                if (may_win) {
                    TriRecord rec = load_record(entry & LIST_RECORD_MASK);
                    ivec3 e0 = local_edge(rec.edge_a.x, rec.edge_b.x, record_vertex(rec, 0), origin_x, origin_y);
                    ivec3 e1 = local_edge(rec.edge_a.y, rec.edge_b.y, record_vertex(rec, 1), origin_x, origin_y);
                    ivec3 e2 = local_edge(rec.edge_a.z, rec.edge_b.z, record_vertex(rec, 2), origin_x, origin_y);
                    ivec4 box = clamp(rec.bbox - ivec4(tile_x0, tile_y0, tile_x0, tile_y0), ivec4(0), ivec4(int(TILE_SIZE) - 1));
                    // The plane's origin in pixels (exact: the vertex is below 2^24 subpixel units).
                    vec2 plane_origin = vec2(rec.origin) / float(SCALE);
                    float z_origin = rec.depth.x + rec.depth.y * (origin_fx - plane_origin.x)
                        + rec.depth.z * (origin_fy - plane_origin.y);
                    m_edge0 = ivec4(e0, box.x | (box.y << 8) | (box.z << 16) | (box.w << 24));
                    m_edge12 = ivec4(e1, e2.x);
                    m_edge2 = ivec4(e2.yz, rec.edge_a.w, rec.edge_b.w);
                    m_depth = vec4(z_origin, rec.depth.y, rec.depth.z, 0.0);
                    // The nearest depth of the record's plane on its box within the tile, less a
                    // margin far above the rounding of the depths the rows compute.
                    float near_z = z_origin + min(rec.depth.y * float(box.x), rec.depth.y * float(box.z))
                        + min(rec.depth.z * float(box.y), rec.depth.z * float(box.w));
                    float reach_z = abs(z_origin) + float(TILE_SIZE) * (abs(rec.depth.y) + abs(rec.depth.z));
                    float near_kept = near_z - reach_z * DEPTH_SKIP_MARGIN;
                    uint near_bits = floatBitsToUint(clamp(near_kept, 0.0, 1.0)) & 0x7FFFFFFFu;
                    bool hidden = near_bits > far_bits && !isnan(near_kept);   // a NaN plane is tested
                    relevant = box.x <= group_x1 && box.z >= group_x0 && !hidden;
                }
                uvec4 todo = subgroupBallot(relevant);
                for (uint word = 0u; word * 32u < batch; word++) {
                    uint bits = todo[word];
                    while (bits != 0u) {
                        uint k = word * 32u + uint(findLSB(bits));
                        bits &= bits - 1u;
                        ivec4 e0 = subgroupShuffle(m_edge0, k);
                        ivec4 e12 = subgroupShuffle(m_edge12, k);
                        ivec4 e2 = subgroupShuffle(m_edge2, k);
                        vec4 plane = subgroupShuffle(m_depth, k);
                        // Edge values at (lx, 0), stepped down the column by B per row.
                        int v0 = e0.x * lx + e0.z;
                        int v1 = e12.x * lx + e12.z;
                        int v2 = e12.w * lx + e2.y;
                        int id = e2.z;
                        bool front = (uint(e2.w) & RECORD_FRONT_FACING) != 0u;
                        [[unroll]] for (int ly = 0; ly < int(TILE_SIZE); ly++) {
                            // The three edge tests alone decide coverage (a pixel centre inside all
                            // three edges lies inside the pixel box), and selects instead of nested
                            // branches: llvmpipe turns each branch into mask bookkeeping.
                            bool covered = (v0 | v1 | v2) >= 0;
                            float depth = plane.x + plane.y * float(lx) + plane.z * float(ly);
                            int depth_bits = floatBitsToInt(clamp(depth, 0.0, 1.0)) & 0x7FFFFFFF;
                            // The smaller of the kept pair and this record's, in the 64-bit key's
                            // order: a nearer depth takes its id, an equal one the smaller id. Only
                            // selects on compares (LLVM packs combined booleans to 16 bits).
                            int depth_in = covered ? depth_bits : EMPTY_DEPTH;
                            int id_in = covered ? id : EMPTY_ID;
                            int kept_depth = best_depth[ly];
                            int kept_id = best_id[ly];
                            int tied_id = (depth_in == kept_depth) ? min(id_in, kept_id) : kept_id;
                            best_id[ly] = (depth_in < kept_depth) ? id_in : tied_id;
                            best_depth[ly] = min(kept_depth, depth_in);
                            if (COUNT_COVERAGE) {
                                front_hits[ly] += (covered && front) ? 1u : 0u;
                                back_hits[ly] += (covered && !front) ? 1u : 0u;
                            }
                            v0 += e0.y;
                            v1 += e12.y;
                            v2 += e2.x;
                        }
                    }
                }
                base += lanes;
                far_bits = kept_far_bits(column_in_image, rows);
                level_far = far_level(far_bits, depth_window);
                // Batches whose records all lie above the far depth's level are passed over,
                // reading only their list entries (the records behind a covered tile, most of the
                // back faces, are never read). A loop over the batches: on llvmpipe only a loop's
                // trip count saves work (docs/PERFORMANCE.md, fact 1).
                bool passed_over;
                do {
                    entry = batch_entry(offset, base, count, level_far, may_win);
                    passed_over = base < count && lanes_max(may_win ? 1u : 0u) == 0u;
                    passed += passed_over ? min(lanes, count - base) : 0u;
                    base += passed_over ? lanes : 0u;
                } while (passed_over);
            }

            if (!CHUNKED) {
                [[unroll]] for (uint ly = 0u; ly < TILE_SIZE; ly++) {
                    covered += (column_in_image && ly < rows && best_id[ly] != EMPTY_ID) ? 1u : 0u;
                }
            }
            if (SHADE_IN_RASTER) {
                // Shade's work for the tile's pixels, a row at a time (a loop: the shading code
                // once, not once per row).
                shade_tile_column(px, py0, rows, column_in_image, column_word, 1u);
            }
            [[unroll]] for (uint ly = 0u; ly < TILE_SIZE; ly++) {
                if (column_in_image && ly < rows) {
                    uint pixel = (py0 + ly) * image_width + px;
                    if (!SHADE_IN_RASTER) {
                        visibility[pixel] = tile_key(ly);
                    }
                    if (COUNT_COVERAGE) {
                        coverage[pixel] = uvec2(front_hits[ly], back_hits[ly]);
                    }
                }
            }
        }
        uint batch_units = walked + RASTER_TILES_PER_GROUP * RASTER_TILE_UNITS;
        batch_units_max = max(batch_units_max, batch_units);
        units += batch_units;
        if (!grab_batches || units > RASTER_BATCH_BUDGET) {
            break;
        }
    }
    if (batch_units_max > 0x7FFFFFFFu) {
        batch_units_max |= image_lines;   // never: a list holds fewer entries; keeps the reads
    }
    if (subgroupElect()) {
        // (Plus stored_colours_unset(), always 0: shade_pixel.glsl.)
        atomicMax(counters[COUNTER_RASTER_RECORDS], batch_units_max + stored_colours_unset());
        if (passed != 0u) {
            atomicAdd(counters[COUNTER_PASSED_OVER], passed);
        }
    }
    if (!CHUNKED) {
        uint group_covered = subgroupAdd(covered);
        if (subgroupElect() && group_covered != 0u) {
            atomicAdd(counters[COUNTER_PIXELS_COVERED], group_covered);
        }
    }
}

// The key of row ly of the column, picked out of its registers by selects on the row (indexing
// the arrays by the row would be a per-lane load from the arrays' memory on llvmpipe; constant
// indices keep them in registers, and the arrays are not written while the tile is shaded). A
// shading that never reads the depth word leaves its selects out.
uvec2 tile_row_key(uint px, uint py0, uint ly) {
    int id = best_id[0];
    int depth = best_depth[0];
    [[unroll]] for (uint i = 1u; i < TILE_SIZE; i++) {
        id = (ly == i) ? best_id[i] : id;
        depth = (ly == i) ? best_depth[i] : depth;
    }
    return key_words_of(id, depth);
}
