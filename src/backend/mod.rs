//! The renderers behind one interface. The CLI, the bench and the tests drive a
//! [`Backend`]: it renders a [`Scene`] with [`RenderOptions`] into a [`Frame`] plus
//! [`RenderStats`] (what every backend measures, and its own statistics in
//! [`BackendStats`]).
//!
//! - [`ComputeBackend`] (`compute.rs`): the product, the chain of compute kernels of
//!   `src/raster/`.
//! - [`VkGraphicsBackend`] (`vk_graphics.rs`): the same scene through Vulkan's own
//!   graphics pipeline, the conformance cross-check and performance baseline.
//! - [`ReferenceBackend`] (`reference.rs`): the f64 CPU renderer of `src/reference/`.

mod compute;
mod reference;
mod stats;
mod vk_graphics;

pub use compute::ComputeBackend;
pub use reference::{ReferenceBackend, ReferenceStats};
pub use stats::{BackendStats, RenderStats};
pub use vk_graphics::{GraphicsStats, VkGraphicsBackend};

use crate::error::Result;
use crate::frame::{Frame, RenderOptions};
use crate::gpu::{DeviceSelector, GpuContext};
use crate::scene::{Camera, Scene};

/// How to open the Vulkan device of a GPU backend.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BackendConfig {
    pub device: DeviceSelector,
    /// Turn on `VK_LAYER_KHRONOS_validation` when it is installed.
    pub validation: bool,
}

/// Which renderer to open with [`open`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendKind {
    Compute,
    VkGraphics,
    Reference,
}

/// Opens the backend `kind` on the device `config` names.
pub fn open(kind: BackendKind, config: &BackendConfig) -> Result<Box<dyn Backend>> {
    Ok(match kind {
        BackendKind::Compute => Box::new(ComputeBackend::new(config)?),
        BackendKind::VkGraphics => Box::new(VkGraphicsBackend::new(config)?),
        BackendKind::Reference => Box::new(ReferenceBackend),
    })
}

/// One view of [`Backend::render_views`].
#[derive(Debug)]
pub struct ViewOutcome {
    /// Index of the view's camera.
    pub index: usize,
    pub result: Result<(Frame, RenderStats)>,
    /// What the validation layer reported while the view rendered (empty when it is off
    /// or silent).
    pub validation: Vec<String>,
}

/// A renderer: render many frames with one.
pub trait Backend {
    /// Short name used in reports: `compute`, `graphics`, `reference`.
    fn name(&self) -> &'static str;

    /// Renders one image of `scene`.
    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, RenderStats)>;

    /// Renders `scene` once from each of `cameras` (the scene's own camera is not used),
    /// handing each [`ViewOutcome`] in order to `sink`; a view that fails goes to `sink`
    /// and the others are still rendered. Only the camera changes between the views, so
    /// a backend may prepare and upload the geometry once (the compute backend does);
    /// the frames are the ones [`Backend::render`] gives for `scene` with each camera.
    /// Returns the first error `sink` returns.
    fn render_views(
        &mut self,
        scene: &Scene,
        cameras: &[Camera],
        options: &RenderOptions,
        sink: &mut dyn FnMut(ViewOutcome) -> Result<()>,
    ) -> Result<()> {
        let mut view = scene.clone();
        for (index, camera) in cameras.iter().enumerate() {
            view.camera = *camera;
            let seen = self.validation_messages().len();
            let result = self.render(&view, options);
            let validation = self.validation_messages().split_off(seen);
            sink(ViewOutcome {
                index,
                result,
                validation,
            })?;
        }
        Ok(())
    }

    /// The Vulkan device it runs on; `None` for a CPU renderer.
    fn gpu(&self) -> Option<&GpuContext>;

    /// Name of the device in use.
    fn device(&self) -> &str {
        self.gpu()
            .map_or(reference::DEVICE, |ctx| ctx.info.name.as_str())
    }

    /// What the validation layer reported so far (empty when it is off or silent).
    fn validation_messages(&self) -> Vec<String> {
        self.gpu()
            .map(GpuContext::validation_messages)
            .unwrap_or_default()
    }

    /// Most pixels one frame (or screen tile) may hold: every per-pixel buffer (16 bytes
    /// a pixel at most) within `maxStorageBufferRange` and every texel view within
    /// `maxTexelBufferElements`; unlimited for a CPU renderer. Larger images are rendered
    /// in screen tiles ([`crate::outputs::render_image`]).
    fn max_frame_pixels(&self) -> u64 {
        self.gpu().map_or(u64::MAX, |ctx| {
            (ctx.info.max_storage_buffer_range / 16).min(ctx.info.max_texel_buffer_elements)
        })
    }

    /// Longest side of an image this backend renders (the device's largest viewport).
    fn max_image_side(&self) -> u32 {
        self.gpu()
            .map_or(u32::MAX, |ctx| ctx.info.max_image_dimension)
    }

    /// True when the validation layer is active.
    fn validation_enabled(&self) -> bool {
        self.gpu().is_some_and(GpuContext::validation_enabled)
    }
}
