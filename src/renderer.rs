//! The public entry point of the compute rasterizer.

use crate::error::Result;
use crate::frame::{Frame, RenderOptions};
use crate::gpu::{DeviceSelector, GpuContext, KernelCache};
use crate::raster::{run_frame, FrameStats, SceneData};
use crate::scene::Scene;

/// How to open the Vulkan device.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RendererConfig {
    pub device: DeviceSelector,
    /// Turn on `VK_LAYER_KHRONOS_validation` when it is installed.
    pub validation: bool,
}

/// A Vulkan device with its compiled kernels; render many frames with one.
pub struct Renderer {
    // Field order is drop order: pipelines before the device.
    kernels: KernelCache,
    ctx: GpuContext,
    max_chunk_triangles: Option<u32>,
}

impl Renderer {
    pub fn new(config: &RendererConfig) -> Result<Self> {
        let ctx = GpuContext::new(&config.device, config.validation)?;
        let kernels = KernelCache::new(&ctx)?;
        Ok(Renderer {
            kernels,
            ctx,
            max_chunk_triangles: None,
        })
    }

    /// Name of the device in use.
    pub fn device_name(&self) -> &str {
        &self.ctx.info.name
    }

    /// Renders one image of `scene`.
    pub fn render(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(Frame, FrameStats)> {
        options.check_size(self.ctx.info.max_image_dimension)?;
        let mut data = SceneData::new(scene, options.width, options.height)?;
        run_frame(
            &self.ctx,
            &mut self.kernels,
            &mut data,
            options,
            self.max_chunk_triangles,
        )
    }

    /// Splits frames into chunks of at most `n` triangles even when the device's buffers
    /// could hold more (`None`: only as the device's `maxStorageBufferRange` demands).
    /// Chunked frames render the same image; tests use this to exercise the chunked path.
    pub fn set_max_chunk_triangles(&mut self, n: Option<u32>) {
        self.max_chunk_triangles = n.map(|n| n.max(1));
    }

    /// What the validation layer reported so far (empty when it is off or silent).
    pub fn validation_messages(&self) -> Vec<String> {
        self.ctx.validation_messages()
    }

    /// True when the validation layer is active.
    pub fn validation_enabled(&self) -> bool {
        self.ctx.validation_enabled()
    }
}
