//! Tests of the analytic ray caster, the tessellator and the model error of the mesh
//! renderers against them.

use super::*;
use crate::frame::NO_TRIANGLE;
use crate::metrics::compare;
use crate::reference;

fn material(specular: f32, shininess: f32) -> Material {
    Material {
        name: "analytic test".into(),
        ambient: Vec3::new(0.5, 0.55, 0.7),
        diffuse: Vec3::new(0.5, 0.55, 0.7),
        specular: Vec3::splat(specular),
        shininess,
        maps: Default::default(),
    }
}

fn all_outputs(width: u32, height: u32) -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        count_coverage: true,
        ..RenderOptions::new(width, height)
    }
}

/// A unit sphere at the origin seen from `(0, 0, eye_z)` down −Z, 40° field of view, lit
/// by a white point light at the upper left front.
fn sphere_scene(eye_z: f32, specular: f32) -> AnalyticScene {
    AnalyticScene {
        surface: AnalyticSurface::Sphere {
            centre: Vec3::ZERO,
            radius: 1.0,
        },
        material: material(specular, 40.0),
        lights: vec![Light {
            kind: LightKind::Point {
                position_world: Vec3::new(-3.0, 4.0, 6.0),
            },
            intensity: Vec3::ONE,
            attenuation: [1.0, 0.0, 0.0],
        }],
        ambient: Vec3::splat(0.15),
        camera: Camera {
            eye_world: Vec3::new(0.0, 0.0, eye_z),
            target_world: Vec3::ZERO,
            up_world: Vec3::Y,
            fov_y_degrees: 40.0,
            near: 0.5,
            far: 50.0,
            ortho_height: None,
        },
        depth_cue: None,
        background: Vec3::new(0.1, 0.1, 0.12),
        cull_back_faces: false,
    }
}

fn linear_at(frame: &Frame, px: u32, py: u32) -> DVec3 {
    let l = frame.linear_rgb.as_ref().expect("linear kept");
    DVec3::from(l[(py * frame.width + px) as usize].map(f64::from))
}

fn visible(frame: &Frame, px: u32, py: u32) -> bool {
    let v = frame.visibility.as_ref().expect("visibility kept");
    v[(py * frame.width + px) as usize] != NO_TRIANGLE
}

#[test]
fn sphere_centre_pixel_is_shaded_at_the_front_point() {
    let scene = sphere_scene(5.0, 0.6);
    // Odd size: the centre pixel's ray is the view axis.
    let frame = render(&scene, &all_outputs(65, 65)).expect("renders");
    let lighting = scene.lighting_scene();
    // The front point is world (0, 0, 1): camera-relative (0, 0, −4), normal +Z.
    let want = shading::final_colour(shade_point(
        &lighting,
        &scene.material,
        DVec3::new(0.0, 0.0, -4.0),
        DVec3::Z,
    ));
    let got = linear_at(&frame, 32, 32);
    assert!((got - want).length() < 1e-6, "{got} vs {want}");
    assert_eq!(frame.rgb8(32, 32), want.to_array().map(shading::quantize));
    assert!(visible(&frame, 32, 32));
    // A sphere seen from outside: one front and one back crossing.
    let coverage = frame.coverage.as_ref().expect("coverage kept");
    assert_eq!(coverage[32 * 65 + 32], [1, 1]);
    // The corner misses: background, no crossings.
    assert!(!visible(&frame, 0, 0));
    assert_eq!(coverage[0], [0, 0]);
    assert_eq!(
        frame.rgb8(0, 0),
        scene
            .background
            .as_dvec3()
            .to_array()
            .map(shading::quantize)
    );
}

#[test]
fn sphere_silhouette_radius_matches_the_projection() {
    // 96 × 64: aspect 1.5, square pixels; the sphere is centred on the view axis.
    let (w, h) = (96u32, 64u32);
    let eye_z = 4.0f64;
    let scene = sphere_scene(eye_z as f32, 0.6);
    let frame = render(&scene, &all_outputs(w, h)).expect("renders");
    // Angular radius asin(ρ/D); on the image plane tan of it, over tan(fov/2) per H/2 pixels.
    let alpha = (1.0 / eye_z).asin();
    let radius_px = alpha.tan() / 20f64.to_radians().tan() * f64::from(h) / 2.0;
    let (mut inside, mut checked) = (0, 0);
    for py in 0..h {
        for px in 0..w {
            let dx = f64::from(px) + 0.5 - f64::from(w) / 2.0;
            let dy = f64::from(py) + 0.5 - f64::from(h) / 2.0;
            let r = (dx * dx + dy * dy).sqrt();
            if (r - radius_px).abs() < 0.01 {
                continue;
            }
            checked += 1;
            inside += usize::from(r < radius_px);
            assert_eq!(
                visible(&frame, px, py),
                r < radius_px,
                "pixel ({px}, {py}) at {r:.4} px, silhouette {radius_px:.4} px"
            );
        }
    }
    assert!(checked > (w * h) as usize - 20);
    let area = std::f64::consts::PI * radius_px * radius_px;
    assert!((inside as f64 - area).abs() < 2.0 * std::f64::consts::PI * radius_px);
}

