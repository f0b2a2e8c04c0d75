//! Turns a [`Scene`] into the arrays the kernels read, and decides which model terms the
//! scene needs (the specialization constants).

use super::constants::*;
use super::depth_window::depth_window;
use super::hidden_back_faces::{back_faces_hidden, solid_of, Solid};
use super::kernels::SpecValues;
use super::layout::{GpuFrameParams, GpuInstance, GpuLight, GpuMaterial, GpuVertexIn};
use crate::error::{Error, Result};
use crate::frame::RenderOptions;
use crate::scene::{
    Camera, Interpolation, LightKind, MeshInstance, PolygonMode, Scene, ShadingModel, Texture,
};
use glam::{DMat4, DVec3, Mat4};
use std::collections::HashMap;
use std::sync::Arc;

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
    /// Some flat mesh has polygons of more than three corners ([`SceneData::polygons`]).
    pub polygon_flat: bool,
    /// Some Gouraud or Phong mesh in scanline mode has such polygons.
    pub scanline: bool,
    /// Some mesh with texture coordinates has a material with a texture.
    pub textured: bool,
    /// Some mesh has a checker material.
    pub checker: bool,
    /// The camera is orthographic.
    pub orthographic: bool,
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
            .with(SPEC_POLYGON_FLAT, u32::from(self.polygon_flat))
            .with(SPEC_SCANLINE, u32::from(self.scanline))
            .with(SPEC_TEXTURED, u32::from(self.textured))
            .with(SPEC_CHECKER, u32::from(self.checker))
            .with(SPEC_ORTHOGRAPHIC, u32::from(self.orthographic))
            .with(SPEC_KEEP_GEOMETRY, u32::from(self.keep_geometry))
            .with(SPEC_WINDOWED, u32::from(self.windowed))
    }

    /// True when the kernels read [`SceneData::polygons`].
    pub fn polygons(&self) -> bool {
        self.polygon_flat || self.scanline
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
    /// The `TEXEL_POLYGONS` words (see `constants.rs`) with global vertex indices when
    /// [`SceneFeatures::polygons`], otherwise empty.
    pub polygons: Vec<u32>,
    /// One `(u, v)` per vertex of `vertices` when some textured or checker material is on
    /// a mesh with texture coordinates (zero for the vertices of meshes without), else empty.
    pub uvs: Vec<[f32; 2]>,
    /// The colour-map table and texels of `BINDING_SURFACES` ([`surface_words`]) when the
    /// scene is textured or has a checker, otherwise empty (camera-dependent: a checker's
    /// world offsets are relative to the eye).
    pub surfaces: Vec<u32>,
    /// Bytes of the texture texels in `surfaces` (for `--stats`).
    pub texture_bytes: u64,
    /// The instances read their mesh's UVs (`GpuInstance::info[1]`): some textured or
    /// checker material is on a mesh with texture coordinates.
    needs_uvs: bool,
    pub features: SceneFeatures,
    /// Identifies `vertices`, `indices` and `vertex_colors`: unique to each
    /// [`SceneData::new`] and kept by [`SceneData::set_camera`], so buffers that hold the
    /// geometry of one id need not be written again for another view of it.
    geometry_id: u64,
    /// The scene's world-space bounding box (for the depth window of each view).
    world_bounds: Option<(glam::Vec3, glam::Vec3)>,
    /// The solid each instance's mesh bounds, if it closes one (hidden_back_faces.rs); empty
    /// where the hidden back faces are not culled in any view (the options turn it off or
    /// count coverage, or the scene culls its back faces anyway).
    solids: Vec<Option<Solid>>,
    /// The view culls the back faces although the scene does not ask to: none can be seen
    /// ([`RenderOptions::cull_hidden_back_faces`]).
    pub hidden_back_faces_culled: bool,
}

