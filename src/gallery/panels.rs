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
        build: ambient,
        needs: None,
    },
    PanelSpec {
        id: "02-lambert",
        title: "Lambert diffuse reflection",
        build: lambert,
        needs: None,
    },
    PanelSpec {
        id: "03-three-lights",
        title: "Three coloured lights",
        build: three_lights,
        needs: None,
    },
    PanelSpec {
        id: "04-bright-light",
        title: "A light brighter than 1",
        build: bright_light,
        needs: None,
    },
    PanelSpec {
        id: "05-attenuation",
        title: "Distance attenuation",
        build: attenuation,
        needs: None,
    },
    PanelSpec {
        id: "06-depth-cue",
        title: "Atmospheric depth cue",
        build: depth_cue,
        needs: None,
    },
    PanelSpec {
        id: "07-specular-exponent",
        title: "Specular exponent n = 1 … 300",
        build: specular_exponent,
        needs: None,
    },
    PanelSpec {
        id: "08-plastic-metal",
        title: "Plastic and metal highlights",
        build: plastic_metal,
        needs: None,
    },
    PanelSpec {
        id: "09-several-lights",
        title: "Several lights",
        build: several_lights,
        needs: None,
    },
    PanelSpec {
        id: "10-close-up",
        title: "Flat, Gouraud, Phong",
        build: close_up,
        needs: None,
    },
    PanelSpec {
        id: "11-vertex-highlight",
        title: "Specular averaged over the polygons",
        build: vertex_highlight,
        needs: None,
    },
    PanelSpec {
        id: "12-mach-bands",
        title: "Mach bands",
        build: mach_bands,
        needs: None,
    },
    PanelSpec {
        id: "13-missed-highlight",
        title: "A missed highlight",
        build: missed_highlight,
        needs: None,
    },
    PanelSpec {
        id: "14-silhouette",
        title: "Polygonal silhouette",
        build: silhouette,
        needs: None,
    },
    PanelSpec {
        id: "15-t-junction",
        title: "T-junction: colour jump and crack",
        build: t_junction,
        needs: None,
    },
    PanelSpec {
        id: "16-corrugated",
        title: "Unrepresentative vertex normals",
        build: corrugated,
        needs: None,
    },
    PanelSpec {
        id: "17-ellipsoid",
        title: "Normals under a non-uniform scale",
        build: ellipsoid,
        needs: None,
    },
    PanelSpec {
        id: "18-perspective",
        title: "Perspective distortion",
        build: perspective,
        needs: Some("the procedural checker material (issue 10, item 3)"),
    },
    PanelSpec {
        id: "19-orientation",
        title: "Orientation dependence",
        build: orientation,
        needs: Some("the scanline polygon mode (issue 10, item 1)"),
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

/// Where the ray through pixel `(x, y)` meets the sphere of instance `k` (a `sphere`
/// shape of `radius` placed by a translation only), with the exact normal.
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

fn ambient(st: &mut Studio) -> Result<Panel> {
    let file = path("01-ambient");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let ids = instance_triangles(&shot.scene);
    let f = &shot.frame;
    let mut numbers = Vec::new();
    for (k, name, ch) in [(0, "left sphere, red", 0), (1, "right sphere, blue", 2)] {
        let px = pixels_of(f, &ids[k]);
        let expected = (shot.scene.ambient[ch] * material(&shot.scene, k).ambient[ch]) as f64;
        let measured = mean(px.iter().map(|&(x, y)| rgb(f, x, y)[ch]));
        numbers.push(Number::closed(
            name,
            measured,
            expected,
            1e-4,
            "I_a k_a O_d",
        ));
    }
    let colours: BTreeSet<[u8; 3]> = pixels_where(f, |x, y| covered(f, x, y))
        .iter()
        .map(|&(x, y)| f.rgb8(x, y))
        .collect();
    numbers.push(Number::closed(
        "colours on the spheres",
        colours.len() as f64,
        2.0,
        0.0,
        "one per object",
    ));
    Ok(panel(
        "01-ambient",
        "No light sources: each sphere is one flat colour I_a k_a O_d, with no sign of its shape.",
        vec![file],
        numbers,
        labelled_frame(f, "ambient only"),
    ))
}

fn lambert(st: &mut Studio) -> Result<Panel> {
    let file = path("02-lambert");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let f = &shot.frame;
    let px = pixels_where(f, |x, y| covered(f, x, y));
    let m = material(&shot.scene, 0);
    let ambient = (shot.scene.ambient.x * m.ambient.x) as f64;
    let peak = ambient + (shot.scene.lights[0].intensity.x * m.diffuse.x) as f64;
    let red = |x: u32, y: u32| rgb(f, x, y).x;
    let unlit = px
        .iter()
        .filter(|&&(x, y)| red(x, y) <= ambient + 1e-5)
        .count() as f64
        / px.len().max(1) as f64;
    let numbers = vec![
        Number::closed(
            "darkest red (the unlit half)",
            min_over(&px, red),
            ambient,
            1e-4,
            "I_a k_a O_d",
        ),
        Number::closed(
            "brightest red",
            max_over(&px, red),
            peak,
            0.006,
            "I_a k_a O_d + I_p k_d O_d (N·L = 1)",
        ),
        Number::versus_reference("unlit share of the disc", unlit, 0.01),
    ];
    Ok(panel("02-lambert", "One directional light: brightness follows N·L, and the half facing away keeps exactly the ambient value.", vec![file], numbers, labelled_frame(f, "Lambert")))
}

fn three_lights(st: &mut Studio) -> Result<Panel> {
    let file = path("03-three-lights");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s, sz) = (
        &shot.frame,
        &shot.scene,
        (shot.frame.width, shot.frame.height),
    );
    let m = material(s, 0);
    let at = |p: (u32, u32)| -> (DVec3, DVec3) {
        let q = on_plane(s, sz, p, DVec3::ZERO, DVec3::Z);
        (rgb(f, p.0, p.1), colour(s, m, q, DVec3::Z))
    };
    let centre = (sz.0 / 2, sz.1 / 2);
    let (c_measured, c_expected) = at(centre);
    let mut numbers = Vec::new();
    for (ch, name) in [
        (0, "centre, red"),
        (1, "centre, green"),
        (2, "centre, blue"),
    ] {
        numbers.push(Number::closed(
            name,
            c_measured[ch],
            c_expected[ch],
            0.004,
            "Σ I_p k_d (N·L) at the wall point",
        ));
    }
    if let Some(p) = pixel_of(&s.camera, sz, DVec3::new(0.0, 0.9, 0.0)) {
        let (measured, expected) = at(p);
        numbers.push(Number::closed(
            "under the red light, red",
            measured.x,
            expected.x,
            0.004,
            "I_a k_a + k_d (N·L = 1)",
        ));
        numbers.push(Number::closed(
            "under the red light, green",
            measured.y,
            expected.y,
            0.004,
            "the green light at 1.85",
        ));
    }
    Ok(panel("03-three-lights", "A red, a green and a blue point light on a white wall: the terms add, red + green = yellow, all three = white.", vec![file], numbers, labelled_frame(f, "R + G + B")))
}

