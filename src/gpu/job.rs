use std::collections::HashMap;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use wgpu::util::DeviceExt;

use super::Gpu;
use super::error::{self, naga_diagnostic, one_line};
use crate::error::Result;

/// Most dispatches one job may time: two timestamps each must fit one query set.
pub const MAX_REPEATS: u32 = wgpu::QUERY_SET_MAX_QUERIES / 2;

/// One binding at `@group(0) @binding(i)`, where `i` is its index in [`Job::buffers`].
#[derive(Debug, Clone, Copy)]
pub enum Buffer<'a> {
    /// Read-only input, declared `var<storage, read>`.
    Storage(&'a [u8]),
    /// Zero-initialised output of `size` bytes, declared `var<storage, read_write>`;
    /// its contents after the last dispatch come back in [`RunOutput::read_back`].
    ReadWrite { size: u64 },
    /// Input declared `var<uniform>`.
    Uniform(&'a [u8]),
}

/// The code of a [`Job`].
#[derive(Debug, Clone, Copy)]
pub enum Shader<'a> {
    Wgsl(&'a str),
    /// SPIR-V, handed to the driver untranslated (a Vulkan device with
    /// `PASSTHROUGH_SHADERS`).
    SpirV(SpirV<'a>),
}

/// SPIR-V words that wgpu cannot check.
#[derive(Debug, Clone, Copy)]
pub struct SpirV<'a>(&'a [u32]);

impl<'a> SpirV<'a> {
    /// # Safety
    /// `words` must be valid SPIR-V for Vulkan 1.1 (as `spirv-val` checks),
    /// and its bindings those of the job that runs it.
    pub unsafe fn new(words: &'a [u32]) -> SpirV<'a> {
        SpirV(words)
    }
}

/// A compute dispatch to run [`Job::repeats`] times.
#[derive(Debug, Clone)]
pub struct Job<'a> {
    pub shader: Shader<'a>,
    pub entry_point: &'a str,
    pub buffers: Vec<Buffer<'a>>,
    /// Workgroup counts per dimension (at most the device limit, usually 65535).
    pub workgroups: [u32; 3],
    /// Number of dispatches, 1 to [`MAX_REPEATS`]; each is timed separately.
    pub repeats: u32,
}

/// What a [`Job`] produced.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Contents of each [`Buffer::ReadWrite`], in binding order.
    pub read_back: Vec<Vec<u8>>,
    /// Duration of each dispatch in milliseconds, `repeats` entries.
    pub times_ms: Vec<f64>,
    pub timing_source: TimingSource,
}

/// How [`RunOutput::times_ms`] was measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimingSource {
    /// GPU timestamp queries around each compute pass.
    Timestamps,
    /// Host time around submitting each dispatch and waiting for it.
    WallClock,
}

/// A `ReadWrite` buffer and the mappable copy it is read back through.
struct Output {
    buffer: wgpu::Buffer,
    staging: wgpu::Buffer,
    size: u64,
}

struct Bindings {
    group: wgpu::BindGroup,
    outputs: Vec<Output>,
}

