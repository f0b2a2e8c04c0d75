//! `tileshade gallery`: every panel's numbers against their closed forms and against the
//! same panels rendered by the f64 reference renderer; some closed forms recomputed here
//! from the scene files; the files written; the command line.

mod common;

use common::cli::{assert_fails_naming, have_vulkan, scratch_dir, stderr, tileshade};
use glam::{DVec3, Vec3};
use std::collections::HashMap;
use std::sync::OnceLock;
use tileshade::gallery::{self, panels::pending_panels, Panel, Studio, DEFAULT_SIZE};
use tileshade::scene::{parse_scene, LightKind, Scene};
use tileshade::ReferenceBackend;

/// The panels rendered once by the compute backend (validation on) for all the tests;
/// `None` where there is no Vulkan device (never under CI=true).
fn compute_panels() -> Option<&'static Vec<Panel>> {
    static PANELS: OnceLock<Option<Vec<Panel>>> = OnceLock::new();
    PANELS
        .get_or_init(|| {
            let mut renderer = common::gpu()?;
            let mut studio = Studio::new(&mut renderer, DEFAULT_SIZE);
            let panels = gallery::render_panels(&mut studio, None).expect("gallery renders");
            common::assert_no_validation_messages(&renderer);
            Some(panels)
        })
        .as_ref()
}

fn reference_panels() -> &'static Vec<Panel> {
    static PANELS: OnceLock<Vec<Panel>> = OnceLock::new();
    PANELS.get_or_init(|| {
        let mut renderer = ReferenceBackend;
        let mut studio = Studio::new(&mut renderer, DEFAULT_SIZE);
        gallery::render_panels(&mut studio, None).expect("reference gallery renders")
    })
}

/// `panel id → number name → measured` of the reference panels.
fn reference_numbers() -> HashMap<(String, String), f64> {
    reference_panels()
        .iter()
        .flat_map(|p| {
            p.numbers
                .iter()
                .map(move |n| ((p.id.clone(), n.name.clone()), n.measured))
        })
        .collect()
}

fn number(panels: &[Panel], id: &str, name: &str) -> tileshade::gallery::Number {
    let panel = panels
        .iter()
        .find(|p| p.id == id)
        .unwrap_or_else(|| panic!("no panel {id}"));
    panel
        .numbers
        .iter()
        .find(|n| n.name == name)
        .unwrap_or_else(|| panic!("{id} has no number {name:?}: {:?}", panel.numbers))
        .clone()
}

fn scene(name: &str) -> Scene {
    let path = format!("scenes/gallery/{name}.toml");
    let text = gallery::scenes::text(&path).expect("embedded");
    parse_scene(
        text,
        std::path::Path::new(&path),
        std::path::Path::new("scenes/gallery"),
    )
    .expect("parses")
    .scene
}

#[test]
fn every_panel_has_numbers_and_an_image() {
    let panels = reference_panels();
    let ready = gallery::PANELS.iter().filter(|p| p.needs.is_none()).count();
    assert_eq!(panels.len(), ready);
    assert_eq!(ready + pending_panels().len(), gallery::PANELS.len());
    for p in panels {
        assert!(!p.numbers.is_empty(), "{} has no number", p.id);
        assert!(
            p.image.width() >= DEFAULT_SIZE.0 && p.image.height() >= DEFAULT_SIZE.1,
            "{}",
            p.id
        );
        assert!(!p.scenes.is_empty() && !p.shows.is_empty(), "{}", p.id);
        for n in &p.numbers {
            assert!(
                n.measured.is_finite(),
                "{} {}: {}",
                p.id,
                n.name,
                n.measured
            );
        }
    }
}

#[test]
fn reference_numbers_match_their_closed_forms() {
    for p in reference_panels() {
        for n in &p.numbers {
            if let Some(e) = n.expected {
                assert!(
                    (n.measured - e).abs() <= n.tolerance,
                    "reference {} {}: measured {} closed form {} (± {})",
                    p.id,
                    n.name,
                    n.measured,
                    e,
                    n.tolerance
                );
            }
        }
    }
}

