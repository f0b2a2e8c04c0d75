//! The illumination model, the depth cue and quantization (RULES.md §7), in f64.
//!
//! All positions are camera-relative world positions: the eye is at the origin.

use crate::frame::{PixelSample, NO_TRIANGLE};
use crate::scene::{DepthCue, Light, LightKind, Material, Scene};
use glam::DVec3;

/// Direction towards a light from `p` and its attenuation `f_att`; `None` when `p` is at
/// the light's position (no direction).
fn towards_light(light: &Light, eye_world: DVec3, p: DVec3) -> Option<(DVec3, f64)> {
    match light.kind {
        LightKind::Point { position_world } => {
            let to_light = position_world.as_dvec3() - eye_world - p;
            let d = to_light.length();
            if d == 0.0 {
                return None;
            }
            let [c1, c2, c3] = light.attenuation.map(f64::from);
            let f_att = (1.0 / (c1 + c2 * d + c3 * d * d)).min(1.0);
            Some((to_light / d, f_att))
        }
        LightKind::Directional { direction_world } => {
            Some((-direction_world.as_dvec3().normalize(), 1.0))
        }
    }
}

/// The unclamped illumination `I` at the camera-relative point `p_world_rel` with unit
/// normal `n`, for `material` under the scene's ambient light and lights:
///
/// ```text
/// V = normalize(−P) (orthographic: −forward);  I = I_a (k_a O_d)
/// per light with NL = dot(N, L) > 0:
///     R = 2 N NL − L;  RV = max(dot(R, V), 0);  spec = n == 0 ? 1 : RV^n
///     I += f_att I_p ((k_d O_d) NL + (k_s O_s) spec)
/// ```
pub fn shade_point(scene: &Scene, material: &Material, p_world_rel: DVec3, n: DVec3) -> DVec3 {
    shade_point_coloured(scene, material, DVec3::ONE, p_world_rel, n)
}

/// [`shade_point`] with a vertex colour `colour` at the point: `k_a O_d` and `k_d O_d` are
/// the material's ambient and diffuse multiplied channel-wise by it (docs/RULES.md §7;
/// `colour = 1` is the material itself), `k_s O_s` is the material's.
pub fn shade_point_coloured(
    scene: &Scene,
    material: &Material,
    colour: DVec3,
    p_world_rel: DVec3,
    n: DVec3,
) -> DVec3 {
    shade_point_terms(scene, material, (colour, colour), p_world_rel, n)
}

/// [`shade_point`] with `k_a O_d` and `k_d O_d` scaled channel-wise by `factor_a` and
/// `factor_d` (vertex colour times texture or checker, docs/RULES.md §7a).
pub fn shade_point_terms(
    scene: &Scene,
    material: &Material,
    (factor_a, factor_d): (DVec3, DVec3),
    p_world_rel: DVec3,
    n: DVec3,
) -> DVec3 {
    let ambient = material.ambient.as_dvec3() * factor_a;
    let diffuse = material.diffuse.as_dvec3() * factor_d;
    let specular = material.specular.as_dvec3();
    let shininess = f64::from(material.shininess);
    let eye_world = scene.camera.eye_world.as_dvec3();

    // Towards the viewer: the eye, or along the view axis for an orthographic camera.
    let v = if scene.camera.ortho_height.is_some() {
        -scene.camera.forward_world().as_dvec3()
    } else {
        (-p_world_rel).normalize_or_zero()
    };
    let mut i = scene.ambient.as_dvec3() * ambient;
    for light in &scene.lights {
        let Some((l, f_att)) = towards_light(light, eye_world, p_world_rel) else {
            continue;
        };
        let nl = n.dot(l);
        if nl > 0.0 {
            let r = 2.0 * nl * n - l;
            let rv = r.dot(v).max(0.0);
            let spec = if shininess == 0.0 {
                1.0
            } else {
                rv.powf(shininess)
            };
            i += f_att * light.intensity.as_dvec3() * (diffuse * nl + specular * spec);
        }
    }
    i
}

/// The face normal `normalize(cross(P1−P0, P2−P0))`, negated if it points away from
/// `n0 + n1 + n2` (zero for a degenerate triangle).
pub fn face_normal(p: &[DVec3; 3], n: &[DVec3; 3]) -> DVec3 {
    let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
    if face.dot(n[0] + n[1] + n[2]) < 0.0 {
        -face
    } else {
        face
    }
}

