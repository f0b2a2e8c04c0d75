//! The `tileshade` command as a user runs it: bad input gives a clear error naming the
//! flag, file or line, a non-zero exit and no output file; the same scene renders to the
//! same bytes whatever lavapipe's thread count.

mod common;

use common::cli::{assert_fails_naming, have_vulkan, scratch_dir, stderr, tileshade};
use std::path::Path;

#[test]
fn bad_flags_are_named_and_leave_no_file() {
    let dir = scratch_dir("flags");
    let out_png = dir.join("out.png");
    let out = |args: &[&str]| {
        let mut cmd = tileshade();
        cmd.arg("render").args(args).arg("-o").arg(&out_png);
        cmd.output().unwrap()
    };
    assert_fails_naming(&out(&["--size", "0x0"]), &["--size"], &out_png);
    assert_fails_naming(&out(&["--size", "12"]), &["--size"], &out_png);
    assert_fails_naming(&out(&["--fov", "-10"]), &["--fov"], &out_png);
    assert_fails_naming(&out(&["--fov", "180"]), &["--fov"], &out_png);
    assert_fails_naming(&out(&["--shading", "toon"]), &["--shading"], &out_png);
    assert_fails_naming(&out(&["--eye", "1,2"]), &["--eye"], &out_png);
    assert_fails_naming(
        &out(&["--crease-angle", "400"]),
        &["--crease-angle"],
        &out_png,
    );
    assert_fails_naming(&out(&["--size", "100000x10"]), &["--size"], &out_png);
    let missing = dir.join("missing.obj");
    assert_fails_naming(
        &out(&[missing.to_str().unwrap()]),
        &["missing.obj"],
        &out_png,
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_output_paths_are_named() {
    let out = tileshade()
        .args(["render", "-o", "/no/such/folder/x.png"])
        .output()
        .unwrap();
    assert_fails_naming(
        &out,
        &["--output /no/such/folder/x.png"],
        Path::new("/no/such/folder/x.png"),
    );
    let dir = scratch_dir("jpg");
    let jpg = dir.join("x.jpg");
    let out = tileshade()
        .args(["render", "-o"])
        .arg(&jpg)
        .output()
        .unwrap();
    assert_fails_naming(&out, &[".png"], &jpg);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_scene_files_name_the_line_and_key() {
    let dir = scratch_dir("toml");
    let out_png = dir.join("out.png");
    let cases = [
        ("near_far.toml", "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nnear = 10\nfar = 1\n[[mesh]]\nsphere = {}\n", "camera."),
        ("unknown.toml", "[[mesh]]\nsphere = {}\ncolour = 3\n", "colour"),
        ("attenuation.toml", "[[mesh]]\nsphere = {}\n[[light]]\nkind = \"point\"\nposition = [0, 0, 5]\nattenuation = [0, 0, 0]\n", "attenuation"),
        ("syntax.toml", "[[mesh]\nsphere = {}\n", "syntax.toml:1"),
    ];
    for (name, text, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = tileshade()
            .arg("render")
            .arg("--scene")
            .arg(&path)
            .arg("-o")
            .arg(&out_png)
            .output()
            .unwrap();
        assert_fails_naming(&out, &[needle], &out_png);
        assert!(
            stderr(&out).contains(name),
            "the error names the file: {}",
            stderr(&out)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn malformed_obj_names_file_and_line() {
    let dir = scratch_dir("obj");
    let out_png = dir.join("out.png");
    let obj = dir.join("broken.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let out = tileshade()
        .arg("render")
        .arg(&obj)
        .arg("-o")
        .arg(&out_png)
        .output()
        .unwrap();
    assert_fails_naming(&out, &["broken.obj:4"], &out_png);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn render_bytes(dir: &Path, args: &[&str], threads: &str) -> Vec<u8> {
    let out_png = dir.join(format!("t{threads}.png"));
    let out = tileshade()
        .arg("render")
        .args(args)
        .arg("-o")
        .arg(&out_png)
        .env("LP_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(out.status.success(), "render failed: {}", stderr(&out));
    std::fs::read(&out_png).unwrap()
}

#[test]
fn same_bytes_for_any_thread_count() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("determinism");
    let bunny = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/bunny-lowres.obj");
    for args in [
        vec!["--size", "320x140"],
        vec![bunny, "--size", "200x150", "--shading", "gouraud"],
    ] {
        let one = render_bytes(&dir, &args, "1");
        assert!(!one.is_empty());
        for threads in ["2", "4"] {
            assert!(
                one == render_bytes(&dir, &args, threads),
                "LP_NUM_THREADS={threads} changed the image"
            );
        }
        assert!(
            one == render_bytes(&dir, &args, "1"),
            "a repeated run changed the image"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn demo_renders_a_png_of_the_requested_size() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("demo");
    let out_png = dir.join("demo.png");
    let out = tileshade()
        .args(["render", "--size", "240x100", "--stats", "--validation"])
        .arg("-o")
        .arg(&out_png)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let stats = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "vertex",
        "setup",
        "bin_count",
        "raster",
        "shade",
        "triangles:",
        "pixels shaded:",
    ] {
        assert!(stats.contains(needle), "--stats prints '{needle}': {stats}");
    }
    let img = image::open(&out_png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (240, 100));
    std::fs::remove_dir_all(&dir).unwrap();
}