/// The source of [`SceneData`] geometry ids.
static NEXT_GEOMETRY_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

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
        crate::scene::validate::check_supported(scene)?;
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
            let uvs = mesh.uvs_object.as_ref().map_or(0, Vec::len);
            let positions = mesh.positions_object.len();
            if mesh.normals_object.len() != positions
                || (mesh.colors_object.is_some() && colours != positions)
                || (mesh.uvs_object.is_some() && uvs != positions)
            {
                return Err(Error::invalid(format!(
                    "mesh '{}': {positions} positions, {} normals, {colours} vertex colours, \
                     {uvs} texture coordinates (normals, colours and texture coordinates \
                     must be one per position)",
                    mesh.name,
                    mesh.normals_object.len(),
                )));
            }
        }
        let has_vertex_colors = scene
            .instances
            .iter()
            .any(|i| i.mesh.colors_object.is_some());
        let mut vertex_colors = Vec::new();
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut shading_mask = 0u32;
        let mut polygons = PolygonWords::new(scene);
        let maps_of = |i: &MeshInstance| &scene.materials[i.mesh.material as usize].maps;
        let textured = scene
            .instances
            .iter()
            .any(|i| i.mesh.uvs_object.is_some() && maps_of(i).has_texture());
        let checker = scene.instances.iter().any(|i| maps_of(i).checker.is_some());
        let needs_uvs = scene
            .instances
            .iter()
            .any(|i| i.mesh.uvs_object.is_some() && !maps_of(i).is_empty());
        let mut uvs = Vec::new();
        for (instance_index, inst) in scene.instances.iter().enumerate() {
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
            if needs_uvs {
                match &mesh.uvs_object {
                    Some(t) => uvs.extend(t.iter().map(|t| t.to_array())),
                    None => uvs.extend(std::iter::repeat_n([0.0; 2], mesh.positions_object.len())),
                }
            }
            polygons.add_instance(inst, base);
        }
        let (polygon_flat, scanline) = (polygons.flat, polygons.scanline);
        let polygons = polygons.finish();
        count_u32(vertices.len(), "vertices")?;
        count_u32(indices.len() / 3, "triangles")?;

        let materials: Vec<GpuMaterial> = scene
            .materials
            .iter()
            .map(|m| GpuMaterial {
                ambient: vec4(m.ambient, 0.0),
                diffuse: vec4(m.diffuse, 0.0),
                specular: vec4(m.specular, m.shininess),
            })
            .collect();
        let features = SceneFeatures {
            shading_mask,
            num_lights: count_u32(scene.lights.len(), "lights")?,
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
            polygon_flat,
            scanline,
            textured,
            checker,
            orthographic: scene.camera.ortho_height.is_some(),
            keep_geometry: options.keep_geometry,
            windowed: options.region.is_some(),
        };

        // Only a checker's world offsets depend on the eye (set_camera rebuilds the table
        // then); textures alone are placed once for every view.
        let (surfaces, texture_bytes) = if textured && !checker {
            surface_words(scene, DVec3::ZERO)?
        } else {
            (Vec::new(), 0)
        };
        let mut data = SceneData {
            params: bytemuck::Zeroable::zeroed(),
            vertices,
            instances: Vec::new(),
            materials,
            lights: Vec::new(),
            indices,
            vertex_colors,
            polygons,
            uvs,
            surfaces,
            texture_bytes,
            needs_uvs,
            features,
            geometry_id: NEXT_GEOMETRY_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            world_bounds: crate::scene::world_bounds(&scene.instances),
            solids: if options.cull_hidden_back_faces
                && !options.count_coverage
                && !scene.cull_back_faces
            {
                scene.instances.iter().map(|i| solid_of(&i.mesh)).collect()
            } else {
                Vec::new()
            },
            hidden_back_faces_culled: false,
        };
        data.set_camera(scene, &scene.camera, options)?;
        Ok(data)
    }

    /// Replaces the view of this data with `camera` looking at `scene`, keeping the
    /// geometry (and its id): the instance transforms, the lights and the frame
    /// parameters are camera-relative, the vertices and indices are not. `scene` must be
    /// the scene this data was made from, with any camera.
    pub fn set_camera(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &RenderOptions,
    ) -> Result<()> {
        let eye = camera.eye_world.as_dvec3();
        self.instances = camera_relative_instances(scene, eye, self.needs_uvs);
        self.lights = camera_relative_lights(scene, eye);
        // Both counts were checked against u32 by `new`.
        let vertices = self.vertices.len() as u32;
        let triangles = (self.indices.len() / 3) as u32;
        self.params = frame_params(scene, camera, options, vertices, triangles);
        let [window_low, window_scale] = depth_window(self.world_bounds, camera);
        self.params.clip_range[2] = window_low;
        self.params.clip_range[3] = window_scale;
        self.features.orthographic = camera.ortho_height.is_some();
        self.hidden_back_faces_culled =
            !self.solids.is_empty() && back_faces_hidden(&scene.instances, &self.solids, camera);
        self.features.cull_back = scene.cull_back_faces || self.hidden_back_faces_culled;
        if self.features.checker {
            (self.surfaces, self.texture_bytes) = surface_words(scene, eye)?;
        }
        Ok(())
    }

    /// The id of this data's geometry (see the field's documentation).
    pub fn geometry_id(&self) -> u64 {
        self.geometry_id
    }
}

