//! Eq. 11 with world-frame input: the coefficients are rotated into the
//! normal frame by the zxzxz factorisation (Kautz, Sloan, Snyder 2002),
//! then multiplied by the constant matrix K.
//!
//! Convention. For a unit normal n = (sin θ cos φ, sin θ sin φ, cos θ), the
//! normal frame is the image of the world frame under R = Ry(−θ)·Rz(−φ),
//! which maps n onto +z; the rotated coefficients are those of
//! f_normal(d) = f_world(Rᵀ·d). Since Ry(β) = X(−90°)·Z(β)·X(+90°),
//! R = Z(γ)·X(−90°)·Z(β)·X(+90°)·Z(α) with α = −φ, β = −θ and γ = 0, so the
//! last z-rotation is skipped. Where n is ±z to within 1e-15 (x² + y² ≤
//! 1e-30) the azimuth is taken as φ = 0.
//!
//! The IR has no square root, division or select, so the angles enter the
//! IR as a `vec4` (cos α, sin α, cos β, sin β), computed from n by
//! [`NORMAL_FRAME_ANGLES_WGSL`] on the GPU and [`normal_frame_angles_f64`]
//! on the CPU.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use crate::brackets::ZonalKernel;
use crate::cache::{PerKey, shared};
use crate::exact::{
    Domain, Harmonic, Polynomial, Radical, coefficient_count, index, integrate_polynomial,
};
use crate::ir::{Function, FunctionBuilder, Name, Native, OpCount, Operand, Param, Role, Ty};

use super::eval::emit_complex_powers;

mod matrix;

pub use matrix::{column_major, rotate_matrix, rotate_matrix_euler, rotation_blocks, zyz};

/// x² + y² at or below which n counts as ±z: well above the f32 subnormals,
/// whose square roots GPUs may flush to zero.
const POLE_THRESHOLD: f64 = 1e-30;

/// WGSL template of `normal_frame_angles(n) -> vec4<f32>`, the same
/// formula as [`normal_frame_angles_f64`]; the emitter puts the prefixed
/// name where `{name}` is.
///
/// Safe at the poles: `inverseSqrt` only ever sees x² + y² > 1e-30 (a normal
/// f32, so the result is finite, at most 1e15) or 1. The only other
/// operations are products and a negation, so a unit n yields no NaN nor
/// infinity, and |n.x|·inverseSqrt(x² + y²) ≤ 1 up to rounding.
pub const NORMAL_FRAME_ANGLES_WGSL: &str = "\
// (cos α, sin α, cos β, sin β) of the rotation Ry(β)·Rz(α) that maps the unit
// normal n = (sin θ cos φ, sin θ sin φ, cos θ) onto +z: α = −φ, β = −θ.
// Where n is ±z to within 1e-15, φ = 0.
fn {name}(n: vec3<f32>) -> vec4<f32> {
    let rho2 = n.x * n.x + n.y * n.y;
    let off_axis = rho2 > 1e-30;
    let inv_rho = inverseSqrt(select(1.0, rho2, off_axis));
    let cos_phi = select(1.0, n.x * inv_rho, off_axis);
    let sin_phi = select(0.0, n.y * inv_rho, off_axis);
    let sin_theta = select(0.0, rho2 * inv_rho, off_axis);
    return vec4<f32>(cos_phi, -sin_phi, n.z, -sin_theta);
}
";

/// `normal_frame_angles(n: vec3) -> vec4`, the native of [`NORMAL_FRAME_ANGLES_WGSL`].
pub fn normal_frame_angles() -> Native {
    Native {
        id: Name::NormalFrameAngles.into(),
        params: vec![Param {
            name: "n".to_string(),
            role: Role::Direction,
        }],
        result: Ty::Vec4,
        wgsl: NORMAL_FRAME_ANGLES_WGSL,
        // x·x, y·y, x·ρ⁻¹, y·ρ⁻¹, ρ²·ρ⁻¹, one add and inverseSqrt; selects uncounted.
        ops: OpCount {
            mul: 5,
            add: 1,
            builtin: 1,
            ..OpCount::default()
        },
        eval: |args| normal_frame_angles_f64([args[0][0], args[0][1], args[0][2]]).to_vec(),
    }
}

