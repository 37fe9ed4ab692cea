//! What a run measured: the rows of Tables 1 and 2, per scene and over the
//! run, as results.json holds them.

use serde::{Deserialize, Serialize};

use crate::bands::Bands;
use crate::brackets::Window;
use crate::ir::OpCount;
use crate::methods::{Method, TripleProduct};
use crate::report::ShaderStatistics;

use super::Diffuse;
use super::history::BetweenRuns;
use super::stats::{Block, Difference, Estimate, Ratio as TimeRatio};

/// One series at one band count.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub series: String,
    /// None for the light list.
    pub method: Option<Method>,
    pub diffuse: Diffuse,
    /// The window of the lights' and lobes' ZH: `none`, `hann`, `hann:9`, ….
    pub window: Window,
    pub bands: Bands,
    /// The shading pass: every covered pixel of the G-buffer shaded once,
    /// the median over the timed runs with its 95% interval.
    pub timing: Estimate,
    /// How many times over each timed dispatch shaded the covered pixels,
    /// to lift it above the timer's noise (the timing is per once).
    pub repeats: u32,
    /// The timing less the baseline's: the cost of the SH work alone, or
    /// a bound where the two are within their uncertainty.
    pub sh_time: Difference,
    /// The timing per operation per covered pixel (`ops_per_pixel`), in picoseconds.
    pub ps_per_op: TimeRatio,
    /// Against the first reference (seed `--seed`): RMSE×10², what `shgen
    /// scene` measures, and the ringing.
    #[serde(flatten)]
    pub error: ImageError,
    /// The RMSE's uncertainty from the reference's noise, ×10²: the standard
    /// deviation of the RMSE over the references.
    pub rmse_uncertainty_x100: f64,
    /// RMSE against each reference, ×10², in seed order.
    pub rmse_by_reference_x100: Vec<f64>,
    /// Operations of the series' product per light: the method's function
    /// (one call per light, channel and pixel), or `sphere_light`.
    pub ops: OpCount,
    /// Operations per pixel for the scene's lights, every channel included:
    /// what runs once per pixel, plus the lights times what runs per light.
    pub ops_per_pixel: OpCount,
    /// What each family's compiler made of the series' kernel (WGSL through naga).
    pub compiled: Vec<ShaderStatistics>,
}

/// Two series at one band count, the lower RMSE first: the gap between
/// them as a paired difference against the same references.
#[derive(Clone, Debug, Serialize)]
pub struct Ordering {
    pub bands: Bands,
    pub lower: String,
    pub higher: String,
    /// Mean over the references of RMSE(higher) − RMSE(lower), ×10².
    pub gap_x100: f64,
    /// Its standard error, ×10²: far below each RMSE's, since both share the reference's noise.
    pub uncertainty_x100: f64,
    /// Whether the gap exceeds [`RESOLVED_STANDARD_ERRORS`](super::RESOLVED_STANDARD_ERRORS) standard errors
    /// and [`RESOLUTION_X100`](super::RESOLUTION_X100).
    pub resolved: bool,
}

/// Eq. 5 against Eq. 11 at [`PAPER_BANDS`](super::PAPER_BANDS) bands.
#[derive(Clone, Debug, Serialize)]
pub struct Ratio {
    pub bands: Bands,
    /// The triple product of the timed eq5 series.
    pub triple: TripleProduct,
    /// Of the shading passes, timed in turn (in turn, round by round).
    pub shading_time: TimeRatio,
    pub ops: f64,
    /// The operations ratio with each triple product, the timed one included.
    pub ops_by_triple: Vec<(TripleProduct, f64)>,
    pub paper_time: f64,
}

/// Fig. 5 at one band count: one light behind a sphere, Eq. 11 specular,
/// diffuse from the 3-band irradiance map or from the product.
#[derive(Clone, Debug, Serialize)]
pub struct Ringing {
    pub bands: Bands,
    /// The window of the lights' and lobes' ZH: `none`, `hann`, `hann:9`, ….
    pub window: Window,
    pub irradiance_map: ImageError,
    pub from_product: ImageError,
}

/// An image against a reference, over the pixels the reference covers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ImageError {
    /// RMSE×10² of the radiance, clamped at zero as displayed.
    pub rmse_x100: f64,
    /// The share of covered pixels with a negative channel.
    pub negative_share: f64,
    /// The most negative radiance of any channel (0 when none is).
    pub most_negative: f64,
}

/// A second reference with another seed, against the first.
#[derive(Clone, Debug, Serialize)]
pub struct ReferenceCheck {
    pub seed: u32,
    pub rmse_x100: f64,
}

/// Mesa's variable for the threads lavapipe and llvmpipe shade on.
pub const LP_NUM_THREADS: &str = "LP_NUM_THREADS";

/// The machine and build a run's figures come from, which they never
/// travel without.
#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    #[serde(flatten)]
    pub host: Host,
    /// The commit shgen was built from (`unknown` outside a checkout).
    pub commit: &'static str,
}

/// What, besides the build, decides a run's times: runs on another host
/// are another machine's, in the history and in `--compare`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Host {
    /// The CPU's model name (`/proc/cpuinfo`), or `unknown`.
    pub cpu: String,
    /// The threads the CPU offers this process.
    pub cores: usize,
    /// The adapter, its backend and its driver.
    pub adapter: String,
    /// `LP_NUM_THREADS`, the threads lavapipe shades on, where the run had it
    /// (the command line sets 1 where it is unset); none: a thread per core.
    /// Absent from runs before it was recorded, which ran on every core.
    #[serde(default)]
    pub lp_num_threads: Option<String>,
}

