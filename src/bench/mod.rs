//! `shgen bench`: renders a built-in analytic scene with every product
//! method, times it on the GPU and measures its error against a
//! Monte Carlo reference, as in the paper's Tables 1 and 2.
//!
//! Each kernel ray-casts one pixel per invocation and shades it without
//! visibility by calling the generated functions. A per-channel series
//! projects each light by `cap_zh` and `zh_rotate` and calls the magenta
//! path's `shade` of its method once per colour channel; the light list
//! calls `shading_point` once and `sphere_light` per light.

mod image;
mod report;
mod results;
mod scene;
mod shader;
mod stats;
mod timing;

use std::cell::{OnceCell, RefCell};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::Window;
use crate::error::{Error, Result};
use crate::exact::Cut;
use crate::gpu::{AdapterChoice, Gpu, Job, Shader};
use crate::isa::{Driver, Target};
use crate::methods::{Method, TripleProduct};
use crate::output::{write_output, write_outputs};
use crate::report::{BandError, ShaderStatistics};

use image::Image;
pub use report::markdown;
pub use results::{
    AcrossScenes, ImageError, Ordering, Ratio, ReferenceCheck, Results, Ringing, Row, SceneResults,
    TRACKS_WITHIN, TimePerOp,
};
pub use scene::{Light, Material, Scene, Sphere, TableScene};
pub use stats::{Difference, Estimate, Ratio as TimeRatio};

use shader::Kernel;
use timing::{Samples, Timed};

/// Reference samples per light and pixel: `REFERENCE_STRATA`² strata in
/// (cos θ, φ), for scenes of up to 3 lights (`REFERENCE_RAYS` / 10,000).
pub const REFERENCE_STRATA: u32 = 100;
/// The reference's rays per pixel over all lights: past 3 lights each
/// light gets fewer strata, down to [`MIN_REFERENCE_STRATA`]², so that a
/// scene of 10,000 lights renders in seconds.
const REFERENCE_RAYS: u32 = 30_000;
const MIN_REFERENCE_STRATA: u32 = 4;
/// llvmpipe (lavapipe) stops loops after about 65,535 iterations in one
/// invocation, counted over every entry (LP_MAX_TGSI_LOOP_ITERATIONS): past
/// 6 lights of 10,000 rays the reference lost the rest. Its loops run
/// lights × (1 + strata + strata²) times, so it is dispatched for chunks of
/// lights that stay within half of that; the chunks' images add up.
const LOOP_ITERATIONS_PER_DISPATCH: u32 = 32_767;

/// Strata per side of each light's reference among `lights` lights.
pub fn reference_strata(lights: usize) -> u32 {
    let per_light = REFERENCE_RAYS / u32::try_from(lights.max(1)).unwrap_or(u32::MAX);
    per_light
        .isqrt()
        .clamp(MIN_REFERENCE_STRATA, REFERENCE_STRATA)
}

/// Untimed dispatches of a shading pass before it is timed.
pub const WARM_UP_RUNS: u32 = 1;
/// The most timed dispatches of one shading pass.
pub const MAX_RUNS: usize = 100;

/// Band count of the ringing case (Fig. 5) and of the eq5/eq11 ratio (Table 2).
pub const PAPER_BANDS: Bands = Bands::of(9);

/// Table 2: Eq. 5 over Eq. 11 at 9 bands, 836.34 ms / 6.09 ms.
pub const PAPER_RATIO: f64 = 836.34 / 6.09;

/// How a series computes the diffuse term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Diffuse {
    /// √(4π)·T_0 from the product (Eq. 9).
    FromProduct,
    /// The classical 3-band irradiance map, Σ_{l<3} Â_l·L_lm·Y_lm(n).
    IrradianceMap,
}

/// One curve of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Series {
    /// A method's magenta `shade`, once per colour channel and light, with
    /// the diffuse term of `diffuse`: a per-channel engine.
    PerChannel { method: Method, diffuse: Diffuse },
    /// `shading_point` once per pixel, then `sphere_light` per light: RGB,
    /// with every product on the side shared by the lights and channels.
    Lights,
}

impl Series {
    /// The paper's traditional path: Eq. 5 for specular, the irradiance map for diffuse.
    pub const TRADITIONAL: Series = Series::PerChannel {
        method: Method::Eq5,
        diffuse: Diffuse::IrradianceMap,
    };

    /// Every method with diffuse from the product, [`Series::TRADITIONAL`],
    /// then the light list.
    pub fn all() -> Vec<Series> {
        Method::ALL
            .iter()
            .map(|&method| Series::product(method))
            .chain([Series::TRADITIONAL, Series::Lights])
            .collect()
    }

    pub fn product(method: Method) -> Series {
        Series::PerChannel {
            method,
            diffuse: Diffuse::FromProduct,
        }
    }

