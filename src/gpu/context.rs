//! Instance, device choice, logical device and queue.

use super::keep_awake::{core_keeper, CoreKeeper};
use super::validation::{debug_callback, ValidationLog};
use super::vk_err;
use crate::error::{Error, Result};
use ash::{ext::debug_utils, vk};
use std::ffi::{c_char, CStr};
use std::sync::Arc;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

const INSTALL_HINT: &str = "install a Vulkan driver (for Mesa's CPU driver lavapipe on \
Debian/Ubuntu: apt-get install mesa-vulkan-drivers libvulkan1), or render on the CPU with \
--backend reference";

/// How the user picks a device: `--device NAME|INDEX` or `TILESHADE_DEVICE`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum DeviceSelector {
    /// lavapipe when present, else the first device.
    #[default]
    Auto,
    Index(usize),
    /// Case-insensitive substring of the device name.
    Name(String),
}

impl DeviceSelector {
    /// Parses `--device` / `TILESHADE_DEVICE`: a number is an index, anything else a name.
    pub fn parse(text: &str) -> Self {
        match text.trim().parse::<usize>() {
            Ok(i) => DeviceSelector::Index(i),
            Err(_) if text.trim().is_empty() => DeviceSelector::Auto,
            Err(_) => DeviceSelector::Name(text.trim().to_string()),
        }
    }
}

/// What `tileshade devices` lists.
#[derive(Clone, Debug, PartialEq)]
pub struct DeviceInfo {
    pub index: usize,
    pub name: String,
    pub device_type: String,
    pub api_version: String,
    pub driver: String,
    /// `maxTexelBufferElements`: the most texels one texel-buffer view may span.
    pub max_texel_buffer_elements: u64,
    pub max_storage_buffer_range: u64,
    pub max_image_dimension: u32,
    pub subpixel_bits: u32,
    pub timestamp_period_ns: f32,
    pub suitable: std::result::Result<(), String>,
    /// `shaderFloat64`: setup then clips in f64 (see shaders/compute/setup.comp).
    pub shader_float64: bool,
}

