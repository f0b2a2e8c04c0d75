//! Which outputs a render writes, and the file each one goes to.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// One output plane of a rendered image (`--outputs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum OutputKind {
    /// The shaded colour (PNG 8/16-bit or JPEG).
    Color,
    /// Coverage as opacity: the share of a pixel's samples some triangle covers.
    Alpha,
    /// View depth (distance along the view axis) of the visible surface.
    Depth,
    /// World-space shading normal of the visible surface.
    Normal,
    /// Visible triangle id and object (mesh instance) id.
    Id,
    /// Object coverage: 255 where a triangle covers the pixel, 0 elsewhere.
    Mask,
}

impl OutputKind {
    /// Every kind, in the order files are written.
    pub const ALL: [OutputKind; 6] = [
        OutputKind::Color,
        OutputKind::Alpha,
        OutputKind::Depth,
        OutputKind::Normal,
        OutputKind::Id,
        OutputKind::Mask,
    ];

    /// The name `--outputs` and the `{output}` file-name placeholder use.
    pub fn name(self) -> &'static str {
        match self {
            OutputKind::Color => "color",
            OutputKind::Alpha => "alpha",
            OutputKind::Depth => "depth",
            OutputKind::Normal => "normal",
            OutputKind::Id => "id",
            OutputKind::Mask => "mask",
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// A set of [`OutputKind`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct OutputSet(u8);

impl OutputSet {
    /// Only the colour image (what `tileshade render` writes without `--outputs`).
    pub fn color() -> Self {
        OutputSet::default().with(OutputKind::Color)
    }

    /// This set with `kind` added.
    pub fn with(self, kind: OutputKind) -> Self {
        OutputSet(self.0 | kind.bit())
    }

    pub fn contains(self, kind: OutputKind) -> bool {
        self.0 & kind.bit() != 0
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The kinds of the set, in [`OutputKind::ALL`] order.
    pub fn kinds(self) -> impl Iterator<Item = OutputKind> {
        OutputKind::ALL
            .into_iter()
            .filter(move |k| self.contains(*k))
    }

    /// Parses `color,alpha,depth,normal,id,mask` (any subset, any order; `colour` too);
    /// errors name `--outputs` and the unknown word.
    pub fn parse(text: &str) -> Result<Self> {
        let mut set = OutputSet::default();
        for word in text.split(',').map(str::trim) {
            let word = word.to_ascii_lowercase();
            let kind = OutputKind::ALL
                .into_iter()
                .find(|k| k.name() == word || (word == "colour" && *k == OutputKind::Color))
                .ok_or_else(|| {
                    Error::invalid(format!(
                        "--outputs {text}: unknown output '{word}' (expected a comma-separated \
                         list of color, alpha, depth, normal, id, mask)"
                    ))
                })?;
            set = set.with(kind);
        }
        Ok(set)
    }
}

/// How one file of an output is encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FileFormat {
    Png,
    Jpeg,
    /// NumPy `.npy`: the raw values (f32 depth and normals, u32 ids).
    Npy,
}

impl FileFormat {
    pub fn extension(self) -> &'static str {
        match self {
            FileFormat::Png => "png",
            FileFormat::Jpeg => "jpg",
            FileFormat::Npy => "npy",
        }
    }
}

/// One file a render writes: an output in one encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct OutputFile {
    pub kind: OutputKind,
    pub format: FileFormat,
}

/// The encoding of the colour image for `path`: JPEG for `.jpg`/`.jpeg`, PNG for `.png`;
/// anything else is an error naming the path.
pub fn color_format(path: &Path) -> Result<FileFormat> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Ok(FileFormat::Png),
        Some("jpg" | "jpeg") => Ok(FileFormat::Jpeg),
        _ => Err(Error::invalid(format!(
            "--output {}: the colour output must be a .png, .jpg or .jpeg file",
            path.display()
        ))),
    }
}

