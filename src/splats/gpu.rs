//! The splats' SH turned on the GPU: the emitted `rotate_splat` in a bulk
//! kernel (`templates/splat_rotation.wgsl`), dispatched by chunks that a
//! storage binding holds.

use askama::Template;

use crate::bands::Bands;
use crate::emit::{DEFAULT_PREFIX, WORKGROUP_SIZE};
use crate::error::{Error, Result};
use crate::generate::{ModuleOptions, Pipeline};
use crate::gpu::{Buffer, Gpu, Job, Shader};
use crate::ir::Name;
use crate::methods::registry::module_of;
use crate::methods::{band_block_floats, splat_floats};

use super::SplatFile;

/// The most bytes of splats one dispatch reads: wgpu's default limit on a
/// storage binding.
const CHUNK_BYTES: usize = 128 << 20;

#[derive(Template)]
#[template(path = "splat_rotation.wgsl")]
struct SplatRotation<'a> {
    header: &'a [String],
    functions: &'a str,
    p: &'a str,
    floats: usize,
    block_floats: usize,
    block_vec4s: usize,
    lanes: [&'a str; 4],
    workgroup_size: u32,
}

/// The bulk kernel's WGSL at `bands` (2 to 4: SH degree 1 to 3, as splat
/// files hold it; band 0 does not turn), after the `header` comment lines;
/// its entry point is [`entry_point`].
pub fn kernel_wgsl(bands: Bands, header: &[String]) -> Result<String> {
    if !(2..=4).contains(&bands.get()) {
        return Err(Error::usage(format!(
            "the bulk rotation kernel turns splats of SH degree 1 to 3, --bands 2 to 4, got --bands {bands}"
        )));
    }
    let module = module_of(&[Name::RotateSplat], bands.get());
    let functions = Pipeline::of_module(module, &ModuleOptions::new(bands)).functions()?;
    let block_floats = band_block_floats(bands.get());
    SplatRotation {
        header,
        functions: &functions,
        p: DEFAULT_PREFIX,
        floats: splat_floats(bands.get()),
        block_floats,
        block_vec4s: block_floats.div_ceil(4),
        lanes: ["x", "y", "z", "w"],
        workgroup_size: WORKGROUP_SIZE,
    }
    .render()
    .map_err(|e| Error::internal(format!("splat rotation template: {e}")))
}

/// The bulk kernel's entry point.
pub fn entry_point() -> String {
    format!("{DEFAULT_PREFIX}rotate_splats")
}

/// Every splat's SH of `file` (f_dc at float `first`) turned by `blocks`
/// on `gpu`, in place; the seconds its dispatches took.
pub fn rotate_sh_on_gpu(
    gpu: &Gpu,
    file: &mut SplatFile,
    first: usize,
    blocks: &[f64],
) -> Result<f64> {
    let bands = Bands::new(file.degree() as u32 + 1)?;
    let wgsl = kernel_wgsl(bands, &[])?;
    let floats = splat_floats(bands.get());
    let stride = file.stride();
    let mut uniform_blocks: Vec<u8> = blocks
        .iter()
        .flat_map(|b| (*b as f32).to_le_bytes())
        .collect();
    uniform_blocks.resize(16 * band_block_floats(bands.get()).div_ceil(4), 0);
    let per_chunk = (CHUNK_BYTES / (4 * stride)).min(WORKGROUP_SIZE as usize * 65535);
    let entry = entry_point();
    let mut seconds = 0.0;
    for chunk in file.values.chunks_mut(per_chunk * stride) {
        let count = chunk.len() / stride;
        let layout: Vec<u8> = [count as u32, stride as u32, first as u32, 0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let splats: Vec<u8> = chunk.iter().flat_map(|v| v.to_le_bytes()).collect();
        let output = gpu.run(&Job {
            shader: Shader::Wgsl(&wgsl),
            entry_point: &entry,
            buffers: vec![
                Buffer::Uniform(&layout),
                Buffer::Uniform(&uniform_blocks),
                Buffer::Storage(&splats),
                Buffer::ReadWrite {
                    size: (4 * floats * count) as u64,
                },
            ],
            workgroups: [(count as u32).div_ceil(WORKGROUP_SIZE), 1, 1],
            repeats: 1,
        })?;
        seconds += output.times_ms.iter().sum::<f64>() / 1e3;
        for (splat, turned) in chunk
            .chunks_exact_mut(stride)
            .zip(output.read_back[0].chunks_exact(4 * floats))
        {
            for (value, bytes) in splat[first..first + floats]
                .iter_mut()
                .zip(turned.chunks_exact(4))
            {
                *value = f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
            }
        }
    }
    Ok(seconds)
}
