//! PNG output: checking the path before rendering, encoding, and writing it atomically
//! (the CLI and the metrics difference images write through here).

use crate::atomic_file::{parent_dir, write_atomically};
use crate::error::{Error, Result};
use image::ImageEncoder;
use std::path::Path;

/// Checks, before any rendering, that `path` ends in .png and its folder exists.
pub fn check_png_path(path: &Path) -> Result<()> {
    let name = path.display().to_string();
    match path.extension().and_then(|e| e.to_str()) {
        Some(ext) if ext.eq_ignore_ascii_case("png") => {}
        _ => {
            return Err(Error::invalid(format!(
                "--output {name}: the output must be a .png file"
            )))
        }
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(Error::invalid(format!(
            "--output {name}: the folder {} does not exist",
            dir.display()
        )));
    }
    Ok(())
}

/// Encodes RGBA8 pixels as PNG and writes them to `path` atomically
/// ([`write_atomically`]). On any error nothing is left at `path`.
pub fn write_png_atomically(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> Result<()> {
    let name = path.display().to_string();
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(rgba8, width, height, image::ExtendedColorType::Rgba8)
        .map_err(|e| Error::Encode {
            path: name,
            message: e.to_string(),
        })?;
    write_atomically(path, &encoded)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_png_and_leaves_no_temp_file() {
        let dir = std::env::temp_dir().join(format!("tileshade-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.png");
        write_png_atomically(&path, 2, 1, &[255, 0, 0, 255, 0, 255, 0, 255]).unwrap();
        let img = image::open(&path).unwrap().to_rgba8();
        assert_eq!(img.get_pixel(1, 0).0, [0, 255, 0, 255]);
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .collect();
        assert_eq!(leftovers.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_paths_are_named() {
        let e = check_png_path(Path::new("/no/such/dir/x.png"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("--output /no/such/dir/x.png"), "{e}");
        assert!(check_png_path(Path::new("x.jpg")).is_err());
        assert!(check_png_path(Path::new("x.png")).is_ok());
    }

    #[test]
    fn unwritable_target_leaves_nothing() {
        // A directory at the target path makes the rename fail.
        let dir = std::env::temp_dir().join(format!("tileshade-out2-{}", std::process::id()));
        let target = dir.join("taken.png");
        std::fs::create_dir_all(&target).unwrap();
        assert!(write_png_atomically(&target, 1, 1, &[0, 0, 0, 255]).is_err());
        let entries: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .collect();
        assert_eq!(entries.len(), 1, "only the blocking directory remains");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
