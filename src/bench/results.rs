//! What a benchmark run found: plain data, written by the report writers and charts.

use super::machine::Machine;
use super::peers::PeerResult;
use super::plan::{Case, Terms};
use crate::metrics::Metrics;
use crate::scene::ShadingModel;
use serde::Serialize;

/// Summary of repeated measurements (milliseconds unless said otherwise).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    pub median: f64,
    pub min: f64,
    pub max: f64,
    pub p10: f64,
    pub p90: f64,
    pub samples: usize,
}

/// Linear-interpolated percentile `q` (0–1) of sorted values.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let pos = q * (n - 1) as f64;
            let lo = pos.floor() as usize;
            let hi = pos.ceil() as usize;
            sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
        }
    }
}

impl Spread {
    /// The spread of `values` (NaN everywhere when empty).
    pub fn of(values: &[f64]) -> Spread {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        Spread {
            median: percentile(&v, 0.5),
            min: v.first().copied().unwrap_or(f64::NAN),
            max: v.last().copied().unwrap_or(f64::NAN),
            p10: percentile(&v, 0.1),
            p90: percentile(&v, 0.9),
            samples: v.len(),
        }
    }
}

/// GPU time of one pass over the timed frames.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassSpread {
    pub name: String,
    pub ms: Spread,
}

/// One backend on one case.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BackendResult {
    /// Sum of the GPU pass times (timestamp queries), per frame.
    pub gpu_ms: Spread,
    pub passes: Vec<PassSpread>,
    /// Wall time of the whole render call (upload, submission, passes, readback).
    pub wall_ms: Spread,
    /// Median wall time minus median GPU time: upload, submission, readback and host work.
    pub host_overhead_ms: f64,
    /// Bytes of GPU buffers of one frame (when the backend reports them).
    pub gpu_buffer_bytes: Option<u64>,
    pub pixels_shaded: Option<u64>,
    /// Triangles the frame took in (compute backend's `FrameStats::triangles_in`).
    pub triangles_in: Option<u64>,
    /// The compute frame culled the back faces because none can be seen
    /// (`FrameStats::hidden_back_faces_culled`).
    pub hidden_back_faces_culled: Option<bool>,
}

/// One compute pass's median time divided by the items it works on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassCost {
    pub name: String,
    /// What the time is divided by: `vertex`, `triangle` (input triangles) or `pixel`
    /// (image pixels).
    pub per: &'static str,
    pub items: u64,
    /// Median pass time in nanoseconds / `items`.
    pub ns_per_item: f64,
}

/// What a compute pass's time is divided by: vertices for `vertex`; image pixels for
/// `clear`, `raster` and `shade`; input triangles for the others (`setup`, `clip`,
/// `bin_scan`, `bin_scatter`).
pub fn pass_unit(name: &str) -> &'static str {
    match name {
        "vertex" => "vertex",
        "clear" | "raster" | "shade" => "pixel",
        _ => "triangle",
    }
}

/// Median ns per item of every pass of `b`, and of `shade` per covered pixel
/// (`pixels_shaded`). Passes with no items are left out.
pub fn pass_costs(
    b: &BackendResult,
    vertices: u64,
    triangles: u64,
    pixels: u64,
) -> (Vec<PassCost>, Option<f64>) {
    let triangles = b.triangles_in.unwrap_or(triangles);
    let costs = b
        .passes
        .iter()
        .filter_map(|p| {
            let per = pass_unit(&p.name);
            let items = match per {
                "vertex" => vertices,
                "pixel" => pixels,
                _ => triangles,
            };
            (items > 0 && p.ms.median.is_finite()).then(|| PassCost {
                name: p.name.clone(),
                per,
                items,
                ns_per_item: p.ms.median * 1e6 / items as f64,
            })
        })
        .collect();
    let covered = b
        .passes
        .iter()
        .find(|p| p.name == "shade")
        .zip(b.pixels_shaded.filter(|&n| n > 0))
        .map(|(p, n)| p.ms.median * 1e6 / n as f64)
        .filter(|v| v.is_finite());
    (costs, covered)
}

