//! Colour maps (docs/RULES.md §7a): textures sampled bilinearly with repeat wrapping at the
//! perspective-correct (or affine) texture coordinates, and the procedural checker. The
//! compute rasterizer against the f64 reference for every shading model and both
//! interpolations, against closed forms (the pixel ray meets the quad's plane; the texel
//! weights written as a tent filter, independently of `src/scene/texture.rs`), and the
//! textured files of `../shared/meshes/formats/`.

mod common;

use common::*;
use glam::{DVec2, DVec3, Vec2, Vec3};
use std::sync::Arc;
use tileshade::scene::{Checker, MaterialMaps, Texture};
use tileshade::{Interpolation, Mesh, RenderOptions, Scene, ShadingModel, NO_TRIANGLE};

/// A 4 × 4 texture whose texels all differ: red grows to the right, green downwards, blue
/// alternates.
fn four_by_four() -> Arc<Texture> {
    let mut texels = Vec::new();
    for y in 0..4u8 {
        for x in 0..4u8 {
            texels.push([
                20 + 70 * x,
                10 + 80 * y,
                if (x + y) % 2 == 0 { 200 } else { 30 },
                255,
            ]);
        }
    }
    Arc::new(Texture::new("4x4", 4, 4, texels).expect("texture"))
}

/// The texture's colour at `uv` as a sum of tent-filter weights over every texel, with
/// distances taken modulo the texture's size (repeat): the bilinear rule written another way.
fn tent_sample(t: &Texture, uv: DVec2) -> DVec3 {
    let (w, h) = (f64::from(t.width), f64::from(t.height));
    let xs = (uv.x - uv.x.floor()) * w;
    let ys = (1.0 - (uv.y - uv.y.floor())) * h;
    let wrap = |d: f64, n: f64| d - n * (d / n).round();
    let tent = |d: f64| (1.0 - d.abs()).max(0.0);
    let mut sum = DVec3::ZERO;
    for j in 0..t.height {
        for i in 0..t.width {
            let wx = tent(wrap(xs - (f64::from(i) + 0.5), w));
            let wy = tent(wrap(ys - (f64::from(j) + 0.5), h));
            let c = t.texels[(j * t.width + i) as usize];
            sum += wx * wy * DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])) / 255.0;
        }
    }
    sum
}

/// A quad with corners `corners` (counter-clockwise seen from the camera), normal
/// `normal`, texture coordinates `uvs`.
fn quad(corners: [Vec3; 4], normal: Vec3, uvs: [Vec2; 4]) -> Mesh {
    let mut m = mesh(&corners, &[normal; 4], &[[0, 1, 2], [0, 2, 3]]);
    m.uvs_object = Some(uvs.to_vec());
    m
}

/// The square -1..1 in the z = 0 plane, facing +z, UVs 0..1 from its lower-left corner.
fn unit_quad() -> Mesh {
    quad(
        [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        Vec3::Z,
        [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y],
    )
}

/// Ambient light only (I_a = 1, k_a = 1, nothing else): every shading model's colour is
/// then the texture factor itself (flat and Gouraud: 1 × T_d; Phong: I_a k_a T_a).
fn ambient_only(
    maps: MaterialMaps,
    meshes: Vec<Mesh>,
    shading: ShadingModel,
    eye: Vec3,
    target: Vec3,
) -> Scene {
    let mut m = material(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0);
    m.maps = maps;
    let mut s = scene(
        meshes.into_iter().map(|m| instance(m, shading)).collect(),
        vec![m],
        vec![],
        camera(eye, target, 40.0),
    );
    s.ambient = Vec3::ONE;
    s
}

fn textured(t: &Arc<Texture>) -> MaterialMaps {
    MaterialMaps {
        diffuse: Some(t.clone()),
        ambient: Some(t.clone()),
        checker: None,
    }
}

/// A screen-facing quad filling most of the image, UVs 0..1: each pixel is the bilinear
/// texture value at the UV where its centre ray meets the quad.
#[test]
fn screen_facing_textured_quad_is_the_bilinear_texture_at_each_pixel() {
    let mut r = gpu_or_skip!();
    let t = four_by_four();
    let q = unit_quad();
    let (w, h) = (64, 48);
    for shading in MODELS {
        let s = ambient_only(
            textured(&t),
            vec![q.clone()],
            shading,
            Vec3::new(0.0, 0.0, 3.2),
            Vec3::ZERO,
        );
        let o = ids_and_linear(w, h);
        let g = render(&mut r, &s, &o);
        let c = reference(&s, &o);
        let what = format!("{shading:?}");
        let (cmp, _) = assert_matches_reference(&s, &g, &c, &what);
        assert!(cmp.covered > 1000, "{what}: {} covered", cmp.covered);
        let mut checked = 0;
        let mut distinct = std::collections::HashSet::new();
        for py in 0..h {
            for px in 0..w {
                let Some(p_rel) =
                    pixel_on_plane(&s.camera, (w, h), (px, py), DVec3::ZERO, DVec3::Z)
                else {
                    continue;
                };
                let p = p_rel + s.camera.eye_world.as_dvec3();
                if p.x.abs() > 0.98 || p.y.abs() > 0.98 {
                    continue;
                }
                let uv = DVec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0);
                let want = tent_sample(&t, uv);
                assert_pixel(&g, (px, py), want, &format!("{what} GPU"));
                assert_pixel(&c, (px, py), want, &format!("{what} reference"));
                distinct.insert(g.rgb8(px, py));
                checked += 1;
            }
        }
        assert!(checked > 1000, "{what}: only {checked} pixels checked");
        assert!(
            distinct.len() > 200,
            "{what}: only {} distinct colours",
            distinct.len()
        );
    }
}

