//! `tileshade render` with many inputs and views in one process: the `-o` template and
//! its collisions, folders and globs, a broken input among good ones, --skip-existing,
//! --shard, and views that are byte for byte the images of separate single runs.

mod common;

use common::cli::{have_vulkan, scratch_dir, stderr, tileshade};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Output;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn render(args: &[&str]) -> Output {
    tileshade()
        .arg("render")
        .args(["--size", "48x40"])
        .args(args)
        .env("LP_NUM_THREADS", "2")
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The file names in `dir`.
fn files(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

/// A folder with three good meshes (two formats), a text file and a subfolder.
fn mesh_folder(name: &str) -> PathBuf {
    let dir = scratch_dir(name).join("meshes");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::copy(data("teapot.obj"), dir.join("c-teapot.obj")).unwrap();
    std::fs::copy(data("bunny-lowres.obj"), dir.join("a-bunny.obj")).unwrap();
    std::fs::copy(data("20mm-xyz-cube.stl"), dir.join("b-cube.stl")).unwrap();
    std::fs::write(dir.join("notes.txt"), "not a mesh").unwrap();
    std::fs::copy(data("icosahedron.ply"), dir.join("sub/ico.ply")).unwrap();
    dir
}

/// The paths of the `wrote` lines, in order.
fn wrote(out: &Output) -> Vec<String> {
    stderr(out)
        .lines()
        .filter_map(|l| l.split_once("wrote ").map(|(_, rest)| rest.to_string()))
        .map(|rest| {
            rest.rsplit_once(" (")
                .map_or(rest.clone(), |(p, _)| p.to_string())
        })
        .collect()
}

#[test]
fn templates_that_collide_fail_before_anything_renders() {
    let dir = scratch_dir("collide");
    let (teapot, bunny) = (data("teapot.obj"), data("bunny-lowres.obj"));
    let plain = dir.join("out.png");
    let out = render(&[s(&teapot), s(&bunny), "-o", s(&plain)]);
    let err = stderr(&out);
    assert!(!out.status.success(), "{err}");
    for needle in [
        "--output",
        "out.png",
        "teapot.obj",
        "bunny-lowres.obj",
        "{name}",
    ] {
        assert!(err.contains(needle), "names '{needle}': {err}");
    }
    // Two views into one name per mesh.
    let per_mesh = dir.join("{name}.png");
    let out = render(&[s(&teapot), "--views", "iso,top", "-o", s(&per_mesh)]);
    let err = stderr(&out);
    assert!(!out.status.success() && err.contains("teapot.png"), "{err}");
    assert!(
        err.contains("view iso") && err.contains("view top"),
        "{err}"
    );
    // Unknown placeholders and unclosed braces name the flag.
    for bad in ["{nmae}.png", "{name.png"] {
        let out = render(&[s(&teapot), "-o", s(&dir.join(bad))]);
        let err = stderr(&out);
        assert!(!out.status.success() && err.contains("--output"), "{err}");
    }
    assert!(files(&dir).is_empty(), "nothing written: {:?}", files(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn folders_and_globs_are_expanded_sorted_and_deduplicated() {
    if !have_vulkan() {
        return;
    }
    let meshes = mesh_folder("expand");
    let out_dir = meshes.parent().unwrap().join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    let template = out_dir.join("{name}-{ext}-{view}-{n}-{output}.png");
    let glob = format!("{}/*.obj", meshes.display());
    let out = render(&[s(&meshes), &glob, "-o", s(&template)]);
    assert!(out.status.success(), "{}", stderr(&out));
    let expected = [
        "a-bunny-obj-default-0-color.png",
        "b-cube-stl-default-0-color.png",
        "c-teapot-obj-default-0-color.png",
    ];
    let order: Vec<String> = wrote(&out)
        .iter()
        .map(|p| {
            Path::new(p)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert_eq!(order, expected, "sorted, each once: {}", stderr(&out));
    assert_eq!(
        files(&out_dir),
        expected.iter().map(|e| e.to_string()).collect()
    );
    assert!(
        stderr(&out).contains("rendered 3, failed 0, skipped 0"),
        "{}",
        stderr(&out)
    );
    // A recursive glob reaches the subfolder.
    let deep = format!("{}/**/*.ply", meshes.display());
    let out = render(&[&deep, "-o", s(&out_dir.join("{name}.png"))]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out_dir.join("ico.png").is_file());
    std::fs::remove_dir_all(meshes.parent().unwrap()).unwrap();
}

#[test]
fn a_broken_input_is_reported_and_the_others_are_written() {
    if !have_vulkan() {
        return;
    }
    let meshes = mesh_folder("broken");
    std::fs::write(
        meshes.join("b-broken.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    )
    .unwrap();
    let out_dir = meshes.parent().unwrap().join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    let out = render(&[
        s(&meshes),
        "--views",
        "front,iso",
        "-o",
        s(&out_dir.join("{name}-{view}.png")),
    ]);
    let err = stderr(&out);
    assert!(!out.status.success(), "a failure fails the run: {err}");
    assert!(
        err.contains("b-broken.obj:4"),
        "names the file and line: {err}"
    );
    assert!(err.contains("rendered 6, failed 2, skipped 0"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let expected: BTreeSet<String> = ["a-bunny", "b-cube", "c-teapot"]
        .iter()
        .flat_map(|m| [format!("{m}-front.png"), format!("{m}-iso.png")])
        .collect();
    assert_eq!(
        files(&out_dir),
        expected,
        "the good meshes are written, no partial file"
    );
    std::fs::remove_dir_all(meshes.parent().unwrap()).unwrap();
}

#[test]
fn skip_existing_resumes_a_batch() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("skip");
    let template = dir.join("{name}-{n}.png");
    let teapot = data("teapot.obj");
    let run = |extra: &[&str]| {
        let mut a = vec![s(&teapot), "--turntable", "3", "-o", s(&template)];
        a.extend_from_slice(extra);
        render(&a)
    };
    let out = run(&[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let first = std::fs::read(dir.join("teapot-1.png")).unwrap();
    std::fs::remove_file(dir.join("teapot-1.png")).unwrap();
    std::fs::write(dir.join("teapot-2.png"), b"kept as it is").unwrap();
    let out = run(&["--skip-existing"]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("rendered 1, failed 0, skipped 2"), "{err}");
    assert_eq!(wrote(&out), [s(&dir.join("teapot-1.png"))]);
    assert_eq!(std::fs::read(dir.join("teapot-1.png")).unwrap(), first);
    assert_eq!(
        std::fs::read(dir.join("teapot-2.png")).unwrap(),
        b"kept as it is"
    );
    // Nothing left to do is a success with a summary.
    let out = run(&["--skip-existing"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("rendered 0, failed 0, skipped 3"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shards_partition_the_images() {
    if !have_vulkan() {
        return;
    }
    let meshes = mesh_folder("shard");
    let root = meshes.parent().unwrap().to_path_buf();
    let mut union = Vec::new();
    for k in 1..=4 {
        let out_dir = root.join(format!("shard{k}"));
        std::fs::create_dir_all(&out_dir).unwrap();
        let shard = format!("{k}/4");
        let out = render(&[
            s(&meshes),
            "--views",
            "front,top",
            "--shard",
            &shard,
            "-o",
            s(&out_dir.join("{name}-{view}.png")),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(stderr(&out).contains(&format!("of shard {k}/4, 6 in all shards")));
        union.extend(files(&out_dir));
    }
    let all: BTreeSet<String> = union.iter().cloned().collect();
    assert_eq!(union.len(), 6, "disjoint: {union:?}");
    let expected: BTreeSet<String> = ["a-bunny", "b-cube", "c-teapot"]
        .iter()
        .flat_map(|m| [format!("{m}-front.png"), format!("{m}-top.png")])
        .collect();
    assert_eq!(all, expected, "the shards together render every image");
    for bad in ["0/4", "5/4", "1/0", "two/4"] {
        let out = render(&[
            s(&meshes),
            "--shard",
            bad,
            "-o",
            s(&root.join("{name}.png")),
        ]);
        let err = stderr(&out);
        assert!(
            !out.status.success() && err.contains("--shard"),
            "{bad}: {err}"
        );
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn views_are_the_images_of_separate_single_runs() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("views");
    let teapot = data("teapot.obj");
    let out = render(&[
        s(&teapot),
        "--turntable",
        "4",
        "-o",
        s(&dir.join("turn-{n}.png")),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = render(&[
        s(&teapot),
        "--views",
        "iso,top",
        "-o",
        s(&dir.join("{view}.png")),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut turntable = Vec::new();
    for (n, azimuth) in ["0", "90", "180", "270"].iter().enumerate() {
        let single = dir.join(format!("single-{azimuth}.png"));
        let out = render(&[s(&teapot), "--azimuth", azimuth, "-o", s(&single)]);
        assert!(out.status.success(), "{}", stderr(&out));
        let frame = std::fs::read(dir.join(format!("turn-{n}.png"))).unwrap();
        assert_eq!(
            frame,
            std::fs::read(&single).unwrap(),
            "view {n} = --azimuth {azimuth}"
        );
        turntable.push(frame);
    }
    for i in 0..turntable.len() {
        for j in i + 1..turntable.len() {
            assert_ne!(turntable[i], turntable[j], "views {i} and {j} differ");
        }
    }
    for view in ["iso", "top"] {
        let single = dir.join(format!("single-{view}.png"));
        let out = render(&[s(&teapot), "--view", view, "-o", s(&single)]);
        assert!(out.status.success(), "{}", stderr(&out));
        let batch = std::fs::read(dir.join(format!("{view}.png"))).unwrap();
        assert_eq!(batch, std::fs::read(&single).unwrap(), "--views {view}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The u32 words of a little-endian `.npy` file (after its header).
fn npy_words(path: &Path) -> Vec<u32> {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "{}", path.display());
    let start = 10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[start..]
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect()
}

/// The "done when", on two small meshes: a turntable of each with supersampled
/// transparent colour, depth and ids in one process, a broken input among them.
#[test]
fn turntable_with_every_output_of_two_meshes_and_a_broken_one() {
    if !have_vulkan() {
        return;
    }
    let root = scratch_dir("turntable-outputs");
    let meshes = root.join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::copy(data("teapot.obj"), meshes.join("pot.obj")).unwrap();
    std::fs::copy(data("icosahedron.ply"), meshes.join("ico.ply")).unwrap();
    std::fs::write(meshes.join("broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let out_dir = root.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    let stats = root.join("stats.json");
    let out = render(&[
        s(&meshes),
        "--turntable",
        "2",
        "--transparent",
        "--ssaa",
        "2",
        "--outputs",
        "color,depth,id",
        "--validation",
        "-o",
        s(&out_dir.join("{name}-{n}-{output}.png")),
        "--stats-json",
        s(&stats),
    ]);
    let err = stderr(&out);
    assert!(
        !out.status.success(),
        "the broken input fails the run: {err}"
    );
    assert!(
        err.contains("broken.obj:3"),
        "names the file and line: {err}"
    );
    assert!(err.contains("rendered 4, failed 2, skipped 0"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let expected: BTreeSet<String> = ["ico", "pot"]
        .iter()
        .flat_map(|m| (0..2).map(move |n| format!("{m}-{n}")))
        .flat_map(|image| {
            ["color.png", "depth.png", "depth.npy", "id.png", "id.npy"]
                .map(|file| format!("{image}-{file}"))
        })
        .collect();
    assert_eq!(
        files(&out_dir),
        expected,
        "every file, none of the broken input"
    );

    // The oracle of the alpha: the 2 × 2 samples of each pixel are the pixels of the
    // same views rendered at twice the size with one sample (docs/RULES.md §9); the
    // alpha is the covered share, floor(255 · count / 4 + 0.5).
    let samples_dir = root.join("samples");
    std::fs::create_dir_all(&samples_dir).unwrap();
    let out = tileshade()
        .arg("render")
        .args(["--size", "96x80", "--turntable", "2", "--outputs", "mask"])
        .arg(meshes.join("pot.obj"))
        .arg(meshes.join("ico.ply"))
        .arg("-o")
        .arg(samples_dir.join("{name}-{n}.png"))
        .env("LP_NUM_THREADS", "2")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    for image in ["ico-0", "ico-1", "pot-0", "pot-1"] {
        let colour = image::open(out_dir.join(format!("{image}-color.png")))
            .unwrap()
            .to_rgba8();
        assert_eq!(colour.dimensions(), (48, 40));
        let mask = image::open(samples_dir.join(format!("{image}-mask.png")))
            .unwrap()
            .to_luma8();
        assert_eq!(mask.dimensions(), (96, 80));
        let ids = npy_words(&out_dir.join(format!("{image}-id.npy")));
        assert_eq!(ids.len(), 48 * 40 * 2);
        let mut fractional = 0;
        for (x, y, p) in colour.enumerate_pixels() {
            let count = (0..4)
                .filter(|s| mask.get_pixel(2 * x + s % 2, 2 * y + s / 2).0[0] == 255)
                .count();
            let alpha = (255.0 * count as f64 / 4.0 + 0.5).floor() as u8;
            assert_eq!(p.0[3], alpha, "{image} alpha at ({x}, {y})");
            fractional += usize::from(count % 4 != 0);
            // The id of a pixel is that of a covered sample: present exactly where the
            // alpha is not zero.
            let triangle = ids[2 * (y as usize * 48 + x as usize)];
            assert_eq!(triangle != u32::MAX, count > 0, "{image} id at ({x}, {y})");
        }
        assert!(fractional > 10, "{image}: {fractional} edge pixels");
        let depth = image::open(out_dir.join(format!("{image}-depth.png"))).unwrap();
        assert_eq!(depth.color(), image::ColorType::L16, "{image} depth");
    }

    // --stats-json: one entry per image, the failed ones with their reason.
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    let entries = json["images"].as_array().unwrap();
    assert_eq!(entries.len(), 6, "{json}");
    let failed: Vec<_> = entries
        .iter()
        .filter(|e| e.get("error").is_some())
        .collect();
    assert_eq!(failed.len(), 2, "{json}");
    assert!(failed
        .iter()
        .all(|e| e["input"].as_str().unwrap().ends_with("broken.obj")));
    for entry in entries.iter().filter(|e| e.get("error").is_none()) {
        assert_eq!(entry["ssaa"], 2, "{entry}");
        assert_eq!(entry["samples"], serde_json::json!([96, 80]), "{entry}");
        assert_eq!(entry["files"].as_array().unwrap().len(), 5, "{entry}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

/// Views whose supersampled image exceeds one frame (8 Mi samples on lavapipe) are
/// rendered image by image in screen tiles, each from its own view: view 1 of a
/// turntable is byte for byte a single `--azimuth 180` run (which tiles too).
#[test]
fn views_too_large_for_one_frame_are_tiled_from_their_own_camera() {
    if !have_vulkan() {
        return;
    }
    let dir = scratch_dir("tiled-views");
    let teapot = data("teapot.obj");
    let run = |extra: &[&str], output: &Path| {
        let out = tileshade()
            .arg("render")
            .arg(&teapot)
            .args(["--size", "1450x1450", "--ssaa", "2", "--transparent"])
            .args(extra)
            .arg("-o")
            .arg(output)
            .arg("--stats-json")
            .arg(output.with_extension("json"))
            .env("LP_NUM_THREADS", "2")
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(output.with_extension("json")).unwrap()).unwrap();
        json["images"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["tiles"].as_u64().unwrap())
            .collect::<Vec<_>>()
    };
    let tiles = run(&["--turntable", "2"], &dir.join("turn-{n}.png"));
    assert_eq!(tiles.len(), 2);
    assert!(tiles.iter().all(|&t| t > 1), "screen tiles: {tiles:?}");
    let single = dir.join("single.png");
    run(&["--azimuth", "180"], &single);
    let views = [0, 1].map(|n| std::fs::read(dir.join(format!("turn-{n}.png"))).unwrap());
    assert_eq!(
        views[1],
        std::fs::read(&single).unwrap(),
        "view 1 = --azimuth 180"
    );
    assert_ne!(views[0], views[1], "the views differ");
    std::fs::remove_dir_all(&dir).unwrap();
}
