//! Coverage on the GPU, checked by counting arguments: closed meshes are crossed as
//! often going in as coming out, shared edges are owned by exactly one triangle
//! (top-left rule), and equal depths go to the lower triangle id.

mod common;

use common::*;
use glam::{DVec2, Vec3};
use tileshade::{Frame, RenderOptions, Scene, ShadingModel, NO_TRIANGLE};

fn options(w: u32, h: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        count_coverage: true,
        ..RenderOptions::new(w, h)
    }
}

fn hits(frame: &Frame) -> &[[u32; 2]] {
    frame.coverage.as_ref().expect("count_coverage")
}

fn covered(frame: &Frame) -> Vec<bool> {
    frame
        .visibility
        .as_ref()
        .expect("keep_visibility")
        .iter()
        .map(|&id| id != NO_TRIANGLE)
        .collect()
}

fn sphere_scene(eye: Vec3, fov: f32) -> Scene {
    let sphere = tileshade::scene::shapes::uv_sphere(1.0, 32, 16);
    scene(
        vec![instance(sphere, ShadingModel::Phong)],
        vec![material(
            Vec3::splat(0.2),
            Vec3::splat(0.7),
            Vec3::ZERO,
            1.0,
        )],
        vec![directional_light(Vec3::new(0.0, -1.0, -1.0), Vec3::ONE)],
        camera(eye, Vec3::ZERO, fov),
    )
}

/// A closed, consistently wound mesh seen from outside: every ray crosses as many front
/// faces as back faces. Without culling `front == back` everywhere, at least one inside
/// the silhouette, none outside; with `cull_back_faces` only front faces are counted and
/// the silhouette is the same. For a convex mesh (`convex`) both counts are exactly 1.
fn check_closed_mesh(
    r: &mut tileshade::ComputeBackend,
    mut s: Scene,
    w: u32,
    h: u32,
    convex: bool,
    what: &str,
) {
    s.cull_back_faces = false;
    let all = render(r, &s, &options(w, h));
    let inside = covered(&all);
    let n_inside = inside.iter().filter(|&&c| c).count();
    assert!(n_inside > 100, "{what}: only {n_inside} pixels covered");
    for (i, (&[front, back], &inside)) in hits(&all).iter().zip(&inside).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        if inside {
            if convex {
                assert_eq!([front, back], [1, 1], "{what}: pixel ({x}, {y})");
            } else {
                assert!(front >= 1, "{what}: pixel ({x}, {y}) has no front hit");
                assert_eq!(front, back, "{what}: pixel ({x}, {y}) front - back != 0");
            }
        } else {
            assert_eq!(
                [front, back],
                [0, 0],
                "{what}: uncovered pixel ({x}, {y}) counted"
            );
        }
    }

    s.cull_back_faces = true;
    let culled = render(r, &s, &options(w, h));
    assert_eq!(
        covered(&culled),
        inside,
        "{what}: culling changed the silhouette"
    );
    for (i, (&[front, back], &inside)) in hits(&culled).iter().zip(&inside).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        assert_eq!(back, 0, "{what}: culled back face counted at ({x}, {y})");
        if inside && convex {
            assert_eq!(front, 1, "{what}: culled, pixel ({x}, {y})");
        } else if inside {
            assert!(front >= 1, "{what}: culled, pixel ({x}, {y})");
        } else {
            assert_eq!(front, 0, "{what}: culled, pixel ({x}, {y})");
        }
    }
    // The visible surface of a closed mesh is front-facing: culling changes nothing.
    assert_eq!(all.rgba8, culled.rgba8, "{what}: culling changed the image");
}

#[test]
fn closed_sphere_is_crossed_once_in_and_once_out() {
    let mut r = gpu_or_skip!();
    check_closed_mesh(
        &mut r,
        sphere_scene(Vec3::new(0.3, 0.4, 3.5), 45.0),
        128,
        96,
        true,
        "sphere",
    );
    // Off-centre, cut by the image border.
    let mut s = sphere_scene(Vec3::new(0.3, 0.4, 3.5), 45.0);
    s.camera.target_world = Vec3::new(1.6, -0.9, 0.0);
    check_closed_mesh(&mut r, s, 128, 96, true, "sphere at the border");
}

