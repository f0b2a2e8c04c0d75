//! Numerical-stability stress tests of the geometry stages (RULES.md §1–§5): degenerate,
//! sliver, sub-pixel, huge, far-away, near-plane-crossing and coplanar triangles. Each
//! case renders on the compute rasterizer and must agree with the f64 reference, with no
//! NaN, no crack and no dropped triangle.

mod common;

use common::*;
use glam::{DVec4, Mat4, Vec3};
use tileshade::{
    Camera, ComputeBackend, Frame, FrameStats, Light, Mesh, RenderOptions, Scene, ShadingModel,
    NO_TRIANGLE,
};

/// World point on the plane `z = 0` seen by [`front_camera`] at framebuffer position
/// `(x_fb, y_fb)`, solved in f64 from the camera's own f32 matrix.
fn fb_to_world(cam: &Camera, (w, h): (u32, u32), x_fb: f64, y_fb: f64) -> Vec3 {
    let m = cam.world_rel_to_clip(w as f32 / h as f32).as_dmat4();
    let eye = cam.eye_world.as_dvec3();
    let fb = |x: f64, y: f64| {
        let c = m * DVec4::new(x - eye.x, y - eye.y, -eye.z, 1.0);
        (
            (c.x / c.w) * w as f64 / 2.0 + w as f64 / 2.0,
            (c.y / c.w) * h as f64 / 2.0 + h as f64 / 2.0,
        )
    };
    let (x0, y0) = fb(0.0, 0.0);
    let (x1, _) = fb(1.0, 0.0);
    let (_, y1) = fb(0.0, 1.0);
    Vec3::new(
        ((x_fb - x0) / (x1 - x0)) as f32,
        ((y_fb - y0) / (y1 - y0)) as f32,
        0.0,
    )
}

fn white_material() -> tileshade::Material {
    material(Vec3::splat(0.2), Vec3::splat(0.7), Vec3::splat(0.3), 10.0)
}

fn key_light() -> Light {
    point_light(Vec3::new(0.5, 0.8, 3.0), Vec3::ONE, [1.0, 0.0, 0.0])
}

/// A mesh with the same normal (+Z) at every vertex.
fn flat_mesh(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    let normals = vec![Vec3::Z; positions.len()];
    mesh(&positions, &normals, &triangles)
}

fn one_instance_scene(m: Mesh, shading: ShadingModel, cam: Camera) -> Scene {
    let mut s = scene(
        vec![instance(m, shading)],
        vec![white_material()],
        vec![key_light()],
        cam,
    );
    s.ambient = Vec3::splat(0.3);
    s
}

/// Renders on the GPU and in the reference, checks they agree, that the linear colour is
/// finite and in [0, 1], and returns both frames and the GPU's statistics.
fn check(
    r: &mut ComputeBackend,
    scene: &Scene,
    (w, h): (u32, u32),
    what: &str,
) -> (Frame, Frame, FrameStats) {
    let options = all_outputs(w, h);
    let (gpu, stats) = r
        .render(scene, &options)
        .unwrap_or_else(|e| panic!("{what}: GPU render failed: {e}"));
    assert_no_validation_messages(r);
    let refr = reference(scene, &options);
    let lin = gpu.linear_rgb.as_ref().unwrap();
    for (i, c) in lin.iter().enumerate() {
        assert!(
            c.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
            "{what}: pixel {i} linear colour {c:?} is not finite in [0, 1]"
        );
    }
    let (cmp, ties) = assert_matches_reference(scene, &gpu, &refr, what);
    eprintln!(
        "{what}: covered {} of {} px, {} tie px, max channel diff {}, in {} clipped {} \
         pieces {} zero-area {} no-centre {} off-screen {} list entries {}, {:.1} ms",
        cmp.covered,
        cmp.pixels,
        ties,
        cmp.max_channel_diff,
        stats.triangles_in,
        stats.triangles_clipped,
        stats.clipped_pieces,
        stats.culled_zero_area,
        stats.culled_no_pixel_centre,
        stats.culled_off_screen,
        stats.tile_list_entries,
        stats.wall_seconds * 1e3
    );
    (gpu, refr, stats)
}

