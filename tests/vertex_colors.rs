//! Per-vertex colours (docs/RULES.md §7: a vertex colour scales k_a O_d and k_d O_d
//! channel-wise): the compute rasterizer and the vk-graphics backend against the f64
//! reference for every shading model, a closed form (ambient-only light, so a pixel is the
//! perspective-correct interpolation of its vertices' colours times the ambient), and the
//! shared PLY / OFF files with vertex colours.

mod common;

use common::*;
use glam::{Mat4, Vec3};
use tileshade::{Interpolation, MeshInstance, Scene, ShadingModel, NO_TRIANGLE};

/// The colour of a vertex at `p` on the unit sphere: red on the right (+x), blue on the
/// left, green growing upwards.
fn rainbow(p: Vec3) -> Vec3 {
    let right = (p.x * 0.5 + 0.5).clamp(0.0, 1.0);
    Vec3::new(right, (p.y * 0.5 + 0.5).clamp(0.0, 1.0) * 0.5, 1.0 - right)
}

/// A coloured sphere in front of an uncoloured one (whose vertices are white, so it shows
/// the plain material), two lights, specular highlights, ambient light.
fn coloured_scene(shading: ShadingModel) -> Scene {
    let mut coloured = tileshade::scene::shapes::uv_sphere(1.0, 24, 16);
    coloured.colors_object = Some(
        coloured
            .positions_object
            .iter()
            .map(|&p| rainbow(p))
            .collect(),
    );
    let plain = tileshade::scene::shapes::uv_sphere(1.0, 24, 16);
    let mut s = scene(
        vec![
            MeshInstance {
                mesh: coloured,
                object_to_world: Mat4::from_translation(Vec3::new(-0.5, 0.0, 0.0)),
                shading,
            },
            MeshInstance {
                mesh: plain,
                object_to_world: Mat4::from_translation(Vec3::new(1.2, 0.2, -1.5)),
                shading,
            },
        ],
        vec![material(
            Vec3::new(0.3, 0.4, 0.5),
            Vec3::new(0.9, 0.8, 0.7),
            Vec3::splat(0.6),
            30.0,
        )],
        vec![
            point_light(
                Vec3::new(-3.0, 4.0, 5.0),
                Vec3::new(1.0, 0.9, 0.8),
                [1.0, 0.01, 0.001],
            ),
            directional_light(Vec3::new(1.0, -0.5, -1.0), Vec3::new(0.3, 0.3, 0.5)),
        ],
        camera(Vec3::new(0.0, 0.5, 5.0), Vec3::ZERO, 45.0),
    );
    s.ambient = Vec3::splat(0.3);
    s
}

#[test]
fn coloured_spheres_match_the_reference_for_every_model() {
    let mut r = gpu_or_skip!();
    let (w, h) = (160, 120);
    for shading in MODELS {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            let mut s = coloured_scene(shading);
            s.interpolation = interpolation;
            let what = format!("{shading:?}/{interpolation:?}");
            let o = ids_and_linear(w, h);
            let g = render(&mut r, &s, &o);
            let c = reference(&s, &o);
            let (cmp, ties) = assert_matches_reference(&s, &g, &c, &what);
            assert_eq!(ties, 0, "{what}: visibility must match exactly");
            assert!(
                cmp.covered > 3000,
                "{what}: only {} pixels covered",
                cmp.covered
            );
            // The colours are really there: the coloured sphere's pixels are not the
            // plain one's grey-ish tone, the red and blue ends of the rainbow show.
            let vis = g.visibility.as_ref().expect("visibility");
            let first_sphere = s.instances[0].mesh.triangles.len() as u32;
            let (mut reddish, mut bluish) = (0, 0);
            for y in 0..h {
                for x in 0..w {
                    let id = vis[idx(&g, x, y)];
                    if id == NO_TRIANGLE || id >= first_sphere {
                        continue;
                    }
                    let [r8, g8, b8] = g.rgb8(x, y);
                    let (r8, g8, b8) = (i32::from(r8), i32::from(g8), i32::from(b8));
                    if r8 > b8 + 40 && r8 > g8 {
                        reddish += 1;
                    }
                    if b8 > r8 + 40 {
                        bluish += 1;
                    }
                }
            }
            assert!(
                reddish > 50 && bluish > 50,
                "{what}: {reddish} reddish, {bluish} bluish pixels"
            );
        }
        assert_no_validation_messages(&r);
    }
}

