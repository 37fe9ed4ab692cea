//! The proven minimum of an SH function over the sphere.
//!
//! The bound on a patch of the sphere of angular radius r about its centre
//! c: along the great circle from c to any point d of it, f is a
//! trigonometric polynomial g of degree n = N − 1 with |g| ≤ M =
//! Σ_l ‖f_l‖·√((2l+1)/4π) (Cauchy–Schwarz and the addition theorem), so
//! Bernstein's inequality gives |g''| ≤ n²M and |g'''| ≤ n³M, and
//! f(d) ≥ f(c) − |∇f(c)|·r − n²M·r²/2. |∇f(c)| is bounded by central
//! differences along two tangent circles, whose error n³M·h²/6 is added.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use serde::Serialize;

use crate::brackets::{Window, clamped_cosine_convolution};
use crate::environment::basis::{Basis, fibonacci_sphere};
use crate::exact::degree_order;
use crate::geometry::{add, angle, normalise, scale, tangents};

use super::Target;

/// The certified bounds on the minimum of one channel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Minimum {
    /// A lower bound on min over the sphere, proven.
    pub certified: f64,
    /// The least value found at a point: an upper bound on the minimum.
    pub attained: f64,
    /// The least over 16384 evenly spread directions, as a sampled test sees it.
    pub sampled: f64,
    /// The largest sampled value, the scale of the others.
    pub peak: f64,
}

/// Patches examined at most per bound: where the minimum sits at 0 to
/// within rounding, no finite subdivision proves its sign.
const MAX_PATCHES: usize = 400_000;
/// Directions of the sampled minimum.
pub(super) const SAMPLES: usize = 16384;

/// One channel's function f = Σ c_i·Y_i and its bounds' constants.
pub(super) struct Channel<'a> {
    basis: &'a Basis,
    pub(super) coefficients: Vec<f64>,
    /// n²·M and n³·M.
    second: f64,
    third: f64,
    /// A bound on the f64 evaluation's rounding.
    rounding: f64,
}

impl Channel<'_> {
    pub(super) fn new<'a>(basis: &'a Basis, coefficients: Vec<f64>) -> Channel<'a> {
        let bands = basis.bands();
        let mut norms = vec![0.0; bands as usize];
        for (i, c) in coefficients.iter().enumerate() {
            norms[degree_order(i).0 as usize] += c * c;
        }
        let bound: f64 = (0..bands)
            .map(|l| {
                (norms[l as usize] * f64::from(2 * l + 1) / (4.0 * std::f64::consts::PI)).sqrt()
            })
            .sum();
        let n = f64::from(bands.saturating_sub(1));
        Channel {
            basis,
            second: n * n * bound * (1.0 + 1e-9),
            third: n * n * n * bound * (1.0 + 1e-9),
            rounding: 1e-13 * bound,
            coefficients,
        }
    }

    fn at(&self, d: [f64; 3], y: &mut [f64]) -> f64 {
        self.basis.eval(d, y);
        y.iter().zip(&self.coefficients).map(|(y, c)| y * c).sum()
    }

    /// f(c) and a lower bound over the patch of radius r about c.
    fn bound(&self, c: [f64; 3], r: f64, y: &mut [f64]) -> (f64, f64) {
        let value = self.at(c, y);
        let (u, v) = tangents(c);
        let h = 1e-4;
        let along = |t: [f64; 3], s: f64, y: &mut [f64]| {
            self.at(normalise(add(scale(c, s.cos()), scale(t, s.sin()))), y)
        };
        let derivative = |t: [f64; 3], y: &mut [f64]| {
            ((along(t, h, y) - along(t, -h, y)) / (2.0 * h)).abs()
                + self.third * h * h / 6.0
                + self.rounding / h
        };
        let gradient = (derivative(u, y).powi(2) + derivative(v, y).powi(2)).sqrt();
        let lower = value - gradient * r - self.second * r * r / 2.0 - self.rounding;
        (value, lower)
    }
}

/// A patch of a cube face, [s0, s1]×[t0, t1] in gnomonic coordinates.
#[derive(Clone, Copy)]
struct Patch {
    face: usize,
    s: (f64, f64),
    t: (f64, f64),
    lower: f64,
}

