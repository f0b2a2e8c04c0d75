//! The vk-graphics backend on its own and against the compute backend: coverage of
//! single triangles and quads, colours within one level of the compute rasterizer, the
//! linear output, size checks. (Moved here from `src/backend/vk_graphics.rs`.)

mod common;

use common::{compare, graphics_gpu};
use glam::{Mat4, Vec3};
use tileshade::scene::shapes;
use tileshade::{
    Backend, Camera, Error, Frame, Interpolation, Light, LightKind, Material, Mesh, MeshInstance,
    RenderOptions, Scene, ShadingModel, NO_TRIANGLE,
};

fn material() -> Material {
    Material {
        name: "m".into(),
        ambient: Vec3::splat(0.2),
        diffuse: Vec3::new(0.8, 0.3, 0.2),
        specular: Vec3::splat(0.5),
        shininess: 20.0,
        maps: Default::default(),
    }
}

/// Camera at +4 z looking at the origin; near 0.1, far 100.
fn scene_with(instances: Vec<MeshInstance>) -> Scene {
    Scene {
        instances,
        materials: vec![material()],
        lights: vec![
            Light {
                kind: LightKind::Point {
                    position_world: Vec3::new(2.0, 3.0, 4.0),
                },
                intensity: Vec3::splat(0.9),
                attenuation: [1.0, 0.02, 0.0],
            },
            Light {
                kind: LightKind::Directional {
                    direction_world: Vec3::new(-0.7, -0.1, -0.4),
                },
                intensity: Vec3::splat(0.35),
                attenuation: [1.0, 0.0, 0.0],
            },
        ],
        ambient: Vec3::splat(0.2),
        camera: Camera {
            eye_world: Vec3::new(0.0, 0.0, 4.0),
            target_world: Vec3::ZERO,
            up_world: Vec3::Y,
            fov_y_degrees: 45.0,
            near: 0.1,
            far: 100.0,
            ortho_height: None,
        },
        depth_cue: None,
        background: Vec3::new(0.1, 0.2, 0.3),
        cull_back_faces: false,
        interpolation: Interpolation::Perspective,
    }
}

fn instance(mesh: Mesh, shading: ShadingModel) -> MeshInstance {
    MeshInstance {
        mesh,
        object_to_world: Mat4::IDENTITY,
        shading,
    }
}

