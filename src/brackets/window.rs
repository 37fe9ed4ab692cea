//! Windows against ringing: per-band weights w_l that scale the ZH of the
//! light and of the lobe (docs/math.md, "Windowing").
//!
//! hann: w_l = (1 + cos(πl/W))/2; lanczos: w_l = sinc(πl/W); sinc4: w_l =
//! sinc(πl/W)⁴; each 1 at l = 0 and 0 for l ≥ W. W is fixed (`hann:9`) or
//! follows the band count (`hann`: W = N). A weight that is rational
//! (every weight of `none`, hann's at l/W = 1/3, 1/2, 2/3) is exact; the
//! others are rounded once to the nearest f64 from certified bounds, and
//! then fold exactly into the constants they scale.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Mutex;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::cache::{PerKey, shared};
use crate::error::excerpt;
use crate::exact::{Format, pi_interval, round_enclosed};

/// The shape of a window.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum WindowKind {
    /// (1 + cos(πl/W))/2.
    Hann,
    /// sinc(πl/W).
    Lanczos,
    /// sinc(πl/W)⁴.
    Sinc4,
}

impl WindowKind {
    const ALL: [WindowKind; 3] = [WindowKind::Hann, WindowKind::Lanczos, WindowKind::Sinc4];

    /// The kind named `name` in a spec.
    pub fn parse(name: &str) -> Option<WindowKind> {
        WindowKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The weight at x = l/W in f64 (0 from x = 1): for searches that
    /// the exact weights then confirm.
    pub fn weight_f64(self, x: f64) -> f64 {
        if x >= 1.0 {
            return 0.0;
        }
        let sinc = |t: f64| if t == 0.0 { 1.0 } else { t.sin() / t };
        let t = std::f64::consts::PI * x;
        match self {
            WindowKind::Hann => (1.0 + t.cos()) / 2.0,
            WindowKind::Lanczos => sinc(t),
            WindowKind::Sinc4 => sinc(t).powi(4),
        }
    }

    /// The name in a spec (`hann:9`).
    pub fn name(self) -> &'static str {
        match self {
            WindowKind::Hann => "hann",
            WindowKind::Lanczos => "lanczos",
            WindowKind::Sinc4 => "sinc4",
        }
    }
}

/// The cutoff W in bands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Cutoff {
    /// W = N, the band count the window is applied at.
    BandCount,
    /// W = p/q in lowest terms.
    Fixed(u32, u32),
}

/// A window with its cutoff; `None` keeps every band.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Window(Option<(WindowKind, Cutoff)>);

impl Window {
    /// Every band kept as it is: w_l = 1.
    pub const NONE: Window = Window(None);

    /// `none`, or `hann`, `lanczos` or `sinc4`, alone (W = N) or with
    /// `:W`, W an integer or p/q > 0.
    pub fn parse(text: &str) -> Result<Window, String> {
        if text == "none" {
            return Ok(Window::NONE);
        }
        let (kind, cutoff) = match text.split_once(':') {
            Some((kind, cutoff)) => (kind, Some(cutoff)),
            None => (text, None),
        };
        let kind = WindowKind::parse(kind).ok_or_else(|| {
            format!(
                "unknown window '{}': expected none, hann, lanczos or sinc4",
                excerpt(kind)
            )
        })?;
        let Some(cutoff) = cutoff else {
            return Ok(Window(Some((kind, Cutoff::BandCount))));
        };
        let (numer, denom) = cutoff.split_once('/').unwrap_or((cutoff, "1"));
        let parse = |t: &str| {
            t.parse::<u32>()
                .ok()
                .filter(|&n| (1..=1 << 20).contains(&n))
        };
        let (Some(p), Some(q)) = (parse(numer), parse(denom)) else {
            return Err(format!(
                "window cutoff '{}': expected a positive integer or p/q in bands",
                excerpt(cutoff)
            ));
        };
        let g = num_integer::gcd(p, q);
        Ok(Window(Some((kind, Cutoff::Fixed(p / g, q / g)))))
    }

    /// `kind` with the cutoff W = p/q bands, p and q at least 1.
    pub fn with_cutoff(kind: WindowKind, p: u32, q: u32) -> Window {
        let g = num_integer::gcd(p, q);
        Window(Some((kind, Cutoff::Fixed(p / g, q / g))))
    }

    /// Whether it is [`Window::NONE`].
    pub fn is_none(self) -> bool {
        self.0.is_none()
    }

    /// w_l at `bands` bands as an exact rational: exact where the weight is
    /// rational, else the nearest f64.
    fn weight(self, l: u32, bands: u32) -> BigRational {
        let Some((kind, cutoff)) = self.0 else {
            return BigRational::one();
        };
        let (p, q) = match cutoff {
            Cutoff::BandCount => (bands, 1),
            Cutoff::Fixed(p, q) => (p, q),
        };
        // x = l/W = l·q/p.
        let x = BigRational::new(BigInt::from(l) * q, BigInt::from(p));
        if x.is_zero() {
            return BigRational::one();
        }
        if x >= BigRational::one() {
            return BigRational::zero();
        }
        if kind == WindowKind::Hann
            && let Some(cos) = rational_cos_pi(&x)
        {
            return (BigRational::one() + cos) / BigInt::from(2);
        }
        let rounded = round_enclosed(Format::F64, |bits| weight_bounds(kind, &x, bits));
        BigRational::from_float(rounded).expect("a finite weight")
    }

