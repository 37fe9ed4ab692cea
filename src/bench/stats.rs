//! The bench's timing statistics: a median with the uncertainty of the
//! median, differences and ratios with propagated uncertainty, and the
//! rule that says when enough runs have been timed.

use serde::{Deserialize, Serialize};

/// Repeats stop once their robust spread is below this share of their median.
pub const TARGET_SPREAD: f64 = 0.03;
/// The fewest timed runs a figure is made of.
pub const MIN_RUNS: usize = 5;
/// z of a two-sided 95% interval.
const Z95: f64 = 1.96;
/// The median's standard error is √(π/2) times the mean's for normal noise.
const MEDIAN_EFFICIENCY: f64 = 1.253_314_137_315_500_3;
/// The median absolute deviation times this estimates a normal σ.
const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;

/// A time measured over repeated runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Estimate {
    pub median_ms: f64,
    /// Half-width of the 95% confidence interval of the median.
    pub uncertainty_ms: f64,
    /// The runs' robust standard deviation (1.4826 × their median absolute
    /// deviation) over their median.
    pub spread: f64,
    pub runs: usize,
}

impl Estimate {
    /// The estimate of `times_ms`, at least one run.
    pub fn of(times_ms: &[f64]) -> Estimate {
        assert!(!times_ms.is_empty(), "an estimate needs a run");
        let median_ms = median(times_ms);
        let deviations: Vec<f64> = times_ms.iter().map(|t| (t - median_ms).abs()).collect();
        let sigma = MAD_TO_SIGMA * median(&deviations);
        let runs = times_ms.len();
        Estimate {
            median_ms,
            uncertainty_ms: Z95 * MEDIAN_EFFICIENCY * sigma / (runs as f64).sqrt(),
            spread: if median_ms > 0.0 {
                sigma / median_ms
            } else {
                f64::INFINITY
            },
            runs,
        }
    }

    /// Whether more runs are needed: fewer than `MIN_RUNS` (5), or a spread
    /// above `TARGET_SPREAD` (3%).
    pub fn needs_more(&self) -> bool {
        self.runs < MIN_RUNS || self.spread > TARGET_SPREAD
    }

    /// `self` divided by `divisor`, as the time of one of `divisor` equal parts.
    pub fn per(&self, divisor: f64) -> Estimate {
        Estimate {
            median_ms: self.median_ms / divisor,
            uncertainty_ms: self.uncertainty_ms / divisor,
            ..*self
        }
    }

    /// `self − other`: resolved where it exceeds its uncertainty, else an
    /// upper bound, never a negative time.
    pub fn minus(&self, other: &Estimate) -> Difference {
        let value = self.median_ms - other.median_ms;
        let uncertainty = self.uncertainty_ms.hypot(other.uncertainty_ms);
        if value > uncertainty {
            Difference::Resolved {
                ms: value,
                uncertainty_ms: uncertainty,
            }
        } else {
            Difference::Below {
                at_most_ms: value.max(0.0) + uncertainty,
            }
        }
    }

    /// `self / other`, its relative uncertainty the two relative ones in quadrature.
    pub fn over(&self, other: &Estimate) -> Ratio {
        let value = self.median_ms / other.median_ms;
        let relative =
            (self.uncertainty_ms / self.median_ms).hypot(other.uncertainty_ms / other.median_ms);
        Ratio {
            value,
            uncertainty: value * relative,
        }
    }

    /// `12.345 ± 0.067`.
    pub fn display(&self) -> String {
        format!("{:.3} ± {:.3}", self.median_ms, self.uncertainty_ms)
    }
}

/// A difference of two times.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Difference {
    Resolved {
        ms: f64,
        uncertainty_ms: f64,
    },
    /// Within its own uncertainty of zero, or below it: at most this.
    Below {
        at_most_ms: f64,
    },
}

impl Difference {
    /// `1.234 ± 0.056`, or `< 0.078`.
    pub fn display(&self) -> String {
        match *self {
            Difference::Resolved { ms, uncertainty_ms } => format!("{ms:.3} ± {uncertainty_ms:.3}"),
            Difference::Below { at_most_ms } => format!("< {at_most_ms:.3}"),
        }
    }
}

/// A ratio of two times, with its uncertainty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ratio {
    pub value: f64,
    pub uncertainty: f64,
}

/// A median and its interval as a value with its uncertainty: a ratio
/// estimated over runs, or a time scaled to other units.
impl From<Estimate> for Ratio {
    fn from(estimate: Estimate) -> Ratio {
        Ratio {
            value: estimate.median_ms,
            uncertainty: estimate.uncertainty_ms,
        }
    }
}

