//! The Vulkan graphics pipeline as a second rasterizer: vertex and fragment shaders
//! (shaders/graphics/graphics.vert, graphics*.frag) implementing the model of docs/RULES.md
//! with the fixed-function rasterizer doing coverage, depth and interpolation (affine
//! interpolation is done in the shaders from perspective-correct `f·w` and `w`; see
//! shaders/graphics/graphics_common.glsl).
//!
//! One classic render pass (the context is a Vulkan 1.2 device, so no dynamic rendering) with
//! a colour attachment `R8G8B8A8_UNORM`, a triangle-id attachment `R32_UINT` cleared to
//! `u32::MAX`, optionally an `R32G32B32A32_SFLOAT` attachment for the unquantized colour, and
//! a `D32_SFLOAT` depth attachment cleared to 1.0 (test LESS). Inputs are pulled from the
//! same storage buffers the compute kernels read (bindings 0..6); one non-indexed draw of
//! `3 × triangles` vertices, so triangles are rasterized in id order and the lower id wins
//! a depth tie. The attachments are copied to readback buffers after the pass.

use super::buffer::find_memory_type;
use super::buffer::{Buffer, MemoryUse};
use super::context::{DeviceOwner, GpuContext};
use super::kernel::{create_shader_module, single_pipeline, spec_map_entries};
use super::submission::Submission;
use super::vk_err;
use crate::error::{Error, Result};
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;

const COLOUR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
const ID_FORMAT: vk::Format = vk::Format::R32_UINT;
const LINEAR_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Timestamp slots: before the render pass, after it, after the copies.
const TIMESTAMPS: u32 = 3;

/// The SPIR-V modules (names in `crate::shaders`) a [`GraphicsEngine`] draws with; the
/// backend that owns the engine names them.
#[derive(Clone, Copy, Debug)]
pub struct GraphicsShaders {
    pub vertex: &'static str,
    /// The fragment shader writing colour (and ids) only.
    pub fragment: &'static str,
    /// The fragment shader that also writes the float colour (`keep_linear`).
    pub fragment_linear: &'static str,
}

/// One draw: the scene buffers, the image size and what to read back.
pub struct GraphicsDraw<'a> {
    pub width: u32,
    pub height: u32,
    /// `inputs[i]` is bound at binding `i` (as many as [`GraphicsEngine::new`] was given).
    pub inputs: &'a [&'a Buffer],
    /// Number of triangles; the draw has three vertices per triangle.
    pub triangles: u32,
    /// Values of the specialization constants `constant_id = 0, 1, …`.
    pub spec: &'a [u32],
    /// `VK_CULL_MODE_BACK_BIT` (front face counter-clockwise) instead of no culling.
    pub cull_back: bool,
    pub keep_linear: bool,
    pub keep_visibility: bool,
    /// Clear value of the colour attachment (the background, already quantized).
    pub background: [f32; 4],
    /// Time the draw and the readback copy apart (a timestamp between them).
    pub time_passes: bool,
}

impl GraphicsDraw<'_> {
    /// Timestamps the draw writes: at the start, between the draw and the copies when
    /// `time_passes`, at the end.
    fn timestamps_written(&self) -> u32 {
        if self.time_passes {
            TIMESTAMPS
        } else {
            2
        }
    }
}

/// What one draw produced.
pub struct GraphicsImages {
    /// `width × height × 4` bytes, row 0 at the top.
    pub rgba8: Vec<u8>,
    /// Triangle id per pixel, `u32::MAX` where uncovered (when asked).
    pub visibility: Option<Vec<u32>>,
    /// Final colour before quantization (when asked).
    pub linear: Option<Vec<[f32; 4]>>,
    /// GPU time of the whole frame (render pass and copies), from timestamps.
    pub frame_nanoseconds: f64,
    /// GPU time of the render pass (clears and the draw) and of the attachment → buffer
    /// copies, when timed apart ([`GraphicsDraw::time_passes`]).
    pub split_nanoseconds: Option<(f64, f64)>,
}

/// An image with its own memory and a view; destroyed on drop.
struct Attachment {
    owner: Arc<DeviceOwner>,
    image: vk::Image,
    memory: vk::DeviceMemory,
    view: vk::ImageView,
}

