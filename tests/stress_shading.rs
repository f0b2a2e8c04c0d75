//! Numerical-stability stress tests of the illumination model (RULES.md §7): extreme
//! shininess, lights on and next to the surface, huge intensities, invalid attenuation,
//! broken vertex normals, back-lit surfaces, no lights and many lights.

mod common;

use common::*;
use glam::Vec3;
use tileshade::{Camera, ComputeBackend, Frame, Light, Mesh, Scene, ShadingModel, NO_TRIANGLE};

const SIZE: (u32, u32) = (48, 48);

fn cam() -> Camera {
    camera(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, 60.0)
}

/// A 2×2 square in the plane z = 0 split into 8 triangles (3×3 vertices), normals +Z.
fn square() -> Mesh {
    let mut p = Vec::new();
    for j in 0..3 {
        for i in 0..3 {
            p.push(Vec3::new(i as f32 - 1.0, j as f32 - 1.0, 0.0));
        }
    }
    let n = vec![Vec3::Z; p.len()];
    let mut t = Vec::new();
    for j in 0..2u32 {
        for i in 0..2u32 {
            let a = j * 3 + i;
            t.push([a, a + 1, a + 4]);
            t.push([a, a + 4, a + 3]);
        }
    }
    mesh(&p, &n, &t)
}

fn lit_scene(m: Mesh, shading: ShadingModel, shininess: f32, lights: Vec<Light>) -> Scene {
    let mut s = scene(
        vec![instance(m, shading)],
        vec![material(
            Vec3::new(0.2, 0.1, 0.1),
            Vec3::new(0.6, 0.5, 0.4),
            Vec3::splat(0.5),
            shininess,
        )],
        lights,
        cam(),
    );
    s.ambient = Vec3::splat(0.5);
    s
}

fn assert_finite_unit(frame: &Frame, what: &str) {
    for (i, c) in frame.linear_rgb.as_ref().unwrap().iter().enumerate() {
        assert!(
            c.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
            "{what}: pixel {i} linear colour {c:?} is not finite in [0, 1]"
        );
    }
}

/// GPU vs reference for each shading model; returns the GPU frames.
fn check_all_models(r: &mut ComputeBackend, s: &Scene, what: &str) -> Vec<Frame> {
    let options = all_outputs(SIZE.0, SIZE.1);
    let mut out = Vec::new();
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let mut s = s.clone();
        for i in &mut s.instances {
            i.shading = shading;
        }
        let what = format!("{what} ({shading:?})");
        let gpu = render(r, &s, &options);
        assert_finite_unit(&gpu, &what);
        let refr = reference(&s, &options);
        let (c, ties) = assert_matches_reference(&s, &gpu, &refr, &what);
        eprintln!(
            "{what}: covered {}, ties {ties}, max channel diff {}",
            c.covered, c.max_channel_diff
        );
        assert!(c.covered > 0, "{what}: nothing drawn");
        out.push(gpu);
    }
    out
}

fn light_above() -> Light {
    point_light(Vec3::new(0.3, 0.4, 1.5), Vec3::ONE, [1.0, 0.0, 0.0])
}

#[test]
fn shininess_0_1e4_1e6() {
    let mut r = gpu_or_skip!();
    for n in [0.0f32, 1e4, 1e6] {
        let s = lit_scene(square(), ShadingModel::Phong, n, vec![light_above()]);
        check_all_models(&mut r, &s, &format!("n = {n}"));
    }
}

/// A point light exactly at a vertex (d = 0 there: the rules skip it), on the surface
/// between vertices, and 1e-6 above it.
#[test]
fn point_light_on_and_next_to_the_surface() {
    let mut r = gpu_or_skip!();
    for (what, pos) in [
        ("light at a vertex", Vec3::new(0.0, 0.0, 0.0)),
        ("light on the surface", Vec3::new(0.37, -0.21, 0.0)),
        ("light 1e-6 above", Vec3::new(0.37, -0.21, 1e-6)),
        ("light 1e-3 above a vertex", Vec3::new(0.0, 0.0, 1e-3)),
    ] {
        let lights = vec![point_light(pos, Vec3::ONE, [1.0, 0.5, 0.25])];
        let s = lit_scene(square(), ShadingModel::Phong, 20.0, lights);
        check_all_models(&mut r, &s, what);
    }
}

/// I_p = 1e6: every lit channel clamps to 1.
#[test]
fn huge_intensity_is_clamped() {
    let mut r = gpu_or_skip!();
    let lights = vec![point_light(
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::splat(1e6),
        [1.0, 0.0, 0.0],
    )];
    let s = lit_scene(square(), ShadingModel::Phong, 10.0, lights);
    for f in check_all_models(&mut r, &s, "I_p = 1e6") {
        let vis = f.visibility.as_ref().unwrap();
        for (i, c) in f.linear_rgb.as_ref().unwrap().iter().enumerate() {
            if vis[i] != NO_TRIANGLE {
                assert_eq!(*c, [1.0, 1.0, 1.0], "pixel {i}");
            }
        }
    }
}

fn zero_attenuation_scene() -> Scene {
    let lights = vec![point_light(
        Vec3::new(0.3, 0.4, 1.5),
        Vec3::ONE,
        [0.0, 0.0, 0.0],
    )];
    lit_scene(square(), ShadingModel::Phong, 10.0, lights)
}

