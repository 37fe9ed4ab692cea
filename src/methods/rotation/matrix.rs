//! `rotate_matrix(l, m)`: SH coefficients turned by a 3×3 rotation matrix,
//! the form in which engines and splat tools hold a rotation.
//!
//! M turns the function: the result holds the coefficients of f∘Mᵀ, so
//! that a lobe about d comes out about M·d. Bands 1 and 2 are polynomials
//! in M's entries, with no angle at all: band 1 is M times the L1 vector,
//! and at 3 bands band 2 is the symmetric traceless matrix Q of its
//! quadratic form turned as M·Q·Mᵀ (38 multiplies, 47 with band 1).
//! From 4 bands on, bands 2 and up follow zxzxz, for which
//! M = Rz(α)·Ry(β)·Rz(γ) = Z(α)·X(−90°)·Z(β)·X(+90°)·Z(γ):
//! - α and β are the azimuth and polar angle of M's third column, by
//!   `normal_frame_angles` (its pole branch takes α = 0);
//! - γ comes from M's second row turned back by α: row 1 of Rz(−α)·M is
//!   (sin γ, cos γ, 0). That needs no division by sin β, so it holds at
//!   the poles, where the textbook γ from M's third row is 0/0: whatever α
//!   the third column gives there, γ makes Rz(α)·Rz(γ) the matrix's own
//!   turn about z.

use num_rational::BigRational;
use num_traits::Signed;

use crate::exact::{Harmonic, Radical, coefficient_count, index};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

use super::super::eval::emit_complex_powers;
use super::{x90_band_product, z_rotation_band};

/// The powers (cos mθ, sin mθ) of an angle, m from 0.
type Powers = (Vec<Operand>, Vec<Operand>);

/// A matrix given row by row as a `mat3x3` parameter holds it: column-major.
pub fn column_major(rows: &[[f64; 3]; 3]) -> [f64; 9] {
    std::array::from_fn(|k| rows[k % 3][k / 3])
}

/// Rz(α)·Ry(β)·Rz(γ), row-major: the decomposition whose angles zxzxz takes.
pub fn zyz(alpha: f64, beta: f64, gamma: f64) -> [[f64; 3]; 3] {
    let (ca, sa, cb, sb, cg, sg) = (
        alpha.cos(),
        alpha.sin(),
        beta.cos(),
        beta.sin(),
        gamma.cos(),
        gamma.sin(),
    );
    [
        [ca * cb * cg - sa * sg, -ca * cb * sg - sa * cg, ca * sb],
        [sa * cb * cg + ca * sg, -sa * cb * sg + ca * cg, sa * sb],
        [-sb * cg, sb * sg, cb],
    ]
}

/// M's entry at row `r`, column `c`: a `mat3x3` parameter is column-major.
fn entry(m: &[Operand], r: usize, c: usize) -> Operand {
    m[3 * c + r].clone()
}

/// `rotate_matrix(l, m: mat3x3) -> array<f32, N²>`.
pub fn rotate_matrix(bands: u32) -> Function {
    build(bands, Extraction::FromSecondRow)
}

/// The textbook path that `rotate_matrix` is measured against: every band
/// but 0 by zxzxz, with α and β from M's third column and γ from its third
/// row, each normalised by `normal_frame_angles`. It divides by sin β, so
/// near a pole its γ depends on entries as small as M's rounding error.
pub fn rotate_matrix_euler(bands: u32) -> Function {
    build(bands, Extraction::FromThirdRow)
}

/// Where γ comes from.
#[derive(Clone, Copy, PartialEq)]
enum Extraction {
    /// Row 1 of Rz(−α)·M: 4 multiplies, no division.
    FromSecondRow,
    /// M's third row, (−sin β cos γ, sin β sin γ, cos β), normalised.
    FromThirdRow,
}