#[test]
fn compute_numbers_match_closed_forms_and_the_reference() {
    let Some(panels) = compute_panels() else {
        return;
    };
    let reference = reference_numbers();
    let mut checked = 0;
    for p in panels {
        for n in &p.numbers {
            if let Some(e) = n.expected {
                assert!(
                    (n.measured - e).abs() <= n.tolerance,
                    "{} {}: measured {} closed form {} (± {})",
                    p.id,
                    n.name,
                    n.measured,
                    e,
                    n.tolerance
                );
            }
            let r = reference[&(p.id.clone(), n.name.clone())];
            assert!(
                (n.measured - r).abs() <= n.tolerance,
                "{} {}: compute {} reference {} (± {})",
                p.id,
                n.name,
                n.measured,
                r,
                n.tolerance
            );
            checked += 1;
        }
    }
    assert!(checked >= 50, "{checked} numbers");
}

/// Closed forms recomputed here from the scene files, independently of the gallery's.
#[test]
fn closed_forms_recomputed_from_the_scene_files() {
    let panels = reference_panels();
    // Ambient only: I_a k_a O_d.
    let s = scene("01-ambient");
    let m = &s.materials[0];
    assert!(
        (number(panels, "01-ambient", "left sphere, red").measured
            - (s.ambient.x * m.ambient.x) as f64)
            .abs()
            < 1e-4
    );
    // Lambert: the unlit half at the ambient value; the peak with N·L = 1.
    let s = scene("02-lambert");
    let (m, i_p) = (&s.materials[0], s.lights[0].intensity.x);
    let dark = number(panels, "02-lambert", "darkest red (the unlit half)").measured;
    assert!(
        (dark - (s.ambient.x * m.ambient.x) as f64).abs() < 1e-4,
        "{dark}"
    );
    let peak = number(panels, "02-lambert", "brightest red").measured;
    assert!(
        (peak - (s.ambient.x * m.ambient.x + i_p * m.diffuse.x) as f64).abs() < 0.006,
        "{peak}"
    );
    // Light brighter than 1: the dark sphere's peak is I_a k_a + 3 k_d, unclamped.
    let s = scene("04-bright-light");
    let m = &s.materials[0];
    let expected = (s.ambient.x * m.ambient.x + s.lights[0].intensity.x * m.diffuse.x) as f64;
    assert!(expected < 1.0 && expected > m.diffuse.x as f64 * 2.0);
    let peak = number(panels, "04-bright-light", "peak, k_d = 0.2").measured;
    assert!((peak - expected).abs() < 0.006, "{peak} vs {expected}");
    // Attenuation: the peak at the foot of the light, d = 0.5, N·L = 1.
    for (name, label) in [
        ("none", "c = (1, 0, 0)"),
        ("inverse-square", "c = (0, 0, 1)"),
        ("mixed", "c = (1, 0, 2)"),
    ] {
        let s = scene(&format!("05-attenuation-{name}"));
        let [c1, c2, c3] = s.lights[0].attenuation.map(f64::from);
        let f_att = (1.0 / (c1 + c2 * 0.5 + c3 * 0.25)).min(1.0);
        let m = &s.materials[0];
        let expected = (s.ambient.x * m.ambient.x) as f64 + f_att * m.diffuse.x as f64;
        let peak = number(panels, "05-attenuation", &format!("peak, {label}")).measured;
        assert!(
            (peak - expected).abs() < 0.003,
            "{name}: {peak} vs {expected}"
        );
    }
    // Missed highlight: under the light N·L = R·V = 1; at the corners the oracle of
    // tests/common with the exact corner geometry.
    let s = scene("13-missed-highlight");
    let m = &s.materials[0];
    let phong = (s.ambient.x * m.ambient.x + m.diffuse.x + m.specular.x) as f64;
    assert!(
        (number(panels, "13-missed-highlight", "peak red, Phong").measured - phong).abs() < 0.004
    );
    let eye = s.camera.eye_world.as_dvec3();
    let corner = DVec3::new(1.0, 0.0, 1.0);
    let gouraud = common::oracle_shade(&s, m, corner - eye, DVec3::Y).x;
    assert!(
        (number(panels, "13-missed-highlight", "peak red, Gouraud").measured - gouraud).abs()
            < 0.004,
        "{gouraud}"
    );
    // Silhouette: cos(π/N).
    for n in [8, 24, 96] {
        let got = number(
            panels,
            "14-silhouette",
            &format!("inner/outer radius, {n} segments"),
        )
        .measured;
        assert!(
            (got - (std::f64::consts::PI / n as f64).cos()).abs() < 0.02,
            "N = {n}: {got}"
        );
    }
    // Corrugation: flat contrast I_p k_d |N₁·L − N₂·L|; Gouraud and Phong 0.
    let s = scene("16-corrugated");
    let LightKind::Directional { direction_world } = s.lights[0].kind else {
        panic!("directional")
    };
    let l = -direction_world.normalize();
    let n1 = Vec3::new(-0.7, 1.0, 0.0).normalize();
    let n2 = Vec3::new(0.7, 1.0, 0.0).normalize();
    let contrast = (s.materials[0].diffuse.x * (n1.dot(l) - n2.dot(l)).abs()) as f64;
    for name in ["flat", "Gouraud, crease 30°"] {
        let got = number(panels, "16-corrugated", &format!("ridge contrast, {name}")).measured;
        assert!(
            (got - contrast).abs() < 0.003,
            "{name}: {got} vs {contrast}"
        );
    }
    for name in ["Gouraud", "Phong"] {
        assert!(
            number(panels, "16-corrugated", &format!("ridge contrast, {name}")).measured < 0.003
        );
    }
    // Specular series: strictly shrinking highlights.
    let areas: Vec<f64> = [1, 5, 20, 80, 300]
        .iter()
        .map(|n| {
            number(
                panels,
                "07-specular-exponent",
                &format!("highlight pixels, n = {n}"),
            )
            .measured
        })
        .collect();
    assert!(areas.windows(2).all(|w| w[1] < w[0]), "{areas:?}");
    // Gouraud misses what Phong finds; Gouraud's close-up peak is below Phong's.
    assert!(number(panels, "10-close-up", "Gouraud peak / Phong peak").measured < 0.8);
}

