//! Wavefront OBJ (and MTL) loading through `tobj`, with line-numbered errors.
//!
//! The file is read as bytes and converted to text lossily (non-UTF-8 bytes in names
//! become U+FFFD, never a failure). Before `tobj` parses it, a one-pass scan of our own
//! (`quick_scan`, allocation-free) accepts a valid file; when it does not, a line-numbered
//! pre-scan finds the first bad line (numbers that do not parse, non-finite coordinates,
//! face indices out of range), because `tobj` reports errors without a line. Polygons are triangulated as fans and
//! also kept ([`Mesh::polygons`]); `l` (line) elements are ignored. `vt` texture
//! coordinates and the `map_Kd` / `map_Ka` textures (PNG or JPEG) are rendered
//! (docs/RULES.md §7a); a texture that is missing or cannot be decoded is a warning and
//! the material's colour is used.
//!
//! # Materials
//! Each `tobj` model (models are split by object, group and material) becomes one
//! [`Mesh`]. MTL terms map onto the illumination model as:
//!
//! | MTL  | [`Material`] field | when missing              |
//! |------|--------------------|---------------------------|
//! | `Kd` | `diffuse`  (k_d O_d) | [`MTL_DEFAULT_DIFFUSE`] (0.8 grey) |
//! | `Ka` | `ambient`  (k_a O_d) | equal to the material's `diffuse`, so ambient light follows the surface colour |
//! | `Ks` | `specular` (k_s O_s) | [`MTL_DEFAULT_SPECULAR`] (0, no highlight) |
//! | `Ns` | `shininess` (n)      | [`MTL_DEFAULT_SHININESS`] (32) |
//!
//! A term that is negative or not finite is replaced by its default, with a warning.
//! Meshes that name no material, name one their libraries lack, or whose library
//! cannot be read share one [`Material::default_named`] entry called
//! [`DEFAULT_MATERIAL_NAME`] (ambient and diffuse 0.8, specular 0.3, n = 32), and a
//! warning says so.

use super::normals;
use super::types::{Material, MaterialMaps, Mesh, PolygonRecorder, Polygons, Texture};
use crate::error::{Error, Result};
use glam::{Vec2, Vec3};
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod quick_scan;

/// `diffuse` of an MTL material without `Kd`.
pub const MTL_DEFAULT_DIFFUSE: Vec3 = Vec3::splat(0.8);
/// `specular` of an MTL material without `Ks`.
pub const MTL_DEFAULT_SPECULAR: Vec3 = Vec3::ZERO;
/// `shininess` of an MTL material without `Ns`.
pub const MTL_DEFAULT_SHININESS: f32 = 32.0;
/// Name of the shared fallback material ([`Material::default_named`]).
pub const DEFAULT_MATERIAL_NAME: &str = "default";

/// What [`load_obj`] produces.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedObj {
    /// One mesh per `tobj` model that has triangles; `Mesh::material` indexes `materials`.
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    /// Things the user should know that did not stop loading (missing MTL, repaired
    /// normals, ...), each starting with the file's path.
    pub warnings: Vec<String>,
}

