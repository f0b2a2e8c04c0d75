//! Helpers of the tests that run the `tileshade` binary as a user would.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary under test.
pub fn tileshade() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tileshade"))
}

/// A fresh, empty scratch folder for one test.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tileshade-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// True when a Vulkan device is usable; under CI=true a missing device is a failure.
pub fn have_vulkan() -> bool {
    let ok = tileshade::gpu::list_devices()
        .map(|d| d.iter().any(|d| d.suitable.is_ok()))
        .unwrap_or(false);
    if !ok {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "no usable Vulkan device under CI=true: install mesa-vulkan-drivers"
        );
        eprintln!("no Vulkan device (install mesa-vulkan-drivers libvulkan1)");
    }
    ok
}

/// The command failed, its stderr names every needle, nothing panicked, and no output
/// file was left behind.
pub fn assert_fails_naming(out: &Output, needles: &[&str], output_file: &Path) {
    let err = stderr(out);
    assert!(!out.status.success(), "expected failure, stderr: {err}");
    for needle in needles {
        assert!(err.contains(needle), "stderr should name '{needle}': {err}");
    }
    assert!(!err.contains("panicked"), "no panics: {err}");
    assert!(!output_file.exists(), "no output file may be left behind");
}
