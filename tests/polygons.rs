//! Polygons of more than three corners (docs/RULES.md §7, §8): kept through loading,
//! normals averaged over them, one flat colour each, and the scanline polygon mode — the
//! compute backend against the f64 reference and against closed forms.

mod common;

use common::*;
use glam::{DVec3, Mat4, Vec3};
use tileshade::scene::{
    self, Interpolation, Light, LightKind, Mesh, PolygonMode, PolygonRecorder, Scene, ShadingModel,
};

/// A mesh of the faces `faces` (each at least three corners) with its polygons kept.
fn polygon_mesh(positions: &[Vec3], normals: &[Vec3], faces: &[&[u32]], mode: PolygonMode) -> Mesh {
    let mut recorder = PolygonRecorder::default();
    let mut triangles = Vec::new();
    for f in faces {
        recorder.push(f, &mut triangles);
    }
    let mut m = mesh(positions, normals, &triangles);
    m.polygons = recorder.finish();
    if let Some(p) = &mut m.polygons {
        p.mode = mode;
    }
    m
}

fn white_ambient_material() -> tileshade::scene::Material {
    // k_a O_d = 1, nothing else: with I_a = 1 a vertex's Gouraud intensity is its colour.
    material(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)
}

/// A scene of one polygon facing the camera (camera at z = 4 looking down −Z, fov 60°),
/// lit by ambient light only, Gouraud-shaded with vertex colours `grey` (so the vertex
/// intensities are exactly those greys), `rotate` radians about the view axis.
fn grey_polygon_scene(corners: &[Vec3], grey: &[f32], mode: PolygonMode, rotate: f32) -> Scene {
    let face: Vec<u32> = (0..corners.len() as u32).collect();
    let mut m = polygon_mesh(corners, &vec![Vec3::Z; corners.len()], &[&face], mode);
    m.colors_object = Some(grey.iter().map(|&g| Vec3::splat(g)).collect());
    let mut inst = instance(m, ShadingModel::Gouraud);
    inst.object_to_world = Mat4::from_rotation_z(rotate);
    let mut s = scene(
        vec![inst],
        vec![white_ambient_material()],
        Vec::new(),
        camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 60.0),
    );
    s.ambient = Vec3::ONE;
    s
}

fn square() -> Vec<Vec3> {
    vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ]
}

const GREYS: [f32; 4] = [1.0, 0.2, 0.6, 0.0];

/// NDC (x right, y down) of a camera-relative point.
fn project(s: &Scene, p_world: Vec3, aspect: f32) -> (f64, f64) {
    let rel = (p_world - s.camera.eye_world).extend(1.0);
    let c = s.camera.world_rel_to_clip(aspect).as_dmat4() * rel.as_dvec4();
    (c.x / c.w, c.y / c.w)
}

#[test]
fn scanline_gouraud_square_is_bilinear_in_the_screen() {
    // The square faces the camera, so screen space is an affine image of it and its
    // scanline interpolation is the bilinear blend of the corner intensities:
    // I = (1−u)(1−v) I0 + u (1−v) I1 + u v I2 + (1−u) v I3, u, v ∈ [0, 1] across it.
    let (w, h) = (48, 40);
    let s = grey_polygon_scene(&square(), &GREYS, PolygonMode::Scanline, 0.0);
    let aspect = w as f32 / h as f32;
    let (x0, y0) = project(&s, square()[0], aspect);
    let (x2, y2) = project(&s, square()[2], aspect);
    let options = all_outputs(w, h);
    let reference = reference(&s, &options);
    let mut triangles_scene = s.clone();
    triangles_scene.instances[0]
        .mesh
        .polygons
        .as_mut()
        .expect("kept")
        .mode = PolygonMode::Triangles;
    let triangles = common::reference(&triangles_scene, &options);
    let mut gpu = gpu();
    let gpu_frame = gpu.as_mut().map(|g| render(g, &s, &options));
    let mut checked = 0;
    let mut largest_mode_difference = 0.0f64;
    for (px, py) in [(24, 20), (18, 14), (30, 25), (19, 26), (29, 15)] {
        let (x, y) = pixel_ndc(px, py, w, h);
        let (u, v) = ((x - x0) / (x2 - x0), (y - y0) / (y2 - y0));
        assert!(
            (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v),
            "({px}, {py}) inside"
        );
        let g = GREYS.map(f64::from);
        let bilinear = (1.0 - u) * (1.0 - v) * g[0]
            + u * (1.0 - v) * g[1]
            + u * v * g[2]
            + (1.0 - u) * v * g[3];
        let expected = DVec3::splat(bilinear);
        assert_pixel(&reference, (px, py), expected, "reference, scanline");
        if let Some(f) = &gpu_frame {
            assert_pixel(f, (px, py), expected, "compute, scanline");
        }
        largest_mode_difference =
            largest_mode_difference.max((linear(&triangles, px, py).x - bilinear).abs());
        checked += 1;
    }
    assert_eq!(checked, 5);
    // Triangles mode interpolates each fan triangle on its own: not bilinear.
    assert!(
        largest_mode_difference > 0.05,
        "triangles mode differs from bilinear by only {largest_mode_difference}"
    );
    if let Some(g) = gpu.as_ref() {
        assert_no_validation_messages(g);
    }
}

