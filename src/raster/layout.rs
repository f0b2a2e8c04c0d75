//! `#[repr(C)]` mirrors of the std430 structs in shaders/common/types.glsl and
//! shaders/compute/common.glsl. Only 4-byte scalars,
//! arrays of them and explicit padding; the size asserts below pin them to the GLSL layout.

use super::constants::MAX_UNIFORM_LIGHTS;
use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuFrameParams {
    pub world_rel_to_clip: [[f32; 4]; 4],
    pub forward_world: [f32; 4],
    pub ambient: [f32; 4],
    pub background: [f32; 4],
    /// front, back, s_f, s_b
    pub depth_cue_planes: [f32; 4],
    pub depth_cue_color: [f32; 4],
    pub width: u32,
    pub height: u32,
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub num_vertices: u32,
    pub num_triangles: u32,
    pub piece_capacity: u32,
    pub list_capacity: u32,
    /// Id of this chunk's first triangle in the whole scene.
    pub triangle_base: u32,
    /// Shade lights pixels whose visible id is in `[shade_begin, shade_end)` ...
    pub shade_begin: u32,
    pub shade_end: u32,
    /// `FRAME_*` bits of `constants.rs`: background, tiles to shade, visibility merge.
    pub frame_flags: u32,
    /// Camera right · tan(fov/2) · aspect: the pixel ray is
    /// `forward + x_ndc ray_right + y_ndc ray_down` (view depth 1).
    pub ray_right: [f32; 4],
    /// Camera down · tan(fov/2).
    pub ray_down: [f32; 4],
    /// near, far, and the depth window (lowest depth, levels per unit depth:
    /// `depth_window.rs`)
    pub clip_range: [f32; 4],
    /// x, y of this frame's first pixel in the whole image, the image's width, height
    /// (a screen tile renders a window of the image; `[0, 0, width, height]` otherwise).
    pub image_window: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuVertexIn {
    pub position_object: [f32; 3],
    pub instance: u32,
    pub normal_object: [f32; 3],
    pub material: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuInstance {
    pub object_to_world_rel: [[f32; 4]; 4],
    pub normal_to_world: [[f32; 4]; 4],
    /// x: shading model index
    pub info: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuMaterial {
    pub ambient: [f32; 4],
    pub diffuse: [f32; 4],
    /// xyz: k_s O_s, w: n
    pub specular: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuLight {
    /// xyz: camera-relative position (w = 1) or unit vector towards the light (w = 0)
    pub position: [f32; 4],
    pub intensity: [f32; 4],
    pub attenuation: [f32; 4],
}

/// The uniform block of binding `BINDING_PARAMS` as the compute kernels declare it
/// (`shaders/common/scene_inputs.glsl`, `SCENE_UNIFORM_TAIL`): the frame parameters, then the
/// scene's first material and its first `MAX_UNIFORM_LIGHTS` lights, which shade reads at
/// offsets every lane shares (the material when the scene has one, the lights when there
/// are no more than that; otherwise from their storage buffers).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuUniformBlock {
    pub params: GpuFrameParams,
    pub first_material: GpuMaterial,
    pub lights: [GpuLight; MAX_UNIFORM_LIGHTS as usize],
}

impl GpuUniformBlock {
    pub fn new(params: &GpuFrameParams, materials: &[GpuMaterial], lights: &[GpuLight]) -> Self {
        let mut block = GpuUniformBlock {
            params: *params,
            first_material: materials.first().copied().unwrap_or_default(),
            lights: [GpuLight::default(); MAX_UNIFORM_LIGHTS as usize],
        };
        for (slot, light) in block.lights.iter_mut().zip(lights) {
            *slot = *light;
        }
        block
    }
}

/// Size of `VertexOut` in GLSL (four vec4).
pub const VERTEX_OUT_SIZE: u64 = 64;
/// Bytes a triangle takes in the index buffer: its three vertex indices and a word of padding,
/// one RGBA32UI texel (`shaders/compute/common.glsl`, `load_triangle`).
pub const INDEX_TEXEL_SIZE: u64 = 16;
/// Bytes a record takes in the record buffer: three uvec4 of geometry, and one of bin entry in
/// the region after all records' geometry (`shaders/compute/common.glsl`, `store_record`).
pub const TRI_RECORD_SIZE: u64 = 64;

const _: () = assert!(std::mem::size_of::<GpuFrameParams>() == 256);
const _: () = assert!(std::mem::size_of::<GpuVertexIn>() == 32);
const _: () = assert!(std::mem::size_of::<GpuInstance>() == 144);
const _: () = assert!(std::mem::size_of::<GpuMaterial>() == 48);
const _: () = assert!(std::mem::size_of::<GpuLight>() == 48);
const _: () = assert!(std::mem::offset_of!(GpuUniformBlock, first_material) == 256);
const _: () = assert!(std::mem::offset_of!(GpuUniformBlock, lights) == 304);
const _: () = assert!(std::mem::offset_of!(GpuFrameParams, width) == 144);
const _: () = assert!(std::mem::offset_of!(GpuVertexIn, normal_object) == 16);