fn coverage_of(frame: &Frame, x: u32, y: u32) -> u32 {
    let c = frame.coverage.as_ref().unwrap()[idx(frame, x, y)];
    c[0] + c[1]
}

fn covered_pixels(frame: &Frame) -> usize {
    frame
        .visibility
        .as_ref()
        .unwrap()
        .iter()
        .filter(|&&v| v != NO_TRIANGLE)
        .count()
}

#[test]
fn zero_area_and_collinear_triangles_are_culled() {
    let mut r = gpu_or_skip!();
    let size = (32, 32);
    let cam = front_camera();
    let p = |x: f64, y: f64| fb_to_world(&cam, size, x, y);
    let positions = vec![
        // 0: two equal vertices
        p(4.0, 4.0),
        p(4.0, 4.0),
        p(20.0, 9.0),
        // 1: three collinear points, exactly on pixel centres
        p(2.5, 2.5),
        p(12.5, 12.5),
        p(28.5, 28.5),
        // 2: all three vertices the same point
        p(16.5, 16.5),
        p(16.5, 16.5),
        p(16.5, 16.5),
        // 3: horizontal collinear
        p(1.0, 20.5),
        p(15.0, 20.5),
        p(30.0, 20.5),
        // 4: a real triangle that covers no pixel centre (inside one pixel)
        p(5.6, 25.6),
        p(5.95, 25.65),
        p(5.7, 25.95),
    ];
    let tris = (0..5).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    let s = one_instance_scene(flat_mesh(positions, tris), ShadingModel::Phong, cam);
    let (gpu, refr, stats) = check(&mut r, &s, size, "degenerate");
    assert_eq!(stats.culled_zero_area, 4, "zero-area count");
    assert_eq!(stats.culled_no_pixel_centre, 1, "no-pixel-centre count");
    assert_eq!(covered_pixels(&gpu), 0);
    assert_eq!(covered_pixels(&refr), 0);
    assert!(gpu.coverage.as_ref().unwrap().iter().all(|c| *c == [0, 0]));
    assert!(gpu.rgba8.chunks(4).all(|p| p == [0, 0, 0, 255]));
}

#[test]
fn slivers_with_aspect_ratio_1e6() {
    let mut r = gpu_or_skip!();
    let size = (64, 64);
    let cam = front_camera();
    let p = |x: f64, y: f64| fb_to_world(&cam, size, x, y);
    // (a) 60 px long, 6e-5 px wide, in several directions: snap to zero area or cover at
    // most a pixel centre or two; (b) a 6e4-px long, 0.06-px wide sliver (clipped);
    // (c) a 1e6:1 sliver 1 px wide whose length reaches far off screen.
    let mut positions = Vec::new();
    let mut tris = Vec::new();
    let mut add = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        let n = positions.len() as u32;
        positions.extend([p(a.0, a.1), p(b.0, b.1), p(c.0, c.1)]);
        tris.push([n, n + 1, n + 2]);
    };
    for k in 0..8 {
        let ang = k as f64 * std::f64::consts::PI / 8.0 + 0.1;
        let (dx, dy) = (ang.cos(), ang.sin());
        let (cx, cy) = (32.3, 31.7);
        add(
            (cx - 30.0 * dx, cy - 30.0 * dy),
            (cx + 30.0 * dx, cy + 30.0 * dy),
            (cx - 6e-5 * dy, cy + 6e-5 * dx),
        );
    }
    add((-3e4, 10.5), (3e4, 10.5), (0.0, 10.56));
    add((-5e5, 50.2), (5e5, 50.2), (3.0, 51.2));
    let s = one_instance_scene(flat_mesh(positions, tris), ShadingModel::Gouraud, cam);
    let (gpu, _refr, stats) = check(&mut r, &s, size, "slivers");
    // The 1-px-wide sliver crosses the whole row 50.
    for x in 0..64 {
        assert_eq!(
            gpu.visibility.as_ref().unwrap()[idx(&gpu, x, 50)],
            9,
            "row 50 pixel {x}"
        );
    }
    assert!(stats.triangles_clipped >= 1);
}

