//! The projection kernel dispatched through [`Gpu`].

use crate::bands::Bands;
use crate::error::Result;
use crate::gpu::{Buffer, Gpu, Job, Shader, TimingSource};

use super::kernel::{KernelInputs, coefficients_from_sums, entry_point, kernel_wgsl};
use super::map::EnvironmentMap;

/// What the GPU's projection gave.
#[derive(Clone, Debug)]
pub struct GpuProjection {
    /// Unwindowed L_lm as [r, g, b], ACN order.
    pub coefficients: Vec<[f64; 3]>,
    /// Each dispatch's time, in milliseconds.
    pub times_ms: Vec<f64>,
    /// How the times were taken.
    pub timing_source: TimingSource,
}

/// Projects `map` to `bands` bands on `gpu`, dispatching `repeats` times.
pub fn project_on_gpu(
    gpu: &Gpu,
    map: &EnvironmentMap,
    bands: Bands,
    repeats: u32,
) -> Result<GpuProjection> {
    let prefix = crate::emit::DEFAULT_PREFIX;
    let wgsl = kernel_wgsl(bands, prefix, &[])?;
    let inputs = KernelInputs::of(map, bands)?;
    let entry = entry_point(prefix);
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
        workgroups: [inputs.workgroups, 1, 1],
        repeats,
    })?;
    Ok(GpuProjection {
        coefficients: coefficients_from_sums(&output.read_back[0], bands),
        times_ms: output.times_ms,
        timing_source: output.timing_source,
    })
}