/// The value at the image centre pixel (the polygon's centre) in linear light.
fn centre_value(frame: &tileshade::Frame) -> f64 {
    linear(frame, frame.width / 2, frame.height / 2).x
}

#[test]
fn rotating_a_polygon_changes_scanline_shading_but_not_triangles_shading() {
    // Odd size: the centre pixel's centre is NDC (0, 0), the square's centre.
    let n = 63u32;
    let options = all_outputs(n, n);
    let mut gpu = gpu();
    let mut values = Vec::new();
    for degrees in [0.0f32, 30.0, 60.0, 90.0] {
        let angle = degrees.to_radians();
        let corners: Vec<Vec3> = square();
        let scan = grey_polygon_scene(&corners, &GREYS, PolygonMode::Scanline, angle);
        let tri = grey_polygon_scene(&corners, &GREYS, PolygonMode::Triangles, angle);
        let (scan_ref, tri_ref) = (reference(&scan, &options), reference(&tri, &options));
        // Closed form at the centre, scanline mode: the scan line y = 0 crosses two
        // opposite edges A→B and C→D at the same parameter t (point symmetry), s = 1/2:
        // I = ½ [(1−t)(I_A + I_C) + t (I_B + I_D)]. In triangles mode the centre is on
        // the diagonal 0–2: I = (I0 + I2)/2 whatever the rotation.
        let rotated: Vec<(f64, f64)> = corners
            .iter()
            .map(|c| {
                let (s, c_) = (f64::from(angle).sin(), f64::from(angle).cos());
                (
                    c_ * f64::from(c.x) - s * f64::from(c.y),
                    s * f64::from(c.x) + c_ * f64::from(c.y),
                )
            })
            .collect();
        let g = GREYS.map(f64::from);
        let mut crossings = Vec::new();
        for a in 0..4 {
            let b = (a + 1) % 4;
            let ((xa, ya), (xb, yb)) = (rotated[a], rotated[b]);
            // World y = 0 is NDC y = 0; a vertex on the line counts for the edge leaving
            // it downwards in NDC (upwards in world y), as the half-open rule says.
            if (-ya <= 0.0) != (-yb <= 0.0) {
                let t = ya / (ya - yb);
                crossings.push((xa + t * (xb - xa), g[a] + t * (g[b] - g[a])));
            }
        }
        assert_eq!(crossings.len(), 2, "{degrees}°");
        let scan_expected = 0.5 * (crossings[0].1 + crossings[1].1);
        let tri_expected = 0.5 * (g[0] + g[2]);
        assert_pixel(
            &scan_ref,
            (n / 2, n / 2),
            DVec3::splat(scan_expected),
            "reference scanline",
        );
        assert_pixel(
            &tri_ref,
            (n / 2, n / 2),
            DVec3::splat(tri_expected),
            "reference triangles",
        );
        if let Some(r) = gpu.as_mut() {
            let scan_gpu = render(r, &scan, &options);
            let tri_gpu = render(r, &tri, &options);
            assert_matches_reference(&scan, &scan_gpu, &scan_ref, &format!("scanline {degrees}°"));
            assert_matches_reference(&tri, &tri_gpu, &tri_ref, &format!("triangles {degrees}°"));
            assert_pixel(
                &scan_gpu,
                (n / 2, n / 2),
                DVec3::splat(scan_expected),
                "compute scanline",
            );
        }
        values.push((
            degrees,
            centre_value(&scan_ref),
            centre_value(&tri_ref),
            tri_ref,
        ));
    }
    eprintln!(
        "centre value by rotation (scanline, triangles): {:?}",
        values.iter().map(|v| (v.0, v.1, v.2)).collect::<Vec<_>>()
    );
    // Scanline: the centre's value depends on the orientation (a square's 30° and 60°
    // are mirror images, as are 0° and 90°, so those pairs agree).
    let (s0, s30, s60, s90) = (values[0].1, values[1].1, values[2].1, values[3].1);
    assert!(
        (s0 - s30).abs() > 0.1 && (s90 - s60).abs() > 0.1,
        "{s0} {s30} {s60} {s90}"
    );
    // Triangles: the same at every angle ...
    for v in &values {
        assert!((v.2 - values[0].2).abs() < 1e-6, "{}° {}", v.0, v.2);
    }
    // ... and at 90° the image is the 0° image rotated: pixel (x, y) goes to
    // (y, n − 1 − x) (NDC (a, b) → (b, −a)).
    let (zero, ninety) = (&values[0].3, &values[3].3);
    let mut compared = 0;
    for y in 0..n {
        for x in 0..n {
            let before = zero.visibility.as_ref().expect("kept")[idx(zero, x, y)];
            let after = ninety.visibility.as_ref().expect("kept")[idx(ninety, y, n - 1 - x)];
            if before == tileshade::NO_TRIANGLE || after == tileshade::NO_TRIANGLE {
                continue;
            }
            let (a, b) = (zero.rgb8(x, y), ninety.rgb8(y, n - 1 - x));
            assert!(
                (0..3).all(|c| (a[c] as i32 - b[c] as i32).abs() <= 1),
                "({x}, {y}): {a:?} vs rotated {b:?}"
            );
            compared += 1;
        }
    }
    assert!(compared > 500, "{compared} pixels compared");
}

