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

impl BackendStats {
    /// The backend's counters by name (for `--stats-json`): what was culled, clipped,
    /// binned and shaded.
    pub fn counts(&self) -> Vec<(&'static str, u64)> {
        match self {
            BackendStats::Compute(s) => vec![
                ("triangles_in", s.triangles_in),
                ("chunks", u64::from(s.chunks)),
                ("triangles_clipped", s.triangles_clipped),
                ("clipped_pieces", s.clipped_pieces),
                ("culled_zero_area", s.culled_zero_area),
                ("culled_back_facing", s.culled_back_facing),
                (
                    "hidden_back_faces_culled",
                    u64::from(s.hidden_back_faces_culled),
                ),
                ("culled_off_screen", s.culled_off_screen),
                ("culled_no_pixel_centre", s.culled_no_pixel_centre),
                ("tiles_total", s.tiles_total),
                ("tiles_touched", s.tiles_touched),
                ("tile_list_entries", s.tile_list_entries),
                ("entries_passed_over", s.entries_passed_over),
                ("pixels_shaded", s.pixels_shaded),
                ("retries", u64::from(s.retries)),
                ("gpu_buffer_bytes", s.gpu_buffer_bytes),
            ],
            BackendStats::VkGraphics(s) => vec![("triangles_in", s.triangles)],
            BackendStats::Reference(s) => vec![("triangles_in", s.triangles)],
        }
    }
}
