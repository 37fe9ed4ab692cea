//! `shgen bench`: renders a built-in analytic scene with every product
//! method, times it on the GPU and measures its error against a
//! Monte Carlo reference, as in the paper's Tables 1 and 2.
//!
//! Each kernel ray-casts one pixel per invocation and shades it without
//! visibility by calling the generated functions. A per-channel series
//! projects each light by `cap_zh` and `zh_rotate` and calls the magenta
//! path's `shade` of its method once per colour channel; the light list
//! calls `shading_point` once and `sphere_light` per light.

mod bytes;
mod compare;
mod history;
mod image;
mod options;
mod paired;
mod progress;
mod renderer;
mod report;
mod results;
mod scene;
mod series;
mod shader;
mod stats;
mod summary;
mod timing;

use std::path::{Path, PathBuf};

use crate::bands::Bands;
use crate::brackets::Window;
use crate::error::{Error, Result};
use crate::isa::{Driver, Target};
use crate::methods::Method;
use crate::output::write_outputs;
use crate::report::BandError;

pub use compare::{
    Change, Compared, Comparison, Figures, compare, markdown as comparison_markdown,
};
pub use history::{BetweenRuns, HISTORY_RUNS, History, SCENE_DEGREES, Spread, default_history};
pub(crate) use image::{encode_png, srgb_byte};
pub use options::{
    DEFAULT_HEIGHT, DEFAULT_OUT, DEFAULT_REFERENCES, DEFAULT_SEED, DEFAULT_TIME_LIMIT,
    DEFAULT_WIDTH, DEFAULT_WINDOWS, MAX_SLOW_DOWN, Options, RESOLUTION_X100,
    RESOLVED_STANDARD_ERRORS, SlowDown, max_pixels, max_side,
};
pub use paired::BLOCKS;
use paired::PairedTiming;
use progress::Progress;
use renderer::Renderer;
pub use renderer::{REFERENCE_STRATA, reference_strata};
pub use report::markdown;
pub use results::{
    AcrossScenes, Host, ImageError, LP_NUM_THREADS, Ordering, Paired, Ratio, ReferenceCheck,
    Results, Ringing, Row, SceneResults, TRACKS_WITHIN, TimePerOp,
};
pub use scene::{Light, Material, Scene, Sphere, TableScene};
pub use series::{Diffuse, Series};
pub use stats::{Difference, Estimate, Ratio as TimeRatio};

use shader::Kernel;
use timing::Samples;

/// Untimed dispatches of a shading pass before it is timed.
pub const WARM_UP_RUNS: u32 = 1;
/// The most timed dispatches of one shading pass.
pub const MAX_RUNS: usize = 100;

/// Band count of the ringing case (Fig. 5) and of the eq5/eq11 ratio (Table 2).
pub const PAPER_BANDS: Bands = Bands::of(9);

/// Table 2: Eq. 5 over Eq. 11 at 9 bands, 836.34 ms / 6.09 ms.
pub const PAPER_RATIO: f64 = 836.34 / 6.09;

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

/// A finished run: its results, and the files it writes into `options.out`.
pub struct Run {
    pub results: Results,
    /// results.json, results.csv, results.md, speed_vs_error.svg and the
    /// images, by name.
    pub files: Vec<(String, Vec<u8>)>,
    /// The machine's history with this run added, written after the files.
    pub history: Option<History>,
}

impl Run {
    /// Writes every file into `out`, all or none, then the history.
    pub fn write(&self, out: &Path) -> Result<()> {
        let paths: Vec<(PathBuf, &[u8])> = self
            .files
            .iter()
            .map(|(name, bytes)| (out.join(name), bytes.as_slice()))
            .collect();
        write_outputs(&paths)?;
        self.history.as_ref().map_or(Ok(()), History::write)
    }
}

/// Runs the benchmark; nothing is written but the reference cache in
/// `options.out` until [`Run::write`], so that a caller can print first.
pub fn run(options: &Options) -> Result<Run> {
    options.check()?;
    let earlier = options
        .compare
        .as_deref()
        .map(|folder| Figures::read(folder, "--compare"))
        .transpose()?;
    let mut history = options.history.as_deref().map(History::read).transpose()?;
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
    let sampled: Vec<(Scene, Samples)> = options
        .scenes
        .iter()
        .map(|scene| Ok((scene.clone(), renderer.gbuffer(scene)?)))
        .collect::<Result<_>>()?;
    let mut paired = PairedTiming::start(&renderer, options, &sampled, per_scene)?;
    let mut scenes = Vec::with_capacity(options.scenes.len());
    let mut first_reference = None;
    for (scene, samples) in &sampled {
        let mut stepped = || paired.step();
        let (measured, reference) = renderer.scene(
            scene,
            samples,
            options,
            &reference_seeds,
            &progress,
            &mut files,
            &mut stepped,
        )?;
        first_reference.get_or_insert(reference);
        scenes.push(measured);
    }
    let machine = results::Machine::here(gpu.adapter_name());
    let mut figures = paired.finish()?;
    if let Some(history) = &mut history {
        history.add_and_widen(&machine, &options.setup(), &options.scenes, &mut figures);
    }
    for (index, figures) in figures {
        renderer.paired(&mut scenes[index], figures, options.triple);
    }
    let measured: Vec<(&Scene, &SceneResults, &Samples)> = sampled
        .iter()
        .zip(&scenes)
        .map(|((scene, samples), results)| (scene, results, samples))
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

    let mut results = Results {
        comparison: None,
        machine,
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
    results.comparison = earlier.map(|e| compare(&e, &Figures::of(&results, &options.out)));
    files.extend(report::files(&results)?);
    Ok(Run {
        results,
        files,
        history,
    })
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
