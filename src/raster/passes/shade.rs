//! Shade (shaders/compute/shade.comp): one workgroup per tile, one invocation per column;
//! lights covered pixels only. Either the active tiles of bin_scan's list (through shade's
//! indirect-dispatch arguments, at `SHADE_DISPATCH_OFFSET` of the buffer raster's are in) or
//! every tile of the image (`FRAME_SHADE_ALL_TILES`).

use crate::error::Result;
use crate::gpu::{Buffer, Recorder};
use crate::raster::constants::SHADE_DISPATCH_OFFSET;
use crate::raster::{KernelId, SpecValues};

/// Which tiles the shade workgroups visit.
pub enum ShadeTiles<'a> {
    /// The tiles bin_scan listed, through its indirect dispatch arguments.
    Active(&'a Buffer),
    /// Every tile of a `tiles_x × tiles_y` image.
    All { tiles_x: u32, tiles_y: u32 },
}

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, tiles: ShadeTiles<'_>) -> Result<()> {
    match tiles {
        ShadeTiles::Active(dispatch_args) => {
            rec.dispatch_indirect(KernelId::Shade, spec, dispatch_args, SHADE_DISPATCH_OFFSET)?
        }
        ShadeTiles::All { tiles_x, tiles_y } => {
            rec.dispatch(KernelId::Shade, spec, [tiles_x, tiles_y, 1])?
        }
    }
    rec.end_pass("shade")
}
