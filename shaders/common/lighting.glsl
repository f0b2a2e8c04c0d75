// The illumination model of docs/RULES.md §7, in camera-relative world space (eye at the origin).
#extension GL_EXT_control_flow_attributes : require
// LOAD_MATERIAL(i): how the including shaders read material i (the compute kernels through
// their texel view, see common.glsl; the graphics shaders from the storage buffer).
#ifndef LOAD_MATERIAL
#define LOAD_MATERIAL(i) materials[i]
#endif
// SCENE_FIRST_MATERIAL, SCENE_LIGHT(i): where the scene's only material and light i are
// read (the compute kernels: their uniform block, see scene_inputs.glsl).
#ifndef SCENE_FIRST_MATERIAL
#define SCENE_FIRST_MATERIAL materials[0]
#endif
#ifndef SCENE_LIGHT
#define SCENE_LIGHT(i) lights[i]
#endif

// `factor_a`, `factor_d`: what scales k_a O_d and k_d O_d channel-wise at the point (the
// vertex colour times the texture or checker factor, docs/RULES.md §7a; 1 without
// VERTEX_COLORS, TEXTURED and CHECKER); k_s O_s is the material's.
vec3 illuminate_terms(vec3 p_world_rel, vec3 n_world, uint material_index, vec3 factor_a, vec3 factor_d) {
    Material m = ONE_MATERIAL ? SCENE_FIRST_MATERIAL : LOAD_MATERIAL(material_index);
    if (VERTEX_COLORS || TEXTURED || CHECKER) {
        m.ambient.xyz *= factor_a;
        m.diffuse.xyz *= factor_d;
    }
    // Towards the viewer: the eye, or along the view axis for an orthographic camera.
    vec3 v = ORTHOGRAPHIC ? -params.forward_world.xyz : normalize(-p_world_rel);
    vec3 intensity = params.ambient.xyz * m.ambient.xyz;
    // Unrolled, so that each light is read at constant offsets (and, in shade, from the copy
    // read once per tile). (Moving this loop's body into a function taking the light and
    // the material by value made Gouraud's vertex pass 10-20x slower on lavapipe and leaked
    // memory every frame: tests/batch_memory.rs.)
    [[unroll]] for (uint i = 0u; i < NUM_LIGHTS; i++) {
        Light light = SCENE_LIGHT(i);
        vec3 l;
        float f_att = 1.0;
        // A point light on the surface itself has no direction: skipped. (A flag, not a
        // `continue`: with one, lavapipe keeps the loop and reads the lights per lane.)
        bool has_direction = true;
        if (light.position.w != 0.0) {
            vec3 to_light = light.position.xyz - p_world_rel;
            float d = length(to_light);
            has_direction = d > 0.0;
            l = to_light / d;
            if (HAS_ATTENUATION) {
                vec3 c = light.attenuation.xyz;
                f_att = min(1.0, 1.0 / (c.x + c.y * d + c.z * d * d));
            }
        } else {
            l = light.position.xyz;
        }
        float n_dot_l = dot(n_world, l);
        if (has_direction && n_dot_l > 0.0) {
            vec3 term = m.diffuse.xyz * n_dot_l;
            if (HAS_SPECULAR) {
                vec3 r = 2.0 * n_world * n_dot_l - l;
                float r_dot_v = max(dot(r, v), 0.0);
                float n = m.specular.w;
                float spec = (n == 0.0) ? 1.0 : ((r_dot_v > 0.0) ? pow(r_dot_v, n) : 0.0);
                term += m.specular.xyz * spec;
            }
            intensity += f_att * light.intensity.xyz * term;
        }
    }
    return intensity;
}

// `colour`: the vertex colour at the point (1 without VERTEX_COLORS); it scales k_a O_d and
// k_d O_d channel-wise.
vec3 illuminate(vec3 p_world_rel, vec3 n_world, uint material_index, vec3 colour) {
    return illuminate_terms(p_world_rel, n_world, material_index, colour, colour);
}

// Atmospheric depth cue: I' = s_o I + (1 - s_o) I_dc, s_o linear in view depth between the planes.
vec3 apply_depth_cue(vec3 intensity, float view_depth) {
    if (!HAS_DEPTH_CUE) {
        return intensity;
    }
    vec4 planes = params.depth_cue_planes;
    float s_o;
    if (view_depth <= planes.x) {
        s_o = planes.z;
    } else if (view_depth >= planes.y) {
        s_o = planes.w;
    } else {
        s_o = planes.z + (planes.w - planes.z) * (view_depth - planes.x) / (planes.y - planes.x);
    }
    return s_o * intensity + (1.0 - s_o) * params.depth_cue_color.xyz;
}
