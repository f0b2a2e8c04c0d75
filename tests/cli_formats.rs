//! `tileshade render` with the new mesh formats and the camera / material / light flags,
//! run as a user would (the reference backend, so no Vulkan device is needed).

mod common;

use common::cli::{assert_fails_naming, scratch_dir, stderr, tileshade};

const QUAD_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 0 1 2 3\n";

#[test]
fn flags_set_material_light_and_framing() {
    let dir = scratch_dir("formats-flags");
    let mesh = dir.join("quad.ply");
    std::fs::write(&mesh, QUAD_PLY).unwrap();
    let out = dir.join("quad.png");
    let run = tileshade()
        .args(["render", "--backend", "reference", "--size", "40x40"])
        .arg(&mesh)
        .args(["--view", "front", "--fill", "0.5", "--color", "1,0,0"])
        .args([
            "--specular",
            "0,0,0",
            "--shininess",
            "5",
            "--ambient",
            "0,0,0",
        ])
        .args(["--light", "dir:0,0,-1:1", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", stderr(&run));
    let img = image::open(&out).expect("png").to_rgba8();
    // Facing the light head-on: k_d O_d (N·L) I = (1, 0, 0) at the centre.
    assert_eq!(img.get_pixel(20, 20).0, [255, 0, 0, 255]);
    // fill 0.5 of 40 pixels: the square spans 20 pixels, from 10 to 29.
    let red: Vec<u32> = (0..40)
        .filter(|&x| img.get_pixel(x, 20).0[0] == 255)
        .collect();
    assert_eq!(
        (red.first().copied(), red.last().copied()),
        (Some(10), Some(29))
    );
    assert_eq!(img.get_pixel(5, 20).0, [26, 26, 26, 255], "background");
}

#[test]
fn bad_formats_and_flags_fail_naming_the_file() {
    let dir = scratch_dir("formats-bad");
    let out = dir.join("never.png");
    let cases: [(&str, &[u8], &[&str]); 4] = [
        ("model.3ds", b"MM", &["model.3ds", "unknown mesh format", ".ply, .stl"]),
        ("fake.stl", b"ply\nformat ascii 1.0\n", &["fake.stl", "looks like PLY"]),
        ("cut.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0", &["cut.ply", "declares 3 items"]),
        ("bad.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", &["bad.off:6", "out of range"]),
    ];
    for (name, bytes, needles) in cases {
        let mesh = dir.join(name);
        std::fs::write(&mesh, bytes).unwrap();
        let run = tileshade()
            .args(["render", "--backend", "reference"])
            .arg(&mesh)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert_fails_naming(&run, needles, &out);
    }
    let mesh = dir.join("quad.ply");
    std::fs::write(&mesh, QUAD_PLY).unwrap();
    for (flag, value, needle) in [
        ("--fill", "1.5", "(0, 1]"),
        ("--up", "sideways", "+x, -x"),
        ("--view", "above", "front, back"),
        ("--light", "sun:0,1,0", "point or dir"),
        ("--elevation", "100", "[-90, 90]"),
    ] {
        let run = tileshade()
            .args(["render", "--backend", "reference"])
            .arg(&mesh)
            .args([flag, value, "-o"])
            .arg(&out)
            .output()
            .unwrap();
        assert_fails_naming(&run, &[flag, needle], &out);
    }
}
