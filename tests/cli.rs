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
    // Framing flags place the automatic camera of a mesh; a scene file has its own.
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/example.toml");
    for flag in [
        ["--view", "iso"],
        ["--azimuth", "30"],
        ["--elevation", "10"],
        ["--fill", "0.5"],
        ["--up", "+z"],
    ] {
        assert_fails_naming(
            &out(&["--scene", scene, flag[0], flag[1]]),
            &["--scene", flag[0]],
            &out_png,
        );
    }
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
    let dir = scratch_dir("bmp");
    let jpg = dir.join("x.bmp");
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
        "bin_scatter",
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

#[test]
fn bench_peers_skip_a_missing_peer_with_a_note() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("bench-peers");
    let teapot = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/teapot.obj");
    let scene = dir.join("teapot.toml");
    std::fs::write(
        &scene,
        format!(
            "[image]\nwidth = 64\nheight = 48\n\n[camera]\neye = [0, 2, 8]\ntarget = [0, 0.5, 0]\n\
             up = [0, 1, 0]\nfov_y = 40\nnear = 0.5\nfar = 30\n\n[[mesh]]\npath = {:?}\n\
             shading = \"gouraud\"\nmaterial = {{ ambient = [0.1, 0.1, 0.1], diffuse = [0.7, 0.7, 0.7], \
             specular = [0, 0, 0], shininess = 8 }}\n\n[[light]]\nkind = \"point\"\n\
             position = [3, 4, 5]\nattenuation = [1.0, 0.1, 0.0]\n",
            teapot.display().to_string()
        ),
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = tileshade()
        .args([
            "bench",
            "--peers",
            "--frames",
            "1",
            "--no-reference",
            "--no-graphics",
        ])
        .arg("--scene")
        .arg(&scene)
        .arg("--out")
        .arg(&out_dir)
        .env("TILESHADE_PEERS_PYTHON", "/nonexistent")
        .env("TILESHADE_PEERS_F3D", "/nonexistent/f3d")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("pyvista not importable (TILESHADE_PEERS_PYTHON=/nonexistent"),
        "{stdout}"
    );
    assert!(
        stdout.contains("f3d: /nonexistent/f3d not found"),
        "{stdout}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("results.json")).unwrap())
            .unwrap();
    let peers = &json["cases"][0]["peers"];
    assert!(peers["pyvista"].is_null() && peers["f3d"].is_null());
    let notes: Vec<&str> = peers["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n.as_str())
        .collect();
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(notes.iter().all(|n| n.ends_with("skipped")), "{notes:?}");
    // tileshade's own process ran: one cold run and one timed run.
    assert_eq!(peers["tileshade_proc_s"]["samples"], 1);
    assert!(peers["tileshade_proc_cold_s"].as_f64().unwrap() > 0.0);
    assert!(out_dir.join("peers/teapot-tileshade.png").is_file());
    assert!(out_dir.join("peers.png").is_file());
    assert!(out_dir.join("machine.txt").is_file());
    let key = json["cases"][0]["spec_key"].as_str().unwrap();
    assert_eq!(
        key,
        "models=gouraud lights=1 att=1 spec=0 cue=0 affine=0 cull=0 reuse=0"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn keep_back_faces_renders_the_same_image_without_the_cull() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("keep-back-faces");
    let mesh = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bunny-lowres.obj");
    let run = |name: &str, extra: &[&str]| {
        let png = dir.join(name);
        let out = tileshade()
            .arg("render")
            .arg(&mesh)
            .args(["--size", "160x120", "--stats"])
            .args(extra)
            .arg("-o")
            .arg(&png)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        let stats = String::from_utf8_lossy(&out.stdout).to_string();
        (std::fs::read(&png).unwrap(), stats)
    };
    let (culled, culled_stats) = run("auto.png", &[]);
    let (kept, kept_stats) = run("kept.png", &["--keep-back-faces"]);
    let note = "back faces: culled, none can be seen";
    assert!(
        culled_stats.contains(note),
        "the closed bunny's back faces: {culled_stats}"
    );
    assert!(
        !kept_stats.contains(note),
        "--keep-back-faces still culled: {kept_stats}"
    );
    assert!(culled == kept, "--keep-back-faces changed the image");
    let both = tileshade()
        .arg("render")
        .arg(&mesh)
        .args(["--keep-back-faces", "--cull-back-faces", "-o"])
        .arg(dir.join("both.png"))
        .output()
        .unwrap();
    assert_fails_naming(
        &both,
        &["--keep-back-faces", "--cull-back-faces"],
        &dir.join("both.png"),
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
