//! The `vk-graphics` backend: the same [`Scene`] rendered by Vulkan's own graphics pipeline
//! (vertex + fragment shaders implementing docs/RULES.md) on the same device. It is the
//! conformance reference for the compute rasterizer's coverage (the fixed-function
//! rasterizer's 8 subpixel bits and top-left rule) and its performance baseline.
//!
//! Both backends read the arrays of [`SceneData`], so they see identical inputs.
//! Differences from [`ComputeBackend`](super::ComputeBackend): coverage counts are not produced
//! ([`Frame::coverage`] stays `None`); clipping (near/far planes and the guard band) is the
//! driver's, not §2's; a fragment whose depth is exactly 1.0 fails the `LESS` test against
//! the cleared depth, where the compute path keeps it.

use super::{Backend, BackendConfig, BackendStats, RenderStats};
use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions};
use crate::gpu::{Buffer, GpuContext, GraphicsDraw, GraphicsEngine, GraphicsShaders};
use crate::raster::constants::SCENE_INPUT_BINDING_COUNT;
use crate::raster::SceneData;
use crate::scene::Scene;
use std::fmt;

/// The shaders of `shaders/graphics/` this backend draws with.
const SHADERS: GraphicsShaders = GraphicsShaders {
    vertex: "graphics.vert",
    fragment: "graphics.frag",
    fragment_linear: "graphics_linear.frag",
};

/// What one graphics frame cost.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GraphicsStats {
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub triangles: u64,
    /// GPU time of the frame (render pass and readback copies), from timestamps.
    pub frame_nanoseconds: f64,
    /// GPU time of the render pass (attachment clears and the one draw) and of copying the
    /// attachments to host-visible buffers, when timed apart (`time_passes`).
    pub split_nanoseconds: Option<(f64, f64)>,
    /// Host time of the whole `render` call (uploads, pipeline build on first use, readback).
    pub wall_seconds: f64,
}

impl fmt::Display for GraphicsStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "device: {}  image: {}x{}  (vk-graphics)\nGPU time of the frame: {:.3} ms",
            self.device,
            self.width,
            self.height,
            self.frame_nanoseconds / 1e6,
        )?;
        if let Some((draw, copy)) = self.split_nanoseconds {
            write!(
                f,
                " (draw {:.3} ms, readback copy {:.3} ms)",
                draw / 1e6,
                copy / 1e6
            )?;
        }
        write!(
            f,
            "\nwall time: {:.3} ms, {} triangles",
            self.wall_seconds * 1e3,
            self.triangles
        )
    }
}

/// A Vulkan device with the graphics pipelines; render many frames with one.
pub struct VkGraphicsBackend {
    // Field order is drop order: pipelines and attachments before the device.
    engine: GraphicsEngine,
    ctx: GpuContext,
}

impl VkGraphicsBackend {
    pub fn new(config: &BackendConfig) -> Result<Self> {
        let ctx = GpuContext::new(&config.device, config.validation)?;
        let engine = GraphicsEngine::new(&ctx, SCENE_INPUT_BINDING_COUNT, SHADERS)?;
        Ok(VkGraphicsBackend { engine, ctx })
    }

