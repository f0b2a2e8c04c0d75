//! What every backend measures about a frame, and each backend's own statistics.

use super::{GraphicsStats, ReferenceStats};
use crate::raster::FrameStats;
use std::fmt;

/// The statistics common to every backend, plus the backend's own.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderStats {
    /// `(pass name, GPU nanoseconds)` from timestamp queries, in pass order (empty for a
    /// CPU renderer).
    pub passes: Vec<(String, f64)>,
    /// Wall time of the whole render call (upload, passes, readback).
    pub wall_seconds: f64,
    /// Bytes of GPU buffers the frame allocated, when the backend reports them.
    pub gpu_buffer_bytes: Option<u64>,
    /// Pixels shaded (covered), when the backend reports them.
    pub pixels_shaded: Option<u64>,
    /// What only this backend measures; its `Display` is what `--stats` prints.
    pub detail: BackendStats,
}

impl RenderStats {
    /// GPU time of all passes.
    pub fn gpu_nanoseconds(&self) -> f64 {
        self.passes.iter().map(|(_, ns)| ns).sum()
    }
}

/// Backend-specific statistics.
#[derive(Clone, Debug, PartialEq)]
pub enum BackendStats {
    Compute(FrameStats),
    VkGraphics(GraphicsStats),
    Reference(ReferenceStats),
}

impl fmt::Display for BackendStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BackendStats::Compute(s) => s.fmt(f),
            BackendStats::VkGraphics(s) => s.fmt(f),
            BackendStats::Reference(s) => s.fmt(f),
        }
    }
}
