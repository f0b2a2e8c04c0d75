//! The GPU compute rasterizer against the f64 reference renderer (`tileshade::reference`),
//! which follows the same rules: identical visibility buffers (0 mismatching pixels)
//! and 8-bit colours within 1 per channel, for every shading model.

mod common;

use common::*;
use glam::{Mat4, Vec3};
use tileshade::{DepthCue, Interpolation, RenderOptions, Scene, ShadingModel};

fn options(w: u32, h: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        keep_linear: true,
        count_coverage: true,
        ..RenderOptions::new(w, h)
    }
}

/// Renders on both, asserts they agree (and that coverage counts agree too); returns the
/// number of pixels at f32 depth ties (see [`assert_matches_reference`]).
fn check_ties(r: &mut tileshade::ComputeBackend, s: &Scene, w: u32, h: u32, what: &str) -> usize {
    let o = options(w, h);
    let g = render(r, s, &o);
    let c = reference(s, &o);
    let (cmp, ties) = assert_matches_reference(s, &g, &c, what);
    let linear = g.linear_rgb.as_ref().unwrap();
    assert!(
        linear.iter().flatten().all(|v| (0.0..=1.0).contains(v)),
        "{what}: a linear colour is NaN or outside [0, 1]"
    );
    assert!(
        cmp.covered > 200,
        "{what}: only {} pixels covered",
        cmp.covered
    );
    if ties == 0 {
        assert_eq!(g.coverage, c.coverage, "{what}: coverage counts differ");
    }
    ties
}

/// [`check_ties`] for scenes with no f32 depth tie at all: 0 mismatching pixels.
fn check(r: &mut tileshade::ComputeBackend, s: &Scene, w: u32, h: u32, what: &str) {
    assert_eq!(
        check_ties(r, s, w, h, what),
        0,
        "{what}: visibility must match exactly"
    );
}

fn sphere_scene(shading: ShadingModel, segments: u32, rings: u32) -> Scene {
    let sphere = tileshade::scene::shapes::uv_sphere(1.0, segments, rings);
    let mut s = scene(
        vec![
            tileshade::MeshInstance {
                mesh: sphere.clone(),
                object_to_world: Mat4::from_translation(Vec3::new(-0.6, 0.0, 0.0)),
                shading,
            },
            // A second, scaled and rotated sphere behind and overlapping the first.
            tileshade::MeshInstance {
                mesh: sphere,
                object_to_world: Mat4::from_translation(Vec3::new(1.0, 0.3, -1.5))
                    * Mat4::from_rotation_z(0.7)
                    * Mat4::from_scale(Vec3::new(1.3, 0.8, 1.0)),
                shading,
            },
        ],
        vec![material(
            Vec3::new(0.3, 0.4, 0.5),
            Vec3::new(0.5, 0.6, 0.7),
            Vec3::splat(0.7),
            25.0,
        )],
        vec![
            point_light(
                Vec3::new(-3.0, 3.0, 4.0),
                Vec3::new(1.0, 0.9, 0.8),
                [1.0, 0.05, 0.01],
            ),
            directional_light(Vec3::new(0.6, -0.2, -0.5), Vec3::new(0.2, 0.3, 0.6)),
        ],
        camera(Vec3::new(0.5, 0.8, 4.5), Vec3::new(0.2, 0.0, -0.3), 50.0),
    );
    s.ambient = Vec3::splat(0.15);
    s.background = Vec3::new(0.1, 0.12, 0.15);
    s
}

#[test]
fn spheres_every_shading_model() {
    let mut r = gpu_or_skip!();
    for shading in MODELS {
        for (seg, rings) in [(12, 6), (48, 24)] {
            let s = sphere_scene(shading, seg, rings);
            check(
                &mut r,
                &s,
                256,
                192,
                &format!("spheres {seg}x{rings} {shading:?}"),
            );
        }
    }
}

#[test]
fn spheres_with_depth_cue_culling_and_affine() {
    let mut r = gpu_or_skip!();
    for shading in MODELS {
        let mut s = sphere_scene(shading, 24, 12);
        s.depth_cue = Some(DepthCue {
            front: 3.5,
            back: 7.0,
            scale_front: 1.0,
            scale_back: 0.3,
            color: Vec3::new(0.6, 0.6, 0.7),
        });
        s.cull_back_faces = true;
        check(
            &mut r,
            &s,
            200,
            150,
            &format!("spheres, depth cue, culled {shading:?}"),
        );
        s.interpolation = Interpolation::Affine;
        check(
            &mut r,
            &s,
            200,
            150,
            &format!("spheres, affine {shading:?}"),
        );
    }
}