/// Texel centres by hand: texel (1, 2) of the 4 × 4 texture (column 1, row 2 from the top)
/// has its centre at u = 1.5/4, v = 1 − 2.5/4; halfway between it and its right neighbour
/// the colour is their mean; at u = 0 the first and last columns mix (repeat).
#[test]
fn chosen_pixels_show_texel_centres_and_wrapping() {
    let mut r = gpu_or_skip!();
    let t = four_by_four();
    let (w, h) = (64, 64);
    // A screen-filling quad seen straight on; its UVs chosen so that pixel (x, y)'s centre
    // maps to u = (x + 0.5)/32 − 0.5 (two periods, starting half a period left).
    let s0 = ambient_only(
        textured(&t),
        vec![],
        ShadingModel::Phong,
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::ZERO,
    );
    // Half extent of the plane z = 0 visible at fov 40 from distance 1.
    let e = (20f32.to_radians()).tan();
    let q = quad(
        [
            Vec3::new(-e, -e, 0.0),
            Vec3::new(e, -e, 0.0),
            Vec3::new(e, e, 0.0),
            Vec3::new(-e, e, 0.0),
        ],
        Vec3::Z,
        [
            Vec2::new(-0.5, -0.5),
            Vec2::new(1.5, -0.5),
            Vec2::new(1.5, 1.5),
            Vec2::new(-0.5, 1.5),
        ],
    );
    let mut s = s0;
    s.instances.push(instance(q, ShadingModel::Phong));
    let o = ids_and_linear(w, h);
    let g = render(&mut r, &s, &o);
    let texel = |i: usize, j: usize| {
        let c = t.texels[j * 4 + i];
        DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])) / 255.0
    };
    // Pixel x ↔ u = (x + 0.5)/32 − 0.5; pixel y (down) ↔ v = 1.5 − (y + 0.5)/32. By hand:
    // x = 27: u = 27.5/32 − 0.5 = 0.359375 → xs = 1.4375 → columns 0 and 1, weights
    //   (1.5 − 1.4375) = 0.0625 for column 0 and 0.9375 for column 1.
    // y = 27: v = 1.5 − 27.5/32 = 0.640625 → ys = (1 − v) 4 = 1.4375 → rows 0 and 1 likewise.
    let want = 0.0625 * 0.0625 * texel(0, 0)
        + 0.9375 * 0.0625 * texel(1, 0)
        + 0.0625 * 0.9375 * texel(0, 1)
        + 0.9375 * 0.9375 * texel(1, 1);
    assert_pixel(&g, (27, 27), want, "pixel (27, 27)");
    // x = 15: u = 15.5/32 − 0.5 = −0.015625 → u' = 0.984375 → xs = 3.9375: columns 3 and 0
    //   (wrapped), weights 0.5625 and 0.4375. y = 15: v = 1.5 − 15.5/32 = 1.015625 →
    //   v' = 0.015625 → ys = 3.9375: rows 3 and 0 (wrapped), the same weights.
    let want = 0.5625 * 0.5625 * texel(3, 3)
        + 0.4375 * 0.5625 * texel(0, 3)
        + 0.5625 * 0.4375 * texel(3, 0)
        + 0.4375 * 0.4375 * texel(0, 0);
    assert_pixel(&g, (15, 15), want, "pixel (15, 15), wrapped");
    let c = reference(&s, &o);
    assert_matches_reference(&s, &g, &c, "wrapping quad");
}

