// Shared declarations of the graphics-pipeline shaders (graphics.vert, graphics*.frag): the
// scene inputs read by vertex pulling (the same buffers, at the same bindings, as the compute
// kernels' bindings 0..5), the illumination model of lighting.glsl, and the vertex transform
// of vertex.comp. No compute-only declaration is pulled in.

#include "types.glsl"

layout(std430, set = 0, binding = 0) readonly buffer FrameParamsBuf { FrameParams params; };
layout(std430, set = 0, binding = 1) readonly buffer VertexInBuf { VertexIn vertices_in[]; };
layout(std430, set = 0, binding = 2) readonly buffer InstanceBuf { Instance instances[]; };
layout(std430, set = 0, binding = 3) readonly buffer MaterialBuf { Material materials[]; };
layout(std430, set = 0, binding = 4) readonly buffer LightBuf { Light lights[]; };
layout(std430, set = 0, binding = 5) readonly buffer IndexBuf { uint indices[]; };

#include "lighting.glsl"

// What vertex.comp computes for one vertex (docs/RULES.md §1), with the same expressions.
struct TransformedVertex {
    vec4 clip;
    vec3 p_world_rel;
    float view_depth;
    vec3 n_world;            // unit, or zero when the object normal is zero
    uint material;
    uint instance;
};

TransformedVertex transform_vertex(uint index) {
    VertexIn vin = vertices_in[index];
    Instance inst = instances[vin.instance];
    TransformedVertex v;
    v.p_world_rel = (inst.object_to_world_rel * vec4(vin.position_object, 1.0)).xyz;
    vec3 n_world = mat3(inst.normal_to_world) * vin.normal_object;
    float n_len = length(n_world);
    v.n_world = (n_len > 0.0) ? n_world / n_len : vec3(0.0);
    v.view_depth = dot(v.p_world_rel, params.forward_world.xyz);
    v.clip = params.world_rel_to_clip * vec4(v.p_world_rel, 1.0);
    v.material = vin.material;
    v.instance = vin.instance;
    return v;
}

// The shading model of an instance; a constant when the scene uses only one.
uint shading_model_of_instance(uint instance) {
    if (SHADING_MASK == (1u << SHADING_FLAT)) return SHADING_FLAT;
    if (SHADING_MASK == (1u << SHADING_GOURAUD)) return SHADING_GOURAUD;
    if (SHADING_MASK == (1u << SHADING_PHONG)) return SHADING_PHONG;
    return instances[instance].info.x;
}

// Interface between the stages. Locations 0..3 and 6 are interpolated perspective-correct,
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
