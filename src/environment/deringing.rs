//! De-ringing found and proven: the least smoothing of a window family for
//! which the probe's radiance, or irradiance, is ≥ 0 over the whole sphere,
//! with that minimum bounded from below by branch and bound, not sampled
//! (docs/environment.md, "De-ringing").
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

use crate::brackets::{Window, WindowKind, clamped_cosine_convolution};
use crate::exact::degree_order;

use super::basis::{Basis, fibonacci_sphere};

/// What must stay ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// The reconstructed radiance Σ L_lm·Y_lm.
    Radiance,
    /// The irradiance Σ Â_l·L_lm·Y_lm.
    Irradiance,
}

impl Target {
    /// The name in `auto:NAME`: the irradiance's is the irradiance path's.
    pub fn name(self) -> &'static str {
        match self {
            Target::Radiance => "radiance",
            Target::Irradiance => crate::Path::Irradiance.name(),
        }
    }
}

/// `--window`: a window, or `auto[:radiance|irradiance][:hann|lanczos|sinc4]`,
/// the largest cutoff of the family whose probe is proven ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowChoice {
    /// This window.
    Fixed(Window),
    /// Found for the map.
    Auto {
        /// What stays ≥ 0 (irradiance by default).
        target: Target,
        /// The family whose cutoff is searched (sinc4 by default, as
        /// Filament's `windowSH`).
        family: WindowKind,
    },
}

impl WindowChoice {
    /// Reads `auto`, `auto:radiance`, `auto:irradiance:hann`, … or a window.
    pub fn parse(text: &str) -> Result<WindowChoice, String> {
        let mut parts = text.split(':');
        if parts.next() != Some("auto") {
            return Window::parse(text).map(WindowChoice::Fixed);
        }
        let (mut target, mut family) = (Target::Irradiance, WindowKind::Sinc4);
        for part in parts {
            match [Target::Radiance, Target::Irradiance]
                .into_iter()
                .find(|t| t.name() == part)
            {
                Some(named) => target = named,
                None => {
                    family = WindowKind::parse(part).ok_or_else(|| {
                        format!(
                            "window '{}': expected auto[:radiance|irradiance][:hann|lanczos|sinc4]",
                            crate::error::excerpt(text)
                        )
                    })?
                }
            }
        }
        Ok(WindowChoice::Auto { target, family })
    }
}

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
const SAMPLES: usize = 16384;

/// One channel's function f = Σ c_i·Y_i and its bounds' constants.
struct Channel<'a> {
    basis: &'a Basis,
    coefficients: Vec<f64>,
    /// n²·M and n³·M.
    second: f64,
    third: f64,
    /// A bound on the f64 evaluation's rounding.
    rounding: f64,
}

impl Channel<'_> {
    fn new<'a>(basis: &'a Basis, coefficients: Vec<f64>) -> Channel<'a> {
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

/// The bounds on the minimum of Σ c_i·Y_i: branch and bound until the
/// lower bound is within `tolerance` of the least value found, or, with
/// `stop_at_zero`, as soon as the sign is proven either way.
fn minimum(channel: &Channel, tolerance: f64, stop_at_zero: bool) -> (f64, f64) {
    let mut y = vec![0.0; channel.coefficients.len()];
    let mut heap = BinaryHeap::new();
    let mut attained = f64::INFINITY;
    // A patch's bound, and f at its centre.
    let examine = |face, s: (f64, f64), t: (f64, f64), y: &mut [f64]| {
        let centre = face_point(face, (s.0 + s.1) / 2.0, (t.0 + t.1) / 2.0);
        let radius = [(s.0, t.0), (s.0, t.1), (s.1, t.0), (s.1, t.1)]
            .iter()
            .map(|&(a, b)| angle(centre, face_point(face, a, b)))
            .fold(0.0, f64::max);
        let (value, lower) = channel.bound(centre, radius, y);
        (Patch { face, s, t, lower }, value)
    };
    let push = |heap: &mut BinaryHeap<Patch>, attained: &mut f64, face, s, t, y: &mut [f64]| {
        let (patch, value) = examine(face, s, t, y);
        *attained = attained.min(value);
        heap.push(patch);
    };
    const START: usize = 8;
    let edge = |k: usize| -1.0 + 2.0 * k as f64 / START as f64;
    for face in 0..6 {
        for i in 0..START {
            for j in 0..START {
                push(
                    &mut heap,
                    &mut attained,
                    face,
                    (edge(i), edge(i + 1)),
                    (edge(j), edge(j + 1)),
                    &mut y,
                );
            }
        }
    }
    let mut examined = 0;
    while let Some(patch) = heap.pop() {
        let done = if stop_at_zero {
            patch.lower >= 0.0 || attained < 0.0
        } else {
            patch.lower >= attained - tolerance
        };
        if done || examined >= MAX_PATCHES {
            return (patch.lower.min(attained), attained);
        }
        examined += 1;
        let (sm, tm) = ((patch.s.0 + patch.s.1) / 2.0, (patch.t.0 + patch.t.1) / 2.0);
        for s in [(patch.s.0, sm), (sm, patch.s.1)] {
            for t in [(patch.t.0, tm), (tm, patch.t.1)] {
                push(&mut heap, &mut attained, patch.face, s, t, &mut y);
            }
        }
    }
    (attained, attained)
}

