//! Measuring: every case of a sweep on every backend, then its errors.
//!
//! Per case and backend: one warm-up frame (lavapipe compiles the kernels of a new
//! specialization then), `frames` timed frames (GPU time per pass from timestamp
//! queries, wall time of the render call), then one untimed frame that also keeps the
//! linear colour and visibility, compared with the analytic truth (analytic cases) and
//! the f64 reference (cases within the reference thresholds, rendered once per case).

use super::machine::Machine;
use super::peers::{run_peers, PeersConfig};
use super::plan::{Case, SceneSpec, Sweep};
use super::results::pass_costs;
use super::results::{
    BackendResult, CaseResult, ErrorSummary, PassSpread, Report, RunInfo, Spread,
};
use super::scenes::{scene_spec_key, SceneBuilder};
use crate::backend::{self, Backend, BackendConfig, BackendKind, BackendStats, RenderStats};
use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions};
use std::path::PathBuf;
use std::time::Instant;

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct RunConfig {
    pub sweep: Sweep,
    pub meshes_dir: PathBuf,
    /// True when the meshes were named by `--scenes` (a missing one is an error);
    /// otherwise missing preset meshes are skipped with a note.
    pub scenes_explicit: bool,
    pub renderer: BackendConfig,
    pub graphics: bool,
    pub reference: bool,
    /// Run the peer renderers on every scene-file case (`--peers`).
    pub peers: Option<PeersConfig>,
    /// Show a progress bar on stderr (indicatif hides it when stderr is no terminal).
    pub progress: bool,
}

/// The cases whose meshes exist, and notes about those that do not.
pub fn resolve_cases(config: &RunConfig) -> Result<(Vec<Case>, Vec<String>)> {
    let builder = SceneBuilder::new(&config.meshes_dir);
    let mut missing: Vec<String> = Vec::new();
    for name in &config.sweep.meshes {
        if !builder.mesh_path(name).is_file() {
            missing.push(name.clone());
        }
    }
    if !missing.is_empty() && config.scenes_explicit {
        return Err(Error::invalid(format!(
            "--scenes: no {} in {} (set the folder with --meshes)",
            missing
                .iter()
                .map(|m| format!("{m}.obj"))
                .collect::<Vec<_>>()
                .join(", "),
            config.meshes_dir.display()
        )));
    }
    let mut sweep = config.sweep.clone();
    sweep.meshes.retain(|m| !missing.contains(m));
    let notes = missing
        .iter()
        .map(|m| {
            format!(
                "skipped mesh {m}: {} not found (--meshes)",
                builder.mesh_path(m).display()
            )
        })
        .collect();
    Ok((sweep.cases(), notes))
}

/// Reads a `VmHWM`-style line (`kB`) of /proc/self/status, in bytes.
fn proc_status_bytes(key: &str) -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_status_kb(&text, key)
}

pub(crate) fn parse_status_kb(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line
        .trim_start_matches(key)
        .trim_start_matches(':')
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// Resets the process' peak RSS to its current RSS (Linux 4.0+); false when refused.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

fn options_plain(case: &Case) -> RenderOptions {
    RenderOptions::new(case.width, case.height)
}

fn options_full(case: &Case) -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(case.width, case.height)
    }
}

/// Frames with a timestamp after every pass, for the per-pass breakdown: half the timed
/// frames, at least three.
fn pass_frames(frames: u32) -> u32 {
    frames.div_ceil(2).max(3)
}

/// Warm-up, timed frames (GPU time from timestamps at the frame's start and end only),
/// frames timed pass by pass (their per-pass times replace the one whole-frame timing:
/// on lavapipe each extra timestamp costs about 0.1 ms, so these sum to more than the
/// frame's GPU time; and the compute backend runs shade as a pass of its own in them,
/// where a timed frame shades inside raster) and the frame used for the error metrics
/// (which keeps its visibility, so shade is a pass of its own there too; the image is
/// the same bytes either way, tests/shade_in_raster.rs).
fn measure(
    backend: &mut dyn Backend,
    scene: &crate::scene::Scene,
    case: &Case,
    frames: u32,
) -> Result<(BackendResult, Frame)> {
    let runs = time_frames(backend, scene, case, frames)?;
    let timed_passes = RenderOptions {
        time_passes: true,
        ..options_plain(case)
    };
    let mut pass_runs: Vec<RenderStats> = Vec::new();
    for _ in 0..pass_frames(frames) {
        pass_runs.push(backend.render(scene, &timed_passes)?.1);
    }
    let (frame, _) = backend.render(scene, &options_full(case))?;
    let mut result = summarize(&runs);
    result.passes = summarize(&pass_runs).passes;
    Ok((result, frame))
}

