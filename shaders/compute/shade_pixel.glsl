// Shade's per-pixel work (included by shade.comp and, for SHADE_IN_RASTER, raster.comp), after
// common.glsl, group_uniforms.glsl, lighting.glsl, surface.glsl and geometry_out.glsl.
#include "lanes.glsl"

// RGBA8 of a colour in [0, 1]: each channel floor(255 c + 0.5) in [0, 255], so r + 256 g + 65536 b is an
// integer below 2^24, exact in f32, and one conversion packs all three. (Through a signed
// integer, the same value: a CPU without an unsigned float conversion, AVX2, emulates uint()
// in six instructions.)
uint pack_rgba8(vec3 colour) {
    vec3 c = floor(colour * 255.0 + 0.5);
    return uint(int(c.r + 256.0 * c.g + 65536.0 * c.b)) | (255u << 24);
}

// The AND of the colours this invocation stored. Each has alpha 255, so bit 31 stays set and
// stored_colours_unset() is 0, which the kernels add to a count they report anyway. It is
// there to give the packed colours a use besides their store: with the store as their only
// use, LLVM moves the packing into llvmpipe's loop over the lanes of the store, where it runs
// lane by lane in scalar code, reading the channels back through memory (docs/PERFORMANCE.md,
// seventh round).
uint stored_colours = 0xFFFFFFFFu;

uint stored_colours_unset() {
    return (stored_colours >> 31u) ^ 1u;
}

uint shading_model_of(uint vertex_index) {
    // With one model in the scene the answer is a constant and the loads fold away.
    if (SHADING_MASK == (1u << SHADING_FLAT)) return SHADING_FLAT;
    if (SHADING_MASK == (1u << SHADING_GOURAUD)) return SHADING_GOURAUD;
    if (SHADING_MASK == (1u << SHADING_PHONG)) return SHADING_PHONG;
    return shading_model_of_instance(instance_of_vertex(vertex_index));
}

// Camera-relative world direction of the pixel ray, scaled to reach view depth 1.
vec3 pixel_ray(vec3 p_ndc) {
    return params.forward_world.xyz + p_ndc.x * params.ray_right.xyz + p_ndc.y * params.ray_down.xyz;
}

// View depth of a depth-buffer value (Vulkan: z = 0 at near, 1 at far).
float view_depth_of(float z) {
    float n = params.clip_range.x;
    float f = params.clip_range.y;
    if (ORTHOGRAPHIC) {
        return n + z * (f - n);   // z is linear in view depth
    }
    return n * f / (f - z * (f - n));
}

// The camera-relative point of the pixel at the depth-buffer value z.
vec3 pixel_point(vec3 p_ndc, float z) {
    if (ORTHOGRAPHIC) {
        return view_depth_of(z) * params.forward_world.xyz + p_ndc.x * params.ray_right.xyz
            + p_ndc.y * params.ray_down.xyz;
    }
    return pixel_ray(p_ndc) * view_depth_of(z);
}
#include "scanline.glsl"

// The colour (and the kept outputs) of pixel (px, py) of the image, from its visibility key.
// The window of the whole image this frame renders (a window's pixels are the image's).
uvec4 image_window() {
    return WINDOWED ? params.image_window : uvec4(0u, 0u, params.width, params.height);
}

// The x of the centres of pixel column `px` in the whole image's NDC (what shade_pixel takes:
// its callers walk a column's rows, and compute it once).
float pixel_ndc_x(uint px) {
    uvec4 window = image_window();
    return 2.0 * (float(int(px + window.x)) + 0.5) / float(int(window.z)) - 1.0;
}

// What shade reads of a pixel's triangle: its corners, their outputs, the three edge normals of
// its clip-space barycentrics and its flat colour. Loaded once for a run of rows whose pixels
// all lie on the triangles already loaded (shade_tile_column).
struct ShadeTriangle {
    uvec3 corner;
    VertexOut v0;
    VertexOut v1;
    VertexOut v2;
    vec3 cross12;   // cross(c1, c2): lambda.x = dot(cross12, p_ndc)
    vec3 cross20;
    vec3 cross01;
    vec3 flat_colour;
};

// The triangle shade lights at this pixel (relative to the frame's triangle base), or
// NO_SHADED_TRIANGLE: an empty pixel, or one another chunk of a chunked frame shades.
const uint NO_SHADED_TRIANGLE = 0xFFFFFFFFu;

// Whether a visibility key's words (id, depth bits) are the empty key's. Told by the id word,
// all ones only in the empty key, so that a kernel whose shading never reads the depth word
// does not have to carry it: raster's row keys.
bool empty_key(uvec2 key_words) {
    return key_words.x == 0xFFFFFFFFu;
}

uint shaded_triangle_of(uvec2 key_words) {
    bool empty = empty_key(key_words);
    bool mine = !empty && key_words.x >= params.shade_begin && key_words.x < params.shade_end;
    return mine ? key_words.x - params.triangle_base : NO_SHADED_TRIANGLE;
}