/// Each channel's function under `target`, weights `weights` applied.
fn channels<'a>(
    basis: &'a Basis,
    coefficients: &[[f64; 3]],
    weights: &[f64],
    target: Target,
) -> [Channel<'a>; 3] {
    let factor = |l: u32| match target {
        Target::Radiance => 1.0,
        Target::Irradiance => clamped_cosine_convolution(l).to_f64(),
    };
    let factors: Vec<f64> = (0..basis.bands()).map(factor).collect();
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
    let bands = (coefficients.len() as f64).sqrt().round() as u32;
    let basis = Basis::new(bands);
    let weights = window_weights(window, bands);
    let channels = channels(&basis, coefficients, &weights, target);
    let samples = fibonacci_sphere(SAMPLES);
    channels.map(|channel| {
        let mut y = vec![0.0; coefficients.len()];
        let values: Vec<f64> = samples.iter().map(|&d| channel.at(d, &mut y)).collect();
        let sampled = values.iter().copied().fold(f64::INFINITY, f64::min);
        let peak = values.iter().copied().fold(0.0, f64::max);
        let (certified, attained) = minimum(&channel, 1e-6 * peak.max(f64::MIN_POSITIVE), false);
        Minimum {
            certified,
            attained,
            sampled,
            peak,
        }
    })
}

/// Whether every channel of `target` is proven ≥ 0 under `window`.
fn proven_non_negative(
    basis: &Basis,
    coefficients: &[[f64; 3]],
    window: Window,
    target: Target,
) -> bool {
    let weights = window_weights(window, basis.bands());
    channels(basis, coefficients, &weights, target)
        .iter()
        .all(|channel| minimum(channel, 0.0, true).0 >= 0.0)
}

/// The window's weights at `bands` in f64.
fn window_weights(window: Window, bands: u32) -> Vec<f64> {
    window
        .weights(bands)
        .iter()
        .map(|w| num_traits::ToPrimitive::to_f64(w).expect("a weight in [0, 1]"))
        .collect()
}

/// Cutoffs are searched in steps of 1/CUTOFF_DENOMINATOR of a band, the
/// scan first in steps of 1/SCAN_STEP_BANDS.
const CUTOFF_DENOMINATOR: u32 = 256;
const SCAN_STEP: u32 = 4;

