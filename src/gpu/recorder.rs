//! One frame's command buffer: a descriptor set binding every buffer, dispatches with
//! explicit barriers between passes, timestamp queries around each pass (or only around the
//! whole frame), submit and wait.

use super::buffer::Buffer;
use super::context::GpuContext;
use super::kernel::{Kernel, KernelCache};
use super::submission::Submission;
use super::texel::TexelView;
use crate::error::{Error, Result};
use ash::vk;

/// GPU time of one pass, from timestamp queries.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    pub name: &'static str,
    pub nanoseconds: f64,
}

/// Name of the one timing a frame recorded without per-pass timestamps reports.
pub const WHOLE_FRAME: &str = "frame";

/// Where a recorded frame writes timestamps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timestamps {
    /// After every pass: per-pass GPU times. On lavapipe each timestamp is a round trip
    /// through the rasterizer's threads (about 0.1 ms), which small frames feel.
    EachPass,
    /// At the start and the end only: one timing named [`WHOLE_FRAME`].
    FrameOnly,
}

/// Records one frame; frees its Vulkan objects on drop (after the frame completed).
pub struct Recorder<'a> {
    ctx: &'a GpuContext,
    kernels: &'a mut KernelCache,
    submission: Submission<'a>,
    command_buffer: vk::CommandBuffer,
    pass_names: Vec<&'static str>,
    max_passes: u32,
    timestamps: Timestamps,
}

impl<'a> Recorder<'a> {
    /// Starts recording with `bindings[i]` bound at storage binding `i` of the shared layout
    /// and `texel_views` at the uniform texel bindings [`TEXEL_BINDINGS`].
    pub fn begin(
        ctx: &'a GpuContext,
        kernels: &'a mut KernelCache,
        bindings: &[&Buffer],
        texel_views: &[TexelView<'_>],
        max_passes: u32,
        timestamps: Timestamps,
    ) -> Result<Self> {
        let submission = Submission::new(
            ctx,
            kernels.set_layout,
            bindings,
            texel_views,
            max_passes + 1,
        )?;
        let command_buffer = submission.command_buffer();
        // SAFETY: recording state (begun by `Submission::new`); the set matches the layout.
        unsafe {
            let device = &ctx.owner.device;
            device.cmd_bind_descriptor_sets(
                command_buffer,
                vk::PipelineBindPoint::COMPUTE,
                kernels.pipeline_layout,
                0,
                &[submission.descriptor_set()],
                &[],
            );
            device.cmd_write_timestamp(
                command_buffer,
                vk::PipelineStageFlags::TOP_OF_PIPE,
                submission.query_pool(),
                0,
            );
        }
        Ok(Recorder {
            ctx,
            kernels,
            submission,
            command_buffer,
            pass_names: Vec::new(),
            max_passes,
            timestamps,
        })
    }

    /// Fills a whole buffer with a 32-bit value; the pass's `end_pass` barrier makes it
    /// visible to later passes (transfers of one pass write different buffers).
    pub fn fill(&mut self, buffer: &Buffer, value: u32) {
        // SAFETY: recording state; buffer live and created with TRANSFER_DST.
        unsafe {
            self.ctx.owner.device.cmd_fill_buffer(
                self.command_buffer,
                buffer.buffer,
                0,
                vk::WHOLE_SIZE,
                value,
            )
        };
    }

    /// Writes `words` into `buffer` at byte `offset` (a small inline update; visible to later
    /// passes after the pass's `end_pass` barrier).
    pub fn update(&mut self, buffer: &Buffer, offset: u64, words: &[u32]) {
        // SAFETY: recording state; buffer live and created with TRANSFER_DST; the update is
        // within the buffer (the caller's contract) and a multiple of 4 bytes.
        unsafe {
            self.ctx.owner.device.cmd_update_buffer(
                self.command_buffer,
                buffer.buffer,
                offset,
                bytemuck::cast_slice(words),
            )
        };
    }

    /// Dispatches `groups` workgroups of `kernel` specialised with `spec`.
    pub fn dispatch<K: Kernel>(
        &mut self,
        kernel: K,
        spec: K::Spec,
        groups: [u32; 3],
    ) -> Result<()> {
        let pipeline = self.kernels.pipeline(kernel, spec)?;
        if groups.contains(&0) {
            return Ok(());
        }
        self.bind_pipeline(pipeline);
        // SAFETY: recording state; a compute pipeline is bound.
        unsafe {
            self.ctx
                .owner
                .device
                .cmd_dispatch(self.command_buffer, groups[0], groups[1], groups[2])
        };
        Ok(())
    }

    /// Dispatches `kernel` with the workgroup counts a previous pass wrote into `args`
    /// (three u32 at offset 0).
    pub fn dispatch_indirect<K: Kernel>(
        &mut self,
        kernel: K,
        spec: K::Spec,
        args: &Buffer,
        offset: u64,
    ) -> Result<()> {
        let pipeline = self.kernels.pipeline(kernel, spec)?;
        self.bind_pipeline(pipeline);
        // SAFETY: recording state; a compute pipeline is bound; `args` is live, created with
        // INDIRECT_BUFFER usage, and made visible by the preceding barrier.
        unsafe {
            self.ctx
                .owner
                .device
                .cmd_dispatch_indirect(self.command_buffer, args.buffer, offset)
        };
        Ok(())
    }

    fn bind_pipeline(&mut self, pipeline: vk::Pipeline) {
        // SAFETY: recording state; the pipeline is compatible with the bound layout.
        unsafe {
            self.ctx.owner.device.cmd_bind_pipeline(
                self.command_buffer,
                vk::PipelineBindPoint::COMPUTE,
                pipeline,
            )
        };
    }

    /// Makes all writes of earlier transfers and kernels visible to later kernels and to
    /// indirect-dispatch argument reads.
    fn barrier(&mut self) {
        let barrier = [vk::MemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::SHADER_WRITE | vk::AccessFlags::TRANSFER_WRITE)
            .dst_access_mask(
                vk::AccessFlags::SHADER_READ
                    | vk::AccessFlags::SHADER_WRITE
                    | vk::AccessFlags::INDIRECT_COMMAND_READ,
            )];
        // SAFETY: recording state.
        unsafe {
            self.ctx.owner.device.cmd_pipeline_barrier(
                self.command_buffer,
                vk::PipelineStageFlags::TRANSFER | vk::PipelineStageFlags::COMPUTE_SHADER,
                vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::DRAW_INDIRECT,
                vk::DependencyFlags::empty(),
                &barrier,
                &[],
                &[],
            )
        };
    }

