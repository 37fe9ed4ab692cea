//! A Vulkan device opened through `ash` to compile compute pipelines with
//! `VK_KHR_pipeline_executable_properties`, and read what the driver's
//! compiler made of them.

use std::ffi::{CStr, OsString};
use std::sync::Mutex;
use std::time::Instant;

use ash::vk;
use serde::Serialize;

use super::reflect;
use super::subjects::Front;
use crate::error::{Error, Result};
use crate::report::ShaderStatistics;

/// The driver to compile with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// Mesa's RADV on a null device for an AMD family (`navi21` = RDNA2,
    /// `gfx1100` = RDNA3, or any other name `RADV_FORCE_FAMILY` takes):
    /// AMD's ACO compiles, nothing runs.
    Radv(String),
    /// The first adapter that reports pipeline statistics, discrete first.
    Adapter,
}

impl Target {
    /// `navi21`, `gfx1100`, or `adapter`.
    pub fn name(&self) -> &str {
        match self {
            Target::Radv(family) => family,
            Target::Adapter => "adapter",
        }
    }
}

/// One statistic as the driver names and describes it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Statistic {
    pub name: String,
    pub description: String,
    pub value: Value,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    Bool(bool),
    Int(i64),
    Uint(u64),
    Float(f64),
}

impl Value {
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Bool(b) => f64::from(u8::from(b)),
            Value::Int(i) => i as f64,
            Value::Uint(u) => u as f64,
            Value::Float(f) => f,
        }
    }
}

/// What the compiler made of one pipeline: its one compute executable's
/// statistics, and the time `vkCreateComputePipelines` took.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Compiled {
    pub subgroup_size: u32,
    pub statistics: Vec<Statistic>,
    pub compile_ms: f64,
}

impl Compiled {
    /// The statistic named `name`, as a number.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.statistics
            .iter()
            .find(|s| s.name == name)
            .map(|s| s.value.as_f64())
    }

    /// The statistics that set the shader's cost, by RADV's names (0 where
    /// the driver gives none), for `target` through `front`.
    pub fn summary(&self, target: &str, front: Front) -> ShaderStatistics {
        let get = |name| self.get(name).unwrap_or(0.0) as u64;
        ShaderStatistics {
            target: target.to_string(),
            front: front.name().to_string(),
            vgprs: get("VGPRs"),
            sgprs: get("SGPRs"),
            spilled_vgprs: get("Spilled VGPRs"),
            spilled_sgprs: get("Spilled SGPRs"),
            waves: get("Subgroups per SIMD"),
            instructions: get("Instructions"),
            inverse_throughput: get("Inverse Throughput"),
        }
    }
}

/// An opened device that compiles.
pub struct Driver {
    // Kept alive for the instance's function pointers.
    _entry: ash::Entry,
    instance: ash::Instance,
    device: ash::Device,
    executables: ash::khr::pipeline_executable_properties::Device,
    name: String,
    robust_buffer_access2: bool,
}

/// The AMD families of Mesa 22.3 (Debian 12's), as `RADV_FORCE_FAMILY`
/// takes them: RADV aborts the process on any other name, so shgen checks
/// first.
pub const RADV_FAMILIES: [&str; 39] = [
    "tahiti",
    "pitcairn",
    "verde",
    "oland",
    "hainan",
    "bonaire",
    "kaveri",
    "kabini",
    "hawaii",
    "tonga",
    "iceland",
    "carrizo",
    "fiji",
    "stoney",
    "polaris10",
    "polaris11",
    "polaris12",
    "vegam",
    "vega10",
    "vega12",
    "vega20",
    "raven",
    "raven2",
    "renoir",
    "arcturus",
    "aldebaran",
    "navi10",
    "navi12",
    "navi14",
    "navi21",
    "navi22",
    "navi23",
    "vangogh",
    "navi24",
    "rembrandt",
    "gfx1036",
    "gfx1100",
    "gfx1101",
    "gfx1102",
];

/// `family` if it is one of [`RADV_FAMILIES`] (in any case), or the error
/// that lists them: the command line refuses any other name as it parses.
pub fn known_family(family: &str) -> std::result::Result<(), String> {
    if RADV_FAMILIES.contains(&family.to_lowercase().as_str()) {
        Ok(())
    } else {
        Err(format!(
            "unknown AMD family '{}': expected one of {}",
            family.escape_debug(),
            RADV_FAMILIES.join(", ")
        ))
    }
}

/// The environment is process-wide: one driver opens at a time.
static OPENING: Mutex<()> = Mutex::new(());

/// The radeon ICD manifest that Debian's mesa-vulkan-drivers installs.
const RADEON_ICD_DIRECTORY: &str = "/usr/share/vulkan/icd.d";

