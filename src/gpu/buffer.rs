//! Storage buffers with their own memory, mapped when the host reads or writes them.

use super::context::{DeviceOwner, GpuContext};
use super::vk_err;
use crate::error::{Error, Result};
use ash::vk;
use std::sync::Arc;

/// Who touches a buffer's memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemoryUse {
    /// Written by the host, read by kernels.
    Upload,
    /// Only kernels touch it.
    DeviceOnly,
    /// Written by kernels, read back by the host.
    Readback,
}

/// A storage buffer and the memory bound to it; freed on drop.
pub struct Buffer {
    owner: Arc<DeviceOwner>,
    pub(crate) buffer: vk::Buffer,
    memory: vk::DeviceMemory,
    size: u64,
    mapped: Option<*mut u8>,
}

/// The first memory type allowed by `type_bits` that has all flags of the first entry of
/// `wanted` some type has (so `wanted` lists preferences, best first).
pub(super) fn find_memory_type(
    ctx: &GpuContext,
    type_bits: u32,
    wanted: &[vk::MemoryPropertyFlags],
) -> Option<u32> {
    let count = ctx.memory.memory_type_count as usize;
    wanted.iter().find_map(|flags| {
        ctx.memory.memory_types[..count]
            .iter()
            .enumerate()
            .find(|(i, t)| type_bits & (1 << i) != 0 && t.property_flags.contains(*flags))
            .and_then(|(i, _)| u32::try_from(i).ok())
    })
}

impl Buffer {
    /// Creates a storage buffer for `what` of at least `size` bytes, or errors naming
    /// `what` when `size` exceeds the device's `maxStorageBufferRange` (a kernel could not
    /// address all of it).
    pub fn checked(ctx: &GpuContext, what: &str, size: u64, usage: MemoryUse) -> Result<Self> {
        let limit = ctx.info.max_storage_buffer_range;
        if size > limit {
            return Err(Error::invalid(format!(
                "{what} needs {size} bytes, more than this device's maxStorageBufferRange \
                 ({limit}); render a smaller mesh or image"
            )));
        }
        Buffer::new(ctx, size, usage)
    }

    /// [`Buffer::checked`] for an upload buffer holding `data`.
    pub fn checked_with_data<T: bytemuck::Pod>(
        ctx: &GpuContext,
        what: &str,
        data: &[T],
    ) -> Result<Self> {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let buffer = Buffer::checked(ctx, what, bytes.len() as u64, MemoryUse::Upload)?;
        buffer.write(bytes)?;
        Ok(buffer)
    }

    /// Creates a buffer of at least `size` bytes, rounded up to a multiple of 16 (16 bytes
    /// minimum), without checking the device's range limit: only for buffers no shader
    /// binds (copy targets).
    pub(super) fn new(ctx: &GpuContext, size: u64, usage: MemoryUse) -> Result<Self> {
        let size = size.max(16).div_ceil(16) * 16;
        let device = &ctx.owner.device;
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(
                vk::BufferUsageFlags::STORAGE_BUFFER
                    | vk::BufferUsageFlags::UNIFORM_BUFFER
                    | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER
                    | vk::BufferUsageFlags::INDIRECT_BUFFER
                    | vk::BufferUsageFlags::TRANSFER_DST
                    | vk::BufferUsageFlags::TRANSFER_SRC,
            )
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info; the buffer is destroyed in Drop.
        let buffer =
            unsafe { device.create_buffer(&info, None) }.map_err(vk_err("vkCreateBuffer"))?;
        // SAFETY: `buffer` was just created on this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer) };
        let host = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let wanted: Vec<vk::MemoryPropertyFlags> = match usage {
            MemoryUse::DeviceOnly => vec![
                vk::MemoryPropertyFlags::DEVICE_LOCAL,
                vk::MemoryPropertyFlags::empty(),
            ],
            MemoryUse::Upload => vec![host | vk::MemoryPropertyFlags::DEVICE_LOCAL, host],
            MemoryUse::Readback => vec![host | vk::MemoryPropertyFlags::HOST_CACHED, host],
        };
        let Some(type_index) = find_memory_type(ctx, requirements.memory_type_bits, &wanted) else {
            // SAFETY: the buffer is unused.
            unsafe { device.destroy_buffer(buffer, None) };
            return Err(Error::NoDevice(format!(
                "{}: no suitable memory type for a {usage:?} buffer",
                ctx.info.name
            )));
        };
        let alloc = vk::MemoryAllocateInfo::default()
            .allocation_size(requirements.size)
            .memory_type_index(type_index);
        // SAFETY: valid allocate info; freed in Drop.
        let memory = match unsafe { device.allocate_memory(&alloc, None) } {
            Ok(m) => m,
            Err(result) => {
                // SAFETY: the buffer is unused.
                unsafe { device.destroy_buffer(buffer, None) };
                return Err(vk_err("vkAllocateMemory")(result));
            }
        };
        let mut this = Buffer {
            owner: ctx.owner.clone(),
            buffer,
            memory,
            size,
            mapped: None,
        };
        // SAFETY: memory and buffer belong to this device and are not yet bound.
        unsafe { device.bind_buffer_memory(buffer, memory, 0) }
            .map_err(vk_err("vkBindBufferMemory"))?;
        let flags = ctx.memory.memory_types[type_index as usize].property_flags;
        if flags.contains(vk::MemoryPropertyFlags::HOST_VISIBLE) {
            // SAFETY: host-visible memory, mapped once for the buffer's lifetime.
            let ptr = unsafe {
                device.map_memory(memory, 0, vk::WHOLE_SIZE, vk::MemoryMapFlags::empty())
            }
            .map_err(vk_err("vkMapMemory"))?;
            this.mapped = Some(ptr.cast::<u8>());
        }
        Ok(this)
    }