/// Owns the instance (and the debug messenger); destroyed last.
struct InstanceOwner {
    _entry: ash::Entry,
    instance: ash::Instance,
    debug: Option<(debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// What the debug messenger collects (shared with its callback).
    validation_log: Arc<ValidationLog>,
}

impl Drop for InstanceOwner {
    fn drop(&mut self) {
        // SAFETY: every child object (the device) holds an Arc to this owner, so none is alive.
        unsafe {
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

/// Owns the logical device; buffers and pipelines hold an `Arc` to it.
pub(crate) struct DeviceOwner {
    pub(crate) device: ash::Device,
    /// Keeps the instance alive while the device is.
    instance: Arc<InstanceOwner>,
}

impl Drop for DeviceOwner {
    fn drop(&mut self) {
        // SAFETY: all objects created from the device hold an Arc to this owner, so they are
        // gone; waiting for idle makes sure no submitted work still runs.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_device(None);
        }
    }
}

/// A ready device: queue, memory properties, limits, command pool.
pub struct GpuContext {
    pub(crate) owner: Arc<DeviceOwner>,
    pub(crate) queue: vk::Queue,
    pub(crate) memory: vk::PhysicalDeviceMemoryProperties,
    pub(crate) command_pool: vk::CommandPool,
    pub info: DeviceInfo,
    log: Arc<ValidationLog>,
    /// The process's spinning threads while a submission runs, on a CPU device
    /// (`keep_awake.rs`).
    pub(crate) core_keeper: Option<&'static CoreKeeper>,
    /// The device is a CPU (lavapipe): its threads each run a fixed share of a dispatch's
    /// workgroups.
    cpu_device: bool,
}

impl Drop for GpuContext {
    fn drop(&mut self) {
        // SAFETY: command buffers from this pool are freed by their recorders before this runs.
        unsafe {
            let _ = self.owner.device.device_wait_idle();
            self.owner
                .device
                .destroy_command_pool(self.command_pool, None);
        }
    }
}

fn load_entry() -> Result<ash::Entry> {
    // SAFETY: loading the system Vulkan loader library; no Vulkan calls happen before it is loaded.
    unsafe { ash::Entry::load() }.map_err(|e| {
        Error::NoDevice(format!(
            "cannot load the Vulkan loader (libvulkan.so.1): {e}; {INSTALL_HINT}"
        ))
    })
}

fn has_layer(entry: &ash::Entry, name: &CStr) -> bool {
    // SAFETY: plain enumeration call on a loaded entry.
    let layers = unsafe { entry.enumerate_instance_layer_properties() }.unwrap_or_default();
    layers
        .iter()
        .any(|l| l.layer_name_as_c_str().map(|n| n == name).unwrap_or(false))
}

fn create_instance(validation: bool) -> Result<Arc<InstanceOwner>> {
    let entry = load_entry()?;
    let log = Arc::new(ValidationLog::default());
    let app_info = vk::ApplicationInfo::default()
        .application_name(c"tileshade")
        .engine_name(c"tileshade")
        .api_version(vk::API_VERSION_1_2);
    let use_validation = validation && has_layer(&entry, VALIDATION_LAYER);
    let layers: Vec<*const c_char> = if use_validation {
        vec![VALIDATION_LAYER.as_ptr()]
    } else {
        vec![]
    };
    let extensions: Vec<*const c_char> = if use_validation {
        vec![debug_utils::NAME.as_ptr()]
    } else {
        vec![]
    };
    let create_info = vk::InstanceCreateInfo::default()
        .application_info(&app_info)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions);
    // SAFETY: the create info and the arrays it points to live until the call returns.
    let instance =
        unsafe { entry.create_instance(&create_info, None) }.map_err(|result| match result {
            vk::Result::ERROR_INCOMPATIBLE_DRIVER => {
                Error::NoDevice(format!("no Vulkan driver is installed; {INSTALL_HINT}"))
            }
            other => vk_err("vkCreateInstance")(other),
        })?;
    let debug = if use_validation {
        let loader = debug_utils::Instance::new(&entry, &instance);
        let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                    | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
            )
            .pfn_user_callback(Some(debug_callback))
            .user_data(Arc::as_ptr(&log) as *mut std::ffi::c_void);
        // SAFETY: `log` is kept alive by the InstanceOwner, which destroys the messenger first.
        match unsafe { loader.create_debug_utils_messenger(&info, None) } {
            Ok(m) => Some((loader, m)),
            Err(_) => None,
        }
    } else {
        None
    };
    Ok(Arc::new(InstanceOwner {
        _entry: entry,
        instance,
        debug,
        validation_log: log,
    }))
}

fn describe(instance: &ash::Instance, index: usize, physical: vk::PhysicalDevice) -> DeviceInfo {
    // SAFETY: property queries on an enumerated physical device.
    let props = unsafe { instance.get_physical_device_properties(physical) };
    let name = props
        .device_name_as_c_str()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|_| String::from("(unnamed)"));
    let version = props.api_version;
    DeviceInfo {
        index,
        name,
        device_type: format!("{:?}", props.device_type),
        api_version: format!(
            "{}.{}.{}",
            vk::api_version_major(version),
            vk::api_version_minor(version),
            vk::api_version_patch(version)
        ),
        driver: format!("{:#x}", props.driver_version),
        max_storage_buffer_range: u64::from(props.limits.max_storage_buffer_range),
        max_texel_buffer_elements: u64::from(props.limits.max_texel_buffer_elements),
        max_image_dimension: props.limits.max_viewport_dimensions[0]
            .min(props.limits.max_viewport_dimensions[1]),
        subpixel_bits: props.limits.sub_pixel_precision_bits,
        timestamp_period_ns: props.limits.timestamp_period,
        suitable: check_suitable(instance, physical, &props),
        // SAFETY: feature query on an enumerated physical device.
        shader_float64: unsafe { instance.get_physical_device_features(physical) }.shader_float64
            == vk::TRUE,
    }
}

fn check_suitable(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    props: &vk::PhysicalDeviceProperties,
) -> std::result::Result<(), String> {
    if props.api_version < vk::API_VERSION_1_2 {
        return Err(String::from("needs Vulkan 1.2"));
    }
    // SAFETY: feature and property queries on an enumerated physical device.
    let features = unsafe { instance.get_physical_device_features(physical) };
    if features.shader_int64 == vk::FALSE {
        return Err(String::from("needs shaderInt64"));
    }
    let mut subgroup = vk::PhysicalDeviceSubgroupProperties::default();
    let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut subgroup);
    // SAFETY: as above; the chained struct lives across the call.
    unsafe { instance.get_physical_device_properties2(physical, &mut props2) };
    if !subgroup
        .supported_stages
        .contains(vk::ShaderStageFlags::COMPUTE)
        || !subgroup
            .supported_operations
            .contains(vk::SubgroupFeatureFlags::ARITHMETIC)
    {
        return Err(String::from("needs subgroup arithmetic in compute shaders"));
    }
    if compute_queue_family(instance, physical).is_none() {
        return Err(String::from("has no compute queue"));
    }
    Ok(())
}

fn compute_queue_family(instance: &ash::Instance, physical: vk::PhysicalDevice) -> Option<u32> {
    // SAFETY: query on an enumerated physical device.
    let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
    families
        .iter()
        .position(|f| f.queue_flags.contains(vk::QueueFlags::COMPUTE) && f.timestamp_valid_bits > 0)
        .or_else(|| {
            families
                .iter()
                .position(|f| f.queue_flags.contains(vk::QueueFlags::COMPUTE))
        })
        .and_then(|i| u32::try_from(i).ok())
}

