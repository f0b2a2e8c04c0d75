//! glTF 2.0 (`.gltf` with its buffers, data URIs, and `.glb`) through the `gltf` crate
//! (JSON, GLB container, validation, accessors). Buffers are resolved here (GLB blob,
//! base64 `data:` URIs, files next to the `.gltf`); images are decoded by `image`.
//!
//! Every mesh primitive reachable from the default scene (else the first scene) is one
//! part, placed by the product of its node's and ancestors' transforms; an instanced
//! mesh gives one part per node. Triangle strips and fans become triangles; points and
//! lines are skipped with a warning. Indices, positions, normals are used; `COLOR_0`
//! (its rgb) is rendered as the vertex colour; `TEXCOORD_0` (with `v` flipped to point up)
//! and the `baseColorTexture` (PNG or JPEG from a file, a data URI or a buffer view) are
//! rendered (docs/RULES.md §7a); morph targets, skins, animations and cameras are reported
//! as not used (warnings naming them).
//!
//! # Materials
//! | glTF | [`Material`] |
//! |---|---|
//! | `baseColorFactor` rgb | `diffuse` and `ambient` (k_d O_d = k_a O_d) |
//! | `baseColorTexture` | `maps.diffuse` and `maps.ambient`: its texel scales k_d O_d and k_a O_d |
//! | metallic m, base colour c | `specular` = 0.04 (1 − m) + c m (the Fresnel reflectance at normal incidence, F0) |
//! | roughness r | `shininess` n = 2 / r⁴ − 2 (the Blinn–Phong exponent whose lobe matches a GGX lobe of α = r²), clamped to [1, 1000] |
//!
//! A primitive without a material gets the loader's default material.

use super::raw::RawMesh;
use crate::error::{Error, Result};
use crate::scene::types::{Material, Texture};
use base64::Engine;
use glam::{Mat4, Vec2, Vec3};
use gltf::mesh::Mode;
use std::path::Path;
use std::sync::Arc;

/// One placed primitive.
pub struct GltfPart {
    pub mesh: RawMesh,
    /// Index into [`GltfModel::materials`].
    pub material: u32,
    pub object_to_world: Mat4,
}

/// What [`load_gltf`] produces.
pub struct GltfModel {
    pub parts: Vec<GltfPart>,
    pub materials: Vec<Material>,
    pub warnings: Vec<String>,
}

/// Nodes nested deeper than this are an error (the crate does not reject cycles).
const MAX_DEPTH: usize = 64;

/// The glTF material mapping of the module documentation.
pub fn material_from_pbr(name: &str, base: [f32; 4], metallic: f32, roughness: f32) -> Material {
    let c = Vec3::new(base[0], base[1], base[2]).clamp(Vec3::ZERO, Vec3::ONE);
    let m = metallic.clamp(0.0, 1.0);
    let r = roughness.clamp(0.0, 1.0);
    let n = if r > 0.0 {
        (2.0 / r.powi(4) - 2.0).clamp(1.0, 1000.0)
    } else {
        1000.0
    };
    Material {
        name: name.to_string(),
        ambient: c,
        diffuse: c,
        specular: Vec3::splat(0.04 * (1.0 - m)) + c * m,
        shininess: n,
        maps: Default::default(),
    }
}

fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let Ok(v) = u8::from_str_radix(&String::from_utf8_lossy(&bytes[i + 1..i + 3]), 16) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The bytes of one buffer.
fn buffer_data(
    buffer: &gltf::Buffer,
    blob: Option<&[u8]>,
    dir: &Path,
    shown: &str,
) -> Result<Vec<u8>> {
    let index = buffer.index();
    let data = match buffer.source() {
        gltf::buffer::Source::Bin => blob
            .ok_or_else(|| {
                Error::load(
                    shown,
                    None,
                    format!("buffer {index} refers to a GLB BIN chunk the file lacks"),
                )
            })?
            .to_vec(),
        gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
            let (head, payload) = uri.split_once(',').unwrap_or((uri, ""));
            if !head.ends_with(";base64") {
                return Err(Error::load(
                    shown,
                    None,
                    format!("buffer {index}: only base64 data: URIs are supported"),
                ));
            }
            base64::engine::general_purpose::STANDARD
                .decode(payload)
                .map_err(|e| {
                    Error::load(
                        shown,
                        None,
                        format!("buffer {index}: bad base64 data URI: {e}"),
                    )
                })?
        }
        gltf::buffer::Source::Uri(uri) => {
            let file = dir.join(percent_decode(uri));
            std::fs::read(&file).map_err(|e| {
                Error::load(
                    shown,
                    None,
                    format!(
                        "buffer {index} '{uri}' cannot be read ({}: {e})",
                        file.display()
                    ),
                )
            })?
        }
    };
    if data.len() < buffer.length() {
        return Err(Error::load(
            shown,
            None,
            format!(
                "buffer {index} has {} bytes but declares byteLength {} (truncated?)",
                data.len(),
                buffer.length()
            ),
        ));
    }
    Ok(data)
}

