//! Exact integrals over the unit sphere and the caps z ≥ C of rational C
//! (the upper hemisphere is C = 0).
//!
//! All results are a rational multiple of π, returned as that rational.

use std::collections::HashMap;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};

use super::cut::Cut;
use super::radical::Radical;
use super::sh::{Harmonic, Polynomial, binomial};

/// Where an integral runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Domain {
    Sphere,
    /// The cap z ≥ C, for C in [−1, 1].
    Above(Cut),
}

impl Domain {
    /// z ≥ 0.
    pub const UPPER_HEMISPHERE: Domain = Domain::Above(Cut::ZERO);
}

/// ∫ z^n (1−z²)^s dz over [−1, 1] (sphere) or [C, 1] (the cap z ≥ C).
pub fn z_moment(n: u32, s: u32, domain: Domain) -> BigRational {
    let lower = match domain {
        Domain::Sphere if n % 2 == 1 => return BigRational::zero(),
        Domain::Sphere => BigRational::from(BigInt::from(-1)),
        Domain::Above(cut) => cut.value(),
    };
    // (1−z²)^s = Σ_k (−1)^k C(s, k) z^2k, and ∫_C^1 z^e dz = (1 − C^(e+1))/(e+1).
    (0..=s)
        .map(|k| {
            let c = binomial(s, k);
            let c = if k % 2 == 0 { c } else { -c };
            let e = n + 2 * k + 1;
            (BigRational::one() - num_traits::pow(lower.clone(), e as usize))
                * BigRational::new(c, BigInt::from(e))
        })
        .sum()
}

fn double_factorial(n: i64) -> BigInt {
    let mut acc = BigInt::one();
    let mut k = n;
    while k > 1 {
        acc *= k;
        k -= 2;
    }
    acc
}

/// (1/π) ∫ x^a y^b z^c dω, by the closed forms of docs/math.md, "Exactness".
pub fn monomial_integral(a: u32, b: u32, c: u32, domain: Domain) -> BigRational {
    let df = |n: u32| double_factorial(n as i64 - 1);
    match domain {
        Domain::Sphere => {
            if a % 2 == 1 || b % 2 == 1 || c % 2 == 1 {
                return BigRational::zero();
            }
            BigRational::new(
                BigInt::from(4) * df(a) * df(b) * df(c),
                double_factorial((a + b + c + 1) as i64),
            )
        }
        Domain::Above(_) => {
            if a % 2 == 1 || b % 2 == 1 {
                return BigRational::zero();
            }
            BigRational::new(
                BigInt::from(2) * df(a) * df(b),
                double_factorial((a + b) as i64),
            ) * z_moment(c, (a + b) / 2, domain)
        }
    }
}

/// (1/π) ∫ p dω for a polynomial p in x, y, z.
pub fn integrate_polynomial(p: &Polynomial, domain: Domain) -> BigRational {
    p.terms()
        .map(|(e, c)| monomial_integral(e[0], e[1], e[2], domain) * c)
        .sum()
}

/// (1/π) ∫₀^{2π} Π trig(m φ) dφ, with trig = cos for m > 0, sin(|m|φ) for
/// m < 0 and 1 for m = 0.
pub fn azimuthal_integral(orders: &[i32]) -> BigRational {
    let active: Vec<i32> = orders.iter().copied().filter(|&m| m != 0).collect();
    let sines = active.iter().filter(|&&m| m < 0).count();
    if sines % 2 == 1 {
        // An odd function of φ.
        return BigRational::zero();
    }
    // Expand each factor into e^{±i|m|φ}; only the constant term survives.
    let mut total = BigInt::zero();
    for signs in 0u32..(1 << active.len()) {
        let mut frequency = 0i64;
        let mut coefficient = 1i64;
        for (bit, &m) in active.iter().enumerate() {
            let s = if signs >> bit & 1 == 1 { -1 } else { 1 };
            frequency += s * m.unsigned_abs() as i64;
            if m < 0 {
                coefficient *= s;
            }
        }
        if frequency == 0 {
            total += coefficient;
        }
    }
    // Each factor carries 1/2, each sine 1/i (paired into (−1)^(sines/2)),
    // and the integral of the constant term is 2π.
    let sign = if (sines / 2) % 2 == 0 { 1 } else { -1 };
    BigRational::new(total * 2 * sign, BigInt::one() << active.len())
}

/// Integrates products of harmonics times z^k by separation of φ and z,
/// caching the z moments it needs.
pub struct Integrator {
    domain: Domain,
    moments: HashMap<(u32, u32), BigRational>,
}

impl Integrator {
    pub fn new(domain: Domain) -> Self {
        Integrator {
            domain,
            moments: HashMap::new(),
        }
    }

    fn moment(&mut self, n: u32, s: u32) -> &BigRational {
        let domain = self.domain;
        self.moments
            .entry((n, s))
            .or_insert_with(|| z_moment(n, s, domain))
    }

    /// ∫ Π Y · z^z_power dω, exactly.
    pub fn product(&mut self, factors: &[&Harmonic], z_power: u32) -> Radical {
        let orders: Vec<i32> = factors.iter().map(|h| h.m).collect();
        let azimuthal = azimuthal_integral(&orders);
        if azimuthal.is_zero() {
            return Radical::zero();
        }
        // A non-zero azimuthal integral needs Σ ±|m| = 0, so Σ|m| is even.
        let s = orders.iter().map(|m| m.unsigned_abs()).sum::<u32>() / 2;
        let mut legendre = vec![BigInt::one()];
        for h in factors {
            legendre = multiply(&legendre, &h.legendre);
        }
        let mut z_integral = BigRational::zero();
        for (n, c) in legendre.iter().enumerate() {
            if !c.is_zero() {
                z_integral += self.moment(n as u32 + z_power, s) * c;
            }
        }
        let q: BigRational = factors.iter().map(|h| h.q.clone()).product();
        Radical::sqrt(q)
            .mul(&Radical::pi_power(2 - factors.len() as i32))
            .mul(&Radical::from_rational(azimuthal * z_integral))
    }
}

fn multiply(a: &[BigInt], b: &[BigInt]) -> Vec<BigInt> {
    let mut out = vec![BigInt::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            if !y.is_zero() {
                out[i + j] += x * y;
            }
        }
    }
    out
}
