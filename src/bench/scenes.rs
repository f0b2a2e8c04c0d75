//! The scene of each benchmark case: the geometry of its [`SceneSpec`], lit by the
//! benchmark's light rig and with the case's model terms switched on or off.
//!
//! - Meshes come from `NAME.obj` in the meshes folder ([`load_mesh_scene`]), framed by
//!   [`auto_camera`] for the case's aspect ratio.
//! - Analytic shapes (unit sphere; torus R = 1, r = 0.35) are framed by
//!   [`AnalyticScene::framed`] and tessellated by [`crate::analytic::tessellate`]; the
//!   same [`AnalyticScene`] is the ray-cast truth.
//! - The light rig: `n` point lights on a ring around the viewing direction, in front of
//!   the scene at 2.5 bounding radii from its centre, in cycling tints, with intensities
//!   summing to 1.6; attenuation `(0.6, 0.4/D, 0.2/D²)` (D that distance) when on,
//!   `(1, 0, 0)` when off.
//! - Specular off sets every material's `k_s O_s` to 0 (on keeps the materials as they
//!   are: meshes without `Ks` have none either). Depth cue on spans the scene's depth
//!   (front plane at its near side, back plane at its far side, `s_b = 0.3`, towards the
//!   background colour).

use super::plan::{shading_name, Case, SceneSpec, Shape, Terms};
use crate::analytic::{AnalyticScene, AnalyticSurface};
use crate::error::{Error, Result};
use crate::frame::RenderOptions;
use crate::raster::{reuses_row_triangles, SceneData, SceneFeatures};
use crate::scene::{
    auto_camera, load_mesh_scene, load_scene_file, world_bounds, Camera, DepthCue, Light,
    LightKind, Material, Scene, ShadingModel,
};
use glam::Vec3;
use std::path::{Path, PathBuf};

/// The case that benches the scene file at `path` exactly: its size (or the default size),
/// its lights, its terms; labelled with its first mesh's shading model.
pub fn scene_file_case(path: &Path) -> Result<Case> {
    let loaded = load_scene_file(path)?;
    let scene = &loaded.scene;
    let (width, height) = loaded
        .image_size
        .unwrap_or(crate::scene::DEFAULT_IMAGE_SIZE);
    let shading = scene
        .instances
        .first()
        .map(|i| i.shading)
        .unwrap_or(ShadingModel::Phong);
    Ok(Case {
        scene: SceneSpec::File {
            path: path.to_path_buf(),
        },
        shading,
        width,
        height,
        lights: u32::try_from(scene.lights.len()).unwrap_or(u32::MAX),
        terms: Terms {
            specular: scene.materials.iter().any(|m| m.specular != Vec3::ZERO),
            attenuation: scene.lights.iter().any(|l| l.is_attenuated()),
            depth_cue: scene.depth_cue.is_some(),
        },
    })
}

/// The compute kernels' specialization key of `scene` at `width × height`, from the same
/// [`SceneFeatures`] the compute backend specialises on (the timed frames keep neither
/// linear colour nor coverage counts), and whether shade reads a pixel's triangle once for a
/// run of rows (`reuse`, from the image's pixels per triangle): e.g. `models=phong lights=1
/// att=0 spec=1 cue=0 affine=0 cull=0 reuse=0`.
pub fn scene_spec_key(scene: &Scene, width: u32, height: u32) -> Result<String> {
    let data = SceneData::new(scene, &RenderOptions::new(width, height))?;
    let triangles = (data.indices.len() / 3) as u64;
    let reuse = reuses_row_triangles(u64::from(width) * u64::from(height), triangles);
    Ok(format!(
        "{} reuse={}",
        spec_key(&data.features),
        u8::from(reuse)
    ))
}

/// The compact string of [`scene_spec_key`] for `features`.
pub fn spec_key(f: &SceneFeatures) -> String {
    let models: Vec<&str> = [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ]
    .into_iter()
    .filter(|m| f.shading_mask & (1 << m.index()) != 0)
    .map(shading_name)
    .collect();
    format!(
        "models={} lights={} att={} spec={} cue={} affine={} cull={}",
        if models.is_empty() {
            String::from("none")
        } else {
            models.join("+")
        },
        f.num_lights,
        u8::from(f.attenuation),
        u8::from(f.specular),
        u8::from(f.depth_cue),
        u8::from(f.affine),
        u8::from(f.cull_back)
    )
}

