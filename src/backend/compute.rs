//! The `compute` backend: the product. A Vulkan device with its compiled kernels; each
//! frame runs the chain of compute passes of `src/raster/`.

use super::{Backend, BackendConfig, BackendStats, RenderStats, ViewOutcome};
use crate::error::Result;
use crate::frame::{Frame, RenderOptions};
use crate::gpu::{GpuContext, KernelCache};
use crate::raster::constants::{BINDING_COUNT, TEXEL_BINDING_COUNT};
use crate::raster::{run_frame, BufferCache, FrameStats, SceneData};
use crate::scene::{Camera, Scene};

/// The compute-kernel rasterizer; render many frames with one.
pub struct ComputeBackend {
    // Field order is drop order: buffers and pipelines before the device.
    buffers: BufferCache,
    kernels: KernelCache,
    ctx: GpuContext,
    max_chunk_triangles: Option<u32>,
}

impl ComputeBackend {
    pub fn new(config: &BackendConfig) -> Result<Self> {
        let ctx = GpuContext::new(&config.device, config.validation)?;
        let kernels = KernelCache::new(&ctx, BINDING_COUNT, TEXEL_BINDING_COUNT)?;
        Ok(ComputeBackend {
            buffers: BufferCache::default(),
            kernels,
            ctx,
            max_chunk_triangles: None,
        })
    }

    /// Renders one image of `scene` with this backend's own statistics
    /// ([`Backend::render`] gives the same frame with the common ones).
    pub fn render(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(Frame, FrameStats)> {
        let data = self.prepare(scene, options)?;
        self.run(&data, options)
    }

    /// The arrays of `scene` for `options`, once its size and region are checked.
    fn prepare(&self, scene: &Scene, options: &RenderOptions) -> Result<SceneData> {
        options.check_size(self.ctx.info.max_image_dimension)?;
        options.check_region()?;
        SceneData::new(scene, options)
    }

    /// One frame of `data` on this backend's device, kernels and kept buffers.
    fn run(&mut self, data: &SceneData, options: &RenderOptions) -> Result<(Frame, FrameStats)> {
        run_frame(
            &self.ctx,
            &mut self.kernels,
            data,
            options,
            self.max_chunk_triangles,
            &mut self.buffers,
        )
    }

    /// Compute pipelines built so far (each kernel with each set of specialization constants
    /// once; a frame of one chunk builds those it records together before recording).
    pub fn pipeline_count(&self) -> usize {
        self.kernels.pipeline_count()
    }

    /// Splits frames into chunks of at most `n` triangles even when the device's buffers
    /// could hold more (`None`: only as the device's `maxStorageBufferRange` demands).
    /// Chunked frames render the same image; tests use this to exercise the chunked path.
    pub fn set_max_chunk_triangles(&mut self, n: Option<u32>) {
        self.max_chunk_triangles = n.map(|n| n.max(1));
    }
}

impl Backend for ComputeBackend {
    fn name(&self) -> &'static str {
        "compute"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, RenderStats)> {
        let (frame, stats) = ComputeBackend::render(self, scene, options)?;
        Ok((frame, common_stats(stats)))
    }

    /// The scene's arrays are built once and its geometry uploaded once for all the
    /// views: only the camera-relative transforms, lights and frame parameters change.
    fn render_views(
        &mut self,
        scene: &Scene,
        cameras: &[Camera],
        options: &RenderOptions,
        sink: &mut dyn FnMut(ViewOutcome) -> Result<()>,
    ) -> Result<()> {
        if cameras.is_empty() {
            return Ok(());
        }
        let mut data = match self.prepare(scene, options) {
            Ok(data) => data,
            Err(e) => {
                // Every view fails the same way.
                let message = e.to_string();
                let mut first = Some(e);
                for index in 0..cameras.len() {
                    let error = first
                        .take()
                        .unwrap_or_else(|| crate::Error::invalid(message.clone()));
                    sink(ViewOutcome {
                        index,
                        result: Err(error),
                        validation: Vec::new(),
                    })?;
                }
                return Ok(());
            }
        };
        for (index, camera) in cameras.iter().enumerate() {
            let seen = self.ctx.validation_messages().len();
            let result = data
                .set_camera(scene, camera, options)
                .and_then(|()| self.run(&data, options))
                .map(|(frame, stats)| (frame, common_stats(stats)));
            let validation = self.ctx.validation_messages().split_off(seen);
            sink(ViewOutcome {
                index,
                result,
                validation,
            })?;
        }
        Ok(())
    }

    fn gpu(&self) -> Option<&GpuContext> {
        Some(&self.ctx)
    }
}

/// The statistics every backend reports, from the compute backend's own.
fn common_stats(stats: FrameStats) -> RenderStats {
    RenderStats {
        passes: stats
            .passes
            .iter()
            .map(|p| (p.name.to_string(), p.nanoseconds))
            .collect(),
        wall_seconds: stats.wall_seconds,
        gpu_buffer_bytes: Some(stats.gpu_buffer_bytes).filter(|&b| b > 0),
        pixels_shaded: Some(stats.pixels_shaded),
        detail: BackendStats::Compute(stats),
    }
}
