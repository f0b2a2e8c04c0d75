//! Peer renderers in the same run (`bench --scene FILE.toml --peers`): for each
//! scene-file case, `bench/peers/pyvista_frame.py` (PyVista/VTK, with the Python of
//! `TILESHADE_PEERS_PYTHON`), `bench/peers/f3d_frame.sh` (f3d under xvfb-run, when both
//! are on PATH) and tileshade's own whole-process time (`render --scene FILE -o TMP.png`,
//! this executable). A peer that is not installed, or that cannot draw the scene, is a
//! note on the case, not a failure. The JSON the scripts write is described in
//! `bench/peers/README.md`.

use super::results::{BackendResult, Spread};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// How to run the peers.
#[derive(Clone, Debug)]
pub struct PeersConfig {
    /// The Python that runs `pyvista_frame.py` (`TILESHADE_PEERS_PYTHON`, default `python3`).
    pub python: String,
    /// The f3d binary handed to `f3d_frame.sh --f3d` (`TILESHADE_PEERS_F3D`, default `f3d`).
    pub f3d: String,
    /// Timed frames (PyVista) and timed processes (f3d, tileshade) per case.
    pub frames: u32,
    /// `bench/peers` of the crate.
    pub scripts_dir: PathBuf,
    /// Where the peers' JSON and PNG files go (created when missing).
    pub work_dir: PathBuf,
    /// `--device` for tileshade's `render`.
    pub device: Option<String>,
}

impl PeersConfig {
    /// The configuration from the environment, scripts next to the crate.
    pub fn from_env(frames: u32, work_dir: PathBuf, device: Option<String>) -> PeersConfig {
        PeersConfig {
            python: std::env::var("TILESHADE_PEERS_PYTHON")
                .ok()
                .filter(|p| !p.is_empty())
                .unwrap_or_else(|| String::from("python3")),
            f3d: std::env::var("TILESHADE_PEERS_F3D")
                .ok()
                .filter(|p| !p.is_empty())
                .unwrap_or_else(|| String::from("f3d")),
            frames: frames.max(1),
            scripts_dir: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bench/peers"),
            work_dir,
            device,
        }
    }
}

/// What `pyvista_frame.py --json` writes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PyvistaRun {
    #[serde(default)]
    pub pyvista_version: String,
    #[serde(default)]
    pub vtk_version: String,
    #[serde(default)]
    pub gl_renderer: Option<String>,
    /// Each timed frame: `Render()` + glFinish, mesh already uploaded.
    #[serde(default)]
    pub frames_ms: Vec<f64>,
    pub median_ms: Option<f64>,
    #[serde(default)]
    pub min_ms: Option<f64>,
    /// From the process' start (interpreter included) to the first frame read back.
    pub process_s: f64,
    #[serde(default)]
    pub width: u32,
    #[serde(default)]
    pub height: u32,
    #[serde(default)]
    pub triangles: Option<u64>,
}

/// What `f3d_frame.sh --json` writes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct F3dRun {
    #[serde(default)]
    pub f3d_version: Option<String>,
    #[serde(default)]
    pub vtk_version: Option<String>,
    /// Each timed `f3d --output` process (start, read OBJ, one frame, PNG).
    pub process_s: Vec<f64>,
    pub median_s: f64,
    #[serde(default)]
    pub width: u32,
    #[serde(default)]
    pub height: u32,
}

/// Rounds of the frame comparison with PyVista: in each, a PyVista process's timed frames and
/// then tileshade's, so that both meet the machine's quiet and busy spells alike (on a shared
/// machine the times of one minute can be twice those of the next); each side's best round
/// (least median) is compared.
pub const FRAME_ROUNDS: usize = 3;

/// One round of the frame comparison: each side's median frame, ms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FrameRound {
    pub tileshade_ms: Option<f64>,
    pub pyvista_ms: Option<f64>,
}