#[test]
fn gallery_files_are_written() {
    let dir = scratch_dir("gallery-files");
    let panels: Vec<Panel> = reference_panels().iter().take(3).cloned().collect();
    let pending = pending_panels();
    let written = gallery::write_gallery(&dir, &panels, &pending, "reference", DEFAULT_SIZE)
        .expect("written");
    assert_eq!(written.len(), 3 + 2);
    assert!(pending.is_empty(), "every panel is drawn: {pending:?}");
    for p in &panels {
        let image = image::open(dir.join(format!("{}.png", p.id)))
            .expect("panel png")
            .to_rgba8();
        assert_eq!(image.dimensions(), p.image.dimensions());
        assert_eq!(image.as_raw(), p.image.as_raw());
    }
    let sheet = image::open(dir.join("gallery.png"))
        .expect("sheet")
        .to_rgba8();
    assert!(sheet.width() >= 2 * DEFAULT_SIZE.0 && sheet.height() > 2 * DEFAULT_SIZE.1);
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("gallery.json")).expect("json"))
            .expect("parses");
    assert_eq!(json["panels"].as_array().map(Vec::len), Some(3));
    assert_eq!(json["panels"][0]["id"], "01-ambient");
    assert_eq!(
        json["panels"][0]["numbers"][0]["expected"]
            .as_f64()
            .map(|e| (e * 1e4).round()),
        Some(5400.0)
    );
    assert_eq!(
        json["pending"].as_array().map(Vec::len),
        Some(pending.len())
    );
    for p in json["panels"].as_array().into_iter().flatten() {
        for s in p["scenes"].as_array().into_iter().flatten() {
            let file = s.as_str().unwrap().split(' ').next().unwrap();
            assert!(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join(file)
                    .is_file(),
                "{file}"
            );
        }
    }
    let leftovers = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(leftovers, 5, "no temporary files left");
}

#[test]
fn embedded_scenes_equal_the_files_and_render_deterministically() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for (path, text) in gallery::scenes::SCENES {
        assert_eq!(
            std::fs::read_to_string(root.join(path)).expect("file"),
            *text,
            "{path}"
        );
    }
    let Some(panels) = compute_panels() else {
        return;
    };
    let mut renderer = common::gpu().expect("gpu");
    let mut studio = Studio::new(&mut renderer, DEFAULT_SIZE);
    let again =
        gallery::render_panels(&mut studio, Some(&["12-mach-bands".to_string()])).expect("renders");
    let first = panels
        .iter()
        .find(|p| p.id == "12-mach-bands")
        .expect("panel");
    assert_eq!(again[0].image.as_raw(), first.image.as_raw());
}