/// A textured floor seen at a grazing angle, UVs in world units (many repeats), lit by a
/// point light with a highlight: GPU = reference for every model and both interpolations;
/// the perspective-correct pixels are the texture at the pixel ray's hit point, and the
/// affine image differs from it.
#[test]
fn textured_floor_matches_the_reference_and_the_perspective_closed_form() {
    let mut r = gpu_or_skip!();
    let t = four_by_four();
    let (x0, x1, z0, z1) = (-3.0f32, 3.0, -12.0, 2.0);
    let uv = |x: f32, z: f32| Vec2::new(x / 2.0, -z / 2.0);
    let floor = quad(
        [
            Vec3::new(x0, -1.0, z1),
            Vec3::new(x1, -1.0, z1),
            Vec3::new(x1, -1.0, z0),
            Vec3::new(x0, -1.0, z0),
        ],
        Vec3::Y,
        [uv(x0, z1), uv(x1, z1), uv(x1, z0), uv(x0, z0)],
    );
    let (w, h) = (96, 64);
    let eye = Vec3::new(0.0, 0.3, 3.0);
    let target = Vec3::new(0.0, -1.0, -4.0);
    let mut perspective_frame = None;
    for shading in MODELS {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            let mut m = material(Vec3::splat(0.3), Vec3::splat(0.8), Vec3::splat(0.4), 20.0);
            m.maps = textured(&t);
            let mut s = scene(
                vec![instance(floor.clone(), shading)],
                vec![m],
                vec![point_light(
                    Vec3::new(1.0, 2.0, 0.0),
                    Vec3::ONE,
                    [1.0, 0.05, 0.01],
                )],
                camera(eye, target, 50.0),
            );
            s.ambient = Vec3::splat(0.4);
            s.interpolation = interpolation;
            let o = ids_and_linear(w, h);
            let g = render(&mut r, &s, &o);
            let c = reference(&s, &o);
            let what = format!("{shading:?}/{interpolation:?}");
            assert_matches_reference(&s, &g, &c, &what);
            if shading == ShadingModel::Phong {
                match interpolation {
                    Interpolation::Perspective => perspective_frame = Some(g),
                    Interpolation::Affine => {
                        let p = perspective_frame.take().expect("perspective first");
                        let differ = (0..h)
                            .flat_map(|y| (0..w).map(move |x| (x, y)))
                            .filter(|&(x, y)| {
                                let (a, b) = (p.rgb8(x, y), g.rgb8(x, y));
                                (0..3).any(|k| a[k].abs_diff(b[k]) > 8)
                            })
                            .count();
                        assert!(
                            differ > 300,
                            "affine differs from perspective at only {differ} pixels"
                        );
                    }
                }
            }
        }
    }
    // The closed form, ambient only: T at the hit point's UV.
    let s = ambient_only(textured(&t), vec![floor], ShadingModel::Phong, eye, target);
    let mut s = s;
    s.camera.fov_y_degrees = 50.0;
    let o = ids_and_linear(w, h);
    let g = render(&mut r, &s, &o);
    let vis = g.visibility.as_ref().expect("visibility");
    let mut checked = 0;
    for py in 0..h {
        for px in 0..w {
            if vis[idx(&g, px, py)] == NO_TRIANGLE {
                continue;
            }
            let Some(p_rel) = pixel_on_plane(
                &s.camera,
                (w, h),
                (px, py),
                DVec3::new(0.0, -1.0, 0.0),
                DVec3::Y,
            ) else {
                continue;
            };
            let p = p_rel + s.camera.eye_world.as_dvec3();
            if p.x < -2.95 || p.x > 2.95 || p.z < -11.9 || p.z > 1.95 {
                continue;
            }
            let want = tent_sample(&t, DVec2::new(p.x / 2.0, -p.z / 2.0));
            // Far away a texel is smaller than a pixel and f32 UVs move the sample: there
            // allow the 8-bit tolerance of a few texel-gradient steps.
            let got = linear(&g, px, py);
            let tol = if p.z < -6.0 { 0.02 } else { 2e-3 };
            assert!(
                (got - want).abs().max_element() <= tol,
                "pixel ({px}, {py}) at {p}: {got} vs {want}"
            );
            checked += 1;
        }
    }
    assert!(checked > 1500, "only {checked} pixels checked");
}