impl Drop for Attachment {
    fn drop(&mut self) {
        // SAFETY: no frame using the image is in flight (every draw waits for its fence);
        // null handles (a partly built attachment) are skipped.
        unsafe {
            let device = &self.owner.device;
            if self.view != vk::ImageView::null() {
                device.destroy_image_view(self.view, None);
            }
            if self.image != vk::Image::null() {
                device.destroy_image(self.image, None);
            }
            if self.memory != vk::DeviceMemory::null() {
                device.free_memory(self.memory, None);
            }
        }
    }
}

impl Attachment {
    fn new(ctx: &GpuContext, width: u32, height: u32, format: vk::Format) -> Result<Self> {
        let device = &ctx.owner.device;
        let depth = format == DEPTH_FORMAT;
        let usage = if depth {
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
        } else {
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC
        };
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width,
                height,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let mut this = Attachment {
            owner: ctx.owner.clone(),
            image: vk::Image::null(),
            memory: vk::DeviceMemory::null(),
            view: vk::ImageView::null(),
        };
        // SAFETY: valid create info; the image is destroyed in Drop.
        this.image =
            unsafe { device.create_image(&info, None) }.map_err(vk_err("vkCreateImage"))?;
        // SAFETY: the image was just created on this device.
        let requirements = unsafe { device.get_image_memory_requirements(this.image) };
        let type_index = find_memory_type(
            ctx,
            requirements.memory_type_bits,
            &[
                vk::MemoryPropertyFlags::DEVICE_LOCAL,
                vk::MemoryPropertyFlags::empty(),
            ],
        )
        .ok_or_else(|| {
            Error::NoDevice(format!(
                "{}: no memory type for a {format:?} attachment",
                ctx.info.name
            ))
        })?;
        let alloc = vk::MemoryAllocateInfo::default()
            .allocation_size(requirements.size)
            .memory_type_index(type_index);
        // SAFETY: valid allocate info; freed in Drop.
        this.memory =
            unsafe { device.allocate_memory(&alloc, None) }.map_err(vk_err("vkAllocateMemory"))?;
        // SAFETY: image and memory belong to this device; the image is not bound yet.
        unsafe { device.bind_image_memory(this.image, this.memory, 0) }
            .map_err(vk_err("vkBindImageMemory"))?;
        let aspect = if depth {
            vk::ImageAspectFlags::DEPTH
        } else {
            vk::ImageAspectFlags::COLOR
        };
        let view_info = vk::ImageViewCreateInfo::default()
            .image(this.image)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(
                vk::ImageSubresourceRange::default()
                    .aspect_mask(aspect)
                    .level_count(1)
                    .layer_count(1),
            );
        // SAFETY: the image is live and bound; the view is destroyed in Drop.
        this.view = unsafe { device.create_image_view(&view_info, None) }
            .map_err(vk_err("vkCreateImageView"))?;
        Ok(this)
    }
}

/// The attachments of one image size, their framebuffer and the readback buffers.
struct Target {
    owner: Arc<DeviceOwner>,
    width: u32,
    height: u32,
    keep_linear: bool,
    framebuffer: vk::Framebuffer,
    colour: Attachment,
    ids: Attachment,
    linear: Option<Attachment>,
    _depth: Attachment,
    colour_readback: Buffer,
    id_readback: Buffer,
    linear_readback: Option<Buffer>,
}

impl Drop for Target {
    fn drop(&mut self) {
        // SAFETY: no frame using the framebuffer is in flight; the attachments it refers to
        // are dropped after this (they are fields).
        unsafe {
            if self.framebuffer != vk::Framebuffer::null() {
                self.owner
                    .device
                    .destroy_framebuffer(self.framebuffer, None);
            }
        }
    }
}

