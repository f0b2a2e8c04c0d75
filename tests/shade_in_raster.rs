//! A one-chunk colour frame is shaded by raster itself (`SPEC_SHADE_IN_RASTER`: no
//! visibility store and load, no shade launch); a frame timed pass by pass, or one that
//! keeps its linear colours, runs shade as its own pass. The image must be the same bytes
//! either way, for every shading model and every feature shade has: several lights with
//! attenuation and specular, depth cue, vertex colours, checker maps, scanline polygons,
//! an orthographic camera, back-face culling and a render region. Likewise with each pixel's
//! triangle read once for a run of rows and read in every row (`SPEC_REUSE_ROW_TRIANGLES`).

mod common;

use common::*;
use glam::Vec3;
use tileshade::frame::{Frame, Region};
use tileshade::scene::{Checker, MaterialMaps, PolygonMode};
use tileshade::{ComputeBackend, DepthCue, RenderOptions, Scene, ShadingModel};

const SIZE: (u32, u32) = (96, 72);

/// The RGBA8 image of `scene` with shade inside raster (the default for a colour frame),
/// checked against the same frame with shade as its own pass: timed pass by pass (the
/// active tiles only) and keeping its linear colours (every tile of the image). Returns the
/// fused frame.
fn assert_same_bytes(
    r: &mut ComputeBackend,
    scene: &Scene,
    options: RenderOptions,
    what: &str,
) -> Frame {
    let mut frame = |options: RenderOptions| {
        let (frame, _stats) = r
            .render(scene, &options)
            .unwrap_or_else(|e| panic!("{what}: render failed: {e}"));
        assert_no_validation_messages(r);
        frame
    };
    let fused = frame(options.clone());
    let timed = frame(RenderOptions {
        time_passes: true,
        ..options.clone()
    });
    let linear = frame(RenderOptions {
        keep_linear: true,
        ..options.clone()
    });
    // Each pixel's triangle read once for a run of rows, and read in every row, in raster
    // and in shade (SPEC_REUSE_ROW_TRIANGLES; the default picks one by triangle size).
    for reuse in [false, true] {
        let fused_reuse = frame(RenderOptions {
            reuse_row_triangles: Some(reuse),
            ..options.clone()
        });
        assert_eq!(
            fused.rgba8, fused_reuse.rgba8,
            "{what}: row reuse {reuse} in raster differs"
        );
        let timed_reuse = frame(RenderOptions {
            reuse_row_triangles: Some(reuse),
            time_passes: true,
            ..options.clone()
        });
        assert_eq!(
            fused.rgba8, timed_reuse.rgba8,
            "{what}: row reuse {reuse} in shade differs"
        );
    }
    assert_eq!(
        fused.rgba8, timed.rgba8,
        "{what}: differs from shade as a pass"
    );
    assert_eq!(
        fused.rgba8, linear.rgba8,
        "{what}: differs from shade over every tile"
    );
    let background = fused
        .rgba8
        .chunks(4)
        .filter(|p| p[..3] == fused.rgba8[..3])
        .count();
    let pixels = fused.rgba8.len() / 4;
    assert!(
        background > 0 && background < pixels,
        "{what}: {background} of {pixels} pixels are background: nothing to compare"
    );
    fused
}

fn lit(mut scene: Scene) -> Scene {
    scene.lights = vec![
        point_light(
            Vec3::new(2.0, 3.0, 4.0),
            Vec3::new(1.2, 1.1, 1.0),
            [1.0, 0.05, 0.01],
        ),
        directional_light(Vec3::new(-1.0, -0.5, -1.0), Vec3::new(0.2, 0.3, 0.6)),
    ];
    for m in &mut scene.materials {
        m.specular = Vec3::splat(0.5);
        m.shininess = 20.0;
    }
    scene.ambient = Vec3::splat(0.2);
    scene.background = Vec3::new(0.1, 0.1, 0.15);
    scene
}

fn options() -> RenderOptions {
    RenderOptions::new(SIZE.0, SIZE.1)
}

