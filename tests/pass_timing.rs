//! Pass timing: a frame writes a timestamp after every pass only when the options ask for
//! pass times (`RenderOptions::time_passes`; on lavapipe each timestamp costs about
//! 0.1 ms); otherwise it is timed from its first to its last timestamp. Either way it
//! renders the same image.

mod common;

use tileshade::backend::Backend;
use tileshade::{scene, RenderOptions};

const WHOLE_FRAME: &str = "frame";

#[test]
fn compute_frames_time_their_passes_only_when_asked() {
    let mut renderer = gpu_or_skip!();
    let scene = scene::demo_scene();
    let plain = RenderOptions::new(240, 100);
    let timed = RenderOptions {
        time_passes: true,
        ..plain.clone()
    };
    for chunk in [None, Some(97)] {
        renderer.set_max_chunk_triangles(chunk);
        let (frame, stats) = renderer.render(&scene, &plain).expect("frame");
        let (timed_frame, timed_stats) = renderer.render(&scene, &timed).expect("timed frame");
        common::assert_no_validation_messages(&renderer);
        assert!(
            frame.rgba8 == timed_frame.rgba8,
            "{chunk:?}: the images differ"
        );
        let names: Vec<&str> = stats.passes.iter().map(|p| p.name).collect();
        assert_eq!(names, [WHOLE_FRAME], "{chunk:?}");
        assert!(stats.passes[0].nanoseconds > 0.0);
        let timed_names: Vec<&str> = timed_stats.passes.iter().map(|p| p.name).collect();
        for pass in tileshade::raster::COMPUTE_PASSES {
            assert!(
                timed_names.contains(&pass),
                "{chunk:?}: no '{pass}' in {timed_names:?}"
            );
        }
        assert!(!timed_names.contains(&WHOLE_FRAME));
        assert!(timed_stats.passes.iter().all(|p| p.nanoseconds >= 0.0));
        if chunk.is_some() {
            assert!(stats.chunks > 1, "the scene must split into chunks");
        }
    }
}

#[test]
fn graphics_frames_time_draw_and_copy_apart_only_when_asked() {
    let Some(mut renderer) = common::graphics_gpu() else {
        return;
    };
    let scene = scene::demo_scene();
    let plain = RenderOptions::new(240, 100);
    let timed = RenderOptions {
        time_passes: true,
        ..plain.clone()
    };
    let (frame, stats) = Backend::render(&mut renderer, &scene, &plain).expect("frame");
    let (timed_frame, timed_stats) =
        Backend::render(&mut renderer, &scene, &timed).expect("timed frame");
    assert!(frame.rgba8 == timed_frame.rgba8, "the images differ");
    let names: Vec<&str> = stats.passes.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, [WHOLE_FRAME]);
    let timed_names: Vec<&str> = timed_stats.passes.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(timed_names, ["draw", "readback_copy"]);
    assert!(stats.gpu_nanoseconds() > 0.0 && timed_stats.gpu_nanoseconds() > 0.0);
}
