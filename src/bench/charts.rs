//! PNG charts of a report, drawn with plotters into memory and written atomically:
//!
//! - `time_vs_error.png`: compute GPU time vs model error (RMSE against the analytic
//!   truth) of the analytic cases at the base size, lights and terms, one curve per
//!   shading model and shape, the Pareto front (no other case is both faster and more
//!   accurate) joined and ringed;
//! - `time_vs_triangles.png`: GPU time vs triangle count at the base size, light count
//!   and terms, per backend and shading model;
//! - `time_vs_pixels.png`: GPU time vs pixel count of the base scene;
//! - `passes.png`: the compute passes' median GPU times stacked per case, the graphics
//!   baseline's total as a cross.
//!
//! Text uses the font embedded in the program (DejaVu Sans, see [`crate::text`]), or the
//! TrueType file in `TILESHADE_FONT`; no system font is needed.

use super::plan::{shading_name, Case};
use super::report::write_atomically;
use super::results::{CaseResult, Report};
use crate::error::{Error, Result};
use crate::scene::ShadingModel;
use image::ImageEncoder;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const FONT: &str = "sans-serif";
/// Registers the embedded font ([`crate::text::FONT_TTF`]) once, or the TrueType file
/// named by `TILESHADE_FONT` when that is set and readable; false only when neither
/// registers.
pub fn font_available() -> bool {
    static FONT_OK: OnceLock<bool> = OnceLock::new();
    *FONT_OK.get_or_init(|| {
        let from_env = std::env::var("TILESHADE_FONT")
            .ok()
            .and_then(|path| std::fs::read(path).ok())
            .map(|bytes| &*Box::leak(bytes.into_boxed_slice()));
        let candidates = from_env.into_iter().chain([crate::text::FONT_TTF]);
        for bytes in candidates {
            if plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_ok() {
                return true;
            }
        }
        false
    })
}

/// Indices of the points no other point beats on both coordinates (smaller is better
/// on both), sorted by `x`. Points with a NaN are never on the front.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| !points[i].0.is_nan() && !points[i].1.is_nan())
        .collect();
    order.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
    });
    let mut front = Vec::new();
    let mut best_y = f64::INFINITY;
    for i in order {
        if points[i].1 < best_y {
            best_y = points[i].1;
            front.push(i);
        }
    }
    front
}

fn colour_of(shading: ShadingModel) -> RGBColor {
    match shading {
        ShadingModel::Flat => RGBColor(214, 96, 77),
        ShadingModel::Gouraud => RGBColor(77, 160, 90),
        ShadingModel::Phong => RGBColor(67, 110, 200),
    }
}

const PASS_COLOURS: [RGBColor; 9] = [
    RGBColor(160, 160, 160),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(240, 228, 66),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
    RGBColor(110, 70, 40),
];

fn chart_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::invalid(format!("chart {}: {e}", path.display()))
}

/// Draws with `draw` on a white `w × h` canvas and writes it to `path` as PNG.
fn render_png(
    path: &Path,
    (w, h): (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>) -> Result<()>,
) -> Result<()> {
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| chart_error(path, e))?;
        draw(&root)?;
        root.present().map_err(|e| chart_error(path, e))?;
    }
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(&rgb, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::Encode {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    write_atomically(path, &encoded)
}

/// A log axis range around `values` (positive ones), padded a little.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.1, 10.0);
    }
    let (lo, hi) = if hi / lo < 1.5 {
        (lo / 1.5, hi * 1.5)
    } else {
        (lo, hi)
    };
    (lo / 1.2, hi * 1.2)
}

/// The marker of a series' points.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Marker {
    Circle,
    Square,
    Triangle,
}

/// One series on a log–log chart.
struct Series {
    /// Legend entry (none for the second and later series of a group).
    label: Option<String>,
    colour: RGBColor,
    dashed: bool,
    marker: Marker,
    /// Join the points with a line: in order of x, or in the given order with `in_order`.
    connect: bool,
    in_order: bool,
    points: Vec<(f64, f64)>,
    /// Text next to each point (empty: none).
    point_labels: Vec<String>,
}

impl Series {
    /// A series joined in order of x, circles (solid) or triangles (dashed), no point labels.
    fn plain(
        label: Option<String>,
        colour: RGBColor,
        dashed: bool,
        connect: bool,
        points: Vec<(f64, f64)>,
    ) -> Series {
        Series {
            label,
            colour,
            dashed,
            marker: if dashed {
                Marker::Triangle
            } else {
                Marker::Circle
            },
            connect,
            in_order: false,
            points,
            point_labels: Vec::new(),
        }
    }
}