    /// Renders one image of `scene` with this backend's own statistics. `rgba8` is always
    /// filled, `visibility` and `linear_rgb` when the options ask; `coverage` is never
    /// filled.
    pub fn render(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(Frame, GraphicsStats)> {
        let start = std::time::Instant::now();
        options.check_size(self.ctx.info.max_image_dimension)?;
        if options.keep_geometry || options.region.is_some() {
            return Err(crate::Error::unsupported(
                "the vk-graphics backend produces no depth or normal outputs and no screen \
                 tiles (use the compute or reference backend)",
            ));
        }
        // This pipeline counts no coverage, so the scene data is built without it.
        let producible = RenderOptions {
            count_coverage: false,
            ..options.clone()
        };
        let data = SceneData::new(scene, &producible)?;
        if data.features.polygons() {
            // Its shaders light and interpolate triangle by triangle only.
            return Err(Error::unsupported(
                "the vk-graphics backend does not render polygons of more than three corners \
                 with flat shading or in the scanline polygon mode (docs/RULES.md §7, §8); \
                 use the compute or reference backend, or smooth shading in triangles mode",
            ));
        }
        if data.features.textured || data.features.checker {
            // A documented limitation (README): the graphics baseline has no colour maps.
            return Err(Error::unsupported(
                "the vk-graphics backend does not render textures or checker materials; \
                 use --backend compute or --backend reference",
            ));
        }
        let ctx = &self.ctx;
        let params = Buffer::checked_with_data(ctx, "the frame parameters", &[data.params])?;
        let vertices = Buffer::checked_with_data(ctx, "the vertices", &data.vertices)?;
        let instances = Buffer::checked_with_data(ctx, "the instances", &data.instances)?;
        let materials = Buffer::checked_with_data(ctx, "the materials", &data.materials)?;
        let lights = Buffer::checked_with_data(ctx, "the lights", &data.lights)?;
        let indices = Buffer::checked_with_data(ctx, "the indices", &data.indices)?;
        // A placeholder the shaders never read when no mesh has vertex colours.
        let vertex_colors = if data.vertex_colors.is_empty() {
            Buffer::checked_with_data(ctx, "the vertex colours (none)", &[[1.0f32; 4]])?
        } else {
            Buffer::checked_with_data(ctx, "the vertex colours", &data.vertex_colors)?
        };
        let draw = GraphicsDraw {
            width: options.width,
            height: options.height,
            inputs: &[
                &params,
                &vertices,
                &instances,
                &materials,
                &lights,
                &indices,
                &vertex_colors,
            ],
            triangles: data.params.num_triangles,
            spec: &data.features.spec_values().0,
            cull_back: scene.cull_back_faces,
            keep_linear: options.keep_linear,
            keep_visibility: options.keep_visibility,
            background: quantized_background(data.params.background),
            time_passes: options.time_passes,
        };
        let images = self.engine.draw(&self.ctx, &draw)?;
        let frame = Frame {
            width: options.width,
            height: options.height,
            rgba8: images.rgba8,
            linear_rgb: images
                .linear
                .map(|v| v.into_iter().map(|c| [c[0], c[1], c[2]]).collect()),
            visibility: images.visibility,
            coverage: None,
            depth_view: None,
            normal_world: None,
        };
        let stats = GraphicsStats {
            device: self.ctx.info.name.clone(),
            width: options.width,
            height: options.height,
            triangles: u64::from(data.params.num_triangles),
            frame_nanoseconds: images.frame_nanoseconds,
            split_nanoseconds: images.split_nanoseconds,
            wall_seconds: start.elapsed().as_secs_f64(),
        };
        Ok((frame, stats))
    }

    /// Number of graphics pipelines built so far (one per scene feature set).
    pub fn pipeline_count(&self) -> usize {
        self.engine.pipeline_count()
    }
}

/// The clear colour: the background clamped and rounded to 8 bits as shade.comp does
/// (`floor(255 c + 0.5)`), so that the UNORM conversion of the clear gives the same byte.
fn quantized_background(background: [f32; 4]) -> [f32; 4] {
    let q = |c: f32| (c.clamp(0.0, 1.0) * 255.0 + 0.5).floor() / 255.0;
    [q(background[0]), q(background[1]), q(background[2]), 1.0]
}

/// Its passes are `draw` (the render pass: attachment clears and the draw) and
/// `readback_copy` (copying the attachments into host-visible buffers, which the compute
/// kernels need not do: they write their outputs there directly).
impl Backend for VkGraphicsBackend {
    fn name(&self) -> &'static str {
        "graphics"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, RenderStats)> {
        let (frame, stats) = VkGraphicsBackend::render(self, scene, options)?;
        let common = RenderStats {
            passes: match stats.split_nanoseconds {
                Some((draw, copy)) => vec![
                    (String::from("draw"), draw),
                    (String::from("readback_copy"), copy),
                ],
                None => vec![(
                    String::from(crate::gpu::WHOLE_FRAME),
                    stats.frame_nanoseconds,
                )],
            },
            wall_seconds: stats.wall_seconds,
            gpu_buffer_bytes: None,
            pixels_shaded: None,
            detail: BackendStats::VkGraphics(stats),
        };
        Ok((frame, common))
    }

    fn gpu(&self) -> Option<&GpuContext> {
        Some(&self.ctx)
    }
}
