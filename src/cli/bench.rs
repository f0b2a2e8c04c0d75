//! `tileshade bench`: the flags of the benchmark harness and its run function.

use super::args::{parse_size, ShadingArg};
use crate::bench::plan::{parse_count, parse_scene_arg, Design, Preset, SceneArg, Sweep, Terms};
use crate::bench::{batch, charts, report, run, RunConfig};
use crate::error::{Error, Result};
use crate::scene::ShadingModel;
use clap::ValueEnum;
use std::path::PathBuf;

/// `--preset`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PresetArg {
    /// About a minute on a 2-core lavapipe machine (release build); CI's smoke test.
    Quick,
    /// Every mesh, spheres and tori from 100 to 2M triangles, sizes 256² to 3840×2160,
    /// 1–8 lights, every model term on and off.
    Full,
}

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Starting point of the sweep; the flags below replace its axes.
    #[arg(long, value_enum, default_value = "quick")]
    pub preset: PresetArg,

    /// Scenes, comma-separated: mesh names from --meshes (teapot, bunny, dragon-200k, …),
    /// `sphere` / `torus` (at every --triangles count) or `sphere:20k` (one count).
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = parse_scene_arg)]
    pub scenes: Option<Vec<SceneArg>>,

    /// Bench exactly these scene files (comma-separated TOML paths): each is one case with
    /// its own camera, lights, materials and size; the sweep axes below do not apply.
    #[arg(long, value_name = "FILE.toml,…", value_delimiter = ',', conflicts_with_all = ["scenes", "triangles", "shading", "sizes", "lights", "terms", "grid"])]
    pub scene: Option<Vec<PathBuf>>,

    /// Also render each scene file with PyVista/VTK (bench/peers/pyvista_frame.py, Python
    /// from TILESHADE_PEERS_PYTHON, default python3) and f3d (bench/peers/f3d_frame.sh, when
    /// f3d and xvfb-run are on PATH), and time tileshade's own `render --scene` process; a
    /// peer that is missing is a note. Files in OUT/peers. Without --scene, the peers' own
    /// scene files (bench/peers/scenes/*.toml next to the crate) run after the preset's
    /// cases, so `--preset full --peers` is the whole comparison in one run
    #[arg(long)]
    pub peers: bool,

    /// Triangle counts of the analytic shapes, e.g. 100,10k,2M.
    #[arg(long, value_name = "N,…", value_delimiter = ',', value_parser = parse_count)]
    pub triangles: Option<Vec<u64>>,

    /// Shading models, e.g. flat,phong.
    #[arg(long, value_enum, value_name = "MODEL,…", value_delimiter = ',')]
    pub shading: Option<Vec<ShadingArg>>,

    /// Image sizes, e.g. 256x256,1920x1080.
    #[arg(long, value_name = "WxH,…", value_delimiter = ',', value_parser = parse_size)]
    pub sizes: Option<Vec<(u32, u32)>>,

    /// Light counts, e.g. 1,2,8 (point lights of the benchmark's light rig).
    #[arg(long, value_name = "N,…", value_delimiter = ',', value_parser = parse_lights)]
    pub lights: Option<Vec<u32>>,

    /// Model-term combinations: all, none, no-specular, no-attenuation, no-depth-cue, or
    /// terms joined by + (specular+depth-cue).
    #[arg(long, value_name = "TERMS,…", value_delimiter = ',', value_parser = Terms::parse)]
    pub terms: Option<Vec<Terms>>,

    /// Run every combination of the axes instead of one axis at a time.
    #[arg(long)]
    pub grid: bool,

    /// Timed frames per case and backend (after one warm-up frame).
    #[arg(long, value_name = "N", value_parser = parse_frames)]
    pub frames: Option<u32>,

    /// Folder of the OBJ meshes [default: ../shared/meshes next to the crate].
    #[arg(long, value_name = "DIR")]
    pub meshes: Option<PathBuf>,

    /// Folder for results.csv, results.json and the charts (created when missing).
    #[arg(long, short, value_name = "DIR", default_value = "bench-out")]
    pub out: PathBuf,

    /// Render the f64 reference only for cases with at most this many triangles.
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub reference_max_triangles: Option<u64>,

    /// Render the f64 reference only for cases with at most this many pixels.
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub reference_max_pixels: Option<u64>,

    /// Skip the f64 reference (no implementation error).
    #[arg(long)]
    pub no_reference: bool,

    /// Skip the vk-graphics baseline.
    #[arg(long)]
    pub no_graphics: bool,

    /// Write no PNG charts.
    #[arg(long)]
    pub no_charts: bool,

    /// Print the cases and exit without rendering.
    #[arg(long)]
    pub list: bool,

    /// Run only the batch case: 100 thumbnails (256x256 turntables of five shared
    /// meshes) by one `tileshade render` process, two in parallel and one process per
    /// image, and 20 views of the bunny from one upload vs one render each; a table and
    /// OUT/batch.json.
    #[arg(long, conflicts_with_all = ["scene", "peers", "list"])]
    pub batch: bool,

    /// Vulkan device: an index or part of a name from `tileshade devices`.
    #[arg(long, value_name = "NAME|INDEX", env = "TILESHADE_DEVICE")]
    pub device: Option<String>,

    /// Turn on the Khronos validation layer (slows every frame; for debugging).
    #[arg(long)]
    pub validation: bool,
}

