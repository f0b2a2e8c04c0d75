//! Stress suite, bad input end to end: the `tileshade` command given malformed OBJ files,
//! bad scene files and bad device/backend flags fails with a non-zero exit, an error
//! naming the file and line (or the flag), no panic and no output file; odd but valid
//! files (non-UTF-8 names, a missing MTL, Windows texture paths) render.
//!
//! tests/cli.rs covers the other flags, near >= far, unknown mesh keys, zero attenuation,
//! TOML syntax errors and out-of-range face indices; src/scene/obj.rs unit-tests the
//! loader itself on many of these files.

mod common;

use common::cli::{assert_fails_naming, have_vulkan, scratch_dir, stderr, tileshade};
use std::path::Path;
use std::process::Output;

/// `tileshade render MESH -o OUT --size 64x48` (on the reference backend without Vulkan).
fn render_mesh(mesh: &Path, out_png: &Path) -> Output {
    let mut cmd = tileshade();
    cmd.arg("render")
        .arg(mesh)
        .arg("-o")
        .arg(out_png)
        .args(["--size", "64x48"]);
    if !have_vulkan() {
        cmd.args(["--backend", "reference"]);
    }
    cmd.output().unwrap()
}

fn render_scene(scene: &Path, out_png: &Path) -> Output {
    tileshade()
        .arg("render")
        .arg("--scene")
        .arg(scene)
        .arg("-o")
        .arg(out_png)
        .output()
        .unwrap()
}

/// Asserts the render succeeded and wrote a 64x48 PNG with some lit (non-background) pixel.
fn assert_renders(out: &Output, out_png: &Path) -> String {
    let err = stderr(out);
    assert!(out.status.success(), "render failed: {err}");
    assert!(!err.contains("panicked"), "no panics: {err}");
    let img = image::open(out_png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (64, 48));
    let corner = *img.get_pixel(0, 0);
    assert!(
        img.pixels().any(|p| *p != corner),
        "the mesh should be visible (every pixel equals the corner)"
    );
    err
}

const TRIANGLE: &str = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\n";