impl Target {
    fn new(
        ctx: &GpuContext,
        render_pass: vk::RenderPass,
        width: u32,
        height: u32,
        keep_linear: bool,
    ) -> Result<Self> {
        let pixels = u64::from(width) * u64::from(height);
        let colour = Attachment::new(ctx, width, height, COLOUR_FORMAT)?;
        let ids = Attachment::new(ctx, width, height, ID_FORMAT)?;
        let linear = if keep_linear {
            Some(Attachment::new(ctx, width, height, LINEAR_FORMAT)?)
        } else {
            None
        };
        let depth = Attachment::new(ctx, width, height, DEPTH_FORMAT)?;
        let mut views = vec![colour.view, ids.view];
        if let Some(l) = &linear {
            views.push(l.view);
        }
        views.push(depth.view);
        let info = vk::FramebufferCreateInfo::default()
            .render_pass(render_pass)
            .attachments(&views)
            .width(width)
            .height(height)
            .layers(1);
        let mut this = Target {
            owner: ctx.owner.clone(),
            width,
            height,
            keep_linear,
            framebuffer: vk::Framebuffer::null(),
            colour_readback: Buffer::new(ctx, pixels * 4, MemoryUse::Readback)?,
            id_readback: Buffer::new(ctx, pixels * 4, MemoryUse::Readback)?,
            linear_readback: if keep_linear {
                Some(Buffer::new(ctx, pixels * 16, MemoryUse::Readback)?)
            } else {
                None
            },
            colour,
            ids,
            linear,
            _depth: depth,
        };
        // SAFETY: the render pass and views are live and compatible (same formats and count);
        // the framebuffer is destroyed in Drop.
        this.framebuffer = unsafe { ctx.owner.device.create_framebuffer(&info, None) }
            .map_err(vk_err("vkCreateFramebuffer"))?;
        Ok(this)
    }
}

/// The graphics pipeline objects of one device: layouts, shader modules, the two render
/// passes (with and without the float attachment), the pipelines built so far and the
/// attachments of the last image size; destroyed on drop.
pub struct GraphicsEngine {
    owner: Arc<DeviceOwner>,
    set_layout: vk::DescriptorSetLayout,
    pipeline_layout: vk::PipelineLayout,
    vertex_module: vk::ShaderModule,
    fragment_modules: [vk::ShaderModule; 2],
    /// Indexed by `keep_linear as usize`.
    render_passes: [vk::RenderPass; 2],
    pipelines: HashMap<(Vec<u32>, bool, bool), vk::Pipeline>,
    target: Option<Target>,
}

impl Drop for GraphicsEngine {
    fn drop(&mut self) {
        // The framebuffer goes before the render passes it was made for.
        self.target = None;
        // SAFETY: no frame is in flight (every draw waits for its fence); null handles of a
        // partly built engine are skipped.
        unsafe {
            let device = &self.owner.device;
            for p in self.pipelines.values() {
                device.destroy_pipeline(*p, None);
            }
            for rp in self.render_passes {
                if rp != vk::RenderPass::null() {
                    device.destroy_render_pass(rp, None);
                }
            }
            for m in self
                .fragment_modules
                .iter()
                .chain(std::iter::once(&self.vertex_module))
            {
                if *m != vk::ShaderModule::null() {
                    device.destroy_shader_module(*m, None);
                }
            }
            if self.pipeline_layout != vk::PipelineLayout::null() {
                device.destroy_pipeline_layout(self.pipeline_layout, None);
            }
            if self.set_layout != vk::DescriptorSetLayout::null() {
                device.destroy_descriptor_set_layout(self.set_layout, None);
            }
        }
    }
}