impl Machine {
    /// This machine, with `adapter` as the run's GPU describes itself.
    pub fn here(adapter: String) -> Machine {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|text| {
                text.lines()
                    .find_map(|line| line.strip_prefix("model name")?.split_once(':'))
                    .map(|(_, name)| name.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".to_string());
        Machine {
            host: Host {
                cpu,
                cores: std::thread::available_parallelism().map_or(1, usize::from),
                adapter,
                lp_num_threads: std::env::var(LP_NUM_THREADS).ok(),
            },
            commit: env!("SHGEN_COMMIT"),
        }
    }
}

/// Everything `shgen bench` measured; also written to results.json.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// Where the figures come from.
    pub machine: Machine,
    pub adapter: String,
    pub timing_source: &'static str,
    pub width: u32,
    pub height: u32,
    pub seed: u32,
    /// The most stratified samples per light and pixel; a scene of many lights
    /// gives each fewer ([`SceneResults::reference_samples_per_light`]).
    pub reference_samples_per_light: u32,
    /// The seeds of the references each RMSE is measured against.
    pub reference_seeds: Vec<u32>,
    /// Each scene rendered, in order: Table 1's columns.
    pub scenes: Vec<SceneResults>,
    /// Fig. 5 at each band count of the run from 3 up, unwindowed then under each window.
    pub ringing: Vec<Ringing>,
    /// The first scene's reference with another seed.
    pub reference_check: Option<ReferenceCheck>,
    /// Eq. 11's shading time per covered pixel at 9 bands in each scene.
    pub eq11_across_scenes: Option<AcrossScenes>,
    /// The most seconds one shading pass was timed for.
    pub time_limit_s: f64,
    /// The drivers that compiled each series' kernel, or why none did.
    pub compiled_by: String,
    /// This run against `--compare`'s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<super::Comparison>,
}

/// What one scene measured.
#[derive(Clone, Debug, Serialize)]
pub struct SceneResults {
    /// A built-in scene's name, or the scene file.
    pub scene: String,
    pub lights: usize,
    /// The environment map around the scene, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub environment: Option<String>,
    /// `no visibility`, or the cone's `visibility n·ω > C`.
    pub visibility: String,
    /// The first reference's cache file.
    pub reference_file: String,
    /// Its stratified samples per light and pixel.
    pub reference_samples_per_light: u32,
    /// The shading pass without SH work: the light loop and n·ω per light.
    pub baseline: Estimate,
    pub rows: Vec<Row>,
    /// Each pair of series next to each other in RMSE, per band count.
    pub orderings: Vec<Ordering>,
    pub ratio: Option<Ratio>,
    /// The light list's shading pass over per-channel eq11-rot's at 9 bands.
    pub lights_over_eq11_rot: Option<TimeRatio>,
    /// The pairs of shading passes timed in turn in blocks across the run,
    /// whose intervals hold from one run to the next.
    pub paired: Vec<Paired>,
    pub time_per_op: Option<TimePerOp>,
    /// The G-buffer's covered pixels, which every shading pass shades.
    pub covered_pixels: usize,
}

/// Two series' shading passes timed in turn in [`BLOCKS`](super::BLOCKS)
/// blocks spread across the run, each block in [`REPLICAS`](super::stats::REPLICAS)
/// rounds: each pass's floor and the ratio of the floors, each with a 95%
/// comparison interval, the larger of the one the replicas' spread over
/// the run's pairs gives ([`Floors`](super::stats::Floors)) and the one
/// the machine's runs give ([`History`](super::History)).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Paired {
    pub numerator: String,
    pub denominator: String,
    pub bands: u32,
    pub ratio: TimeRatio,
    /// Per shading of the covered pixels.
    pub numerator_ms: TimeRatio,
    pub denominator_ms: TimeRatio,
    /// Each block's replicas, each the numerator's time and the
    /// denominator's per shading, in the order the blocks ran.
    pub block_ms: Vec<Block>,
    /// The half-widths the run's replicas alone give: the ratio's, the
    /// numerator's and the denominator's.
    #[serde(default)]
    pub within_run: [f64; 3],
    /// How far the figures move from one run to the next on this machine,
    /// from its history (`--history`): each interval above is the larger
    /// of the run's own and this one's. None without a history, or before
    /// a build's second run.
    #[serde(default)]
    pub between_runs: Option<BetweenRuns>,
}

/// One series' shading time per covered pixel in every scene, timed in
/// turn scene after scene so that the machine's drifts fall on all alike.
#[derive(Clone, Debug, Serialize)]
pub struct AcrossScenes {
    pub series: String,
    pub bands: Bands,
    /// Per scene, nanoseconds per covered pixel.
    pub ns_per_pixel: Vec<(String, TimeRatio)>,
    /// The slowest scene's over the fastest's.
    pub spread: TimeRatio,
}

/// Whether time tracks operations at [`PAPER_BANDS`](super::PAPER_BANDS): the least and the
/// most time per operation over the series without a window.
#[derive(Clone, Debug, Serialize)]
pub struct TimePerOp {
    pub bands: Bands,
    pub fastest: String,
    pub fastest_ps: f64,
    pub slowest: String,
    pub slowest_ps: f64,
    /// slowest / fastest.
    pub spread: TimeRatio,
    /// The spread is within [`TRACKS_WITHIN`].
    pub tracks: bool,
}

/// Time tracks operations when time per operation varies by less than this.
pub const TRACKS_WITHIN: f64 = 1.5;