/// A vertical dashed line across a chart at `x`, labelled (a peer renderer's time).
#[derive(Clone, Debug, PartialEq)]
pub struct VLine {
    pub x: f64,
    pub label: String,
}

const VLINE_COLOURS: [RGBColor; 4] = [
    RGBColor(120, 60, 160),
    RGBColor(200, 120, 0),
    RGBColor(0, 130, 130),
    RGBColor(90, 90, 90),
];

/// A compact tick label: 1k, 20k, 2M for large values, no trailing zeros otherwise.
fn tick(v: f64) -> String {
    let a = v.abs();
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if a >= 1e6 {
        format!("{}M", trim(format!("{:.1}", v / 1e6)))
    } else if a >= 1e3 {
        format!("{}k", trim(format!("{:.1}", v / 1e3)))
    } else if a >= 1.0 {
        trim(format!("{v:.1}"))
    } else {
        trim(format!("{v:.3}"))
    }
}

/// A chart's title and axis descriptions.
struct Titles<'a> {
    title: &'a str,
    x_desc: &'a str,
    y_desc: &'a str,
}

fn loglog_chart(
    path: &Path,
    titles: Titles<'_>,
    series: &[Series],
    front: &[(f64, f64)],
    vlines: &[VLine],
    legend_at: SeriesLabelPosition,
) -> Result<()> {
    let Titles {
        title,
        x_desc,
        y_desc,
    } = titles;
    let text = font_available();
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = log_range(all().map(|p| p.0).chain(vlines.iter().map(|v| v.x)));
    let (y0, y1) = log_range(all().map(|p| p.1));
    render_png(path, (960, 600), |root| {
        let e = |err: &dyn std::fmt::Display| chart_error(path, err);
        let mut builder = ChartBuilder::on(root);
        builder.margin(15);
        if text {
            builder
                .caption(title, (FONT, 22))
                .x_label_area_size(45)
                .y_label_area_size(70);
        }
        let mut chart = builder
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|x| e(&x))?;
        if text {
            chart
                .configure_mesh()
                .x_desc(x_desc)
                .y_desc(y_desc)
                .x_labels(12)
                .y_labels(12)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .label_style((FONT, 14))
                .draw()
                .map_err(|x| e(&x))?;
        }
        for s in series {
            let ok = |p: &(f64, f64)| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite();
            let labelled: Vec<((f64, f64), String)> = s
                .points
                .iter()
                .enumerate()
                .filter(|(_, p)| ok(p))
                .map(|(i, &p)| (p, s.point_labels.get(i).cloned().unwrap_or_default()))
                .collect();
            let mut points: Vec<(f64, f64)> = labelled.iter().map(|(p, _)| *p).collect();
            if !s.in_order {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            let colour = s.colour;
            let style = colour.stroke_width(2);
            let line: Vec<(f64, f64)> = if s.connect {
                points.clone()
            } else {
                Vec::new()
            };
            let anno = if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(line, 6, 4, style))
                    .map_err(|x| e(&x))?
            } else {
                chart
                    .draw_series(LineSeries::new(line, style))
                    .map_err(|x| e(&x))?
            };
            if let Some(label) = &s.label {
                let (marker, dashed) = (s.marker, s.dashed);
                anno.label(label.clone()).legend(move |(x, y)| {
                    let (first, second) = if dashed {
                        (vec![(0, 0), (8, 0)], vec![(13, 0), (21, 0)])
                    } else {
                        (vec![(0, 0), (21, 0)], vec![(21, 0), (21, 0)])
                    };
                    EmptyElement::at((x, y))
                        + PathElement::new(first, colour.stroke_width(2))
                        + PathElement::new(second, colour.stroke_width(2))
                        + marker_element(marker, (10, 0), colour)
                });
            }
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| EmptyElement::at(p) + marker_element(s.marker, (0, 0), colour)),
                )
                .map_err(|x| e(&x))?;
            if text {
                chart
                    .draw_series(
                        labelled
                            .iter()
                            .filter(|(_, l)| !l.is_empty())
                            .map(|(p, l)| {
                                EmptyElement::at(*p)
                                    + Text::new(
                                        l.clone(),
                                        (6, -16),
                                        (FONT, 13).into_font().color(&colour),
                                    )
                            }),
                    )
                    .map_err(|x| e(&x))?;
            }
        }
        for (k, v) in vlines.iter().enumerate() {
            if !(v.x.is_finite() && v.x > 0.0) {
                continue;
            }
            let colour = VLINE_COLOURS[k % VLINE_COLOURS.len()];
            chart
                .draw_series(DashedLineSeries::new(
                    [(v.x, y0), (v.x, y1)],
                    8,
                    5,
                    colour.stroke_width(2),
                ))
                .map_err(|x| e(&x))?
                .label(v.label.clone())
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8, 0)], colour.stroke_width(2))
                        + PathElement::new(vec![(13, 0), (21, 0)], colour.stroke_width(2))
                });
            if text {
                // Labels stacked upwards from the bottom (the legend is at the top), so
                // neighbouring lines do not collide.
                let step = (y1 / y0).powf(0.05);
                let y = y0 * step.powi(k as i32 + 1);
                // Right of the line, or left of it in the right part of the chart.
                let right_part = (v.x / x0).ln() / (x1 / x0).ln() > 0.6;
                let dx = if right_part {
                    -5 - 8 * v.label.chars().count() as i32
                } else {
                    5
                };
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at((v.x, y))
                            + Text::new(
                                v.label.clone(),
                                (dx, 0),
                                (FONT, 14).into_font().color(&colour),
                            ),
                    ))
                    .map_err(|x| e(&x))?;
            }
        }
        if !front.is_empty() {
            chart
                .draw_series(LineSeries::new(front.to_vec(), BLACK.stroke_width(1)))
                .map_err(|x| e(&x))?
                .label("Pareto front")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            chart
                .draw_series(
                    front
                        .iter()
                        .map(|&p| Circle::new(p, 8, BLACK.stroke_width(2))),
                )
                .map_err(|x| e(&x))?;
        }
        let any_label =
            series.iter().any(|s| s.label.is_some()) || !front.is_empty() || !vlines.is_empty();
        if text && any_label {
            chart
                .configure_series_labels()
                .label_font((FONT, 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(legend_at)
                .draw()
                .map_err(|x| e(&x))?;
        }
        Ok(())
    })
}