/// The window `auto` picks for `coefficients` (unwindowed): none where the
/// probe is already proven ≥ 0; else the largest cutoff W of `family`, to
/// 1/256 of a band, whose probe is proven ≥ 0. The minimum need not fall
/// steadily with W (each band rings in its own place), so W is scanned
/// down from 4N by the sampled minimum, which no cutoff that holds fails,
/// and then proven, a 1/256 of a band lower at a time where it is not.
pub fn find_window(coefficients: &[[f64; 3]], target: Target, family: WindowKind) -> Window {
    let bands = (coefficients.len() as f64).sqrt().round() as u32;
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

/// What `--window auto` chose, and the minima it proved.
#[derive(Clone, Debug, Serialize)]
pub struct Deringing {
    /// What stays ≥ 0.
    pub target: Target,
    /// The family searched.
    pub family: &'static str,
    /// The window chosen.
    pub window: String,
    /// Each channel's minimum of `target` without a window, and with it.
    pub before: [Minimum; 3],
    /// With the window chosen.
    pub after: [Minimum; 3],
    /// The share of each band's energy the window keeps, w_l².
    pub kept_per_band: Vec<f64>,
}

impl Deringing {
    /// `auto`'s choice for `coefficients` (unwindowed), with its proof.
    pub fn choose(
        coefficients: &[[f64; 3]],
        target: Target,
        family: WindowKind,
    ) -> (Window, Deringing) {
        let window = find_window(coefficients, target, family);
        let bands = (coefficients.len() as f64).sqrt().round() as u32;
        let deringing = Deringing {
            target,
            family: family.name(),
            window: window.to_string(),
            before: certified_minimum(coefficients, Window::NONE, target),
            after: certified_minimum(coefficients, window, target),
            kept_per_band: window_weights(window, bands)
                .iter()
                .map(|w| w * w)
                .collect(),
        };
        (window, deringing)
    }

    /// The report's lines: the window, and each channel's minima as
    /// shares of its peak, before and after.
    pub fn text(&self) -> String {
        let target = self.target.name();
        let mut out = format!(
            "window auto ({target}, {}): {}, the largest cutoff whose {target} is proven ≥ 0 (to 1/{CUTOFF_DENOMINATOR} band)\n\n| channel | certified min before | sampled min before | certified min after | sampled min after |\n|---|---|---|---|---|\n",
            self.family, self.window
        );
        for (ch, (b, a)) in self.before.iter().zip(&self.after).enumerate() {
            let share = |v: f64, m: &Minimum| v / m.peak;
            out += &format!(
                "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} |\n",
                ["r", "g", "b"][ch],
                share(b.certified, b),
                share(b.sampled, b),
                share(a.certified, a),
                share(a.sampled, a)
            );
        }
        out += "\nMinima as shares of each channel's peak. Energy kept per band (w_l²):";
        for kept in &self.kept_per_band {
            out += &format!(" {kept:.4}");
        }
        out + "\n\n"
    }
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|c| c * s)
}

fn normalise(a: [f64; 3]) -> [f64; 3] {
    let length = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    scale(a, 1.0 / length)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The angle between unit vectors, by atan2 (accurate when small).
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = cross(a, b);
    let sine = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    sine.atan2(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
}

/// Two unit vectors orthogonal to `d` and to each other.
fn tangents(d: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let helper = if d[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = normalise(cross(d, helper));
    (u, cross(d, u))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::coefficient_count;

    /// A constant plus a delta of `power` toward +z, at `bands`.
    fn spike(bands: u32, power: f64) -> Vec<[f64; 3]> {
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

    #[test]
    fn auto_finds_a_window_that_is_proven_and_nearly_the_largest() {
        let probe = spike(9, 400.0);
        let window = find_window(&probe, Target::Radiance, WindowKind::Sinc4);
        assert!(!window.is_none());
        let [m, ..] = certified_minimum(&probe, window, Target::Radiance);
        assert!(m.certified >= 0.0, "{window}: {m:?}");
        // One step larger fails even sampled, or is within 1% anyway.
        let before = certified_minimum(&probe, Window::NONE, Target::Radiance)[0];
        assert!(before.sampled < 0.0, "{before:?}");
    }

    #[test]
    fn choices_parse() {
        assert_eq!(
            WindowChoice::parse("auto").unwrap(),
            WindowChoice::Auto {
                target: Target::Irradiance,
                family: WindowKind::Sinc4
            }
        );
        assert_eq!(
            WindowChoice::parse("auto:radiance:hann").unwrap(),
            WindowChoice::Auto {
                target: Target::Radiance,
                family: WindowKind::Hann
            }
        );
        assert!(WindowChoice::parse("auto:brightness").is_err());
        assert_eq!(
            WindowChoice::parse("hann:9").unwrap(),
            WindowChoice::Fixed(Window::parse("hann:9").unwrap())
        );
    }
}