ShadeTriangle load_shade_triangle(uint tri) {
    ShadeTriangle t;
    t.corner = load_triangle(tri);
    t.v0 = load_vertex_out(t.corner.x);
    t.v1 = load_vertex_out(t.corner.y);
    t.v2 = load_vertex_out(t.corner.z);
    vec3 c0 = t.v0.clip.xyw;
    vec3 c1 = t.v1.clip.xyw;
    vec3 c2 = t.v2.clip.xyw;
    t.cross12 = cross(c1, c2);
    t.cross20 = cross(c2, c0);
    t.cross01 = cross(c0, c1);
    t.flat_colour = vec3(0.0);
    if ((SHADING_MASK & (1u << SHADING_FLAT)) != 0u) {
        t.flat_colour = texelFetch(flat_colour_texels, int(tri)).xyz;
    }
    return t;
}

// Shades pixel (px, py) from its key; `t` is load_shade_triangle of its shaded triangle. Its
// colour goes to word `colour_word` of the image buffer (shade_tile_column); its other outputs
// to the pixel's place in theirs.
void shade_pixel(uint px, uint py, uint colour_word, uvec2 key_words, float ndc_x, ShadeTriangle t) {
    uint pixel = py * params.width + px;
    bool empty = empty_key(key_words);
    uint tri = shaded_triangle_of(key_words);
    bool mine = tri != NO_SHADED_TRIANGLE;
    if (CHUNKED) {
        uint shaded = subgroupAdd(mine ? 1u : 0u);
        if (subgroupElect() && shaded != 0u) {
            atomicAdd(counters[COUNTER_PIXELS_COVERED], shaded);
        }
    }
    if (!mine && !(empty && (params.frame_flags & FRAME_WRITE_BACKGROUND) != 0u)) {
        return;   // another chunk of a chunked frame shades this pixel
    }
    vec3 colour = params.background.xyz;
    if (mine) {
        uvec3 corner = t.corner;
        uint i0 = corner.x;
        VertexOut v0 = t.v0;
        VertexOut v1 = t.v1;
        VertexOut v2 = t.v2;

        uvec4 window = image_window();
        // (Pixel coordinates below 2^14 convert through signed integers: exact, the same
        // floats, one instruction on AVX2 where uint() is emulated.)
        vec3 p_ndc = vec3(ndc_x, 2.0 * (float(int(py + window.y)) + 0.5) / float(int(window.w)) - 1.0, 1.0);
        vec3 lambda = vec3(dot(t.cross12, p_ndc), dot(t.cross20, p_ndc), dot(t.cross01, p_ndc));
        if (AFFINE) {
            lambda *= vec3(v0.clip.w, v1.clip.w, v2.clip.w);
        }
        float lambda_sum = lambda.x + lambda.y + lambda.z;
        vec3 bary = lambda / lambda_sum;
        // A weight is NaN or infinite exactly when its exponent bits are all ones: one
        // test of the largest exponent field for the six of isnan and isinf.
        uvec3 exponent = floatBitsToUint(bary) & 0x7F800000u;
        bool not_finite = max(exponent.x, max(exponent.y, exponent.z)) == 0x7F800000u;
        if (lambda_sum == 0.0 || not_finite) {
            bary = vec3(1.0 / 3.0);   // degenerate in clip space: use the centroid
        }

        uint model = shading_model_of(i0);
        // Texture / checker factors (RULES §7a); flat and Gouraud colours are modulated by T_d.
        vec3 t_a = vec3(1.0);
        vec3 t_d = vec3(1.0);
        if (TEXTURED || CHECKER) {
            vec3 p_surface = bary.x * v0.world_rel.xyz + bary.y * v1.world_rel.xyz + bary.z * v2.world_rel.xyz;
            surface_factors(corner, bary, p_surface, floatBitsToUint(v0.normal_world.w), t_a, t_d);
        }
        vec3 intensity;
        if (model == SHADING_FLAT) {
            intensity = t.flat_colour * t_d;
        } else if (model == SHADING_GOURAUD) {
            intensity = (bary.x * v0.gouraud.xyz + bary.y * v1.gouraud.xyz + bary.z * v2.gouraud.xyz) * t_d;
        } else {
            vec3 p_world_rel = bary.x * v0.world_rel.xyz + bary.y * v1.world_rel.xyz + bary.z * v2.world_rel.xyz;
            // Squared lengths: the test needs no square root.
            float reach2 = max(dot(v0.world_rel.xyz, v0.world_rel.xyz),
                max(dot(v1.world_rel.xyz, v1.world_rel.xyz), dot(v2.world_rel.xyz, v2.world_rel.xyz)));
            float near = params.clip_range.x;
            if (reach2 > 1e8 * max(dot(p_world_rel, p_world_rel), near * near)) {
                // Vertices far away, point near the eye: the sum above cancelled in f32.
                // Rebuild the point from the pixel ray and the depth the raster kept.
                p_world_rel = pixel_point(p_ndc, uintBitsToFloat(key_words.y));
            }
            vec3 n = bary.x * v0.normal_world.xyz + bary.y * v1.normal_world.xyz + bary.z * v2.normal_world.xyz;
            float n_len = length(n);
            if (n_len > 0.0) {
                n /= n_len;
            } else {
                vec3 face = cross(v1.world_rel.xyz - v0.world_rel.xyz, v2.world_rel.xyz - v0.world_rel.xyz);
                n = normalize(face);
            }
            vec3 vcolour = vec3(1.0);
            if (VERTEX_COLORS) {
                // Interpolated with the same (perspective-correct or affine) weights as N.
                vcolour = bary.x * vertex_colour(corner.x) + bary.y * vertex_colour(corner.y)
                    + bary.z * vertex_colour(corner.z);
            }
            intensity = illuminate_terms(p_world_rel, n, floatBitsToUint(v0.normal_world.w), vcolour * t_a, vcolour * t_d);
        }
        float view_depth = bary.x * v0.world_rel.w + bary.y * v1.world_rel.w + bary.z * v2.world_rel.w;
        // The depth output is the pixel's triangle's, also in the scanline mode (RULES §9).
        float depth_out = view_depth;
        if (SCANLINE) {
            // A pixel of a scanline polygon: its own interpolation (docs/RULES.md §8).
            scanline_shade(tri, p_ndc, model, uintBitsToFloat(key_words.y), intensity, view_depth);
        }
        colour = apply_depth_cue(intensity, view_depth);
        if (KEEP_GEOMETRY) {
            geometry_out[pixel] = vec4(shading_normal(model, bary, v0, v1, v2), depth_out);
        }
    }
    colour = clamp(colour, 0.0, 1.0);
    uint packed = pack_rgba8(colour);
    stored_colours &= packed;
    rgba8[colour_word] = packed;
    if (KEEP_LINEAR) {
        linear_rgb[pixel] = vec4(colour, 1.0);
    }
}

