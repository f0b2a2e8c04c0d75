// The per-pixel geometry outputs of shade (KEEP_GEOMETRY, docs/RULES.md §9): the
// world-space shading normal of the visible surface (its view depth is the interpolated
// d_v shade already has).

// The face normal of the original triangle (vertex order as in the mesh), turned to the
// side of n0 + n1 + n2; zero for a triangle of no area.
vec3 oriented_face_normal(VertexOut v0, VertexOut v1, VertexOut v2) {
    vec3 face = cross(v1.world_rel.xyz - v0.world_rel.xyz, v2.world_rel.xyz - v0.world_rel.xyz);
    float len = length(face);
    face = len > 0.0 ? face / len : vec3(0.0);
    vec3 n_sum = v0.normal_world.xyz + v1.normal_world.xyz + v2.normal_world.xyz;
    return dot(face, n_sum) < 0.0 ? -face : face;
}

// Flat: the face normal; Gouraud and Phong: the normalised interpolated vertex normal
// (the face normal where that has zero length).
vec3 shading_normal(uint model, vec3 bary, VertexOut v0, VertexOut v1, VertexOut v2) {
    if (model == SHADING_FLAT) {
        return oriented_face_normal(v0, v1, v2);
    }
    vec3 n = bary.x * v0.normal_world.xyz + bary.y * v1.normal_world.xyz + bary.z * v2.normal_world.xyz;
    float n_len = length(n);
    return n_len > 0.0 ? n / n_len : oriented_face_normal(v0, v1, v2);
}