/// Loads an OBJ file and its material libraries (resolved relative to the OBJ file).
///
/// Normals from the file are normalized (zero or non-finite ones are recomputed, with a
/// warning). Meshes without normals for every vertex get computed area-weighted ones;
/// `crease_angle_degrees` then splits vertices along sharper edges (see
/// [`normals`](super::normals)). The crease angle does not change normals the file gives.
///
/// Errors: [`Error::Io`] when the file cannot be read; [`Error::Load`] (with the line
/// where known) when it cannot be parsed or has no triangles.
pub fn load_obj(path: &Path, crease_angle_degrees: Option<f32>) -> Result<LoadedObj> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: shown.clone(),
        source,
    })?;
    // Valid UTF-8 (the usual case) is validated once and borrowed.
    let (text, is_utf8) = match std::str::from_utf8(&bytes) {
        Ok(text) => (std::borrow::Cow::Borrowed(text), true),
        Err(_) => (String::from_utf8_lossy(&bytes), false),
    };
    if text.trim().is_empty() {
        return Err(Error::load(
            &shown,
            None,
            "file is empty (no vertices or faces)",
        ));
    }
    // The one-pass scan accepts a valid file; anything else gets the line-numbered one. It
    // runs on a thread of its own while tobj parses the text (a process has cores to spare
    // before its first frame); tobj's result is used only once the scan has accepted it.
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let options = tobj::LoadOptions {
        // Faces come as polygons (`face_arities`) and are fanned below, exactly as tobj's
        // own triangulation would, so the polygons can be kept beside the triangles.
        triangulate: false,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (quick, parsed) = std::thread::scope(|scope| {
        let parsing = scope.spawn(|| {
            let library_warnings = RefCell::new(Vec::new());
            let parsed = tobj::load_obj_buf(
                &mut std::io::Cursor::new(text.as_bytes()),
                &options,
                |library| load_library(&shown, &base_dir, library, &library_warnings),
            );
            (parsed, library_warnings.into_inner())
        });
        (quick_scan::quick_scan(&text), parsing.join())
    });
    let scan = match quick {
        Some(scan) => scan,
        None => prescan(&text).map_err(|(line, msg)| Error::load(&shown, Some(line), msg))?,
    };
    if scan.faces == 0 {
        return Err(Error::load(
            &shown,
            None,
            format!(
                "no faces (the file has {} vertices but no 'f' lines)",
                scan.positions
            ),
        ));
    }

    let mut warnings = Vec::new();
    if !is_utf8 {
        warnings.push(format!(
            "{shown}: contains bytes that are not UTF-8; they are shown as U+FFFD in names"
        ));
    }
    let (parsed, library_warnings) = parsed.map_err(|_| {
        Error::internal(format!(
            "{shown}: the OBJ parser stopped on a file the scan accepted"
        ))
    })?;
    let (models, materials) =
        parsed.map_err(|e| Error::load(&shown, None, format!("cannot parse OBJ: {e}")))?;
    let library_failed = !library_warnings.is_empty();
    warnings.extend(library_warnings);
    // An error result only means every library failed; that was reported already.
    let tobj_materials = materials.unwrap_or_default();

    if scan.mtllibs == 0 && !scan.usemtl_names.is_empty() {
        warnings.push(format!(
            "{shown}: uses {} material name(s) (usemtl) but names no material library \
             (mtllib); using the default material",
            scan.usemtl_names.len()
        ));
    } else if !library_failed {
        let defined: HashSet<&str> = tobj_materials.iter().map(|m| m.name.as_str()).collect();
        let mut missing: Vec<&String> = scan
            .usemtl_names
            .iter()
            .filter(|name| !defined.contains(name.as_str()))
            .collect();
        missing.sort();
        if !missing.is_empty() {
            let list: Vec<String> = missing.iter().map(|n| format!("'{n}'")).collect();
            warnings.push(format!(
                "{shown}: material(s) {} not defined in its material libraries; \
                 using the default material",
                list.join(", ")
            ));
        }
    }

    let mut textures = TextureCache::default();
    let mut materials: Vec<Material> = tobj_materials
        .iter()
        .map(|m| {
            let mut material = convert_material(m, &shown, &mut warnings);
            material.maps = load_maps(m, &shown, &base_dir, &mut textures, &mut warnings);
            material
        })
        .collect();
    let mut default_index: Option<u32> = None;
    let mut meshes = Vec::with_capacity(models.len());
    let mut meshes_with_file_normals = 0usize;
    for model in models {
        let mesh = model.mesh;
        let positions: Vec<Vec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect();
        let (triangles, polygons) = fan_faces(&mesh.indices, &mesh.face_arities);
        if triangles.is_empty() {
            continue;
        }
        let material = match mesh.material_id {
            Some(id) if id < materials.len() => id as u32,
            _ => *default_index.get_or_insert_with(|| {
                materials.push(Material::default_named(DEFAULT_MATERIAL_NAME));
                (materials.len() - 1) as u32
            }),
        };
        let name = if model.name.is_empty() {
            format!("mesh{}", meshes.len())
        } else {
            model.name
        };
        let file_normals: Vec<Vec3> = mesh
            .normals
            .chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect();
        // With `single_index` tobj gives one (u, v) per position when the faces have them.
        let uvs: Vec<Vec2> = mesh
            .texcoords
            .chunks_exact(2)
            .map(|c| Vec2::new(c[0], c[1]))
            .collect();
        let has_uvs = uvs.len() == positions.len() && uvs.iter().all(|t| t.is_finite());
        if !has_uvs
            && materials
                .get(material as usize)
                .is_some_and(|m| m.maps.has_texture())
        {
            warnings.push(format!(
                "{shown}: mesh '{name}' has no texture coordinates (vt) on every face; its \
                 material's texture is not used"
            ));
        }
        let mut out = Mesh {
            name,
            positions_object: positions,
            normals_object: Vec::new(),
            triangles,
            material,
            colors_object: None,
            polygons,
            uvs_object: has_uvs.then_some(uvs),
        };
        if file_normals.len() == out.positions_object.len() {
            out.normals_object = file_normals;
            let replaced = normals::repair_file_normals(&mut out);
            if replaced > 0 {
                warnings.push(format!(
                    "{shown}: mesh '{}': {replaced} normal(s) of zero length or not finite \
                     were replaced by computed ones",
                    out.name
                ));
            }
            meshes_with_file_normals += 1;
        } else {
            if !file_normals.is_empty() {
                warnings.push(format!(
                    "{shown}: mesh '{}': only {} of {} vertices have normals; computing all",
                    out.name,
                    file_normals.len(),
                    out.positions_object.len()
                ));
            }
            normals::compute_normals(&mut out, crease_angle_degrees);
        }
        meshes.push(out);
    }
    if crease_angle_degrees.is_some() && meshes_with_file_normals > 0 {
        warnings.push(format!(
            "{shown}: the crease angle is not applied to the {meshes_with_file_normals} \
             mesh(es) whose normals come from the file"
        ));
    }
    if meshes.is_empty() {
        return Err(Error::load(
            &shown,
            None,
            "no triangles (every face is degenerate or a line)",
        ));
    }
    Ok(LoadedObj {
        meshes,
        materials,
        warnings,
    })
}

