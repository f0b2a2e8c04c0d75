//! One frame's submission, shared by the compute frame ([`super::recorder::Recorder`]) and the
//! graphics draw: a descriptor set binding storage buffers, a timestamp query pool, a fence
//! and a primary command buffer (begun on creation), submitted once and waited on; every
//! object is freed on drop.

use super::buffer::Buffer;
use super::context::GpuContext;
use super::texel::TexelView;
use super::vk_err;
use crate::error::{Error, Result};
use ash::vk;

/// The descriptor pool and set, query pool, fence and command buffer of one submission.
pub(crate) struct Submission<'a> {
    ctx: &'a GpuContext,
    command_buffer: vk::CommandBuffer,
    descriptor_pool: vk::DescriptorPool,
    descriptor_set: vk::DescriptorSet,
    /// Views of the uniform texel bindings, destroyed with the submission.
    buffer_views: Vec<vk::BufferView>,
    query_pool: vk::QueryPool,
    fence: vk::Fence,
    timestamp_slots: u32,
    /// Set once the submission completed.
    completed: bool,
}

impl<'a> Submission<'a> {
    /// Creates the objects with `buffers[i]` bound at storage-buffer binding `i` of a set of
    /// `set_layout`, begins the command buffer (one-time submit) and records the reset of all
    /// `timestamp_slots` queries.
    pub(super) fn new(
        ctx: &'a GpuContext,
        set_layout: vk::DescriptorSetLayout,
        buffers: &[&Buffer],
        texel_views: &[TexelView<'_>],
        timestamp_slots: u32,
    ) -> Result<Self> {
        let device = &ctx.owner.device;
        let mut this = Submission {
            ctx,
            command_buffer: vk::CommandBuffer::null(),
            descriptor_pool: vk::DescriptorPool::null(),
            descriptor_set: vk::DescriptorSet::null(),
            buffer_views: Vec::new(),
            query_pool: vk::QueryPool::null(),
            fence: vk::Fence::null(),
            timestamp_slots,
            completed: false,
        };
        let uniform_blocks = u32::from((super::UNIFORM_BLOCK_BINDING as usize) < buffers.len());
        let mut pool_sizes = vec![vk::DescriptorPoolSize::default()
            .ty(vk::DescriptorType::STORAGE_BUFFER)
            .descriptor_count((buffers.len() as u32 - uniform_blocks).max(1))];
        if uniform_blocks > 0 {
            pool_sizes.push(
                vk::DescriptorPoolSize::default()
                    .ty(vk::DescriptorType::UNIFORM_BUFFER)
                    .descriptor_count(uniform_blocks),
            );
        }
        if !texel_views.is_empty() {
            pool_sizes.push(
                vk::DescriptorPoolSize::default()
                    .ty(vk::DescriptorType::UNIFORM_TEXEL_BUFFER)
                    .descriptor_count(texel_views.len() as u32),
            );
        }
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&pool_sizes);
        // SAFETY: valid create info; every object created here is destroyed in Drop, and Drop
        // tolerates null handles for the ones not created yet.
        this.descriptor_pool = unsafe { device.create_descriptor_pool(&pool_info, None) }
            .map_err(vk_err("vkCreateDescriptorPool"))?;
        let layouts = [set_layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(this.descriptor_pool)
            .set_layouts(&layouts);
        // SAFETY: pool and layout are live; the set is freed with the pool.
        this.descriptor_set = unsafe { device.allocate_descriptor_sets(&alloc) }
            .map_err(vk_err("vkAllocateDescriptorSets"))?
            .first()
            .copied()
            .ok_or_else(|| vk_err("vkAllocateDescriptorSets")(vk::Result::ERROR_UNKNOWN))?;
        let infos: Vec<[vk::DescriptorBufferInfo; 1]> = buffers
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
                    .descriptor_type(super::buffer_descriptor_type(i as u32))
                    .buffer_info(info)
            })
            .collect();
        // SAFETY: the set and all buffers are live; the writes point into `infos`, alive here.
        unsafe { device.update_descriptor_sets(&writes, &[]) };
        for view in texel_views {
            let texels = view.buffer.size() / view.format.bytes();
            if texels > ctx.info.max_texel_buffer_elements {
                return Err(Error::invalid(format!(
                    "a buffer of {texels} texels exceeds this device's maxTexelBufferElements ({}); \
                     render a smaller mesh or image",
                    ctx.info.max_texel_buffer_elements
                )));
            }
            let info = vk::BufferViewCreateInfo::default()
                .buffer(view.buffer.buffer)
                .format(view.format.vk())
                .offset(0)
                .range(vk::WHOLE_SIZE);
            // SAFETY: the buffer is live and was created with UNIFORM_TEXEL_BUFFER usage; the
            // view is destroyed in Drop.
            let handle = unsafe { device.create_buffer_view(&info, None) }
                .map_err(vk_err("vkCreateBufferView"))?;
            this.buffer_views.push(handle);
            let handles = [handle];
            let write = [vk::WriteDescriptorSet::default()
                .dst_set(this.descriptor_set)
                .dst_binding(view.binding)
                .descriptor_type(vk::DescriptorType::UNIFORM_TEXEL_BUFFER)
                .texel_buffer_view(&handles)];
            // SAFETY: the set and the view are live; the write points into `handles`.
            unsafe { device.update_descriptor_sets(&write, &[]) };
        }