/// Fan of `n` slivers from a corner of a square to its two opposite edges: a closed
/// arrangement, so every pixel centre inside the square is covered exactly once.
#[test]
fn sliver_fan_covers_every_pixel_once() {
    let mut r = gpu_or_skip!();
    let size = (64, 64);
    let cam = front_camera();
    let p = |x: f64, y: f64| fb_to_world(&cam, size, x, y);
    let (lo, hi) = (8.0, 56.0);
    let n = 4096;
    let mut positions = vec![p(lo, lo)];
    // Along the right edge, then along the bottom edge (back towards the left).
    for i in 0..=n {
        positions.push(p(hi, lo + (hi - lo) * i as f64 / n as f64));
    }
    for i in 1..=n {
        positions.push(p(hi - (hi - lo) * i as f64 / n as f64, hi));
    }
    let tris = (1..2 * n as u32 + 1).map(|i| [0, i, i + 1]).collect();
    let s = one_instance_scene(flat_mesh(positions, tris), ShadingModel::Flat, cam);
    let (gpu, _refr, _stats) = check(&mut r, &s, size, "sliver fan");
    for y in 0..64 {
        for x in 0..64 {
            let inside = (8..56).contains(&x) && (8..56).contains(&y);
            assert_eq!(
                coverage_of(&gpu, x, y),
                inside as u32,
                "pixel ({x}, {y}) coverage"
            );
        }
    }
}

/// 100,352 sub-pixel triangles tiling one 8×8 tile: the tile-list path with one very long
/// list; every pixel of the tile covered exactly once, none outside.
#[test]
fn hundred_thousand_subpixel_triangles_in_one_tile() {
    let mut r = gpu_or_skip!();
    let size = (32, 32);
    let cam = front_camera();
    let n = 224usize; // n × n cells, 2 triangles each
    let (x0, y0, extent) = (8.0, 16.0, 8.0);
    let mut positions = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            positions.push(fb_to_world(
                &cam,
                size,
                x0 + extent * i as f64 / n as f64,
                y0 + extent * j as f64 / n as f64,
            ));
        }
    }
    let at = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut tris = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    assert!(tris.len() >= 100_000);
    let s = one_instance_scene(flat_mesh(positions, tris), ShadingModel::Phong, cam);
    let (gpu, _refr, stats) = check(&mut r, &s, size, "sub-pixel tile");
    for y in 0..32 {
        for x in 0..32 {
            let inside = (8..16).contains(&x) && (16..24).contains(&y);
            assert_eq!(
                coverage_of(&gpu, x, y),
                inside as u32,
                "pixel ({x}, {y}) coverage"
            );
        }
    }
    assert_eq!(stats.triangles_in, 100_352);
    // Almost every cell triangle holds no pixel centre in its box; the few hundred that
    // do reach the tile list and cover the 64 pixels between them.
    assert!(stats.culled_zero_area + stats.culled_no_pixel_centre >= 99_000);
    assert!(stats.tile_list_entries >= 64);
}

/// 70,000 copies of one small triangle at 70,000 depths, each covering the six pixel centres
/// around the corner the four tiles at (8, 8) share: four tile lists of 70,000 records, more
/// than one raster workgroup can walk on llvmpipe before its cap on loop iterations stops it
/// (silently: a tile's list was cut after about 40,000 entries and three of the tiles lost
/// their nearest triangle or all of them). The frame must come out whole — it is rendered
/// again in smaller chunks (`COUNTER_RASTER_RECORDS`) — with every record listed exactly once
/// in each of its tiles (the coverage counts test every listed record) and the nearest copy,
/// the last, visible.
#[test]
fn seventy_thousand_records_in_four_tiles() {
    let mut r = gpu_or_skip!();
    let size = (16, 16);
    let cam = front_camera();
    let n = 70_000usize;
    let eye = cam.eye_world;
    // Centres (x + 0.5, y + 0.5) inside: x, y >= 7 and x + y <= 16, at least 0.2 px from
    // every edge.
    let corners =
        [(6.7, 6.7), (11.1, 6.7), (6.7, 11.1)].map(|(x, y)| fb_to_world(&cam, size, x, y));
    let mut positions = Vec::with_capacity(3 * n);
    for k in 0..n {
        // Along each corner's ray from the eye: the same place on the screen, nearer for
        // larger k (view depth 1 down to 0.3).
        let t = 1.0 - 0.7 * k as f32 / n as f32;
        positions.extend(corners.iter().map(|&q| eye + (q - eye) * t));
    }
    let tris: Vec<[u32; 3]> = (0..n as u32)
        .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
        .collect();
    let s = one_instance_scene(flat_mesh(positions, tris), ShadingModel::Phong, cam);
    let (gpu, _refr, stats) = check(&mut r, &s, size, "70k records in four tiles");
    let ids = gpu.visibility.as_ref().unwrap();
    for y in 0..16 {
        for x in 0..16 {
            let inside = x >= 7 && y >= 7 && x + y <= 16;
            let expected = if inside { n as u32 } else { 0 };
            assert_eq!(
                coverage_of(&gpu, x, y),
                expected,
                "pixel ({x}, {y}) coverage"
            );
            let id = ids[idx(&gpu, x, y)];
            let nearest = if inside { n as u32 - 1 } else { NO_TRIANGLE };
            assert_eq!(id, nearest, "pixel ({x}, {y}) visible triangle");
        }
    }
    assert_eq!(stats.tile_list_entries, 4 * n as u64);
    assert!(stats.chunks > 1, "rendered in {} chunk(s)", stats.chunks);
}

