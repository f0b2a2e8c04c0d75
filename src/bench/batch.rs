//! `tileshade bench --batch`: thumbnails of the shared meshes (a turntable of each at
//! 256×256, 100 images for the five default meshes) rendered by one `tileshade render`
//! process, by two processes in parallel (`--shard 1/2`, `2/2`), and by one process per
//! image; and, in this process, the views of one mesh rendered from one upload
//! ([`crate::backend::Backend::render_views`]) against one [`crate::backend::Backend::render`] per view. The images of
//! the three process runs must be byte-identical.

use crate::atomic_file::write_atomically;
use crate::backend::{self, BackendConfig, BackendKind};
use crate::error::{Error, Result};
use crate::frame::RenderOptions;
use crate::scene::{
    frame_camera, load_mesh_scene_with, turntable_azimuth, Camera, Framing, MeshSceneOptions, Scene,
};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The meshes of the batch case when `--scenes` names none: the small and medium shared
/// meshes, so that the per-image side stays within minutes on lavapipe.
pub const DEFAULT_MESHES: [&str; 5] = ["bunny-lowres", "ship", "spider", "teapot", "teapots"];
/// Images the batch case aims at.
pub const IMAGES: u32 = 100;
/// Side of a thumbnail.
pub const SIDE: u32 = 256;
/// The mesh whose views compare `render_views` with one `render` per view.
pub const VIEWS_MESH: &str = "bunny";

/// How to run the batch case.
#[derive(Clone, Debug)]
pub struct BatchConfig {
    /// The OBJ files of the thumbnails.
    pub meshes: Vec<PathBuf>,
    /// The `tileshade` executable the process runs start.
    pub exe: PathBuf,
    /// Folder for the thumbnails and batch.json.
    pub out: PathBuf,
    pub renderer: BackendConfig,
    /// Device flag handed to the processes.
    pub device: Option<String>,
    /// The mesh of the in-process views comparison, when it exists.
    pub views_mesh: Option<PathBuf>,
}

/// One way of rendering the thumbnails.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Throughput {
    pub what: String,
    pub images: u32,
    pub processes: u32,
    pub seconds: f64,
    pub images_per_second: f64,
}

/// What the batch case measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BatchReport {
    pub size: String,
    pub meshes: Vec<String>,
    pub views_per_mesh: u32,
    pub lp_num_threads: Option<String>,
    pub runs: Vec<Throughput>,
    /// Thumbnails whose bytes differ between the runs (must be 0).
    pub mismatched_images: u32,
    /// In-process views of [`VIEWS_MESH`]: one upload vs one `render` per view.
    pub views: Option<ViewsComparison>,
}

/// `render_views` against one `render` per view, in one process.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ViewsComparison {
    pub mesh: String,
    pub triangles: usize,
    pub views: u32,
    pub render_views_ms_per_view: f64,
    pub render_ms_per_view: f64,
}

fn throughput(what: &str, images: u32, processes: u32, seconds: f64) -> Throughput {
    Throughput {
        what: what.to_string(),
        images,
        processes,
        seconds,
        images_per_second: f64::from(images) / seconds.max(1e-9),
    }
}

/// `tileshade render` with the common flags of the case.
fn render_command(config: &BatchConfig) -> Command {
    let mut cmd = Command::new(&config.exe);
    cmd.arg("render")
        .arg("--size")
        .arg(format!("{SIDE}x{SIDE}"));
    if let Some(d) = &config.device {
        cmd.arg("--device").arg(d);
    }
    cmd
}

/// Runs `cmd` and errors with its stderr when it fails.
fn run_checked(mut cmd: Command) -> Result<()> {
    let out = cmd
        .output()
        .map_err(|e| Error::invalid(format!("cannot run {:?}: {e}", cmd.get_program())))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(Error::invalid(format!(
            "{:?} failed: {}",
            cmd.get_args().collect::<Vec<_>>(),
            String::from_utf8_lossy(&out.stderr)
        )))
    }
}

