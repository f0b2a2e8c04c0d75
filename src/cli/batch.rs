//! The render loop of `tileshade render`: one backend (device and kernels) for the whole
//! run, a loader thread that parses the next input while the device renders the current
//! one (a channel of one), every view of an input rendered from one upload of its
//! geometry ([`Backend::render_views`]) when each image is one frame, every image made
//! by [`outputs::render_image`] (supersampling, screen tiles, ids) and written by
//! [`outputs::write_all`]; a failed input or image is reported with its reason and the
//! run goes on, then fails at the end; `--stats-json` is written at the end.

use super::args::RenderArgs;
use super::plan::{Job, Plan};
use super::progress::Progress;
use super::render::{assemble, backend_kind, image_request, write_options, Assembled};
use super::stats_json;
use crate::atomic_file::parent_dir;
use crate::backend::{self, Backend, RenderStats};
use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions};
use crate::gpu::GpuContext;
use crate::outputs::{self, Image, ImageStats};
use crate::scene::{frame_camera, Camera, Scene};
use serde_json::{json, Value};
use std::sync::mpsc::{sync_channel, SyncSender};

/// An input ready to render: its scene and one camera per job of its group.
struct Prepared {
    assembled: Assembled,
    cameras: Vec<Camera>,
}

/// The consecutive jobs of one input.
struct Group<'p> {
    input: usize,
    jobs: &'p [Job],
}

/// Splits the plan's jobs into runs of one input.
fn groups(jobs: &[Job]) -> Vec<Group<'_>> {
    let mut out = Vec::new();
    let mut start = 0;
    for end in 1..=jobs.len() {
        if end == jobs.len() || jobs[end].input != jobs[start].input {
            out.push(Group {
                input: jobs[start].input,
                jobs: &jobs[start..end],
            });
            start = end;
        }
    }
    out
}

/// Loads one input and places a camera for each job of its group.
fn prepare(args: &RenderArgs, plan: &Plan, group: &Group<'_>) -> Result<Prepared> {
    let input = &plan.inputs[group.input];
    let assembled = assemble(args, input.mesh.as_deref())?;
    let aspect = assembled.size.0 as f32 / assembled.size.1 as f32;
    let cameras = group
        .jobs
        .iter()
        .map(|job| match &plan.views[job.view].framing {
            None => Ok(assembled.scene.camera),
            Some(framing) => frame_camera(&assembled.scene.instances, aspect, framing)
                .ok_or_else(|| Error::load(input.shown(), None, "no vertices")),
        })
        .collect::<Result<Vec<Camera>>>()?;
    Ok(Prepared { assembled, cameras })
}

/// The loader thread: prepares the groups in order, at most one ahead of the renderer.
fn load_all(
    args: &RenderArgs,
    plan: &Plan,
    groups: &[Group<'_>],
    tx: &SyncSender<Result<Prepared>>,
) {
    for group in groups {
        if tx.send(prepare(args, plan, group)).is_err() {
            return; // The renderer stopped.
        }
    }
}

/// A backend that hands back the frame [`Backend::render_views`] already rendered for
/// one view, so that [`outputs::render_image`] turns it into the image: asked for any
/// other options (which [`outputs::ImageRequest::whole_frame_options`] rules out) it is an
/// internal error, never a different image.
struct Rendered {
    frame: Option<(Frame, RenderStats)>,
    options: RenderOptions,
    name: &'static str,
    device: String,
    max_frame_pixels: u64,
    max_image_side: u32,
}

impl Rendered {
    fn new(backend: &dyn Backend, options: RenderOptions) -> Rendered {
        Rendered {
            frame: None,
            options,
            name: backend.name(),
            device: backend.device().to_string(),
            max_frame_pixels: backend.max_frame_pixels(),
            max_image_side: backend.max_image_side(),
        }
    }
}

impl Backend for Rendered {
    fn name(&self) -> &'static str {
        self.name
    }

    fn render(&mut self, _scene: &Scene, options: &RenderOptions) -> Result<(Frame, RenderStats)> {
        if *options != self.options {
            return Err(Error::internal(
                "the image needs another frame than the one rendered for its view",
            ));
        }
        self.frame
            .take()
            .ok_or_else(|| Error::internal("the view's frame was used twice"))
    }

    fn gpu(&self) -> Option<&GpuContext> {
        None
    }

    fn device(&self) -> &str {
        &self.device
    }

    fn max_frame_pixels(&self) -> u64 {
        self.max_frame_pixels
    }

    fn max_image_side(&self) -> u32 {
        self.max_image_side
    }
}