/// `s_o` at view depth `d_v`: `s_f` up to `d_f`, `s_b` from `d_b`, linear in between.
pub fn depth_cue_scale(cue: &DepthCue, d_v: f64) -> f64 {
    let (d_f, d_b) = (f64::from(cue.front), f64::from(cue.back));
    let (s_f, s_b) = (f64::from(cue.scale_front), f64::from(cue.scale_back));
    if d_v <= d_f {
        s_f
    } else if d_v >= d_b {
        s_b
    } else {
        s_f + (s_b - s_f) * (d_v - d_f) / (d_b - d_f)
    }
}

/// `I' = s_o I + (1 − s_o) I_dc` when a depth cue is on, `I` otherwise.
pub fn apply_depth_cue(cue: Option<&DepthCue>, i: DVec3, d_v: f64) -> DVec3 {
    match cue {
        Some(cue) => {
            let s_o = depth_cue_scale(cue, d_v);
            s_o * i + (1.0 - s_o) * cue.color.as_dvec3()
        }
        None => i,
    }
}

/// The final colour `clamp(I', 0, 1)`.
pub fn final_colour(i: DVec3) -> DVec3 {
    i.clamp(DVec3::ZERO, DVec3::ONE)
}

/// The 8-bit value `floor(255 c + 0.5)` of a channel in `[0, 1]`.
pub fn quantize(c: f64) -> u8 {
    (255.0 * c + 0.5).floor() as u8
}

