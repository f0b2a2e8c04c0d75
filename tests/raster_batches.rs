//! Raster's workgroups take one batch of tiles each (a GPU's way) or, on a CPU device, batch
//! after batch from a shared counter while their loop budget lasts (`SPEC_GRAB_RASTER_BATCHES`,
//! with bin_scan launching only the workgroups that budget needs). Which workgroup rasterizes
//! a tile must not show: the two ways give the same bytes, visible ids, coverage counts and
//! statistics, on frames of one workgroup's worth of tiles and of many, shaded in raster or in
//! shade, in one chunk or several.

mod common;

use common::*;
use tileshade::{ComputeBackend, Frame, FrameStats, RenderOptions, Scene, ShadingModel};

fn frame_with(
    r: &mut ComputeBackend,
    scene: &Scene,
    options: &RenderOptions,
    grab: bool,
) -> (Frame, FrameStats) {
    render_with_stats(
        r,
        scene,
        &RenderOptions {
            grab_raster_batches: Some(grab),
            ..options.clone()
        },
    )
}

fn assert_same(r: &mut ComputeBackend, scene: &Scene, options: RenderOptions, what: &str) {
    let (one, one_stats) = frame_with(r, scene, &options, false);
    let (grabbed, grabbed_stats) = frame_with(r, scene, &options, true);
    assert!(
        one_stats.pixels_shaded > 0,
        "{what}: nothing covered, nothing compared"
    );
    assert_eq!(one.rgba8, grabbed.rgba8, "{what}: colours differ");
    assert_eq!(
        one.visibility, grabbed.visibility,
        "{what}: visible ids differ"
    );
    assert_eq!(
        one.coverage, grabbed.coverage,
        "{what}: coverage counts differ"
    );
    // (Not the entries passed over by depth level: that count follows the order of a tile's
    // list, which the two cores' atomics in setup decide.)
    assert_eq!(
        (
            one_stats.pixels_shaded,
            one_stats.tiles_touched,
            one_stats.tile_list_entries,
            one_stats.chunks,
        ),
        (
            grabbed_stats.pixels_shaded,
            grabbed_stats.tiles_touched,
            grabbed_stats.tile_list_entries,
            grabbed_stats.chunks,
        ),
        "{what}: statistics differ"
    );
}

#[test]
fn small_frames_every_model() {
    let mut r = gpu_or_skip!();
    for model in MODELS {
        let s = mesh_scene(&data_path("teapot.obj"), model, 96, 72);
        assert_same(
            &mut r,
            &s,
            RenderOptions::new(96, 72),
            &format!("teapot {model:?}"),
        );
        // Shade as its own pass, and raster counting every covering triangle.
        let timed = RenderOptions {
            time_passes: true,
            keep_visibility: true,
            ..RenderOptions::new(96, 72)
        };
        assert_same(&mut r, &s, timed, &format!("teapot {model:?} timed"));
        let counted = RenderOptions {
            count_coverage: true,
            keep_visibility: true,
            ..RenderOptions::new(96, 72)
        };
        assert_same(&mut r, &s, counted, &format!("teapot {model:?} coverage"));
    }
}

/// The low-resolution bunny at 1280×960: some 5,000 active tiles, several times one
/// workgroup's loop budget, so that several workgroups each take many batches; and the same
/// frame in chunks (raster runs once a chunk, each time from batch 0).
#[test]
fn frames_of_many_workgroups() {
    let mut r = gpu_or_skip!();
    let (w, h) = (1280, 960);
    for model in [ShadingModel::Flat, ShadingModel::Phong] {
        let bunny = mesh_scene(&data_path("bunny-lowres.obj"), model, w, h);
        let options = RenderOptions {
            keep_visibility: true,
            ..RenderOptions::new(w, h)
        };
        let (_, stats) = frame_with(&mut r, &bunny, &options, true);
        let units = stats.tile_list_entries + 16 * stats.tiles_touched;
        assert!(
            units > 3 * 16_000,
            "{} entries in {} tiles: within a few workgroups' budget",
            stats.tile_list_entries,
            stats.tiles_touched
        );
        assert_same(&mut r, &bunny, options.clone(), &format!("bunny {model:?}"));
        r.set_max_chunk_triangles(Some(1000));
        let (_, chunked) = frame_with(&mut r, &bunny, &options, true);
        assert_eq!(chunked.chunks, 4, "bunny {model:?}: chunks");
        assert_same(
            &mut r,
            &bunny,
            options,
            &format!("bunny {model:?} in chunks"),
        );
        r.set_max_chunk_triangles(None);
    }
}