#[test]
fn cli_writes_a_panel_and_rejects_unknown_ones() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("gallery-cli");
    let out = tileshade()
        .args([
            "gallery",
            "--only",
            "01-ambient,14-silhouette",
            "--size",
            "240x180",
            "-o",
        ])
        .arg(&dir)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("inner/outer radius, 8 segments"),
        "{stdout}"
    );
    for f in [
        "01-ambient.png",
        "14-silhouette.png",
        "gallery.png",
        "gallery.json",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let image = image::open(dir.join("14-silhouette.png")).expect("png");
    assert_eq!(image.height(), 180);
    let bad = dir.join("bad");
    let out = tileshade()
        .args(["gallery", "--only", "99-nothing", "-o"])
        .arg(&bad)
        .output()
        .expect("runs");
    assert_fails_naming(&out, &["--only 99-nothing", "01-ambient"], &bad);
    let out = tileshade()
        .args(["gallery", "--size", "40x30", "-o"])
        .arg(&bad)
        .output()
        .expect("runs");
    assert_fails_naming(&out, &["--size 40x30", "240x180"], &bad);
}

/// Perspective distortion: affine interpolation moves the checker by a mean of more than
/// 2/255 on the one-quad floor, and subdividing the floor into 8 × 8 quads more than
/// halves that; the perspective-correct checker is the square the pixel ray hits.
#[test]
fn perspective_panel_affine_error_falls_with_subdivision() {
    let panels = reference_panels();
    let one = number(
        panels,
        "18-perspective",
        "mean |affine − perspective|, 1 quad",
    )
    .measured;
    let many = number(
        panels,
        "18-perspective",
        "mean |affine − perspective|, 8 × 8 quads",
    )
    .measured;
    assert!(one > 2.0 / 255.0, "{one}");
    assert!(many < 0.5 * one, "{many} vs {one}");
    let checked = ["near", "middle", "far"]
        .iter()
        .filter(|row| {
            let n = number(
                panels,
                "18-perspective",
                &format!("perspective checker red, {row} pixel"),
            );
            n.expected.is_some()
        })
        .count();
    assert_eq!(checked, 3);
    // The two checker colours lit by the scene's light, recomputed from the file: the
    // measured pixels take one of them.
    let s = scene("18-perspective");
    let m = &s.materials[0];
    let checker = m.maps.checker.as_ref().expect("a checker floor");
    let LightKind::Directional { direction_world } = s.lights[0].kind else {
        panic!("directional")
    };
    let n_dot_l = (-direction_world.normalize()).dot(Vec3::Y) as f64;
    let lit = |c: Vec3| {
        ((s.ambient.x * m.ambient.x) as f64
            + (s.lights[0].intensity.x * m.diffuse.x) as f64 * n_dot_l)
            * c.x as f64
    };
    for row in ["near", "middle", "far"] {
        let got = number(
            panels,
            "18-perspective",
            &format!("perspective checker red, {row} pixel"),
        )
        .measured;
        assert!(
            checker
                .colors
                .iter()
                .any(|&c| (got - lit(c).min(1.0)).abs() < 0.004),
            "{row}: {got}"
        );
    }
}

