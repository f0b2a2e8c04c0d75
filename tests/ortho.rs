//! Orthographic cameras (docs/RULES.md §1, §7): the compute rasterizer against the f64
//! reference; closed forms: a quad's projected size in pixels is its world size ×
//! H / ortho_height at any distance, the highlight of a flat quad under a directional
//! light is the same at every pixel (V = −forward), the depth cue uses the distance along
//! the view direction; auto-framing with `ortho` fills the requested share.

mod common;

use common::*;
use glam::{DVec3, Mat4, Vec3};
use tileshade::scene::{load_mesh_scene_with, Framing, MeshSceneOptions};
use tileshade::{DepthCue, MeshInstance, RenderOptions, Scene, ShadingModel, NO_TRIANGLE};

fn ortho_camera(eye: Vec3, target: Vec3, height: f32) -> tileshade::Camera {
    tileshade::Camera {
        ortho_height: Some(height),
        ..camera(eye, target, 40.0)
    }
}

fn square(half: f32, z: f32) -> tileshade::Mesh {
    mesh(
        &[
            Vec3::new(-half, -half, z),
            Vec3::new(half, -half, z),
            Vec3::new(half, half, z),
            Vec3::new(-half, half, z),
        ],
        &[Vec3::Z; 4],
        &[[0, 1, 2], [0, 2, 3]],
    )
}

/// Spheres and a floor, point light with attenuation and highlights, depth cue, seen
/// orthographically from above at an angle: GPU = reference for every model.
#[test]
fn ortho_scene_matches_the_reference() {
    let mut r = gpu_or_skip!();
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let sphere = tileshade::scene::shapes::uv_sphere(1.0, 24, 16);
        let floor = tileshade::scene::shapes::plane(8.0);
        let mut s = scene(
            vec![
                MeshInstance {
                    mesh: sphere.clone(),
                    object_to_world: Mat4::from_translation(Vec3::new(-1.2, 0.0, 0.0)),
                    shading,
                },
                MeshInstance {
                    mesh: sphere,
                    object_to_world: Mat4::from_translation(Vec3::new(1.5, 0.0, -2.0)),
                    shading,
                },
                MeshInstance {
                    mesh: floor,
                    object_to_world: Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
                    shading,
                },
            ],
            vec![material(
                Vec3::new(0.2, 0.25, 0.3),
                Vec3::new(0.8, 0.6, 0.4),
                Vec3::splat(0.5),
                25.0,
            )],
            vec![point_light(
                Vec3::new(-2.0, 4.0, 3.0),
                Vec3::ONE,
                [1.0, 0.02, 0.005],
            )],
            ortho_camera(Vec3::new(3.0, 4.0, 6.0), Vec3::new(0.0, -0.5, -0.5), 7.0),
        );
        s.ambient = Vec3::splat(0.3);
        s.depth_cue = Some(DepthCue {
            front: 6.0,
            back: 10.0,
            scale_front: 1.0,
            scale_back: 0.4,
            color: Vec3::new(0.1, 0.1, 0.2),
        });
        let o = ids_and_linear(128, 96);
        let g = render(&mut r, &s, &o);
        let c = reference(&s, &o);
        let what = format!("{shading:?}");
        let (cmp, _) = assert_matches_reference(&s, &g, &c, &what);
        assert!(cmp.covered > 6000, "{what}: {} covered", cmp.covered);
    }
}

fn covered(frame: &tileshade::Frame) -> usize {
    frame
        .visibility
        .as_ref()
        .expect("visibility")
        .iter()
        .filter(|&&t| t != NO_TRIANGLE)
        .count()
}

/// A 2 × 2 square under an orthographic height of 4 on a 64 × 64 image covers 32 × 32
/// pixels (world size × H / ortho_height), wherever it is along the view axis.
#[test]
fn projected_size_is_world_size_times_pixels_per_unit() {
    let mut r = gpu_or_skip!();
    for z in [0.0, -5.0, -40.0] {
        let s = scene(
            vec![instance(square(1.0, z), ShadingModel::Flat)],
            vec![material(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)],
            vec![],
            ortho_camera(Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.0, 0.0, z), 4.0),
        );
        let o = ids_and_linear(64, 64);
        let g = render(&mut r, &s, &o);
        assert_eq!(covered(&g), 32 * 32, "z = {z}: GPU");
        let c = reference(&s, &o);
        assert_eq!(covered(&c), 32 * 32, "z = {z}: reference");
        // Exactly the pixels 16..48 in x and y (centres 16.5 .. 47.5 lie inside ±1 ↔ ±16 px).
        let vis = g.visibility.as_ref().expect("vis");
        for (x, y, inside) in [
            (16, 16, true),
            (47, 47, true),
            (15, 30, false),
            (48, 30, false),
        ] {
            assert_eq!(
                vis[idx(&g, x, y)] != NO_TRIANGLE,
                inside,
                "({x}, {y}) z = {z}"
            );
        }
    }
}