/// Parses and validates the JSON (and GLB container). The crate's validation indexes
/// the accessor a primitive's `POSITION` names before checking it exists (a panic on
/// such a file, found by fuzzing), so attribute accessor indices are checked first.
fn parse(bytes: &[u8], shown: &str) -> Result<gltf::Gltf> {
    let invalid = |e: gltf::Error| Error::load(shown, None, format!("not valid glTF 2.0: {e}"));
    let raw = gltf::Gltf::from_slice_without_validation(bytes).map_err(invalid)?;
    let json = raw.document.into_json();
    let accessors = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (k, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(bad) = primitive
                .attributes
                .values()
                .find(|index| index.value() >= accessors)
            {
                return Err(Error::load(
                    shown,
                    None,
                    format!(
                        "not valid glTF 2.0: meshes[{m}].primitives[{k}] names accessor {} \
                         but there are {accessors}",
                        bad.value()
                    ),
                ));
            }
        }
    }
    let document = gltf::Document::from_json(json).map_err(invalid)?;
    Ok(gltf::Gltf {
        document,
        blob: raw.blob,
    })
}

/// Loads a `.gltf` / `.glb` file already read into `bytes`; `path` locates its buffers.
pub fn load_gltf(path: &Path, bytes: &[u8]) -> Result<GltfModel> {
    let shown = path.display().to_string();
    let gltf = parse(bytes, &shown)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let buffers = gltf
        .buffers()
        .map(|b| buffer_data(&b, gltf.blob.as_deref(), dir, &shown))
        .collect::<Result<Vec<_>>>()?;
    let mut model = GltfModel {
        parts: Vec::new(),
        materials: Vec::new(),
        warnings: Vec::new(),
    };
    for m in gltf.materials() {
        let pbr = m.pbr_metallic_roughness();
        let name = m
            .name()
            .map(str::to_string)
            .unwrap_or_else(|| format!("material{}", model.materials.len()));
        model.materials.push(material_from_pbr(
            &name,
            pbr.base_color_factor(),
            pbr.metallic_factor(),
            pbr.roughness_factor(),
        ));
        if let Some(info) = pbr.base_color_texture() {
            let texture = base_colour_texture(
                &shown,
                dir,
                &name,
                gltf.document.as_json(),
                &info,
                &buffers,
                &mut model.warnings,
            );
            if let Some(m) = model.materials.last_mut() {
                m.maps.ambient.clone_from(&texture);
                m.maps.diffuse = texture;
            }
        }
    }
    let Some(scene) = gltf.default_scene().or_else(|| gltf.scenes().next()) else {
        return Err(Error::load(&shown, None, "the file has no scene"));
    };
    let mut notes = Notes::default();
    for node in scene.nodes() {
        visit(
            &node,
            Mat4::IDENTITY,
            0,
            &buffers,
            &shown,
            &mut model,
            &mut notes,
        )?;
    }
    notes.report(&shown, &gltf, &mut model.warnings);
    if model.parts.is_empty() {
        return Err(Error::load(&shown, None, "the scene has no triangles"));
    }
    Ok(model)
}