fn torus_surface() -> AnalyticSurface {
    AnalyticSurface::Torus {
        centre: Vec3::new(0.25, -0.5, 0.125),
        major: 1.0,
        minor: 0.35,
    }
}

/// Every hit of every pixel ray of a framed torus render, as (world point, hit).
fn torus_hits(scene: &AnalyticScene, w: u32, h: u32) -> Vec<(DVec3, Hit)> {
    let view = View::new(&scene.camera, w, h);
    let inverse = view.world_rel_to_clip.inverse();
    let mut all = Vec::new();
    for py in 0..h {
        for px in 0..w {
            let (dir, _) = pixel_ray(&view, &inverse, px, py);
            for hit in ray_hits(&scene.surface, view.eye_world, dir, (0.0, 1e3)) {
                all.push((view.eye_world + hit.t * dir, hit));
            }
        }
    }
    all
}

#[test]
fn torus_hits_lie_on_the_surface_with_unit_normals() {
    let scene = AnalyticScene::framed(torus_surface(), material(0.5, 30.0));
    let hits = torus_hits(&scene, 64, 64);
    assert!(hits.len() > 1000, "{}", hits.len());
    let (centre, major, minor) = (DVec3::new(0.25, -0.5, 0.125), 1.0, f64::from(0.35f32));
    let mut four = 0;
    for (p, hit) in &hits {
        let f = scene.surface.implicit(*p);
        assert!(f.abs() < 1e-9, "implicit {f:e} at {p}");
        // And the distance to the tube's core circle is the minor radius.
        let q = *p - centre;
        let ring = (q.x * q.x + q.z * q.z).sqrt();
        let dist = ((ring - major).powi(2) + q.y * q.y).sqrt();
        assert!((dist - minor).abs() < 1e-9, "{dist}");
        assert!((hit.normal.length() - 1.0).abs() < 1e-12);
        // The exact normal: from the core circle's nearest point to p.
        let core = DVec3::new(q.x, 0.0, q.z) * (major / ring);
        assert!((hit.normal - (q - core) / minor).length() < 1e-9);
        four += usize::from(hit.t > 0.0 && !hit.front_facing);
    }
    assert!(four > 0);
}

#[test]
fn torus_roots_agree_with_a_dense_scan() {
    let surface = torus_surface();
    let mut scene = AnalyticScene::framed(surface, material(0.5, 30.0));
    // Low over the ring: rays through the hole cross the tube four times.
    scene.camera.eye_world = surface.centre() + Vec3::new(0.0, 0.6, 6.0);
    let view = View::new(&scene.camera, 24, 24);
    let inverse = view.world_rel_to_clip.inverse();
    let mut rays_with_four = 0;
    for py in 0..24 {
        for px in 0..24 {
            let (dir, _) = pixel_ray(&view, &inverse, px, py);
            let hits = ray_hits(&surface, view.eye_world, dir, (0.0, 100.0));
            // Sign changes of the implicit function along the ray, sampled finely.
            let steps = 20000;
            let (t0, t1) = (0.0, 2.0 * view.eye_world.distance(DVec3::ZERO) + 4.0);
            let f = |t: f64| surface.implicit(view.eye_world + t * dir);
            let mut changes = Vec::new();
            let mut prev = f(t0);
            for k in 1..=steps {
                let t = t0 + (t1 - t0) * f64::from(k) / f64::from(steps);
                let value = f(t);
                if (value < 0.0) != (prev < 0.0) {
                    changes.push(t);
                }
                prev = value;
            }
            assert_eq!(
                hits.len(),
                changes.len(),
                "pixel ({px}, {py}): {hits:?} vs {changes:?}"
            );
            for (hit, t) in hits.iter().zip(&changes) {
                assert!((hit.t - t).abs() < (t1 - t0) / f64::from(steps));
            }
            rays_with_four += usize::from(hits.len() == 4);
        }
    }
    assert!(rays_with_four > 0);
}