/// The scenes of one case.
pub struct CaseScene {
    /// What the mesh backends render.
    pub scene: Scene,
    /// The closed-form truth, for analytic cases.
    pub truth: Option<AnalyticScene>,
}

/// Builds case scenes, keeping the last loaded mesh and tessellation for the next case.
pub struct SceneBuilder {
    meshes_dir: PathBuf,
    mesh_cache: Option<(String, Scene)>,
    tess_cache: Option<((Shape, u64), crate::scene::Mesh)>,
    /// Loader warnings, once per mesh.
    pub warnings: Vec<String>,
}

const TINTS: [[f32; 3]; 4] = [
    [1.0, 1.0, 1.0],
    [1.0, 0.8, 0.6],
    [0.6, 0.75, 1.0],
    [0.8, 1.0, 0.7],
];

fn surface(shape: Shape) -> AnalyticSurface {
    match shape {
        Shape::Sphere => AnalyticSurface::Sphere {
            centre: Vec3::ZERO,
            radius: 1.0,
        },
        Shape::Torus => AnalyticSurface::Torus {
            centre: Vec3::ZERO,
            major: 1.0,
            minor: 0.35,
        },
    }
}

/// The benchmark's light rig (see the module docs).
pub fn light_rig(
    camera: &Camera,
    centre: Vec3,
    radius: f32,
    count: u32,
    attenuation: bool,
) -> Vec<Light> {
    let forward = (camera.target_world - camera.eye_world).normalize_or_zero();
    let right = forward.cross(camera.up_world).normalize_or_zero();
    let up = right.cross(forward);
    let distance = 2.5 * radius;
    let each = 1.6 / count.max(1) as f32;
    (0..count)
        .map(|i| {
            let angle = std::f32::consts::TAU * i as f32 / count as f32 + 2.4;
            let dir = (-forward + 0.9 * (angle.cos() * right + angle.sin() * up)).normalize();
            Light {
                kind: LightKind::Point {
                    position_world: centre + distance * dir,
                },
                intensity: each * Vec3::from_array(TINTS[i as usize % TINTS.len()]),
                attenuation: if attenuation {
                    [0.6, 0.4 / distance, 0.2 / (distance * distance)]
                } else {
                    [1.0, 0.0, 0.0]
                },
            }
        })
        .collect()
}

/// Depth cue over the scene's depth range, towards `colour`.
pub fn depth_cue(camera: &Camera, centre: Vec3, radius: f32, colour: Vec3) -> DepthCue {
    let forward = (camera.target_world - camera.eye_world).normalize_or_zero();
    let d = (centre - camera.eye_world).dot(forward);
    DepthCue {
        front: (d - radius).max(0.0),
        back: (d + radius).max(1e-3) + 1e-3,
        scale_front: 1.0,
        scale_back: 0.3,
        color: colour,
    }
}

fn analytic_material(specular: bool) -> Material {
    Material {
        name: "bench".into(),
        ambient: Vec3::new(0.75, 0.55, 0.4),
        diffuse: Vec3::new(0.75, 0.55, 0.4),
        specular: if specular {
            Vec3::splat(0.6)
        } else {
            Vec3::ZERO
        },
        shininess: 40.0,
        maps: Default::default(),
    }
}

impl SceneBuilder {
    pub fn new(meshes_dir: &Path) -> Self {
        SceneBuilder {
            meshes_dir: meshes_dir.to_path_buf(),
            mesh_cache: None,
            tess_cache: None,
            warnings: Vec::new(),
        }
    }

    /// The OBJ file of mesh `name`.
    pub fn mesh_path(&self, name: &str) -> PathBuf {
        self.meshes_dir.join(format!("{name}.obj"))
    }

    fn mesh_scene(&mut self, name: &str) -> Result<Scene> {
        if let Some((cached, scene)) = &self.mesh_cache {
            if cached == name {
                return Ok(scene.clone());
            }
        }
        let path = self.mesh_path(name);
        let (scene, warnings) = load_mesh_scene(&path, ShadingModel::Phong, None, 1.0)?;
        self.warnings
            .extend(warnings.into_iter().map(|w| format!("{name}: {w}")));
        self.mesh_cache = Some((name.to_string(), scene.clone()));
        Ok(scene)
    }