/// Lit scenes of several polygons (quads, a pentagon, a non-convex "U") at an angle to
/// the camera, with vertex normals that differ, for the GPU-vs-reference comparison.
fn lit_polygons(shading: ShadingModel, mode: PolygonMode, interpolation: Interpolation) -> Scene {
    let positions = vec![
        // A quad that is no parallelogram (0–3).
        Vec3::new(-2.2, -1.4, 0.0),
        Vec3::new(-0.6, -1.2, 0.3),
        Vec3::new(-0.4, 0.2, 0.0),
        Vec3::new(-1.9, 0.4, -0.4),
        // A pentagon (4–8).
        Vec3::new(0.4, -1.5, -0.2),
        Vec3::new(1.8, -1.3, 0.0),
        Vec3::new(2.2, -0.3, 0.2),
        Vec3::new(1.2, 0.3, 0.0),
        Vec3::new(0.3, -0.4, -0.1),
        // A non-convex "V" (9–14), its fan from the reflex corner 9 inside it: the scan
        // lines through its arms cross four edges.
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(-1.0, 2.0, 0.0),
        Vec3::new(-1.5, 2.0, 0.0),
        Vec3::new(0.0, 0.4, 0.0),
        Vec3::new(1.5, 2.0, 0.0),
        Vec3::new(1.0, 2.0, 0.0),
    ];
    let normals: Vec<Vec3> = positions
        .iter()
        .enumerate()
        .map(|(i, _)| {
            let k = i as f32;
            Vec3::new(0.4 * (k * 1.7).sin(), 0.4 * (k * 2.3).cos(), 1.0).normalize()
        })
        .collect();
    let faces: [&[u32]; 3] = [&[0, 1, 2, 3], &[4, 5, 6, 7, 8], &[9, 10, 11, 12, 13, 14]];
    let m = polygon_mesh(&positions, &normals, &faces, mode);
    let mut inst = instance(m, shading);
    inst.object_to_world = Mat4::from_rotation_x(-0.5) * Mat4::from_rotation_y(0.4);
    let mut s = scene(
        vec![inst],
        vec![material(
            Vec3::splat(0.1),
            Vec3::new(0.8, 0.6, 0.4),
            Vec3::splat(0.5),
            12.0,
        )],
        vec![Light {
            kind: LightKind::Point {
                position_world: Vec3::new(1.0, 2.0, 3.0),
            },
            intensity: Vec3::ONE,
            attenuation: [1.0, 0.0, 0.0],
        }],
        camera(Vec3::new(0.3, 0.5, 4.5), Vec3::new(0.0, 0.3, 0.0), 55.0),
    );
    s.ambient = Vec3::splat(0.3);
    s.interpolation = interpolation;
    s
}