#[test]
fn every_shading_model_with_lights_and_depth_cue() {
    let mut r = gpu_or_skip!();
    for model in MODELS {
        let mut s = lit(mesh_scene(&data_path("teapot.obj"), model, SIZE.0, SIZE.1));
        assert_same_bytes(&mut r, &s, options(), &format!("teapot {model:?}"));
        s.depth_cue = Some(DepthCue {
            front: 2.0,
            back: 12.0,
            scale_front: 1.0,
            scale_back: 0.2,
            color: Vec3::new(0.5, 0.5, 0.6),
        });
        assert_same_bytes(
            &mut r,
            &s,
            options(),
            &format!("teapot {model:?} depth cue"),
        );
    }
}

#[test]
fn vertex_colours_checker_maps_and_scanline_polygons() {
    let mut r = gpu_or_skip!();
    for model in MODELS {
        let s = lit(mesh_scene(
            &data_path("mesh_with_colors.off"),
            model,
            SIZE.0,
            SIZE.1,
        ));
        assert_same_bytes(&mut r, &s, options(), &format!("vertex colours {model:?}"));

        let mut s = lit(mesh_scene(&data_path("teapot.obj"), model, SIZE.0, SIZE.1));
        s.materials[0].maps = MaterialMaps {
            checker: Some(Checker {
                size: 0.25,
                colors: [Vec3::new(0.9, 0.2, 0.1), Vec3::new(0.1, 0.3, 0.8)],
            }),
            ..MaterialMaps::default()
        };
        assert_same_bytes(&mut r, &s, options(), &format!("checker {model:?}"));

        let mut s = lit(mesh_scene(&data_path("ship.obj"), model, SIZE.0, SIZE.1));
        for instance in &mut s.instances {
            if let Some(p) = instance.mesh.polygons.as_mut() {
                p.mode = PolygonMode::Scanline;
            }
        }
        assert_same_bytes(&mut r, &s, options(), &format!("scanline ship {model:?}"));
    }
}

#[test]
fn orthographic_culled_and_a_region() {
    let mut r = gpu_or_skip!();
    let base = lit(mesh_scene(
        &data_path("bunny-lowres.obj"),
        ShadingModel::Phong,
        SIZE.0,
        SIZE.1,
    ));
    let mut ortho = base.clone();
    ortho.camera.ortho_height = Some(0.25);
    assert_same_bytes(&mut r, &ortho, options(), "orthographic");
    let mut culled = base.clone();
    culled.cull_back_faces = true;
    assert_same_bytes(&mut r, &culled, options(), "back faces culled");
    let region = RenderOptions {
        region: Some(Region {
            x: 20,
            y: 16,
            width: 40,
            height: 40,
        }),
        ..options()
    };
    assert_same_bytes(&mut r, &base, region, "region");
}

/// Images whose width and height are not multiples of the tile: the last column and row of
/// tiles are cut by the image's edge, where the shading raster (which writes its colours tile
/// by tile, `place_tile_columns`) has columns and rows that are not the image's. The view is
/// zoomed in so that the teapot crosses the image's last row and column.
#[test]
fn images_cut_through_their_edge_tiles() {
    let mut r = gpu_or_skip!();
    for (width, height) in [(93, 67), (37, 23), (12, 9)] {
        let mut s = lit(mesh_scene(
            &data_path("teapot.obj"),
            ShadingModel::Phong,
            width,
            height,
        ));
        s.camera.fov_y_degrees /= 2.5;
        let what = format!("teapot at {width}x{height}");
        let frame = assert_same_bytes(&mut r, &s, RenderOptions::new(width, height), &what);
        let background = &frame.rgba8[..4];
        let (w, h) = (width as usize, height as usize);
        let drawn = |p: usize| &frame.rgba8[4 * p..4 * p + 4] != background;
        assert!(
            ((h - 1) * w..h * w).any(drawn),
            "{what}: nothing drawn in the last row"
        );
        assert!(
            (0..h).map(|y| y * w + w - 1).any(drawn),
            "{what}: nothing drawn in the last column"
        );
    }
}
