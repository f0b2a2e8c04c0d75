//! The font shipped with the program and text drawn with it onto RGBA images.
//!
//! [`FONT_TTF`] is DejaVu Sans (`assets/fonts/DejaVuSans.ttf`, Bitstream Vera licence in
//! `assets/fonts/LICENSE`), embedded in the binary: the gallery's captions and the bench
//! charts need no system font.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use image::{Rgba, RgbaImage};

/// DejaVu Sans, embedded.
pub static FONT_TTF: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The embedded font (a valid TrueType file, checked by the unit test below; `None`
/// would draw no text rather than fail).
fn font() -> Option<FontRef<'static>> {
    FontRef::try_from_slice(FONT_TTF).ok()
}

/// Width in pixels of `text` at `px` pixels per em (advances and kerning).
pub fn text_width(text: &str, px: f32) -> f32 {
    let Some(font) = font() else {
        return 0.0;
    };
    let scaled = font.as_scaled(PxScale::from(px));
    let mut width = 0.0;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            width += scaled.kern(p, id);
        }
        width += scaled.h_advance(id);
        previous = Some(id);
    }
    width
}

/// Height of one line of text at `px` (ascent − descent + line gap), in pixels.
pub fn line_height(px: f32) -> f32 {
    let Some(font) = font() else {
        return px * 1.2;
    };
    let scaled = font.as_scaled(PxScale::from(px));
    scaled.ascent() - scaled.descent() + scaled.line_gap()
}

/// Draws `text` with its top-left corner at `(x, y)` (the baseline one ascent below),
/// blending `colour` over the image by glyph coverage; what falls outside is clipped.
pub fn draw_text(image: &mut RgbaImage, x: f32, y: f32, px: f32, colour: [u8; 3], text: &str) {
    let Some(font) = font() else {
        return;
    };
    let scaled = font.as_scaled(PxScale::from(px));
    let baseline = y + scaled.ascent();
    let mut caret = x;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(PxScale::from(px), point(caret, baseline));
        caret += scaled.h_advance(id);
        previous = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px_x = bounds.min.x as i64 + gx as i64;
            let px_y = bounds.min.y as i64 + gy as i64;
            if px_x < 0 || px_y < 0 || px_x >= image.width() as i64 || px_y >= image.height() as i64
            {
                return;
            }
            let a = coverage.clamp(0.0, 1.0);
            let pixel = image.get_pixel_mut(px_x as u32, px_y as u32);
            for k in 0..3 {
                let blended = pixel[k] as f32 * (1.0 - a) + colour[k] as f32 * a;
                pixel[k] = blended.round() as u8;
            }
        });
    }
}

/// Splits `text` into lines no wider than `max_width` pixels at `px` (at word breaks; a
/// single word wider than that gets a line of its own).
pub fn wrap(text: &str, px: f32, max_width: f32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if text_width(&candidate, px) <= max_width || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Fills the rectangle `[x, x + w) × [y, y + h)` (clipped to the image) with `colour`.
pub fn fill_rect(image: &mut RgbaImage, x: i64, y: i64, w: i64, h: i64, colour: [u8; 3]) {
    let (iw, ih) = (image.width() as i64, image.height() as i64);
    for py in y.max(0)..(y + h).min(ih) {
        for px in x.max(0)..(x + w).min(iw) {
            image.put_pixel(
                px as u32,
                py as u32,
                Rgba([colour[0], colour[1], colour[2], 255]),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_draws_text() {
        assert!(FontRef::try_from_slice(FONT_TTF).is_ok());
        let w = text_width("Gallery", 20.0);
        assert!(w > 40.0 && w < 120.0, "{w}");
        let mut image = RgbaImage::from_pixel(120, 30, Rgba([255, 255, 255, 255]));
        draw_text(&mut image, 2.0, 2.0, 20.0, [0, 0, 0], "Gallery");
        let dark = image.pixels().filter(|p| p[0] < 128).count();
        assert!(dark > 50, "{dark} dark pixels");
        // Nothing is drawn right of the text's advance.
        let right = (w + 4.0) as u32;
        assert!((right..120).all(|x| (0..30).all(|y| image.get_pixel(x, y)[0] == 255)));
        assert_eq!(
            wrap("a bb ccc", 20.0, text_width("a bb", 20.0) + 0.5),
            ["a bb", "ccc"]
        );
    }
}
