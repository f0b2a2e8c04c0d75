//! What one `tileshade render` run will write, decided before anything renders: the
//! inputs, the views of each, every image's output paths from the `-o` template (two
//! images with one path are an error), the `--shard` slice and what `--skip-existing`
//! leaves out.

use super::args::RenderArgs;
use super::batch_args::Shard;
use super::inputs::expand_inputs;
use super::template::{Fields, Template};
use crate::error::{Error, Result};
use crate::png_file::check_png_path;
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

/// One image: an input seen from one view, and where each of its outputs goes.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub input: usize,
    pub view: usize,
    /// `(output name, path)`, one per output asked for.
    pub outputs: Vec<(&'static str, PathBuf)>,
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
    /// The plan of `args` writing the outputs named in `outputs` of every image. Errors
    /// (before anything renders) on a bad template, two images with one path, a path
    /// that is not a .png in an existing folder, or inputs that expand to nothing.
    pub fn new(args: &RenderArgs, outputs: &[&'static str]) -> Result<Plan> {
        let template = Template::parse(&args.output)?;
        let inputs = inputs(args)?;
        let views = view_specs(args);
        let mut jobs = Vec::with_capacity(inputs.len() * views.len());
        let mut owners: BTreeMap<PathBuf, Owner> = BTreeMap::new();
        for (i, input) in inputs.iter().enumerate() {
            for (v, view) in views.iter().enumerate() {
                let mut paths = Vec::with_capacity(outputs.len());
                for &output in outputs {
                    let path = template.expand(&Fields {
                        name: &input.name,
                        ext: &input.ext,
                        view: &view.label,
                        index: v,
                        output,
                    });
                    let owner = Owner {
                        input: i,
                        view: v,
                        output,
                    };
                    if let Some(first) = owners.insert(normalized(&path), owner) {
                        let names = Names {
                            inputs: &inputs,
                            views: &views,
                            outputs: outputs.len(),
                        };
                        return Err(collision(&template, &path, &names, first, owner));
                    }
                    paths.push((output, path));
                }
                jobs.push(Job {
                    input: i,
                    view: v,
                    outputs: paths,
                });
            }
        }
        for job in &jobs {
            for (_, path) in &job.outputs {
                check_png_path(path)?;
            }
        }
        let total = jobs.len();
        if let Some(shard) = args.shard {
            let range = shard_range(shard, total);
            jobs = jobs.drain(range).collect();
        }
        let before = jobs.len();
        if args.skip_existing {
            jobs.retain(|job| !job.outputs.iter().all(|(_, p)| p.exists()));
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
    fn jobs_are_inputs_times_views_in_order_and_outputs_must_differ() {
        let teapot = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/teapot.obj");
        let ship = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ship.obj");
        let dir = std::env::temp_dir();
        let template = dir.join("{name}-{view}-{output}.png");
        let a = args(&[
            ship,
            teapot,
            "--views",
            "top,iso",
            "-o",
            template.to_str().unwrap(),
        ]);
        let plan = Plan::new(&a, &["color", "depth"]).expect("plan");
        let got: Vec<String> = plan
            .jobs
            .iter()
            .map(|j| {
                let names: Vec<String> = j
                    .outputs
                    .iter()
                    .map(|(_, p)| p.file_name().unwrap().to_string_lossy().into_owned())
                    .collect();
                names.join(",")
            })
            .collect();
        assert_eq!(
            got,
            [
                "ship-top-color.png,ship-top-depth.png",
                "ship-iso-color.png,ship-iso-depth.png",
                "teapot-top-color.png,teapot-top-depth.png",
                "teapot-iso-color.png,teapot-iso-depth.png",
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
        let plan = Plan::new(&shard, &["color"]).expect("plan");
        assert_eq!(plan.jobs.len(), 1);
        assert_eq!((plan.jobs[0].input, plan.jobs[0].view), (0, 1));
        // Without {output}, two outputs of one image collide.
        let plain = dir.join("{name}-{view}.png");
        let a = args(&[teapot, "-o", plain.to_str().unwrap()]);
        let e = Plan::new(&a, &["color", "depth"]).unwrap_err().to_string();
        assert!(
            e.contains("output color") && e.contains("output depth"),
            "{e}"
        );
        assert!(e.contains("{output}"), "{e}");
    }

    #[test]
    fn spellings_of_one_path_are_one() {
        assert_eq!(
            normalized(Path::new("./out//a.png")),
            normalized(Path::new("out/a.png"))
        );
    }
}