/// Orientation dependence: in scanline mode the centre's colour changes as the pentagon
/// turns, in triangles mode the turned image is the upright one turned (within a level).
#[test]
fn orientation_panel_scanline_changes_triangles_turn() {
    let panels = reference_panels();
    let centre = |mode: &str| -> Vec<f64> {
        [0, 30, 60, 90]
            .iter()
            .map(|d| {
                number(
                    panels,
                    "19-orientation",
                    &format!("{mode}: centre red, {d}°"),
                )
                .measured
            })
            .collect()
    };
    let spread = |v: &[f64]| {
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    let scanline = centre("scanline");
    assert!(spread(&scanline) > 0.02, "{scanline:?}");
    for d in [30, 60, 90] {
        let name = format!("{{}}: mean change when turned back, {d}°");
        let tri = number(panels, "19-orientation", &name.replace("{}", "triangles")).measured;
        let scan = number(panels, "19-orientation", &name.replace("{}", "scanline")).measured;
        assert!(tri <= 1.0 / 255.0, "{d}°: {tri}");
        assert!(
            scan > 2.0 * tri && scan > 1.0 / 255.0,
            "{d}°: {scan} vs {tri}"
        );
    }
    assert!(
        number(
            panels,
            "19-orientation",
            "scanline strip: largest frame-to-frame change at the centre"
        )
        .measured
            > 1.0 / 255.0
    );
}

/// The scan-line value at the centre pixel of the upright pentagon, recomputed here from
/// the scene file (docs/RULES.md §8): the pentagon faces the eye, so the pixel's scan line
/// is a horizontal world line through the pixel's point on the plane z = 0.
#[test]
fn orientation_centre_is_the_scan_line_interpolation() {
    let s = scene("19-orientation");
    let (w, h) = DEFAULT_SIZE;
    let eye = s.camera.eye_world.as_dvec3();
    let tan = (0.5 * (s.camera.fov_y_degrees as f64).to_radians()).tan();
    assert_eq!((s.camera.eye_world.x, s.camera.eye_world.y), (0.0, 0.0));
    assert_eq!(s.camera.target_world, Vec3::ZERO);
    // The centre pixel's ray (camera on the +Z axis looking at the origin, up +Y).
    let ndc = |i: u32, n: u32| 2.0 * (i as f64 + 0.5) / n as f64 - 1.0;
    let dir = DVec3::new(
        ndc(w / 2, w) * tan * w as f64 / h as f64,
        -ndc(h / 2, h) * tan,
        -1.0,
    );
    let p = eye + dir * (eye.z / -dir.z);
    let inst = &s.instances[0];
    let m = &s.materials[0];
    let l = DVec3::Z; // the light shines along −Z
    let corners: Vec<(DVec3, f64)> = inst
        .mesh
        .positions_object
        .iter()
        .zip(&inst.mesh.normals_object)
        .map(|(q, n)| {
            let n_dot_l = n.normalize().as_dvec3().dot(l).max(0.0);
            let red = (s.ambient.x * m.ambient.x) as f64
                + (s.lights[0].intensity.x * m.diffuse.x) as f64 * n_dot_l;
            (q.as_dvec3(), red)
        })
        .collect();
    let mut crossings: Vec<(f64, f64)> = Vec::new();
    for k in 0..corners.len() {
        let ((a, ia), (b, ib)) = (corners[k], corners[(k + 1) % corners.len()]);
        if (a.y <= p.y) != (b.y <= p.y) {
            let t = (p.y - a.y) / (b.y - a.y);
            crossings.push((a.x + t * (b.x - a.x), ia + t * (ib - ia)));
        }
    }
    crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(crossings.len(), 2, "a convex pentagon: {crossings:?}");
    let ((xl, il), (xr, ir)) = (crossings[0], crossings[1]);
    let expected = (il + (p.x - xl) / (xr - xl) * (ir - il)).clamp(0.0, 1.0);
    let got = number(
        reference_panels(),
        "19-orientation",
        "scanline: centre red, 0°",
    )
    .measured;
    assert!((got - expected).abs() < 1.0 / 255.0, "{got} vs {expected}");
    if let Some(panels) = compute_panels() {
        let got = number(panels, "19-orientation", "scanline: centre red, 0°").measured;
        assert!(
            (got - expected).abs() < 1.0 / 255.0,
            "compute {got} vs {expected}"
        );
    }
}

/// The orientation panel's measurement on the triangles-mode file: turning the pentagon
/// only turns its image, so the turned-back difference stays within a level, while
/// comparing the pentagon with a differently lit copy does not.
#[test]
fn orientation_measure_sees_no_change_in_triangles_mode() {
    use tileshade::gallery::panels::{turn, turned_back_difference};
    let mut renderer = ReferenceBackend;
    let mut studio = Studio::new(&mut renderer, DEFAULT_SIZE);
    let file = "scenes/gallery/19-orientation-triangles.toml";
    let upright = studio.shoot_file(file, turn(0.0)).expect("renders");
    for degrees in [30.0f32, 60.0, 90.0] {
        let turned = studio.shoot_file(file, turn(degrees)).expect("renders");
        let d = turned_back_difference(&upright, &turned, degrees as f64);
        assert!(d < 1.0 / 255.0, "{degrees}°: {d}");
    }
    let relit = studio
        .shoot_file(file, |s| {
            turn(30.0)(s);
            s.lights[0].intensity = Vec3::splat(0.6);
        })
        .expect("renders");
    assert!(turned_back_difference(&upright, &relit, 30.0) > 0.1);
}
