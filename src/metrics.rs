//! Error metrics between two [`Frame`]s, shared by the tests and the benchmark harness.
//!
//! [`compare`] measures two frames of equal size: on the 8-bit colour always, on the
//! linear colour when both frames kept it, and on the visibility buffers when both kept
//! them. [`difference_image`] draws where they differ and [`write_png_atomically`] saves
//! that picture without ever leaving a partial file behind.
//!
//! Colour metrics are over the three RGB channels of every pixel (alpha is ignored):
//! `mean_abs = Σ|a − b| / (3 N)`, `rmse = sqrt(Σ(a − b)² / (3 N))`,
//! `psnr = 20 log10(peak / rmse)` (peak 255 on 8-bit values, 1 on linear ones; infinite
//! when the frames are equal).

use crate::error::{Error, Result};
use crate::frame::{Frame, NO_TRIANGLE};
use serde::Serialize;
use std::fmt;
use std::path::Path;

/// Metrics over 8-bit values, in quantization levels (0–255).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rgba8Metrics {
    /// Largest channel difference.
    pub max_abs: u8,
    pub mean_abs: f64,
    pub rmse: f64,
    /// `20 log10(255 / rmse)`; `f64::INFINITY` when equal.
    pub psnr_db: f64,
    /// Share of pixels (0–1) whose largest channel difference is more than 1 level.
    pub share_over_one_level: f64,
}

/// Metrics over linear colour in `[0, 1]`.
///
/// Pixels where either frame has a NaN channel are counted in `nan_pixels_*` and left
/// out of every other value here (so one NaN does not hide the rest of the picture).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinearMetrics {
    /// Largest channel difference.
    pub max_abs: f64,
    pub mean_abs: f64,
    pub rmse: f64,
    /// `20 log10(1 / rmse)`; `f64::INFINITY` when equal.
    pub psnr_db: f64,
    /// Share of the compared pixels (0–1) whose largest channel difference exceeds 1/255.
    pub share_over_one_level: f64,
    /// Pixels of the first frame with a NaN channel.
    pub nan_pixels_a: usize,
    /// Pixels of the second frame with a NaN channel.
    pub nan_pixels_b: usize,
}

/// Metrics over the visibility buffers.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct VisibilityMetrics {
    /// Pixels covered in one frame and not in the other.
    pub coverage_mismatches: usize,
    /// Pixels covered in both frames by different triangle ids.
    pub different_triangle: usize,
}

/// Everything [`compare`] measures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    pub width: u32,
    pub height: u32,
    pub rgba8: Rgba8Metrics,
    /// When both frames kept `linear_rgb`.
    pub linear: Option<LinearMetrics>,
    /// When both frames kept `visibility`.
    pub visibility: Option<VisibilityMetrics>,
}

impl Metrics {
    /// Number of pixels compared.
    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }
}

impl fmt::Display for Metrics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.rgba8;
        write!(
            f,
            "{}x{} rgba8: max {} mean {:.4} rmse {:.4} psnr {:.2} dB >1lvl {:.4}%",
            self.width,
            self.height,
            e.max_abs,
            e.mean_abs,
            e.rmse,
            e.psnr_db,
            100.0 * e.share_over_one_level
        )?;
        if let Some(l) = &self.linear {
            write!(
                f,
                "; linear: max {:.3e} mean {:.3e} rmse {:.3e} psnr {:.2} dB >1/255 {:.4}% nan {}/{}",
                l.max_abs,
                l.mean_abs,
                l.rmse,
                l.psnr_db,
                100.0 * l.share_over_one_level,
                l.nan_pixels_a,
                l.nan_pixels_b
            )?;
        }
        if let Some(v) = &self.visibility {
            write!(
                f,
                "; coverage mismatches {} different triangle {}",
                v.coverage_mismatches, v.different_triangle
            )?;
        }
        Ok(())
    }
}

/// `20 log10(peak / rmse)`, infinite for `rmse == 0`.
fn psnr(peak: f64, rmse: f64) -> f64 {
    if rmse == 0.0 {
        f64::INFINITY
    } else {
        20.0 * (peak / rmse).log10()
    }
}

