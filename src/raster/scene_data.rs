//! Turns a [`Scene`] into the arrays the kernels read, and decides which model terms the
//! scene needs (the specialization constants).

use super::constants::*;
use super::kernels::SpecValues;
use super::layout::{GpuFrameParams, GpuInstance, GpuLight, GpuMaterial, GpuVertexIn};
use crate::error::{Error, Result};
use crate::frame::RenderOptions;
use crate::scene::{Interpolation, LightKind, Scene};
use glam::{DMat4, DVec3, Mat4};

/// Which terms and modes a scene uses: everything else is compiled out of the kernels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SceneFeatures {
    /// Bit `ShadingModel::index()` set for each model present.
    pub shading_mask: u32,
    pub num_lights: u32,
    pub attenuation: bool,
    pub specular: bool,
    pub depth_cue: bool,
    pub affine: bool,
    pub count_coverage: bool,
    pub keep_linear: bool,
    pub cull_back: bool,
    /// The scene has exactly one material.
    pub one_material: bool,
    /// Some mesh has per-vertex colours ([`SceneData::vertex_colors`] holds them).
    pub vertex_colors: bool,
    /// Shade writes the view depth and shading normal of every covered pixel.
    pub keep_geometry: bool,
    /// The frame is a window of a larger image (setup and shade add its origin).
    pub windowed: bool,
}

impl SceneFeatures {
    /// The specialization constants of a frame with these features, by name.
    pub fn spec_values(&self) -> SpecValues {
        SpecValues::default()
            .with(SPEC_SHADING_MASK, self.shading_mask)
            .with(SPEC_NUM_LIGHTS, self.num_lights)
            .with(SPEC_HAS_ATTENUATION, u32::from(self.attenuation))
            .with(SPEC_HAS_SPECULAR, u32::from(self.specular))
            .with(SPEC_HAS_DEPTH_CUE, u32::from(self.depth_cue))
            .with(SPEC_AFFINE, u32::from(self.affine))
            .with(SPEC_COUNT_COVERAGE, u32::from(self.count_coverage))
            .with(SPEC_KEEP_LINEAR, u32::from(self.keep_linear))
            .with(SPEC_CULL_BACK, u32::from(self.cull_back))
            .with(SPEC_ONE_MATERIAL, u32::from(self.one_material))
            .with(SPEC_VERTEX_COLORS, u32::from(self.vertex_colors))
            .with(SPEC_KEEP_GEOMETRY, u32::from(self.keep_geometry))
            .with(SPEC_WINDOWED, u32::from(self.windowed))
    }
}

/// Host copies of every input buffer of a frame.
pub struct SceneData {
    pub params: GpuFrameParams,
    pub vertices: Vec<GpuVertexIn>,
    pub instances: Vec<GpuInstance>,
    pub materials: Vec<GpuMaterial>,
    pub lights: Vec<GpuLight>,
    /// Three global vertex indices per triangle, instances in scene order.
    pub indices: Vec<u32>,
    /// One colour (rgb, 1) per vertex of `vertices` when some mesh has vertex colours
    /// (white for the vertices of meshes without), otherwise empty.
    pub vertex_colors: Vec<[f32; 4]>,
    pub features: SceneFeatures,
}

