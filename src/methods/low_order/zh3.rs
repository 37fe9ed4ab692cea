//! ZH3: the zonal coefficient of band 2 about the probe's own or the
//! luminance L1 axis, its irradiance, and the hallucinated ZH3 of L1 alone.

use num_bigint::BigInt;
use num_rational::BigRational;

use super::{
    Linear, channel, constant, dot, floored, inverse_length, linear_part, rational, root_pi,
};
use crate::exact::{Harmonic, Polynomial, Radical, coefficient_count, index};
use crate::ir::{Builtin, Function, FunctionBuilder, Name, Operand, Role, Ty, ZH3_COEFFICIENTS};

/// Rec. 709 luminance weights, which sum to 1 (ZH3's shared axis).
const LUMINANCE: [(i64, i64); 3] = [(2126, 10000), (7152, 10000), (722, 10000)];

/// ZH3's hallucination fit z = L0·(a·r + b·r²), r = |L1|/L0: (a, b) = (0.08, 0.6),
/// Roughton et al. 2024, fitted to production probes; not exact mathematics.
const HALLUCINATION_FIT: [(i64, i64); 2] = [(2, 25), (3, 5)];

/// The irradiance of L0 and L1 alone at n: Â0·Y00·L0 + Â1·√(3/4π)·(u·n) =
/// (√π/2)·L0 + √(π/3)·(u·n), from `u·n`.
fn linear_irradiance(f: &mut FunctionBuilder, linear: &Linear, un: Operand) -> Operand {
    f.linear(vec![
        (root_pi(1, 4), linear.l0.clone()),
        (root_pi(1, 3), un),
    ])
}

/// Â2·Y20's constant: (π/4)·√(5/16π) = √(5/256)·√π, the irradiance of a
/// unit zonal L2 coefficient per unit of (3(â·n)² − 1).
fn zonal_irradiance_scale() -> Radical {
    root_pi(5, 256)
}

/// 3(u·n)² − |u|², which is |u|²·(3(â·n)² − 1) and vanishes with u.
fn zonal_shape(f: &mut FunctionBuilder, un: &Operand, length2: &Operand) -> Operand {
    let square = f.mul(un.clone(), un.clone());
    f.linear(vec![
        (Radical::from_integer(3), square),
        (Radical::from_integer(-1), length2.clone()),
    ])
}

/// Σ_m L_2m·Ŷ_2m(v) for band-2 coefficients `l2` (m = −2..2), with Ŷ_2m
/// the homogeneous quadratics equal to Y_2m on the unit sphere: |v|²·Σ_m
/// L_2m·Y_2m(v̂), which vanishes with v. Each L_2m is used once, as soon as
/// its quadratic is made.
fn band2_at(f: &mut FunctionBuilder, l2: &[Operand], v: &[Operand; 3]) -> Operand {
    let mut radius2 = Polynomial::default();
    for axis in 0..3 {
        let mut e = [0; 3];
        e[axis] = 2;
        radius2.add_term(e, BigInt::from(1));
    }
    // The monomials v_i·v_j, each made once.
    let mut monomials: Vec<([u32; 3], Operand)> = Vec::new();
    let mut terms = Vec::new();
    for (offset, m) in (-2..=2).enumerate() {
        let harmonic = Harmonic::new(2, m);
        let mut homogeneous = Polynomial::default();
        for (e, c) in harmonic.polynomial().terms() {
            let mut term = Polynomial::default();
            term.add_term(*e, c.clone());
            if e.iter().sum::<u32>() == 0 {
                term = term.mul(&radius2);
            }
            for (e, c) in term.terms() {
                homogeneous.add_term(*e, c.clone());
            }
        }
        let quadratic: Vec<(Radical, Operand)> = homogeneous
            .terms()
            .map(|(e, c)| {
                let monomial = match monomials.iter().find(|(m, _)| m == e) {
                    Some((_, value)) => value.clone(),
                    None => {
                        let axes: Vec<usize> = (0..3)
                            .flat_map(|a| std::iter::repeat_n(a, e[a] as usize))
                            .collect();
                        let value = f.mul(v[axes[0]].clone(), v[axes[1]].clone());
                        monomials.push((*e, value.clone()));
                        value
                    }
                };
                let coefficient = harmonic.normalisation().mul(&Radical::from_rational(
                    BigRational::from_integer(c.clone()),
                ));
                (coefficient, monomial)
            })
            .collect();
        let quadratic = f.linear(quadratic);
        terms.push((Radical::one(), f.mul(l2[offset].clone(), quadratic)));
    }
    f.linear(terms)
}

