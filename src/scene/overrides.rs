//! Material and light settings from the command line (`--color`, `--specular`,
//! `--shininess`, `--light`), applied to a whole scene so that the common cases need no
//! scene file.

use super::types::{Light, LightKind, Material, Scene};
use glam::Vec3;

/// What the flags replace; `None` / empty leaves the scene's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneOverrides {
    /// `k_d O_d` and `k_a O_d` of every material (`--color`).
    pub color: Option<Vec3>,
    /// `k_s O_s` of every material (`--specular`).
    pub specular: Option<Vec3>,
    /// `n` of every material (`--shininess`).
    pub shininess: Option<f32>,
    /// Replace the scene's lights by these (`--light`, repeatable).
    pub lights: Vec<Light>,
}

impl SceneOverrides {
    /// Applies the overrides to `scene`.
    pub fn apply(&self, scene: &mut Scene) {
        for m in &mut scene.materials {
            self.apply_material(m);
        }
        if !self.lights.is_empty() {
            scene.lights = self.lights.clone();
        }
    }

    fn apply_material(&self, m: &mut Material) {
        if let Some(c) = self.color {
            m.diffuse = c;
            m.ambient = c;
        }
        if let Some(s) = self.specular {
            m.specular = s;
        }
        if let Some(n) = self.shininess {
            m.shininess = n;
        }
    }
}

fn numbers(text: &str, what: &str) -> Result<Vec<f32>, String> {
    text.split(',')
        .map(|t| {
            let v: f32 = t
                .trim()
                .parse()
                .map_err(|_| format!("{what}: '{}' is not a number", t.trim()))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("{what}: '{}' is not finite", t.trim()))
            }
        })
        .collect()
}

fn three(text: &str, what: &str) -> Result<Vec3, String> {
    match *numbers(text, what)?.as_slice() {
        [x, y, z] => Ok(Vec3::new(x, y, z)),
        _ => Err(format!(
            "{what}: expected three comma-separated numbers, got '{text}'"
        )),
    }
}

/// Parses `--light`: `point:X,Y,Z[:I[:C1,C2,C3]]` or `dir:X,Y,Z[:I]`, where the
/// position is in world space (after `--up`), the direction is the one the light
/// travels, `I` is one intensity or `R,G,B` (default 1; may exceed 1), and
/// `C1,C2,C3` the attenuation `f_att = min(1, 1/(c1 + c2 d + c3 d²))` (default 1,0,0).
pub fn parse_light(text: &str) -> Result<Light, String> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() < 2 || parts.len() > 4 {
        return Err(format!(
            "'{text}': expected point:X,Y,Z[:I[:C1,C2,C3]] or dir:X,Y,Z[:I]"
        ));
    }
    let intensity = match parts.get(2) {
        None => Vec3::ONE,
        Some(i) => match *numbers(i, "intensity")?.as_slice() {
            [v] => Vec3::splat(v),
            [r, g, b] => Vec3::new(r, g, b),
            _ => return Err(format!("intensity '{i}': expected I or R,G,B")),
        },
    };
    if intensity.min_element() < 0.0 {
        return Err(format!("intensity '{intensity}' must be >= 0"));
    }
    let attenuation = match parts.get(3) {
        None => [1.0, 0.0, 0.0],
        Some(a) => {
            let c = three(a, "attenuation")?;
            if c.min_element() < 0.0 || c.x + c.y + c.z <= 0.0 {
                return Err(format!(
                    "attenuation '{a}': c1, c2, c3 must be >= 0 and not all 0"
                ));
            }
            c.to_array()
        }
    };
    let v = three(parts[1], "position/direction")?;
    let kind = match parts[0].trim() {
        "point" => LightKind::Point { position_world: v },
        "dir" | "directional" => {
            if parts.len() == 4 {
                return Err("a directional light has no attenuation".to_string());
            }
            let d = v
                .try_normalize()
                .ok_or_else(|| format!("direction '{}' has zero length", parts[1]))?;
            LightKind::Directional { direction_world: d }
        }
        other => return Err(format!("light kind '{other}': expected point or dir")),
    };
    Ok(Light {
        kind,
        intensity,
        attenuation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lights_parse_and_reject() {
        let l = parse_light("point:0,5,5:2:1,0.1,0").expect("point");
        assert_eq!(
            l.kind,
            LightKind::Point {
                position_world: Vec3::new(0.0, 5.0, 5.0)
            }
        );
        assert_eq!(l.intensity, Vec3::splat(2.0));
        assert_eq!(l.attenuation, [1.0, 0.1, 0.0]);
        let l = parse_light("dir:0,-2,0:1,0.5,0.25").expect("dir");
        assert_eq!(
            l.kind,
            LightKind::Directional {
                direction_world: -Vec3::Y
            }
        );
        assert_eq!(l.intensity, Vec3::new(1.0, 0.5, 0.25));
        for bad in [
            "sun:0,1,0",
            "point:0,1",
            "dir:0,0,0",
            "point:0,1,0:-1",
            "dir:0,1,0:1:1,0,0",
            "point:0,1,nan",
            "point:1,1,1:1:0,0,0",
        ] {
            assert!(parse_light(bad).is_err(), "{bad}");
        }
    }
}