    /// Ends a pass: timestamp (per-pass timing), then a barrier so the next pass sees its
    /// results.
    pub fn end_pass(&mut self, name: &'static str) -> Result<()> {
        self.end_pass_unordered(name)?;
        self.barrier();
        Ok(())
    }

    /// Ends a pass whose writes the next pass neither reads nor writes: a timestamp (per-pass
    /// timing) but no barrier; the barrier that ends the next pass covers both. (On
    /// lavapipe a barrier costs tens of microseconds, a noticeable part of a small frame.)
    pub fn end_pass_unordered(&mut self, name: &'static str) -> Result<()> {
        let index = self.pass_names.len() as u32 + 1;
        if index > self.max_passes {
            return Err(Error::internal("more passes than timestamp slots"));
        }
        if self.timestamps == Timestamps::EachPass {
            self.write_timestamp(index);
        }
        self.pass_names.push(name);
        Ok(())
    }

    fn write_timestamp(&self, index: u32) {
        // SAFETY: recording state; query index within the pool (`max_passes + 1` slots).
        unsafe {
            self.ctx.owner.device.cmd_write_timestamp(
                self.command_buffer,
                vk::PipelineStageFlags::COMPUTE_SHADER,
                self.submission.query_pool(),
                index,
            )
        };
    }

    /// Submits the frame, waits for it, and returns the GPU time of each pass (or of the
    /// whole frame, [`Timestamps::FrameOnly`]).
    pub fn submit_and_wait(self) -> Result<Vec<PassTiming>> {
        if self.timestamps == Timestamps::FrameOnly {
            self.write_timestamp(1);
        }
        let Recorder {
            ctx,
            mut submission,
            command_buffer,
            pass_names,
            timestamps,
            ..
        } = self;
        let host_barrier = [vk::MemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::SHADER_WRITE)
            .dst_access_mask(vk::AccessFlags::HOST_READ)];
        // SAFETY: recording state; `submit_and_wait` ends the command buffer after this.
        unsafe {
            ctx.owner.device.cmd_pipeline_barrier(
                command_buffer,
                vk::PipelineStageFlags::COMPUTE_SHADER,
                vk::PipelineStageFlags::HOST,
                vk::DependencyFlags::empty(),
                &host_barrier,
                &[],
                &[],
            )
        };
        submission.submit_and_wait()?;
        let period = f64::from(ctx.info.timestamp_period_ns);
        if timestamps == Timestamps::FrameOnly {
            let stamps = submission.timestamps(2)?;
            return Ok(vec![PassTiming {
                name: WHOLE_FRAME,
                nanoseconds: stamps[1].saturating_sub(stamps[0]) as f64 * period,
            }]);
        }
        let stamps = submission.timestamps(pass_names.len() as u32 + 1)?;
        Ok(pass_names
            .iter()
            .enumerate()
            .map(|(i, name)| PassTiming {
                name,
                nanoseconds: stamps[i + 1].saturating_sub(stamps[i]) as f64 * period,
            })
            .collect())
    }
}
