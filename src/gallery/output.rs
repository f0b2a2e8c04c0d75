//! Writing the gallery: `NN-name.png` per panel, the contact sheet `gallery.png` and
//! `gallery.json`, each written to a temporary name and renamed (no partial files).

use super::sheet::contact_sheet;
use super::{Panel, PendingPanel};
use crate::atomic_file::write_atomically;
use crate::error::{Error, Result};
use crate::png_file::write_png_atomically;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The JSON description of the panels: for each its image, scene files, what it shows
/// and its numbers (measured, closed form, tolerance, oracle); and the pending panels.
pub fn gallery_json(
    panels: &[Panel],
    pending: &[PendingPanel],
    backend: &str,
    size: (u32, u32),
) -> Value {
    let panels: Vec<Value> = panels
        .iter()
        .map(|p| {
            json!({
                "id": p.id,
                "image": format!("{}.png", p.id),
                "title": p.title,
                "shows": p.shows,
                "scenes": p.scenes,
                "numbers": p.numbers.iter().map(|n| json!({
                    "name": n.name,
                    "measured": n.measured,
                    "expected": n.expected,
                    "tolerance": n.tolerance,
                    "oracle": n.oracle,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let pending: Vec<Value> = pending
        .iter()
        .map(|p| json!({ "id": p.id, "title": p.title, "waits_for": p.waits_for, "scenes": p.scenes }))
        .collect();
    json!({
        "backend": backend,
        "render_size": [size.0, size.1],
        "sheet": "gallery.png",
        "panels": panels,
        "pending": pending,
    })
}

/// Writes every panel's PNG, `gallery.png` and `gallery.json` into `dir` (created when
/// missing); returns the paths written.
pub fn write_gallery(
    dir: &Path,
    panels: &[Panel],
    pending: &[PendingPanel],
    backend: &str,
    size: (u32, u32),
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    for p in panels {
        let path = dir.join(format!("{}.png", p.id));
        write_png_atomically(&path, p.image.width(), p.image.height(), p.image.as_raw())?;
        written.push(path);
    }
    let sheet = contact_sheet(panels, size.0);
    let path = dir.join("gallery.png");
    write_compact_png(&path, &sheet)?;
    written.push(path);
    let json = gallery_json(panels, pending, backend, size);
    let text = serde_json::to_string_pretty(&json)
        .map_err(|e| Error::internal(format!("gallery.json: {e}")))?;
    let path = dir.join("gallery.json");
    write_atomically(&path, format!("{text}\n").as_bytes())?;
    written.push(path);
    Ok(written)
}

/// Writes `image` as an RGB PNG with the best compression (the sheet is meant to be
/// committed and shown in the README), atomically.
fn write_compact_png(path: &Path, image: &image::RgbaImage) -> Result<()> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let rgb = image::DynamicImage::ImageRgba8(image.clone()).into_rgb8();
    let mut encoded = Vec::new();
    PngEncoder::new_with_quality(&mut encoded, CompressionType::Best, FilterType::Adaptive)
        .write_image(
            rgb.as_raw(),
            rgb.width(),
            rgb.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| Error::Encode {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    write_atomically(path, &encoded)
}
