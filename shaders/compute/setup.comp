#version 460
// Triangle setup: one invocation per triangle. Trivial reject, near/far/guard-band clipping,
// viewport transform, snapping to SUBPIXEL_BITS, integer edge equations with the top-left
// rule, zero-area / back-face / off-screen culling, depth plane, pixel bounding box; and, for
// flat shading, the one colour of the triangle. Rules: docs/RULES.md §2–§5, §7.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Built twice (build.rs): plain, and with CLIP_F64 for devices with shaderFloat64, where a
// triangle that needs clipping has its clip coordinates recomputed, clipped, projected and
// snapped in f64: clip coordinates of vertices ~1e7 away are only good to about ±0.5 in
// f32, too coarse to place a cut at the near plane (w = near).
#ifdef CLIP_F64
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#define CLIP_VEC dvec4
#define CLIP_FLOAT double
#else
#define CLIP_VEC vec4
#define CLIP_FLOAT float
#endif
#include "common.glsl"
#include "lighting.glsl"

layout(local_size_x = LINEAR_GROUP_SIZE) in;

const float SUBPIXEL_SCALE = float(1u << SUBPIXEL_BITS);
const int64_t HALF_SUBPIXEL = int64_t(1u << (SUBPIXEL_BITS - 1u));
const float GUARD = float(GUARD_BAND);
const uint MAX_POLY = 9u;

void write_empty(uint record_index, uint tri_id) {
    TriRecord rec;
    rec.edge_a = ivec4(0, 0, 0, int(tri_id));
    rec.edge_b = ivec4(0);
    rec.depth = vec4(0.0);
    rec.bbox = ivec4(1, 1, 0, 0);
    rec.edge_c0 = 0;
    rec.edge_c1 = 0;
    rec.edge_c2 = 0;
    rec.depth_origin_y = 0.0;
    rec.pad = 0u;
    records[record_index] = rec;
}

// Ceiling and floor of v / 2^SUBPIXEL_BITS for signed v.
int64_t floor_subpixel(int64_t v) { return v >> SUBPIXEL_BITS; }
int64_t ceil_subpixel(int64_t v) { return -((-v) >> SUBPIXEL_BITS); }

