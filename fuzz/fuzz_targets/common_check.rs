// Shared by the format targets (included with `include!`): the invariants a successful
// parse must uphold. A violation panics, which libFuzzer reports as a finding.

#[allow(dead_code)]
fn check_raw(raw: &tileshade::scene::formats::RawMesh) {
    let n = raw.positions.len();
    assert!(raw.positions.iter().all(|p| p.is_finite()), "non-finite position");
    assert!(
        raw.triangles.iter().flatten().all(|&i| (i as usize) < n),
        "index out of range"
    );
    assert!(!raw.triangles.is_empty(), "Ok without triangles");
    if let Some(normals) = &raw.normals {
        assert_eq!(normals.len(), n);
    }
    if let Some(colors) = &raw.colors {
        assert_eq!(colors.len(), n);
    }
    // The conversion into a renderable mesh (normals computed or repaired) must hold up.
    let (mesh, _) = tileshade::scene::formats::raw::into_mesh(raw.clone(), 0, Some(40.0), "fuzz");
    assert_eq!(mesh.normals_object.len(), mesh.positions_object.len());
    assert!(mesh.normals_object.iter().all(|v| v.is_finite()));
}