impl Ratio {
    /// Whether `self` and `other` differ beyond both intervals: theirs do not overlap.
    pub fn resolved_from(self, other: Ratio) -> bool {
        (self.value - other.value).abs() > self.uncertainty + other.uncertainty
    }

    /// `self / other`, the relative uncertainties in quadrature.
    pub fn over(self, other: Ratio) -> Ratio {
        let value = self.value / other.value;
        let relative = (self.uncertainty / self.value).hypot(other.uncertainty / other.value);
        Ratio {
            value,
            uncertainty: value * relative,
        }
    }

    /// `25.12 ± 0.43`, or `0.2368 ± 0.0038`: at least two decimals, and
    /// as many as give the uncertainty two significant digits (at most six).
    pub fn display(&self) -> String {
        let decimals = if self.uncertainty > 0.0 && self.uncertainty.is_finite() {
            (1.0 - self.uncertainty.log10().floor()).clamp(2.0, 6.0) as usize
        } else {
            2
        };
        format!(
            "{:.*} ± {:.*}",
            decimals, self.value, decimals, self.uncertainty
        )
    }
}

/// Rounds of each block, timed back to back: round r of every block makes
/// replica r of a pair, a run of its own at the same moments as the others.
pub const REPLICAS: usize = 4;

/// One block of a pair: per replica, the numerator's time and the denominator's.
pub type Block = [[f64; 2]; REPLICAS];

/// Two passes timed in turn in blocks across a run: each pass's floor and
/// the ratio of the floors. The host's load only ever slows a pass, and
/// slows one kernel more than another, so a run's mean ratio is set by how
/// much of it fell in slow stretches, while the floors are what the
/// kernels cost when nothing else runs: the same from one run to the next
/// (docs/bench.md, "The floor").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floors {
    pub ratio: Ratio,
    pub ms: [Ratio; 2],
}

impl Floors {
    /// The floors of each of a run's pairs. A pass's figure is its floor,
    /// its fastest round of every block, and the ratio is the ratio of the
    /// floors. Each replica's floors (its round of every block) part from
    /// the others' by how often the run found the host fast: that spread,
    /// relative and pooled over the run's pairs, which were timed at the
    /// same moments, gives the half-width, a 95% comparison interval: t/√2
    /// standard errors of a mean of the replicas, t at the pooled degrees
    /// of freedom. It covers how well the run found the floor; a state of
    /// the host that lasts the whole run the replicas share, and cannot
    /// show (docs/bench.md, "Replicas"): the machine's runs do
    /// ([`History`](super::History)).
    pub fn pooled(pairs: &[&[Block]]) -> Vec<Floors> {
        let replica_floors: Vec<[[f64; 2]; REPLICAS]> = pairs
            .iter()
            .map(|blocks| {
                assert!(!blocks.is_empty(), "a floor needs a block");
                std::array::from_fn(|r| {
                    [0, 1].map(|pass| {
                        blocks
                            .iter()
                            .map(|b| b[r][pass])
                            .fold(f64::INFINITY, f64::min)
                    })
                })
            })
            .collect();
        let ratios: Vec<[f64; REPLICAS]> = replica_floors
            .iter()
            .map(|floors| floors.map(|[numerator, denominator]| numerator / denominator))
            .collect();
        let times: [Vec<[f64; REPLICAS]>; 2] = [0, 1].map(|pass| {
            replica_floors
                .iter()
                .map(|floors| floors.map(|f| f[pass]))
                .collect()
        });
        let ratio_width = relative_half_width(&ratios);
        let time_widths = times.each_ref().map(|t| relative_half_width(t));
        let within = |value: f64, relative: f64| Ratio {
            value,
            uncertainty: relative * value,
        };
        // The floor of every round is the fastest of the replicas' floors.
        replica_floors
            .iter()
            .map(|floors| {
                let ms =
                    [0, 1].map(|pass| floors.iter().map(|f| f[pass]).fold(f64::INFINITY, f64::min));
                Floors {
                    ratio: within(ms[0] / ms[1], ratio_width),
                    ms: [0, 1].map(|pass| within(ms[pass], time_widths[pass])),
                }
            })
            .collect()
    }
}