/// A uniformly white mesh is exactly the mesh without colours: same bytes on the GPU.
#[test]
fn white_vertex_colours_change_nothing() {
    let mut r = gpu_or_skip!();
    for shading in MODELS {
        let plain = coloured_scene(shading);
        let mut white = plain.clone();
        let mesh = &mut white.instances[0].mesh;
        mesh.colors_object = Some(vec![Vec3::ONE; mesh.positions_object.len()]);
        let mut plain = plain;
        plain.instances[0].mesh.colors_object = None;
        let o = ids_and_linear(96, 72);
        let a = render(&mut r, &plain, &o);
        let b = render(&mut r, &white, &o);
        assert_eq!(a.visibility, b.visibility, "{shading:?}");
        let diff = a
            .rgba8
            .iter()
            .zip(&b.rgba8)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        assert!(
            diff <= 1,
            "{shading:?}: white colours change a byte by {diff}"
        );
    }
    assert_no_validation_messages(&r);
}

/// A triangle with pure red, green and blue corners, tilted away from the camera so that
/// perspective matters, lit by ambient light only: every pixel is
/// `I_a · k_a · (b0 R + b1 G + b2 B)` with `b` the world-space (perspective-correct)
/// barycentrics of the point the pixel sees, for Phong and Gouraud alike; flat shading
/// gives the average colour `I_a · k_a / 3` everywhere.
#[test]
fn pure_corner_colours_interpolate_perspective_correctly_under_ambient_light() {
    let mut r = gpu_or_skip!();
    let (w, h) = (96, 72);
    let verts = [
        Vec3::new(-3.0, -1.0, 1.0),
        Vec3::new(3.0, -1.0, 1.0),
        Vec3::new(0.0, 1.0, -8.0),
    ];
    let normal = (verts[1] - verts[0]).cross(verts[2] - verts[0]).normalize();
    let corners = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut tri = mesh(&verts, &[normal; 3], &[[0, 1, 2]]);
    tri.colors_object = Some(corners.to_vec());
    let ambient = Vec3::new(0.9, 0.7, 0.8);
    let k_a = Vec3::new(1.0, 0.9, 0.75);
    let cam = camera(Vec3::new(0.0, 0.5, 4.0), Vec3::new(0.0, 0.0, -2.0), 60.0);
    let eye = cam.eye_world.as_dvec3();
    let rel = verts.map(|v| v.as_dvec3() - eye);
    let scale = (ambient * k_a).as_dvec3();
    let mut checked = 0;
    for shading in MODELS {
        let mut s = scene(
            vec![instance(tri.clone(), shading)],
            vec![material(k_a, Vec3::splat(0.5), Vec3::ZERO, 10.0)],
            Vec::new(),
            cam,
        );
        s.ambient = ambient;
        let o = ids_and_linear(w, h);
        let g = render(&mut r, &s, &o);
        let vis = g.visibility.as_ref().expect("visibility");
        for y in 0..h {
            for x in 0..w {
                if vis[idx(&g, x, y)] == NO_TRIANGLE {
                    continue;
                }
                let p =
                    pixel_on_plane(&cam, (w, h), (x, y), verts[0].as_dvec3(), normal.as_dvec3())
                        .expect("the pixel ray meets the plane");
                let b = barycentric(p, rel[0], rel[1], rel[2]);
                if b.min_element() < 0.01 {
                    continue; // too close to an edge to be sure which side it is on
                }
                let want = match shading {
                    ShadingModel::Flat => scale / 3.0,
                    _ => scale * b,
                };
                assert_pixel(&g, (x, y), want, &format!("{shading:?}"));
                checked += 1;
            }
        }
    }
    assert!(checked > 3 * 800, "only {checked} interior pixels");
    assert_no_validation_messages(&r);
}

#[test]
fn vk_graphics_agrees_with_the_reference_on_vertex_colours() {
    let Some(mut gr) = graphics_gpu() else {
        return;
    };
    let (w, h) = (160, 120);
    for shading in MODELS {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            let mut s = coloured_scene(shading);
            s.interpolation = interpolation;
            let what = format!("vk-graphics {shading:?}/{interpolation:?}");
            let o = ids_and_linear(w, h);
            let g = render_graphics(&mut gr, &s, &o);
            let c = reference(&s, &o);
            let cmp = compare(&g, &c);
            assert!(cmp.same_triangle > 3000, "{what}: too little covered");
            assert!(
                cmp.max_same_triangle_diff <= 1,
                "{what}: max difference {} on pixels of the same triangle",
                cmp.max_same_triangle_diff
            );
            assert!(
                cmp.visibility_mismatches.len() * 1000 <= cmp.same_triangle,
                "{what}: {} coverage mismatches",
                cmp.visibility_mismatches.len()
            );
        }
    }
}

