#version 460
// Triangle setup: one invocation per triangle. Trivial reject; a triangle that crosses a
// plane of the clip volume (near, far, or the guard band) is listed for setup_clip.comp and
// leaves an empty record here; every other triangle is projected and snapped in f32 and set
// up (setup_emit.glsl) and counted in the tiles it overlaps (binning.glsl); and, for flat
// shading, the one colour of the triangle.
// Rules: docs/RULES.md §2–§5, §7. (Clipping is a kernel of its own because llvmpipe runs
// both sides of a branch under a mask: inlined here, the rarely taken clipping loops cost
// every triangle.)
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_EXT_control_flow_attributes : require
#include "common.glsl"
#include "lighting.glsl"

layout(local_size_x = LINEAR_GROUP_SIZE) in;

// Only the flat colours (src/raster/constants.rs, SPEC_FLAT_COLOURS_ONLY).
layout(constant_id = SPEC_FLAT_COLOURS_ONLY) const bool FLAT_COLOURS_ONLY = false;

#define EMIT_VEC vec4
#define EMIT_FLOAT float
#include "setup_emit.glsl"
#include "polygon_flat.glsl"
#include "binning.glsl"

bool is_finite(vec4 v) {
    return !any(isnan(v)) && !any(isinf(v));
}

void flat_colour(uint tri, uint i0, uint i1, uint i2) {
    if (POLYGON_FLAT) {
        uvec2 polygon = load_polygon(tri);
        if (polygon.y != 0u) {
            flat_colors[tri] = vec4(polygon_flat_colour(polygon), 1.0);   // one per polygon
            return;
        }
    }
    VertexOut v0 = load_vertex_out(i0);
    VertexOut v1 = load_vertex_out(i1);
    VertexOut v2 = load_vertex_out(i2);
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
    vec3 colour = (vertex_colour(i0) + vertex_colour(i1) + vertex_colour(i2)) / 3.0;
    flat_colors[tri] = vec4(illuminate(p_centroid, n_face, material, colour), 1.0);
}

// The culled reasons, a byte each in count_culled's sum.
const uint CULLED_REASONS[4] = uint[4](COUNTER_CULLED_ZERO_AREA, COUNTER_CULLED_BACK,
    COUNTER_CULLED_OFFSCREEN, COUNTER_CULLED_NO_SAMPLE);

// Adds the subgroup's culled triangles to the counts of their reasons: one atomic per reason
// that occurs, by one lane. (An atomic per culled lane on the one counter of its reason
// kept that cache line moving between the cores, and in a frame whose back faces are culled
// half the triangles take it; docs/PERFORMANCE.md, tenth round.) A subgroup has at most 128
// lanes, so each byte of the sum holds its count.
void count_culled(uint reason) {
    uint one = 0u;
    [[unroll]] for (uint k = 0u; k < 4u; k++) {
        one |= (reason == CULLED_REASONS[k]) ? (1u << (8u * k)) : 0u;
    }
    uint counts = subgroupAdd(one);
    if (counts != 0u && subgroupElect()) {
        [[unroll]] for (uint k = 0u; k < 4u; k++) {
            uint n = (counts >> (8u * k)) & 0xFFu;
            if (n != 0u) {
                atomicAdd(counters[CULLED_REASONS[k]], n);
            }
        }
    }
}

void main() {
    uint tri = linear_invocation_index();
    if (tri >= params.num_triangles) {
        return;
    }
    uvec3 corner = load_triangle(tri);
    uint i0 = corner.x;
    uint i1 = corner.y;
    uint i2 = corner.z;
    if (uses_shading(SHADING_FLAT) && shading_model_of_instance(instance_of_vertex(i0)) == SHADING_FLAT) {
        flat_colour(tri, i0, i1, i2);
    }
    if (FLAT_COLOURS_ONLY) {
        return;   // the shade phase of a chunked frame: its records are already binned
    }
    vec4 c0 = load_clip(i0);
    vec4 c1 = load_clip(i1);
    vec4 c2 = load_clip(i2);
    uint reason = SETUP_KEPT;
    if (!is_finite(c0) || !is_finite(c1) || !is_finite(c2)) {
        reason = COUNTER_CULLED_OFFSCREEN;
        c0 = c1 = c2 = vec4(0.0, 0.0, 0.0, 1.0);   // keeps the arithmetic below finite
    }
    // Trivial reject: all three outside one plane of the view volume.
    bool outside = (c0.x < -c0.w && c1.x < -c1.w && c2.x < -c2.w)
        || (c0.x > c0.w && c1.x > c1.w && c2.x > c2.w)
        || (c0.y < -c0.w && c1.y < -c1.w && c2.y < -c2.w)
        || (c0.y > c0.w && c1.y > c1.w && c2.y > c2.w)
        || (c0.z < 0.0 && c1.z < 0.0 && c2.z < 0.0)
        || (c0.z > c0.w && c1.z > c1.w && c2.z > c2.w);
    if (reason == SETUP_KEPT && outside) {
        reason = COUNTER_CULLED_OFFSCREEN;
    }
    bool needs_clip = false;
    for (uint plane = 0u; plane < 6u; plane++) {
        needs_clip = needs_clip || plane_distance(c0, plane) < 0.0 || plane_distance(c1, plane) < 0.0
            || plane_distance(c2, plane) < 0.0;
    }
    if (reason == SETUP_KEPT && needs_clip) {
        // setup_clip.comp cuts it into pieces that go after the originals.
        reason = COUNTER_CLIPPED;
    }
    TriRecord rec;
    uint setup_reason = set_up(params.triangle_base + tri, c0, c1, c2, rec);
    if (reason == SETUP_KEPT) {
        reason = setup_reason;
    } else {
        rec = empty_record(params.triangle_base + tri);
    }
    rec.bin = bin_record(rec);
    store_record(tri, rec, reason == SETUP_KEPT);
    if (reason == COUNTER_CLIPPED) {
        uint slot = atomicAdd(counters[COUNTER_CLIPPED], 1u);
        clip_list[slot] = tri;
        // One clip workgroup for every LINEAR_GROUP_SIZE listed triangles (they stride
        // over the list past CLIP_MAX_GROUPS).
        if (slot % LINEAR_GROUP_SIZE == 0u && slot < CLIP_MAX_GROUPS * LINEAR_GROUP_SIZE) {
            atomicAdd(raster_dispatch[CLIP_DISPATCH_WORD], 1u);
        }
    }
    count_culled(reason);
}