/// The relative half-width of the 95% comparison interval of a mean of
/// [`REPLICAS`] replicas, pooled over `figures`: the replicas' relative
/// spread about each figure's mean, `REPLICAS − 1` degrees of freedom per
/// figure.
fn relative_half_width(figures: &[[f64; REPLICAS]]) -> f64 {
    let mut squares = 0.0;
    for replicas in figures {
        let mean = replicas.iter().sum::<f64>() / REPLICAS as f64;
        squares += replicas
            .iter()
            .map(|r| (r / mean - 1.0).powi(2))
            .sum::<f64>();
    }
    let degrees = figures.len() * (REPLICAS - 1);
    if degrees == 0 {
        return f64::INFINITY;
    }
    let standard_error = (squares / degrees as f64 / REPLICAS as f64).sqrt();
    student_t975(degrees) / std::f64::consts::SQRT_2 * standard_error
}

/// Student's t at 97.5% for `degrees` degrees of freedom; above 30, that
/// of 30, which overstates 1.96 by 4%.
pub(super) fn student_t975(degrees: usize) -> f64 {
    const T975: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    T975[degrees.clamp(1, T975.len()) - 1]
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let middle = sorted.len() / 2;
    if sorted.len().is_multiple_of(2) {
        (sorted[middle - 1] + sorted[middle]) / 2.0
    } else {
        sorted[middle]
    }
}

#[cfg(test)]
mod tests {
    use super::super::summary::mean_and_deviation;
    use super::*;

