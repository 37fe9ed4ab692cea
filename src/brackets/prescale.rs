//! The pre-scaled irradiance convention: Σ_lm Â_l/π·L_lm·Y_lm(n) =
//! Σ_k b_k·m_k(n) over the monomials m_k = x^a·y^b·z^c of degree below N
//! with b ≤ 1 (on the unit sphere y² = 1 − x² − z², so these (N)² span the
//! same functions as the harmonics), and b = P·L for a constant exact
//! matrix P: what Filament folds into its probe on the CPU, at any band
//! count.

use crate::exact::{Polynomial, Radical, basis};

use super::clamped_cosine_convolution;

/// The exponents (a, b, c) of x^a·y^b·z^c, degree below `bands`, b ≤ 1, in
/// order of degree, then of b, then of descending a.
pub fn monomials(bands: u32) -> Vec<[u32; 3]> {
    let mut out = Vec::new();
    for degree in 0..bands {
        for b in 0..=degree.min(1) {
            for a in (0..=degree - b).rev() {
                out.push([a, b, degree - b - a]);
            }
        }
    }
    out
}

/// `polynomial` with every y² replaced by 1 − x² − z²: the same function on
/// the unit sphere, with y's exponent at most 1.
fn reduced(polynomial: &Polynomial) -> Polynomial {
    let mut out = Polynomial::default();
    let mut pending: Vec<([u32; 3], num_bigint::BigInt)> =
        polynomial.terms().map(|(e, c)| (*e, c.clone())).collect();
    while let Some(([a, b, c], k)) = pending.pop() {
        if b < 2 {
            out.add_term([a, b, c], k);
        } else {
            pending.push(([a, b - 2, c], k.clone()));
            pending.push(([a + 2, b - 2, c], -k.clone()));
            pending.push(([a, b - 2, c + 2], -k));
        }
    }
    out
}

/// The rows of P: row k (the monomial `monomials(bands)[k]`) lists
/// (i, P_ki) with b_k = Σ_i P_ki·L_i, each P_ki exact: Â_l/π times the
/// normalisation of Y_i times an integer.
pub fn prescale_rows(bands: u32) -> Vec<Vec<(usize, Radical)>> {
    let monomials = monomials(bands);
    let mut rows = vec![Vec::new(); monomials.len()];
    for (i, harmonic) in basis(bands).iter().enumerate() {
        let factor = clamped_cosine_convolution(harmonic.l)
            .mul(&harmonic.normalisation())
            .mul(&Radical::pi_power(-2));
        if factor.is_zero() {
            continue;
        }
        for (exponents, integer) in reduced(&harmonic.polynomial()).terms() {
            let k = monomials
                .iter()
                .position(|m| m == exponents)
                .expect("a reduced term is a basis monomial");
            let integer =
                Radical::from_rational(num_rational::BigRational::from_integer(integer.clone()));
            rows[k].push((i, factor.mul(&integer)));
        }
    }
    rows
}

/// The pre-scaled coefficients of an RGB probe `l` (N² entries of
/// [r, g, b]) on the CPU, in f64: what `prescale_irradiance_rgb` computes
/// on the GPU, once per probe, before [`packed`] lays them out.
pub fn prescale_probe(bands: u32, l: &[[f64; 3]]) -> Vec<[f64; 3]> {
    prescale_rows(bands)
        .iter()
        .map(|row| {
            let mut b = [0.0; 3];
            for (i, p) in row {
                for c in 0..3 {
                    b[c] += p.to_f64() * l[*i][c];
                }
            }
            b
        })
        .collect()
}

/// `b` as `prescale_irradiance_rgb` returns it and `irradiance_prescaled_rgb`
/// takes it: channel c of coefficient k is float 3k + c, four floats to a
/// vec4, the last one padded with zeros.
pub fn packed(b: &[[f64; 3]]) -> Vec<[f64; 4]> {
    let floats: Vec<f64> = b.iter().flatten().copied().collect();
    floats
        .chunks(4)
        .map(|lanes| std::array::from_fn(|i| lanes.get(i).copied().unwrap_or(0.0)))
        .collect()
}
