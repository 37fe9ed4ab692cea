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
/// z of a two-sided 90% interval.
const Z90: f64 = 1.644_853_626_951_472;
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
    /// The mean of `blocks`, independent measurements of one figure, with
    /// the 90% interval of Student's t over their spread: another set of
    /// blocks of the same distribution gives an interval that overlaps it,
    /// the interval's job, about 98 times in 100.
    pub fn across_blocks(blocks: &[f64]) -> Ratio {
        assert!(blocks.len() >= 2, "a spread needs two blocks");
        let n = blocks.len() as f64;
        let mean = blocks.iter().sum::<f64>() / n;
        let variance = blocks.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (n - 1.0);
        Ratio {
            value: mean,
            uncertainty: student_t90(blocks.len() - 1) * (variance / n).sqrt(),
        }
    }

    /// The mean of each pair's `blocks`, with one relative spread pooled
    /// over every pair: the blocks of one moment were timed in the same
    /// machine state, which moves every ratio by about the same fraction,
    /// so each pair's few blocks alone under- or overstate a spread that
    /// all of them share (docs/bench.md, "Pooling the blocks' spread").
    pub fn across_blocks_pooled(pairs: &[&[f64]]) -> Vec<Ratio> {
        if pairs.is_empty() {
            return Vec::new();
        }
        let means: Vec<f64> = pairs
            .iter()
            .map(|blocks| blocks.iter().sum::<f64>() / blocks.len() as f64)
            .collect();
        let freedom: usize = pairs.iter().map(|blocks| blocks.len() - 1).sum();
        assert!(freedom >= 1, "a spread needs two blocks");
        let squares: f64 = pairs
            .iter()
            .zip(&means)
            .flat_map(|(blocks, mean)| blocks.iter().map(move |b| (b / mean - 1.0).powi(2)))
            .sum();
        let relative = (squares / freedom as f64).sqrt();
        pairs
            .iter()
            .zip(means)
            .map(|(blocks, mean)| Ratio {
                value: mean,
                uncertainty: student_t90(freedom) * mean * relative / (blocks.len() as f64).sqrt(),
            })
            .collect()
    }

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

    /// `25.12 ± 0.43`.
    pub fn display(&self) -> String {
        format!("{:.2} ± {:.2}", self.value, self.uncertainty)
    }
}

/// The two-sided 90% quantile of Student's t with `freedom` degrees of
/// freedom: the level of the blocks' intervals, which another run's must
/// overlap (docs/bench.md, "Why 90%").
fn student_t90(freedom: usize) -> f64 {
    const TABLE: [f64; 30] = [
        6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812, 1.796, 1.782, 1.771,
        1.761, 1.753, 1.746, 1.740, 1.734, 1.729, 1.725, 1.721, 1.717, 1.714, 1.711, 1.708, 1.706,
        1.703, 1.701, 1.699, 1.697,
    ];
    TABLE
        .get(freedom.wrapping_sub(1))
        .copied()
        .unwrap_or_else(|| {
            // Cornish–Fisher beyond the table: within 1e-3 of t from 31 on.
            let (z, v) = (Z90, freedom as f64);
            z + (z.powi(3) + z) / (4.0 * v)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
        })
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

    #[test]
    fn the_interval_over_blocks_covers_the_mean_about_90_times_in_100() {
        let covered = (0..1000)
            .filter(|&k| {
                let r = Ratio::across_blocks(&series(6.0, 0.4, 10, k + 1));
                (r.value - 6.0).abs() <= r.uncertainty
            })
            .count();
        assert!((870..=930).contains(&covered), "{covered} of 1000");
        // Two sets of blocks of one distribution seldom resolve apart: two
        // 90% intervals of known σ miss each other 2 times in 100.
        let apart = (0..500)
            .filter(|&k| {
                let a = Ratio::across_blocks(&series(6.0, 0.4, 10, 2 * k + 1));
                let b = Ratio::across_blocks(&series(6.0, 0.4, 10, 2 * k + 2));
                a.resolved_from(b)
            })
            .count();
        assert!(apart <= 20, "{apart} of 500");
        let slower = Ratio::across_blocks(&series(6.0 / 1.3, 0.4 / 1.3, 10, 9));
        assert!(slower.resolved_from(Ratio::across_blocks(&series(6.0, 0.4, 10, 10))));
    }

    #[test]
    fn pooling_gives_each_pair_the_shared_spread_and_its_own_mean() {
        let steady = series(6.0, 0.3, 10, 1);
        let lucky = [3.0, 3.001, 2.999, 3.0, 3.0, 3.001, 2.999, 3.0, 3.0, 3.0];
        let pooled = Ratio::across_blocks_pooled(&[&steady, &lucky]);
        let alone = Ratio::across_blocks(&lucky);
        assert_eq!(pooled[1].value, alone.value);
        assert!(
            pooled[1].uncertainty > 20.0 * alone.uncertainty,
            "{pooled:?}"
        );
        // Equal relative spreads: each pair's interval scales with its mean.
        let half: Vec<f64> = steady.iter().map(|x| x / 2.0).collect();
        let [a, b] = Ratio::across_blocks_pooled(&[&steady, &half])[..] else {
            unreachable!()
        };
        assert!((a.uncertainty - 2.0 * b.uncertainty).abs() < 1e-12);
        assert!((student_t90(112) - 1.6586).abs() < 1e-3 && student_t90(30) == 1.697);
        // Eight pairs of one relative spread: each interval covers its mean
        // about 90 times in 100.
        let covered: usize = (0..250)
            .map(|trial| {
                let pairs: Vec<Vec<f64>> = (1..=8)
                    .map(|k| series(k as f64, 0.05 * k as f64, 10, 8 * trial + k))
                    .collect();
                let slices: Vec<&[f64]> = pairs.iter().map(Vec::as_slice).collect();
                (1..=8)
                    .zip(Ratio::across_blocks_pooled(&slices))
                    .filter(|&(k, r)| (r.value - k as f64).abs() <= r.uncertainty)
                    .count()
            })
            .sum();
        assert!((1740..=1860).contains(&covered), "{covered} of 2000");
    }

    #[test]
    fn an_estimate_takes_the_median() {
        assert_eq!(Estimate::of(&[5.0, 1.0, 3.0, 2.0, 4.0]).median_ms, 3.0);
        assert_eq!(Estimate::of(&[1.0, 2.0]).median_ms, 1.5);
    }
}