fn bright_light(st: &mut Studio) -> Result<Panel> {
    let file = path("04-bright-light");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s) = (&shot.frame, &shot.scene);
    let ids = instance_triangles(s);
    let red = |x: u32, y: u32| rgb(f, x, y).x;
    let i_p = s.lights[0].intensity.x as f64;
    let mut numbers = Vec::new();
    for (k, triangles) in ids.iter().enumerate() {
        let px = pixels_of(f, triangles);
        let m = material(s, k);
        let k_d = m.diffuse.x as f64;
        let peak = ((s.ambient.x * m.ambient.x) as f64 + i_p * k_d).min(1.0);
        let k_d = m.diffuse.x;
        numbers.push(Number::closed(
            format!("peak, k_d = {k_d}"),
            max_over(&px, red),
            peak,
            0.006,
            "min(1, I_a k_a + I_p k_d)",
        ));
        if k > 0 {
            let saturated = px.iter().filter(|&&(x, y)| red(x, y) >= 1.0).count() as f64
                / px.len().max(1) as f64;
            numbers.push(Number::versus_reference(
                format!("saturated share, k_d = {k_d}"),
                saturated,
                0.01,
            ));
        }
    }
    Ok(panel("04-bright-light", "I_p = 3 from the camera's direction on k_d = 0.2, 0.45, 0.8: only the final sum is clamped, so the dark sphere reaches 3 k_d and the others saturate over a growing cap.", vec![file], numbers, labelled_frame(f, "I_p = 3")))
}

fn attenuation(st: &mut Studio) -> Result<Panel> {
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut files = Vec::new();
    for name in ["none", "inverse-square", "mixed"] {
        let file = path(&format!("05-attenuation-{name}"));
        let shot = st.shoot_file(&file, |_| {})?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let red = |x: u32, y: u32| rgb(f, x, y).x;
        let [c1, c2, c3] = s.lights[0].attenuation;
        let label = format!("c = ({c1}, {c2}, {c3})");
        if let Some(((x, y), peak)) = argmax(&px, red) {
            let q = on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Z);
            numbers.push(Number::closed(
                format!("peak, {label}"),
                peak,
                colour(s, m, q, DVec3::Z).x,
                0.003,
                "I_a k_a + k_d min(1, 1/(c1 + c2 d + c3 d²))",
            ));
        }
        if name == "inverse-square" {
            // Where d = 2 from the light: f_att = 1/4, N·L = 1/4.
            let foot = DVec3::new((4.0f64 - 0.25).sqrt(), 0.0, 0.0);
            if let Some(p) = pixel_of(&s.camera, sz, foot) {
                let q = on_plane(s, sz, p, DVec3::ZERO, DVec3::Z);
                numbers.push(Number::closed(
                    format!("at d = 2, {label}"),
                    red(p.0, p.1),
                    colour(s, m, q, DVec3::Z).x,
                    0.003,
                    "I_a k_a + k_d (N·L) / d²",
                ));
            }
        }
        images.push(labelled_frame(f, &label));
        files.push(file);
    }
    Ok(panel("05-attenuation", "A point light 0.5 in front of a wall, f_att = min(1, 1/(c1 + c2 d + c3 d²)): none; 1/d², where min(1, ·) cuts a flat plateau out to d = 1; 1/(1 + 2d²).", files, numbers, side_by_side(&images)))
}

fn depth_cue(st: &mut Studio) -> Result<Panel> {
    let file = path("06-depth-cue");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s, sz) = (
        &shot.frame,
        &shot.scene,
        (shot.frame.width, shot.frame.height),
    );
    let mut numbers = Vec::new();
    for k in 0..s.instances.len() {
        let centre = s.instances[k].object_to_world.w_axis.truncate().as_dvec3();
        let Some(p) = pixel_of(&s.camera, sz, centre) else {
            continue;
        };
        let Some((q, n)) = on_sphere(&shot, sz, k, p) else {
            continue;
        };
        let depth =
            (centre - s.camera.eye_world.as_dvec3()).dot(s.camera.forward_world().as_dvec3());
        numbers.push(Number::closed(
            format!("sphere at depth {depth:.0}, red"),
            rgb(f, p.0, p.1).x,
            colour(s, material(s, k), q, n).x,
            0.006,
            "s_o I + (1 − s_o) I_dc, s_o linear from d_f to d_b",
        ));
    }
    Ok(panel("06-depth-cue", "Depth cue: I' = s_o I + (1 − s_o) I_dc with s_o falling from 1 at d_f = 6 to 0.1 at d_b = 22 — the spheres fade into the haze.", vec![file], numbers, labelled_frame(f, "depth cue")))
}