    /// The per-channel series' method.
    pub fn method(&self) -> Option<Method> {
        match self {
            Series::PerChannel { method, .. } => Some(*method),
            Series::Lights => None,
        }
    }

    /// How the series computes D: the light list reads it from row 0 of K,
    /// which is Eq. 9's √(4π)·T_0.
    pub fn diffuse(&self) -> Diffuse {
        match self {
            Series::PerChannel { diffuse, .. } => *diffuse,
            Series::Lights => Diffuse::FromProduct,
        }
    }

    /// Whether the series runs at `bands`: its method's range, and the
    /// irradiance map reads the 9 coefficients of 3 bands.
    pub fn supports(&self, bands: Bands) -> bool {
        match self {
            Series::PerChannel { method, diffuse } => {
                let lowest = match diffuse {
                    Diffuse::FromProduct => 1,
                    Diffuse::IrradianceMap => 3,
                };
                (lowest..=method.max_bands()).contains(&bands.get())
            }
            Series::Lights => true,
        }
    }

    /// Whether the series shades through a visibility cone: Eq. 11 with the
    /// cone's cos-cap matrix and D from the product; the comparison
    /// methods, the irradiance map and the light list have no cone.
    pub fn takes_cone(&self) -> bool {
        matches!(
            self,
            Series::PerChannel {
                method: Method::Eq11 | Method::Eq11Rot,
                diffuse: Diffuse::FromProduct,
            }
        )
    }

    /// `eq5`, `eq11-rot`, …, `eq5+irrmap`, or `lights`.
    pub fn name(&self) -> String {
        match self {
            Series::PerChannel {
                method,
                diffuse: Diffuse::FromProduct,
            } => method.name().to_string(),
            Series::PerChannel {
                method,
                diffuse: Diffuse::IrradianceMap,
            } => format!("{}+irrmap", method.name()),
            Series::Lights => "lights".to_string(),
        }
    }
}

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    pub bands: Vec<Bands>,
    pub series: Vec<Series>,
    pub width: u32,
    pub height: u32,
    pub out: PathBuf,
    pub adapter: AdapterChoice,
    /// Seed of the reference's jitter.
    pub seed: u32,
    /// Also render the reference with this seed and report how far apart the two are.
    pub check_seed: Option<u32>,
    /// How many references, with seeds `seed`, `seed + 1`, …: the spread of
    /// each RMSE over them gives its uncertainty, and each gap is their
    /// mean paired difference.
    pub references: u32,
    /// Show a progress bar.
    pub progress: bool,
    /// The scenes to render, each a column of Table 1.
    pub scenes: Vec<Scene>,
    /// The triple product of the eq5 series (and irrmap's); each band
    /// count's default when absent.
    pub triple: Option<TripleProduct>,
    /// Windows against ringing: each renders the eq11 series again, and the
    /// Fig. 5 case, with the lights' and lobes' ZH under it (`none`, which
    /// every series is rendered under anyway, adds nothing).
    pub windows: Vec<Window>,
    /// The AMD families whose compiler (ACO, on RADV's null device) reports
    /// each series' kernel beside its time, as `shgen isa` does.
    pub compile_for: Vec<String>,
    /// How long one shading pass is timed at most, once it has
    /// 5 runs, while their spread is above 3%.
    pub time_limit: std::time::Duration,
}

/// The default image: small enough for the whole default run to take well
/// under 3 minutes on lavapipe.
pub const DEFAULT_WIDTH: u32 = 128;
pub const DEFAULT_HEIGHT: u32 = 72;
pub const DEFAULT_SEED: u32 = 1;
/// References of the default run: enough seeds to estimate each RMSE's spread.
pub const DEFAULT_REFERENCES: u32 = 4;
/// How many standard errors a gap must exceed before an ordering is claimed:
/// with 4 references, Student's t at 3 degrees of freedom is 3.18 for 95%.
pub const RESOLVED_STANDARD_ERRORS: f64 = 3.2;
/// The smallest gap (RMSE×10²) that is claimed: below it two series are one
/// image up to f32 rounding (eq5 and eq10, the same product by two
/// formulas, differ by under 10⁻⁵).
pub const RESOLUTION_X100: f64 = 1e-4;
/// The windows of the default run, each with its cutoff at the band count.
pub const DEFAULT_WINDOWS: &str = "hann,lanczos,sinc4";
/// The default output folder, which also caches the reference.
pub const DEFAULT_OUT: &str = "shgen-bench";