fn build(bands: u32, extraction: Extraction) -> Function {
    let n = coefficient_count(bands);
    let (name, doc) = match extraction {
        Extraction::FromSecondRow => (
            Name::RotateMatrix,
            "SH coefficients turned by the rotation matrix m: those of f∘mᵀ, so that a lobe about d comes out about m·d.",
        ),
        Extraction::FromThirdRow => (
            Name::RotateMatrixEuler,
            "rotate_matrix by Euler angles extracted in the textbook way (the comparison, not emitted).",
        ),
    };
    let mut f = FunctionBuilder::new(name, doc);
    let mut v = f.param("l", Role::Sh { bands });
    let m = f.param("m", Role::Rotation);
    let mut turn = Turn::new(bands, extraction);
    for band in 1..bands {
        turn.band(&mut f, &mut v, &m, band);
    }
    f.finish(Ty::Array(n), v)
}

/// `rotation_blocks(m) -> array<f32, B>`: the band blocks of `rotate_matrix`
/// for m, row-major band by band from band 1, as `rotate_splat` takes them.
/// Column j of band l's block is the band turned from the unit vector e_j,
/// so the passes fold every product by 0 and 1 away: what building the
/// dense block-diagonal matrix costs, once per matrix.
pub fn rotation_blocks(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::RotationBlocks,
        "The band blocks of rotate_matrix for the rotation matrix m, row-major band by band from band 1: what rotate_splat takes, built once per matrix.",
    );
    let m = f.param("m", Role::Rotation);
    let n = coefficient_count(bands);
    let mut turn = Turn::new(bands, Extraction::FromSecondRow);
    let mut blocks = Vec::new();
    for band in 1..bands {
        let start = index(band, -(band as i32));
        let width = 2 * band as usize + 1;
        let columns: Vec<Vec<Operand>> = (start..start + width)
            .map(|j| {
                let mut v: Vec<Operand> = (0..n)
                    .map(|i| Operand::Const(Radical::from_integer(i64::from(i == j))))
                    .collect();
                turn.band(&mut f, &mut v, &m, band);
                v[start..start + width].to_vec()
            })
            .collect();
        blocks.extend((0..width).flat_map(|i| columns.iter().map(move |column| column[i].clone())));
    }
    f.finish(Role::BandBlocks { bands }.ty(), blocks)
}

/// How each band past 0 turns, the zxzxz angles built at their first use.
struct Turn {
    bands: u32,
    extraction: Extraction,
    /// The first band that zxzxz turns.
    zyz_from: u32,
    angles: Option<[Powers; 3]>,
}

impl Turn {
    fn new(bands: u32, extraction: Extraction) -> Turn {
        // Band 2 by M·Q·Mᵀ costs more than zxzxz once the angles are there.
        let zyz_from = match (extraction, bands) {
            (Extraction::FromThirdRow, _) => 1,
            (Extraction::FromSecondRow, 3) => 3,
            (Extraction::FromSecondRow, _) => 2,
        };
        Turn {
            bands,
            extraction,
            zyz_from,
            angles: None,
        }
    }

    /// Band `band` of `v` (every coefficient) turned by M in place.
    fn band(&mut self, f: &mut FunctionBuilder, v: &mut [Operand], m: &[Operand], band: u32) {
        if band < self.zyz_from {
            match band {
                1 => band_one(f, v, m),
                _ => band_two(f, v, m),
            }
            return;
        }
        let (bands, extraction) = (self.bands, self.extraction);
        let [alpha, beta, gamma] = self
            .angles
            .get_or_insert_with(|| zyz_angles(f, m, bands, extraction));
        let start = index(band, -(band as i32));
        let slice = &mut v[start..start + 2 * band as usize + 1];
        zyz_band(f, slice, band, [alpha, beta, gamma]);
    }
}