/// Checks that `a` and `b` have the same size and that every buffer they carry matches it.
fn check_sizes(a: &Frame, b: &Frame) -> Result<usize> {
    if (a.width, a.height) != (b.width, b.height) {
        return Err(Error::invalid(format!(
            "metrics: frame sizes differ ({}x{} vs {}x{})",
            a.width, a.height, b.width, b.height
        )));
    }
    let n = a.width as usize * a.height as usize;
    for (which, f) in [("first", a), ("second", b)] {
        let bad = |what: &str, len: usize, want: usize| {
            Error::invalid(format!(
                "metrics: the {which} frame's {what} has {len} entries, {want} expected for {}x{}",
                f.width, f.height
            ))
        };
        if f.rgba8.len() != 4 * n {
            return Err(bad("rgba8", f.rgba8.len(), 4 * n));
        }
        if let Some(l) = &f.linear_rgb {
            if l.len() != n {
                return Err(bad("linear_rgb", l.len(), n));
            }
        }
        if let Some(v) = &f.visibility {
            if v.len() != n {
                return Err(bad("visibility", v.len(), n));
            }
        }
    }
    Ok(n)
}

fn rgba8_metrics(a: &[u8], b: &[u8], n: usize) -> Rgba8Metrics {
    let (mut max_abs, mut sum, mut sum_sq, mut over) = (0u8, 0u64, 0u64, 0usize);
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let mut pixel_max = 0u8;
        for c in 0..3 {
            let d = pa[c].abs_diff(pb[c]);
            pixel_max = pixel_max.max(d);
            sum += u64::from(d);
            sum_sq += u64::from(d) * u64::from(d);
        }
        max_abs = max_abs.max(pixel_max);
        over += usize::from(pixel_max > 1);
    }
    let values = (3 * n).max(1) as f64;
    let rmse = (sum_sq as f64 / values).sqrt();
    Rgba8Metrics {
        max_abs,
        mean_abs: sum as f64 / values,
        rmse,
        psnr_db: psnr(255.0, rmse),
        share_over_one_level: over as f64 / n.max(1) as f64,
    }
}

fn has_nan(p: &[f32; 3]) -> bool {
    p.iter().any(|c| c.is_nan())
}

fn linear_metrics(a: &[[f32; 3]], b: &[[f32; 3]]) -> LinearMetrics {
    let (mut nan_a, mut nan_b, mut compared) = (0usize, 0usize, 0usize);
    let (mut max_abs, mut sum, mut sum_sq, mut over) = (0.0f64, 0.0f64, 0.0f64, 0usize);
    for (pa, pb) in a.iter().zip(b) {
        let (na, nb) = (has_nan(pa), has_nan(pb));
        nan_a += usize::from(na);
        nan_b += usize::from(nb);
        if na || nb {
            continue;
        }
        compared += 1;
        let mut pixel_max = 0.0f64;
        for c in 0..3 {
            let d = (f64::from(pa[c]) - f64::from(pb[c])).abs();
            pixel_max = pixel_max.max(d);
            sum += d;
            sum_sq += d * d;
        }
        max_abs = max_abs.max(pixel_max);
        over += usize::from(pixel_max > 1.0 / 255.0);
    }
    let values = (3 * compared).max(1) as f64;
    let rmse = (sum_sq / values).sqrt();
    LinearMetrics {
        max_abs,
        mean_abs: sum / values,
        rmse,
        psnr_db: psnr(1.0, rmse),
        share_over_one_level: over as f64 / compared.max(1) as f64,
        nan_pixels_a: nan_a,
        nan_pixels_b: nan_b,
    }
}

fn visibility_metrics(a: &[u32], b: &[u32]) -> VisibilityMetrics {
    let mut m = VisibilityMetrics {
        coverage_mismatches: 0,
        different_triangle: 0,
    };
    for (&ia, &ib) in a.iter().zip(b) {
        match (ia == NO_TRIANGLE, ib == NO_TRIANGLE) {
            (true, true) => {}
            (false, false) => m.different_triangle += usize::from(ia != ib),
            _ => m.coverage_mismatches += 1,
        }
    }
    m
}