fn check_mesh_file(name: &str) {
    let mut r = gpu_or_skip!();
    let (w, h) = (256, 192);
    for shading in MODELS {
        let s = mesh_scene(&data_path(name), shading, w, h);
        check(&mut r, &s, w, h, &format!("{name} {shading:?}"));
    }
}

#[test]
fn teapot_every_shading_model() {
    check_mesh_file("teapot.obj");
}

#[test]
fn spider_with_its_materials_every_shading_model() {
    let (scene, _) =
        tileshade::scene::load_mesh_scene(&data_path("spider.obj"), ShadingModel::Phong, None, 1.0)
            .unwrap();
    // The MTL's materials are used (not the fallback).
    assert!(scene.materials.len() >= 4, "{:?}", scene.materials);
    assert!(scene.materials.iter().all(|m| m.name != "default"));
    check_mesh_file("spider.obj");
}

#[test]
fn bunny_lowres_every_shading_model() {
    check_mesh_file("bunny-lowres.obj");
}

#[test]
fn teapots_every_shading_model() {
    check_mesh_file("teapots.obj");
}

/// ship.obj has triangle pairs whose three world positions are collinear (triangles 21
/// and 22: all vertices share y and z); after snapping they become slivers of non-zero
/// area, one front- and one back-facing, covering pixel (153, 82) of a 256 × 192 image
/// at f64 depths 3.7e-9 apart, far below f32 resolution at depth 0.87 (6e-8). The GPU's
/// f32 depth plane (RULES.md §5) cannot order them like the f64 reference: that pixel,
/// and only such depth-tie pixels, may differ.
#[test]
fn ship_every_shading_model_up_to_f32_depth_ties() {
    let mut r = gpu_or_skip!();
    let (w, h) = (256, 192);
    for shading in MODELS {
        let s = mesh_scene(&data_path("ship.obj"), shading, w, h);
        let ties = check_ties(&mut r, &s, w, h, &format!("ship.obj {shading:?}"));
        assert!(ties <= 2, "ship.obj {shading:?}: {ties} depth-tie pixels");
    }
}

#[test]
fn demo_scene() {
    let mut r = gpu_or_skip!();
    let (w, h) = tileshade::scene::DEMO_SIZE;
    // Half size, same aspect ratio the camera is framed for.
    check(
        &mut r,
        &tileshade::scene::demo_scene(),
        w / 2,
        h / 2,
        "demo",
    );
}

/// Image sizes that are not multiples of any tile or workgroup size, down to one pixel.
#[test]
fn odd_image_sizes() {
    let mut r = gpu_or_skip!();
    for (w, h) in [
        (1, 1),
        (3, 2),
        (17, 5),
        (129, 33),
        (257, 131),
        (600, 7),
        (7, 300),
    ] {
        let mut s = sphere_scene(ShadingModel::Phong, 24, 12);
        // Keep the camera's framing independent of the aspect ratio: a wide fov.
        s.camera.fov_y_degrees = if w >= h { 60.0 } else { 120.0 };
        let o = options(w, h);
        let g = render(&mut r, &s, &o);
        let c = reference(&s, &o);
        let (_, ties) = assert_matches_reference(&s, &g, &c, &format!("{w}x{h}"));
        assert_eq!(ties, 0, "{w}x{h}");
        assert_eq!(g.coverage, c.coverage, "{w}x{h}");
    }
}

/// A floor that runs under and behind the eye: its triangles cross the near plane
/// (z = 0 in clip space) and w = 0, and are clipped (RULES.md §2).
#[test]
fn geometry_crossing_the_near_plane() {
    let mut r = gpu_or_skip!();
    // Two huge triangles around the point under the eye, much of each behind it.
    let floor = tileshade::scene::shapes::plane(40.0);
    for shading in MODELS {
        let mut s = scene(
            vec![tileshade::MeshInstance {
                mesh: floor.clone(),
                object_to_world: Mat4::from_rotation_y(0.3),
                shading,
            }],
            vec![material(
                Vec3::splat(0.2),
                Vec3::new(0.7, 0.6, 0.5),
                Vec3::splat(0.5),
                20.0,
            )],
            vec![point_light(
                Vec3::new(0.5, 0.8, -2.0),
                Vec3::splat(1.0),
                [0.3, 0.2, 0.1],
            )],
            camera(Vec3::new(0.2, 1.0, 0.0), Vec3::new(0.0, 0.2, -4.0), 75.0),
        );
        s.ambient = Vec3::splat(0.3);
        s.depth_cue = Some(DepthCue {
            front: 1.0,
            back: 15.0,
            scale_front: 1.0,
            scale_back: 0.2,
            color: Vec3::new(0.5, 0.6, 0.8),
        });
        check(
            &mut r,
            &s,
            160,
            120,
            &format!("floor through the eye {shading:?}"),
        );
    }
}

