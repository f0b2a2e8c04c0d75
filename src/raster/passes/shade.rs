//! Shade (shaders/compute/shade.comp): one invocation per pixel, in SHADE_GROUP_SIZE² workgroups;
//! lights covered pixels only.

use crate::error::Result;
use crate::gpu::Recorder;
use crate::raster::constants::SHADE_GROUP_SIZE;
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, width: u32, height: u32) -> Result<()> {
    let groups = [
        width.div_ceil(SHADE_GROUP_SIZE),
        height.div_ceil(SHADE_GROUP_SIZE),
        1,
    ];
    rec.dispatch(KernelId::Shade, spec, groups)?;
    rec.end_pass("shade")
}