fn checker_maps(size: f32) -> MaterialMaps {
    MaterialMaps {
        checker: Some(Checker {
            size,
            colors: [Vec3::new(0.9, 0.2, 0.1), Vec3::new(0.1, 0.3, 0.8)],
        }),
        ..MaterialMaps::default()
    }
}

/// How far (in squares) world coordinate `a` is from a checker line of square size `s`.
fn line_distance(a: f64, s: f64) -> f64 {
    let t = a / s;
    (t - t.round()).abs()
}

/// A checker floor without UVs is checkered on world x, z: the colour at a pixel is
/// colour[(⌊x/S⌋ + ⌊z/S⌋) mod 2] at the pixel ray's hit point (perspective), and GPU and
/// reference agree except at pixels on a square's edge. Affine interpolation gives a
/// different (distorted) board.
#[test]
fn world_checker_floor_has_the_closed_form_colours() {
    let mut r = gpu_or_skip!();
    let size = 0.5;
    let floor = mesh(
        &[
            Vec3::new(-4.0, -1.0, 2.0),
            Vec3::new(4.0, -1.0, 2.0),
            Vec3::new(4.0, -1.0, -14.0),
            Vec3::new(-4.0, -1.0, -14.0),
        ],
        &[Vec3::Y; 4],
        &[[0, 1, 2], [0, 2, 3]],
    );
    let (w, h) = (96, 64);
    let eye = Vec3::new(0.3, 0.4, 3.0);
    let target = Vec3::new(0.0, -1.0, -4.0);
    let mut frames = Vec::new();
    for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
        for shading in MODELS {
            let mut s = ambient_only(
                checker_maps(size),
                vec![floor.clone()],
                shading,
                eye,
                target,
            );
            s.interpolation = interpolation;
            let o = ids_and_linear(w, h);
            let g = render(&mut r, &s, &o);
            let c = reference(&s, &o);
            let what = format!("{shading:?}/{interpolation:?}");
            let cmp = compare(&g, &c);
            assert!(cmp.visibility_mismatches.is_empty(), "{what}");
            for &(x, y, a, b) in &cmp.colour_mismatches {
                // Only a pixel whose (f64) hit point is within 1e-3 square of a line may
                // fall on the other side in f32 (perspective; affine has no such point).
                if interpolation == Interpolation::Perspective {
                    let p = pixel_on_plane(
                        &s.camera,
                        (w, h),
                        (x, y),
                        DVec3::new(0.0, -1.0, 0.0),
                        DVec3::Y,
                    )
                    .expect("on the floor")
                        + s.camera.eye_world.as_dvec3();
                    assert!(
                        line_distance(p.x, 0.5).min(line_distance(p.z, 0.5)) < 1e-3,
                        "{what}: pixel ({x}, {y}) at {p}: GPU {a:?} reference {b:?}"
                    );
                }
            }
            assert!(
                cmp.colour_mismatches.len() <= 4,
                "{what}: {} pixels differ",
                cmp.colour_mismatches.len()
            );
            if interpolation == Interpolation::Perspective {
                let mut checked = 0;
                for py in 0..h {
                    for px in 0..w {
                        if g.visibility.as_ref().expect("vis")[idx(&g, px, py)] == NO_TRIANGLE {
                            continue;
                        }
                        let Some(p_rel) = pixel_on_plane(
                            &s.camera,
                            (w, h),
                            (px, py),
                            DVec3::new(0.0, -1.0, 0.0),
                            DVec3::Y,
                        ) else {
                            continue;
                        };
                        let p = p_rel + s.camera.eye_world.as_dvec3();
                        if line_distance(p.x, 0.5).min(line_distance(p.z, 0.5)) < 0.01 {
                            continue;
                        }
                        let parity = ((p.x / 0.5).floor() + (p.z / 0.5).floor()).rem_euclid(2.0);
                        let colours = [DVec3::new(0.9, 0.2, 0.1), DVec3::new(0.1, 0.3, 0.8)];
                        let want = colours[usize::from(parity >= 1.0)].as_vec3().as_dvec3();
                        assert_pixel(&g, (px, py), want, &format!("{what} checker"));
                        checked += 1;
                    }
                }
                assert!(checked > 2000, "{what}: only {checked} pixels checked");
            }
            frames.push(g);
        }
    }
    let (p, a) = (&frames[2], &frames[5]);
    let differ = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| p.rgb8(x, y) != a.rgb8(x, y))
        .count();
    assert!(
        differ > 200,
        "affine checker differs at only {differ} pixels"
    );
}

