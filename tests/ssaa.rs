//! Supersampling and screen tiles (docs/RULES.md §9): an `--ssaa k` image is the box filter
//! of the render at k times the size (here re-filtered independently), the compute image
//! agrees with the f64 reference's box filter, and an image rendered in screen tiles is
//! bit-identical to the image rendered whole.

mod common;

use common::{assert_matches_reference, data_path, mesh_scene, reference};
use tileshade::gpu::GpuContext;
use tileshade::outputs::{render_image, Image, ImageRequest, OutputSet};
use tileshade::{
    Backend, ComputeBackend, Frame, RenderOptions, RenderStats, Scene, ShadingModel, NO_TRIANGLE,
};

const W: u32 = 75;
const H: u32 = 53;

fn teapot(model: ShadingModel) -> Scene {
    mesh_scene(&data_path("teapot.obj"), model, W, H)
}

fn request(ssaa: u32, transparent: bool) -> ImageRequest {
    ImageRequest {
        ssaa,
        outputs: OutputSet::parse("color,alpha,depth,normal,id,mask").unwrap(),
        transparent,
        keep_linear: true,
        ..ImageRequest::new(W, H)
    }
}

fn samples_options(k: u32) -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        keep_geometry: true,
        ..RenderOptions::new(W * k, H * k)
    }
}

/// What the box filter should give at one pixel, computed here from the k×-size frame:
/// the colour mean (over covered samples when transparent; the background where none is)
/// quantized as RULES §7, the covered share, and the centre-most covered sample.
struct Expected {
    rgb8: [u8; 3],
    linear: [f32; 3],
    alpha: f32,
    sample: Option<usize>,
}

fn expected(frame: &Frame, k: u32, (x, y): (u32, u32), transparent: bool) -> Expected {
    let linear = frame.linear_rgb.as_ref().unwrap();
    let ids = frame.visibility.as_ref().unwrap();
    let index = |i: u32, j: u32| ((y * k + j) * frame.width + x * k + i) as usize;
    let mut sum = [0.0f64; 3];
    let mut used = 0;
    let mut covered = 0;
    for j in 0..k {
        for i in 0..k {
            let s = index(i, j);
            let hit = ids[s] != NO_TRIANGLE;
            covered += usize::from(hit);
            if hit || !transparent {
                used += 1;
                for c in 0..3 {
                    sum[c] += f64::from(linear[s][c]);
                }
            }
        }
    }
    let mean = if used == 0 {
        linear[index(0, 0)]
    } else {
        sum.map(|t| (t / used as f64) as f32)
    };
    // Centre-most: smallest squared distance of the sample centre from the pixel centre,
    // ties to the lower row, then the lower column.
    let centre = f64::from(k) / 2.0;
    let mut best: Option<(f64, u32, u32)> = None;
    for j in 0..k {
        for i in 0..k {
            if ids[index(i, j)] == NO_TRIANGLE {
                continue;
            }
            let d = (f64::from(i) + 0.5 - centre).powi(2) + (f64::from(j) + 0.5 - centre).powi(2);
            if best.is_none_or(|b| (d, j, i) < b) {
                best = Some((d, j, i));
            }
        }
    }
    Expected {
        rgb8: mean.map(|c| (f64::from(c) * 255.0 + 0.5).floor() as u8),
        linear: mean,
        alpha: covered as f32 / (k * k) as f32,
        sample: best.map(|(_, j, i)| index(i, j)),
    }
}