fn parse_lights(text: &str) -> std::result::Result<u32, String> {
    let n: u32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a whole number"))?;
    if !(1..=64).contains(&n) {
        return Err(format!("{n}: the light count must be between 1 and 64"));
    }
    Ok(n)
}

fn parse_frames(text: &str) -> std::result::Result<u32, String> {
    let n: u32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a whole number"))?;
    if !(1..=1000).contains(&n) {
        return Err(format!("{n}: the frame count must be between 1 and 1000"));
    }
    Ok(n)
}

fn shading_model(arg: ShadingArg) -> ShadingModel {
    match arg {
        ShadingArg::Flat => ShadingModel::Flat,
        ShadingArg::Gouraud => ShadingModel::Gouraud,
        ShadingArg::Phong => ShadingModel::Phong,
    }
}

/// The sweep the flags ask for.
pub fn sweep(args: &BenchArgs) -> Result<Sweep> {
    let mut sweep = Sweep::preset(match args.preset {
        PresetArg::Quick => Preset::Quick,
        PresetArg::Full => Preset::Full,
    });
    if let Some(scenes) = &args.scenes {
        sweep.set_scenes(scenes);
    }
    if let Some(t) = &args.triangles {
        sweep.triangle_counts = t.clone();
    }
    if let Some(s) = &args.shading {
        sweep.shadings = s.iter().map(|&a| shading_model(a)).collect();
    }
    if let Some(s) = &args.sizes {
        sweep.sizes = s.clone();
    }
    if let Some(l) = &args.lights {
        sweep.lights = l.clone();
    }
    if let Some(t) = &args.terms {
        sweep.terms = t.clone();
    }
    if args.grid {
        sweep.design = Design::Grid;
    }
    if let Some(f) = args.frames {
        sweep.frames = f;
    }
    if let Some(n) = args.reference_max_triangles {
        sweep.reference_max_triangles = n;
    }
    if let Some(n) = args.reference_max_pixels {
        sweep.reference_max_pixels = n;
    }
    if let Some(files) = &args.scene {
        sweep.scene_file_cases = files
            .iter()
            .map(|path| crate::bench::scenes::scene_file_case(path))
            .collect::<Result<_>>()?;
    } else if args.peers {
        sweep.appended_cases = peer_scene_files()?
            .iter()
            .map(|path| {
                crate::bench::scenes::scene_file_case(path).map_err(|e| {
                    Error::invalid(format!(
                        "--peers: {e} (the torus mesh is made by `python3 \
                         bench/peers/make_torus.py bench/peers/scenes/torus-200k.obj`)"
                    ))
                })
            })
            .collect::<Result<_>>()?;
    }
    Ok(sweep)
}