impl Default for Options {
    /// The default run: bands 3, 5, 7, 9, every series, the built-in scene.
    fn default() -> Self {
        Options {
            bands: [3, 5, 7, 9].map(Bands::of).to_vec(),
            series: Series::all(),
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            out: PathBuf::from(DEFAULT_OUT),
            adapter: AdapterChoice::Auto,
            seed: DEFAULT_SEED,
            check_seed: None,
            references: DEFAULT_REFERENCES,
            progress: false,
            scenes: TableScene::ALL.map(TableScene::scene).to_vec(),
            triple: None,
            windows: DEFAULT_WINDOWS
                .split(',')
                .map(|w| Window::parse(w).expect("the default windows parse"))
                .collect(),
            compile_for: crate::isa::DEFAULT_FAMILIES.map(String::from).to_vec(),
            time_limit: DEFAULT_TIME_LIMIT,
        }
    }
}

impl Options {
    /// Checks the image size, creates `out` and opens the adapter.
    fn open(&self) -> Result<Gpu> {
        if self.width == 0 || self.height == 0 {
            return Err(Error::usage(format!(
                "the image must not be empty, got {}x{}",
                self.width, self.height
            )));
        }
        if self.references == 0 {
            return Err(Error::usage("at least one reference is needed"));
        }
        if self.scenes.is_empty() {
            return Err(Error::usage("no scene to render"));
        }
        if let Some(&bands) = self
            .bands
            .iter()
            .find(|&&b| self.series.iter().all(|s| !s.supports(b)))
        {
            return Err(Error::usage(format!(
                "no selected method supports {bands} bands"
            )));
        }
        std::fs::create_dir_all(&self.out)
            .map_err(|e| Error::usage(format!("cannot create {}: {e}", self.out.display())))?;
        // Every scene runs the same shaders: each is compiled once.
        Gpu::new(&self.adapter).map(Gpu::keeping_pipelines)
    }

    /// Every (series, bands) that runs on `scene`, band counts outer.
    /// Under a visibility cone, only the series that take one.
    /// The eq11 series comes again under each of `windows`.
    fn shaded(&self, scene: &Scene) -> Vec<(Series, Bands, Window)> {
        let cone = scene.cone.is_some();
        let all: Vec<(Series, Window)> = self
            .rendered_windows()
            .into_iter()
            .flat_map(|window| match window.is_none() {
                true => self.series.iter().map(|&s| (s, window)).collect(),
                false => vec![(Series::product(Method::Eq11), window)],
            })
            .collect();
        self.bands
            .iter()
            .flat_map(|&bands| {
                all.iter()
                    .filter(move |(s, _)| s.supports(bands) && (!cone || s.takes_cone()))
                    .map(move |&(s, w)| (s, bands, w))
            })
            .collect()
    }

    /// The band counts of the Fig. 5 case: those from 3, where the 3-band
    /// irradiance map is defined.
    fn ringing_bands(&self) -> Vec<Bands> {
        self.bands
            .iter()
            .copied()
            .filter(|b| b.get() >= 3)
            .collect()
    }

    /// `none`, then each of `windows` once: what the series and the Fig. 5
    /// case are rendered under.
    fn rendered_windows(&self) -> Vec<Window> {
        let mut windows = vec![Window::NONE];
        for &window in &self.windows {
            if !windows.contains(&window) {
                windows.push(window);
            }
        }
        windows
    }
}

/// The error of one series at one band count, as in [`Row`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesError {
    pub series: Series,
    pub bands: Bands,
    pub window: Window,
    pub error: ImageError,
}

/// The adapter's name and the RMSE×10² and ringing of every (series,
/// bands, window) of `options`, as [`run`] reports them (each kernel is
/// deterministic), with none of its timing, images, Fig. 5 case or
/// reference check.
pub fn errors(options: &Options) -> Result<(String, Vec<SeriesError>)> {
    let gpu = options.open()?;
    let renderer = Renderer::new(&gpu, options, &[]);
    let scene = &options.scenes[0];
    let (reference, _) = renderer.reference(scene, options.seed)?;
    let rows = options
        .shaded(scene)
        .into_iter()
        .map(|(series, bands, window)| {
            let kernel = Kernel::Shading {
                series,
                bands,
                window,
            };
            let image = renderer.image(scene, &kernel)?;
            Ok(SeriesError {
                series,
                bands,
                window,
                error: image.error(&reference),
            })
        })
        .collect::<Result<_>>()?;
    Ok((gpu.adapter_name(), rows))
}

/// [`band_errors`] of a `shgen scene` file's scene, as
/// [`crate::scene::BenchErrors`] takes it: `None` when the bench cannot render it.
pub fn scene_errors(
    scene: &crate::scene::Scene,
    bands: &[Bands],
    windows: &[Window],
) -> Result<Option<(String, Vec<BandError>)>> {
    let Ok(rendered) = Scene::from_description(scene) else {
        return Ok(None);
    };
    band_errors(rendered, bands, windows)
        .map(Some)
        .map_err(|e| e.context(scene.source.display()))
}

