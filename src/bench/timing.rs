//! Timing the shading alone: the G-buffer, the shading pass timed until
//! steady, and the passes of several series timed in turn for their ratios.

use crate::brackets::Window;
use crate::error::Result;
use crate::gpu::{Job, Shader};
use crate::report::ShaderStatistics;

use super::image::Image;
use super::options::{GBUFFER_BYTES_PER_PIXEL, WORKGROUP_SIDE};
use super::shader::{self, Kernel};
use super::stats::Estimate;
use super::{
    AcrossScenes, MAX_RUNS, PAPER_BANDS, Renderer, Row, Scene, SceneResults, Series, TimeRatio,
    WARM_UP_RUNS,
};

/// One kernel's timed shading pass.
pub(super) struct Timed {
    pub image: Image,
    pub timing: Estimate,
    pub repeats: u32,
    pub ops: Option<shader::Ops>,
    pub compiled: Vec<ShaderStatistics>,
}

/// The covered pixels of a scene's G-buffer: three vec4 each, and the
/// pixel each came from.
pub(super) struct Samples {
    bytes: Vec<u8>,
    pub pixels: Vec<u32>,
}

/// A shading pass to time in [`Renderer::rounds`].
pub(super) struct Subject<'s> {
    scene: &'s Scene,
    samples: &'s Samples,
    wgsl: String,
    /// Shadings of the samples per dispatch, as its time is divided ...
    repeats: u32,
    /// ... and as dispatched: more under `--slow-down`.
    dispatched: u32,
}

/// Rounds of [`Renderer::across_scenes`], and the timed dispatches of each subject in a round.
const ROUNDS: usize = 12;
const RUNS_PER_ROUND: u32 = 2;

/// A timed dispatch should take at least this long: more repeats of the
/// shading lift it above lavapipe's noise. A batch of them stays within the
/// time limit, so `--time-limit 0` shades the samples once per dispatch.
const TARGET_DISPATCH_MS: f64 = 20.0;
/// The most repeats of the covered pixels in one dispatch.
const MAX_SHADING_REPEATS: u32 = 64;
/// The fewest repeats of a series under `--slow-down`.
const SLOWED_REPEATS: u32 = 10;
/// Dispatches are timed in batches of this many, until the spread is
/// small enough ([`stats::TARGET_SPREAD`]) or [`Options::time_limit`] has passed.
const BATCH_RUNS: u32 = 5;

/// The row of `series` at [`PAPER_BANDS`] without a window.
fn at_paper_bands(rows: &[Row], series: Series) -> Option<&Row> {
    rows.iter()
        .find(|r| r.bands == PAPER_BANDS && r.window.is_none() && r.series == series.name())
}