#[test]
fn torus_hole_is_seen_from_above() {
    let mut scene = AnalyticScene::framed(torus_surface(), material(0.5, 30.0));
    let c = torus_surface().centre();
    scene.camera.eye_world = c + Vec3::new(0.0, 6.0, 0.0);
    scene.camera.target_world = c;
    scene.camera.up_world = Vec3::NEG_Z;
    let frame = render(&scene, &all_outputs(33, 33)).expect("renders");
    // The view axis passes through the hole; a ray 1 unit off-axis hits the tube top.
    assert!(!visible(&frame, 16, 16));
    let one_unit_px = 1.0 / (6.0 - 0.35) / (15f64.to_radians().tan()) * 16.5;
    let px = 16 + one_unit_px.round() as u32;
    assert!(visible(&frame, px, 16), "{px}");
    let coverage = frame.coverage.as_ref().expect("coverage kept");
    assert_eq!(coverage[16 * 33 + 16], [0, 0]);
}

#[test]
fn tessellation_has_about_the_target_count_and_lies_on_the_surface() {
    let surfaces = [
        AnalyticSurface::Sphere {
            centre: Vec3::new(1.0, 2.0, -3.0),
            radius: 1.5,
        },
        torus_surface(),
        AnalyticSurface::Plane {
            point: Vec3::new(0.0, -1.0, 0.5),
            normal: Vec3::new(0.2, 1.0, -0.3),
            half_size: 2.0,
        },
    ];
    for surface in &surfaces {
        for target in [200usize, 2000, 20000] {
            let mesh = tessellate(surface, target);
            let count = mesh.triangles.len();
            let ratio = count as f64 / target as f64;
            assert!(
                (0.85..1.15).contains(&ratio),
                "{surface:?}: {count} for {target}"
            );
            assert_eq!(mesh.positions_object.len(), mesh.normals_object.len());
            let scale = surface.bounding_radius();
            for (p, n) in mesh.positions_object.iter().zip(&mesh.normals_object) {
                let p = p.as_dvec3();
                let n = n.as_dvec3();
                // The implicit function over its gradient is the distance to first order.
                let distance = match surface {
                    AnalyticSurface::Sphere { centre, radius } => {
                        (p - centre.as_dvec3()).length() - f64::from(*radius)
                    }
                    AnalyticSurface::Torus { .. } => {
                        let g = intersect::torus_gradient(
                            p - surface.centre().as_dvec3(),
                            1.0,
                            f64::from(0.35f32),
                        );
                        surface.implicit(p) / g.length()
                    }
                    AnalyticSurface::Plane { .. } => surface.implicit(p),
                };
                assert!(
                    distance.abs() < 1e-6 * scale,
                    "{surface:?}: {p} off by {distance:e}"
                );
                assert!((n.length() - 1.0).abs() < 1e-6);
                assert!(
                    (n - surface.normal_at(p)).length() < 1e-5,
                    "{surface:?}: {n} at {p}"
                );
            }
            for &t in &mesh.triangles {
                let [a, b, c] = t.map(|i| mesh.positions_object[i as usize].as_dvec3());
                let face = (b - a).cross(c - a);
                assert!(face.length() > 0.0, "degenerate {t:?}");
                let normals: DVec3 = t
                    .iter()
                    .map(|&i| mesh.normals_object[i as usize].as_dvec3())
                    .sum();
                assert!(face.dot(normals) > 0.0, "{surface:?}: {t:?} winds inward");
            }
            if let AnalyticSurface::Plane { half_size, .. } = surface {
                let (_, u, v) = plane_basis(Vec3::new(0.2, 1.0, -0.3));
                let extent = mesh
                    .positions_object
                    .iter()
                    .map(|p| {
                        let q = p.as_dvec3() - surface.centre().as_dvec3();
                        u.dot(q).abs().max(v.dot(q).abs())
                    })
                    .fold(0.0, f64::max);
                assert!((extent - f64::from(*half_size)).abs() < 1e-5);
            }
        }
    }
}