/// The RMSE of Eq. 11 (the exact cosine: the error of the band limit
/// alone) at each of `bands` under each of `windows`, band counts outer, as
/// `shgen bench --scene --methods eq11 --window` reports it at its default
/// size and seed, and a line that says how it was measured.
pub fn band_errors(
    scene: Scene,
    bands: &[Bands],
    windows: &[Window],
) -> Result<(String, Vec<BandError>)> {
    let out = tempfile::tempdir()
        .map_err(|e| Error::device(format!("cannot make a bench folder: {e}")))?;
    let options = Options {
        bands: bands.to_vec(),
        series: vec![Series::product(Method::Eq11)],
        out: out.path().to_path_buf(),
        scenes: vec![scene],
        windows: windows.to_vec(),
        ..Options::default()
    };
    let (adapter, rows) = errors(&options)?;
    let how = format!(
        "shgen bench --scene at {}×{}, seed {}, eq11, on {adapter}",
        options.width, options.height, options.seed
    );
    let errors = bands
        .iter()
        .flat_map(|&bands| windows.iter().map(move |&window| (bands, window)))
        .map(|(bands, window)| {
            let row = rows
                .iter()
                .find(|r| r.bands == bands && r.window == window)
                .expect("every band count and window is rendered");
            BandError {
                bands,
                window,
                rmse: row.error.rmse_x100 / 100.0,
                negative_share: row.error.negative_share,
                most_negative: row.error.most_negative,
            }
        })
        .collect();
    Ok((how, errors))
}

/// How long one shading pass is timed at most by default ([`Options::time_limit`]).
pub const DEFAULT_TIME_LIMIT: std::time::Duration = std::time::Duration::from_millis(1000);

/// A finished run: its results, and the files it writes into `options.out`.
pub struct Run {
    pub results: Results,
    /// results.json, results.csv, results.md, speed_vs_error.svg and the
    /// images, by name.
    pub files: Vec<(String, Vec<u8>)>,
}

impl Run {
    /// Writes every file into `out`, all or none.
    pub fn write(&self, out: &Path) -> Result<()> {
        let paths: Vec<(PathBuf, &[u8])> = self
            .files
            .iter()
            .map(|(name, bytes)| (out.join(name), bytes.as_slice()))
            .collect();
        write_outputs(&paths)
    }
}

/// Runs the benchmark; nothing is written but the reference cache in
/// `options.out` until [`Run::write`], so that a caller can print first.
pub fn run(options: &Options) -> Result<Run> {
    // The compilers open first: RADV's null device needs the environment
    // set while no other Vulkan user runs.
    let (compilers, compiled_by) = open_compilers(&options.compile_for);
    let gpu = options.open()?;
    let renderer = Renderer::new(&gpu, options, &compilers);
    // Per scene its references, baseline and series; then the ringing case
    // (a reference, and two per band count from 3 and window) and the check.
    let per_scene: usize = options
        .scenes
        .iter()
        .map(|s| options.references as usize + 1 + options.shaded(s).len())
        .sum();
    let ringing_steps = 1 + 2 * options.rendered_windows().len() * options.ringing_bands().len();
    let steps = per_scene + ringing_steps + usize::from(options.check_seed.is_some());
    let progress = Progress::new(options.progress, steps as u64);
    let reference_seeds: Vec<u32> = (0..options.references)
        .map(|k| options.seed.wrapping_add(k))
        .collect();

    let mut files = Vec::new();
    let mut scenes = Vec::with_capacity(options.scenes.len());
    let mut first_reference = None;
    let mut samples = Vec::with_capacity(options.scenes.len());
    for scene in &options.scenes {
        let measured = renderer.scene(scene, options, &reference_seeds, &progress, &mut files)?;
        first_reference.get_or_insert(measured.1);
        scenes.push(measured.0);
        samples.push(measured.2);
    }
    let measured: Vec<(&Scene, &SceneResults, &Samples)> = options
        .scenes
        .iter()
        .zip(&scenes)
        .zip(&samples)
        .map(|((scene, results), samples)| (scene, results, samples))
        .collect();
    let eq11_across_scenes = renderer.across_scenes(&measured, Series::product(Method::Eq11))?;

    let ringing = renderer.ringing(options, &progress, &mut files)?;
    let reference_check = match (options.check_seed, first_reference) {
        (Some(seed), Some(reference)) => {
            progress.step("second reference");
            let (second, _) = renderer.reference(&options.scenes[0], seed)?;
            Some(ReferenceCheck {
                seed,
                rmse_x100: 100.0 * second.rmse(&reference),
            })
        }
        _ => None,
    };
    progress.finish();

    let results = Results {
        adapter: gpu.adapter_name(),
        timing_source: if gpu.has_timestamps() {
            "gpu-timestamps"
        } else {
            "wall-clock"
        },
        width: options.width,
        height: options.height,
        seed: options.seed,
        reference_samples_per_light: REFERENCE_STRATA * REFERENCE_STRATA,
        reference_seeds,
        scenes,
        ringing,
        reference_check,
        eq11_across_scenes,
        time_limit_s: options.time_limit.as_secs_f64(),
        compiled_by,
    };
    files.extend(report::files(&results)?);
    Ok(Run { results, files })
}