/// A fresh, empty folder.
fn fresh_dir(dir: &Path) -> Result<()> {
    let io = |source| Error::Io {
        path: dir.display().to_string(),
        source,
    };
    if dir.exists() {
        std::fs::remove_dir_all(dir).map_err(io)?;
    }
    std::fs::create_dir_all(dir).map_err(io)
}

/// One batch process (or `shards` in parallel) rendering every thumbnail into `dir`.
fn batch_processes(config: &BatchConfig, views: u32, shards: u32, dir: &Path) -> Result<f64> {
    fresh_dir(dir)?;
    let start = Instant::now();
    let mut children = Vec::new();
    for k in 1..=shards {
        let mut cmd = render_command(config);
        cmd.args(&config.meshes)
            .arg("--turntable")
            .arg(views.to_string())
            .arg("-o")
            .arg(dir.join("{name}-{n}.png"));
        if shards > 1 {
            cmd.arg("--shard").arg(format!("{k}/{shards}"));
        }
        children.push(std::thread::spawn(move || run_checked(cmd)));
    }
    for child in children {
        child
            .join()
            .map_err(|_| Error::internal("a bench thread panicked"))??;
    }
    Ok(start.elapsed().as_secs_f64())
}

/// One process per thumbnail, one after another.
fn per_image_processes(config: &BatchConfig, views: u32, dir: &Path) -> Result<f64> {
    fresh_dir(dir)?;
    let start = Instant::now();
    for mesh in &config.meshes {
        let stem = mesh
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        for n in 0..views {
            let mut cmd = render_command(config);
            cmd.arg(mesh)
                .arg("--azimuth")
                .arg(turntable_azimuth(0.0, n, views).to_string())
                .arg("-o")
                .arg(dir.join(format!("{stem}-{n}.png")));
            run_checked(cmd)?;
        }
    }
    Ok(start.elapsed().as_secs_f64())
}

/// Files of `a` whose bytes differ from (or are missing in) `b`, and files missing in
/// `a` that `b` has.
fn mismatches(a: &Path, b: &Path) -> Result<u32> {
    let names = |dir: &Path| -> Result<Vec<std::ffi::OsString>> {
        let mut v: Vec<_> = std::fs::read_dir(dir)
            .map_err(|source| Error::Io {
                path: dir.display().to_string(),
                source,
            })?
            .filter_map(|e| e.ok().map(|e| e.file_name()))
            .collect();
        v.sort();
        Ok(v)
    };
    let (na, nb) = (names(a)?, names(b)?);
    let mut bad = na.iter().filter(|n| !nb.contains(n)).count() as u32;
    bad += nb.iter().filter(|n| !na.contains(n)).count() as u32;
    for n in na.iter().filter(|n| nb.contains(n)) {
        if std::fs::read(a.join(n)).ok() != std::fs::read(b.join(n)).ok() {
            bad += 1;
        }
    }
    Ok(bad)
}

