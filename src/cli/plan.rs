//! What one `tileshade render` run will write, decided before anything renders: the
//! inputs, the views of each, every file of every image from the `-o` template and
//! `--outputs` (two files with one path are an error), the `--shard` slice and what
//! `--skip-existing` leaves out.

use super::args::RenderArgs;
use super::batch_args::Shard;
use super::inputs::expand_inputs;
use super::template::{Fields, Template};
use crate::atomic_file::parent_dir;
use crate::error::{Error, Result};
use crate::outputs::{
    color_format, planned_files, suffixed_path, FileFormat, OutputFile, OutputKind,
};
use crate::scene::framing::DEFAULT_ELEVATION_DEGREES;
use crate::scene::{turntable_azimuth, Framing};
use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

/// One thing to render views of.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// The mesh file; `None` for the scene file or the demo of the flags.
    pub mesh: Option<PathBuf>,
    /// `{name}`: the file's stem (`demo` for the demo).
    pub name: String,
    /// `{ext}`: the file's extension without the dot.
    pub ext: String,
}

impl Input {
    /// How messages name it.
    pub fn shown(&self) -> String {
        self.mesh
            .as_ref()
            .map_or_else(|| self.name.clone(), |p| p.display().to_string())
    }
}

/// One view of every input.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewSpec {
    /// `{view}`.
    pub label: String,
    /// The framing of the automatic camera; `None`: the camera the other flags give
    /// (the single view of a run without --views / --turntable).
    pub framing: Option<Framing>,
}

/// One image: an input seen from one view, and where each of its files goes.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub input: usize,
    pub view: usize,
    /// The colour image's encoding (from its path's extension).
    pub color: FileFormat,
    /// `(file, path)`, one per file of `planned_files(--outputs, color)`, in that order.
    pub files: Vec<(OutputFile, PathBuf)>,
}

impl Job {
    /// The path of `file` (empty when the job does not write it).
    pub fn path_of(&self, file: OutputFile) -> PathBuf {
        self.files
            .iter()
            .find(|(f, _)| *f == file)
            .map_or_else(PathBuf::new, |(_, p)| p.clone())
    }

    /// The path that names the image in messages: its first file's.
    pub fn shown(&self) -> &Path {
        self.files
            .first()
            .map_or(Path::new(""), |(_, p)| p.as_path())
    }
}

/// The path of `file` of the image `fields` names: with `{output}` in the template, the
/// template expanded with the output's name; without it, the outputs' own suffix rule
/// (`outputs::output_path`, [`suffixed_path`]) on the expanded path: `out.png` →
/// `out-depth.png`, `out-depth.npy`. Either way every file but the colour one takes its
/// format's extension.
fn file_path(template: &Template, fields: &Fields<'_>, file: OutputFile) -> PathBuf {
    let fields = Fields {
        output: file.kind.name(),
        ..*fields
    };
    let expanded = template.expand(&fields);
    if !template.has_output() {
        // Braces left in `expanded` came from `{{`/`}}`: taken literally.
        return suffixed_path(&expanded, file);
    }
    if file.kind == OutputKind::Color {
        expanded
    } else {
        expanded.with_extension(file.format.extension())
    }
}

/// Everything a run renders, in order: jobs of one input are consecutive.
#[derive(Debug)]
pub struct Plan {
    pub inputs: Vec<Input>,
    pub views: Vec<ViewSpec>,
    /// The jobs to render: this shard's, without the skipped ones.
    pub jobs: Vec<Job>,
    /// Jobs of every shard.
    pub total: usize,
    /// This shard's jobs left out by --skip-existing.
    pub skipped: usize,
}

/// The views the flags ask for.
fn view_specs(args: &RenderArgs) -> Vec<ViewSpec> {
    let framing = |view, azimuth, elevation| {
        Framing::from_flags(args.fill, view, azimuth, elevation, args.fov)
    };
    if let Some(list) = &args.views {
        return list
            .0
            .iter()
            .map(|(name, view)| ViewSpec {
                label: name.clone(),
                framing: Some(framing(Some(*view), None, None)),
            })
            .collect();
    }
    if let Some(n) = args.turntable {
        let start = args.azimuth.unwrap_or(0.0);
        let elevation = args.elevation.unwrap_or(DEFAULT_ELEVATION_DEGREES);
        return (0..n)
            .map(|i| {
                let azimuth = turntable_azimuth(start, i, n);
                ViewSpec {
                    label: format!("az{azimuth}"),
                    framing: Some(framing(None, Some(azimuth), Some(elevation))),
                }
            })
            .collect();
    }
    let label = args.view.map_or_else(
        || String::from("default"),
        |v| format!("{v:?}").to_ascii_lowercase(),
    );
    vec![ViewSpec {
        label,
        framing: None,
    }]
}