/// A checker on a mesh with UVs uses the UVs: a quad with UVs 0..1 and S = 0.25 shows a
/// 4 × 4 board whatever its world position.
#[test]
fn uv_checker_follows_the_texture_coordinates() {
    let mut r = gpu_or_skip!();
    let q = unit_quad();
    let (w, h) = (64, 48);
    let s = ambient_only(
        checker_maps(0.25),
        vec![q],
        ShadingModel::Gouraud,
        Vec3::new(0.0, 0.0, 3.2),
        Vec3::ZERO,
    );
    let o = ids_and_linear(w, h);
    let g = render(&mut r, &s, &o);
    let mut checked = 0;
    for py in 0..h {
        for px in 0..w {
            let p = pixel_on_plane(&s.camera, (w, h), (px, py), DVec3::ZERO, DVec3::Z)
                .expect("plane")
                + s.camera.eye_world.as_dvec3();
            let (u, v) = ((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0);
            if !(0.01..0.99).contains(&u) || !(0.01..0.99).contains(&v) {
                continue;
            }
            if line_distance(u, 0.25).min(line_distance(v, 0.25)) < 0.01 {
                continue;
            }
            let parity = ((u / 0.25).floor() + (v / 0.25).floor()) as i64 % 2;
            let colours = [Vec3::new(0.9, 0.2, 0.1), Vec3::new(0.1, 0.3, 0.8)];
            assert_pixel(
                &g,
                (px, py),
                colours[parity as usize].as_dvec3(),
                "uv checker",
            );
            checked += 1;
        }
    }
    assert!(checked > 1000, "only {checked}");
    let c = reference(&s, &o);
    let cmp = compare(&g, &c);
    assert!(
        cmp.colour_mismatches.len() <= 4,
        "{:?}",
        &cmp.colour_mismatches[..cmp.colour_mismatches.len().min(5)]
    );
}

/// An untextured scene is specialised as before (no TEXTURED / CHECKER), and a textured
/// material on a mesh without UVs renders in the material's colour.
#[test]
fn textures_need_uvs_and_cost_nothing_when_absent() {
    let t = four_by_four();
    let mut q = unit_quad();
    let o = ids_and_linear(32, 24);
    let plain = ambient_only(
        MaterialMaps::default(),
        vec![q.clone()],
        ShadingModel::Phong,
        Vec3::new(0.0, 0.0, 3.2),
        Vec3::ZERO,
    );
    let data = tileshade::raster::SceneData::new(&plain, &o).expect("data");
    assert!(!data.features.textured && !data.features.checker);
    assert!(data.uvs.is_empty() && data.surfaces.is_empty());
    q.uvs_object = None;
    let s = ambient_only(
        textured(&t),
        vec![q],
        ShadingModel::Phong,
        Vec3::new(0.0, 0.0, 3.2),
        Vec3::ZERO,
    );
    let data = tileshade::raster::SceneData::new(&s, &o).expect("data");
    assert!(!data.features.textured);
    let frame = reference(&s, &o);
    assert_eq!(frame.rgb8(16, 12), [255, 255, 255]);
    let Some(mut r) = gpu() else { return };
    let g = render(&mut r, &s, &o);
    assert_eq!(g.rgb8(16, 12), [255, 255, 255]);
}

/// vk-graphics refuses colour maps with a clear error instead of ignoring them.
#[test]
fn vk_graphics_says_it_has_no_textures() {
    let Some(mut r) = graphics_gpu() else { return };
    let q = unit_quad();
    let s = ambient_only(
        checker_maps(0.5),
        vec![q],
        ShadingModel::Phong,
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
    );
    let Err(e) = r.render(&s, &RenderOptions::new(16, 16)) else {
        panic!("vk-graphics rendered a checker scene")
    };
    assert!(e.to_string().contains("does not render textures"), "{e}");
}

/// A missing `map_Kd` file is a warning naming it; the material's colour is used.
#[test]
fn missing_texture_is_a_warning_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("tileshade-tex-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl red\nKd 1 0 0\nmap_Kd no such.png\n",
    )
    .expect("mtl");
    std::fs::write(
        dir.join("q.obj"),
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl red\nf 1/1 2/2 3/3\n",
    )
    .expect("obj");
    let loaded = tileshade::scene::load_obj(&dir.join("q.obj"), None).expect("loads");
    assert!(
        loaded.warnings.iter().any(|w| w.contains("no such.png")
            && w.contains("map_Kd")
            && w.contains("material's colour")),
        "{:?}",
        loaded.warnings
    );
    assert!(loaded.materials[0].maps.diffuse.is_none());
    assert_eq!(loaded.materials[0].diffuse, Vec3::X);
    assert!(loaded.meshes[0].uvs_object.is_some());
    std::fs::remove_dir_all(&dir).ok();
}

