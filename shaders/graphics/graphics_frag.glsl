// Body of the graphics backend's fragment shaders; the including file defines
// GRAPHICS_KEEP_LINEAR to also write the unquantized colour. The fixed-function rasterizer
// gives coverage (8 subpixel bits, top-left rule), depth (LESS, in primitive order: the lower
// triangle id wins a tie) and the barycentric interpolation of docs/RULES.md §6; this
// shades as shade.comp does (§7).

#include "graphics_common.glsl"

layout(location = VARYING_WORLD_REL) in vec3 in_world_rel;
layout(location = VARYING_VIEW_DEPTH) in float in_view_depth;
layout(location = VARYING_NORMAL) in vec3 in_normal;
layout(location = VARYING_GOURAUD) in vec3 in_gouraud;
layout(location = VARYING_FLAT_COLOUR) flat in vec3 in_flat_colour;
layout(location = VARYING_TRIANGLE) flat in uvec3 in_triangle;   // id, material, model
layout(location = VARYING_CLIP_W) in float in_clip_w;
layout(location = VARYING_VERTEX_COLOUR) in vec3 in_vertex_colour;

layout(location = 0) out vec4 out_colour;      // R8G8B8A8_UNORM
layout(location = 1) out uint out_visibility;  // R32_UINT
#ifdef GRAPHICS_KEEP_LINEAR
layout(location = 2) out vec4 out_linear;      // R32G32B32A32_SFLOAT
#endif

// The unit face normal of triangle `tri` (original vertex order), as shade.comp uses it when
// the interpolated normal vanishes.
vec3 face_normal(uint tri) {
    vec3 p0 = transform_vertex(indices[3u * tri]).p_world_rel;
    vec3 p1 = transform_vertex(indices[3u * tri + 1u]).p_world_rel;
    vec3 p2 = transform_vertex(indices[3u * tri + 2u]).p_world_rel;
    return normalize(cross(p1 - p0, p2 - p0));
}

// docs/RULES.md §6's fallback when the weights are not finite: b = (1/3, 1/3, 1/3).
void centroid_inputs(uint tri, uint model, out vec3 world_rel, out float view_depth,
    out vec3 normal, out vec3 gouraud, out vec3 colour) {
    TransformedVertex v0 = transform_vertex(indices[3u * tri]);
    TransformedVertex v1 = transform_vertex(indices[3u * tri + 1u]);
    TransformedVertex v2 = transform_vertex(indices[3u * tri + 2u]);
    const float b = 1.0 / 3.0;
    world_rel = b * v0.p_world_rel + b * v1.p_world_rel + b * v2.p_world_rel;
    view_depth = b * v0.view_depth + b * v1.view_depth + b * v2.view_depth;
    normal = b * v0.n_world + b * v1.n_world + b * v2.n_world;
    colour = b * v0.colour + b * v1.colour + b * v2.colour;
    gouraud = vec3(0.0);
    if (uses_shading(SHADING_GOURAUD) && model == SHADING_GOURAUD) {
        gouraud = b * illuminate(v0.p_world_rel, v0.n_world, v0.material, v0.colour)
            + b * illuminate(v1.p_world_rel, v1.n_world, v1.material, v1.colour)
            + b * illuminate(v2.p_world_rel, v2.n_world, v2.material, v2.colour);
    }
}

void main() {
    uint model = in_triangle.z;
    if (SHADING_MASK == (1u << SHADING_FLAT)) model = SHADING_FLAT;
    if (SHADING_MASK == (1u << SHADING_GOURAUD)) model = SHADING_GOURAUD;
    if (SHADING_MASK == (1u << SHADING_PHONG)) model = SHADING_PHONG;
    vec3 world_rel = in_world_rel;
    float view_depth = in_view_depth;
    vec3 normal = in_normal;
    vec3 gouraud = in_gouraud;
    vec3 vcolour = in_vertex_colour;
    if (AFFINE) {
        // Perspective-correct f·w over perspective-correct w: the affine weights.
        world_rel /= in_clip_w;
        view_depth /= in_clip_w;
        normal /= in_clip_w;
        gouraud /= in_clip_w;
        vcolour /= in_clip_w;
        if (!(in_clip_w > 0.0) || isinf(in_clip_w)) {
            centroid_inputs(in_triangle.x, model, world_rel, view_depth, normal, gouraud, vcolour);
        }
    }
    vec3 intensity;
    if (model == SHADING_FLAT) {
        intensity = in_flat_colour;
    } else if (model == SHADING_GOURAUD) {
        intensity = gouraud;
    } else {
        vec3 n = normal;
        float n_len = length(n);
        if (n_len > 0.0) {
            n /= n_len;
        } else {
            n = face_normal(in_triangle.x);
        }
        intensity = illuminate(world_rel, n, in_triangle.y, vcolour);
    }
    vec3 colour = clamp(apply_depth_cue(intensity, view_depth), 0.0, 1.0);
    out_colour = vec4(colour, 1.0);
    out_visibility = in_triangle.x;
#ifdef GRAPHICS_KEEP_LINEAR
    out_linear = vec4(colour, 1.0);
#endif
}
