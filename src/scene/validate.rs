//! The invariants every backend relies on, checked once before rendering.

use super::types::{LightKind, PolygonMode, Polygons, Scene, ShadingModel};
use crate::error::{Error, Result};
use glam::Vec3;

/// How far a normal's length may be from 1.
const UNIT_TOLERANCE: f32 = 1e-3;

/// Errors naming the mesh when the scene combines what no renderer implements: a Gouraud
/// or Phong mesh with polygons in the scanline polygon mode whose material has a texture or
/// a checker (the scan-line interpolation covers the lighting attributes, not texture
/// coordinates; docs/RULES.md §8). Every backend checks this before rendering, after the
/// command-line overrides.
pub fn check_supported(scene: &Scene) -> Result<()> {
    for inst in &scene.instances {
        let mesh = &inst.mesh;
        let scanline = mesh
            .polygons
            .as_ref()
            .is_some_and(|p| p.mode == PolygonMode::Scanline);
        let mapped = scene
            .materials
            .get(mesh.material as usize)
            .is_some_and(|m| !m.maps.is_empty());
        if scanline && mapped && inst.shading != ShadingModel::Flat {
            return Err(Error::invalid(format!(
                "mesh '{}': the scanline polygon mode does not interpolate texture \
                 coordinates, so it cannot render the mesh's texture or checker material; \
                 use --polygons triangles (the default) or a material without colour maps",
                mesh.name
            )));
        }
    }
    Ok(())
}