/// The inputs the arguments name.
fn inputs(args: &RenderArgs) -> Result<Vec<Input>> {
    let text = |s: Option<&std::ffi::OsStr>| s.map(|s| s.to_string_lossy().into_owned());
    if !args.mesh.is_empty() {
        return Ok(expand_inputs(&args.mesh)?
            .into_iter()
            .map(|path| Input {
                name: text(path.file_stem()).unwrap_or_else(|| String::from("mesh")),
                ext: text(path.extension()).unwrap_or_default(),
                mesh: Some(path),
            })
            .collect());
    }
    Ok(vec![match &args.scene {
        Some(path) => Input {
            mesh: None,
            name: text(path.file_stem()).unwrap_or_else(|| String::from("scene")),
            ext: text(path.extension()).unwrap_or_default(),
        },
        None => Input {
            mesh: None,
            name: String::from("demo"),
            ext: String::new(),
        },
    }])
}

/// `path` without `.` components and repeated separators, so that spellings of one
/// path compare equal.
fn normalized(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect()
}

/// The jobs of the K-th of N contiguous slices of `total` jobs: `[⌊(K−1)M/N⌋, ⌊KM/N⌋)`.
pub fn shard_range(shard: Shard, total: usize) -> std::ops::Range<usize> {
    let m = total as u64;
    let (k, n) = (u64::from(shard.index), u64::from(shard.count));
    ((k - 1) * m / n) as usize..(k * m / n) as usize
}

impl Plan {
    /// The plan of `args`: every file of `--outputs` of every image. Errors (before
    /// anything renders) on a bad template, two files with one path, a colour path that
    /// is not .png/.jpg/.jpeg, a file in a folder that does not exist, JPEG with
    /// --transparent or --png-bits 16, or inputs that expand to nothing.
    pub fn new(args: &RenderArgs) -> Result<Plan> {
        let template = Template::parse(&args.output)?;
        let inputs = inputs(args)?;
        let views = view_specs(args);
        let mut jobs = Vec::with_capacity(inputs.len() * views.len());
        let mut owners: BTreeMap<PathBuf, Owner> = BTreeMap::new();
        for (i, input) in inputs.iter().enumerate() {
            for (v, view) in views.iter().enumerate() {
                let fields = Fields {
                    name: &input.name,
                    ext: &input.ext,
                    view: &view.label,
                    index: v,
                    output: OutputKind::Color.name(),
                };
                let color = color_format(&template.expand(&fields))?;
                super::render::write_options(args, color)?;
                let planned = planned_files(args.outputs, color);
                let mut files = Vec::with_capacity(planned.len());
                for file in planned {
                    let path = file_path(&template, &fields, file);
                    let owner = Owner {
                        input: i,
                        view: v,
                        output: file.kind.name(),
                    };
                    if let Some(first) = owners.insert(normalized(&path), owner) {
                        let names = Names {
                            inputs: &inputs,
                            views: &views,
                            outputs: args.outputs.kinds().count(),
                        };
                        return Err(collision(&template, &path, &names, first, owner));
                    }
                    files.push((file, path));
                }
                jobs.push(Job {
                    input: i,
                    view: v,
                    color,
                    files,
                });
            }
        }
        for (_, path) in jobs.iter().flat_map(|job| &job.files) {
            let dir = parent_dir(path);
            if !dir.is_dir() {
                return Err(Error::invalid(format!(
                    "--output {}: the folder {} does not exist",
                    path.display(),
                    dir.display()
                )));
            }
        }
        let total = jobs.len();
        if let Some(shard) = args.shard {
            let range = shard_range(shard, total);
            jobs = jobs.drain(range).collect();
        }
        let before = jobs.len();
        if args.skip_existing {
            // An image is left out only when every one of its files is there.
            jobs.retain(|job| !job.files.iter().all(|(_, p)| p.exists()));
        }
        let skipped = before - jobs.len();
        Ok(Plan {
            inputs,
            views,
            jobs,
            total,
            skipped,
        })
    }

    /// Jobs of this shard (rendered or skipped).
    pub fn in_shard(&self) -> usize {
        self.jobs.len() + self.skipped
    }
}

/// Which output of which image a path belongs to.
#[derive(Clone, Copy, Debug)]
struct Owner {
    input: usize,
    view: usize,
    output: &'static str,
}

/// What a collision message names owners with.
struct Names<'a> {
    inputs: &'a [Input],
    views: &'a [ViewSpec],
    /// Outputs per image (their names are shown when there are several).
    outputs: usize,
}

impl Names<'_> {
    fn of(&self, o: Owner) -> String {
        let (input, view) = (self.inputs[o.input].shown(), &self.views[o.view].label);
        if self.outputs > 1 {
            format!("{input} (view {view}, output {})", o.output)
        } else {
            format!("{input} (view {view})")
        }
    }
}