/// A driver for each family of `families`, and the line the results give:
/// the devices, or why none compiles (the bench runs on without them).
fn open_compilers(families: &[String]) -> (Vec<(String, Driver)>, String) {
    let opened: Result<Vec<(String, Driver)>> = families
        .iter()
        .map(|family| Ok((family.clone(), Driver::open(&Target::Radv(family.clone()))?)))
        .collect();
    match opened {
        Ok(drivers) if drivers.is_empty() => (drivers, "none asked for".to_string()),
        Ok(drivers) => {
            let names: Vec<&str> = drivers.iter().map(|(_, d)| d.name()).collect();
            let line = names.join(", ");
            (drivers, line)
        }
        Err(e) => (Vec::new(), format!("not compiled: {e}")),
    }
}

/// The mean of `values` and their sample standard deviation (0 for one value).
fn mean_and_deviation(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, variance.sqrt())
}

/// At each band count, the series by their mean RMSE over the references, and each neighbouring
/// pair's gap as a paired difference over the same references.
fn orderings(rows: &[Row]) -> Vec<Ordering> {
    let mut bands: Vec<Bands> = rows.iter().map(|r| r.bands).collect();
    bands.sort();
    bands.dedup();
    let mut out = Vec::new();
    for b in bands {
        let mut ranked: Vec<&Row> = rows.iter().filter(|r| r.bands == b).collect();
        let mean = |r: &Row| mean_and_deviation(&r.rmse_by_reference_x100).0;
        ranked.sort_by(|x, y| mean(x).total_cmp(&mean(y)));
        for pair in ranked.windows(2) {
            let (lower, higher) = (pair[0], pair[1]);
            let gaps: Vec<f64> = higher
                .rmse_by_reference_x100
                .iter()
                .zip(&lower.rmse_by_reference_x100)
                .map(|(h, l)| h - l)
                .collect();
            let (gap_x100, deviation) = mean_and_deviation(&gaps);
            // The standard error of the mean gap.
            let uncertainty_x100 = deviation / (gaps.len() as f64).sqrt();
            out.push(Ordering {
                bands: b,
                lower: lower.series.clone(),
                higher: higher.series.clone(),
                gap_x100,
                uncertainty_x100,
                resolved: gaps.len() > 1
                    && gap_x100 > RESOLVED_STANDARD_ERRORS * uncertainty_x100
                    && gap_x100 > RESOLUTION_X100,
            });
        }
    }
    out
}

/// Eq. 5 against Eq. 11 in `rows`, with `eq5_ops` the operations of Eq. 5
/// at [`PAPER_BANDS`] by each triple product.
fn eq5_over_eq11(
    rows: &[Row],
    shading_time: Option<TimeRatio>,
    triple: Option<TripleProduct>,
    eq5_ops: impl FnOnce() -> Vec<(TripleProduct, u64)>,
) -> Option<Ratio> {
    let find = |method: Method| {
        rows.iter().find(|r| {
            r.method == Some(method) && r.diffuse == Diffuse::FromProduct && r.bands == PAPER_BANDS
        })
    };
    let (eq5, eq11) = (find(Method::Eq5)?, find(Method::Eq11)?);
    let eq11_ops = eq11.ops.total() as f64;
    let ops_by_triple = eq5_ops()
        .into_iter()
        .map(|(t, ops)| (t, ops as f64 / eq11_ops))
        .collect();
    Some(Ratio {
        bands: PAPER_BANDS,
        triple: triple.unwrap_or(TripleProduct::default_for(PAPER_BANDS.get())),
        shading_time: shading_time?,
        ops: eq5.ops.total() as f64 / eq11_ops,
        ops_by_triple,
        paper_time: PAPER_RATIO,
    })
}

fn time_per_op(rows: &[Row]) -> Option<TimePerOp> {
    let at: Vec<&Row> = rows
        .iter()
        .filter(|r| r.bands == PAPER_BANDS && r.window.is_none())
        .collect();
    let by = |r: &&Row| r.ps_per_op.value;
    let fastest = at.iter().min_by(|a, b| by(a).total_cmp(&by(b)))?;
    let slowest = at.iter().max_by(|a, b| by(a).total_cmp(&by(b)))?;
    let spread = slowest.ps_per_op.over(fastest.ps_per_op);
    Some(TimePerOp {
        bands: PAPER_BANDS,
        fastest: fastest.series.clone(),
        fastest_ps: by(fastest),
        slowest: slowest.series.clone(),
        slowest_ps: by(slowest),
        spread,
        tracks: spread.value < TRACKS_WITHIN,
    })
}