fn create_render_pass(device: &ash::Device, keep_linear: bool) -> Result<vk::RenderPass> {
    let colour_attachment = |format: vk::Format| {
        vk::AttachmentDescription::default()
            .format(format)
            .samples(vk::SampleCountFlags::TYPE_1)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
            .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
    };
    let mut attachments = vec![
        colour_attachment(COLOUR_FORMAT),
        colour_attachment(ID_FORMAT),
    ];
    if keep_linear {
        attachments.push(colour_attachment(LINEAR_FORMAT));
    }
    attachments.push(
        vk::AttachmentDescription::default()
            .format(DEPTH_FORMAT)
            .samples(vk::SampleCountFlags::TYPE_1)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
            .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
    );
    let colour_count = attachments.len() as u32 - 1;
    let colour_refs: Vec<vk::AttachmentReference> = (0..colour_count)
        .map(|i| {
            vk::AttachmentReference::default()
                .attachment(i)
                .layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        })
        .collect();
    let depth_ref = vk::AttachmentReference::default()
        .attachment(colour_count)
        .layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
    let subpass = [vk::SubpassDescription::default()
        .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
        .color_attachments(&colour_refs)
        .depth_stencil_attachment(&depth_ref)];
    let attachment_stages = vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT
        | vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS
        | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS;
    let attachment_writes = vk::AccessFlags::COLOR_ATTACHMENT_WRITE
        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE
        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ;
    let dependencies = [
        // The previous frame's copies (reads) and attachment writes finish before the clears.
        vk::SubpassDependency::default()
            .src_subpass(vk::SUBPASS_EXTERNAL)
            .dst_subpass(0)
            .src_stage_mask(vk::PipelineStageFlags::TRANSFER | attachment_stages)
            .dst_stage_mask(attachment_stages)
            .src_access_mask(
                vk::AccessFlags::COLOR_ATTACHMENT_WRITE
                    | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
            )
            .dst_access_mask(attachment_writes),
        // The colour writes are visible to the copies that follow the pass.
        vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
            .dst_stage_mask(vk::PipelineStageFlags::TRANSFER)
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
            .dst_access_mask(vk::AccessFlags::TRANSFER_READ),
    ];
    let info = vk::RenderPassCreateInfo::default()
        .attachments(&attachments)
        .subpasses(&subpass)
        .dependencies(&dependencies);
    // SAFETY: the create info and the arrays it points to live until the call returns; the
    // caller destroys the render pass.
    unsafe { device.create_render_pass(&info, None) }.map_err(vk_err("vkCreateRenderPass"))
}