/// The stats of `frames` timed frames of `case` (at least one) after one warm-up frame.
fn time_frames(
    backend: &mut dyn Backend,
    scene: &crate::scene::Scene,
    case: &Case,
    frames: u32,
) -> Result<Vec<RenderStats>> {
    backend.render(scene, &options_plain(case))?;
    let mut runs: Vec<RenderStats> = Vec::with_capacity(frames as usize);
    for _ in 0..frames.max(1) {
        runs.push(backend.render(scene, &options_plain(case))?.1);
    }
    Ok(runs)
}

/// Spreads of the GPU, per-pass and wall times of `runs` (passes matched by name, in
/// the first run's order).
pub fn summarize(runs: &[RenderStats]) -> BackendResult {
    let gpu: Vec<f64> = runs.iter().map(|r| r.gpu_nanoseconds() / 1e6).collect();
    let wall: Vec<f64> = runs.iter().map(|r| r.wall_seconds * 1e3).collect();
    let names: Vec<String> = runs
        .first()
        .map(|r| r.passes.iter().map(|(n, _)| n.clone()).collect())
        .unwrap_or_default();
    let passes = names
        .into_iter()
        .map(|name| {
            let values: Vec<f64> = runs
                .iter()
                .map(|r| {
                    r.passes
                        .iter()
                        .filter(|(n, _)| *n == name)
                        .map(|(_, ns)| ns / 1e6)
                        .sum()
                })
                .collect();
            PassSpread {
                name,
                ms: Spread::of(&values),
            }
        })
        .collect();
    // The compute backend's statistics of the last run (the other backends have none).
    let compute = runs.last().and_then(|r| match &r.detail {
        BackendStats::Compute(f) => Some(f),
        _ => None,
    });
    let gpu_ms = Spread::of(&gpu);
    let wall_ms = Spread::of(&wall);
    BackendResult {
        host_overhead_ms: wall_ms.median - gpu_ms.median,
        gpu_ms,
        passes,
        wall_ms,
        gpu_buffer_bytes: runs.last().and_then(|r| r.gpu_buffer_bytes),
        pixels_shaded: runs.last().and_then(|r| r.pixels_shaded),
        triangles_in: compute.map(|f| f.triangles_in),
        hidden_back_faces_culled: compute.map(|f| f.hidden_back_faces_culled),
    }
}

fn compare(a: &Frame, b: &Frame) -> Option<ErrorSummary> {
    crate::metrics::compare(a, b)
        .ok()
        .map(|m| ErrorSummary::from(&m))
}