fn formats_dir() -> Option<std::path::PathBuf> {
    let dir = shared_meshes_dir()?.join("formats");
    dir.is_dir().then_some(dir)
}

/// The textured files of `../shared/meshes/formats/`: the texture is loaded (its size as
/// the README gives it), the mesh has UVs, GPU = reference, and the texture shows: at
/// least a third of the covered pixels differ from the same render without the maps.
#[test]
fn textured_files_render_their_textures() {
    let Some(dir) = formats_dir() else { return };
    let mut r = gpu_or_skip!();
    for (rel, size) in [
        ("obj/fuze/fuze.obj", (1024, 1024)),
        ("obj/capsule/capsule.obj", (2048, 1024)),
        ("gltf/Duck.glb", (512, 512)),
        ("gltf/BoxTextured/BoxTextured.gltf", (211, 211)),
        ("gltf/BoxTextured-Embedded/BoxTextured.gltf", (211, 211)),
        ("gltf/MorphPrimitivesTest/MorphPrimitivesTest.gltf", (0, 0)),
    ] {
        let (w, h) = (96, 72);
        let s = mesh_scene(&dir.join(rel), ShadingModel::Phong, w, h);
        let textures: Vec<&Texture> = s
            .materials
            .iter()
            .filter_map(|m| m.maps.diffuse.as_deref())
            .collect();
        assert!(!textures.is_empty(), "{rel}: no texture loaded");
        if size != (0, 0) {
            assert_eq!((textures[0].width, textures[0].height), size, "{rel}");
        }
        assert!(
            s.instances.iter().any(|i| i.mesh.uvs_object.is_some()),
            "{rel}: no UVs"
        );
        let o = ids_and_linear(w, h);
        let g = render(&mut r, &s, &o);
        let c = reference(&s, &o);
        assert_matches_reference(&s, &g, &c, rel);
        let mut plain = s.clone();
        for m in &mut plain.materials {
            m.maps = MaterialMaps::default();
        }
        let p = reference(&plain, &o);
        let vis = c.visibility.as_ref().expect("vis");
        let covered: Vec<(u32, u32)> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| vis[(y * w + x) as usize] != NO_TRIANGLE)
            .collect();
        let changed = covered
            .iter()
            .filter(|&&(x, y)| {
                let (a, b) = (c.rgb8(x, y), p.rgb8(x, y));
                (0..3).any(|k| a[k].abs_diff(b[k]) > 10)
            })
            .count();
        assert!(
            changed * 3 >= covered.len(),
            "{rel}: the texture changes only {changed} of {} pixels",
            covered.len()
        );
    }
}

/// Texture memory is counted in the compute backend's statistics.
#[test]
fn stats_count_texture_bytes() {
    let mut r = gpu_or_skip!();
    let t = four_by_four();
    let q = unit_quad();
    let s = ambient_only(
        textured(&t),
        vec![q],
        ShadingModel::Phong,
        Vec3::new(0.0, 0.0, 3.2),
        Vec3::ZERO,
    );
    let (_, detail) = r.render(&s, &RenderOptions::new(16, 16)).expect("render");
    // One 4 × 4 texture, shared by map_Kd and map_Ka: uploaded once.
    assert_eq!(detail.texture_bytes, 64);
    assert!(detail.to_string().contains("textures: 64 bytes"));
}