    fn tessellation(&mut self, shape: Shape, triangles: u64) -> crate::scene::Mesh {
        if let Some((key, mesh)) = &self.tess_cache {
            if *key == (shape, triangles) {
                return mesh.clone();
            }
        }
        let mesh = crate::analytic::tessellate(&surface(shape), triangles as usize);
        self.tess_cache = Some(((shape, triangles), mesh.clone()));
        mesh
    }

    /// The scene (and truth) of `case`.
    pub fn build(&mut self, case: &Case) -> Result<CaseScene> {
        let aspect = case.width as f32 / case.height as f32;
        match &case.scene {
            SceneSpec::Mesh { name } => {
                let mut scene = self.mesh_scene(name)?;
                let (lo, hi) = world_bounds(&scene.instances)
                    .ok_or_else(|| Error::invalid(format!("mesh '{name}' has no vertices")))?;
                let centre = 0.5 * (lo + hi);
                let radius = (0.5 * (hi - lo).length()).max(1e-6);
                scene.camera = auto_camera(lo, hi, aspect);
                scene.lights = light_rig(
                    &scene.camera,
                    centre,
                    radius,
                    case.lights,
                    case.terms.attenuation,
                );
                if !case.terms.specular {
                    for m in &mut scene.materials {
                        m.specular = Vec3::ZERO;
                    }
                }
                scene.depth_cue = case
                    .terms
                    .depth_cue
                    .then(|| depth_cue(&scene.camera, centre, radius, scene.background));
                for instance in &mut scene.instances {
                    instance.shading = case.shading;
                }
                Ok(CaseScene { scene, truth: None })
            }
            SceneSpec::File { path } => {
                let loaded = load_scene_file(path)?;
                self.warnings.extend(loaded.warnings);
                Ok(CaseScene {
                    scene: loaded.scene,
                    truth: None,
                })
            }
            SceneSpec::Analytic { shape, triangles } => {
                let surface = surface(*shape);
                let mut truth =
                    AnalyticScene::framed(surface, analytic_material(case.terms.specular));
                let centre = surface.centre();
                let radius = surface.bounding_radius() as f32;
                truth.lights = light_rig(
                    &truth.camera,
                    centre,
                    radius,
                    case.lights,
                    case.terms.attenuation,
                );
                truth.depth_cue = case
                    .terms
                    .depth_cue
                    .then(|| depth_cue(&truth.camera, centre, radius, truth.background));
                let mut scene = truth.lighting_scene();
                scene.instances.push(crate::scene::MeshInstance {
                    mesh: self.tessellation(*shape, *triangles),
                    object_to_world: glam::Mat4::IDENTITY,
                    shading: case.shading,
                });
                Ok(CaseScene {
                    scene,
                    truth: Some(truth),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_keys_name_every_feature() {
        let f = SceneFeatures {
            shading_mask: (1 << ShadingModel::Flat.index()) | (1 << ShadingModel::Phong.index()),
            num_lights: 3,
            attenuation: true,
            specular: false,
            depth_cue: true,
            affine: false,
            cull_back: true,
            ..SceneFeatures::default()
        };
        assert_eq!(
            spec_key(&f),
            "models=flat+phong lights=3 att=1 spec=0 cue=1 affine=0 cull=1"
        );
        assert_eq!(
            spec_key(&SceneFeatures::default()),
            "models=none lights=0 att=0 spec=0 cue=0 affine=0 cull=0"
        );
    }

    #[test]
    fn spec_key_of_a_bench_case_follows_its_terms() {
        let case = Case {
            scene: SceneSpec::Analytic {
                shape: Shape::Sphere,
                triangles: 200,
            },
            shading: ShadingModel::Gouraud,
            width: 32,
            height: 24,
            lights: 2,
            terms: Terms {
                specular: false,
                attenuation: true,
                depth_cue: false,
            },
        };
        let mut builder = SceneBuilder::new(Path::new("/nonexistent"));
        let built = builder.build(&case).expect("analytic scenes need no files");
        let key = scene_spec_key(&built.scene, 32, 24).expect("key");
        // The UV sphere is closed (its seam column repeats the first one's positions), so
        // its hidden back faces are culled.
        assert_eq!(
            key,
            "models=gouraud lights=2 att=1 spec=0 cue=0 affine=0 cull=1 reuse=0"
        );
        // The same ~200 triangles on 1280×720 pixels: over 64 pixels a triangle.
        let key = scene_spec_key(&built.scene, 1280, 720).expect("key");
        assert!(key.ends_with(" reuse=1"), "{key}");
    }
}