/// What a kernel's shader depends on: the kernel, the scene's cone and
/// whether the scene has an environment map.
type ShaderKey = (Kernel, Option<Cut>, bool);

struct Renderer<'a> {
    gpu: &'a Gpu,
    width: u32,
    height: u32,
    out: &'a Path,
    triple: Option<TripleProduct>,
    /// The operations of Eq. 5 at [`PAPER_BANDS`] by each triple product:
    /// the same for every scene.
    eq5_ops: OnceCell<Vec<(TripleProduct, u64)>>,
    /// The drivers that compile each kernel for its statistics, by family.
    compilers: &'a [(String, Driver)],
    /// Their statistics by WGSL text: scenes share kernels.
    compiled: RefCell<HashMap<String, Vec<ShaderStatistics>>>,
    /// Each kernel's shader by what of a scene it depends on (its cone and
    /// whether it has an environment map): scenes share kernels, and
    /// generating one takes longer than rendering it.
    shaders: RefCell<HashMap<ShaderKey, Rc<shader::Shader>>>,
    time_limit: std::time::Duration,
}

impl<'a> Renderer<'a> {
    fn new(gpu: &'a Gpu, options: &'a Options, compilers: &'a [(String, Driver)]) -> Self {
        Renderer {
            gpu,
            width: options.width,
            height: options.height,
            out: &options.out,
            triple: options.triple,
            eq5_ops: OnceCell::new(),
            compilers,
            shaders: RefCell::new(HashMap::new()),
            compiled: RefCell::new(HashMap::new()),
            time_limit: options.time_limit,
        }
    }

    /// What each compiler makes of the kernel `wgsl`.
    fn statistics(&self, wgsl: &str) -> Result<Vec<ShaderStatistics>> {
        if let Some(known) = self.compiled.borrow().get(wgsl) {
            return Ok(known.clone());
        }
        let statistics = self
            .compilers
            .iter()
            .map(|(family, driver)| {
                let compiled = crate::isa::compile_wgsl(driver, wgsl, "shade_samples")?;
                Ok(compiled.summary(family, crate::isa::Front::Naga))
            })
            .collect::<Result<Vec<_>>>()?;
        self.compiled
            .borrow_mut()
            .insert(wgsl.to_string(), statistics.clone());
        Ok(statistics)
    }

    /// Dispatches `kernel` `repeats` times, with `strata` for the reference
    /// (0 for other kernels); the image of the last dispatch and every time.
    fn dispatch(
        &self,
        scene: &Scene,
        wgsl: &str,
        seed: u32,
        strata: u32,
        repeats: u32,
    ) -> Result<(Image, Vec<f64>)> {
        let inputs = scene.inputs(scene.frame_bytes(self.width, self.height, seed, strata, (0, 0)));
        let pixels = u64::from(self.width) * u64::from(self.height);
        let job = Job {
            shader: Shader::Wgsl(wgsl),
            entry_point: "main",
            buffers: inputs.buffers(pixels * 16, None),
            workgroups: [self.width.div_ceil(8), self.height.div_ceil(8), 1],
            repeats,
        };
        let output = self.gpu.run(&job)?;
        let image = Image::from_bytes(self.width, self.height, &output.read_back[0])?;
        Ok((image, output.times_ms))
    }