/// The sign of `monomial`'s coefficient in band `l`, order `m`'s polynomial:
/// the Condon–Shortley phase, read from the exact harmonic.
fn sign(l: u32, m: i32, monomial: [u32; 3]) -> Radical {
    let polynomial = Harmonic::new(l, m).polynomial();
    let (_, c) = polynomial
        .terms()
        .find(|(e, _)| **e == monomial)
        .unwrap_or_else(|| panic!("Y_{l},{m} has no term {monomial:?}"));
    Radical::from_integer(if c.is_negative() { -1 } else { 1 })
}

/// p/q exactly.
fn ratio(p: i64, q: i64) -> BigRational {
    BigRational::new(p.into(), q.into())
}

/// Σ s_k·a_k·b_k: a dot product whose exact signs fold into its adds.
fn signed_dot(f: &mut FunctionBuilder, terms: &[(Radical, Operand, Operand)]) -> Operand {
    let products: Vec<(Radical, Operand)> = terms
        .iter()
        .map(|(s, a, b)| (s.clone(), f.mul(a.clone(), b.clone())))
        .collect();
    f.linear(products)
}

/// Band 1 in place: Y_1m = ±√(3/4π)·(y, z, x), so the vector
/// w = (±c_11, ±c_1−1, ±c_10) turns as M·w (9 multiplies).
fn band_one(f: &mut FunctionBuilder, v: &mut [Operand], m: &[Operand]) {
    // (axis, order) of each component of w.
    let axes = [(0, 1), (1, -1), (2, 0)];
    let signs: Vec<Radical> = axes
        .iter()
        .map(|&(axis, order)| {
            let mut monomial = [0; 3];
            monomial[axis] = 1;
            sign(1, order, monomial)
        })
        .collect();
    let w: Vec<Operand> = axes
        .iter()
        .map(|&(_, order)| v[index(1, order)].clone())
        .collect();
    for (r, &(_, order)) in axes.iter().enumerate() {
        let terms: Vec<(Radical, Operand, Operand)> = (0..3)
            .map(|c| (signs[r].mul(&signs[c]), entry(m, r, c), w[c].clone()))
            .collect();
        v[index(1, order)] = signed_dot(f, &terms);
    }
}

