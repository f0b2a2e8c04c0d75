//! One frame on the GPU: allocate the buffers, record every pass into one command buffer,
//! run it, grow and re-run when a tile-list or piece buffer overflowed, read back.

use super::constants::*;
use super::layout::{TRI_RECORD_SIZE, VERTEX_OUT_SIZE};
use super::passes;
use super::scene_data::SceneData;
use super::stats::FrameStats;
use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions, NO_TRIANGLE};
use crate::gpu::{Buffer, GpuContext, KernelCache, MemoryUse, Recorder, BINDING_COUNT};

/// Timestamp slots: clear + vertex + setup + 3 binning + raster + shade.
const PASS_SLOTS: u32 = 8;
/// At most this many re-runs after growing an overflowing buffer.
const MAX_RETRIES: u32 = 4;

/// Initial capacity guesses; both grow to what a frame reports it needed.
fn initial_capacities(data: &SceneData) -> (u32, u32) {
    let tris = data.params.num_triangles;
    let tiles = data.params.tiles_x * data.params.tiles_y;
    let pieces = (tris / 16).max(256);
    let lists = tris
        .saturating_mul(3)
        .max(tiles.saturating_mul(2))
        .max(1 << 16);
    (pieces, lists)
}

fn bytes(count: u64, size: u64) -> u64 {
    count.max(1) * size
}

struct FrameBuffers {
    all: Vec<Buffer>,
}

impl FrameBuffers {
    fn allocate(ctx: &GpuContext, data: &SceneData, options: &RenderOptions) -> Result<Self> {
        let p = &data.params;
        let pixels = u64::from(p.width) * u64::from(p.height);
        let tiles = u64::from(p.tiles_x) * u64::from(p.tiles_y);
        let records = u64::from(p.num_triangles) + u64::from(p.piece_capacity);
        let limit = ctx.info.max_storage_buffer_range;
        let check = |what: &str, size: u64| -> Result<u64> {
            if size > limit {
                Err(Error::invalid(format!(
                    "{what} needs {size} bytes, more than this device's maxStorageBufferRange ({limit}); \
                     render a smaller mesh or image"
                )))
            } else {
                Ok(size)
            }
        };
        let readback_or_device = |keep: bool| {
            if keep {
                MemoryUse::Readback
            } else {
                MemoryUse::DeviceOnly
            }
        };
        let sized = |what: &str, size: u64, usage: MemoryUse| -> Result<Buffer> {
            Buffer::new(ctx, check(what, size)?, usage)
        };
        let all = vec![
            Buffer::with_data(ctx, std::slice::from_ref(&data.params))?,
            Buffer::with_data(ctx, &data.vertices)?,
            Buffer::with_data(ctx, &data.instances)?,
            Buffer::with_data(ctx, &data.materials)?,
            Buffer::with_data(ctx, &data.lights)?,
            Buffer::with_data(ctx, &data.indices)?,
            sized(
                "the vertex outputs",
                bytes(u64::from(p.num_vertices), VERTEX_OUT_SIZE),
                MemoryUse::DeviceOnly,
            )?,
            sized(
                "the triangle records",
                bytes(records, TRI_RECORD_SIZE),
                MemoryUse::DeviceOnly,
            )?,
            sized(
                "the flat colours",
                bytes(u64::from(p.num_triangles), 16),
                MemoryUse::DeviceOnly,
            )?,
            Buffer::new(ctx, u64::from(COUNTER_SLOTS) * 4, MemoryUse::Readback)?,
            sized("the tile counts", bytes(tiles, 4), MemoryUse::DeviceOnly)?,
            sized("the tile offsets", bytes(tiles, 4), MemoryUse::DeviceOnly)?,
            sized("the tile cursors", bytes(tiles, 4), MemoryUse::DeviceOnly)?,
            sized(
                "the tile lists",
                bytes(u64::from(p.list_capacity), 4),
                MemoryUse::DeviceOnly,
            )?,
            sized(
                "the visibility buffer",
                bytes(pixels, 8),
                readback_or_device(options.keep_visibility),
            )?,
            sized("the image", bytes(pixels, 4), MemoryUse::Readback)?,
            if options.keep_linear {
                sized("the float image", bytes(pixels, 16), MemoryUse::Readback)?
            } else {
                Buffer::new(ctx, 16, MemoryUse::DeviceOnly)?
            },
            if options.count_coverage {
                sized("the coverage counts", bytes(pixels, 8), MemoryUse::Readback)?
            } else {
                Buffer::new(ctx, 16, MemoryUse::DeviceOnly)?
            },
            sized("the active tile list", bytes(tiles, 4), MemoryUse::DeviceOnly)?,
            Buffer::new(ctx, 16, MemoryUse::DeviceOnly)?,
        ];
        Ok(FrameBuffers { all })
    }

    fn binding_refs(&self) -> Result<[&Buffer; BINDING_COUNT as usize]> {
        let refs: Vec<&Buffer> = self.all.iter().collect();
        refs.try_into()
            .map_err(|_| Error::invalid("internal: buffer count differs from the binding count"))
    }

    fn get(&self, binding: usize) -> &Buffer {
        &self.all[binding]
    }
}

const BINDING_COUNTERS: usize = 9;
const BINDING_TILE_COUNTS: usize = 10;
const BINDING_VISIBILITY: usize = 14;
const BINDING_RGBA8: usize = 15;
const BINDING_LINEAR: usize = 16;
const BINDING_COVERAGE: usize = 17;
const BINDING_RASTER_DISPATCH: usize = 19;