/// The error of two outputs written to `path`.
fn collision(
    template: &Template,
    path: &Path,
    names: &Names<'_>,
    first: Owner,
    second: Owner,
) -> Error {
    let hint = if template.has_placeholders() {
        "tell them apart with more of {name}, {ext}, {view}, {n}, {output}"
    } else {
        "use a template such as 'out/{name}-{view}.png'"
    };
    Error::invalid(format!(
        "--output {}: two images would be written to {}: {} and {}; {hint}",
        template.given().display(),
        path.display(),
        names.of(first),
        names.of(second),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_jobs() {
        for total in [0usize, 1, 5, 24, 101] {
            for count in 1..=7u32 {
                let mut covered = Vec::new();
                for index in 1..=count {
                    let r = shard_range(Shard { index, count }, total);
                    assert!(r.len() <= total.div_ceil(count as usize));
                    covered.extend(r);
                }
                assert_eq!(covered, (0..total).collect::<Vec<_>>(), "{total}/{count}");
            }
        }
    }

    #[test]
    fn turntable_azimuths_are_even() {
        assert_eq!(turntable_azimuth(0.0, 0, 8), 0.0);
        assert_eq!(turntable_azimuth(0.0, 3, 8), 135.0);
        assert_eq!(turntable_azimuth(10.0, 1, 4), 100.0);
    }

    fn args(argv: &[&str]) -> RenderArgs {
        use crate::cli::args::{Cli, Command};
        use clap::Parser;
        let mut all = vec!["tileshade", "render"];
        all.extend_from_slice(argv);
        match Cli::try_parse_from(all) {
            Ok(Cli {
                command: Command::Render(r),
            }) => r,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn jobs_are_inputs_times_views_in_order_with_every_file() {
        let teapot = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/teapot.obj");
        let ship = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ship.obj");
        let dir = std::env::temp_dir();
        let template = dir.join("{name}-{view}-{output}.png");
        let a = args(&[
            ship,
            teapot,
            "--views",
            "top,iso",
            "--outputs",
            "depth,color",
            "-o",
            template.to_str().unwrap(),
        ]);
        let names = |job: &Job| {
            let names: Vec<String> = job
                .files
                .iter()
                .map(|(_, p)| p.file_name().unwrap().to_string_lossy().into_owned())
                .collect();
            names.join(",")
        };
        let plan = Plan::new(&a).expect("plan");
        let got: Vec<String> = plan.jobs.iter().map(names).collect();
        assert_eq!(
            got,
            [
                "ship-top-color.png,ship-top-depth.png,ship-top-depth.npy",
                "ship-iso-color.png,ship-iso-depth.png,ship-iso-depth.npy",
                "teapot-top-color.png,teapot-top-depth.png,teapot-top-depth.npy",
                "teapot-iso-color.png,teapot-iso-depth.png,teapot-iso-depth.npy",
            ]
        );
        assert_eq!((plan.total, plan.skipped, plan.in_shard()), (4, 0, 4));
        let shard = args(&[
            ship,
            teapot,
            "--views",
            "top,iso",
            "--shard",
            "2/3",
            "-o",
            template.to_str().unwrap(),
        ]);
        let plan = Plan::new(&shard).expect("plan");
        assert_eq!(plan.jobs.len(), 1);
        assert_eq!((plan.jobs[0].input, plan.jobs[0].view), (0, 1));
        // Without {output}, the other outputs are named by the suffix rule of
        // outputs::output_path, applied to the expanded path.
        let plain = dir.join("{name}-{view}.v2.png");
        let a = args(&[
            teapot,
            "--outputs",
            "color,id,mask",
            "-o",
            plain.to_str().unwrap(),
        ]);
        let plan = Plan::new(&a).expect("plan");
        assert_eq!(
            names(&plan.jobs[0]),
            "teapot-default.v2.png,teapot-default.v2-id.png,teapot-default.v2-id.npy,\
             teapot-default.v2-mask.png"
        );
        for (file, path) in &plan.jobs[0].files {
            let expanded = dir.join("teapot-default.v2.png");
            assert_eq!(*path, crate::outputs::output_path(&expanded, *file));
        }
        // Two views into one set of files collide, naming the output.
        let a = args(&[
            teapot,
            "--views",
            "top,iso",
            "--outputs",
            "color,depth",
            "-o",
            dir.join("{name}-{output}.png").to_str().unwrap(),
        ]);
        let e = Plan::new(&a).unwrap_err().to_string();
        assert!(
            e.contains("view top, output color") && e.contains("view iso, output color"),
            "{e}"
        );
        assert!(e.contains("{view}"), "{e}");
        // JPEG colour with alpha is refused before anything renders.
        let a = args(&[
            teapot,
            "--transparent",
            "-o",
            dir.join("{name}.jpg").to_str().unwrap(),
        ]);
        let e = Plan::new(&a).unwrap_err().to_string();
        assert!(e.contains("JPEG") && e.contains("{name}.jpg"), "{e}");
    }

    #[test]
    fn spellings_of_one_path_are_one() {
        assert_eq!(
            normalized(Path::new("./out//a.png")),
            normalized(Path::new("out/a.png"))
        );
    }
}