/// An error for what the validation layer reported while an image rendered.
fn check_validation(messages: &[String]) -> Result<()> {
    if messages.is_empty() {
        return Ok(());
    }
    Err(Error::invalid(format!(
        "the validation layer reported {} problem(s):\n{}",
        messages.len(),
        messages.join("\n")
    )))
}

/// Where finished images go: their files, the progress, the `--stats-json` entries.
struct Finish<'a> {
    args: &'a RenderArgs,
    plan: &'a Plan,
    single: bool,
    progress: Progress,
    /// One per image, in order, when --stats-json asks.
    entries: Vec<Value>,
}

impl Finish<'_> {
    /// Writes the files of one rendered image (or reports why it failed); errors only for
    /// a single image, whose error is the run's.
    fn image(
        &mut self,
        job: &Job,
        backend: &dyn Backend,
        warnings: &[String],
        rendered: Result<(Image, ImageStats)>,
    ) -> Result<()> {
        match self.write(job, backend, warnings, rendered) {
            Ok(()) => Ok(()),
            Err(e) if self.single => Err(e),
            Err(e) => {
                self.failed(std::slice::from_ref(job), &e.to_string());
                Ok(())
            }
        }
    }

    fn write(
        &mut self,
        job: &Job,
        backend: &dyn Backend,
        warnings: &[String],
        rendered: Result<(Image, ImageStats)>,
    ) -> Result<()> {
        let (image, mut stats) = rendered?;
        if self.args.stats {
            if let Some(frame) = &stats.last_frame {
                if self.single {
                    println!("{}", frame.detail);
                } else {
                    println!("{}:\n{}", job.shown().display(), frame.detail);
                }
            }
        }
        let options = write_options(self.args, job.color)?;
        let written = outputs::write_all(&image, &options, |file| job.path_of(file))?;
        self.progress
            .wrote(job.shown(), (image.width, image.height));
        if self.args.stats_json.is_some() {
            stats.warnings.splice(0..0, warnings.iter().cloned());
            let mut entry = stats_json::image_entry(backend, &stats, &written);
            self.describe(&mut entry, job);
            self.entries.push(entry);
        }
        Ok(())
    }

    /// Reports `jobs` (of one input) as failed for `reason`.
    fn failed(&mut self, jobs: &[Job], reason: &str) {
        let Some(first) = jobs.first() else {
            return;
        };
        let shown = self.plan.inputs[first.input].shown();
        if jobs.len() == 1 && self.plan.views.len() > 1 {
            let view = &self.plan.views[first.view].label;
            self.progress
                .failed(&format!("{shown} (view {view})"), 1, reason);
        } else {
            self.progress.failed(&shown, jobs.len(), reason);
        }
        if self.args.stats_json.is_some() {
            for job in jobs {
                let files: Vec<String> = job
                    .files
                    .iter()
                    .map(|(_, p)| p.display().to_string())
                    .collect();
                let mut entry = json!({ "files": files, "error": reason });
                self.describe(&mut entry, job);
                self.entries.push(entry);
            }
        }
    }

    /// Adds the input and view of `job` to its JSON entry.
    fn describe(&self, entry: &mut Value, job: &Job) {
        if let Some(object) = entry.as_object_mut() {
            object.insert("input".into(), json!(self.plan.inputs[job.input].shown()));
            object.insert("view".into(), json!(self.plan.views[job.view].label));
        }
    }
}

