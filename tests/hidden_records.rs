//! Raster skips a tile's records that lie behind everything the tile already keeps
//! (shaders/compute/raster.comp; bin_scatter lists the front faces first so the back faces
//! usually meet a covered tile). Skipping must never change what a pixel sees: a record at
//! the kept depth can still win on its smaller id, and one a little in front must win.
//! Oracles: the same frame with coverage counting on (which tests every record), the f64
//! reference, and the winner each case implies.

mod common;

use common::*;
use glam::Vec3;
use tileshade::{ComputeBackend, Frame, Mesh, RenderOptions, Scene, ShadingModel};

const SIZE: (u32, u32) = (48, 44);

/// A grid of `cells × cells` quads over `[-half, half]²` at height `z(x)`, two triangles a
/// quad, wound towards the eye (`toward_eye`) or away from it.
fn grid(cells: u32, half: f32, z: impl Fn(f32) -> f32, toward_eye: bool) -> Mesh {
    let n = cells + 1;
    let mut positions = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let x = -half + 2.0 * half * i as f32 / cells as f32;
            let y = -half + 2.0 * half * j as f32 / cells as f32;
            positions.push(Vec3::new(x, y, z(x)));
        }
    }
    let mut triangles = Vec::new();
    for j in 0..cells {
        for i in 0..cells {
            let a = j * n + i;
            let (b, c, d) = (a + 1, a + n, a + n + 1);
            if toward_eye {
                triangles.push([a, b, d]);
                triangles.push([a, d, c]);
            } else {
                triangles.push([a, d, b]);
                triangles.push([a, c, d]);
            }
        }
    }
    let normals = vec![Vec3::Z; positions.len()];
    mesh(&positions, &normals, &triangles)
}

/// The back-facing `behind` mesh first (the smaller ids), then a fine front-facing grid on the
/// plane `z = 0`: 32 records a tile, so the back faces come four batches after the tile is
/// covered.
fn two_layer_scene(behind: Mesh) -> Scene {
    let front = grid(36, 1.2, |_| 0.0, true);
    let mut s = scene(
        vec![
            instance(behind, ShadingModel::Flat),
            instance(front, ShadingModel::Flat),
        ],
        vec![material(
            Vec3::splat(0.2),
            Vec3::splat(0.7),
            Vec3::ZERO,
            1.0,
        )],
        vec![point_light(
            Vec3::new(0.3, 0.4, 2.0),
            Vec3::ONE,
            [1.0, 0.0, 0.0],
        )],
        front_camera(),
    );
    s.ambient = Vec3::splat(0.3);
    s
}

/// Renders `scene` as the skipping raster sees it (visible ids, no coverage counts) and with
/// coverage counting (every record tested); the two must see the same triangle at every
/// pixel, and the skipping frame must agree with the reference.
fn render_both(r: &mut ComputeBackend, scene: &Scene, what: &str) -> (Frame, Frame) {
    let (w, h) = SIZE;
    let skipping = render(r, scene, &ids_and_linear(w, h));
    let counting = render(r, scene, &all_outputs(w, h));
    let ids = skipping.visibility.as_ref().unwrap();
    assert_eq!(
        ids,
        counting.visibility.as_ref().unwrap(),
        "{what}: the visible ids differ when every record is tested"
    );
    assert_eq!(skipping.rgba8, counting.rgba8, "{what}: the colours differ");
    let options = RenderOptions {
        keep_visibility: true,
        keep_linear: true,
        count_coverage: true,
        ..RenderOptions::new(w, h)
    };
    assert_matches_reference(scene, &counting, &reference(scene, &options), what);
    (skipping, counting)
}

/// Every pixel's visible id, with the number of front- and back-facing records that covered
/// it (from the counting frame).
fn pixels(skipping: &Frame, counting: &Frame) -> Vec<(u32, [u32; 2])> {
    let ids = skipping.visibility.as_ref().unwrap();
    let coverage = counting.coverage.as_ref().unwrap();
    ids.iter().copied().zip(coverage.iter().copied()).collect()
}

/// Triangles of the one-quad back square, and of the 4 × 4 tilted back grid.
const BEHIND_TRIANGLES: u32 = 2;
const TILTED_TRIANGLES: u32 = 32;