/// Two triangles covering a whole 3840×2160 frame (129,600 tiles; the guard band clips
/// them): every pixel covered. Each record's tile loops in setup and bin_scatter run over
/// the whole frame, which llvmpipe's cap on a kernel's loop iterations once cut halfway
/// (binning.glsl, `LARGE_RECORD_TILES_PER_STEP`): half the image stayed background.
#[test]
fn a_quad_covering_a_3840x2160_frame() {
    let mut r = gpu_or_skip!();
    let (w, h) = (3840u32, 2160u32);
    let k = 10.0;
    let positions = vec![
        Vec3::new(-k, -k, 0.0),
        Vec3::new(k, -k, 0.0),
        Vec3::new(k, k, 0.0),
        Vec3::new(-k, k, 0.0),
    ];
    let s = one_instance_scene(
        flat_mesh(positions, vec![[0, 1, 2], [0, 2, 3]]),
        ShadingModel::Flat,
        front_camera(),
    );
    let (frame, stats) = r
        .render(&s, &RenderOptions::new(w, h))
        .expect("the 4K frame renders");
    assert_no_validation_messages(&r);
    assert_eq!(stats.pixels_shaded, u64::from(w) * u64::from(h));
    // The background is black; the lit quad is not.
    let background = frame
        .rgba8
        .chunks(4)
        .filter(|p| p[..3] == [0, 0, 0])
        .count();
    assert_eq!(background, 0, "pixels left as background");
}

/// One triangle containing `[-k, k]²` of the plane `z = 0` (the screen is about
/// `[-1.5, 1.5] × [-1, 1]`): it must cover every pixel, after clipping when `k > 4`.
fn huge_triangle_case(r: &mut ComputeBackend, k: f32, shading: ShadingModel) {
    let size = (48, 32);
    let positions = vec![
        Vec3::new(-k, -k, 0.0),
        Vec3::new(3.0 * k, -k, 0.0),
        Vec3::new(-k, 3.0 * k, 0.0),
    ];
    let s = one_instance_scene(
        flat_mesh(positions, vec![[0, 1, 2]]),
        shading,
        front_camera(),
    );
    let what = format!("huge triangle k = {k} ({shading:?})");
    let (gpu, _refr, stats) = check(r, &s, size, &what);
    assert_eq!(covered_pixels(&gpu), 48 * 32, "{what}: every pixel covered");
    if k >= 4.1 {
        assert_eq!(stats.triangles_clipped, 1, "{what}: clipped");
    }
}

/// Triangles 2×, about 4× (the guard band), 100× and 1e4× the screen: each covers the
/// whole image, the larger ones after clipping; also ±1e7 with flat and Gouraud shading.
#[test]
fn triangles_much_larger_than_the_screen() {
    let mut r = gpu_or_skip!();
    for k in [2.0f32, 3.9, 4.1, 100.0, 1e4] {
        for shading in [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ] {
            huge_triangle_case(&mut r, k, shading);
        }
    }
    for k in [1e5f32, 1e6, 1e7] {
        for shading in [ShadingModel::Flat, ShadingModel::Gouraud] {
            huge_triangle_case(&mut r, k, shading);
        }
    }
}

