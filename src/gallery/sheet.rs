//! Drawing the panels: a render with a label, renders side by side, a zoomed crop, the
//! profile plot of one scan line, and the captioned contact sheet.

use super::{Number, Panel};
use crate::frame::Frame;
use crate::text::{draw_text, fill_rect, line_height, text_width, wrap};
use image::{imageops, Rgba, RgbaImage};

/// Background of composites and of the sheet.
const PAPER: [u8; 3] = [24, 24, 28];
/// Caption text.
const INK: [u8; 3] = [235, 235, 235];
/// Secondary caption text (the numbers).
const INK_NUMBERS: [u8; 3] = [170, 210, 255];
/// Pixels between images in a composite.
pub const GAP: u32 = 4;

/// The frame's RGBA8 pixels as an image.
pub fn image_of(frame: &Frame) -> RgbaImage {
    RgbaImage::from_raw(frame.width, frame.height, frame.rgba8.clone())
        .unwrap_or_else(|| RgbaImage::new(frame.width, frame.height))
}

/// Text size for labels on an image `height` pixels high.
fn label_px(height: u32) -> f32 {
    (height as f32 / 15.0).clamp(10.0, 28.0)
}

/// `image` with `text` in its top-left corner on a dark strip.
pub fn labelled(mut image: RgbaImage, text: &str) -> RgbaImage {
    if text.is_empty() {
        return image;
    }
    let px = label_px(image.height());
    let w = text_width(text, px) + px * 0.6;
    let h = line_height(px) + px * 0.2;
    fill_rect(
        &mut image,
        0,
        0,
        w.ceil() as i64,
        h.ceil() as i64,
        [0, 0, 0],
    );
    draw_text(&mut image, px * 0.3, px * 0.1, px, INK, text);
    image
}

/// A frame with a label.
pub fn labelled_frame(frame: &Frame, text: &str) -> RgbaImage {
    labelled(image_of(frame), text)
}

/// Images side by side (tops aligned) on the paper colour, [`GAP`] pixels apart.
pub fn side_by_side(images: &[RgbaImage]) -> RgbaImage {
    let width =
        images.iter().map(|i| i.width()).sum::<u32>() + GAP * images.len().saturating_sub(1) as u32;
    let height = images.iter().map(|i| i.height()).max().unwrap_or(1);
    let mut out = RgbaImage::from_pixel(width.max(1), height, paper());
    let mut x = 0i64;
    for image in images {
        imageops::overlay(&mut out, image, x, 0);
        x += (image.width() + GAP) as i64;
    }
    out
}

/// Images one above the other (left aligned), [`GAP`] pixels apart.
pub fn stacked(images: &[RgbaImage]) -> RgbaImage {
    let height = images.iter().map(|i| i.height()).sum::<u32>()
        + GAP * images.len().saturating_sub(1) as u32;
    let width = images.iter().map(|i| i.width()).max().unwrap_or(1);
    let mut out = RgbaImage::from_pixel(width, height.max(1), paper());
    let mut y = 0i64;
    for image in images {
        imageops::overlay(&mut out, image, 0, y);
        y += (image.height() + GAP) as i64;
    }
    out
}

fn paper() -> Rgba<u8> {
    Rgba([PAPER[0], PAPER[1], PAPER[2], 255])
}

/// The `1/factor`-size crop of `image` centred on `(cx, cy)` (moved inside the image),
/// enlarged `factor` times with nearest-neighbour sampling so pixels stay visible, and the
/// source with the crop's outline drawn in `colour`.
pub fn zoomed(
    image: &RgbaImage,
    (cx, cy): (u32, u32),
    factor: u32,
    colour: [u8; 3],
) -> (RgbaImage, RgbaImage) {
    let factor = factor.max(1);
    let (w, h) = (
        (image.width() / factor).max(1),
        (image.height() / factor).max(1),
    );
    let x0 = cx.saturating_sub(w / 2).min(image.width() - w);
    let y0 = cy.saturating_sub(h / 2).min(image.height() - h);
    let crop = imageops::crop_imm(image, x0, y0, w, h).to_image();
    let big = imageops::resize(&crop, w * factor, h * factor, imageops::FilterType::Nearest);
    let mut marked = image.clone();
    let (x0, y0, w, h) = (x0 as i64, y0 as i64, w as i64, h as i64);
    for (x, y, rw, rh) in [
        (x0 - 1, y0 - 1, w + 2, 1),
        (x0 - 1, y0 + h, w + 2, 1),
        (x0 - 1, y0, 1, h),
        (x0 + w, y0, 1, h),
    ] {
        fill_rect(&mut marked, x, y, rw, rh, colour);
    }
    (marked, big)
}

/// One curve of a [`profile_plot`].
pub struct Series<'a> {
    pub label: &'a str,
    pub colour: [u8; 3],
    /// One value per image column; NaN where there is none (background).
    pub values: &'a [f64],
}

