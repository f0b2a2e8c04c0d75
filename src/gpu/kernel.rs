//! Compute pipelines: one per (SPIR-V module, specialization constants), built on first use
//! (or ahead of a frame, several at a time: `KernelCache::prepare`) and cached. All of them
//! share one descriptor set layout of `binding_count` storage buffers.

use super::context::{DeviceOwner, GpuContext};
use super::vk_err;
use crate::error::Result;
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;

/// A compute kernel as the pipeline cache sees it: a SPIR-V module of `crate::shaders`
/// and the values of its specialization constants. The compute backend names its kernels
/// (`src/raster/kernels.rs`); this module knows none of them.
pub trait Kernel: Copy {
    /// What the kernel is specialised with.
    type Spec: Copy;
    /// The name of its SPIR-V module; `float64` when the device has shaderFloat64.
    fn module(self, float64: bool) -> &'static str;
    /// The values of `constant_id = 0, 1, …` this kernel is built with.
    fn constants(self, spec: Self::Spec) -> Vec<u32>;
}

/// One map entry per value: `constant_id = i` at byte offset `4 i` of the values' bytes.
pub(super) fn spec_map_entries(values: &[u32]) -> Vec<vk::SpecializationMapEntry> {
    (0..values.len() as u32)
        .map(|i| {
            vk::SpecializationMapEntry::default()
                .constant_id(i)
                .offset(i * 4)
                .size(4)
        })
        .collect()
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
    unsafe { device.create_shader_module(&info, None) }.map_err(vk_err("vkCreateShaderModule"))
}

/// The one pipeline that `vkCreate*Pipelines` (named `call`) built from one create info.
pub(super) fn single_pipeline(
    call: &'static str,
    created: std::result::Result<Vec<vk::Pipeline>, (Vec<vk::Pipeline>, vk::Result)>,
) -> Result<vk::Pipeline> {
    created
        .map_err(|(_, result)| vk_err(call)(result))?
        .first()
        .copied()
        .ok_or_else(|| vk_err(call)(vk::Result::ERROR_UNKNOWN))
}

/// A compute pipeline of `module`'s `main` with `constants` as `constant_id = 0, 1, …`; the
/// caller destroys it.
fn build_pipeline(
    device: &ash::Device,
    layout: vk::PipelineLayout,
    module: vk::ShaderModule,
    constants: &[u32],
) -> Result<vk::Pipeline> {
    let entries = spec_map_entries(constants);
    let spec_info = vk::SpecializationInfo::default()
        .map_entries(&entries)
        .data(bytemuck::cast_slice(constants));
    let stage = vk::PipelineShaderStageCreateInfo::default()
        .stage(vk::ShaderStageFlags::COMPUTE)
        .module(module)
        .name(c"main")
        .specialization_info(&spec_info);
    let info = [vk::ComputePipelineCreateInfo::default()
        .stage(stage)
        .layout(layout)];
    // SAFETY: valid create info referencing a live module and layout; the caller destroys
    // the pipeline. No pipeline cache is passed, so nothing needs external synchronisation.
    let created =
        unsafe { device.create_compute_pipelines(vk::PipelineCache::null(), &info, None) };
    single_pipeline("vkCreateComputePipelines", created)
}

