//! A frame of one chunk builds the pipelines it records together before recording
//! (`KernelCache::prepare`, on a thread each): the list it prepares must be exactly what
//! recording then asks for, or recording would build the missing ones one after another
//! (more pipelines than the frame's passes) and the prepared extras would be waste. Vertex,
//! setup, clip, bin_scan, bin_scatter and raster are six pipelines; a frame that runs shade
//! as a pass of its own has a seventh, and raster without shade inside it is another
//! specialization of raster. A second frame of the same scene builds nothing.

mod common;

use common::*;
use tileshade::scene::demo_scene;
use tileshade::RenderOptions;

#[test]
fn a_frame_builds_exactly_the_pipelines_it_records_and_a_second_frame_none() {
    let mut r = gpu_or_skip!();
    // Three spheres, flat, Gouraud and Phong: shade's every model.
    let scene = demo_scene();
    let options = RenderOptions::new(64, 48);
    assert_eq!(r.pipeline_count(), 0);

    let first = render(&mut r, &scene, &options);
    assert_eq!(
        r.pipeline_count(),
        6,
        "a colour frame: its six passes' pipelines"
    );
    let again = render(&mut r, &scene, &options);
    assert_eq!(r.pipeline_count(), 6, "the same frame again builds nothing");
    assert_eq!(first.rgba8, again.rgba8);

    // Shade as its own pass (timed pass by pass): shade, and raster without shade inside.
    let timed = RenderOptions {
        time_passes: true,
        ..options.clone()
    };
    let passes = render(&mut r, &scene, &timed);
    assert_eq!(r.pipeline_count(), 8, "shade and an unshading raster added");
    assert_eq!(first.rgba8, passes.rgba8);
    render(&mut r, &scene, &timed);
    assert_eq!(r.pipeline_count(), 8);
    assert_no_validation_messages(&r);
}
