//! The panels: each renders its scene file(s), composes its image and measures its
//! numbers on the rendered frames, with the closed form where there is one.

use super::closed_form::{colour, illumination};
use super::measure::{
    argmax, components, covered, instance_triangles, max_over, min_over, pixel_of, pixel_ray,
    pixels_of, pixels_where, project, ray_sphere, rgb, triangle_at,
};
use super::sheet::{labelled, labelled_frame, profile_plot, side_by_side, stacked, zoomed, Series};
use super::studio::{Shot, Studio};
use super::{Number, Panel, PendingPanel};
use crate::error::Result;
use crate::frame::NO_TRIANGLE;
use crate::scene::{LightKind, Material, Scene, ShadingModel};
use glam::{DMat3, DVec2, DVec3, Vec3};
use std::collections::BTreeSet;

mod geometry;
mod interpolation;
mod lighting;
mod shading;

pub use geometry::naive_normals;
pub use interpolation::{turn, turned_back_difference};

/// How a panel is made.
pub struct PanelSpec {
    /// `NN-name`.
    pub id: &'static str,
    pub title: &'static str,
    pub build: fn(&mut Studio) -> Result<Panel>,
    /// The renderer feature the panel waits for; `None` when it can be drawn.
    pub needs: Option<&'static str>,
}

/// Every panel of the gallery, in order.
pub static PANELS: &[PanelSpec] = &[
    PanelSpec {
        id: "01-ambient",
        title: "Ambient light only",
        build: lighting::ambient,
        needs: None,
    },
    PanelSpec {
        id: "02-lambert",
        title: "Lambert diffuse reflection",
        build: lighting::lambert,
        needs: None,
    },
    PanelSpec {
        id: "03-three-lights",
        title: "Three coloured lights",
        build: lighting::three_lights,
        needs: None,
    },
    PanelSpec {
        id: "04-bright-light",
        title: "A light brighter than 1",
        build: lighting::bright_light,
        needs: None,
    },
    PanelSpec {
        id: "05-attenuation",
        title: "Distance attenuation",
        build: lighting::attenuation,
        needs: None,
    },
    PanelSpec {
        id: "06-depth-cue",
        title: "Atmospheric depth cue",
        build: lighting::depth_cue,
        needs: None,
    },
    PanelSpec {
        id: "07-specular-exponent",
        title: "Specular exponent n = 1 … 300",
        build: lighting::specular_exponent,
        needs: None,
    },
    PanelSpec {
        id: "08-plastic-metal",
        title: "Plastic and metal highlights",
        build: lighting::plastic_metal,
        needs: None,
    },
    PanelSpec {
        id: "09-several-lights",
        title: "Several lights",
        build: lighting::several_lights,
        needs: None,
    },
    PanelSpec {
        id: "10-close-up",
        title: "Flat, Gouraud, Phong",
        build: shading::close_up,
        needs: None,
    },
    PanelSpec {
        id: "11-vertex-highlight",
        title: "Specular averaged over the polygons",
        build: shading::vertex_highlight,
        needs: None,
    },
    PanelSpec {
        id: "12-mach-bands",
        title: "Mach bands",
        build: shading::mach_bands,
        needs: None,
    },
    PanelSpec {
        id: "13-missed-highlight",
        title: "A missed highlight",
        build: shading::missed_highlight,
        needs: None,
    },
    PanelSpec {
        id: "14-silhouette",
        title: "Polygonal silhouette",
        build: geometry::silhouette,
        needs: None,
    },
    PanelSpec {
        id: "15-t-junction",
        title: "T-junction: colour jump and crack",
        build: geometry::t_junction,
        needs: None,
    },
    PanelSpec {
        id: "16-corrugated",
        title: "Unrepresentative vertex normals",
        build: geometry::corrugated,
        needs: None,
    },
    PanelSpec {
        id: "17-ellipsoid",
        title: "Normals under a non-uniform scale",
        build: geometry::ellipsoid,
        needs: None,
    },
    PanelSpec {
        id: "18-perspective",
        title: "Perspective distortion",
        build: interpolation::perspective,
        needs: None,
    },
    PanelSpec {
        id: "19-orientation",
        title: "Orientation dependence",
        build: interpolation::orientation,
        needs: None,
    },
];

/// The panels that wait for a renderer feature, with their scene files.
pub fn pending_panels() -> Vec<PendingPanel> {
    PANELS
        .iter()
        .filter_map(|p| {
            p.needs.map(|needs| PendingPanel {
                id: p.id.to_string(),
                title: p.title.to_string(),
                waits_for: needs.to_string(),
                scenes: super::scenes::SCENES
                    .iter()
                    .map(|(path, _)| path.to_string())
                    .filter(|path| path.starts_with(&format!("scenes/gallery/{}", p.id)))
                    .collect(),
            })
        })
        .collect()
}