// Sets up one (possibly clipped) triangle in record slot `record_index`. An unclipped
// triangle (`clipped` false) is projected and snapped in f32 exactly as RULES §3 says;
// clipped pieces in CLIP_FLOAT.
void emit(uint record_index, uint tri_id, CLIP_VEC clip0, CLIP_VEC clip1, CLIP_VEC clip2, bool clipped) {
    CLIP_VEC clip[3] = CLIP_VEC[3](clip0, clip1, clip2);
    float half_w = 0.5 * float(params.width);
    float half_h = 0.5 * float(params.height);
    int64_t sx[3];
    int64_t sy[3];
    float depth_fb[3];
    for (int i = 0; i < 3; i++) {
        if (!(clip[i].w > 0.0)) {
            write_empty(record_index, tri_id);
            atomicAdd(counters[COUNTER_CULLED_ZERO_AREA], 1u);
            return;
        }
        if (clipped) {
            CLIP_FLOAT x_fb = (clip[i].x / clip[i].w) * CLIP_FLOAT(half_w) + CLIP_FLOAT(half_w);
            CLIP_FLOAT y_fb = (clip[i].y / clip[i].w) * CLIP_FLOAT(half_h) + CLIP_FLOAT(half_h);
            depth_fb[i] = float(clip[i].z / clip[i].w);
            sx[i] = int64_t(roundEven(x_fb * CLIP_FLOAT(SUBPIXEL_SCALE)));
            sy[i] = int64_t(roundEven(y_fb * CLIP_FLOAT(SUBPIXEL_SCALE)));
        } else {
            vec4 c = vec4(clip[i]);
            float x_fb = (c.x / c.w) * half_w + half_w;
            float y_fb = (c.y / c.w) * half_h + half_h;
            depth_fb[i] = c.z / c.w;
            sx[i] = int64_t(roundEven(x_fb * SUBPIXEL_SCALE));
            sy[i] = int64_t(roundEven(y_fb * SUBPIXEL_SCALE));
        }
    }
    int64_t area2 = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (i64_zero(area2)) {
        write_empty(record_index, tri_id);
        atomicAdd(counters[COUNTER_CULLED_ZERO_AREA], 1u);
        return;
    }
    bool front_facing = i64_negative(area2);
    if (CULL_BACK && !front_facing) {
        write_empty(record_index, tri_id);
        atomicAdd(counters[COUNTER_CULLED_BACK], 1u);
        return;
    }
    if (front_facing) {
        int64_t tx = sx[1]; sx[1] = sx[2]; sx[2] = tx;
        int64_t ty = sy[1]; sy[1] = sy[2]; sy[2] = ty;
        float tz = depth_fb[1]; depth_fb[1] = depth_fb[2]; depth_fb[2] = tz;
    }

    int64_t min_x = min(sx[0], min(sx[1], sx[2]));
    int64_t max_x = max(sx[0], max(sx[1], sx[2]));
    int64_t min_y = min(sy[0], min(sy[1], sy[2]));
    int64_t max_y = max(sy[0], max(sy[1], sy[2]));
    int64_t first_x = ceil_subpixel(min_x - HALF_SUBPIXEL);
    int64_t first_y = ceil_subpixel(min_y - HALF_SUBPIXEL);
    int64_t last_x = floor_subpixel(max_x - HALF_SUBPIXEL);
    int64_t last_y = floor_subpixel(max_y - HALF_SUBPIXEL);
    // Pixel coordinates fit in 32 bits inside the guard band.
    int px0 = max(int(first_x), 0);
    int py0 = max(int(first_y), 0);
    int px1 = min(int(last_x), int(params.width) - 1);
    int py1 = min(int(last_y), int(params.height) - 1);
    if (int(first_x) > int(last_x) || int(first_y) > int(last_y)) {
        write_empty(record_index, tri_id);
        atomicAdd(counters[COUNTER_CULLED_NO_SAMPLE], 1u);
        return;
    }
    if (px0 > px1 || py0 > py1) {
        write_empty(record_index, tri_id);
        atomicAdd(counters[COUNTER_CULLED_OFFSCREEN], 1u);
        return;
    }

    TriRecord rec;
    ivec3 edge_a;
    ivec3 edge_b;
    i64vec3 edge_c;
    for (int e = 0; e < 3; e++) {
        int i = e;
        int j = (e + 1) % 3;
        // Vertices lie inside the guard band, so edge deltas fit in 32 bits.
        int dx = int(sx[j] - sx[i]);
        int dy = int(sy[j] - sy[i]);
        bool top_left = dy < 0 || (dy == 0 && dx > 0);
        edge_a[e] = -dy;
        edge_b[e] = dx;
        edge_c[e] = int64_t(dy) * sx[i] - int64_t(dx) * sy[i] - int64_t(top_left ? 0 : 1);
    }
    rec.edge_c0 = edge_c.x;
    rec.edge_c1 = edge_c.y;
    rec.edge_c2 = edge_c.z;
    rec.pad = 0u;
    rec.edge_a = ivec4(edge_a, int(tri_id));
    rec.edge_b = ivec4(edge_b, int(front_facing ? RECORD_FRONT_FACING : 0u));

    // Depth plane through the snapped vertices, in pixels.
    float x0 = float(sx[0]) / SUBPIXEL_SCALE;
    float y0 = float(sy[0]) / SUBPIXEL_SCALE;
    float dx1 = float(sx[1] - sx[0]) / SUBPIXEL_SCALE;
    float dy1 = float(sy[1] - sy[0]) / SUBPIXEL_SCALE;
    float dx2 = float(sx[2] - sx[0]) / SUBPIXEL_SCALE;
    float dy2 = float(sy[2] - sy[0]) / SUBPIXEL_SCALE;
    float dz1 = depth_fb[1] - depth_fb[0];
    float dz2 = depth_fb[2] - depth_fb[0];
    float area = abs(float(area2)) / (SUBPIXEL_SCALE * SUBPIXEL_SCALE);
    float dzdx = (dz1 * dy2 - dz2 * dy1) / area;
    float dzdy = (dx1 * dz2 - dx2 * dz1) / area;
    rec.depth = vec4(depth_fb[0], dzdx, dzdy, x0);
    rec.depth_origin_y = y0;
    rec.bbox = ivec4(px0, py0, px1, py1);
    records[record_index] = rec;
}

CLIP_FLOAT plane_distance(CLIP_VEC v, uint plane) {
    switch (plane) {
        case 0u: return v.z;
        case 1u: return v.w - v.z;
        case 2u: return v.x + CLIP_FLOAT(GUARD) * v.w;
        case 3u: return CLIP_FLOAT(GUARD) * v.w - v.x;
        case 4u: return v.y + CLIP_FLOAT(GUARD) * v.w;
        default: return CLIP_FLOAT(GUARD) * v.w - v.y;
    }
}

bool is_finite(vec4 v) {
    return !any(isnan(v)) && !any(isinf(v));
}

void flat_colour(uint tri, uint i0, uint i1, uint i2) {
    VertexOut v0 = vertices_out[i0];
    VertexOut v1 = vertices_out[i1];
    VertexOut v2 = vertices_out[i2];
    vec3 p0 = v0.world_rel.xyz;
    vec3 p1 = v1.world_rel.xyz;
    vec3 p2 = v2.world_rel.xyz;
    vec3 face = cross(p1 - p0, p2 - p0);
    float len = length(face);
    vec3 n_face = (len > 0.0) ? face / len : vec3(0.0);
    if (dot(n_face, v0.normal_world.xyz + v1.normal_world.xyz + v2.normal_world.xyz) < 0.0) {
        n_face = -n_face;
    }
    vec3 p_centroid = (p0 + p1 + p2) / 3.0;
    uint material = floatBitsToUint(v0.normal_world.w);
    flat_colors[tri] = vec4(illuminate(p_centroid, n_face, material), 1.0);
}

