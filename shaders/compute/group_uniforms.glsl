// Copies of what every invocation of a workgroup reads alike: the frame parameters, the
// scene's first material and the lights of the uniform block. A kernel that includes this
// after common.glsl (and before lighting.glsl) and calls read_group_uniforms() once reads
// them through the macros below from these copies instead of from the uniform block:
// llvmpipe reads a uniform block as a gather with a bounds check per lane and component,
// every time the code reads it, so a kernel whose invocations walk several items (shade: the
// rows of a tile) reads it once for all of them. (In shade it had
// cost more than the lighting itself: 63 such gathers per row of a two-light Phong frame.)
#extension GL_EXT_control_flow_attributes : require
FrameParams uniform_params() { return params; }
FrameParams group_params;
Material group_material;
Light group_lights[MAX_UNIFORM_LIGHTS];
#define params group_params
#undef SCENE_FIRST_MATERIAL
#define SCENE_FIRST_MATERIAL group_material
#undef SCENE_LIGHT
#define SCENE_LIGHT(i) ((NUM_LIGHTS <= MAX_UNIFORM_LIGHTS) ? group_lights[i] : lights[i])

void read_group_uniforms() {
    group_params = uniform_params();
    group_material = uniform_first_material;
    if (NUM_LIGHTS <= MAX_UNIFORM_LIGHTS) {
        [[unroll]] for (uint i = 0u; i < NUM_LIGHTS; i++) {
            // At an offset lavapipe cannot fold (the dispatches are two-dimensional, so
            // gl_WorkGroupID.z is 0): a light read at a constant offset and tested in a branch
            // makes lavapipe compile the kernel again with the block's values inlined, and it
            // did so in every frame of the Gouraud vertex pass (docs/PERFORMANCE.md, ninth round).
            group_lights[i] = uniform_lights[i + gl_WorkGroupID.z];
        }
    }
}
