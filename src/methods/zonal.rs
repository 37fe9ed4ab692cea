//! Zonal harmonics computed at run time: a spherical cap, a normalized
//! Phong lobe, and the rotation of zonal coefficients to an axis.
//!
//! A function g(cos θ) symmetric about +z has z_l = 2π ∫₋₁¹ g(t)·Y_l0(t) dt;
//! rotated to the axis d its coefficients are c_lm = √(4π/(2l+1))·z_l·Y_lm(d).

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::brackets::Window;
use crate::exact::{Radical, coefficient_count, index};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

fn rational(numerator: u32, denominator: u32) -> Radical {
    Radical::from_rational(BigRational::new(
        BigInt::from(numerator),
        BigInt::from(denominator),
    ))
}

/// √(numerator/denominator)·π^(pi_half/2).
fn root(numerator: u32, denominator: u32, pi_half: i32) -> Radical {
    Radical::sqrt(BigRational::new(
        BigInt::from(numerator),
        BigInt::from(denominator),
    ))
    .mul(&Radical::pi_power(pi_half))
}

fn constant(value: u32) -> Operand {
    Operand::Const(Radical::from_integer(value.into()))
}

/// `cap_zh(cos_alpha: f32) -> array<f32, N>`: z_l of the indicator of a
/// spherical cap of half-angle α about +z (unit radiance).
///
/// z_0 = √π·(1 − cos α) and z_l = √(π/(2l+1))·[P_{l−1}(cos α) − P_{l+1}(cos α)].
/// The bracket is evaluated as (2l+1)/(l(l+1))·(1 − c)(1 + c)·P′_l(c), from
/// (1 − c²)·P′_l = l(l+1)/(2l+1)·(P_{l−1} − P_{l+1}), so that small caps lose
/// nothing to cancellation: 1 − c is exact in floating point for c ≥ ½, and
/// P′_l (Bonnet's recurrence and P′_{n+1} = P′_{n−1} + (2n+1)·P_n, exact
/// rational constants) is near l(l+1)/2 there. A sphere light of radius ρ
/// at distance d has sin α = ρ/d.
pub fn cap_zh(bands: u32) -> Function {
    windowed_cap_zh(bands, Window::NONE)
}

/// The doc comment of a ZH helper under `window`.
fn under(doc: &str, window: Window) -> String {
    match window.is_none() {
        true => doc.to_string(),
        false => format!("{doc} Windowed by {window}: z_l scaled by w_l."),
    }
}

/// [`cap_zh`] with each z_l scaled by `window`'s w_l, folded into its constant.
pub fn windowed_cap_zh(bands: u32, window: Window) -> Function {
    let w = window.weights(bands);
    let mut f = FunctionBuilder::new(
        Name::CapZh,
        under(
            "z_l of a spherical cap of half-angle α about +z with unit radiance, from cos α.",
            window,
        ),
    );
    let c = f.param("cos_alpha", Role::CapCosine).remove(0);
    let one_minus = f.sub(constant(1), c.clone());
    let one_plus = f.add(constant(1), c.clone());
    let sin2 = f.mul(one_minus.clone(), one_plus);
    // P_n(c) and P′_n(c) for n < bands.
    let mut p = vec![constant(1), c.clone()];
    let mut dp = vec![Operand::Const(Radical::zero()), constant(1)];
    for n in 1..bands.saturating_sub(1) {
        let i = n as usize;
        let cp = f.mul(c.clone(), p[i].clone());
        let next = f.linear(vec![
            (rational(2 * n + 1, n + 1), cp),
            (rational(n, n + 1).neg(), p[i - 1].clone()),
        ]);
        p.push(next);
        let next_derivative = f.linear(vec![
            (Radical::one(), dp[i - 1].clone()),
            (Radical::from_integer((2 * n + 1).into()), p[i].clone()),
        ]);
        dp.push(next_derivative);
    }
    let weight = |l: u32| Radical::from_rational(w[l as usize].clone());
    let mut z = vec![f.linear(vec![(Radical::pi_power(1).mul(&weight(0)), one_minus)])];
    for l in 1..bands {
        // √(π/(2l+1))·(2l+1)/(l(l+1)) = √((2l+1)π)/(l(l+1)).
        let factor = root(2 * l + 1, 1, 1)
            .div(&Radical::from_integer((l * (l + 1)).into()))
            .mul(&weight(l));
        let scaled = f.mul(sin2.clone(), dp[l as usize].clone());
        z.push(f.linear(vec![(factor, scaled)]));
    }
    f.finish(Ty::Array(bands as usize), z)
}

