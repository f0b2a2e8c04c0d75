//! The TOML scene file format.
//!
//! Unknown keys are errors that name the key and its line. Every number must be finite;
//! integers are accepted where a number is expected. Colours and intensities are
//! `[r, g, b]`, finite and `>= 0` (intensities may exceed 1). `scenes/example.toml` uses
//! every key.
//!
//! Top-level keys (in TOML they must come before the first `[table]`):
//!
//! | key | type | default | meaning |
//! |---|---|---|---|
//! | `ambient` | `[r, g, b]` | `[0.2, 0.2, 0.2]` | ambient intensity `I_a` |
//! | `cull_back_faces` | bool | `false` | cull triangles that are clockwise on the image |
//! | `interpolation` | `"perspective"` \| `"affine"` | `"perspective"` | attribute interpolation |
//!
//! `[image]` (optional): `width`, `height` (pixels, > 0; give both or neither: the
//! suggested image size, the renderer's flags may override it) and `background`
//! (`[r, g, b]`, default `[0.1, 0.1, 0.1]`).
//!
//! `[camera]` (optional; without it the camera is [`auto_camera`] for the image's
//! aspect, or [`DEFAULT_IMAGE_SIZE`]'s): `eye`, `target` (`[x, y, z]`, required, must
//! differ), `up` (default `[0, 1, 0]`, not parallel to the view), `fov_y` (vertical
//! field of view in degrees, in (0, 180), default 40), `near` (> 0) and `far` (> near);
//! `near` and `far` default to bracketing the scene's bounding sphere. `projection =
//! "orthographic"` (default `"perspective"`) makes an orthographic camera whose view
//! volume is `ortho_height` world units high (> 0; default: the height the perspective
//! camera sees at the target's distance, `2 |target − eye| tan(fov_y/2)`).
//!
//! `[[mesh]]` (one or more), each with exactly one of:
//! - `path = "file.obj"`: a mesh file (`.obj`, `.ply`, `.stl`, `.off`, `.gltf`, `.glb`;
//!   see [`load_model`]), relative to the scene file (see
//!   [`load_obj`](super::obj::load_obj) for how MTL materials map); one instance per
//!   mesh in the file (glTF node transforms are applied before the `[[mesh]]` one);
//! - `sphere = { radius = 1, segments = 32, rings = 16 }` (the defaults; radius > 0,
//!   segments >= 3, rings >= 2): a UV sphere with exact normals;
//! - `plane = { size = 1, subdivisions = 1 }` (size > 0, subdivisions >= 1): a square in
//!   the XZ plane facing +Y, of `subdivisions²` quads;
//! - `tube = { radius = 1, length = 2, segments = 32 }` (> 0, > 0, >= 3): an open tube
//!   along Y of `segments` flat facets, with exact normals;
//! - `grid = { size = [1, 1], cells = [nx, nz], profile = [...] }` (cells >= 1; the
//!   optional profile gives the height `y` of each of the `nx + 1` vertex columns along
//!   X): a rectangle in the XZ plane facing +Y; with a profile its normals are computed
//!   (and creased by `crease_angle`);
//! - `vertices = [[x, y, z], ...]` and `faces = [[0, 1, 2, 3], ...]` (vertex indices,
//!   counter-clockwise seen from the front, at least 3 per face; a face of more than 3
//!   becomes a fan of triangles from its first vertex), with optional `normals` (one per
//!   vertex; without them they are computed like an OBJ's): a mesh written in the file;
//!
//! The tessellated shapes and inline meshes are described in [`super::procedural`].
//!
//! and optionally `shading` (`"flat"` \| `"gouraud"` \| `"phong"`, default `"phong"`),
//! `polygon_mode` (`"triangles"` \| `"scanline"`, default `"triangles"`: how faces with
//! more than three corners are interpolated, docs/RULES.md §8),
//! `scale` (a number or `[x, y, z]`, non-zero, default 1), `rotate_degrees` (`[x, y, z]`,
//! applied about X, then Y, then Z, default 0), `translate` (`[x, y, z]`, default 0) —
//! the object-to-world transform is `translate · rotate_z · rotate_y · rotate_x · scale`
//! —, `crease_angle` (degrees in [0, 180]: computed OBJ normals are split along edges
//! sharper than this; ignored for file normals and the analytic shapes) and `material`
//! = `{ ambient, diffuse, specular, shininess }`, an override of the mesh's material(s):
//! every field is optional and replaces that term; when `diffuse` is given and `ambient`
//! is not, `ambient` becomes the new `diffuse` (as for MTL files). The analytic shapes
//! start from [`Material::default_named`] (0.8 grey, specular 0.3, n = 32).
//! `checker = { size = S, colors = [[r, g, b], [r, g, b]] }` (S > 0) in `material` makes
//! a procedural checkerboard (docs/RULES.md §7a): `O_d` is `colors[(⌊a/S⌋ + ⌊b/S⌋) mod 2]`
//! with `(a, b)` the mesh's texture coordinates when it has them, else world `(x, z)`;
//! `ambient` and `diffuse` then are `k_a` and `k_d` (default 1) and textures are dropped.
//!
//! `[[light]]` (optional; without any, [`default_lights`] are used with a warning; write
//! `light = []` at the top for none): `kind` (`"point"` \| `"directional"`, required),
//! `position` (`[x, y, z]`, point lights only, required for them), `direction` (the
//! direction the light travels, non-zero, directional lights only, required for them),
//! `intensity` (`[r, g, b]`, default `[1, 1, 1]`), `attenuation` (`[c1, c2, c3]` of
//! `f_att = min(1, 1/(c1 + c2 d + c3 d²))`, each >= 0 and not all zero, default
//! `[1, 0, 0]`; point lights only).
//!
//! `[depth_cue]` (optional; without it, off): `front`, `back` (view-space distances,
//! front < back, required), `scale_front`, `scale_back` (in [0, 1], defaults 1 and 0)
//! and `color` (`[r, g, b]`, default the background).

use super::framing::{auto_camera, world_bounds, AUTO_FOV_Y_DEGREES};
use super::load::load_model;
use super::mesh_scene::{default_lights, DEFAULT_AMBIENT, DEFAULT_BACKGROUND};
use super::normals::compute_normals;
use super::procedural::{grid, inline_mesh, subdivided_plane, tube};
use super::shapes::{plane, uv_sphere};
use super::types::PolygonMode;
use super::types::{
    Camera, Checker, DepthCue, Interpolation, Light, LightKind, Material, MaterialMaps, Mesh,
    MeshInstance, Scene, ShadingModel,
};
use crate::error::{Error, Result};
use glam::{Mat4, Vec3};
use serde::Deserialize;
use std::fmt::Display;
use std::path::Path;