/// Asserts `image` is exactly the box filter of `frame` (its k×-size samples).
fn assert_box_filter(image: &Image, frame: &Frame, k: u32, transparent: bool, what: &str) {
    for y in 0..H {
        for x in 0..W {
            let p = (y * W + x) as usize;
            let e = expected(frame, k, (x, y), transparent);
            assert_eq!(image.rgb8[p], e.rgb8, "{what}: colour at ({x}, {y})");
            assert_eq!(
                image.rgb_linear.as_ref().unwrap()[p],
                e.linear,
                "{what}: ({x}, {y})"
            );
            assert_eq!(
                image.coverage.as_ref().unwrap()[p],
                e.alpha,
                "{what}: alpha ({x}, {y})"
            );
            let (id, depth, normal) = match e.sample {
                Some(s) => (
                    frame.visibility.as_ref().unwrap()[s],
                    frame.depth_view.as_ref().unwrap()[s],
                    frame.normal_world.as_ref().unwrap()[s],
                ),
                None => (NO_TRIANGLE, f32::INFINITY, [0.0; 3]),
            };
            assert_eq!(
                image.triangle_id.as_ref().unwrap()[p],
                id,
                "{what}: id ({x}, {y})"
            );
            assert_eq!(
                image.depth_view.as_ref().unwrap()[p],
                depth,
                "{what}: ({x}, {y})"
            );
            assert_eq!(
                image.normal_world.as_ref().unwrap()[p],
                normal,
                "{what}: ({x}, {y})"
            );
        }
    }
}

#[test]
fn ssaa_is_the_box_filter_of_the_k_times_render() {
    let mut gpu = gpu_or_skip!();
    let scene = teapot(ShadingModel::Phong);
    for k in [2, 3, 4] {
        for transparent in [false, true] {
            let (image, stats) = render_image(&mut gpu, &scene, &request(k, transparent)).unwrap();
            assert_eq!((stats.samples_width, stats.samples_height), (W * k, H * k));
            let frame = common::render(&mut gpu, &scene, &samples_options(k));
            assert_box_filter(&image, &frame, k, transparent, &format!("ssaa {k}"));
            // Deterministic: the same bytes again.
            let (again, _) = render_image(&mut gpu, &scene, &request(k, transparent)).unwrap();
            assert_eq!(image, again, "ssaa {k}: second render differs");
        }
    }
}

#[test]
fn ssaa_matches_the_reference_box_filter() {
    let mut gpu = gpu_or_skip!();
    let k = 2;
    for model in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let scene = teapot(model);
        let what = format!("{model:?} ssaa {k}");
        // The samples agree with the reference (ties explained one by one) ...
        let g = common::render(&mut gpu, &scene, &samples_options(k));
        let r = reference(&scene, &samples_options(k));
        assert_matches_reference(&scene, &g, &r, &what);
        // ... and the filtered image is the reference's samples box-filtered, within
        // 1/255 where no sample of the pixel is such a tie.
        let (image, _) = render_image(&mut gpu, &scene, &request(k, true)).unwrap();
        let (gv, rv) = (
            g.visibility.as_ref().unwrap(),
            r.visibility.as_ref().unwrap(),
        );
        let mut tie_pixels = 0;
        for y in 0..H {
            for x in 0..W {
                let tie = (0..k * k).any(|s| {
                    let i = ((y * k + s / k) * W * k + x * k + s % k) as usize;
                    gv[i] != rv[i]
                });
                if tie {
                    tie_pixels += 1;
                    continue;
                }
                let p = (y * W + x) as usize;
                let e = expected(&r, k, (x, y), true);
                let d = (0..3)
                    .map(|c| image.rgb8[p][c].abs_diff(e.rgb8[c]))
                    .max()
                    .unwrap();
                assert!(
                    d <= 1,
                    "{what}: ({x}, {y}) {:?} vs reference {:?}",
                    image.rgb8[p],
                    e.rgb8
                );
                assert_eq!(
                    image.coverage.as_ref().unwrap()[p],
                    e.alpha,
                    "{what}: alpha"
                );
                let id = e.sample.map_or(NO_TRIANGLE, |s| rv[s]);
                assert_eq!(image.triangle_id.as_ref().unwrap()[p], id, "{what}: id");
            }
        }
        assert!(
            tie_pixels * 200 <= W * H,
            "{what}: {tie_pixels} pixels with tie samples"
        );
    }
}

/// Every plane of two images, bit for bit.
fn assert_same_image(a: &Image, b: &Image, what: &str) {
    assert_eq!(a.rgb8, b.rgb8, "{what}: colour");
    let bits = |v: &Option<Vec<f32>>| {
        v.as_ref()
            .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
    };
    assert_eq!(bits(&a.coverage), bits(&b.coverage), "{what}: alpha");
    assert_eq!(bits(&a.depth_view), bits(&b.depth_view), "{what}: depth");
    assert_eq!(a.normal_world, b.normal_world, "{what}: normals");
    assert_eq!(a.rgb_linear, b.rgb_linear, "{what}: linear colour");
    assert_eq!(a.triangle_id, b.triangle_id, "{what}: triangle ids");
    assert_eq!(a.object_id, b.object_id, "{what}: object ids");
}

