//! Vertex pass (shaders/compute/vertex.comp): each invocation walks eight vertices.

use super::linear_groups;
use crate::error::Result;
use crate::gpu::Recorder;
use crate::raster::{KernelId, SpecValues};

pub fn record(rec: &mut Recorder<'_>, spec: SpecValues, num_vertices: u32) -> Result<()> {
    rec.dispatch(KernelId::Vertex, spec, linear_groups(num_vertices))?;
    rec.end_pass("vertex")
}