    /// One scene: its references, baseline and every series, with the
    /// images into `files` under the scene's name; and its first reference.
    fn scene(
        &self,
        scene: &Scene,
        options: &Options,
        seeds: &[u32],
        progress: &Progress,
        files: &mut Vec<(String, Vec<u8>)>,
    ) -> Result<(SceneResults, Image, Samples)> {
        let stem = file_stem(&scene.name);
        let mut references = Vec::with_capacity(seeds.len());
        for &seed in seeds {
            progress.step(&format!("{}: reference, seed {seed}", scene.name));
            references.push(self.reference(scene, seed)?);
        }
        let (reference, reference_file) = references[0].clone();
        files.push((format!("{stem}-reference.png"), reference.to_png()?));

        let samples = self.gbuffer(scene)?;
        progress.step(&format!("{}: baseline", scene.name));
        let baseline = self.timed(scene, &samples, &Kernel::Baseline)?.timing;

        let shaded = options.shaded(scene);
        let mut rows = Vec::with_capacity(shaded.len());
        for (series, bands, window) in shaded {
            let series_name = windowed(&series.name(), window);
            progress.step(&format!("{}: {series_name} at {bands} bands", scene.name));
            let kernel = Kernel::Shading {
                series,
                bands,
                window,
            };
            let Timed {
                image,
                timing,
                repeats,
                ops,
                compiled,
            } = self.timed(scene, &samples, &kernel)?;
            let ops = ops.expect("shading kernels count their operations");
            let name = file_stem(&format!("{stem}-{series_name}-{bands}"));
            files.push((format!("{name}.png"), image.to_png()?));
            files.push((
                format!("{name}-diff.png"),
                image.difference_png(&reference)?,
            ));
            let ops_per_pixel = ops.setup + ops.per_light * scene.lights.len() as u64;
            let operations = samples.pixels.len() as f64 * ops_per_pixel.total() as f64;
            let per_op = timing.per(operations / 1e9);
            let rmse_by_reference_x100: Vec<f64> = references
                .iter()
                .map(|(r, _)| 100.0 * image.rmse(r))
                .collect();
            let (_, rmse_uncertainty_x100) = mean_and_deviation(&rmse_by_reference_x100);
            rows.push(Row {
                series: series_name,
                method: series.method(),
                diffuse: series.diffuse(),
                window,
                bands,
                timing,
                repeats,
                sh_time: timing.minus(&baseline),
                ps_per_op: per_op.into(),
                error: image.error(&reference),
                rmse_uncertainty_x100,
                rmse_by_reference_x100,
                ops: ops.product,
                ops_per_pixel,
                compiled,
            });
        }
        let eq5_over_eq11_time = self.paired_ratio(
            scene,
            &samples,
            &rows,
            (Series::product(Method::Eq5), Series::product(Method::Eq11)),
        )?;
        let lights_over_eq11_rot = self.paired_ratio(
            scene,
            &samples,
            &rows,
            (Series::Lights, Series::product(Method::Eq11Rot)),
        )?;
        let measured = SceneResults {
            scene: scene.name.clone(),
            lights: scene.lights.len(),
            environment: scene.environment.as_ref().map(|e| e.file.clone()),
            visibility: scene.cone.map_or("no visibility".to_string(), |c| {
                format!("visibility n·ω > {c}")
            }),
            reference_file,
            reference_samples_per_light: reference_strata(scene.lights.len()).pow(2),
            baseline,
            ratio: eq5_over_eq11(&rows, eq5_over_eq11_time, options.triple, || {
                let count = |t| (t, shader::eq5_ops(PAPER_BANDS, t).total());
                let by_triple = || TripleProduct::ALL.map(count).to_vec();
                self.eq5_ops.get_or_init(by_triple).clone()
            }),
            orderings: orderings(&rows),
            lights_over_eq11_rot,
            time_per_op: time_per_op(&rows),
            covered_pixels: samples.pixels.len(),
            rows,
        };
        Ok((measured, reference, samples))
    }

    /// `kernel`'s shader for `scene`, generated once for every scene alike.
    fn shader(&self, scene: &Scene, kernel: Kernel) -> Result<Rc<shader::Shader>> {
        let key = (kernel, scene.cone, scene.environment.is_some());
        if let Some(shader) = self.shaders.borrow().get(&key) {
            return Ok(shader.clone());
        }
        let shader = Rc::new(kernel.shader(scene, self.triple)?);
        self.shaders.borrow_mut().insert(key, shader.clone());
        Ok(shader)
    }

    /// One untimed render of `kernel`.
    fn image(&self, scene: &Scene, kernel: &Kernel) -> Result<Image> {
        let shader = self.shader(scene, *kernel)?;
        let (image, _) = self.dispatch(scene, &shader.wgsl, 0, 0, 1)?;
        Ok(image)
    }

    /// The reference of `scene` for `seed`, from the cache file under `out`
    /// when present, and that file's name.
    fn reference(&self, scene: &Scene, seed: u32) -> Result<(Image, String)> {
        let strata = reference_strata(scene.lights.len());
        let key = format!(
            "{}|{}x{}|seed {seed}|strata {strata}",
            serde_json::to_string(scene).expect("scene serialises"),
            self.width,
            self.height
        );
        let name = format!("reference-{:016x}.bin", fnv1a(key.as_bytes()));
        let path = self.out.join(&name);
        if let Ok(bytes) = std::fs::read(&path)
            && let Ok(image) = Image::from_bytes(self.width, self.height, &bytes)
        {
            return Ok((image, name));
        }
        let shader = self.shader(scene, Kernel::Reference)?;
        let iterations_per_light = 1 + strata + strata * strata;
        let chunk = (LOOP_ITERATIONS_PER_DISPATCH / iterations_per_light).max(1) as usize;
        // Chunks of lights, then the environment alone: each its own
        // dispatch, with its own jitter.
        let mut parts: Vec<Scene> = scene
            .lights
            .chunks(chunk)
            .map(|lights| Scene {
                lights: lights.to_vec(),
                environment: None,
                ..scene.clone()
            })
            .collect();
        if scene.environment.is_some() {
            parts.push(Scene {
                lights: Vec::new(),
                ..scene.clone()
            });
        }
        let mut image: Option<Image> = None;
        for (k, part) in (0u32..).zip(&parts) {
            let seed = seed.wrapping_add(k.wrapping_mul(0x9e37_79b9));
            let (rendered, _) = self.dispatch(part, &shader.wgsl, seed, strata, 1)?;
            image = Some(match image {
                None => rendered,
                Some(sum) => sum.plus(&rendered),
            });
        }
        let image = match image {
            Some(image) => image,
            None => self.dispatch(scene, &shader.wgsl, seed, strata, 1)?.0,
        };
        write_output(&path, &image.to_bytes())?;
        Ok((image, name))
    }