/// Image size assumed for framing an automatic camera when the file gives none.
pub const DEFAULT_IMAGE_SIZE: (u32, u32) = (800, 600);

/// What [`load_scene_file`] produces.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedScene {
    pub scene: Scene,
    /// `[image] width, height`, when the file gives them.
    pub image_size: Option<(u32, u32)>,
    /// True when the file has no `[camera]`: the camera was framed automatically for the
    /// file's image size (or [`DEFAULT_IMAGE_SIZE`]); re-frame with [`auto_camera`] when
    /// rendering at another aspect.
    pub camera_is_auto: bool,
    /// Warnings of the loaders and of the scene file, each naming its file.
    pub warnings: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    ambient: Option<[f32; 3]>,
    cull_back_faces: Option<bool>,
    interpolation: Option<Interpolation>,
    image: Option<ImageSection>,
    camera: Option<CameraSection>,
    #[serde(default)]
    mesh: Vec<MeshSection>,
    light: Option<Vec<LightSection>>,
    depth_cue: Option<DepthCueSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ImageSection {
    width: Option<u32>,
    height: Option<u32>,
    background: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSection {
    eye: [f32; 3],
    target: [f32; 3],
    up: Option<[f32; 3]>,
    fov_y: Option<f32>,
    near: Option<f32>,
    far: Option<f32>,
    projection: Option<ProjectionName>,
    ortho_height: Option<f32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum ProjectionName {
    Perspective,
    Orthographic,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshSection {
    path: Option<String>,
    sphere: Option<SphereSpec>,
    plane: Option<PlaneSpec>,
    tube: Option<TubeSpec>,
    grid: Option<GridSpec>,
    vertices: Option<Vec<[f32; 3]>>,
    normals: Option<Vec<[f32; 3]>>,
    faces: Option<Vec<Vec<u32>>>,
    shading: Option<ShadingModel>,
    polygon_mode: Option<PolygonMode>,
    translate: Option<[f32; 3]>,
    rotate_degrees: Option<[f32; 3]>,
    scale: Option<ScaleSpec>,
    crease_angle: Option<f32>,
    material: Option<MaterialOverride>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereSpec {
    #[serde(default = "one")]
    radius: f32,
    #[serde(default = "default_segments")]
    segments: u32,
    #[serde(default = "default_rings")]
    rings: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneSpec {
    #[serde(default = "one")]
    size: f32,
    subdivisions: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TubeSpec {
    #[serde(default = "one")]
    radius: f32,
    #[serde(default = "two")]
    length: f32,
    #[serde(default = "default_segments")]
    segments: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GridSpec {
    #[serde(default = "unit_square")]
    size: [f32; 2],
    cells: [u32; 2],
    profile: Option<Vec<f32>>,
}

fn two() -> f32 {
    2.0
}
fn unit_square() -> [f32; 2] {
    [1.0, 1.0]
}

fn one() -> f32 {
    1.0
}
fn default_segments() -> u32 {
    32
}
fn default_rings() -> u32 {
    16
}

#[derive(Debug, Deserialize)]
#[serde(untagged, expecting = "expected a number or an array [x, y, z]")]
enum ScaleSpec {
    Uniform(f32),
    PerAxis([f32; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialOverride {
    ambient: Option<[f32; 3]>,
    diffuse: Option<[f32; 3]>,
    specular: Option<[f32; 3]>,
    shininess: Option<f32>,
    checker: Option<CheckerSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerSpec {
    size: f32,
    colors: [[f32; 3]; 2],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum LightKindName {
    Point,
    Directional,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LightSection {
    kind: LightKindName,
    position: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    intensity: Option<[f32; 3]>,
    attenuation: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DepthCueSection {
    front: f32,
    back: f32,
    scale_front: Option<f32>,
    scale_back: Option<f32>,
    color: Option<[f32; 3]>,
}

/// Reads and parses a scene file; mesh paths are relative to its folder.
///
/// Errors: [`Error::Io`] when it (or an OBJ it names) cannot be read, [`Error::Load`]
/// naming the file, the line where known and the key for anything else.
pub fn load_scene_file(path: &Path) -> Result<LoadedScene> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.display().to_string(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        Error::load(
            path.display().to_string(),
            None,
            format!("not UTF-8 text ({e})"),
        )
    })?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    parse_scene(&text, path, base_dir)
}

/// Parses scene-file text; `path` names the file in messages, `base_dir` is where mesh
/// paths are resolved from.
pub fn parse_scene(text: &str, path: &Path, base_dir: &Path) -> Result<LoadedScene> {
    let ctx = Ctx {
        path: path.display().to_string(),
        text,
    };
    let file: SceneFile = toml::from_str(text).map_err(|e| toml_error(&ctx.path, text, &e))?;
    let mut warnings = Vec::new();

    // [image]
    let (image_size, background) = match &file.image {
        None => (None, DEFAULT_BACKGROUND),
        Some(image) => {
            let size = match (image.width, image.height) {
                (None, None) => None,
                (Some(w), Some(h)) => {
                    for (key, v) in [("width", w), ("height", h)] {
                        if v == 0 {
                            return Err(ctx.error("image", None, key, "must be > 0 (got 0)"));
                        }
                    }
                    Some((w, h))
                }
                (Some(_), None) => {
                    return Err(ctx.error("image", None, "width", "is given without image.height"))
                }
                (None, Some(_)) => {
                    return Err(ctx.error("image", None, "height", "is given without image.width"))
                }
            };
            let background = match image.background {
                Some(c) => ctx.colour("image", None, "background", c)?,
                None => DEFAULT_BACKGROUND,
            };
            (size, background)
        }
    };
    let ambient = match file.ambient {
        Some(c) => ctx.colour("", None, "ambient", c)?,
        None => DEFAULT_AMBIENT,
    };

    // [[mesh]]
    if file.mesh.is_empty() {
        return Err(Error::load(&ctx.path, None, "the scene has no [[mesh]]"));
    }
    let mut instances = Vec::new();
    let mut materials = Vec::new();
    for (i, section) in file.mesh.iter().enumerate() {
        load_mesh_section(
            &ctx,
            i,
            section,
            base_dir,
            &mut instances,
            &mut materials,
            &mut warnings,
        )?;
    }

    // [[light]]
    let lights = match &file.light {
        None => {
            warnings.push(format!(
                "{}: no [[light]]; using the default key and fill lights",
                ctx.path
            ));
            default_lights()
        }
        Some(sections) => sections
            .iter()
            .enumerate()
            .map(|(i, l)| light(&ctx, i, l, &mut warnings))
            .collect::<Result<_>>()?,
    };

    // [camera]
    let bounds = world_bounds(&instances);
    let camera = match &file.camera {
        Some(c) => camera(&ctx, c, bounds)?,
        None => {
            let (w, h) = image_size.unwrap_or(DEFAULT_IMAGE_SIZE);
            let (lo, hi) = bounds.unwrap_or((Vec3::splat(-1.0), Vec3::ONE));
            auto_camera(lo, hi, w as f32 / h as f32)
        }
    };

    // [depth_cue]
    let depth_cue = match &file.depth_cue {
        None => None,
        Some(d) => Some(depth_cue(&ctx, d, background)?),
    };

    let scene = Scene {
        instances,
        materials,
        lights,
        ambient,
        camera,
        depth_cue,
        background,
        cull_back_faces: file.cull_back_faces.unwrap_or(false),
        interpolation: file.interpolation.unwrap_or_default(),
    };
    super::validate::validate(&scene).map_err(|e| match e {
        Error::Invalid(msg) => Error::load(&ctx.path, None, msg),
        other => other,
    })?;
    Ok(LoadedScene {
        scene,
        image_size,
        camera_is_auto: file.camera.is_none(),
        warnings,
    })
}

/// Turns one `[[mesh]]` into instances (and their materials).
fn load_mesh_section(
    ctx: &Ctx,
    i: usize,
    section: &MeshSection,
    base_dir: &Path,
    instances: &mut Vec<MeshInstance>,
    materials: &mut Vec<Material>,
    warnings: &mut Vec<String>,
) -> Result<()> {
    let t = "mesh";
    let idx = Some(i);
    let sources = [
        section.path.is_some(),
        section.sphere.is_some(),
        section.plane.is_some(),
        section.tube.is_some(),
        section.grid.is_some(),
        section.vertices.is_some() || section.faces.is_some(),
    ];
    if sources.iter().filter(|&&s| s).count() != 1 {
        return Err(Error::load(
            &ctx.path,
            ctx.locate_table(t, idx),
            format!(
                "mesh[{i}] needs exactly one of path, sphere, plane, tube, grid, \
                 vertices + faces"
            ),
        ));
    }
    let crease = match section.crease_angle {
        Some(a) if !(0.0..=180.0).contains(&a) => {
            return Err(ctx.error(
                t,
                idx,
                "crease_angle",
                format!("must be in [0, 180] degrees (got {a})"),
            ))
        }
        other => other,
    };
    let transform = transform(ctx, i, section)?;
    let shading = section.shading.unwrap_or(ShadingModel::Phong);

    let (meshes, mut mesh_materials) = if let Some(rel) = &section.path {
        let full = base_dir.join(rel);
        let loaded = load_model(&full, crease)?;
        warnings.extend(loaded.warnings);
        let meshes = loaded
            .parts
            .into_iter()
            .map(|p| (p.mesh, p.object_to_world))
            .collect();
        (meshes, loaded.materials)
    } else if let Some(mesh) = tessellated_mesh(ctx, i, section, crease, warnings)? {
        let material = Material::default_named(&mesh.name);
        (vec![(mesh, Mat4::IDENTITY)], vec![material])
    } else {
        if crease.is_some() {
            warnings.push(format!(
                "{}: mesh[{i}].crease_angle is ignored: analytic shapes have exact normals",
                ctx.path
            ));
        }
        let mesh = if let Some(s) = &section.sphere {
            let radius = ctx.finite(t, idx, "sphere.radius", s.radius)?;
            if radius <= 0.0 {
                return Err(ctx.error(
                    t,
                    idx,
                    "sphere",
                    format!("radius must be > 0 (got {radius})"),
                ));
            }
            if s.segments < 3 || s.rings < 2 {
                return Err(ctx.error(
                    t,
                    idx,
                    "sphere",
                    format!(
                        "needs segments >= 3 and rings >= 2 (got {} and {})",
                        s.segments, s.rings
                    ),
                ));
            }
            uv_sphere(radius, s.segments, s.rings)
        } else {
            let size = section.plane.as_ref().map_or(1.0, |p| p.size);
            let size = ctx.finite(t, idx, "plane.size", size)?;
            if size <= 0.0 {
                return Err(ctx.error(t, idx, "plane", format!("size must be > 0 (got {size})")));
            }
            match section.plane.as_ref().and_then(|p| p.subdivisions) {
                None | Some(1) => plane(size),
                Some(0) => return Err(ctx.error(t, idx, "plane", "subdivisions must be >= 1")),
                Some(n) => subdivided_plane(size, n),
            }
        };
        let material = Material::default_named(&mesh.name);
        (vec![(mesh, Mat4::IDENTITY)], vec![material])
    };

    if let Some(o) = &section.material {
        let m_ctx = |key: &str| format!("material.{key}");
        let ambient = o
            .ambient
            .map(|c| ctx.colour(t, idx, &m_ctx("ambient"), c))
            .transpose()?;
        let diffuse = o
            .diffuse
            .map(|c| ctx.colour(t, idx, &m_ctx("diffuse"), c))
            .transpose()?;
        let specular = o
            .specular
            .map(|c| ctx.colour(t, idx, &m_ctx("specular"), c))
            .transpose()?;
        let shininess = match o.shininess {
            Some(n) if !(n.is_finite() && n >= 0.0) => {
                return Err(ctx.error(
                    t,
                    idx,
                    "material",
                    format!("shininess must be finite and >= 0 (got {n})"),
                ))
            }
            other => other,
        };
        let checker = o.checker.as_ref().map(|c| checker(ctx, i, c)).transpose()?;
        for m in &mut mesh_materials {
            if let Some(c) = checker {
                // The checker colour is O_d: ambient and diffuse become k_a, k_d (1 unless
                // given below), and it replaces any texture.
                m.maps = MaterialMaps {
                    checker: Some(c),
                    ..MaterialMaps::default()
                };
                m.ambient = Vec3::ONE;
                m.diffuse = Vec3::ONE;
            }
            if let Some(d) = diffuse {
                m.diffuse = d;
                m.ambient = d;
            }
            if let Some(a) = ambient {
                m.ambient = a;
            }
            if let Some(s) = specular {
                m.specular = s;
            }
            if let Some(n) = shininess {
                m.shininess = n;
            }
        }
    }

    let offset = materials.len() as u32;
    materials.extend(mesh_materials);
    for (mut mesh, placement) in meshes {
        mesh.material += offset;
        if let (Some(mode), Some(polygons)) = (section.polygon_mode, &mut mesh.polygons) {
            polygons.mode = mode;
        }
        instances.push(MeshInstance {
            mesh,
            object_to_world: transform * placement,
            shading,
        });
    }
    Ok(())
}

/// A `material.checker` table: `size > 0` and finite, non-negative colours.
fn checker(ctx: &Ctx, i: usize, c: &CheckerSpec) -> Result<Checker> {
    let (t, idx) = ("mesh", Some(i));
    let size = ctx.finite(t, idx, "material.checker.size", c.size)?;
    if size <= 0.0 {
        return Err(ctx.error(
            t,
            idx,
            "material.checker.size",
            format!("must be > 0 (got {size})"),
        ));
    }
    Ok(Checker {
        size,
        colors: [
            ctx.colour(t, idx, "material.checker.colors[0]", c.colors[0])?,
            ctx.colour(t, idx, "material.checker.colors[1]", c.colors[1])?,
        ],
    })
}

/// The mesh of a `[[mesh]]`'s `tube`, `grid` or inline `vertices` + `faces` (with
/// `normals` or computed ones, creased by `crease`); `None` for the other sources.
fn tessellated_mesh(
    ctx: &Ctx,
    i: usize,
    section: &MeshSection,
    crease: Option<f32>,
    warnings: &mut Vec<String>,
) -> Result<Option<Mesh>> {
    let t = "mesh";
    let idx = Some(i);
    let positive = |key: &str, v: f32| -> Result<f32> {
        let v = ctx.finite(t, idx, key, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(ctx.error(t, idx, key, format!("must be > 0 (got {v})")))
        }
    };
    let ignored_crease = |warnings: &mut Vec<String>, why: &str| {
        if crease.is_some() {
            warnings.push(format!(
                "{}: mesh[{i}].crease_angle is ignored: {why}",
                ctx.path
            ));
        }
    };
    if let Some(s) = &section.tube {
        let radius = positive("tube.radius", s.radius)?;
        let length = positive("tube.length", s.length)?;
        if s.segments < 3 {
            return Err(ctx.error(
                t,
                idx,
                "tube",
                format!("segments must be >= 3 (got {})", s.segments),
            ));
        }
        ignored_crease(warnings, "a tube has exact normals");
        return Ok(Some(tube(radius, length, s.segments)));
    }
    if let Some(g) = &section.grid {
        let width = positive("grid.size", g.size[0])?;
        let depth = positive("grid.size", g.size[1])?;
        if g.cells.contains(&0) {
            return Err(ctx.error(
                t,
                idx,
                "grid",
                format!("cells must be >= 1 each (got {:?})", g.cells),
            ));
        }
        if let Some(p) = &g.profile {
            if p.len() != g.cells[0] as usize + 1 {
                return Err(ctx.error(
                    t,
                    idx,
                    "grid",
                    format!(
                        "profile has {} heights; cells = [{}, _] needs {} (one per vertex column)",
                        p.len(),
                        g.cells[0],
                        g.cells[0] + 1
                    ),
                ));
            }
            if let Some(h) = p.iter().find(|h| !h.is_finite()) {
                return Err(ctx.error(t, idx, "grid", format!("profile must be finite (got {h})")));
            }
        }
        let mut mesh = grid(width, depth, g.cells, g.profile.as_deref());
        if g.profile.is_some() || crease.is_some() {
            compute_normals(&mut mesh, crease);
        }
        return Ok(Some(mesh));
    }
    if section.vertices.is_none() && section.faces.is_none() {
        return Ok(None);
    }
    let (Some(vertices), Some(faces)) = (&section.vertices, &section.faces) else {
        let missing = if section.vertices.is_none() {
            "vertices"
        } else {
            "faces"
        };
        return Err(ctx.error(
            t,
            idx,
            missing,
            "is missing (an inline mesh needs vertices and faces)",
        ));
    };
    let mut mesh = inline_mesh(vertices, section.normals.as_deref(), faces)
        .map_err(|e| ctx.error(t, idx, &e.key, e.message))?;
    if section.normals.is_some() {
        ignored_crease(warnings, "the mesh gives its normals");
    } else {
        compute_normals(&mut mesh, crease);
    }
    Ok(Some(mesh))
}

/// `translate · rotate_z · rotate_y · rotate_x · scale` of a `[[mesh]]`.
fn transform(ctx: &Ctx, i: usize, s: &MeshSection) -> Result<Mat4> {
    let idx = Some(i);
    let translate = match s.translate {
        Some(v) => ctx.vector("mesh", idx, "translate", v)?,
        None => Vec3::ZERO,
    };
    let rotate = match s.rotate_degrees {
        Some(v) => ctx.vector("mesh", idx, "rotate_degrees", v)?,
        None => Vec3::ZERO,
    };
    let scale = match s.scale {
        None => Vec3::ONE,
        Some(ScaleSpec::Uniform(k)) => Vec3::splat(k),
        Some(ScaleSpec::PerAxis(v)) => Vec3::from(v),
    };
    if !scale.is_finite() || scale.abs().min_element() == 0.0 {
        return Err(ctx.error(
            "mesh",
            idx,
            "scale",
            format!("must be finite and non-zero (got {scale})"),
        ));
    }
    let r = rotate * (std::f32::consts::PI / 180.0);
    Ok(Mat4::from_translation(translate)
        * Mat4::from_rotation_z(r.z)
        * Mat4::from_rotation_y(r.y)
        * Mat4::from_rotation_x(r.x)
        * Mat4::from_scale(scale))
}

fn light(ctx: &Ctx, i: usize, l: &LightSection, warnings: &mut Vec<String>) -> Result<Light> {
    let t = "light";
    let idx = Some(i);
    let intensity = match l.intensity {
        Some(c) => ctx.colour(t, idx, "intensity", c)?,
        None => Vec3::ONE,
    };
    let attenuation = l.attenuation.unwrap_or([1.0, 0.0, 0.0]);
    if attenuation.iter().any(|c| !c.is_finite() || *c < 0.0) {
        return Err(ctx.error(
            t,
            idx,
            "attenuation",
            format!("must be finite and >= 0 (got {attenuation:?})"),
        ));
    }
    if attenuation == [0.0; 3] {
        return Err(ctx.error(
            t,
            idx,
            "attenuation",
            "must not be all zero (f_att would be infinite)",
        ));
    }
    let kind = match l.kind {
        LightKindName::Point => {
            if l.direction.is_some() {
                return Err(ctx.error(
                    t,
                    idx,
                    "direction",
                    "is for directional lights; a point light has a position",
                ));
            }
            let Some(p) = l.position else {
                return Err(ctx.error(t, idx, "kind", "\"point\" needs light.position"));
            };
            LightKind::Point {
                position_world: ctx.vector(t, idx, "position", p)?,
            }
        }
        LightKindName::Directional => {
            if l.position.is_some() {
                return Err(ctx.error(
                    t,
                    idx,
                    "position",
                    "is for point lights; a directional light has a direction",
                ));
            }
            let Some(d) = l.direction else {
                return Err(ctx.error(t, idx, "kind", "\"directional\" needs light.direction"));
            };
            let d = ctx.vector(t, idx, "direction", d)?;
            let Some(d) = d.try_normalize() else {
                return Err(ctx.error(t, idx, "direction", "must not be zero"));
            };
            if l.attenuation.is_some_and(|a| a != [1.0, 0.0, 0.0]) {
                warnings.push(format!(
                    "{}: light[{i}].attenuation is ignored: directional lights are not attenuated",
                    ctx.path
                ));
            }
            LightKind::Directional { direction_world: d }
        }
    };
    Ok(Light {
        kind,
        intensity,
        attenuation,
    })
}

fn camera(ctx: &Ctx, c: &CameraSection, bounds: Option<(Vec3, Vec3)>) -> Result<Camera> {
    let t = "camera";
    let eye = ctx.vector(t, None, "eye", c.eye)?;
    let target = ctx.vector(t, None, "target", c.target)?;
    let up = ctx.vector(t, None, "up", c.up.unwrap_or([0.0, 1.0, 0.0]))?;
    if eye == target {
        return Err(ctx.error(
            t,
            None,
            "target",
            format!("must differ from camera.eye (both {eye})"),
        ));
    }
    if (target - eye).cross(up).length_squared()
        <= 1e-12 * (target - eye).length_squared() * up.length_squared()
    {
        return Err(ctx.error(
            t,
            None,
            "up",
            format!("must not be zero or parallel to the view direction (got {up})"),
        ));
    }
    let fov = c.fov_y.unwrap_or(AUTO_FOV_Y_DEGREES);
    if !(fov > 0.0 && fov < 180.0) {
        return Err(ctx.error(
            t,
            None,
            "fov_y",
            format!("must be in (0, 180) degrees (got {fov})"),
        ));
    }
    if let Some(near) = c.near {
        if !(near > 0.0 && near.is_finite()) {
            return Err(ctx.error(t, None, "near", format!("must be > 0 (got {near})")));
        }
    }
    // Defaults bracket the bounding sphere.
    let (centre, radius) = match bounds {
        Some((lo, hi)) => ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-3)),
        None => (target, 1.0),
    };
    let d = (centre - eye).length();
    let (auto_near, auto_far) = crate::scene::clip_planes(d - radius, d + radius);
    let far = c
        .far
        .unwrap_or_else(|| auto_far.max(c.near.unwrap_or(0.0) * 2.0));
    let near = c.near.unwrap_or_else(|| auto_near.min(far * 0.5));
    if !(far > near && far.is_finite()) {
        return Err(ctx.error(
            t,
            None,
            "far",
            format!("must be > camera.near = {near} (got {far})"),
        ));
    }
    let mut camera = Camera {
        eye_world: eye,
        target_world: target,
        up_world: up,
        fov_y_degrees: fov,
        near,
        far,
        ortho_height: None,
    };
    match (c.projection, c.ortho_height) {
        (Some(ProjectionName::Orthographic), h) => {
            let h = h.unwrap_or_else(|| crate::scene::framing::matching_ortho_height(&camera));
            if !(h.is_finite() && h > 0.0) {
                return Err(ctx.error(
                    t,
                    None,
                    "ortho_height",
                    format!("must be finite and > 0 (got {h})"),
                ));
            }
            camera.ortho_height = Some(h);
        }
        (_, Some(_)) => {
            return Err(ctx.error(
                t,
                None,
                "ortho_height",
                "needs projection = \"orthographic\"",
            ))
        }
        _ => {}
    }
    Ok(camera)
}

fn depth_cue(ctx: &Ctx, d: &DepthCueSection, background: Vec3) -> Result<DepthCue> {
    let t = "depth_cue";
    let front = ctx.finite(t, None, "front", d.front)?;
    let back = ctx.finite(t, None, "back", d.back)?;
    if front >= back {
        return Err(ctx.error(
            t,
            None,
            "front",
            format!("must be < depth_cue.back (got {front} and {back})"),
        ));
    }
    let scale = |key: &str, v: Option<f32>, default: f32| -> Result<f32> {
        let s = v.unwrap_or(default);
        if (0.0..=1.0).contains(&s) {
            Ok(s)
        } else {
            Err(ctx.error(t, None, key, format!("must be in [0, 1] (got {s})")))
        }
    };
    let scale_front = scale("scale_front", d.scale_front, 1.0)?;
    let scale_back = scale("scale_back", d.scale_back, 0.0)?;
    let color = match d.color {
        Some(c) => ctx.colour(t, None, "color", c)?,
        None => background,
    };
    Ok(DepthCue {
        front,
        back,
        scale_front,
        scale_back,
        color,
    })
}

/// The file being parsed, for messages that name the key and, where it can be found,
/// its line.
struct Ctx<'a> {
    path: String,
    text: &'a str,
}

impl Ctx<'_> {
    /// An error about `table[index].key` (or `table.key`, or `key` at the top level).
    fn error(&self, table: &str, index: Option<usize>, key: &str, msg: impl Display) -> Error {
        let name = match (table, index) {
            ("", _) => key.to_string(),
            (t, Some(i)) => format!("{t}[{i}].{key}"),
            (t, None) => format!("{t}.{key}"),
        };
        let first_key = key.split(['.', '[']).next().unwrap_or(key);
        let line = self
            .locate_key(table, index, first_key)
            .or_else(|| self.locate_table(table, index));
        Error::load(&self.path, line, format!("{name} {msg}"))
    }

    fn finite(&self, table: &str, index: Option<usize>, key: &str, v: f32) -> Result<f32> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(table, index, key, format!("must be finite (got {v})")))
        }
    }

    fn vector(&self, table: &str, index: Option<usize>, key: &str, v: [f32; 3]) -> Result<Vec3> {
        let v = Vec3::from(v);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(table, index, key, format!("must be finite (got {v})")))
        }
    }

    fn colour(&self, table: &str, index: Option<usize>, key: &str, c: [f32; 3]) -> Result<Vec3> {
        let c = Vec3::from(c);
        if c.is_finite() && c.min_element() >= 0.0 {
            Ok(c)
        } else {
            Err(self.error(
                table,
                index,
                key,
                format!("must be finite and >= 0 (got {c})"),
            ))
        }
    }

    /// 1-based line of the header `[table]` or of the `index`-th `[[table]]`.
    fn locate_table(&self, table: &str, index: Option<usize>) -> Option<usize> {
        if table.is_empty() {
            return None;
        }
        let mut count = 0;
        for (n, line) in self.text.lines().enumerate() {
            if header_of(line).is_some_and(|h| h == table) {
                if index.is_none_or(|i| i == count) {
                    return Some(n + 1);
                }
                count += 1;
            }
        }
        None
    }

    /// 1-based line of `key = ...` inside `[table]` / the `index`-th `[[table]]` (or at
    /// the top level for an empty table). Best effort: `None` for inline tables.
    fn locate_key(&self, table: &str, index: Option<usize>, key: &str) -> Option<usize> {
        let mut current: Option<&str> = Some("");
        let mut count: Option<usize> = None;
        let mut seen = 0usize;
        for (n, line) in self.text.lines().enumerate() {
            if let Some(h) = header_of(line) {
                current = Some(h);
                count = None;
                if h == table {
                    count = Some(seen);
                    seen += 1;
                }
                continue;
            }
            let here =
                current == Some(table) && (table.is_empty() || index.is_none() || count == index);
            if here {
                let trimmed = line.trim_start();
                if let Some(rest) = trimmed.strip_prefix(key) {
                    if rest.trim_start().starts_with('=') {
                        return Some(n + 1);
                    }
                }
            }
        }
        None
    }
}

/// A `toml` error as [`Error::Load`] with its line; when it points at a value, the
/// message is prefixed with the value's key (the `toml` message does not name it).
fn toml_error(path: &str, text: &str, e: &toml::de::Error) -> Error {
    let message: Vec<&str> = e.message().lines().map(str::trim).collect();
    let mut message = message.join("; ");
    let Some(span) = e.span() else {
        return Error::load(path, None, message);
    };
    let start = span.start.min(text.len());
    let line = text[..start].matches('\n').count() + 1;
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..start];
    if let Some(eq) = before.rfind('=') {
        let key = before[..eq].trim_end();
        // Just after the last character that cannot be part of a key (which may take
        // several bytes in UTF-8).
        let key_start = key
            .char_indices()
            .rfind(|&(_, c)| !(c.is_alphanumeric() || c == '_' || c == '-' || c == '.'))
            .map_or(0, |(i, c)| i + c.len_utf8());
        let key = &key[key_start..];
        if !key.is_empty() && !message.contains(&format!("`{key}`")) {
            message = format!("`{key}`: {message}");
        }
    }
    Error::load(path, Some(line), message)
}

/// The name of a `[table]` or `[[table]]` header line.
fn header_of(line: &str) -> Option<&str> {
    let line = line.split('#').next().unwrap_or("").trim();
    let inner = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]"));
    let inner = inner.or_else(|| line.strip_prefix('[').and_then(|l| l.strip_suffix(']')));
    inner.map(str::trim)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn root() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    fn parse(text: &str) -> Result<LoadedScene> {
        parse_scene(text, Path::new("scene.toml"), &root().join("tests/data"))
    }

    #[test]
    fn other_mesh_formats_load_by_path() {
        let s = parse(
            "[[mesh]]\npath = \"icosahedron.ply\"\n[[mesh]]\npath = \"BoxInterleaved.glb\"\nscale = 2\n\
             [[mesh]]\npath = \"mesh_with_colors.off\"\n[[mesh]]\npath = \"20mm-xyz-cube.stl\"\n",
        )
        .expect("scene");
        assert_eq!(s.scene.triangle_count(), 20 + 12 + 6 + 260);
        // The GLB's node transform comes after the [[mesh]] scale.
        let glb = &s.scene.instances[1];
        let len = glb.object_to_world.transform_vector3(Vec3::X).length();
        assert!((len - 2.0).abs() < 1e-5, "{:?}", glb.object_to_world);
        let msg = error("[[mesh]]\npath = \"teapot.3ds\"\n");
        assert!(msg.contains("teapot.3ds"), "{msg}");
    }

    fn error(text: &str) -> String {
        match parse(text) {
            Ok(_) => panic!("parsed:\n{text}"),
            Err(e) => e.to_string(),
        }
    }

    const SPHERE: &str = "[[mesh]]\nsphere = { radius = 1 }\n";

    #[test]
    fn example_scene_parses() {
        let loaded = load_scene_file(&root().join("scenes/example.toml")).expect("example.toml");
        let s = &loaded.scene;
        assert_eq!(loaded.image_size, Some((960, 540)));
        assert!(!loaded.camera_is_auto);
        assert_eq!(s.interpolation, Interpolation::Perspective);
        assert!(s.cull_back_faces);
        assert_eq!(s.ambient, Vec3::splat(0.15));
        assert_eq!(s.lights.len(), 3);
        assert!(s.depth_cue.is_some());
        let shadings: Vec<ShadingModel> = s.instances.iter().map(|i| i.shading).collect();
        assert!(shadings.contains(&ShadingModel::Flat));
        assert!(shadings.contains(&ShadingModel::Gouraud));
        assert!(shadings.contains(&ShadingModel::Phong));
        assert!(s.triangle_count() > 992);
        // Every warning names its file.
        for w in &loaded.warnings {
            assert!(w.contains(".obj") || w.contains(".toml"), "{w}");
        }
    }

    #[test]
    fn minimal_scene_gets_defaults() {
        let loaded = parse(SPHERE).expect("minimal");
        let s = &loaded.scene;
        assert!(loaded.camera_is_auto);
        assert_eq!(loaded.image_size, None);
        assert_eq!(s.ambient, DEFAULT_AMBIENT);
        assert_eq!(s.background, DEFAULT_BACKGROUND);
        assert_eq!(s.lights, default_lights());
        assert!(loaded.warnings.iter().any(|w| w.contains("no [[light]]")));
        assert_eq!(s.instances[0].shading, ShadingModel::Phong);
        assert_eq!(s.materials, vec![Material::default_named("sphere")]);
        assert!(!s.cull_back_faces);
        let no_lights = parse(&format!("light = []\n{SPHERE}")).expect("no lights");
        assert!(no_lights.scene.lights.is_empty());
        assert!(no_lights.warnings.is_empty());
    }

    #[test]
    fn transforms_and_overrides() {
        let text = r#"
[[mesh]]
plane = { size = 2 }
scale = [2, 1, 3]
rotate_degrees = [90, 0, 0]
translate = [1, 2, 3]
material = { diffuse = [1, 0, 0], shininess = 7 }
[[mesh]]
path = "teapot.obj"
scale = 0.5
shading = "flat"
crease_angle = 45
"#;
        let s = parse(text).expect("scene").scene;
        let m = s.instances[0].object_to_world;
        // Scale first, then rotate about X (y → z), then translate.
        let p = m.transform_point3(Vec3::new(1.0, 0.0, 1.0));
        assert!((p - Vec3::new(3.0, -1.0, 3.0)).length() < 1e-5, "{p}");
        let plane_material = &s.materials[s.instances[0].mesh.material as usize];
        assert_eq!(plane_material.diffuse, Vec3::X);
        assert_eq!(
            plane_material.ambient,
            Vec3::X,
            "ambient follows the new diffuse"
        );
        assert_eq!(plane_material.specular, Vec3::splat(0.3));
        assert_eq!(plane_material.shininess, 7.0);
        let teapot = &s.instances[1];
        assert_eq!(teapot.shading, ShadingModel::Flat);
        assert_eq!(teapot.object_to_world, Mat4::from_scale(Vec3::splat(0.5)));
        assert_eq!(teapot.mesh.material, 1);
    }

    #[test]
    fn unknown_key_names_key_and_line() {
        let msg = error(
            "ambient = [0.1, 0.1, 0.1]\n[image]\nwidth = 10\nheight = 10\ncolour = [1, 0, 0]\n",
        );
        assert!(msg.starts_with("scene.toml:5:"), "{msg}");
        assert!(msg.contains("unknown field `colour`"), "{msg}");
        let msg = error(&format!("{SPHERE}radius = 3\n"));
        assert!(
            msg.starts_with("scene.toml:3:") && msg.contains("`radius`"),
            "{msg}"
        );
        let msg = error("[[mesh]]\nsphere = { radius = 1, segs = 3 }\n");
        assert!(
            msg.starts_with("scene.toml:2:") && msg.contains("`segs`"),
            "{msg}"
        );
    }

    #[test]
    fn syntax_and_type_errors_have_lines() {
        let msg = error(&format!(
            "{SPHERE}[camera]\neye = [0, 0 5]\ntarget = [0, 0, 0]\n"
        ));
        assert!(msg.starts_with("scene.toml:4:"), "{msg}");
        let msg = error(&format!("{SPHERE}[[light]]\nkind = \"spot\"\n"));
        assert!(
            msg.starts_with("scene.toml:4:") && msg.contains("spot"),
            "{msg}"
        );
        let msg = error("[[mesh]]\nsphere = {}\nscale = \"big\"\n");
        assert!(
            msg.starts_with("scene.toml:3: `scale`: expected a number or an array"),
            "{msg}"
        );
        let msg = error("[[mesh]]\nsphere = { radius = \"x\" }\n");
        assert!(
            msg.starts_with("scene.toml:2: `radius`: invalid type: string \"x\""),
            "{msg}"
        );
        let msg = error(&format!(
            "{SPHERE}[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0\n"
        ));
        assert!(msg.starts_with("scene.toml:"), "{msg}");
    }

    #[test]
    fn orthographic_camera_keys() {
        let cam = "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nfov_y = 90\n";
        let s = parse(&format!(
            "{cam}projection = \"orthographic\"\northo_height = 3\n{SPHERE}"
        ))
        .expect("parses");
        assert_eq!(s.scene.camera.ortho_height, Some(3.0));
        // Default: what the 90° perspective sees at distance 5, 2 · 5 · tan 45° = 10.
        let s = parse(&format!("{cam}projection = \"orthographic\"\n{SPHERE}")).expect("parses");
        assert!((s.scene.camera.ortho_height.expect("ortho") - 10.0).abs() < 1e-5);
        let msg = error(&format!("{cam}ortho_height = 3\n{SPHERE}"));
        assert!(
            msg.contains("camera.ortho_height needs projection"),
            "{msg}"
        );
        let msg = error(&format!(
            "{cam}projection = \"orthographic\"\northo_height = -1\n{SPHERE}"
        ));
        assert!(
            msg.contains("camera.ortho_height must be finite and > 0"),
            "{msg}"
        );
    }

    #[test]
    fn checker_material_parses_and_checks_its_size() {
        let s = parse(&format!(
            "{SPHERE}[[mesh]]\nplane = {{ size = 4 }}\n\
             material = {{ checker = {{ size = 0.5, colors = [[1, 0, 0], [0, 0, 1]] }} }}\n"
        ))
        .expect("parses");
        let s = s.scene;
        let m = &s.materials[s.instances[1].mesh.material as usize];
        let c = m.maps.checker.expect("checker");
        assert_eq!(c.size, 0.5);
        assert_eq!(c.colors, [Vec3::X, Vec3::Z]);
        assert_eq!((m.ambient, m.diffuse), (Vec3::ONE, Vec3::ONE));
        assert!(s.materials[0].maps.checker.is_none());
        let msg = error(&format!(
            "{SPHERE}[[mesh]]\nplane = {{}}\n\
             material = {{ checker = {{ size = 0, colors = [[1, 0, 0], [0, 0, 1]] }} }}\n"
        ));
        assert!(
            msg.contains("mesh[1].material.checker.size must be > 0"),
            "{msg}"
        );
    }

    #[test]
    fn out_of_range_values_name_the_key() {
        let cam = "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n";
        let cases = [
            (format!("{SPHERE}{cam}near = -1\n"), "scene.toml:6: camera.near must be > 0 (got -1)"),
            (format!("{SPHERE}{cam}near = 2\nfar = 1\n"), "scene.toml:7: camera.far must be > camera.near"),
            (format!("{SPHERE}{cam}fov_y = 180\n"), "scene.toml:6: camera.fov_y must be in (0, 180)"),
            (format!("{SPHERE}{cam}up = [0, 0, 1]\n"), "scene.toml:6: camera.up must not be zero or parallel"),
            (
                format!("{SPHERE}[[light]]\nkind = \"point\"\nposition = [0, 1, 0]\n[[light]]\nkind = \"point\"\nposition = [1, 1, 1]\nattenuation = [0, 0, 0]\n"),
                "scene.toml:9: light[1].attenuation must not be all zero",
            ),
            (format!("{SPHERE}[[light]]\nkind = \"directional\"\n"), "scene.toml:4: light[0].kind \"directional\" needs light.direction"),
            (format!("{SPHERE}[depth_cue]\nfront = 5\nback = 2\n"), "scene.toml:4: depth_cue.front must be < depth_cue.back"),
            (format!("{SPHERE}[depth_cue]\nfront = 1\nback = 2\nscale_back = 1.5\n"), "scene.toml:6: depth_cue.scale_back must be in [0, 1]"),
            (format!("{SPHERE}[image]\nwidth = 0\nheight = 4\n"), "scene.toml:4: image.width must be > 0"),
            (format!("{SPHERE}[image]\nwidth = 4\n"), "image.width is given without image.height"),
            ("[[mesh]]\nsphere = { radius = -1 }\n".to_string(), "scene.toml:2: mesh[0].sphere radius must be > 0"),
            ("[[mesh]]\nplane = {}\nscale = [1, 0, 1]\n".to_string(), "scene.toml:3: mesh[0].scale must be finite and non-zero"),
            ("[[mesh]]\nplane = {}\nsphere = {}\n".to_string(), "scene.toml:1: mesh[0] needs exactly one of path, sphere, plane"),
            ("ambient = [0.1, nan, 0]\n[[mesh]]\nplane = {}\n".to_string(), "scene.toml:1: ambient must be finite and >= 0"),
            ("[image]\nwidth = 4\nheight = 4\n".to_string(), "scene.toml: the scene has no [[mesh]]"),
            (
                format!("{SPHERE}[[mesh]]\nplane = {{}}\nmaterial = {{ specular = [-1, 0, 0] }}\n"),
                "scene.toml:5: mesh[1].material.specular must be finite and >= 0",
            ),
        ];
        for (text, expected) in cases {
            let msg = error(&text);
            assert!(
                msg.starts_with(expected) || msg.contains(expected),
                "got {msg:?}, expected {expected:?}"
            );
        }
    }

    #[test]
    fn missing_obj_is_an_io_error() {
        let err = parse("[[mesh]]\npath = \"no-such.obj\"\n").expect_err("missing");
        assert!(matches!(err, Error::Io { .. }));
        assert!(err.to_string().contains("no-such.obj"));
    }

    #[test]
    fn inline_and_tessellated_meshes() {
        let text = r#"
light = []
[[mesh]]
vertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 1.5, 0]]
faces = [[0, 1, 2, 4, 3]]
[[mesh]]
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
normals = [[0, 0, 3], [0, 0, 1], [0, 0, 1]]
faces = [[0, 1, 2]]
[[mesh]]
tube = { radius = 0.5, length = 3, segments = 8 }
[[mesh]]
grid = { size = [4, 1], cells = [4, 1], profile = [0, 0.5, 0, 0.5, 0] }
crease_angle = 30
[[mesh]]
plane = { size = 2, subdivisions = 3 }
"#;
        let s = parse(text).expect("scene").scene;
        let counts: Vec<usize> = s.instances.iter().map(|i| i.mesh.triangles.len()).collect();
        assert_eq!(counts, [3, 1, 16, 8, 18]);
        // A pentagon as a fan from its first vertex, with computed normals facing +Z.
        assert_eq!(s.instances[0].mesh.triangles[2], [0, 4, 3]);
        assert!(s.instances[0]
            .mesh
            .normals_object
            .iter()
            .all(|n| (*n - Vec3::Z).length() < 1e-6));
        assert_eq!(s.instances[1].mesh.normals_object[0], Vec3::Z);
        // The creased corrugation: every vertex normal is one of its two facet normals.
        let grid = &s.instances[3].mesh;
        let facet = Vec3::new(-0.5, 1.0, 0.0).normalize();
        for n in &grid.normals_object {
            assert!(
                (n.x.abs() - facet.x.abs()).abs() < 1e-5 && (n.y - facet.y).abs() < 1e-5,
                "{n}"
            );
        }
        assert_eq!(s.materials[2].name, "tube");
    }

    #[test]
    fn inline_mesh_errors_name_the_key() {
        let cases = [
            (
                "[[mesh]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nfaces = [[0, 1, 2], [0, 2, 3]]\n",
                "scene.toml:3: mesh[0].faces[1] vertex index 3 is out of range",
            ),
            (
                "[[mesh]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nfaces = [[0, 1]]\n",
                "scene.toml:3: mesh[0].faces[0] needs at least 3 vertex indices",
            ),
            (
                "[[mesh]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nnormals = [[0, 0, 1]]\nfaces = [[0, 1, 2]]\n",
                "scene.toml:3: mesh[0].normals has 1 entries for 3 vertices",
            ),
            (
                "[[mesh]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n",
                "scene.toml:1: mesh[0].faces is missing",
            ),
            (
                "[[mesh]]\nfaces = [[0, 1, 2]]\nsphere = {}\n",
                "scene.toml:1: mesh[0] needs exactly one of",
            ),
            (
                "[[mesh]]\ntube = { segments = 2 }\n",
                "scene.toml:2: mesh[0].tube segments must be >= 3",
            ),
            (
                "[[mesh]]\ntube = { length = -1 }\n",
                "mesh[0].tube.length must be > 0",
            ),
            (
                "[[mesh]]\ngrid = { cells = [2, 1], profile = [0, 1] }\n",
                "scene.toml:2: mesh[0].grid profile has 2 heights; cells = [2, _] needs 3",
            ),
            (
                "[[mesh]]\ngrid = { cells = [0, 1] }\n",
                "mesh[0].grid cells must be >= 1",
            ),
            (
                "[[mesh]]\nplane = { subdivisions = 0 }\n",
                "mesh[0].plane subdivisions must be >= 1",
            ),
            (
                "[[mesh]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nfaces = [[0, 1, -2]]\n",
                "scene.toml:3:",
            ),
        ];
        for (text, expected) in cases {
            let msg = error(text);
            assert!(
                msg.starts_with(expected) || msg.contains(expected),
                "got {msg:?}, expected {expected:?}"
            );
        }
    }

    #[test]
    fn explicit_camera_brackets_the_scene() {
        let text = format!("{SPHERE}[camera]\neye = [0, 0, 10]\ntarget = [0, 0, 0]\n");
        let c = parse(&text).expect("scene").scene.camera;
        assert_eq!(c.fov_y_degrees, AUTO_FOV_Y_DEGREES);
        assert_eq!(c.up_world, Vec3::Y);
        assert!(c.near > 0.0 && c.near < 9.0, "{}", c.near);
        assert!(c.far > 11.0, "{}", c.far);
    }
}
