//! Interpolation across a triangle on the GPU: Phong versus Gouraud inside one big
//! triangle, and perspective-correct versus affine weights on a receding plane, each
//! against values computed in the test.

mod common;

use common::*;
use glam::{DVec2, DVec3, Vec3};
use tileshade::{
    DepthCue, Interpolation, MeshInstance, RenderOptions, Scene, ShadingModel, NO_TRIANGLE,
};

/// The camera at (0, 0, 5) looks at a big triangle in z = 0; the light sits so that the
/// mirror direction of the eye peaks at the triangle's centroid, far from every vertex.
#[test]
fn highlight_inside_a_big_triangle_phong_sees_it_gouraud_does_not() {
    let mut r = gpu_or_skip!();
    let (w, h) = (80, 60);
    let verts = [
        Vec3::new(-4.0, -3.0, 0.0),
        Vec3::new(4.0, -3.0, 0.0),
        Vec3::new(0.0, 4.0, 0.0),
    ];
    let centroid = (verts[0] + verts[1] + verts[2]) / 3.0;
    // Eye (0, 0, 5) and light (0, 2 c_y, 5) are mirror images about the normal at c.
    let light = point_light(
        Vec3::new(0.0, 2.0 * centroid.y, 5.0),
        Vec3::ONE,
        [1.0, 0.0, 0.0],
    );
    let m = material(Vec3::splat(0.1), Vec3::splat(0.2), Vec3::splat(0.8), 50.0);
    let tri = mesh(&verts, &[Vec3::Z; 3], &[[0, 1, 2]]);
    let cam = camera(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 90.0);
    let make = |shading| {
        let mut s = scene(
            vec![instance(tri.clone(), shading)],
            vec![m.clone()],
            vec![light],
            cam,
        );
        s.ambient = Vec3::ONE;
        s
    };
    let options = RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(w, h)
    };
    let phong_scene = make(ShadingModel::Phong);
    let gouraud_scene = make(ShadingModel::Gouraud);
    let phong = render(&mut r, &phong_scene, &options);
    let gouraud = render(&mut r, &gouraud_scene, &options);

    let eye = cam.eye_world.as_dvec3();
    let rel = verts.map(|v| v.as_dvec3() - eye);
    let vertex_colour = rel.map(|p| oracle_shade(&gouraud_scene, &m, p, DVec3::Z));
    // No vertex sees the highlight: its colour is ambient + diffuse only, to 1e-3.
    for (k, c) in vertex_colour.iter().enumerate() {
        assert!(c.x < 0.1 + 0.2 + 1e-3, "vertex {k} colour {c:?}");
    }

    let vis = phong.visibility.as_ref().unwrap();
    let (mut best, mut best_at) = (0.0, (0, 0));
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            if vis[idx(&phong, x, y)] == NO_TRIANGLE {
                continue;
            }
            let p = pixel_on_plane(&cam, (w, h), (x, y), DVec3::ZERO, DVec3::Z).unwrap();
            let b = barycentric(p, rel[0], rel[1], rel[2]);
            if b.min_element() < 0.02 {
                continue; // too close to an edge to be sure which side it is on
            }
            // Phong: the model at the pixel's own point.
            assert_pixel(
                &phong,
                (x, y),
                oracle_shade(&phong_scene, &m, p, DVec3::Z),
                "phong",
            );
            // Gouraud: the vertex colours interpolated with the perspective-correct
            // (world-space) barycentrics of that point.
            let g = b.x * vertex_colour[0] + b.y * vertex_colour[1] + b.z * vertex_colour[2];
            assert_pixel(&gouraud, (x, y), g, "gouraud");
            checked += 1;
            let l = linear(&phong, x, y).x;
            if l > best {
                (best, best_at) = (l, (x, y));
            }
        }
    }
    assert!(checked > 500, "only {checked} interior pixels");
    assert!(best > 0.95, "Phong's brightest pixel is only {best}");
    let g = linear(&gouraud, best_at.0, best_at.1);
    assert!(
        g.max_element() < 0.35,
        "Gouraud at Phong's highlight {best_at:?} is {g:?}"
    );
}

/// A floor strip from z = 1 to z = −30 seen from (0, 1, 3): two long triangles whose
/// far vertices are 15 times as deep as their near ones.
fn receding_floor(shading: ShadingModel) -> Scene {
    let floor = tileshade::scene::shapes::quad(
        [
            Vec3::new(-3.0, 0.0, 1.0),
            Vec3::new(3.0, 0.0, 1.0),
            Vec3::new(3.0, 0.0, -30.0),
            Vec3::new(-3.0, 0.0, -30.0),
        ],
        Vec3::Y,
    );
    let cam = camera(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 0.0, -5.0), 70.0);
    scene(
        vec![MeshInstance {
            mesh: floor,
            object_to_world: glam::Mat4::IDENTITY,
            shading,
        }],
        vec![material(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0)],
        vec![],
        cam,
    )
}

