//! Sloan's constrained form ("Deringing spherical harmonics", 2017): the
//! least-squares change of a probe's coefficients under the constraint
//! that its radiance, or irradiance, is ≥ 0 over the whole sphere.
//!
//! The constraint holds at infinitely many directions; the form is built
//! by cutting planes. The proven minimum's point (`bound::minimum`) adds
//! one linear constraint a(d)·x ≥ δ, a_i(d) = factor_l·Y_i(d); the least
//! change under the constraints so far is the projection of the probe
//! onto their cone, x = L + Σ λ_j·a_j with λ ≥ 0, which coordinate descent
//! on the dual finds; repeat until the minimum is proven ≥ 0. The margin δ
//! (10⁻⁴ of the peak) lets the proof close between the cutting points.

use crate::environment::basis::Basis;
use crate::exact::degree_order;

use super::Target;
use super::bound::{Channel, minimum, target_factors};

/// The most cutting planes per channel; each is one proven minimum.
const MAX_CUTS: usize = 200;
/// The margin each cut asks for, as a share of the peak.
const MARGIN: f64 = 1e-4;

/// `coefficients` (unwindowed) changed least in the least-squares sense so
/// that `target` is ≥ 0, proven, in each channel (as far as [`MAX_CUTS`]
/// cuts reach: the report's certified minimum says).
pub fn constrain(coefficients: &[[f64; 3]], target: Target) -> Vec<[f64; 3]> {
    let bands = crate::exact::band_count(coefficients.len());
    let basis = Basis::new(bands);
    let factors = target_factors(bands, target);
    let mut out = coefficients.to_vec();
    for ch in 0..3 {
        let original: Vec<f64> = coefficients.iter().map(|c| c[ch]).collect();
        let constrained = constrain_channel(&basis, &original, &factors);
        for (o, c) in out.iter_mut().zip(constrained) {
            o[ch] = c;
        }
    }
    out
}

/// One channel's constrained coefficients.
fn constrain_channel(basis: &Basis, original: &[f64], factors: &[f64]) -> Vec<f64> {
    let factor = |i: usize| factors[degree_order(i).0 as usize];
    let in_target =
        |x: &[f64]| -> Vec<f64> { x.iter().enumerate().map(|(i, v)| v * factor(i)).collect() };
    let peak = original[0].abs() * factors[0] / (4.0 * std::f64::consts::PI).sqrt();
    let margin = MARGIN * peak.max(f64::MIN_POSITIVE);
    let mut x = original.to_vec();
    let mut cuts: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut lambda: Vec<f64> = Vec::new();
    let mut y = vec![0.0; original.len()];
    for _ in 0..MAX_CUTS {
        let channel = Channel::new(basis, in_target(&x));
        if minimum(&channel, 0.0, true).lower >= 0.0 {
            break;
        }
        // Not proven: cut at the minimum itself, found to a tenth of the margin.
        let found = minimum(&channel, 0.1 * margin, false);
        basis.eval(found.at, &mut y);
        let a: Vec<f64> = y.iter().enumerate().map(|(i, y)| y * factor(i)).collect();
        let norm = a.iter().map(|v| v * v).sum::<f64>();
        cuts.push((a, norm));
        lambda.push(0.0);
        // Coordinate descent on the dual of min ‖x − L‖² under a_j·x ≥ δ.
        for _ in 0..10_000 {
            let mut largest = 0.0f64;
            for ((a, norm), l) in cuts.iter().zip(&mut lambda) {
                let slack = a.iter().zip(&x).map(|(a, x)| a * x).sum::<f64>() - margin;
                let next = (*l - slack / norm).max(0.0);
                let step = next - *l;
                if step != 0.0 {
                    for (x, a) in x.iter_mut().zip(a) {
                        *x += step * a;
                    }
                    *l = next;
                    largest = largest.max(step.abs() * norm.sqrt());
                }
            }
            if largest <= 1e-12 * peak {
                break;
            }
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::super::bound::tests::spike;
    use super::*;
    use crate::brackets::Window;
    use crate::environment::certified_minimum;

    #[test]
    fn the_constrained_probe_is_proven_non_negative_and_changes_little() {
        for (target, probe) in [
            (Target::Radiance, spike(4, 40.0)),
            (Target::Irradiance, spike(3, 200.0)),
        ] {
            let before = certified_minimum(&probe, Window::NONE, target);
            assert!(before[0].sampled < 0.0, "{target:?}: {:?}", before[0]);
            let constrained = constrain(&probe, target);
            for m in certified_minimum(&constrained, Window::NONE, target) {
                assert!(m.certified >= 0.0, "{target:?}: {m:?}");
            }
            // L0 may only rise, and the change is smaller than the probe.
            let change: f64 = probe
                .iter()
                .zip(&constrained)
                .map(|(p, c)| (p[0] - c[0]).powi(2))
                .sum::<f64>()
                .sqrt();
            let size: f64 = probe.iter().map(|p| p[0] * p[0]).sum::<f64>().sqrt();
            assert!(change < size, "{target:?}: {change} of {size}");
        }
    }
}
