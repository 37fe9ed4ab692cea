//! Correct rounding of exact values to binary floating point.
//!
//! A value is enclosed in a rational interval that shrinks as the working
//! precision grows (Ziv's strategy); it is rounded once both ends of the
//! interval round to the same float.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use num_bigint::{BigInt, BigUint};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::cache::{PerKey, shared};

/// The binary formats shgen rounds to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    F32,
    F64,
}

impl Format {
    fn mantissa_bits(self) -> u64 {
        match self {
            Format::F32 => 24,
            Format::F64 => 53,
        }
    }

    /// Exponent of the least significant bit of the smallest subnormal.
    fn min_lsb_exponent(self) -> i64 {
        match self {
            Format::F32 => -149,
            Format::F64 => -1074,
        }
    }

    /// Exponent at which values overflow to infinity.
    fn overflow_exponent(self) -> i64 {
        match self {
            Format::F32 => 128,
            Format::F64 => 1024,
        }
    }
}

/// Rounds a rational to the nearest float of `format`, ties to even, as f64.
pub fn round_rational(value: &BigRational, format: Format) -> f64 {
    if value.is_zero() {
        return 0.0;
    }
    let negative = value.is_negative();
    let numer = value.numer().magnitude().clone();
    let denom = value.denom().magnitude().clone();
    let magnitude = round_positive(&numer, &denom, format);
    if negative { -magnitude } else { magnitude }
}

fn round_positive(numer: &BigUint, denom: &BigUint, format: Format) -> f64 {
    // Choose the exponent e of the last kept bit: numer/denom = q·2^e with
    // q holding `mantissa_bits` bits (fewer for subnormals).
    let mantissa_bits = format.mantissa_bits() as i64;
    let mut e = numer.bits() as i64 - denom.bits() as i64 - mantissa_bits;
    // Make sure 2^(bits-1) <= numer/denom / 2^e < 2^bits.
    loop {
        let (q, _) = scaled_div(numer, denom, e);
        if q.bits() as i64 > mantissa_bits {
            e += 1;
        } else if (q.bits() as i64) < mantissa_bits {
            e -= 1;
        } else {
            break;
        }
    }
    let e = e.max(format.min_lsb_exponent());
    let (mut q, remainder_twice_cmp) = scaled_div(numer, denom, e);
    // remainder_twice_cmp: ordering of 2·remainder against the divisor.
    let round_up = match remainder_twice_cmp {
        std::cmp::Ordering::Greater => true,
        std::cmp::Ordering::Equal => q.is_odd(),
        std::cmp::Ordering::Less => false,
    };
    if round_up {
        q += 1u32;
    }
    let top = q.bits() as i64 + e;
    if top > format.overflow_exponent() {
        return f64::INFINITY;
    }
    // q fits in 54 bits, so the conversion and the scaling below are exact.
    let q = u64::try_from(&q).expect("mantissa fits in 64 bits") as f64;
    q * 2f64.powi(e as i32)
}

/// Returns floor(numer / denom / 2^e) and how twice the remainder compares to
/// the divisor.
fn scaled_div(numer: &BigUint, denom: &BigUint, e: i64) -> (BigUint, std::cmp::Ordering) {
    let (n, d) = if e >= 0 {
        (numer.clone(), denom << (e as u64))
    } else {
        (numer << ((-e) as u64), denom.clone())
    };
    let (q, r) = n.div_rem(&d);
    let twice = r << 1u32;
    (q, twice.cmp(&d))
}

/// Integers (lo, hi) with lo/2^bits ≤ π ≤ hi/2^bits and hi − lo small
/// (a few units), from Machin's formula. Cached per precision: every
/// rounding needs them.
fn pi_bounds(bits: u64) -> Arc<(BigUint, BigUint)> {
    static CACHE: PerKey<(BigUint, BigUint), u64> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bits, compute_pi_bounds)
}

fn compute_pi_bounds(bits: u64) -> (BigUint, BigUint) {
    // Fixed point with `guard` extra bits; each arctan term is truncated, so
    // the absolute error of each series stays below (terms + 2) units.
    let guard = 16u64;
    let one = BigInt::one() << (bits + guard);
    let (a5, err5) = arctan_inverse(5, &one);
    let (a239, err239) = arctan_inverse(239, &one);
    let approx: BigInt = a5 * 16 - a239 * 4;
    let error = BigInt::from(16 * err5 + 4 * err239);
    let lo: BigInt = (&approx - &error) >> guard;
    let hi: BigInt = ((&approx + &error) >> guard) + 1;
    let (lo, hi) = (
        lo.to_biguint().expect("π > 0"),
        hi.to_biguint().expect("π > 0"),
    );
    (lo, hi)
}