/// A `width × height` plot of values along one scan line: x is the image column (so it
/// lines up with the image above it), y the value from 0 to `y_max`; dashed vertical
/// lines at `markers` (column positions) labelled `marker_label`.
pub fn profile_plot(
    width: u32,
    height: u32,
    series: &[Series],
    y_max: f64,
    markers: &[f64],
    marker_label: &str,
) -> RgbaImage {
    let mut image = RgbaImage::from_pixel(width, height, Rgba([250, 250, 250, 255]));
    let px = label_px(height * 2).min(16.0);
    let (top, bottom) = (line_height(px) as i64 + 4, height as i64 - 6);
    let y_of = |v: f64| bottom as f64 - (v / y_max).clamp(0.0, 1.0) * (bottom - top) as f64;
    for &m in markers {
        let x = m.round() as i64;
        let mut y = top;
        while y < bottom {
            fill_rect(&mut image, x, y, 1, 4, [150, 150, 150]);
            y += 7;
        }
    }
    fill_rect(&mut image, 0, bottom, width as i64, 1, [80, 80, 80]);
    for s in series {
        let mut previous: Option<(i64, f64)> = None;
        for (x, &v) in s.values.iter().enumerate() {
            if !v.is_finite() {
                previous = None;
                continue;
            }
            let y = y_of(v);
            if let Some((_, py)) = previous {
                let (a, b) = (py.min(y).floor() as i64, py.max(y).ceil() as i64);
                fill_rect(&mut image, x as i64, a, 2, (b - a).max(2), s.colour);
            } else {
                fill_rect(&mut image, x as i64, y as i64, 2, 2, s.colour);
            }
            previous = Some((x as i64, y));
        }
    }
    let mut x = 4.0;
    for s in series {
        fill_rect(&mut image, x as i64, (top / 2 - 1).max(0), 14, 3, s.colour);
        draw_text(&mut image, x + 18.0, 1.0, px, [20, 20, 20], s.label);
        x += 18.0 + text_width(s.label, px) + 14.0;
    }
    if !markers.is_empty() {
        fill_rect(&mut image, x as i64, 2, 1, 4, [150, 150, 150]);
        fill_rect(&mut image, x as i64, 9, 1, 4, [150, 150, 150]);
        draw_text(&mut image, x + 6.0, 1.0, px, [20, 20, 20], marker_label);
    }
    image
}

/// Width of one cell of the contact sheet.
/// Columns of the contact sheet.
const SHEET_COLUMNS: usize = 2;

/// The captioned contact sheet: every panel scaled to fit a cell, its title and what it
/// shows under it, then its numbers.
/// Cells are as wide as two renders side by side (the widest panel image not enlarged).
pub fn contact_sheet(panels: &[Panel], render_width: u32) -> RgbaImage {
    let title_px = 17.0;
    let body_px = 14.0;
    let cell_width = (2 * render_width + GAP).max(360);
    let cells: Vec<RgbaImage> = panels
        .iter()
        .map(|p| cell(p, cell_width, title_px, body_px))
        .collect();
    let mut rows = Vec::new();
    for chunk in cells.chunks(SHEET_COLUMNS) {
        rows.push(side_by_side_padded(chunk));
    }
    let sheet = stacked(&rows);
    let mut out = RgbaImage::from_pixel(sheet.width() + 2 * 12, sheet.height() + 2 * 12, paper());
    imageops::overlay(&mut out, &sheet, 12, 12);
    out
}

/// Cells side by side with a wider gap.
fn side_by_side_padded(cells: &[RgbaImage]) -> RgbaImage {
    let spaced: Vec<RgbaImage> = cells
        .iter()
        .map(|c| {
            let mut wide = RgbaImage::from_pixel(c.width() + 16, c.height() + 12, paper());
            imageops::overlay(&mut wide, c, 0, 0);
            wide
        })
        .collect();
    side_by_side(&spaced)
}

/// One panel of the sheet: the image scaled down to `cell_width` where it is wider, the
/// caption under it.
fn cell(panel: &Panel, cell_width: u32, title_px: f32, body_px: f32) -> RgbaImage {
    let scale = (cell_width as f32 / panel.image.width() as f32).min(1.0);
    let (w, h) = (
        (panel.image.width() as f32 * scale).round() as u32,
        (panel.image.height() as f32 * scale).round() as u32,
    );
    let image = if scale < 1.0 {
        imageops::resize(
            &panel.image,
            w.max(1),
            h.max(1),
            imageops::FilterType::Triangle,
        )
    } else {
        panel.image.clone()
    };
    let width = cell_width as f32;
    let mut lines: Vec<(String, f32, [u8; 3])> = Vec::new();
    for l in wrap(&format!("{}  {}", panel.id, panel.title), title_px, width) {
        lines.push((l, title_px, INK));
    }
    for l in wrap(&panel.shows, body_px, width) {
        lines.push((l, body_px, INK));
    }
    for n in &panel.numbers {
        for l in wrap(&number_line(n), body_px, width) {
            lines.push((l, body_px, INK_NUMBERS));
        }
    }
    let text_height: f32 = lines.iter().map(|(_, px, _)| line_height(*px)).sum();
    let mut out = RgbaImage::from_pixel(cell_width, h + 6 + text_height.ceil() as u32, paper());
    imageops::overlay(
        &mut out,
        &image,
        ((cell_width - w.min(cell_width)) / 2) as i64,
        0,
    );
    let mut y = (h + 6) as f32;
    for (l, px, colour) in &lines {
        draw_text(&mut out, 0.0, y, *px, *colour, l);
        y += line_height(*px);
    }
    out
}

/// `• name measured (closed form x)`.
fn number_line(n: &Number) -> String {
    format!("• {}", n.caption())
}