/// Checks a scene: finite camera with `0 < fov_y < 180`, `0 < near < far` and an up
/// vector not parallel to the view; finite, non-negative lights, attenuation and
/// materials, attenuation not all zero, non-zero light directions; per mesh a valid
/// material index, one unit normal per position, finite positions, indices in range; an
/// invertible, finite transform per instance; a depth cue with `front < back` and scales
/// in `[0, 1]`. The error names the offending item.
pub fn validate(scene: &Scene) -> Result<()> {
    let bad = |msg: String| Err(Error::invalid(msg));
    let c = &scene.camera;
    if !(c.eye_world.is_finite() && c.target_world.is_finite() && c.up_world.is_finite()) {
        return bad("camera: eye, target and up must be finite".into());
    }
    if !(c.fov_y_degrees > 0.0 && c.fov_y_degrees < 180.0) {
        return bad(format!(
            "camera.fov_y must be in (0, 180) degrees (got {})",
            c.fov_y_degrees
        ));
    }
    if let Some(h) = c.ortho_height {
        if !(h > 0.0 && h.is_finite()) {
            return bad(format!(
                "camera.ortho_height must be finite and > 0 (got {h})"
            ));
        }
    }
    if !(c.near > 0.0 && c.near.is_finite()) {
        return bad(format!("camera.near must be > 0 (got {})", c.near));
    }
    if !(c.far > c.near && c.far.is_finite()) {
        return bad(format!(
            "camera.far must be > camera.near = {} (got {})",
            c.near, c.far
        ));
    }
    let forward = c.target_world - c.eye_world;
    if forward.length_squared() == 0.0 {
        return bad(format!(
            "camera: eye and target are the same point ({})",
            c.eye_world
        ));
    }
    if forward.cross(c.up_world).length_squared()
        <= 1e-12 * forward.length_squared() * c.up_world.length_squared()
    {
        return bad(format!(
            "camera.up {} is zero or parallel to the view direction {}",
            c.up_world, forward
        ));
    }
    check_colour(scene.ambient, "ambient")?;
    check_colour(scene.background, "background")?;

    for (i, light) in scene.lights.iter().enumerate() {
        check_colour(light.intensity, &format!("light[{i}].intensity"))?;
        match light.kind {
            LightKind::Point { position_world } => {
                if !position_world.is_finite() {
                    return bad(format!("light[{i}].position must be finite"));
                }
            }
            LightKind::Directional { direction_world } => {
                if !direction_world.is_finite() || direction_world.length_squared() == 0.0 {
                    return bad(format!(
                        "light[{i}].direction must be finite and non-zero (got {direction_world})"
                    ));
                }
            }
        }
        let a = light.attenuation;
        if a.iter().any(|c| !c.is_finite() || *c < 0.0) {
            return bad(format!(
                "light[{i}].attenuation must be finite and >= 0 (got {a:?})"
            ));
        }
        if a == [0.0; 3] {
            return bad(format!("light[{i}].attenuation must not be all zero"));
        }
    }

    for (i, m) in scene.materials.iter().enumerate() {
        let what = format!("material[{i}] '{}'", m.name);
        check_colour(m.ambient, &format!("{what}.ambient"))?;
        check_colour(m.diffuse, &format!("{what}.diffuse"))?;
        check_colour(m.specular, &format!("{what}.specular"))?;
        if !(m.shininess.is_finite() && m.shininess >= 0.0) {
            return bad(format!(
                "{what}.shininess must be finite and >= 0 (got {})",
                m.shininess
            ));
        }
    }

    for (i, instance) in scene.instances.iter().enumerate() {
        let mesh = &instance.mesh;
        let what = format!("mesh[{i}] '{}'", mesh.name);
        let m = instance.object_to_world;
        if !m.is_finite() || m.determinant() == 0.0 {
            return bad(format!("{what}: transform must be finite and invertible"));
        }
        if mesh.material as usize >= scene.materials.len() {
            return bad(format!(
                "{what}: material index {} out of range ({} materials)",
                mesh.material,
                scene.materials.len()
            ));
        }
        if mesh.normals_object.len() != mesh.positions_object.len() {
            return bad(format!(
                "{what}: {} normals for {} positions",
                mesh.normals_object.len(),
                mesh.positions_object.len()
            ));
        }
        if let Some(colors) = &mesh.colors_object {
            if colors.len() != mesh.positions_object.len() {
                return bad(format!(
                    "{what}: {} vertex colours for {} positions",
                    colors.len(),
                    mesh.positions_object.len()
                ));
            }
            if let Some(v) = colors
                .iter()
                .position(|c| !(c.is_finite() && c.min_element() >= 0.0))
            {
                return bad(format!(
                    "{what}: vertex colour {v} ({}) must be finite and non-negative",
                    colors[v]
                ));
            }
        }
        if let Some(uvs) = &mesh.uvs_object {
            if uvs.len() != mesh.positions_object.len() {
                return bad(format!(
                    "{what}: {} texture coordinates for {} positions",
                    uvs.len(),
                    mesh.positions_object.len()
                ));
            }
            if let Some(v) = uvs.iter().position(|t| !t.is_finite()) {
                return bad(format!(
                    "{what}: texture coordinate {v} ({}) is not finite",
                    uvs[v]
                ));
            }
        }
        if let Some(v) = mesh.positions_object.iter().position(|p| !p.is_finite()) {
            return bad(format!("{what}: position {v} is not finite"));
        }
        if let Some(v) = mesh
            .normals_object
            .iter()
            .position(|n| !(n.is_finite() && (n.length() - 1.0).abs() <= UNIT_TOLERANCE))
        {
            return bad(format!(
                "{what}: normal {v} ({}) is not unit length",
                mesh.normals_object[v]
            ));
        }
        let count = mesh.positions_object.len() as u64;
        if let Some(t) = mesh
            .triangles
            .iter()
            .position(|t| t.iter().any(|&i| u64::from(i) >= count))
        {
            return bad(format!(
                "{what}: triangle {t} {:?} indexes past {count} vertices",
                mesh.triangles[t]
            ));
        }
        if let Some(polygons) = &mesh.polygons {
            check_polygons(polygons, &mesh.triangles, count)
                .map_err(|m| Error::invalid(format!("{what}: polygons: {m}")))?;
        }
    }

    if let Some(dc) = &scene.depth_cue {
        if !(dc.front.is_finite() && dc.back.is_finite() && dc.front < dc.back) {
            return bad(format!(
                "depth_cue.front must be < depth_cue.back (got {} and {})",
                dc.front, dc.back
            ));
        }
        for (key, s) in [
            ("scale_front", dc.scale_front),
            ("scale_back", dc.scale_back),
        ] {
            if !(0.0..=1.0).contains(&s) {
                return bad(format!("depth_cue.{key} must be in [0, 1] (got {s})"));
            }
        }
        check_colour(dc.color, "depth_cue.color")?;
    }
    Ok(())
}

/// A colour (or intensity) must be finite and non-negative; it may exceed 1.
fn check_colour(c: Vec3, what: &str) -> Result<()> {
    if c.is_finite() && c.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(format!(
            "{what} must be finite and >= 0 (got {c})"
        )))
    }
}

