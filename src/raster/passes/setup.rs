//! Triangle setup (shaders/compute/setup.comp): one invocation per triangle; triangles
//! crossing a clip plane are listed for the clip pass (shaders/compute/setup_clip.comp),
//! whose fixed grid of workgroups appends their pieces after the originals, up to the piece
//! capacity.

use super::linear_groups;
use crate::error::Result;
use crate::gpu::Recorder;
use crate::raster::constants::CLIP_GROUPS;
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, num_triangles: u32) -> Result<()> {
    rec.dispatch(KernelId::Setup, spec, linear_groups(num_triangles))?;
    rec.end_pass("setup")
}

pub fn record_clip(rec: &mut Recorder<'_>, spec: SpecValues) -> Result<()> {
    rec.dispatch(KernelId::SetupClip, spec, [CLIP_GROUPS, 1, 1])?;
    rec.end_pass("clip")
}
