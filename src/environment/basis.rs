//! Y_lm in f64 by the associated-Legendre recurrence, for the per-texel
//! sums of a projection. The IR's `sh_eval` is the same function; this one
//! runs at CPU speed over millions of texels, and the tests hold each
//! against the other.

use std::f64::consts::PI;

use crate::exact::{coefficient_count, index};

/// The recurrence's constants at a band count.
#[derive(Clone, Debug)]
pub struct Basis {
    bands: u32,
    /// One step per (l, m ≥ 0), m-major as [`Basis::eval`] takes them.
    steps: Vec<Step>,
}

/// What the recurrence needs at one (l, m ≥ 0).
#[derive(Clone, Copy, Debug)]
struct Step {
    /// The ACN indices of (l, m) and (l, −m).
    plus: usize,
    minus: usize,
    /// K_lm, times √2 for m > 0.
    scale: f64,
    /// Q_lm = a·z·Q_(l−1)m − b·Q_(l−2)m for l > m: a = (2l − 1)/(l − m)
    /// and b = (l + m − 1)/(l − m), which give (2m + 1)·z·Q_mm at l = m + 1.
    a: f64,
    b: f64,
}

impl Basis {
    /// The constants of Y_lm for l < `bands`.
    pub fn new(bands: u32) -> Basis {
        let mut steps = Vec::with_capacity(coefficient_count(bands));
        for m in 0..bands {
            for l in m..bands {
                // (l − m)!/(l + m)! as a product, which stays in range.
                let ratio: f64 = (l - m + 1..=l + m).map(|k| 1.0 / f64::from(k)).product();
                let k = (f64::from(2 * l + 1) / (4.0 * PI) * ratio).sqrt();
                let (a, b) = if l > m {
                    let d = f64::from(l - m);
                    (f64::from(2 * l - 1) / d, f64::from(l + m - 1) / d)
                } else {
                    (0.0, 0.0)
                };
                steps.push(Step {
                    plus: index(l, m as i32),
                    minus: index(l, -(m as i32)),
                    scale: if m == 0 { k } else { 2f64.sqrt() * k },
                    a,
                    b,
                });
            }
        }
        Basis { bands, steps }
    }

    /// The band count N: [`Basis::eval`] writes N² values.
    pub fn bands(&self) -> u32 {
        self.bands
    }

    /// Y_i(d) for i < N² into `out`, for a unit direction d.
    pub fn eval(&self, [x, y, z]: [f64; 3], out: &mut [f64]) {
        let bands = self.bands;
        let mut steps = self.steps.iter();
        // (x + iy)^m = sin^m θ·e^{imφ}; P_l^m = (−1)^m·sin^m θ·Q_lm(z).
        let (mut cos_m, mut sin_m) = (1.0, 0.0);
        // Q_mm·(−1)^m = (−1)^m·(2m − 1)!!.
        let mut q_mm = 1.0;
        for m in 0..bands {
            let (mut previous, mut current) = (0.0, q_mm);
            for (n, step) in steps.by_ref().take((bands - m) as usize).enumerate() {
                if n > 0 {
                    (previous, current) = (current, step.a * z * current - step.b * previous);
                }
                let k = step.scale * current;
                if m == 0 {
                    out[step.plus] = k;
                } else {
                    out[step.plus] = k * cos_m;
                    out[step.minus] = k * sin_m;
                }
            }
            (cos_m, sin_m) = (cos_m * x - sin_m * y, sin_m * x + cos_m * y);
            q_mm *= -f64::from(2 * m + 1);
        }
    }
}

/// `count` points spread evenly over the unit sphere.
pub fn fibonacci_sphere(count: usize) -> Vec<[f64; 3]> {
    let golden_angle = PI * (3.0 - 5f64.sqrt());
    (0..count)
        .map(|j| {
            let z = 1.0 - 2.0 * (j as f64 + 0.5) / count as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden_angle * j as f64;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Interpreter, Module, Name};

    /// The f64 recurrence against the IR's exact-constant `sh_eval`.
    #[test]
    fn matches_the_irs_evaluation() {
        for bands in [1, 2, 3, 9, 16] {
            let mut module = Module::default();
            module.add(crate::methods::eval(bands));
            let interpreter = Interpreter::new(&module);
            let basis = Basis::new(bands);
            let mut ours = vec![0.0; coefficient_count(bands)];
            for k in 0..50 {
                let (z, phi) = (1.0 - 2.0 * (k as f64 + 0.5) / 50.0, 2.4 * k as f64);
                let r = (1.0 - z * z).sqrt();
                let d = [r * phi.cos(), r * phi.sin(), z];
                basis.eval(d, &mut ours);
                let theirs = interpreter.run(Name::Eval, &[d.to_vec()]).unwrap();
                for (a, b) in ours.iter().zip(&theirs) {
                    assert!(
                        (a - b).abs() < 1e-11 * (1.0 + b.abs()),
                        "{bands} bands at {d:?}: {a} vs {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn check_values() {
        let basis = Basis::new(3);
        let mut y = [0.0; 9];
        let d = [0.48, 0.6, 0.64];
        basis.eval(d, &mut y);
        let c1 = 0.4886025119029199;
        let expected = [
            0.28209479177387814,
            -c1 * d[1],
            c1 * d[2],
            -c1 * d[0],
            1.0925484305920792 * d[0] * d[1],
            -1.0925484305920792 * d[1] * d[2],
            0.31539156525252005 * (3.0 * d[2] * d[2] - 1.0),
            -1.0925484305920792 * d[0] * d[2],
            0.5462742152960396 * (d[0] * d[0] - d[1] * d[1]),
        ];
        for (a, b) in y.iter().zip(expected) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
    }
}
