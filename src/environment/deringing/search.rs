//! The window `auto` finds: the largest cutoff of a family whose probe is
//! proven ≥ 0.

use crate::brackets::{Window, WindowKind};
use crate::environment::basis::{Basis, fibonacci_sphere};
use crate::exact::degree_order;

use super::Target;
use super::bound::{SAMPLES, channels, proven_non_negative};

/// Cutoffs are searched in steps of 1/CUTOFF_DENOMINATOR of a band, the
/// scan first in steps of 1/SCAN_STEP_BANDS.
pub(super) const CUTOFF_DENOMINATOR: u32 = 256;
const SCAN_STEP: u32 = 4;

/// The window `auto` picks for `coefficients` (unwindowed): none where the
/// probe is already proven ≥ 0; else the largest cutoff W of `family`, to
/// 1/256 of a band, whose probe is proven ≥ 0. The minimum need not fall
/// steadily with W (each band rings in its own place), so W is scanned
/// down from 4N by the sampled minimum, which no cutoff that holds fails,
/// and then proven, a 1/256 of a band lower at a time where it is not.
pub fn find_window(coefficients: &[[f64; 3]], target: Target, family: WindowKind) -> Window {
    let bands = crate::exact::band_count(coefficients.len());
    let basis = Basis::new(bands);
    if proven_non_negative(&basis, coefficients, Window::NONE, target) {
        return Window::NONE;
    }
    let window = |p: u32| Window::with_cutoff(family, p, CUTOFF_DENOMINATOR);
    let sampled = SampledMinimum::new(&basis, coefficients, target);
    let one_band = CUTOFF_DENOMINATOR;
    let mut p = 4 * bands * one_band;
    while p > one_band && !sampled.holds(family, f64::from(p) / f64::from(one_band)) {
        p -= SCAN_STEP;
    }
    while p > one_band && !proven_non_negative(&basis, coefficients, window(p), target) {
        p -= 1;
    }
    window(p)
}

/// The target's values at [`SAMPLES`] directions, per channel and band,
/// for a quick sampled minimum under any weights.
struct SampledMinimum {
    /// Per channel, per sample, per band: Σ_m c_lm·Y_lm(d).
    bands: [Vec<Vec<f64>>; 3],
}

impl SampledMinimum {
    fn new(basis: &Basis, coefficients: &[[f64; 3]], target: Target) -> SampledMinimum {
        let ones = vec![1.0; basis.bands() as usize];
        let channels = channels(basis, coefficients, &ones, target);
        let directions = fibonacci_sphere(SAMPLES);
        let mut y = vec![0.0; coefficients.len()];
        let bands = channels.map(|channel| {
            directions
                .iter()
                .map(|&d| {
                    basis.eval(d, &mut y);
                    let mut per_band = vec![0.0; basis.bands() as usize];
                    for (i, (y, c)) in y.iter().zip(&channel.coefficients).enumerate() {
                        per_band[degree_order(i).0 as usize] += y * c;
                    }
                    per_band
                })
                .collect()
        });
        SampledMinimum { bands }
    }

    /// Whether every sample of every channel is ≥ 0 under `family` at the
    /// cutoff `w` bands, its weights in f64.
    fn holds(&self, family: WindowKind, w: f64) -> bool {
        let weights: Vec<f64> = (0..self.bands[0][0].len())
            .map(|l| family.weight_f64(l as f64 / w))
            .collect();
        self.bands.iter().all(|samples| {
            samples.iter().all(|per_band| {
                per_band
                    .iter()
                    .zip(&weights)
                    .map(|(v, w)| v * w)
                    .sum::<f64>()
                    >= 0.0
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::bound::tests::spike;
    use super::*;
    use crate::environment::certified_minimum;

    #[test]
    fn auto_finds_a_window_that_is_proven() {
        let probe = spike(9, 400.0);
        let window = find_window(&probe, Target::Radiance, WindowKind::Sinc4);
        assert!(!window.is_none());
        let [m, ..] = certified_minimum(&probe, window, Target::Radiance);
        assert!(m.certified >= 0.0, "{window}: {m:?}");
        // Without it, the probe rings below 0 (tests/deringing.rs holds the
        // cutoff to the largest that holds).
        let before = certified_minimum(&probe, Window::NONE, Target::Radiance)[0];
        assert!(before.sampled < 0.0, "{before:?}");
    }
}