/// Measures how `a` differs from `b` (symmetric except for the order of the NaN counts).
///
/// Errors when the sizes differ or a buffer's length does not match the size.
pub fn compare(a: &Frame, b: &Frame) -> Result<Metrics> {
    let n = check_sizes(a, b)?;
    Ok(Metrics {
        width: a.width,
        height: a.height,
        rgba8: rgba8_metrics(&a.rgba8, &b.rgba8, n),
        linear: match (&a.linear_rgb, &b.linear_rgb) {
            (Some(la), Some(lb)) => Some(linear_metrics(la, lb)),
            _ => None,
        },
        visibility: match (&a.visibility, &b.visibility) {
            (Some(va), Some(vb)) => Some(visibility_metrics(va, vb)),
            _ => None,
        },
    })
}

/// The colour of pixels covered in one frame only, in [`difference_image`].
pub const COVERAGE_MISMATCH_COLOUR: [u8; 4] = [255, 0, 255, 255];
/// The colour of pixels with a NaN in either frame's linear colour, in [`difference_image`].
pub const NAN_COLOUR: [u8; 4] = [255, 255, 0, 255];

/// An RGBA8 picture (same size as the frames) of `|a − b|` per channel times `gain`,
/// clamped to 255: from the linear colour when both frames kept it (so differences below
/// one level show with a large gain), from the 8-bit colour otherwise. Pixels covered in
/// only one frame (when both kept visibility) are [`COVERAGE_MISMATCH_COLOUR`]; pixels
/// with a NaN are [`NAN_COLOUR`].
///
/// Errors as [`compare`] does.
pub fn difference_image(a: &Frame, b: &Frame, gain: f32) -> Result<Vec<u8>> {
    let n = check_sizes(a, b)?;
    let gain = f64::from(gain);
    let scale = |d: f64| (d * gain).round().clamp(0.0, 255.0) as u8;
    let mut out = Vec::with_capacity(4 * n);
    for i in 0..n {
        let covered = |f: &Frame| f.visibility.as_ref().map(|v| v[i] != NO_TRIANGLE);
        let mismatch = matches!(
            (covered(a), covered(b)),
            (Some(ca), Some(cb)) if ca != cb
        );
        let pixel = match (&a.linear_rgb, &b.linear_rgb) {
            _ if mismatch => COVERAGE_MISMATCH_COLOUR,
            (Some(la), Some(lb)) => {
                if has_nan(&la[i]) || has_nan(&lb[i]) {
                    NAN_COLOUR
                } else {
                    let d =
                        |c: usize| scale(255.0 * (f64::from(la[i][c]) - f64::from(lb[i][c])).abs());
                    [d(0), d(1), d(2), 255]
                }
            }
            _ => {
                let d =
                    |c: usize| scale(f64::from(a.rgba8[4 * i + c].abs_diff(b.rgba8[4 * i + c])));
                [d(0), d(1), d(2), 255]
            }
        };
        out.extend_from_slice(&pixel);
    }
    Ok(out)
}

pub use crate::png_file::write_png_atomically;