/// The peers of one case and tileshade's whole-process time for the same scene file.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PeerResult {
    /// `tileshade render --scene FILE -o TMP.png`, seconds, the runs after the first.
    pub tileshade_proc_s: Option<Spread>,
    /// The first of those runs, seconds (reported apart: cold caches).
    pub tileshade_proc_cold_s: Option<f64>,
    /// The first round's PyVista run (versions, process time).
    pub pyvista: Option<PyvistaRun>,
    pub f3d: Option<F3dRun>,
    /// The rounds of the frame comparison ([`FRAME_ROUNDS`]).
    pub frame_rounds: Vec<FrameRound>,
    /// Best tileshade round / best PyVista round (median GPU frame ms / median frame ms).
    pub frame_over_pyvista: Option<f64>,
    /// Compute median wall ms (render call) / PyVista's best round.
    pub wall_over_pyvista: Option<f64>,
    /// tileshade median process s / PyVista process s.
    pub proc_over_pyvista: Option<f64>,
    /// tileshade median process s / f3d median process s.
    pub proc_over_f3d: Option<f64>,
    /// Skipped or failed peers.
    pub notes: Vec<String>,
}

impl PeerResult {
    /// tileshade's least median GPU frame time over the rounds, ms.
    pub fn tileshade_frame_ms(&self) -> Option<f64> {
        least(self.frame_rounds.iter().filter_map(|r| r.tileshade_ms))
    }

    /// PyVista's least median frame time over the rounds, ms.
    pub fn pyvista_frame_ms(&self) -> Option<f64> {
        least(self.frame_rounds.iter().filter_map(|r| r.pyvista_ms))
    }
}

fn least(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.filter(|v| v.is_finite()).reduce(f64::min)
}

/// Parses `pyvista_frame.py`'s JSON.
pub fn parse_pyvista(text: &str) -> Result<PyvistaRun, String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    if value["peer"] != "pyvista" {
        return Err(format!("peer is {}, not \"pyvista\"", value["peer"]));
    }
    serde_json::from_value(value).map_err(|e| format!("unexpected pyvista JSON: {e}"))
}

/// Parses `f3d_frame.sh`'s JSON.
pub fn parse_f3d(text: &str) -> Result<F3dRun, String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    if value["peer"] != "f3d" {
        return Err(format!("peer is {}, not \"f3d\"", value["peer"]));
    }
    serde_json::from_value(value).map_err(|e| format!("unexpected f3d JSON: {e}"))
}

/// Whether `program` can be run: an existing file when it names a path, else found on PATH.
pub fn on_path(program: &str) -> bool {
    if program.contains('/') {
        return Path::new(program).is_file();
    }
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
}

fn last_line(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("no message")
        .trim()
        .to_string()
}

fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a / b).filter(|r| r.is_finite()),
        _ => None,
    }
}

/// A child process with the peers' environment: llvmpipe for GL unless said otherwise.
fn command(program: impl AsRef<std::ffi::OsStr>) -> Command {
    let mut cmd = Command::new(program);
    if std::env::var_os("GALLIUM_DRIVER").is_none() {
        cmd.env("GALLIUM_DRIVER", "llvmpipe");
    }
    cmd.stdin(Stdio::null()).stdout(Stdio::null());
    cmd
}

fn tileshade_process(
    config: &PeersConfig,
    scene: &Path,
    png: &Path,
) -> Result<(f64, Vec<f64>), String> {
    let exe = std::env::current_exe().map_err(|e| format!("no path to this executable: {e}"))?;
    let mut times = Vec::new();
    for _ in 0..=config.frames {
        let mut cmd = command(&exe);
        cmd.arg("render")
            .arg("--scene")
            .arg(scene)
            .arg("-o")
            .arg(png);
        if let Some(d) = &config.device {
            cmd.arg("--device").arg(d);
        }
        let t0 = Instant::now();
        let out = cmd
            .output()
            .map_err(|e| format!("{} did not start: {e}", exe.display()))?;
        let seconds = t0.elapsed().as_secs_f64();
        if !out.status.success() {
            return Err(format!("render failed: {}", last_line(&out.stderr)));
        }
        times.push(seconds);
    }
    let cold = times.remove(0);
    Ok((cold, times))
}

