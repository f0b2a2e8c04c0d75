//! The outputs of a render beyond one RGBA8 PNG: which planes ([`OutputSet`]), the image
//! they come from ([`render_image`]: supersampling, screen tiles, object ids) and one
//! writer per encoding (PNG 8/16-bit, JPEG, NumPy `.npy`), every file written atomically.
//! docs/RULES.md §9 says what each plane holds.

mod compose;
mod encode;
mod false_colour;
mod image;
mod kind;
pub mod npy;

pub use compose::{quantize8, render_image, ImageRequest, ImageStats, MAX_SSAA};
pub use encode::{encode, PngBits};
pub use false_colour::id_colour;
pub use image::Image;
pub use kind::{
    color_format, output_path, planned_files, suffixed_path, FileFormat, OutputFile, OutputKind,
    OutputSet,
};

use crate::atomic_file::write_atomically;
use crate::error::Result;
use std::path::PathBuf;

/// How the files of one image are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WriteOptions {
    pub outputs: OutputSet,
    /// The colour image's encoding ([`color_format`] of its path).
    pub color: FileFormat,
    pub bits: PngBits,
}

/// Encodes every file of `options.outputs` ([`planned_files`]) and writes each
/// atomically to `path_of(file)` (e.g. `|f| output_path(template, f)`). Every file is
/// encoded before the first is written, so an encoding error leaves no file behind.
/// Returns the paths written, in order.
pub fn write_all(
    image: &Image,
    options: &WriteOptions,
    path_of: impl Fn(OutputFile) -> PathBuf,
) -> Result<Vec<PathBuf>> {
    let encoded = planned_files(options.outputs, options.color)
        .into_iter()
        .map(|file| Ok((path_of(file), encode(image, file, options.bits)?)))
        .collect::<Result<Vec<_>>>()?;
    for (path, bytes) in &encoded {
        write_atomically(path, bytes)?;
    }
    Ok(encoded.into_iter().map(|(path, _)| path).collect())
}
