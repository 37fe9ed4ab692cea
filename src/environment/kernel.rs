//! The emitted GPU projection kernel (templates/projection.wgsl): each
//! invocation sums L·Y·Ω over its texels with the optimised IR's `eval`, a
//! workgroup reduction adds the invocations' sums, and the host adds the
//! workgroups'.

use askama::Template;

use crate::bands::Bands;
use crate::emit::WORKGROUP_SIZE;
use crate::error::{Error, Result};
use crate::exact::coefficient_count;
use crate::generate::{ModuleOptions, Pipeline};
use crate::ir::{Module, Name};

use super::map::EnvironmentMap;

/// Texels per invocation at the least: enough work to pay for a reduction.
const MIN_TEXELS_PER_INVOCATION: u32 = 64;
/// The most workgroups of one dimension a device must take.
const MAX_WORKGROUPS: u32 = 65_535;

#[derive(Template)]
#[template(path = "projection.wgsl")]
struct ProjectionTemplate<'a> {
    header: &'a [String],
    functions: String,
    p: &'a str,
    eval: String,
    count: usize,
    workgroup_size: u32,
    /// Coefficients reduced at once, and the (first, count) of each group.
    lanes: u32,
    chunks: Vec<(usize, usize)>,
}

/// Coefficients the workgroup reduces at once: 8 KB of workgroup memory at
/// 64 invocations, half WebGPU's least limit.
const REDUCED_AT_ONCE: u32 = 8;

/// The kernel's WGSL at `bands`, its names under `prefix`, after the
/// `header` comment lines; the entry point is [`entry_point`].
pub fn kernel_wgsl(bands: Bands, prefix: &str, header: &[String]) -> Result<String> {
    let mut module = Module::default();
    module.add(crate::methods::eval(bands.get()));
    let options = ModuleOptions {
        prefix: prefix.to_string(),
        ..ModuleOptions::new(bands)
    };
    let count = coefficient_count(bands.get());
    ProjectionTemplate {
        header,
        functions: Pipeline::of_module(module, &options).functions()?,
        p: prefix,
        eval: format!("{prefix}{}", Name::Eval),
        count,
        workgroup_size: WORKGROUP_SIZE,
        lanes: REDUCED_AT_ONCE,
        chunks: (0..count)
            .step_by(REDUCED_AT_ONCE as usize)
            .map(|first| (first, (REDUCED_AT_ONCE as usize).min(count - first)))
            .collect(),
    }
    .render()
    .map_err(|e| Error::internal(format!("projection template: {e}")))
}

/// The kernel's entry point under `prefix`.
pub fn entry_point(prefix: &str) -> String {
    format!("{prefix}project_environment")
}

/// A batch of maps of one size and layout as the kernel's buffers hold
/// them: one dispatch projects them all, the dispatch's y the map.
pub struct KernelInputs {
    /// `ProjectionMap`: width, height, arrangement (the layout), texels per invocation.
    pub uniform: Vec<u8>,
    /// vec4 per texel, one map after another.
    pub texels: Vec<u8>,
    /// f32 per distinct solid angle ([`EnvironmentMap::solid_angles`]).
    pub solid_angles: Vec<u8>,
    /// Workgroups to dispatch: per map in x, the maps in y.
    pub workgroups: [u32; 3],
    /// Bytes of the sums: N² vec4 per workgroup.
    pub sums_size: u64,
}

impl KernelInputs {
    /// The buffers of `maps`, all of the first's size and layout, for the
    /// kernel at `bands`, with the fewest workgroups per map that one
    /// dispatch dimension holds.
    pub fn of(maps: &[&EnvironmentMap], bands: Bands) -> Result<KernelInputs> {
        let first = maps[0];
        if let Some(other) = maps.iter().find(|m| {
            (m.width(), m.height(), m.layout()) != (first.width(), first.height(), first.layout())
        }) {
            return Err(Error::internal(format!(
                "a batch of maps of {}×{} holds one of {}×{}",
                first.width(),
                first.height(),
                other.width(),
                other.height()
            )));
        }
        let batch = u32::try_from(maps.len())
            .ok()
            .filter(|&n| n <= MAX_WORKGROUPS)
            .ok_or_else(|| Error::internal(format!("a batch of {} maps", maps.len())))?;
        let count = first.width() * first.height();
        let per_workgroup = |k: u32| u64::from(k) * u64::from(WORKGROUP_SIZE);
        let fewest = (count as u64)
            .div_ceil(per_workgroup(MAX_WORKGROUPS))
            .max(1);
        let texels_per_invocation = u32::try_from(fewest)
            .map_err(|_| Error::usage("the map has too many texels for one dispatch"))?
            .max(MIN_TEXELS_PER_INVOCATION);
        let workgroups = (count as u64).div_ceil(per_workgroup(texels_per_invocation)) as u32;
        let layout = first.layout().arrangement();
        let words = |w: &[u32]| w.iter().flat_map(|w| w.to_le_bytes()).collect::<Vec<u8>>();
        let uniform = words(&[
            first.width() as u32,
            first.height() as u32,
            layout,
            texels_per_invocation,
        ]);
        let texels = maps.iter().flat_map(|m| m.texel_bytes()).collect();
        let solid_angles = first
            .solid_angles()
            .into_iter()
            .flat_map(|omega| (omega as f32).to_le_bytes())
            .collect();
        Ok(KernelInputs {
            uniform,
            texels,
            solid_angles,
            workgroups: [workgroups, batch, 1],
            sums_size: u64::from(workgroups)
                * u64::from(batch)
                * coefficient_count(bands.get()) as u64
                * 16,
        })
    }
}

/// Each map's projection from the kernel's sums: each coefficient's
/// workgroup sums added in f64.
pub fn coefficients_from_sums(sums: &[u8], bands: Bands, maps: usize) -> Vec<Vec<[f64; 3]>> {
    let count = coefficient_count(bands.get());
    let values: Vec<f32> = sums
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    values
        .chunks_exact(values.len() / maps)
        .map(|map| {
            let mut out = vec![[0.0; 3]; count];
            for group in map.chunks_exact(4 * count) {
                for (i, c) in out.iter_mut().enumerate() {
                    for ch in 0..3 {
                        c[ch] += f64::from(group[4 * i + ch]);
                    }
                }
            }
            out
        })
        .collect()
}