/// The instances' transforms relative to the eye at `eye` (f64 first, so meshes far from
/// the origin keep their precision).
/// `needs_uvs`: a mesh with texture coordinates reads them (`info[1]`).
fn camera_relative_instances(scene: &Scene, eye: DVec3, needs_uvs: bool) -> Vec<GpuInstance> {
    let translate_to_eye = DMat4::from_translation(-eye);
    scene
        .instances
        .iter()
        .map(|inst| {
            let object_to_world_rel =
                (translate_to_eye * inst.object_to_world.as_dmat4()).as_mat4();
            let normal_to_world = Mat4::from_mat3(
                glam::Mat3::from_mat4(inst.object_to_world)
                    .inverse()
                    .transpose(),
            );
            GpuInstance {
                object_to_world_rel: mat4_cols(object_to_world_rel),
                normal_to_world: mat4_cols(normal_to_world),
                info: [
                    inst.shading.index(),
                    u32::from(needs_uvs && inst.mesh.uvs_object.is_some()),
                    0,
                    0,
                ],
            }
        })
        .collect()
}

/// The lights, point positions relative to the eye at `eye`.
fn camera_relative_lights(scene: &Scene, eye: DVec3) -> Vec<GpuLight> {
    scene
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
        .collect()
}

/// The frame parameters of `camera` looking at `scene` for an image of `options`' size.
fn frame_params(
    scene: &Scene,
    camera: &Camera,
    options: &RenderOptions,
    num_vertices: u32,
    num_triangles: u32,
) -> GpuFrameParams {
    // The camera sees the whole image; the frame is its window (all of it by default).
    let window = options.frame_region();
    let (width, height) = (window.width, window.height);
    let aspect = options.width as f32 / options.height as f32;
    // The pixel ray, consistent with Camera::view_to_clip (y points down the image).
    let forward = camera.forward_world();
    let right = forward.cross(camera.up_world).normalize_or_zero();
    let up = right.cross(forward);
    // Perspective: the ray's offsets at view depth 1. Orthographic: the point's offsets
    // from the view axis at NDC x = 1 and y = 1 (the same at every depth).
    let half_h = match camera.ortho_height {
        Some(h) => 0.5 * h,
        None => (camera.fov_y_degrees.to_radians() * 0.5).tan(),
    };
    let ray_right = right * (half_h * aspect);
    let ray_down = -up * half_h;
    let cue = scene.depth_cue;
    GpuFrameParams {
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
        // z, w: the depth window (set_camera).
        clip_range: [camera.near, camera.far, 0.0, 0.0],
        image_window: [window.x, window.y, options.width, options.height],
    }
}

/// Builds the `TEXEL_POLYGONS` words: a (start, count) pair per triangle, then the corner
/// lists of the polygons (more than three corners) that flat shading or the scanline mode
/// uses, each once, starts counted from the end of the pairs.
struct PolygonWords {
    /// Whether any mesh needs polygons at all (otherwise nothing is collected).
    wanted: bool,
    pairs: Vec<u32>,
    corners: Vec<u32>,
    flat: bool,
    scanline: bool,
}

impl PolygonWords {
    fn new(scene: &Scene) -> Self {
        PolygonWords {
            wanted: scene
                .instances
                .iter()
                .any(|i| Self::uses_polygons(i).is_some()),
            pairs: Vec::new(),
            corners: Vec::new(),
            flat: false,
            scanline: false,
        }
    }

    /// Whether the kernels interpolate `inst`'s polygons themselves: `Some(true)` for flat
    /// shading, `Some(false)` for the scanline mode.
    fn uses_polygons(inst: &MeshInstance) -> Option<bool> {
        let polygons = inst.mesh.polygons.as_ref()?;
        match (inst.shading, polygons.mode) {
            (ShadingModel::Flat, _) => Some(true),
            (_, PolygonMode::Scanline) => Some(false),
            (_, PolygonMode::Triangles) => None,
        }
    }

