//! Which format a mesh file is in: chosen by its extension, confirmed by its content.

use crate::error::{Error, Result};
use std::path::Path;

/// The mesh formats [`crate::scene::load_model`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Obj,
    Ply,
    Stl,
    Off,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
}

/// The supported extensions, for messages.
pub const SUPPORTED: &str = ".obj, .ply, .stl, .off, .gltf, .glb";

impl Format {
    /// The format's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "OBJ",
            Format::Ply => "PLY",
            Format::Stl => "STL",
            Format::Off => "OFF",
            Format::Gltf => "glTF",
        }
    }

    fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Some(Format::Obj),
            "ply" => Some(Format::Ply),
            "stl" => Some(Format::Stl),
            "off" | "coff" => Some(Format::Off),
            "gltf" | "glb" => Some(Format::Gltf),
            _ => None,
        }
    }
}

/// True when the extension of `path` names a supported mesh format (what a folder or a
/// glob given to `tileshade render` contributes).
pub fn has_mesh_extension(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .and_then(Format::from_extension)
        .is_some()
}

/// What the first bytes say the file is, when they say it clearly.
fn sniff(bytes: &[u8]) -> Option<Format> {
    if bytes.starts_with(b"glTF") {
        return Some(Format::Gltf);
    }
    if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n") {
        return Some(Format::Ply);
    }
    if super::stl::is_binary(bytes) {
        return Some(Format::Stl);
    }
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]);
    let first = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .find(|l| !l.is_empty())
        .unwrap_or("");
    let word = first.split_whitespace().next().unwrap_or("");
    if first.starts_with('{') {
        Some(Format::Gltf)
    } else if word == "solid" {
        Some(Format::Stl)
    } else if super::off::is_off_keyword(word) {
        Some(Format::Off)
    } else if matches!(
        word,
        "v" | "vn" | "vt" | "f" | "o" | "g" | "mtllib" | "usemtl"
    ) {
        Some(Format::Obj)
    } else {
        None
    }
}

/// The format of `path`: its extension decides; the content must not clearly say
/// another format (a `.stl` file that starts with `ply` is an error, not a guess).
pub fn detect(path: &Path, bytes: &[u8]) -> Result<Format> {
    let shown = path.display().to_string();
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned());
    let by_ext = ext.as_deref().and_then(Format::from_extension);
    let Some(format) = by_ext else {
        let what = match ext {
            Some(e) => format!("unknown mesh format '.{e}'"),
            None => "no file extension, so the mesh format is unknown".to_string(),
        };
        let hint = sniff(bytes)
            .map(|f| format!(" (the content looks like {})", f.name()))
            .unwrap_or_default();
        return Err(Error::load(
            shown,
            None,
            format!("{what}{hint}; supported: {SUPPORTED}"),
        ));
    };
    match sniff(bytes) {
        // OBJ has no signature: anything the other formats do not claim may be OBJ.
        Some(seen) if seen != format && !(format == Format::Obj && seen == Format::Obj) => {
            Err(Error::load(
                shown,
                None,
                format!(
                    "the extension says {} but the content looks like {}; \
                     rename the file or fix it (supported: {SUPPORTED})",
                    format.name(),
                    seen.name()
                ),
            ))
        }
        None if matches!(format, Format::Ply | Format::Gltf) && !bytes.is_empty() => {
            Err(Error::load(
                shown,
                None,
                format!(
                    "the extension says {} but the content is not {} (bad signature)",
                    format.name(),
                    format.name()
                ),
            ))
        }
        _ => Ok(format),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(name: &str, bytes: &[u8]) -> String {
        detect(Path::new(name), bytes)
            .expect_err("mismatch")
            .to_string()
    }

    #[test]
    fn extension_decides_and_content_confirms() {
        assert_eq!(
            detect(Path::new("a.PLY"), b"ply\nformat ascii 1.0\n").ok(),
            Some(Format::Ply)
        );
        assert_eq!(
            detect(Path::new("a.glb"), b"glTF\x02\0\0\0").ok(),
            Some(Format::Gltf)
        );
        assert_eq!(
            detect(Path::new("a.off"), b"# c\nCOFF\n").ok(),
            Some(Format::Off)
        );
        assert_eq!(
            detect(Path::new("a.obj"), b"v 0 0 0\n").ok(),
            Some(Format::Obj)
        );
        let msg = err("a.stl", b"ply\nformat ascii 1.0\n");
        assert!(
            msg.contains("a.stl") && msg.contains("says STL") && msg.contains("looks like PLY"),
            "{msg}"
        );
        let msg = err("a.obj", b"ply\n");
        assert!(msg.contains("looks like PLY"), "{msg}");
        let msg = err("a.3ds", b"MM\0\0");
        assert!(
            msg.contains("unknown mesh format '.3ds'") && msg.contains(SUPPORTED),
            "{msg}"
        );
        let msg = err("model", b"ply\n");
        assert!(
            msg.contains("no file extension") && msg.contains("looks like PLY"),
            "{msg}"
        );
        let msg = err("a.ply", b"hello");
        assert!(msg.contains("bad signature"), "{msg}");
    }
}