/// A PLY with per-vertex `s t` and a `TextureFile` comment, and an OBJ with separate
/// `map_Kd` (PNG) and `map_Ka` (JPEG) maps, load their textures.
#[test]
fn ply_texture_file_and_obj_ambient_map_load() {
    let dir = std::env::temp_dir().join(format!("tileshade-texload-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let png = image::RgbaImage::from_fn(2, 2, |x, y| {
        image::Rgba([(x * 200) as u8, (y * 200) as u8, 50, 255])
    });
    png.save(dir.join("t 1.png")).expect("png");
    image::RgbImage::from_pixel(8, 4, image::Rgb([10, 120, 240]))
        .save(dir.join("a.jpg"))
        .expect("jpeg");
    std::fs::write(
        dir.join("q.ply"),
        "ply\nformat ascii 1.0\ncomment TextureFile t 1.png\nelement vertex 3\nproperty float x\n\
         property float y\nproperty float z\nproperty float s\nproperty float t\nelement face 1\n\
         property list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n",
    )
    .expect("ply");
    let model = tileshade::scene::load_model(&dir.join("q.ply"), None).expect("ply loads");
    let t = model.materials[0]
        .maps
        .diffuse
        .as_ref()
        .expect("TextureFile read");
    assert_eq!(
        (t.width, t.height, t.texels[3]),
        (2, 2, [200, 200, 50, 255])
    );
    assert_eq!(
        model.parts[0].mesh.uvs_object.as_deref(),
        Some(&[Vec2::ZERO, Vec2::X, Vec2::Y][..])
    );
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl m\nKd 1 1 1\nKa 1 1 1\nmap_Kd t 1.png\nmap_Ka a.jpg\n",
    )
    .expect("mtl");
    std::fs::write(
        dir.join("q.obj"),
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl m\nf 1/1 2/2 3/3\n",
    )
    .expect("obj");
    let obj = tileshade::scene::load_obj(&dir.join("q.obj"), None).expect("obj loads");
    let maps = &obj.materials[0].maps;
    assert_eq!(
        maps.diffuse.as_ref().map(|t| (t.width, t.height)),
        Some((2, 2))
    );
    let ambient = maps.ambient.as_ref().expect("map_Ka");
    assert_eq!((ambient.width, ambient.height), (8, 4));
    // JPEG is lossy: a flat colour comes back within a few levels.
    let c = ambient.texels[0];
    assert!(
        c[0].abs_diff(10) <= 4 && c[1].abs_diff(120) <= 4 && c[2].abs_diff(240) <= 4,
        "{c:?}"
    );
    assert!(obj.warnings.is_empty(), "{:?}", obj.warnings);
    std::fs::remove_dir_all(&dir).ok();
}

/// A textured, checkered scene rendered in chunks of triangles gives the same bytes as in
/// one piece (each chunk carries its vertices' UVs).
#[test]
fn textured_scene_in_chunks_is_the_same_image() {
    let mut r = gpu_or_skip!();
    let t = four_by_four();
    let mut sphere = tileshade::scene::shapes::uv_sphere(1.0, 24, 12);
    sphere.uvs_object = Some(
        sphere
            .positions_object
            .iter()
            .map(|p| Vec2::new(p.x.atan2(p.z) / std::f32::consts::TAU * 3.0, p.y * 2.0))
            .collect(),
    );
    let mut floor = tileshade::scene::shapes::plane(6.0);
    floor.material = 1;
    let mut s = ambient_only(
        textured(&t),
        vec![sphere],
        ShadingModel::Phong,
        Vec3::new(0.5, 1.5, 4.0),
        Vec3::ZERO,
    );
    let mut checker = material(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0);
    checker.maps = checker_maps(0.5);
    s.materials.push(checker);
    s.instances.push(tileshade::MeshInstance {
        mesh: floor,
        object_to_world: glam::Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
        shading: ShadingModel::Gouraud,
    });
    let o = RenderOptions::new(80, 60);
    r.set_max_chunk_triangles(None);
    let whole = render(&mut r, &s, &o);
    r.set_max_chunk_triangles(Some(50));
    let (chunked, stats) = r.render(&s, &o).expect("chunked render");
    r.set_max_chunk_triangles(None);
    assert!(stats.chunks > 5, "{} chunks", stats.chunks);
    assert_eq!(whole.rgba8, chunked.rgba8);
    let distinct: std::collections::HashSet<[u8; 3]> = (0..60)
        .flat_map(|y| (0..80).map(move |x| (x, y)))
        .map(|(x, y)| whole.rgb8(x, y))
        .collect();
    assert!(distinct.len() > 100, "{} colours", distinct.len());
}
