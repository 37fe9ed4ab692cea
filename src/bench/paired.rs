//! The ratios of two shading passes timed in turn, in blocks spread across
//! the whole run. lavapipe on a shared host is fast or slow by stretches of
//! tens of seconds to minutes (docs/bench.md, "From one run to the next"),
//! and a slow stretch slows eq5 more than eq11, so a run's mean ratio is
//! set by how much of it was slow. Blocks far apart in time find the
//! stretches where nothing else ran: each pass's floor, its fastest round,
//! is the same from one run to the next, and so is the ratio of the floors.
//! Each block times its pair in [`REPLICAS`] rounds back to back, and how
//! far the replicas' floors part gives the figures' intervals, which the
//! machine's history of runs widens ([`History`](super::History)).

use crate::brackets::Window;
use crate::error::Result;
use crate::methods::Method;

use super::options::Options;
use super::results::Paired;
use super::scene::Scene;
use super::series::Series;
use super::shader::Kernel;
use super::stats::{Block, Floors, REPLICAS};
use super::timing::{Samples, Subject};
use super::{PAPER_BANDS, Renderer};

/// Blocks per pair and run: the moments of the run at which the floor is
/// looked for.
pub const BLOCKS: usize = 20;

/// The pairs timed in turn: eq5 over eq11 (Table 2), and the light list
/// over per-channel eq11-rot.
fn pairs() -> [(Series, Series); 2] {
    [
        (Series::product(Method::Eq5), Series::product(Method::Eq11)),
        (Series::Lights, Series::product(Method::Eq11Rot)),
    ]
}

struct Pair<'s> {
    scene: usize,
    series: (Series, Series),
    subjects: [Subject<'s>; 2],
    /// Each block's replicas of both passes, per shading of the samples.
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
            let rounds = self.renderer.rounds(&pair.subjects, REPLICAS)?;
            pair.blocks.push(std::array::from_fn(|round| {
                [rounds[0][round], rounds[1][round]]
            }));
        }
        Ok(())
    }

    /// The blocks not yet run, then every pair's figures, by scene index.
    pub fn finish(mut self) -> Result<Vec<(usize, Paired)>> {
        while self.pairs.first().is_some_and(|p| p.blocks.len() < BLOCKS) {
            self.block()?;
        }
        let blocks: Vec<&[Block]> = self.pairs.iter().map(|p| p.blocks.as_slice()).collect();
        let floors = Floors::pooled(&blocks);
        Ok(self
            .pairs
            .into_iter()
            .zip(floors)
            .map(|(pair, floors)| {
                let paired = Paired {
                    numerator: pair.series.0.name(),
                    denominator: pair.series.1.name(),
                    bands: PAPER_BANDS.get(),
                    ratio: floors.ratio,
                    numerator_ms: floors.ms[0],
                    denominator_ms: floors.ms[1],
                    block_ms: pair.blocks,
                    within_run: [floors.ratio, floors.ms[0], floors.ms[1]].map(|f| f.uncertainty),
                    between_runs: None,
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