fn pyvista(config: &PeersConfig, scene: &Path, stem: &str) -> Result<PyvistaRun, String> {
    let probe = command(&config.python)
        .args(["-c", "import pyvista"])
        .stderr(Stdio::piped())
        .output();
    match probe {
        Err(e) => {
            return Err(format!(
                "pyvista not importable (TILESHADE_PEERS_PYTHON={}: {e}): skipped",
                config.python
            ))
        }
        Ok(out) if !out.status.success() => {
            return Err(format!(
                "pyvista not importable with {} ({}; set TILESHADE_PEERS_PYTHON): skipped",
                config.python,
                last_line(&out.stderr)
            ))
        }
        Ok(_) => {}
    }
    let json = config.work_dir.join(format!("{stem}-pyvista.json"));
    let png = config.work_dir.join(format!("{stem}-pyvista.png"));
    let out = command(&config.python)
        .arg(config.scripts_dir.join("pyvista_frame.py"))
        .arg(scene)
        .arg("--frames")
        .arg(config.frames.to_string())
        .arg("--out")
        .arg(&png)
        .arg("--json")
        .arg(&json)
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| format!("pyvista: {} did not start: {e}", config.python))?;
    if !out.status.success() {
        return Err(format!(
            "pyvista failed on this scene: {}",
            last_line(&out.stderr)
        ));
    }
    let text = std::fs::read_to_string(&json)
        .map_err(|e| format!("pyvista: cannot read {}: {e}", json.display()))?;
    parse_pyvista(&text).map_err(|e| format!("pyvista: {}: {e}", json.display()))
}

fn f3d(config: &PeersConfig, scene: &Path, stem: &str) -> Result<F3dRun, String> {
    for (program, why) in [
        (config.f3d.as_str(), "TILESHADE_PEERS_F3D"),
        ("xvfb-run", "PATH"),
        ("python3", "PATH"),
    ] {
        if !on_path(program) {
            return Err(format!("f3d: {program} not found ({why}): skipped"));
        }
    }
    let json = config.work_dir.join(format!("{stem}-f3d.json"));
    let png = config.work_dir.join(format!("{stem}-f3d.png"));
    let out = command(config.scripts_dir.join("f3d_frame.sh"))
        .arg(scene)
        .arg(&png)
        .arg("--frames")
        .arg(config.frames.to_string())
        .arg("--json")
        .arg(&json)
        .arg("--f3d")
        .arg(&config.f3d)
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| format!("f3d: f3d_frame.sh did not start: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "f3d failed on this scene: {}",
            last_line(&out.stderr)
        ));
    }
    let text = std::fs::read_to_string(&json)
        .map_err(|e| format!("f3d: cannot read {}: {e}", json.display()))?;
    parse_f3d(&text).map_err(|e| format!("f3d: {}: {e}", json.display()))
}