#[test]
fn a_back_face_at_the_kept_depth_wins_on_its_smaller_id() {
    let mut r = gpu_or_skip!();
    let s = two_layer_scene(grid(1, 1.5, |_| 0.0, false));
    let (a, b) = render_both(&mut r, &s, "coplanar");
    for (i, (id, hits)) in pixels(&a, &b).into_iter().enumerate() {
        assert_eq!(
            hits[1], 1,
            "pixel {i}: the back square covers it once ({hits:?})"
        );
        assert!(
            hits[0] >= 1,
            "pixel {i}: the front grid covers it ({hits:?})"
        );
        assert!(
            id < BEHIND_TRIANGLES,
            "pixel {i} sees {id}, not the tied back face"
        );
    }
}

/// A back square at height `z` over the front grid (z = 0): every pixel sees it when it is
/// in front, the grid when it is behind.
fn assert_back_square_at(z: f32, in_front: bool, what: &str) {
    let mut r = gpu_or_skip!();
    let s = two_layer_scene(grid(1, 1.5, |_| z, false));
    let (a, b) = render_both(&mut r, &s, what);
    for (i, (id, hits)) in pixels(&a, &b).into_iter().enumerate() {
        assert_eq!(hits[1], 1, "{what}: pixel {i}: {hits:?}");
        let sees_back_face = id < BEHIND_TRIANGLES;
        assert_eq!(sees_back_face, in_front, "{what}: pixel {i} sees {id}");
    }
}

#[test]
fn a_back_face_just_in_front_wins() {
    assert_back_square_at(1e-4, true, "back face 1e-4 in front");
}

#[test]
fn a_back_face_just_behind_loses() {
    assert_back_square_at(-1e-4, false, "back face 1e-4 behind");
}

#[test]
fn a_tilted_back_face_wins_where_it_is_in_front() {
    let mut r = gpu_or_skip!();
    // z = 0.05 (x - 0.1): behind the grid left of world x = 0.1 (pixel column 26.2, inside a
    // tile and a cell of the back grid, so some records cross the grid within a tile), in
    // front right of it.
    let s = two_layer_scene(grid(4, 1.5, |x| 0.05 * (x - 0.1), false));
    let (a, b) = render_both(&mut r, &s, "tilted back face");
    let (w, h) = SIZE;
    let (mut left_front_grid, mut right_back_face) = (0, 0);
    for (i, (id, _)) in pixels(&a, &b).into_iter().enumerate() {
        let x = i as u32 % w;
        if x <= 24 && id >= TILTED_TRIANGLES {
            left_front_grid += 1;
        }
        if x >= 28 && id < TILTED_TRIANGLES {
            right_back_face += 1;
        }
    }
    assert_eq!(
        left_front_grid,
        25 * h,
        "left of the crossing the front grid wins"
    );
    assert_eq!(
        right_back_face,
        (w - 28) * h,
        "right of the crossing the back face wins"
    );
}

/// Entries raster passed over by depth level (without reading their records) in `scene`.
fn entries_passed_over(r: &mut ComputeBackend, scene: &Scene) -> u64 {
    let (w, h) = SIZE;
    let (_, stats) = r
        .render(scene, &ids_and_linear(w, h))
        .unwrap_or_else(|e| panic!("GPU render failed: {e}"));
    stats.entries_passed_over
}

/// A fine back-facing grid well behind the front grid: whole batches of its records lie levels
/// beyond the covered tiles' depths and are passed over unread, and the frame still equals
/// the one that tests every record.
#[test]
fn batches_far_behind_are_passed_over_unread() {
    let mut r = gpu_or_skip!();
    let s = two_layer_scene(grid(36, 1.5, |_| -0.5, false));
    render_both(&mut r, &s, "grid far behind");
    // 2 × 36² back faces, each listed in at least one tile.
    let passed = entries_passed_over(&mut r, &s);
    assert!(
        passed >= 36 * 36,
        "most of the far grid's entries should be passed over ({passed})"
    );
}

/// A small far-away triangle widens the scene's depth window so much that the two layers share
/// a level: nothing of the back grid is passed over, and the result is the same.
#[test]
fn a_coarse_depth_window_passes_nothing_over_and_changes_nothing() {
    let mut r = gpu_or_skip!();
    let mut s = two_layer_scene(grid(36, 1.5, |_| -0.01, false));
    let far = mesh(
        &[
            Vec3::new(5.0, 5.0, -9.0),
            Vec3::new(5.1, 5.0, -9.0),
            Vec3::new(5.0, 5.1, -9.0),
        ],
        &[Vec3::Z; 3],
        &[[0, 1, 2]],
    );
    s.instances.push(instance(far, ShadingModel::Flat));
    render_both(&mut r, &s, "coarse window");
    assert_eq!(entries_passed_over(&mut r, &s), 0);
}