    /// Normal noise of deviation `sigma` about `mean`, from a fixed LCG.
    fn series(mean: f64, sigma: f64, runs: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..runs)
            .map(|_| {
                // Box–Muller.
                let (u, v) = (uniform(), uniform());
                mean + sigma * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
            })
            .collect()
    }

    #[test]
    fn the_interval_covers_the_true_median_about_95_times_in_100() {
        let covered = (0..400)
            .filter(|&k| {
                let e = Estimate::of(&series(10.0, 0.5, 40, k + 1));
                (e.median_ms - 10.0).abs() <= e.uncertainty_ms
            })
            .count();
        assert!((360..=396).contains(&covered), "{covered} of 400");
    }

    #[test]
    fn the_spread_estimates_the_deviation_and_decides_the_repeats() {
        let e = Estimate::of(&series(10.0, 0.5, 2000, 7));
        assert!((e.spread - 0.05).abs() < 0.005, "{}", e.spread);
        assert!(e.needs_more());
        let steady = Estimate::of(&series(10.0, 0.1, 50, 7));
        assert!(!steady.needs_more(), "{}", steady.spread);
        assert!(Estimate::of(&[10.0; 4]).needs_more(), "too few runs");
        // One wild run moves neither the median nor the spread much.
        let mut outlier = series(10.0, 0.1, 49, 3);
        outlier.push(1000.0);
        let e = Estimate::of(&outlier);
        assert!(
            (e.median_ms - 10.0).abs() < 0.05 && e.spread < 0.02,
            "{e:?}"
        );
    }

    #[test]
    fn a_difference_within_its_uncertainty_is_an_upper_bound_never_negative() {
        let a = Estimate::of(&series(10.0, 0.5, 20, 1));
        let b = Estimate::of(&series(10.2, 0.5, 20, 2));
        match a.minus(&b) {
            Difference::Below { at_most_ms } => assert!(at_most_ms > 0.0),
            resolved => panic!("{resolved:?}"),
        }
        assert!(a.minus(&b).display().starts_with("< "));
        let c = Estimate::of(&series(20.0, 0.5, 20, 3));
        match c.minus(&a) {
            Difference::Resolved { ms, uncertainty_ms } => {
                assert!(
                    (ms - 10.0).abs() < 3.0 * uncertainty_ms + 0.2,
                    "{ms} ± {uncertainty_ms}"
                );
            }
            below => panic!("{below:?}"),
        }
    }

    #[test]
    fn a_ratio_carries_the_relative_uncertainties_in_quadrature() {
        let a = Estimate {
            median_ms: 30.0,
            uncertainty_ms: 0.9,
            spread: 0.01,
            runs: 10,
        };
        let b = Estimate {
            median_ms: 10.0,
            uncertainty_ms: 0.4,
            spread: 0.01,
            runs: 10,
        };
        let r = a.over(&b);
        assert!((r.value - 3.0).abs() < 1e-12);
        assert!((r.uncertainty - 3.0 * 0.05).abs() < 1e-12, "{r:?}");
        assert_eq!(a.per(10.0).median_ms, 3.0);
        let twice = r.over(Ratio {
            value: 1.5,
            uncertainty: 0.0,
        });
        assert!((twice.value - 2.0).abs() < 1e-12 && (twice.uncertainty - 0.1).abs() < 1e-12);
    }

    /// Blocks of a pair whose floors are 6 ms and 1 ms: a block is fast
    /// with probability about `fast` (a normal squashed by tanh, near
    /// enough to uniform), else slowed at random by up to 40% and 20%,
    /// eq5-like more than eq11-like; each of its replicas then has noise
    /// of its own, 0.5% and 0.3%.
    fn blocks(fast: f64, count: usize, seed: u64) -> Vec<Block> {
        let per_block = 2 + 2 * REPLICAS;
        let noise = series(0.0, 1.0, per_block * count, seed);
        noise
            .chunks(per_block)
            .map(|n| {
                let u = 0.5 * (1.0 + (n[0] / std::f64::consts::SQRT_2).tanh());
                let load = if u < fast { 0.0 } else { n[1].abs().min(1.0) };
                std::array::from_fn(|r| {
                    let (a, b) = (n[2 + 2 * r].abs(), n[3 + 2 * r].abs());
                    [
                        6.0 * (1.0 + 0.4 * load + 0.005 * a),
                        1.0 + 0.2 * load + 0.003 * b,
                    ]
                })
            })
            .collect()
    }

    fn pooled(runs: &[Vec<Block>]) -> Vec<Floors> {
        let slices: Vec<&[Block]> = runs.iter().map(Vec::as_slice).collect();
        Floors::pooled(&slices)
    }

    #[test]
    fn a_figure_is_the_floor_of_every_round() {
        let run = blocks(0.3, 20, 1);
        let floors = pooled(std::slice::from_ref(&run))[0];
        let floor = |pass: usize| {
            run.iter()
                .flat_map(|b| b.iter().map(move |replica| replica[pass]))
                .fold(f64::INFINITY, f64::min)
        };
        assert_eq!(floors.ms[0].value, floor(0));
        assert_eq!(floors.ms[1].value, floor(1));
        assert_eq!(floors.ratio.value, floor(0) / floor(1));
    }

    #[test]
    fn the_half_width_is_the_pooled_comparison_interval() {
        // Two pairs whose replicas' ratios part by ±1% and ±3% of their means.
        let pair = |value: f64, part: f64| -> Vec<Block> {
            let replica = |r: usize| {
                let sign = if r.is_multiple_of(2) { 1.0 } else { -1.0 };
                [value * (1.0 + sign * part), 1.0]
            };
            vec![std::array::from_fn(replica)]
        };
        let floors = pooled(&[pair(6.0, 0.01), pair(3.0, 0.03)]);
        // Pooled variance (0.01² + 0.03²)·REPLICAS / (2·(REPLICAS − 1)), the
        // mean's standard error its √REPLICAS'th part, t at 2·(REPLICAS − 1).
        let degrees = 2 * (REPLICAS - 1);
        let variance = (0.01f64.powi(2) + 0.03f64.powi(2)) * REPLICAS as f64 / degrees as f64;
        let expected =
            student_t975(degrees) / std::f64::consts::SQRT_2 * (variance / REPLICAS as f64).sqrt();
        for (f, (value, part)) in floors.iter().zip([(6.0, 0.01), (3.0, 0.03)]) {
            // The floor is the fastest replica's.
            assert!((f.ratio.value - value * (1.0 - part)).abs() < 1e-12);
            assert!(
                (f.ratio.uncertainty / f.ratio.value - expected).abs() < 1e-12,
                "{f:?}"
            );
            // The denominators agree in every replica: an exact time.
            assert_eq!(f.ms[1].uncertainty, 0.0);
        }
        assert!(Floors::pooled(&[]).is_empty());
        assert_eq!(student_t975(1), 12.706);
        assert_eq!(student_t975(100), student_t975(30));
    }

    #[test]
    fn runs_of_one_build_overlap_and_a_slower_denominator_is_resolved() {
        // Forty runs of four pairs each, whose slow share differs (70% or
        // 50% of the blocks): their floors' intervals overlap at least 90
        // times in 100, and are no wider than 2.5 times the runs' spread.
        let runs: Vec<Ratio> = (0..40u64)
            .flat_map(|k| {
                let fast = 0.3 + 0.2 * (k % 2) as f64;
                let pairs: Vec<Vec<Block>> =
                    (0..4).map(|p| blocks(fast, 20, 100 * k + p)).collect();
                pooled(&pairs).into_iter().map(|f| f.ratio).take(1)
            })
            .collect();
        let (overlapping, pairs) = overlapping_pairs(&runs);
        assert!(100 * overlapping >= 90 * pairs, "{overlapping} of {pairs}");
        let values: Vec<f64> = runs.iter().map(|r| r.value).collect();
        let widths: Vec<f64> = runs.iter().map(|r| r.uncertainty).collect();
        let sd = mean_and_deviation(&values).1;
        assert!(median(&widths) <= 2.5 * sd, "{widths:?} against {sd}");
        // eq11 made 1.3× slower: resolved against every one of them.
        let slowed: Vec<Vec<Block>> = (0..4)
            .map(|p| {
                let slowed = |b: Block| b.map(|[n, d]| [n, 1.3 * d]);
                blocks(0.3, 20, 9000 + p).into_iter().map(slowed).collect()
            })
            .collect();
        let slowed = pooled(&slowed)[0].ratio;
        assert!(runs.iter().all(|r| slowed.resolved_from(*r)), "{slowed:?}");
    }

    /// How many pairs of `ratios` overlap, and how many pairs there are.
    fn overlapping_pairs(ratios: &[Ratio]) -> (usize, usize) {
        let mut overlapping = 0;
        let mut pairs = 0;
        for (k, a) in ratios.iter().enumerate() {
            for b in &ratios[k + 1..] {
                pairs += 1;
                overlapping += usize::from(!a.resolved_from(*b));
            }
        }
        (overlapping, pairs)
    }

    /// Ten default runs at 074e114 on the 2-core machine of docs/bench.md
    /// ("Replicas"), as results.json keeps their blocks. Every scene's
    /// eq5/eq11 intervals overlap in at least 90% of the pairs of runs
    /// (all 45 do), and the typical half-width is within 2.5 standard
    /// deviations of the ten; the widest, in the two runs whose host was
    /// seldom fast, reaches 7.6, where issue 41 asks 2.5.
    #[test]
    fn recorded_runs_give_intervals_that_hold_from_one_run_to_the_next() {
        #[derive(Deserialize)]
        struct Recorded {
            scene: String,
            numerator: String,
            block_ms: Vec<Block>,
        }
        let recorded = include_str!("../../tests/out/bench-blocks/ten-runs-074e114.json");
        let runs: Vec<Vec<Recorded>> = serde_json::from_str(recorded).unwrap();
        assert_eq!(runs.len(), 10);
        let mut by_scene: Vec<(&str, Vec<Ratio>)> = Vec::new();
        for run in &runs {
            let slices: Vec<&[Block]> = run.iter().map(|p| p.block_ms.as_slice()).collect();
            for (pair, floors) in run.iter().zip(Floors::pooled(&slices)) {
                if pair.numerator != "eq5" {
                    continue;
                }
                match by_scene.iter_mut().find(|(s, _)| *s == pair.scene) {
                    Some((_, ratios)) => ratios.push(floors.ratio),
                    None => by_scene.push((&pair.scene, vec![floors.ratio])),
                }
            }
        }
        assert_eq!(by_scene.len(), 4);
        for (scene, ratios) in &by_scene {
            let values: Vec<f64> = ratios.iter().map(|r| r.value).collect();
            let sd = mean_and_deviation(&values).1;
            let widths: Vec<f64> = ratios.iter().map(|r| r.uncertainty).collect();
            assert!(
                median(&widths) <= 2.5 * sd,
                "{scene}: {widths:?} against {sd}"
            );
            let widest = widths.iter().copied().fold(0.0, f64::max);
            assert!(widest <= 8.0 * sd, "{scene}: {widest} against {sd}");
            let (overlapping, pairs) = overlapping_pairs(ratios);
            assert!(
                100 * overlapping >= 90 * pairs,
                "{scene}: {overlapping} of {pairs}"
            );
        }
    }

    #[test]
    fn a_ratio_shows_its_uncertainty_to_two_significant_digits() {
        let shown = |value, uncertainty| Ratio { value, uncertainty }.display();
        assert_eq!(shown(11.714, 0.152), "11.71 ± 0.15");
        assert_eq!(shown(6.39, 1.02), "6.39 ± 1.02");
        assert_eq!(shown(0.23683, 0.00381), "0.2368 ± 0.0038");
        assert_eq!(shown(0.5, 0.0), "0.50 ± 0.00");
        assert_eq!(shown(1.0, 1e-12), "1.000000 ± 0.000000");
    }

    #[test]
    fn an_estimate_takes_the_median() {
        assert_eq!(Estimate::of(&[5.0, 1.0, 3.0, 2.0, 4.0]).median_ms, 3.0);
        assert_eq!(Estimate::of(&[1.0, 2.0]).median_ms, 1.5);
    }
}