fn radeon_icd() -> Result<OsString> {
    let found = std::fs::read_dir(RADEON_ICD_DIRECTORY)
        .ok()
        .and_then(|entries| {
            entries.filter_map(|e| e.ok()).map(|e| e.path()).find(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("radeon_icd") && n.ends_with(".json"))
            })
        });
    found.map(OsString::from).ok_or_else(|| {
        Error::no_adapter(format!(
            "no RADV driver: {RADEON_ICD_DIRECTORY}/radeon_icd.*.json is missing (install mesa-vulkan-drivers)"
        ))
    })
}

/// Sets variables for the Vulkan loader and Mesa while the driver opens,
/// and puts the old values back when dropped, so that no other Vulkan user
/// of the process (wgpu) later sees the null device.
struct Environment {
    saved: Vec<(&'static str, Option<OsString>)>,
}

impl Environment {
    fn set(variables: Vec<(&'static str, OsString)>) -> Environment {
        let saved = variables
            .into_iter()
            .map(|(name, value)| {
                let old = std::env::var_os(name);
                // SAFETY: `OPENING` is held, and shgen reads no variable
                // from another thread while a driver opens.
                unsafe { std::env::set_var(name, value) };
                (name, old)
            })
            .collect();
        Environment { saved }
    }
}

impl Drop for Environment {
    fn drop(&mut self) {
        for (name, old) in self.saved.drain(..) {
            // SAFETY: as in `Environment::set`.
            unsafe {
                match old {
                    Some(value) => std::env::set_var(name, value),
                    None => std::env::remove_var(name),
                }
            }
        }
    }
}

fn device_error(what: &str, e: vk::Result) -> Error {
    Error::device(format!("{what}: {e}"))
}

impl Driver {
    /// Opens `target`. For RADV the loader sees the radeon ICD alone, the
    /// family forced, and no shader cache (compile times are real ones).
    pub fn open(target: &Target) -> Result<Driver> {
        if let Target::Radv(family) = target {
            known_family(family).map_err(Error::usage)?;
        }
        let _opening = OPENING.lock().unwrap_or_else(|e| e.into_inner());
        let mut variables = vec![
            ("MESA_SHADER_CACHE_DISABLE", OsString::from("true")),
            // The loader warns on stderr without one.
            (
                "XDG_RUNTIME_DIR",
                std::env::var_os("XDG_RUNTIME_DIR").unwrap_or_else(|| std::env::temp_dir().into()),
            ),
        ];
        if let Target::Radv(family) = target {
            variables.push(("VK_ICD_FILENAMES", radeon_icd()?));
            variables.push(("RADV_FORCE_FAMILY", OsString::from(family)));
        }
        let _environment = Environment::set(variables);
        // SAFETY: loading the system's Vulkan loader, as wgpu does.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| {
            Error::no_adapter(format!("no Vulkan loader: {e} (install libvulkan1)"))
        })?;
        let application = vk::ApplicationInfo::default()
            .application_name(c"shgen")
            .api_version(vk::API_VERSION_1_1);
        let create = vk::InstanceCreateInfo::default().application_info(&application);
        // SAFETY: a valid create info; the instance is destroyed on drop.
        let instance = unsafe { entry.create_instance(&create, None) }
            .map_err(|e| Error::no_adapter(format!("cannot create a Vulkan instance: {e}")))?;
        match Self::open_device(&instance, target) {
            Ok((device, name, robust_buffer_access2)) => {
                let executables =
                    ash::khr::pipeline_executable_properties::Device::new(&instance, &device);
                Ok(Driver {
                    _entry: entry,
                    instance,
                    device,
                    executables,
                    name,
                    robust_buffer_access2,
                })
            }
            Err(e) => {
                // SAFETY: nothing was created from the instance.
                unsafe { instance.destroy_instance(None) };
                Err(e)
            }
        }
    }

