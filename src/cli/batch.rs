//! The render loop of `tileshade render`: one backend (device and kernels) for the whole
//! run, a loader thread that parses the next input while the device renders the current
//! one (a channel of one), every view of an input rendered from one upload of its
//! geometry ([`Backend::render_views`]); a failed input or image is reported with its
//! reason and the run goes on, then fails at the end.

use super::args::RenderArgs;
use super::plan::{Job, Plan};
use super::progress::Progress;
use super::render::{
    assemble, backend_kind, render_options, requested_outputs, write_image, Assembled,
};
use crate::backend::{self, ViewOutcome};
use crate::error::{Error, Result};
use crate::scene::{frame_camera, Camera};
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

/// Checks one rendered view and writes its outputs.
fn finish_view(
    args: &RenderArgs,
    single: bool,
    job: &Job,
    outcome: ViewOutcome,
) -> Result<(u32, u32)> {
    let (frame, stats) = outcome.result?;
    if !outcome.validation.is_empty() {
        return Err(Error::invalid(format!(
            "the validation layer reported {} problem(s):\n{}",
            outcome.validation.len(),
            outcome.validation.join("\n")
        )));
    }
    if args.stats {
        if single {
            println!("{}", stats.detail);
        } else {
            println!("{}:\n{}", job.outputs[0].1.display(), stats.detail);
        }
    }
    write_image(&job.outputs, &frame)?;
    Ok((frame.width, frame.height))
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
    let plan = Plan::new(args, &requested_outputs(args))?;
    // One image, as before batches: its error is the run's error, no summary.
    let single = plan.total == 1 && plan.jobs.len() == 1;
    let mut progress = Progress::new(single, plan.jobs.len());
    if plan.jobs.is_empty() {
        progress.summary(plan.skipped, &scope(args, &plan));
        return Ok(());
    }
    let config = super::backend_config(args.device.as_deref(), args.validation);
    let mut renderer = backend::open(backend_kind(args.backend), &config)?;
    let groups = groups(&plan.jobs);
    let (tx, rx) = sync_channel::<Result<Prepared>>(1);
    std::thread::scope(|scope| -> Result<()> {
        // Owned here so that an early return drops it and unblocks the loader.
        let rx = rx;
        let loader = {
            let (plan, groups) = (&plan, &groups);
            scope.spawn(move || load_all(args, plan, groups, &tx))
        };
        for (group, prepared) in groups.iter().zip(rx.iter()) {
            let shown = plan.inputs[group.input].shown();
            let Prepared { assembled, cameras } = match prepared {
                Ok(p) => p,
                Err(e) if single => return Err(e),
                Err(e) => {
                    progress.failed(&shown, group.jobs.len(), &e.to_string());
                    continue;
                }
            };
            for w in &assembled.warnings {
                progress.warning(w);
            }
            let options = render_options(args, assembled.size);
            renderer.render_views(&assembled.scene, &cameras, &options, &mut |outcome| {
                let job = &group.jobs[outcome.index];
                match finish_view(args, single, job, outcome) {
                    Ok(size) => progress.wrote(&job.outputs[0].1, size),
                    Err(e) if single => return Err(e),
                    Err(e) => {
                        let view = &plan.views[job.view].label;
                        progress.failed(&format!("{shown} (view {view})"), 1, &e.to_string());
                    }
                }
                Ok(())
            })?;
        }
        loader
            .join()
            .map_err(|_| Error::internal("the loader thread panicked"))
    })?;
    progress.summary(plan.skipped, &scope(args, &plan));
    match progress.failures() {
        0 => Ok(()),
        n => Err(Error::invalid(format!(
            "{n} of {} images failed (each named above)",
            plan.jobs.len()
        ))),
    }
}