/// The bytes of an image: its file next to the `.gltf`, a base64 `data:` URI or a buffer
/// view. Reads the image's JSON directly: the crate's `Image::source` unwraps a missing
/// `uri` / `mimeType` (a panic found by fuzzing). `Err` is the reason, for a warning.
fn image_bytes(
    root: &gltf::json::Root,
    index: usize,
    buffers: &[Vec<u8>],
    dir: &Path,
) -> std::result::Result<(String, Vec<u8>), String> {
    let image = root
        .images
        .get(index)
        .ok_or_else(|| format!("image {index} does not exist"))?;
    if let Some(uri) = image.uri.as_deref() {
        if uri.starts_with("data:") {
            let (head, payload) = uri.split_once(',').unwrap_or((uri, ""));
            if !head.ends_with(";base64") {
                return Err(format!(
                    "image {index}: only base64 data: URIs are supported"
                ));
            }
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(payload)
                .map_err(|e| format!("image {index}: bad base64 data URI: {e}"))?;
            return Ok((format!("embedded image {index}"), bytes));
        }
        let file = dir.join(percent_decode(uri));
        let bytes = std::fs::read(&file)
            .map_err(|e| format!("'{uri}' is missing or unreadable ({}: {e})", file.display()))?;
        return Ok((uri.to_string(), bytes));
    }
    let view = image
        .buffer_view
        .and_then(|v| root.buffer_views.get(v.value()))
        .ok_or_else(|| format!("image {index} has neither a uri nor a valid bufferView"))?;
    let data = buffers
        .get(view.buffer.value())
        .ok_or_else(|| format!("image {index}: its bufferView names a missing buffer"))?;
    let start = view.byte_offset.map_or(0, |o| o.0) as usize;
    let end = start.saturating_add(view.byte_length.0 as usize);
    let bytes = data
        .get(start..end)
        .ok_or_else(|| format!("image {index}: its bufferView lies outside its buffer"))?;
    Ok((format!("embedded image {index}"), bytes.to_vec()))
}

/// The base-colour texture of a material, decoded; `None` with a warning naming the
/// image when it cannot be read or decoded (the material's `baseColorFactor` is used).
fn base_colour_texture(
    shown: &str,
    dir: &Path,
    material: &str,
    root: &gltf::json::Root,
    info: &gltf::texture::Info,
    buffers: &[Vec<u8>],
    warnings: &mut Vec<String>,
) -> Option<Arc<Texture>> {
    if info.tex_coord() != 0 {
        warnings.push(format!(
            "{shown}: material '{material}': baseColorTexture uses TEXCOORD_{}; only              TEXCOORD_0 is read, so the texture is not used",
            info.tex_coord()
        ));
        return None;
    }
    let index = info.texture().source().index();
    let decoded = image_bytes(root, index, buffers, dir).and_then(|(name, bytes)| {
        Texture::decode(&format!("{shown}: {name}"), &bytes).map_err(|e| e.to_string())
    });
    match decoded {
        Ok(texture) => Some(Arc::new(texture)),
        Err(why) => {
            warnings.push(format!(
                "{shown}: material '{material}': baseColorTexture: {why}; baseColorFactor is used"
            ));
            None
        }
    }
}

/// Things seen while walking the scene that are reported once.
#[derive(Default)]
struct Notes {
    morph: Vec<String>,
    skipped_modes: Vec<String>,
    cameras: usize,
    skins: usize,
}

impl Notes {
    fn report(&self, shown: &str, gltf: &gltf::Gltf, warnings: &mut Vec<String>) {
        if !self.morph.is_empty() {
            warnings.push(format!(
                "{shown}: morph targets of {} are not applied (the base shape is rendered)",
                self.morph.join(", ")
            ));
        }
        if !self.skipped_modes.is_empty() {
            warnings.push(format!(
                "{shown}: primitive(s) {} are points or lines and are skipped",
                self.skipped_modes.join(", ")
            ));
        }
        if self.skins > 0 {
            warnings.push(format!(
                "{shown}: {} skinned node(s): skins are not applied",
                self.skins
            ));
        }
        if self.cameras > 0 {
            warnings.push(format!(
                "{shown}: {} camera node(s) ignored (the camera frames the model)",
                self.cameras
            ));
        }
        let animations = gltf.animations().count();
        if animations > 0 {
            warnings.push(format!(
                "{shown}: {animations} animation(s) ignored (the rest pose is rendered)"
            ));
        }
        let used: Vec<&str> = gltf.extensions_used().collect();
        if !used.is_empty() {
            warnings.push(format!(
                "{shown}: extension(s) {} are not interpreted",
                used.join(", ")
            ));
        }
    }
}

