//! The zonal coefficients of the lobes whose Legendre integrals are not
//! rational (GGX about the reflection vector, the Schlick phase function),
//! by Gauss–Legendre quadrature in f64: exactness ends here, as it does at
//! a `zh` table, and each coefficient carries an estimate of its error.
//!
//! Each integral is taken in a variable that spreads the lobe's mass
//! evenly, over panels graded geometrically away from the integrand's
//! nearest complex singularity (at a distance h from 0): every panel is at
//! least its own width from it, so Gauss–Legendre converges geometrically
//! on each, however sharp the lobe.

use std::f64::consts::PI;
use std::sync::OnceLock;

/// Zonal coefficients computed: l = 0..=30, all that a product at 16 bands sees.
pub const NUMERIC_COEFFICIENTS: usize = 31;

/// Nodes per panel, and the finer rule the error is estimated against.
const NODES: usize = 64;
const CHECK_NODES: usize = 96;

/// Y_l0's constant √((2l+1)/4π): a zonal f's f_l = ∫ Y_l0·f dω is it times
/// the Funk–Hecke factor ∫ P_l·f dω.
pub fn y_l0_scale(l: u32) -> f64 {
    (f64::from(2 * l + 1) / (4.0 * PI)).sqrt()
}

/// f_l = ∫ Y_l0·f dω for l < [`NUMERIC_COEFFICIENTS`], with |f_l(NODES) −
/// f_l(CHECK_NODES)| plus the rounding of the sums as each one's error.
#[derive(Clone, Debug, PartialEq)]
pub struct Numeric {
    /// The coefficients, by the finer rule.
    pub coefficients: Vec<f64>,
    /// Their estimated errors.
    pub errors: Vec<f64>,
}

/// GGX of roughness α (D(h) = α²/(π((α² − 1)·(n·h)² + 1)²)) about the
/// reflection vector r at normal incidence, as a zonal lobe of the angle θ
/// between ω and r: D(h)·|∂h/∂ω| = D(h)/(4·(h·ω)), h halfway between ω and
/// r, so n·h = cos(θ/2).
///
/// With c = cos(θ/2), f dz = D(c) dc; with GGX's own sampling variable
/// ξ = 1 − v² (c² = v²/(α² + (1 − α²)v²)) the integrand is smooth in v:
/// f_l = √((2l+1)/π)·∫₀¹ P_l(2c² − 1)·√(α² + (1 − α²)v²) dv, whose
/// singularities sit at v = ±iα/√(1 − α²).
pub fn ggx(alpha: f64) -> Numeric {
    let a2 = alpha * alpha;
    let nearest = if a2 < 1.0 {
        alpha / (1.0 - a2).sqrt()
    } else {
        f64::INFINITY
    };
    numeric(nearest, |v| {
        let s = a2 + (1.0 - a2) * v * v;
        (2.0 * v * v / s - 1.0, s.sqrt())
    })
    .scaled(|l| (f64::from(2 * l + 1) / PI).sqrt())
}

/// The Schlick phase function (1 − k²)/(4π(1 − k·z)²), which integrates to
/// 1 over the sphere, for k in (−1, 1): forward (toward z = 1) for k > 0.
///
/// In its cumulative variable u (2π∫p dz = du), z(u) = (1 − 1/(A·u + B))/k
/// with A = 2k/(1 − k²) and B = 1/(1 + k), so f_l = √((2l+1)/4π)·∫₀¹
/// P_l(z(u)) du, with a pole at u = −(1 − k)/(2k); k < 0 is k > 0 mirrored,
/// P_l(−z) = (−1)^l·P_l(z).
pub fn schlick(k: f64) -> Numeric {
    let magnitude = k.abs();
    let forward = if magnitude == 0.0 {
        numeric(f64::INFINITY, |u| (2.0 * u - 1.0, 1.0))
    } else {
        let a = 2.0 * magnitude / (1.0 - magnitude * magnitude);
        let b = 1.0 / (1.0 + magnitude);
        numeric((1.0 - magnitude) / (2.0 * magnitude), |u| {
            ((1.0 - 1.0 / (a * u + b)) / magnitude, 1.0)
        })
    };
    let sign = |l: u32| if k < 0.0 && l % 2 == 1 { -1.0 } else { 1.0 };
    forward.scaled(|l| sign(l) * y_l0_scale(l))
}

impl Numeric {
    fn scaled(mut self, factor: impl Fn(u32) -> f64) -> Numeric {
        for (l, (c, e)) in (0u32..).zip(self.coefficients.iter_mut().zip(&mut self.errors)) {
            let f = factor(l);
            *c *= f;
            *e *= f.abs();
        }
        self
    }
}