/// The peers' scene files, `bench/peers/scenes/*.toml` next to the crate (else from the
/// working folder), sorted.
fn peer_scene_files() -> Result<Vec<PathBuf>> {
    let dir = next_to_crate("bench/peers/scenes");
    let entries = std::fs::read_dir(&dir).map_err(|source| Error::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Error::invalid(format!(
            "--peers without --scene: no scene files (*.toml) in {}",
            dir.display()
        )));
    }
    Ok(files)
}

/// `../shared/meshes` next to the crate, else `../shared/meshes` from the working folder.
fn default_meshes_dir() -> PathBuf {
    next_to_crate("../shared/meshes")
}

/// The folder `relative` to the crate's source when it is there (a build run where it was
/// made), else `relative` to the working folder.
fn next_to_crate(relative: &str) -> PathBuf {
    let beside_crate = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(relative);
    if beside_crate.is_dir() {
        beside_crate
    } else {
        PathBuf::from(relative)
    }
}

/// `--batch`: the batch case alone.
fn run_batch_case(args: &BenchArgs) -> Result<()> {
    let dir = args.meshes.clone().unwrap_or_else(default_meshes_dir);
    let meshes = batch::DEFAULT_MESHES
        .iter()
        .map(|m| dir.join(format!("{m}.obj")))
        .collect::<Vec<_>>();
    if let Some(missing) = meshes.iter().find(|m| !m.is_file()) {
        return Err(Error::invalid(format!(
            "--batch: no {} (set the folder with --meshes)",
            missing.display()
        )));
    }
    let exe = std::env::current_exe()
        .map_err(|e| Error::internal(format!("no path to this executable: {e}")))?;
    std::fs::create_dir_all(&args.out).map_err(|source| Error::Io {
        path: args.out.display().to_string(),
        source,
    })?;
    let views_mesh = dir.join(format!("{}.obj", batch::VIEWS_MESH));
    let config = batch::BatchConfig {
        meshes,
        exe,
        out: args.out.clone(),
        renderer: super::backend_config(args.device.as_deref(), args.validation),
        device: args.device.clone(),
        views_mesh: views_mesh.is_file().then_some(views_mesh),
    };
    let report = batch::run_batch(&config)?;
    print!("{}", batch::table(&report));
    println!("wrote {}", args.out.join("batch.json").display());
    if report.mismatched_images > 0 {
        return Err(Error::invalid(format!(
            "--batch: {} thumbnails differ between the runs",
            report.mismatched_images
        )));
    }
    Ok(())
}