/// A pipeline and the layout of its bindings.
#[derive(Clone)]
pub(super) struct Compiled {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

/// Kept pipelines: by WGSL source, then by entry point and binding layout.
pub(super) type Pipelines =
    HashMap<String, Vec<(String, Vec<wgpu::BindGroupLayoutEntry>, Compiled)>>;

struct TimestampQueries {
    set: wgpu::QuerySet,
    count: u32,
    resolved: wgpu::Buffer,
    staging: wgpu::Buffer,
}

impl Gpu {
    /// Compiles `job.shader`, dispatches `job.entry_point` `job.repeats` times and reads
    /// back every [`Buffer::ReadWrite`] as left by the last dispatch.
    pub fn run(&self, job: &Job) -> Result<RunOutput> {
        check_shape(job)?;
        let compiled = self.compiled(job)?;
        let (bindings, queries) = self
            .capture(|| {
                let queries = self
                    .has_timestamps
                    .then(|| self.create_queries(job.repeats));
                (
                    self.create_bindings(&job.buffers, &compiled.layout),
                    queries,
                )
            })
            .map_err(|e| error::device(one_line(&e)))?;
        let wall_times_ms = self
            .capture(|| {
                let times_ms =
                    self.dispatch(job, &compiled.pipeline, &bindings, queries.as_ref())?;
                self.copy_results(&bindings.outputs, queries.as_ref())?;
                Ok(times_ms)
            })
            .map_err(|e| error::device(one_line(&e)))??;

        let read_back = bindings
            .outputs
            .iter()
            .map(|output| read_mapped(&output.staging, output.size))
            .collect::<Result<Vec<_>, _>>()?;
        let (times_ms, timing_source) = match &queries {
            Some(queries) => {
                let ticks = read_mapped(&queries.staging, queries.staging.size())?;
                (self.ticks_to_ms(&ticks), TimingSource::Timestamps)
            }
            None => (wall_times_ms, TimingSource::WallClock),
        };
        Ok(RunOutput {
            read_back,
            times_ms,
            timing_source,
        })
    }

    /// Runs `work` inside error scopes and returns the first error it raised, if any.
    fn capture<T>(&self, work: impl FnOnce() -> T) -> Result<T, wgpu::Error> {
        let scopes = [
            wgpu::ErrorFilter::Validation,
            wgpu::ErrorFilter::OutOfMemory,
            wgpu::ErrorFilter::Internal,
        ]
        .map(|filter| self.device.push_error_scope(filter));
        let value = work();
        // Pop every scope, innermost first, before reporting.
        let errors: Vec<wgpu::Error> = scopes
            .into_iter()
            .rev()
            .filter_map(|scope| pollster::block_on(scope.pop()))
            .collect();
        match errors.into_iter().next() {
            Some(error) => Err(error),
            None => Ok(value),
        }
    }

    /// The pipeline of `job` and its binding layout: kept from an earlier
    /// job when the [`Gpu`] keeps pipelines, else compiled.
    fn compiled(&self, job: &Job) -> Result<Compiled> {
        let entries = layout_entries(&job.buffers);
        let (Some(pipelines), Shader::Wgsl(wgsl)) = (&self.pipelines, job.shader) else {
            return self.compile(job, &entries);
        };
        let mut pipelines = pipelines
            .lock()
            .expect("no job panics holding the pipelines");
        let same =
            |(entry, layout, _): &&(String, _, _)| entry == job.entry_point && *layout == entries;
        if let Some((_, _, compiled)) = pipelines.get(wgsl).and_then(|kept| kept.iter().find(same))
        {
            return Ok(compiled.clone());
        }
        let compiled = self.compile(job, &entries)?;
        pipelines.entry(wgsl.to_string()).or_default().push((
            job.entry_point.to_string(),
            entries,
            compiled.clone(),
        ));
        Ok(compiled)
    }

