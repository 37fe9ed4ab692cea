//! Evaluation of all harmonics at a direction, by exact recurrences.

use num_rational::BigRational;
use num_traits::Zero;

use crate::exact::{Harmonic, Radical, coefficient_count};
use crate::ir::{FunctionBuilder, Name, Operand, Role, Ty};

/// `eval(d: vec3) -> array<f32, N²>`: Y_i(d) for a unit direction d.
pub fn eval(bands: u32) -> crate::ir::Function {
    let mut f = FunctionBuilder::new(
        Name::Eval,
        "Y_i(d), i < N² (ACN order), for a unit direction d.",
    );
    let d = f.param("d", Role::Direction);
    let y = emit_eval(&mut f, [d[0].clone(), d[1].clone(), d[2].clone()], bands);
    f.finish(Ty::Array(coefficient_count(bands)), y)
}

/// Emits Y_i(d) for i < bands² into `f` and returns the values.
///
/// Y_lm = P̃_l|m|(z)·A_m(x, y): A_m is Re or Im of (x+iy)^|m| by the complex
/// recurrence, and P̃ (normalisation included) follows a three-term
/// recurrence in l whose coefficients are solved exactly from the
/// polynomials of [`Harmonic`].
pub fn emit_eval(f: &mut FunctionBuilder, d: [Operand; 3], bands: u32) -> Vec<Operand> {
    let [x, y, z] = d;
    let (cos_m, sin_m) = emit_complex_powers(f, x, y, bands);
    let mut out = vec![Operand::Const(Radical::zero()); coefficient_count(bands)];
    for m in 0..bands {
        let mut legendre: Vec<Operand> = Vec::new();
        for l in m..bands {
            let h = Harmonic::new(l, m as i32);
            let value = if l == m {
                Operand::Const(scaled_legendre_constant(&h))
            } else {
                let (a, b) = recurrence(l, m);
                let zp = f.mul(z.clone(), legendre[(l - m - 1) as usize].clone());
                let mut terms = vec![(a, zp)];
                if let Some(b) = b {
                    terms.push((b, legendre[(l - m - 2) as usize].clone()));
                }
                f.linear(terms)
            };
            legendre.push(value.clone());
            let m = m as i32;
            if m == 0 {
                out[crate::exact::index(l, 0)] = value;
            } else {
                out[crate::exact::index(l, m)] = f.mul(value.clone(), cos_m[m as usize].clone());
                out[crate::exact::index(l, -m)] = f.mul(value, sin_m[m as usize].clone());
            }
        }
    }
    out
}

/// Re and Im of (x + iy)^m for m < count, by repeated complex
/// multiplication (stable: the error grows only linearly in m). With
/// (x, y) = (cos α, sin α) these are cos(mα) and sin(mα).
pub(super) fn emit_complex_powers(
    f: &mut FunctionBuilder,
    x: Operand,
    y: Operand,
    count: u32,
) -> (Vec<Operand>, Vec<Operand>) {
    let mut re = vec![Operand::Const(Radical::one())];
    let mut im = vec![Operand::Const(Radical::zero())];
    for m in 1..count as usize {
        let (c, s) = (re[m - 1].clone(), im[m - 1].clone());
        let xc = f.mul(x.clone(), c.clone());
        let ys = f.mul(y.clone(), s.clone());
        let xs = f.mul(x.clone(), s);
        let yc = f.mul(y.clone(), c);
        re.push(f.sub(xc, ys));
        im.push(f.add(xs, yc));
    }
    (re, im)
}

/// P̃_mm = √(q/π)·Q_mm, a constant since Q_mm has degree 0.
fn scaled_legendre_constant(h: &Harmonic) -> Radical {
    assert_eq!(h.legendre.len(), 1, "Q_mm is constant");
    h.normalisation()
        .mul(&Radical::from_rational(BigRational::from_integer(
            h.legendre[0].clone(),
        )))
}

/// Coefficients (a, b) with P̃_lm = a·z·P̃_{l−1,m} + b·P̃_{l−2,m}, solved from
/// the exact polynomials and checked on every coefficient.
fn recurrence(l: u32, m: u32) -> (Radical, Option<Radical>) {
    let m_signed = m as i32;
    let current = Harmonic::new(l, m_signed);
    let previous = Harmonic::new(l - 1, m_signed);
    let before = (l >= m + 2).then(|| Harmonic::new(l - 2, m_signed));
    let q = |h: &Harmonic| {
        h.legendre
            .iter()
            .map(|c| BigRational::from_integer(c.clone()))
            .collect::<Vec<_>>()
    };
    let (qc, qp) = (q(&current), q(&previous));
    // Q_l = α·z·Q_{l−1} + β·Q_{l−2} with rational α, β.
    let alpha = qc.last().unwrap() / qp.last().unwrap();
    let mut residual = qc.clone();
    for (n, c) in qp.iter().enumerate() {
        residual[n + 1] -= &alpha * c;
    }
    let beta = before.as_ref().map(|b| {
        let qb = q(b);
        let lowest = qb.iter().position(|c| !c.is_zero()).expect("Q is not zero");
        let beta = &residual[lowest] / &qb[lowest];
        for (n, c) in qb.iter().enumerate() {
            residual[n] -= &beta * c;
        }
        beta
    });
    assert!(
        residual.iter().all(BigRational::is_zero),
        "no three-term recurrence for ({l},{m})"
    );
    // P̃ = √(q/π)·Q, so a = α·√(q_l/q_{l−1}) and b = β·√(q_l/q_{l−2}).
    let ratio = |h: &Harmonic| Radical::sqrt(&current.q / &h.q);
    let a = Radical::from_rational(alpha).mul(&ratio(&previous));
    let b = beta.map(|beta| Radical::from_rational(beta).mul(&ratio(before.as_ref().unwrap())));
    (a, b)
}