#[test]
fn sphere_filling_the_view_past_the_guard_band() {
    // Silhouette at 60° off axis with a 20° field of view: triangles near it reach
    // |x| ≈ 10 w and are clipped against the guard band; every pixel is inside.
    let mut r = gpu_or_skip!();
    let s = sphere_scene(Vec3::new(0.0, 0.0, 1.15), 20.0);
    let frame = render(&mut r, &s, &options(96, 64));
    assert!(hits(&frame).iter().all(|&h| h == [1, 1]), "{:?}", {
        let h = hits(&frame);
        h.iter()
            .enumerate()
            .find(|(_, &c)| c != [1, 1])
            .map(|(i, c)| (i % 96, i / 96, *c))
    });
    assert!(covered(&frame).iter().all(|&c| c));
}

#[test]
fn closed_bunny_front_and_back_hits_balance() {
    // bunny-lowres.obj is closed and consistently wound (every edge is shared by two
    // triangles in opposite directions), though not convex.
    let mut r = gpu_or_skip!();
    let (w, h) = (160, 120);
    let s = mesh_scene(&data_path("bunny-lowres.obj"), ShadingModel::Gouraud, w, h);
    check_closed_mesh(&mut r, s, w, h, false, "bunny-lowres");
}

/// A camera at the origin looking down −Z with a 90° field of view on a square image:
/// the point at view depth 1 of framebuffer position `(fx, fy)` (pixels, y down).
fn fb_point(fx: f64, fy: f64, size: u32) -> Vec3 {
    let half = size as f64 / 2.0;
    Vec3::new((fx / half - 1.0) as f32, -(fy / half - 1.0) as f32, -1.0)
}

fn screen_camera() -> tileshade::Camera {
    camera(Vec3::ZERO, Vec3::NEG_Z, 90.0)
}

fn flat_scene(meshes: Vec<tileshade::Mesh>) -> Scene {
    scene(
        meshes
            .into_iter()
            .map(|m| instance(m, ShadingModel::Flat))
            .collect(),
        vec![material(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)],
        vec![],
        screen_camera(),
    )
}

#[test]
fn full_screen_quad_covers_every_pixel_once() {
    let mut r = gpu_or_skip!();
    let size = 64;
    // Corners exactly on the image corners, then a quad twice as large.
    for (lo, hi) in [
        (0.0, size as f64),
        (-(size as f64) / 2.0, 1.5 * size as f64),
    ] {
        let corners = [
            fb_point(lo, hi, size),
            fb_point(hi, hi, size),
            fb_point(hi, lo, size),
            fb_point(lo, lo, size),
        ];
        let q = tileshade::scene::shapes::quad(corners, Vec3::Z);
        let frame = render(&mut r, &flat_scene(vec![q]), &options(size, size));
        for (i, &[front, back]) in hits(&frame).iter().enumerate() {
            assert_eq!(
                [front, back],
                [1, 0],
                "quad [{lo}, {hi}]: pixel ({}, {})",
                i as u32 % size,
                i as u32 / size
            );
        }
        // Both triangles own pixels (the diagonal splits the image).
        let vis = frame.visibility.as_ref().unwrap();
        for id in [0, 1] {
            assert!(vis.iter().filter(|&&v| v == id).count() > 1000);
        }
    }
}