impl GraphicsEngine {
    /// The engine for shaders reading `binding_count` storage buffers.
    pub fn new(ctx: &GpuContext, binding_count: u32, shaders: GraphicsShaders) -> Result<Self> {
        let device = &ctx.owner.device;
        let mut this = GraphicsEngine {
            owner: ctx.owner.clone(),
            set_layout: vk::DescriptorSetLayout::null(),
            pipeline_layout: vk::PipelineLayout::null(),
            vertex_module: vk::ShaderModule::null(),
            fragment_modules: [vk::ShaderModule::null(); 2],
            render_passes: [vk::RenderPass::null(); 2],
            pipelines: HashMap::new(),
            target: None,
        };
        let bindings: Vec<vk::DescriptorSetLayoutBinding> = (0..binding_count)
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b)
                    .descriptor_type(super::buffer_descriptor_type(b))
                    .descriptor_count(1)
                    .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid create info; destroyed in Drop.
        this.set_layout = unsafe { device.create_descriptor_set_layout(&info, None) }
            .map_err(vk_err("vkCreateDescriptorSetLayout"))?;
        let layouts = [this.set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&layouts);
        // SAFETY: valid create info referencing a live set layout; destroyed in Drop.
        this.pipeline_layout = unsafe { device.create_pipeline_layout(&layout_info, None) }
            .map_err(vk_err("vkCreatePipelineLayout"))?;
        this.vertex_module = create_shader_module(device, crate::shaders::spirv(shaders.vertex)?)?;
        let fragment_modules = [shaders.fragment, shaders.fragment_linear];
        for (slot, name) in this.fragment_modules.iter_mut().zip(fragment_modules) {
            *slot = create_shader_module(device, crate::shaders::spirv(name)?)?;
        }
        for (slot, keep_linear) in this.render_passes.iter_mut().zip([false, true]) {
            *slot = create_render_pass(device, keep_linear)?;
        }
        Ok(this)
    }

    /// Number of graphics pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn pipeline(&mut self, draw: &GraphicsDraw<'_>) -> Result<vk::Pipeline> {
        let key = (draw.spec.to_vec(), draw.cull_back, draw.keep_linear);
        if let Some(p) = self.pipelines.get(&key) {
            return Ok(*p);
        }
        let entries = spec_map_entries(draw.spec);
        let spec_info = vk::SpecializationInfo::default()
            .map_entries(&entries)
            .data(bytemuck::cast_slice(draw.spec));
        let fragment = self.fragment_modules[usize::from(draw.keep_linear)];
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(self.vertex_module)
                .name(c"main")
                .specialization_info(&spec_info),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(fragment)
                .name(c"main")
                .specialization_info(&spec_info),
        ];
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default();
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
            .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .depth_clamp_enable(false)
            .rasterizer_discard_enable(false)
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(if draw.cull_back {
                vk::CullModeFlags::BACK
            } else {
                vk::CullModeFlags::NONE
            })
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .depth_bias_enable(false)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS)
            .depth_bounds_test_enable(false)
            .stencil_test_enable(false);
        let colour_count = if draw.keep_linear { 3 } else { 2 };
        let blend_attachments: Vec<vk::PipelineColorBlendAttachmentState> = (0..colour_count)
            .map(|_| {
                vk::PipelineColorBlendAttachmentState::default()
                    .blend_enable(false)
                    .color_write_mask(vk::ColorComponentFlags::RGBA)
            })
            .collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default()
            .logic_op_enable(false)
            .attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(self.pipeline_layout)
            .render_pass(self.render_passes[usize::from(draw.keep_linear)])
            .subpass(0)];
        // SAFETY: every struct the create info points to lives until the call returns; the
        // modules, layout and render pass are live. The pipeline is destroyed in Drop.
        let created = unsafe {
            self.owner
                .device
                .create_graphics_pipelines(vk::PipelineCache::null(), &info, None)
        };
        let pipeline = single_pipeline("vkCreateGraphicsPipelines", created)?;
        self.pipelines.insert(key, pipeline);
        Ok(pipeline)
    }

    /// Renders one image and reads its attachments back.
    pub fn draw(&mut self, ctx: &GpuContext, draw: &GraphicsDraw<'_>) -> Result<GraphicsImages> {
        let vertex_count = draw.triangles.checked_mul(3).ok_or_else(|| {
            Error::invalid(format!(
                "the scene has too many triangles for one draw ({}; at most {})",
                draw.triangles,
                u32::MAX / 3
            ))
        })?;
        let pipeline = self.pipeline(draw)?;
        let reuse = self.target.as_ref().is_some_and(|t| {
            t.width == draw.width && t.height == draw.height && t.keep_linear == draw.keep_linear
        });
        if !reuse {
            self.target = None;
            self.target = Some(Target::new(
                ctx,
                self.render_passes[usize::from(draw.keep_linear)],
                draw.width,
                draw.height,
                draw.keep_linear,
            )?);
        }
        let target = self
            .target
            .as_ref()
            .ok_or_else(|| Error::internal("no render target"))?;
        let render_pass = self.render_passes[usize::from(draw.keep_linear)];
        let stamps = {
            let mut frame = Submission::new(ctx, self.set_layout, draw.inputs, &[], TIMESTAMPS)?;
            record_draw(
                &frame,
                pipeline,
                self.pipeline_layout,
                render_pass,
                target,
                draw,
                vertex_count,
            );
            frame.submit_and_wait()?;
            frame.timestamps(draw.timestamps_written())?
        };
        let period = f64::from(ctx.info.timestamp_period_ns);
        let pixels = draw.width as usize * draw.height as usize;
        let rgba8 = target.colour_readback.read::<u8>(pixels * 4)?;
        let visibility = if draw.keep_visibility {
            Some(target.id_readback.read::<u32>(pixels)?)
        } else {
            None
        };
        let linear = match (&target.linear_readback, draw.keep_linear) {
            (Some(b), true) => Some(b.read::<[f32; 4]>(pixels)?),
            _ => None,
        };
        Ok(GraphicsImages {
            rgba8,
            visibility,
            linear,
            frame_nanoseconds: stamps[stamps.len() - 1].saturating_sub(stamps[0]) as f64 * period,
            split_nanoseconds: draw.time_passes.then(|| {
                (
                    stamps[1].saturating_sub(stamps[0]) as f64 * period,
                    stamps[2].saturating_sub(stamps[1]) as f64 * period,
                )
            }),
        })
    }
}

