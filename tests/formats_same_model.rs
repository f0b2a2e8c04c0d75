//! The same model written as OBJ, PLY (ASCII and binary little/big endian), STL (binary
//! and ASCII: one facet per triangle, welded back on load), glTF (`.gltf` with a data
//! URI, and `.glb`) and OFF renders with identical visibility: the same triangle id at
//! every pixel, and the same colours. The writers here are minimal and independent of
//! the loaders; the model is `tests/data/teapot.obj` (792 vertices, 992 triangles).

mod common;

use base64::Engine;
use glam::Vec3;
use std::path::{Path, PathBuf};
use tileshade::scene::{load_mesh_scene_with, load_model, MeshSceneOptions, UpAxis};
use tileshade::{RenderOptions, ShadingModel};

/// Writes a model to a path in one format.
type Writer = dyn Fn(&Model, &Path);

struct Model {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
}

fn teapot() -> Model {
    let loaded = load_model(&common::data_path("teapot.obj"), None).expect("teapot");
    assert_eq!(loaded.parts.len(), 1);
    let mesh = &loaded.parts[0].mesh;
    Model {
        positions: mesh.positions_object.clone(),
        triangles: mesh.triangles.clone(),
    }
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("tileshade-same-model-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ply_header(m: &Model, format: &str) -> String {
    format!(
        "ply\nformat {format} 1.0\ncomment written by the test\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        m.positions.len(),
        m.triangles.len()
    )
}

fn write_ply_ascii(m: &Model, path: &Path) {
    let mut s = ply_header(m, "ascii");
    for p in &m.positions {
        s += &format!("{:?} {:?} {:?}\n", p.x, p.y, p.z);
    }
    for t in &m.triangles {
        s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    std::fs::write(path, s).unwrap();
}

fn write_ply_binary(m: &Model, path: &Path, big: bool) {
    let format = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut b = ply_header(m, format).into_bytes();
    let f = |v: f32| {
        if big {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    let i = |v: u32| {
        if big {
            (v as i32).to_be_bytes()
        } else {
            (v as i32).to_le_bytes()
        }
    };
    for p in &m.positions {
        for c in p.to_array() {
            b.extend_from_slice(&f(c));
        }
    }
    for t in &m.triangles {
        b.push(3);
        for &v in t {
            b.extend_from_slice(&i(v));
        }
    }
    std::fs::write(path, b).unwrap();
}

fn write_stl_binary(m: &Model, path: &Path) {
    // A header that starts with "solid", as many CAD exporters write.
    let mut b = b"solid teapot (binary)".to_vec();
    b.resize(80, b' ');
    b.extend_from_slice(&(m.triangles.len() as u32).to_le_bytes());
    for t in &m.triangles {
        b.extend_from_slice(&[0u8; 12]);
        for &v in t {
            for c in m.positions[v as usize].to_array() {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
    }
    std::fs::write(path, b).unwrap();
}

fn write_stl_ascii(m: &Model, path: &Path) {
    let mut s = String::from("solid teapot\r\n");
    for t in &m.triangles {
        s += "  facet normal 0 0 0\r\n    outer loop\r\n";
        for &v in t {
            let p = m.positions[v as usize];
            s += &format!("      vertex {:e} {:e} {:e}\r\n", p.x, p.y, p.z);
        }
        s += "    endloop\r\n  endfacet\r\n";
    }
    s += "endsolid teapot\r\n";
    std::fs::write(path, s).unwrap();
}

fn write_off(m: &Model, path: &Path) {
    let mut s = format!(
        "OFF\n# the teapot\n{} {} 0\n",
        m.positions.len(),
        m.triangles.len()
    );
    for p in &m.positions {
        s += &format!("{:?} {:?} {:?}\n", p.x, p.y, p.z);
    }
    for t in &m.triangles {
        s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    std::fs::write(path, s).unwrap();
}

/// The binary buffer (positions then u32 indices) and the glTF JSON that describes it.
fn gltf_parts(m: &Model, uri: Option<&str>) -> (Vec<u8>, String) {
    let mut bin = Vec::new();
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for p in &m.positions {
        lo = lo.min(*p);
        hi = hi.max(*p);
        for c in p.to_array() {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let pos_len = bin.len();
    for t in &m.triangles {
        for &v in t {
            bin.extend_from_slice(&v.to_le_bytes());
        }
    }
    let uri = uri.map(|u| format!(r#","uri":"{u}""#)).unwrap_or_default();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"buffers":[{{"byteLength":{len}{uri}}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{pos_len}}},{{"buffer":0,"byteOffset":{pos_len},"byteLength":{idx_len}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{nv},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}},
{{"bufferView":1,"componentType":5125,"count":{ni},"type":"SCALAR"}}]}}"#,
        lo.x,
        lo.y,
        lo.z,
        hi.x,
        hi.y,
        hi.z,
        len = bin.len(),
        idx_len = bin.len() - pos_len,
        nv = m.positions.len(),
        ni = m.triangles.len() * 3,
    );
    (bin, json)
}

fn write_gltf(m: &Model, path: &Path) {
    let (bin, _) = gltf_parts(m, None);
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    let (_, json) = gltf_parts(m, Some(&uri));
    std::fs::write(path, json).unwrap();
}

fn write_glb(m: &Model, path: &Path) {
    let (mut bin, json) = gltf_parts(m, None);
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut b = b"glTF".to_vec();
    b.extend_from_slice(&2u32.to_le_bytes());
    b.extend_from_slice(&(total as u32).to_le_bytes());
    b.extend_from_slice(&(json.len() as u32).to_le_bytes());
    b.extend_from_slice(b"JSON");
    b.extend_from_slice(&json);
    b.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    b.extend_from_slice(b"BIN\0");
    b.extend_from_slice(&bin);
    std::fs::write(path, b).unwrap();
}

fn render(path: &Path) -> (Vec<u32>, Vec<u8>) {
    let (w, h) = (160, 120);
    // The teapot is Y-up; say so, since STL defaults to +Z up.
    let options = MeshSceneOptions {
        shading: ShadingModel::Phong,
        up: Some(UpAxis::PosY),
        ..MeshSceneOptions::new(w as f32 / h as f32)
    };
    let (scene, _) =
        load_mesh_scene_with(path, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(scene.triangle_count(), 992, "{}", path.display());
    let mut options = RenderOptions::new(w, h);
    options.keep_visibility = true;
    let frame = tileshade::reference::render(&scene, &options).expect("render");
    (frame.visibility.expect("visibility"), frame.rgba8)
}

#[test]
fn one_model_in_every_format_renders_identically() {
    let model = teapot();
    let d = dir();
    let (obj_vis, obj_rgba) = render(&common::data_path("teapot.obj"));
    let covered = obj_vis
        .iter()
        .filter(|&&t| t != tileshade::NO_TRIANGLE)
        .count();
    assert!(covered > obj_vis.len() / 10, "the teapot is visible");
    let files: Vec<(&str, Box<Writer>)> = vec![
        ("teapot_ascii.ply", Box::new(write_ply_ascii)),
        (
            "teapot_le.ply",
            Box::new(|m, p| write_ply_binary(m, p, false)),
        ),
        (
            "teapot_be.ply",
            Box::new(|m, p| write_ply_binary(m, p, true)),
        ),
        ("teapot_binary.stl", Box::new(write_stl_binary)),
        ("teapot_ascii.stl", Box::new(write_stl_ascii)),
        ("teapot.off", Box::new(write_off)),
        ("teapot.gltf", Box::new(write_gltf)),
        ("teapot.glb", Box::new(write_glb)),
    ];
    for (name, write) in files {
        let path = d.join(name);
        write(&model, &path);
        let loaded = load_model(&path, None).expect(name);
        if name.ends_with(".stl") {
            // Welding gives back one vertex per distinct position (the OBJ repeats
            // positions along its seams: 792 vertices, fewer positions).
            let distinct: std::collections::HashSet<[u32; 3]> = model
                .positions
                .iter()
                .map(|p| p.to_array().map(|c| (c + 0.0).to_bits()))
                .collect();
            assert!(distinct.len() < 792);
            assert_eq!(
                loaded.parts[0].mesh.positions_object.len(),
                distinct.len(),
                "{name}"
            );
        }
        let (vis, rgba) = render(&path);
        let differing = vis.iter().zip(&obj_vis).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing, 0,
            "{name}: visibility differs at {differing} pixels"
        );
        assert!(rgba == obj_rgba, "{name}: colours differ");
    }
    let _ = std::fs::remove_dir_all(&d);
}
