//! The illumination model on the GPU, term by term, against closed-form values.
//!
//! A large Phong-shaded quad in the plane z = 0 (normal +Z) fills the view. For each
//! pixel the test intersects the pixel-centre ray with the plane (in f64, from the
//! camera) and evaluates the term under test itself; the GPU's `linear_rgb` must agree
//! to 1e-4 and its 8-bit output to 1/255.

mod common;

use common::*;
use glam::{DVec3, Vec3};
use tileshade::{DepthCue, Frame, Light, RenderOptions, Scene, ShadingModel, NO_TRIANGLE};

const W: u32 = 64;
const H: u32 = 48;
/// Half the side of the quad.
const HALF: f32 = 50.0;

fn options() -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(W, H)
    }
}

/// A Phong quad in z = 0 facing +Z, seen from the front, with one material.
fn facing_scene(m: tileshade::Material, lights: Vec<Light>, ambient: Vec3) -> Scene {
    let quad = tileshade::scene::shapes::quad(
        [
            Vec3::new(-HALF, -HALF, 0.0),
            Vec3::new(HALF, -HALF, 0.0),
            Vec3::new(HALF, HALF, 0.0),
            Vec3::new(-HALF, HALF, 0.0),
        ],
        Vec3::Z,
    );
    let cam = camera(Vec3::new(0.4, -0.3, 4.0), Vec3::new(0.1, 0.2, 0.0), 60.0);
    let mut s = scene(
        vec![instance(quad, ShadingModel::Phong)],
        vec![m],
        lights,
        cam,
    );
    s.ambient = ambient;
    s
}

/// A Phong floor in y = 0 (normal +Y) receding from a camera above it.
fn floor_scene(m: tileshade::Material, lights: Vec<Light>, ambient: Vec3) -> Scene {
    let floor = tileshade::scene::shapes::quad(
        [
            Vec3::new(-HALF, 0.0, -HALF),
            Vec3::new(-HALF, 0.0, HALF),
            Vec3::new(HALF, 0.0, HALF),
            Vec3::new(HALF, 0.0, -HALF),
        ],
        Vec3::Y,
    );
    let cam = camera(Vec3::new(0.0, 1.5, 3.0), Vec3::new(0.0, 0.0, -6.0), 60.0);
    let mut s = scene(
        vec![instance(floor, ShadingModel::Phong)],
        vec![m],
        lights,
        cam,
    );
    s.ambient = ambient;
    s
}

/// For every pixel whose ray meets the plane (through `origin`, normal `normal`) well
/// inside the quad, asserts the GPU colour equals `expected(p_rel)`; returns how many
/// pixels were checked.
fn check_plane(
    frame: &Frame,
    scene: &Scene,
    origin: DVec3,
    normal: DVec3,
    what: &str,
    mut expected: impl FnMut(DVec3) -> DVec3,
) -> usize {
    let eye = scene.camera.eye_world.as_dvec3();
    let vis = frame.visibility.as_ref().unwrap();
    let mut checked = 0;
    for y in 0..H {
        for x in 0..W {
            let Some(p) = pixel_on_plane(&scene.camera, (W, H), (x, y), origin, normal) else {
                continue;
            };
            let world = p + eye;
            if world.abs().max_element() > HALF as f64 - 1.0 {
                continue;
            }
            assert_ne!(
                vis[idx(frame, x, y)],
                NO_TRIANGLE,
                "{what}: ({x}, {y}) uncovered"
            );
            assert_pixel(frame, (x, y), expected(p), what);
            checked += 1;
        }
    }
    checked
}

fn facing_check(frame: &Frame, scene: &Scene, what: &str, expected: impl FnMut(DVec3) -> DVec3) {
    let n = check_plane(frame, scene, DVec3::ZERO, DVec3::Z, what, expected);
    assert_eq!(n, (W * H) as usize, "{what}: the quad should fill the view");
}

