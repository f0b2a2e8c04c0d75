//! Raster (shaders/raster.comp): one workgroup per tile, one invocation per pixel, writes
//! the visibility buffer.

use crate::error::Result;
use crate::gpu::{KernelId, Recorder, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, tiles_x: u32, tiles_y: u32) -> Result<()> {
    rec.dispatch(KernelId::Raster, spec, [tiles_x, tiles_y, 1])?;
    rec.end_pass("raster")
}
