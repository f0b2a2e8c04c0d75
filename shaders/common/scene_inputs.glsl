// The scene inputs (bindings 0..6, numbered in src/raster/constants.rs) and the vertex
// transform of docs/RULES.md §1, shared by the compute kernels (through compute/common.glsl)
// and the graphics shaders (through graphics/graphics_common.glsl). Needs types.glsl.

// The frame parameters are a uniform block (src/gpu/mod.rs, UNIFORM_BLOCK_BINDING): every
// kernel reads them at offsets all lanes share. std140 lays FrameParams out as std430 does
// (no arrays, every vec4 16-byte aligned).
// The compute kernels' block also carries the first material and the first
// MAX_UNIFORM_LIGHTS lights (SCENE_UNIFORM_TAIL; src/raster/layout.rs, GpuUniformBlock).
#ifdef SCENE_UNIFORM_TAIL
layout(std140, set = 0, binding = BINDING_PARAMS) uniform FrameParamsBuf {
    FrameParams params;
    Material uniform_first_material;
    Light uniform_lights[MAX_UNIFORM_LIGHTS];
};
#else
layout(std140, set = 0, binding = BINDING_PARAMS) uniform FrameParamsBuf { FrameParams params; };
#endif
layout(std430, set = 0, binding = BINDING_VERTICES_IN) readonly buffer VertexInBuf { VertexIn vertices_in[]; };
layout(std430, set = 0, binding = BINDING_INSTANCES) readonly buffer InstanceBuf { Instance instances[]; };
layout(std430, set = 0, binding = BINDING_MATERIALS) readonly buffer MaterialBuf { Material materials[]; };
layout(std430, set = 0, binding = BINDING_LIGHTS) readonly buffer LightBuf { Light lights[]; };
// Three indices a triangle for the graphics pipeline; the compute kernels' index buffer pads
// each triangle to four words and reads it through load_triangle (compute/common.glsl).
layout(std430, set = 0, binding = BINDING_INDICES) readonly buffer IndexBuf { uint indices[]; };
// rgb, 1 per vertex; read only when VERTEX_COLORS (otherwise a placeholder).
layout(std430, set = 0, binding = BINDING_VERTEX_COLORS) readonly buffer VertexColorBuf { vec4 vertex_colors[]; };

// One vertex transformed: object → camera-relative world → clip space, world normal, view depth.
struct TransformedVertex {
    vec4 clip;
    vec3 p_world_rel;
    float view_depth;
    vec3 n_world;            // unit, or zero when the object normal is zero
    uint material;
    uint instance;
    vec3 colour;             // the vertex colour; 1 without VERTEX_COLORS
};

// LOAD_VERTEX_IN(i) / LOAD_INSTANCE(i): how the including shaders read their inputs (the
// compute kernels through texel views, see compute/common.glsl; the graphics shaders from
// the storage buffers).
#ifndef LOAD_VERTEX_IN
#define LOAD_VERTEX_IN(i) vertices_in[i]
#endif
#ifndef LOAD_INSTANCE
#define LOAD_INSTANCE(i) instances[i]
#endif
#ifndef LOAD_VERTEX_COLOR
#define LOAD_VERTEX_COLOR(i) vertex_colors[i].xyz
#endif

// The colour of vertex `index`: its own with VERTEX_COLORS, else 1 (the material's colour).
vec3 vertex_colour(uint index) {
    return VERTEX_COLORS ? LOAD_VERTEX_COLOR(index) : vec3(1.0);
}

// Vertex `index` under the camera's forward axis and world-to-clip transform (passed in, so a
// kernel may read them once for many vertices: shaders/compute/group_uniforms.glsl).
TransformedVertex transform_vertex_with(uint index, vec3 forward_world, mat4 world_rel_to_clip) {
    VertexIn vin = LOAD_VERTEX_IN(index);
    Instance inst = LOAD_INSTANCE(vin.instance);
    TransformedVertex v;
    v.p_world_rel = (inst.object_to_world_rel * vec4(vin.position_object, 1.0)).xyz;
    vec3 n_world = mat3(inst.normal_to_world) * vin.normal_object;
    float n_len = length(n_world);
    v.n_world = (n_len > 0.0) ? n_world / n_len : vec3(0.0);
    v.view_depth = dot(v.p_world_rel, forward_world);
    v.clip = world_rel_to_clip * vec4(v.p_world_rel, 1.0);
    v.material = vin.material;
    v.instance = vin.instance;
    v.colour = vertex_colour(index);
    return v;
}

TransformedVertex transform_vertex(uint index) {
    return transform_vertex_with(index, params.forward_world.xyz, params.world_rel_to_clip);
}