// The key of row ly of the tile column at (px, py0), asked for rows 0, 1, 2, … in turn, each
// once: defined by the kernel that includes this.
uvec2 tile_row_key(uint px, uint py0, uint ly);

// True when `b` holds in every lane of the subgroup (all of them active; lanes.glsl: llvmpipe
// compiles subgroupAll to a loop over the lanes through memory).
bool every_lane(bool b) {
    return lanes_min(b ? 1u : 0u) != 0u;
}

// Shades the first `rows` pixels of the tile column at (px, py0), top to bottom, the colour of
// row ly to word column_word + ly * word_step of the image buffer (the image's own layout, or
// a shading raster's tile by tile: raster.comp). With
// REUSE_ROW_TRIANGLES a pixel's triangle is read once for a run of rows: while every lane's
// next pixel lies on the triangle that lane holds (or needs none), the loaded values serve
// the next row too, and on scenes of large triangles most of a tile's rows reuse them. (On
// llvmpipe a branch runs under a mask even when no lane takes it; only a loop's trip count
// saves work, so the runs are do-while loops.)
void shade_tile_column(uint px, uint py0, uint rows, bool column_in_image, uint column_word,
    uint word_step) {
    const uvec2 no_key = uvec2(0xFFFFFFFFu);   // an empty pixel
    float ndc_x = pixel_ndc_x(px);
    if (!REUSE_ROW_TRIANGLES) {
        for (uint ly = 0u; ly < rows; ly++) {
            if (column_in_image) {
                uvec2 key = tile_row_key(px, py0, ly);
                uint tri = shaded_triangle_of(key);
                ShadeTriangle t = load_shade_triangle(tri == NO_SHADED_TRIANGLE ? 0u : tri);
                shade_pixel(px, py0 + ly, column_word + ly * word_step, key, ndc_x, t);
            }
        }
        return;
    }
    uint ly = 0u;
    uvec2 key = column_in_image ? tile_row_key(px, py0, 0u) : no_key;
    do {
        uint held = shaded_triangle_of(key);
        ShadeTriangle t = load_shade_triangle(held == NO_SHADED_TRIANGLE ? 0u : held);
        bool same;
        do {
            if (column_in_image) {
                shade_pixel(px, py0 + ly, column_word + ly * word_step, key, ndc_x, t);
            }
            ly++;
            // Read unconditionally (a branch would be mask bookkeeping on llvmpipe): past the
            // last row, or outside the image, the key read is not used.
            uvec2 read = tile_row_key(px, py0, ly);
            key = (column_in_image && ly < rows) ? read : no_key;
            uint next = shaded_triangle_of(key);
            same = every_lane(next == NO_SHADED_TRIANGLE || next == held);
        } while (ly < rows && same);
    } while (ly < rows);
}
