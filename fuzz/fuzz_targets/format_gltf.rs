//! Arbitrary bytes into the glTF / GLB loader (JSON or GLB container, buffers from the
//! GLB chunk or data: URIs; file URIs resolve in an empty scratch folder): errors are
//! fine; panics, and successful loads that break the mesh invariants, are bugs.

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

include!("common_check.rs");

fn path() -> &'static PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("tileshade-fuzz-gltf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch dir");
        dir.join("fuzz.gltf")
    })
}

fuzz_target!(|data: &[u8]| {
    if let Ok(model) = tileshade::scene::formats::gltf::load_gltf(path(), data) {
        assert!(!model.parts.is_empty());
        for part in &model.parts {
            assert!((part.material as usize) < model.materials.len());
            assert!(part.object_to_world.is_finite());
            check_raw(&part.mesh);
        }
    }
});
