//! The diffuse term alone: the irradiance E(n) = Σ_lm Â_l·L_lm·Y_lm(n) at any
//! band count (Ramamoorthi & Hanrahan 2001 at 3 bands), and row 0 of K in the
//! normal frame.

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::brackets::{self, clamped_cosine_convolution, clamped_cosine_zonal};
use crate::exact::{Harmonic, Radical, coefficient_count, degree_order, index};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

/// Â_l times the exact coefficient of x^a·y^b·z^c in Y_lm.
fn convolved_coefficient(l: u32, m: i32, exponents: [u32; 3]) -> Radical {
    let harmonic = Harmonic::new(l, m);
    let polynomial = harmonic.polynomial();
    let (_, integer) = polynomial
        .terms()
        .find(|(e, _)| **e == exponents)
        .expect("the monomial is a term of the harmonic");
    clamped_cosine_convolution(l)
        .mul(&harmonic.normalisation())
        .mul(&Radical::from_rational(BigRational::from_integer(
            integer.clone(),
        )))
}

/// R&H's c1…c5 exactly, derived from Â_l and the normalisations of Y_lm:
/// c1 = √(15π)/16, c2 = √(3π)/6, c3 = 3√(5π)/16, c4 = √π/2, c5 = √(5π)/16
/// (published as 0.429043, 0.511664, 0.743125, 0.886227, 0.247708).
pub fn irradiance_constants() -> [Radical; 5] {
    let half = Radical::from_rational(BigRational::new(BigInt::from(1), BigInt::from(2)));
    [
        convolved_coefficient(2, 2, [2, 0, 0]),
        convolved_coefficient(1, 0, [0, 0, 1]).mul(&half),
        convolved_coefficient(2, 0, [0, 0, 2]),
        convolved_coefficient(0, 0, [0, 0, 0]),
        convolved_coefficient(2, 0, [0, 0, 0]).neg(),
    ]
}

/// `irradiance(l: array<f32, K>, n: vec3) -> f32`: E(n) = ∫ L·max(0, n·ω) dω
/// = Σ_lm Â_l·L_lm·Y_lm(n) for L at N bands in the world frame.
///
/// This is row 0 of K rotated to n: by the addition theorem the zonal
/// coefficient l of L in the normal frame is √(4π/(2l+1))·Σ_m L_lm·Y_lm(n).
/// At 3 bands it is Ramamoorthi and Hanrahan's irradiance, whose c1…c5 are
/// [`irradiance_constants`].
pub fn irradiance(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::Irradiance,
        "Irradiance E(n) = ∫ L·max(0, n·ω) dω = Σ_lm Â_l·L_lm·Y_lm(n) (row 0 of Eq. 11 rotated to n).",
    );
    let count = coefficient_count(bands);
    let l = f.param("l", Role::Sh { bands });
    let n = f.param("n", Role::Direction);
    let y = f.call(Name::Eval, vec![n], Ty::Array(count));
    let convolution: Vec<Radical> = (0..bands).map(clamped_cosine_convolution).collect();
    let mut terms = Vec::new();
    for i in 0..count {
        let factor = &convolution[degree_order(i).0 as usize];
        if !factor.is_zero() {
            terms.push((factor.clone(), f.mul(l[i].clone(), y[i].clone())));
        }
    }
    let e = f.linear(terms);
    f.finish(Ty::Scalar, vec![e])
}

/// `diffuse_local(l: array<f32, K>) -> f32`: D = √(4π)·Σ_i K_i0 L_i for L in
/// the normal frame, row 0 of K with the factor of Eq. 9 folded in.
pub fn diffuse_local(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::DiffuseLocal,
        "D = ∫ L·cos⁺ dω = √(4π)·Σ_i K_i0 L_i in the normal frame (row 0 of Eq. 11, Eq. 9).",
    );
    let l = f.param("l", Role::Sh { bands });
    // √(4π)·K_i0 = √(4π)·Y_00·∫ Y_i z dω⁺: z_l for i = (l, 0), zero for m ≠ 0.
    let terms = (0..bands)
        .map(|degree| (clamped_cosine_zonal(degree), l[index(degree, 0)].clone()))
        .filter(|(z, _)| !z.is_zero())
        .collect();
    let d = f.linear(terms);
    f.finish(Ty::Scalar, vec![d])
}

/// `prescale_irradiance(l: array<f32, K>) -> array<f32, K>`: b = P·L, the
/// coefficients of E(n)/π over the monomials of [`brackets::monomials`],
/// once per probe (Filament's pre-scaled convention at any band count).
pub fn prescale_irradiance(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::PrescaleIrradiance,
        format!(
            "Once per probe: b with E(n)/π = Σ_k b_k·x^a·y^b·z^c (b ≤ 1, degree < N, on the unit sphere), for {}.",
            Name::IrradiancePrescaled
        ),
    );
    let l = f.param("l", Role::Sh { bands });
    let b = brackets::prescale_rows(bands)
        .into_iter()
        .map(|row| {
            let terms = row.into_iter().map(|(i, p)| (p, l[i].clone())).collect();
            f.linear(terms)
        })
        .collect();
    f.finish(Ty::Array(coefficient_count(bands)), b)
}

/// `irradiance_prescaled(b: array<f32, K>, n: vec3) -> f32`: E(n)/π =
/// Σ_k b_k·m_k(n) from [`prescale_irradiance`]'s b, for a unit normal n, in
/// Horner's form: each monomial hangs below the one with a variable less, and
/// S_k = b_k + Σ_children n_v·S_child, so every monomial costs one fused
/// multiply-add and none is formed on its own.
pub fn irradiance_prescaled(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::IrradiancePrescaled,
        format!(
            "E(n)/π = Σ_k b_k·x^a·y^b·z^c from b = {}(L), n a unit normal.",
            Name::PrescaleIrradiance
        ),
    );
    let b = f.param("b", Role::Sh { bands });
    let n = f.param("n", Role::Direction);
    let monomials = brackets::monomials(bands);
    let mut children: Vec<Vec<(usize, usize)>> = vec![Vec::new(); monomials.len()];
    for (k, &[a, b, c]) in monomials.iter().enumerate().skip(1) {
        // x first, then z, then y: the order `monomials` lists them in.
        let (lower, variable) = if a > 0 {
            ([a - 1, b, c], 0)
        } else if c > 0 {
            ([a, b, c - 1], 2)
        } else {
            ([a, b - 1, c], 1)
        };
        let parent = monomials
            .iter()
            .position(|m| *m == lower)
            .expect("the monomial with a variable less is a basis monomial");
        children[parent].push((k, variable));
    }
    let e = horner(&mut f, &b, &n, &children, 0);
    f.finish(Ty::Scalar, vec![e])
}

/// S_k of [`irradiance_prescaled`]: b_k plus each child's S times its variable.
fn horner(
    f: &mut FunctionBuilder,
    b: &[Operand],
    n: &[Operand],
    children: &[Vec<(usize, usize)>],
    k: usize,
) -> Operand {
    let mut terms = vec![(Radical::one(), b[k].clone())];
    for &(child, variable) in &children[k] {
        let below = horner(f, b, n, children, child);
        terms.push((Radical::one(), f.mul(n[variable].clone(), below)));
    }
    f.linear(terms)
}
