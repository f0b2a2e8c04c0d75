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
    TransformedVertex v = transform_vertex(index);

    VertexOut vout;
    vout.clip = v.clip;
    vout.world_rel = vec4(v.p_world_rel, v.view_depth);
    vout.normal_world = vec4(v.n_world, uintBitsToFloat(v.material));
    vout.gouraud = vec4(0.0);
    if (uses_shading(SHADING_GOURAUD) && shading_model_of_instance(v.instance) == SHADING_GOURAUD) {
        vout.gouraud = vec4(illuminate(v.p_world_rel, v.n_world, v.material, v.colour), 1.0);
    }
    vertices_out[index] = vout;
}