/// A filled marker of `kind` at pixel offset `at`.
fn marker_element<DB: DrawingBackend>(
    kind: Marker,
    at: (i32, i32),
    colour: RGBColor,
) -> DynElement<'static, DB, (i32, i32)> {
    match kind {
        Marker::Circle => Circle::new(at, 4, colour.filled()).into_dyn(),
        Marker::Square => Rectangle::new(
            [(at.0 - 4, at.1 - 4), (at.0 + 4, at.1 + 4)],
            colour.filled(),
        )
        .into_dyn(),
        Marker::Triangle => TriangleMarker::new(at, 5, colour.filled()).into_dyn(),
    }
}

fn shadings_in(cases: &[&CaseResult]) -> Vec<ShadingModel> {
    let mut out = Vec::new();
    for s in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        if cases.iter().any(|c| c.shading == s) {
            out.push(s);
        }
    }
    out
}

/// Compute time vs model error, per shading model, with the Pareto front (cases at
/// the base size, lights and terms).
pub fn time_vs_error(
    report: &Report,
    base: Option<&Case>,
    vlines: &[VLine],
    path: &Path,
) -> Result<()> {
    let cases: Vec<&CaseResult> = report
        .cases
        .iter()
        .filter(|c| c.compute.is_some() && c.model_error.is_some() && same_setup(c, base))
        .collect();
    let point = |c: &CaseResult| -> (f64, f64) {
        (
            c.compute
                .as_ref()
                .map(|b| b.gpu_ms.median)
                .unwrap_or(f64::NAN),
            c.model_error
                .as_ref()
                .map(|e| e.rmse.max(1e-3))
                .unwrap_or(f64::NAN),
        )
    };
    let series = error_series(&cases, point);
    let points: Vec<(f64, f64)> = cases.iter().map(|c| point(c)).collect();
    let front: Vec<(f64, f64)> = pareto_front(&points)
        .into_iter()
        .map(|i| points[i])
        .collect();
    loglog_chart(
        path,
        Titles {
            title: "GPU time vs model error (analytic shapes; Pareto front ringed)",
            x_desc: "compute GPU time per frame, ms (median)",
            y_desc: "RMSE vs analytic truth, 8-bit levels",
        },
        &series,
        &front,
        vlines,
        SeriesLabelPosition::UpperRight,
    )
}

