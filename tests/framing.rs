//! The automatic camera of a mesh: the rendered model's pixel bounding box fills the
//! requested share of the limiting image dimension within two pixels and is centred
//! within two pixels, for several models, views, fills and aspect ratios; `--up +z`
//! gives exactly the image of the model rotated by hand.

mod common;

use glam::Vec3;
use std::path::Path;
use tileshade::scene::{load_mesh_scene_with, Framing, MeshSceneOptions, UpAxis, View};
use tileshade::{RenderOptions, Scene, NO_TRIANGLE};

fn visibility(scene: &Scene, w: u32, h: u32) -> Vec<u32> {
    let mut options = RenderOptions::new(w, h);
    options.keep_visibility = true;
    tileshade::reference::render(scene, &options)
        .expect("render")
        .visibility
        .expect("visibility")
}

/// `(x_min, x_max, y_min, y_max)` of the covered pixels.
fn covered_box(vis: &[u32], w: u32) -> (u32, u32, u32, u32) {
    let mut b = (u32::MAX, 0, u32::MAX, 0);
    for (i, &t) in vis.iter().enumerate() {
        if t != NO_TRIANGLE {
            let (x, y) = (i as u32 % w, i as u32 / w);
            b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
        }
    }
    b
}

fn scene(path: &Path, aspect: f32, framing: Framing, up: Option<UpAxis>) -> Scene {
    let options = MeshSceneOptions {
        up,
        framing: Some(framing),
        ..MeshSceneOptions::new(aspect)
    };
    load_mesh_scene_with(path, &options)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .0
}

fn assert_fills(path: &Path, w: u32, h: u32, framing: Framing) {
    let s = scene(path, w as f32 / h as f32, framing, None);
    let (x0, x1, y0, y1) = covered_box(&visibility(&s, w, h), w);
    let (bw, bh) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
    let share = (bw / w as f32).max(bh / h as f32);
    let limit = if bw / w as f32 > bh / h as f32 { w } else { h } as f32;
    let what = format!(
        "{} {w}x{h} {framing:?}: box {x0}..{x1} x {y0}..{y1}",
        path.display()
    );
    assert!(
        (share * limit - framing.fill * limit).abs() <= 2.0,
        "{what}: fills {share}, asked {}",
        framing.fill
    );
    // Centred: the margins on both sides differ by at most two pixels.
    let (left, right) = (x0 as i64, (w - 1 - x1) as i64);
    let (top, bottom) = (y0 as i64, (h - 1 - y1) as i64);
    assert!(
        (left - right).abs() <= 2 && (top - bottom).abs() <= 2,
        "{what}: not centred"
    );
}

#[test]
fn projected_box_fills_the_requested_share() {
    let teapot = common::data_path("teapot.obj");
    let bunny = common::data_path("bunny-lowres.obj");
    let spider = common::data_path("spider.obj");
    let views = [
        View::Front,
        View::Back,
        View::Left,
        View::Right,
        View::Top,
        View::Bottom,
        View::Iso,
    ];
    for (k, view) in views.into_iter().enumerate() {
        let framing = Framing::from_flags(Some(0.9), Some(view), None, None, None);
        assert_fills(&teapot, 200, 150, framing);
        assert_fills(&bunny, 120, 200, framing);
        let fill = [0.5, 0.75, 1.0][k % 3];
        assert_fills(&spider, 240, 100, Framing { fill, ..framing });
    }
    assert_fills(&teapot, 160, 160, Framing::default());
    let odd = Framing::from_flags(Some(0.8), None, Some(-130.0), Some(-40.0), Some(70.0));
    assert_fills(&bunny, 300, 120, odd);
}

#[test]
fn up_z_equals_rotating_the_model_by_hand() {
    // The teapot is Y-up; turned by hand so that its up is +Z ((x, y, z) → (x, −z, y)),
    // then loaded with --up +z, it must give the original's image exactly.
    let text = std::fs::read_to_string(common::data_path("teapot.obj")).expect("teapot");
    let mut turned = String::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            let v: Vec<f32> = words.map(|w| w.parse().expect("number")).collect();
            let p = Vec3::new(v[0], -v[2], v[1]);
            turned += &format!("v {:?} {:?} {:?}\n", p.x, p.y, p.z);
        } else {
            turned += line;
            turned += "\n";
        }
    }
    let dir = std::env::temp_dir().join(format!("tileshade-up-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("teapot_zup.obj");
    std::fs::write(&path, turned).unwrap();
    for view in [None, Some(View::Iso), Some(View::Top)] {
        let framing = Framing::from_flags(None, view, None, None, None);
        let original = scene(&common::data_path("teapot.obj"), 1.5, framing, None);
        let by_hand = scene(&path, 1.5, framing, Some(UpAxis::PosZ));
        assert_eq!(original.camera, by_hand.camera, "{view:?}");
        let mut options = RenderOptions::new(120, 80);
        options.keep_visibility = true;
        let a = tileshade::reference::render(&original, &options).expect("render");
        let b = tileshade::reference::render(&by_hand, &options).expect("render");
        assert!(a.visibility == b.visibility, "{view:?}: visibility differs");
        assert!(a.rgba8 == b.rgba8, "{view:?}: colours differ");
        // And without --up the turned model is on its side: a different image.
        let side = scene(&path, 1.5, framing, Some(UpAxis::PosY));
        let c = tileshade::reference::render(&side, &options).expect("render");
        assert!(a.visibility != c.visibility);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_up_axis_turns_that_axis_to_plus_y() {
    for (text, axis) in [
        ("+x", Vec3::X),
        ("-x", -Vec3::X),
        ("+y", Vec3::Y),
        ("-y", -Vec3::Y),
        ("+z", Vec3::Z),
        ("-z", -Vec3::Z),
    ] {
        let up = UpAxis::parse(text).expect(text);
        let m = up.to_y_up();
        assert_eq!(m.transform_vector3(axis), Vec3::Y, "{text}");
        assert!((m.determinant() - 1.0).abs() < 1e-6, "{text}: a rotation");
    }
    assert!(UpAxis::parse("up").is_err());
}
