//! `tileshade bench`: how fast, how wrong, compared with what. The renderers compared are
//! [`crate::backend`]'s compute and vk-graphics backends.
//!
//! - [`plan`]: the sweep axes, the presets and the list of cases (no GPU, no files);
//! - [`scenes`]: the scene of each case (meshes, analytic shapes, light rig, terms);
//! - [`run`](mod@run): measuring every case (GPU time per pass, wall time, memory, errors);
//! - [`machine`]: CPU model, flags, clock, lanes and Mesa version of the machine;
//! - [`peers`]: PyVista, f3d and tileshade's own process on scene files (`--peers`);
//! - [`results`]: what was measured, as plain data;
//! - [`report`]: the stdout table, CSV and JSON;
//! - [`charts`]: PNG charts;
//! - [`batch`]: `--batch`, thumbnails per process vs one process per image.

pub mod batch;
pub mod charts;
pub mod machine;
pub mod peers;
pub mod plan;
pub mod report;
pub mod results;
pub mod run;
pub mod scenes;

pub use plan::{Case, Preset, Sweep};
pub use results::Report;
pub use run::{run, RunConfig};
