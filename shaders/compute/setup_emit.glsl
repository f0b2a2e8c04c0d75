// Triangle setup shared by setup.comp (originals) and setup_clip.comp (clipped pieces):
// snapping to SUBPIXEL_BITS, integer edge equations with the top-left rule, zero-area /
// back-face / no-sample / off-screen culling, depth plane, pixel bounding box → one
// TriRecord. The including kernel defines EMIT_VEC / EMIT_FLOAT (vec4/float or
// dvec4/double), the precision of the projection. Rules: docs/RULES.md §2–§5.

const float SUBPIXEL_SCALE = float(1u << SUBPIXEL_BITS);
const int HALF_SUBPIXEL = int(1u << (SUBPIXEL_BITS - 1u));
const float GUARD = float(GUARD_BAND);
// Relative margin of a record's depth bound: f32 rounding of a few terms is some 2^-22 of the
// largest.
const float DEPTH_BOUND_MARGIN = 1.0 / 262144.0;

// The record of a triangle that covers nothing (culled, or replaced by clipped pieces).
TriRecord empty_record(uint tri_id) {
    TriRecord rec;
    rec.edge_a = ivec4(0, 0, 0, int(tri_id));
    rec.edge_b = ivec4(0);
    rec.origin = ivec2(0);
    rec.depth = vec3(0.0);
    rec.bbox = ivec4(1, 1, 0, 0);
    rec.edge_c0 = 0;
    rec.edge_c1 = 0;
    rec.edge_c2 = 0;
    rec.depth_level = 0u;
    rec.bin = uvec4(0u);
    return rec;
}

// What set_up() returns for a triangle it keeps (otherwise the COUNTER_* slot of the reason
// it was culled for).
const uint SETUP_KEPT = COUNTER_SLOTS;

// Signed distance of clip-space point v from plane `plane` of the clip volume (near, far,
// then the guard band's left, right, bottom, top), in EMIT_FLOAT: negative outside. Setup
// tests originals against it in float, setup_clip cuts pieces with it in CLIP_FLOAT.
EMIT_FLOAT plane_distance(EMIT_VEC v, uint plane) {
    switch (plane) {
        case 0u: return v.z;
        case 1u: return v.w - v.z;
        case 2u: return v.x + EMIT_FLOAT(GUARD) * v.w;
        case 3u: return EMIT_FLOAT(GUARD) * v.w - v.x;
        case 4u: return v.y + EMIT_FLOAT(GUARD) * v.w;
        default: return EMIT_FLOAT(GUARD) * v.w - v.y;
    }
}

// Ceiling and floor of v / 2^SUBPIXEL_BITS for signed v.
int floor_subpixel(int v) { return v >> SUBPIXEL_BITS; }
int ceil_subpixel(int v) { return -((-v) >> SUBPIXEL_BITS); }