fn mat4_cols(m: Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

fn vec4(v: glam::Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

fn count_u32(n: usize, what: &str) -> Result<u32> {
    u32::try_from(n).map_err(|_| {
        Error::invalid(format!(
            "the scene has too many {what} ({n}; at most {})",
            u32::MAX
        ))
    })
}

impl SceneData {
    /// The arrays of `scene` for an image of `options`' size, specialised for the extra
    /// outputs `options` asks for. Errors when a mesh names a material the scene lacks
    /// (the kernels index the material buffer with it).
    pub fn new(scene: &Scene, options: &RenderOptions) -> Result<Self> {
        // The camera sees the whole image; the frame is its window (all of it by default).
        let window = options.frame_region();
        let (width, height) = (window.width, window.height);
        let aspect = options.width as f32 / options.height as f32;
        if let Some(bad) = scene
            .instances
            .iter()
            .find(|i| i.mesh.material as usize >= scene.materials.len())
        {
            return Err(Error::invalid(format!(
                "mesh '{}' uses material {} but the scene has {} materials",
                bad.mesh.name,
                bad.mesh.material,
                scene.materials.len()
            )));
        }
        for inst in &scene.instances {
            let mesh = &inst.mesh;
            let colours = mesh.colors_object.as_ref().map_or(0, Vec::len);
            if mesh.normals_object.len() != mesh.positions_object.len()
                || (mesh.colors_object.is_some() && colours != mesh.positions_object.len())
            {
                return Err(Error::invalid(format!(
                    "mesh '{}': {} positions, {} normals, {colours} vertex colours \
                     (normals and colours must be one per position)",
                    mesh.name,
                    mesh.positions_object.len(),
                    mesh.normals_object.len(),
                )));
            }
        }
        let has_vertex_colors = scene
            .instances
            .iter()
            .any(|i| i.mesh.colors_object.is_some());
        let mut vertex_colors = Vec::new();
        let camera = &scene.camera;
        let eye = camera.eye_world.as_dvec3();
        let translate_to_eye = DMat4::from_translation(-eye);

        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut instances = Vec::with_capacity(scene.instances.len());
        let mut shading_mask = 0u32;
        for (instance_index, inst) in scene.instances.iter().enumerate() {
            // Camera-relative in f64 first, so meshes far from the origin keep their precision.
            let object_to_world_rel =
                (translate_to_eye * inst.object_to_world.as_dmat4()).as_mat4();
            let normal_to_world = Mat4::from_mat3(
                glam::Mat3::from_mat4(inst.object_to_world)
                    .inverse()
                    .transpose(),
            );
            instances.push(GpuInstance {
                object_to_world_rel: mat4_cols(object_to_world_rel),
                normal_to_world: mat4_cols(normal_to_world),
                info: [inst.shading.index(), 0, 0, 0],
            });
            shading_mask |= 1 << inst.shading.index();
            let base = count_u32(vertices.len(), "vertices")?;
            let instance_id = count_u32(instance_index, "instances")?;
            let mesh = &inst.mesh;
            vertices.extend(mesh.positions_object.iter().zip(&mesh.normals_object).map(
                |(p, n)| GpuVertexIn {
                    position_object: p.to_array(),
                    instance: instance_id,
                    normal_object: n.to_array(),
                    material: mesh.material,
                },
            ));
            if has_vertex_colors {
                match &mesh.colors_object {
                    Some(c) => vertex_colors.extend(c.iter().map(|&c| vec4(c, 1.0))),
                    None => vertex_colors
                        .extend(std::iter::repeat_n([1.0; 4], mesh.positions_object.len())),
                }
            }
            for tri in &mesh.triangles {
                for &i in tri {
                    indices.push(base + i);
                }
            }
        }
        let num_vertices = count_u32(vertices.len(), "vertices")?;
        let num_triangles = count_u32(indices.len() / 3, "triangles")?;

        let materials: Vec<GpuMaterial> = scene
            .materials
            .iter()
            .map(|m| GpuMaterial {
                ambient: vec4(m.ambient, 0.0),
                diffuse: vec4(m.diffuse, 0.0),
                specular: vec4(m.specular, m.shininess),
            })
            .collect();
        let lights: Vec<GpuLight> = scene
            .lights
            .iter()
            .map(|l| {
                let position = match l.kind {
                    LightKind::Point { position_world } => {
                        let rel = (position_world.as_dvec3() - eye).as_vec3();
                        vec4(rel, 1.0)
                    }
                    LightKind::Directional { direction_world } => {
                        let towards_light = (-direction_world.as_dvec3())
                            .normalize_or(DVec3::Z)
                            .as_vec3();
                        vec4(towards_light, 0.0)
                    }
                };
                GpuLight {
                    position,
                    intensity: vec4(l.intensity, 0.0),
                    attenuation: [l.attenuation[0], l.attenuation[1], l.attenuation[2], 0.0],
                }
            })
            .collect();

        let features = SceneFeatures {
            shading_mask,
            num_lights: count_u32(lights.len(), "lights")?,
            attenuation: scene.lights.iter().any(|l| l.is_attenuated()),
            specular: scene
                .materials
                .iter()
                .any(|m| m.specular != glam::Vec3::ZERO),
            depth_cue: scene.depth_cue.is_some(),
            affine: scene.interpolation == Interpolation::Affine,
            count_coverage: options.count_coverage,
            keep_linear: options.keep_linear,
            cull_back: scene.cull_back_faces,
            one_material: scene.materials.len() == 1,
            vertex_colors: has_vertex_colors,
            keep_geometry: options.keep_geometry,
            windowed: options.region.is_some(),
        };

        // The pixel ray, consistent with Camera::view_to_clip (y points down the image).
        let forward = camera.forward_world();
        let right = forward.cross(camera.up_world).normalize_or_zero();
        let up = right.cross(forward);
        let tan_half = (camera.fov_y_degrees.to_radians() * 0.5).tan();
        let ray_right = right * (tan_half * aspect);
        let ray_down = -up * tan_half;
        let cue = scene.depth_cue;
        let params = GpuFrameParams {
            world_rel_to_clip: mat4_cols(camera.world_rel_to_clip(aspect)),
            forward_world: vec4(camera.forward_world(), 0.0),
            ambient: vec4(scene.ambient, 0.0),
            background: vec4(scene.background, 1.0),
            depth_cue_planes: cue
                .map(|c| [c.front, c.back, c.scale_front, c.scale_back])
                .unwrap_or([0.0; 4]),
            depth_cue_color: cue.map(|c| vec4(c.color, 0.0)).unwrap_or([0.0; 4]),
            width,
            height,
            tiles_x: width.div_ceil(TILE_SIZE),
            tiles_y: height.div_ceil(TILE_SIZE),
            num_vertices,
            num_triangles,
            piece_capacity: 0,
            list_capacity: 0,
            triangle_base: 0,
            shade_begin: 0,
            shade_end: num_triangles,
            frame_flags: FRAME_WRITE_BACKGROUND,
            ray_right: vec4(ray_right, 0.0),
            ray_down: vec4(ray_down, 0.0),
            clip_range: [camera.near, camera.far, 0.0, 0.0],
            image_window: [window.x, window.y, options.width, options.height],
        };
        Ok(SceneData {
            params,
            vertices,
            instances,
            materials,
            lights,
            indices,
            vertex_colors,
            features,
        })
    }
}
