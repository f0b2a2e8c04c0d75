//! The report writers: a table for stdout, CSV and JSON files (written atomically).

use super::peers::FrameRound;
use super::plan::shading_name;
use super::results::{pass_unit, CaseResult, ErrorSummary, Report};
use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

pub use crate::atomic_file::write_atomically;

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v.is_infinite() {
        String::from(if v > 0.0 { "inf" } else { "-inf" })
    } else {
        format!("{v:.6}")
    }
}

fn optnum(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

/// The pass names over all cases, in first-seen order.
fn pass_names(report: &Report) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for c in &report.cases {
        for b in [&c.compute, &c.graphics].into_iter().flatten() {
            for p in &b.passes {
                if !names.contains(&p.name) {
                    names.push(p.name.clone());
                }
            }
        }
    }
    names
}

/// The compute passes with a per-item cost over all cases, in first-seen order.
fn cost_names(report: &Report) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for c in &report.cases {
        for p in &c.pass_costs {
            if !names.contains(&p.name) {
                names.push(p.name.clone());
            }
        }
    }
    names
}

const PEER_COLUMNS: [&str; 15] = [
    "tileshade_proc_s_median",
    "tileshade_proc_s_cold",
    "tileshade_frame_ms_best",
    "pyvista_frame_ms_best",
    "frame_rounds",
    "pyvista_frame_ms_median",
    "pyvista_proc_s",
    "f3d_proc_s_median",
    "ratio_frame_over_pyvista",
    "ratio_wall_over_pyvista",
    "ratio_proc_over_pyvista",
    "ratio_proc_over_f3d",
    "pyvista_version",
    "f3d_version",
    "peer_notes",
];

fn peer_cells(c: &CaseResult) -> Vec<String> {
    let Some(p) = &c.peers else {
        return vec![String::new(); PEER_COLUMNS.len()];
    };
    vec![
        optnum(p.tileshade_proc_s.as_ref().map(|s| s.median)),
        optnum(p.tileshade_proc_cold_s),
        optnum(p.tileshade_frame_ms()),
        optnum(p.pyvista_frame_ms()),
        frame_rounds_cell(&p.frame_rounds),
        optnum(p.pyvista.as_ref().and_then(|v| v.median_ms)),
        optnum(p.pyvista.as_ref().map(|v| v.process_s)),
        optnum(p.f3d.as_ref().map(|f| f.median_s)),
        optnum(p.frame_over_pyvista),
        optnum(p.wall_over_pyvista),
        optnum(p.proc_over_pyvista),
        optnum(p.proc_over_f3d),
        opt(p.pyvista.as_ref().map(|v| v.pyvista_version.clone())),
        opt(p.f3d.as_ref().and_then(|f| f.f3d_version.clone())),
        p.notes.join("; "),
    ]
}

/// The rounds of the frame comparison as `tileshade/pyvista` medians (ms), `;`-separated.
fn frame_rounds_cell(rounds: &[FrameRound]) -> String {
    let value = |v: Option<f64>| v.map(|v| format!("{v:.2}")).unwrap_or_else(|| "-".into());
    rounds
        .iter()
        .map(|r| format!("{}/{}", value(r.tileshade_ms), value(r.pyvista_ms)))
        .collect::<Vec<_>>()
        .join("; ")
}

fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

const ERROR_COLUMNS: [&str; 5] = [
    "rmse",
    "psnr_db",
    "max_abs",
    "share_over_1",
    "coverage_mismatches",
];

fn error_cells(e: &Option<ErrorSummary>) -> Vec<String> {
    match e {
        None => vec![String::new(); ERROR_COLUMNS.len()],
        Some(e) => vec![
            num(e.rmse),
            num(e.psnr_db),
            e.max_abs.to_string(),
            num(e.share_over_one_level),
            opt(e.coverage_mismatches),
        ],
    }
}