/// Under a directional light a flat quad facing the camera has the same colour at every
/// pixel, highlight included: V = −forward for an orthographic camera (not the direction to
/// the eye point). The value is the model's with N = V = +Z, L = normalize(1, 0, 1).
#[test]
fn highlight_uses_the_view_direction_and_is_uniform() {
    let mut r = gpu_or_skip!();
    let m = material(Vec3::splat(0.1), Vec3::splat(0.3), Vec3::splat(0.6), 8.0);
    let mut s = scene(
        vec![instance(square(3.0, 0.0), ShadingModel::Phong)],
        vec![m.clone()],
        vec![directional_light(Vec3::new(-1.0, 0.0, -1.0), Vec3::ONE)],
        ortho_camera(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, 4.0),
    );
    s.ambient = Vec3::splat(0.5);
    let o = ids_and_linear(48, 48);
    let g = render(&mut r, &s, &o);
    // I = I_a k_a + k_d NL + k_s RV^n with NL = RV = 1/√2.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let want = DVec3::splat(0.5 * 0.1 + 0.3 * h + 0.6 * h.powi(8));
    for p in [(0, 0), (24, 24), (47, 10), (5, 40)] {
        assert_pixel(&g, p, want, "ortho highlight");
    }
    let c = reference(&s, &o);
    assert_matches_reference(&s, &g, &c, "ortho highlight");
    // vk-graphics shares the lighting code and the projection.
    let Some(mut vk) = graphics_gpu() else { return };
    let v = render_graphics(&mut vk, &s, &RenderOptions::new(48, 48));
    for p in [(0, 0), (24, 24), (47, 10), (5, 40)] {
        let got = v.rgb8(p.0, p.1);
        for k in 0..3 {
            assert!(
                got[k].abs_diff(quantize(want[k])) <= 1,
                "vk-graphics {p:?}: {got:?}"
            );
        }
    }
}

/// The depth cue uses the distance along the view direction: a quad 5 units in front of
/// the eye between planes at 4 and 6 (scales 1 and 0) is half cued everywhere.
#[test]
fn depth_cue_uses_the_distance_along_the_view_axis() {
    let mut r = gpu_or_skip!();
    let mut s = scene(
        vec![instance(square(3.0, -5.0), ShadingModel::Gouraud)],
        vec![material(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0)],
        vec![],
        ortho_camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), 4.0),
    );
    s.ambient = Vec3::splat(0.8);
    s.depth_cue = Some(DepthCue {
        front: 4.0,
        back: 6.0,
        scale_front: 1.0,
        scale_back: 0.0,
        color: Vec3::new(0.0, 0.0, 1.0),
    });
    let o = ids_and_linear(32, 32);
    let g = render(&mut r, &s, &o);
    let want = DVec3::new(0.4, 0.4, 0.9);
    for p in [(0, 0), (16, 16), (31, 31)] {
        assert_pixel(&g, p, want, "ortho depth cue");
    }
}

/// Auto-framing with `ortho` makes the model's pixel box fill the requested share of the
/// limiting dimension within two pixels.
#[test]
fn ortho_framing_fills_the_requested_share() {
    let path = data_path("teapot.obj");
    for (w, h, fill) in [(160, 120, 0.9), (100, 200, 0.6), (240, 100, 0.75)] {
        let options = MeshSceneOptions {
            framing: Some(Framing {
                fill,
                ortho: true,
                ..Framing::default()
            }),
            ..MeshSceneOptions::new(w as f32 / h as f32)
        };
        let s: Scene = load_mesh_scene_with(&path, &options).expect("teapot").0;
        assert!(s.camera.ortho_height.is_some());
        let frame = reference(&s, &options_for(w, h));
        let vis = frame.visibility.as_ref().expect("vis");
        let (mut x0, mut x1, mut y0, mut y1) = (w, 0, h, 0);
        for (i, &t) in vis.iter().enumerate() {
            if t != NO_TRIANGLE {
                let (x, y) = (i as u32 % w, i as u32 / w);
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
        let (bw, bh) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
        let (share, limit) = if bw / w as f32 > bh / h as f32 {
            (bw, w as f32)
        } else {
            (bh, h as f32)
        };
        assert!(
            (share - fill * limit).abs() <= 2.0,
            "{w}x{h} fill {fill}: box {x0}..{x1} x {y0}..{y1}"
        );
        // Centred within two pixels.
        assert!(
            ((x0 as i64) - (w as i64 - 1 - x1 as i64)).abs() <= 2,
            "{w}x{h}: x {x0}..{x1}"
        );
        assert!(
            ((y0 as i64) - (h as i64 - 1 - y1 as i64)).abs() <= 2,
            "{w}x{h}: y {y0}..{y1}"
        );
    }
}

fn options_for(w: u32, h: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        ..RenderOptions::new(w, h)
    }
}