fn enumerate(instance: &ash::Instance) -> Result<Vec<(vk::PhysicalDevice, DeviceInfo)>> {
    // SAFETY: enumeration on a live instance.
    let physicals = unsafe { instance.enumerate_physical_devices() }
        .map_err(vk_err("vkEnumeratePhysicalDevices"))?;
    Ok(physicals
        .into_iter()
        .enumerate()
        .map(|(i, p)| (p, describe(instance, i, p)))
        .collect())
}

/// Every Vulkan device the loader reports, with whether tileshade can use it.
pub fn list_devices() -> Result<Vec<DeviceInfo>> {
    let instance = create_instance(false)?;
    Ok(enumerate(&instance.instance)?
        .into_iter()
        .map(|(_, info)| info)
        .collect())
}

fn choose(
    devices: &[(vk::PhysicalDevice, DeviceInfo)],
    selector: &DeviceSelector,
) -> Result<(vk::PhysicalDevice, DeviceInfo)> {
    let names = || {
        devices
            .iter()
            .map(|(_, d)| format!("  {}: {}", d.index, d.name))
            .collect::<Vec<_>>()
            .join("\n")
    };
    if devices.is_empty() {
        return Err(Error::NoDevice(format!(
            "the Vulkan loader found no device; {INSTALL_HINT}"
        )));
    }
    let found = match selector {
        DeviceSelector::Index(i) => devices.get(*i).ok_or_else(|| {
            Error::invalid(format!(
                "--device {i}: no such device; the devices are:\n{}",
                names()
            ))
        })?,
        DeviceSelector::Name(n) => {
            let lower = n.to_lowercase();
            devices
                .iter()
                .find(|(_, d)| d.name.to_lowercase().contains(&lower))
                .ok_or_else(|| {
                    Error::invalid(format!(
                        "--device {n}: no device name contains it; the devices are:\n{}",
                        names()
                    ))
                })?
        }
        DeviceSelector::Auto => devices
            .iter()
            .find(|(_, d)| d.suitable.is_ok() && d.name.to_lowercase().contains("llvmpipe"))
            .or_else(|| devices.iter().find(|(_, d)| d.suitable.is_ok()))
            .ok_or_else(|| {
                Error::NoDevice(format!(
                    "no Vulkan device is usable by tileshade:\n{}\n{INSTALL_HINT}",
                    names()
                ))
            })?,
    };
    if let Err(why) = &found.1.suitable {
        return Err(Error::NoDevice(format!(
            "device {} ({}) cannot be used: it {why}",
            found.1.index, found.1.name
        )));
    }
    Ok(found.clone())
}

impl GpuContext {
    /// Creates the instance (with the validation layer when asked and installed) and the device.
    pub fn new(selector: &DeviceSelector, validation: bool) -> Result<Self> {
        let instance_owner = create_instance(validation)?;
        let log = instance_owner.validation_log.clone();
        let instance = &instance_owner.instance;
        let devices = enumerate(instance)?;
        let (physical, info) = choose(&devices, selector)?;
        let queue_family = compute_queue_family(instance, physical)
            .ok_or_else(|| Error::NoDevice(format!("{} has no compute queue", info.name)))?;
        let priorities = [1.0f32];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities)];
        let features = vk::PhysicalDeviceFeatures::default()
            .shader_int64(true)
            .shader_float64(info.shader_float64);
        let device_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_features(&features);
        // SAFETY: the create info and the arrays it points to live until the call returns.
        let device = unsafe { instance.create_device(physical, &device_info, None) }
            .map_err(vk_err("vkCreateDevice"))?;
        // SAFETY: queue 0 of the family was requested above.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        // SAFETY: query on the chosen physical device.
        let memory = unsafe { instance.get_physical_device_memory_properties(physical) };
        let owner = Arc::new(DeviceOwner {
            device,
            instance: instance_owner.clone(),
        });
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: device is live; the pool is destroyed in Drop.
        let command_pool = unsafe { owner.device.create_command_pool(&pool_info, None) }
            .map_err(vk_err("vkCreateCommandPool"))?;
        // A CPU device's compute threads sleep between dispatches: keep its cores running
        // while a submission is in flight.
        let cpu_device = info.device_type == format!("{:?}", vk::PhysicalDeviceType::CPU);
        let core_keeper = cpu_device.then(core_keeper).flatten();
        Ok(GpuContext {
            owner,
            queue,
            memory,
            command_pool,
            info,
            log,
            core_keeper,
            cpu_device,
        })
    }

    /// True on a CPU device (lavapipe): one whose threads each run a fixed share of a
    /// dispatch's workgroups, so that a kernel balances its work between them itself.
    pub fn is_cpu_device(&self) -> bool {
        self.cpu_device
    }

    /// Warnings and errors the validation layer reported so far (empty when it is off).
    pub fn validation_messages(&self) -> Vec<String> {
        self.log.messages()
    }

    /// True when the validation layer is active on this context.
    pub fn validation_enabled(&self) -> bool {
        self.owner.instance.debug.is_some()
    }
}