/// Milliseconds per view of `render_views` and of one `render` per view.
fn compare_views(config: &BatchConfig, path: &Path, views: u32) -> Result<ViewsComparison> {
    let options = RenderOptions::new(SIDE, SIDE);
    let (scene, _) = load_mesh_scene_with(path, &MeshSceneOptions::new(1.0))?;
    let cameras: Vec<Camera> = (0..views)
        .map(|n| {
            let framing = Framing {
                azimuth_degrees: turntable_azimuth(0.0, n, views),
                ..Framing::default()
            };
            frame_camera(&scene.instances, 1.0, &framing)
                .ok_or_else(|| Error::load(path.display().to_string(), None, "no vertices"))
        })
        .collect::<Result<_>>()?;
    let mut renderer = backend::open(BackendKind::Compute, &config.renderer)?;
    // Warm-up: the kernels of this specialisation are compiled on the first frame.
    renderer.render(&scene, &options)?;
    let mut best = (f64::MAX, f64::MAX);
    for _ in 0..3 {
        let start = Instant::now();
        let mut failure = None;
        renderer.render_views(&scene, &cameras, &options, &mut |o| {
            if let Err(e) = o.result {
                failure.get_or_insert(e);
            }
            Ok(())
        })?;
        if let Some(e) = failure {
            return Err(e);
        }
        best.0 = best.0.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        for camera in &cameras {
            let view = Scene {
                camera: *camera,
                ..scene.clone()
            };
            renderer.render(&view, &options)?;
        }
        best.1 = best.1.min(start.elapsed().as_secs_f64());
    }
    let per_view = |s: f64| s * 1e3 / f64::from(views);
    Ok(ViewsComparison {
        mesh: path.display().to_string(),
        triangles: scene.triangle_count(),
        views,
        render_views_ms_per_view: per_view(best.0),
        render_ms_per_view: per_view(best.1),
    })
}

/// Runs the batch case and writes `batch.json` into `config.out`.
pub fn run_batch(config: &BatchConfig) -> Result<BatchReport> {
    if config.meshes.is_empty() {
        return Err(Error::invalid("--batch: no meshes"));
    }
    let meshes = config.meshes.len() as u32;
    let views = IMAGES.div_ceil(meshes);
    let images = views * meshes;
    let mut runs = Vec::new();
    let one = config.out.join("batch-one-process");
    let two = config.out.join("batch-two-processes");
    let each = config.out.join("batch-process-per-image");
    eprintln!("bench --batch: {images} thumbnails in one process ...");
    runs.push(throughput(
        "one process",
        images,
        1,
        batch_processes(config, views, 1, &one)?,
    ));
    eprintln!("bench --batch: ... in two processes (--shard 1/2, 2/2) ...");
    runs.push(throughput(
        "two processes in parallel",
        images,
        2,
        batch_processes(config, views, 2, &two)?,
    ));
    eprintln!("bench --batch: ... one process per image ...");
    runs.push(throughput(
        "one process per image",
        images,
        images,
        per_image_processes(config, views, &each)?,
    ));
    let mismatched_images = mismatches(&one, &two)? + mismatches(&one, &each)?;
    let views_comparison = match &config.views_mesh {
        Some(path) => Some(compare_views(config, path, 20)?),
        None => None,
    };
    let report = BatchReport {
        size: format!("{SIDE}x{SIDE}"),
        meshes: config
            .meshes
            .iter()
            .map(|m| m.display().to_string())
            .collect(),
        views_per_mesh: views,
        lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
        runs,
        mismatched_images,
        views: views_comparison,
    };
    let json = serde_json::to_string_pretty(&report)
        .map_err(|e| Error::internal(format!("batch.json: {e}")))?;
    write_atomically(&config.out.join("batch.json"), json.as_bytes())?;
    Ok(report)
}

/// The report as a table.
pub fn table(report: &BatchReport) -> String {
    let mut s = format!(
        "batch: {} meshes x {} views at {} (LP_NUM_THREADS={})\n",
        report.meshes.len(),
        report.views_per_mesh,
        report.size,
        report.lp_num_threads.as_deref().unwrap_or("unset")
    );
    for r in &report.runs {
        s += &format!(
            "  {:<28} {:>4} images {:>8.2} s {:>8.2} images/s\n",
            r.what, r.images, r.seconds, r.images_per_second
        );
    }
    s += &format!(
        "  images differing between the runs: {}\n",
        report.mismatched_images
    );
    if let Some(v) = &report.views {
        s += &format!(
            "  {} views of {} ({} triangles) in one process: render_views {:.2} ms/view, \
             render per view {:.2} ms/view\n",
            v.views, v.mesh, v.triangles, v.render_views_ms_per_view, v.render_ms_per_view
        );
    }
    s
}