/// The error of one image against another (see [`crate::metrics`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorSummary {
    /// Largest 8-bit channel difference.
    pub max_abs: u8,
    pub mean_abs: f64,
    /// RMSE over 8-bit values, in levels.
    pub rmse: f64,
    /// `20 log10(255 / rmse)`; infinite (JSON `null`) when equal.
    pub psnr_db: f64,
    /// Share of pixels with a channel more than one level off.
    pub share_over_one_level: f64,
    /// Pixels covered in one image and not the other (when both kept visibility).
    pub coverage_mismatches: Option<usize>,
    /// NaN pixels in the measured image's linear colour (when it kept it).
    pub nan_pixels: Option<usize>,
}

impl From<&Metrics> for ErrorSummary {
    fn from(m: &Metrics) -> Self {
        ErrorSummary {
            max_abs: m.rgba8.max_abs,
            mean_abs: m.rgba8.mean_abs,
            rmse: m.rgba8.rmse,
            psnr_db: m.rgba8.psnr_db,
            share_over_one_level: m.rgba8.share_over_one_level,
            coverage_mismatches: m.visibility.as_ref().map(|v| v.coverage_mismatches),
            nan_pixels: m.linear.as_ref().map(|l| l.nan_pixels_a),
        }
    }
}

/// Everything measured for one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    pub id: String,
    pub scene: String,
    pub analytic: bool,
    pub triangles: u64,
    /// Vertices of the scene's meshes (what the `vertex` pass transforms).
    pub vertices: u64,
    pub shading: ShadingModel,
    pub width: u32,
    pub height: u32,
    pub pixels: u64,
    pub lights: u32,
    pub terms: Terms,
    /// `None` when the case could not be rendered (see `errors`).
    pub compute: Option<BackendResult>,
    pub graphics: Option<BackendResult>,
    /// The compute passes' median time per item (see [`pass_unit`]).
    pub pass_costs: Vec<PassCost>,
    /// The compute `shade` pass's median ns per covered (shaded) pixel.
    pub shade_ns_per_covered_pixel: Option<f64>,
    /// The compute kernels' specialization of this case's scene (see
    /// [`super::scenes::spec_key`]).
    pub spec_key: Option<String>,
    /// Peer renderers and tileshade's whole process on this scene file (`--peers`).
    pub peers: Option<PeerResult>,
    /// compute / graphics of the median GPU times.
    pub gpu_ratio: Option<f64>,
    /// compute / graphics of the median GPU times, the graphics side without its
    /// readback copy (its `draw` pass only).
    pub gpu_ratio_draw_only: Option<f64>,
    /// compute / graphics of the median wall times.
    pub wall_ratio: Option<f64>,
    /// Compute vs the analytic ray-cast truth: what the tessellation and the shading
    /// model cost (analytic cases only).
    pub model_error: Option<ErrorSummary>,
    /// Compute vs the f64 reference: the implementation's own error.
    pub implementation_error: Option<ErrorSummary>,
    /// Graphics baseline vs the f64 reference.
    pub graphics_error: Option<ErrorSummary>,
    /// Graphics baseline vs the analytic truth (analytic cases only).
    pub graphics_model_error: Option<ErrorSummary>,
    /// Why no reference was rendered, when none was.
    pub reference_skipped: Option<String>,
    /// Wall time of the f64 reference render, seconds.
    pub reference_seconds: Option<f64>,
    /// Peak resident memory of the process during this case (VmHWM, reset per case
    /// when the kernel allows; otherwise the process peak so far).
    pub peak_rss_bytes: Option<u64>,
    /// Whether `peak_rss_bytes` was reset for this case.
    pub peak_rss_per_case: bool,
    /// Failures of this case (the run goes on).
    pub errors: Vec<String>,
}