/// Renders every panel whose id is in `only` (all when `None`), in order.
pub fn render_panels(studio: &mut Studio, only: Option<&[String]>) -> Result<Vec<Panel>> {
    PANELS
        .iter()
        .filter(|p| p.needs.is_none() && only.is_none_or(|ids| ids.iter().any(|i| i == p.id)))
        .map(|p| (p.build)(studio))
        .collect()
}

fn path(name: &str) -> String {
    format!("scenes/gallery/{name}.toml")
}

fn material(scene: &Scene, instance: usize) -> &Material {
    &scene.materials[scene.instances[instance].mesh.material as usize]
}

fn size(studio: &Studio) -> (u32, u32) {
    (studio.width, studio.height)
}

fn panel(
    spec_id: &str,
    shows: impl Into<String>,
    scenes: Vec<String>,
    numbers: Vec<Number>,
    image: image::RgbaImage,
) -> Panel {
    let spec = PANELS.iter().find(|p| p.id == spec_id);
    Panel {
        id: spec_id.to_string(),
        title: spec.map_or("", |s| s.title).to_string(),
        shows: shows.into(),
        scenes,
        numbers,
        image,
    }
}

fn with_shading(model: ShadingModel) -> impl Fn(&mut Scene) {
    move |scene: &mut Scene| {
        for i in &mut scene.instances {
            i.shading = model;
        }
    }
}

fn without_specular(scene: &mut Scene) {
    for m in &mut scene.materials {
        m.specular = Vec3::ZERO;
    }
}

/// Where the ray through pixel `(x, y)` meets the plane through `point` with `normal`.
fn on_plane(
    scene: &Scene,
    size: (u32, u32),
    (x, y): (u32, u32),
    point: DVec3,
    normal: DVec3,
) -> DVec3 {
    let eye = scene.camera.eye_world.as_dvec3();
    let dir = pixel_ray(&scene.camera, size, x, y);
    let t = (point - eye).dot(normal) / dir.dot(normal);
    eye + dir * t
}

/// Where the ray through pixel `(x, y)` meets the exact sphere of instance `k` (a
/// `sphere` shape, placed by a uniform scale and a translation), with its normal.
fn on_sphere(
    shot: &Shot,
    size: (u32, u32),
    k: usize,
    (x, y): (u32, u32),
) -> Option<(DVec3, DVec3)> {
    let inst = &shot.scene.instances[k];
    let scale = inst.object_to_world.transform_vector3(Vec3::X).length() as f64;
    let radius = scale
        * inst
            .mesh
            .positions_object
            .iter()
            .map(|p| p.length())
            .fold(0.0f32, f32::max) as f64;
    let centre = shot.scene.instances[k]
        .object_to_world
        .w_axis
        .truncate()
        .as_dvec3();
    let eye = shot.scene.camera.eye_world.as_dvec3();
    ray_sphere(
        eye,
        pixel_ray(&shot.scene.camera, size, x, y),
        centre,
        radius,
    )
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        sum / n as f64
    }
}

/// True when `p` (in the triangle's plane) lies inside the triangle `c` or on its edge.
fn inside_triangle(p: DVec3, c: &[DVec3; 3]) -> bool {
    let n = (c[1] - c[0]).cross(c[2] - c[0]);
    (0..3).all(|k| (c[(k + 1) % 3] - c[k]).cross(p - c[k]).dot(n) >= -1e-12)
}

/// The Gouraud colour at world point `p` of triangle `t` of instance 0 (vertex colours
/// from the closed form, interpolated with the world barycentric weights, then clamped).
fn gouraud_at(s: &Scene, t: [u32; 3], p: DVec3) -> DVec3 {
    let inst = &s.instances[0];
    let m = material(s, 0);
    let to_world = inst.object_to_world.as_dmat4();
    let normal_matrix = DMat3::from_mat4(to_world).inverse().transpose();
    let corner = |i: u32| {
        let q = to_world.transform_point3(inst.mesh.positions_object[i as usize].as_dvec3());
        let n = (normal_matrix * inst.mesh.normals_object[i as usize].as_dvec3()).normalize();
        (q, illumination(s, m, q, n))
    };
    let [(a, ca), (b, cb), (c, cc)] = t.map(corner);
    let area = |u: DVec3, v: DVec3, w: DVec3| (v - u).cross(w - u).length();
    let total = area(a, b, c);
    let (wa, wb) = (area(p, b, c) / total, area(a, p, c) / total);
    (ca * wa + cb * wb + cc * (1.0 - wa - wb)).clamp(DVec3::ZERO, DVec3::ONE)
}