    pub fn size(&self) -> u64 {
        self.size
    }

    /// Copies `bytes` to the start of the buffer (host-visible buffers only).
    pub fn write(&self, bytes: &[u8]) -> Result<()> {
        let ptr = self
            .mapped
            .ok_or_else(|| Error::internal("write to a buffer the host cannot see"))?;
        if bytes.len() as u64 > self.size {
            return Err(Error::internal("write past the end of a buffer"));
        }
        // SAFETY: the mapping covers `size` bytes and does not overlap `bytes`; no kernel is
        // running on this buffer while the host writes it (callers write before submitting).
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), ptr, bytes.len()) };
        Ok(())
    }

    /// Reads `count` values of `T` from the start of the buffer (host-visible buffers only).
    /// The first `bytes` bytes of the mapping, to read in place (no copy). Call it only
    /// after the GPU work writing the buffer has completed.
    pub fn mapped_bytes(&self, bytes: usize) -> Result<&[u8]> {
        let ptr = self
            .mapped
            .ok_or_else(|| Error::internal("read of a buffer the host cannot see"))?;
        if bytes as u64 > self.size {
            return Err(Error::internal("read past the end of a buffer"));
        }
        // SAFETY: the mapping covers `size` bytes and lives as long as `self`; the GPU work
        // writing it has completed (callers read after waiting on the frame's fence) and the
        // memory is host-coherent; nothing writes it while the slice is borrowed.
        Ok(unsafe { std::slice::from_raw_parts(ptr, bytes) })
    }

    pub fn read<T: bytemuck::Pod>(&self, count: usize) -> Result<Vec<T>> {
        let ptr = self
            .mapped
            .ok_or_else(|| Error::internal("read of a buffer the host cannot see"))?;
        let bytes = count * std::mem::size_of::<T>();
        if bytes as u64 > self.size {
            return Err(Error::internal("read past the end of a buffer"));
        }
        let mut out = vec![T::zeroed(); count];
        // SAFETY: the mapping covers `size` bytes; the GPU work writing it has completed
        // (callers read after waiting on the frame's fence); memory is host-coherent.
        unsafe {
            std::ptr::copy_nonoverlapping(
                ptr,
                bytemuck::cast_slice_mut::<T, u8>(&mut out).as_mut_ptr(),
                bytes,
            )
        };
        Ok(out)
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: the frame using this buffer has completed (callers wait on its fence).
        unsafe {
            if self.mapped.is_some() {
                self.owner.device.unmap_memory(self.memory);
            }
            self.owner.device.destroy_buffer(self.buffer, None);
            self.owner.device.free_memory(self.memory, None);
        }
    }
}
