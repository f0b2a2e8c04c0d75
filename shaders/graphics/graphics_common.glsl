// Shared declarations of the graphics-pipeline shaders (graphics.vert, graphics*.frag): the
// scene inputs read by vertex pulling and the vertex transform (common/scene_inputs.glsl,
// shared with the compute kernels), the illumination model of lighting.glsl. No
// compute-only declaration is pulled in.

#include "types.glsl"

#include "scene_inputs.glsl"
#include "lighting.glsl"

// The shading model of an instance; a constant when the scene uses only one.
uint shading_model_of_instance(uint instance) {
    if (SHADING_MASK == (1u << SHADING_FLAT)) return SHADING_FLAT;
    if (SHADING_MASK == (1u << SHADING_GOURAUD)) return SHADING_GOURAUD;
    if (SHADING_MASK == (1u << SHADING_PHONG)) return SHADING_PHONG;
    return instances[instance].info.x;
}

// Interface between the stages. Locations 0..3, 6 and 7 are interpolated perspective-correct,
// 4 and 5 are per triangle. For affine interpolation (AFFINE) the vertex shader outputs
// f·w and w (location 6) and the fragment shader divides: with perspective-correct weights
// λ_i / Σλ that gives Σ λ_i w_i f_i / Σ λ_i w_i, which is docs/RULES.md §6's affine weight,
// also for triangles the rasterizer clips (its clipper interpolates these outputs in clip
// space). `noperspective` is not used: lavapipe 22.3 clips noperspective outputs
// differently from screen-linear interpolation of the original triangle.
#define VARYING_WORLD_REL 0
#define VARYING_VIEW_DEPTH 1
#define VARYING_NORMAL 2
#define VARYING_GOURAUD 3
#define VARYING_FLAT_COLOUR 4
#define VARYING_TRIANGLE 5
#define VARYING_CLIP_W 6
#define VARYING_VERTEX_COLOUR 7
