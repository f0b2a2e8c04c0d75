//! Raster (shaders/compute/raster.comp): one workgroup per non-empty tile, one invocation per
//! pixel, writes the visibility buffer. The workgroup count comes from bin_scan through an
//! indirect dispatch, so empty tiles launch nothing.

use crate::error::Result;
use crate::gpu::{Buffer, Recorder};
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, dispatch_args: &Buffer) -> Result<()> {
    rec.dispatch_indirect(KernelId::Raster, spec, dispatch_args, 0)?;
    rec.end_pass("raster")
}