/// (cos α, sin α, cos β, sin β) with α = −φ, β = −θ for a unit normal
/// n = (sin θ cos φ, sin θ sin φ, cos θ), by the formula of
/// [`NORMAL_FRAME_ANGLES_WGSL`].
pub fn normal_frame_angles_f64(n: [f64; 3]) -> [f64; 4] {
    let rho2 = n[0] * n[0] + n[1] * n[1];
    if rho2 > POLE_THRESHOLD {
        let inv_rho = 1.0 / rho2.sqrt();
        [n[0] * inv_rho, -n[1] * inv_rho, n[2], -rho2 * inv_rho]
    } else {
        [1.0, 0.0, n[2], 0.0]
    }
}

/// Band `l` of the matrix of f ↦ f∘S for a signed permutation S of the
/// axes, given as [`Polynomial::substitute_axes`] takes it: entry
/// (m_i + l)·(2l + 1) + (m_j + l) is ∫ Y_l,m_i(d)·Y_l,m_j(S·d) dω, exactly
/// √(q_i·q_j) times a rational.
pub fn signed_permutation_band(l: u32, axes: [(usize, bool); 3]) -> Vec<Radical> {
    let harmonics: Vec<Harmonic> = (-(l as i32)..=l as i32)
        .map(|m| Harmonic::new(l, m))
        .collect();
    let original: Vec<Polynomial> = harmonics.iter().map(Harmonic::polynomial).collect();
    let substituted: Vec<Polynomial> = original.iter().map(|p| p.substitute_axes(axes)).collect();
    let mut entries = Vec::with_capacity(harmonics.len() * harmonics.len());
    for (hi, pi) in harmonics.iter().zip(&original) {
        for (hj, pj) in harmonics.iter().zip(&substituted) {
            // The integral vanishes unless the product is even in every axis.
            let entry = if parities(pi) == parities(pj) {
                let integral = integrate_polynomial(&pi.mul(pj), Domain::Sphere);
                Radical::sqrt(&hi.q * &hj.q).mul(&Radical::from_rational(integral))
            } else {
                Radical::zero()
            };
            entries.push(entry);
        }
    }
    entries
}

/// Parity of every exponent; a harmonic's terms all share it.
fn parities(p: &Polynomial) -> [u32; 3] {
    let (e, _) = p.terms().next().expect("a harmonic is not zero");
    e.map(|k| k % 2)
}

/// X(+90°): (x, y, z) ↦ (x, −z, y). Rotating a function by it means
/// composing with X(−90°): (x, y, z) ↦ (x, z, −y).
const X_MINUS_90: [(usize, bool); 3] = [(0, false), (2, false), (1, true)];

/// Band `l` of the rotation of coefficients by X(+90°) (row-major, as
/// [`signed_permutation_band`]), computed once per band.
pub fn x90_band(l: u32) -> Arc<[Radical]> {
    static CACHE: PerKey<[Radical]> = Mutex::new(BTreeMap::new());
    shared(&CACHE, l, |l| signed_permutation_band(l, X_MINUS_90))
}

/// `rotate_zxzxz(l, angles) -> array<f32, N²>`: the coefficients of
/// f∘Rᵀ for R = X(−90°)·Z(β)·X(+90°)·Z(α) = Ry(β)·Rz(α).
pub fn rotate_zxzxz(bands: u32) -> Function {
    let n = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        Name::RotateZxzxz,
        "SH coefficients rotated by Ry(β)·Rz(α) = X(−90°)·Z(β)·X(+90°)·Z(α), angles = (cos α, sin α, cos β, sin β).",
    );
    let l = f.param("l", Role::Sh { bands });
    let angles = f.param("angles", Role::FrameAngles);
    let alpha = emit_complex_powers(&mut f, angles[0].clone(), angles[1].clone(), bands);
    let beta = emit_complex_powers(&mut f, angles[2].clone(), angles[3].clone(), bands);
    let mut v = emit_z_rotation(&mut f, l, &alpha, bands, false);
    v = emit_x90(&mut f, &v, bands, false);
    v = emit_z_rotation(&mut f, v, &beta, bands, false);
    v = emit_x90(&mut f, &v, bands, true);
    f.finish(Ty::Array(n), v)
}

