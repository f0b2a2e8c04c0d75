// Specialization constants and the std430 input structs (mirrored in src/raster/layout.rs),
// shared by the compute kernels (through common.glsl) and the graphics shaders
// (through graphics_common.glsl). Declarations only: no bindings, no extensions.

// ---- specialization constants: a scene pays only for the terms it uses ----
layout(constant_id = SPEC_SHADING_MASK) const uint SHADING_MASK = 7u;      // bit 0 flat, 1 Gouraud, 2 Phong
layout(constant_id = SPEC_NUM_LIGHTS) const uint NUM_LIGHTS = 1u;
layout(constant_id = SPEC_HAS_ATTENUATION) const bool HAS_ATTENUATION = true;
layout(constant_id = SPEC_HAS_SPECULAR) const bool HAS_SPECULAR = true;
layout(constant_id = SPEC_HAS_DEPTH_CUE) const bool HAS_DEPTH_CUE = false;
layout(constant_id = SPEC_AFFINE) const bool AFFINE = false;
layout(constant_id = SPEC_COUNT_COVERAGE) const bool COUNT_COVERAGE = false;
// The frame is drawn in several chunks (src/raster/constants.rs, SPEC_CHUNKED).
layout(constant_id = SPEC_CHUNKED) const bool CHUNKED = false;
layout(constant_id = SPEC_KEEP_LINEAR) const bool KEEP_LINEAR = false;
layout(constant_id = SPEC_CULL_BACK) const bool CULL_BACK = false;
// The scene has exactly one material: it is read from a constant index (one load for every
// lane) instead of the index each vertex carries.
layout(constant_id = SPEC_ONE_MATERIAL) const bool ONE_MATERIAL = false;
// Some mesh has per-vertex colours (binding BINDING_VERTEX_COLORS): a vertex colour scales
// k_a O_d and k_d O_d (docs/RULES.md §7). Off: every colour is the constant 1 and folds away.
layout(constant_id = SPEC_VERTEX_COLORS) const bool VERTEX_COLORS = false;
// Colour maps (docs/RULES.md §7a): some textured material on a mesh with UVs; some checker
// material. Off: shade never reads the UV or surface bindings.
layout(constant_id = SPEC_TEXTURED) const bool TEXTURED = false;
layout(constant_id = SPEC_CHECKER) const bool CHECKER = false;
// Orthographic camera: V = -forward in the lighting, the depth buffer is linear in view depth.
layout(constant_id = SPEC_ORTHOGRAPHIC) const bool ORTHOGRAPHIC = false;
// Shade also writes the view depth and shading normal of each pixel (binding BINDING_GEOMETRY).
layout(constant_id = SPEC_KEEP_GEOMETRY) const bool KEEP_GEOMETRY = false;
// The frame is a window of a larger image (FrameParams.image_window); off, the window is
// the whole image and its offsets fold away.
layout(constant_id = SPEC_WINDOWED) const bool WINDOWED = false;
// Shade reads a pixel's triangle once for a run of rows (src/raster/constants.rs,
// SPEC_REUSE_ROW_TRIANGLES; shade_pixel.glsl, shade_tile_column).
layout(constant_id = SPEC_REUSE_ROW_TRIANGLES) const bool REUSE_ROW_TRIANGLES = false;

const uint SHADING_FLAT = 0u;
const uint SHADING_GOURAUD = 1u;
const uint SHADING_PHONG = 2u;
bool uses_shading(uint model) { return (SHADING_MASK & (1u << model)) != 0u; }

struct FrameParams {
    mat4 world_rel_to_clip;
    vec4 forward_world;      // xyz: unit view direction
    vec4 ambient;            // I_a
    vec4 background;
    vec4 depth_cue_planes;   // front, back, s_f, s_b
    vec4 depth_cue_color;
    uint width;
    uint height;
    uint tiles_x;
    uint tiles_y;
    uint num_vertices;
    uint num_triangles;
    uint piece_capacity;
    uint list_capacity;
    // Chunked frames (meshes larger than one storage buffer): this chunk's triangles are
    // ids triangle_base .. triangle_base + num_triangles - 1 of the whole scene; shade
    // lights the pixels whose visible id is in [shade_begin, shade_end). frame_flags: the
    // FRAME_* bits of src/raster/constants.rs (background, which tiles shade visits,
    // whether raster starts from the visibility an earlier chunk left).
    uint triangle_base;
    uint shade_begin;
    uint shade_end;
    uint frame_flags;
    // The pixel ray in camera-relative world space: forward_world + x_ndc ray_right +
    // y_ndc ray_down reaches view depth 1; clip_range: near, far, and the depth window of
    // the records' depth levels (z: its lowest depth, w: levels per unit depth; common.glsl,
    // depth_level). With
    // ORTHOGRAPHIC the point at view depth d is d forward_world + x_ndc ray_right +
    // y_ndc ray_down.
    vec4 ray_right;
    vec4 ray_down;
    vec4 clip_range;
    // This frame is the window of an image_window.z × image_window.w image whose first
    // pixel is (image_window.x, image_window.y) (screen tiles, docs/RULES.md §9): the
    // viewport and the pixel centres are the whole image's; width, height are the window's.
    uvec4 image_window;
};

struct VertexIn {
    vec3 position_object;
    uint instance;
    vec3 normal_object;
    uint material;
};

struct Instance {
    mat4 object_to_world_rel;
    mat4 normal_to_world;
    uvec4 info;              // x: shading model
};

struct Material {
    vec4 ambient;            // k_a O_d
    vec4 diffuse;            // k_d O_d
    vec4 specular;           // xyz: k_s O_s, w: n
};

struct Light {
    vec4 position;           // xyz: camera-relative position (w = 1) or unit vector towards the light (w = 0)
    vec4 intensity;          // I_p
    vec4 attenuation;        // c1, c2, c3
};
