//! The small linear helpers: L2→L1, lerp, evaluate and the cosine
//! convolution.

use super::channel;
use crate::brackets::clamped_cosine_convolution;
use crate::exact::{coefficient_count, degree_order, index};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};
use crate::methods::eval::stream_eval;

/// `l1_form(l) -> array<f32, 4>`: the probe's L0 and L1 (SHforHLSL's L2toL1).
pub fn l1_form(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::L1Form,
        "L0 and L1 of the SH, its first 4 coefficients.",
    );
    let l = f.param("l", Role::Sh { bands });
    f.finish(Ty::Array(4), l[..4].to_vec())
}

/// `lerp(a, b, t) -> array<f32, N²>`: a + t·(b − a), per coefficient.
pub fn lerp(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(Name::Lerp, "a + t·(b − a), per coefficient.");
    let a = f.param("a", Role::Sh { bands });
    let b = f.param("b", Role::Sh { bands });
    let t = f.param("t", Role::Weight);
    let outputs = a
        .iter()
        .zip(&b)
        .map(|(a, b)| {
            let difference = f.sub(b.clone(), a.clone());
            let step = f.mul(t[0].clone(), difference);
            f.add(a.clone(), step)
        })
        .collect();
    f.finish(Ty::Array(coefficient_count(bands)), outputs)
}

/// `evaluate(l, d) -> f32`: the SH function at the unit direction d,
/// Σ_i l_i·Y_i(d), each Y_i summed in as the recurrence makes it.
pub fn evaluate(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(Name::Evaluate, "The SH function at d: Σ_i l_i·Y_i(d).");
    let l = f.param("l", Role::Sh { bands });
    let d = f.param("d", Role::Direction);
    let [value] = evaluate_channels(&mut f, &[l], &d, bands);
    f.finish(Ty::Scalar, vec![value])
}

/// `evaluate_rgb(l, d) -> vec3`: [`evaluate`] of each channel, the
/// harmonics made once and each summed into the three channels at once.
pub fn evaluate_rgb(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        crate::ir::FunctionId::from(Name::Evaluate).rgb(),
        "The SH function at d: Σ_i l_i·Y_i(d). Per channel: one vec3 per SH coefficient.",
    );
    let l = f.param("l", Role::ShRgb { bands });
    let d = f.param("d", Role::Direction);
    let count = coefficient_count(bands);
    let channels = [0, 1, 2].map(|c| channel(&l, c, count));
    let values = evaluate_channels(&mut f, &channels, &d, bands);
    f.finish(Ty::Vec3, values.to_vec())
}

/// Σ_i l_i·Y_i(d) for each of `channels`, a running sum each.
pub(in crate::methods) fn evaluate_channels<const C: usize>(
    f: &mut FunctionBuilder,
    channels: &[Vec<Operand>; C],
    d: &[Operand],
    bands: u32,
) -> [Operand; C] {
    let mut sums: [Option<Operand>; C] = [(); C].map(|_| None);
    stream_eval(
        f,
        [d[0].clone(), d[1].clone(), d[2].clone()],
        bands,
        |f, l, m, y| {
            for (sum, channel) in sums.iter_mut().zip(channels) {
                let term = f.mul(channel[index(l, m)].clone(), y.clone());
                *sum = Some(match sum.take() {
                    None => term,
                    Some(total) => f.add(total, term),
                });
            }
        },
    );
    sums.map(|sum| sum.expect("a band"))
}

/// `convolve_cos(l) -> array<f32, N²>`: L convolved with the clamped
/// cosine, Â_l·L_lm: the irradiance's SH (SHforHLSL's ConvolveWithCosineLobe).
pub fn convolve_cos(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::ConvolveCos,
        "L convolved with the clamped cosine, Â_l·L_lm: the SH of the irradiance E.",
    );
    let l = f.param("l", Role::Sh { bands });
    let outputs = l
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let (degree, _) = degree_order(i);
            f.linear(vec![(clamped_cosine_convolution(degree), x.clone())])
        })
        .collect();
    f.finish(Ty::Array(coefficient_count(bands)), outputs)
}
