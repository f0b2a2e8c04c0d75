//! Shade (shaders/shade.comp): one invocation per pixel; lights covered pixels only.

use crate::error::Result;
use crate::gpu::{KernelId, Recorder, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, tiles_x: u32, tiles_y: u32) -> Result<()> {
    rec.dispatch(KernelId::Shade, spec, [tiles_x, tiles_y, 1])?;
    rec.end_pass("shade")
}
