//! Ramamoorthi & Hanrahan's irradiance (2001): E(n) = Σ_{l≤2} Â_l·L_lm·Y_lm(n)
//! as their quadratic form in n, with exact constants.

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::brackets::clamped_cosine_convolution;
use crate::exact::{Harmonic, Radical, index};
use crate::ir::{Function, FunctionBuilder, Ty};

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

/// `irradiance_rh(l: array<f32, 9>, n: vec3) -> f32`: E(n) = ∫ L·max(0, n·ω) dω
/// for L at 3 bands (world frame) and a unit normal n, as
/// E = c1·L22·(x²−y²) + c3·L20·z² + c4·L00 − c5·L20
///   + 2c1·(L2−2·xy − L21·xz − L2−1·yz) + 2c2·(−L11·x − L1−1·y + L10·z).
///
/// The minus signs on L21, L2−1, L11 and L1−1 are the Condon–Shortley phase
/// of our harmonics; R&H's basis has none, so theirs read plus.
pub fn irradiance_rh() -> Function {
    let [c1, c2, c3, c4, c5] = irradiance_constants();
    let two = Radical::from_integer(2);
    let (two_c1, two_c2) = (c1.mul(&two), c2.mul(&two));
    let mut f = FunctionBuilder::new(
        "irradiance_rh",
        "Irradiance E(n) = ∫ L·max(0, n·ω) dω at 3 bands (Ramamoorthi & Hanrahan 2001, exact constants).",
    );
    let l = f.param("l", Ty::Array(9));
    let n = f.param("n", Ty::Vec3);
    let coefficient = |lm: (u32, i32)| l[index(lm.0, lm.1)].clone();
    let [x, y, z] = [n[0].clone(), n[1].clone(), n[2].clone()];
    let xx = f.mul(x.clone(), x.clone());
    let yy = f.mul(y.clone(), y.clone());
    let zz = f.mul(z.clone(), z.clone());
    let xy = f.mul(x.clone(), y.clone());
    let xz = f.mul(x.clone(), z.clone());
    let yz = f.mul(y.clone(), z.clone());
    let xx_minus_yy = f.sub(xx, yy);
    let mut product = |lm: (u32, i32), monomial| f.mul(coefficient(lm), monomial);
    let terms = vec![
        (c1, product((2, 2), xx_minus_yy)),
        (c3, product((2, 0), zz)),
        (c4, coefficient((0, 0))),
        (c5.neg(), coefficient((2, 0))),
        (two_c1.clone(), product((2, -2), xy)),
        (two_c1.neg(), product((2, 1), xz)),
        (two_c1.neg(), product((2, -1), yz)),
        (two_c2.neg(), product((1, 1), x)),
        (two_c2.neg(), product((1, -1), y)),
        (two_c2, product((1, 0), z)),
    ];
    let e = f.linear(terms);
    f.finish(Ty::Scalar, vec![e])
}