#[test]
fn plane_mesh_matches_the_analytic_plane_under_phong() {
    // A flat square is exactly its mesh: perspective-correct Phong interpolation of
    // positions and (constant) normals is exact, so only rounding differs. This checks
    // that camera, pixel centres and depth cue follow the mesh renderer's conventions.
    let surface = AnalyticSurface::Plane {
        point: Vec3::new(0.0, -0.5, 0.0),
        normal: Vec3::new(0.1, 1.0, 0.2),
        half_size: 1.5,
    };
    let mut scene = AnalyticScene::framed(surface, material(0.6, 20.0));
    scene.depth_cue = Some(DepthCue {
        // The square spans view depths of about 7.5 to 11.5 (the eye is 9.4 away).
        front: 8.0,
        back: 11.0,
        scale_front: 1.0,
        scale_back: 0.3,
        color: Vec3::new(0.2, 0.3, 0.5),
    });
    let (w, h) = (80, 60);
    let truth = render(&scene, &all_outputs(w, h)).expect("renders");
    let mesh = reference::render(
        &scene.mesh_scene(ShadingModel::Phong, 8),
        &all_outputs(w, h),
    )
    .expect("renders");
    let m = compare(&mesh, &truth).expect("same size");
    let v = m.visibility.as_ref().expect("visibility");
    let covered = truth
        .visibility
        .as_ref()
        .expect("visibility")
        .iter()
        .filter(|&&id| id != NO_TRIANGLE)
        .count();
    assert!(covered > 1000, "{covered}");
    // Edge pixels whose centre is within rounding of the square's edge may differ.
    println!("plane vs mesh: {m}");
    assert!(v.coverage_mismatches <= 4, "{m}");
    let l = m.linear.as_ref().expect("linear");
    // Mismatched pixels aside, the colours agree to f32 rounding.
    if v.coverage_mismatches == 0 {
        assert!(l.max_abs < 1e-5, "{m}");
    }
    assert!(m.rgba8.share_over_one_level <= v.coverage_mismatches as f64 / covered as f64);
}

#[test]
fn bad_inputs_are_errors() {
    let scene = sphere_scene(5.0, 0.5);
    assert!(render(&scene, &RenderOptions::new(0, 4)).is_err());
    let mut bad = scene.clone();
    bad.surface = AnalyticSurface::Torus {
        centre: Vec3::ZERO,
        major: 0.5,
        minor: 0.6,
    };
    let e = render(&bad, &RenderOptions::new(4, 4)).expect_err("spindle torus");
    assert!(e.to_string().contains("minor"), "{e}");
    let mut bad = scene.clone();
    bad.surface = AnalyticSurface::Plane {
        point: Vec3::ZERO,
        normal: Vec3::ZERO,
        half_size: 1.0,
    };
    assert!(render(&bad, &RenderOptions::new(4, 4)).is_err());
    let mut bad = scene;
    bad.camera.near = 0.0;
    assert!(render(&bad, &RenderOptions::new(4, 4)).is_err());
}

/// Linear RMSE of the reference render of the tessellated sphere against the analytic
/// one, per triangle count.
fn sphere_model_errors(
    scene: &AnalyticScene,
    shading: ShadingModel,
    counts: &[usize],
    truth: &Frame,
) -> Vec<(usize, crate::metrics::Metrics)> {
    counts
        .iter()
        .map(|&target| {
            let mesh_scene = scene.mesh_scene(shading, target);
            let triangles = mesh_scene.triangle_count();
            let options = all_outputs(truth.width, truth.height);
            let frame = reference::render(&mesh_scene, &options).expect("renders");
            (triangles, compare(&frame, truth).expect("same size"))
        })
        .collect()
}

#[test]
fn model_error_falls_with_the_triangle_count() {
    let scene = sphere_scene(3.2, 0.6);
    let (w, h) = (128, 128);
    let truth = render(&scene, &all_outputs(w, h)).expect("renders");
    let counts = [200, 2000, 20000];
    let mut rmse = std::collections::HashMap::new();
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let errors = sphere_model_errors(&scene, shading, &counts, &truth);
        for (triangles, m) in &errors {
            println!("{shading:?} {triangles:>6} triangles: {m}");
        }
        let series: Vec<f64> = errors
            .iter()
            .map(|(_, m)| m.linear.as_ref().expect("linear").rmse)
            .collect();
        for pair in series.windows(2) {
            assert!(pair[1] < pair[0], "{shading:?}: {series:?}");
        }
        // Silhouettes sharpen too.
        let mismatches: Vec<usize> = errors
            .iter()
            .map(|(_, m)| {
                m.visibility
                    .as_ref()
                    .expect("visibility")
                    .coverage_mismatches
            })
            .collect();
        assert!(mismatches[2] < mismatches[0], "{shading:?}: {mismatches:?}");
        rmse.insert(shading, series);
    }
    // On a specular sphere per-pixel lighting beats interpolated colours at every count,
    // and both beat facets.
    for k in 0..counts.len() {
        let (flat, gouraud, phong) = (
            rmse[&ShadingModel::Flat][k],
            rmse[&ShadingModel::Gouraud][k],
            rmse[&ShadingModel::Phong][k],
        );
        assert!(
            phong < gouraud,
            "{} triangles: {phong} vs {gouraud}",
            counts[k]
        );
        assert!(
            gouraud < flat,
            "{} triangles: {gouraud} vs {flat}",
            counts[k]
        );
    }
}
