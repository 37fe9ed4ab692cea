//! The low-order forms engines ship (docs/math.md, "Low-order forms"):
//! Geomerics' non-linear L1 irradiance, ZH3 (stored and hallucinated),
//! the dominant light of a probe, and the small linear helpers (L2→L1,
//! lerp, evaluate, the cosine convolution).
//!
//! Each is built from its formula with exact constants; where the formula
//! divides by L0 or normalises L1, the divisor is held at or above the
//! smallest normal f32, 2⁻¹²⁶, so that a channel with L0 = 0
//! or L1 = 0 gives the formula's limit (0 or the ambient term), never NaN.
//! Written u for the L1 vector, a probe's radiance is
//! L(ω) = L0·Y00 + √(3/4π)·u·ω, u = (−L_11, −L_1−1, L_10) with the
//! Condon–Shortley phase.
//!
//! `geomerics`, `zh3`, `dominant` and `linear` hold the forms; this file
//! the pieces they share (exact constants, the probe's L0 and L1, floored
//! divisors and powers).

mod dominant;
mod geomerics;
mod linear;
mod zh3;

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::exact::Radical;
use crate::ir::{Builtin, FunctionBuilder, Operand};

pub use dominant::{
    dominant_colour, dominant_direction, dominant_direction_rgb, dominant_specular,
    dominant_specular_rgb,
};
pub use geomerics::{geomerics_irradiance, geomerics_irradiance_prescaled, prescale_geomerics};
pub(in crate::methods) use linear::evaluate_channels;
pub use linear::{convolve_cos, evaluate, evaluate_rgb, l1_form, lerp};
pub use zh3::{
    zh3_hallucinate_irradiance, zh3_hallucinate_irradiance_rgb, zh3_irradiance,
    zh3_luminance_irradiance, zh3_luminance_project, zh3_project,
};

fn rational(numerator: i64, denominator: i64) -> Radical {
    Radical::from_rational(BigRational::new(
        BigInt::from(numerator),
        BigInt::from(denominator),
    ))
}

/// √(numerator/denominator)·√π.
fn root_pi(numerator: i64, denominator: i64) -> Radical {
    Radical::sqrt(BigRational::new(
        BigInt::from(numerator),
        BigInt::from(denominator),
    ))
    .mul(&Radical::pi_power(1))
}

fn constant(c: Radical) -> Operand {
    Operand::Const(c)
}

/// 2⁻¹²⁶, the smallest normal f32: the floor of every divisor and root.
fn smallest_normal() -> Radical {
    Radical::from_rational(BigRational::new(BigInt::from(1), BigInt::from(2).pow(126)))
}

/// L0 and the L1 vector u = (−L_11, −L_1−1, L_10) of a probe's first four coefficients.
struct Linear {
    l0: Operand,
    u: [Operand; 3],
}

fn linear_part(f: &mut FunctionBuilder, l: &[Operand]) -> Linear {
    let minus = Radical::from_integer(-1);
    Linear {
        l0: l[0].clone(),
        u: [
            f.linear(vec![(minus.clone(), l[3].clone())]),
            f.linear(vec![(minus, l[1].clone())]),
            l[2].clone(),
        ],
    }
}

/// Σ a_i·b_i.
fn dot(f: &mut FunctionBuilder, a: &[Operand], b: &[Operand]) -> Operand {
    let terms = a
        .iter()
        .zip(b)
        .map(|(x, y)| (Radical::one(), f.mul(x.clone(), y.clone())))
        .collect();
    f.linear(terms)
}

/// max(x, 2⁻¹²⁶).
fn floored(f: &mut FunctionBuilder, x: Operand) -> Operand {
    f.builtin(Builtin::Max, vec![x, constant(smallest_normal())])
}

/// 1/|v| for |v|² = `length2`, floored: 2⁶³ for v = 0, which every use
/// multiplies by something that vanishes with v.
fn inverse_length(f: &mut FunctionBuilder, length2: &Operand) -> Operand {
    let floor = floored(f, length2.clone());
    f.builtin(Builtin::InverseSqrt, vec![floor])
}

/// x^p for x ≥ 0, x floored so that log2 of it (WGSL's pow) stays finite.
fn power(f: &mut FunctionBuilder, x: Operand, p: Operand) -> Operand {
    let x = floored(f, x);
    f.builtin(Builtin::Pow, vec![x, p])
}

/// The channel `c` of interleaved RGB values, `count` of them.
fn channel(rgb: &[Operand], c: usize, count: usize) -> Vec<Operand> {
    rgb.iter().skip(c).step_by(3).take(count).cloned().collect()
}
