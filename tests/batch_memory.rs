//! Memory stays flat over a long batch: 500 frames of changing scenes (three meshes,
//! two image sizes, one to four views each, through `render` and `render_views`) in one
//! process, the resident set size after a warm-up growing by less than a small bound.
//! Alone in its test binary so that no other test's allocations count.

mod common;

use common::{data_path, mesh_scene};
use tileshade::scene::{frame_camera, shapes::uv_sphere, Framing};
use tileshade::{Backend, Camera, RenderOptions, Scene, ShadingModel};

/// Frames of the whole run and of the warm-up.
const FRAMES: usize = 500;
const WARM_UP: usize = 100;
/// Most the resident set may grow after the warm-up.
const MAX_GROWTH_KIB: u64 = 4096;

/// The resident set size of this process (`VmRSS` of /proc/self/status).
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

/// `n` cameras around `scene` for an image of `aspect`.
fn cameras(scene: &Scene, aspect: f32, n: usize) -> Vec<Camera> {
    (0..n)
        .map(|i| {
            let framing = Framing {
                azimuth_degrees: 360.0 * i as f32 / n as f32,
                ..Framing::default()
            };
            frame_camera(&scene.instances, aspect, &framing).expect("camera")
        })
        .collect()
}

#[test]
#[cfg(target_os = "linux")]
fn memory_stays_flat_over_500_frames_of_changing_scenes() {
    let mut renderer = gpu_or_skip!();
    let mut sphere = mesh_scene(&data_path("teapot.obj"), ShadingModel::Flat, 64, 64);
    sphere.instances[0].mesh = uv_sphere(1.0, 24, 12);
    let scenes = [
        mesh_scene(&data_path("teapot.obj"), ShadingModel::Phong, 64, 64),
        mesh_scene(
            &data_path("bunny-lowres.obj"),
            ShadingModel::Gouraud,
            64,
            64,
        ),
        sphere,
    ];
    let sizes = [(64, 64), (80, 48)];
    let (mut frames, mut round) = (0, 0);
    let (mut baseline, mut peak) = (0, 0);
    while frames < FRAMES {
        let scene = &scenes[round % scenes.len()];
        let (w, h) = sizes[(round / scenes.len()) % sizes.len()];
        let options = RenderOptions::new(w, h);
        let views = cameras(scene, w as f32 / h as f32, 1 + round % 4);
        if round % 2 == 0 {
            renderer
                .render_views(scene, &views, &options, &mut |outcome| {
                    assert!(outcome.validation.is_empty(), "{:?}", outcome.validation);
                    outcome.result.map(|_| ())
                })
                .expect("views render");
        } else {
            for camera in &views {
                let one = Scene {
                    camera: *camera,
                    ..scene.clone()
                };
                renderer.render(&one, &options).expect("frame renders");
            }
        }
        let before = frames;
        frames += views.len();
        if before < WARM_UP && frames >= WARM_UP {
            baseline = rss_kib();
        }
        peak = peak.max(rss_kib());
        round += 1;
    }
    common::assert_no_validation_messages(&renderer);
    let end = rss_kib();
    eprintln!(
        "RSS after {WARM_UP} frames {baseline} KiB, after {frames} frames {end} KiB, \
         peak {peak} KiB"
    );
    assert!(
        peak.saturating_sub(baseline) < MAX_GROWTH_KIB,
        "RSS grew from {baseline} KiB (frame {WARM_UP}) to a peak of {peak} KiB over \
         {frames} frames"
    );
}