/// With no light at all, `I = 0` and a linear depth cue from white makes the colour
/// `(d_v − d_f) / (d_b − d_f)`: the interpolated view depth itself becomes visible.
/// Perspective mode must give the view depth of the pixel's own point on the plane;
/// affine mode the screen-space (2-D NDC) barycentric mix of the vertex depths.
#[test]
fn interpolated_view_depth_perspective_and_affine() {
    let mut r = gpu_or_skip!();
    let (w, h) = (96, 72);
    let (d_f, d_b) = (0.5f32, 40.0f32);
    let options = RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(w, h)
    };
    let mut base = receding_floor(ShadingModel::Phong);
    base.depth_cue = Some(DepthCue {
        front: d_f,
        back: d_b,
        scale_front: 1.0,
        scale_back: 0.0,
        color: Vec3::ONE,
    });
    let cam = base.camera;
    let eye = cam.eye_world.as_dvec3();
    let mesh = base.instances[0].mesh.clone();
    let rel: Vec<DVec3> = mesh
        .positions_object
        .iter()
        .map(|p| p.as_dvec3() - eye)
        .collect();
    let depth: Vec<f64> = rel.iter().map(|&p| view_depth(&cam, p)).collect();
    // Vertex positions in NDC (all vertices are in front of the eye).
    let ndc: Vec<DVec2> = mesh
        .positions_object
        .iter()
        .map(|p| {
            let c = cam.world_rel_to_clip(w as f32 / h as f32) * (*p - cam.eye_world).extend(1.0);
            assert!(c.w > 0.0);
            glam::DVec2::new(c.x as f64 / c.w as f64, c.y as f64 / c.w as f64)
        })
        .collect();
    let cue_colour = |d: f64| ((d - d_f as f64) / (d_b as f64 - d_f as f64)).clamp(0.0, 1.0);

    let persp = render(&mut r, &base, &options);
    let mut affine_scene = base.clone();
    affine_scene.interpolation = Interpolation::Affine;
    let affine = render(&mut r, &affine_scene, &options);
    assert_eq!(persp.visibility, affine.visibility);

    let vis = persp.visibility.as_ref().unwrap();
    let (mut checked, mut big_differences) = (0, 0);
    let mut max_predicted: f64 = 0.0;
    for y in 0..h {
        for x in 0..w {
            let id = vis[idx(&persp, x, y)];
            if id == NO_TRIANGLE {
                continue;
            }
            let t = mesh.triangles[id as usize].map(|i| i as usize);
            // Perspective: the plane point under the pixel centre.
            let p = pixel_on_plane(&cam, (w, h), (x, y), DVec3::ZERO, DVec3::Y).unwrap();
            let b = barycentric(p, rel[t[0]], rel[t[1]], rel[t[2]]);
            if b.min_element() < 0.01 {
                continue;
            }
            let d_persp = view_depth(&cam, p);
            // Affine: barycentrics of the pixel centre in the projected triangle.
            let (nx, ny) = pixel_ndc(x, y, w, h);
            let s = barycentric(
                DVec3::new(nx, ny, 0.0),
                ndc[t[0]].extend(0.0),
                ndc[t[1]].extend(0.0),
                ndc[t[2]].extend(0.0),
            );
            let d_affine = s.x * depth[t[0]] + s.y * depth[t[1]] + s.z * depth[t[2]];
            let (cp, ca) = (cue_colour(d_persp), cue_colour(d_affine));
            assert_pixel(&persp, (x, y), DVec3::splat(cp), "perspective view depth");
            assert_pixel(&affine, (x, y), DVec3::splat(ca), "affine view depth");
            max_predicted = max_predicted.max((cp - ca).abs());
            let got = (linear(&persp, x, y).x - linear(&affine, x, y).x).abs();
            if (cp - ca).abs() > 0.05 {
                assert!(got > 0.04, "({x}, {y}): modes differ by {got} only");
                big_differences += 1;
            }
            checked += 1;
        }
    }
    assert!(checked > 1000, "only {checked} pixels checked");
    assert!(
        max_predicted > 0.2,
        "the scene shows little distortion: {max_predicted}"
    );
    assert!(
        big_differences > 500,
        "{big_differences} pixels differ by > 0.05"
    );
}

/// Phong shading with a point light close to the receding floor: each mode matches the
/// reference renderer, and the two modes differ visibly.
#[test]
fn phong_on_receding_plane_matches_reference_in_both_modes() {
    let mut r = gpu_or_skip!();
    let (w, h) = (128, 96);
    let options = RenderOptions {
        keep_visibility: true,
        keep_linear: true,
        ..RenderOptions::new(w, h)
    };
    let mut s = receding_floor(ShadingModel::Phong);
    s.materials[0] = material(
        Vec3::new(0.1, 0.1, 0.1),
        Vec3::new(0.8, 0.7, 0.5),
        Vec3::splat(0.6),
        30.0,
    );
    s.ambient = Vec3::splat(0.3);
    s.lights = vec![point_light(
        Vec3::new(0.3, 0.25, -3.0),
        Vec3::splat(1.2),
        [0.5, 0.2, 0.3],
    )];
    let persp = render(&mut r, &s, &options);
    assert_matches_reference(&s, &persp, &reference(&s, &options), "phong perspective");
    s.interpolation = Interpolation::Affine;
    let affine = render(&mut r, &s, &options);
    assert_matches_reference(&s, &affine, &reference(&s, &options), "phong affine");

    let differing = (0..w * h)
        .filter(|&i| {
            let (x, y) = (i % w, i / w);
            let (a, b) = (persp.rgb8(x, y), affine.rgb8(x, y));
            (0..3).any(|c| a[c].abs_diff(b[c]) > 8)
        })
        .count();
    assert!(
        differing > 300,
        "only {differing} pixels differ by more than 8/255 between the modes"
    );
}
