// Colour maps (docs/RULES.md §7a): the factors T_a, T_d that scale k_a O_d and k_d O_d at a
// pixel, from a material's textures (bilinear, repeat) or its checker, exactly as the f64
// reference does it (src/scene/texture.rs). Included by shade.comp after common.glsl.

// The bilinear, repeat-wrapped colour of texture `tex` (texel offset, width, height, present)
// at texture coordinates `uv` (v up; the first texel row is at v = 1).
vec3 sample_bilinear(uvec4 tex, vec2 uv) {
    int w = int(tex.y);
    int h = int(tex.z);
    float x = (uv.x - floor(uv.x)) * float(w) - 0.5;
    float y = (1.0 - (uv.y - floor(uv.y))) * float(h) - 0.5;
    float x0 = floor(x);
    float y0 = floor(y);
    float fx = x - x0;
    float fy = y - y0;
    // x lies in [-0.5, w - 0.5]: column x0 is in [-1, w - 1], and -1 wraps to w - 1.
    int ix = int(x0);
    int iy = int(y0);
    int xa = ix < 0 ? w - 1 : min(ix, w - 1);
    int xb = (ix + 1 >= w || ix + 1 < 0) ? 0 : ix + 1;
    int ya = iy < 0 ? h - 1 : min(iy, h - 1);
    int yb = (iy + 1 >= h || iy + 1 < 0) ? 0 : iy + 1;
    int base = int(tex.x);
    vec3 t00 = unpackUnorm4x8(texelFetch(texture_texels, base + ya * w + xa).x).rgb;
    vec3 t10 = unpackUnorm4x8(texelFetch(texture_texels, base + ya * w + xb).x).rgb;
    vec3 t01 = unpackUnorm4x8(texelFetch(texture_texels, base + yb * w + xa).x).rgb;
    vec3 t11 = unpackUnorm4x8(texelFetch(texture_texels, base + yb * w + xb).x).rgb;
    return (1.0 - fx) * (1.0 - fy) * t00 + fx * (1.0 - fy) * t10 + (1.0 - fx) * fy * t01 + fx * fy * t11;
}

// T_a and T_d of triangle `corner` at weights `bary`: the checker colour on the UVs (or on
// world x, z for a mesh without UVs), or the textures at the UVs; 1 where the material has
// neither or the mesh has no UVs for its texture.
void surface_factors(uvec3 corner, vec3 bary, vec3 p_world_rel, uint material, out vec3 t_a, out vec3 t_d) {
    t_a = vec3(1.0);
    t_d = vec3(1.0);
    uint instance = instance_of_vertex(corner.x);
    bool has_uv = floatBitsToUint(texelFetch(instance_texels, int(9u * instance + 8u)).y) != 0u;
    vec2 uv = vec2(0.0);
    if (has_uv) {
        uv = bary.x * texelFetch(uv_texels, int(corner.x)).xy + bary.y * texelFetch(uv_texels, int(corner.y)).xy
            + bary.z * texelFetch(uv_texels, int(corner.z)).xy;
    }
    int base = int(SURFACE_TEXELS_PER_MATERIAL * material);
    if (CHECKER) {
        uvec4 checker = texelFetch(surface_table_texels, base + 2);
        if (checker.x != 0u) {
            float size = uintBitsToFloat(checker.y);
            vec2 ab = has_uv ? uv
                : vec2(p_world_rel.x + uintBitsToFloat(checker.z), p_world_rel.z + uintBitsToFloat(checker.w));
            float parity = mod(floor(ab.x / size) + floor(ab.y / size), 2.0);
            vec3 c = uintBitsToFloat(texelFetch(surface_table_texels, base + (parity >= 1.0 ? 4 : 3)).xyz);
            t_a = c;
            t_d = c;
            return;
        }
    }
    if (TEXTURED && has_uv) {
        uvec4 diffuse = texelFetch(surface_table_texels, base);
        uvec4 ambient = texelFetch(surface_table_texels, base + 1);
        if (diffuse.w != 0u) {
            t_d = sample_bilinear(diffuse, uv);
        }
        if (ambient.w != 0u) {
            t_a = sample_bilinear(ambient, uv);
        }
    }
}