fn specular_exponent(st: &mut Studio) -> Result<Panel> {
    let file = path("07-specular-exponent");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s, sz) = (
        &shot.frame,
        &shot.scene,
        (shot.frame.width, shot.frame.height),
    );
    let ids = instance_triangles(s);
    let green = |x: u32, y: u32| rgb(f, x, y).y;
    let mut numbers = Vec::new();
    let mut areas = Vec::new();
    for (k, triangles) in ids.iter().enumerate() {
        let m = material(s, k);
        let px = pixels_of(f, triangles);
        let half = 0.5 * (m.specular.y * s.lights[0].intensity.y) as f64;
        let area = px.iter().filter(|&&(x, y)| green(x, y) > half).count() as f64;
        areas.push(area);
        numbers.push(Number::versus_reference(
            format!("highlight pixels, n = {}", m.shininess),
            area,
            (0.03 * area).max(3.0),
        ));
        if let Some((p, peak)) = argmax(&px, green) {
            if let Some((q, n)) = on_sphere(&shot, sz, k, p) {
                numbers.push(Number::closed(
                    format!("peak green, n = {}", m.shininess),
                    peak,
                    colour(s, m, q, n).y,
                    0.015,
                    "k_s I_p (R·V)^n at that pixel",
                ));
            }
        }
    }
    let decreasing = areas.windows(2).all(|w| w[1] < w[0]);
    numbers.push(Number::closed(
        "highlight area falls as n grows (1 = yes)",
        decreasing as u8 as f64,
        1.0,
        0.0,
        "(R·V)^n falls with n where R·V < 1",
    ));
    Ok(panel("07-specular-exponent", "k_s (R·V)^n for n = 1, 5, 20, 80, 300: the highlight shrinks and sharpens (highlight = green channel above half its peak).", vec![file], numbers, labelled_frame(f, "n = 1, 5, 20, 80, 300")))
}

/// The specular term per pixel: the render minus the same render without specular.
fn specular_term(with: &Shot, without: &Shot, x: u32, y: u32) -> DVec3 {
    rgb(&with.frame, x, y) - rgb(&without.frame, x, y)
}

fn plastic_metal(st: &mut Studio) -> Result<Panel> {
    let file = path("08-plastic-metal");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let matte = st.shoot_file_wide(&file, without_specular)?;
    let ids = instance_triangles(&shot.scene);
    let mut numbers = Vec::new();
    for (k, name) in [(0, "plastic"), (1, "metal")] {
        let px = pixels_of(&shot.frame, &ids[k]);
        let ks = material(&shot.scene, k).specular.as_dvec3();
        if let Some(((x, y), _)) = argmax(&px, |x, y| specular_term(&shot, &matte, x, y).x) {
            let spec = specular_term(&shot, &matte, x, y);
            numbers.push(Number::closed(
                format!("{name} highlight G/R"),
                spec.y / spec.x,
                ks.y / ks.x,
                0.01,
                "k_s O_s green / red",
            ));
            numbers.push(Number::closed(
                format!("{name} highlight B/R"),
                spec.z / spec.x,
                ks.z / ks.x,
                0.01,
                "k_s O_s blue / red",
            ));
        }
    }
    Ok(panel("08-plastic-metal", "Plastic (k_s O_s white) reflects the light's colour; metal (k_s O_s gold) tints its highlight (specular term = render − render without specular).", vec![format!("{file} (and again with specular = 0)")], numbers, labelled_frame(&shot.frame, "plastic | metal")))
}

fn several_lights(st: &mut Studio) -> Result<Panel> {
    let file = path("09-several-lights");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let matte = st.shoot_file_wide(&file, without_specular)?;
    let sz = (shot.frame.width, shot.frame.height);
    let f = &shot.frame;
    let highlights = components(f.width, f.height, |x, y| {
        specular_term(&shot, &matte, x, y).max_element() > 0.1
    });
    let mut numbers = vec![Number::closed(
        "separate highlights",
        highlights as f64,
        shot.scene.lights.len() as f64,
        0.0,
        "one per light",
    )];
    let centre = (sz.0 / 2, sz.1 / 2);
    if let Some((q, n)) = on_sphere(&shot, sz, 0, centre) {
        let expected = colour(&shot.scene, material(&shot.scene, 0), q, n);
        let measured = rgb(f, centre.0, centre.1);
        numbers.push(Number::closed(
            "centre, red",
            measured.x,
            expected.x,
            0.006,
            "the sum over the four lights",
        ));
        numbers.push(Number::closed(
            "centre, blue",
            measured.z,
            expected.z,
            0.006,
            "the sum over the four lights",
        ));
    }
    Ok(panel("09-several-lights", "Four coloured directional lights: the model sums their diffuse and specular terms; each makes its own highlight.", vec![format!("{file} (and again with specular = 0)")], numbers, labelled_frame(f, "four lights")))
}