fn triangle_mesh(corners: [Vec3; 3]) -> Mesh {
    Mesh {
        name: "triangle".into(),
        positions_object: corners.to_vec(),
        normals_object: vec![Vec3::Z; 3],
        triangles: vec![[0, 1, 2]],
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

fn with_visibility(width: u32, height: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        ..RenderOptions::new(width, height)
    }
}

fn visibility(frame: &Frame) -> &[u32] {
    frame.visibility.as_deref().unwrap_or(&[])
}

/// A quad (two triangles sharing the diagonal) reaching beyond every image edge.
fn full_screen_quad() -> Mesh {
    shapes::quad(
        [
            Vec3::new(-3.0, -2.5, 0.0),
            Vec3::new(3.0, -2.5, 0.0),
            Vec3::new(3.0, 2.5, 0.0),
            Vec3::new(-3.0, 2.5, 0.0),
        ],
        Vec3::Z,
    )
}

#[test]
fn full_screen_quad_covers_every_pixel_exactly_once() {
    let Some(mut r) = graphics_gpu() else {
        return;
    };
    let (w, h) = (97, 61);
    let quad = full_screen_quad();
    let options = with_visibility(w, h);
    let (both, stats) = r
        .render(
            &scene_with(vec![instance(quad.clone(), ShadingModel::Phong)]),
            &options,
        )
        .expect("render the quad");
    assert_eq!(stats.triangles, 2);
    // Each triangle alone: the pixel sets must partition the image.
    let mut alone = Vec::new();
    for t in 0..2 {
        let mut one = quad.clone();
        one.triangles = vec![quad.triangles[t]];
        let (frame, _) = r
            .render(
                &scene_with(vec![instance(one, ShadingModel::Phong)]),
                &options,
            )
            .expect("render one triangle");
        alone.push(frame);
    }
    let ids = visibility(&both);
    assert_eq!(ids.len(), (w * h) as usize);
    let mut counts = [0usize; 2];
    for (i, &id) in ids.iter().enumerate() {
        assert!(
            id < 2,
            "pixel {} {} has id {id}",
            i as u32 % w,
            i as u32 / w
        );
        counts[id as usize] += 1;
        let a = visibility(&alone[0])[i] != NO_TRIANGLE;
        let b = visibility(&alone[1])[i] != NO_TRIANGLE;
        assert!(
            a != b,
            "pixel {} {}: covered by {a} {b}",
            i as u32 % w,
            i as u32 / w
        );
        assert_eq!(id, u32::from(b));
    }
    assert!(counts[0] > 0 && counts[1] > 0, "{counts:?}");
    common::assert_no_validation_messages(&r);
}

#[test]
fn single_triangles_match_the_reference_visibility() {
    let Some(mut r) = graphics_gpu() else {
        return;
    };
    let (w, h) = (64, 48);
    let options = with_visibility(w, h);
    let triangles = [
        // Counter-clockwise and clockwise on screen, slivers, edges near pixel centres.
        [
            Vec3::new(-1.1, -0.9, 0.0),
            Vec3::new(1.2, -0.4, 0.3),
            Vec3::new(0.1, 1.05, -0.2),
        ],
        [
            Vec3::new(-1.1, -0.9, 0.0),
            Vec3::new(0.1, 1.05, -0.2),
            Vec3::new(1.2, -0.4, 0.3),
        ],
        [
            Vec3::new(-1.4, 0.013, 0.0),
            Vec3::new(1.4, 0.071, 0.0),
            Vec3::new(0.3, 0.12, 0.0),
        ],
        [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ],
        [
            Vec3::new(-0.7, -1.3, 1.5),
            Vec3::new(0.9, 0.2, -3.0),
            Vec3::new(-0.2, 1.3, 0.5),
        ],
    ];
    for (n, corners) in triangles.into_iter().enumerate() {
        let scene = scene_with(vec![instance(triangle_mesh(corners), ShadingModel::Flat)]);
        let (frame, _) = r.render(&scene, &options).expect("render a triangle");
        let reference = tileshade::reference::render(&scene, &options).expect("reference");
        let got = visibility(&frame);
        let want = reference.visibility.as_deref().unwrap_or(&[]);
        assert_eq!(got.len(), want.len());
        let differing: Vec<(u32, u32)> = (0..got.len())
            .filter(|&i| got[i] != want[i])
            .map(|i| (i as u32 % w, i as u32 / w))
            .collect();
        let covered = want.iter().filter(|&&id| id != NO_TRIANGLE).count();
        eprintln!(
            "triangle {n}: {covered} pixels covered, {} differ",
            differing.len()
        );
        assert!(covered > 0, "triangle {n} covers nothing");
        assert!(
            differing.is_empty(),
            "triangle {n}: pixels {differing:?} differ"
        );
    }
    common::assert_no_validation_messages(&r);
}

fn compare_with_compute(name: &str, scene: &Scene, w: u32, h: u32) {
    let Some(mut r) = graphics_gpu() else {
        return;
    };
    let Some(mut compute) = common::gpu() else {
        return;
    };
    let options = with_visibility(w, h);
    let (g, stats) = r.render(scene, &options).expect("graphics render");
    let (c, _) = compute.render(scene, &options).expect("compute render");
    let cmp = compare(&g, &c);
    let background_equal = (0..(w * h) as usize)
        .filter(|&i| visibility(&g)[i] == NO_TRIANGLE && visibility(&c)[i] == NO_TRIANGLE)
        .all(|i| g.rgba8[4 * i..4 * i + 4] == c.rgba8[4 * i..4 * i + 4]);
    eprintln!(
        "{name}: {w}x{h}, {} triangles, {} pixels compared, max difference {}, {} off by 1, \
         {} over 1, {} pixels with different visible triangles; frame {:.3} ms",
        stats.triangles,
        cmp.same_triangle,
        cmp.max_same_triangle_diff,
        cmp.same_triangle_off_by_one,
        cmp.same_triangle_over_one,
        cmp.visibility_mismatches.len(),
        stats.frame_nanoseconds * 1e-6,
    );
    assert!(background_equal, "{name}: background pixels differ");
    assert!(
        cmp.same_triangle > (w * h) as usize / 10,
        "{name}: too little covered"
    );
    assert!(
        cmp.max_same_triangle_diff <= 1,
        "{name}: max difference {}",
        cmp.max_same_triangle_diff
    );
    assert!(
        cmp.visibility_mismatches.len() * 1000 <= cmp.same_triangle,
        "{name}: {} coverage mismatches",
        cmp.visibility_mismatches.len()
    );
    common::assert_no_validation_messages(&r);
    assert!(compute.validation_messages().is_empty());
}

fn sphere_scene(shading: ShadingModel) -> Scene {
    scene_with(vec![instance(shapes::uv_sphere(1.3, 48, 24), shading)])
}

#[test]
fn phong_sphere_matches_compute_within_one_level() {
    compare_with_compute(
        "phong_sphere_matches_compute_within_one_level",
        &sphere_scene(ShadingModel::Phong),
        160,
        120,
    );
}

#[test]
fn gouraud_and_flat_spheres_match_compute_within_one_level() {
    compare_with_compute(
        "gouraud_sphere",
        &sphere_scene(ShadingModel::Gouraud),
        128,
        96,
    );
    compare_with_compute("flat_sphere", &sphere_scene(ShadingModel::Flat), 128, 96);
}

#[test]
fn affine_depth_cued_mixed_scene_matches_compute() {
    let mut scene = scene_with(vec![
        instance(shapes::uv_sphere(1.0, 32, 16), ShadingModel::Phong),
        MeshInstance {
            mesh: shapes::uv_sphere(0.8, 24, 12),
            object_to_world: Mat4::from_translation(Vec3::new(1.2, 0.4, -1.5)),
            shading: ShadingModel::Flat,
        },
        MeshInstance {
            mesh: shapes::plane(6.0),
            object_to_world: Mat4::from_translation(Vec3::new(0.0, -1.1, 0.0)),
            shading: ShadingModel::Gouraud,
        },
    ]);
    scene.interpolation = Interpolation::Affine;
    scene.cull_back_faces = true;
    scene.depth_cue = Some(tileshade::scene::DepthCue {
        front: 3.0,
        back: 7.0,
        scale_front: 1.0,
        scale_back: 0.3,
        color: Vec3::new(0.5, 0.5, 0.6),
    });
    compare_with_compute("affine_depth_cued_mixed_scene", &scene, 150, 100);
}

/// Renders `scene` with both backends (three times, the last one timed) and prints where
/// their visibility differs and which of them the f64 reference agrees with.
fn coverage_report(name: &str, scene: &Scene, w: u32, h: u32) {
    let Some(mut r) = graphics_gpu() else {
        return;
    };
    let Some(mut compute) = common::gpu() else {
        return;
    };
    let options = with_visibility(w, h);
    let mut runs = Vec::new();
    for _ in 0..3 {
        let g = r.render(scene, &options).expect("graphics render");
        let c = compute.render(scene, &options).expect("compute render");
        runs.push((g, c));
    }
    let Some(((g, g_stats), (c, c_stats))) = runs.pop() else {
        return;
    };
    let reference = tileshade::reference::render(scene, &options).expect("reference render");
    let (vg, vc, vr) = (visibility(&g), visibility(&c), visibility(&reference));
    let differing: Vec<usize> = (0..vg.len()).filter(|&i| vg[i] != vc[i]).collect();
    for &i in differing.iter().take(12) {
        eprintln!(
            "  {name} pixel ({}, {}): graphics {} compute {} reference {}",
            i as u32 % w,
            i as u32 / w,
            vg[i] as i64,
            vc[i] as i64,
            vr[i] as i64
        );
    }
    let cmp = compare(&g, &c);
    let compute_ns: f64 = c_stats.passes.iter().map(|p| p.nanoseconds).sum();
    eprintln!(
        "{name}: {w}x{h}, {} triangles: {} pixels with different visible triangles \
         (graphics = reference at {}, compute = reference at {}); colour max difference {}, \
         {} over 1; GPU time graphics frame {:.2} ms, compute frame {:.2} ms",
        g_stats.triangles,
        differing.len(),
        differing.iter().filter(|&&i| vg[i] == vr[i]).count(),
        differing.iter().filter(|&&i| vc[i] == vr[i]).count(),
        cmp.max_same_triangle_diff,
        cmp.same_triangle_over_one,
        g_stats.frame_nanoseconds * 1e-6,
        compute_ns * 1e-6,
    );
    common::assert_no_validation_messages(&r);
}

/// Diagnostic: `cargo test --lib coverage_divergence_report -- --ignored --nocapture`.
#[test]
#[ignore = "prints a report; slow"]
fn coverage_divergence_report() {
    coverage_report("phong_sphere", &sphere_scene(ShadingModel::Phong), 160, 120);
    let mut inside = sphere_scene(ShadingModel::Phong);
    inside.camera.eye_world = Vec3::new(0.3, 0.2, 1.2);
    inside.camera.near = 0.5;
    coverage_report("near_clipped_sphere", &inside, 160, 120);
    coverage_report("demo", &tileshade::scene::demo_scene(), 320, 240);
    let dense = scene_with(vec![instance(
        shapes::uv_sphere(1.3, 256, 128),
        ShadingModel::Phong,
    )]);
    coverage_report("dense_sphere", &dense, 512, 512);
}

#[test]
fn linear_output_is_the_unquantized_colour() {
    let Some(mut r) = graphics_gpu() else {
        return;
    };
    let options = RenderOptions {
        keep_linear: true,
        ..with_visibility(40, 30)
    };
    let (frame, _) = r
        .render(&sphere_scene(ShadingModel::Phong), &options)
        .expect("render");
    let linear = frame.linear_rgb.as_deref().unwrap_or(&[]);
    assert_eq!(linear.len(), 40 * 30);
    for (i, c) in linear.iter().enumerate() {
        for k in 0..3 {
            let q = (c[k] * 255.0 + 0.5).floor();
            let byte = f32::from(frame.rgba8[4 * i + k]);
            assert!((q - byte).abs() <= 1.0, "pixel {i}: {c:?} vs {byte}");
        }
    }
    assert!(frame.coverage.is_none());
    common::assert_no_validation_messages(&r);
}

#[test]
fn rejects_a_zero_size() {
    let Some(mut r) = graphics_gpu() else {
        return;
    };
    let e = r.render(
        &sphere_scene(ShadingModel::Phong),
        &RenderOptions::new(0, 10),
    );
    assert!(matches!(e, Err(Error::Invalid(_))));
}
