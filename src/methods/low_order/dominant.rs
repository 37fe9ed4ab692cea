//! The dominant light of a probe: its direction (the optimal linear
//! direction of L1), its colour and its Phong specular term.

use super::{
    Linear, channel, constant, dot, inverse_length, linear_part, power, rational, root_pi,
};
use crate::exact::{Radical, coefficient_count};
use crate::ir::{Builtin, Function, FunctionBuilder, Name, Operand, Role, Ty};

/// û of `u`, 0 when u = 0, and 1/|u| (floored).
fn direction_of(f: &mut FunctionBuilder, u: &[Operand; 3]) -> ([Operand; 3], Operand) {
    let length2 = dot(f, u, u);
    let inverse = inverse_length(f, &length2);
    let d = u.clone().map(|c| f.mul(c, inverse.clone()));
    (d, inverse)
}

/// The sum of the RGB channels' L1 vectors (the channels unweighted, as
/// SHforHLSL's `OptimalLinearDirection`).
fn summed_axis(f: &mut FunctionBuilder, channels: &[Linear]) -> [Operand; 3] {
    [0, 1, 2].map(|axis| {
        let terms = channels
            .iter()
            .map(|channel| (Radical::one(), channel.u[axis].clone()))
            .collect();
        f.linear(terms)
    })
}

/// `dominant_direction(l) -> vec3`: the optimal linear direction û of the
/// probe's L1 (Sloan, "Stupid SH tricks"), 0 when L1 = 0.
pub fn dominant_direction(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::DominantDirection,
        "The optimal linear direction û of the probe's L1, 0 when L1 = 0.",
    );
    let l = f.param("l", Role::Probe { bands });
    let linear = linear_part(&mut f, &l);
    let (d, _) = direction_of(&mut f, &linear.u);
    f.finish(Ty::Vec3, d.to_vec())
}

/// `dominant_direction_rgb(l) -> vec3`: the optimal linear direction of the
/// channels' summed L1.
pub fn dominant_direction_rgb(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        crate::ir::FunctionId::from(Name::DominantDirection).rgb(),
        "The optimal linear direction of the RGB probe's summed L1, 0 when it is 0. Per channel: one vec3 per coefficient.",
    );
    let count = coefficient_count(bands);
    let l = f.param("l", Role::ProbeRgb { bands });
    let linear: Vec<Linear> = (0..3)
        .map(|c| linear_part(&mut f, &channel(&l, c, count)))
        .collect();
    let axis = summed_axis(&mut f, &linear);
    let (d, _) = direction_of(&mut f, &axis);
    f.finish(Ty::Vec3, d.to_vec())
}

/// √(4π/3): the colour c of the directional light along d whose L1 best
/// fits the probe's, c = √(4π/3)·u·d (least squares: Σ_m L_1m·Y_1m(d) /
/// Σ_m Y_1m(d)²).
fn light_colour_scale() -> Radical {
    root_pi(4, 3)
}

/// `dominant_colour(l, d) -> f32`: the colour of the directional light
/// along the unit d whose L1 best fits the probe's: √(4π/3)·u·d.
pub fn dominant_colour(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::DominantColour,
        "The colour c = √(4π/3)·u·d of the directional light along d whose L1 best fits the probe's (least squares).",
    );
    let l = f.param("l", Role::Probe { bands });
    let d = f.param("d", Role::Direction);
    let linear = linear_part(&mut f, &l);
    let ud = dot(&mut f, &linear.u, &d);
    let c = f.linear(vec![(light_colour_scale(), ud)]);
    f.finish(Ty::Scalar, vec![c])
}

/// The normalised Phong lobe (s + 1)/(2π)·max(0, r·d)^s·max(0, n·d) of a
/// directional light along d, from d's unnormalised u and 1/|u|, as the
/// factor (s + 1)/(2π)·max(0, n·d) and the power max(0, r·d)^s: a caller
/// multiplies the power last, so that where it is tiny nothing multiplies
/// a flushed subnormal up.
fn phong_of_light(
    f: &mut FunctionBuilder,
    u: &[Operand; 3],
    inverse: &Operand,
    n: &[Operand],
    r: &[Operand],
    s: &Operand,
) -> (Operand, Operand) {
    let ur = dot(f, u, r);
    let rd = f.mul(ur, inverse.clone());
    let un = dot(f, u, n);
    let nd = f.mul(un, inverse.clone());
    let lit = f.builtin(Builtin::Max, vec![nd, constant(Radical::zero())]);
    let lobe = power(f, rd, s.clone());
    let half_over_pi = rational(1, 2).mul(&Radical::pi_power(-2));
    let norm = f.linear(vec![
        (half_over_pi.clone(), s.clone()),
        (half_over_pi, constant(Radical::one())),
    ]);
    (f.mul(norm, lit), lobe)
}

/// `dominant_specular(l, n, r, s) -> f32`: the specular term of the probe's
/// dominant light: c·(s + 1)/(2π)·max(0, r·û)^s·max(0, n·û) with
/// c = √(4π/3)·|u| (the light of [`dominant_colour`] along û).
pub fn dominant_specular(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::DominantSpecular,
        "Specular of the dominant light: c·(s + 1)/(2π)·max(0, r·û)^s·max(0, n·û), c = √(4π/3)·|u|.",
    );
    let l = f.param("l", Role::Probe { bands });
    let n = f.param("n", Role::Direction);
    let r = f.param("r", Role::Direction);
    let s = f.param("s", Role::Exponent);
    let linear = linear_part(&mut f, &l);
    let length2 = dot(&mut f, &linear.u, &linear.u);
    let inverse = inverse_length(&mut f, &length2);
    let length = f.mul(length2, inverse.clone());
    let (factor, power) = phong_of_light(&mut f, &linear.u, &inverse, &n, &r, &s[0]);
    let colour = f.mul(length, factor);
    let scaled = f.linear(vec![(light_colour_scale(), colour)]);
    let e = f.mul(scaled, power);
    f.finish(Ty::Scalar, vec![e])
}

/// `dominant_specular_rgb(l, n, r, s) -> vec3`: the same for an RGB probe,
/// its light along the channels' summed L1 and coloured per channel.
pub fn dominant_specular_rgb(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        crate::ir::FunctionId::from(Name::DominantSpecular).rgb(),
        "Specular of the RGB probe's dominant light along its summed L1 û: c_c·(s + 1)/(2π)·max(0, r·û)^s·max(0, n·û), c_c = √(4π/3)·u_c·û. Per channel: one vec3 per coefficient.",
    );
    let count = coefficient_count(bands);
    let l = f.param("l", Role::ProbeRgb { bands });
    let n = f.param("n", Role::Direction);
    let r = f.param("r", Role::Direction);
    let s = f.param("s", Role::Exponent);
    let linear: Vec<Linear> = (0..3)
        .map(|c| linear_part(&mut f, &channel(&l, c, count)))
        .collect();
    let axis = summed_axis(&mut f, &linear);
    let length2 = dot(&mut f, &axis, &axis);
    let inverse = inverse_length(&mut f, &length2);
    let (factor, power) = phong_of_light(&mut f, &axis, &inverse, &n, &r, &s[0]);
    let scaled = f.mul(factor, inverse);
    let outputs = linear
        .iter()
        .map(|linear| {
            let along = dot(&mut f, &linear.u, &axis);
            let colour = f.mul(along, scaled.clone());
            let colour = f.linear(vec![(light_colour_scale(), colour)]);
            f.mul(colour, power.clone())
        })
        .collect();
    f.finish(Ty::Vec3, outputs)
}