/// Scenes whose triangles cross many tile borders, including clipped ones.
fn tile_scenes() -> Vec<(String, Scene)> {
    let mut close = teapot(ShadingModel::Gouraud);
    let c = &mut close.camera;
    c.eye_world = c.target_world + (c.eye_world - c.target_world) * 0.25;
    c.near = 0.05;
    let mut demo = tileshade::scene::demo_scene();
    demo.camera.fov_y_degrees = 30.0;
    vec![
        ("teapot flat".into(), teapot(ShadingModel::Flat)),
        ("teapot close".into(), close),
        ("demo".into(), demo),
    ]
}

#[test]
fn tiled_equals_untiled() {
    let mut gpu = gpu_or_skip!();
    for (name, scene) in tile_scenes() {
        for k in [1, 2, 3] {
            let whole = request(k, true);
            let (a, sa) = render_image(&mut gpu, &scene, &whole).unwrap();
            assert_eq!(sa.tiles, 1);
            for side in [8, 24] {
                let tiled = ImageRequest {
                    tile_side: Some(side),
                    ..whole.clone()
                };
                let (b, sb) = render_image(&mut gpu, &scene, &tiled).unwrap();
                assert_eq!(sb.tiles, W.div_ceil(side) * H.div_ceil(side), "{name}");
                assert_same_image(&a, &b, &format!("{name} ssaa {k} tiles of {side}"));
            }
        }
        common::assert_no_validation_messages(&gpu);
    }
}

#[test]
fn reference_regions_equal_the_whole_image() {
    for (name, scene) in tile_scenes() {
        let whole = request(2, false);
        let mut cpu = tileshade::ReferenceBackend;
        let (a, _) = render_image(&mut cpu, &scene, &whole).unwrap();
        let tiled = ImageRequest {
            tile_side: Some(16),
            ..whole
        };
        let (b, _) = render_image(&mut cpu, &scene, &tiled).unwrap();
        assert_same_image(&a, &b, &name);
    }
}

/// The compute backend with a small frame limit, as a device with little memory would
/// have: images above it must be split into screen tiles on their own.
struct SmallFrames(ComputeBackend);

impl Backend for SmallFrames {
    fn name(&self) -> &'static str {
        "compute (small frames)"
    }

    fn render(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> tileshade::Result<(Frame, RenderStats)> {
        let r = options.frame_region();
        assert!(u64::from(r.width) * u64::from(r.height) <= self.max_frame_pixels());
        Backend::render(&mut self.0, scene, options)
    }

    fn gpu(&self) -> Option<&GpuContext> {
        self.0.gpu()
    }

    fn max_frame_pixels(&self) -> u64 {
        2000
    }
}

#[test]
fn images_beyond_one_frame_are_tiled_automatically() {
    let gpu = gpu_or_skip!();
    let mut small = SmallFrames(gpu);
    let scene = teapot(ShadingModel::Phong);
    let whole = request(2, true);
    let (tiled, stats) = render_image(&mut small, &scene, &whole).unwrap();
    assert!(stats.tiles > 1, "{} tiles", stats.tiles);
    let (a, _) = render_image(&mut small.0, &scene, &whole).unwrap();
    assert_same_image(&a, &tiled, "automatic tiles");
}

#[test]
fn bad_ssaa_and_oversized_images_are_named() {
    let mut gpu = gpu_or_skip!();
    let scene = teapot(ShadingModel::Phong);
    let e = render_image(&mut gpu, &scene, &request(5, false))
        .unwrap_err()
        .to_string();
    assert!(e.contains("--ssaa 5"), "{e}");
    let huge = ImageRequest {
        ssaa: 4,
        ..ImageRequest::new(16384, 16)
    };
    let e = render_image(&mut gpu, &scene, &huge)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("--size 16384x16") && e.contains("--ssaa 4"),
        "{e}"
    );
}
