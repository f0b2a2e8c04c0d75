//! One frame's command buffer: a descriptor set binding every buffer, dispatches with
//! explicit barriers between passes, timestamp queries around each pass, submit and wait.

use super::buffer::Buffer;
use super::context::GpuContext;
use super::kernel::{KernelCache, KernelId, SpecValues, BINDING_COUNT};
use crate::error::{Error, Result};
use ash::vk;

/// GPU time of one pass, from timestamp queries.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    pub name: &'static str,
    pub nanoseconds: f64,
}

/// Records one frame; frees its Vulkan objects on drop (after the frame completed).
pub struct Recorder<'a> {
    ctx: &'a GpuContext,
    kernels: &'a mut KernelCache,
    command_buffer: vk::CommandBuffer,
    descriptor_pool: vk::DescriptorPool,
    descriptor_set: vk::DescriptorSet,
    query_pool: vk::QueryPool,
    fence: vk::Fence,
    pass_names: Vec<&'static str>,
    max_passes: u32,
}

fn err(call: &'static str) -> impl Fn(vk::Result) -> Error {
    move |result| Error::Vulkan { call, result }
}

impl<'a> Recorder<'a> {
    /// Starts recording with `bindings[i]` bound at binding `i` of the shared layout.
    pub fn begin(
        ctx: &'a GpuContext,
        kernels: &'a mut KernelCache,
        bindings: &[&Buffer; BINDING_COUNT as usize],
        max_passes: u32,
    ) -> Result<Self> {
        let device = &ctx.owner.device;
        let pool_sizes = [vk::DescriptorPoolSize::default()
            .ty(vk::DescriptorType::STORAGE_BUFFER)
            .descriptor_count(BINDING_COUNT)];
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&pool_sizes);
        // SAFETY: valid create info; every object created here is destroyed in Drop, and Drop
        // tolerates null handles for the ones not created yet.
        let mut this = Recorder {
            ctx,
            kernels,
            command_buffer: vk::CommandBuffer::null(),
            descriptor_pool: unsafe { device.create_descriptor_pool(&pool_info, None) }
                .map_err(err("vkCreateDescriptorPool"))?,
            descriptor_set: vk::DescriptorSet::null(),
            query_pool: vk::QueryPool::null(),
            fence: vk::Fence::null(),
            pass_names: Vec::new(),
            max_passes,
        };
        let layouts = [this.kernels.set_layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(this.descriptor_pool)
            .set_layouts(&layouts);
        // SAFETY: pool and layout are live.
        this.descriptor_set = unsafe { device.allocate_descriptor_sets(&alloc) }
            .map_err(err("vkAllocateDescriptorSets"))?
            .first()
            .copied()
            .ok_or(Error::Vulkan {
                call: "vkAllocateDescriptorSets",
                result: vk::Result::ERROR_UNKNOWN,
            })?;
        let infos: Vec<[vk::DescriptorBufferInfo; 1]> = bindings
            .iter()
            .map(|b| {
                [vk::DescriptorBufferInfo::default()
                    .buffer(b.buffer)
                    .offset(0)
                    .range(vk::WHOLE_SIZE)]
            })
            .collect();
        let writes: Vec<vk::WriteDescriptorSet> = infos
            .iter()
            .enumerate()
            .map(|(i, info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(this.descriptor_set)
                    .dst_binding(i as u32)
                    .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                    .buffer_info(info)
            })
            .collect();
        // SAFETY: the set and all buffers are live; writes point into `infos`, alive here.
        unsafe { device.update_descriptor_sets(&writes, &[]) };

        let query_info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(max_passes + 1);
        // SAFETY: valid create info.
        this.query_pool = unsafe { device.create_query_pool(&query_info, None) }
            .map_err(err("vkCreateQueryPool"))?;
        // SAFETY: valid create info.
        this.fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
            .map_err(err("vkCreateFence"))?;
        let cb_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(ctx.command_pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is live; the buffer is freed in Drop.
        this.command_buffer = unsafe { device.allocate_command_buffers(&cb_info) }
            .map_err(err("vkAllocateCommandBuffers"))?
            .first()
            .copied()
            .ok_or(Error::Vulkan {
                call: "vkAllocateCommandBuffers",
                result: vk::Result::ERROR_UNKNOWN,
            })?;
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: fresh command buffer; recording happens on this thread only.
        unsafe {
            device
                .begin_command_buffer(this.command_buffer, &begin)
                .map_err(err("vkBeginCommandBuffer"))?;
            device.cmd_reset_query_pool(this.command_buffer, this.query_pool, 0, max_passes + 1);
            device.cmd_bind_descriptor_sets(
                this.command_buffer,
                vk::PipelineBindPoint::COMPUTE,
                this.kernels.pipeline_layout,
                0,
                &[this.descriptor_set],
                &[],
            );
            device.cmd_write_timestamp(
                this.command_buffer,
                vk::PipelineStageFlags::TOP_OF_PIPE,
                this.query_pool,
                0,
            );
        }
        Ok(this)
    }

    /// Fills a whole buffer with a 32-bit value (followed by a barrier).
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
        self.barrier();
    }