/// Runs tileshade's own process, then [`FRAME_ROUNDS`] rounds of PyVista and `time_frames`
/// (tileshade's median GPU frame, ms, timed again), then f3d on the scene file `scene` of the
/// case whose compute result is `compute`; files are named after `stem`.
pub fn run_peers(
    config: &PeersConfig,
    scene: &Path,
    stem: &str,
    compute: Option<&BackendResult>,
    time_frames: &mut dyn FnMut() -> Option<f64>,
) -> PeerResult {
    let mut r = PeerResult::default();
    if let Err(e) = std::fs::create_dir_all(&config.work_dir) {
        r.notes.push(format!(
            "peers: cannot create {}: {e}: skipped",
            config.work_dir.display()
        ));
        return r;
    }
    let png = config.work_dir.join(format!("{stem}-tileshade.png"));
    match tileshade_process(config, scene, &png) {
        Ok((cold, warm)) => {
            r.tileshade_proc_cold_s = Some(cold);
            r.tileshade_proc_s = Some(Spread::of(&warm));
        }
        Err(e) => r.notes.push(format!("tileshade process: {e}")),
    }
    for round in 0..FRAME_ROUNDS {
        // PyVista first: when it is missing, no tileshade frames are timed for nothing.
        match pyvista(config, scene, stem) {
            Ok(p) => {
                r.frame_rounds.push(FrameRound {
                    tileshade_ms: time_frames(),
                    pyvista_ms: p.median_ms,
                });
                if round == 0 {
                    r.pyvista = Some(p);
                }
            }
            Err(e) => {
                r.notes.push(e);
                break; // not installed, or cannot draw the scene: the same every round
            }
        }
    }
    match f3d(config, scene, stem) {
        Ok(f) => r.f3d = Some(f),
        Err(e) => r.notes.push(e),
    }
    let proc = r.tileshade_proc_s.as_ref().map(|s| s.median);
    let frame = r.pyvista_frame_ms();
    r.frame_over_pyvista = ratio(r.tileshade_frame_ms(), frame);
    r.wall_over_pyvista = ratio(compute.map(|c| c.wall_ms.median), frame);
    r.proc_over_pyvista = ratio(proc, r.pyvista.as_ref().map(|p| p.process_s));
    r.proc_over_f3d = ratio(proc, r.f3d.as_ref().map(|f| f.median_s));
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// As `pyvista_frame.py` writes it (bench/peers/README.md).
    const PYVISTA: &str = r#"{
 "peer": "pyvista",
 "pyvista_version": "0.46.4",
 "vtk_version": "9.5.2",
 "gl_renderer": "llvmpipe (LLVM 15.0.6, 256 bits)",
 "gl_version": "4.5 (Core Profile) Mesa 22.3.6",
 "scene": "bench/peers/scenes/torus-200k.toml",
 "frames_ms": [41.2, 39.8, 40.5],
 "median_ms": 40.5,
 "min_ms": 39.8,
 "process_s": 2.731,
 "width": 1920,
 "height": 1080,
 "triangles": 200000
}"#;

    /// As `f3d_frame.py` writes it.
    const F3D: &str = r#"{"peer": "f3d", "f3d_version": "1.3.1", "vtk_version": "9.1.0",
 "command": ["f3d", "--output", "f.png"], "process_s": [1.5, 1.25, 1.75],
 "median_s": 1.5, "width": 1920, "height": 1080}"#;

    #[test]
    fn peer_json_parses() {
        let p = parse_pyvista(PYVISTA).expect("pyvista JSON");
        assert_eq!(p.pyvista_version, "0.46.4");
        assert_eq!(p.frames_ms, [41.2, 39.8, 40.5]);
        assert_eq!(p.median_ms, Some(40.5));
        assert_eq!(p.process_s, 2.731);
        assert_eq!(
            (p.width, p.height, p.triangles),
            (1920, 1080, Some(200_000))
        );
        let f = parse_f3d(F3D).expect("f3d JSON");
        assert_eq!(f.f3d_version.as_deref(), Some("1.3.1"));
        assert_eq!(f.process_s, [1.5, 1.25, 1.75]);
        assert_eq!(f.median_s, 1.5);
        // The wrong peer, or no JSON, is an error that says so.
        assert!(parse_pyvista(F3D).unwrap_err().contains("not \"pyvista\""));
        assert!(parse_f3d("{").unwrap_err().contains("not JSON"));
        assert!(parse_pyvista(r#"{"peer": "pyvista"}"#)
            .unwrap_err()
            .contains("process_s"));
    }

    #[test]
    fn ratios_and_programs() {
        assert_eq!(ratio(Some(3.0), Some(2.0)), Some(1.5));
        assert_eq!(ratio(Some(3.0), Some(0.0)), None);
        assert_eq!(ratio(None, Some(2.0)), None);
        assert!(on_path("sh"));
        assert!(!on_path("/nonexistent/f3d"));
        assert!(!on_path("surely-no-such-program-here"));
        assert_eq!(
            last_line(b"a\nTraceback\nModuleNotFoundError: x\n\n"),
            "ModuleNotFoundError: x"
        );
    }

    #[test]
    fn missing_python_is_a_skip_note() {
        let dir = std::env::temp_dir().join(format!("tileshade-peers-{}", std::process::id()));
        let config = PeersConfig {
            python: String::from("/nonexistent/python"),
            f3d: String::from("/nonexistent/f3d"),
            frames: 1,
            scripts_dir: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bench/peers"),
            work_dir: dir.clone(),
            device: None,
        };
        let err = pyvista(&config, Path::new("x.toml"), "x").expect_err("no python");
        assert!(err.starts_with("pyvista not importable"), "{err}");
        assert!(err.ends_with("skipped"), "{err}");
        let err = f3d(&config, Path::new("x.toml"), "x").expect_err("no f3d");
        assert_eq!(
            err,
            "f3d: /nonexistent/f3d not found (TILESHADE_PEERS_F3D): skipped"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
