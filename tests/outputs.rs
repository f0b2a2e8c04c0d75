//! The outputs beyond colour (docs/RULES.md §9): view depth, world-space shading normal,
//! triangle and object ids, alpha and mask, each from the compute kernels against the f64
//! reference; and the writers (PNG 8/16-bit, JPEG, `.npy`) read back.

mod common;

use common::{assert_matches_reference, data_path, mesh_scene, reference};
use glam::Vec3;
use tileshade::outputs::{
    self, render_image, FileFormat, Image, ImageRequest, OutputFile, OutputKind, OutputSet,
    PngBits, WriteOptions,
};
use tileshade::{Frame, ReferenceBackend, RenderOptions, Scene, ShadingModel, NO_TRIANGLE};

const W: u32 = 96;
const H: u32 = 72;

fn geometry_options(w: u32, h: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        keep_geometry: true,
        ..RenderOptions::new(w, h)
    }
}

/// The teapot in each shading model, the demo scene (several instances and materials)
/// and the teapot seen from so close that triangles cross the near plane.
fn scenes() -> Vec<(String, Scene)> {
    let teapot = data_path("teapot.obj");
    let mut out: Vec<(String, Scene)> = [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ]
    .into_iter()
    .map(|m| (format!("teapot {m:?}"), mesh_scene(&teapot, m, W, H)))
    .collect();
    let mut demo = tileshade::scene::demo_scene();
    demo.camera.fov_y_degrees = 30.0;
    out.push(("demo".into(), demo));
    let mut close = mesh_scene(&teapot, ShadingModel::Phong, W, H);
    let c = &mut close.camera;
    c.eye_world = c.target_world + (c.eye_world - c.target_world) * 0.25;
    c.near = 0.05;
    out.push(("teapot close".into(), close));
    out
}

/// Largest |gpu - reference| of the depth (relative) and the normal (any component)
/// over the pixels where both see the same triangle.
fn geometry_errors(gpu: &Frame, reference: &Frame) -> (f64, f64, usize) {
    let (gv, rv) = (
        gpu.visibility.as_ref().unwrap(),
        reference.visibility.as_ref().unwrap(),
    );
    let (gd, rd) = (
        gpu.depth_view.as_ref().unwrap(),
        reference.depth_view.as_ref().unwrap(),
    );
    let (gn, rn) = (
        gpu.normal_world.as_ref().unwrap(),
        reference.normal_world.as_ref().unwrap(),
    );
    let (mut depth, mut normal, mut same) = (0.0f64, 0.0f64, 0);
    for i in 0..gv.len() {
        if gv[i] != rv[i] {
            continue;
        }
        if rv[i] == NO_TRIANGLE {
            assert_eq!(gd[i], f32::INFINITY, "uncovered depth");
            assert_eq!(rd[i], f32::INFINITY, "uncovered reference depth");
            assert_eq!(gn[i], [0.0; 3], "uncovered normal");
            continue;
        }
        same += 1;
        depth = depth.max((f64::from(gd[i]) - f64::from(rd[i])).abs() / f64::from(rd[i]));
        for c in 0..3 {
            normal = normal.max((f64::from(gn[i][c]) - f64::from(rn[i][c])).abs());
        }
        let len = gn[i].iter().map(|c| c * c).sum::<f32>().sqrt();
        assert!((len - 1.0).abs() < 1e-5, "normal of length {len}");
    }
    (depth, normal, same)
}

#[test]
fn depth_and_normals_match_the_reference_within_f32_tolerance() {
    let mut gpu = gpu_or_skip!();
    for (name, scene) in scenes() {
        let options = geometry_options(W, H);
        let g = common::render(&mut gpu, &scene, &options);
        let r = reference(&scene, &options);
        // Visibility (the triangle ids) identical but for f32/f64 ties, which the helper
        // checks one by one; colours within 1/255.
        assert_matches_reference(&scene, &g, &r, &name);
        let (depth, normal, same) = geometry_errors(&g, &r);
        eprintln!("{name}: {same} pixels, depth rel. err {depth:.2e}, normal err {normal:.2e}");
        assert!(same > 500, "{name}: only {same} covered pixels");
        assert!(
            depth < 2e-5,
            "{name}: depth differs by {depth:e} (relative)"
        );
        assert!(normal < 2e-4, "{name}: normal differs by {normal:e}");
    }
}