/// Renders every image of one input: from one upload of its geometry for all its views
/// when each image is one frame of the backend, else image by image (screen tiles).
fn render_group(
    renderer: &mut dyn Backend,
    finish: &mut Finish<'_>,
    group: &Group<'_>,
    prepared: Prepared,
) -> Result<()> {
    let Prepared { assembled, cameras } = prepared;
    for w in &assembled.warnings {
        finish.progress.warning(w);
    }
    let request = image_request(finish.args, assembled.size);
    let warnings = &assembled.warnings;
    let mut scene = assembled.scene;
    if let Some(options) = request.whole_frame_options(renderer) {
        let mut view = scene.clone();
        let mut replay = Rendered::new(renderer, options.clone());
        return renderer.render_views(&scene, &cameras, &options, &mut |outcome| {
            let job = &group.jobs[outcome.index];
            view.camera = cameras[outcome.index];
            let rendered = check_validation(&outcome.validation)
                .and(outcome.result)
                .and_then(|frame| {
                    let frame_seconds = frame.1.wall_seconds;
                    replay.frame = Some(frame);
                    let (image, mut stats) = outputs::render_image(&mut replay, &view, &request)?;
                    // The frame was rendered before render_image started its clock.
                    stats.wall_seconds += frame_seconds;
                    Ok((image, stats))
                });
            finish.image(job, &replay, warnings, rendered)
        });
    }
    for (job, camera) in group.jobs.iter().zip(&cameras) {
        scene.camera = *camera;
        let seen = renderer.validation_messages().len();
        let rendered = outputs::render_image(renderer, &scene, &request);
        let rendered =
            check_validation(&renderer.validation_messages().split_off(seen)).and(rendered);
        finish.image(job, renderer, warnings, rendered)?;
    }
    Ok(())
}

/// How the summary names the part of the batch this run did.
fn scope(args: &RenderArgs, plan: &Plan) -> String {
    match args.shard {
        Some(s) => format!(
            "{} images of shard {}/{}, {} in all shards",
            plan.in_shard(),
            s.index,
            s.count,
            plan.total
        ),
        None => format!("{} images", plan.total),
    }
}

/// Runs `tileshade render`: every view of every input of `args`.
pub fn run(args: &RenderArgs) -> Result<()> {
    let plan = Plan::new(args)?;
    if let Some(path) = &args.stats_json {
        let dir = parent_dir(path);
        if !dir.is_dir() {
            return Err(Error::invalid(format!(
                "--stats-json {}: the folder {} does not exist",
                path.display(),
                dir.display()
            )));
        }
    }
    // One image, as before batches: its error is the run's error, no summary.
    let single = plan.total == 1 && plan.jobs.len() == 1;
    let mut finish = Finish {
        args,
        plan: &plan,
        single,
        progress: Progress::new(single, plan.jobs.len()),
        entries: Vec::new(),
    };
    if plan.jobs.is_empty() {
        finish.progress.summary(plan.skipped, &scope(args, &plan));
        return write_stats(args, &finish.entries);
    }
    let config = super::backend_config(args.device.as_deref(), args.validation);
    let groups = groups(&plan.jobs);
    let (tx, rx) = sync_channel::<Result<Prepared>>(1);
    std::thread::scope(|scope| -> Result<()> {
        // Owned here so that an early return drops it and unblocks the loader.
        let rx = rx;
        let loader = {
            let (plan, groups) = (&plan, &groups);
            scope.spawn(move || load_all(args, plan, groups, &tx))
        };
        // The device opens while the first input loads (both take a while); a device
        // that cannot open is still the run's error, whatever the loader finds.
        let mut renderer = backend::open(backend_kind(args.backend), &config)?;
        for (group, prepared) in groups.iter().zip(rx.iter()) {
            match prepared {
                Ok(p) => render_group(renderer.as_mut(), &mut finish, group, p)?,
                Err(e) if single => return Err(e),
                Err(e) => finish.failed(group.jobs, &e.to_string()),
            }
        }
        loader
            .join()
            .map_err(|_| Error::internal("the loader thread panicked"))
    })?;
    finish.progress.summary(plan.skipped, &scope(args, &plan));
    write_stats(args, &finish.entries)?;
    match finish.progress.failures() {
        0 => Ok(()),
        n => Err(Error::invalid(format!(
            "{n} of {} images failed (each named above)",
            plan.jobs.len()
        ))),
    }
}

/// Writes the `--stats-json` file (atomically) when asked.
fn write_stats(args: &RenderArgs, entries: &[Value]) -> Result<()> {
    match &args.stats_json {
        Some(path) => stats_json::write(path, entries),
        None => Ok(()),
    }
}
