//! Every mesh we have loads and renders on the GPU: finite colours, something covered.
//! Also: rendering is deterministic.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use tileshade::{RenderOptions, ShadingModel, NO_TRIANGLE};

const W: u32 = 160;
const H: u32 = 120;

fn obj_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")))
        .collect();
    files.sort();
    files
}

fn render_file(r: &mut tileshade::ComputeBackend, path: &Path, shading: ShadingModel) {
    let started = std::time::Instant::now();
    let s = mesh_scene(path, shading, W, H);
    let options = RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(W, H)
    };
    let f = render(r, &s, &options);
    let linear = f.linear_rgb.as_ref().unwrap();
    let bad = linear
        .iter()
        .position(|c| c.iter().any(|v| !v.is_finite() || !(0.0..=1.0).contains(v)));
    assert!(
        bad.is_none(),
        "{}: bad colour {:?}",
        path.display(),
        bad.map(|i| linear[i])
    );
    let covered = f
        .visibility
        .as_ref()
        .unwrap()
        .iter()
        .filter(|&&id| id != NO_TRIANGLE)
        .count();
    assert!(covered > 0, "{}: no pixel covered", path.display());
    eprintln!(
        "{} ({shading:?}): {} triangles, {covered} pixels covered, {:.2?}",
        path.display(),
        s.triangle_count(),
        started.elapsed()
    );
}

#[test]
fn every_test_data_mesh_renders() {
    let mut r = gpu_or_skip!();
    let files = obj_files(&data_path(""));
    assert!(files.len() >= 5, "{files:?}");
    for path in files {
        for shading in [
            ShadingModel::Flat,
            ShadingModel::Gouraud,
            ShadingModel::Phong,
        ] {
            render_file(&mut r, &path, shading);
        }
    }
}

#[test]
fn every_shared_mesh_renders() {
    let Some(dir) = shared_meshes_dir() else {
        eprintln!("skipping: ../shared/meshes does not exist");
        return;
    };
    let mut r = gpu_or_skip!();
    for path in obj_files(&dir) {
        render_file(&mut r, &path, ShadingModel::Phong);
    }
}

#[test]
fn rendering_is_deterministic() {
    let mut r = gpu_or_skip!();
    let options = RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        count_coverage: true,
        ..RenderOptions::new(W, H)
    };
    // Overlapping instances (depth ties between the teapots' coincident parts), several
    // materials, all three shading models.
    let mut scenes = vec![tileshade::scene::demo_scene()];
    scenes.push(mesh_scene(
        &data_path("teapots.obj"),
        ShadingModel::Gouraud,
        W,
        H,
    ));
    scenes.push(mesh_scene(
        &data_path("spider.obj"),
        ShadingModel::Flat,
        W,
        H,
    ));
    for s in &scenes {
        let first = render(&mut r, s, &options);
        let again = render(&mut r, s, &options);
        assert_eq!(
            first.rgba8, again.rgba8,
            "same renderer, second frame differs"
        );
        assert_eq!(first, again);
        let mut fresh = gpu_or_skip!();
        let third = render(&mut fresh, s, &options);
        assert_eq!(first, third, "a second renderer gives a different frame");
    }
}
