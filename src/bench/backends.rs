//! The renderers a benchmark compares, behind one small interface.
//!
//! - [`ComputeBackend`]: the product, [`crate::Renderer`] (Vulkan compute kernels).
//! - [`GraphicsBackend`]: the Vulkan graphics-pipeline baseline, [`GraphicsRenderer`].

use crate::error::Result;
use crate::frame::{Frame, RenderOptions};
use crate::scene::Scene;
use crate::{GraphicsRenderer, Renderer, RendererConfig};

/// What one frame of a backend measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measured {
    /// `(pass name, GPU nanoseconds)` from timestamp queries, in pass order.
    pub passes: Vec<(String, f64)>,
    /// Wall time of the whole render call (upload, passes, readback).
    pub wall_seconds: f64,
    /// Bytes of GPU buffers the frame allocated, when the backend reports them.
    pub gpu_buffer_bytes: Option<u64>,
    /// Pixels shaded (covered), when the backend reports them.
    pub pixels_shaded: Option<u64>,
}

impl Measured {
    pub fn gpu_nanoseconds(&self) -> f64 {
        self.passes.iter().map(|(_, ns)| ns).sum()
    }
}

/// A renderer under test.
pub trait BenchBackend {
    /// Short name used in reports (`compute`, `graphics`).
    fn name(&self) -> &'static str;
    /// The Vulkan device it runs on.
    fn device(&self) -> String;
    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, Measured)>;
}

/// [`Renderer`]: the compute-kernel rasterizer.
pub struct ComputeBackend {
    renderer: Renderer,
}

impl ComputeBackend {
    pub fn new(config: &RendererConfig) -> Result<Self> {
        Ok(ComputeBackend {
            renderer: Renderer::new(config)?,
        })
    }

    pub fn validation_messages(&self) -> Vec<String> {
        self.renderer.validation_messages()
    }
}

impl BenchBackend for ComputeBackend {
    fn name(&self) -> &'static str {
        "compute"
    }

    fn device(&self) -> String {
        self.renderer.device_name().to_string()
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, Measured)> {
        let (frame, stats) = self.renderer.render(scene, options)?;
        let measured = Measured {
            passes: stats
                .passes
                .iter()
                .map(|p| (p.name.to_string(), p.nanoseconds))
                .collect(),
            wall_seconds: stats.wall_seconds,
            gpu_buffer_bytes: Some(stats.gpu_buffer_bytes).filter(|&b| b > 0),
            pixels_shaded: Some(stats.pixels_shaded),
        };
        Ok((frame, measured))
    }
}

/// [`GraphicsRenderer`]: the Vulkan graphics-pipeline baseline. Its passes are `draw`
/// (the render pass: attachment clears and the draw) and `readback_copy` (copying the
/// attachments into host-visible buffers, which the compute kernels need not do: they
/// write their outputs there directly).
pub struct GraphicsBackend {
    renderer: GraphicsRenderer,
}

impl GraphicsBackend {
    /// `Ok(Err(reason))` when the baseline cannot run on this device (the run goes on
    /// without it); `Err` is not used for that.
    pub fn new(config: &RendererConfig) -> Result<std::result::Result<Self, String>> {
        Ok(match GraphicsRenderer::new(config) {
            Ok(renderer) => Ok(GraphicsBackend { renderer }),
            Err(e) => Err(format!("the vk-graphics baseline could not start: {e}")),
        })
    }

    pub fn validation_messages(&self) -> Vec<String> {
        self.renderer.validation_messages()
    }
}

impl BenchBackend for GraphicsBackend {
    fn name(&self) -> &'static str {
        "graphics"
    }

    fn device(&self) -> String {
        self.renderer.device_name().to_string()
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, Measured)> {
        let (frame, stats) = self.renderer.render(scene, options)?;
        let measured = Measured {
            passes: vec![
                (String::from("draw"), stats.draw_nanoseconds),
                (String::from("readback_copy"), stats.readback_nanoseconds),
            ],
            wall_seconds: stats.wall_seconds,
            gpu_buffer_bytes: None,
            pixels_shaded: None,
        };
        Ok((frame, measured))
    }
}