fn visit(
    node: &gltf::Node,
    parent: Mat4,
    depth: usize,
    buffers: &[Vec<u8>],
    shown: &str,
    model: &mut GltfModel,
    notes: &mut Notes,
) -> Result<()> {
    if depth > MAX_DEPTH {
        return Err(Error::load(
            shown,
            None,
            format!(
                "node {}: nodes nested more than {MAX_DEPTH} deep (a cycle?)",
                node.index()
            ),
        ));
    }
    let local = Mat4::from_cols_array_2d(&node.transform().matrix());
    let world = parent * local;
    if !world.is_finite() {
        return Err(Error::load(
            shown,
            None,
            format!("node {}: transform is not finite", node.index()),
        ));
    }
    notes.cameras += node.camera().is_some() as usize;
    notes.skins += node.skin().is_some() as usize;
    if let Some(mesh) = node.mesh() {
        let mesh_name = mesh
            .name()
            .map(str::to_string)
            .unwrap_or_else(|| format!("mesh{}", mesh.index()));
        for (k, primitive) in mesh.primitives().enumerate() {
            let label = format!("mesh '{mesh_name}' primitive {k}");
            if primitive.morph_targets().next().is_some() && !notes.morph.contains(&mesh_name) {
                notes.morph.push(format!("'{mesh_name}'"));
            }
            let Some(raw) = read_primitive(&primitive, buffers, shown, &label, notes)? else {
                continue;
            };
            if raw.triangles.is_empty() {
                continue;
            }
            let material = match primitive.material().index() {
                Some(i) if i < model.materials.len() => i as u32,
                _ => default_material(&mut model.materials),
            };
            model.parts.push(GltfPart {
                mesh: RawMesh {
                    name: format!("{mesh_name}.{k}"),
                    ..raw
                },
                material,
                object_to_world: world,
            });
        }
    }
    for child in node.children() {
        visit(&child, world, depth + 1, buffers, shown, model, notes)?;
    }
    Ok(())
}

fn default_material(materials: &mut Vec<Material>) -> u32 {
    let name = crate::scene::obj::DEFAULT_MATERIAL_NAME;
    if let Some(i) = materials.iter().position(|m| m.name == name) {
        return i as u32;
    }
    materials.push(Material::default_named(name));
    (materials.len() - 1) as u32
}

/// The accessors [`read_primitive`] reads must have the types the glTF spec allows for
/// them: the crate's readers trust that (`unreachable!` otherwise, found by fuzzing),
/// and its validation does not check it. Sparse accessors are not supported.
fn check_accessors(primitive: &gltf::Primitive) -> std::result::Result<(), String> {
    use gltf::accessor::{DataType as T, Dimensions as D};
    use gltf::Semantic;
    let check = |a: gltf::Accessor, what: &str, types: &[T], dims: &[D]| {
        if a.sparse().is_some() {
            return Err(format!("{what}: sparse accessors are not supported"));
        }
        if !types.contains(&a.data_type()) || !dims.contains(&a.dimensions()) {
            return Err(format!(
                "{what}: accessor {} has type {:?} {:?}, which glTF does not allow here",
                a.index(),
                a.data_type(),
                a.dimensions()
            ));
        }
        Ok(())
    };
    if let Some(a) = primitive.indices() {
        check(a, "indices", &[T::U8, T::U16, T::U32], &[D::Scalar])?;
    }
    for (semantic, a) in primitive.attributes() {
        match semantic {
            Semantic::Positions => check(a, "POSITION", &[T::F32], &[D::Vec3])?,
            Semantic::Normals => check(a, "NORMAL", &[T::F32], &[D::Vec3])?,
            Semantic::TexCoords(0) => check(a, "TEXCOORD_0", &[T::F32, T::U8, T::U16], &[D::Vec2])?,
            Semantic::Colors(0) => {
                check(a, "COLOR_0", &[T::F32, T::U8, T::U16], &[D::Vec3, D::Vec4])?
            }
            _ => {}
        }
    }
    Ok(())
}

fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    shown: &str,
    label: &str,
    notes: &mut Notes,
) -> Result<Option<RawMesh>> {
    let mode = primitive.mode();
    if matches!(
        mode,
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip
    ) {
        notes.skipped_modes.push(label.to_string());
        return Ok(None);
    }
    let err = |msg: String| Error::load(shown, None, format!("{label}: {msg}"));
    check_accessors(primitive).map_err(err)?;
    let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| err("no POSITION attribute (or its data lies outside its buffer)".into()))?
        .map(Vec3::from_array)
        .collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(err(format!("position {i} is not finite")));
    }
    let nv = positions.len();
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None if primitive.indices().is_some() => {
            return Err(err("index data lies outside its buffer".into()))
        }
        None => (0..nv as u32).collect(),
    };
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= nv) {
        return Err(err(format!(
            "index {bad} is out of range (there are {nv} vertices)"
        )));
    }
    let mut triangles = Vec::new();
    match mode {
        Mode::TriangleStrip => {
            for k in 0..indices.len().saturating_sub(2) {
                let (a, b, c) = (indices[k], indices[k + 1], indices[k + 2]);
                triangles.push(if k % 2 == 0 { [a, b, c] } else { [b, a, c] });
            }
        }
        Mode::TriangleFan => super::raw::fan(&indices, &mut triangles),
        _ => {
            if !indices.len().is_multiple_of(3) {
                return Err(err(format!(
                    "{} indices is not a multiple of 3",
                    indices.len()
                )));
            }
            triangles.extend(indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        }
    }
    let normals: Option<Vec<Vec3>> = reader
        .read_normals()
        .map(|n| n.map(Vec3::from_array).collect())
        .filter(|n: &Vec<Vec3>| n.len() == nv);
    let colors: Option<Vec<Vec3>> = reader
        .read_colors(0)
        .map(|c| c.into_rgb_f32().map(Vec3::from_array).collect())
        .filter(|c: &Vec<Vec3>| c.len() == nv);
    // glTF's v points down the image; ours points up.
    let uvs: Option<Vec<Vec2>> = reader
        .read_tex_coords(0)
        .map(|t| t.into_f32().map(|[u, v]| Vec2::new(u, 1.0 - v)).collect())
        .filter(|t: &Vec<Vec2>| t.len() == nv && t.iter().all(|t| t.is_finite()));
    Ok(Some(RawMesh {
        name: String::new(),
        positions,
        normals,
        colors,
        uvs,
        texture_file: None,
        triangles,
        faces: Default::default(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pbr_mapping() {
        let m = material_from_pbr("m", [0.5, 0.25, 1.0, 1.0], 0.0, 1.0);
        assert_eq!(m.diffuse, Vec3::new(0.5, 0.25, 1.0));
        assert_eq!(m.ambient, m.diffuse);
        assert!((m.specular - Vec3::splat(0.04)).length() < 1e-6);
        assert_eq!(m.shininess, 1.0);
        let m = material_from_pbr("m", [0.5, 0.25, 1.0, 1.0], 1.0, 0.5);
        assert_eq!(m.specular, Vec3::new(0.5, 0.25, 1.0));
        assert_eq!(m.shininess, 30.0);
        assert_eq!(percent_decode("a%20b.bin"), "a b.bin");
        assert_eq!(percent_decode("100%"), "100%");
    }

    #[test]
    fn bad_files() {
        let p = Path::new("t.gltf");
        let msg = load_gltf(p, b"{").err().expect("bad json").to_string();
        assert!(
            msg.contains("t.gltf") && msg.contains("not valid glTF"),
            "{msg}"
        );
        let json = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":100,"uri":"data:application/octet-stream;base64,AAAA"}]}"#;
        let msg = load_gltf(p, json).err().expect("short").to_string();
        assert!(
            msg.contains("buffer 0 has 3 bytes but declares byteLength 100"),
            "{msg}"
        );
        let json =
            br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"nothere.bin"}]}"#;
        let msg = load_gltf(p, json).err().expect("missing").to_string();
        assert!(msg.contains("'nothere.bin' cannot be read"), "{msg}");
        // Found by fuzzing: a POSITION accessor that does not exist (the crate's own
        // validation panicked on it).
        let json = br#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":2}}]}]}"#;
        let msg = load_gltf(p, json).err().expect("no accessor").to_string();
        assert!(
            msg.contains("meshes[0].primitives[0] names accessor 2 but there are 0"),
            "{msg}"
        );
        // Found by fuzzing: an image with neither uri nor bufferView (the crate's
        // Image::source unwrapped it).
        let json = br#"{"asset":{"version":"2.0"},"images":[{}],"textures":[{"source":0}],
"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}]}"#;
        let msg = load_gltf(p, json).err().expect("no scene").to_string();
        assert!(msg.contains("no scene"), "{msg}");
    }
}
