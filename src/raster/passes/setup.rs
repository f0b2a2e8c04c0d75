//! Triangle setup (shaders/compute/setup.comp): one invocation per triangle; clipped pieces are
//! appended after the originals, up to the piece capacity.

use super::linear_groups;
use crate::error::Result;
use crate::gpu::Recorder;
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, num_triangles: u32) -> Result<()> {
    rec.dispatch(KernelId::Setup, spec, linear_groups(num_triangles))?;
    rec.end_pass("setup")
}