void main() {
    uint tri = linear_invocation_index();
    if (tri >= params.num_triangles) {
        return;
    }
    uint i0 = indices[3u * tri];
    uint i1 = indices[3u * tri + 1u];
    uint i2 = indices[3u * tri + 2u];
    if (uses_shading(SHADING_FLAT) && instances[vertices_in[i0].instance].info.x == SHADING_FLAT) {
        flat_colour(tri, i0, i1, i2);
    }
    vec4 c0 = vertices_out[i0].clip;
    vec4 c1 = vertices_out[i1].clip;
    vec4 c2 = vertices_out[i2].clip;
    if (!is_finite(c0) || !is_finite(c1) || !is_finite(c2)) {
        write_empty(tri, tri);
        atomicAdd(counters[COUNTER_CULLED_OFFSCREEN], 1u);
        return;
    }
    // Trivial reject: all three outside one plane of the view volume.
    bool outside = (c0.x < -c0.w && c1.x < -c1.w && c2.x < -c2.w)
        || (c0.x > c0.w && c1.x > c1.w && c2.x > c2.w)
        || (c0.y < -c0.w && c1.y < -c1.w && c2.y < -c2.w)
        || (c0.y > c0.w && c1.y > c1.w && c2.y > c2.w)
        || (c0.z < 0.0 && c1.z < 0.0 && c2.z < 0.0)
        || (c0.z > c0.w && c1.z > c1.w && c2.z > c2.w);
    if (outside) {
        write_empty(tri, tri);
        atomicAdd(counters[COUNTER_CULLED_OFFSCREEN], 1u);
        return;
    }
    bool needs_clip = false;
    CLIP_VEC d0 = CLIP_VEC(c0);
    CLIP_VEC d1 = CLIP_VEC(c1);
    CLIP_VEC d2 = CLIP_VEC(c2);
    for (uint plane = 0u; plane < 6u; plane++) {
        needs_clip = needs_clip || plane_distance(d0, plane) < 0.0 || plane_distance(d1, plane) < 0.0
            || plane_distance(d2, plane) < 0.0;
    }
#ifdef CLIP_F64
    if (needs_clip) {
        // The same transform as vertex.comp, in f64.
        dmat4 to_clip = dmat4(params.world_rel_to_clip);
        d0 = to_clip * dvec4(dvec3(vertices_out[i0].world_rel.xyz), 1.0);
        d1 = to_clip * dvec4(dvec3(vertices_out[i1].world_rel.xyz), 1.0);
        d2 = to_clip * dvec4(dvec3(vertices_out[i2].world_rel.xyz), 1.0);
    }
#endif
    CLIP_VEC poly[MAX_POLY];
    poly[0] = d0;
    poly[1] = d1;
    poly[2] = d2;
    uint count = 3u;
    if (needs_clip) {
        // Sutherland–Hodgman against the six planes; the pieces go after the originals.
        write_empty(tri, tri);
        atomicAdd(counters[COUNTER_CLIPPED], 1u);
        CLIP_VEC next[MAX_POLY];
        [[dont_unroll]] for (uint plane = 0u; plane < 6u; plane++) {
            uint out_count = 0u;
            [[dont_unroll]] for (uint i = 0u; i < count; i++) {
                CLIP_VEC a = poly[i];
                CLIP_VEC b = poly[(i + 1u) % count];
                CLIP_FLOAT da = plane_distance(a, plane);
                CLIP_FLOAT db = plane_distance(b, plane);
                if (da >= 0.0 && out_count < MAX_POLY) {
                    next[out_count++] = a;
                }
                if ((da >= 0.0) != (db >= 0.0) && out_count < MAX_POLY) {
                    CLIP_FLOAT t = da / (da - db);
                    next[out_count++] = a + t * (b - a);
                }
            }
            count = out_count;
            [[dont_unroll]] for (uint i = 0u; i < count; i++) {
                poly[i] = next[i];
            }
        }
    }
    // One call site of emit(): the triangle itself, or the fan (q0, q_i, q_i+1) of its pieces.
    [[dont_unroll]] for (uint i = 1u; i + 1u < count; i++) {
        uint record_index = tri;
        if (needs_clip) {
            uint slot = atomicAdd(counters[COUNTER_PIECES], 1u);
            if (slot >= params.piece_capacity) {
                continue;
            }
            record_index = params.num_triangles + slot;
        }
        emit(record_index, params.triangle_base + tri, poly[0], poly[i], poly[i + 1u], needs_clip);
    }
}