/// `YYYY-MM-DDTHH:MM:SSZ` of a Unix time.
pub fn utc_date(unix_seconds: u64) -> String {
    let days = (unix_seconds / 86_400) as i64;
    let secs = unix_seconds % 86_400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

fn progress_bar(len: usize, show: bool) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Runs every case of `config` and returns what was measured.
pub fn run(config: &RunConfig) -> Result<Report> {
    let started = Instant::now();
    let (cases, mut notes) = resolve_cases(config)?;
    if cases.is_empty() {
        return Err(Error::invalid(
            "the sweep has no cases (an axis is empty or every mesh is missing)",
        ));
    }
    let sweep = &config.sweep;
    let mut compute = backend::open(BackendKind::Compute, &config.renderer)?;
    let (mut graphics, graphics_unavailable) = if config.graphics {
        match backend::open(BackendKind::VkGraphics, &config.renderer) {
            Ok(g) => (Some(g), None),
            Err(e) => (
                None,
                Some(format!("the vk-graphics baseline could not start: {e}")),
            ),
        }
    } else {
        (None, Some(String::from("turned off (--no-graphics)")))
    };
    let mut builder = SceneBuilder::new(&config.meshes_dir);
    let per_case_rss = reset_peak_rss();
    notes.push(String::from(
        "upload is not timed separately: host_overhead_ms = median wall − median GPU time \
         covers upload, submission, readback and host-side packing",
    ));
    notes.push(String::from(
        "gpu_buffer_bytes: the buffers one compute frame allocates (FrameStats); the \
         graphics baseline does not report its own",
    ));
    notes.push(String::from(
        "vk-graphics GPU time = its draw pass + its readback copy (attachments to \
         host-visible buffers; the compute kernels write there directly); \
         gpu_ratio_draw_only compares with the draw pass alone",
    ));
    notes.push(format!(
        "f64 reference rendered only for cases with at most {} triangles and {} pixels{}",
        sweep.reference_max_triangles,
        sweep.reference_max_pixels,
        if config.reference {
            ""
        } else {
            " (turned off: --no-reference)"
        }
    ));
    notes.push(if per_case_rss {
        String::from("peak RSS (VmHWM) is reset before each case via /proc/self/clear_refs")
    } else {
        String::from("peak RSS (VmHWM) could not be reset: each value is the process peak so far")
    });

    let bar = progress_bar(cases.len(), config.progress);
    let mut results = Vec::with_capacity(cases.len());
    for case in &cases {
        bar.set_message(case.id());
        if per_case_rss {
            reset_peak_rss();
        }
        let built = match builder.build(case) {
            Ok(b) => b,
            Err(e) => {
                let mut r = CaseResult::empty(case, 0);
                r.errors.push(format!("scene: {e}"));
                results.push(r);
                bar.inc(1);
                continue;
            }
        };
        let triangles = built.scene.triangle_count() as u64;
        let mut r = CaseResult::empty(case, triangles);
        r.vertices = built
            .scene
            .instances
            .iter()
            .map(|i| i.mesh.positions_object.len() as u64)
            .sum();
        r.peak_rss_per_case = per_case_rss;

        let compute_frame = match measure(compute.as_mut(), &built.scene, case, sweep.frames) {
            Ok((res, frame)) => {
                r.compute = Some(res);
                Some(frame)
            }
            Err(e) => {
                r.errors.push(format!("compute: {e}"));
                None
            }
        };
        let graphics_frame = match graphics.as_mut() {
            Some(g) => match measure(g.as_mut(), &built.scene, case, sweep.frames) {
                Ok((res, frame)) => {
                    r.graphics = Some(res);
                    Some(frame)
                }
                Err(crate::Error::Unsupported(why)) => {
                    // Not a failure: the baseline lacks a feature the case uses.
                    notes.push(format!("{}: no vk-graphics baseline: {why}", case.id()));
                    None
                }
                Err(e) => {
                    r.errors.push(format!("graphics: {e}"));
                    None
                }
            },
            None => None,
        };
        if let Some(c) = &r.compute {
            (r.pass_costs, r.shade_ns_per_covered_pixel) =
                pass_costs(c, r.vertices, triangles, case.pixels());
        }
        if let (Some(c), Some(g)) = (&r.compute, &r.graphics) {
            r.gpu_ratio = Some(c.gpu_ms.median / g.gpu_ms.median).filter(|x| x.is_finite());
            r.wall_ratio = Some(c.wall_ms.median / g.wall_ms.median).filter(|x| x.is_finite());
            r.gpu_ratio_draw_only = g
                .passes
                .iter()
                .find(|p| p.name == "draw")
                .map(|p| c.gpu_ms.median / p.ms.median)
                .filter(|x| x.is_finite());
        }

        if let Some(truth) = &built.truth {
            match crate::analytic::render(truth, &options_full(case)) {
                Ok(t) => {
                    r.model_error = compute_frame.as_ref().and_then(|f| compare(f, &t));
                    r.graphics_model_error = graphics_frame.as_ref().and_then(|f| compare(f, &t));
                }
                Err(e) => r.errors.push(format!("analytic truth: {e}")),
            }
        }
        if !config.reference {
            r.reference_skipped = Some(String::from("--no-reference"));
        } else if !sweep.reference_wanted(case, triangles) {
            r.reference_skipped = Some(format!(
                "above the reference threshold ({} triangles, {} pixels)",
                sweep.reference_max_triangles, sweep.reference_max_pixels
            ));
        } else if compute_frame.is_some() || graphics_frame.is_some() {
            let t0 = Instant::now();
            match crate::reference::render(&built.scene, &options_full(case)) {
                Ok(reference) => {
                    r.reference_seconds = Some(t0.elapsed().as_secs_f64());
                    r.implementation_error =
                        compute_frame.as_ref().and_then(|f| compare(f, &reference));
                    r.graphics_error = graphics_frame.as_ref().and_then(|f| compare(f, &reference));
                }
                Err(e) => r.errors.push(format!("reference: {e}")),
            }
        }
        r.peak_rss_bytes = proc_status_bytes("VmHWM");
        // After the peak RSS is read: the key builds the scene's arrays once more.
        match scene_spec_key(&built.scene, case.width, case.height) {
            Ok(key) => r.spec_key = Some(key),
            Err(e) => r.errors.push(format!("specialization key: {e}")),
        }
        if let (Some(peers), SceneSpec::File { path }) = (&config.peers, &case.scene) {
            bar.set_message(format!("{}: peers", case.id()));
            let stem = case.scene.to_string();
            let mut retime = || {
                time_frames(compute.as_mut(), &built.scene, case, sweep.frames)
                    .ok()
                    .map(|runs| summarize(&runs).gpu_ms.median)
            };
            r.peers = Some(run_peers(
                peers,
                path,
                &stem,
                r.compute.as_ref(),
                &mut retime,
            ));
        }
        results.push(r);
        bar.inc(1);
    }
    bar.finish_and_clear();

    notes.extend(builder.warnings.iter().cloned());
    if config.renderer.validation {
        let mut messages = compute.validation_messages();
        if let Some(g) = &graphics {
            messages.extend(g.validation_messages());
        }
        if !messages.is_empty() {
            notes.push(format!(
                "validation layer: {} messages, first: {}",
                messages.len(),
                messages[0]
            ));
        }
    }
    if cases
        .iter()
        .any(|c| matches!(c.scene, SceneSpec::Analytic { .. }))
    {
        notes.push(String::from(
            "analytic shapes: unit sphere and torus (R 1, r 0.35) tessellated by \
             analytic::tessellate; model error = compute vs the ray-cast truth",
        ));
    }
    if config.peers.is_some() {
        notes.push(String::from(
            "peers: pyvista ms = one VTK Render() + glFinish, mesh already uploaded (compare \
             with gpu ms: frame/pyvista); pyvista proc s = its process start (interpreter \
             included) to the first frame read back; f3d proc s = one whole `f3d --output` \
             process (Xvfb start excluded); tileshade proc s = one whole `tileshade render \
             --scene FILE -o PNG` process (median of the runs after the first, cold = the \
             first), PNG written",
        ));
    }
    let machine = Machine::detect(compute.device());
    notes.push(format!(
        "per-pass cost: median pass time / items (vertex: ns per vertex; setup, clip, bin_*: \
         ns per input triangle; clear, raster, shade: ns per image pixel; shade also per \
         covered pixel); lane-op rate {} (cores × 32-bit SIMD lanes of the device name × \
         cpu MHz of the first core): 1 ns per item = {} lane-ops per item at that rate",
        machine.lane_ops_summary(),
        machine
            .lane_ops_per_second
            .map(|r| format!("{:.1}", r / 1e9))
            .unwrap_or_else(|| String::from("?"))
    ));
    let info = RunInfo {
        date: utc_date(
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
        ),
        // A sweep of scene files (`--scene`) has no preset: the files are its cases.
        preset: if sweep.scene_file_cases.is_empty() {
            format!("{:?}", sweep.preset).to_lowercase()
        } else {
            "scene-file".into()
        },
        design: format!("{:?}", sweep.design),
        compute_device: compute.device().to_string(),
        graphics_device: graphics.as_ref().map(|g| g.device().to_string()),
        graphics_unavailable,
        frames_per_case: sweep.frames.max(1),
        warmup_frames: 1,
        reference_max_triangles: sweep.reference_max_triangles,
        reference_max_pixels: sweep.reference_max_pixels,
        cpu_cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        cpu_model: machine.cpu_model.clone(),
        machine,
        lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
        core_keeper_threads: crate::gpu::core_keeper_threads(),
        build: String::from(if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }),
        total_seconds: started.elapsed().as_secs_f64(),
        peak_rss_bytes: results.iter().filter_map(|r| r.peak_rss_bytes).max(),
        notes,
    };
    Ok(Report {
        info,
        cases: results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_utc() {
        assert_eq!(utc_date(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_date(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_date(1_700_000_000), "2023-11-14T22:13:20Z");
    }

    #[test]
    fn status_lines_parse() {
        let text = "Name:\tx\nVmHWM:\t  123456 kB\nVmRSS:\t 1000 kB\n";
        assert_eq!(parse_status_kb(text, "VmHWM"), Some(123_456 * 1024));
        assert_eq!(parse_status_kb(text, "VmSwap"), None);
    }

    #[test]
    fn summaries_of_runs() {
        let run = |a: f64, b: f64, wall: f64| RenderStats {
            passes: vec![("vertex".into(), a * 1e6), ("shade".into(), b * 1e6)],
            wall_seconds: wall / 1e3,
            gpu_buffer_bytes: Some(4096),
            pixels_shaded: Some(10),
            detail: crate::backend::BackendStats::Reference(Default::default()),
        };
        let s = summarize(&[run(1.0, 2.0, 5.0), run(3.0, 4.0, 9.0), run(2.0, 3.0, 7.0)]);
        assert_eq!(s.gpu_ms.median, 5.0);
        assert_eq!((s.gpu_ms.min, s.gpu_ms.max), (3.0, 7.0));
        assert_eq!(s.passes.len(), 2);
        assert_eq!(s.passes[1].name, "shade");
        assert_eq!(s.passes[1].ms.median, 3.0);
        assert_eq!(s.wall_ms.median, 7.0);
        assert_eq!(s.host_overhead_ms, 2.0);
        assert_eq!(s.gpu_buffer_bytes, Some(4096));
        assert_eq!(s.triangles_in, None);
        let mut compute = run(1.0, 1.0, 3.0);
        compute.detail = crate::backend::BackendStats::Compute(crate::raster::FrameStats {
            triangles_in: 321,
            ..Default::default()
        });
        assert_eq!(summarize(&[compute]).triangles_in, Some(321));
        let spread = Spread::of(&[0.0, 10.0]);
        assert_eq!((spread.p10, spread.p90, spread.median), (1.0, 9.0, 5.0));
    }
}