    /// Fig. 5: images of both diffuse paths and their RMSE, at each of the
    /// ringing band counts under each window of `options`.
    fn ringing(
        &self,
        options: &Options,
        progress: &Progress,
        files: &mut Vec<(String, Vec<u8>)>,
    ) -> Result<Vec<Ringing>> {
        let scene = Scene::ringing();
        progress.step("ringing reference");
        let (reference, _) = self.reference(&scene, options.seed)?;
        files.push(("ringing-reference.png".to_string(), reference.to_png()?));
        let mut out = Vec::new();
        for window in options.rendered_windows() {
            for bands in options.ringing_bands() {
                let mut measured = Vec::new();
                for (diffuse, name) in [
                    (Diffuse::IrradianceMap, "irrmap"),
                    (Diffuse::FromProduct, "product"),
                ] {
                    let name =
                        file_stem(&format!("ringing-{}-{bands}", windowed(name, window))) + ".png";
                    progress.step(&name);
                    let series = Series::PerChannel {
                        method: Method::Eq11,
                        diffuse,
                    };
                    let kernel = Kernel::Shading {
                        series,
                        bands,
                        window,
                    };
                    let image = self.image(&scene, &kernel)?;
                    files.push((name, image.to_png()?));
                    measured.push(image.error(&reference));
                }
                out.push(Ringing {
                    bands,
                    window,
                    irradiance_map: measured[0],
                    from_product: measured[1],
                });
            }
        }
        Ok(out)
    }
}

/// `name` under `window`: itself, or `eq11+hann:9` for a windowed series.
fn windowed(name: &str, window: Window) -> String {
    match window.is_none() {
        true => name.to_string(),
        false => format!("{name}+{window}"),
    }
}

/// `name` with every character but letters, digits, `-` and `+` made `-`,
/// for a file name.
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '-' | '+' => c,
            _ => '-',
        })
        .collect()
}

/// 64-bit FNV-1a: a cache key stable across runs and Rust versions.
pub(super) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// An indicatif bar, or nothing at all.
struct Progress(indicatif::ProgressBar);

impl Progress {
    fn new(visible: bool, steps: u64) -> Progress {
        let bar = if visible {
            let bar = indicatif::ProgressBar::new(steps);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {elapsed} {msg}")
                    .expect("valid progress template"),
            );
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        Progress(bar)
    }

    /// Marks the previous step done and names the next.
    fn step(&self, name: &str) {
        if !self.0.message().is_empty() {
            self.0.inc(1);
        }
        self.0.set_message(name.to_string());
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_estimate_takes_the_median() {
        assert_eq!(Estimate::of(&[5.0, 1.0, 3.0, 2.0, 4.0]).median_ms, 3.0);
        assert_eq!(Estimate::of(&[1.0, 2.0]).median_ms, 1.5);
    }

    #[test]
    fn the_reference_gives_fewer_strata_to_many_lights_within_the_loop_limit() {
        assert_eq!(reference_strata(3), REFERENCE_STRATA);
        assert_eq!(reference_strata(100), 17);
        assert_eq!(reference_strata(10_000), MIN_REFERENCE_STRATA);
        for lights in [1, 3, 7, 100, 10_000] {
            let strata = reference_strata(lights);
            let chunk = (LOOP_ITERATIONS_PER_DISPATCH / (1 + strata + strata * strata)).max(1);
            assert!(chunk * (1 + strata + strata * strata) <= LOOP_ITERATIONS_PER_DISPATCH);
        }
    }

    #[test]
    fn fnv1a_matches_the_published_vector() {
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn series_names() {
        assert_eq!(
            Series::product(Method::Eq10L3).name(),
            Method::Eq10L3.name()
        );
        assert_eq!(Series::TRADITIONAL.name(), "eq5+irrmap");
        assert_eq!(Series::Lights.name(), "lights");
        assert_eq!(Series::all().len(), Method::ALL.len() + 2);
    }
}
