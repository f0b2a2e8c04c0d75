#version 460
// Clipping: the triangles setup.comp listed as crossing a plane of the clip volume (near,
// far, or the guard band |x|, |y| <= GUARD_BAND w), cut by Sutherland–Hodgman against the
// six planes; the pieces (a fan of the clipped polygon) are set up after the original
// triangles, up to the piece capacity. An indirect dispatch of one workgroup for every
// LINEAR_GROUP_SIZE listed triangles (setup counts them, up to CLIP_MAX_GROUPS, which stride
// over a longer list), so a frame with nothing to clip launches none. Each piece is counted in
// the tiles it overlaps, as setup counts the triangles.
// Built twice (build.rs): plain, and with CLIP_F64 for devices with shaderFloat64, where the
// clip coordinates are recomputed, clipped, projected and snapped in f64: clip coordinates
// of vertices ~1e7 away are only good to about ±0.5 in f32, too coarse to place a cut at the
// near plane (w = near).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#ifdef CLIP_F64
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#define CLIP_VEC dvec4
#define CLIP_FLOAT double
#else
#define CLIP_VEC vec4
#define CLIP_FLOAT float
#endif
#include "common.glsl"

layout(local_size_x = LINEAR_GROUP_SIZE) in;

#define EMIT_VEC CLIP_VEC
#define EMIT_FLOAT CLIP_FLOAT
#include "setup_emit.glsl"
// Up to seven pieces of one triangle are counted one after another by one invocation, each
// possibly spanning the frame: 32 tiles a step keep them all under llvmpipe's cap on loop
// iterations (binning.glsl).
#define LARGE_RECORD_TILES_PER_STEP 32
#include "binning.glsl"

const uint MAX_POLY = 9u;

void clip_and_emit(uint tri) {
    uvec3 corner = load_triangle(tri);
    uint i0 = corner.x;
    uint i1 = corner.y;
    uint i2 = corner.z;
#ifdef CLIP_F64
    // The same transform as vertex.comp, in f64.
    dmat4 to_clip = dmat4(params.world_rel_to_clip);
    CLIP_VEC d0 = to_clip * dvec4(dvec3(vertices_out[i0].world_rel.xyz), 1.0);
    CLIP_VEC d1 = to_clip * dvec4(dvec3(vertices_out[i1].world_rel.xyz), 1.0);
    CLIP_VEC d2 = to_clip * dvec4(dvec3(vertices_out[i2].world_rel.xyz), 1.0);
#else
    CLIP_VEC d0 = vertices_out[i0].clip;
    CLIP_VEC d1 = vertices_out[i1].clip;
    CLIP_VEC d2 = vertices_out[i2].clip;
#endif
    CLIP_VEC poly[MAX_POLY];
    poly[0] = d0;
    poly[1] = d1;
    poly[2] = d2;
    uint count = 3u;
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
    // The fan (q0, q_i, q_i+1) of the pieces.
    [[dont_unroll]] for (uint i = 1u; i + 1u < count; i++) {
        uint slot = atomicAdd(counters[COUNTER_PIECES], 1u);
        if (slot >= params.piece_capacity) {
            continue;
        }
        TriRecord rec;
        uint reason = set_up(params.triangle_base + tri, poly[0], poly[i], poly[i + 1u], rec);
        rec.bin = bin_record(rec);
        store_record(params.num_triangles + slot, rec, reason == SETUP_KEPT);
        if (reason != SETUP_KEPT) {
            atomicAdd(counters[reason], 1u);
        }
    }
}

void main() {
    uint listed = counters[COUNTER_CLIPPED];
    uint stride = gl_NumWorkGroups.x * LINEAR_GROUP_SIZE;
    for (uint k = gl_GlobalInvocationID.x; k < listed; k += stride) {
        clip_and_emit(clip_list[k]);
    }
}
