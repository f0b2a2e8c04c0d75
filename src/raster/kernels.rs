//! The compute kernels of a frame and their specialization: which SPIR-V module each pass
//! runs and which constants (named in `constants.rs`) it reads. `src/gpu/` builds and caches
//! the pipelines without knowing any of this.

use super::constants::*;
use crate::gpu::Kernel;

/// The kernels of one frame, in pass order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelId {
    Vertex,
    Setup,
    SetupClip,
    BinScan,
    BinScatter,
    Raster,
    Shade,
}

/// Values of the specialization constants, indexed by the `SPEC_*` ids of `constants.rs`
/// (booleans as 0/1). Build it by name with [`SpecValues::with`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SpecValues(pub [u32; SPEC_COUNT as usize]);

impl SpecValues {
    /// These values with constant `id` set to `value`.
    pub fn with(mut self, id: u32, value: u32) -> Self {
        self.0[id as usize] = value;
        self
    }

    /// The value of constant `id`.
    pub fn get(&self, id: u32) -> u32 {
        self.0[id as usize]
    }
}

impl KernelId {
    /// The specialization constants this kernel reads with these values; the others are
    /// zeroed before the pipeline cache lookup, so e.g. the binning kernels are built once
    /// whatever the lighting of the scene (and raster too, unless it shades).
    fn reads_constant(self, id: u32, spec: SpecValues) -> bool {
        let lighting = matches!(
            id,
            SPEC_SHADING_MASK
                | SPEC_NUM_LIGHTS
                | SPEC_HAS_ATTENUATION
                | SPEC_HAS_SPECULAR
                | SPEC_ONE_MATERIAL
                | SPEC_VERTEX_COLORS
                | SPEC_ORTHOGRAPHIC
        );
        match self {
            KernelId::Vertex => lighting,
            KernelId::Setup => {
                lighting
                    || matches!(
                        id,
                        SPEC_CULL_BACK | SPEC_POLYGON_FLAT | SPEC_WINDOWED | SPEC_FLAT_COLOURS_ONLY
                    )
            }
            KernelId::SetupClip => matches!(id, SPEC_CULL_BACK | SPEC_WINDOWED),
            KernelId::BinScan => id == SPEC_GRAB_RASTER_BATCHES,
            KernelId::BinScatter => false,
            KernelId::Raster => {
                matches!(
                    id,
                    SPEC_COUNT_COVERAGE
                        | SPEC_CHUNKED
                        | SPEC_SHADE_IN_RASTER
                        | SPEC_GRAB_RASTER_BATCHES
                ) || (spec.get(SPEC_SHADE_IN_RASTER) != 0
                    && KernelId::Shade.reads_constant(id, spec))
            }
            KernelId::Shade => {
                lighting
                    || matches!(
                        id,
                        SPEC_HAS_DEPTH_CUE
                            | SPEC_AFFINE
                            | SPEC_KEEP_LINEAR
                            | SPEC_TEXTURED
                            | SPEC_CHECKER
                            | SPEC_SCANLINE
                            | SPEC_KEEP_GEOMETRY
                            | SPEC_WINDOWED
                            | SPEC_CHUNKED
                            | SPEC_REUSE_ROW_TRIANGLES
                    )
            }
        }
    }
}

impl Kernel for KernelId {
    type Spec = SpecValues;

    fn module(self, float64: bool) -> &'static str {
        match self {
            KernelId::Vertex => "vertex.comp",
            KernelId::Setup => "setup.comp",
            KernelId::SetupClip if float64 => "setup_clip.comp.f64",
            KernelId::SetupClip => "setup_clip.comp",
            KernelId::BinScan => "bin_scan.comp",
            KernelId::BinScatter => "bin_scatter.comp",
            KernelId::Raster => "raster.comp",
            KernelId::Shade => "shade.comp",
        }
    }

    fn constants(self, spec: SpecValues) -> Vec<u32> {
        (0..SPEC_COUNT)
            .map(|id| {
                if self.reads_constant(id, spec) {
                    spec.get(id)
                } else {
                    0
                }
            })
            .collect()
    }
}
