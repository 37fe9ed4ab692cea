//! `shgen isa`: what a GPU driver's compiler makes of the emitted code.
//!
//! Each subject (a batch kernel, or an engine-like pass over the light-list
//! functions) is compiled to SPIR-V by naga or glslang, then into a compute
//! pipeline by a Vulkan driver with `VK_KHR_pipeline_executable_properties`,
//! through `ash`. The driver reports its own statistics: for RADV (AMD's
//! ACO compiler), VGPRs, SGPRs, spills, scratch, instructions, latency and
//! inverse-throughput estimates, waves per SIMD and the pre-scheduling
//! register counts. RADV compiles for any AMD family on a null device, with
//! no GPU present.

mod driver;
mod eval;
mod forms;
mod irradiance;
mod reflect;
mod spirv;
mod subjects;
mod user;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::report::ShaderStatistics;

pub use driver::{Compiled, Driver, RADV_FAMILIES, Statistic, Target, Value, known_family};
pub use eval::{eval_passes, sloan_eval};
pub use forms::{Author, Form, form_passes};
pub use irradiance::{Irradiance, irradiance_passes};
pub use reflect::{Binding, bindings};
pub use subjects::{
    Front, Pass, Subject, What, grid_samplers, kernels, passes, request_kernels, shader,
};
pub use user::{UserPass, UserProbe, user_passes};

/// The statistics by RADV's names that the table shows, with their headings.
pub const TABLE_STATISTICS: [(&str, &str); 11] = [
    ("VGPRs", "VGPRs"),
    ("Spilled VGPRs", "spilled V"),
    ("SGPRs", "SGPRs"),
    ("Spilled SGPRs", "spilled S"),
    ("Scratch size", "scratch B"),
    ("Subgroups per SIMD", "waves"),
    ("Instructions", "instr"),
    ("Latency", "latency"),
    ("Inverse Throughput", "inv tput"),
    ("Pre-Sched VGPRs", "pre VGPRs"),
    ("Code size", "code B"),
];

/// One subject compiled by one driver.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub target: String,
    pub device: String,
    pub subject: String,
    #[serde(flatten)]
    pub what: What,
    pub bands: u32,
    pub front: Front,
    pub entry_point: String,
    /// A kernel's most live values on the IR, beside the driver's counts.
    pub ir_live: Option<usize>,
    #[serde(flatten)]
    pub compiled: Compiled,
}

impl Row {
    /// The statistic named `name` (the driver's name), as a number.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.compiled.get(name)
    }

    /// [`Compiled::summary`] of this row.
    pub fn summary(&self) -> ShaderStatistics {
        self.compiled.summary(&self.target, self.front)
    }
}

/// The AMD families that `shgen scene` and the bench compile for: RDNA2 and RDNA3.
pub const DEFAULT_FAMILIES: [&str; 2] = ["navi21", "gfx1100"];

/// The batch kernel of `request`'s `shade` through both front ends, compiled
/// for each of [`DEFAULT_FAMILIES`] on RADV's null device: what `shgen scene`
/// reports of its shader.
pub fn shade_statistics(request: &crate::generate::Request) -> Result<Vec<ShaderStatistics>> {
    let shade = crate::ir::FunctionId::from(crate::ir::Name::Shade);
    let subjects = request_kernels(request, Some(shade), &Front::ALL)?;
    let targets: Vec<Target> = DEFAULT_FAMILIES
        .iter()
        .map(|f| Target::Radv(f.to_string()))
        .collect();
    Ok(measure(&targets, &subjects)?
        .iter()
        .map(Row::summary)
        .collect())
}

/// The compute entry point `entry_point` of `wgsl` through naga, compiled
/// by `driver`.
pub fn compile_wgsl(driver: &Driver, wgsl: &str, entry_point: &str) -> Result<Compiled> {
    let (module, info) = crate::backends::parse(wgsl)?;
    let spirv = spirv::naga_spirv(&module, &info, wgsl, Some(entry_point))?;
    driver.compile(&spirv, entry_point)
}

