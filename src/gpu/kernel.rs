//! Compute kernels: SPIR-V embedded at build time, one pipeline per (kernel, specialization)
//! built on first use and cached. All kernels share one descriptor set layout whose
//! bindings are the storage buffers declared in shaders/common.glsl.

use super::context::{DeviceOwner, GpuContext};
use super::submission::err;
use crate::error::{Error, Result};
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;

/// Number of storage-buffer bindings in shaders/common.glsl.
pub const BINDING_COUNT: u32 = 21;
/// The uniform-texel-buffer bindings of shaders/common.glsl, after the storage bindings.
pub const TEXEL_BINDINGS: [u32; 9] = [21, 22, 23, 24, 25, 26, 27, 28, 29];

/// The kernels of one frame, in pass order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelId {
    Vertex,
    Setup,
    SetupClip,
    BinCount,
    BinScan,
    BinScatter,
    Raster,
    Shade,
}

impl KernelId {
    pub fn name(self) -> &'static str {
        match self {
            KernelId::Vertex => "vertex",
            KernelId::Setup => "setup",
            KernelId::SetupClip => "setup_clip",
            KernelId::BinCount => "bin_count",
            KernelId::BinScan => "bin_scan",
            KernelId::BinScatter => "bin_scatter",
            KernelId::Raster => "raster",
            KernelId::Shade => "shade",
        }
    }

    /// The specialization constants (by `constant_id`) this kernel reads; the others are
    /// zeroed before the pipeline cache lookup, so e.g. the binning kernels are built once
    /// whatever the lighting of the scene.
    fn reads_constant(self, id: usize) -> bool {
        const SHADING_MASK: usize = 0;
        const NUM_LIGHTS: usize = 1;
        const HAS_ATTENUATION: usize = 2;
        const HAS_SPECULAR: usize = 3;
        const HAS_DEPTH_CUE: usize = 4;
        const AFFINE: usize = 5;
        const COUNT_COVERAGE: usize = 6;
        const KEEP_LINEAR: usize = 7;
        const CULL_BACK: usize = 8;
        let lighting = matches!(
            id,
            SHADING_MASK | NUM_LIGHTS | HAS_ATTENUATION | HAS_SPECULAR
        );
        match self {
            KernelId::Vertex => lighting,
            KernelId::Setup => lighting || id == CULL_BACK,
            KernelId::SetupClip => id == CULL_BACK,
            KernelId::BinCount | KernelId::BinScan | KernelId::BinScatter => false,
            KernelId::Raster => id == COUNT_COVERAGE,
            KernelId::Shade => lighting || matches!(id, HAS_DEPTH_CUE | AFFINE | KEEP_LINEAR),
        }
    }

    /// The SPIR-V of the kernel; `float64` picks setup_clip's variant that clips in f64.
    fn spirv(self, float64: bool) -> &'static [u8] {
        match self {
            KernelId::Vertex => include_bytes!(concat!(env!("OUT_DIR"), "/vertex.comp.spv")),
            KernelId::Setup => include_bytes!(concat!(env!("OUT_DIR"), "/setup.comp.spv")),
            KernelId::SetupClip if float64 => {
                include_bytes!(concat!(env!("OUT_DIR"), "/setup_clip.comp.f64.spv"))
            }
            KernelId::SetupClip => {
                include_bytes!(concat!(env!("OUT_DIR"), "/setup_clip.comp.spv"))
            }
            KernelId::BinCount => include_bytes!(concat!(env!("OUT_DIR"), "/bin_count.comp.spv")),
            KernelId::BinScan => include_bytes!(concat!(env!("OUT_DIR"), "/bin_scan.comp.spv")),
            KernelId::BinScatter => {
                include_bytes!(concat!(env!("OUT_DIR"), "/bin_scatter.comp.spv"))
            }
            KernelId::Raster => include_bytes!(concat!(env!("OUT_DIR"), "/raster.comp.spv")),
            KernelId::Shade => include_bytes!(concat!(env!("OUT_DIR"), "/shade.comp.spv")),
        }
    }
}

/// Values of the specialization constants `constant_id = 0, 1, …` of shaders/common.glsl
/// (booleans as 0/1). Kernels ignore the constants they do not declare.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SpecValues(pub [u32; 9]);

impl SpecValues {
    /// One map entry per value: `constant_id = i` at byte offset `4 i` of [`Self::bytes`].
    pub(super) fn map_entries(&self) -> Vec<vk::SpecializationMapEntry> {
        (0..self.0.len() as u32)
            .map(|i| {
                vk::SpecializationMapEntry::default()
                    .constant_id(i)
                    .offset(i * 4)
                    .size(4)
            })
            .collect()
    }

    /// The values as specialization data.
    pub(super) fn bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.0)
    }
}