/// One series per (shape, shading model) of the time-vs-error chart, its points in
/// triangle-count order and labelled with the count; tori dashed with squares.
fn error_series(cases: &[&CaseResult], point: impl Fn(&CaseResult) -> (f64, f64)) -> Vec<Series> {
    let mut series = Vec::new();
    for shading in shadings_in(cases) {
        let of_shading: Vec<&CaseResult> = cases
            .iter()
            .copied()
            .filter(|c| c.shading == shading)
            .collect();
        let mut groups = families(&of_shading);
        groups.sort_by(|a, b| a.0.cmp(&b.0));
        for (family, mut group) in groups {
            group.sort_by_key(|c| c.triangles);
            let torus = family == "torus";
            series.push(Series {
                label: Some(format!("{family} / {}", shading_name(shading))),
                colour: colour_of(shading),
                dashed: torus,
                marker: if torus {
                    Marker::Square
                } else {
                    Marker::Circle
                },
                connect: true,
                in_order: true,
                points: group.iter().map(|c| point(c)).collect(),
                point_labels: group.iter().map(|c| count_label(c)).collect(),
            });
        }
    }
    series
}

/// The nominal triangle count of an analytic case's scene name (`sphere-20k` → `20k`),
/// else its triangle count (`20k`).
fn count_label(c: &CaseResult) -> String {
    match c.scene.split_once('-') {
        Some((_, n)) if c.analytic && !n.is_empty() => n.to_string(),
        _ => tick(c.triangles as f64),
    }
}

/// The family of a case's scene: `sphere` / `torus` for the analytic shapes (one
/// tessellation curve each), the scene name for a mesh.
fn family(c: &CaseResult) -> String {
    if c.analytic {
        c.scene.split('-').next().unwrap_or(&c.scene).to_string()
    } else {
        format!("mesh:{}", c.scene)
    }
}