/// The sample of a pixel no surface covers: the background colour, not depth-cued.
pub fn background_sample(background: glam::Vec3) -> PixelSample {
    let c = final_colour(background.as_dvec3());
    PixelSample {
        colour: c.as_vec3().to_array(),
        rgb8: c.to_array().map(quantize),
        id: NO_TRIANGLE,
        hits: [0, 0],
        depth_view: crate::frame::NO_DEPTH,
        normal_world: [0.0; 3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Camera, Interpolation};
    use glam::Vec3;

    fn scene(lights: Vec<Light>) -> Scene {
        Scene {
            instances: Vec::new(),
            materials: Vec::new(),
            lights,
            ambient: Vec3::new(0.5, 0.25, 1.0),
            camera: Camera {
                eye_world: Vec3::new(1.0, 2.0, 3.0),
                target_world: Vec3::new(1.0, 2.0, 0.0),
                up_world: Vec3::Y,
                fov_y_degrees: 60.0,
                near: 0.1,
                far: 100.0,
                ortho_height: None,
            },
            depth_cue: None,
            background: Vec3::ZERO,
            cull_back_faces: false,
            interpolation: Interpolation::Perspective,
        }
    }

    fn material(ambient: f32, diffuse: f32, specular: f32, shininess: f32) -> Material {
        Material {
            name: "m".into(),
            ambient: Vec3::splat(ambient),
            diffuse: Vec3::splat(diffuse),
            specular: Vec3::splat(specular),
            shininess,
            maps: Default::default(),
        }
    }

    fn point(position_world: Vec3, intensity: f32, attenuation: [f32; 3]) -> Light {
        Light {
            kind: LightKind::Point { position_world },
            intensity: Vec3::splat(intensity),
            attenuation,
        }
    }

    #[test]
    fn ambient_term() {
        let i = shade_point(
            &scene(vec![]),
            &material(0.5, 1.0, 1.0, 8.0),
            DVec3::NEG_Z,
            DVec3::Z,
        );
        assert_eq!(i, DVec3::new(0.25, 0.125, 0.5));
    }

    #[test]
    fn point_light_diffuse_and_specular_by_hand() {
        // Eye at (1,2,3). Surface point P_rel = (0,0,−2) (world (1,2,1)), N = +Z.
        // Light at world (1+2, 2, 3) → rel (2,0,0); L⃗ = (2,0,2), d = 2√2, L = (1,0,1)/√2.
        let light = point(Vec3::new(3.0, 2.0, 3.0), 2.0, [1.0, 0.0, 0.0]);
        let s = scene(vec![light]);
        let p = DVec3::new(0.0, 0.0, -2.0);
        let nl = 1.0 / 2f64.sqrt();
        // Diffuse only: I_p k_d NL.
        let i = shade_point(&s, &material(0.0, 0.5, 0.0, 8.0), p, DVec3::Z);
        assert!((i - DVec3::splat(2.0 * 0.5 * nl)).length() < 1e-15);
        // Specular only: R = 2 N NL − L = (−1, 0, 1)/√2, V = (0,0,1): RV = 1/√2.
        let i = shade_point(&s, &material(0.0, 0.0, 0.25, 4.0), p, DVec3::Z);
        let rv = 1.0 / 2f64.sqrt();
        assert!((i - DVec3::splat(2.0 * 0.25 * rv.powi(4))).length() < 1e-15);
        // n = 0: spec = 1.
        let i = shade_point(&s, &material(0.0, 0.0, 0.25, 0.0), p, DVec3::Z);
        assert!((i - DVec3::splat(0.5)).length() < 1e-15);
        // Light behind the surface: nothing.
        let i = shade_point(&s, &material(0.0, 1.0, 1.0, 4.0), p, DVec3::NEG_Z);
        assert_eq!(i, DVec3::ZERO);
    }

    #[test]
    fn attenuation_is_capped_at_one() {
        // d = 2√2: 1/(0.5 + 0.25 d + 0.125 d²) = 1/(1.5 + √2/2).
        let p = DVec3::new(0.0, 0.0, -2.0);
        let d = 8f64.sqrt();
        let nl = 1.0 / 2f64.sqrt();
        let lit = |att| {
            let s = scene(vec![point(Vec3::new(3.0, 2.0, 3.0), 1.0, att)]);
            shade_point(&s, &material(0.0, 1.0, 0.0, 1.0), p, DVec3::Z).x
        };
        let f_att = 1.0 / (0.5 + 0.25 * d + 0.125 * d * d);
        assert!((lit([0.5, 0.25, 0.125]) - f_att * nl).abs() < 1e-7);
        // 1/(0.1) = 10 → capped at 1.
        assert!((lit([0.1, 0.0, 0.0]) - nl).abs() < 1e-7);
    }

    #[test]
    fn directional_light_is_not_attenuated() {
        let light = Light {
            kind: LightKind::Directional {
                direction_world: Vec3::new(0.0, 0.0, -3.0),
            },
            intensity: Vec3::ONE,
            attenuation: [0.0, 0.0, 100.0],
        };
        let s = scene(vec![light]);
        let i = shade_point(
            &s,
            &material(0.0, 0.75, 0.0, 1.0),
            DVec3::new(5.0, 0.0, -9.0),
            DVec3::Z,
        );
        assert_eq!(i, DVec3::splat(0.75));
    }

    #[test]
    fn face_normal_follows_the_vertex_normals() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::Y];
        assert_eq!(face_normal(&p, &[DVec3::Z; 3]), DVec3::Z);
        assert_eq!(face_normal(&p, &[DVec3::NEG_Z; 3]), DVec3::NEG_Z);
    }

    #[test]
    fn depth_cue_is_linear_between_the_planes() {
        let cue = DepthCue {
            front: 2.0,
            back: 6.0,
            scale_front: 1.0,
            scale_back: 0.2,
            color: Vec3::new(0.0, 0.0, 1.0),
        };
        assert_eq!(depth_cue_scale(&cue, 1.0), 1.0);
        assert_eq!(depth_cue_scale(&cue, 2.0), 1.0);
        assert!((depth_cue_scale(&cue, 3.0) - 0.8).abs() < 1e-7);
        assert!((depth_cue_scale(&cue, 4.0) - 0.6).abs() < 1e-7);
        assert_eq!(depth_cue_scale(&cue, 6.0), f64::from(0.2f32));
        assert_eq!(depth_cue_scale(&cue, 60.0), f64::from(0.2f32));
        let i = apply_depth_cue(Some(&cue), DVec3::new(0.5, 0.5, 0.5), 4.0);
        assert!((i - DVec3::new(0.3, 0.3, 0.7)).length() < 1e-7);
        assert_eq!(apply_depth_cue(None, DVec3::ONE, 4.0), DVec3::ONE);
    }

    #[test]
    fn clamping_and_quantization() {
        assert_eq!(
            final_colour(DVec3::new(-0.5, 0.5, 2.0)),
            DVec3::new(0.0, 0.5, 1.0)
        );
        assert_eq!(quantize(0.0), 0);
        assert_eq!(quantize(1.0), 255);
        assert_eq!(quantize(0.5), 128); // 127.5 + 0.5
        assert_eq!(quantize(1.0 / 255.0 * 0.49), 0);
        assert_eq!(quantize(1.0 / 255.0 * 0.51), 1);
    }
}
