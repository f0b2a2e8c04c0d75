//! Raster (shaders/compute/raster.comp): one workgroup per batch of `RASTER_TILES_PER_GROUP`
//! non-empty tiles, or on a CPU device fewer that take batches from a counter
//! (`SPEC_GRAB_RASTER_BATCHES`), one invocation per column of a tile; writes the visibility
//! buffer (or shades the tiles). The workgroup count comes from bin_scan through an indirect
//! dispatch (the first words of its dispatch buffer), so empty tiles launch nothing.

use crate::error::Result;
use crate::gpu::{Buffer, Recorder};
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, dispatch_args: &Buffer) -> Result<()> {
    rec.dispatch_indirect(KernelId::Raster, spec, dispatch_args, 0)?;
    rec.end_pass("raster")
}