    /// The device, its name, and whether it bounds buffer accesses itself
    /// (`robustBufferAccess2`, enabled where it is offered, as wgpu does).
    fn open_device(
        instance: &ash::Instance,
        target: &Target,
    ) -> Result<(ash::Device, String, bool)> {
        // SAFETY: a live instance.
        let physical = unsafe { instance.enumerate_physical_devices() }
            .map_err(|e| device_error("cannot list Vulkan devices", e))?;
        // Each device with its name, type and the extensions it offers.
        type Described = (
            vk::PhysicalDevice,
            String,
            vk::PhysicalDeviceType,
            Vec<vk::ExtensionProperties>,
        );
        let offers = |extensions: &[vk::ExtensionProperties], wanted: &CStr| {
            extensions
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(wanted))
        };
        let described: Vec<Described> = physical
            .into_iter()
            .map(|p| {
                // SAFETY: `p` comes from this instance.
                let properties = unsafe { instance.get_physical_device_properties(p) };
                let name = properties
                    .device_name_as_c_str()
                    .unwrap_or(c"?")
                    .to_string_lossy()
                    .into_owned();
                let extensions = unsafe { instance.enumerate_device_extension_properties(p) }
                    .unwrap_or_default();
                (p, name, properties.device_type, extensions)
            })
            .collect();
        let rank = |kind: vk::PhysicalDeviceType| match kind {
            vk::PhysicalDeviceType::DISCRETE_GPU => 0,
            vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
            vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
            vk::PhysicalDeviceType::CPU => 3,
            _ => 4,
        };
        let chosen = described
            .iter()
            .filter(|(_, name, _, extensions)| {
                offers(extensions, ash::khr::pipeline_executable_properties::NAME)
                    && match target {
                        Target::Radv(_) => name.contains("RADV"),
                        Target::Adapter => true,
                    }
            })
            .min_by_key(|(_, _, kind, _)| rank(*kind));
        let Some((physical, name, _, extensions)) = chosen else {
            let names: Vec<&str> = described.iter().map(|(_, n, _, _)| n.as_str()).collect();
            return Err(Error::no_adapter(format!(
                "no Vulkan device of {} reports pipeline statistics (VK_KHR_pipeline_executable_properties); found: {}",
                target.name(),
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            )));
        };
        // SAFETY: `physical` comes from this instance.
        let families = unsafe { instance.get_physical_device_queue_family_properties(*physical) };
        let family = families
            .iter()
            .position(|f| f.queue_flags.contains(vk::QueueFlags::COMPUTE))
            .ok_or_else(|| Error::no_adapter(format!("{name} has no compute queue")))?;
        let priorities = [1.0f32];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family as u32)
            .queue_priorities(&priorities)];
        let has_robustness2 = offers(extensions, ash::ext::robustness2::NAME);
        let mut robustness2 = vk::PhysicalDeviceRobustness2FeaturesEXT::default();
        let mut features = vk::PhysicalDeviceFeatures2::default();
        if has_robustness2 {
            features = features.push_next(&mut robustness2);
        }
        // SAFETY: `physical` comes from this instance, an API 1.1 one.
        unsafe { instance.get_physical_device_features2(*physical, &mut features) };
        let robust_buffer_access = features.features.robust_buffer_access;
        let robust_buffer_access2 =
            has_robustness2 && robustness2.robust_buffer_access2 == vk::TRUE;
        let mut extensions = vec![ash::khr::pipeline_executable_properties::NAME.as_ptr()];
        if robust_buffer_access2 {
            extensions.push(ash::ext::robustness2::NAME.as_ptr());
        }
        let core = vk::PhysicalDeviceFeatures::default()
            .robust_buffer_access(robust_buffer_access == vk::TRUE);
        let mut statistics = vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR::default()
            .pipeline_executable_info(true);
        let mut robust = vk::PhysicalDeviceRobustness2FeaturesEXT::default()
            .robust_buffer_access2(robust_buffer_access2);
        let mut create = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_extension_names(&extensions)
            .enabled_features(&core)
            .push_next(&mut statistics);
        if robust_buffer_access2 {
            create = create.push_next(&mut robust);
        }
        // SAFETY: a valid create info for a device of this instance.
        let device = unsafe { instance.create_device(*physical, &create, None) }
            .map_err(|e| device_error(&format!("cannot open {name}"), e))?;
        Ok((device, name.clone(), robust_buffer_access2))
    }

    /// The device's name, e.g. `Null hardware (RADV NAVI21)`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether the device bounds buffer accesses itself, so that naga's
    /// SPIR-V is what wgpu would write for it.
    pub fn robust_buffer_access2(&self) -> bool {
        self.robust_buffer_access2
    }

    /// Compiles the compute entry point `entry_point` of SPIR-V `words`
    /// (its descriptor bindings read from the words) and returns the
    /// statistics of its executable.
    pub fn compile(&self, words: &[u32], entry_point: &str) -> Result<Compiled> {
        let bindings = reflect::bindings(words)?;
        let entry = std::ffi::CString::new(entry_point)
            .map_err(|_| Error::usage("an entry point name holds a NUL"))?;
        let mut objects = Objects::new(&self.device);
        let module_info = vk::ShaderModuleCreateInfo::default().code(words);
        // SAFETY: each object is created on this device and destroyed by
        // `objects` after the pipeline that uses it.
        unsafe {
            let module = self
                .device
                .create_shader_module(&module_info, None)
                .map_err(|e| device_error("cannot create the shader module", e))?;
            objects.modules.push(module);
            let sets = bindings.iter().map(|b| b.set + 1).max().unwrap_or(0);
            for set in 0..sets {
                let entries: Vec<vk::DescriptorSetLayoutBinding> = bindings
                    .iter()
                    .filter(|b| b.set == set)
                    .map(|b| {
                        vk::DescriptorSetLayoutBinding::default()
                            .binding(b.binding)
                            .descriptor_type(b.kind)
                            .descriptor_count(1)
                            .stage_flags(vk::ShaderStageFlags::COMPUTE)
                    })
                    .collect();
                let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&entries);
                let layout = self
                    .device
                    .create_descriptor_set_layout(&info, None)
                    .map_err(|e| device_error("cannot create a descriptor set layout", e))?;
                objects.set_layouts.push(layout);
            }
            let layout_info =
                vk::PipelineLayoutCreateInfo::default().set_layouts(&objects.set_layouts);
            let layout = self
                .device
                .create_pipeline_layout(&layout_info, None)
                .map_err(|e| device_error("cannot create the pipeline layout", e))?;
            objects.layouts.push(layout);
            let stage = vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::COMPUTE)
                .module(module)
                .name(&entry);
            let create = [vk::ComputePipelineCreateInfo::default()
                .stage(stage)
                .layout(layout)
                .flags(vk::PipelineCreateFlags::CAPTURE_STATISTICS_KHR)];
            let start = Instant::now();
            let pipeline = self
                .device
                .create_compute_pipelines(vk::PipelineCache::null(), &create, None)
                .map_err(|(_, e)| device_error("the driver did not compile the pipeline", e))?[0];
            let compile_ms = start.elapsed().as_secs_f64() * 1e3;
            objects.pipelines.push(pipeline);
            let executables = self
                .executables
                .get_pipeline_executable_properties(
                    &vk::PipelineInfoKHR::default().pipeline(pipeline),
                )
                .map_err(|e| device_error("cannot list the pipeline's executables", e))?;
            let (index, executable) = executables
                .iter()
                .enumerate()
                .find(|(_, e)| e.stages.contains(vk::ShaderStageFlags::COMPUTE))
                .ok_or_else(|| Error::device("the pipeline has no compute executable"))?;
            let info = vk::PipelineExecutableInfoKHR::default()
                .pipeline(pipeline)
                .executable_index(index as u32);
            let statistics = self
                .executables
                .get_pipeline_executable_statistics(&info)
                .map_err(|e| device_error("cannot read the pipeline's statistics", e))?
                .iter()
                .map(statistic)
                .collect();
            Ok(Compiled {
                subgroup_size: executable.subgroup_size,
                statistics,
                compile_ms,
            })
        }
    }
}