/// `rotate_to_world(l, angles) -> array<f32, N²>`: the inverse of
/// [`rotate_zxzxz`], coefficients in the normal frame back to the world
/// frame: R⁻¹ = Z(−α)·X(−90°)·Z(−β)·X(+90°).
pub fn rotate_to_world(bands: u32) -> Function {
    let n = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        Name::RotateToWorld,
        format!(
            "SH coefficients rotated by Rz(−α)·Ry(−β), the inverse of {}: from the normal frame to the world frame.",
            Name::RotateZxzxz
        ),
    );
    let l = f.param("l", Role::Sh { bands });
    let angles = f.param("angles", Role::FrameAngles);
    let alpha = emit_complex_powers(&mut f, angles[0].clone(), angles[1].clone(), bands);
    let beta = emit_complex_powers(&mut f, angles[2].clone(), angles[3].clone(), bands);
    let mut v = emit_x90(&mut f, &l, bands, false);
    v = emit_z_rotation(&mut f, v, &beta, bands, true);
    v = emit_x90(&mut f, &v, bands, true);
    v = emit_z_rotation(&mut f, v, &alpha, bands, true);
    f.finish(Ty::Array(n), v)
}

/// `mul_cos_world(l, angles) -> array<f32, N²>`: Eq. 11 for world-frame L,
/// with `angles` from `normal_frame_angles(n)`.
pub fn mul_cos_world(bands: u32) -> Function {
    world_form(Name::MulCosWorld, Name::MulCos, "cos⁺", bands)
}

/// `mul_<kernel>_world(l, angles)`: K^f·L for world-frame L, in the normal
/// frame of n.
pub fn mul_zonal_world(kernel: ZonalKernel, bands: u32) -> Function {
    let f = kernel.formula();
    world_form(
        Name::MulZonalWorld(kernel),
        Name::MulZonal(kernel),
        &f,
        bands,
    )
}

/// `name(l, angles)`: `local(rotate_zxzxz(l, angles))`, the product with
/// the zonal function `function` for world-frame L.
fn world_form(name: Name, local: Name, function: &str, bands: u32) -> Function {
    let n = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        name,
        format!(
            "T = P_N[L·{function}] for world-frame L, in the normal frame of n: {local}({}(l, {}(n))).",
            Name::RotateZxzxz,
            Name::NormalFrameAngles
        ),
    );
    let l = f.param("l", Role::Sh { bands });
    let angles = f.param("angles", Role::FrameAngles);
    let l_local = f.call(Name::RotateZxzxz, vec![l, angles], Ty::Array(n));
    let t = f.call(local, vec![l_local], Ty::Array(n));
    f.finish(Ty::Array(n), t)
}

/// `rotate_direction(d: vec3, angles: vec4) -> vec3`: R·d for
/// R = Ry(β)·Rz(α), the rotation of [`rotate_zxzxz`], so that a direction
/// follows the coefficients into the normal frame.
pub fn rotate_direction() -> Function {
    let mut f = FunctionBuilder::new(
        Name::RotateDirection,
        format!(
            "R·d for R = Ry(β)·Rz(α), angles = (cos α, sin α, cos β, sin β): a direction into the frame of {}.",
            Name::RotateZxzxz
        ),
    );
    let d = f.param("d", Role::Direction);
    let a = f.param("angles", Role::FrameAngles);
    let (cos_a, sin_a, cos_b, sin_b) = (&a[0], &a[1], &a[2], &a[3]);
    let turn = |f: &mut FunctionBuilder, c: &Operand, s: &Operand, u: &Operand, v: &Operand| {
        // (u, v) ↦ (c·u − s·v, s·u + c·v).
        let cu = f.mul(c.clone(), u.clone());
        let sv = f.mul(s.clone(), v.clone());
        let su = f.mul(s.clone(), u.clone());
        let cv = f.mul(c.clone(), v.clone());
        (f.sub(cu, sv), f.add(su, cv))
    };
    // Rz(α) turns (x, y); Ry(β) turns (z, x).
    let (x, y) = turn(&mut f, cos_a, sin_a, &d[0], &d[1]);
    let (z, x) = turn(&mut f, cos_b, sin_b, &d[2], &x);
    f.finish(Ty::Vec3, vec![x, y, z])
}