#[test]
fn scanline_and_flat_polygons_match_the_reference() {
    let Some(mut r) = gpu() else { return };
    let options = all_outputs(96, 80);
    for (shading, mode) in [
        (ShadingModel::Gouraud, PolygonMode::Scanline),
        (ShadingModel::Phong, PolygonMode::Scanline),
        (ShadingModel::Flat, PolygonMode::Scanline),
        (ShadingModel::Flat, PolygonMode::Triangles),
        (ShadingModel::Gouraud, PolygonMode::Triangles),
    ] {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            let s = lit_polygons(shading, mode, interpolation);
            let what = format!("{shading:?} {mode:?} {interpolation:?}");
            let reference = reference(&s, &options);
            let gpu_frame = render(&mut r, &s, &options);
            let (c, _) = assert_matches_reference(&s, &gpu_frame, &reference, &what);
            assert!(c.covered > 1500, "{what}: {} pixels covered", c.covered);
            // Coverage is the triangles': identical to triangles mode.
            let mut as_triangles = s.clone();
            as_triangles.instances[0]
                .mesh
                .polygons
                .as_mut()
                .expect("kept")
                .mode = PolygonMode::Triangles;
            let tri = common::reference(&as_triangles, &options);
            assert_eq!(tri.visibility, reference.visibility, "{what}: coverage");
            // Chunked (the polygons' corners travel with every chunk that needs them).
            r.set_max_chunk_triangles(Some(4));
            let chunked = render(&mut r, &s, &options);
            r.set_max_chunk_triangles(None);
            assert_eq!(chunked.rgba8, gpu_frame.rgba8, "{what}: chunked");
        }
    }
    assert_no_validation_messages(&r);
}

#[test]
fn scanline_differs_from_triangles_on_a_lit_quad() {
    // Guards against the scanline path silently falling back to the triangles.
    let options = all_outputs(96, 80);
    let scan = reference(
        &lit_polygons(
            ShadingModel::Gouraud,
            PolygonMode::Scanline,
            Interpolation::Perspective,
        ),
        &options,
    );
    let tri = reference(
        &lit_polygons(
            ShadingModel::Gouraud,
            PolygonMode::Triangles,
            Interpolation::Perspective,
        ),
        &options,
    );
    let c = compare(&scan, &tri);
    assert!(c.visibility_mismatches.is_empty());
    assert!(
        c.max_channel_diff >= 3,
        "max difference {}",
        c.max_channel_diff
    );
}

#[test]
fn a_flat_polygon_has_one_colour() {
    // A planar quad, lit by a close point light, flat-shaded: one colour over the whole
    // polygon, the model at its centroid with its normal. The same quad as two unrelated
    // triangles (no polygons kept) gets two colours.
    let corners = vec![
        Vec3::new(-1.5, -1.0, 0.0),
        Vec3::new(1.2, -1.2, 0.0),
        Vec3::new(1.5, 1.0, 0.0),
        Vec3::new(-1.0, 1.3, 0.0),
    ];
    let m = polygon_mesh(
        &corners,
        &[Vec3::Z; 4],
        &[&[0, 1, 2, 3]],
        PolygonMode::Triangles,
    );
    let light = Vec3::new(-0.5, 0.4, 1.0);
    let mut s = scene(
        vec![instance(m, ShadingModel::Flat)],
        vec![material(
            Vec3::splat(0.1),
            Vec3::new(0.9, 0.7, 0.5),
            Vec3::ZERO,
            1.0,
        )],
        vec![Light {
            kind: LightKind::Point {
                position_world: light,
            },
            intensity: Vec3::ONE,
            attenuation: [1.0, 0.0, 0.0],
        }],
        camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 60.0),
    );
    s.ambient = Vec3::splat(0.2);
    let options = all_outputs(64, 64);
    let centroid = corners.iter().map(|c| c.as_dvec3()).sum::<DVec3>() / 4.0;
    let eye = s.camera.eye_world.as_dvec3();
    let expected = oracle_shade(&s, &s.materials[0], centroid - eye, DVec3::Z);
    let expected8 = expected.to_array().map(quantize);
    let check = |frame: &tileshade::Frame, what: &str| {
        let mut colours = Vec::new();
        for y in 0..64 {
            for x in 0..64 {
                if frame.visibility.as_ref().expect("kept")[idx(frame, x, y)]
                    != tileshade::NO_TRIANGLE
                {
                    colours.push(frame.rgb8(x, y));
                }
            }
        }
        assert!(colours.len() > 1000, "{what}: {} pixels", colours.len());
        let one = colours[0];
        assert!(
            colours.iter().all(|&c| c == one),
            "{what}: more than one colour"
        );
        assert!(
            (0..3).all(|c| (one[c] as i32 - expected8[c] as i32).abs() <= 1),
            "{what}: {one:?}, expected {expected8:?}"
        );
        assert_pixel(frame, (32, 32), expected, what);
    };
    check(&reference(&s, &options), "reference");
    if let Some(mut r) = gpu() {
        check(&render(&mut r, &s, &options), "compute");
    }
    let mut split = s.clone();
    split.instances[0].mesh.polygons = None;
    let two = reference(&split, &options);
    let mut colours: Vec<[u8; 3]> = (0..64)
        .flat_map(|y| (0..64).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            two.visibility.as_ref().expect("kept")[idx(&two, x, y)] != tileshade::NO_TRIANGLE
        })
        .map(|(x, y)| two.rgb8(x, y))
        .collect();
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 2, "two triangles, two colours: {colours:?}");
}

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tileshade-polygons-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