/// 16 triangles around a centre vertex: no pixel is covered twice (the spokes at
/// 0°, 45°, 90°, … run exactly through pixel centres), pixels well inside are
/// covered once, pixels outside not at all; the counts equal the reference's.
#[test]
fn fan_of_16_triangles_covers_each_pixel_once() {
    let mut r = gpu_or_skip!();
    let size = 64u32;
    let radius = 20.0f64;
    // On a pixel centre, and on a pixel corner.
    for centre in [DVec2::new(32.5, 32.5), DVec2::new(31.0, 30.0)] {
        let snap = |v: f64| (v * 256.0).round() / 256.0;
        let mut positions = vec![fb_point(centre.x, centre.y, size)];
        for k in 0..16 {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            // Counter-clockwise in the world (y up), so front-facing on screen.
            let p = DVec2::new(
                snap(centre.x + radius * a.cos()),
                snap(centre.y - radius * a.sin()),
            );
            positions.push(fb_point(p.x, p.y, size));
        }
        let triangles: Vec<[u32; 3]> = (0..16).map(|k| [0, 1 + k, 1 + (k + 1) % 16]).collect();
        let fan = mesh(&positions, &vec![Vec3::Z; positions.len()], &triangles);
        let s = flat_scene(vec![fan]);
        let frame = render(&mut r, &s, &options(size, size));
        let inscribed = radius * (std::f64::consts::PI / 16.0).cos();
        let mut interior = 0;
        for (i, &[front, back]) in hits(&frame).iter().enumerate() {
            let (x, y) = (i as u32 % size, i as u32 / size);
            let d = (DVec2::new(x as f64 + 0.5, y as f64 + 0.5) - centre).length();
            assert_eq!(back, 0, "({x}, {y}) back-facing hit");
            assert!(
                front <= 1,
                "centre {centre}: pixel ({x}, {y}) covered {front} times"
            );
            if d < inscribed - 0.5 {
                assert_eq!(
                    front, 1,
                    "centre {centre}: interior pixel ({x}, {y}) uncovered"
                );
                interior += 1;
            } else if d > radius + 0.5 {
                assert_eq!(
                    front, 0,
                    "centre {centre}: pixel ({x}, {y}) outside covered"
                );
            }
        }
        assert!(interior > 1000);
        // Every one of the 16 triangles owns pixels; the centre pixel is owned once.
        let vis = frame.visibility.as_ref().unwrap();
        for id in 0..16 {
            assert!(vis.contains(&id), "triangle {id} owns no pixel");
        }
        let reference = reference(&s, &options(size, size));
        assert_eq!(frame.coverage, reference.coverage, "centre {centre}");
        assert_eq!(frame.visibility, reference.visibility, "centre {centre}");
    }
}

#[test]
fn equal_depth_goes_to_the_lower_triangle_id() {
    // Two coplanar, overlapping quads with different colours: in the overlap the quad
    // listed first (lower ids) is visible, whichever order they come in.
    let mut r = gpu_or_skip!();
    let size = 64;
    let a = tileshade::scene::shapes::quad(
        [
            fb_point(4.0, 60.0, size),
            fb_point(44.0, 60.0, size),
            fb_point(44.0, 4.0, size),
            fb_point(4.0, 4.0, size),
        ],
        Vec3::Z,
    );
    let mut b = tileshade::scene::shapes::quad(
        [
            fb_point(20.0, 50.0, size),
            fb_point(60.0, 50.0, size),
            fb_point(60.0, 10.0, size),
            fb_point(20.0, 10.0, size),
        ],
        Vec3::Z,
    );
    b.material = 1;
    for order in [[a.clone(), b.clone()], [b.clone(), a.clone()]] {
        let first_is_a = order[0].material == 0;
        let mut s = flat_scene(order.to_vec());
        s.materials.push(material(
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::ZERO,
            Vec3::ZERO,
            1.0,
        ));
        s.ambient = Vec3::ONE;
        let frame = render(&mut r, &s, &options(size, size));
        let vis = frame.visibility.as_ref().unwrap();
        let h = hits(&frame);
        let mut overlap = 0;
        for y in 0..size {
            for x in 0..size {
                let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
                let in_a = (4.0..44.0).contains(&fx) && (4.0..60.0).contains(&fy);
                let in_b = (20.0..60.0).contains(&fx) && (10.0..50.0).contains(&fy);
                let i = idx(&frame, x, y);
                assert_eq!(h[i][0], in_a as u32 + in_b as u32, "({x}, {y})");
                if in_a && in_b {
                    overlap += 1;
                    assert!(vis[i] < 2, "({x}, {y}) sees triangle {}", vis[i]);
                    let want = if first_is_a {
                        [255, 255, 255]
                    } else {
                        [255, 0, 0]
                    };
                    assert_eq!(frame.rgb8(x, y), want, "({x}, {y})");
                }
            }
        }
        assert_eq!(overlap, 24 * 40);
    }
}