/// √(4π/5): the zonal coefficient of band 2 about â is √(4π/5)·Σ_m L_2m·Y_2m(â).
fn zonal_projection_scale() -> Radical {
    root_pi(4, 5)
}

/// `zh3_project(l) -> array<f32, 5>`: L0, L1 and the zonal coefficient of
/// band 2 about the probe's own L1 axis â = û, z = √(4π/5)·Σ_m L_2m·Y_2m(â)
/// (0 when L1 = 0): the least-squares ZH3 of the probe.
pub fn zh3_project(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::Zh3Project,
        "ZH3 of the probe: L0, L1 and z = √(4π/5)·Σ_m L_2m·Y_2m(â) about its L1 axis â.",
    );
    let l = f.param("l", Role::Probe { bands });
    let linear = linear_part(&mut f, &l);
    let length2 = dot(&mut f, &linear.u, &linear.u);
    let z = zonal_coefficient(&mut f, &l[index(2, -2)..=index(2, 2)], &linear.u, &length2);
    let mut outputs = l[..4].to_vec();
    outputs.push(z);
    f.finish(Ty::Array(ZH3_COEFFICIENTS), outputs)
}

/// z = √(4π/5)·Σ_m L_2m·Ŷ_2m(v)/|v|², v floored.
fn zonal_coefficient(
    f: &mut FunctionBuilder,
    l2: &[Operand],
    v: &[Operand; 3],
    length2: &Operand,
) -> Operand {
    let at = band2_at(f, l2, v);
    let divisor = floored(f, length2.clone());
    let quotient = f.div(at, divisor);
    f.linear(vec![(zonal_projection_scale(), quotient)])
}

/// The luminance-weighted L1 vector of an RGB probe or ZH3: Σ_c w_c·u_c.
fn luminance_axis(f: &mut FunctionBuilder, channels: &[Linear]) -> [Operand; 3] {
    [0, 1, 2].map(|axis| {
        let terms = channels
            .iter()
            .zip(LUMINANCE)
            .map(|(channel, (p, q))| (rational(p, q), channel.u[axis].clone()))
            .collect();
        f.linear(terms)
    })
}

/// `zh3_luminance_project_rgb(l) -> array<vec3<f32>, 5>`: ZH3 of an RGB
/// probe about one axis for all channels, the luminance-weighted L1
/// direction â (Rec. 709 weights): each channel's z_c = √(4π/5)·Σ_m
/// L_2m,c·Y_2m(â).
pub fn zh3_luminance_project(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        crate::ir::FunctionId::from(Name::Zh3LuminanceProject).rgb(),
        "ZH3 of an RGB probe about its luminance L1 axis â (Rec. 709): L0, L1 and z_c = √(4π/5)·Σ_m L_2m,c·Y_2m(â) per channel. Per channel: one vec3 per coefficient.",
    );
    let count = coefficient_count(bands);
    let l = f.param("l", Role::ProbeRgb { bands });
    let channels: Vec<Vec<Operand>> = (0..3).map(|c| channel(&l, c, count)).collect();
    let linear: Vec<Linear> = channels.iter().map(|c| linear_part(&mut f, c)).collect();
    let axis = luminance_axis(&mut f, &linear);
    let length2 = dot(&mut f, &axis, &axis);
    let z: Vec<Operand> = channels
        .iter()
        .map(|c| zonal_coefficient(&mut f, &c[index(2, -2)..=index(2, 2)], &axis, &length2))
        .collect();
    let outputs = (0..ZH3_COEFFICIENTS)
        .flat_map(|i| (0..3).map(move |c| (i, c)))
        .map(|(i, c)| {
            if i < 4 {
                channels[c][i].clone()
            } else {
                z[c].clone()
            }
        })
        .collect();
    f.finish(Ty::RgbArray(ZH3_COEFFICIENTS), outputs)
}

