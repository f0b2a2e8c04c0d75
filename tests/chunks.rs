//! Chunked frames: a scene split into chunks of triangles (as the device's buffer limit
//! demands for very large meshes) renders exactly the frame it renders in one piece.

mod common;

use tileshade::scene::{self, ShadingModel};
use tileshade::{ComputeBackend, Scene};

fn whole_and_chunked(
    renderer: &mut ComputeBackend,
    scene: &Scene,
    chunk: u32,
    width: u32,
    height: u32,
) {
    let options = common::all_outputs(width, height);
    renderer.set_max_chunk_triangles(None);
    let (whole, whole_stats) = renderer.render(scene, &options).expect("whole frame");
    renderer.set_max_chunk_triangles(Some(chunk));
    let (chunked, chunked_stats) = renderer.render(scene, &options).expect("chunked frame");
    renderer.set_max_chunk_triangles(None);
    common::assert_no_validation_messages(renderer);
    assert_eq!(whole_stats.chunks, 1);
    let expected_chunks = (scene.triangle_count() as u32).div_ceil(chunk);
    assert_eq!(chunked_stats.chunks, expected_chunks, "chunk count");
    assert_eq!(
        whole.visibility, chunked.visibility,
        "visible triangles differ"
    );
    assert_eq!(whole.coverage, chunked.coverage, "coverage counts differ");
    assert!(whole.rgba8 == chunked.rgba8, "colours differ");
    assert_eq!(
        whole.linear_rgb, chunked.linear_rgb,
        "linear colours differ"
    );
    assert_eq!(whole_stats.pixels_shaded, chunked_stats.pixels_shaded);
    assert_eq!(
        whole_stats.culled_no_pixel_centre,
        chunked_stats.culled_no_pixel_centre
    );
    let covered = whole
        .visibility
        .as_ref()
        .map(|v| v.iter().filter(|&&t| t != tileshade::NO_TRIANGLE).count());
    assert!(covered.unwrap_or(0) > 100, "the scene must cover pixels");
}

#[test]
fn the_demo_in_chunks_is_the_demo() {
    let mut renderer = gpu_or_skip!();
    whole_and_chunked(&mut renderer, &scene::demo_scene(), 97, 240, 100);
}

#[test]
fn every_shading_model_in_chunks() {
    let mut renderer = gpu_or_skip!();
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let (mut s, _) =
            scene::load_mesh_scene(&common::data_path("teapots.obj"), shading, None, 4.0 / 3.0)
                .expect("teapots load");
        s.cull_back_faces = shading == ShadingModel::Gouraud;
        whole_and_chunked(&mut renderer, &s, 500, 160, 120);
        whole_and_chunked(&mut renderer, &s, 301, 64, 48);
    }
}