    /// The weights of bands 0..bands, applied at `bands` bands, computed
    /// once per window and band count (each certified rounding takes
    /// milliseconds, and every windowed function asks again).
    pub fn weights(self, bands: u32) -> Vec<BigRational> {
        static CACHE: PerKey<[BigRational], (Window, u32)> = Mutex::new(BTreeMap::new());
        shared(&CACHE, (self, bands), |(window, bands)| {
            (0..bands)
                .map(|l| window.weight(l, bands))
                .collect::<Vec<_>>()
        })
        .to_vec()
    }
}

/// As its spec: `none`, `hann`, `sinc4:7/2`.
impl serde::Serialize for Window {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Some((kind, cutoff)) = self.0 else {
            return f.write_str("none");
        };
        let name = kind.name();
        match cutoff {
            Cutoff::BandCount => f.write_str(name),
            Cutoff::Fixed(p, 1) => write!(f, "{name}:{p}"),
            Cutoff::Fixed(p, q) => write!(f, "{name}:{p}/{q}"),
        }
    }
}

/// cos(πx) where it is rational, for 0 < x < 1.
fn rational_cos_pi(x: &BigRational) -> Option<BigRational> {
    let half = BigRational::new(1.into(), 2.into());
    let third = BigRational::new(1.into(), 3.into());
    if *x == half {
        Some(BigRational::zero())
    } else if *x == third {
        Some(half)
    } else if *x == BigRational::one() - third {
        Some(-half)
    } else {
        None
    }
}

/// Bounds on w(πx) for 0 < x < 1, where every window is decreasing in θ = πx.
fn weight_bounds(kind: WindowKind, x: &BigRational, bits: u64) -> (BigRational, BigRational) {
    let (pi_lo, pi_hi) = pi_interval(bits);
    let tolerance = BigRational::new(BigInt::one(), BigInt::one() << (bits + 8));
    let at = |theta: &BigRational, upper: bool| {
        let (lo, hi) = match kind {
            WindowKind::Hann => {
                let (lo, hi) = alternating_series(theta, 0, &tolerance);
                let two = BigInt::from(2);
                (
                    (BigRational::one() + lo) / two.clone(),
                    (BigRational::one() + hi) / two,
                )
            }
            WindowKind::Lanczos => alternating_series(theta, 1, &tolerance),
            WindowKind::Sinc4 => {
                let (lo, hi) = alternating_series(theta, 1, &tolerance);
                let fourth = |v: BigRational| {
                    let v = if v.is_negative() {
                        BigRational::zero()
                    } else {
                        v
                    };
                    let square = &v * &v;
                    &square * &square
                };
                (fourth(lo), fourth(hi))
            }
        };
        if upper { hi } else { lo }
    };
    // Decreasing in θ: the largest θ gives the lower bound.
    (at(&(x * &pi_hi), false), at(&(x * &pi_lo), true))
}

/// Bounds on Σ_k (−1)^k θ^(2k)/(2k + shift)!: cos θ (shift 0) or sin θ/θ
/// (shift 1), for 0 ≤ θ ≤ π, truncated once the terms fall below
/// `tolerance` and decrease, so that the omitted tail is smaller than the
/// next term.
fn alternating_series(
    theta: &BigRational,
    shift: u32,
    tolerance: &BigRational,
) -> (BigRational, BigRational) {
    let square = theta * theta;
    let mut term = BigRational::one();
    let mut sum = BigRational::zero();
    let mut k = 0u32;
    loop {
        let sign_positive = k.is_multiple_of(2);
        sum = if sign_positive {
            sum + &term
        } else {
            sum - &term
        };
        let (a, b) = (2 * k + shift + 1, 2 * k + shift + 2);
        let next = &term * &square / BigInt::from(u64::from(a) * u64::from(b));
        // Past the peak of the terms (θ² < a·b) and below the tolerance.
        if next < term && next < *tolerance && k >= 2 {
            return if sign_positive {
                (&sum - &next, sum)
            } else {
                (sum.clone(), &sum + &next)
            };
        }
        term = next;
        k += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_read_back_and_rational_weights_are_exact() {
        for spec in [
            "hann:6",
            "hann:9",
            "lanczos:9",
            "sinc4:9",
            "sinc4:7/2",
            "hann:3",
            "hann",
            "sinc4",
        ] {
            assert_eq!(Window::parse(spec).unwrap().to_string(), spec);
        }
        let quarter = |n: i32| BigRational::new(n.into(), 4.into());
        let hann = Window::parse("hann:6").unwrap().weights(7);
        assert_eq!(hann[2..5], [quarter(3), quarter(2), quarter(1)]);
        assert_eq!(hann[6], quarter(0));
        // W = N: at 3 bands 1, 3/4, 1/4; at 2 bands 1, 1/2.
        let following = Window::parse("hann").unwrap();
        assert_eq!(following.weights(3), [quarter(4), quarter(3), quarter(1)]);
        assert_eq!(following.weights(2), [quarter(4), quarter(2)]);
        assert_eq!(Window::NONE.weights(6)[5], BigRational::one());
    }

    #[test]
    fn bad_windows_are_refused() {
        for bad in [
            "hann:",
            "box",
            "box:3",
            "hann:0",
            "hann:-2",
            "lanczos:x",
            "sinc4:1/0",
        ] {
            assert!(Window::parse(bad).is_err(), "{bad}");
        }
    }
}