#[test]
fn malformed_obj_files_name_file_and_line() {
    let dir = scratch_dir("obj");
    let out_png = dir.join("out.png");
    let cases: [(&str, &[u8], &[&str]); 7] = [
        // Cut in the middle of a vertex line (no trailing newline).
        (
            "cut_vertex.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0.5 0.",
            &["cut_vertex.obj:5", "vertex has 2 numbers"],
        ),
        // Cut in the middle of a face line.
        (
            "cut_face.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2",
            &["cut_face.obj:4", "face has 2 vertices"],
        ),
        // Cut in the middle of a number.
        (
            "cut_number.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1e",
            &["cut_number.obj:5"],
        ),
        (
            "nan.obj",
            b"v 0 0 0\nv 1 NaN 0\nv 0 1 0\nf 1 2 3\n",
            &["nan.obj:2", "not finite"],
        ),
        (
            "inf.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n",
            &["inf.obj:3", "not finite"],
        ),
        // Overflows f32 to infinity.
        (
            "huge.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1e39\nf 1 2 3\n",
            &["huge.obj:4", "not finite"],
        ),
        ("empty.obj", b"", &["empty.obj", "empty"]),
    ];
    for (name, contents, needles) in cases {
        let obj = dir.join(name);
        std::fs::write(&obj, contents).unwrap();
        let out = render_mesh(&obj, &out_png);
        assert_fails_naming(&out, needles, &out_png);
    }
    // Blank lines and comments only count as empty too.
    let blank = dir.join("blank.obj");
    std::fs::write(&blank, "\n   \n\t\n").unwrap();
    assert_fails_naming(&render_mesh(&blank, &out_png), &["blank.obj"], &out_png);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn directory_or_unreadable_mesh_is_named() {
    let dir = scratch_dir("unreadable");
    let out_png = dir.join("out.png");
    let folder = dir.join("folder.obj");
    std::fs::create_dir_all(&folder).unwrap();
    assert_fails_naming(&render_mesh(&folder, &out_png), &["folder.obj"], &out_png);

    let locked = dir.join("locked.obj");
    std::fs::write(&locked, format!("{TRIANGLE}f 1 2 3\n")).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).unwrap();
        if std::fs::read(&locked).is_ok() {
            eprintln!("skipping the chmod 000 case: the file is still readable (root?)");
        } else {
            assert_fails_naming(&render_mesh(&locked, &out_png), &["locked.obj"], &out_png);
        }
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o644)).unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn non_utf8_names_render() {
    let dir = scratch_dir("utf8");
    let out_png = dir.join("out.png");
    std::fs::write(
        dir.join("odd.mtl"),
        b"newmtl r\xe9d\xff\nKd 0.9 0.2 0.2\nKa 0.9 0.2 0.2\n",
    )
    .unwrap();
    let mut obj = b"mtllib odd.mtl\no obj\xc3\x28\xfe\ng grp\x80\nusemtl r\xe9d\xff\n".to_vec();
    obj.extend_from_slice(format!("{TRIANGLE}f 1 2 3\n").as_bytes());
    let path = dir.join("odd.obj");
    std::fs::write(&path, obj).unwrap();
    let err = assert_renders(&render_mesh(&path, &out_png), &out_png);
    assert!(err.contains("not UTF-8"), "a warning says so: {err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_mtl_renders_with_a_warning_naming_it() {
    let dir = scratch_dir("nomtl");
    let out_png = dir.join("out.png");
    let path = dir.join("nomtl.obj");
    std::fs::write(
        &path,
        format!("mtllib gone_away.mtl\n{TRIANGLE}usemtl x\nf 1 2 3\n"),
    )
    .unwrap();
    let err = assert_renders(&render_mesh(&path, &out_png), &out_png);
    assert!(
        err.contains("warning") && err.contains("gone_away.mtl") && err.contains("nomtl.obj"),
        "a warning names the OBJ and the missing MTL: {err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn windows_texture_paths_render() {
    let dir = scratch_dir("texture");
    let out_png = dir.join("out.png");
    std::fs::write(
        dir.join("tex.mtl"),
        "newmtl wood\nKd 0.6 0.4 0.2\nmap_Kd .\\tex.jpg\nmap_Bump -bm 0.5 C:\\no\\such\\bump.png\nmap_Ks \n",
    )
    .unwrap();
    let path = dir.join("tex.obj");
    std::fs::write(
        &path,
        format!("mtllib tex.mtl\n{TRIANGLE}usemtl wood\nf 1 2 3\n"),
    )
    .unwrap();
    assert_renders(&render_mesh(&path, &out_png), &out_png);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_scene_values_name_file_line_and_key() {
    let dir = scratch_dir("toml");
    let out_png = dir.join("out.png");
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "negative_fov.toml",
            "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nfov_y = -30\n[[mesh]]\nsphere = {}\n",
            &["negative_fov.toml:4", "fov_y"],
        ),
        (
            "zero_width.toml",
            "[image]\nwidth = 0\nheight = 100\n[[mesh]]\nsphere = {}\n",
            &["zero_width.toml:2", "width"],
        ),
        (
            "negative_width.toml",
            "[image]\nwidth = -5\nheight = 100\n[[mesh]]\nsphere = {}\n",
            &["negative_width.toml:2", "width"],
        ),
        (
            "light_key.toml",
            "[[mesh]]\nsphere = {}\n[[light]]\nkind = \"point\"\nposition = [0, 0, 5]\nbrightness = 2\n",
            &["light_key.toml:6", "brightness"],
        ),
        (
            "light_type.toml",
            "[[mesh]]\nsphere = {}\n\n[[light]]\nkind = \"point\"\nposition = \"up\"\n",
            &["light_type.toml:6", "position"],
        ),
        (
            "ambient_type.toml",
            "ambient = \"bright\"\n[[mesh]]\nsphere = {}\n",
            &["ambient_type.toml:1", "ambient"],
        ),
    ];
    for (name, text, needles) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        assert_fails_naming(&render_scene(&path, &out_png), needles, &out_png);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_device_and_backend_flags_are_named() {
    let dir = scratch_dir("device");
    let out_png = dir.join("out.png");
    let out = tileshade()
        .args(["render", "--size", "32x32", "--device", "99", "-o"])
        .arg(&out_png)
        .env_remove("TILESHADE_DEVICE")
        .output()
        .unwrap();
    assert_fails_naming(&out, &["--device 99"], &out_png);
    if have_vulkan() {
        // Only a machine with Vulkan can list its devices.
        let devices = tileshade::gpu::list_devices().unwrap();
        let err = stderr(&out);
        for d in &devices {
            assert!(err.contains(&d.name), "lists device '{}': {err}", d.name);
        }
    }
    let out = tileshade()
        .args(["render", "--backend", "opengl", "-o"])
        .arg(&out_png)
        .output()
        .unwrap();
    assert_fails_naming(&out, &["--backend", "opengl", "compute"], &out_png);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Found by fuzz/ (scene_loading): `toml_error` (src/scene/file.rs) sliced the key before
/// `=` at `i + 1` after the last non-key character, inside a multi-byte one (fixed).
#[test]
fn toml_error_with_multibyte_key_text_does_not_panic() {
    let text = "path = \"ab\u{2192}cd = 1\n";
    let dir = scratch_dir("multibyte");
    let result = std::panic::catch_unwind(|| {
        tileshade::scene::parse_scene(text, &dir.join("arrow.toml"), &dir).map(|_| ())
    });
    let err = result
        .expect("parse_scene panicked")
        .expect_err("unterminated string");
    assert!(err.to_string().contains("arrow.toml:1"), "{err}");
    // And through the command: an error naming the file and line, not a panic.
    let path = dir.join("arrow.toml");
    std::fs::write(&path, text).unwrap();
    let out_png = dir.join("out.png");
    assert_fails_naming(&render_scene(&path, &out_png), &["arrow.toml:1"], &out_png);
    std::fs::remove_dir_all(&dir).unwrap();
}