impl CaseResult {
    /// A result with the case's description and nothing measured yet.
    pub fn empty(case: &Case, triangles: u64) -> Self {
        CaseResult {
            id: case.id(),
            scene: case.scene.to_string(),
            analytic: case.scene.is_analytic(),
            triangles,
            vertices: 0,
            shading: case.shading,
            width: case.width,
            height: case.height,
            pixels: case.pixels(),
            lights: case.lights,
            terms: case.terms,
            compute: None,
            graphics: None,
            pass_costs: Vec::new(),
            shade_ns_per_covered_pixel: None,
            spec_key: None,
            peers: None,
            gpu_ratio: None,
            gpu_ratio_draw_only: None,
            wall_ratio: None,
            model_error: None,
            implementation_error: None,
            graphics_error: None,
            graphics_model_error: None,
            reference_skipped: None,
            reference_seconds: None,
            peak_rss_bytes: None,
            peak_rss_per_case: false,
            errors: Vec::new(),
        }
    }

    /// tileshade's GPU frame beside the peers, ms: its best round of the frame comparison with
    /// PyVista, or (without PyVista, so without rounds) the case's own median.
    pub fn peer_frame_ms(&self) -> Option<f64> {
        self.peers
            .as_ref()
            .and_then(|p| p.tileshade_frame_ms())
            .or(self.compute.as_ref().map(|b| b.gpu_ms.median))
    }
}

/// Where and how a run was made.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RunInfo {
    /// UTC, `YYYY-MM-DDTHH:MM:SSZ`.
    pub date: String,
    pub preset: String,
    pub design: String,
    pub compute_device: String,
    /// The graphics baseline's device, or why there is no baseline.
    pub graphics_device: Option<String>,
    pub graphics_unavailable: Option<String>,
    pub frames_per_case: u32,
    pub warmup_frames: u32,
    pub reference_max_triangles: u64,
    pub reference_max_pixels: u64,
    pub cpu_cores: usize,
    pub cpu_model: String,
    /// CPU flags, clock, SIMD lanes, lane-operation rate and Mesa version.
    pub machine: Machine,
    pub lp_num_threads: Option<String>,
    /// Threads that kept the CPU device's cores running while frames were in flight
    /// (`TILESHADE_KEEP_CORES_AWAKE`; 0: off, or not a CPU device).
    pub core_keeper_threads: usize,
    pub build: String,
    pub total_seconds: f64,
    /// Process peak resident memory over the whole run.
    pub peak_rss_bytes: Option<u64>,
    /// What is and is not measured, loader warnings, skipped meshes.
    pub notes: Vec<String>,
}

/// A whole run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Report {
    pub info: RunInfo,
    pub cases: Vec<CaseResult>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pass_costs_divide_by_their_items() {
        let pass = |name: &str, ms: f64| PassSpread {
            name: name.into(),
            ms: Spread::of(&[ms]),
        };
        let b = BackendResult {
            passes: vec![
                pass("vertex", 1.0),
                pass("setup", 2.0),
                pass("bin_scan", 0.5),
                pass("clear", 0.1),
                pass("shade", 4.0),
            ],
            pixels_shaded: Some(2_000),
            triangles_in: Some(4_000),
            ..BackendResult::default()
        };
        // 1 ms over 500 vertices = 2000 ns; 2 ms over 4000 triangles (triangles_in wins
        // over the scene's count) = 500 ns; 4 ms over 10,000 pixels = 400 ns, over 2000
        // covered ones = 2000 ns.
        let (costs, covered) = pass_costs(&b, 500, 999, 10_000);
        let got: Vec<(&str, &str, u64, f64)> = costs
            .iter()
            .map(|c| (c.name.as_str(), c.per, c.items, c.ns_per_item))
            .collect();
        assert_eq!(
            got,
            [
                ("vertex", "vertex", 500, 2000.0),
                ("setup", "triangle", 4000, 500.0),
                ("bin_scan", "triangle", 4000, 125.0),
                ("clear", "pixel", 10_000, 10.0),
                ("shade", "pixel", 10_000, 400.0),
            ]
        );
        assert_eq!(covered, Some(2000.0));
        // Nothing covered, no vertices: those costs are left out.
        let empty = BackendResult {
            pixels_shaded: Some(0),
            ..b
        };
        let (costs, covered) = pass_costs(&empty, 0, 10, 10);
        assert!(costs.iter().all(|c| c.name != "vertex"));
        assert_eq!(covered, None);
    }
}