/// Renders `data` and returns the frame with its statistics.
pub fn run_frame(
    ctx: &GpuContext,
    kernels: &mut KernelCache,
    data: &mut SceneData,
    options: &RenderOptions,
) -> Result<(Frame, FrameStats)> {
    let start = std::time::Instant::now();
    data.features.keep_linear = options.keep_linear;
    data.features.count_coverage = options.count_coverage;
    let spec = data.features.spec_values();
    let (mut piece_capacity, mut list_capacity) = initial_capacities(data);
    let mut retries = 0;
    loop {
        data.params.piece_capacity = piece_capacity;
        data.params.list_capacity = list_capacity;
        let upload_start = std::time::Instant::now();
        let buffers = FrameBuffers::allocate(ctx, data, options)?;
        let upload_seconds = upload_start.elapsed().as_secs_f64();
        let p = data.params;
        let timings = {
            let mut rec = Recorder::begin(ctx, kernels, &buffers.binding_refs()?, PASS_SLOTS)?;
            rec.fill(buffers.get(BINDING_COUNTERS), 0);
            rec.fill(buffers.get(BINDING_TILE_COUNTS), 0);
            // Pixels of tiles no triangle reaches keep this: the raster pass skips those tiles.
            rec.fill(buffers.get(BINDING_VISIBILITY), u32::MAX);
            if options.count_coverage {
                rec.fill(buffers.get(BINDING_COVERAGE), 0);
            }
            rec.end_pass("clear")?;
            passes::vertex::record(&mut rec, spec, p.num_vertices)?;
            passes::setup::record(&mut rec, spec, p.num_triangles)?;
            passes::binning::record(
                &mut rec,
                spec,
                p.num_triangles.saturating_add(p.piece_capacity),
            )?;
            passes::raster::record(&mut rec, spec, buffers.get(BINDING_RASTER_DISPATCH))?;
            passes::shade::record(&mut rec, spec, p.width, p.height)?;
            rec.submit_and_wait()?
        };
        let counters: Vec<u32> = buffers.get(BINDING_COUNTERS).read(COUNTER_SLOTS as usize)?;
        let pieces_needed = counters[COUNTER_PIECES as usize];
        let entries_needed = counters[COUNTER_LIST_ENTRIES as usize];
        if pieces_needed > piece_capacity || entries_needed > list_capacity {
            retries += 1;
            if retries > MAX_RETRIES {
                return Err(Error::invalid(
                    "internal: tile lists kept overflowing after growing them",
                ));
            }
            piece_capacity = piece_capacity.max(pieces_needed.saturating_add(pieces_needed / 4));
            if pieces_needed > piece_capacity / 2 {
                // More pieces mean more list entries on the next run too.
                list_capacity = list_capacity.saturating_mul(2);
            }
            list_capacity = list_capacity.max(entries_needed.saturating_add(entries_needed / 4));
            continue;
        }
        let readback_start = std::time::Instant::now();
        let frame = read_frame(&buffers, data, options)?;
        let readback_seconds = readback_start.elapsed().as_secs_f64();
        let stats = FrameStats {
            device: ctx.info.name.clone(),
            width: p.width,
            height: p.height,
            passes: timings,
            triangles_in: u64::from(p.num_triangles),
            triangles_clipped: u64::from(counters[COUNTER_CLIPPED as usize]),
            clipped_pieces: u64::from(pieces_needed),
            culled_zero_area: u64::from(counters[COUNTER_CULLED_ZERO_AREA as usize]),
            culled_back_facing: u64::from(counters[COUNTER_CULLED_BACK as usize]),
            culled_off_screen: u64::from(counters[COUNTER_CULLED_OFFSCREEN as usize]),
            culled_no_pixel_centre: u64::from(counters[COUNTER_CULLED_NO_SAMPLE as usize]),
            tiles_total: u64::from(p.tiles_x) * u64::from(p.tiles_y),
            tiles_touched: u64::from(counters[COUNTER_TILES_TOUCHED as usize]),
            tile_list_entries: u64::from(entries_needed),
            pixels_shaded: u64::from(counters[COUNTER_PIXELS_COVERED as usize]),
            retries,
            wall_seconds: start.elapsed().as_secs_f64(),
            upload_seconds,
            readback_seconds,
            gpu_buffer_bytes: buffers.all.iter().map(|b| b.size()).sum(),
        };
        return Ok((frame, stats));
    }
}

fn read_frame(buffers: &FrameBuffers, data: &SceneData, options: &RenderOptions) -> Result<Frame> {
    let pixels = data.params.width as usize * data.params.height as usize;
    let packed: Vec<u32> = buffers.get(BINDING_RGBA8).read(pixels)?;
    let rgba8: Vec<u8> = packed.iter().flat_map(|p| p.to_le_bytes()).collect();
    let linear_rgb = if options.keep_linear {
        let v: Vec<[f32; 4]> = buffers.get(BINDING_LINEAR).read(pixels)?;
        Some(v.into_iter().map(|c| [c[0], c[1], c[2]]).collect())
    } else {
        None
    };
    let visibility = if options.keep_visibility {
        let keys: Vec<u64> = buffers.get(BINDING_VISIBILITY).read(pixels)?;
        Some(
            keys.into_iter()
                .map(|k| {
                    if k == u64::MAX {
                        NO_TRIANGLE
                    } else {
                        (k & 0xFFFF_FFFF) as u32
                    }
                })
                .collect(),
        )
    } else {
        None
    };
    let coverage = if options.count_coverage {
        Some(buffers.get(BINDING_COVERAGE).read::<[u32; 2]>(pixels)?)
    } else {
        None
    };
    Ok(Frame {
        width: data.params.width,
        height: data.params.height,
        rgba8,
        linear_rgb,
        visibility,
        coverage,
    })
}