/// `phong_zh(s: f32) -> array<f32, N>`: z_l of the normalized Phong lobe
/// g(cos θ) = (s+1)/(2π)·max(0, cos θ)^s about +z, for a run-time exponent s > −1.
///
/// z_l = √((2l+1)/4π)·J_l with J_l = (s+1)·∫₀¹ t^s P_l(t) dt: J_0 = 1,
/// J_1 = (s+1)/(s+2) and J_l = (s−l+2)/(s+l+1)·J_{l−2}. Each step multiplies
/// by one rounded quotient, so the relative error grows only linearly in l,
/// at every s (the factors are positive for s > l − 2 and cannot cancel).
/// s = 1 gives the clamped cosine divided by π.
pub fn phong_zh(bands: u32) -> Function {
    windowed_phong_zh(bands, Window::NONE)
}

/// [`phong_zh`] with each z_l scaled by `window`'s w_l, folded into its constant.
pub fn windowed_phong_zh(bands: u32, window: Window) -> Function {
    let w = window.weights(bands);
    let mut f = FunctionBuilder::new(
        Name::PhongZh,
        under(
            "z_l of the normalized Phong lobe (s+1)/(2π)·max(0, cos θ)^s about +z.",
            window,
        ),
    );
    let s = f.param("s", Role::Exponent).remove(0);
    let mut j = vec![constant(1)];
    for l in 1..bands {
        // s − l + 2 and s + l + 1.
        let numerator = match l {
            1 => f.add(s.clone(), constant(1)),
            2 => s.clone(),
            _ => f.sub(s.clone(), constant(l - 2)),
        };
        let denominator = f.add(s.clone(), constant(l + 1));
        let ratio = f.div(numerator, denominator);
        let previous = if l == 1 {
            constant(1)
        } else {
            j[l as usize - 2].clone()
        };
        j.push(f.mul(ratio, previous));
    }
    let z = j
        .into_iter()
        .enumerate()
        .map(|(l, jl)| {
            let factor = root(2 * l as u32 + 1, 4, -1).mul(&Radical::from_rational(w[l].clone()));
            f.linear(vec![(factor, jl)])
        })
        .collect();
    f.finish(Ty::Array(bands as usize), z)
}

/// `zh_rotate(z: array<f32, N>, d: vec3) -> array<f32, N²>`: the zonal
/// coefficients z rotated from +z to the unit axis d,
/// c_lm = √(4π/(2l+1))·z_l·Y_lm(d), with Y(d) from a call to `eval`.
pub fn zh_rotate(bands: u32) -> Function {
    let count = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        Name::ZhRotate,
        "Zonal coefficients z about +z rotated to the axis d: c_lm = √(4π/(2l+1))·z_l·Y_lm(d).",
    );
    let z = f.param("z", Role::Zonal { bands });
    let d = f.param("d", Role::Direction);
    let y = f.call(Name::Eval, vec![d], Ty::Array(count));
    // Y_00 = 1/√(4π), so c_00 = z_0 exactly.
    let mut c = vec![z[0].clone(); count];
    for l in 1..bands {
        let scaled = f.linear(vec![(root(4, 2 * l + 1, 1), z[l as usize].clone())]);
        for m in -(l as i32)..=l as i32 {
            let i = index(l, m);
            c[i] = f.mul(scaled.clone(), y[i].clone());
        }
    }
    f.finish(Ty::Array(count), c)
}