/// Cases grouped by [`family`], in first-seen order.
fn families<'a>(cases: &[&'a CaseResult]) -> Vec<(String, Vec<&'a CaseResult>)> {
    let mut out: Vec<(String, Vec<&'a CaseResult>)> = Vec::new();
    for &c in cases {
        let f = family(c);
        match out.iter_mut().find(|(name, _)| *name == f) {
            Some((_, v)) => v.push(c),
            None => out.push((f, vec![c])),
        }
    }
    out
}

/// Per shading model and backend (compute solid with circles, vk-graphics dashed with
/// triangles), one series per family; analytic families joined, meshes as points.
fn backend_series(
    cases: &[&CaseResult],
    x: impl Fn(&CaseResult) -> f64,
    connect_meshes: bool,
) -> Vec<Series> {
    let mut out = Vec::new();
    for s in shadings_in(cases) {
        for (name, dashed) in [("compute", false), ("vk-graphics", true)] {
            let mut labelled = false;
            let of_shading: Vec<&CaseResult> =
                cases.iter().copied().filter(|c| c.shading == s).collect();
            for (fam, group) in families(&of_shading) {
                let points: Vec<(f64, f64)> = group
                    .iter()
                    .filter_map(|c| {
                        let b = if dashed { &c.graphics } else { &c.compute };
                        b.as_ref().map(|b| (x(c), b.gpu_ms.median))
                    })
                    .collect();
                if points.is_empty() {
                    continue;
                }
                out.push(Series::plain(
                    (!labelled).then(|| format!("{name} {}", shading_name(s))),
                    colour_of(s),
                    dashed,
                    connect_meshes || !fam.starts_with("mesh:"),
                    points,
                ));
                labelled = true;
            }
        }
    }
    out
}

fn same_setup(c: &CaseResult, base: Option<&Case>) -> bool {
    base.is_none_or(|b| {
        (c.width, c.height, c.lights, c.terms) == (b.width, b.height, b.lights, b.terms)
    })
}

/// GPU time vs triangle count (cases at the base size, lights and terms).
pub fn time_vs_triangles(report: &Report, base: Option<&Case>, path: &Path) -> Result<()> {
    let cases: Vec<&CaseResult> = report
        .cases
        .iter()
        .filter(|c| same_setup(c, base) && c.triangles > 0)
        .collect();
    loglog_chart(
        path,
        Titles {
            title: "GPU time vs triangle count",
            x_desc: "triangles",
            y_desc: "GPU time per frame, ms (median)",
        },
        &backend_series(&cases, |c| c.triangles as f64, false),
        &[],
        &[],
        SeriesLabelPosition::UpperLeft,
    )
}

/// GPU time vs pixel count (the base scene at every size).
pub fn time_vs_pixels(report: &Report, base: Option<&Case>, path: &Path) -> Result<()> {
    let cases: Vec<&CaseResult> = report
        .cases
        .iter()
        .filter(|c| {
            base.is_none_or(|b| {
                c.scene == b.scene.to_string() && (c.lights, c.terms) == (b.lights, b.terms)
            })
        })
        .collect();
    loglog_chart(
        path,
        Titles {
            title: "GPU time vs image size",
            x_desc: "pixels",
            y_desc: "GPU time per frame, ms (median)",
        },
        &backend_series(&cases, |c| c.pixels as f64, true),
        &[],
        &[],
        SeriesLabelPosition::UpperLeft,
    )
}

/// The y-axis labels of a horizontal bar chart whose rows are `labels`, top to bottom
/// (row k is drawn at y = n − 1 − k): the label at whole y values, nothing between.
fn row_label(labels: &[String]) -> impl Fn(&f64) -> String + '_ {
    let n = labels.len();
    move |y: &f64| {
        let r = y.round();
        if (y - r).abs() < 1e-6 && r >= 0.0 && (r as usize) < n {
            labels.get(n - 1 - r as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    }
}

/// Stacked per-pass GPU time of the compute rasterizer per case.
pub fn passes(report: &Report, path: &Path) -> Result<()> {
    let text = font_available();
    let cases: Vec<&CaseResult> = report
        .cases
        .iter()
        .filter(|c| c.compute.is_some())
        .collect();
    let mut names: Vec<String> = Vec::new();
    for c in &cases {
        for p in c.compute.iter().flat_map(|b| b.passes.iter()) {
            if !names.contains(&p.name) {
                names.push(p.name.clone());
            }
        }
    }
    let total = |c: &CaseResult| -> f64 {
        c.compute
            .as_ref()
            .map(|b| b.passes.iter().map(|p| p.ms.median.max(0.0)).sum())
            .unwrap_or(0.0)
    };
    let y_max = cases
        .iter()
        .map(|c| {
            total(c).max(
                c.graphics
                    .as_ref()
                    .map(|g| g.gpu_ms.median)
                    .filter(|v| v.is_finite())
                    .unwrap_or(0.0),
            )
        })
        .fold(0.0f64, f64::max)
        .max(1e-3)
        * 1.4;
    let n = cases.len().max(1);
    let height = (120 + 20 * n as u32).clamp(400, 4000);
    let ids: Vec<String> = cases.iter().map(|c| c.id.clone()).collect();
    // Case i is drawn at y = n − 1 − i: the first case on top.
    let row = move |i: usize| (n - 1 - i) as f64;
    render_png(path, (1100, height), |root| {
        let e = |err: &dyn std::fmt::Display| chart_error(path, err);
        let mut builder = ChartBuilder::on(root);
        builder.margin(15);
        if text {
            builder
                .caption(
                    "Compute GPU time per pass (median; × = vk-graphics total)",
                    (FONT, 20),
                )
                .x_label_area_size(40)
                .y_label_area_size(270);
        }
        let mut chart = builder
            .build_cartesian_2d(0.0f64..y_max, -0.5f64..(n as f64 - 0.5))
            .map_err(|x| e(&x))?;
        if text {
            let label = row_label(&ids);
            chart
                .configure_mesh()
                .disable_y_mesh()
                .y_labels(n)
                .y_label_formatter(&label)
                .x_label_formatter(&|v| tick(*v))
                .x_desc("GPU ms per frame")
                .label_style((FONT, 12))
                .draw()
                .map_err(|x| e(&x))?;
        }
        for (k, name) in names.iter().enumerate() {
            let colour = PASS_COLOURS[k % PASS_COLOURS.len()];
            let bars: Vec<Rectangle<(f64, f64)>> = cases
                .iter()
                .enumerate()
                .filter_map(|(i, c)| {
                    let b = c.compute.as_ref()?;
                    let before: f64 = b
                        .passes
                        .iter()
                        .filter(|p| names.iter().position(|q| q == &p.name) < Some(k))
                        .map(|p| p.ms.median.max(0.0))
                        .sum();
                    let own = b
                        .passes
                        .iter()
                        .find(|p| &p.name == name)?
                        .ms
                        .median
                        .max(0.0);
                    let y = row(i);
                    Some(Rectangle::new(
                        [(before, y - 0.38), (before + own, y + 0.38)],
                        colour.filled(),
                    ))
                })
                .collect();
            chart
                .draw_series(bars)
                .map_err(|x| e(&x))?
                .label(name.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled())
                });
        }
        let crosses: Vec<(f64, f64)> = cases
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                c.graphics
                    .as_ref()
                    .map(|g| (g.gpu_ms.median, row(i)))
                    .filter(|p| p.0.is_finite())
            })
            .collect();
        if !crosses.is_empty() {
            chart
                .draw_series(
                    crosses
                        .iter()
                        .map(|&p| Cross::new(p, 5, BLACK.stroke_width(2))),
                )
                .map_err(|x| e(&x))?
                .label("vk-graphics total")
                .legend(|(x, y)| Cross::new((x + 6, y), 5, BLACK.stroke_width(2)));
        }
        if text {
            chart
                .configure_series_labels()
                .label_font((FONT, 13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(|x| e(&x))?;
        }
        Ok(())
    })
}

