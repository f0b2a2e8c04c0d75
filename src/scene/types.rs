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
    /// The file's faces with more than three corners, when it has any (`None`: every
    /// triangle is a face of its own). `triangles` is always their fan triangulation.
    pub polygons: Option<Polygons>,
}

/// How the attributes of a polygon with more than three corners are interpolated.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize,
)]
#[serde(rename_all = "lowercase")]
pub enum PolygonMode {
    /// Barycentrically over each triangle of its fan (today's behaviour, the default).
    #[default]
    Triangles,
    /// Along the two polygon edges the pixel's scan line crosses, then along the scan
    /// line between them (docs/RULES.md §8).
    Scanline,
}

/// The faces of a mesh as its file gives them, kept beside the triangle list.
///
/// Polygon `p` has the vertex indices `corners[offsets[p] as usize..offsets[p + 1] as usize]`
/// (at least three); `offsets` has one entry more than there are polygons and starts at 0.
/// Triangle `t` of [`Mesh::triangles`] is part of polygon `triangle_polygon[t]` (the fan
/// `(c0, c_k, c_k+1)` of its corners, or the polygon itself when it has three).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Polygons {
    pub offsets: Vec<u32>,
    pub corners: Vec<u32>,
    pub triangle_polygon: Vec<u32>,
    pub mode: PolygonMode,
}

impl Polygons {
    /// Number of polygons.
    pub fn count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// The vertex indices of polygon `p`.
    pub fn corners_of(&self, p: usize) -> &[u32] {
        &self.corners[self.offsets[p] as usize..self.offsets[p + 1] as usize]
    }

    /// The polygon of triangle `t` when it has more than three corners.
    pub fn polygon_of_triangle(&self, t: usize) -> Option<usize> {
        let p = *self.triangle_polygon.get(t)? as usize;
        (self.offsets[p + 1] - self.offsets[p] > 3).then_some(p)
    }
}

/// Collects a mesh's faces while a loader reads them: fans every face into the triangle
/// list and remembers the faces with more than three corners.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolygonRecorder {
    polygons: Polygons,
    any_polygon: bool,
}

impl PolygonRecorder {
    /// Appends face `corners` (at least three) and its fan triangles `(c0, c_k, c_k+1)`.
    pub fn push(&mut self, corners: &[u32], triangles: &mut Vec<[u32; 3]>) {
        if corners.len() < 3 {
            return;
        }
        let p = &mut self.polygons;
        if p.offsets.is_empty() {
            p.offsets.push(0);
        }
        let index = (p.offsets.len() - 1) as u32;
        p.corners.extend_from_slice(corners);
        p.offsets.push(p.corners.len() as u32);
        for k in 1..corners.len() - 1 {
            triangles.push([corners[0], corners[k], corners[k + 1]]);
            p.triangle_polygon.push(index);
        }
        self.any_polygon |= corners.len() > 3;
    }

    /// The polygons, or `None` when every face was a triangle (then the mesh is exactly
    /// what a triangle list describes).
    pub fn finish(self) -> Option<Polygons> {
        self.any_polygon.then_some(self.polygons)
    }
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
