//! Exact real spherical harmonics in the convention of docs/math.md ("Conventions"): ACN order,
//! orthonormal, Condon–Shortley phase.
//!
//! Y_lm = √(q/π) · A_m(x, y) · Q_lm(z), where A_m is Re (x+iy)^m for m > 0,
//! Im (x+iy)^|m| for m < 0 and 1 for m = 0 (integer coefficients), Q_lm is a
//! primitive integer polynomial in z and q is rational. On the sphere
//! A_m = ρ^|m|·trig(mφ) with ρ² = 1 − z².

use std::collections::BTreeMap;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Zero};

use super::radical::Radical;

/// The ACN index of (l, m): l(l+1) + m.
pub fn index(l: u32, m: i32) -> usize {
    (i64::from(l * (l + 1)) + i64::from(m)) as usize
}

/// The (l, m) of an ACN index.
pub fn degree_order(i: usize) -> (u32, i32) {
    let l = (i as f64).sqrt() as u32;
    let l = if ((l + 1) * (l + 1)) as usize <= i {
        l + 1
    } else {
        l
    };
    (l, i as i32 - (l * (l + 1)) as i32)
}

/// Number of coefficients for `bands` bands.
pub fn coefficient_count(bands: u32) -> usize {
    (bands * bands) as usize
}

/// The band count of `coefficients` coefficients: [`coefficient_count`]
/// inverted (its square root, rounded down).
pub fn band_count(coefficients: usize) -> u32 {
    coefficients.isqrt() as u32
}

/// One exact real spherical harmonic.
#[derive(Clone, Debug)]
pub struct Harmonic {
    pub l: u32,
    pub m: i32,
    /// q of the normalisation √(q/π).
    pub q: BigRational,
    /// Coefficients of Q_lm by ascending power of z.
    pub legendre: Vec<BigInt>,
}

impl Harmonic {
    pub fn new(l: u32, m: i32) -> Self {
        assert!(m.unsigned_abs() <= l, "|m| must not exceed l");
        let am = m.unsigned_abs();
        // Rodrigues: P_l^m(z) = (-1)^m ρ^m / (2^l l!) · d^(l+m)/dz^(l+m) (z²-1)^l.
        let mut rodrigues = vec![BigInt::zero(); 2 * l as usize + 1];
        for k in 0..=l {
            let c = binomial(l, k);
            rodrigues[2 * k as usize] = if (l - k).is_multiple_of(2) { c } else { -c };
        }
        let derivatives = (l + am) as usize;
        let mut legendre: Vec<BigInt> = (derivatives..rodrigues.len())
            .map(|n| &rodrigues[n] * falling_factorial(n as u32, derivatives as u32))
            .collect();
        if am % 2 == 1 {
            legendre.iter_mut().for_each(|c| *c = -c.clone());
        }
        let content = legendre.iter().fold(BigInt::zero(), |g, c| g.gcd(c));
        legendre.iter_mut().for_each(|c| *c /= &content);
        let scale = BigRational::new(content, BigInt::from(2).pow(l) * factorial(l));
        let azimuthal = if m == 0 { 1 } else { 2 };
        let q = BigRational::new(
            BigInt::from(azimuthal * (2 * l + 1)) * factorial(l - am),
            BigInt::from(4) * factorial(l + am),
        ) * &scale
            * &scale;
        Harmonic { l, m, q, legendre }
    }

    pub fn index(&self) -> usize {
        index(self.l, self.m)
    }

    /// The normalisation √(q/π) as an exact radical.
    pub fn normalisation(&self) -> Radical {
        Radical::sqrt(self.q.clone()).mul(&Radical::pi_power(-1))
    }

    /// A_m(x, y)·Q_lm(z) as a polynomial in x, y, z (so Y = √(q/π)·p on the sphere).
    pub fn polynomial(&self) -> Polynomial {
        let mut p = Polynomial::default();
        for (a, ca) in azimuthal_polynomial(self.m) {
            for (n, cz) in self.legendre.iter().enumerate() {
                if !cz.is_zero() {
                    p.add_term([a[0], a[1], n as u32], &ca * cz);
                }
            }
        }
        p
    }
}

/// All harmonics of `bands` bands in ACN order.
pub fn basis(bands: u32) -> Vec<Harmonic> {
    (0..bands)
        .flat_map(|l| (-(l as i32)..=l as i32).map(move |m| Harmonic::new(l, m)))
        .collect()
}

/// Re (x+iy)^m (m ≥ 0) or Im (x+iy)^|m| (m < 0) as (exponents of x, y) → coefficient.
fn azimuthal_polynomial(m: i32) -> Vec<([u32; 2], BigInt)> {
    let am = m.unsigned_abs();
    // (x+iy)^n = Σ_k C(n,k) x^(n-k) i^k y^k; i^k is real for even k.
    (0..=am)
        .filter(|k| (k % 2 == 0) == (m >= 0))
        .map(|k| {
            let i_power = if m >= 0 { k / 2 } else { (k - 1) / 2 };
            let c = binomial(am, k);
            let c = if i_power % 2 == 0 { c } else { -c };
            ([am - k, k], c)
        })
        .collect()
}

/// A polynomial in x, y, z with integer coefficients.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Polynomial {
    terms: BTreeMap<[u32; 3], BigInt>,
}

impl Polynomial {
    pub fn add_term(&mut self, exponents: [u32; 3], c: BigInt) {
        let entry = self.terms.entry(exponents).or_insert_with(BigInt::zero);
        *entry += c;
        if entry.is_zero() {
            self.terms.remove(&exponents);
        }
    }

    pub fn terms(&self) -> impl Iterator<Item = (&[u32; 3], &BigInt)> {
        self.terms.iter()
    }

    pub fn mul(&self, other: &Polynomial) -> Polynomial {
        let mut out = Polynomial::default();
        for (ea, ca) in &self.terms {
            for (eb, cb) in &other.terms {
                out.add_term([ea[0] + eb[0], ea[1] + eb[1], ea[2] + eb[2]], ca * cb);
            }
        }
        out
    }

    /// p(f(x, y, z)) for a signed permutation f of the axes: `axes[i]` is
    /// (source axis, negate) of the new coordinate i.
    pub fn substitute_axes(&self, axes: [(usize, bool); 3]) -> Polynomial {
        let mut out = Polynomial::default();
        for (e, c) in &self.terms {
            let mut exponents = [0u32; 3];
            let mut negative = false;
            for (new_axis, &(source, negate)) in axes.iter().enumerate() {
                exponents[source] += e[new_axis];
                negative ^= negate && e[new_axis] % 2 == 1;
            }
            out.add_term(exponents, if negative { -c.clone() } else { c.clone() });
        }
        out
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
}

pub fn factorial(n: u32) -> BigInt {
    (1..=n).fold(BigInt::one(), |acc, k| acc * k)
}

fn falling_factorial(n: u32, k: u32) -> BigInt {
    (n - k + 1..=n).fold(BigInt::one(), |acc, j| acc * j)
}

pub fn binomial(n: u32, k: u32) -> BigInt {
    falling_factorial(n, k) / factorial(k)
}
