// Scanline interpolation over a polygon of more than three corners (docs/RULES.md §8), for
// shade.comp when SCANLINE: the polygon edges the pixel's scan line crosses (half-open in
// y), the crossings paired left to right (even–odd), and the span holding the pixel centre;
// attributes along the two edges, then along the span — over w and 1/w when
// perspective-correct, directly when AFFINE. Coverage and visibility stay the triangles'.
// Included by shade.comp after its helpers (pixel_point, view_depth_of).

bool finite_clip(vec4 c) {
    return !any(isnan(c)) && !any(isinf(c)) && c.w > 0.0;
}

// The four corners (left edge a, b; right edge a, b) and their weights at the NDC point p;
// false when a corner has w <= 0 or p lies in no span.
bool scanline_weights(uvec2 polygon, vec2 p, out uvec4 corner, out vec4 weight) {
    corner = uvec4(0u);
    weight = vec4(0.0);
    uint first = polygon_corner(polygon, 0u);
    vec4 c_first = load_clip(first);
    bool usable = finite_clip(c_first);
    uint ia = first;
    float wa = c_first.w;
    vec2 qa = c_first.xy / c_first.w;
    uint on_left = 0u;
    bool found_left = false;
    bool found_right = false;
    float left_x = 0.0;
    float right_x = 0.0;
    float left_t = 0.0;
    float right_t = 0.0;
    uvec2 left_edge = uvec2(0u);
    uvec2 right_edge = uvec2(0u);
    vec2 left_w = vec2(1.0);
    vec2 right_w = vec2(1.0);
    for (uint k = 1u; k <= polygon.y; k++) {
        uint ib = first;
        vec4 cb = c_first;
        if (k < polygon.y) {
            ib = polygon_corner(polygon, k);
            cb = load_clip(ib);
            usable = usable && finite_clip(cb);
        }
        vec2 qb = cb.xy / cb.w;
        if ((qa.y <= p.y) != (qb.y <= p.y)) {
            float t = (p.y - qa.y) / (qb.y - qa.y);
            float x = qa.x + t * (qb.x - qa.x);
            if (x <= p.x) {
                on_left++;
                if (!found_left || x > left_x) {
                    found_left = true;
                    left_x = x;
                    left_t = t;
                    left_edge = uvec2(ia, ib);
                    left_w = vec2(wa, cb.w);
                }
            } else if (!found_right || x < right_x) {
                found_right = true;
                right_x = x;
                right_t = t;
                right_edge = uvec2(ia, ib);
                right_w = vec2(wa, cb.w);
            }
        }
        ia = ib;
        wa = cb.w;
        qa = qb;
    }
    if (!usable || !found_left || !found_right || (on_left & 1u) == 0u) {
        return false;
    }
    float s = (p.x - left_x) / (right_x - left_x);
    corner = uvec4(left_edge, right_edge);
    weight = vec4((1.0 - s) * (1.0 - left_t), (1.0 - s) * left_t, s * (1.0 - right_t), s * right_t);
    if (!AFFINE) {
        weight /= vec4(left_w, right_w);
        float sum = weight.x + weight.y + weight.z + weight.w;
        if (!(sum > 0.0) || isinf(sum)) {
            return false;
        }
        weight /= sum;
    }
    return true;
}

// Replaces `intensity` and `view_depth` (Gouraud or Phong) by their scanline values when
// chunk triangle `tri` is part of a scanline polygon and the pixel lies in one of its
// spans; otherwise leaves the triangle's values. `depth` is the visibility buffer's.
void scanline_shade(uint tri, vec3 p_ndc, uint model, float depth, inout vec3 intensity,
    inout float view_depth) {
    uvec2 polygon = load_polygon(tri);
    uvec4 corner;
    vec4 w;
    if (polygon.y == 0u || model == SHADING_FLAT || !scanline_weights(polygon, p_ndc.xy, corner, w)) {
        return;
    }
    VertexOut v0 = load_vertex_out(corner.x);
    VertexOut v1 = load_vertex_out(corner.y);
    VertexOut v2 = load_vertex_out(corner.z);
    VertexOut v3 = load_vertex_out(corner.w);
    view_depth = w.x * v0.world_rel.w + w.y * v1.world_rel.w + w.z * v2.world_rel.w + w.w * v3.world_rel.w;
    if (model == SHADING_GOURAUD) {
        intensity = w.x * v0.gouraud.xyz + w.y * v1.gouraud.xyz + w.z * v2.gouraud.xyz + w.w * v3.gouraud.xyz;
        return;
    }
    vec3 p_world_rel = w.x * v0.world_rel.xyz + w.y * v1.world_rel.xyz + w.z * v2.world_rel.xyz
        + w.w * v3.world_rel.xyz;
    float reach = max(max(length(v0.world_rel.xyz), length(v1.world_rel.xyz)),
        max(length(v2.world_rel.xyz), length(v3.world_rel.xyz)));
    if (reach > 1e4 * max(length(p_world_rel), params.clip_range.x)) {
        p_world_rel = pixel_point(p_ndc, depth);   // as shade.comp does
    }
    vec3 n = w.x * v0.normal_world.xyz + w.y * v1.normal_world.xyz + w.z * v2.normal_world.xyz
        + w.w * v3.normal_world.xyz;
    float n_len = length(n);
    if (n_len > 0.0) {
        n /= n_len;
    } else {
        // As for triangles: the face normal of the pixel's own triangle.
        uvec3 t = load_triangle(tri);
        vec3 a = load_vertex_out(t.x).world_rel.xyz;
        n = normalize(cross(load_vertex_out(t.y).world_rel.xyz - a, load_vertex_out(t.z).world_rel.xyz - a));
    }
    vec3 vcolour = vec3(1.0);
    if (VERTEX_COLORS) {
        vcolour = w.x * vertex_colour(corner.x) + w.y * vertex_colour(corner.y) + w.z * vertex_colour(corner.z)
            + w.w * vertex_colour(corner.w);
    }
    intensity = illuminate(p_world_rel, n, floatBitsToUint(v0.normal_world.w), vcolour);
}