/// 3000 small quads stacked over the same 20 × 20 pixels at different depths (6000
/// triangles in one tile), in scrambled depth order: every pixel counts all of them and
/// the nearest wins.
#[test]
fn thousands_of_triangles_in_one_tile() {
    let mut r = gpu_or_skip!();
    let n = 3000;
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for k in 0..n {
        // A permutation of depths so that the nearest is not first or last.
        let depth = 2.0 + ((k * 1777 + 1234) % n) as f32 * 0.001;
        let base = positions.len() as u32;
        let half = 0.1 * depth;
        let shift = (k % 7) as f32 * 0.001 * depth;
        for (x, y) in [(-half, -half), (half, -half), (half, half), (-half, half)] {
            positions.push(Vec3::new(x + shift, y, -depth));
        }
        triangles.push([base, base + 1, base + 2]);
        triangles.push([base, base + 2, base + 3]);
    }
    let normals = vec![Vec3::Z; positions.len()];
    let stack = mesh(&positions, &normals, &triangles);
    let mut s = scene(
        vec![instance(stack, ShadingModel::Phong)],
        vec![material(
            Vec3::splat(0.3),
            Vec3::splat(0.6),
            Vec3::splat(0.4),
            10.0,
        )],
        vec![point_light(
            Vec3::new(0.1, 0.2, 0.0),
            Vec3::ONE,
            [1.0, 0.0, 0.0],
        )],
        camera(Vec3::ZERO, Vec3::NEG_Z, 90.0),
    );
    s.ambient = Vec3::splat(0.5);
    let (w, h) = (128, 128);
    let o = options(w, h);
    let g = render(&mut r, &s, &o);
    let c = reference(&s, &o);
    let (_, ties) = assert_matches_reference(&s, &g, &c, "stack");
    assert_eq!(ties, 0);
    assert_eq!(g.coverage, c.coverage);
    // The centre pixel is inside every quad; the nearest is the one at depth 2.
    let centre = idx(&g, w / 2, h / 2);
    assert_eq!(g.coverage.as_ref().unwrap()[centre][0], n as u32);
    let vis = g.visibility.as_ref().unwrap()[centre];
    let nearest = (0..n).find(|k| (k * 1777 + 1234) % n == 0).unwrap() as u32;
    assert!(nearest != 0 && nearest != n as u32 - 1);
    assert_eq!(
        vis / 2,
        nearest,
        "nearest quad is {nearest}, got triangle {vis}"
    );
}

/// Vertex normals pointing against the winding (an inside-out sphere's normals): the
/// flat face normal is negated to agree with n0 + n1 + n2 (RULES.md §7), Gouraud and
/// Phong light the inward normals.
///
/// This scene at 160 × 120 also has one snapping tie: vertex 104 (second sphere) has
/// `x_fb · 256 = 30832.50106` in f64, which rounds to 30833, but the GPU's f32 value is
/// exactly 30832.5 (the f32 spacing there is 1/512), which rounds to even, 30832. So
/// pixel (120, 50) is covered by triangle 372 on the GPU and by 371 in the reference.
/// Such pixels are allowed (and counted); any other mismatch fails.
#[test]
fn normals_against_the_winding() {
    let mut r = gpu_or_skip!();
    for shading in MODELS {
        let mut s = sphere_scene(shading, 16, 8);
        for inst in &mut s.instances {
            for n in &mut inst.mesh.normals_object {
                *n = -*n;
            }
        }
        s.lights.push(point_light(
            Vec3::new(-0.6, 0.0, 0.2),
            Vec3::new(0.8, 0.5, 0.2),
            [1.0, 0.0, 0.0],
        ));
        let what = format!("inward normals {shading:?}");
        let ties = check_ties(&mut r, &s, 160, 120, &what);
        assert!(ties <= 2, "{what}: {ties} tie pixels");
    }
}