    fn add_instance(&mut self, inst: &MeshInstance, vertex_base: u32) {
        if !self.wanted {
            return;
        }
        let mesh = &inst.mesh;
        let (Some(flat), Some(polygons)) = (Self::uses_polygons(inst), &mesh.polygons) else {
            self.pairs
                .extend(std::iter::repeat_n(0, 2 * mesh.triangles.len()));
            return;
        };
        let mut start_of: HashMap<usize, u32> = HashMap::new();
        for t in 0..mesh.triangles.len() {
            match polygons.polygon_of_triangle(t) {
                Some(p) => {
                    let corners = polygons.corners_of(p);
                    let start = *start_of.entry(p).or_insert_with(|| {
                        let start = self.corners.len() as u32;
                        self.corners
                            .extend(corners.iter().map(|&v| vertex_base + v));
                        start
                    });
                    self.pairs.extend([start, corners.len() as u32]);
                    self.flat |= flat;
                    self.scanline |= !flat;
                }
                None => self.pairs.extend([0, 0]),
            }
        }
    }

    fn finish(mut self) -> Vec<u32> {
        if !(self.flat || self.scanline) {
            return Vec::new();
        }
        self.pairs.append(&mut self.corners);
        self.pairs
    }
}

/// The contents of `BINDING_SURFACES`: per material `SURFACE_TEXELS_PER_MATERIAL` `uvec4`s
/// (see `constants.rs`), then every distinct texture's texels (`r | g << 8 | b << 16 |
/// a << 24`, rows from the top), padded to whole `uvec4`s; and the texels' bytes. A
/// checker's world offsets are the eye's x and z reduced modulo twice the square size, so
/// camera-relative positions keep the world's parity.
fn surface_words(scene: &Scene, eye: DVec3) -> Result<(Vec<u32>, u64)> {
    let per_material = (SURFACE_TEXELS_PER_MATERIAL * 4) as usize;
    let mut words = vec![0u32; scene.materials.len() * per_material];
    let mut placed: Vec<(*const Texture, u32)> = Vec::new();
    let mut texture_bytes = 0u64;
    let mut place = |words: &mut Vec<u32>, t: &Arc<Texture>| -> Result<[u32; 4]> {
        let key = Arc::as_ptr(t);
        let offset = match placed.iter().find(|(p, _)| *p == key) {
            Some(&(_, offset)) => offset,
            None => {
                let offset = count_u32(words.len(), "texture texels")?;
                words.extend(t.texels.iter().map(|&c| u32::from_le_bytes(c)));
                texture_bytes += t.bytes();
                placed.push((key, offset));
                offset
            }
        };
        Ok([offset, t.width, t.height, 1])
    };
    for (m, material) in scene.materials.iter().enumerate() {
        let base = m * per_material;
        let maps = &material.maps;
        let mut entry = [0u32; 20];
        if let Some(c) = &maps.checker {
            let period = 2.0 * f64::from(c.size);
            let offset = |x: f64| (x.rem_euclid(period) as f32).to_bits();
            entry[8..12].copy_from_slice(&[1, c.size.to_bits(), offset(eye.x), offset(eye.z)]);
            for (k, colour) in c.colors.iter().enumerate() {
                let at = 12 + 4 * k;
                entry[at..at + 3].copy_from_slice(&colour.to_array().map(f32::to_bits));
            }
        } else {
            if let Some(t) = &maps.diffuse {
                entry[0..4].copy_from_slice(&place(&mut words, t)?);
            }
            if let Some(t) = &maps.ambient {
                entry[4..8].copy_from_slice(&place(&mut words, t)?);
            }
        }
        words[base..base + per_material].copy_from_slice(&entry);
    }
    words.resize(words.len().next_multiple_of(4), 0);
    Ok((words, texture_bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_vertex_arrays_of_the_wrong_length_are_an_error_naming_the_mesh() {
        let options = RenderOptions::new(64, 48);
        let mut scene = crate::scene::demo::demo_scene();
        SceneData::new(&scene, &options).expect("the demo scene is valid");
        let mesh = &mut scene.instances[0].mesh;
        mesh.uvs_object = Some(vec![glam::Vec2::ZERO; mesh.positions_object.len() + 1]);
        let name = mesh.name.clone();
        let e = SceneData::new(&scene, &options)
            .err()
            .expect("one texture coordinate too many")
            .to_string();
        assert!(
            e.contains(&name) && e.contains("texture coordinates"),
            "{e}"
        );
    }
}