#[test]
fn vertex_normals_are_averaged_over_polygons() {
    // A unit square in z = 0 (vector area (0, 0, 2)) and a triangle in x = 1 (vector area
    // (1, 0, 0)) share the corner (1, 0, 0), which the square's fan (0 1 2, 0 2 3) gives to
    // one triangle only: over polygons its normal is (1, 0, 2)/√5, over the fan triangles
    // it would be (1, 0, 1)/√2.
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 -1 0\nv 1 0 -1\nf 1 2 3 4\nf 2 5 6\n";
    let off = "OFF\n6 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 -1 0\n1 0 -1\n4 0 1 2 3\n3 1 4 5\n";
    let ply = "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n\
               property float z\nelement face 2\nproperty list uchar int vertex_indices\n\
               end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 -1 0\n1 0 -1\n4 0 1 2 3\n3 1 4 5\n";
    for (name, text) in [("two.obj", obj), ("two.off", off), ("two.ply", ply)] {
        let path = temp_file(name, text);
        let loaded = scene::load_model(&path, None).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mesh = &loaded.parts[0].mesh;
        let polygons = mesh
            .polygons
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: polygons kept"));
        assert_eq!(polygons.count(), 2, "{name}");
        assert_eq!(mesh.triangles.len(), 3, "{name}");
        assert_eq!(polygons.triangle_polygon, [0, 0, 1], "{name}");
        let at = |p: Vec3| {
            let v = mesh
                .positions_object
                .iter()
                .position(|&q| q == p)
                .expect("vertex");
            mesh.normals_object[v]
        };
        let shared = at(Vec3::X);
        assert!(
            (shared - Vec3::new(1.0, 0.0, 2.0).normalize()).length() < 1e-6,
            "{name}: {shared}"
        );
        assert!(
            (at(Vec3::new(1.0, 1.0, 0.0)) - Vec3::Z).length() < 1e-6,
            "{name}"
        );
        assert!(
            (at(Vec3::new(1.0, -1.0, 0.0)) - Vec3::X).length() < 1e-6,
            "{name}"
        );
        // The crease angle splits per polygon: the square's four corners keep +Z.
        let creased = scene::load_model(&path, Some(30.0)).expect("creased");
        let mesh = &creased.parts[0].mesh;
        scene::validate(&Scene {
            instances: vec![instance(mesh.clone(), ShadingModel::Phong)],
            ..grey_polygon_scene(&square(), &GREYS, PolygonMode::Triangles, 0.0)
        })
        .unwrap_or_else(|e| panic!("{name}: creased mesh invalid: {e}"));
        let square_corners = mesh.polygons.as_ref().expect("kept").corners_of(0);
        for &v in square_corners {
            assert_eq!(mesh.normals_object[v as usize], Vec3::Z, "{name}");
        }
    }
}

#[test]
fn triangle_only_files_keep_no_polygons() {
    let path = data_path("teapot.obj");
    let loaded = scene::load_model(&path, None).expect("teapot");
    assert!(loaded.parts.iter().all(|p| p.mesh.polygons.is_none()));
}

#[test]
fn polygon_mode_from_the_scene_file() {
    let obj = temp_file(
        "quad.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    );
    let dir = obj.parent().expect("dir");
    let toml = "[[mesh]]\npath = \"quad.obj\"\npolygon_mode = \"scanline\"\n\n[[mesh]]\npath = \"quad.obj\"\n";
    let path = dir.join("quad.toml");
    std::fs::write(&path, toml).expect("write");
    let loaded = scene::load_scene_file(&path).expect("scene");
    let modes: Vec<PolygonMode> = loaded
        .scene
        .instances
        .iter()
        .map(|i| i.mesh.polygons.as_ref().expect("kept").mode)
        .collect();
    assert_eq!(modes, [PolygonMode::Scanline, PolygonMode::Triangles]);
    std::fs::write(
        &path,
        "[[mesh]]\npath = \"quad.obj\"\npolygon_mode = \"bilinear\"\n",
    )
    .expect("write");
    let err = scene::load_scene_file(&path)
        .expect_err("bad mode")
        .to_string();
    assert!(
        err.contains("quad.toml") && err.contains("bilinear"),
        "{err}"
    );
}