/// The peers' times on a frame-time axis (ms): PyVista's frame (best round), f3d's median
/// whole process; the case id is added when several cases have peers.
pub fn peer_lines(report: &Report) -> Vec<VLine> {
    let with: Vec<&CaseResult> = report.cases.iter().filter(|c| c.peers.is_some()).collect();
    let mut out = Vec::new();
    for c in &with {
        let Some(p) = &c.peers else { continue };
        let suffix = if with.len() > 1 {
            format!(" ({})", c.scene)
        } else {
            String::new()
        };
        if let Some(ms) = p.pyvista_frame_ms() {
            out.push(VLine {
                x: ms,
                label: format!("PyVista frame{suffix}"),
            });
        }
        if let Some(f) = &p.f3d {
            out.push(VLine {
                x: f.median_s * 1e3,
                label: format!("f3d process{suffix}"),
            });
        }
    }
    out
}

/// One bar per measured time of each case with peers (log scale, ms): tileshade's GPU
/// frame (best round of the frame comparison), render call, whole process (median and cold)
/// beside PyVista's frame (best round) and process and f3d's process.
pub fn peers_chart(report: &Report, path: &Path) -> Result<()> {
    let text = font_available();
    let mut bars: Vec<(String, f64, RGBColor)> = Vec::new();
    let tileshade = RGBColor(67, 110, 200);
    let pyvista = VLINE_COLOURS[0];
    let f3d = VLINE_COLOURS[1];
    for c in report.cases.iter() {
        let Some(p) = &c.peers else { continue };
        let mut push = |what: &str, v: Option<f64>, colour: RGBColor| {
            if let Some(v) = v.filter(|v| v.is_finite() && *v > 0.0) {
                bars.push((format!("{}: {what}", c.scene), v, colour));
            }
        };
        push("tileshade GPU frame", c.peer_frame_ms(), tileshade);
        push(
            "tileshade render call",
            c.compute.as_ref().map(|b| b.wall_ms.median),
            tileshade,
        );
        push("PyVista frame", p.pyvista_frame_ms(), pyvista);
        push(
            "tileshade process",
            p.tileshade_proc_s.as_ref().map(|s| s.median * 1e3),
            tileshade,
        );
        push(
            "tileshade process, cold",
            p.tileshade_proc_cold_s.map(|s| s * 1e3),
            tileshade,
        );
        push(
            "PyVista process",
            p.pyvista.as_ref().map(|v| v.process_s * 1e3),
            pyvista,
        );
        push("f3d process", p.f3d.as_ref().map(|f| f.median_s * 1e3), f3d);
    }
    let n = bars.len().max(1);
    let (x0, x1) = log_range(bars.iter().map(|b| b.1));
    let x0 = x0 / 2.0;
    let height = (100 + 28 * n as u32).clamp(300, 3000);
    let labels: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
    let row = move |i: usize| (n - 1 - i) as f64;
    render_png(path, (1000, height), |root| {
        let e = |err: &dyn std::fmt::Display| chart_error(path, err);
        let mut builder = ChartBuilder::on(root);
        builder.margin(15);
        if text {
            builder
                .caption(
                    "tileshade and its peers on the same scene files (ms, log scale)",
                    (FONT, 20),
                )
                .x_label_area_size(40)
                .y_label_area_size(300);
        }
        let mut chart = builder
            .build_cartesian_2d((x0..x1).log_scale(), -0.5f64..(n as f64 - 0.5))
            .map_err(|x| e(&x))?;
        if text {
            let label = row_label(&labels);
            chart
                .configure_mesh()
                .disable_y_mesh()
                .y_labels(n)
                .y_label_formatter(&label)
                .x_label_formatter(&|v| tick(*v))
                .x_desc("ms (frame: median; process: whole process, median unless cold)")
                .label_style((FONT, 13))
                .draw()
                .map_err(|x| e(&x))?;
        }
        chart
            .draw_series(bars.iter().enumerate().map(|(i, (_, v, colour))| {
                let y = row(i);
                Rectangle::new([(x0, y - 0.35), (*v, y + 0.35)], colour.filled())
            }))
            .map_err(|x| e(&x))?;
        if text {
            chart
                .draw_series(bars.iter().enumerate().map(|(i, (_, v, _))| {
                    EmptyElement::at((*v, row(i)))
                        + Text::new(format!(" {}", tick(*v)), (2, -7), (FONT, 13).into_font())
                }))
                .map_err(|x| e(&x))?;
        }
        Ok(())
    })
}

