//! Plain data types of a scene: what the loaders produce and every backend consumes.
//!
//! Spaces: `object` (mesh file coordinates), `world` (after the instance transform),
//! `view` (camera at the origin looking down -Z), `clip` (after the projection).

use glam::{Mat4, Vec2, Vec3};

pub use super::texture::{Checker, MaterialMaps, Texture};

/// Which shading model a mesh instance uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadingModel {
    /// One colour per triangle, lit at the centroid with the face normal.
    Flat,
    /// Lighting at the vertices (averaged vertex normals), colours interpolated.
    Gouraud,
    /// Normals and world positions interpolated, lighting per pixel.
    Phong,
}

impl ShadingModel {
    /// Index used in GPU records and specialization constants.
    pub fn index(self) -> u32 {
        match self {
            ShadingModel::Flat => 0,
            ShadingModel::Gouraud => 1,
            ShadingModel::Phong => 2,
        }
    }
}

/// How attributes are interpolated across a triangle in screen space.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// Perspective-correct (the default; what a conformant rasterizer does).
    #[default]
    Perspective,
    /// Affine in screen space (shows perspective distortion).
    Affine,
}

/// The reflectance of a surface, in the terms of the illumination model.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// `k_a O_d` per channel (MTL `Ka`).
    pub ambient: Vec3,
    /// `k_d O_d` per channel (MTL `Kd`).
    pub diffuse: Vec3,
    /// `k_s O_s` per channel: the highlight colour (MTL `Ks`).
    pub specular: Vec3,
    /// Phong exponent `n` (MTL `Ns`).
    pub shininess: f32,
    /// Textures or a checker that scale `k_a O_d` / `k_d O_d` over the surface
    /// (docs/RULES.md §7a); empty for a uniform material.
    pub maps: MaterialMaps,
}

impl Material {
    /// The material used when a mesh names none or its MTL cannot be read.
    pub fn default_named(name: &str) -> Self {
        Material {
            name: name.to_string(),
            ambient: Vec3::splat(0.8),
            diffuse: Vec3::splat(0.8),
            specular: Vec3::splat(0.3),
            shininess: 32.0,
            maps: MaterialMaps::default(),
        }
    }
}

/// A triangle mesh with a single material, in object space.
///
/// Invariants (upheld by the loaders, checked by [`crate::scene::validate`]):
/// `normals.len() == positions.len()`, normals are unit length, every index is
/// `< positions.len()`, all coordinates are finite; vertex colours, when present, are one
/// per position, finite and non-negative.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub name: String,
    pub positions_object: Vec<Vec3>,
    pub normals_object: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// Index into [`Scene::materials`].
    pub material: u32,
    /// Per-vertex colours (aligned with `positions_object`), when the mesh has them: a
    /// vertex colour `c` scales the material's `k_a O_d` and `k_d O_d` channel-wise at that
    /// vertex (docs/RULES.md §7); `k_s O_s` is not changed.
    pub colors_object: Option<Vec<Vec3>>,
    /// Texture coordinates `(u, v)` (aligned with `positions_object`, `v` up), when the
    /// mesh has them; textures and a UV checker need them (docs/RULES.md §7a).
    pub uvs_object: Option<Vec<Vec2>>,
}

/// A mesh placed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshInstance {
    pub mesh: Mesh,
    /// Object space → world space.
    pub object_to_world: Mat4,
    pub shading: ShadingModel,
}

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// A point light at a world-space position; attenuated with distance.
    Point { position_world: Vec3 },
    /// A light infinitely far away; `direction_world` is the direction the light
    /// travels (from the light towards the scene). Never attenuated (`f_att = 1`).
    Directional { direction_world: Vec3 },
}

/// One light source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    /// `I_p` per channel; may exceed 1.
    pub intensity: Vec3,
    /// `(c1, c2, c3)` of `f_att = min(1, 1/(c1 + c2 d + c3 d²))`; `(1, 0, 0)` is no attenuation.
    pub attenuation: [f32; 3],
}

impl Light {
    /// True when this light's attenuation differs from 1 anywhere.
    pub fn is_attenuated(&self) -> bool {
        matches!(self.kind, LightKind::Point { .. }) && self.attenuation != [1.0, 0.0, 0.0]
    }
}

/// A pinhole camera, or an orthographic one when `ortho_height` is set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye_world: Vec3,
    pub target_world: Vec3,
    pub up_world: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_degrees: f32,
    /// View-space distance of the near plane (> 0).
    pub near: f32,
    /// View-space distance of the far plane (> near).
    pub far: f32,
    /// Orthographic projection (docs/RULES.md §1): the world-space height of the view
    /// volume (> 0; its width is `height · W/H`); `None` for the perspective of
    /// `fov_y_degrees`, which is then unused.
    pub ortho_height: Option<f32>,
}

/// Atmospheric depth cue: `I' = s_o I + (1 - s_o) I_dc`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthCue {
    /// View-space distance of the front plane `d_f`.
    pub front: f32,
    /// View-space distance of the back plane `d_b` (> front).
    pub back: f32,
    /// `s_f`: the scale at or before the front plane.
    pub scale_front: f32,
    /// `s_b`: the scale at or past the back plane.
    pub scale_back: f32,
    /// `I_dc`.
    pub color: Vec3,
}

impl DepthCue {
    /// `s_o` for a view-space distance (distance along the viewing direction).
    pub fn scale_at(&self, view_distance: f32) -> f32 {
        if view_distance <= self.front {
            self.scale_front
        } else if view_distance >= self.back {
            self.scale_back
        } else {
            let t = (view_distance - self.front) / (self.back - self.front);
            self.scale_front + (self.scale_back - self.scale_front) * t
        }
    }
}

/// Everything needed to render one image, except the image size.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub instances: Vec<MeshInstance>,
    pub materials: Vec<Material>,
    pub lights: Vec<Light>,
    /// `I_a` per channel.
    pub ambient: Vec3,
    pub camera: Camera,
    pub depth_cue: Option<DepthCue>,
    /// Colour of pixels no triangle covers.
    pub background: Vec3,
    /// Cull triangles whose screen-space winding is clockwise (counter-clockwise is front).
    pub cull_back_faces: bool,
    pub interpolation: Interpolation,
}

impl Scene {
    /// Total number of triangles over all instances.
    pub fn triangle_count(&self) -> usize {
        self.instances.iter().map(|i| i.mesh.triangles.len()).sum()
    }
}