/// Records one draw into `frame`'s command buffer: timestamp 0, the render pass, timestamp 1
/// (only when `draw.time_passes`), the attachment copies and a host barrier, the last
/// timestamp.
fn record_draw(
    frame: &Submission<'_>,
    pipeline: vk::Pipeline,
    pipeline_layout: vk::PipelineLayout,
    render_pass: vk::RenderPass,
    target: &Target,
    draw: &GraphicsDraw<'_>,
    vertex_count: u32,
) {
    let device = frame.device();
    let cb = frame.command_buffer();
    let query_pool = frame.query_pool();
    let extent = vk::Extent2D {
        width: draw.width,
        height: draw.height,
    };
    let mut clears = vec![
        vk::ClearValue {
            color: vk::ClearColorValue {
                float32: draw.background,
            },
        },
        vk::ClearValue {
            color: vk::ClearColorValue {
                uint32: [u32::MAX; 4],
            },
        },
    ];
    if draw.keep_linear {
        clears.push(vk::ClearValue {
            color: vk::ClearColorValue {
                float32: draw.background,
            },
        });
    }
    clears.push(vk::ClearValue {
        depth_stencil: vk::ClearDepthStencilValue {
            depth: 1.0,
            stencil: 0,
        },
    });
    let pass_begin = vk::RenderPassBeginInfo::default()
        .render_pass(render_pass)
        .framebuffer(target.framebuffer)
        .render_area(vk::Rect2D {
            offset: vk::Offset2D { x: 0, y: 0 },
            extent,
        })
        .clear_values(&clears);
    // Framebuffer convention of docs/RULES.md §3: no y flip here, the projection has it.
    let viewport = [vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: draw.width as f32,
        height: draw.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    }];
    let scissor = [vk::Rect2D {
        offset: vk::Offset2D { x: 0, y: 0 },
        extent,
    }];
    let copy = |image: vk::Image, buffer: &Buffer| {
        let region = [vk::BufferImageCopy::default()
            .buffer_offset(0)
            .buffer_row_length(0)
            .buffer_image_height(0)
            .image_subresource(
                vk::ImageSubresourceLayers::default()
                    .aspect_mask(vk::ImageAspectFlags::COLOR)
                    .layer_count(1),
            )
            .image_extent(vk::Extent3D {
                width: draw.width,
                height: draw.height,
                depth: 1,
            })];
        // SAFETY: recording state; the image is in TRANSFER_SRC_OPTIMAL (the render
        // pass's final layout) and the buffer holds width × height texels.
        unsafe {
            device.cmd_copy_image_to_buffer(
                cb,
                image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.buffer,
                &region,
            )
        };
    };
    // SAFETY: recording state (begun, queries reset, by `Submission::new`) on this thread;
    // every handle is live and the pipeline was made for this render pass and layout.
    unsafe {
        device.cmd_write_timestamp(cb, vk::PipelineStageFlags::TOP_OF_PIPE, query_pool, 0);
        device.cmd_begin_render_pass(cb, &pass_begin, vk::SubpassContents::INLINE);
        device.cmd_bind_pipeline(cb, vk::PipelineBindPoint::GRAPHICS, pipeline);
        device.cmd_bind_descriptor_sets(
            cb,
            vk::PipelineBindPoint::GRAPHICS,
            pipeline_layout,
            0,
            &[frame.descriptor_set()],
            &[],
        );
        device.cmd_set_viewport(cb, 0, &viewport);
        device.cmd_set_scissor(cb, 0, &scissor);
        if vertex_count > 0 {
            device.cmd_draw(cb, vertex_count, 1, 0, 0);
        }
        device.cmd_end_render_pass(cb);
        if draw.time_passes {
            device.cmd_write_timestamp(cb, vk::PipelineStageFlags::BOTTOM_OF_PIPE, query_pool, 1);
        }
    }
    copy(target.colour.image, &target.colour_readback);
    if draw.keep_visibility {
        copy(target.ids.image, &target.id_readback);
    }
    if let (true, Some(image), Some(buffer)) = (
        draw.keep_linear,
        target.linear.as_ref(),
        target.linear_readback.as_ref(),
    ) {
        copy(image.image, buffer);
    }
    let host_barrier = [vk::MemoryBarrier::default()
        .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
        .dst_access_mask(vk::AccessFlags::HOST_READ)];
    // SAFETY: recording state.
    unsafe {
        device.cmd_pipeline_barrier(
            cb,
            vk::PipelineStageFlags::TRANSFER,
            vk::PipelineStageFlags::HOST,
            vk::DependencyFlags::empty(),
            &host_barrier,
            &[],
            &[],
        );
        let last = draw.timestamps_written() - 1;
        device.cmd_write_timestamp(cb, vk::PipelineStageFlags::BOTTOM_OF_PIPE, query_pool, last);
    }
}
