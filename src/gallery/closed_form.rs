//! The illumination model of docs/RULES.md evaluated in f64 at a point whose position
//! and normal are known exactly (an analytic sphere, ellipsoid or plane hit by a pixel
//! ray, a vertex): the closed forms the gallery's numbers are compared with.

use crate::scene::{LightKind, Material, Scene};
use glam::DVec3;

/// The unclamped `I = I_a k_a O_d + Σ f_att I_p [k_d O_d (N·L) + k_s O_s (R·V)^n]` at the
/// world point `p_world` with the unit world normal `n_world`, seen from the scene's eye.
pub fn illumination(scene: &Scene, m: &Material, p_world: DVec3, n_world: DVec3) -> DVec3 {
    let v = (scene.camera.eye_world.as_dvec3() - p_world).normalize();
    let mut i = scene.ambient.as_dvec3() * m.ambient.as_dvec3();
    for light in &scene.lights {
        let (l, f_att) = match light.kind {
            LightKind::Point { position_world } => {
                let to_light = position_world.as_dvec3() - p_world;
                let d = to_light.length();
                let [c1, c2, c3] = light.attenuation.map(f64::from);
                (to_light / d, (1.0 / (c1 + c2 * d + c3 * d * d)).min(1.0))
            }
            LightKind::Directional { direction_world } => {
                (-direction_world.as_dvec3().normalize(), 1.0)
            }
        };
        let nl = n_world.dot(l);
        if nl <= 0.0 {
            continue;
        }
        let r = 2.0 * nl * n_world - l;
        let spec = if m.shininess == 0.0 {
            1.0
        } else {
            r.dot(v).max(0.0).powf(m.shininess as f64)
        };
        i += f_att
            * light.intensity.as_dvec3()
            * (m.diffuse.as_dvec3() * nl + m.specular.as_dvec3() * spec);
    }
    i
}

/// `I' = s_o I + (1 − s_o) I_dc` at the view depth `depth` (unchanged without a depth cue).
pub fn depth_cued(scene: &Scene, i: DVec3, depth: f64) -> DVec3 {
    match &scene.depth_cue {
        None => i,
        Some(cue) => {
            let (front, back) = (cue.front as f64, cue.back as f64);
            let (s_f, s_b) = (cue.scale_front as f64, cue.scale_back as f64);
            let s = if depth <= front {
                s_f
            } else if depth >= back {
                s_b
            } else {
                s_f + (s_b - s_f) * (depth - front) / (back - front)
            };
            s * i + (1.0 - s) * cue.color.as_dvec3()
        }
    }
}

/// The final colour at a point: illumination, depth cue at its view depth, clamp.
pub fn colour(scene: &Scene, m: &Material, p_world: DVec3, n_world: DVec3) -> DVec3 {
    let depth =
        (p_world - scene.camera.eye_world.as_dvec3()).dot(scene.camera.forward_world().as_dvec3());
    depth_cued(scene, illumination(scene, m, p_world, n_world), depth)
        .clamp(DVec3::ZERO, DVec3::ONE)
}
