#version 460
// Vertex pass: one invocation per vertex. Object → camera-relative world → clip space,
// world normal, view depth; and, for Gouraud, the lit colour at the vertex.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "lighting.glsl"

layout(local_size_x = LINEAR_GROUP_SIZE) in;

void main() {
    uint index = linear_invocation_index();
    if (index >= params.num_vertices) {
        return;
    }
    VertexIn vin = vertices_in[index];
    Instance inst = instances[vin.instance];
    vec3 p_world_rel = (inst.object_to_world_rel * vec4(vin.position_object, 1.0)).xyz;
    vec3 n_world = mat3(inst.normal_to_world) * vin.normal_object;
    float n_len = length(n_world);
    n_world = (n_len > 0.0) ? n_world / n_len : vec3(0.0);
    float view_depth = dot(p_world_rel, params.forward_world.xyz);

    VertexOut vout;
    vout.clip = params.world_rel_to_clip * vec4(p_world_rel, 1.0);
    vout.world_rel = vec4(p_world_rel, view_depth);
    vout.normal_world = vec4(n_world, uintBitsToFloat(vin.material));
    vout.gouraud = vec4(0.0);
    if (uses_shading(SHADING_GOURAUD) && inst.info.x == SHADING_GOURAUD) {
        vout.gouraud = vec4(illuminate(p_world_rel, n_world, vin.material), 1.0);
    }
    vertices_out[index] = vout;
}