#[test]
fn extra_outputs_leave_the_colour_alone() {
    let mut gpu = gpu_or_skip!();
    for (name, scene) in scenes() {
        let plain = common::render(&mut gpu, &scene, &RenderOptions::new(W, H));
        let full = common::render(&mut gpu, &scene, &geometry_options(W, H));
        assert_eq!(plain.rgba8, full.rgba8, "{name}");
        assert!(plain.depth_view.is_none() && plain.normal_world.is_none());
    }
}

/// The instance index of each triangle id, counted independently of the library.
fn instance_of(scene: &Scene, id: u32) -> u32 {
    if id == NO_TRIANGLE {
        return NO_TRIANGLE;
    }
    let mut first = 0u32;
    for (index, inst) in scene.instances.iter().enumerate() {
        let count = inst.mesh.triangles.len() as u32;
        if id < first + count {
            return index as u32;
        }
        first += count;
    }
    panic!("triangle id {id} beyond the scene");
}

fn all_outputs_request(w: u32, h: u32, ssaa: u32) -> ImageRequest {
    ImageRequest {
        ssaa,
        outputs: OutputSet::parse("color,alpha,depth,normal,id,mask").unwrap(),
        transparent: true,
        keep_linear: true,
        ..ImageRequest::new(w, h)
    }
}

#[test]
fn ids_alpha_and_mask_match_the_reference() {
    let mut gpu = gpu_or_skip!();
    for (name, scene) in scenes() {
        for ssaa in [1, 2] {
            let request = all_outputs_request(W, H, ssaa);
            let (g, _) = render_image(&mut gpu, &scene, &request).unwrap();
            let (r, _) = render_image(&mut ReferenceBackend, &scene, &request).unwrap();
            common::assert_no_validation_messages(&gpu);
            let (gt, rt) = (
                g.triangle_id.as_ref().unwrap(),
                r.triangle_id.as_ref().unwrap(),
            );
            let (ga, ra) = (g.coverage.as_ref().unwrap(), r.coverage.as_ref().unwrap());
            let objects = g.object_id.as_ref().unwrap();
            let mut differ = 0;
            for i in 0..g.pixels() {
                assert_eq!(objects[i], instance_of(&scene, gt[i]), "{name}: object id");
                if gt[i] != rt[i] || ga[i] != ra[i] {
                    differ += 1;
                }
            }
            // Per sample the visibility is identical but for f32/f64 ties (checked one
            // by one in the test above): a handful of pixels at most.
            eprintln!(
                "{name} ssaa {ssaa}: {differ} of {} pixels differ",
                g.pixels()
            );
            assert!(
                differ * 400 <= g.pixels(),
                "{name} ssaa {ssaa}: {differ} pixels differ"
            );
            assert!(
                ga.iter().any(|&a| a > 0.0 && a < 1.0) == (ssaa > 1),
                "{name}"
            );
        }
    }
}

#[test]
fn alpha_is_the_exact_share_of_covered_samples() {
    let mut gpu = gpu_or_skip!();
    let scene = &scenes()[2].1;
    let k = 3;
    let (image, _) = render_image(&mut gpu, scene, &all_outputs_request(W, H, k)).unwrap();
    let samples = common::render(&mut gpu, scene, &geometry_options(W * k, H * k));
    let ids = samples.visibility.as_ref().unwrap();
    let alpha = image.coverage.as_ref().unwrap();
    for y in 0..H {
        for x in 0..W {
            let covered = (0..k * k)
                .filter(|s| ids[((y * k + s / k) * W * k + x * k + s % k) as usize] != NO_TRIANGLE)
                .count();
            assert_eq!(
                alpha[(y * W + x) as usize],
                covered as f32 / 9.0,
                "({x}, {y})"
            );
        }
    }
}

#[test]
fn the_graphics_backend_refuses_geometry_outputs_by_name() {
    let Some(mut graphics) = common::graphics_gpu() else {
        return;
    };
    let scene = &scenes()[0].1;
    let e = graphics
        .render(scene, &geometry_options(W, H))
        .unwrap_err()
        .to_string();
    assert!(e.contains("vk-graphics"), "{e}");
}

// ---- writers ----

