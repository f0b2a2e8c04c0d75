//! The `reference` backend: the f64 CPU renderer of `src/reference/` (the accuracy oracle
//! of the tests). Needs no Vulkan.

use super::{Backend, BackendStats, RenderStats};
use crate::error::Result;
use crate::frame::{Frame, RenderOptions};
use crate::gpu::GpuContext;
use crate::scene::Scene;
use std::fmt;

/// What [`Backend::device`] names for the CPU renderer.
pub(super) const DEVICE: &str = "CPU (f64 reference)";

/// The f64 reference renderer behind [`Backend`].
#[derive(Clone, Copy, Debug, Default)]
pub struct ReferenceBackend;

/// What one reference frame cost.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReferenceStats {
    pub width: u32,
    pub height: u32,
    pub triangles: u64,
    pub wall_seconds: f64,
}

impl fmt::Display for ReferenceStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "reference renderer (f64, CPU): {}x{}, {} triangles, {:.3} ms",
            self.width,
            self.height,
            self.triangles,
            self.wall_seconds * 1e3
        )
    }
}

impl Backend for ReferenceBackend {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn render(&mut self, scene: &Scene, options: &RenderOptions) -> Result<(Frame, RenderStats)> {
        let start = std::time::Instant::now();
        let frame = crate::reference::render(scene, options)?;
        let wall_seconds = start.elapsed().as_secs_f64();
        let detail = ReferenceStats {
            width: options.width,
            height: options.height,
            triangles: scene.triangle_count() as u64,
            wall_seconds,
        };
        let stats = RenderStats {
            passes: Vec::new(),
            wall_seconds,
            gpu_buffer_bytes: None,
            pixels_shaded: None,
            detail: BackendStats::Reference(detail),
        };
        Ok((frame, stats))
    }

    fn gpu(&self) -> Option<&GpuContext> {
        None
    }
}
