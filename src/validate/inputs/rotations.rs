//! The hard rotation matrices: the identity, half turns about each axis,
//! quarter turns, rotations within 1e-7 of the gimbal poles of
//! Rz(α)·Ry(β)·Rz(γ) (β near 0 and π), and near-pole rotations composed
//! in f32, whose small entries carry the rounding of the large ones as a
//! product of two f32 matrices does.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::methods::{column_major, zyz};

/// The rotation of unit quaternion `q` = (w, x, y, z), row-major.
pub(super) fn from_quaternion([w, x, y, z]: [f64; 4]) -> [[f64; 3]; 3] {
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// A matrix as a `mat3x3<f32>` parameter holds it: column-major, in f32.
pub(super) fn column_major_f32(m: &[[f64; 3]; 3]) -> Vec<f32> {
    column_major(m).map(|v| v as f32).to_vec()
}

/// `a·b` with every product and sum rounded to f32, as a shader composing
/// two rotations computes it.
fn product_in_f32(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let sum = (0..3).fold(0f32, |sum, k| sum + (a[r][k] as f32) * (b[k][c] as f32));
            f64::from(sum)
        })
    })
}

pub(super) fn hard_rotations() -> Vec<(String, [[f64; 3]; 3])> {
    let mut cases = vec![("the identity".to_string(), zyz(0.0, 0.0, 0.0))];
    for (axis, q) in [
        ("x", [0.0, 1.0, 0.0, 0.0]),
        ("y", [0.0, 0.0, 1.0, 0.0]),
        ("z", [0.0, 0.0, 0.0, 1.0]),
    ] {
        cases.push((format!("180° about {axis}"), from_quaternion(q)));
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let quarter = [h, q[1] * h, q[2] * h, q[3] * h];
        cases.push((format!("90° about {axis}"), from_quaternion(quarter)));
    }
    for (pole, beta) in [("β = 0", 1e-7), ("β = π", PI - 1e-7)] {
        for (alpha, gamma) in [(0.3, 1.1), (-2.0, 0.4), (FRAC_PI_2, -FRAC_PI_2)] {
            cases.push((
                format!("within 1e-7 of {pole}, α = {alpha:.2}, γ = {gamma:.2}"),
                zyz(alpha, beta, gamma),
            ));
        }
        cases.push((
            format!("exactly at {pole} but for rounding, α + γ = 1.4"),
            zyz(0.3, beta.round(), 1.1),
        ));
        // Two turns about z composed in f32 after a tiny tilt: the third
        // column and row are of the size of the others' rounding.
        let composed = product_in_f32(&zyz(0.7, beta, 0.0), &zyz(0.9, 0.0, 0.0));
        cases.push((format!("within 1e-7 of {pole}, composed in f32"), composed));
    }
    cases
}