/// Band 2 in place, as M·Q·Mᵀ for the quadratic form dᵀ·Q·d of the band.
/// Q is scaled so that its off-diagonal entries are the coefficients of
/// xy, yz and xz themselves: Q = [[c2 − u, c−2, c1], [c−2, −c2 − u, c−1],
/// [c1, c−1, 2u]] with u = c0/√3 (signs from the harmonics). With m_j row
/// j of M, Q′_ij = m_i·(Q·m_j), and only Q·m_1 and Q·m_2 are needed: the
/// off-diagonal entries of Q′ give c′−2, c′−1 and c′1, (√3/2)·Q′22 gives
/// c′0, and since a rotation keeps Q′ traceless, Q′00 − Q′11 = −2·Q′11 −
/// Q′22 gives c′2 (38 multiplies).
fn band_two(f: &mut FunctionBuilder, v: &mut [Operand], m: &[Operand]) {
    let c = |order: i32| v[index(2, order)].clone();
    let s_xy = sign(2, -2, [1, 1, 0]);
    let s_yz = sign(2, -1, [0, 1, 1]);
    let s_xz = sign(2, 1, [1, 0, 1]);
    let s_xx = sign(2, 2, [2, 0, 0]);
    let s_zz = sign(2, 0, [0, 0, 2]);
    assert_eq!(s_yz, s_xz, "yz and xz share a sign: Q·m_2 carries it");
    let one = Radical::one();
    let u = f.linear(vec![(s_zz.mul(&Radical::sqrt(ratio(1, 3))), c(0))]);
    let q00 = f.linear(vec![(s_xx.clone(), c(2)), (one.neg(), u.clone())]);
    let q11 = f.linear(vec![(s_xx.neg(), c(2)), (one.neg(), u.clone())]);
    let q22 = f.add(u.clone(), u);
    let q01 = f.linear(vec![(s_xy.clone(), c(-2))]);
    let q12 = f.linear(vec![(s_yz.clone(), c(-1))]);
    let q02 = f.linear(vec![(s_xz.clone(), c(1))]);
    let q = [
        [q00, q01.clone(), q02.clone()],
        [q01, q11, q12.clone()],
        [q02, q12, q22],
    ];
    // (Q·m_j)·sign: each output's sign then rides on the product it reads.
    let times_row = |f: &mut FunctionBuilder, j: usize, sign: &Radical| -> Vec<Operand> {
        (0..3)
            .map(|i| {
                let terms: Vec<_> = (0..3)
                    .map(|k| (sign.clone(), q[i][k].clone(), entry(m, j, k)))
                    .collect();
                signed_dot(f, &terms)
            })
            .collect()
    };
    let b1 = times_row(f, 1, &s_xy);
    let b2 = times_row(f, 2, &s_yz);
    let row_dot = |f: &mut FunctionBuilder, i: usize, b: &[Operand]| {
        let terms: Vec<_> = (0..3)
            .map(|k| (one.clone(), entry(m, i, k), b[k].clone()))
            .collect();
        signed_dot(f, &terms)
    };
    v[index(2, -2)] = row_dot(f, 0, &b1);
    v[index(2, -1)] = row_dot(f, 1, &b2);
    v[index(2, 1)] = row_dot(f, 0, &b2);
    // q11 = s_xy·Q′11 and q22 = s_yz·Q′22.
    let q11 = row_dot(f, 1, &b1);
    let q22 = row_dot(f, 2, &b2);
    let half = Radical::from_rational(ratio(1, 2));
    v[index(2, 0)] = f.linear(vec![(
        s_zz.mul(&s_yz).mul(&Radical::sqrt(ratio(3, 4))),
        q22.clone(),
    )]);
    v[index(2, 2)] = f.linear(vec![
        (s_xx.mul(&s_xy).neg(), q11),
        (s_xx.mul(&s_yz).mul(&half).neg(), q22),
    ]);
}

/// The powers of α, β and γ of M = Rz(α)·Ry(β)·Rz(γ), up to `bands` − 1.
fn zyz_angles(
    f: &mut FunctionBuilder,
    m: &[Operand],
    bands: u32,
    extraction: Extraction,
) -> [Powers; 3] {
    let column = [0, 1, 2].map(|r| entry(m, r, 2));
    // (cos α, −sin α, cos β, −sin β): column 2 is (cos α sin β, sin α sin β, cos β).
    let a = f.call(Name::NormalFrameAngles, vec![column.to_vec()], Ty::Vec4);
    let minus = Radical::one().neg();
    let cos_alpha = a[0].clone();
    let sin_alpha = f.linear(vec![(minus.clone(), a[1].clone())]);
    let cos_beta = a[2].clone();
    let sin_beta = f.linear(vec![(minus.clone(), a[3].clone())]);
    let (cos_gamma, sin_gamma) = match extraction {
        Extraction::FromSecondRow => {
            // Row 1 of Rz(−α)·M = cos α·row 1 − sin α·row 0 = (sin γ, cos γ, 0).
            let one = Radical::one();
            let turned = |f: &mut FunctionBuilder, c: usize| {
                let terms = [
                    (one.clone(), cos_alpha.clone(), entry(m, 1, c)),
                    (minus.clone(), sin_alpha.clone(), entry(m, 0, c)),
                ];
                signed_dot(f, &terms)
            };
            (turned(f, 1), turned(f, 0))
        }
        Extraction::FromThirdRow => {
            // Row 2 is (−sin β cos γ, sin β sin γ, cos β): the azimuth of
            // (−M20, M21) is γ, so normal_frame_angles gives (cos γ, −sin γ).
            let minus_m20 = f.linear(vec![(minus.clone(), entry(m, 2, 0))]);
            let row = vec![minus_m20, entry(m, 2, 1), entry(m, 2, 2)];
            let g = f.call(Name::NormalFrameAngles, vec![row], Ty::Vec4);
            (g[0].clone(), f.linear(vec![(minus, g[1].clone())]))
        }
    };
    [
        emit_complex_powers(f, cos_alpha, sin_alpha, bands),
        emit_complex_powers(f, cos_beta, sin_beta, bands),
        emit_complex_powers(f, cos_gamma, sin_gamma, bands),
    ]
}