/// The invariants of [`Polygons`] (see its documentation): offsets from 0 to the corner
/// count, at least three corners each, corners in range, one polygon per triangle, and
/// each triangle's vertices among its polygon's corners.
pub(crate) fn check_polygons(
    polygons: &Polygons,
    triangles: &[[u32; 3]],
    vertex_count: u64,
) -> std::result::Result<(), String> {
    let offsets = &polygons.offsets;
    if offsets.first() != Some(&0) || offsets.last() != Some(&(polygons.corners.len() as u32)) {
        return Err(format!(
            "offsets must run from 0 to the {} corners",
            polygons.corners.len()
        ));
    }
    if let Some(p) = offsets
        .windows(2)
        .position(|w| w[1] < w[0].saturating_add(3))
    {
        return Err(format!("polygon {p} has fewer than 3 corners"));
    }
    if let Some(c) = polygons
        .corners
        .iter()
        .position(|&v| u64::from(v) >= vertex_count)
    {
        return Err(format!("corner {c} indexes past {vertex_count} vertices"));
    }
    if polygons.triangle_polygon.len() != triangles.len() {
        return Err(format!(
            "{} triangle-to-polygon entries for {} triangles",
            polygons.triangle_polygon.len(),
            triangles.len()
        ));
    }
    for (t, (tri, &p)) in triangles.iter().zip(&polygons.triangle_polygon).enumerate() {
        if p as usize >= polygons.count() {
            return Err(format!(
                "triangle {t} names polygon {p} of {}",
                polygons.count()
            ));
        }
        let corners = polygons.corners_of(p as usize);
        if tri.iter().any(|v| !corners.contains(v)) {
            return Err(format!(
                "triangle {t} {tri:?} has a vertex that is not a corner of its polygon {p}"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::demo::demo_scene;
    use crate::scene::{DepthCue, Light};

    fn message(scene: &Scene) -> String {
        validate(scene).expect_err("invalid scene").to_string()
    }

    #[test]
    fn scanline_polygons_with_a_checker_are_refused_by_name() {
        let text = r#"
            [[mesh]]
            vertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
            faces = [[0, 1, 2, 3]]
            shading = "gouraud"
            material = { checker = { size = 0.5, colors = [[1, 1, 1], [0, 0, 0]] } }
            [[light]]
            kind = "directional"
            direction = [0, 0, -1]
        "#;
        let path = std::path::Path::new("quad.toml");
        let mut scene = crate::scene::parse_scene(text, path, std::path::Path::new("."))
            .expect("the quad parses")
            .scene;
        check_supported(&scene).expect("triangles mode renders a checker");
        let polygons = scene.instances[0].mesh.polygons.as_mut().expect("a quad");
        polygons.mode = PolygonMode::Scanline;
        let e = check_supported(&scene)
            .expect_err("scanline + checker")
            .to_string();
        assert!(e.contains("mesh 'inline'") && e.contains("scanline"), "{e}");
        scene.instances[0].shading = ShadingModel::Flat;
        check_supported(&scene).expect("flat polygons are the same in both modes");
    }

    #[test]
    fn demo_scene_is_valid() {
        validate(&demo_scene()).expect("demo scene");
    }

    #[test]
    fn each_broken_invariant_is_named() {
        let good = demo_scene();

        let mut s = good.clone();
        s.camera.near = -1.0;
        assert!(message(&s).contains("camera.near must be > 0 (got -1)"));
        let mut s = good.clone();
        s.camera.far = s.camera.near;
        assert!(message(&s).contains("camera.far"));
        let mut s = good.clone();
        s.camera.fov_y_degrees = 180.0;
        assert!(message(&s).contains("camera.fov_y"));
        let mut s = good.clone();
        s.camera.up_world = s.camera.target_world - s.camera.eye_world;
        assert!(message(&s).contains("camera.up"));

        let mut s = good.clone();
        s.lights.push(Light {
            kind: LightKind::Point {
                position_world: Vec3::ZERO,
            },
            intensity: Vec3::ONE,
            attenuation: [0.0; 3],
        });
        let n = s.lights.len() - 1;
        assert!(message(&s).contains(&format!("light[{n}].attenuation must not be all zero")));

        let mut s = good.clone();
        s.instances[1].mesh.triangles.push([0, 1, 100_000]);
        assert!(message(&s).contains("mesh[1]") && message(&s).contains("indexes past"));
        let mut s = good.clone();
        s.instances[0].mesh.positions_object[3].x = f32::NAN;
        assert!(message(&s).contains("position 3 is not finite"));
        let mut s = good.clone();
        s.instances[0].mesh.normals_object.pop();
        assert!(message(&s).contains("normals for"));
        let mut s = good.clone();
        s.instances[0].mesh.normals_object[0] = Vec3::ZERO;
        assert!(message(&s).contains("normal 0"));
        let mut s = good.clone();
        s.instances[2].mesh.material = 7;
        assert!(message(&s).contains("material index 7"));

        let mut s = good.clone();
        s.depth_cue = Some(DepthCue {
            front: 5.0,
            back: 2.0,
            scale_front: 1.0,
            scale_back: 0.0,
            color: Vec3::ZERO,
        });
        assert!(message(&s).contains("depth_cue.front must be < depth_cue.back"));
        if let Some(dc) = s.depth_cue.as_mut() {
            dc.back = 9.0;
            dc.scale_back = 1.5;
        }
        assert!(message(&s).contains("depth_cue.scale_back"));
    }
}