/// Pixels whose channels spread by more than 0.2 (clearly not grey).
fn saturated_pixels(frame: &tileshade::Frame) -> usize {
    let vis = frame.visibility.as_ref().expect("visibility");
    (0..frame.height)
        .flat_map(|y| (0..frame.width).map(move |x| (x, y)))
        .filter(|&(x, y)| vis[idx(frame, x, y)] != NO_TRIANGLE)
        .filter(|&(x, y)| {
            let c = frame.rgb8(x, y);
            c.iter().max().unwrap_or(&0) - c.iter().min().unwrap_or(&0) > 51
        })
        .count()
}

/// A shared mesh file with vertex colours renders them (GPU = reference) where the same
/// mesh without them is grey; with `crease` the split vertices keep their colours.
fn check_file(rel_path: &str, crease: Option<f32>, hue: impl Fn([u8; 3]) -> bool) {
    let Some(dir) = shared_meshes_dir() else {
        eprintln!("skipping: ../shared/meshes not found");
        return;
    };
    let mut r = gpu_or_skip!();
    let path = dir.join(rel_path);
    let (w, h) = (160, 120);
    let (scene, warnings) = tileshade::scene::load_mesh_scene(
        &path,
        ShadingModel::Gouraud,
        crease,
        w as f32 / h as f32,
    )
    .unwrap_or_else(|e| panic!("{rel_path}: {e}"));
    assert!(
        !warnings
            .iter()
            .any(|w| w.contains("colour") && w.contains("not yet rendered")),
        "{rel_path}: {warnings:?}"
    );
    let mesh = &scene.instances[0].mesh;
    let colours = mesh
        .colors_object
        .as_ref()
        .expect("the file has vertex colours");
    assert_eq!(colours.len(), mesh.positions_object.len());
    let mut plain = scene.clone();
    for inst in &mut plain.instances {
        inst.mesh.colors_object = None;
    }
    for shading in MODELS {
        let mut s = scene.clone();
        s.instances.iter_mut().for_each(|i| i.shading = shading);
        let what = format!("{rel_path} {shading:?} crease {crease:?}");
        let o = ids_and_linear(w, h);
        let g = render(&mut r, &s, &o);
        let c = reference(&s, &o);
        assert_matches_reference(&s, &g, &c, &what);
        let mut p = plain.clone();
        p.instances.iter_mut().for_each(|i| i.shading = shading);
        let grey = render(&mut r, &p, &o);
        let (coloured_count, grey_count) = (saturated_pixels(&g), saturated_pixels(&grey));
        assert!(
            coloured_count > 100 && grey_count * 10 < coloured_count,
            "{what}: {coloured_count} saturated pixels with colours, {grey_count} without"
        );
        if shading == ShadingModel::Flat {
            continue; // one averaged colour per triangle: the hue need not show
        }
        let vis = g.visibility.as_ref().expect("visibility");
        let with_hue = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| vis[idx(&g, x, y)] != NO_TRIANGLE && hue(g.rgb8(x, y)))
            .count();
        assert!(
            with_hue > 50,
            "{what}: only {with_hue} pixels of the expected hue"
        );
    }
    assert_no_validation_messages(&r);
}

fn greenish(c: [u8; 3]) -> bool {
    let [r, g, b] = c.map(i32::from);
    g > r + 40 && g > b + 40
}

fn reddish(c: [u8; 3]) -> bool {
    let [r, g, b] = c.map(i32::from);
    r > g + 40 && r > b + 40
}

#[test]
fn vertcube_off_renders_its_vertex_colours() {
    // Corner colours include .05 .8 .1 (green); the default material is grey.
    check_file("formats/off/vertcube.off", None, greenish);
}

#[test]
fn vertcube_off_keeps_its_colours_through_the_crease_split() {
    check_file("formats/off/vertcube.off", Some(30.0), greenish);
}

#[test]
fn reference_ply_renders_its_rgba_vertex_colours() {
    // A grey face with red markers.
    check_file("formats/ply/reference.ply", None, reddish);
}

#[test]
fn a_wrong_number_of_vertex_colours_is_a_clear_error() {
    let mut s = coloured_scene(ShadingModel::Phong);
    s.instances[0]
        .mesh
        .colors_object
        .as_mut()
        .expect("coloured")
        .pop();
    let o = ids_and_linear(32, 24);
    let e = tileshade::reference::render(&s, &o).expect_err("reference must refuse");
    assert!(e.to_string().contains("vertex colours"), "{e}");
    let e = tileshade::scene::validate(&s).expect_err("validation must refuse");
    assert!(e.to_string().contains("vertex colours"), "{e}");
    let Some(mut r) = common::gpu() else {
        return;
    };
    let e = tileshade::Backend::render(&mut r, &s, &o).expect_err("compute must refuse");
    assert!(e.to_string().contains("vertex colours"), "{e}");
}