/// Rational bounds lo ≤ π ≤ hi, about 2^-bits apart.
pub fn pi_interval(bits: u64) -> (BigRational, BigRational) {
    let (lo, hi) = pi_bounds(bits).as_ref().clone();
    let scale = BigInt::one() << bits;
    (
        BigRational::new(lo.into(), scale.clone()),
        BigRational::new(hi.into(), scale),
    )
}

/// Rounds to `format`, once, an irrational number known by `bounds(bits)`:
/// rational lo ≤ x ≤ hi that shrink as `bits` grows. Ziv's strategy: the
/// precision doubles until both bounds round to the same float.
pub fn round_enclosed(format: Format, bounds: impl Fn(u64) -> (BigRational, BigRational)) -> f64 {
    let mut bits = 96;
    loop {
        let (lo, hi) = bounds(bits);
        let (a, b) = (round_rational(&lo, format), round_rational(&hi, format));
        if a == b {
            return a;
        }
        assert!(bits < 1 << 16, "bounds that do not shrink");
        bits *= 2;
    }
}

/// Rounds ±√(square·π^pi_half) to `format`, once, from the exact value.
///
/// Bounds on the value are dyadic (m/2^k) and shrink as the precision
/// doubles until both round to the same float (Ziv). The value is
/// irrational here, so the loop ends.
pub fn round_sqrt_pi_power(square: &BigRational, pi_half: i32, format: Format) -> f64 {
    let (p, q) = (square.numer().magnitude(), square.denom().magnitude());
    let power = pi_half.unsigned_abs();
    let mut bits = 96u64;
    loop {
        let pi_bits = bits + 8 * power as u64;
        let bounds = pi_bounds(pi_bits);
        let (pi_lo, pi_hi) = (bounds.0.pow(power), bounds.1.pow(power));
        let scale = BigUint::one() << (pi_bits * power as u64);
        // value² ∈ [a_lo/b_lo, a_hi/b_hi].
        let (a_lo, b_lo, a_hi, b_hi) = if pi_half >= 0 {
            (p * &pi_lo, q * &scale, p * &pi_hi, q * &scale)
        } else {
            (p * &scale, q * &pi_hi, p * &scale, q * &pi_lo)
        };
        let lo = sqrt_floor_dyadic(&a_lo, &b_lo, bits, false);
        let hi = sqrt_floor_dyadic(&a_hi, &b_hi, bits, true);
        let (lo, hi) = (
            round_positive(&lo.0, &lo.1, format),
            round_positive(&hi.0, &hi.1, format),
        );
        if lo == hi {
            return lo;
        }
        bits *= 2;
    }
}

/// A dyadic bound (m, 2^k) on √(a/b) with about `bits` significant bits:
/// below it, or above it when `upper`.
fn sqrt_floor_dyadic(a: &BigUint, b: &BigUint, bits: u64, upper: bool) -> (BigUint, BigUint) {
    let k = (bits as i64 + (b.bits() as i64 - a.bits() as i64) / 2 + 2).max(0) as u64;
    let (quotient, remainder) = (a << (2 * k)).div_rem(b);
    let root = quotient.sqrt();
    let exact = remainder.is_zero() && &root * &root == quotient;
    let m = if upper && !exact { root + 1u32 } else { root };
    (m, BigUint::one() << k)
}

/// arctan(1/x) in fixed point with unit `one`, and a bound on the error in units.
fn arctan_inverse(x: u64, one: &BigInt) -> (BigInt, u64) {
    let x2 = BigInt::from(x * x);
    let mut power = one / BigInt::from(x);
    let mut sum = power.clone();
    let mut n = 1u64;
    let mut terms = 1u64;
    loop {
        power /= &x2;
        if power.is_zero() {
            break;
        }
        let term = &power / BigInt::from(2 * n + 1);
        if n % 2 == 1 {
            sum -= term;
        } else {
            sum += term;
        }
        n += 1;
        terms += 1;
    }
    // Each division truncates by less than one unit; the tail of the
    // alternating series is below the last (zero) power, so below one unit.
    (sum, 2 * terms + 2)
}