/// The fan triangles `(c0, c_k, c_k+1)` of tobj's faces (`arities` empty: all triangles)
/// and, when some face has more than three corners, the faces themselves.
fn fan_faces(indices: &[u32], arities: &[u32]) -> (Vec<[u32; 3]>, Option<Polygons>) {
    let mut triangles = Vec::with_capacity(indices.len() / 3);
    if arities.is_empty() {
        triangles.extend(indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        return (triangles, None);
    }
    let mut faces = PolygonRecorder::default();
    let mut next = 0usize;
    for &arity in arities {
        let end = (next + arity as usize).min(indices.len());
        faces.push(&indices[next..end], &mut triangles);
        next = end;
    }
    (triangles, faces.finish())
}

/// The material loader given to `tobj`: reads `library` next to the OBJ file, lossily
/// as UTF-8, and records a warning when it cannot be read or parsed.
fn load_library(
    obj: &str,
    base_dir: &Path,
    library: &Path,
    warnings: &RefCell<Vec<String>>,
) -> tobj::MTLLoadResult {
    let mut full: PathBuf = base_dir.join(library);
    let as_text = library.to_string_lossy();
    if !full.exists() && as_text.contains('\\') {
        // A Windows-style relative path (`.\materials\x.mtl`).
        full = base_dir.join(as_text.replace('\\', "/"));
    }
    let bytes = match std::fs::read(&full) {
        Ok(b) => b,
        Err(e) => {
            warnings.borrow_mut().push(format!(
                "{obj}: material library '{as_text}' cannot be read ({e}); using the default material"
            ));
            return Err(tobj::LoadError::OpenFileFailed);
        }
    };
    let text = String::from_utf8_lossy(&bytes);
    if let Some((line, key, count)) = short_mtl_colour(&text) {
        // tobj 4.0.5 panics on these (parse_float3 unwraps), so they never reach it.
        warnings.borrow_mut().push(format!(
            "{obj}: material library '{as_text}' cannot be parsed (line {line}: {key} has \
             {count} number(s), 3 needed); using the default material"
        ));
        return Err(tobj::LoadError::MaterialParseError);
    }
    tobj::load_mtl_buf(&mut std::io::Cursor::new(text.as_bytes())).inspect_err(|e| {
        warnings.borrow_mut().push(format!(
            "{obj}: material library '{as_text}' cannot be parsed ({e}); using the default material"
        ));
    })
}

/// The first `Ka` / `Kd` / `Ks` / `Ke` line of an MTL text with fewer than three values:
/// `(1-based line, key, values)`.
fn short_mtl_colour(text: &str) -> Option<(usize, &str, usize)> {
    text.lines().enumerate().find_map(|(number, line)| {
        let mut words = line.split_whitespace();
        let key = words
            .next()
            .filter(|k| matches!(*k, "Ka" | "Kd" | "Ks" | "Ke"))?;
        let count = words.take(3).count();
        (count < 3).then_some((number + 1, key, count))
    })
}

/// Maps one MTL material onto the illumination model (see the module documentation).
fn convert_material(m: &tobj::Material, obj: &str, warnings: &mut Vec<String>) -> Material {
    let mut colour = |value: Option<[f32; 3]>, key: &str, default: Vec3| -> Vec3 {
        match value.map(Vec3::from) {
            None => default,
            Some(v) if v.is_finite() && v.min_element() >= 0.0 => v,
            Some(v) => {
                warnings.push(format!(
                    "{obj}: material '{}': {key} {v} is negative or not finite; using {default}",
                    m.name
                ));
                default
            }
        }
    };
    let diffuse = colour(m.diffuse, "Kd", MTL_DEFAULT_DIFFUSE);
    let ambient = colour(m.ambient, "Ka", diffuse);
    let specular = colour(m.specular, "Ks", MTL_DEFAULT_SPECULAR);
    let shininess = match m.shininess {
        None => MTL_DEFAULT_SHININESS,
        Some(n) if n.is_finite() && n >= 0.0 => n,
        Some(n) => {
            warnings.push(format!(
                "{obj}: material '{}': Ns {n} is negative or not finite; using {MTL_DEFAULT_SHININESS}",
                m.name
            ));
            MTL_DEFAULT_SHININESS
        }
    };
    if shininess < 1.0 && specular.max_element() > 0.0 {
        warnings.push(format!(
            "{obj}: material '{}': Ns {shininess} with Ks {specular} makes the highlight \
             (R·V)^n = 1 everywhere: every lit point gets the full Ks added (a flat, washed-out \
             blob); 3ds Max exporters write this. Use --shininess N (e.g. 32) or fix the MTL",
            m.name
        ));
    }
    Material {
        name: m.name.clone(),
        ambient,
        diffuse,
        specular,
        shininess,
        maps: Default::default(),
    }
}

/// Textures already read, by file, so a map named twice is decoded and uploaded once.
type TextureCache = HashMap<PathBuf, Option<Arc<Texture>>>;

/// Reads the `map_Kd` / `map_Ka` textures of an MTL material (PNG or JPEG, resolved
/// relative to the OBJ file's folder). A texture that is missing or cannot be decoded is a
/// warning naming the file, and the material's colour is used. Without `map_Ka` and `Ka`
/// the ambient term follows the diffuse texture (as `Ka` follows `Kd`).
fn load_maps(
    m: &tobj::Material,
    obj: &str,
    base_dir: &Path,
    cache: &mut TextureCache,
    warnings: &mut Vec<String>,
) -> MaterialMaps {
    let mut load = |key: &str, texture: &Option<String>| -> Option<Arc<Texture>> {
        let name = texture
            .as_deref()
            .map(str::trim)
            .filter(|t| !t.is_empty())?;
        let mut file = base_dir.join(name);
        if !file.exists() && name.contains('\\') {
            file = base_dir.join(name.replace('\\', "/"));
        }
        cache
            .entry(file.clone())
            .or_insert_with(|| match Texture::load(&file) {
                Ok(t) => Some(Arc::new(t)),
                Err(e) => {
                    warnings.push(format!(
                        "{obj}: material '{}': {key} texture '{name}' cannot be used ({e}); \
                         the material's colour is used",
                        m.name
                    ));
                    None
                }
            })
            .clone()
    };
    let diffuse = load("map_Kd", &m.diffuse_texture);
    let mut ambient = load("map_Ka", &m.ambient_texture);
    if ambient.is_none() && m.ambient_texture.is_none() && m.ambient.is_none() {
        ambient.clone_from(&diffuse);
    }
    MaterialMaps {
        diffuse,
        ambient,
        checker: None,
    }
}

/// What the pre-scan learned about a file that has no errors it can find.
#[derive(Debug, Default, PartialEq)]
struct Prescan {
    positions: usize,
    faces: usize,
    mtllibs: usize,
    usemtl_names: HashSet<String>,
}

/// Checks every line the way `tobj` parses it, so that an error can name its line.
/// Returns `(1-based line, message)` for the first bad line.
fn prescan(text: &str) -> std::result::Result<Prescan, (usize, String)> {
    // Pass 1: totals, because a face may refer to a vertex defined further down.
    let (mut total_v, mut total_vt, mut total_vn) = (0usize, 0usize, 0usize);
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => total_v += 1,
            Some("vt") => total_vt += 1,
            Some("vn") => total_vn += 1,
            _ => {}
        }
    }
    let mut scan = Prescan::default();
    let (mut seen_v, mut seen_vt, mut seen_vn) = (0usize, 0usize, 0usize);
    for (number, line) in text.lines().enumerate() {
        let number = number + 1;
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let values: Vec<&str> = words.collect();
        match keyword {
            "v" => {
                seen_v += 1;
                let coords = parse_floats(&values, 3, "vertex").map_err(|m| (number, m))?;
                let mut p = Vec3::new(coords[0], coords[1], coords[2]);
                match values.len() {
                    3 => {}
                    4 => {
                        let w = parse_float(values[3], "vertex w").map_err(|m| (number, m))?;
                        if w == 0.0 {
                            return Err((number, "vertex w is zero".to_string()));
                        }
                        p /= w;
                    }
                    6 => {}
                    n => {
                        return Err((
                            number,
                            format!(
                                "vertex has {n} numbers (expected x y z, x y z w or x y z r g b)"
                            ),
                        ))
                    }
                }
                if !p.is_finite() {
                    return Err((
                        number,
                        format!("coordinate is not finite ({})", values.join(" ")),
                    ));
                }
                scan.positions += 1;
            }
            "vt" => {
                seen_vt += 1;
                parse_floats(&values, 2, "texture coordinate").map_err(|m| (number, m))?;
            }
            "vn" => {
                seen_vn += 1;
                // Non-finite normals are repaired later, with a warning.
                parse_floats(&values, 3, "normal").map_err(|m| (number, m))?;
            }
            "f" | "l" => {
                for corner in &values {
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 {
                        return Err((
                            number,
                            format!("face corner '{corner}' has more than v/vt/vn"),
                        ));
                    }
                    let kinds = [
                        ("vertex", seen_v, total_v),
                        ("texture coordinate", seen_vt, total_vt),
                        ("normal", seen_vn, total_vn),
                    ];
                    for (k, part) in parts.iter().enumerate() {
                        if part.is_empty() {
                            if k == 0 {
                                return Err((
                                    number,
                                    format!("face corner '{corner}' has no vertex index"),
                                ));
                            }
                            continue;
                        }
                        let (what, seen, total) = kinds[k];
                        let index: i64 = part.parse().map_err(|_| {
                            (
                                number,
                                format!("face index '{part}' in '{corner}' is not an integer"),
                            )
                        })?;
                        // Texture and normal indices are only used when the file has some.
                        if k > 0 && total == 0 {
                            continue;
                        }
                        let valid = if index > 0 {
                            index as u64 <= total as u64
                        } else {
                            index < 0 && index.unsigned_abs() <= seen as u64
                        };
                        if !valid {
                            let valid = if index < 0 {
                                format!("-1 to -{seen} on this line")
                            } else {
                                format!("1 to {total}")
                            };
                            return Err((
                                number,
                                format!(
                                    "face {what} index {index} is out of range (valid: {valid})"
                                ),
                            ));
                        }
                    }
                }
                if keyword == "f" {
                    if values.len() < 3 {
                        return Err((
                            number,
                            format!("face has {} vertices (at least 3 needed)", values.len()),
                        ));
                    }
                    scan.faces += 1;
                }
            }
            "mtllib" => scan.mtllibs += 1,
            "usemtl" => {
                let name = line
                    .trim()
                    .split_once(char::is_whitespace)
                    .map(|(_, n)| n.trim());
                match name {
                    Some(n) if !n.is_empty() => {
                        scan.usemtl_names.insert(n.to_string());
                    }
                    _ => return Err((number, "usemtl without a material name".to_string())),
                }
            }
            _ => {}
        }
    }
    Ok(scan)
}