/// Writes every chart into `dir`; returns their paths.
pub fn write_all(report: &Report, base: Option<&Case>, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let paths = [
        "time_vs_error.png",
        "time_vs_triangles.png",
        "time_vs_pixels.png",
        "passes.png",
    ]
    .map(|n| dir.join(n));
    time_vs_error(report, base, &peer_lines(report), &paths[0])?;
    time_vs_triangles(report, base, &paths[1])?;
    time_vs_pixels(report, base, &paths[2])?;
    passes(report, &paths[3])?;
    let mut written = paths.to_vec();
    if report.cases.iter().any(|c| c.peers.is_some()) {
        let peers = dir.join("peers.png");
        peers_chart(report, &peers)?;
        written.push(peers);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::plan::{Preset, Sweep};
    use crate::bench::report::tests::sample_report;

    #[test]
    fn pareto_front_of_known_points() {
        let points = [
            (1.0, 10.0), // front
            (2.0, 5.0),  // front
            (2.5, 6.0),  // beaten by (2, 5)
            (3.0, 5.0),  // tie on y, slower: not on the front
            (4.0, 1.0),  // front
            (0.5, 20.0), // front (fastest)
            (5.0, f64::NAN),
        ];
        assert_eq!(pareto_front(&points), vec![5, 0, 1, 4]);
        assert!(pareto_front(&[]).is_empty());
        assert_eq!(pareto_front(&[(1.0, 1.0), (1.0, 1.0)]), vec![0]);
    }

    #[test]
    fn error_chart_has_one_line_per_shape_and_model_in_triangle_order() {
        let report = sample_report();
        let base = Sweep::preset(Preset::Quick).base_case();
        // Reversed, so the order of the points cannot come from the order of the cases.
        let cases: Vec<&CaseResult> = report
            .cases
            .iter()
            .rev()
            .filter(|c| c.model_error.is_some() && same_setup(c, base.as_ref()))
            .collect();
        let series = error_series(&cases, |c| (c.triangles as f64, 1.0));
        let labels: Vec<String> = series.iter().filter_map(|s| s.label.clone()).collect();
        assert_eq!(
            labels,
            [
                "sphere / flat",
                "torus / flat",
                "sphere / gouraud",
                "torus / gouraud",
                "sphere / phong",
                "torus / phong"
            ]
        );
        for s in &series {
            assert!(s.connect && s.in_order);
            assert!(
                s.points.windows(2).all(|w| w[0].0 < w[1].0),
                "{:?}",
                s.label
            );
        }
        assert_eq!(series[0].point_labels, ["200", "5k", "50k"]);
        assert_eq!(series[1].marker, Marker::Square);
        assert!(series[1].dashed && !series[0].dashed);
        assert_eq!(series[0].marker, Marker::Circle);
    }

    /// Pixels of exactly `colour` in the PNG at `path`.
    fn pixels_of(path: &Path, colour: RGBColor) -> usize {
        let img = image::open(path).expect("decodes").to_rgb8();
        img.pixels()
            .filter(|p| p.0 == [colour.0, colour.1, colour.2])
            .count()
    }

    #[test]
    fn peer_lines_are_drawn_on_the_time_axis() {
        let dir =
            std::env::temp_dir().join(format!("tileshade-bench-vlines-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let report = sample_report();
        let base = Sweep::preset(Preset::Quick).base_case();
        let (with, without) = (dir.join("with.png"), dir.join("without.png"));
        let lines = [
            VLine {
                x: 3.0,
                label: "PyVista".into(),
            },
            VLine {
                x: 400.0,
                label: "f3d".into(),
            },
        ];
        time_vs_error(&report, base.as_ref(), &lines, &with).expect("drawn");
        time_vs_error(&report, base.as_ref(), &[], &without).expect("drawn");
        assert_eq!(pixels_of(&without, VLINE_COLOURS[0]), 0);
        // A dashed line across the plot (about 500 px high, 8 on 5 off, 2 px wide) and
        // its label.
        for colour in &VLINE_COLOURS[..2] {
            let n = pixels_of(&with, *colour);
            assert!(n > 400, "{colour:?}: {n} pixels");
        }
        // Both shapes' phong lines are there, in the phong colour.
        assert!(pixels_of(&with, colour_of(ShadingModel::Phong)) > 500);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn peers_chart_and_lines() {
        let report = crate::bench::report::tests::sample_with_peers();
        let lines = peer_lines(&report);
        let got: Vec<(f64, &str)> = lines.iter().map(|v| (v.x, v.label.as_str())).collect();
        let (s0, s1) = (&report.cases[0].scene, &report.cases[1].scene);
        assert_eq!(
            got,
            [
                (4.0, format!("PyVista frame ({s0})").as_str()),
                (2000.0, format!("f3d process ({s1})").as_str())
            ]
        );
        let dir =
            std::env::temp_dir().join(format!("tileshade-bench-peers-{}", std::process::id()));
        let paths = write_all(&report, None, &dir).expect("charts");
        assert_eq!(paths.len(), 5);
        let peers = dir.join("peers.png");
        assert_eq!(paths[4], peers);
        let img = image::open(&peers).expect("decodes");
        // Case 0: GPU, render call, PyVista frame, process, cold, PyVista process (6 bars);
        // case 1: GPU, render call, f3d (3): 9 rows of 28 px + 100.
        assert_eq!((img.width(), img.height()), (1000, 352));
        assert!(pixels_of(&peers, VLINE_COLOURS[0]) > 1000, "PyVista bars");
        assert!(pixels_of(&peers, VLINE_COLOURS[1]) > 500, "the f3d bar");
        assert!(pixels_of(&dir.join("time_vs_error.png"), VLINE_COLOURS[0]) > 400);
        // No peers, no peers chart.
        let plain = write_all(&sample_report(), None, &dir).expect("charts");
        assert_eq!(plain.len(), 4);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn every_compute_pass_has_its_own_colour() {
        let passes = crate::raster::COMPUTE_PASSES;
        let colours: Vec<RGBColor> = (0..passes.len())
            .map(|k| PASS_COLOURS[k % PASS_COLOURS.len()])
            .collect();
        for (i, a) in colours.iter().enumerate() {
            assert!(colours[i + 1..].iter().all(|b| b != a), "{}", passes[i]);
        }
    }

    #[test]
    fn charts_are_valid_pngs() {
        let dir =
            std::env::temp_dir().join(format!("tileshade-bench-charts-{}", std::process::id()));
        let report = sample_report();
        let base = Sweep::preset(Preset::Quick).base_case();
        let paths = write_all(&report, base.as_ref(), &dir).expect("charts are drawn");
        assert_eq!(paths.len(), 4);
        for p in &paths {
            let img = image::open(p).expect("decodes as an image");
            assert!(img.width() >= 800 && img.height() >= 400, "{}", p.display());
            // Something other than the white background was drawn.
            let rgb = img.to_rgb8();
            assert!(
                rgb.pixels().any(|px| px.0 != [255, 255, 255]),
                "{}",
                p.display()
            );
        }
        // An empty report still draws (empty) charts.
        let empty = Report::default();
        write_all(&empty, None, &dir).expect("empty charts are drawn");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
