//! Binning (shaders/compute/bin_scan.comp, bin_scatter.comp): prefix-sum the record counts of
//! the tiles into list offsets, scatter record indices into the tile lists. (Setup and the
//! clip pass count the records of each tile as they write them and keep a small record's
//! ranks for bin_scatter, binning.glsl `bin_record`.)

use super::linear_groups;
use crate::error::Result;
use crate::gpu::Recorder;
use crate::raster::{KernelId, SpecValues};

/// `record_slots` = triangles + piece capacity: every record a kernel may have to look at.
pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, record_slots: u32) -> Result<()> {
    rec.dispatch(KernelId::BinScan, spec, [1, 1, 1])?;
    rec.end_pass("bin_scan")?;
    rec.dispatch(KernelId::BinScatter, spec, linear_groups(record_slots))?;
    rec.end_pass("bin_scatter")
}
