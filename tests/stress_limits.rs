//! Stress suite, limits of the compute rasterizer: a 10-million-triangle mesh renders in
//! chunks with exact coverage; tile lists that overflow their first allocation are grown
//! and the frame re-run, never truncated; 256 lights; a scene without triangles.

mod common;

use glam::Vec3;
use std::time::Instant;
use tileshade::{Camera, RenderOptions, NO_TRIANGLE};

/// Side of the square images of these tests' cameras with a 90° field of view: at view
/// distance `d` the visible half-extent is exactly `d` (tan 45° = 1).
fn camera_90(eye_z: f32, near: f32, far: f32) -> Camera {
    Camera {
        near,
        far,
        ortho_height: None,
        ..common::camera(Vec3::new(0.0, 0.0, eye_z), Vec3::ZERO, 90.0)
    }
}

/// A `quads × quads` grid of two-triangle quads in the plane z = 0 spanning
/// `[lo, hi]²`, as a mesh with shared (bit-identical) vertices.
fn grid_mesh(quads: u32, lo: f32, hi: f32) -> tileshade::Mesh {
    let n = quads as usize + 1;
    let step = (hi - lo) / quads as f32;
    let coord = |i: usize| {
        if i == n - 1 {
            hi
        } else {
            lo + i as f32 * step
        }
    };
    let mut positions = Vec::with_capacity(n * n);
    for j in 0..n {
        let y = coord(j);
        for i in 0..n {
            positions.push(Vec3::new(coord(i), y, 0.0));
        }
    }
    let normals = vec![Vec3::Z; n * n];
    let mut triangles = Vec::with_capacity(2 * quads as usize * quads as usize);
    for j in 0..quads as usize {
        for i in 0..quads as usize {
            let a = (j * n + i) as u32;
            let b = a + 1;
            let c = a + n as u32;
            let d = c + 1;
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    tileshade::Mesh {
        name: "grid".into(),
        positions_object: positions,
        normals_object: normals,
        triangles,
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

fn grey_material() -> tileshade::Material {
    common::material(Vec3::splat(0.2), Vec3::splat(0.7), Vec3::splat(0.2), 16.0)
}

/// Grid quads per side; 2 · QUADS² triangles (2 · 2237² = 10,008,338).
const QUADS: u32 = 2237;

#[test]
fn ten_million_triangles_render_in_chunks_with_exact_coverage() {
    let mut renderer = gpu_or_skip!();
    const SIZE: u32 = 512;
    // Pixels [MARGIN, SIZE - MARGIN) on both axes: the rectangle's edges lie on pixel
    // boundaries (exact binary fractions in NDC), so no pixel centre is on them.
    const MARGIN: u32 = 32;
    let extent = 1.0 - 2.0 * MARGIN as f32 / SIZE as f32; // 0.875
    let build = Instant::now();
    let mesh = grid_mesh(QUADS, -extent, extent);
    let triangles = mesh.triangles.len();
    assert!(triangles >= 10_000_000);
    let scene = common::scene(
        vec![common::instance(mesh, tileshade::ShadingModel::Flat)],
        vec![grey_material()],
        vec![common::directional_light(
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::ONE,
        )],
        camera_90(1.0, 0.5, 2.0),
    );
    let build_seconds = build.elapsed().as_secs_f64();
    let options = RenderOptions {
        keep_visibility: true,
        count_coverage: true,
        ..RenderOptions::new(SIZE, SIZE)
    };
    let start = Instant::now();
    let (frame, stats) = renderer.render(&scene, &options).expect("10M render");
    let render_seconds = start.elapsed().as_secs_f64();
    common::assert_no_validation_messages(&renderer);
    eprintln!(
        "{triangles} triangles: built in {build_seconds:.2} s, rendered in {render_seconds:.2} s \
         ({} chunks, {} retries, GPU {:.1} ms, upload {:.2} s, {} MiB GPU buffers, \
         {} culled without a pixel centre)",
        stats.chunks,
        stats.retries,
        stats.gpu_nanoseconds() / 1e6,
        stats.upload_seconds,
        stats.gpu_buffer_bytes >> 20,
        stats.culled_no_pixel_centre
    );
    assert!(
        stats.chunks > 1,
        "10M triangles must exceed one storage buffer"
    );
    assert_eq!(stats.triangles_in, triangles as u64);
    let coverage = frame.coverage.as_ref().unwrap();
    let visibility = frame.visibility.as_ref().unwrap();
    let mut wrong = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let i = (y * SIZE + x) as usize;
            let inside =
                (MARGIN..SIZE - MARGIN).contains(&x) && (MARGIN..SIZE - MARGIN).contains(&y);
            let hits = coverage[i][0] + coverage[i][1];
            let visible = visibility[i] != NO_TRIANGLE;
            if hits != u32::from(inside) || visible != inside {
                wrong.push((x, y, coverage[i], visibility[i]));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} pixels not covered exactly once inside / never outside the rectangle, first \
         (x, y, [front, back], id): {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(10)]
    );
    let inside = u64::from(SIZE - 2 * MARGIN).pow(2);
    assert_eq!(stats.pixels_shaded, inside, "pixels shaded");
}

/// 5,000 large triangles (each 80–256 pixels across, so each spans hundreds of 8×8 tiles)
/// at distinct depths, in shuffled depth order, with vertices on whole pixels.
fn overlapping_scene(count: usize, size: u32) -> tileshade::Scene {
    let mut rng = common::SplitMix64(0x005e_ed0f_7113);
    let mut order: Vec<usize> = (0..count).collect();
    for i in (1..count).rev() {
        order.swap(i, rng.range(0, i as i64) as usize);
    }
    let half = size as i64 / 2;
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for (t, &rank) in order.iter().enumerate() {
        // View distances 2 .. 8, 1.2e-3 apart.
        let dist = 2.0 + 6.0 * rank as f64 / count as f64;
        let (cx, cy) = (rng.range(-half, half), rng.range(-half, half));
        for _ in 0..3 {
            let r = rng.range(40, 128);
            let px = (cx + rng.range(-r, r)).clamp(-half - 16, half + 16);
            let py = (cy + rng.range(-r, r)).clamp(-half - 16, half + 16);
            // Pixel offset from the centre → NDC → world at distance `dist` (y up).
            let (nx, ny) = (px as f64 / half as f64, py as f64 / half as f64);
            positions.push(Vec3::new(
                (nx * dist) as f32,
                (-ny * dist) as f32,
                -dist as f32,
            ));
        }
        let b = 3 * t as u32;
        triangles.push([b, b + 1, b + 2]);
    }
    let normals = vec![Vec3::Z; positions.len()];
    common::scene(
        vec![common::instance(
            common::mesh(&positions, &normals, &triangles),
            tileshade::ShadingModel::Flat,
        )],
        vec![grey_material()],
        vec![common::point_light(
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::ONE,
            [1.0, 0.0, 0.05],
        )],
        Camera {
            eye_world: Vec3::ZERO,
            target_world: Vec3::new(0.0, 0.0, -1.0),
            up_world: Vec3::Y,
            fov_y_degrees: 90.0,
            near: 1.0,
            far: 10.0,
            ortho_height: None,
        },
    )
}

#[test]
fn overflowing_tile_lists_are_grown_not_truncated() {
    let mut renderer = gpu_or_skip!();
    const SIZE: u32 = 256;
    let scene = overlapping_scene(5_000, SIZE);
    let options = common::all_outputs(SIZE, SIZE);
    let start = Instant::now();
    let (gpu, stats) = renderer.render(&scene, &options).expect("render");
    let gpu_seconds = start.elapsed().as_secs_f64();
    common::assert_no_validation_messages(&renderer);
    let start = Instant::now();
    let reference = common::reference(&scene, &options);
    eprintln!(
        "5000 overlapping triangles: GPU {gpu_seconds:.2} s, {} retries, {} tile-list \
         entries; reference {:.2} s",
        stats.retries,
        stats.tile_list_entries,
        start.elapsed().as_secs_f64()
    );
    assert!(
        stats.retries >= 1,
        "the scene needs {} tile-list entries: more than the first allocation",
        stats.tile_list_entries
    );
    let c = common::compare(&gpu, &reference);
    assert!(
        c.visibility_mismatches.is_empty(),
        "{} pixels see another triangle than the reference, first (x, y, gpu, reference): {:?}",
        c.visibility_mismatches.len(),
        &c.visibility_mismatches[..c.visibility_mismatches.len().min(10)]
    );
    assert_eq!(gpu.coverage, reference.coverage, "coverage counts");
    assert!(
        c.covered > (SIZE * SIZE / 2) as usize,
        "most pixels covered"
    );
    common::assert_matches_reference(&scene, &gpu, &reference, "overlapping");
}

#[test]
fn many_lights_match_the_reference() {
    let mut renderer = gpu_or_skip!();
    let mut rng = common::SplitMix64(256);
    let mut lights = Vec::new();
    for i in 0..256 {
        let p = Vec3::new(
            (rng.unit() * 8.0 - 4.0) as f32,
            (rng.unit() * 8.0 - 4.0) as f32,
            (rng.unit() * 4.0 + 1.0) as f32,
        );
        let intensity = Vec3::splat(0.004 + 0.004 * (i % 3) as f32);
        lights.push(if i % 4 == 0 {
            common::directional_light(-p, intensity)
        } else {
            common::point_light(p, intensity, [1.0, 0.05, 0.01])
        });
    }
    let scene = tileshade::Scene {
        ambient: Vec3::splat(0.05),
        ..common::scene(
            vec![common::instance(
                tileshade::scene::shapes::uv_sphere(1.0, 32, 16),
                tileshade::ShadingModel::Phong,
            )],
            vec![common::material(
                Vec3::splat(0.3),
                Vec3::new(0.8, 0.6, 0.4),
                Vec3::splat(0.5),
                24.0,
            )],
            lights,
            common::camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 40.0),
        )
    };
    let options = common::all_outputs(96, 96);
    let gpu = common::render(&mut renderer, &scene, &options);
    let reference = common::reference(&scene, &options);
    let (c, _) = common::assert_matches_reference(&scene, &gpu, &reference, "256 lights");
    assert!(c.covered > 1000, "the sphere is visible");
    // 256 lights add up: the centre is brighter than with ambient alone.
    let centre = common::linear(&gpu, 48, 48);
    assert!(centre.max_element() > 0.3, "lit: {centre:?}");
}

#[test]
fn scenes_without_triangles_render_the_background() {
    let mut renderer = gpu_or_skip!();
    let background = Vec3::new(0.2, 0.4, 0.6);
    let empty_mesh = common::mesh(&[], &[], &[]);
    for (what, instances) in [
        ("no instances", vec![]),
        (
            "an empty mesh",
            vec![common::instance(empty_mesh, tileshade::ShadingModel::Phong)],
        ),
    ] {
        let scene = tileshade::Scene {
            background,
            ..common::scene(
                instances,
                vec![grey_material()],
                vec![common::directional_light(Vec3::NEG_Z, Vec3::ONE)],
                common::camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 40.0),
            )
        };
        let options = common::all_outputs(40, 30);
        let (frame, stats) = renderer
            .render(&scene, &options)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        common::assert_no_validation_messages(&renderer);
        assert_eq!(stats.pixels_shaded, 0, "{what}");
        let want = background.as_dvec3().to_array().map(common::quantize);
        for y in 0..30 {
            for x in 0..40 {
                assert_eq!(frame.rgb8(x, y), want, "{what}: pixel ({x}, {y})");
            }
        }
        assert!(frame
            .visibility
            .as_ref()
            .unwrap()
            .iter()
            .all(|&v| v == NO_TRIANGLE));
        assert!(frame
            .coverage
            .as_ref()
            .unwrap()
            .iter()
            .all(|&c| c == [0, 0]));
        let reference = common::reference(&scene, &options);
        assert_eq!(
            frame.rgba8, reference.rgba8,
            "{what}: same as the reference"
        );
    }
}