#[test]
fn zero_attenuation_is_rejected_by_validate() {
    let err = tileshade::scene::validate(&zero_attenuation_scene())
        .expect_err("c1 = c2 = c3 = 0 must be rejected")
        .to_string();
    assert!(
        err.contains("light[0].attenuation must not be all zero"),
        "{err}"
    );
}

/// `ComputeBackend::render` does not validate: it must then either refuse the scene naming
/// the attenuation or draw finite colours.
#[test]
fn zero_attenuation_through_the_renderer() {
    let mut r = gpu_or_skip!();
    let s = zero_attenuation_scene();
    match r.render(&s, &all_outputs(SIZE.0, SIZE.1)) {
        Err(e) => assert!(e.to_string().contains("attenuation"), "{e}"),
        Ok((f, _)) => {
            assert_no_validation_messages(&r);
            assert_finite_unit(&f, "zero attenuation");
            eprintln!("ComputeBackend::render accepted c1 = c2 = c3 = 0 (f_att = min(1, 1/0) = 1)");
        }
    }
}

#[test]
fn zero_attenuation_through_the_cli() {
    let dir = std::env::temp_dir().join(format!("tileshade-stress-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = dir.join("scene.toml");
    let png = dir.join("out.png");
    std::fs::write(
        &toml,
        "[[mesh]]\nsphere = { radius = 1.0, segments = 8, rings = 4 }\n\
         [[light]]\nkind = \"point\"\nposition = [1, 2, 3]\nattenuation = [0, 0, 0]\n",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tileshade"))
        .args(["render", "--size", "16x16", "--scene"])
        .arg(&toml)
        .arg("-o")
        .arg(&png)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "must fail: {err}");
    assert!(err.contains("attenuation must not be all zero"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!png.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Hand-built normals: zero-length, inward (−Z, facing away from the camera and light)
/// and NaN. `validate` rejects the zero and NaN ones; the renderer, which does not
/// validate, must still produce no NaN and agree with the reference.
#[test]
fn zero_nan_and_inward_normals() {
    let mut r = gpu_or_skip!();
    for (what, bad) in [
        ("zero-length normal", Vec3::ZERO),
        ("inward normal", -Vec3::Z),
        ("NaN normal", Vec3::splat(f32::NAN)),
    ] {
        let mut m = square();
        // The centre vertex only: with a second broken vertex the normal interpolated
        // along the edge between them is ~0 and its sign is an f32/f64 coin toss.
        m.normals_object[4] = bad;
        let s = lit_scene(m.clone(), ShadingModel::Phong, 10.0, vec![light_above()]);
        if bad != -Vec3::Z {
            let err = tileshade::scene::validate(&s).expect_err(what).to_string();
            assert!(err.contains("is not unit length"), "{what}: {err}");
        }
        // All three vertices of one triangle broken: the interpolated normal is zero.
        let mut all = m;
        all.normals_object[0] = bad;
        all.normals_object[1] = bad;
        let s2 = lit_scene(all, ShadingModel::Phong, 10.0, vec![light_above()]);
        check_all_models(&mut r, &s, what);
        check_all_models(&mut r, &s2, &format!("{what}, whole triangle"));
    }
}

/// Every light behind the surface (N·L < 0): only the ambient term.
#[test]
fn back_lit_surface_is_ambient_only() {
    let mut r = gpu_or_skip!();
    let lights = vec![
        point_light(Vec3::new(0.2, 0.1, -1.0), Vec3::ONE, [1.0, 0.0, 0.0]),
        directional_light(Vec3::new(0.1, 0.2, 1.0), Vec3::ONE),
    ];
    let s = lit_scene(square(), ShadingModel::Phong, 10.0, lights);
    let want = (s.ambient * s.materials[0].ambient).as_dvec3();
    for f in check_all_models(&mut r, &s, "back-lit") {
        for y in 0..SIZE.1 {
            for x in 0..SIZE.0 {
                if f.visibility.as_ref().unwrap()[idx(&f, x, y)] != NO_TRIANGLE {
                    assert_pixel(&f, (x, y), want, "back-lit");
                }
            }
        }
    }
}

#[test]
fn no_lights_at_all() {
    let mut r = gpu_or_skip!();
    let s = lit_scene(square(), ShadingModel::Phong, 10.0, vec![]);
    let want = (s.ambient * s.materials[0].ambient).as_dvec3();
    for f in check_all_models(&mut r, &s, "no lights") {
        assert_pixel(&f, (24, 24), want, "no lights");
    }
}

#[test]
fn sixteen_to_a_hundred_lights() {
    // Up to 16 lights shade reads from the uniform block (MAX_UNIFORM_LIGHTS), more from
    // the lights' storage buffer: both sides of the boundary against the reference.
    let mut r = gpu_or_skip!();
    for count in [16usize, 17, 64, 100] {
        let mut rng = SplitMix64(count as u64);
        let lights = (0..count)
            .map(|i| {
                let p = Vec3::new(
                    rng.unit() as f32 * 4.0 - 2.0,
                    rng.unit() as f32 * 4.0 - 2.0,
                    rng.unit() as f32 * 3.0 - 0.5,
                );
                let c = Vec3::splat(0.02);
                if i % 4 == 3 {
                    directional_light(-p, c)
                } else {
                    point_light(p, c, [1.0, 0.2, 0.1])
                }
            })
            .collect();
        let mut s = lit_scene(square(), ShadingModel::Phong, 15.0, lights);
        s.ambient = Vec3::splat(0.1);
        check_all_models(&mut r, &s, &format!("{count} lights"));
    }
}
