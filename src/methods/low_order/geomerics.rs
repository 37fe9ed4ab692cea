//! Geomerics' non-linear L1 irradiance (Hazel's normalisation, exact) and
//! its pre-scaled probe of six floats.

use num_rational::BigRational;

use super::{
    Linear, constant, dot, floored, inverse_length, linear_part, power, rational, root_pi,
};
use crate::exact::Radical;
use crate::ir::{
    Builtin, Function, FunctionBuilder, GEOMERICS_COEFFICIENTS, Name, Operand, Role, Ty,
};

/// `geomerics_irradiance(l, n) -> f32`: Hazel's non-linear L1 irradiance.
///
/// With R0 = L0·Y00 and R1 = u/(2√(3π)) the mean radiance and its first
/// moment, r = |R1|/R0 = |u|/(√3·L0), q = (1 + û·n)/2, p = 1 + 2r and
/// a = (1 − r)/(1 + r), E = π·R0·(a + (1 − a)(p + 1)·q^p)
/// = (√π/2)·L0·(a + 4r·q^p). It is non-negative, its mean over the sphere
/// is the exact mean irradiance, and r ≤ 1 for any radiance ≥ 0 (held so).
pub fn geomerics_irradiance(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::GeomericsIrradiance,
        "Geomerics' non-linear L1 irradiance E(n) = (√π/2)·L0·(a + 4r·q^p), r = |u|/(√3·L0), q = (1 + û·n)/2, p = 1 + 2r, a = (1 − r)/(1 + r) (Hazel 2017, normalised exactly).",
    );
    let l = f.param("l", Role::Probe { bands });
    let n = f.param("n", Role::Direction);
    let linear = linear_part(&mut f, &l);
    let shape = geomerics_shape(&mut f, &linear);
    let un = dot(&mut f, &linear.u, &n);
    let scaled = f.mul(shape.half_inverse_length.clone(), un);
    let q = f.linear(vec![
        (rational(1, 2), constant(Radical::one())),
        (Radical::one(), scaled),
    ]);
    let lobe = power(&mut f, q, shape.p);
    let scaled = f.mul(shape.lobe, lobe);
    let e = f.linear(vec![
        (Radical::one(), shape.ambient),
        (Radical::one(), scaled),
    ]);
    f.finish(Ty::Scalar, vec![e])
}

/// What Geomerics' irradiance takes from the probe alone.
struct GeomericsShape {
    /// 1/(2|u|), so that q = 1/2 + (u·n)/(2|u|).
    half_inverse_length: Operand,
    /// p = 1 + 2r.
    p: Operand,
    /// A = (√π/2)·L0·a.
    ambient: Operand,
    /// B = 2√π·L0·r.
    lobe: Operand,
}

fn geomerics_shape(f: &mut FunctionBuilder, linear: &Linear) -> GeomericsShape {
    let length2 = dot(f, &linear.u, &linear.u);
    let inverse = inverse_length(f, &length2);
    let length = f.mul(length2, inverse.clone());
    let scaled_l0 = f.linear(vec![(
        Radical::sqrt(BigRational::from_integer(3.into())),
        linear.l0.clone(),
    )]);
    let divisor = floored(f, scaled_l0);
    let quotient = f.div(length, divisor);
    let r = f.builtin(Builtin::Min, vec![quotient, constant(Radical::one())]);
    let p = f.linear(vec![
        (Radical::one(), constant(Radical::one())),
        (Radical::from_integer(2), r.clone()),
    ]);
    let below = f.linear(vec![
        (Radical::one(), constant(Radical::one())),
        (Radical::from_integer(-1), r.clone()),
    ]);
    let above = f.linear(vec![
        (Radical::one(), constant(Radical::one())),
        (Radical::one(), r.clone()),
    ]);
    let a = f.div(below, above);
    let l0_a = f.mul(linear.l0.clone(), a);
    let ambient = f.linear(vec![(root_pi(1, 4), l0_a)]);
    let l0_r = f.mul(linear.l0.clone(), r);
    let lobe = f.linear(vec![(root_pi(4, 1), l0_r)]);
    let half_inverse_length = f.linear(vec![(rational(1, 2), inverse)]);
    GeomericsShape {
        half_inverse_length,
        p,
        ambient,
        lobe,
    }
}

/// `prescale_geomerics(l) -> array<f32, 6>`: once per probe, (w, p, A, B)
/// with E(n) = A + B·q^p, q = 1/2 + w·n: w = û/2 and the rest as in
/// [`geomerics_irradiance`].
pub fn prescale_geomerics(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::PrescaleGeomerics,
        format!(
            "Once per probe: (w, p, A, B) with E(n) = A + B·q^p, q = 1/2 + w·n, for {}.",
            Name::GeomericsIrradiancePrescaled
        ),
    );
    let l = f.param("l", Role::Probe { bands });
    let linear = linear_part(&mut f, &l);
    let shape = geomerics_shape(&mut f, &linear);
    let mut outputs: Vec<Operand> = linear
        .u
        .iter()
        .map(|u| f.mul(u.clone(), shape.half_inverse_length.clone()))
        .collect();
    outputs.extend([shape.p, shape.ambient, shape.lobe]);
    f.finish(Ty::Array(GEOMERICS_COEFFICIENTS), outputs)
}

/// `geomerics_irradiance_prescaled(g, n) -> f32`: E(n) = A + B·q^p,
/// q = 1/2 + w·n, from [`prescale_geomerics`]'s g = (w, p, A, B).
pub fn geomerics_irradiance_prescaled(_bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::GeomericsIrradiancePrescaled,
        format!(
            "Geomerics' L1 irradiance E(n) = A + B·(1/2 + w·n)^p from g = {}(L).",
            Name::PrescaleGeomerics
        ),
    );
    let g = f.param("g", Role::Geomerics { rgb: false });
    let n = f.param("n", Role::Direction);
    let wn = dot(&mut f, &g[..3], &n);
    let q = f.linear(vec![
        (rational(1, 2), constant(Radical::one())),
        (Radical::one(), wn),
    ]);
    let lobe = power(&mut f, q, g[3].clone());
    let scaled = f.mul(g[5].clone(), lobe);
    let e = f.linear(vec![
        (Radical::one(), g[4].clone()),
        (Radical::one(), scaled),
    ]);
    f.finish(Ty::Scalar, vec![e])
}
