//! Every file of `../shared/meshes/formats/` (third-party meshes in PLY, STL, OFF, glTF
//! and OBJ) loads with the triangle count its README gives (counted there by an
//! independent parser; polygons fan-triangulated, glTF instances counted per node),
//! names what it uses that is not rendered in a warning, and renders: the f64 reference
//! renderer, through the default mesh scene and its automatic camera, shows the
//! file's triangles filling 0.9 of the image's limiting dimension. Skipped when the folder is absent.

use std::path::PathBuf;
use tileshade::scene::{load_mesh_scene_with, load_model, MeshSceneOptions};
use tileshade::{RenderOptions, ShadingModel, NO_TRIANGLE};

fn formats_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/meshes/formats"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipped: {} is absent", dir.display());
        None
    }
}

/// Loads `rel`, checks its triangle count and that each of `warn` appears in a warning,
/// renders it and checks that its triangles cover at least 3 % of the image and that
/// their pixel box fills 0.9 of the limiting dimension.
fn check(rel: &str, triangles: usize, warn: &[&str]) {
    let Some(dir) = formats_dir() else { return };
    let path = dir.join(rel);
    let model = load_model(&path, None).unwrap_or_else(|e| panic!("{rel}: {e}"));
    assert_eq!(model.triangle_count(), triangles, "{rel}");
    for needle in warn {
        assert!(
            model
                .warnings
                .iter()
                .any(|w| w.contains(needle) && w.contains(rel.rsplit('/').next().unwrap())),
            "{rel}: no warning names '{needle}': {:?}",
            model.warnings
        );
    }
    let (w, h) = (64, 48);
    let options = MeshSceneOptions {
        shading: ShadingModel::Phong,
        ..MeshSceneOptions::new(w as f32 / h as f32)
    };
    let (scene, _) = load_mesh_scene_with(&path, &options).expect("scene");
    assert_eq!(scene.triangle_count(), triangles);
    let mut options = RenderOptions::new(w, h);
    options.keep_visibility = true;
    let frame = tileshade::reference::render(&scene, &options).expect("reference render");
    let vis = frame.visibility.expect("visibility");
    let covered = vis.iter().filter(|&&t| t != NO_TRIANGLE).count();
    assert!(
        covered * 100 >= vis.len() * 3,
        "{rel}: only {covered} pixels covered"
    );
    // The automatic camera makes the model's pixel box fill 0.9 of the limiting
    // dimension (within two pixels).
    let (mut x0, mut x1, mut y0, mut y1) = (w, 0, h, 0);
    for (i, &t) in vis.iter().enumerate() {
        if t != NO_TRIANGLE {
            let (x, y) = (i as u32 % w, i as u32 / w);
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    let (sx, sy) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
    let off = if sx / w as f32 > sy / h as f32 {
        sx - 0.9 * w as f32
    } else {
        sy - 0.9 * h as f32
    };
    assert!(off.abs() <= 2.0, "{rel}: box {x0}..{x1} x {y0}..{y1}");
}

macro_rules! files {
    ($($name:ident: $rel:literal, $tris:expr, [$($warn:literal),*];)*) => {
        $(#[test] fn $name() { check($rel, $tris, &[$($warn),*]); })*
    };
}

files! {
    ply_bunny: "ply/bun_zipper_res2.ply", 16301, ["confidence"];
    ply_lucy: "ply/lucy.ply", 99970, [];
    ply_cube_vertex_index: "ply/cube.ply", 12, [];
    ply_suzanne_mixed_polygons: "ply/suzanne.ply", 968, [];
    ply_reference_rgba: "ply/reference.ply", 1610, [];
    ply_big_endian_doubles: "ply/platonic_shelf_big_endian.ply", 80, [];
    ply_icosahedron_normals: "ply/icosahedron.ply", 20, [];
    ply_fuze_texture: "ply/fuze.ply", 1000, ["fuze uv.jpg", "texcoord"];
    ply_stratocaster: "ply/stratocaster.ply", 8660, [];
    // No count in the README (trimesh reads no faces): 39290 is what an independent
    // Python reader of the strips (split at -1, degenerate joins dropped) counts.
    ply_elephant_tristrips: "ply/elephant_tristrips.ply", 39290, ["strips"];
    ply_multi_rgb_uv: "ply/multi.ply", 2, [];
    stl_cube_colour_header: "stl/20mm-xyz-cube.stl", 260, ["colours"];
    stl_vase: "stl/Vase.stl", 10910, [];
    stl_binary_with_solid_header: "stl/idler_riser.STL", 1572, [];
    stl_ascii_crlf: "stl/ADIS16480.STL", 7436, [];
    stl_spider_ascii: "stl/Spider_ascii.stl", 1368, [];
    stl_ascii_tab: "stl/sphereWithHole.stl", 285, [];
    stl_featuretype: "stl/featuretype.STL", 3476, [];
    stl_gears: "stl/gears.stl", 19426, [];
    off_dodecahedron: "off/dodec.off", 36, [];
    off_vertcube_coff: "off/vertcube.off", 12, [];
    off_facecube: "off/facecube.off", 12, ["per-face colours"];
    off_mushroom: "off/mushroom.off", 448, [];
    off_elephant: "off/elephant.off", 5558, [];
    off_cube_quad: "off/cube_quad.off", 12, [];
    off_mesh_with_colors: "off/mesh_with_colors.off", 6, ["colours"];
    off_comments: "off/comments.off", 12, ["per-face colours"];
    off_wuson: "off/Wuson.off", 3732, [];
    gltf_box_textured: "gltf/BoxTextured/BoxTextured.gltf", 12, [];
    gltf_box_textured_embedded: "gltf/BoxTextured-Embedded/BoxTextured.gltf", 12, [];
    gltf_duck: "gltf/Duck.glb", 4212, ["camera"];
    gltf_milk_truck_instanced: "gltf/CesiumMilkTruck.glb", 3624, ["animation"];
    gltf_box_interleaved: "gltf/BoxInterleaved.glb", 12, [];
    gltf_morph_targets: "gltf/MorphPrimitivesTest/MorphPrimitivesTest.gltf", 32, ["morph targets"];
    gltf_vertex_colours: "gltf/cubevc.glb", 48, [];
    obj_fuze_texture_with_space: "obj/fuze/fuze.obj", 1000, ["Ns 0"];
    obj_capsule_texture: "obj/capsule/capsule.obj", 10200, [];
}

/// Files with per-vertex colours keep them on the mesh (one per vertex, in [0, 1]) and no
/// longer warn that they are not rendered.
#[test]
fn vertex_colours_are_loaded_and_not_warned_about() {
    let Some(dir) = formats_dir() else { return };
    for rel in [
        "ply/reference.ply",
        "ply/fuze.ply",
        "ply/multi.ply",
        "off/vertcube.off",
        "gltf/cubevc.glb",
    ] {
        let model = load_model(&dir.join(rel), None).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(
            !model.warnings.iter().any(|w| w.contains("not yet rendered")
                && (w.contains("vertex colours") || w.contains("COLOR_0"))),
            "{rel}: {:?}",
            model.warnings
        );
        for part in &model.parts {
            let colours = part.mesh.colors_object.as_ref().expect(rel);
            assert_eq!(colours.len(), part.mesh.positions_object.len(), "{rel}");
            assert!(colours
                .iter()
                .all(|c| c.min_element() >= 0.0 && c.max_element() <= 1.0));
        }
    }
}

/// Copies in `tests/data` (see its README), so each format is covered without the
/// shared folder: same counts as the README of `../shared/meshes/formats/`.
#[test]
fn copies_in_tests_data_load() {
    for (name, triangles) in [
        ("platonic_shelf_big_endian.ply", 80),
        ("icosahedron.ply", 20),
        ("mesh_with_colors.off", 6),
        ("BoxInterleaved.glb", 12),
        ("20mm-xyz-cube.stl", 260),
    ] {
        let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data")).join(name);
        let model = load_model(&path, None).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(model.triangle_count(), triangles, "{name}");
    }
}
