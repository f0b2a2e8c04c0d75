//! Arbitrary bytes into the OBJ/MTL loader and the TOML scene parser: errors are fine,
//! panics are bugs.
//!
//! The input is an OBJ file; whatever follows a line `#MTL` is written next to it as
//! `fuzz.mtl` (so `mtllib fuzz.mtl` reaches the MTL parser too). The same bytes, as lossy
//! UTF-8, are parsed as a scene file whose base directory holds those two files.

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

const MTL_SEPARATOR: &[u8] = b"\n#MTL\n";

fn scratch_dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("tileshade-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch dir");
        dir
    })
}

fuzz_target!(|data: &[u8]| {
    let dir = scratch_dir();
    let (obj, mtl) = match data
        .windows(MTL_SEPARATOR.len())
        .position(|w| w == MTL_SEPARATOR)
    {
        Some(i) => (&data[..i], &data[i + MTL_SEPARATOR.len()..]),
        None => (data, &[][..]),
    };
    let obj_path = dir.join("fuzz.obj");
    std::fs::write(&obj_path, obj).expect("write fuzz.obj");
    std::fs::write(dir.join("fuzz.mtl"), mtl).expect("write fuzz.mtl");
    // The first byte also picks a crease angle, to reach the normal splitting.
    let crease = data
        .first()
        .filter(|b| *b & 1 == 1)
        .map(|b| f32::from(*b) * 0.7);
    let _ = tileshade::scene::load_obj(&obj_path, crease);

    let text = String::from_utf8_lossy(data);
    let _ = tileshade::scene::parse_scene(&text, &dir.join("fuzz.toml"), dir);
});
