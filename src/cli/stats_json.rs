//! `--stats-json FILE`: what rendering each image did, as JSON, for batch logs.

use crate::atomic_file::write_atomically;
use crate::backend::Backend;
use crate::error::{Error, Result};
use crate::outputs::ImageStats;
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

/// The JSON object of one image: size, samples and tiles, GPU time per pass (summed over
/// the screen tiles), wall time, the backend's counters, warnings and the files written.
pub fn image_entry(backend: &dyn Backend, stats: &ImageStats, files: &[PathBuf]) -> Value {
    let passes: Vec<Value> = stats
        .passes
        .iter()
        .map(|(name, ns)| json!({ "name": name, "gpu_ms": ns / 1e6 }))
        .collect();
    let counts: Map<String, Value> = stats
        .counts
        .iter()
        .map(|(name, value)| (name.clone(), json!(value)))
        .collect();
    json!({
        "files": files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "backend": backend.name(),
        "device": backend.device(),
        "width": stats.width,
        "height": stats.height,
        "ssaa": stats.ssaa,
        "samples": [stats.samples_width, stats.samples_height],
        "tiles": stats.tiles,
        "passes": passes,
        "gpu_ms": stats.passes.iter().map(|(_, ns)| ns).sum::<f64>() / 1e6,
        "wall_ms": stats.wall_seconds * 1e3,
        "counts": counts,
        "warnings": stats.warnings,
    })
}

/// Writes `{"images": [...]}` to `path` atomically.
pub fn write(path: &Path, images: &[Value]) -> Result<()> {
    let text = serde_json::to_string_pretty(&json!({ "images": images }))
        .map_err(|e| Error::internal(format!("--stats-json: {e}")))?;
    write_atomically(path, format!("{text}\n").as_bytes())
}
