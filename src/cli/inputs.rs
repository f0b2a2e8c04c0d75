//! The mesh arguments of `tileshade render` → the sorted, deduplicated list of files:
//! a folder stands for the mesh files directly in it (not its subfolders), a glob
//! (expanded by tileshade, so it works quoted and on every shell) for the mesh files it
//! matches, any other argument for itself (a missing file is reported when it is
//! loaded, like any other bad input).

use crate::error::{Error, Result};
use crate::scene::formats::{has_mesh_extension, SUPPORTED};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// True when `text` uses glob syntax (`*`, `?`, `[`).
fn is_glob(text: &str) -> bool {
    text.contains(['*', '?', '['])
}

/// The mesh files directly in `dir`.
fn folder_meshes(dir: &Path) -> Result<Vec<PathBuf>> {
    let io = |source| Error::Io {
        path: dir.display().to_string(),
        source,
    };
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.is_file() && has_mesh_extension(&path) {
            found.push(path);
        }
    }
    if found.is_empty() {
        return Err(Error::invalid(format!(
            "{}: the folder holds no mesh files (supported: {SUPPORTED}; subfolders are \
             not searched, use a glob such as '{}/**/*.obj')",
            dir.display(),
            dir.display()
        )));
    }
    Ok(found)
}

/// The mesh files `pattern` matches.
fn glob_meshes(pattern: &str) -> Result<Vec<PathBuf>> {
    let paths = glob::glob(pattern)
        .map_err(|e| Error::invalid(format!("'{pattern}': not a valid glob: {e}")))?;
    let mut found = Vec::new();
    for entry in paths {
        let path = entry.map_err(|e| Error::Io {
            path: e.path().display().to_string(),
            source: e.into(),
        })?;
        if path.is_file() && has_mesh_extension(&path) {
            found.push(path);
        }
    }
    if found.is_empty() {
        return Err(Error::invalid(format!(
            "'{pattern}' matches no mesh file (supported: {SUPPORTED})"
        )));
    }
    Ok(found)
}

/// The files `args` stand for, sorted by path, each once (two arguments naming one file
/// through different paths count once, under the first path in sorted order).
pub fn expand_inputs(args: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut all = Vec::new();
    for arg in args {
        if arg.is_dir() {
            all.extend(folder_meshes(arg)?);
        } else if let Some(pattern) = arg.to_str().filter(|t| is_glob(t) && !arg.exists()) {
            all.extend(glob_meshes(pattern)?);
        } else {
            all.push(arg.clone());
        }
    }
    all.sort();
    let mut seen = BTreeSet::new();
    all.retain(|path| {
        let identity = std::fs::canonicalize(path).unwrap_or_else(|_| path.clone());
        seen.insert(identity)
    });
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("tileshade-inputs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        for f in ["b.obj", "a.STL", "c.txt", "sub/d.ply", "e.off"] {
            std::fs::write(dir.join(f), "x").unwrap();
        }
        dir
    }

    fn names(paths: &[PathBuf], base: &Path) -> Vec<String> {
        paths
            .iter()
            .map(|p| p.strip_prefix(base).unwrap().display().to_string())
            .collect()
    }

    #[test]
    fn folders_globs_and_files_are_sorted_and_deduplicated() {
        let dir = scratch("mix");
        let got = expand_inputs(&[
            dir.join("e.off"),
            dir.clone(),
            PathBuf::from(format!("{}/**/*.ply", dir.display())),
            dir.join("./b.obj"),
        ])
        .unwrap();
        assert_eq!(names(&got, &dir), ["a.STL", "b.obj", "e.off", "sub/d.ply"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn empty_folders_and_globs_are_errors_a_missing_file_is_kept() {
        let dir = scratch("empty");
        let e = expand_inputs(&[dir.join("sub/none-*.obj")]).unwrap_err();
        assert!(e.to_string().contains("none-*.obj"), "{e}");
        std::fs::create_dir_all(dir.join("void")).unwrap();
        let e = expand_inputs(&[dir.join("void")]).unwrap_err();
        assert!(e.to_string().contains("void"), "{e}");
        let missing = dir.join("missing.obj");
        assert_eq!(
            expand_inputs(std::slice::from_ref(&missing)).unwrap(),
            [missing]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
