//! The projection kernel dispatched through [`Gpu`].

use crate::bands::Bands;
use crate::error::Result;
use crate::gpu::{Buffer, Gpu, Job, Shader, TimingSource};

use super::kernel::{KernelInputs, coefficients_from_sums, entry_point, kernel_wgsl};
use super::map::EnvironmentMap;

/// The most texel bytes one dispatch reads: WebGPU's least limit on a
/// storage binding, 128 MiB.
const BATCH_BYTES: usize = 128 << 20;

/// What the GPU's projection gave.
#[derive(Clone, Debug)]
pub struct GpuProjection {
    /// Each map's unwindowed L_lm as [r, g, b], ACN order.
    pub coefficients: Vec<Vec<[f64; 3]>>,
    /// Dispatches per projection of every map: one per batch of maps.
    pub dispatches: usize,
    /// Each repeat's time over every batch, in milliseconds.
    pub times_ms: Vec<f64>,
    /// How the times were taken.
    pub timing_source: TimingSource,
}

/// Projects `maps` (all of one size and layout) to `bands` bands on `gpu`,
/// one dispatch per batch of maps that fits a storage binding, each
/// dispatched `repeats` times.
pub fn project_on_gpu(
    gpu: &Gpu,
    maps: &[&EnvironmentMap],
    bands: Bands,
    repeats: u32,
) -> Result<GpuProjection> {
    let prefix = crate::emit::DEFAULT_PREFIX;
    let wgsl = kernel_wgsl(bands, prefix, &[])?;
    let entry = entry_point(prefix);
    let map_bytes = 16 * maps[0].width() * maps[0].height();
    let per_batch = (BATCH_BYTES / map_bytes).max(1);
    let mut projection = GpuProjection {
        coefficients: Vec::with_capacity(maps.len()),
        dispatches: 0,
        times_ms: vec![0.0; repeats as usize],
        timing_source: TimingSource::Timestamps,
    };
    for batch in maps.chunks(per_batch) {
        let inputs = KernelInputs::of(batch, bands)?;
        let output = gpu.run(&Job {
            shader: Shader::Wgsl(&wgsl),
            entry_point: &entry,
            buffers: vec![
                Buffer::Uniform(&inputs.uniform),
                Buffer::Storage(&inputs.texels),
                Buffer::Storage(&inputs.solid_angles),
                Buffer::ReadWrite {
                    size: inputs.sums_size,
                },
            ],
            workgroups: inputs.workgroups,
            repeats,
        })?;
        projection.coefficients.extend(coefficients_from_sums(
            &output.read_back[0],
            bands,
            batch.len(),
        ));
        projection.dispatches += 1;
        for (total, time) in projection.times_ms.iter_mut().zip(&output.times_ms) {
            *total += time;
        }
        projection.timing_source = output.timing_source;
    }
    Ok(projection)
}
