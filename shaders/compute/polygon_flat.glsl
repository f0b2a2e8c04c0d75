// The one flat colour of a polygon of more than three corners (docs/RULES.md §7): lit at
// its centroid (the mean of its corners) with its normal, the vector area
// Σ (p_k − p_0) × (p_k+1 − p_0) (Newell's normal) turned towards the sum of its vertex
// normals, and the mean of its vertex colours. Included by setup.comp after lighting.glsl.

vec3 polygon_flat_colour(uvec2 polygon) {
    uint i0 = polygon_corner(polygon, 0u);
    VertexOut v0 = load_vertex_out(i0);
    vec3 p0 = v0.world_rel.xyz;
    vec3 p_sum = p0;
    vec3 n_sum = v0.normal_world.xyz;
    vec3 colour_sum = vertex_colour(i0);
    vec3 area = vec3(0.0);
    vec3 previous = p0;
    for (uint k = 1u; k < polygon.y; k++) {
        uint i = polygon_corner(polygon, k);
        VertexOut v = load_vertex_out(i);
        vec3 p = v.world_rel.xyz;
        if (k >= 2u) {
            area += cross(previous - p0, p - p0);
        }
        previous = p;
        p_sum += p;
        n_sum += v.normal_world.xyz;
        colour_sum += vertex_colour(i);
    }
    float len = length(area);
    vec3 n_face = (len > 0.0) ? area / len : vec3(0.0);
    if (dot(n_face, n_sum) < 0.0) {
        n_face = -n_face;
    }
    float count = float(polygon.y);
    uint material = floatBitsToUint(v0.normal_world.w);
    return illuminate(p_sum / count, n_face, material, colour_sum / count);
}
