#version 460
// Vertex pass: object → camera-relative world → clip space, world normal, view depth; and,
// for Gouraud, the lit colour at the vertex. Each invocation walks VERTEX_STEPS vertices (a
// workgroup covers LINEAR_GROUP_SIZE consecutive ones, a SIMD row of consecutive vertices
// per step), so that what they all read from the uniform block (the transforms' parameters,
// the material, the lights) is read once (group_uniforms.glsl).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "group_uniforms.glsl"
#include "lighting.glsl"

// One SIMD row of lavapipe at 256 bits.
const uint VERTEX_LANES = 8u;
const uint VERTEX_STEPS = LINEAR_GROUP_SIZE / VERTEX_LANES;
layout(local_size_x = VERTEX_LANES) in;

void main() {
    read_group_uniforms();
    uint first = linear_invocation_index();   // the workgroup's first vertex + this lane
    for (uint step = 0u; step < VERTEX_STEPS; step++) {
        uint index = first + step * VERTEX_LANES;
        if (index >= params.num_vertices) {
            break;
        }
        TransformedVertex v = transform_vertex_with(index, params.forward_world.xyz, params.world_rel_to_clip);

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
}