impl Renderer<'_> {
    /// `kernel`'s shading pass on `scene`, compiled and warm, with the
    /// repeats that make a dispatch [`TARGET_DISPATCH_MS`] long; and the
    /// first shading of each sample.
    fn calibrated<'s>(
        &self,
        scene: &'s Scene,
        samples: &'s Samples,
        kernel: &Kernel,
    ) -> Result<(Subject<'s>, Vec<u8>)> {
        let wgsl = self.shader(scene, *kernel)?.wgsl.clone();
        let (shaded, first) = self.shade_samples(scene, &wgsl, samples, 1, WARM_UP_RUNS + 1)?;
        let once = *first.last().expect("a timed run");
        let target_ms =
            TARGET_DISPATCH_MS.min(self.time_limit.as_secs_f64() * 1e3 / f64::from(BATCH_RUNS));
        let mut repeats =
            ((target_ms / once.max(1e-3)).ceil() as u32).clamp(1, MAX_SHADING_REPEATS);
        if self.slowed(kernel) {
            // Enough shadings that the factor is kept to a tenth.
            repeats = repeats.max(SLOWED_REPEATS);
        }
        let subject = Subject {
            scene,
            samples,
            wgsl,
            repeats,
            dispatched: self.dispatched_repeats(kernel, repeats),
        };
        Ok((subject, shaded))
    }

    /// The shadings a dispatch of `kernel` does for `repeats` timed ones:
    /// more for the series of `--slow-down`.
    fn dispatched_repeats(&self, kernel: &Kernel, repeats: u32) -> u32 {
        match self.slow_down {
            Some(slow) if self.slowed(kernel) => (f64::from(repeats) * slow.factor).round() as u32,
            _ => repeats,
        }
    }

    /// Whether `kernel` is the series of `--slow-down`.
    fn slowed(&self, kernel: &Kernel) -> bool {
        matches!((kernel, self.slow_down), (Kernel::Shading { series, .. }, Some(slow)) if *series == slow.series)
    }

    /// `kernel`'s shading pass on `scene`, as [`Renderer::rounds`] times it.
    pub(super) fn subject<'s>(
        &self,
        scene: &'s Scene,
        samples: &'s Samples,
        kernel: &Kernel,
    ) -> Result<Subject<'s>> {
        Ok(self.calibrated(scene, samples, kernel)?.0)
    }

    /// Each subject's shading pass timed in turn, `rounds` rounds of
    /// [`RUNS_PER_ROUND`] dispatches: per subject, each round's median per
    /// shading of its samples. A drift of the machine slower than a round
    /// falls on every subject alike, so ratios within a round keep still.
    pub(super) fn rounds(&self, subjects: &[Subject], rounds: usize) -> Result<Vec<Vec<f64>>> {
        let mut times = vec![Vec::with_capacity(rounds); subjects.len()];
        for _ in 0..rounds {
            for (subject, times) in subjects.iter().zip(&mut times) {
                let (_, runs) = self.shade_samples(
                    subject.scene,
                    &subject.wgsl,
                    subject.samples,
                    subject.dispatched,
                    RUNS_PER_ROUND,
                )?;
                times.push(Estimate::of(&runs).median_ms / f64::from(subject.repeats));
            }
        }
        Ok(times)
    }

    /// `series` at [`PAPER_BANDS`] in every scene of `measured`, timed in turn.
    pub(super) fn across_scenes(
        &self,
        measured: &[(&Scene, &SceneResults, &Samples)],
        series: Series,
    ) -> Result<Option<AcrossScenes>> {
        let mut subjects = Vec::new();
        for &(scene, results, samples) in measured {
            if at_paper_bands(&results.rows, series).is_none() {
                return Ok(None);
            }
            let kernel = Kernel::Shading {
                series,
                bands: PAPER_BANDS,
                window: Window::NONE,
            };
            subjects.push(self.subject(scene, samples, &kernel)?);
        }
        if subjects.len() < 2 {
            return Ok(None);
        }
        let rounds = self.rounds(&subjects, ROUNDS)?;
        let ns_per_pixel: Vec<(String, TimeRatio)> = measured
            .iter()
            .zip(&rounds)
            .map(|((scene, _, samples), times)| {
                let per_pixel: Vec<f64> = times
                    .iter()
                    .map(|ms| ms * 1e6 / samples.pixels.len() as f64)
                    .collect();
                let estimate = Estimate::of(&per_pixel);
                let time = TimeRatio::from(estimate);
                (scene.name.clone(), time)
            })
            .collect();
        let time = |(_, t): &&(String, TimeRatio)| t.value;
        let least = ns_per_pixel
            .iter()
            .min_by(|a, b| time(a).total_cmp(&time(b)));
        let most = ns_per_pixel
            .iter()
            .max_by(|a, b| time(a).total_cmp(&time(b)));
        let spread = most
            .expect("two scenes")
            .1
            .over(least.expect("two scenes").1);
        Ok(Some(AcrossScenes {
            series: series.name(),
            bands: PAPER_BANDS,
            ns_per_pixel,
            spread,
        }))
    }

    /// The G-buffer of `scene`, its covered pixels only.
    pub(super) fn gbuffer(&self, scene: &Scene) -> Result<Samples> {
        let shader = self.shader(scene, Kernel::Baseline)?;
        let inputs = scene.inputs(scene.frame_bytes(self.width, self.height, 0, 0, (0, 0)));
        let pixels = u64::from(self.width) * u64::from(self.height);
        let output = self.gpu.run(&Job {
            shader: Shader::Wgsl(&shader.wgsl),
            entry_point: "gbuffer",
            buffers: inputs.buffers(pixels * GBUFFER_BYTES_PER_PIXEL, None),
            workgroups: [
                self.width.div_ceil(WORKGROUP_SIDE),
                self.height.div_ceil(WORKGROUP_SIDE),
                1,
            ],
            repeats: 1,
        })?;
        let mut samples = Samples {
            bytes: Vec::new(),
            pixels: Vec::new(),
        };
        for (pixel, record) in (0u32..).zip(output.read_back[0].chunks_exact(48)) {
            let found = f32::from_le_bytes(record[28..32].try_into().expect("4 bytes"));
            if found > 0.0 {
                samples.bytes.extend_from_slice(record);
                samples.pixels.push(pixel);
            }
        }
        Ok(samples)
    }

    /// `repeats` times over, shades `samples` by `kernel`'s `shade_samples`,
    /// `runs` dispatches: the first shading of each sample and every time.
    pub(super) fn shade_samples(
        &self,
        scene: &Scene,
        wgsl: &str,
        samples: &Samples,
        repeats: u32,
        runs: u32,
    ) -> Result<(Vec<u8>, Vec<f64>)> {
        let count = samples.pixels.len() as u32;
        let inputs =
            scene.inputs(scene.frame_bytes(self.width, self.height, 0, 0, (count, repeats)));
        let slots = u64::from(count) * u64::from(repeats);
        let groups = slots.div_ceil(64).max(1) as u32;
        let columns = groups.min(65_535);
        let output = self.gpu.run(&Job {
            shader: Shader::Wgsl(wgsl),
            entry_point: "shade_samples",
            buffers: inputs.buffers(slots.max(1) * 16, Some(&samples.bytes)),
            workgroups: [columns, groups.div_ceil(columns), 1],
            repeats: runs,
        })?;
        let mut first = output.read_back.into_iter().next().expect("one output");
        first.truncate(count as usize * 16);
        Ok((first, output.times_ms))
    }

    /// `kernel`'s shading pass over `samples`: its image, its time (the
    /// median of dispatches timed until their spread is below 3% or the
    /// time limit passes, each shading the samples `repeats` times over),
    /// its op count and its compilers' statistics.
    pub(super) fn timed(&self, scene: &Scene, samples: &Samples, kernel: &Kernel) -> Result<Timed> {
        let (subject, shaded) = self.calibrated(scene, samples, kernel)?;
        let started = std::time::Instant::now();
        let mut times = Vec::new();
        let timing = loop {
            let (_, batch) = self.shade_samples(
                scene,
                &subject.wgsl,
                samples,
                subject.dispatched,
                BATCH_RUNS,
            )?;
            times.extend(batch);
            let estimate = Estimate::of(&times);
            if !estimate.needs_more()
                || started.elapsed() > self.time_limit
                || times.len() >= MAX_RUNS
            {
                break estimate.per(f64::from(subject.repeats));
            }
        };
        let mut pixels = vec![0u8; self.width as usize * self.height as usize * 16];
        for (&pixel, colour) in samples.pixels.iter().zip(shaded.chunks_exact(16)) {
            let at = pixel as usize * 16;
            pixels[at..at + 16].copy_from_slice(colour);
        }
        Ok(Timed {
            image: Image::from_bytes(self.width, self.height, &pixels)?,
            timing,
            repeats: subject.repeats,
            ops: self.shader(scene, *kernel)?.ops,
            compiled: self.statistics(&subject.wgsl)?,
        })
    }
}
