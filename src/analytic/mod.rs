//! Analytic truth: surfaces known in closed form, ray-cast exactly in f64.
//!
//! [`render`] shades, at every pixel centre, the exact surface point and normal the
//! pixel's ray hits, with the same illumination model, depth cue, clamp and quantization
//! as [`crate::reference::render`] (it calls [`shade_point`],
//! [`shading::apply_depth_cue`], [`shading::final_colour`] and [`shading::quantize`]).
//! So comparing it with a mesh render of [`tessellate()`]'s mesh of the same surface
//! ([`AnalyticScene::mesh_scene`]) measures only what the triangles cost: polygonal
//! geometry, silhouettes and interpolated shading (the "model error").
//!
//! Conventions are the mesh renderers': pixel `(px, py)` has its centre at
//! `(px + 0.5, py + 0.5)`, row 0 is the top, the ray through it is the inverse of
//! `Camera::world_rel_to_clip(W/H)` (vertical field of view `fov_y`) applied to the pixel
//! centre's NDC, and only hits whose view depth is in `[near, far]` count. Normals are the
//! outward ones, never flipped towards the eye (as the mesh renderers interpolate them).
//!
//! - [`intersect`]: ray–sphere, ray–torus (quartic) and ray–square intersections.
//! - [`tessellate`](mod@tessellate): meshes of a chosen size with exact vertex normals.

pub mod intersect;
pub mod tessellate;

pub use intersect::{ray_hits, Hit};
pub use tessellate::tessellate;

use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions};
use crate::reference::geometry::View;
use crate::reference::interpolation::pixel_ndc;
use crate::reference::{shade_point, shading};
use crate::scene::{
    Camera, DepthCue, Interpolation, Light, LightKind, Material, MeshInstance, Scene, ShadingModel,
};
use glam::{DVec3, DVec4, Mat4, Vec3};
use rayon::prelude::*;

/// A surface known in closed form, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnalyticSurface {
    /// The sphere `|p − centre| = radius`.
    Sphere { centre: Vec3, radius: f32 },
    /// The ring torus around the world Y axis through `centre`: the circle of radius
    /// `major` in the plane `y = centre.y`, swept by a tube of radius `minor < major`.
    Torus {
        centre: Vec3,
        major: f32,
        minor: f32,
    },
    /// The square of side `2 half_size` centred at `point` in the plane perpendicular to
    /// `normal` (which need not be unit), facing `normal`. Its edges run along
    /// [`plane_basis`]'s tangents.
    Plane {
        point: Vec3,
        normal: Vec3,
        half_size: f32,
    },
}

