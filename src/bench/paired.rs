//! The ratios of two shading passes timed in turn, in blocks spread across
//! the whole run. lavapipe on a shared host is fast or slow by stretches of
//! tens of seconds (docs/bench.md, "From one run to the next"), the same
//! for every round within a stretch, so an interval from one stretch's
//! rounds does not hold for another run. Blocks far apart in time sample
//! different stretches, and the spread between blocks, pooled over every
//! pair of the run, gives the interval.

use crate::brackets::Window;
use crate::error::Result;
use crate::methods::Method;

use super::options::Options;
use super::results::Paired;
use super::scene::Scene;
use super::series::Series;
use super::shader::Kernel;
use super::stats::{Estimate, Ratio};
use super::timing::{Samples, Subject};
use super::{PAPER_BANDS, Renderer};

/// Blocks per pair and run: the moments of the run whose machine states
/// the interval is made of. Their spread is pooled over the run's pairs:
/// 8 in a default run, so Student's t has 112 degrees of freedom.
pub const BLOCKS: usize = 15;
/// Rounds of each block, each timing both passes in turn.
const ROUNDS_PER_BLOCK: usize = 2;

/// The pairs timed in turn: eq5 over eq11 (Table 2), and the light list
/// over per-channel eq11-rot.
fn pairs() -> [(Series, Series); 2] {
    [
        (Series::product(Method::Eq5), Series::product(Method::Eq11)),
        (Series::Lights, Series::product(Method::Eq11Rot)),
    ]
}

/// One block: each pass's time per shading of the samples (the median of
/// the block's rounds), and the median of the rounds' ratios.
struct Block {
    ms: [f64; 2],
    ratio: f64,
}

struct Pair<'s> {
    scene: usize,
    series: (Series, Series),
    subjects: [Subject<'s>; 2],
    blocks: Vec<Block>,
}

/// Every pair of every scene, and when their blocks are due: block k after
/// k/[`BLOCKS`] of the run's steps.
pub(super) struct PairedTiming<'r, 's> {
    renderer: &'r Renderer<'r>,
    pairs: Vec<Pair<'s>>,
    steps: usize,
    stepped: usize,
}

impl<'r, 's> PairedTiming<'r, 's> {
    /// The pairs whose two series `options` shades at [`PAPER_BANDS`]
    /// without a window, each pass calibrated to its dispatch length; the
    /// first block runs now, the others over the next `steps` steps.
    pub fn start(
        renderer: &'r Renderer<'r>,
        options: &Options,
        scenes: &'s [(Scene, Samples)],
        steps: usize,
    ) -> Result<Self> {
        let mut pairs = Vec::new();
        // A GGX scene is the mixed scene's work with other constants in its
        // lobe: timing it again would lengthen the run and measure nothing new.
        let timed_scenes = scenes
            .iter()
            .enumerate()
            .filter(|(_, (s, _))| s.ggx.is_none());
        for (index, (scene, samples)) in timed_scenes {
            let shaded = options.shaded(scene);
            let timed = |s: Series| shaded.contains(&(s, PAPER_BANDS, Window::NONE));
            for (numerator, denominator) in pairs_of(timed) {
                let subject = |series| {
                    let kernel = Kernel::Shading {
                        series,
                        bands: PAPER_BANDS,
                        window: Window::NONE,
                    };
                    renderer.subject(scene, samples, &kernel)
                };
                pairs.push(Pair {
                    scene: index,
                    series: (numerator, denominator),
                    subjects: [subject(numerator)?, subject(denominator)?],
                    blocks: Vec::with_capacity(BLOCKS),
                });
            }
        }
        let mut timing = PairedTiming {
            renderer,
            pairs,
            steps: steps.max(1),
            stepped: 0,
        };
        timing.run_due()?;
        Ok(timing)
    }

    /// One more step of the run done: the blocks now due run.
    pub fn step(&mut self) -> Result<()> {
        self.stepped += 1;
        self.run_due()
    }

    fn run_due(&mut self) -> Result<()> {
        let done = self.pairs.first().map_or(BLOCKS, |p| p.blocks.len());
        if done < BLOCKS && done * self.steps <= self.stepped * BLOCKS {
            self.block()?;
        }
        Ok(())
    }

    /// One block of every pair.
    fn block(&mut self) -> Result<()> {
        for pair in &mut self.pairs {
            let rounds = self.renderer.rounds(&pair.subjects, ROUNDS_PER_BLOCK)?;
            let ratios: Vec<f64> = rounds[0]
                .iter()
                .zip(&rounds[1])
                .map(|(a, b)| a / b)
                .collect();
            let median = |times: &[f64]| Estimate::of(times).median_ms;
            pair.blocks.push(Block {
                ms: [median(&rounds[0]), median(&rounds[1])],
                ratio: median(&ratios),
            });
        }
        Ok(())
    }

    /// The blocks not yet run, then every pair's figures, by scene index:
    /// the ratios' interval from the spread pooled over every pair.
    pub fn finish(mut self) -> Result<Vec<(usize, Paired)>> {
        while self.pairs.first().is_some_and(|p| p.blocks.len() < BLOCKS) {
            self.block()?;
        }
        let block_ratios: Vec<Vec<f64>> = self
            .pairs
            .iter()
            .map(|pair| pair.blocks.iter().map(|b| b.ratio).collect())
            .collect();
        let slices: Vec<&[f64]> = block_ratios.iter().map(Vec::as_slice).collect();
        let ratios = Ratio::across_blocks_pooled(&slices);
        Ok(self
            .pairs
            .into_iter()
            .zip(ratios.into_iter().zip(block_ratios))
            .map(|(pair, (ratio, block_ratios))| {
                let across = |f: &dyn Fn(&Block) -> f64| {
                    Ratio::across_blocks(&pair.blocks.iter().map(f).collect::<Vec<_>>())
                };
                let paired = Paired {
                    numerator: pair.series.0.name(),
                    denominator: pair.series.1.name(),
                    bands: PAPER_BANDS.get(),
                    ratio,
                    numerator_ms: across(&|b| b.ms[0]),
                    denominator_ms: across(&|b| b.ms[1]),
                    block_ratios,
                };
                (pair.scene, paired)
            })
            .collect())
    }
}

/// The pairs of [`pairs`] whose two series are both `timed`.
fn pairs_of(timed: impl Fn(Series) -> bool) -> Vec<(Series, Series)> {
    pairs()
        .into_iter()
        .filter(|&(a, b)| timed(a) && timed(b))
        .collect()
}