/// One band turned by Z(α)·X(−90°)·Z(β)·X(+90°)·Z(γ), in place.
fn zyz_band(
    f: &mut FunctionBuilder,
    band: &mut [Operand],
    l: u32,
    [alpha, beta, gamma]: [&Powers; 3],
) {
    z_rotation_band(f, band, l, gamma, false);
    let turned = x90_band_product(f, band, l, false, None);
    band.clone_from_slice(&turned);
    z_rotation_band(f, band, l, beta, false);
    let turned = x90_band_product(f, band, l, true, None);
    band.clone_from_slice(&turned);
    z_rotation_band(f, band, l, alpha, false);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bands::Bands;
    use crate::environment::Basis;
    use crate::generate::{ModuleOptions, Pipeline};
    use crate::ir::{Interpreter, Module, OpCount};
    use crate::methods::registry::module_of;

    /// Σ c_i·Y_i(d) by the CPU basis, an independent evaluation.
    fn value(basis: &Basis, c: &[f64], d: [f64; 3]) -> f64 {
        let mut y = vec![0.0; c.len()];
        basis.eval(d, &mut y);
        c.iter().zip(&y).map(|(a, b)| a * b).sum()
    }

    fn turned(name: Name, bands: u32, c: &[f64], m: &[[f64; 3]; 3]) -> Vec<f64> {
        let module: Module = module_of(&[name], bands);
        Interpreter::new(&module)
            .run(name, &[c.to_vec(), column_major(m).to_vec()])
            .unwrap()
    }

    fn rotations() -> Vec<[[f64; 3]; 3]> {
        let mut cases = vec![
            zyz(0.0, 0.0, 0.0),
            zyz(0.0, std::f64::consts::PI, 0.0),
            zyz(0.3, 1e-7, 1.1),
            zyz(-2.0, std::f64::consts::PI - 1e-7, 0.4),
            zyz(0.3, 0.0, 1.1),
        ];
        cases.extend((0..6).map(|k| {
            let t = k as f64;
            zyz(0.9 * t - 2.0, 0.5 + 0.4 * t, 1.7 - 0.8 * t)
        }));
        cases
    }

    /// f′(d) = f(Mᵀ·d) at directions all over the sphere, for the result
    /// of `rotate_matrix` against the CPU basis at Mᵀ·d.
    #[test]
    fn the_result_is_the_function_turned_by_the_matrix_at_every_band_count() {
        for bands in (1..=9).chain([16]) {
            let basis = Basis::new(bands);
            let n = coefficient_count(bands);
            let c: Vec<f64> = (0..n).map(|i| ((i * 37 % 11) as f64 - 5.0) / 5.0).collect();
            let scale: f64 = c.iter().map(|x| x.abs()).sum();
            for m in rotations() {
                let c_turned = turned(Name::RotateMatrix, bands, &c, &m);
                for k in 0..24 {
                    let z = -1.0 + (2 * k + 1) as f64 / 24.0;
                    let phi = 2.399963 * k as f64;
                    let rho = (1.0 - z * z).sqrt();
                    let d = [rho * phi.cos(), rho * phi.sin(), z];
                    let back = [0, 1, 2].map(|i| (0..3).map(|r| m[r][i] * d[r]).sum::<f64>());
                    let error = value(&basis, &c_turned, d) - value(&basis, &c, back);
                    assert!(error.abs() < 1e-12 * scale, "{bands} bands, {m:?}: {error}");
                }
            }
        }
    }

    /// Multiplies after the passes, unfused, callees included.
    fn multiplies(name: Name, bands: u32) -> u64 {
        let options = ModuleOptions {
            fuse_fma: false,
            ..ModuleOptions::new(Bands::new(bands).unwrap())
        };
        let pipeline = Pipeline::of_module(module_of(&[name], bands), &options);
        OpCount::of_module(pipeline.optimised())[&name.into()].mul
    }

    /// Issue 40's bound: below the textbook Euler path at every band count
    /// past the identity's, and at 3 bands below Hable's 57.
    #[test]
    fn the_matrix_path_multiplies_less_than_the_euler_path() {
        assert_eq!(multiplies(Name::RotateMatrix, 3), 47);
        for bands in 2..=16 {
            let (ours, euler) = (
                multiplies(Name::RotateMatrix, bands),
                multiplies(Name::RotateMatrixEuler, bands),
            );
            assert!(ours < euler, "{bands} bands: {ours} against {euler}");
        }
    }

    /// The blocks applied band by band are rotate_matrix itself, at the
    /// pole and away from it, and they are orthogonal.
    #[test]
    fn the_blocks_applied_turn_as_rotate_matrix_does() {
        for bands in 2..=9 {
            let n = coefficient_count(bands);
            let module = module_of(&[Name::RotationBlocks], bands);
            let c: Vec<f64> = (0..n).map(|i| ((i * 29 % 13) as f64 - 6.0) / 6.0).collect();
            for m in rotations() {
                let blocks = Interpreter::new(&module)
                    .run(Name::RotationBlocks, &[column_major(&m).to_vec()])
                    .unwrap();
                let expected = turned(Name::RotateMatrix, bands, &c, &m);
                let mut offset = 0;
                for l in 1..bands as usize {
                    let (start, width) = (l * l, 2 * l + 1);
                    let block = &blocks[offset..offset + width * width];
                    offset += width * width;
                    for i in 0..width {
                        let row = &block[i * width..(i + 1) * width];
                        let got: f64 = (0..width).map(|j| row[j] * c[start + j]).sum();
                        let error = got - expected[start + i];
                        assert!(error.abs() < 1e-12, "{bands} bands, band {l}: {error}");
                        for k in 0..width {
                            let other = &block[k * width..(k + 1) * width];
                            let dot: f64 = row.iter().zip(other).map(|(a, b)| a * b).sum();
                            let identity = f64::from(u8::from(i == k));
                            assert!(
                                (dot - identity).abs() < 1e-12,
                                "{bands} bands: not orthogonal"
                            );
                        }
                    }
                }
                assert_eq!(offset, blocks.len());
            }
        }
    }

    /// A matrix composed in f32 near a pole: its third row and column carry
    /// rounding errors of the size of their entries. The Euler path takes γ
    /// from that row and loses every digit; rotate_matrix stays within the
    /// matrix's own rounding.
    #[test]
    fn near_a_pole_the_euler_path_loses_the_digits_that_the_matrix_path_keeps() {
        let exact = zyz(0.7, 1e-7, 0.9);
        let mut noisy = exact;
        noisy[2][0] += 6e-8;
        noisy[2][1] -= 6e-8;
        let bands = 4;
        let c: Vec<f64> = (0..16).map(|i| if i == 3 { 1.0 } else { 0.1 }).collect();
        let truth = turned(Name::RotateMatrix, bands, &c, &exact);
        let error = |name| {
            let got = turned(name, bands, &c, &noisy);
            got.iter()
                .zip(&truth)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let (ours, euler) = (error(Name::RotateMatrix), error(Name::RotateMatrixEuler));
        assert!(ours < 1e-6, "{ours}");
        assert!(euler > 0.1, "{euler}");
    }
}