/// Phong shading of a triangle with coordinates of ±1e7 (the same triangle as above).
#[test]
fn phong_triangle_with_coordinates_1e7() {
    let mut r = gpu_or_skip!();
    for k in [1e5f32, 1e6, 1e7] {
        huge_triangle_case(&mut r, k, ShadingModel::Phong);
    }
}

/// A ±1e7 ground plane seen at a grazing angle, crossing the near plane. Its f32 clip
/// coordinates (good to ±0.5) cannot place the near-plane cut at w = 0.05: setup
/// recomputes and clips such triangles in f64 where the device has shaderFloat64 (lavapipe
/// has), which this test needs.
#[test]
fn ground_plane_1e7_crossing_the_near_plane() {
    let mut r = gpu_or_skip!();
    let g = 1e7f32;
    let ground = tileshade::scene::shapes::quad(
        [
            Vec3::new(-g, -1.0, -g),
            Vec3::new(g, -1.0, -g),
            Vec3::new(g, -1.0, g),
            Vec3::new(-g, -1.0, g),
        ],
        Vec3::Y,
    );
    let cam = Camera {
        near: 0.05,
        far: 1e4,
        ortho_height: None,
        ..camera(Vec3::ZERO, Vec3::new(0.0, -0.2, -1.0), 60.0)
    };
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let s = one_instance_scene(ground.clone(), shading, cam);
        let what = format!("1e7 ground plane ({shading:?})");
        let (gpu, _refr, stats) = check(&mut r, &s, (48, 32), &what);
        assert!(stats.triangles_clipped >= 1);
        assert!(covered_pixels(&gpu) > 0);
    }
}

fn sphere_scene(offset: Vec3) -> Scene {
    let sphere = tileshade::scene::shapes::uv_sphere(1.0, 24, 12);
    let mut s = scene(
        vec![tileshade::MeshInstance {
            mesh: sphere,
            object_to_world: Mat4::from_translation(offset),
            shading: ShadingModel::Phong,
        }],
        vec![white_material()],
        vec![point_light(
            offset + Vec3::new(2.0, 3.0, 4.0),
            Vec3::ONE,
            [1.0, 0.0, 0.0],
        )],
        Camera {
            near: 0.5,
            far: 10.0,
            ortho_height: None,
            ..camera(offset + Vec3::new(0.5, 0.75, 3.0), offset, 45.0)
        },
    );
    s.ambient = Vec3::splat(0.2);
    s
}

/// A unit sphere at (1e6, 1e6, 1e6) with the camera 3 units away renders like the same
/// scene at the origin (the host goes camera-relative in f64 before f32).
#[test]
fn mesh_far_from_the_origin_matches_the_origin() {
    let mut r = gpu_or_skip!();
    let size = (64, 48);
    let near = sphere_scene(Vec3::ZERO);
    let far = sphere_scene(Vec3::splat(1e6));
    let (g0, _, _) = check(&mut r, &near, size, "sphere at origin");
    let (g1, _, _) = check(&mut r, &far, size, "sphere at 1e6");
    let c = compare(&g1, &g0);
    eprintln!(
        "far vs origin: {} visibility mismatches, max channel diff {}",
        c.visibility_mismatches.len(),
        c.max_channel_diff
    );
    assert!(
        c.max_channel_diff <= 1,
        "max channel diff {}",
        c.max_channel_diff
    );
    assert!(
        c.visibility_mismatches.is_empty(),
        "{:?}",
        &c.visibility_mismatches[..c.visibility_mismatches.len().min(5)]
    );
    assert!(c.covered > 500);
}

