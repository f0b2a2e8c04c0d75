//! What one frame did: GPU time per pass and the counts of each skip.

use crate::gpu::PassTiming;
use std::fmt;

/// Per-frame statistics (`tileshade render --stats`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub passes: Vec<PassTiming>,
    pub triangles_in: u64,
    /// Chunks the frame was split into (1 unless a buffer would exceed the device limit).
    pub chunks: u32,
    pub triangles_clipped: u64,
    pub clipped_pieces: u64,
    pub culled_zero_area: u64,
    pub culled_back_facing: u64,
    /// The back faces were culled although the scene does not ask to: every mesh closes a
    /// solid seen from outside, so none can show (`RenderOptions::cull_hidden_back_faces`).
    pub hidden_back_faces_culled: bool,
    pub culled_off_screen: u64,
    /// Triangles (or clipped pieces) whose box holds no pixel centre.
    pub culled_no_pixel_centre: u64,
    pub tiles_total: u64,
    pub tiles_touched: u64,
    pub tile_list_entries: u64,
    /// Of those, entries raster passed over by their depth level: behind everything their
    /// tile kept, their records were not read.
    pub entries_passed_over: u64,
    pub pixels_shaded: u64,
    /// Frames re-run because a tile-list or piece buffer was too small (then grown).
    pub retries: u32,
    /// Wall time of the whole render call, upload and readback included.
    pub wall_seconds: f64,
    /// Host time spent creating the frame's buffers and copying the scene into them
    /// (last run of the frame).
    pub upload_seconds: f64,
    /// Host time spent copying the image (and extra outputs) back.
    pub readback_seconds: f64,
    /// Bytes of the GPU buffers the (last run of the) frame allocated.
    pub gpu_buffer_bytes: u64,
    /// Bytes of those buffers that are texture texels (0 without textures).
    pub texture_bytes: u64,
}

impl FrameStats {
    /// Sum of the pass times.
    pub fn gpu_nanoseconds(&self) -> f64 {
        self.passes.iter().map(|p| p.nanoseconds).sum()
    }
}

impl fmt::Display for FrameStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "device: {}  image: {}x{}",
            self.device, self.width, self.height
        )?;
        writeln!(f, "GPU time per pass:")?;
        for p in &self.passes {
            writeln!(f, "  {:<12} {:>10.3} ms", p.name, p.nanoseconds / 1e6)?;
        }
        writeln!(
            f,
            "  {:<12} {:>10.3} ms",
            "total",
            self.gpu_nanoseconds() / 1e6
        )?;
        writeln!(
            f,
            "wall time: {:.3} ms (buffers and upload {:.3} ms, readback {:.3} ms)",
            self.wall_seconds * 1e3,
            self.upload_seconds * 1e3,
            self.readback_seconds * 1e3
        )?;
        writeln!(
            f,
            "triangles: {} in, {} clipped (into {} pieces), culled: {} zero-area, {} back-facing, {} off-screen, {} between pixel centres",
            self.triangles_in,
            self.triangles_clipped,
            self.clipped_pieces,
            self.culled_zero_area,
            self.culled_back_facing,
            self.culled_off_screen,
            self.culled_no_pixel_centre
        )?;
        if self.hidden_back_faces_culled {
            writeln!(
                f,
                "back faces: culled, none can be seen (every mesh closes a solid seen from outside)"
            )?;
        }
        if self.chunks > 1 {
            writeln!(
                f,
                "chunks: {} (the scene exceeds one storage buffer of this device)",
                self.chunks
            )?;
        }
        writeln!(
            f,
            "tiles: {} of {} touched, {} tile-list entries ({} passed over by depth level)",
            self.tiles_touched, self.tiles_total, self.tile_list_entries, self.entries_passed_over
        )?;
        if self.texture_bytes > 0 {
            writeln!(
                f,
                "textures: {} bytes ({:.2} MiB) of GPU memory",
                self.texture_bytes,
                self.texture_bytes as f64 / (1024.0 * 1024.0)
            )?;
        }
        write!(f, "pixels shaded: {}", self.pixels_shaded)?;
        if self.retries > 0 {
            write!(f, "\nretries after growing buffers: {}", self.retries)?;
        }
        Ok(())
    }
}
