//! One entry point for every mesh format: [`load_model`] reads the file, picks the
//! reader by extension (confirmed by content, see [`formats::detect`]) and returns
//! placed meshes with their materials and warnings.

use super::formats::{self, Format};
use super::obj::{load_obj, DEFAULT_MATERIAL_NAME};
use super::types::{Material, Mesh, Texture};
use crate::error::{Error, Result};
use glam::Mat4;
use std::path::Path;
use std::sync::Arc;

/// One mesh of a loaded file, placed by the file's own transform (glTF nodes; identity
/// for the other formats).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedPart {
    pub mesh: Mesh,
    pub object_to_world: Mat4,
}

/// What [`load_model`] produces.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedModel {
    pub format: Format,
    pub parts: Vec<LoadedPart>,
    /// `LoadedPart::mesh.material` indexes this.
    pub materials: Vec<Material>,
    /// Each starts with the file's path.
    pub warnings: Vec<String>,
}

impl LoadedModel {
    /// Total triangles over all parts.
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.triangles.len()).sum()
    }
}

/// Loads a mesh file of any supported format (`.obj`, `.ply`, `.stl`, `.off`, `.gltf`,
/// `.glb`). `crease_angle_degrees` applies to computed normals (see
/// [`normals`](super::normals)).
///
/// Errors: [`Error::Io`] when the file cannot be read; [`Error::Load`] naming the file
/// (and line or byte offset) when its format is unknown or mismatched, or it is
/// malformed. Nothing partial is ever returned.
pub fn load_model(path: &Path, crease_angle_degrees: Option<f32>) -> Result<LoadedModel> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: shown.clone(),
        source,
    })?;
    let format = formats::detect(path, &bytes)?;
    if format == Format::Obj {
        drop(bytes);
        let obj = load_obj(path, crease_angle_degrees)?;
        return Ok(LoadedModel {
            format,
            parts: obj
                .meshes
                .into_iter()
                .map(|mesh| LoadedPart {
                    mesh,
                    object_to_world: Mat4::IDENTITY,
                })
                .collect(),
            materials: obj.materials,
            warnings: obj.warnings,
        });
    }
    if bytes.is_empty() {
        return Err(Error::load(&shown, None, "file is empty"));
    }
    if format == Format::Gltf {
        let gltf = formats::gltf::load_gltf(path, &bytes)?;
        let mut warnings = gltf.warnings;
        let parts = gltf
            .parts
            .into_iter()
            .map(|part| {
                let (mesh, w) =
                    formats::raw::into_mesh(part.mesh, part.material, crease_angle_degrees, &shown);
                warnings.extend(w);
                LoadedPart {
                    mesh,
                    object_to_world: part.object_to_world,
                }
            })
            .collect();
        return Ok(LoadedModel {
            format,
            parts,
            materials: gltf.materials,
            warnings,
        });
    }
    let (raw, mut warnings) = match format {
        Format::Ply => formats::ply::parse_ply(&bytes, &shown)?,
        Format::Stl => formats::stl::parse_stl(&bytes, &shown)?,
        _ => formats::off::parse_off(&bytes, &shown)?,
    };
    let mut material = Material::default_named(DEFAULT_MATERIAL_NAME);
    if let Some(name) = &raw.texture_file {
        let file = path.parent().unwrap_or(Path::new("")).join(name);
        if raw.uvs.is_none() {
            warnings.push(format!(
                "{shown}: texture '{name}' (TextureFile comment) is not used: the vertices \
                 have no texture coordinates (per-face ones are not read)"
            ));
        } else {
            match Texture::load(&file) {
                Ok(t) => {
                    let t = Some(Arc::new(t));
                    material.maps.ambient.clone_from(&t);
                    material.maps.diffuse = t;
                }
                Err(e) => warnings.push(format!(
                    "{shown}: texture '{name}' (TextureFile comment) cannot be used ({e}); \
                     the material colour is used"
                )),
            }
        }
    }
    let (mesh, w) = formats::raw::into_mesh(raw, 0, crease_angle_degrees, &shown);
    warnings.extend(w);
    Ok(LoadedModel {
        format,
        parts: vec![LoadedPart {
            mesh,
            object_to_world: Mat4::IDENTITY,
        }],
        materials: vec![material],
        warnings,
    })
}