/// Compiles every subject with every target's driver, the subjects of one
/// driver in parallel; rows in target, then subject order.
pub fn measure(targets: &[Target], subjects: &[Subject]) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for target in targets {
        let driver = Driver::open(target)?;
        if !driver.robust_buffer_access2() && subjects.iter().any(|s| s.front == Front::Naga) {
            return Err(Error::no_adapter(format!(
                "{} lacks robustBufferAccess2, so wgpu would clamp every buffer index that naga's SPIR-V here leaves to the device; compile with --front glslang",
                driver.name()
            )));
        }
        let compiled: Vec<Result<Row>> = subjects
            .par_iter()
            .map(|s| {
                let compiled = driver
                    .compile(&s.spirv, &s.entry_point)
                    .map_err(|e| e.context(format!("{} at {} bands", s.what.name(), s.bands)))?;
                Ok(Row {
                    target: target.name().to_string(),
                    device: driver.name().to_string(),
                    subject: s.what.name(),
                    what: s.what.clone(),
                    bands: s.bands.get(),
                    front: s.front,
                    entry_point: s.entry_point.clone(),
                    ir_live: s.ir_live,
                    compiled,
                })
            })
            .collect();
        for row in compiled {
            rows.push(row?);
        }
    }
    Ok(rows)
}

fn cell(row: &Row, name: &str) -> String {
    row.get(name).map_or("-".to_string(), |v| format!("{v}"))
}

/// A table per target: subject, bands and front end, then
/// [`TABLE_STATISTICS`] and the compile time.
pub fn table(rows: &[Row]) -> String {
    let mut out = String::new();
    let mut targets: Vec<(&str, &str)> = Vec::new();
    for row in rows {
        if !targets.contains(&(&row.target, &row.device)) {
            targets.push((&row.target, &row.device));
        }
    }
    for (target, device) in targets {
        out.push_str(&format!("{target}: {device}\n"));
        let mut lines = vec![
            ["subject", "N", "front"]
                .into_iter()
                .map(str::to_string)
                .chain(TABLE_STATISTICS.iter().map(|(_, h)| h.to_string()))
                .chain(["IR live".to_string(), "compile ms".to_string()])
                .collect::<Vec<_>>(),
        ];
        for row in rows.iter().filter(|r| r.target == target) {
            lines.push(
                [
                    row.subject.clone(),
                    row.bands.to_string(),
                    row.front.name().to_string(),
                ]
                .into_iter()
                .chain(TABLE_STATISTICS.iter().map(|(name, _)| cell(row, name)))
                .chain([
                    row.ir_live.map_or("-".to_string(), |l| l.to_string()),
                    format!("{:.1}", row.compiled.compile_ms),
                ])
                .collect(),
            );
        }
        let widths: Vec<usize> = (0..lines[0].len())
            .map(|c| {
                lines
                    .iter()
                    .map(|l| l[c].chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        for line in &lines {
            let cells: Vec<String> = line
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(c, (text, &w))| {
                    if c == 0 {
                        format!("{text:<w$}")
                    } else {
                        format!("{text:>w$}")
                    }
                })
                .collect();
            out.push_str(cells.join("  ").trim_end());
            out.push('\n');
        }
        out.push('\n');
    }
    out
}

/// One line per row: target, subject, bands, front, every statistic the
/// drivers gave (in first-seen order), the compile time.
pub fn csv(rows: &[Row]) -> String {
    let mut names: Vec<&str> = Vec::new();
    for row in rows {
        for s in &row.compiled.statistics {
            if !names.contains(&s.name.as_str()) {
                names.push(&s.name);
            }
        }
    }
    let quote = |text: &str| {
        if text.contains([',', '"']) {
            format!("\"{}\"", text.replace('"', "\"\""))
        } else {
            text.to_string()
        }
    };
    let mut out = [
        "target",
        "device",
        "subject",
        "bands",
        "front",
        "entry_point",
    ]
    .into_iter()
    .map(str::to_string)
    .chain(names.iter().map(|n| quote(n)))
    .chain(["ir_live".to_string(), "compile_ms".to_string()])
    .collect::<Vec<_>>()
    .join(",");
    out.push('\n');
    for row in rows {
        let cells: Vec<String> = [
            quote(&row.target),
            quote(&row.device),
            quote(&row.subject),
            row.bands.to_string(),
            row.front.name().to_string(),
            quote(&row.entry_point),
        ]
        .into_iter()
        .chain(
            names
                .iter()
                .map(|n| row.get(n).map_or(String::new(), |v| v.to_string())),
        )
        .chain([
            row.ir_live.map_or(String::new(), |l| l.to_string()),
            format!("{:.3}", row.compiled.compile_ms),
        ])
        .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// The rows as a JSON array.
pub fn json(rows: &[Row]) -> String {
    let mut text = serde_json::to_string_pretty(rows).expect("rows serialise");
    text.push('\n');
    text
}