        let query_info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(timestamp_slots);
        // SAFETY: valid create info; destroyed in Drop.
        this.query_pool = unsafe { device.create_query_pool(&query_info, None) }
            .map_err(vk_err("vkCreateQueryPool"))?;
        // SAFETY: valid create info; destroyed in Drop.
        this.fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
            .map_err(vk_err("vkCreateFence"))?;
        let cb_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(ctx.command_pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is live; the buffer is freed in Drop.
        this.command_buffer = unsafe { device.allocate_command_buffers(&cb_info) }
            .map_err(vk_err("vkAllocateCommandBuffers"))?
            .first()
            .copied()
            .ok_or_else(|| vk_err("vkAllocateCommandBuffers")(vk::Result::ERROR_UNKNOWN))?;
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: fresh command buffer; recording happens on this thread only.
        unsafe {
            device
                .begin_command_buffer(this.command_buffer, &begin)
                .map_err(vk_err("vkBeginCommandBuffer"))?;
            device.cmd_reset_query_pool(this.command_buffer, this.query_pool, 0, timestamp_slots);
        }
        Ok(this)
    }

    /// The device the objects belong to.
    pub(super) fn device(&self) -> &'a ash::Device {
        &self.ctx.owner.device
    }

    /// The command buffer, in the recording state until [`Submission::submit_and_wait`].
    pub(super) fn command_buffer(&self) -> vk::CommandBuffer {
        self.command_buffer
    }

    /// The descriptor set with the buffers given to [`Submission::new`].
    pub(super) fn descriptor_set(&self) -> vk::DescriptorSet {
        self.descriptor_set
    }

    /// The timestamp query pool (`timestamp_slots` queries, reset at the start of the
    /// command buffer).
    pub(super) fn query_pool(&self) -> vk::QueryPool {
        self.query_pool
    }

    /// Ends the command buffer, submits it once and waits for it to complete.
    pub(super) fn submit_and_wait(&mut self) -> Result<()> {
        if self.completed {
            return Err(Error::internal("a submission was submitted twice"));
        }
        let device = &self.ctx.owner.device;
        let buffers = [self.command_buffer];
        let submit = [vk::SubmitInfo::default().command_buffers(&buffers)];
        // A CPU device's cores kept running until the wait returns.
        let _awake = self.ctx.core_keeper.map(|keeper| keeper.awake());
        // SAFETY: recording state, ended here; then a single submit on this thread, waited on
        // below.
        unsafe {
            device
                .end_command_buffer(self.command_buffer)
                .map_err(vk_err("vkEndCommandBuffer"))?;
            device
                .queue_submit(self.ctx.queue, &submit, self.fence)
                .map_err(vk_err("vkQueueSubmit"))?;
            device
                .wait_for_fences(&[self.fence], true, u64::MAX)
                .map_err(vk_err("vkWaitForFences"))?;
        }
        self.completed = true;
        Ok(())
    }

    /// The raw values of timestamp queries `0..count`, all of which the command buffer must
    /// have written; only after [`Submission::submit_and_wait`].
    pub(super) fn timestamps(&self, count: u32) -> Result<Vec<u64>> {
        if !self.completed {
            return Err(Error::internal(
                "timestamps read before the submission completed",
            ));
        }
        if count > self.timestamp_slots {
            return Err(Error::internal("more timestamps read than timestamp slots"));
        }
        let mut stamps = vec![0u64; count as usize];
        // SAFETY: the frame completed; all `count` queries were written (the caller's
        // contract), so waiting on them returns.
        unsafe {
            self.ctx.owner.device.get_query_pool_results(
                self.query_pool,
                0,
                &mut stamps,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .map_err(vk_err("vkGetQueryPoolResults"))?;
        Ok(stamps)
    }
}

impl Drop for Submission<'_> {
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
            if self.descriptor_pool != vk::DescriptorPool::null() {
                device.destroy_descriptor_pool(self.descriptor_pool, None);
            }
            for view in &self.buffer_views {
                device.destroy_buffer_view(*view, None);
            }
        }
    }
}
