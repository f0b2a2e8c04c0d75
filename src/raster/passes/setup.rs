//! Triangle setup (shaders/compute/setup.comp): one invocation per triangle; triangles
//! crossing a clip plane are listed for the clip pass (shaders/compute/setup_clip.comp),
//! dispatched indirectly with the workgroup count setup wrote, appends their pieces after
//! the originals, up to the piece capacity.

use super::linear_groups;
use crate::error::Result;
use crate::gpu::Buffer;
use crate::gpu::Recorder;
use crate::raster::constants::CLIP_DISPATCH_OFFSET;
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, num_triangles: u32) -> Result<()> {
    rec.dispatch(KernelId::Setup, spec, linear_groups(num_triangles))?;
    rec.end_pass("setup")
}

/// `dispatch_args`: the buffer whose `CLIP_DISPATCH_OFFSET` setup counted the workgroups in.
pub fn record_clip(rec: &mut Recorder<'_>, spec: SpecValues, dispatch_args: &Buffer) -> Result<()> {
    rec.dispatch_indirect(
        KernelId::SetupClip,
        spec,
        dispatch_args,
        CLIP_DISPATCH_OFFSET,
    )?;
    rec.end_pass("clip")
}