    /// Compiles `job`'s shader into a pipeline over the bindings `entries`.
    fn compile(&self, job: &Job, entries: &[wgpu::BindGroupLayoutEntry]) -> Result<Compiled> {
        self.capture(|| {
            let layout = self
                .device
                .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("job bindings"),
                    entries,
                });
            let pipeline = self.create_pipeline(job, &layout);
            Compiled { layout, pipeline }
        })
        .map_err(|e| {
            let diagnostic = match job.shader {
                Shader::Wgsl(wgsl) => naga_diagnostic(wgsl),
                Shader::SpirV(_) => None,
            };
            error::shader(diagnostic.unwrap_or_else(|| one_line(&e)))
        })
    }

    fn create_bindings(&self, buffers: &[Buffer], layout: &wgpu::BindGroupLayout) -> Bindings {
        let mut bound = Vec::with_capacity(buffers.len());
        let mut outputs = Vec::new();
        for spec in buffers {
            let buffer = match *spec {
                Buffer::Storage(bytes) => self.init_buffer(bytes, wgpu::BufferUsages::STORAGE),
                Buffer::Uniform(bytes) => self.init_buffer(bytes, wgpu::BufferUsages::UNIFORM),
                Buffer::ReadWrite { size } => {
                    let padded = size.next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
                    let buffer = self.empty_buffer(
                        padded,
                        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                    );
                    let staging = self.empty_buffer(
                        padded,
                        wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    );
                    outputs.push(Output {
                        buffer: buffer.clone(),
                        staging,
                        size,
                    });
                    buffer
                }
            };
            bound.push(buffer);
        }
        let entries: Vec<wgpu::BindGroupEntry> = bound
            .iter()
            .enumerate()
            .map(|(index, buffer)| wgpu::BindGroupEntry {
                binding: index as u32,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        let group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("job bindings"),
            layout,
            entries: &entries,
        });
        Bindings { group, outputs }
    }

    fn init_buffer(&self, contents: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents,
                usage,
            })
    }

    fn empty_buffer(&self, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size,
            usage,
            mapped_at_creation: false,
        })
    }

    fn create_pipeline(&self, job: &Job, layout: &wgpu::BindGroupLayout) -> wgpu::ComputePipeline {
        let module = match job.shader {
            Shader::Wgsl(wgsl) => self
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(job.entry_point),
                    source: wgpu::ShaderSource::Wgsl(wgsl.into()),
                }),
            // SAFETY: `SpirV::new`'s contract.
            Shader::SpirV(SpirV(words)) => unsafe {
                self.device.create_shader_module_passthrough(
                    wgpu::ShaderModuleDescriptorPassthrough {
                        label: Some(job.entry_point),
                        entry_points: vec![wgpu::PassthroughShaderEntryPoint {
                            name: job.entry_point.into(),
                            workgroup_size: (1, 1, 1),
                        }]
                        .into(),
                        spirv: Some(words.into()),
                        ..Default::default()
                    },
                )
            },
        };
        let pipeline_layout = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: &[Some(layout)],
                immediate_size: 0,
            });
        self.device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(job.entry_point),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(job.entry_point),
                compilation_options: Default::default(),
                cache: None,
            })
    }

    fn create_queries(&self, repeats: u32) -> TimestampQueries {
        let count = 2 * repeats;
        let bytes = u64::from(count) * size_of::<u64>() as u64;
        TimestampQueries {
            set: self.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("dispatch timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count,
            }),
            count,
            resolved: self.empty_buffer(
                bytes,
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            staging: self.empty_buffer(
                bytes,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
        }
    }

    /// Submits every dispatch. With timestamp queries they go in one submission and no host
    /// times are returned; otherwise each is submitted and awaited alone, and timed.
    fn dispatch(
        &self,
        job: &Job,
        pipeline: &wgpu::ComputePipeline,
        bindings: &Bindings,
        queries: Option<&TimestampQueries>,
    ) -> Result<Vec<f64>> {
        let encode = |repeat: u32| {
            let mut encoder = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: None,
                    timestamp_writes: queries.map(|q| wgpu::ComputePassTimestampWrites {
                        query_set: &q.set,
                        beginning_of_pass_write_index: Some(2 * repeat),
                        end_of_pass_write_index: Some(2 * repeat + 1),
                    }),
                });
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &bindings.group, &[]);
                let [x, y, z] = job.workgroups;
                pass.dispatch_workgroups(x, y, z);
            }
            encoder.finish()
        };
        if queries.is_some() {
            self.queue.submit((0..job.repeats).map(encode));
            self.wait()?;
            return Ok(Vec::new());
        }
        let mut times_ms = Vec::with_capacity(job.repeats as usize);
        for repeat in 0..job.repeats {
            let commands = encode(repeat);
            let start = Instant::now();
            self.queue.submit([commands]);
            self.wait()?;
            times_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
        Ok(times_ms)
    }

    /// Copies outputs (and resolved timestamps) into their staging buffers and maps them.
    fn copy_results(&self, outputs: &[Output], queries: Option<&TimestampQueries>) -> Result<()> {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let mut staged = Vec::new();
        for output in outputs {
            encoder.copy_buffer_to_buffer(&output.buffer, 0, &output.staging, 0, None);
            staged.push(&output.staging);
        }
        if let Some(queries) = queries {
            encoder.resolve_query_set(&queries.set, 0..queries.count, &queries.resolved, 0);
            encoder.copy_buffer_to_buffer(&queries.resolved, 0, &queries.staging, 0, None);
            staged.push(&queries.staging);
        }
        self.queue.submit([encoder.finish()]);
        let (sender, receiver) = mpsc::channel();
        for staging in &staged {
            let sender = sender.clone();
            staging.map_async(wgpu::MapMode::Read, .., move |result| {
                // After a timeout below the receiver is gone, and the result with it.
                let _ = sender.send(result);
            });
        }
        // Only the callbacks hold senders now: one dropped uncalled closes the channel.
        drop(sender);
        self.wait()?;
        // Another thread's poll on this device may have taken the callbacks
        // and be about to run them, so wait for each one rather than peek.
        let mapped = (0..staged.len())
            .map_while(|_| receiver.recv_timeout(MAP_TIMEOUT).ok())
            .filter(Result::is_ok)
            .count();
        if mapped == staged.len() {
            Ok(())
        } else {
            Err(error::device(format!(
                "mapped only {mapped} of {} read-back buffers",
                staged.len()
            )))
        }
    }

    fn wait(&self) -> Result<()> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(drop)
            .map_err(|e| error::device(format!("waiting for the GPU: {e}")))
    }

    fn ticks_to_ms(&self, ticks: &[u8]) -> Vec<f64> {
        let ns_per_tick = f64::from(self.queue.get_timestamp_period());
        let stamps: Vec<u64> = ticks
            .chunks_exact(size_of::<u64>())
            .map(|bytes| u64::from_le_bytes(bytes.try_into().expect("chunk of 8 bytes")))
            .collect();
        stamps
            .chunks_exact(2)
            .map(|pair| pair[1].saturating_sub(pair[0]) as f64 * ns_per_tick / 1e6)
            .collect()
    }
}