fn close_up(st: &mut Studio) -> Result<Panel> {
    let file = path("10-close-up");
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut peaks = Vec::new();
    for (model, name) in [
        (ShadingModel::Flat, "flat"),
        (ShadingModel::Gouraud, "Gouraud"),
        (ShadingModel::Phong, "Phong"),
    ] {
        let shot = st.shoot_file(&file, with_shading(model))?;
        let f = &shot.frame;
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let peak = max_over(&px, |x, y| rgb(f, x, y).x);
        peaks.push(peak);
        numbers.push(Number::versus_reference(
            format!("peak red, {name}"),
            peak,
            0.004,
        ));
        images.push(labelled_frame(f, name));
    }
    numbers.push(Number::versus_reference(
        "Gouraud peak / Phong peak",
        peaks[1] / peaks[2],
        0.01,
    ));
    Ok(panel("10-close-up", "A 12 × 8 sphere close up: flat shows every facet, Gouraud's interpolated vertex colours give a dull, \"chalky\" highlight, Phong's is sharp.", vec![format!("{file} with shading = flat, gouraud, phong")], numbers, side_by_side(&images)))
}

/// True when `p` (in the triangle's plane) lies inside the triangle `c` or on its edge.
fn inside_triangle(p: DVec3, c: &[DVec3; 3]) -> bool {
    let n = (c[1] - c[0]).cross(c[2] - c[0]);
    (0..3).all(|k| (c[(k + 1) % 3] - c[k]).cross(p - c[k]).dot(n) >= -1e-12)
}

fn vertex_highlight(st: &mut Studio) -> Result<Panel> {
    let file = path("11-vertex-highlight");
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    for (model, name) in [
        (ShadingModel::Gouraud, "Gouraud"),
        (ShadingModel::Phong, "Phong"),
    ] {
        let shot = st.shoot_file(&file, with_shading(model))?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let mut matte = m.clone();
        matte.specular = Vec3::ZERO;
        // N, L are constant over the plane: so is everything but the specular term.
        let base = illumination(s, &matte, DVec3::ZERO, DVec3::Y).x;
        let half = 0.5 * (m.specular.x * s.lights[0].intensity.x) as f64;
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let area = px
            .iter()
            .filter(|&&(x, y)| rgb(f, x, y).x - base >= half)
            .count() as f64;
        if model == ShadingModel::Gouraud {
            // Gouraud interpolates the vertex colours linearly over each triangle (in world
            // space, perspective-correct): count the pixels whose plane point gets at least
            // half the specular peak that way.
            let mesh = &s.instances[0].mesh;
            let to_world = s.instances[0].object_to_world.as_dmat4();
            let corners: Vec<[DVec3; 3]> = mesh
                .triangles
                .iter()
                .map(|t| {
                    t.map(|i| {
                        to_world.transform_point3(mesh.positions_object[i as usize].as_dvec3())
                    })
                })
                .collect();
            let expected = pixels_where(f, |x, y| {
                let p = on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Y);
                corners
                    .iter()
                    .zip(&mesh.triangles)
                    .any(|(c, &t)| inside_triangle(p, c) && gouraud_at(s, t, p).x - base >= half)
            })
            .len() as f64;
            numbers.push(Number::closed(
                "highlight pixels, Gouraud",
                area,
                expected,
                (0.01 * expected).max(4.0),
                "pixels where the interpolated vertex colours reach k_s/2",
            ));
        } else {
            numbers.push(Number::versus_reference(
                "highlight pixels, Phong",
                area,
                (0.03 * area).max(3.0),
            ));
        }
        images.push(labelled_frame(f, name));
    }
    Ok(panel("11-vertex-highlight", "The highlight falls exactly on the centre vertex of a 4 × 4 plane: Gouraud smears it over the eight triangles around that vertex (a star), Phong keeps it round.", vec![format!("{file} with shading = gouraud, phong")], numbers, side_by_side(&images)))
}