/// The files `outputs` produce, the colour one encoded as `color`: colour one file,
/// alpha and mask a PNG each, depth and normal a PNG and a `.npy`, id a false-colour PNG
/// and a `.npy`.
pub fn planned_files(outputs: OutputSet, color: FileFormat) -> Vec<OutputFile> {
    let mut files = Vec::new();
    for kind in outputs.kinds() {
        let formats: &[FileFormat] = match kind {
            OutputKind::Color => &[color],
            OutputKind::Alpha | OutputKind::Mask => &[FileFormat::Png],
            OutputKind::Depth | OutputKind::Normal | OutputKind::Id => {
                &[FileFormat::Png, FileFormat::Npy]
            }
        };
        files.extend(formats.iter().map(|&format| OutputFile { kind, format }));
    }
    files
}

/// The path of `file` for the output path or template `template`: `{output}` in it is
/// replaced by the output's name; without `{output}` the colour image is `template`
/// itself and the others get `-NAME` after the stem ([`suffixed_path`]: `out.png` →
/// `out-depth.png`, `out-depth.npy`). Every file but the colour one takes its format's
/// extension.
pub fn output_path(template: &Path, file: OutputFile) -> PathBuf {
    let text = template.to_string_lossy();
    if !text.contains("{output}") {
        return suffixed_path(template, file);
    }
    let named = PathBuf::from(text.replace("{output}", file.kind.name()));
    if file.kind == OutputKind::Color {
        named
    } else {
        named.with_extension(file.format.extension())
    }
}

/// The path of `file` next to the colour image `color`: `color` itself for the colour
/// file, else `STEM-NAME.EXT` with the output's name and the format's extension
/// (`dir/out.v2.png` → `dir/out.v2-depth.npy`). Braces in `color` are taken literally.
pub fn suffixed_path(color: &Path, file: OutputFile) -> PathBuf {
    if file.kind == OutputKind::Color {
        return color.to_path_buf();
    }
    let stem = color.file_stem().unwrap_or_default().to_string_lossy();
    color.with_file_name(format!(
        "{stem}-{}.{}",
        file.kind.name(),
        file.format.extension()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_lists_and_names_bad_words() {
        let set = OutputSet::parse("depth, color,ID").unwrap();
        let kinds: Vec<_> = set.kinds().collect();
        assert_eq!(
            kinds,
            [OutputKind::Color, OutputKind::Depth, OutputKind::Id]
        );
        let e = OutputSet::parse("color,zbuf").unwrap_err().to_string();
        assert!(e.contains("--outputs") && e.contains("zbuf"), "{e}");
    }

    #[test]
    fn paths_from_suffixes_and_templates() {
        let depth_npy = OutputFile {
            kind: OutputKind::Depth,
            format: FileFormat::Npy,
        };
        let color = OutputFile {
            kind: OutputKind::Color,
            format: FileFormat::Png,
        };
        assert_eq!(
            output_path(Path::new("dir/out.png"), depth_npy),
            PathBuf::from("dir/out-depth.npy")
        );
        // A dot in the stem stays (the extension is the last one only).
        assert_eq!(
            output_path(Path::new("dir/out.v2.png"), depth_npy),
            PathBuf::from("dir/out.v2-depth.npy")
        );
        assert_eq!(
            output_path(Path::new("dir/out.png"), color),
            PathBuf::from("dir/out.png")
        );
        assert_eq!(
            output_path(Path::new("o/{output}-a.png"), depth_npy),
            PathBuf::from("o/depth-a.npy")
        );
        assert_eq!(
            output_path(Path::new("o/{output}-a.png"), color),
            PathBuf::from("o/color-a.png")
        );
    }

    #[test]
    fn planned_files_cover_each_encoding() {
        let all = OutputSet::parse("color,alpha,depth,normal,id,mask").unwrap();
        let files = planned_files(all, FileFormat::Jpeg);
        assert_eq!(files.len(), 9);
        assert_eq!(files[0].format, FileFormat::Jpeg);
    }
}