/// A small image with every plane, values chosen to hit the encodings' edges.
fn sample_image() -> Image {
    let (w, h) = (5u32, 3u32);
    let n = (w * h) as usize;
    let covered = |i: usize| i % 4 != 3;
    Image {
        width: w,
        height: h,
        rgb8: (0..n).map(|i| [i as u8 * 17, 255 - i as u8, 3]).collect(),
        rgb_linear: Some((0..n).map(|i| [i as f32 / 14.0, 0.5, 1.0]).collect()),
        coverage: Some(
            (0..n)
                .map(|i| {
                    if covered(i) {
                        (i % 5) as f32 / 4.0 + 0.01
                    } else {
                        0.0
                    }
                })
                .collect(),
        ),
        depth_view: Some(
            (0..n)
                .map(|i| {
                    if covered(i) {
                        1.0 + i as f32 * 0.25
                    } else {
                        f32::INFINITY
                    }
                })
                .collect(),
        ),
        normal_world: Some(
            (0..n)
                .map(|i| {
                    if covered(i) {
                        Vec3::new(i as f32, -1.0, 2.0).normalize().to_array()
                    } else {
                        [0.0; 3]
                    }
                })
                .collect(),
        ),
        triangle_id: Some(
            (0..n)
                .map(|i| {
                    if covered(i) {
                        i as u32 * 1000
                    } else {
                        NO_TRIANGLE
                    }
                })
                .collect(),
        ),
        object_id: Some(
            (0..n)
                .map(|i| {
                    if covered(i) {
                        i as u32 % 2
                    } else {
                        NO_TRIANGLE
                    }
                })
                .collect(),
        ),
        near_far: (1.0, 5.0),
        transparent: true,
    }
}

/// Parses a little-endian `.npy` of 4-byte elements: (descr, shape, raw words).
fn read_npy(bytes: &[u8]) -> (String, Vec<usize>, Vec<[u8; 4]>) {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + len) % 64, 0, "header padded to 64 bytes");
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    assert!(header.contains("'fortran_order': False"), "{header}");
    let descr = header
        .split("'descr': '")
        .nth(1)
        .unwrap()
        .split('\'')
        .next()
        .unwrap();
    let shape_text = header
        .split("'shape': (")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap();
    let shape: Vec<usize> = shape_text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    let words: Vec<[u8; 4]> = bytes[10 + len..]
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    assert_eq!(words.len(), shape.iter().product::<usize>());
    (descr.to_string(), shape, words)
}

fn write(
    image: &Image,
    dir: &std::path::Path,
    bits: PngBits,
    color: FileFormat,
) -> Vec<std::path::PathBuf> {
    let template = dir.join(format!("img-{{output}}.{}", color.extension()));
    let options = WriteOptions {
        outputs: OutputSet::parse("color,alpha,depth,normal,id,mask").unwrap(),
        color,
        bits,
    };
    outputs::write_all(image, &options, |f| outputs::output_path(&template, f)).unwrap()
}