fn parse_float(word: &str, what: &str) -> std::result::Result<f32, String> {
    word.parse::<f32>()
        .map_err(|_| format!("{what}: '{word}' is not a number"))
}

fn parse_floats(values: &[&str], n: usize, what: &str) -> std::result::Result<Vec<f32>, String> {
    if values.len() < n {
        return Err(format!(
            "{what} has {} numbers (expected {n})",
            values.len()
        ));
    }
    values[..n].iter().map(|w| parse_float(w, what)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(name)
    }

    /// A file under the system temp directory, unique per test.
    fn temp_obj(name: &str, contents: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tileshade-obj-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join(name);
        std::fs::write(&path, contents).expect("write temp file");
        path
    }

    fn check_mesh_invariants(loaded: &LoadedObj) {
        for mesh in &loaded.meshes {
            assert!(!mesh.triangles.is_empty());
            assert_eq!(mesh.normals_object.len(), mesh.positions_object.len());
            assert!((mesh.material as usize) < loaded.materials.len());
            for p in &mesh.positions_object {
                assert!(p.is_finite());
            }
            for n in &mesh.normals_object {
                assert!(n.is_finite());
                assert!((n.length() - 1.0).abs() < 1e-4, "normal {n} not unit");
            }
            let count = mesh.positions_object.len() as u32;
            for t in &mesh.triangles {
                assert!(t.iter().all(|&i| i < count));
            }
        }
    }

    #[test]
    fn every_test_mesh_loads() {
        for (name, meshes, triangles) in [
            ("teapot.obj", 1, 992),
            ("bunny-lowres.obj", 1, 3674),
            ("spider.obj", 19, 1368),
            ("ship.obj", 3, 165),
            ("teapots.obj", 3, 2976),
        ] {
            for crease in [None, Some(40.0)] {
                let loaded = load_obj(&data(name), crease).expect(name);
                check_mesh_invariants(&loaded);
                assert_eq!(loaded.meshes.len(), meshes, "{name}");
                let total: usize = loaded.meshes.iter().map(|m| m.triangles.len()).sum();
                assert_eq!(total, triangles, "{name}");
                if name != "teapot.obj" && name != "bunny-lowres.obj" {
                    assert!(
                        loaded
                            .warnings
                            .iter()
                            .all(|w| !w.contains("material library")),
                        "{name}: {:?}",
                        loaded.warnings
                    );
                }
            }
        }
    }

    #[test]
    fn teapot_gets_a_single_default_material() {
        let loaded = load_obj(&data("teapot.obj"), None).expect("teapot");
        assert_eq!(
            loaded.materials,
            vec![Material::default_named(DEFAULT_MATERIAL_NAME)]
        );
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        // The teapot has no normals: computed ones are welded and smooth, so vertices at
        // the same position agree.
        let mesh = &loaded.meshes[0];
        assert_eq!(mesh.positions_object.len(), 792);
    }

    #[test]
    fn spider_materials_map_mtl_terms() {
        let loaded = load_obj(&data("spider.obj"), None).expect("spider");
        let by_name = |n: &str| {
            loaded
                .materials
                .iter()
                .find(|m| m.name == n)
                .unwrap_or_else(|| panic!("material {n} missing"))
        };
        let skin = by_name("Skin");
        assert_eq!(skin.ambient, Vec3::splat(0.2));
        assert_eq!(skin.diffuse, Vec3::new(0.827451, 0.792157, 0.772549));
        assert_eq!(skin.specular, Vec3::ZERO);
        assert_eq!(skin.shininess, 0.0);
        let leib = by_name("HLeibTex");
        assert_eq!(leib.diffuse, Vec3::new(0.690196, 0.639216, 0.615686));
        assert_eq!(
            loaded.materials.len(),
            5,
            "the 5 MTL materials, no default needed"
        );
        let used: HashSet<u32> = loaded.meshes.iter().map(|m| m.material).collect();
        assert_eq!(used.len(), 4, "spider.obj uses 4 of them");
        // Four small meshes (the teeth) carry zero normals in the file.
        let repaired = loaded.warnings.iter().filter(|w| w.contains("zero length"));
        assert_eq!(repaired.count(), 4, "{:?}", loaded.warnings);
        let creased = load_obj(&data("spider.obj"), Some(30.0)).expect("spider");
        let crease_warnings = creased.warnings.iter().filter(|w| w.contains("crease"));
        assert_eq!(crease_warnings.count(), 1, "{:?}", creased.warnings);
    }

    #[test]
    fn ship_and_teapots_materials() {
        let ship = load_obj(&data("ship.obj"), None).expect("ship");
        let m = &ship.materials[ship.meshes[0].material as usize];
        assert_eq!(m.name, "material_0.002");
        assert_eq!(m.ambient, Vec3::ONE);
        assert_eq!(m.specular, Vec3::splat(0.5));
        assert!((m.shininess - 323.999994).abs() < 1e-3);
        let teapots = load_obj(&data("teapots.obj"), None).expect("teapots");
        let green = teapots
            .materials
            .iter()
            .find(|m| m.name == "_07___Default")
            .expect("_07___Default");
        assert_eq!(green.specular, Vec3::splat(0.9));
        assert_eq!(green.shininess, 2.0);
    }

    #[test]
    fn missing_terms_take_documented_defaults() {
        temp_obj("terms.mtl", b"newmtl bare\nnewmtl red\nKd 1 0 0\n");
        let obj = temp_obj(
            "terms.obj",
            b"mtllib terms.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl bare\nf 1 2 3\nusemtl red\nf 1 3 2\n",
        );
        let loaded = load_obj(&obj, None).expect("terms.obj");
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        let bare = &loaded.materials[0];
        assert_eq!(bare.diffuse, MTL_DEFAULT_DIFFUSE);
        assert_eq!(bare.ambient, MTL_DEFAULT_DIFFUSE);
        assert_eq!(bare.specular, MTL_DEFAULT_SPECULAR);
        assert_eq!(bare.shininess, MTL_DEFAULT_SHININESS);
        let red = &loaded.materials[1];
        assert_eq!(red.ambient, Vec3::X, "Ka follows Kd");
        // The two triangles face opposite ways; a single face normal each.
        assert_eq!(loaded.meshes[0].normals_object, vec![Vec3::Z; 3]);
        assert_eq!(loaded.meshes[1].normals_object, vec![Vec3::NEG_Z; 3]);
    }

    #[test]
    fn missing_mtl_warns_and_uses_default() {
        let obj = temp_obj(
            "nomtl.obj",
            b"mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n",
        );
        let loaded = load_obj(&obj, None).expect("loads without its MTL");
        assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
        let w = &loaded.warnings[0];
        assert!(
            w.contains("nomtl.obj") && w.contains("'absent.mtl' cannot be read"),
            "{w}"
        );
        assert_eq!(
            loaded.materials,
            vec![Material::default_named(DEFAULT_MATERIAL_NAME)]
        );
    }

    #[test]
    fn sponza_warns_about_its_missing_mtl() {
        // The shared meshes lie next to the crate (as tests/common locates them).
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/meshes/sponza.obj");
        if !path.exists() {
            eprintln!("skipped: {} is absent", path.display());
            return;
        }
        let loaded = load_obj(&path, None).expect("sponza");
        check_mesh_invariants(&loaded);
        assert!(
            loaded
                .warnings
                .iter()
                .any(|w| w.contains("sponza.obj") && w.contains("no material library")),
            "{:?}",
            loaded.warnings
        );
        assert_eq!(loaded.materials.len(), 1);
        let total: usize = loaded.meshes.iter().map(|m| m.triangles.len()).sum();
        assert_eq!(total, 76154);
    }

    fn load_error(name: &str, contents: &[u8]) -> String {
        let path = temp_obj(name, contents);
        match load_obj(&path, None) {
            Ok(_) => panic!("{name} loaded"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn malformed_files_name_path_and_line() {
        let msg = load_error("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n# ok\nf 1 2 4\n");
        assert!(msg.contains("range.obj:5:"), "{msg}");
        assert!(msg.contains("index 4 is out of range"), "{msg}");
        let msg = load_error("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
        assert!(
            msg.contains("nan.obj:2:") && msg.contains("not finite"),
            "{msg}"
        );
        let msg = load_error("inf.obj", b"v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n");
        assert!(
            msg.contains("inf.obj:3:") && msg.contains("not finite"),
            "{msg}"
        );
        let msg = load_error("word.obj", b"v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n");
        assert!(
            msg.contains("word.obj:2:") && msg.contains("'zero' is not a number"),
            "{msg}"
        );
        let msg = load_error("neg.obj", b"v 0 0 0\nv 1 0 0\nf -1 -2 -3\n");
        assert!(
            msg.contains("neg.obj:3:") && msg.contains("index -3"),
            "{msg}"
        );
        let msg = load_error("zero.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
        assert!(msg.contains("zero.obj:4:"), "{msg}");
        let msg = load_error("empty.obj", b"");
        assert!(msg.contains("empty.obj") && msg.contains("empty"), "{msg}");
        let msg = load_error("nofaces.obj", b"v 0 0 0\nv 1 0 0\n");
        assert!(
            msg.contains("nofaces.obj") && msg.contains("no faces"),
            "{msg}"
        );
        let msg = load_error("lines.obj", b"v 0 0 0\nv 1 0 0\nl 1 2\nf 1 2\n");
        assert!(msg.contains("lines.obj:4:"), "{msg}");
    }

    #[test]
    fn mtl_colour_with_two_numbers_is_a_warning_not_a_panic() {
        temp_obj(
            "short.mtl",
            b"newmtl a\nKd 0.5 0.5 0.5\nnewmtl b\n Ks 1 0\n",
        );
        let obj = temp_obj(
            "short.obj",
            b"mtllib short.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl b\nf 1 2 3\n",
        );
        let loaded = load_obj(&obj, None).expect("loads with the default material");
        assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
        let w = &loaded.warnings[0];
        assert!(
            w.contains("short.obj") && w.contains("'short.mtl' cannot be parsed (line 4: Ks"),
            "{w}"
        );
        assert_eq!(
            loaded.materials,
            vec![Material::default_named(DEFAULT_MATERIAL_NAME)]
        );
    }

    #[test]
    fn missing_file_is_an_io_error_with_the_path() {
        let err = load_obj(Path::new("/nonexistent/dir/x.obj"), None).expect_err("absent");
        assert!(matches!(err, Error::Io { .. }));
        assert!(err.to_string().contains("/nonexistent/dir/x.obj"));
    }

    #[test]
    fn odd_but_valid_files_load() {
        // Non-UTF-8 bytes in names, Windows texture paths, a polygon, forward references,
        // relative indices and a zero file normal.
        let mut contents = b"mtllib odd.mtl\no caf\xe9\nvn 0 0 0\n".to_vec();
        contents.extend_from_slice(
            b"usemtl m\xff\nf 1//1 2//1 3//1 4//1 5//1\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nf -5//1 -4//1 -3//1\n",
        );
        temp_obj(
            "odd.mtl",
            b"newmtl m\xff\nKd 0.5 0.5 0.5\nmap_Kd .\\tex\\wood.jpg\n",
        );
        let path = temp_obj("odd.obj", &contents);
        let loaded = load_obj(&path, None).expect("odd.obj");
        check_mesh_invariants(&loaded);
        assert_eq!(loaded.meshes.len(), 1);
        assert_eq!(loaded.meshes[0].triangles.len(), 4);
        assert_eq!(loaded.meshes[0].name, "caf\u{fffd}");
        assert_eq!(loaded.materials[0].name, "m\u{fffd}");
        assert_eq!(loaded.materials[0].diffuse, Vec3::splat(0.5));
        assert!(loaded.warnings.iter().any(|w| w.contains("not UTF-8")));
        assert!(loaded
            .warnings
            .iter()
            .any(|w| w.contains("normal(s) of zero length")));
    }
}