/// One row per case; the header names every column. Times in milliseconds, errors in
/// 8-bit levels; empty cells where nothing was measured.
pub fn csv(report: &Report) -> String {
    let passes = pass_names(report);
    let mut header: Vec<String> = [
        "id",
        "scene",
        "analytic",
        "triangles",
        "shading",
        "width",
        "height",
        "pixels",
        "lights",
        "specular",
        "attenuation",
        "depth_cue",
        "vertices",
        "spec_key",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for b in ["compute", "graphics"] {
        for col in [
            "gpu_ms_median",
            "gpu_ms_min",
            "gpu_ms_max",
            "gpu_ms_p10",
            "gpu_ms_p90",
            "wall_ms_median",
            "host_overhead_ms",
            "gpu_buffer_bytes",
        ] {
            header.push(format!("{b}_{col}"));
        }
    }
    for p in &passes {
        header.push(format!("compute_pass_{p}_ms"));
    }
    for p in &passes {
        header.push(format!("graphics_pass_{p}_ms"));
    }
    let costs = cost_names(report);
    for p in &costs {
        header.push(format!("compute_pass_{p}_ns_per_{}", pass_unit(p)));
    }
    header.push("compute_shade_ns_per_covered_pixel".into());
    header.push("compute_triangles_in".into());
    header.push("compute_pixels_shaded".into());
    header.push("compute_hidden_back_faces_culled".into());
    for col in PEER_COLUMNS {
        header.push(col.into());
    }
    header.push("gpu_ratio_compute_over_graphics".into());
    header.push("gpu_ratio_compute_over_graphics_draw".into());
    header.push("wall_ratio_compute_over_graphics".into());
    for e in [
        "model_error",
        "implementation_error",
        "graphics_error",
        "graphics_model_error",
    ] {
        for col in ERROR_COLUMNS {
            header.push(format!("{e}_{col}"));
        }
    }
    for col in [
        "reference_seconds",
        "reference_skipped",
        "peak_rss_bytes",
        "errors",
    ] {
        header.push(col.into());
    }

    let mut out = header.join(",");
    out.push('\n');
    for c in &report.cases {
        let mut row: Vec<String> = vec![
            c.id.clone(),
            c.scene.clone(),
            c.analytic.to_string(),
            c.triangles.to_string(),
            shading_name(c.shading).into(),
            c.width.to_string(),
            c.height.to_string(),
            c.pixels.to_string(),
            c.lights.to_string(),
            c.terms.specular.to_string(),
            c.terms.attenuation.to_string(),
            c.terms.depth_cue.to_string(),
            c.vertices.to_string(),
            opt(c.spec_key.clone()),
        ];
        for b in [&c.compute, &c.graphics] {
            match b {
                Some(b) => row.extend([
                    num(b.gpu_ms.median),
                    num(b.gpu_ms.min),
                    num(b.gpu_ms.max),
                    num(b.gpu_ms.p10),
                    num(b.gpu_ms.p90),
                    num(b.wall_ms.median),
                    num(b.host_overhead_ms),
                    opt(b.gpu_buffer_bytes),
                ]),
                None => row.extend(vec![String::new(); 8]),
            }
        }
        for b in [&c.compute, &c.graphics] {
            for p in &passes {
                row.push(
                    b.as_ref()
                        .and_then(|b| b.passes.iter().find(|q| &q.name == p))
                        .map(|q| num(q.ms.median))
                        .unwrap_or_default(),
                );
            }
        }
        for p in &costs {
            row.push(optnum(
                c.pass_costs
                    .iter()
                    .find(|q| &q.name == p)
                    .map(|q| q.ns_per_item),
            ));
        }
        row.push(optnum(c.shade_ns_per_covered_pixel));
        row.push(opt(c.compute.as_ref().and_then(|b| b.triangles_in)));
        row.push(opt(c.compute.as_ref().and_then(|b| b.pixels_shaded)));
        row.push(opt(c
            .compute
            .as_ref()
            .and_then(|b| b.hidden_back_faces_culled)
            .map(u8::from)));
        row.extend(peer_cells(c));
        row.push(optnum(c.gpu_ratio));
        row.push(optnum(c.gpu_ratio_draw_only));
        row.push(optnum(c.wall_ratio));
        for e in [
            &c.model_error,
            &c.implementation_error,
            &c.graphics_error,
            &c.graphics_model_error,
        ] {
            row.extend(error_cells(e));
        }
        row.push(optnum(c.reference_seconds));
        row.push(opt(c.reference_skipped.clone()));
        row.push(opt(c.peak_rss_bytes));
        row.push(c.errors.join("; "));
        let row: Vec<String> = row.iter().map(|f| csv_field(f)).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The whole report as pretty JSON (infinite PSNRs become `null`).
pub fn json(report: &Report) -> Result<String> {
    serde_json::to_string_pretty(report)
        .map_err(|e| Error::internal(format!("the report does not serialize: {e}")))
}

fn ms(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => {
            if v >= 100.0 {
                format!("{v:.0}")
            } else if v >= 10.0 {
                format!("{v:.1}")
            } else {
                format!("{v:.2}")
            }
        }
        _ => String::from("-"),
    }
}

/// Nanoseconds: as [`ms`], with a third decimal below 0.1.
fn ns(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() && v < 0.1 => format!("{v:.3}"),
        _ => ms(v),
    }
}

/// Fixed-width lines: the first and last columns left-aligned, the others right-aligned.
fn grid(header: &[String], rows: &[Vec<String>]) -> String {
    let columns = header.len();
    let widths: Vec<usize> = (0..columns)
        .map(|i| {
            rows.iter()
                .filter_map(|r| r.get(i))
                .map(|c| c.chars().count())
                .chain(std::iter::once(header[i].chars().count()))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: &[String]| -> String {
        let mut s = String::new();
        for (i, cell) in cells.iter().enumerate() {
            let pad = widths
                .get(i)
                .copied()
                .unwrap_or(0)
                .saturating_sub(cell.chars().count());
            if i == 0 || i + 1 == columns {
                s.push_str(cell);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str(&" ".repeat(pad));
                s.push_str(cell);
            }
            s.push_str("  ");
        }
        s.trim_end().to_string()
    };
    let mut out = line(header);
    out.push('\n');
    for r in rows {
        out.push_str(&line(r));
        out.push('\n');
    }
    out
}

fn err_cell(e: &Option<ErrorSummary>) -> String {
    e.as_ref()
        .map(|e| format!("{:.2}", e.rmse))
        .unwrap_or_else(|| String::from("-"))
}

fn table_row(c: &CaseResult) -> Vec<String> {
    let gpu = c.compute.as_ref().map(|b| &b.gpu_ms);
    vec![
        c.id.clone(),
        c.triangles.to_string(),
        ms(gpu.map(|s| s.median)),
        match gpu {
            Some(s) => format!("{}–{}", ms(Some(s.p10)), ms(Some(s.p90))),
            None => String::from("-"),
        },
        ms(c.compute.as_ref().map(|b| b.wall_ms.median)),
        ms(c.graphics.as_ref().map(|b| b.gpu_ms.median)),
        c.gpu_ratio
            .map(|r| format!("{r:.2}"))
            .unwrap_or_else(|| String::from("-")),
        err_cell(&c.model_error),
        err_cell(&c.implementation_error),
        err_cell(&c.graphics_error),
        c.peak_rss_bytes
            .map(|b| format!("{:.0}", b as f64 / (1024.0 * 1024.0)))
            .unwrap_or_else(|| String::from("-")),
        if c.errors.is_empty() {
            String::new()
        } else {
            format!("FAILED: {}", c.errors.join("; "))
        },
    ]
}

/// A fixed-width text table: one line per case, then the notes.
pub fn table(report: &Report) -> String {
    let header: Vec<String> = [
        "case",
        "tris",
        "gpu ms",
        "p10–p90",
        "wall ms",
        "vkgfx ms",
        "ratio",
        "model",
        "impl",
        "vkgfx err",
        "RSS MiB",
        "",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows: Vec<Vec<String>> = report.cases.iter().map(table_row).collect();
    let info = &report.info;
    let sweep = if info.preset == "scene-file" {
        String::from("scene files")
    } else {
        format!("{} preset", info.preset)
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "tileshade bench ({}, {} build) on {}; baseline: {}; {} timed frames per case after {} warm-up; {} CPU cores ({}), {:.1} s",
        sweep,
        info.build,
        info.compute_device,
        info.graphics_device
            .clone()
            .or_else(|| info.graphics_unavailable.as_ref().map(|w| format!("none ({w})")))
            .unwrap_or_else(|| String::from("none")),
        info.frames_per_case,
        info.warmup_frames,
        info.cpu_cores,
        info.cpu_model,
        info.total_seconds
    );
    let m = &info.machine;
    let _ = writeln!(
        out,
        "machine: {}{} ({} cores, {}), Mesa {}, {}; LP_NUM_THREADS {}; cores kept awake: {}; lane-op rate {}",
        info.cpu_model,
        m.cpu_id
            .as_deref()
            .map(|id| format!(", {id}"))
            .unwrap_or_default(),
        m.cores,
        m.cpu_mhz
            .map(|v| format!("{v:.0} MHz"))
            .unwrap_or_else(|| String::from("clock unknown")),
        m.mesa_version.as_deref().unwrap_or("unknown"),
        info.date,
        info.lp_num_threads.as_deref().unwrap_or("unset"),
        match info.core_keeper_threads {
            0 => String::from("no"),
            n => format!("{n} threads"),
        },
        m.lane_ops_summary()
    );
    out.push_str(&grid(&header, &rows));
    let costs = cost_names(report);
    if !costs.is_empty() {
        let mut header: Vec<String> = vec![String::from("per-pass cost, ns per item")];
        header.extend(costs.iter().map(|p| {
            let unit = match pass_unit(p) {
                "vertex" => "/vtx",
                "pixel" => "/px",
                _ => "/tri",
            };
            format!("{p}{unit}")
        }));
        header.push(String::from("shade/covered px"));
        header.push(String::new());
        let rows: Vec<Vec<String>> = report
            .cases
            .iter()
            .filter(|c| !c.pass_costs.is_empty())
            .map(|c| {
                let mut row = vec![c.id.clone()];
                row.extend(costs.iter().map(|p| {
                    ns(c.pass_costs
                        .iter()
                        .find(|q| &q.name == p)
                        .map(|q| q.ns_per_item))
                }));
                row.push(ns(c.shade_ns_per_covered_pixel));
                row.push(String::new());
                row
            })
            .collect();
        out.push_str(&grid(&header, &rows));
    }
    let with_peers: Vec<&CaseResult> = report.cases.iter().filter(|c| c.peers.is_some()).collect();
    if !with_peers.is_empty() {
        let header: Vec<String> = [
            "peers",
            "gpu ms (best)",
            "wall ms",
            "pyvista ms (best)",
            "frame/pyvista",
            "tileshade proc s",
            "cold s",
            "pyvista proc s",
            "f3d proc s",
            "proc/pyvista",
            "proc/f3d",
            "",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let sec = |v: Option<f64>| match v {
            Some(v) if v.is_finite() => format!("{v:.2}"),
            _ => String::from("-"),
        };
        let rows: Vec<Vec<String>> = with_peers
            .iter()
            .filter_map(|c| {
                let p = c.peers.as_ref()?;
                Some(vec![
                    c.id.clone(),
                    ms(c.peer_frame_ms()),
                    ms(c.compute.as_ref().map(|b| b.wall_ms.median)),
                    ms(p.pyvista_frame_ms()),
                    sec(p.frame_over_pyvista),
                    sec(p.tileshade_proc_s.as_ref().map(|s| s.median)),
                    sec(p.tileshade_proc_cold_s),
                    sec(p.pyvista.as_ref().map(|v| v.process_s)),
                    sec(p.f3d.as_ref().map(|f| f.median_s)),
                    sec(p.proc_over_pyvista),
                    sec(p.proc_over_f3d),
                    p.notes.join("; "),
                ])
            })
            .collect();
        out.push_str(&grid(&header, &rows));
        let _ = writeln!(
            out,
            "peers: gpu ms (best) and pyvista ms (best) are each side's least median over {} \
             rounds of a PyVista process followed by tileshade's timed frames \
             (frame/pyvista is their ratio; CSV frame_rounds lists the rounds)",
            super::peers::FRAME_ROUNDS
        );
    }
    let _ = writeln!(
        out,
        "gpu ms: median GPU time of the compute rasterizer's frame (timestamps at its start \
         and end; the per-pass columns come from extra frames with a timestamp after every \
         pass, which on lavapipe cost ~0.1 ms each); vkgfx: the Vulkan graphics-pipeline \
         baseline, timed the same way; ratio = compute / vkgfx. Errors are \
         RMSE in 8-bit levels: model = compute vs analytic truth, impl = compute vs f64 \
         reference, vkgfx err = baseline vs f64 reference."
    );
    for n in &info.notes {
        let _ = writeln!(out, "note: {n}");
    }
    out
}

/// `machine.txt`: the machine and run the CSV's rows were measured on, `key: value` lines.
pub fn machine_text(report: &Report) -> String {
    let info = &report.info;
    let m = &info.machine;
    let or_unknown = |v: Option<String>| v.unwrap_or_else(|| String::from("unknown"));
    let lines = [
        ("date", info.date.clone()),
        ("cpu model", info.cpu_model.clone()),
        ("cpu id", or_unknown(m.cpu_id.clone())),
        ("cores (nproc)", m.cores.to_string()),
        (
            "cpu MHz (first core)",
            or_unknown(m.cpu_mhz.map(|v| format!("{v:.3}"))),
        ),
        ("device", info.compute_device.clone()),
        (
            "simd lanes (32-bit)",
            or_unknown(m.simd_lanes.map(|v| v.to_string())),
        ),
        (
            "lane-ops/s",
            or_unknown(m.lane_ops_per_second.map(|v| format!("{v:.4e}"))),
        ),
        ("mesa-vulkan-drivers", or_unknown(m.mesa_version.clone())),
        ("graphics device", or_unknown(info.graphics_device.clone())),
        ("LP_NUM_THREADS", or_unknown(info.lp_num_threads.clone())),
        (
            "cores kept awake during frames",
            match info.core_keeper_threads {
                0 => format!(
                    "no ({}=0, or not a CPU device)",
                    crate::gpu::KEEP_CORES_AWAKE_ENV
                ),
                n => format!("yes, {n} idle-priority spinning threads"),
            },
        ),
        ("build", info.build.clone()),
        ("preset", info.preset.clone()),
        ("cpu flags", m.cpu_flags.clone()),
    ];
    let mut out = String::new();
    for (k, v) in lines {
        let _ = writeln!(out, "{k}: {v}");
    }
    out
}

/// Writes `results.csv`, `results.json` and `machine.txt` into `dir` (created when missing); returns
/// their paths.
pub fn write_files(report: &Report, dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let csv_path = dir.join("results.csv");
    let json_path = dir.join("results.json");
    let machine_path = dir.join("machine.txt");
    write_atomically(&csv_path, csv(report).as_bytes())?;
    write_atomically(&json_path, json(report)?.as_bytes())?;
    write_atomically(&machine_path, machine_text(report).as_bytes())?;
    Ok(vec![csv_path, json_path, machine_path])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::bench::plan::{Case, Preset, Sweep};
    use crate::bench::results::{BackendResult, PassSpread, Spread};

    /// A report of every quick-preset case with made-up numbers.
    pub(crate) fn sample_report() -> Report {
        let cases = Sweep::preset(Preset::Quick).cases();
        let backend = |scale: f64| BackendResult {
            gpu_ms: Spread::of(&[scale, 2.0 * scale, 3.0 * scale]),
            passes: vec![
                PassSpread {
                    name: "raster".into(),
                    ms: Spread::of(&[scale]),
                },
                PassSpread {
                    name: "shade".into(),
                    ms: Spread::of(&[scale]),
                },
            ],
            wall_ms: Spread::of(&[4.0 * scale]),
            host_overhead_ms: 2.0 * scale,
            gpu_buffer_bytes: Some(1 << 20),
            pixels_shaded: Some(1000),
            triangles_in: None,
            hidden_back_faces_culled: None,
        };
        let results = cases
            .iter()
            .enumerate()
            .map(|(i, case): (usize, &Case)| {
                let mut r = CaseResult::empty(case, 100 * (i as u64 + 1));
                let compute = backend(1.0 + i as f64);
                r.vertices = 50 * (i as u64 + 1);
                (r.pass_costs, r.shade_ns_per_covered_pixel) =
                    crate::bench::results::pass_costs(&compute, r.vertices, r.triangles, r.pixels);
                r.spec_key = Some(format!(
                    "models={} lights={} att=1 spec=1 cue=1 affine=0 cull=0",
                    shading_name(case.shading),
                    case.lights
                ));
                r.compute = Some(compute);
                r.graphics = Some(backend(0.5 + i as f64));
                r.gpu_ratio = Some(1.5);
                if case.scene.is_analytic() {
                    r.model_error = Some(ErrorSummary {
                        max_abs: 40,
                        mean_abs: 1.0,
                        rmse: 10.0 / (1.0 + i as f64),
                        psnr_db: 30.0,
                        share_over_one_level: 0.1,
                        coverage_mismatches: Some(12),
                        nan_pixels: Some(0),
                    });
                }
                r.implementation_error = Some(ErrorSummary {
                    max_abs: 0,
                    mean_abs: 0.0,
                    rmse: 0.0,
                    psnr_db: f64::INFINITY,
                    share_over_one_level: 0.0,
                    coverage_mismatches: Some(0),
                    nan_pixels: Some(0),
                });
                r.peak_rss_bytes = Some(64 << 20);
                r
            })
            .collect();
        let mut report = Report {
            cases: results,
            ..Report::default()
        };
        report.info.preset = "quick".into();
        report.info.cpu_model = "Test CPU".into();
        report.info.compute_device = "llvmpipe (LLVM 15.0.6, 256 bits)".into();
        report.info.machine = crate::bench::machine::Machine::from_parts(
            "model name\t: Test CPU\ncpu MHz\t\t: 2000.000\nflags\t\t: sse2 avx2\n",
            "",
            2,
            &report.info.compute_device,
        );
        report.info.notes.push("a note, with a comma".into());
        report.cases[1]
            .errors
            .push("graphics: failed, \"badly\"".into());
        report
    }

    #[test]
    fn csv_has_a_header_and_one_row_per_case() {
        let report = sample_report();
        let text = csv(&report);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + report.cases.len());
        let header: Vec<&str> = lines[0].split(',').collect();
        assert_eq!(
            &header[..5],
            ["id", "scene", "analytic", "triangles", "shading"]
        );
        assert!(header.contains(&"compute_gpu_ms_median"));
        assert!(header.contains(&"compute_pass_raster_ms"));
        assert!(header.contains(&"graphics_pass_shade_ms"));
        assert!(header.contains(&"gpu_ratio_compute_over_graphics"));
        assert!(header.contains(&"model_error_rmse"));
        assert_eq!(*header.last().unwrap_or(&""), "errors");
        let first: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(first.len(), header.len());
        assert_eq!(first[0], report.cases[0].id);
        let median = header
            .iter()
            .position(|h| *h == "compute_gpu_ms_median")
            .unwrap_or(0);
        assert_eq!(first[median], "2.000000");
        let psnr = header
            .iter()
            .position(|h| *h == "implementation_error_psnr_db")
            .unwrap_or(0);
        assert_eq!(first[psnr], "inf");
        // Case 0: shade 1 ms over its pixels and over 1000 covered pixels (1 ms / 1000 =
        // 1000 ns); raster 1 ms over the pixels.
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("no column {name}"))
        };
        let c0 = &report.cases[0];
        assert_eq!(
            first[col("compute_shade_ns_per_covered_pixel")],
            "1000.000000"
        );
        assert_eq!(
            first[col("compute_pass_raster_ns_per_pixel")],
            num(1e6 / c0.pixels as f64)
        );
        assert_eq!(first[col("vertices")], "50");
        assert_eq!(
            first[col("spec_key")],
            "models=flat lights=2 att=1 spec=1 cue=1 affine=0 cull=0"
        );
        // The quoted error field keeps its commas and quotes.
        assert!(lines[2].ends_with("\"graphics: failed, \"\"badly\"\"\""));
    }

    #[test]
    fn json_parses_back() {
        let report = sample_report();
        let text = json(&report).expect("serializes");
        let value: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        let cases = value["cases"].as_array().expect("cases array");
        assert_eq!(cases.len(), report.cases.len());
        assert_eq!(cases[0]["id"], report.cases[0].id.as_str());
        assert_eq!(cases[0]["shading"], "flat");
        assert_eq!(cases[0]["compute"]["gpu_ms"]["median"], 2.0);
        assert!(cases[0]["implementation_error"]["psnr_db"].is_null());
        assert_eq!(value["info"]["preset"], "quick");
        assert_eq!(value["info"]["machine"]["simd_lanes"], 8);
        assert_eq!(value["info"]["machine"]["lane_ops_per_second"], 32e9);
        assert_eq!(value["info"]["machine"]["cpu_flags"], "sse2 avx2");
        assert_eq!(cases[0]["pass_costs"][1]["name"], "shade");
        assert_eq!(cases[0]["pass_costs"][1]["per"], "pixel");
        assert_eq!(cases[0]["shade_ns_per_covered_pixel"], 1000.0);
        assert!(cases[0]["spec_key"]
            .as_str()
            .is_some_and(|k| k.starts_with("models=flat ")));
    }

    #[test]
    fn table_lines_up() {
        let mut report = sample_report();
        // (Another test of this process may have opened a CPU device and started them.)
        report.info.core_keeper_threads = 0;
        let text = table(&report);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[1].starts_with("machine: Test CPU (2 cores, 2000 MHz)"));
        assert!(lines[1].ends_with("2 cores × 8 lanes × 2000 MHz = 32.0 G lane-ops/s"));
        let expected_threads = format!(
            "LP_NUM_THREADS {}; cores kept awake: no;",
            report.info.lp_num_threads.as_deref().unwrap_or("unset")
        );
        assert!(lines[1].contains(&expected_threads), "{}", lines[1]);
        let mut kept_awake = sample_report();
        kept_awake.info.core_keeper_threads = 2;
        assert!(table(&kept_awake)
            .lines()
            .nth(1)
            .is_some_and(|l| l.contains("cores kept awake: 2 threads;")));
        let mut with_id = sample_report();
        with_id.info.machine.cpu_id = Some("AuthenticAMD family 23 model 49 stepping 0".into());
        assert!(table(&with_id)
            .lines()
            .nth(1)
            .is_some_and(|l| l.starts_with(
                "machine: Test CPU, AuthenticAMD family 23 model 49 stepping 0 (2 cores, 2000 MHz)"
            )));
        assert!(lines[2].starts_with("case"));
        assert!(lines[2].contains("ratio"));
        let row = lines[3];
        assert!(row.starts_with(&report.cases[0].id));
        assert!(row.contains("1.50"));
        assert!(lines[4].contains("FAILED: graphics"));
        // Right-aligned numeric columns end at the same character position.
        let end_of = |line: &str, needle: &str| line.find(needle).map(|i| i + needle.len());
        assert_eq!(end_of(lines[2], "ratio"), end_of(lines[3], "1.50"));
        // The per-pass cost table: one row per case, shade per covered pixel 1000 ns for
        // case 0 (1 ms / 1000 pixels), right-aligned under its header.
        let cost = 3 + report.cases.len();
        assert!(lines[cost].starts_with("per-pass cost, ns per item"));
        assert!(lines[cost].contains("raster/px"));
        assert!(lines[cost + 1].starts_with(&report.cases[0].id));
        assert_eq!(
            end_of(lines[cost], "shade/covered px"),
            end_of(lines[cost + 1], "1000")
        );
        assert!(text.contains("note: a note, with a comma"));
    }

    /// The sample report with peers on its first case.
    pub(crate) fn sample_with_peers() -> Report {
        use crate::bench::peers::{F3dRun, FrameRound, PeerResult, PyvistaRun};
        let mut report = sample_report();
        report.cases[0].peers = Some(PeerResult {
            tileshade_proc_s: Some(Spread::of(&[0.5, 0.75])),
            tileshade_proc_cold_s: Some(1.25),
            pyvista: Some(PyvistaRun {
                pyvista_version: "0.46.4".into(),
                median_ms: Some(4.0),
                process_s: 2.5,
                ..PyvistaRun::default()
            }),
            f3d: None,
            frame_rounds: vec![
                FrameRound {
                    tileshade_ms: Some(2.5),
                    pyvista_ms: Some(4.0),
                },
                FrameRound {
                    tileshade_ms: Some(2.0),
                    pyvista_ms: Some(5.0),
                },
            ],
            frame_over_pyvista: Some(0.5),
            wall_over_pyvista: Some(2.0),
            proc_over_pyvista: Some(0.25),
            proc_over_f3d: None,
            notes: vec!["f3d: f3d not found (TILESHADE_PEERS_F3D): skipped".into()],
        });
        report.cases[1].peers = Some(PeerResult {
            f3d: Some(F3dRun {
                process_s: vec![1.0, 2.0, 3.0],
                median_s: 2.0,
                ..F3dRun::default()
            }),
            ..PeerResult::default()
        });
        report
    }

    #[test]
    fn peers_go_beside_tileshade() {
        let report = sample_with_peers();
        let text = csv(&report);
        let lines: Vec<&str> = text.lines().collect();
        let header: Vec<&str> = lines[0].split(',').collect();
        let first: Vec<&str> = lines[1].split(',').collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("no column {name}"))
        };
        assert_eq!(first[col("tileshade_proc_s_median")], "0.625000");
        assert_eq!(first[col("tileshade_proc_s_cold")], "1.250000");
        assert_eq!(first[col("pyvista_frame_ms_median")], "4.000000");
        assert_eq!(first[col("tileshade_frame_ms_best")], "2.000000");
        assert_eq!(first[col("pyvista_frame_ms_best")], "4.000000");
        assert_eq!(first[col("frame_rounds")], "2.50/4.00; 2.00/5.00");
        assert_eq!(first[col("pyvista_proc_s")], "2.500000");
        assert_eq!(first[col("f3d_proc_s_median")], "");
        assert_eq!(first[col("ratio_frame_over_pyvista")], "0.500000");
        assert_eq!(first[col("pyvista_version")], "0.46.4");
        assert_eq!(
            first[col("peer_notes")],
            "f3d: f3d not found (TILESHADE_PEERS_F3D): skipped"
        );
        // A case without peers has empty peer cells.
        let third: Vec<&str> = lines[3].split(',').collect();
        assert_eq!(third[col("tileshade_proc_s_median")], "");

        let table = table(&report);
        let peers_header = table
            .lines()
            .position(|l| l.starts_with("peers "))
            .expect("a peers block");
        let tlines: Vec<&str> = table.lines().collect();
        let row = tlines[peers_header + 1];
        assert!(row.starts_with(&report.cases[0].id));
        assert!(row.contains("0.62") || row.contains("0.63"), "{row}");
        assert!(row.ends_with("skipped"));
        let end_of = |line: &str, needle: &str| line.find(needle).map(|i| i + needle.len());
        assert_eq!(
            end_of(tlines[peers_header], "frame/pyvista"),
            end_of(row, "0.50")
        );
        assert!(tlines[peers_header + 2].contains("2.00"));

        let value: serde_json::Value =
            serde_json::from_str(&json(&report).expect("json")).expect("valid");
        assert_eq!(value["cases"][0]["peers"]["pyvista"]["median_ms"], 4.0);
        assert_eq!(value["cases"][0]["peers"]["tileshade_proc_cold_s"], 1.25);
        assert!(value["cases"][2]["peers"].is_null());
    }

    #[test]
    fn machine_file_records_the_machine() {
        let mut report = sample_report();
        report.info.date = "2026-12-16T03:00:00Z".into();
        let text = machine_text(&report);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "date: 2026-12-16T03:00:00Z");
        assert_eq!(lines[1], "cpu model: Test CPU");
        assert_eq!(lines[2], "cpu id: unknown");
        assert_eq!(lines[3], "cores (nproc): 2");
        assert!(lines.contains(&"device: llvmpipe (LLVM 15.0.6, 256 bits)"));
        assert!(lines.contains(&"simd lanes (32-bit): 8"));
        assert!(lines.contains(&"lane-ops/s: 3.2000e10"));
        assert!(lines.contains(&"mesa-vulkan-drivers: unknown"));
        assert_eq!(lines.last(), Some(&"cpu flags: sse2 avx2"));
    }

    #[test]
    fn files_are_written() {
        let dir =
            std::env::temp_dir().join(format!("tileshade-bench-report-{}", std::process::id()));
        let paths = write_files(&sample_report(), &dir).expect("writes");
        for p in &paths {
            assert!(p.is_file(), "{}", p.display());
        }
        let leftovers = std::fs::read_dir(&dir)
            .expect("dir")
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .count();
        assert_eq!(leftovers, 0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
