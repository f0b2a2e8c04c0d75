//! The compute renderer against the f64 reference over the feature matrix: each shading
//! model × {1, 3, 8} lights × point / directional × attenuation on / off × depth cue
//! on / off × Phong exponent n ∈ {1, 10, 100, 1000}. The four exponents are four spheres
//! (four materials) in one scene, and one renderer serves every case of a shading model,
//! so each pipeline specialisation is compiled once. Asserted: identical visibility (bar
//! verified f32/f64 ties), 8-bit colours within one level, linear colours within 1/255.

mod common;

use common::*;
use glam::{Mat4, Vec3};
use tileshade::{
    DepthCue, Light, LightKind, MeshInstance, RenderOptions, Scene, ShadingModel, NO_TRIANGLE,
};

const SIZE: (u32, u32) = (64, 48);
const EXPONENTS: [f32; 4] = [1.0, 10.0, 100.0, 1000.0];
const ATTENUATION: [f32; 3] = [1.0, 0.1, 0.02];

/// Eight coloured lights around the spheres (intensities up to 1.5): positions for point
/// lights; directional ones shine from the same places towards the origin.
fn light_places() -> [(Vec3, Vec3); 8] {
    [
        (Vec3::new(2.0, 2.5, 3.0), Vec3::new(1.5, 1.4, 1.2)),
        (Vec3::new(-3.0, 1.0, 2.0), Vec3::new(0.3, 0.5, 1.2)),
        (Vec3::new(0.5, -2.5, 2.5), Vec3::new(0.9, 0.3, 0.2)),
        (Vec3::new(-1.0, 3.0, -1.0), Vec3::new(0.4, 1.0, 0.4)),
        (Vec3::new(3.0, -1.0, 0.5), Vec3::new(1.2, 0.8, 0.1)),
        (Vec3::new(0.0, 0.2, 4.0), Vec3::new(0.25, 0.25, 0.3)),
        (Vec3::new(-2.0, -2.0, 1.0), Vec3::new(0.6, 0.1, 0.9)),
        (Vec3::new(1.0, 0.5, -3.0), Vec3::new(1.0, 1.0, 1.0)),
    ]
}

fn lights(count: usize, point: bool, attenuated: bool) -> Vec<Light> {
    let attenuation = if attenuated {
        ATTENUATION
    } else {
        [1.0, 0.0, 0.0]
    };
    light_places()[..count]
        .iter()
        .map(|&(p, intensity)| Light {
            kind: if point {
                LightKind::Point { position_world: p }
            } else {
                LightKind::Directional {
                    direction_world: -p,
                }
            },
            intensity,
            // Directional lights are never attenuated, whatever the field says.
            attenuation,
        })
        .collect()
}

/// Four spheres of radius 0.5 in a 2 × 2 block (one per exponent), camera at z = 3.2.
fn base_scene(shading: ShadingModel) -> Scene {
    let colours = [
        Vec3::new(0.8, 0.3, 0.2),
        Vec3::new(0.2, 0.6, 0.3),
        Vec3::new(0.3, 0.4, 0.9),
        Vec3::new(0.7, 0.7, 0.6),
    ];
    let centres = [
        Vec3::new(-0.55, 0.55, 0.0),
        Vec3::new(0.55, 0.55, -0.1),
        Vec3::new(-0.55, -0.55, 0.1),
        Vec3::new(0.55, -0.55, 0.0),
    ];
    let mut instances = Vec::new();
    let mut materials = Vec::new();
    for k in 0..4 {
        let mut sphere = tileshade::scene::shapes::uv_sphere(0.5, 24, 12);
        sphere.material = k as u32;
        instances.push(MeshInstance {
            mesh: sphere,
            object_to_world: Mat4::from_translation(centres[k]),
            shading,
        });
        materials.push(material(
            colours[k] * 0.3,
            colours[k],
            Vec3::new(0.6, 0.6, 0.5),
            EXPONENTS[k],
        ));
    }
    let mut s = scene(
        instances,
        materials,
        vec![],
        camera(Vec3::new(0.0, 0.0, 3.2), Vec3::ZERO, 45.0),
    );
    s.ambient = Vec3::new(0.2, 0.15, 0.1);
    s.background = Vec3::new(0.05, 0.1, 0.15);
    s
}

fn depth_cue() -> DepthCue {
    // The spheres' near surfaces are 2.6 to 2.8 from the eye, their centres 3.1 to 3.3.
    DepthCue {
        front: 2.7,
        back: 3.2,
        scale_front: 1.0,
        scale_back: 0.2,
        color: Vec3::new(0.3, 0.35, 0.5),
    }
}

/// Largest linear-colour difference at pixels where both frames see the same triangle.
fn max_linear_difference(a: &tileshade::Frame, b: &tileshade::Frame) -> f64 {
    let (va, vb) = (
        a.visibility.as_ref().unwrap(),
        b.visibility.as_ref().unwrap(),
    );
    let (la, lb) = (
        a.linear_rgb.as_ref().unwrap(),
        b.linear_rgb.as_ref().unwrap(),
    );
    (0..va.len())
        .filter(|&i| va[i] == vb[i] && va[i] != NO_TRIANGLE)
        .flat_map(|i| (0..3).map(move |c| (la[i][c] as f64 - lb[i][c] as f64).abs()))
        .fold(0.0, f64::max)
}

fn check_model(shading: ShadingModel) {
    let mut r = gpu_or_skip!();
    let options = RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(SIZE.0, SIZE.1)
    };
    let (mut cases, mut worst_rgb, mut worst_linear, mut ties) = (0, 0u8, 0.0f64, 0);
    for count in [1, 3, 8] {
        for attenuated in [false, true] {
            for cued in [false, true] {
                for point in [true, false] {
                    let mut s = base_scene(shading);
                    s.lights = lights(count, point, attenuated);
                    s.depth_cue = cued.then(depth_cue);
                    let what = format!(
                        "{shading:?}, {count} {} light(s), attenuation {attenuated}, \
                         depth cue {cued}",
                        if point { "point" } else { "directional" }
                    );
                    let gpu = render(&mut r, &s, &options);
                    let reference = reference(&s, &options);
                    let (c, n_ties) = assert_matches_reference(&s, &gpu, &reference, &what);
                    assert!(
                        c.covered > 1000,
                        "{what}: only {} pixels covered",
                        c.covered
                    );
                    let linear = max_linear_difference(&gpu, &reference);
                    assert!(
                        linear <= 1.0 / 255.0,
                        "{what}: linear colours differ by {linear}"
                    );
                    cases += 1;
                    ties += n_ties;
                    worst_rgb = worst_rgb.max(c.max_channel_diff);
                    worst_linear = worst_linear.max(linear);
                }
            }
        }
    }
    eprintln!(
        "{shading:?}: {cases} cases × 4 exponents: max 8-bit difference {worst_rgb}, \
         max linear difference {worst_linear:.2e}, {ties} tie pixels"
    );
}

#[test]
fn flat_matches_the_reference_over_the_feature_matrix() {
    check_model(ShadingModel::Flat);
}

#[test]
fn gouraud_matches_the_reference_over_the_feature_matrix() {
    check_model(ShadingModel::Gouraud);
}

#[test]
fn phong_matches_the_reference_over_the_feature_matrix() {
    check_model(ShadingModel::Phong);
}
