//! A probe's coefficients turned by a rotation, as projecting its map under
//! that rotation turns them: L'_i = ∫ L(d)·Y_i(R·d) dω, by a quadrature
//! exact for the product of two N-band functions (Gauss–Legendre in z,
//! equally spaced in φ).

use std::f64::consts::PI;

use crate::exact::coefficient_count;

use super::basis::Basis;
use super::project::Rotation;
use crate::brackets::gauss_legendre;

/// `coefficients` (N² RGB values) turned by `rotation`: the probe of the
/// same map projected under it ([`super::Projection::rotation`]). The
/// integrand has degree below 2N in x, y and z, so N nodes in z and 2N − 1
/// in φ integrate it exactly, up to f64 rounding.
pub fn rotate_probe(coefficients: &[[f64; 3]], rotation: &Rotation) -> Vec<[f64; 3]> {
    let count = coefficients.len();
    let bands = (1..=16)
        .find(|&n| coefficient_count(n) == count)
        .expect("a probe has N² coefficients");
    let basis = Basis::new(bands);
    let azimuths = 2 * bands as usize - 1;
    let (mut at_d, mut at_turned) = (vec![0.0; count], vec![0.0; count]);
    let mut turned = vec![[0.0; 3]; count];
    for (z, weight) in gauss_legendre(bands as usize) {
        let rho = (1.0 - z * z).sqrt();
        for k in 0..azimuths {
            let phi = 2.0 * PI * k as f64 / azimuths as f64;
            let d = [rho * phi.cos(), rho * phi.sin(), z];
            basis.eval(d, &mut at_d);
            basis.eval(rotation.apply(d), &mut at_turned);
            let w = weight * 2.0 * PI / azimuths as f64;
            let radiance: [f64; 3] = [0, 1, 2].map(|ch| {
                at_d.iter()
                    .zip(coefficients)
                    .map(|(y, c)| y * c[ch])
                    .sum::<f64>()
            });
            for (i, y) in at_turned.iter().enumerate() {
                for ch in 0..3 {
                    turned[i][ch] += w * radiance[ch] * y;
                }
            }
        }
    }
    turned
}