    /// Dispatches `groups` workgroups of `kernel` specialised with `spec`.
    pub fn dispatch(&mut self, kernel: KernelId, spec: SpecValues, groups: [u32; 3]) -> Result<()> {
        let pipeline = self.kernels.pipeline(kernel, spec)?;
        if groups.contains(&0) {
            return Ok(());
        }
        // SAFETY: recording state; pipeline compatible with the bound layout.
        unsafe {
            let device = &self.ctx.owner.device;
            device.cmd_bind_pipeline(
                self.command_buffer,
                vk::PipelineBindPoint::COMPUTE,
                pipeline,
            );
            device.cmd_dispatch(self.command_buffer, groups[0], groups[1], groups[2]);
        }
        Ok(())
    }

    /// Dispatches `kernel` with the workgroup counts a previous pass wrote into `args`
    /// (three u32 at offset 0).
    pub fn dispatch_indirect(&mut self, kernel: KernelId, spec: SpecValues, args: &Buffer) -> Result<()> {
        let pipeline = self.kernels.pipeline(kernel, spec)?;
        // SAFETY: recording state; pipeline compatible with the bound layout; `args` is live,
        // created with INDIRECT_BUFFER usage, and made visible by the preceding barrier.
        unsafe {
            let device = &self.ctx.owner.device;
            device.cmd_bind_pipeline(self.command_buffer, vk::PipelineBindPoint::COMPUTE, pipeline);
            device.cmd_dispatch_indirect(self.command_buffer, args.buffer, 0);
        }
        Ok(())
    }

    /// Makes all writes of earlier transfers and kernels visible to later kernels and to
    /// indirect-dispatch argument reads.
    fn barrier(&mut self) {
        let barrier = [vk::MemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::SHADER_WRITE | vk::AccessFlags::TRANSFER_WRITE)
            .dst_access_mask(
                vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE | vk::AccessFlags::INDIRECT_COMMAND_READ,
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

    /// Ends a pass: timestamp, then a barrier so the next pass sees its results.
    pub fn end_pass(&mut self, name: &'static str) -> Result<()> {
        let index = self.pass_names.len() as u32 + 1;
        if index > self.max_passes {
            return Err(Error::invalid("internal: more passes than timestamp slots"));
        }
        // SAFETY: recording state; query index within the pool.
        unsafe {
            self.ctx.owner.device.cmd_write_timestamp(
                self.command_buffer,
                vk::PipelineStageFlags::COMPUTE_SHADER,
                self.query_pool,
                index,
            )
        };
        self.pass_names.push(name);
        self.barrier();
        Ok(())
    }

    /// Submits the frame, waits for it, and returns the GPU time of each pass.
    pub fn submit_and_wait(self) -> Result<Vec<PassTiming>> {
        let device = &self.ctx.owner.device;
        let host_barrier = [vk::MemoryBarrier::default()
            .src_access_mask(vk::AccessFlags::SHADER_WRITE)
            .dst_access_mask(vk::AccessFlags::HOST_READ)];
        // SAFETY: recording state; then a single submit on this thread, waited on below.
        unsafe {
            device.cmd_pipeline_barrier(
                self.command_buffer,
                vk::PipelineStageFlags::COMPUTE_SHADER,
                vk::PipelineStageFlags::HOST,
                vk::DependencyFlags::empty(),
                &host_barrier,
                &[],
                &[],
            );
            device
                .end_command_buffer(self.command_buffer)
                .map_err(err("vkEndCommandBuffer"))?;
            let buffers = [self.command_buffer];
            let submit = [vk::SubmitInfo::default().command_buffers(&buffers)];
            device
                .queue_submit(self.ctx.queue, &submit, self.fence)
                .map_err(err("vkQueueSubmit"))?;
            device
                .wait_for_fences(&[self.fence], true, u64::MAX)
                .map_err(err("vkWaitForFences"))?;
        }
        let count = self.pass_names.len() + 1;
        let mut stamps = vec![0u64; count];
        // SAFETY: the frame completed; all `count` queries were written.
        unsafe {
            device
                .get_query_pool_results(
                    self.query_pool,
                    0,
                    &mut stamps,
                    vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                )
                .map_err(err("vkGetQueryPoolResults"))?
        };
        let period = f64::from(self.ctx.info.timestamp_period_ns);
        Ok(self
            .pass_names
            .iter()
            .enumerate()
            .map(|(i, name)| PassTiming {
                name,
                nanoseconds: stamps[i + 1].saturating_sub(stamps[i]) as f64 * period,
            })
            .collect())
    }
}

impl Drop for Recorder<'_> {
    fn drop(&mut self) {
        let device = &self.ctx.owner.device;
        // SAFETY: the fence (if submitted) was waited on; waiting for idle covers an error path
        // between submit and wait. Null handles are skipped.
        unsafe {
            let _ = device.device_wait_idle();
            if self.command_buffer != vk::CommandBuffer::null() {
                device.free_command_buffers(self.ctx.command_pool, &[self.command_buffer]);
            }
            if self.fence != vk::Fence::null() {
                device.destroy_fence(self.fence, None);
            }
            if self.query_pool != vk::QueryPool::null() {
                device.destroy_query_pool(self.query_pool, None);
            }
            device.destroy_descriptor_pool(self.descriptor_pool, None);
        }
    }
}