/// How long read-back may lag the end of the work before it counts as lost.
const MAP_TIMEOUT: Duration = Duration::from_secs(60);

fn storage_type(read_only: bool) -> wgpu::BufferBindingType {
    wgpu::BufferBindingType::Storage { read_only }
}

/// Rejects malformed jobs up front, with clearer messages than wgpu would give.
fn check_shape(job: &Job) -> Result<()> {
    if !(1..=MAX_REPEATS).contains(&job.repeats) {
        return Err(error::device(format!(
            "repeats must be 1 to {MAX_REPEATS}, got {}",
            job.repeats
        )));
    }
    for (index, buffer) in job.buffers.iter().enumerate() {
        let empty = match buffer {
            Buffer::Storage(bytes) | Buffer::Uniform(bytes) => bytes.is_empty(),
            Buffer::ReadWrite { size } => *size == 0,
        };
        if empty {
            return Err(error::device(format!("buffer {index} is empty")));
        }
    }
    Ok(())
}

/// First `size` bytes of a mapped staging buffer, which is then unmapped.
fn read_mapped(staging: &wgpu::Buffer, size: u64) -> Result<Vec<u8>> {
    let bytes = {
        let view = staging
            .get_mapped_range(..)
            .map_err(|e| error::device(format!("reading back results: {e}")))?;
        view[..size as usize].to_vec()
    };
    staging.unmap();
    Ok(bytes)
}

/// The layout of `buffers` at `@group(0) @binding(i)`.
fn layout_entries(buffers: &[Buffer]) -> Vec<wgpu::BindGroupLayoutEntry> {
    (0u32..)
        .zip(buffers)
        .map(|(binding, spec)| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: match spec {
                    Buffer::Storage(_) => storage_type(true),
                    Buffer::Uniform(_) => wgpu::BufferBindingType::Uniform,
                    Buffer::ReadWrite { .. } => storage_type(false),
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect()
}