// Sets up one triangle (an original or a clipped piece) as `rec`: projected and snapped in
// EMIT_FLOAT (float for originals, exactly as RULES §3 says; double for pieces clipped in
// f64). Returns SETUP_KEPT, or the counter slot of the first reason that culls it (then
// `rec` is the empty record). There are no early returns and one result: llvmpipe runs
// every branch under a mask anyway, and a kernel writes the record once, at one place.
uint set_up(uint tri_id, EMIT_VEC clip0, EMIT_VEC clip1, EMIT_VEC clip2, out TriRecord rec) {
    EMIT_VEC clip[3] = EMIT_VEC[3](clip0, clip1, clip2);
    // The viewport is the whole image's; a window (screen tile) moves the snapped
    // coordinates by its integer origin, so its pixels are the whole image's (RULES §9).
    uvec4 window = WINDOWED ? params.image_window : uvec4(0u, 0u, params.width, params.height);
    float half_w = 0.5 * float(window.z);
    float half_h = 0.5 * float(window.w);
    // Snapped coordinates in 32 bits: a triangle set_up keeps lies inside the guard band
    // (|x|, |y| <= GUARD_BAND w, else setup lists it for clipping and drops this result), so
    // on images up to 16384 pixels a side its vertices lie within 2^25 subpixel units of the
    // window (on a CPU without 64-bit vector conversions, shifts and multiplies, AVX2, the
    // 64-bit forms ran lane by lane or emulated). Products of two differences are widened.
    int window_x = int(window.x << SUBPIXEL_BITS);
    int window_y = int(window.y << SUBPIXEL_BITS);
    int sx[3];
    int sy[3];
    float depth_fb[3];
    uint reason = SETUP_KEPT;
    for (int i = 0; i < 3; i++) {
        EMIT_VEC c = clip[i];
        if (!(c.w > 0.0)) {
            reason = COUNTER_CULLED_ZERO_AREA;
            c = EMIT_VEC(0.0, 0.0, 0.0, 1.0);   // keeps the arithmetic below finite
        }
        EMIT_FLOAT x_fb = (c.x / c.w) * EMIT_FLOAT(half_w) + EMIT_FLOAT(half_w);
        EMIT_FLOAT y_fb = (c.y / c.w) * EMIT_FLOAT(half_h) + EMIT_FLOAT(half_h);
        depth_fb[i] = float(c.z / c.w);
        sx[i] = int(roundEven(x_fb * EMIT_FLOAT(SUBPIXEL_SCALE))) - window_x;
        sy[i] = int(roundEven(y_fb * EMIT_FLOAT(SUBPIXEL_SCALE))) - window_y;
    }
    // Twice the signed area, exact in f64: each product of two differences below 2^26 is an
    // integer below 2^52, and so is their difference (a CPU without 64-bit integer vector
    // multiplies and conversions, AVX2, computes it four lanes at a time this way).
    double area2 = double(sx[1] - sx[0]) * double(sy[2] - sy[0]) - double(sx[2] - sx[0]) * double(sy[1] - sy[0]);
    bool front_facing = area2 < 0.0;
    if (reason == SETUP_KEPT && area2 == 0.0) {
        reason = COUNTER_CULLED_ZERO_AREA;
    }
    if (reason == SETUP_KEPT && CULL_BACK && !front_facing) {
        reason = COUNTER_CULLED_BACK;
    }
    if (front_facing) {
        int tx = sx[1]; sx[1] = sx[2]; sx[2] = tx;
        int ty = sy[1]; sy[1] = sy[2]; sy[2] = ty;
        float tz = depth_fb[1]; depth_fb[1] = depth_fb[2]; depth_fb[2] = tz;
    }

    int min_x = min(sx[0], min(sx[1], sx[2]));
    int max_x = max(sx[0], max(sx[1], sx[2]));
    int min_y = min(sy[0], min(sy[1], sy[2]));
    int max_y = max(sy[0], max(sy[1], sy[2]));
    int first_x = ceil_subpixel(min_x - HALF_SUBPIXEL);
    int first_y = ceil_subpixel(min_y - HALF_SUBPIXEL);
    int last_x = floor_subpixel(max_x - HALF_SUBPIXEL);
    int last_y = floor_subpixel(max_y - HALF_SUBPIXEL);
    int px0 = max(first_x, 0);
    int py0 = max(first_y, 0);
    int px1 = min(last_x, int(params.width) - 1);
    int py1 = min(last_y, int(params.height) - 1);
    if (reason == SETUP_KEPT && (first_x > last_x || first_y > last_y)) {
        reason = COUNTER_CULLED_NO_SAMPLE;
    }
    if (reason == SETUP_KEPT && (px0 > px1 || py0 > py1)) {
        reason = COUNTER_CULLED_OFFSCREEN;
    }

    ivec3 edge_a;
    ivec3 edge_b;
    i64vec3 edge_c;
    for (int e = 0; e < 3; e++) {
        int i = e;
        int j = (e + 1) % 3;
        // Vertices lie inside the guard band, so edge deltas fit in 32 bits.
        int dx = sx[j] - sx[i];
        int dy = sy[j] - sy[i];
        edge_a[e] = -dy;
        edge_b[e] = dx;
        // C: the edge's value at (0, 0), as raster and load_record rebuild it (edge_value).
        edge_c[e] = edge_value(-dy, dx, ivec2(sx[i], sy[i]), 0, 0);
    }
    rec.edge_c0 = edge_c.x;
    rec.edge_c1 = edge_c.y;
    rec.edge_c2 = edge_c.z;
    rec.origin = ivec2(sx[0], sy[0]);
    rec.bin = uvec4(0u);
    rec.edge_a = ivec4(edge_a, int(tri_id));
    rec.edge_b = ivec4(edge_b, int(front_facing ? RECORD_FRONT_FACING : 0u));

    // Depth plane through the snapped vertices, in pixels.
    float dx1 = float(sx[1] - sx[0]) / SUBPIXEL_SCALE;
    float dy1 = float(sy[1] - sy[0]) / SUBPIXEL_SCALE;
    float dx2 = float(sx[2] - sx[0]) / SUBPIXEL_SCALE;
    float dy2 = float(sy[2] - sy[0]) / SUBPIXEL_SCALE;
    float dz1 = depth_fb[1] - depth_fb[0];
    float dz2 = depth_fb[2] - depth_fb[0];
    float area = abs(float(area2)) / (SUBPIXEL_SCALE * SUBPIXEL_SCALE);   // as float(the integer)
    float dzdx = (dz1 * dy2 - dz2 * dy1) / area;
    float dzdy = (dx1 * dz2 - dx2 * dz1) / area;
    rec.depth = vec3(depth_fb[0], dzdx, dzdy);
    // A bound below every depth raster computes for the record (raster.comp): the plane's least
    // value over the pixel centres of its box, less a margin far above the rounding of the
    // plane's terms there and over the tiles the box meets.
    float x0 = float(sx[0]) / SUBPIXEL_SCALE;
    float y0 = float(sy[0]) / SUBPIXEL_SCALE;
    vec2 box_x = vec2(float(px0), float(px1)) + 0.5 - x0;   // from vertex 0, exact
    vec2 box_y = vec2(float(py0), float(py1)) + 0.5 - y0;
    float plane_min = depth_fb[0] + min(dzdx * box_x.x, dzdx * box_x.y) + min(dzdy * box_y.x, dzdy * box_y.y);
    float terms = abs(depth_fb[0]) + abs(dzdx) * (max(abs(box_x.x), abs(box_x.y)) + float(TILE_SIZE))
        + abs(dzdy) * (max(abs(box_y.x), abs(box_y.y)) + float(TILE_SIZE));
    rec.depth_level = depth_level(clamp(plane_min - terms * DEPTH_BOUND_MARGIN, 0.0, 1.0), params.clip_range.zw);
    rec.bbox = ivec4(px0, py0, px1, py1);
    if (reason != SETUP_KEPT) {
        rec = empty_record(tri_id);
    }
    return reason;
}