/// Unit direction from camera-relative `p` to a world-space light position, and distance.
fn to_light(scene: &Scene, light_world: Vec3, p: DVec3) -> (DVec3, f64) {
    let v = light_world.as_dvec3() - scene.camera.eye_world.as_dvec3() - p;
    (v.normalize(), v.length())
}

fn dv(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

#[test]
fn ambient_term_only() {
    let mut r = gpu_or_skip!();
    let (ia, ka) = (Vec3::new(0.3, 0.5, 0.7), Vec3::new(0.5, 0.62, 0.9));
    // The light adds nothing: k_d = k_s = 0.
    let s = facing_scene(
        material(ka, Vec3::ZERO, Vec3::ZERO, 10.0),
        vec![point_light(
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::ONE,
            [1.0, 0.0, 0.0],
        )],
        ia,
    );
    let f = render(&mut r, &s, &options());
    facing_check(&f, &s, "ambient", |_| dv(ia) * dv(ka));
    assert_eq!(f.rgb8(5, 5), [38, 79, 161]); // floor(255 · I_a k_a + 0.5)
}

#[test]
fn diffuse_term_point_light() {
    let mut r = gpu_or_skip!();
    let (ip, kd) = (Vec3::new(0.9, 0.8, 0.7), Vec3::new(0.7, 0.5, 0.3));
    let lp = Vec3::new(1.5, 1.0, 2.0);
    let s = facing_scene(
        material(Vec3::ONE, kd, Vec3::ZERO, 10.0),
        vec![point_light(lp, ip, [1.0, 0.0, 0.0])],
        Vec3::ZERO,
    );
    let f = render(&mut r, &s, &options());
    let mut nl_range = (f64::MAX, f64::MIN);
    facing_check(&f, &s, "diffuse (point)", |p| {
        let (l, _) = to_light(&s, lp, p);
        let nl = DVec3::Z.dot(l).max(0.0);
        nl_range = (nl_range.0.min(nl), nl_range.1.max(nl));
        dv(ip) * dv(kd) * nl
    });
    // The term really varies over the image.
    assert!(nl_range.1 - nl_range.0 > 0.3, "N·L range {nl_range:?}");
}

#[test]
fn diffuse_term_directional_light() {
    let mut r = gpu_or_skip!();
    let (ip, kd) = (Vec3::new(0.9, 0.8, 0.7), Vec3::new(0.7, 0.5, 0.3));
    let dir = Vec3::new(0.3, -0.4, -1.0);
    let s = facing_scene(
        material(Vec3::ONE, kd, Vec3::ZERO, 10.0),
        vec![
            directional_light(dir, ip),
            // Travels along +Z: lights the back of the quad only, adds nothing.
            directional_light(Vec3::Z, Vec3::ONE),
        ],
        Vec3::ZERO,
    );
    let f = render(&mut r, &s, &options());
    let nl = DVec3::Z.dot(-dv(dir).normalize());
    facing_check(&f, &s, "diffuse (directional)", |_| dv(ip) * dv(kd) * nl);
}

#[test]
fn specular_term_only() {
    let mut r = gpu_or_skip!();
    let (ip, ks) = (Vec3::new(1.0, 0.9, 0.8), Vec3::new(0.9, 0.8, 0.7));
    let lp = Vec3::new(0.5, 0.5, 3.0);
    for n in [20.0f32, 0.0] {
        let s = facing_scene(
            material(Vec3::ONE, Vec3::ZERO, ks, n),
            vec![point_light(lp, ip, [1.0, 0.0, 0.0])],
            Vec3::ZERO,
        );
        let f = render(&mut r, &s, &options());
        let mut spec_range = (f64::MAX, f64::MIN);
        facing_check(&f, &s, &format!("specular n = {n}"), |p| {
            let (l, _) = to_light(&s, lp, p);
            let nv = DVec3::Z;
            let nl = nv.dot(l);
            assert!(nl > 0.0);
            let r = 2.0 * nl * nv - l;
            let v = (-p).normalize();
            let spec = if n == 0.0 {
                1.0
            } else {
                r.dot(v).max(0.0).powf(n as f64)
            };
            spec_range = (spec_range.0.min(spec), spec_range.1.max(spec));
            dv(ip) * dv(ks) * spec
        });
        if n > 0.0 {
            // The highlight is in view and falls off inside it.
            assert!(spec_range.1 > 0.95 && spec_range.0 < 0.2, "{spec_range:?}");
        }
    }
}

#[test]
fn attenuation() {
    let mut r = gpu_or_skip!();
    let (ip, kd) = (Vec3::ONE, Vec3::new(0.8, 0.6, 0.4));
    let lp = Vec3::new(0.2, 0.1, 1.5);
    // (0.5, 0.3, 0.1) keeps f_att < 1; (0.2, 0.2, 0.1) crosses 1 near d = 2 (clamped
    // before, attenuated after).
    for (c, want_clamped) in [([0.5f32, 0.3, 0.1], false), ([0.2, 0.2, 0.1], true)] {
        let s = facing_scene(
            material(Vec3::ONE, kd, Vec3::ZERO, 10.0),
            vec![point_light(lp, ip, c)],
            Vec3::ZERO,
        );
        let f = render(&mut r, &s, &options());
        let (mut clamped, mut attenuated) = (0, 0);
        facing_check(&f, &s, &format!("attenuation {c:?}"), |p| {
            let (l, d) = to_light(&s, lp, p);
            let [c1, c2, c3] = c.map(f64::from);
            let raw = 1.0 / (c1 + c2 * d + c3 * d * d);
            if raw > 1.0 {
                clamped += 1;
            } else if raw < 0.95 {
                attenuated += 1;
            }
            raw.min(1.0) * dv(ip) * dv(kd) * DVec3::Z.dot(l).max(0.0)
        });
        assert!(attenuated > 100, "{c:?}: {attenuated} attenuated pixels");
        if want_clamped {
            assert!(
                clamped > 100,
                "{c:?}: {clamped} pixels with f_att clamped to 1"
            );
        } else {
            assert_eq!(clamped, 0);
        }
    }
}

#[test]
fn depth_cue_before_between_and_after() {
    let mut r = gpu_or_skip!();
    let (ia, ka, kd) = (
        Vec3::splat(0.3),
        Vec3::new(0.6, 0.5, 0.4),
        Vec3::new(0.5, 0.7, 0.2),
    );
    let ip = Vec3::new(0.8, 0.9, 1.0);
    let dir = Vec3::new(-0.2, -1.0, -0.3);
    let mut s = floor_scene(
        material(ka, kd, Vec3::ZERO, 10.0),
        vec![directional_light(dir, ip)],
        ia,
    );
    let cue = DepthCue {
        front: 4.0,
        back: 10.0,
        scale_front: 0.9,
        scale_back: 0.25,
        color: Vec3::new(0.2, 0.3, 0.5),
    };
    s.depth_cue = Some(cue);
    let f = render(&mut r, &s, &options());
    // I is constant on the plane (ambient + directional diffuse): only s_o varies.
    let nl = DVec3::Y.dot(-dv(dir).normalize());
    let i = dv(ia) * dv(ka) + dv(ip) * dv(kd) * nl;
    let mut counts = [0usize; 3];
    let n = check_plane(&f, &s, DVec3::ZERO, DVec3::Y, "depth cue", |p| {
        let d_v = view_depth(&s.camera, p);
        let (d_f, d_b) = (cue.front as f64, cue.back as f64);
        let (s_f, s_b) = (cue.scale_front as f64, cue.scale_back as f64);
        let s_o = if d_v <= d_f {
            counts[0] += 1;
            s_f
        } else if d_v >= d_b {
            counts[2] += 1;
            s_b
        } else {
            counts[1] += 1;
            s_f + (s_b - s_f) * (d_v - d_f) / (d_b - d_f)
        };
        s_o * i + (1.0 - s_o) * dv(cue.color)
    });
    assert!(n > 1000, "only {n} floor pixels checked");
    assert!(
        counts.iter().all(|&c| c > 50),
        "pixels before / between / after the depth-cue planes: {counts:?}"
    );
    // Above the horizon: background.
    assert_eq!(f.visibility.as_ref().unwrap()[idx(&f, 0, 0)], NO_TRIANGLE);
    assert_eq!(f.rgb8(0, 0), [0, 0, 0]);
}

#[test]
fn two_coloured_lights() {
    let mut r = gpu_or_skip!();
    let m = material(
        Vec3::new(0.2, 0.3, 0.4),
        Vec3::new(0.6, 0.5, 0.7),
        Vec3::new(0.5, 0.5, 0.5),
        10.0,
    );
    let red = point_light(
        Vec3::new(-1.0, 0.5, 2.0),
        Vec3::new(1.0, 0.2, 0.1),
        [1.0, 0.0, 0.0],
    );
    let blue = directional_light(Vec3::new(0.2, 0.3, -1.0), Vec3::new(0.1, 0.3, 1.0));
    let ia = Vec3::splat(0.2);
    let s = facing_scene(m.clone(), vec![red, blue], ia);
    let f = render(&mut r, &s, &options());
    let Light {
        kind: tileshade::LightKind::Point {
            position_world: red_pos,
        },
        ..
    } = red
    else {
        unreachable!()
    };
    let tileshade::LightKind::Directional {
        direction_world: blue_dir,
    } = blue.kind
    else {
        unreachable!()
    };
    let blue_l = -dv(blue_dir).normalize();
    let term = |ip: Vec3, l: DVec3, p: DVec3| {
        let n = DVec3::Z;
        let nl = n.dot(l);
        if nl <= 0.0 {
            return DVec3::ZERO;
        }
        let r = 2.0 * nl * n - l;
        let spec = r.dot((-p).normalize()).max(0.0).powf(m.shininess as f64);
        dv(ip) * (dv(m.diffuse) * nl + dv(m.specular) * spec)
    };
    facing_check(&f, &s, "two lights", |p| {
        let (l_red, _) = to_light(&s, red_pos, p);
        let expected = dv(ia) * dv(m.ambient)
            + term(red.intensity, l_red, p)
            + term(blue.intensity, blue_l, p);
        // The test's two transcriptions of the model agree.
        let general = oracle_shade(&s, &m, p, DVec3::Z);
        assert!((general - expected).length() < 1e-12);
        expected
    });
}

#[test]
fn light_intensity_above_one_is_clamped() {
    let mut r = gpu_or_skip!();
    let ip = Vec3::new(3.0, 1.2, 0.5);
    let kd = Vec3::splat(0.6);
    let lp = Vec3::new(0.0, 0.5, 1.0);
    let s = facing_scene(
        material(Vec3::ONE, kd, Vec3::ZERO, 10.0),
        vec![point_light(lp, ip, [1.0, 0.0, 0.0])],
        Vec3::ZERO,
    );
    let f = render(&mut r, &s, &options());
    let (mut clamped, mut below) = (0, 0);
    for y in 0..H {
        for x in 0..W {
            let p = pixel_on_plane(&s.camera, (W, H), (x, y), DVec3::ZERO, DVec3::Z).unwrap();
            let (l, _) = to_light(&s, lp, p);
            let i = dv(ip) * dv(kd) * DVec3::Z.dot(l).max(0.0);
            assert_pixel(&f, (x, y), i, "I_p > 1");
            let got = linear(&f, x, y);
            for c in 0..3 {
                if i[c] > 1.0 + 1e-3 {
                    clamped += 1;
                    assert_eq!(got[c], 1.0, "({x}, {y}) channel {c} not clamped");
                    assert_eq!(f.rgb8(x, y)[c], 255);
                } else if i[c] < 1.0 - 1e-3 {
                    below += 1;
                }
            }
        }
    }
    assert!(
        clamped > 300 && below > 1000,
        "clamped {clamped}, below {below}"
    );
}