impl PartialEq for Patch {
    fn eq(&self, other: &Self) -> bool {
        self.lower == other.lower
    }
}
impl Eq for Patch {}
impl PartialOrd for Patch {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Patch {
    /// The lowest bound first in a max-heap.
    fn cmp(&self, other: &Self) -> Ordering {
        other.lower.total_cmp(&self.lower)
    }
}

/// The direction of (s, t) on cube face `face` (+x, −x, +y, −y, +z, −z).
fn face_point(face: usize, s: f64, t: f64) -> [f64; 3] {
    let p = match face {
        0 => [1.0, t, -s],
        1 => [-1.0, t, s],
        2 => [s, 1.0, -t],
        3 => [s, -1.0, t],
        4 => [s, t, 1.0],
        _ => [-s, t, -1.0],
    };
    normalise(p)
}

/// What a branch and bound found: a proven lower bound on the minimum,
/// the least value attained at a point, and that point.
#[derive(Clone, Copy, Debug)]
pub(super) struct Found {
    pub(super) lower: f64,
    pub(super) attained: f64,
    pub(super) at: [f64; 3],
}

/// The bounds on the minimum of Σ c_i·Y_i: branch and bound until the
/// lower bound is within `tolerance` of the least value found, or, with
/// `stop_at_zero`, as soon as the sign is proven either way.
pub(super) fn minimum(channel: &Channel, tolerance: f64, stop_at_zero: bool) -> Found {
    let mut y = vec![0.0; channel.coefficients.len()];
    let mut heap = BinaryHeap::new();
    let mut best = Found {
        lower: f64::NEG_INFINITY,
        attained: f64::INFINITY,
        at: [0.0, 0.0, 1.0],
    };
    let mut push =
        |heap: &mut BinaryHeap<Patch>, best: &mut Found, face, s: (f64, f64), t: (f64, f64)| {
            let centre = face_point(face, (s.0 + s.1) / 2.0, (t.0 + t.1) / 2.0);
            let radius = [(s.0, t.0), (s.0, t.1), (s.1, t.0), (s.1, t.1)]
                .iter()
                .map(|&(a, b)| angle(centre, face_point(face, a, b)))
                .fold(0.0, f64::max);
            let (value, lower) = channel.bound(centre, radius, &mut y);
            if value < best.attained {
                best.attained = value;
                best.at = centre;
            }
            heap.push(Patch { face, s, t, lower });
        };
    const START: usize = 8;
    let edge = |k: usize| -1.0 + 2.0 * k as f64 / START as f64;
    for face in 0..6 {
        for i in 0..START {
            for j in 0..START {
                push(
                    &mut heap,
                    &mut best,
                    face,
                    (edge(i), edge(i + 1)),
                    (edge(j), edge(j + 1)),
                );
            }
        }
    }
    let mut examined = 0;
    while let Some(patch) = heap.pop() {
        let done = if stop_at_zero {
            patch.lower >= 0.0 || best.attained < 0.0
        } else {
            patch.lower >= best.attained - tolerance
        };
        if done || examined >= MAX_PATCHES {
            best.lower = patch.lower.min(best.attained);
            return best;
        }
        examined += 1;
        let (sm, tm) = ((patch.s.0 + patch.s.1) / 2.0, (patch.t.0 + patch.t.1) / 2.0);
        for s in [(patch.s.0, sm), (sm, patch.s.1)] {
            for t in [(patch.t.0, tm), (tm, patch.t.1)] {
                push(&mut heap, &mut best, patch.face, s, t);
            }
        }
    }
    best.lower = best.attained;
    best
}

/// Band l's factor of `target`: its value is Σ factor_l·L_lm·Y_lm.
pub(crate) fn target_factors(bands: u32, target: Target) -> Vec<f64> {
    (0..bands)
        .map(|l| match target {
            Target::Radiance => 1.0,
            Target::Irradiance => clamped_cosine_convolution(l).to_f64(),
        })
        .collect()
}

/// The RGB radiance or irradiance (`target`) of `coefficients` toward each
/// of `directions`.
pub(crate) fn target_values(
    coefficients: &[[f64; 3]],
    target: Target,
    directions: impl IntoIterator<Item = [f64; 3]>,
) -> Vec<[f64; 3]> {
    let basis = Basis::new(crate::exact::band_count(coefficients.len()));
    let factors = target_factors(basis.bands(), target);
    let mut y = vec![0.0; coefficients.len()];
    directions
        .into_iter()
        .map(|d| {
            basis.eval(d, &mut y);
            let mut rgb = [0.0; 3];
            for (i, yi) in y.iter().enumerate() {
                let weight = factors[degree_order(i).0 as usize] * yi;
                for (value, c) in rgb.iter_mut().zip(coefficients[i]) {
                    *value += weight * c;
                }
            }
            rgb
        })
        .collect()
}

/// Each channel's function under `target`, weights `weights` applied.
pub(super) fn channels<'a>(
    basis: &'a Basis,
    coefficients: &[[f64; 3]],
    weights: &[f64],
    target: Target,
) -> [Channel<'a>; 3] {
    let factors = target_factors(basis.bands(), target);
    [0, 1, 2].map(|ch| {
        let c = coefficients
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let l = degree_order(i).0 as usize;
                c[ch] * weights[l] * factors[l]
            })
            .collect();
        Channel::new(basis, c)
    })
}

