//! Minimal wgpu compute layer used by `validate` and `bench`.
//!
//! A [`Gpu`] owns one device; [`Gpu::run`] compiles a WGSL compute shader, binds
//! plain byte buffers, dispatches it a number of times, reads results back and
//! reports per-dispatch times. Only Vulkan, Metal and DX12 adapters are ever
//! considered (never GL), so on a machine without a GPU Mesa's lavapipe is used.

mod error;
mod job;

use crate::error::Result;

pub use job::{Buffer, Job, MAX_REPEATS, RunOutput, Shader, SpirV, TimingSource};

/// Backends we accept; GL is excluded so its llvmpipe adapter can never be chosen.
const BACKENDS: wgpu::Backends = wgpu::Backends::VULKAN
    .union(wgpu::Backends::METAL)
    .union(wgpu::Backends::DX12);

/// Which adapter [`Gpu::new`] should open.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AdapterChoice {
    /// The most capable adapter: discrete > integrated > virtual > CPU > other.
    Auto,
    /// The best adapter whose name contains this text, ignoring case.
    Named(String),
}

/// An opened device and queue, reusable for any number of [`Job`]s.
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_name: String,
    has_timestamps: bool,
    /// With [`Gpu::keeping_pipelines`], every compiled WGSL pipeline by its source.
    pipelines: Option<std::sync::Mutex<job::Pipelines>>,
}

impl Gpu {
    /// Opens the adapter selected by `choice`, enabling timestamp queries when the
    /// adapter supports them and requesting the adapter's full limits (large storage buffers).
    pub fn new(choice: &AdapterChoice) -> Result<Gpu> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: BACKENDS,
            // Validation layers only on request (WGPU_VALIDATION / WGPU_DEBUG): they slow every job.
            flags: wgpu::InstanceFlags::empty().with_env(),
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let adapters = pollster::block_on(instance.enumerate_adapters(BACKENDS));
        let adapter = choose_adapter(adapters, choice)?;
        let info = adapter.get_info();
        let timestamp_features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        // SPIR-V jobs go to the driver as they are (Vulkan only).
        let passthrough = adapter.features() & wgpu::Features::PASSTHROUGH_SHADERS;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shgen"),
            required_features: timestamp_features | passthrough,
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| error::device(format!("cannot open {}: {e}", info.name)))?;
        Ok(Gpu {
            device,
            queue,
            adapter_name: describe(&info),
            has_timestamps: !timestamp_features.is_empty(),
            pipelines: None,
        })
    }

    /// Keeps every WGSL pipeline compiled from now on, so that a job whose
    /// shader, entry point and bindings were seen before skips compilation:
    /// for callers that run one shader many times, such as the bench over
    /// its scenes. Kept pipelines are never freed.
    pub fn keeping_pipelines(self) -> Gpu {
        Gpu {
            pipelines: Some(Default::default()),
            ..self
        }
    }

    /// Adapter name with backend, device type and driver, e.g.
    /// `llvmpipe (LLVM 15.0.6, 256 bits) [Vulkan, Cpu], driver llvmpipe: Mesa 22.3.6 (LLVM 15.0.6)`.
    pub fn adapter_name(&self) -> String {
        self.adapter_name.clone()
    }

    /// Whether dispatch times come from GPU timestamp queries rather than wall time.
    pub fn has_timestamps(&self) -> bool {
        self.has_timestamps
    }
}

/// The adapter's name, backend and device type, then its driver's name and
/// version where the backend reports them (Vulkan does), so that a report
/// names the driver that produced its figures.
fn describe(info: &wgpu::AdapterInfo) -> String {
    let adapter = format!("{} [{:?}, {:?}]", info.name, info.backend, info.device_type);
    let driver: Vec<&str> = [info.driver.trim(), info.driver_info.trim()]
        .into_iter()
        .filter(|part| !part.is_empty())
        .collect();
    match driver.as_slice() {
        [] => adapter,
        parts => format!("{adapter}, driver {}", parts.join(": ")),
    }
}

/// Lower is better.
fn preference_rank(device_type: wgpu::DeviceType) -> u8 {
    match device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

fn choose_adapter(adapters: Vec<wgpu::Adapter>, choice: &AdapterChoice) -> Result<wgpu::Adapter> {
    let wanted = match choice {
        AdapterChoice::Auto => None,
        AdapterChoice::Named(name) => Some(name.as_str()),
    };
    let is_wanted = |adapter: &wgpu::Adapter| {
        wanted.is_none_or(|name| {
            let adapter_name = adapter.get_info().name.to_lowercase();
            adapter_name.contains(&name.to_lowercase())
        })
    };
    let available: Vec<String> = adapters.iter().map(|a| describe(&a.get_info())).collect();
    match adapters
        .into_iter()
        .filter(is_wanted)
        .min_by_key(|a| preference_rank(a.get_info().device_type))
    {
        Some(adapter) => Ok(adapter),
        None if available.is_empty() => Err(error::no_adapter(
            "no Vulkan/Metal/DX12 adapter found: install mesa-vulkan-drivers (lavapipe) or a GPU driver"
                .to_string(),
        )),
        None => Err(error::no_adapter(format!(
            "no adapter name contains \"{}\"; available: {}",
            wanted.unwrap_or_default(),
            available.join(", ")
        ))),
    }
}