/// A shader module from SPIR-V bytes (little-endian words, as glslang writes them); the
/// caller destroys it.
pub(super) fn create_shader_module(device: &ash::Device, spirv: &[u8]) -> Result<vk::ShaderModule> {
    let words: Vec<u32> = spirv
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let info = vk::ShaderModuleCreateInfo::default().code(&words);
    // SAFETY: the SPIR-V was produced by glslang at build time; the caller destroys the module.
    unsafe { device.create_shader_module(&info, None) }.map_err(err("vkCreateShaderModule"))
}

/// The one pipeline that `vkCreate*Pipelines` (named `call`) built from one create info.
pub(super) fn single_pipeline(
    call: &'static str,
    created: std::result::Result<Vec<vk::Pipeline>, (Vec<vk::Pipeline>, vk::Result)>,
) -> Result<vk::Pipeline> {
    created
        .map_err(|(_, result)| Error::Vulkan { call, result })?
        .first()
        .copied()
        .ok_or(Error::Vulkan {
            call,
            result: vk::Result::ERROR_UNKNOWN,
        })
}

/// Shared layouts plus the cache of built pipelines; destroys them on drop.
pub struct KernelCache {
    owner: Arc<DeviceOwner>,
    pub(crate) set_layout: vk::DescriptorSetLayout,
    pub(crate) pipeline_layout: vk::PipelineLayout,
    pipelines: HashMap<(KernelId, SpecValues), vk::Pipeline>,
    modules: HashMap<KernelId, vk::ShaderModule>,
    /// The device has shaderFloat64 (enabled at device creation).
    float64: bool,
}

impl KernelCache {
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let device = &ctx.owner.device;
        let bindings: Vec<vk::DescriptorSetLayoutBinding> = (0..BINDING_COUNT)
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b)
                    .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                    .descriptor_count(1)
                    .stage_flags(vk::ShaderStageFlags::COMPUTE)
            })
            .chain(TEXEL_BINDINGS.iter().map(|&b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b)
                    .descriptor_type(vk::DescriptorType::UNIFORM_TEXEL_BUFFER)
                    .descriptor_count(1)
                    .stage_flags(vk::ShaderStageFlags::COMPUTE)
            }))
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid create info; destroyed in Drop.
        let set_layout =
            unsafe { device.create_descriptor_set_layout(&info, None) }.map_err(|result| {
                Error::Vulkan {
                    call: "vkCreateDescriptorSetLayout",
                    result,
                }
            })?;
        let layouts = [set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&layouts);
        // SAFETY: valid create info; destroyed in Drop.
        let pipeline_layout = match unsafe { device.create_pipeline_layout(&layout_info, None) } {
            Ok(l) => l,
            Err(result) => {
                // SAFETY: unused layout.
                unsafe { device.destroy_descriptor_set_layout(set_layout, None) };
                return Err(Error::Vulkan {
                    call: "vkCreatePipelineLayout",
                    result,
                });
            }
        };
        Ok(KernelCache {
            owner: ctx.owner.clone(),
            set_layout,
            pipeline_layout,
            pipelines: HashMap::new(),
            modules: HashMap::new(),
            float64: ctx.info.shader_float64,
        })
    }

    fn module(&mut self, kernel: KernelId) -> Result<vk::ShaderModule> {
        if let Some(m) = self.modules.get(&kernel) {
            return Ok(*m);
        }
        // Destroyed in Drop.
        let module = create_shader_module(&self.owner.device, kernel.spirv(self.float64))?;
        self.modules.insert(kernel, module);
        Ok(module)
    }

    /// The pipeline of `kernel` specialised with `spec`, built on first use.
    pub fn pipeline(&mut self, kernel: KernelId, spec: SpecValues) -> Result<vk::Pipeline> {
        let mut spec = spec;
        for (id, value) in spec.0.iter_mut().enumerate() {
            if !kernel.reads_constant(id) {
                *value = 0;
            }
        }
        if let Some(p) = self.pipelines.get(&(kernel, spec)) {
            return Ok(*p);
        }
        let module = self.module(kernel)?;
        let entries = spec.map_entries();
        let spec_info = vk::SpecializationInfo::default()
            .map_entries(&entries)
            .data(spec.bytes());
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module)
            .name(c"main")
            .specialization_info(&spec_info);
        let info = [vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(self.pipeline_layout)];
        // SAFETY: valid create info referencing live module and layout; destroyed in Drop.
        let created = unsafe {
            self.owner
                .device
                .create_compute_pipelines(vk::PipelineCache::null(), &info, None)
        };
        let pipeline = single_pipeline("vkCreateComputePipelines", created)?;
        self.pipelines.insert((kernel, spec), pipeline);
        Ok(pipeline)
    }

    /// Number of pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }
}

impl Drop for KernelCache {
    fn drop(&mut self) {
        // SAFETY: no frame is in flight (recorders wait for their fence before returning).
        unsafe {
            let device = &self.owner.device;
            for p in self.pipelines.values() {
                device.destroy_pipeline(*p, None);
            }
            for m in self.modules.values() {
                device.destroy_shader_module(*m, None);
            }
            device.destroy_pipeline_layout(self.pipeline_layout, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}