fn mach_bands(st: &mut Studio) -> Result<Panel> {
    let file = path("12-mach-bands");
    let sz = size(st);
    let flat = st.shoot_file(&file, with_shading(ShadingModel::Flat))?;
    let gouraud = st.shoot_file(&file, with_shading(ShadingModel::Gouraud))?;
    let s = &gouraud.scene;
    let row = sz.1 / 2;
    let profile = |shot: &Shot| -> Vec<f64> {
        (0..sz.0)
            .map(|x| {
                if covered(&shot.frame, x, row) {
                    rgb(&shot.frame, x, row).x
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    let (p_flat, p_gouraud) = (profile(&flat), profile(&gouraud));
    // The visible edges: vertex columns whose two facets both face the eye.
    let mesh = &s.instances[0].mesh;
    let segments = mesh.triangles.len() / 2;
    let eye = s.camera.eye_world.as_dvec3();
    let mut edges = Vec::new();
    for j in 0..segments {
        let phi = std::f64::consts::TAU * j as f64 / segments as f64;
        let p = DVec3::new(phi.sin(), 0.0, phi.cos());
        let half = std::f64::consts::PI / segments as f64;
        let faces_eye = |a: f64| DVec3::new(a.sin(), 0.0, a.cos()).dot(eye - p) > 0.0;
        if faces_eye(phi - half) && faces_eye(phi + half) {
            edges.push(project(&s.camera, sz, p).x);
        }
    }
    let interior = |v: &[f64], x: usize| {
        x >= 2 && x + 2 < v.len() && v[x - 2..=x + 2].iter().all(|c| c.is_finite())
    };
    // Gouraud: slope breaks (second differences), clustered.
    let mut breaks: Vec<f64> = Vec::new();
    let mut cluster: Vec<usize> = Vec::new();
    for x in 0..p_gouraud.len() {
        let flagged = interior(&p_gouraud, x)
            && (p_gouraud[x + 1] - 2.0 * p_gouraud[x] + p_gouraud[x - 1]).abs() > 1e-3;
        if flagged {
            cluster.push(x);
        } else if !cluster.is_empty() {
            breaks.push(cluster.iter().sum::<usize>() as f64 / cluster.len() as f64 + 0.5);
            cluster.clear();
        }
    }
    let steps: Vec<f64> = (0..p_flat.len())
        .filter(|&x| interior(&p_flat, x) && (p_flat[x + 1] - p_flat[x]).abs() > 0.01)
        .map(|x| x as f64 + 1.0)
        .collect();
    let worst = |found: &[f64]| {
        found
            .iter()
            .map(|b| {
                edges
                    .iter()
                    .map(|e| (b - e).abs())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    let numbers = vec![
        Number::closed(
            "Gouraud slope breaks on the scan line",
            breaks.len() as f64,
            edges.len() as f64,
            0.0,
            "visible edges of the tube",
        ),
        Number::closed(
            "farthest break from its edge (px)",
            worst(&breaks),
            0.0,
            1.5,
            "the projected edge",
        ),
        Number::closed(
            "flat steps on the scan line",
            steps.len() as f64,
            edges.len() as f64,
            0.0,
            "visible edges of the tube",
        ),
        Number::closed(
            "farthest step from its edge (px)",
            worst(&steps),
            0.0,
            1.5,
            "the projected edge",
        ),
    ];
    let mark_row = |shot: &Shot, label: &str| {
        let mut image = labelled_frame(&shot.frame, label);
        crate::text::fill_rect(&mut image, 0, row as i64, 8, 1, [255, 220, 0]);
        crate::text::fill_rect(&mut image, sz.0 as i64 - 8, row as i64, 8, 1, [255, 220, 0]);
        image
    };
    let plot_height = (sz.1 / 2).max(60);
    let plot = |values: &[f64], label: &str, colour: [u8; 3]| {
        profile_plot(
            sz.0,
            plot_height,
            &[Series {
                label,
                colour,
                values,
            }],
            1.0,
            &edges,
            "edges",
        )
    };
    let image = side_by_side(&[
        stacked(&[
            mark_row(&flat, "flat"),
            plot(&p_flat, "flat profile", [200, 80, 20]),
        ]),
        stacked(&[
            mark_row(&gouraud, "Gouraud"),
            plot(&p_gouraud, "Gouraud profile", [20, 90, 200]),
        ]),
    ]);
    Ok(panel("12-mach-bands", "A 12-facet tube, flat and Gouraud, with the intensity along the marked scan line: flat steps at every edge; Gouraud is continuous but its slope breaks at every edge (dashed), where the eye sees Mach bands.", vec![format!("{file} with shading = flat, gouraud")], numbers, image))
}

fn missed_highlight(st: &mut Studio) -> Result<Panel> {
    let file = path("13-missed-highlight");
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    for (model, name) in [
        (ShadingModel::Gouraud, "Gouraud"),
        (ShadingModel::Phong, "Phong"),
    ] {
        let shot = st.shoot_file(&file, with_shading(model))?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let Some(((x, y), peak)) = argmax(&px, |x, y| rgb(f, x, y).x) else {
            continue;
        };
        let expected = if model == ShadingModel::Gouraud {
            let mesh = &s.instances[0].mesh;
            let to_world = s.instances[0].object_to_world.as_dmat4();
            mesh.positions_object
                .iter()
                .map(|p| colour(s, m, to_world.transform_point3(p.as_dvec3()), DVec3::Y).x)
                .fold(0.0, f64::max)
        } else {
            colour(
                s,
                m,
                on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Y),
                DVec3::Y,
            )
            .x
        };
        let oracle = if model == ShadingModel::Gouraud {
            "the brightest corner (vertex) colour"
        } else {
            "the model at the brightest pixel's point"
        };
        numbers.push(Number::closed(
            format!("peak red, {name}"),
            peak,
            expected,
            0.004,
            oracle,
        ));
        images.push(labelled_frame(f, name));
    }
    Ok(panel("13-missed-highlight", "A point light 0.3 above the middle of one large quad: Phong shows the bright spot under it; Gouraud lights only the four far corners and misses it.", vec![format!("{file} with shading = gouraud, phong")], numbers, side_by_side(&images)))
}

fn silhouette(st: &mut Studio) -> Result<Panel> {
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut files = Vec::new();
    let sz = size(st);
    for n in [8u32, 24, 96] {
        let file = path(&format!("14-silhouette-{n}"));
        let shot = st.shoot_file(&file, |_| {})?;
        let f = &shot.frame;
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let centroid = px.iter().fold(DVec2::ZERO, |c, &(x, y)| {
            c + DVec2::new(x as f64 + 0.5, y as f64 + 0.5)
        }) / px.len().max(1) as f64;
        // The outline's distance from the centroid towards the projected equator
        // vertices (outer radius) and towards the midpoints of the equator's edges (inner
        // radius), each walked in 1/20 pixel steps and averaged over the N directions.
        let s = &shot.scene;
        let ring: Vec<DVec3> = s.instances[0]
            .mesh
            .positions_object
            .iter()
            .filter(|p| p.y.abs() < 1e-4)
            .take(n as usize)
            .map(|p| p.as_dvec3())
            .collect();
        let reach = |target: DVec3| -> f64 {
            let u = (project(&s.camera, sz, target) - centroid).normalize();
            let mut t = 0.0;
            loop {
                let q = centroid + u * (t + 0.05);
                if q.x < 0.0
                    || q.y < 0.0
                    || q.x >= sz.0 as f64
                    || q.y >= sz.1 as f64
                    || !covered(f, q.x as u32, q.y as u32)
                {
                    return t + 0.025;
                }
                t += 0.05;
            }
        };
        let r_out = mean(ring.iter().map(|&v| reach(v)));
        let r_in =
            mean((0..ring.len()).map(|j| reach(0.5 * (ring[j] + ring[(j + 1) % ring.len()]))));
        let ratio = r_in / r_out;
        let expected = (std::f64::consts::PI / n as f64).cos();
        numbers.push(Number::closed(
            format!("inner/outer radius, {n} segments"),
            ratio,
            expected,
            1.5 / r_out,
            "cos(π/N)",
        ));
        images.push(labelled_frame(f, &format!("N = {n}: {ratio:.3}")));
        files.push(file);
    }
    Ok(panel("14-silhouette", "A sphere of 8, 24 and 96 segments seen along its axis: the outline is a regular N-gon whose inner and outer radii differ by the factor cos(π/N).", files, numbers, side_by_side(&images)))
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

fn t_junction(st: &mut Studio) -> Result<Panel> {
    let file = path("15-t-junction");
    let sz = size(st);
    let shot = st.shoot_file(&file, |_| {})?;
    let (f, s) = (&shot.frame, &shot.scene);
    let mesh = &s.instances[0].mesh;
    let to_world = s.instances[0].object_to_world.as_dmat4();
    let world = |i: usize| to_world.transform_point3(mesh.positions_object[i].as_dvec3());
    let mut numbers = Vec::new();
    let t_vertex = world(7);
    let t_pixel = pixel_of(&s.camera, sz, t_vertex).unwrap_or((sz.0 / 2, sz.1 / 2));
    let (tx, ty) = t_pixel;
    // The two triangles of the large quad are ids 0 and 1 (the first face's fan).
    let left = (0..tx)
        .rev()
        .find(|&x| matches!(triangle_at(f, x, ty), 0 | 1));
    let right = (tx..sz.0).find(|&x| !matches!(triangle_at(f, x, ty), 0 | 1 | NO_TRIANGLE));
    if let (Some(lx), Some(rx)) = (left, right) {
        let value = |x: u32| {
            let t = triangle_at(f, x, ty);
            let p = on_plane(s, sz, (x, ty), DVec3::ZERO, DVec3::Z);
            (
                rgb(f, x, ty).x,
                gouraud_at(s, mesh.triangles[t as usize], p).x,
            )
        };
        let ((ml, el), (mr, er)) = (value(lx), value(rx));
        numbers.push(Number::closed(
            "colour jump across the edge at the T (red)",
            mr - ml,
            er - el,
            0.004,
            "Gouraud of the T vertex's normal vs of the edge's ends",
        ));
    }
    // Crack pixels: uncovered pixels inside the projected outline of the mesh.
    let corners: Vec<DVec2> = [0usize, 4, 6, 3]
        .iter()
        .map(|&i| project(&s.camera, sz, world(i)))
        .collect();
    let (x0, x1) = (
        corners[0].x.ceil() as u32 + 1,
        corners[1].x.floor() as u32 - 1,
    );
    let (y0, y1) = (
        corners[2].y.ceil() as u32 + 1,
        corners[0].y.floor() as u32 - 1,
    );
    let crack = pixels_where(f, |x, y| {
        (x0..=x1).contains(&x) && (y0..=y1).contains(&y) && !covered(f, x, y)
    })
    .len() as f64;
    let [a, b, c] = [1usize, 7, 2].map(|i| project(&s.camera, sz, world(i)));
    let sliver = 0.5 * (b - a).perp_dot(c - a).abs();
    numbers.push(Number::closed(
        "crack pixels",
        crack,
        sliver,
        (0.1 * sliver).max(6.0),
        "projected area of the sliver 1–7–2",
    ));
    let (marked, zoom) = zoomed(&super::sheet::image_of(f), t_pixel, 4, [255, 220, 0]);
    let image = side_by_side(&[
        labelled(marked, "T-junction"),
        labelled(zoom, "× 4 around the T"),
    ]);
    Ok(panel("15-t-junction", "Vertex 7 of the right quads lies (0.06 off) on the edge of the large quad but is not its vertex: the colour jumps across that edge, and the sliver between them is a crack of background pixels.", vec![file], numbers, image))
}

fn corrugated(st: &mut Studio) -> Result<Panel> {
    let smooth_file = path("16-corrugated");
    let crease_file = path("16-corrugated-crease");
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let renders = [
        (&smooth_file, ShadingModel::Flat, "flat"),
        (&smooth_file, ShadingModel::Gouraud, "Gouraud"),
        (&smooth_file, ShadingModel::Phong, "Phong"),
        (&crease_file, ShadingModel::Gouraud, "Gouraud, crease 30°"),
    ];
    for (file, model, name) in renders {
        let shot = st.shoot_file(file, with_shading(model))?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let last = s.instances[0].mesh.triangles.len() as u32 - 2;
        // Leave out the end facets (their outer vertices have one facet each).
        let px = pixels_where(f, |x, y| (2..last).contains(&triangle_at(f, x, y)));
        let red = |x: u32, y: u32| rgb(f, x, y).x;
        let contrast = max_over(&px, red) - min_over(&px, red);
        let flat_contrast = {
            let l = match s.lights[0].kind {
                LightKind::Directional { direction_world } => {
                    -direction_world.as_dvec3().normalize()
                }
                LightKind::Point { .. } => DVec3::Y,
            };
            let slope = 0.35f64 / 0.5;
            let n1 = DVec3::new(-slope, 1.0, 0.0).normalize();
            let n2 = DVec3::new(slope, 1.0, 0.0).normalize();
            (s.lights[0].intensity.x * m.diffuse.x) as f64 * (n1.dot(l) - n2.dot(l)).abs()
        };
        let (expected, oracle) = match (model, name) {
            (ShadingModel::Gouraud, "Gouraud") | (ShadingModel::Phong, _) => {
                (0.0, "every vertex normal is vertical")
            }
            _ => (
                flat_contrast,
                "I_p k_d |N₁·L − N₂·L| of the two facet slopes",
            ),
        };
        numbers.push(Number::closed(
            format!("ridge contrast, {name}"),
            contrast,
            expected,
            0.003,
            oracle,
        ));
        images.push(labelled_frame(f, name));
    }
    let bottom = images.split_off(2);
    let image = stacked(&[side_by_side(&images), side_by_side(&bottom)]);
    Ok(panel("16-corrugated", "Vertices only on the ridges and valleys: every averaged normal is vertical, so Gouraud and Phong render the corrugation flat while flat shading shows it; a 30° crease angle restores it.", vec![format!("{smooth_file} with shading = flat, gouraud, phong"), crease_file.clone()], numbers, image))
}

fn ellipsoid(st: &mut Studio) -> Result<Panel> {
    let file = path("17-ellipsoid");
    let sz = size(st);
    let correct = st.shoot_file(&file, |_| {})?;
    let naive = st.shoot_file(&file, naive_normals)?;
    let s = &correct.scene;
    let m = material(s, 0);
    let to_world = s.instances[0].object_to_world.as_dmat4();
    let mut numbers = Vec::new();
    let centre = (sz.0 / 2 + sz.0 / 8, sz.1 / 2 - sz.1 / 10);
    let eye = s.camera.eye_world.as_dvec3();
    let dir = pixel_ray(&s.camera, sz, centre.0, centre.1);
    // The ray in object space meets the unit sphere.
    let inverse = to_world.inverse();
    let (o, d) = (
        inverse.transform_point3(eye),
        inverse.transform_vector3(dir),
    );
    let (b, c) = (o.dot(d), o.length_squared() - 1.0);
    let disc = b * b - d.length_squared() * c;
    if disc >= 0.0 {
        let t = (-b - disc.sqrt()) / d.length_squared();
        let p_object = o + d * t;
        let p_world = eye + dir * t;
        let linear = DMat3::from_mat4(to_world);
        let n_correct = (linear.inverse().transpose() * p_object).normalize();
        let n_naive = (linear * p_object).normalize();
        for (shot, n, name, oracle) in [
            (
                &correct,
                n_correct,
                "marked pixel, correct normals (red)",
                "the model with N = (M⁻¹)ᵀ n",
            ),
            (
                &naive,
                n_naive,
                "marked pixel, naive normals (red)",
                "the model with N = M n",
            ),
        ] {
            numbers.push(Number::closed(
                name,
                rgb(&shot.frame, centre.0, centre.1).x,
                colour(s, m, p_world, n).x,
                0.006,
                oracle,
            ));
        }
    }
    let both = pixels_where(&correct.frame, |x, y| {
        covered(&correct.frame, x, y) && covered(&naive.frame, x, y)
    });
    let differ = both
        .iter()
        .filter(|&&(x, y)| {
            let (a, b) = (correct.frame.rgb8(x, y), naive.frame.rgb8(x, y));
            (0..3).any(|k| a[k].abs_diff(b[k]) > 8)
        })
        .count() as f64
        / both.len().max(1) as f64;
    numbers.push(Number::versus_reference(
        "share of pixels more than 8 levels apart",
        differ,
        0.01,
    ));
    let mark = |shot: &Shot, label: &str| {
        let mut image = labelled_frame(&shot.frame, label);
        let (x, y) = (centre.0 as i64, centre.1 as i64);
        crate::text::fill_rect(&mut image, x - 6, y, 4, 1, [255, 220, 0]);
        crate::text::fill_rect(&mut image, x + 3, y, 4, 1, [255, 220, 0]);
        image
    };
    let image = side_by_side(&[
        mark(&correct, "(M⁻¹)ᵀ n: correct"),
        mark(&naive, "M n: naive"),
    ]);
    Ok(panel("17-ellipsoid", "A sphere scaled (1.7, 0.75, 1): normals transformed by the inverse transpose (left) and, wrongly, by the model matrix itself (right) — the light lands in the wrong places.", vec![format!("{file} (and again with naive normals: positions and normals multiplied by the model matrix, normals renormalized)")], numbers, image))
}

/// Bakes each instance's transform into its mesh, multiplying the normals by the model
/// matrix itself instead of its inverse transpose — the naive, wrong transformation.
pub fn naive_normals(scene: &mut Scene) {
    for inst in &mut scene.instances {
        let m = inst.object_to_world;
        let linear = glam::Mat3::from_mat4(m);
        for p in &mut inst.mesh.positions_object {
            *p = m.transform_point3(*p);
        }
        for n in &mut inst.mesh.normals_object {
            *n = (linear * *n).normalize();
        }
        inst.object_to_world = glam::Mat4::IDENTITY;
    }
}

/// Mean of `|a − b|` over the colour channels of the pixels both cover.
fn mean_difference(a: &Shot, b: &Shot) -> f64 {
    let both = pixels_where(&a.frame, |x, y| {
        covered(&a.frame, x, y) && covered(&b.frame, x, y)
    });
    mean(both.iter().map(|&(x, y)| {
        let d = rgb(&a.frame, x, y) - rgb(&b.frame, x, y);
        (d.x.abs() + d.y.abs() + d.z.abs()) / 3.0
    }))
}

fn perspective(st: &mut Studio) -> Result<Panel> {
    use crate::scene::Interpolation;
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut files = Vec::new();
    let mut differences = Vec::new();
    for (name, label) in [
        ("18-perspective", "1 quad"),
        ("18-perspective-subdivided", "8 × 8 quads"),
    ] {
        let file = path(name);
        let correct = st.shoot_file(&file, |s| s.interpolation = Interpolation::Perspective)?;
        let affine = st.shoot_file(&file, |s| s.interpolation = Interpolation::Affine)?;
        let difference = mean_difference(&correct, &affine);
        differences.push(difference);
        numbers.push(Number::versus_reference(
            format!("mean |affine − perspective|, {label}"),
            difference,
            0.002,
        ));
        images.push(labelled_frame(&affine.frame, &format!("affine, {label}")));
        images.push(labelled_frame(
            &correct.frame,
            &format!("perspective, {label}"),
        ));
        files.push(format!("{file} with interpolation = perspective, affine"));
    }
    numbers.push(Number::closed(
        "subdividing reduces the difference (1 = yes)",
        (differences[1] < differences[0]) as u8 as f64,
        1.0,
        0.0,
        "affine error shrinks with the triangles",
    ));
    let bottom = images.split_off(2);
    let image = stacked(&[side_by_side(&images), side_by_side(&bottom)]);
    Ok(panel("18-perspective", "A checkered floor with affine interpolation (left) bends the checks inside each triangle; perspective-correct interpolation (right) keeps them straight; 8 × 8 quads reduce the affine error.", files, numbers, image))
}

/// The image `shot` turned back by `degrees` about the image centre, compared with
/// `upright`: the mean channel difference over the pixels whose turned-back position
/// `upright` covers, away from the outline.
pub fn turned_back_difference(upright: &Shot, shot: &Shot, degrees: f64) -> f64 {
    let f = &shot.frame;
    let (cx, cy) = (f.width as f64 / 2.0, f.height as f64 / 2.0);
    let (sin, cos) = (-degrees.to_radians()).sin_cos();
    let inside = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < f.width as i64
            && y < f.height as i64
            && covered(&upright.frame, x as u32, y as u32)
    };
    let px = pixels_where(f, |x, y| covered(f, x, y));
    mean(px.iter().filter_map(|&(x, y)| {
        // Image y points down: turning by +θ about the view axis is −θ on the image.
        let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
        let (ux, uy) = (cx + cos * dx + sin * dy, cy - sin * dx + cos * dy);
        let (ix, iy) = (ux.floor() as i64, uy.floor() as i64);
        let away = (-2..=2).all(|k| inside(ix + k, iy) && inside(ix, iy + k));
        away.then(|| {
            (rgb(f, x, y) - rgb(&upright.frame, ix as u32, iy as u32))
                .abs()
                .max_element()
        })
    }))
}

/// An edit turning every instance by `degrees` about the world Z axis (the view axis of
/// the orientation scenes).
pub fn turn(degrees: f32) -> impl Fn(&mut Scene) {
    move |s: &mut Scene| {
        for i in &mut s.instances {
            i.object_to_world =
                glam::Mat4::from_rotation_z(degrees.to_radians()) * i.object_to_world;
        }
    }
}

fn orientation(st: &mut Studio) -> Result<Panel> {
    let mut numbers = Vec::new();
    let mut rows = Vec::new();
    let mut files = Vec::new();
    for (name, mode) in [
        ("19-orientation", "scanline"),
        ("19-orientation-triangles", "triangles"),
    ] {
        let file = path(name);
        let upright = st.shoot_file(&file, turn(0.0))?;
        let mut images = vec![labelled_frame(&upright.frame, &format!("{mode}, 0°"))];
        for degrees in [30.0f32, 60.0, 90.0] {
            let shot = st.shoot_file(&file, turn(degrees))?;
            let difference = turned_back_difference(&upright, &shot, degrees as f64);
            let name = format!("{mode}: largest change turned back, {degrees}°");
            numbers.push(if mode == "triangles" {
                Number::closed(
                    name,
                    difference,
                    0.0,
                    0.02,
                    "a triangle's interpolation turns with it",
                )
            } else {
                Number::versus_reference(name, difference, 0.01)
            });
            images.push(labelled_frame(&shot.frame, &format!("{degrees}°")));
        }
        rows.push(side_by_side(&images));
        files.push(format!(
            "{file} turned by 0°, 30°, 60°, 90° (and 0°…7° for the strip)"
        ));
    }
    // The animation strip: the scanline pentagon turned 1° per frame, at half size.
    let small = (st.width / 2, st.height / 2);
    let mut strip = Vec::new();
    let mut centre = Vec::new();
    for k in 0..8 {
        let shot = st.shoot_file_at(&path("19-orientation"), turn(k as f32), small)?;
        centre.push(rgb(&shot.frame, small.0 / 2, small.1 / 2).x);
        strip.push(labelled_frame(&shot.frame, &format!("{k}°")));
    }
    let jump = centre
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    numbers.push(Number::versus_reference(
        "scanline strip: largest frame-to-frame change at the centre",
        jump,
        0.004,
    ));
    rows.push(side_by_side(&strip[..4]));
    rows.push(side_by_side(&strip[4..]));
    Ok(panel("19-orientation", "A Gouraud pentagon turned about the view axis: interpolated along scan lines its shading changes with the orientation (top) and flickers from frame to frame (bottom strip, 1° apart); over fixed triangles it only turns (middle).", files, numbers, stacked(&rows)))
}