/// Triangles crossing the near plane, fully behind the camera, and with a vertex on the
/// eye plane (w = 0) or just off it.
#[test]
fn near_plane_behind_camera_and_eye_plane() {
    let mut r = gpu_or_skip!();
    let size = (40, 40);
    let cam = Camera {
        near: 0.1,
        far: 100.0,
        ortho_height: None,
        ..camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), 70.0)
    };
    let cases: Vec<(&str, [Vec3; 3], bool)> = vec![
        (
            "crossing near",
            [
                Vec3::new(-1.0, -0.5, 0.5),
                Vec3::new(1.0, -0.5, -3.0),
                Vec3::new(-0.5, 1.0, -3.0),
            ],
            true,
        ),
        (
            "behind the camera",
            [
                Vec3::new(-1.0, -1.0, 1.0),
                Vec3::new(1.0, -1.0, 2.0),
                Vec3::new(0.0, 1.0, 0.5),
            ],
            false,
        ),
        (
            "vertex on the eye plane",
            [
                Vec3::new(0.3, 0.2, 0.0),
                Vec3::new(1.0, -1.0, -2.0),
                Vec3::new(-1.0, -0.5, -2.0),
            ],
            true,
        ),
        (
            // Seen edge-on from the eye: a line, zero area.
            "vertex at the eye",
            [
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, -1.0, -2.0),
                Vec3::new(-1.0, -0.5, -2.0),
            ],
            false,
        ),
        (
            "vertex at w = 1e-30",
            [
                Vec3::new(0.3, 0.2, -1e-30),
                Vec3::new(1.0, -1.0, -2.0),
                Vec3::new(-1.0, -0.5, -2.0),
            ],
            true,
        ),
        (
            "vertex at w = -1e-7",
            [
                Vec3::new(0.3, 0.2, 1e-7),
                Vec3::new(1.0, -1.0, -2.0),
                Vec3::new(-1.0, -0.5, -2.0),
            ],
            true,
        ),
    ];
    for (what, v, visible) in cases {
        let m = flat_mesh(v.to_vec(), vec![[0, 1, 2]]);
        for shading in [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ] {
            let s = one_instance_scene(m.clone(), shading, cam);
            let what = format!("{what} ({shading:?})");
            let (gpu, _refr, stats) = check(&mut r, &s, size, &what);
            assert_eq!(covered_pixels(&gpu) > 0, visible, "{what}: coverage");
            if !visible {
                assert_eq!(stats.tile_list_entries, 0, "{what}: nothing binned");
            }
        }
    }
}