/// [`difference_image`] of `a` and `b` written to `path` with [`write_png_atomically`].
pub fn write_difference_png(path: &Path, a: &Frame, b: &Frame, gain: f32) -> Result<()> {
    let rgba8 = difference_image(a, b, gain)?;
    write_png_atomically(path, a.width, a.height, &rgba8)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `w × h` frame of one grey level with every optional buffer.
    fn frame(w: u32, h: u32, level: u8) -> Frame {
        let n = (w * h) as usize;
        Frame {
            width: w,
            height: h,
            rgba8: [level, level, level, 255].repeat(n),
            linear_rgb: Some(vec![[f32::from(level) / 255.0; 3]; n]),
            visibility: Some(vec![7; n]),
            coverage: None,
            ..Frame::default()
        }
    }

    #[test]
    fn identical_frames_measure_zero() {
        let a = frame(3, 2, 100);
        let m = compare(&a, &a.clone()).expect("same size");
        assert_eq!(m.rgba8.max_abs, 0);
        assert_eq!(m.rgba8.mean_abs, 0.0);
        assert_eq!(m.rgba8.rmse, 0.0);
        assert_eq!(m.rgba8.psnr_db, f64::INFINITY);
        assert_eq!(m.rgba8.share_over_one_level, 0.0);
        let l = m.linear.as_ref().expect("both linear");
        assert_eq!((l.max_abs, l.mean_abs, l.rmse), (0.0, 0.0, 0.0));
        assert_eq!(l.psnr_db, f64::INFINITY);
        assert_eq!((l.nan_pixels_a, l.nan_pixels_b), (0, 0));
        assert_eq!(
            m.visibility,
            Some(VisibilityMetrics {
                coverage_mismatches: 0,
                different_triangle: 0
            })
        );
        let diff = difference_image(&a, &a, 100.0).expect("same size");
        assert_eq!(diff, [0, 0, 0, 255].repeat(6));
    }

    #[test]
    fn one_pixel_off_by_three_levels() {
        // 2×2, pixel 1 green channel +3: 12 channel values, one differs by 3.
        let a = frame(2, 2, 100);
        let mut b = a.clone();
        b.rgba8[4 + 1] = 103;
        if let Some(l) = b.linear_rgb.as_mut() {
            l[1][1] = 103.0 / 255.0;
        }
        let m = compare(&a, &b).expect("same size");
        assert_eq!(m.rgba8.max_abs, 3);
        assert_eq!(m.rgba8.mean_abs, 0.25); // 3 / 12
        assert!((m.rgba8.rmse - 0.75f64.sqrt()).abs() < 1e-15); // sqrt(9 / 12)
        let want_psnr = 20.0 * (255.0 / 0.75f64.sqrt()).log10(); // ≈ 49.38 dB
        assert!((m.rgba8.psnr_db - want_psnr).abs() < 1e-12);
        assert!((m.rgba8.psnr_db - 49.3802).abs() < 1e-4);
        assert_eq!(m.rgba8.share_over_one_level, 0.25);
        // Linear: the same in units of 1/255 (up to f32 rounding).
        let l = m.linear.as_ref().expect("both linear");
        assert!((l.max_abs - 3.0 / 255.0).abs() < 1e-7);
        assert!((l.mean_abs - 0.25 / 255.0).abs() < 1e-8);
        assert!((l.rmse - 0.75f64.sqrt() / 255.0).abs() < 1e-8);
        assert!((l.psnr_db - want_psnr).abs() < 1e-4);
        assert_eq!(l.share_over_one_level, 0.25);
        // Symmetric.
        assert_eq!(compare(&b, &a).expect("same size").rgba8, m.rgba8);
        // One level is not "over one level".
        b.rgba8[4 + 1] = 101;
        let m = compare(&a, &b).expect("same size");
        assert_eq!(m.rgba8.share_over_one_level, 0.0);
        assert_eq!(m.rgba8.max_abs, 1);
    }

    #[test]
    fn difference_image_amplifies_and_marks_coverage() {
        let a = frame(2, 1, 100);
        let mut b = a.clone();
        b.rgba8[0] = 102; // pixel 0 red +2 levels
        if let Some(l) = b.linear_rgb.as_mut() {
            l[0][0] = 102.0 / 255.0;
        }
        if let Some(v) = b.visibility.as_mut() {
            v[1] = NO_TRIANGLE;
        }
        let diff = difference_image(&a, &b, 10.0).expect("same size");
        assert_eq!(&diff[0..4], &[20, 0, 0, 255]);
        assert_eq!(&diff[4..8], &COVERAGE_MISMATCH_COLOUR);
        // Without linear colour it uses the 8-bit values; large gains clamp.
        let (mut a8, mut b8) = (a.clone(), b.clone());
        a8.linear_rgb = None;
        b8.linear_rgb = None;
        let diff = difference_image(&a8, &b8, 200.0).expect("same size");
        assert_eq!(&diff[0..4], &[255, 0, 0, 255]);
        let m = compare(&a, &b).expect("same size");
        let v = m.visibility.expect("both visibility");
        assert_eq!(v.coverage_mismatches, 1);
        assert_eq!(v.different_triangle, 0);
    }

    #[test]
    fn coverage_and_triangle_mismatches_are_counted_apart() {
        let a = frame(4, 1, 0);
        let mut b = a.clone();
        if let (Some(va), Some(vb)) = (a.visibility.as_ref(), b.visibility.as_mut()) {
            assert_eq!(va, &vec![7; 4]);
            *vb = vec![7, 8, NO_TRIANGLE, 9];
        }
        let mut a2 = a.clone();
        a2.visibility = Some(vec![7, 7, 7, NO_TRIANGLE]);
        let v = compare(&a2, &b).expect("same size").visibility;
        assert_eq!(
            v,
            Some(VisibilityMetrics {
                coverage_mismatches: 2,
                different_triangle: 1
            })
        );
        // Only one frame with visibility: not measured.
        b.visibility = None;
        assert_eq!(compare(&a, &b).expect("same size").visibility, None);
    }

    #[test]
    fn nans_are_counted_and_left_out() {
        let a = frame(2, 2, 50);
        let mut b = a.clone();
        if let Some(l) = b.linear_rgb.as_mut() {
            l[0][2] = f32::NAN;
            l[3] = [f32::NAN; 3];
            l[1][0] += 0.5;
        }
        let m = compare(&a, &b).expect("same size");
        let l = m.linear.as_ref().expect("both linear");
        assert_eq!((l.nan_pixels_a, l.nan_pixels_b), (0, 2));
        // The two clean pixels: one channel off by 0.5 out of 6 values.
        assert!((l.max_abs - 0.5).abs() < 1e-7);
        assert!((l.mean_abs - 0.5 / 6.0).abs() < 1e-7);
        assert!(l.rmse.is_finite());
        assert_eq!(l.share_over_one_level, 0.5);
        let l = compare(&b, &a)
            .expect("same size")
            .linear
            .expect("both linear");
        assert_eq!((l.nan_pixels_a, l.nan_pixels_b), (2, 0));
        let diff = difference_image(&a, &b, 1.0).expect("same size");
        assert_eq!(&diff[0..4], &NAN_COLOUR);
        assert_eq!(&diff[12..16], &NAN_COLOUR);
        // Only one frame with linear colour: not measured.
        b.linear_rgb = None;
        assert_eq!(compare(&a, &b).expect("same size").linear, None);
    }

    #[test]
    fn size_mismatches_are_errors() {
        let e = compare(&frame(2, 2, 0), &frame(4, 1, 0)).expect_err("sizes differ");
        assert!(e.to_string().contains("2x2 vs 4x1"), "{e}");
        assert!(difference_image(&frame(2, 2, 0), &frame(2, 3, 0), 1.0).is_err());
        let mut short = frame(2, 2, 0);
        short.rgba8.pop();
        let e = compare(&frame(2, 2, 0), &short).expect_err("short buffer");
        assert!(e.to_string().contains("second frame's rgba8"), "{e}");
        let mut short = frame(2, 2, 0);
        short.visibility = Some(vec![0; 3]);
        assert!(compare(&short, &frame(2, 2, 0)).is_err());
    }

    #[test]
    fn display_is_one_line_and_serializes() {
        let a = frame(2, 2, 100);
        let mut b = a.clone();
        b.rgba8[0] = 110;
        let m = compare(&a, &b).expect("same size");
        let line = m.to_string();
        assert!(!line.contains('\n'), "{line}");
        assert!(line.contains("max 10"), "{line}");
        assert!(line.contains("coverage mismatches 0"), "{line}");
        let toml = toml::to_string(&m).expect("serializes");
        assert!(toml.contains("max_abs = 10"), "{toml}");
    }

    #[test]
    fn png_is_written_atomically() {
        let dir = std::env::temp_dir().join(format!("tileshade-metrics-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("diff.png");
        let (a, mut b) = (frame(2, 1, 10), frame(2, 1, 10));
        b.rgba8[4] = 20;
        if let Some(l) = b.linear_rgb.as_mut() {
            l[1][0] = 20.0 / 255.0;
        }
        write_difference_png(&path, &a, &b, 2.0).expect("writes");
        let img = image::open(&path).expect("reads back").to_rgba8();
        assert_eq!(img.get_pixel(1, 0).0, [20, 0, 0, 255]);
        let entries = std::fs::read_dir(&dir).expect("lists").count();
        assert_eq!(entries, 1, "no temporary file is left");
        // A directory in the way: the error names the path and nothing is left.
        let blocked = dir.join("blocked.png");
        std::fs::create_dir_all(&blocked).expect("blocker");
        let e = write_png_atomically(&blocked, 1, 1, &[0, 0, 0, 255]).expect_err("blocked");
        assert!(e.to_string().contains("blocked.png"), "{e}");
        assert_eq!(std::fs::read_dir(&dir).expect("lists").count(), 2);
        std::fs::remove_dir_all(&dir).expect("cleanup");
    }
}