impl AnalyticSurface {
    /// Checks that the surface's numbers make sense; the error names the offending one.
    pub fn validate(&self) -> Result<()> {
        let bad = |msg: String| Err(Error::invalid(msg));
        match *self {
            AnalyticSurface::Sphere { centre, radius } => {
                if !(centre.is_finite() && radius > 0.0 && radius.is_finite()) {
                    return bad(format!(
                        "analytic sphere: centre {centre} must be finite and radius {radius} > 0"
                    ));
                }
            }
            AnalyticSurface::Torus {
                centre,
                major,
                minor,
            } => {
                if !(centre.is_finite() && minor > 0.0 && major > minor && major.is_finite()) {
                    return bad(format!(
                        "analytic torus: centre {centre} must be finite and \
                         0 < minor ({minor}) < major ({major})"
                    ));
                }
            }
            AnalyticSurface::Plane {
                point,
                normal,
                half_size,
            } => {
                let ok = point.is_finite()
                    && normal.is_finite()
                    && normal.length_squared() > 0.0
                    && half_size > 0.0
                    && half_size.is_finite();
                if !ok {
                    return bad(format!(
                        "analytic plane: point {point} and normal {normal} must be finite, \
                         the normal non-zero and half_size {half_size} > 0"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The centre of the surface (the square's centre for a plane).
    pub fn centre(&self) -> Vec3 {
        match *self {
            AnalyticSurface::Sphere { centre, .. } | AnalyticSurface::Torus { centre, .. } => {
                centre
            }
            AnalyticSurface::Plane { point, .. } => point,
        }
    }

    /// The radius of the smallest sphere about [`Self::centre`] holding the surface.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            AnalyticSurface::Sphere { radius, .. } => f64::from(radius),
            AnalyticSurface::Torus { major, minor, .. } => f64::from(major) + f64::from(minor),
            AnalyticSurface::Plane { half_size, .. } => f64::from(half_size) * 2f64.sqrt(),
        }
    }

    /// The implicit function of the surface at a world point: `|p − c|² − r²` for a sphere,
    /// `(|q|² + R² − r²)² − 4R²(q_x² + q_z²)` with `q = p − c` for a torus, the signed
    /// distance to the plane for a plane. Zero on the surface.
    pub fn implicit(&self, p_world: DVec3) -> f64 {
        match *self {
            AnalyticSurface::Sphere { centre, radius } => {
                let q = p_world - centre.as_dvec3();
                q.length_squared() - f64::from(radius).powi(2)
            }
            AnalyticSurface::Torus {
                centre,
                major,
                minor,
            } => intersect::torus_implicit(
                p_world - centre.as_dvec3(),
                f64::from(major),
                f64::from(minor),
            ),
            AnalyticSurface::Plane { point, normal, .. } => {
                let (n, _, _) = plane_basis(normal);
                n.dot(p_world - point.as_dvec3())
            }
        }
    }

    /// The outward unit normal at a point on (or near) the surface.
    pub fn normal_at(&self, p_world: DVec3) -> DVec3 {
        match *self {
            AnalyticSurface::Sphere { centre, .. } => {
                (p_world - centre.as_dvec3()).normalize_or_zero()
            }
            AnalyticSurface::Torus {
                centre,
                major,
                minor,
            } => intersect::torus_gradient(
                p_world - centre.as_dvec3(),
                f64::from(major),
                f64::from(minor),
            )
            .normalize_or_zero(),
            AnalyticSurface::Plane { normal, .. } => plane_basis(normal).0,
        }
    }
}

/// The unit normal `n` of a plane and two unit tangents `u`, `v` with `u × v = n`:
/// `u` is the normalized cross product of `n` with the world axis least aligned with it.
pub fn plane_basis(normal: Vec3) -> (DVec3, DVec3, DVec3) {
    let n = normal.as_dvec3().normalize_or_zero();
    let a = n.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let u = n.cross(axis).normalize_or_zero();
    let v = n.cross(u);
    (n, u, v)
}

/// One analytic surface with everything needed to light and view it.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalyticScene {
    pub surface: AnalyticSurface,
    pub material: Material,
    pub lights: Vec<Light>,
    /// `I_a` per channel.
    pub ambient: Vec3,
    pub camera: Camera,
    pub depth_cue: Option<DepthCue>,
    /// Colour where the surface is missed.
    pub background: Vec3,
    /// Ignore back-facing hits (as [`Scene::cull_back_faces`]).
    pub cull_back_faces: bool,
}

impl AnalyticScene {
    /// `surface` in `material`, seen from a camera (30° field of view, square image) that
    /// frames its bounding sphere from the front and a little above (from the side
    /// `normal` points to, for a plane), lit by a white point light above, left of and
    /// behind the eye, ambient 0.15, on a dark-grey background, no depth cue.
    pub fn framed(surface: AnalyticSurface, material: Material) -> Self {
        let c = surface.centre();
        let radius = surface.bounding_radius() as f32;
        let fov_y_degrees = 30.0f32;
        let distance = 1.15 * radius / (0.5 * fov_y_degrees).to_radians().sin();
        let towards_eye = match surface {
            AnalyticSurface::Plane { normal, .. } => {
                let (n, u, _) = plane_basis(normal);
                (n + 0.4 * u).normalize().as_vec3()
            }
            _ => Vec3::new(0.0, 0.5, 1.0).normalize(),
        };
        let eye = c + distance * towards_eye;
        let up = if towards_eye.cross(Vec3::Y).length_squared() > 1e-6 {
            Vec3::Y
        } else {
            Vec3::Z
        };
        let side = towards_eye.cross(up).normalize();
        let (near, far) = crate::scene::clip_planes(distance - radius, distance + radius);
        AnalyticScene {
            surface,
            material,
            lights: vec![Light {
                kind: LightKind::Point {
                    position_world: eye + radius * (1.5 * side + 2.0 * up),
                },
                intensity: Vec3::ONE,
                attenuation: [1.0, 0.0, 0.0],
            }],
            ambient: Vec3::splat(0.15),
            camera: Camera {
                eye_world: eye,
                target_world: c,
                up_world: up,
                fov_y_degrees,
                near,
                far,
                ortho_height: None,
            },
            depth_cue: None,
            background: Vec3::splat(0.12),
            cull_back_faces: false,
        }
    }

    /// The scene with no meshes, one material (index 0) and this scene's lights, camera,
    /// ambient, depth cue and background: what [`shade_point`] reads.
    pub fn lighting_scene(&self) -> Scene {
        Scene {
            instances: Vec::new(),
            materials: vec![self.material.clone()],
            lights: self.lights.clone(),
            ambient: self.ambient,
            camera: self.camera,
            depth_cue: self.depth_cue,
            background: self.background,
            cull_back_faces: self.cull_back_faces,
            interpolation: Interpolation::Perspective,
        }
    }

    /// The same scene with the surface replaced by [`tessellate()`]`(surface,
    /// target_triangles)` (world-space vertices, identity transform) shaded with `shading`,
    /// for the mesh backends.
    pub fn mesh_scene(&self, shading: ShadingModel, target_triangles: usize) -> Scene {
        let mut scene = self.lighting_scene();
        scene.instances.push(MeshInstance {
            mesh: tessellate(&self.surface, target_triangles),
            object_to_world: Mat4::IDENTITY,
            shading,
        });
        scene
    }
}

/// The ray of the centre of pixel `(px, py)`: the unit direction from the eye (in
/// camera-relative world space) and `dot(direction, forward)` (view depth per unit of
/// ray length).
fn pixel_ray(view: &View, clip_to_world_rel: &glam::DMat4, px: u32, py: u32) -> (DVec3, f64) {
    let ndc = pixel_ndc(px, py, view.width, view.height);
    let p = *clip_to_world_rel * DVec4::new(ndc.x, ndc.y, 0.5, 1.0);
    let dir = (p.truncate() / p.w).normalize_or_zero();
    (dir, dir.dot(view.forward_world))
}

/// What the per-pixel stage produces.
type Pixel = crate::frame::PixelSample;

/// Ray-casts `scene` at the options' size (see the module docs for the conventions).
///
/// `rgba8` is always filled; `linear_rgb` (clamped, before quantization) when asked;
/// `visibility` when asked, `0` where the surface is hit and [`NO_TRIANGLE`] elsewhere;
/// `coverage` when asked, the number of front- and back-facing crossings of the ray with
/// the surface within `[near, far]` (back-facing ones not counted when culling).
///
/// Errors: a width or height of 0, an invalid surface, camera, light or material.
pub fn render(scene: &AnalyticScene, options: &RenderOptions) -> Result<Frame> {
    let (width, height) = (options.width, options.height);
    options.check_size(u32::MAX)?;
    if options.region.is_some() {
        return Err(crate::Error::invalid(
            "the analytic ray caster renders whole images only (no region)",
        ));
    }
    scene.surface.validate()?;
    let lighting = scene.lighting_scene();
    crate::scene::validate(&lighting)?;

    let view = View::new(&scene.camera, width, height);
    let clip_to_world_rel = view.world_rel_to_clip.inverse();
    let (near, far) = (f64::from(scene.camera.near), f64::from(scene.camera.far));
    let background = shading::background_sample(scene.background);

    let shade_pixel = |px: u32, py: u32| -> Pixel {
        let (dir, depth_per_t) = pixel_ray(&view, &clip_to_world_rel, px, py);
        if depth_per_t <= 0.0 {
            return background;
        }
        let range = (near / depth_per_t, far / depth_per_t);
        let mut hits = ray_hits(&scene.surface, view.eye_world, dir, range);
        if scene.cull_back_faces {
            hits.retain(|h| h.front_facing);
        }
        let counts = [
            hits.iter().filter(|h| h.front_facing).count() as u32,
            hits.iter().filter(|h| !h.front_facing).count() as u32,
        ];
        let Some(hit) = hits.first() else {
            return Pixel {
                hits: counts,
                ..background
            };
        };
        let p = hit.t * dir;
        let i = shade_point(&lighting, &scene.material, p, hit.normal);
        let i = shading::apply_depth_cue(scene.depth_cue.as_ref(), i, p.dot(view.forward_world));
        let c = shading::final_colour(i);
        Pixel {
            colour: c.as_vec3().to_array(),
            rgb8: c.to_array().map(shading::quantize),
            id: 0,
            hits: counts,
            depth_view: p.dot(view.forward_world) as f32,
            normal_world: hit.normal.as_vec3().to_array(),
        }
    };

    let mut pixels = vec![Pixel::default(); width as usize * height as usize];
    pixels
        .par_chunks_mut(width as usize)
        .enumerate()
        .for_each(|(py, row)| {
            for (px, pixel) in row.iter_mut().enumerate() {
                *pixel = shade_pixel(px as u32, py as u32);
            }
        });

    Ok(Frame::from_samples(width, height, &pixels, options))
}

#[cfg(test)]
mod tests;
