//! The emitted probe-grid sampler (templates/probe_grid.wgsl):
//! `sh_decode_probe` for one encoding and `sh_probe_grid_sample`, trilinear
//! over a grid in a storage buffer, with the batch kernel that validation
//! dispatches and `shgen isa` compiles.

use askama::Template;

use crate::bands::Bands;
use crate::emit::WORKGROUP_SIZE;
use crate::error::{Error, Result};
use crate::exact::coefficient_count;

use super::encoding::Encoding;
use super::grid::GRID_HEADER_WORDS;

/// One of the eight probes about a position: its index along each axis
/// and its trilinear weight, as WGSL expressions.
struct Corner {
    n: usize,
    x: String,
    y: String,
    z: String,
    weight: String,
}

#[derive(Template)]
#[template(path = "probe_grid.wgsl")]
struct SamplerTemplate<'a> {
    header: &'a [String],
    p: &'a str,
    encoding: &'static str,
    group: u32,
    binding: u32,
    count: usize,
    words: usize,
    header_words: usize,
    decode: Vec<String>,
    coefficients: String,
    word_loads: String,
    corners: Vec<Corner>,
    workgroup_size: u32,
}

/// Where the sampler's grid buffer is bound; its batch kernel's positions
/// and samples take the next two bindings of the group.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GridBinding {
    /// The bind group.
    pub group: u32,
    /// The grid's binding in it.
    pub binding: u32,
}

impl GridBinding {
    /// Reads `GROUP,BINDING`.
    pub fn parse(text: &str) -> std::result::Result<GridBinding, String> {
        let (group, binding) = text
            .split_once(',')
            .and_then(|(g, b)| Some((g.trim().parse().ok()?, b.trim().parse::<u32>().ok()?)))
            .filter(|&(_, b)| b <= u32::MAX - 2)
            .ok_or_else(|| format!("a grid binding is GROUP,BINDING, got '{text}'"))?;
        Ok(GridBinding { group, binding })
    }
}

/// The sampler's WGSL for probes of `bands` bands in `encoding`, its names
/// under `prefix`, after the `header` comment lines.
pub fn sampler_wgsl(
    bands: Bands,
    encoding: Encoding,
    binding: GridBinding,
    prefix: &str,
    header: &[String],
) -> Result<String> {
    let count = coefficient_count(bands.get());
    let words = encoding.words(bands.get());
    let list = |items: Vec<String>| items.join(", ");
    // Corner c takes the upper probe along axis a where bit a of c is set.
    let corners = (0..8)
        .map(|c: usize| {
            let upper = |a: usize| c >> a & 1 == 1;
            let index = |a: usize| {
                let end = if upper(a) { "last" } else { "first" };
                format!("{end}.{}", ["x", "y", "z"][a])
            };
            let factor = |a: usize| {
                format!(
                    "{}.{}",
                    if upper(a) { "t" } else { "s" },
                    ["x", "y", "z"][a]
                )
            };
            Corner {
                n: c,
                x: index(0),
                y: index(1),
                z: index(2),
                weight: format!("{} * {} * {}", factor(0), factor(1), factor(2)),
            }
        })
        .collect();
    SamplerTemplate {
        header,
        p: prefix,
        encoding: encoding.name(),
        group: binding.group,
        binding: binding.binding,
        count,
        words,
        header_words: GRID_HEADER_WORDS,
        decode: encoding.decode_wgsl(bands.get(), "", &|w| format!("words[{w}]")),
        coefficients: list((0..count).map(|k| format!("c{k}")).collect()),
        word_loads: list(
            (0..words)
                .map(|w| format!("{prefix}probe_grid[base + {w}u]"))
                .collect(),
        ),
        corners,
        workgroup_size: WORKGROUP_SIZE,
    }
    .render()
    .map_err(|e| Error::internal(format!("probe grid template: {e}")))
}

/// The batch kernel's entry point under `prefix`.
pub fn sampler_entry_point(prefix: &str) -> String {
    format!("{prefix}probe_grid_kernel")
}

/// `grid` sampled by the emitted sampler at each of `positions` on `gpu`:
/// one dispatch of the batch kernel.
#[cfg(feature = "gpu")]
pub fn sample_on_gpu(
    gpu: &crate::gpu::Gpu,
    grid: &super::ProbeGrid,
    positions: &[[f32; 3]],
) -> Result<Vec<Vec<[f32; 3]>>> {
    use crate::gpu::{Buffer, Job, Shader};
    let bands = Bands::new(grid.bands())?;
    let prefix = crate::emit::DEFAULT_PREFIX;
    let wgsl = sampler_wgsl(bands, grid.encoding(), GridBinding::default(), prefix, &[])?;
    let count = coefficient_count(bands.get());
    let words: Vec<u8> = grid.buffer().iter().flat_map(|w| w.to_le_bytes()).collect();
    let points: Vec<u8> = positions
        .iter()
        .flat_map(|p| [p[0], p[1], p[2], 0.0])
        .flat_map(f32::to_le_bytes)
        .collect();
    let entry = sampler_entry_point(prefix);
    let output = gpu.run(&Job {
        shader: Shader::Wgsl(&wgsl),
        entry_point: &entry,
        buffers: vec![
            Buffer::Storage(&words),
            Buffer::Storage(&points),
            Buffer::ReadWrite {
                size: (positions.len() * count * 16) as u64,
            },
        ],
        workgroups: [
            positions.len().div_ceil(WORKGROUP_SIZE as usize) as u32,
            1,
            1,
        ],
        repeats: 1,
    })?;
    let floats: Vec<f32> = output.read_back[0]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    Ok(floats
        .chunks_exact(4 * count)
        .map(|sample| sample.chunks_exact(4).map(|v| [v[0], v[1], v[2]]).collect())
        .collect())
}