/// A closed grid whose vertices lie exactly on pixel centres and on tile borders
/// (multiples of 8 pixels): every pixel inside covered exactly once.
#[test]
fn vertices_on_pixel_centres_and_tile_borders() {
    let mut r = gpu_or_skip!();
    let size = (48, 48);
    let cam = front_camera();
    for (what, coords) in [
        (
            "pixel centres",
            vec![4.5, 8.5, 13.5, 16.5, 23.5, 24.5, 31.5, 40.5],
        ),
        ("tile borders", vec![0.0, 8.0, 16.0, 24.0, 32.0, 40.0, 48.0]),
    ] {
        let n = coords.len();
        let mut positions = Vec::new();
        for &y in &coords {
            for &x in &coords {
                positions.push(fb_to_world(&cam, size, x, y));
            }
        }
        let at = |i: usize, j: usize| (j * n + i) as u32;
        let mut tris = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                // Alternate the diagonal so both orientations of shared edges occur.
                if (i + j) % 2 == 0 {
                    tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                    tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                } else {
                    tris.push([at(i, j), at(i + 1, j), at(i, j + 1)]);
                    tris.push([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
        let s = one_instance_scene(flat_mesh(positions, tris), ShadingModel::Gouraud, cam);
        let (gpu, _refr, _stats) = check(&mut r, &s, size, what);
        let (lo, hi) = (coords[0], coords[n - 1]);
        for y in 0..48u32 {
            for x in 0..48u32 {
                let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
                // Top-left rule: a centre on the left/top border is in, right/bottom out.
                let inside = cx >= lo && cx < hi && cy >= lo && cy < hi;
                assert_eq!(
                    coverage_of(&gpu, x, y),
                    inside as u32,
                    "{what}: pixel ({x}, {y}) coverage"
                );
            }
        }
    }
}

/// near = 1e-4 with far = 1e6: overlapping surfaces at depth 1 and 1.01, a far wall at
/// 1e5, still ordered like the reference.
#[test]
fn near_1e4_far_1e6() {
    let mut r = gpu_or_skip!();
    let size = (48, 48);
    let cam = Camera {
        near: 1e-4,
        far: 1e6,
        ortho_height: None,
        ..camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), 60.0)
    };
    let square = |z: f32, s: f32, dx: f32| {
        tileshade::scene::shapes::quad(
            [
                Vec3::new(-s + dx, -s, z),
                Vec3::new(s + dx, -s, z),
                Vec3::new(s + dx, s, z),
                Vec3::new(-s + dx, s, z),
            ],
            Vec3::Z,
        )
    };
    let mut mats = vec![white_material(), white_material(), white_material()];
    mats[1].diffuse = Vec3::new(0.9, 0.1, 0.1);
    mats[2].diffuse = Vec3::new(0.1, 0.1, 0.9);
    let mut a = square(-1.01, 0.5, 0.2);
    a.material = 1;
    let b = square(-1.0, 0.4, -0.2);
    let mut c = square(-1e5, 1e5, 0.0);
    c.material = 2;
    let mut s = scene(
        vec![
            instance(c, ShadingModel::Phong),
            instance(a, ShadingModel::Phong),
            instance(b, ShadingModel::Gouraud),
        ],
        mats,
        vec![key_light()],
        cam,
    );
    s.ambient = Vec3::splat(0.3);
    let (gpu, _refr, _stats) = check(&mut r, &s, size, "near 1e-4 far 1e6");
    // The centre sees the nearest square (ids 4, 5), not the one behind (2, 3).
    let v = gpu.visibility.as_ref().unwrap()[idx(&gpu, 22, 24)];
    assert!(v == 4 || v == 5, "centre sees triangle {v}");
    assert_eq!(covered_pixels(&gpu), 48 * 48);
}

/// Coplanar overlapping triangles: the lower id wins everywhere they overlap, the same
/// in two renders; swapping the instance order swaps the winner.
#[test]
fn coplanar_overlaps_lower_id_wins() {
    let mut r = gpu_or_skip!();
    let size = (40, 40);
    let cam = front_camera();
    let p = |x: f64, y: f64| fb_to_world(&cam, size, x, y);
    let tri_a = flat_mesh(
        vec![p(2.0, 3.0), p(37.0, 5.0), p(10.0, 36.0)],
        vec![[0, 1, 2]],
    );
    let mut tri_b = flat_mesh(
        vec![p(36.0, 36.0), p(4.0, 20.0), p(30.0, 1.0)],
        vec![[0, 1, 2]],
    );
    tri_b.material = 1;
    let mut mats = vec![white_material(), white_material()];
    mats[0].diffuse = Vec3::new(0.9, 0.1, 0.1);
    mats[1].diffuse = Vec3::new(0.1, 0.9, 0.1);
    let build = |first: &Mesh, second: &Mesh| {
        let mut s = scene(
            vec![
                instance(first.clone(), ShadingModel::Phong),
                instance(second.clone(), ShadingModel::Flat),
            ],
            mats.clone(),
            vec![key_light()],
            cam,
        );
        s.ambient = Vec3::splat(0.3);
        s
    };
    let ab = build(&tri_a, &tri_b);
    let ba = build(&tri_b, &tri_a);
    let (g1, _, _) = check(&mut r, &ab, size, "coplanar a,b");
    let (g2, _, _) = check(&mut r, &ab, size, "coplanar a,b again");
    assert_eq!(g1, g2, "two renders of the same scene differ");
    let (g3, _, _) = check(&mut r, &ba, size, "coplanar b,a");
    let mut overlap = 0;
    for y in 0..40 {
        for x in 0..40 {
            let i = idx(&g1, x, y);
            let cov = g1.coverage.as_ref().unwrap()[i];
            let v1 = g1.visibility.as_ref().unwrap()[i];
            let v3 = g3.visibility.as_ref().unwrap()[i];
            if cov[0] + cov[1] == 2 {
                overlap += 1;
                assert_eq!(v1, 0, "a,b: pixel ({x}, {y}) must see the first triangle");
                assert_eq!(v3, 0, "b,a: pixel ({x}, {y}) must see the first triangle");
                assert_ne!(g1.rgb8(x, y), g3.rgb8(x, y), "winner swapped at ({x}, {y})");
            }
        }
    }
    eprintln!("coplanar: {overlap} overlap pixels");
    assert!(overlap > 100);
}