/// ∫₀¹ P_l(x(t))·w(t) dt for every l, where `integrand(t)` = (x, w) and
/// the integrand's nearest singularity is `nearest` from t = 0.
fn numeric(nearest: f64, integrand: impl Fn(f64) -> (f64, f64)) -> Numeric {
    let fine = sums(nearest, &integrand, rule(CHECK_NODES));
    let coarse = sums(nearest, &integrand, rule(NODES));
    let errors = fine
        .iter()
        .zip(&coarse)
        .map(|((f, magnitude), (c, _))| (f - c).abs() + 64.0 * f64::EPSILON * magnitude)
        .collect();
    Numeric {
        coefficients: fine.iter().map(|(f, _)| *f).collect(),
        errors,
    }
}

/// Each l's sum and the sum of its terms' magnitudes, over the graded panels.
fn sums(
    nearest: f64,
    integrand: &impl Fn(f64) -> (f64, f64),
    rule: &[(f64, f64)],
) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); NUMERIC_COEFFICIENTS];
    let mut p = [0.0; NUMERIC_COEFFICIENTS];
    for (low, high) in panels(nearest) {
        let (centre, half) = ((low + high) / 2.0, (high - low) / 2.0);
        for (node, weight) in rule {
            let (x, w) = integrand(centre + half * node);
            legendre(x, &mut p);
            for (o, p) in out.iter_mut().zip(&p) {
                let term = half * weight * w * p;
                o.0 += term;
                o.1 += term.abs();
            }
        }
    }
    out
}

/// [0, h], [h, 2h], [2h, 4h], … up to 1, or [0, 1] where h ≥ 1.
fn panels(nearest: f64) -> Vec<(f64, f64)> {
    let mut edges = vec![0.0];
    let mut edge = nearest.min(1.0);
    while edge < 1.0 {
        edges.push(edge);
        edge *= 2.0;
    }
    edges.push(1.0);
    edges.windows(2).map(|w| (w[0], w[1])).collect()
}

/// P_0(x) … P_30(x) by Bonnet's recurrence.
pub(super) fn legendre(x: f64, p: &mut [f64; NUMERIC_COEFFICIENTS]) {
    p[0] = 1.0;
    p[1] = x;
    for l in 1..NUMERIC_COEFFICIENTS - 1 {
        let lf = l as f64;
        p[l + 1] = ((2.0 * lf + 1.0) * x * p[l] - lf * p[l - 1]) / (lf + 1.0);
    }
}

/// The n Gauss–Legendre nodes and weights on [−1, 1], by Newton's method
/// on the Legendre recurrence from Tricomi's estimates.
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let mut x = (PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 0.0;
            for _ in 0..100 {
                let (mut p, mut previous) = (1.0, 0.0);
                for j in 1..=n {
                    let j = j as f64;
                    (p, previous) = (((2.0 * j - 1.0) * x * p - (j - 1.0) * previous) / j, p);
                }
                derivative = n as f64 * (x * p - previous) / (x * x - 1.0);
                let step = p / derivative;
                x -= step;
                if step.abs() <= 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * derivative * derivative))
        })
        .collect()
}

/// The rules of [`NODES`] and [`CHECK_NODES`] points, computed once.
fn rule(n: usize) -> &'static [(f64, f64)] {
    static RULES: [OnceLock<Vec<(f64, f64)>>; 2] = [OnceLock::new(), OnceLock::new()];
    let slot = if n == NODES { 0 } else { 1 };
    RULES[slot].get_or_init(|| gauss_legendre(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rules_integrate_polynomials_exactly() {
        for n in [NODES, CHECK_NODES] {
            let integral = |k: i32| -> f64 { rule(n).iter().map(|(x, w)| w * x.powi(k)).sum() };
            assert!((integral(0) - 2.0).abs() < 1e-14);
            assert!((integral(2 * n as i32 - 2) - 2.0 / (2.0 * n as f64 - 1.0)).abs() < 1e-14);
        }
    }

    #[test]
    fn phase_functions_integrate_to_one_and_ggx_to_its_normalisation() {
        // f_0 = 1/√(4π) for a phase function.
        for k in [-0.99, -0.5, 0.0, 0.3, 0.9, 0.999] {
            let f = schlick(k);
            assert!(
                (f.coefficients[0] * (4.0 * PI).sqrt() - 1.0).abs() < 1e-13,
                "{k}"
            );
            assert!(f.errors.iter().all(|e| *e < 1e-13), "{k}: {:?}", f.errors);
        }
        // At α = 1, D = 1/π and f = 1/(4π·cos(θ/2)): f_0 = √π·∫₀¹ dv/π·… = 1/√π.
        let f = ggx(1.0);
        assert!((f.coefficients[0] - 1.0 / PI.sqrt()).abs() < 1e-14);
        for alpha in [1e-3, 0.05, 0.2, 0.5, 0.9] {
            let f = ggx(alpha);
            assert!(
                f.errors.iter().all(|e| *e < 1e-12),
                "{alpha}: {:?}",
                f.errors
            );
        }
    }
}