/// Shared layouts plus the cache of built pipelines; destroys them on drop.
pub struct KernelCache {
    owner: Arc<DeviceOwner>,
    pub(crate) set_layout: vk::DescriptorSetLayout,
    pub(crate) pipeline_layout: vk::PipelineLayout,
    pipelines: HashMap<(&'static str, Vec<u32>), vk::Pipeline>,
    modules: HashMap<&'static str, vk::ShaderModule>,
    /// The device has shaderFloat64 (enabled at device creation).
    float64: bool,
}

impl KernelCache {
    /// Pipelines whose kernels read `binding_count` storage buffers at bindings
    /// `0..binding_count` and `texel_count` uniform texel buffers at the bindings after them.
    pub fn new(ctx: &GpuContext, binding_count: u32, texel_count: u32) -> Result<Self> {
        let device = &ctx.owner.device;
        let bindings: Vec<vk::DescriptorSetLayoutBinding> = (0..binding_count)
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b)
                    .descriptor_type(super::buffer_descriptor_type(b))
                    .descriptor_count(1)
                    .stage_flags(vk::ShaderStageFlags::COMPUTE)
            })
            .chain((binding_count..binding_count + texel_count).map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b)
                    .descriptor_type(vk::DescriptorType::UNIFORM_TEXEL_BUFFER)
                    .descriptor_count(1)
                    .stage_flags(vk::ShaderStageFlags::COMPUTE)
            }))
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid create info; destroyed in Drop.
        let set_layout = unsafe { device.create_descriptor_set_layout(&info, None) }
            .map_err(vk_err("vkCreateDescriptorSetLayout"))?;
        let layouts = [set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&layouts);
        // SAFETY: valid create info; destroyed in Drop.
        let pipeline_layout = match unsafe { device.create_pipeline_layout(&layout_info, None) } {
            Ok(l) => l,
            Err(result) => {
                // SAFETY: unused layout.
                unsafe { device.destroy_descriptor_set_layout(set_layout, None) };
                return Err(vk_err("vkCreatePipelineLayout")(result));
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

    fn module(&mut self, name: &'static str) -> Result<vk::ShaderModule> {
        if let Some(m) = self.modules.get(name) {
            return Ok(*m);
        }
        // Destroyed in Drop.
        let module = create_shader_module(&self.owner.device, crate::shaders::spirv(name)?)?;
        self.modules.insert(name, module);
        Ok(module)
    }

    /// The pipeline of `kernel` specialised with `spec`, built on first use.
    pub fn pipeline<K: Kernel>(&mut self, kernel: K, spec: K::Spec) -> Result<vk::Pipeline> {
        let name = kernel.module(self.float64);
        let key = (name, kernel.constants(spec));
        if let Some(p) = self.pipelines.get(&key) {
            return Ok(*p);
        }
        let module = self.module(name)?;
        let pipeline = build_pipeline(&self.owner.device, self.pipeline_layout, module, &key.1)?;
        self.pipelines.insert(key, pipeline);
        Ok(pipeline)
    }

    /// Builds the pipelines of `kernels` that are not built yet, on a thread each, so that
    /// [`KernelCache::pipeline`] finds them. The calls are independent, and on a CPU device
    /// each compiles its kernel on the calling thread: a short process (one render) spends
    /// about half its time there, one kernel after another, where the host has more cores.
    pub fn prepare<K: Kernel>(&mut self, kernels: &[(K, K::Spec)]) -> Result<()> {
        let mut missing: Vec<((&'static str, Vec<u32>), vk::ShaderModule)> = Vec::new();
        for &(kernel, spec) in kernels {
            let name = kernel.module(self.float64);
            let key = (name, kernel.constants(spec));
            if self.pipelines.contains_key(&key) || missing.iter().any(|(k, _)| *k == key) {
                continue;
            }
            let module = self.module(name)?;
            missing.push((key, module));
        }
        let device = &self.owner.device;
        let layout = self.pipeline_layout;
        let built: Vec<Result<vk::Pipeline>> = std::thread::scope(|scope| {
            let handles: Vec<_> = missing
                .iter()
                .map(|(key, module)| {
                    scope.spawn(move || build_pipeline(device, layout, *module, &key.1))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(crate::error::Error::internal(
                            "a thread building a compute pipeline panicked",
                        ))
                    })
                })
                .collect()
        });
        // Every pipeline that was built goes into the cache (Drop destroys it), also when
        // another failed.
        let mut first_error = None;
        for ((key, _), result) in missing.into_iter().zip(built) {
            match result {
                Ok(pipeline) => {
                    self.pipelines.insert(key, pipeline);
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
        first_error.map_or(Ok(()), Err)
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
