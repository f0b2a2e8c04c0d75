#version 460
// Vertex stage of the graphics backend. Non-indexed draw of 3 × triangles vertices: vertex
// 3t + k is corner k of original triangle t, pulled through the index buffer, so every
// triangle has its own three vertices and the provoking (first) one carries the triangle's
// per-triangle values: its id, material, shading model and, for flat shading, its colour,
// computed exactly as setup.comp does (face normal at the centroid, docs/RULES.md §7).
#extension GL_GOOGLE_include_directive : require
#include "graphics_common.glsl"

layout(location = VARYING_WORLD_REL) out vec3 out_world_rel;
layout(location = VARYING_VIEW_DEPTH) out float out_view_depth;
layout(location = VARYING_NORMAL) out vec3 out_normal;
layout(location = VARYING_GOURAUD) out vec3 out_gouraud;
layout(location = VARYING_FLAT_COLOUR) flat out vec3 out_flat_colour;
layout(location = VARYING_TRIANGLE) flat out uvec3 out_triangle;   // id, material, model
layout(location = VARYING_CLIP_W) out float out_clip_w;            // w when AFFINE, else 1
layout(location = VARYING_VERTEX_COLOUR) out vec3 out_colour;      // 1 without VERTEX_COLORS

vec3 flat_colour(uint tri) {
    TransformedVertex v0 = transform_vertex(indices[3u * tri]);
    TransformedVertex v1 = transform_vertex(indices[3u * tri + 1u]);
    TransformedVertex v2 = transform_vertex(indices[3u * tri + 2u]);
    vec3 p0 = v0.p_world_rel;
    vec3 p1 = v1.p_world_rel;
    vec3 p2 = v2.p_world_rel;
    vec3 face = cross(p1 - p0, p2 - p0);
    float len = length(face);
    vec3 n_face = (len > 0.0) ? face / len : vec3(0.0);
    if (dot(n_face, v0.n_world + v1.n_world + v2.n_world) < 0.0) {
        n_face = -n_face;
    }
    vec3 p_centroid = (p0 + p1 + p2) / 3.0;
    vec3 colour = (v0.colour + v1.colour + v2.colour) / 3.0;
    return illuminate(p_centroid, n_face, v0.material, colour);
}

void main() {
    uint corner_index = uint(gl_VertexIndex);
    uint tri = corner_index / 3u;
    TransformedVertex v = transform_vertex(indices[corner_index]);
    uint model = shading_model_of_instance(v.instance);
    gl_Position = v.clip;
    out_world_rel = v.p_world_rel;
    out_view_depth = v.view_depth;
    out_normal = v.n_world;
    out_colour = v.colour;
    out_gouraud = vec3(0.0);
    out_flat_colour = vec3(0.0);
    if (uses_shading(SHADING_GOURAUD) && model == SHADING_GOURAUD) {
        out_gouraud = illuminate(v.p_world_rel, v.n_world, v.material, v.colour);
    }
    // Only the provoking vertex's flat values reach the fragments.
    if (uses_shading(SHADING_FLAT) && model == SHADING_FLAT && corner_index == 3u * tri) {
        out_flat_colour = flat_colour(tri);
    }
    out_triangle = uvec3(tri, v.material, model);
    out_clip_w = 1.0;
    if (AFFINE) {
        float w = v.clip.w;
        out_world_rel *= w;
        out_view_depth *= w;
        out_normal *= w;
        out_colour *= w;
        out_gouraud *= w;
        out_clip_w = w;
    }
}