/// `zh3_irradiance(z, n) -> f32`: E(n) of a ZH3 probe z = (L0, L1, z₂)
/// about its own L1 axis: the L1 irradiance plus Â2·z₂·Y20(â·n).
pub fn zh3_irradiance(_bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::Zh3Irradiance,
        "E(n) of a ZH3 probe (L0, L1, z) about its L1 axis â: (√π/2)·L0 + √(π/3)·u·n + (π/4)·z·Y20(â·n).",
    );
    let z = f.param("z", Role::Zh3 { rgb: false });
    let n = f.param("n", Role::Direction);
    let linear = linear_part(&mut f, &z);
    let un = dot(&mut f, &linear.u, &n);
    let length2 = dot(&mut f, &linear.u, &linear.u);
    let shape = zonal_shape(&mut f, &un, &length2);
    let divisor = floored(&mut f, length2);
    let unit_shape = f.div(shape, divisor);
    let zonal = f.mul(z[4].clone(), unit_shape);
    let e = zh3_sum(&mut f, &linear, un, zonal);
    f.finish(Ty::Scalar, vec![e])
}

/// The L1 irradiance plus Â2·Y20's constant times `zonal` = z·(3(â·n)² − 1).
fn zh3_sum(f: &mut FunctionBuilder, linear: &Linear, un: Operand, zonal: Operand) -> Operand {
    let base = linear_irradiance(f, linear, un);
    f.linear(vec![
        (Radical::one(), base),
        (zonal_irradiance_scale(), zonal),
    ])
}

/// `zh3_luminance_irradiance_rgb(z, n) -> vec3`: E(n) of an RGB ZH3 probe
/// about its luminance L1 axis, one axis for all channels.
pub fn zh3_luminance_irradiance(_bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        crate::ir::FunctionId::from(Name::Zh3LuminanceIrradiance).rgb(),
        "E(n) of an RGB ZH3 probe about its luminance L1 axis â (Rec. 709): per channel (√π/2)·L0 + √(π/3)·u·n + (π/4)·z·Y20(â·n). Per channel: one vec3 per coefficient.",
    );
    let z = f.param("z", Role::Zh3 { rgb: true });
    let n = f.param("n", Role::Direction);
    let channels: Vec<Vec<Operand>> = (0..3).map(|c| channel(&z, c, ZH3_COEFFICIENTS)).collect();
    let linear: Vec<Linear> = channels.iter().map(|c| linear_part(&mut f, c)).collect();
    let axis = luminance_axis(&mut f, &linear);
    let an = dot(&mut f, &axis, &n);
    let length2 = dot(&mut f, &axis, &axis);
    let shape = zonal_shape(&mut f, &an, &length2);
    let divisor = floored(&mut f, length2);
    let unit_shape = f.div(shape, divisor);
    let outputs = channels
        .iter()
        .zip(&linear)
        .map(|(c, linear)| {
            let un = dot(&mut f, &linear.u, &n);
            let zonal = f.mul(c[4].clone(), unit_shape.clone());
            zh3_sum(&mut f, linear, un, zonal)
        })
        .collect();
    f.finish(Ty::Vec3, outputs)
}

