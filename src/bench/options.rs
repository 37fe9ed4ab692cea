//! What a run renders: its `Options`, their defaults, and the checks and
//! lists (the series, band counts and windows of each scene) they give.

use std::path::PathBuf;

use crate::bands::Bands;
use crate::brackets::Window;
use crate::error::{Error, Result};
use crate::gpu::{AdapterChoice, Gpu};
use crate::methods::{Method, TripleProduct};

use super::scene::{Scene, TableScene};
use super::series::Series;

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
    /// A known slowdown of one series, to check a comparison by.
    pub slow_down: Option<SlowDown>,
    /// An earlier run's folder, whose results.json the run is compared with.
    pub compare: Option<PathBuf>,
    /// The machine's history of runs (JSON Lines), read before the run and
    /// written with its files: how far the paired figures moved between
    /// its runs widens their intervals ([`History`](super::History)).
    /// None: the run's own intervals alone.
    pub history: Option<PathBuf>,
}

/// One series made slower on purpose: each dispatch shades its samples
/// `factor` times as often as its time is divided by, as a regression of
/// that series would.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlowDown {
    pub series: Series,
    pub factor: f64,
}

/// The largest `--slow-down` factor.
pub const MAX_SLOW_DOWN: f64 = 16.0;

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
            slow_down: None,
            compare: None,
            history: None,
        }
    }
}

/// The side of a workgroup's square of pixels, as the kernels dispatch them.
pub(super) const WORKGROUP_SIDE: u32 = 8;
/// The bytes a pixel takes in the largest buffer a run binds: the
/// G-buffer's three `vec4<f32>`.
pub(super) const GBUFFER_BYTES_PER_PIXEL: u64 = 48;

/// The largest image, in pixels, whose G-buffer fits wgpu's default
/// limits, which every adapter offers: one storage binding of at most 128
/// MiB, 2 796 202 pixels (2048 × 1365, say).
pub fn max_pixels() -> u64 {
    max_buffer_bytes() / GBUFFER_BYTES_PER_PIXEL
}

/// The most bytes of a buffer the kernels bind, by wgpu's default limits.
fn max_buffer_bytes() -> u64 {
    let limits = wgpu::Limits::default();
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
}

/// The longest side, in pixels: wgpu's default limit of 65535 workgroups a
/// dimension, 8 pixels each.
pub fn max_side() -> u32 {
    wgpu::Limits::default()
        .max_compute_workgroups_per_dimension
        .saturating_mul(WORKGROUP_SIDE)
}

impl Options {
    /// Checks the options before anything is opened or made: the image's
    /// size against [`max_pixels`] and [`max_side`], the output folder, the
    /// scenes, references and band counts.
    pub(super) fn check(&self) -> Result<()> {
        if self.width == 0 || self.height == 0 {
            return Err(Error::usage(format!(
                "the image must not be empty, got {}x{}",
                self.width, self.height
            )));
        }
        let pixels = u64::from(self.width) * u64::from(self.height);
        if pixels > max_pixels() || self.width.max(self.height) > max_side() {
            return Err(Error::usage(format!(
                "--width {} --height {}: the image may have at most {} pixels (its G-buffer, {GBUFFER_BYTES_PER_PIXEL} bytes a pixel, within wgpu's default limit of {} MiB a buffer) and {} on a side",
                self.width,
                self.height,
                max_pixels(),
                max_buffer_bytes() >> 20,
                max_side()
            )));
        }
        crate::output::check_output_folder(&self.out)?;
        if self.references == 0 {
            return Err(Error::usage("at least one reference is needed"));
        }
        if self.scenes.is_empty() {
            return Err(Error::usage("no scene to render"));
        }
        if let Some(SlowDown { series, factor }) = self.slow_down {
            if !self.series.contains(&series) {
                return Err(Error::usage(format!(
                    "--slow-down {}: not a series of this run",
                    series.name()
                )));
            }
            if !(1.0..=MAX_SLOW_DOWN).contains(&factor) {
                return Err(Error::usage(format!(
                    "--slow-down {}={factor}: the factor must be from 1 to {MAX_SLOW_DOWN}",
                    series.name()
                )));
            }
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
        Ok(())
    }

    /// Checks the options, creates `out` and opens the adapter.
    pub(super) fn open(&self) -> Result<Gpu> {
        self.check()?;
        std::fs::create_dir_all(&self.out)
            .map_err(|e| Error::usage(format!("cannot create {}: {e}", self.out.display())))?;
        // Every scene runs the same shaders: each is compiled once.
        Gpu::new(&self.adapter).map(Gpu::keeping_pipelines)
    }

    /// Every (series, bands) that runs on `scene`, band counts outer.
    /// Under a visibility cone, only the series that take one.
    /// The eq11 series comes again under each of `windows`.
    pub(super) fn shaded(&self, scene: &Scene) -> Vec<(Series, Bands, Window)> {
        let cone = scene.cone.is_some();
        let ggx = scene.ggx.is_some();
        // The windows scale the Phong lobe's ZH; a fixed GGX lobe has none.
        let windows = match ggx {
            true => vec![Window::NONE],
            false => self.rendered_windows(),
        };
        let all: Vec<(Series, Window)> = windows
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
                    .filter(move |(s, _)| {
                        s.supports(bands) && (!cone || s.takes_cone()) && s.shades_lobe(ggx)
                    })
                    .map(move |&(s, w)| (s, bands, w))
            })
            .collect()
    }

    /// What decides the paired timings besides the build: the image, the
    /// scenes, what else the run shades between the blocks, and a
    /// slow-down. Runs of one build and setup are repeats of each other.
    pub(super) fn setup(&self) -> String {
        let list = |items: Vec<String>| items.join(",");
        format!(
            "{}x{} scenes {} series {} bands {} windows {} references {} triple {} time-limit {}s slow-down {}",
            self.width,
            self.height,
            list(self.scenes.iter().map(|s| s.name.clone()).collect()),
            list(self.series.iter().map(Series::name).collect()),
            list(self.bands.iter().map(Bands::to_string).collect()),
            list(self.windows.iter().map(Window::to_string).collect()),
            self.references,
            self.triple.map_or("default", TripleProduct::name),
            self.time_limit.as_secs_f64(),
            self.slow_down.map_or("none".to_string(), |s| format!(
                "{}={}",
                s.series.name(),
                s.factor
            )),
        )
    }

    /// The band counts of the Fig. 5 case: those from 3, where the 3-band
    /// irradiance map is defined.
    pub(super) fn ringing_bands(&self) -> Vec<Bands> {
        self.bands
            .iter()
            .copied()
            .filter(|b| b.get() >= 3)
            .collect()
    }

    /// `none`, then each of `windows` once: what the series and the Fig. 5
    /// case are rendered under.
    pub(super) fn rendered_windows(&self) -> Vec<Window> {
        let mut windows = vec![Window::NONE];
        for &window in &self.windows {
            if !windows.contains(&window) {
                windows.push(window);
            }
        }
        windows
    }
}

/// How long one shading pass is timed at most by default ([`Options::time_limit`]).
pub const DEFAULT_TIME_LIMIT: std::time::Duration = std::time::Duration::from_millis(1000);