/// Each channel's certified, attained and sampled minimum of `target` for
/// `coefficients` (unwindowed) under `window`, the bound tight to 10⁻⁶
/// of the peak.
pub fn certified_minimum(
    coefficients: &[[f64; 3]],
    window: Window,
    target: Target,
) -> [Minimum; 3] {
    let bands = crate::exact::band_count(coefficients.len());
    let basis = Basis::new(bands);
    let weights = window_weights(window, bands);
    let channels = channels(&basis, coefficients, &weights, target);
    let samples = fibonacci_sphere(SAMPLES);
    channels.map(|channel| {
        let mut y = vec![0.0; coefficients.len()];
        let values: Vec<f64> = samples.iter().map(|&d| channel.at(d, &mut y)).collect();
        let sampled = values.iter().copied().fold(f64::INFINITY, f64::min);
        let peak = values.iter().copied().fold(0.0, f64::max);
        let found = minimum(&channel, 1e-6 * peak.max(f64::MIN_POSITIVE), false);
        Minimum {
            certified: found.lower,
            attained: found.attained,
            sampled,
            peak,
        }
    })
}

/// Whether every channel of `target` is proven ≥ 0 under `window`.
pub(super) fn proven_non_negative(
    basis: &Basis,
    coefficients: &[[f64; 3]],
    window: Window,
    target: Target,
) -> bool {
    let weights = window_weights(window, basis.bands());
    channels(basis, coefficients, &weights, target)
        .iter()
        .all(|channel| minimum(channel, 0.0, true).lower >= 0.0)
}

/// The window's weights at `bands` in f64.
pub(super) fn window_weights(window: Window, bands: u32) -> Vec<f64> {
    window
        .weights(bands)
        .iter()
        .map(|w| num_traits::ToPrimitive::to_f64(w).expect("a weight in [0, 1]"))
        .collect()
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::exact::coefficient_count;

    /// A constant plus a delta of `power` toward +z, at `bands`.
    pub(in crate::environment::deringing) fn spike(bands: u32, power: f64) -> Vec<[f64; 3]> {
        let mut y = vec![0.0; coefficient_count(bands)];
        Basis::new(bands).eval([0.0, 0.0, 1.0], &mut y);
        let mut c: Vec<[f64; 3]> = y.iter().map(|y| [power * y; 3]).collect();
        c[0] = c[0].map(|v| v + (4.0 * std::f64::consts::PI).sqrt());
        c
    }

    #[test]
    fn the_certified_minimum_brackets_the_true_one() {
        let probe = spike(5, 30.0);
        for target in [Target::Radiance, Target::Irradiance] {
            let [m, ..] = certified_minimum(&probe, Window::NONE, target);
            assert!(
                m.certified <= m.attained && m.attained <= m.sampled,
                "{m:?}"
            );
            assert!(m.attained - m.certified <= 1e-5 * m.peak, "{m:?}");
        }
    }
}