/// `zh3_hallucinate_irradiance(l, n) -> f32`: ZH3 from L1 alone, about the
/// probe's own axis: z = L0·(0.08·r + 0.6·r²), r = |u|/L0 (the fit of
/// Roughton et al. 2024), then [`zh3_irradiance`]'s sum. With t = |u|,
/// z·(3(â·n)² − 1) = 0.08·(3(u·n)² − t²)/t + 0.6·(3(u·n)² − t²)/L0.
pub fn zh3_hallucinate_irradiance(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::Zh3HallucinateIrradiance,
        "E(n) of L1 with its zonal L2 hallucinated about û: z = L0·(0.08·r + 0.6·r²), r = |u|/L0 (Roughton et al. 2024's fit).",
    );
    let l = f.param("l", Role::Probe { bands });
    let n = f.param("n", Role::Direction);
    let linear = linear_part(&mut f, &l);
    let un = dot(&mut f, &linear.u, &n);
    let length2 = dot(&mut f, &linear.u, &linear.u);
    let inverse = inverse_length(&mut f, &length2);
    let shape = zonal_shape(&mut f, &un, &length2);
    let divisor = floored(&mut f, linear.l0.clone());
    let per_l0 = f.div(shape.clone(), divisor);
    let per_length = f.mul(inverse, shape);
    let [a, b] = HALLUCINATION_FIT.map(|(p, q)| rational(p, q));
    let zonal = f.linear(vec![(a, per_length), (b, per_l0)]);
    let e = zh3_sum(&mut f, &linear, un, zonal);
    f.finish(Ty::Scalar, vec![e])
}

/// `zh3_hallucinate_irradiance_rgb(l, n) -> vec3`: the hallucinated ZH3 of
/// an RGB probe about its luminance axis â: r_c = |u_c·â|/L0_c,
/// z_c = L0_c·(0.08·r_c + 0.6·r_c²).
pub fn zh3_hallucinate_irradiance_rgb(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        crate::ir::FunctionId::from(Name::Zh3HallucinateIrradiance).rgb(),
        "E(n) of RGB L1 with its zonal L2 hallucinated about the luminance axis â: z_c = L0_c·(0.08·r_c + 0.6·r_c²), r_c = |u_c·â|/L0_c. Per channel: one vec3 per coefficient.",
    );
    let count = coefficient_count(bands);
    let l = f.param("l", Role::ProbeRgb { bands });
    let n = f.param("n", Role::Direction);
    let channels: Vec<Vec<Operand>> = (0..3).map(|c| channel(&l, c, count)).collect();
    let linear: Vec<Linear> = channels.iter().map(|c| linear_part(&mut f, c)).collect();
    let axis = luminance_axis(&mut f, &linear);
    let an = dot(&mut f, &axis, &n);
    let length2 = dot(&mut f, &axis, &axis);
    let inverse = inverse_length(&mut f, &length2);
    let shape = zonal_shape(&mut f, &an, &length2);
    let inverse2 = f.mul(inverse.clone(), inverse.clone());
    let unit_shape = f.mul(shape, inverse2);
    let [a, b] = HALLUCINATION_FIT.map(|(p, q)| rational(p, q));
    let outputs = linear
        .iter()
        .map(|linear| {
            let along = dot(&mut f, &linear.u, &axis);
            let magnitude = f.builtin(Builtin::Abs, vec![along]);
            let projected = f.mul(magnitude, inverse.clone());
            let divisor = floored(&mut f, linear.l0.clone());
            let ratio = f.div(projected.clone(), divisor);
            let fit = f.linear(vec![
                (a.clone(), constant(Radical::one())),
                (b.clone(), ratio),
            ]);
            let z = f.mul(projected, fit);
            let un = dot(&mut f, &linear.u, &n);
            let zonal = f.mul(z, unit_shape.clone());
            zh3_sum(&mut f, linear, un, zonal)
        })
        .collect();
    f.finish(Ty::Vec3, outputs)
}