pub fn run_bench(args: &BenchArgs) -> Result<()> {
    if args.batch {
        return run_batch_case(args);
    }
    let sweep = sweep(args)?;
    let config = RunConfig {
        meshes_dir: args.meshes.clone().unwrap_or_else(default_meshes_dir),
        scenes_explicit: args.scenes.is_some(),
        renderer: super::backend_config(args.device.as_deref(), args.validation),
        graphics: !args.no_graphics,
        reference: !args.no_reference,
        progress: true,
        peers: args.peers.then(|| {
            crate::bench::peers::PeersConfig::from_env(
                sweep.frames,
                args.out.join("peers"),
                args.device.clone(),
            )
        }),
        sweep,
    };
    if config.sweep.cases().is_empty() {
        return Err(Error::invalid(
            "the sweep has no cases: --scenes, --shading, --sizes, --lights and --terms must \
             each name at least one value",
        ));
    }
    if args.list {
        let (cases, notes) = run::resolve_cases(&config)?;
        for c in &cases {
            println!("{}", c.id());
        }
        for n in notes {
            println!("note: {n}");
        }
        println!("{} cases", cases.len());
        return Ok(());
    }
    let report_data = run(&config)?;
    print!("{}", report::table(&report_data));
    let mut written = report::write_files(&report_data, &args.out)?;
    if !args.no_charts {
        if !charts::font_available() {
            eprintln!(
                "warning: neither the embedded font nor TILESHADE_FONT could be registered: \
                 charts are drawn without text"
            );
        }
        let base = config.sweep.base_case();
        written.extend(charts::write_all(&report_data, base.as_ref(), &args.out)?);
    }
    for p in &written {
        println!("wrote {}", p.display());
    }
    let failed = report_data
        .cases
        .iter()
        .filter(|c| !c.errors.is_empty())
        .count();
    if failed > 0 {
        return Err(Error::invalid(format!(
            "{failed} of {} cases failed (see the table and results.json)",
            report_data.cases.len()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::args::{Cli, Command};
    use clap::Parser;

    #[test]
    fn peers_without_scene_files_take_the_peers_own_scenes() {
        // `--preset full --peers` parses; the scene files it appends are the six of
        // bench/peers/scenes, sorted (loading them needs the generated torus mesh, which
        // CI does not make, so only the list is checked here).
        let args = parse(&["--preset", "full", "--peers"]).unwrap();
        assert!(args.peers && args.scene.is_none());
        let files = peer_scene_files().unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "bunny-gouraud.toml",
                "bunny.toml",
                "dragon-200k-gouraud.toml",
                "dragon-200k.toml",
                "torus-200k-gouraud.toml",
                "torus-200k.toml"
            ]
        );
    }

    fn parse(args: &[&str]) -> std::result::Result<BenchArgs, String> {
        let mut argv = vec!["tileshade", "bench"];
        argv.extend_from_slice(args);
        match Cli::try_parse_from(argv) {
            Ok(Cli {
                command: Command::Bench(b),
            }) => Ok(b),
            Ok(_) => Err("not bench".into()),
            Err(e) => Err(e.to_string()),
        }
    }

    #[test]
    fn flags_build_the_sweep() {
        let args = parse(&[
            "--preset",
            "full",
            "--scenes",
            "sphere,teapot",
            "--triangles",
            "1k,2M",
            "--shading",
            "flat,phong",
            "--sizes",
            "64x64",
            "--lights",
            "1,3",
            "--terms",
            "none,specular+attenuation",
            "--frames",
            "2",
        ])
        .expect("valid flags");
        let s = sweep(&args).unwrap();
        assert_eq!(s.meshes, ["teapot"]);
        assert_eq!(s.triangle_counts, [1_000, 2_000_000]);
        assert_eq!(s.shadings, [ShadingModel::Flat, ShadingModel::Phong]);
        assert_eq!(s.frames, 2);
        // Scenes teapot, sphere-1k, sphere-2M × 2 shadings; the base lights (2) and terms
        // (all) are not on their axes, so the bases are 1 light and none: + L3 + SA.
        let cases = s.cases();
        assert_eq!(cases.len(), 6 + 1 + 1);
        assert_eq!(cases[0].id(), "teapot/flat/64x64/L1/-");
        assert!(cases.iter().any(|c| c.id() == "teapot/phong/64x64/L3/-"));
        assert!(cases.iter().any(|c| c.id() == "teapot/phong/64x64/L1/SA"));
    }

    #[test]
    fn errors_name_the_flag() {
        for (args, flag) in [
            (vec!["--sizes", "0x5"], "--sizes"),
            (vec!["--lights", "0"], "--lights"),
            (vec!["--terms", "shadows"], "--terms"),
            (vec!["--scenes", "cube:5"], "--scenes"),
            (vec!["--triangles", "many"], "--triangles"),
            (vec!["--frames", "0"], "--frames"),
            (vec!["--shading", "toon"], "--shading"),
        ] {
            let err = parse(&args).expect_err("invalid");
            assert!(err.contains(flag), "{err}");
        }
    }
}