#[test]
fn writers_round_trip() {
    let dir = std::env::temp_dir().join(format!("tileshade-outputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let image = sample_image();
    let n = image.pixels();
    let coverage = image.coverage.clone().unwrap();
    let written = write(&image, &dir, PngBits::Eight, FileFormat::Png);
    assert_eq!(written.len(), 9);
    let path = |name: &str| dir.join(name);

    let colour = image::open(path("img-color.png")).unwrap().to_rgba8();
    for (i, p) in colour.pixels().enumerate() {
        let a = (coverage[i] * 255.0).round() as u8;
        assert_eq!(
            p.0,
            [image.rgb8[i][0], image.rgb8[i][1], image.rgb8[i][2], a],
            "colour {i}"
        );
    }
    let alpha = image::open(path("img-alpha.png")).unwrap().to_luma8();
    assert!(alpha
        .pixels()
        .enumerate()
        .all(|(i, p)| p.0[0] == (coverage[i] * 255.0).round() as u8));
    let mask = image::open(path("img-mask.png")).unwrap().to_luma8();
    assert!(mask
        .pixels()
        .enumerate()
        .all(|(i, p)| p.0[0] == if coverage[i] > 0.0 { 255 } else { 0 }));

    let depth = image.depth_view.as_ref().unwrap();
    let depth16 = image::open(path("img-depth.png")).unwrap().to_luma16();
    for (i, p) in depth16.pixels().enumerate() {
        let expected = if depth[i].is_finite() {
            ((depth[i] - 1.0) / 4.0 * 65535.0).round() as u16
        } else {
            65535
        };
        assert_eq!(p.0[0], expected, "depth {i}");
    }
    let (descr, shape, words) = read_npy(&std::fs::read(path("img-depth.npy")).unwrap());
    assert_eq!(
        (descr.as_str(), shape.as_slice()),
        ("<f4", &[3usize, 5][..])
    );
    assert!(words
        .iter()
        .zip(depth)
        .all(|(w, d)| f32::from_le_bytes(*w).to_bits() == d.to_bits()));

    let normals = image.normal_world.as_ref().unwrap();
    let (descr, shape, words) = read_npy(&std::fs::read(path("img-normal.npy")).unwrap());
    assert_eq!(
        (descr.as_str(), shape.as_slice()),
        ("<f4", &[3usize, 5, 3][..])
    );
    let flat: Vec<f32> = normals.iter().flatten().copied().collect();
    assert!(words
        .iter()
        .zip(&flat)
        .all(|(w, v)| f32::from_le_bytes(*w) == *v));
    let normal8 = image::open(path("img-normal.png")).unwrap().to_rgb8();
    for (i, p) in normal8.pixels().enumerate() {
        let expected = if coverage[i] > 0.0 {
            normals[i].map(|c| ((c * 0.5 + 0.5) * 255.0).round() as u8)
        } else {
            [0; 3]
        };
        assert_eq!(p.0, expected, "normal {i}");
    }

    let (tri, obj) = (
        image.triangle_id.as_ref().unwrap(),
        image.object_id.as_ref().unwrap(),
    );
    let (descr, shape, words) = read_npy(&std::fs::read(path("img-id.npy")).unwrap());
    assert_eq!(
        (descr.as_str(), shape.as_slice()),
        ("<u4", &[3usize, 5, 2][..])
    );
    for i in 0..n {
        assert_eq!(u32::from_le_bytes(words[2 * i]), tri[i]);
        assert_eq!(u32::from_le_bytes(words[2 * i + 1]), obj[i]);
    }
    let ids = image::open(path("img-id.png")).unwrap().to_rgba8();
    for (i, p) in ids.pixels().enumerate() {
        let expected = if tri[i] == NO_TRIANGLE {
            [0; 4]
        } else {
            let [r, g, b] = outputs::id_colour(tri[i]);
            [r, g, b, 255]
        };
        assert_eq!(p.0, expected, "id colour {i}");
    }

    // 16-bit colour, alpha and normals.
    write(&image, &dir, PngBits::Sixteen, FileFormat::Png);
    let linear = image.rgb_linear.as_ref().unwrap();
    let colour16 = image::open(path("img-color.png")).unwrap().to_rgba16();
    for (i, p) in colour16.pixels().enumerate() {
        let q = |c: f32| (c * 65535.0).round() as u16;
        assert_eq!(
            p.0,
            [
                q(linear[i][0]),
                q(linear[i][1]),
                q(linear[i][2]),
                q(coverage[i])
            ],
            "colour16 {i}"
        );
    }
    let normal16 = image::open(path("img-normal.png")).unwrap().to_rgb16();
    let i = 1;
    assert_eq!(
        normal16.get_pixel(1, 0).0,
        normals[i].map(|c| ((c * 0.5 + 0.5) * 65535.0).round() as u16)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn jpeg_colour_decodes_close_to_the_image() {
    let dir = std::env::temp_dir().join(format!("tileshade-jpeg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut gpu = gpu_or_skip!();
    let scene = &scenes()[2].1;
    let (image, _) = render_image(&mut gpu, scene, &ImageRequest::new(W, H)).unwrap();
    let path = dir.join("x.jpg");
    let file = OutputFile {
        kind: OutputKind::Color,
        format: outputs::color_format(&path).unwrap(),
    };
    let bytes = outputs::encode(&image, file, PngBits::Eight).unwrap();
    tileshade::atomic_file::write_atomically(&path, &bytes).unwrap();
    let decoded = image::open(&path).unwrap().to_rgb8();
    let mean: f64 = decoded
        .pixels()
        .zip(&image.rgb8)
        .map(|(p, q)| {
            (0..3)
                .map(|c| f64::from(p.0[c].abs_diff(q[c])))
                .sum::<f64>()
        })
        .sum::<f64>()
        / (3 * image.pixels()) as f64;
    eprintln!("JPEG mean abs error {mean:.2} / 255");
    assert!(mean < 3.0, "JPEG differs by {mean} on average");
    // A transparent image has no JPEG encoding.
    let transparent = Image {
        transparent: true,
        ..image
    };
    assert!(outputs::encode(&transparent, file, PngBits::Eight).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_float_image_alone_shades_only_covered_pixels() {
    // keep_linear makes shade visit every tile; tiles raster never wrote must read as
    // empty (they once read stale or zeroed visibility keys and were painted with
    // triangle 0).
    let mut gpu = gpu_or_skip!();
    let scene = &scenes()[2].1;
    let (w, h) = (320, 240);
    let linear_only = RenderOptions {
        keep_linear: true,
        ..RenderOptions::new(w, h)
    };
    let a = common::render(&mut gpu, scene, &linear_only);
    let b = common::render(&mut gpu, scene, &geometry_options(w, h));
    let plain = common::render(&mut gpu, scene, &RenderOptions::new(w, h));
    assert_eq!(a.rgba8, plain.rgba8);
    assert_eq!(b.rgba8, plain.rgba8);
    let ids = b.visibility.as_ref().unwrap();
    let background = scene.background.to_array();
    let linear = a.linear_rgb.as_ref().unwrap();
    let uncovered = (0..ids.len()).filter(|&i| ids[i] == NO_TRIANGLE).count();
    assert!(uncovered > 1000);
    for i in (0..ids.len()).filter(|&i| ids[i] == NO_TRIANGLE) {
        assert_eq!(linear[i], background, "pixel {i}");
    }
}

#[test]
fn the_command_writes_every_output_and_its_stats() {
    use common::cli::{assert_fails_naming, have_vulkan, scratch_dir, stderr, tileshade};
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("outputs");
    let teapot = data_path("teapot.obj");
    let template = dir.join("pot-{output}.png");
    let stats = dir.join("stats.json");
    let out = tileshade()
        .arg("render")
        .arg(&teapot)
        .args([
            "--size",
            "64x48",
            "--ssaa",
            "2",
            "--transparent",
            "--png-bits",
            "16",
        ])
        .args([
            "--outputs",
            "color,alpha,depth,normal,id,mask",
            "--validation",
            "-o",
        ])
        .arg(&template)
        .arg("--stats-json")
        .arg(&stats)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    for name in [
        "pot-color.png",
        "pot-alpha.png",
        "pot-depth.png",
        "pot-depth.npy",
        "pot-normal.png",
        "pot-normal.npy",
        "pot-id.png",
        "pot-id.npy",
        "pot-mask.png",
    ] {
        assert!(dir.join(name).is_file(), "{name} missing");
    }
    let colour = image::open(dir.join("pot-color.png")).unwrap();
    assert_eq!(colour.color(), image::ColorType::Rgba16);
    let alpha = colour.to_rgba16();
    assert!(alpha.pixels().any(|p| p.0[3] == 0) && alpha.pixels().any(|p| p.0[3] == 65535));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    let image = &json["images"][0];
    assert_eq!(image["ssaa"], 2);
    assert_eq!(image["samples"], serde_json::json!([128, 96]));
    assert_eq!(image["files"].as_array().unwrap().len(), 9);
    assert!(image["passes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p["name"] == "shade"));
    assert!(image["counts"]["pixels_shaded"].as_u64().unwrap() > 0);
    assert!(image["wall_ms"].as_f64().unwrap() > 0.0);

    // JPEG colour cannot be transparent; the error names the path, nothing is written.
    let jpg = dir.join("x.jpg");
    let out = tileshade()
        .arg("render")
        .arg(&teapot)
        .args(["--transparent", "-o"])
        .arg(&jpg)
        .output()
        .unwrap();
    assert_fails_naming(&out, &["x.jpg", "JPEG"], &jpg);
    let out = tileshade()
        .arg("render")
        .arg(&teapot)
        .args(["--outputs", "color,zbuffer", "-o"])
        .arg(dir.join("y.png"))
        .output()
        .unwrap();
    assert_fails_naming(&out, &["--outputs", "zbuffer"], &dir.join("y.png"));
    std::fs::remove_dir_all(&dir).unwrap();
}