fn text(name: std::result::Result<&CStr, std::ffi::FromBytesUntilNulError>) -> String {
    name.map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn statistic(s: &vk::PipelineExecutableStatisticKHR) -> Statistic {
    // SAFETY: `format` says which member of the union the driver wrote.
    let value = unsafe {
        match s.format {
            vk::PipelineExecutableStatisticFormatKHR::BOOL32 => Value::Bool(s.value.b32 != 0),
            vk::PipelineExecutableStatisticFormatKHR::INT64 => Value::Int(s.value.i64),
            vk::PipelineExecutableStatisticFormatKHR::FLOAT64 => Value::Float(s.value.f64),
            _ => Value::Uint(s.value.u64),
        }
    };
    Statistic {
        name: text(s.name_as_c_str()),
        description: text(s.description_as_c_str()),
        value,
    }
}

/// The objects of one compilation, destroyed together.
struct Objects<'a> {
    device: &'a ash::Device,
    modules: Vec<vk::ShaderModule>,
    set_layouts: Vec<vk::DescriptorSetLayout>,
    layouts: Vec<vk::PipelineLayout>,
    pipelines: Vec<vk::Pipeline>,
}

impl<'a> Objects<'a> {
    fn new(device: &'a ash::Device) -> Objects<'a> {
        Objects {
            device,
            modules: Vec::new(),
            set_layouts: Vec::new(),
            layouts: Vec::new(),
            pipelines: Vec::new(),
        }
    }
}

impl Drop for Objects<'_> {
    fn drop(&mut self) {
        // SAFETY: every object was created on `device`, and nothing uses it now.
        unsafe {
            for &p in &self.pipelines {
                self.device.destroy_pipeline(p, None);
            }
            for &l in &self.layouts {
                self.device.destroy_pipeline_layout(l, None);
            }
            for &l in &self.set_layouts {
                self.device.destroy_descriptor_set_layout(l, None);
            }
            for &m in &self.modules {
                self.device.destroy_shader_module(m, None);
            }
        }
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        // SAFETY: nothing created from the device outlives `compile`.
        unsafe {
            self.device.destroy_device(None);
            self.instance.destroy_instance(None);
        }
    }
}