/// Rotates by Z(α) given (cos mα, sin mα), or by Z(−α) when `inverse`:
/// within each band, the pair (c_l,m, c_l,−m) turns by the angle ±mα.
fn emit_z_rotation(
    f: &mut FunctionBuilder,
    mut v: Vec<Operand>,
    powers: &(Vec<Operand>, Vec<Operand>),
    bands: u32,
    inverse: bool,
) -> Vec<Operand> {
    for l in 0..bands {
        let first = index(l, -(l as i32));
        let band = &mut v[first..first + 2 * l as usize + 1];
        z_rotation_band(f, band, l, powers, inverse);
    }
    v
}

/// [`emit_z_rotation`] of band `l` alone, its 2l + 1 coefficients in place;
/// `powers` holds (cos mα, sin mα) for m ≤ l at least.
pub(super) fn z_rotation_band(
    f: &mut FunctionBuilder,
    band: &mut [Operand],
    l: u32,
    (cos_m, sin_m): &(Vec<Operand>, Vec<Operand>),
    inverse: bool,
) {
    let centre = l as usize;
    for m in 1..=l as usize {
        let (cos_i, sin_i) = (centre + m, centre - m);
        let (a, b) = (band[cos_i].clone(), band[sin_i].clone());
        let ac = f.mul(a.clone(), cos_m[m].clone());
        let bs = f.mul(b.clone(), sin_m[m].clone());
        let as_ = f.mul(a, sin_m[m].clone());
        let bc = f.mul(b, cos_m[m].clone());
        if inverse {
            band[cos_i] = f.add(ac, bs);
            band[sin_i] = f.sub(bc, as_);
        } else {
            band[cos_i] = f.sub(ac, bs);
            band[sin_i] = f.add(as_, bc);
        }
    }
}

/// Rotates by X(+90°), or by X(−90°) (the transpose) when `inverse`.
fn emit_x90(f: &mut FunctionBuilder, v: &[Operand], bands: u32, inverse: bool) -> Vec<Operand> {
    let mut out = Vec::with_capacity(v.len());
    for l in 0..bands {
        let first = index(l, -(l as i32));
        let band = &v[first..first + 2 * l as usize + 1];
        out.extend(x90_band_product(f, band, l, inverse, None));
    }
    out
}

/// Band `l` of [`emit_x90`]: X(±90°) times `band`, each input first divided
/// by its exact `divisors` entry when given (folded into the matrix's
/// constants, so that a caller's scaled input costs nothing).
pub(super) fn x90_band_product(
    f: &mut FunctionBuilder,
    band: &[Operand],
    l: u32,
    inverse: bool,
    divisors: Option<&[Radical]>,
) -> Vec<Operand> {
    let matrix = x90_band(l);
    let size = 2 * l as usize + 1;
    (0..size)
        .map(|i| {
            let terms = (0..size)
                .filter_map(|j| {
                    let entry = if inverse {
                        &matrix[j * size + i]
                    } else {
                        &matrix[i * size + j]
                    };
                    let entry = match divisors {
                        Some(d) => entry.div(&d[j]),
                        None => entry.clone(),
                    };
                    (!entry.is_zero()).then(|| (entry, band[j].clone()))
                })
                .collect();
            f.linear(terms)
        })
        .collect()
}
