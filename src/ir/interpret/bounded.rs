//! The bounded-error model: a value in f64 with what an f32 evaluation of
//! the same operations may differ from it by, and WGSL's accuracy for each
//! built-in.

use super::{Constant, Number, apply_builtin};
use crate::ir::Builtin;

/// A value computed in f64, with what an f32 evaluation of the same
/// operations on the same inputs may differ from it by: at most
/// γ_depth·magnitude, where γ_n = n·u/(1 − n·u) and u = 2⁻²⁴.
///
/// `magnitude` is the value the operations would give on |inputs| and
/// |constants| with every subtraction made an addition; `depth` counts the
/// roundings along the longest path to the value (one per operation, and
/// one per constant that f32 cannot hold exactly).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounded {
    pub value: f64,
    pub magnitude: f64,
    pub depth: u32,
    /// The least value the f32 evaluation can take whatever its error: set
    /// by what bounds it below (max with a constant, abs, the roots and
    /// pow), −∞ otherwise, so that a floored argument keeps a built-in in
    /// its domain.
    pub floor: f64,
}

impl Bounded {
    /// What the f32 evaluation may differ from `value` by.
    fn error(&self) -> f64 {
        gamma(self.depth) * self.magnitude
    }

    /// A rounded result below 2⁻¹²⁶ in magnitude may be flushed to zero:
    /// its bound then holds 2⁻¹²⁶ more, which what multiplies it later
    /// scales with it.
    fn flushed(self) -> Bounded {
        let floor = f64::from(f32::MIN_POSITIVE);
        // Exact zeros in give an exact zero out: nothing to flush.
        if self.value.abs() < floor && self.depth > 0 && self.magnitude > 0.0 {
            Bounded {
                magnitude: self.magnitude + floor / gamma(self.depth),
                ..self
            }
        } else {
            self
        }
    }
}

impl Default for Bounded {
    fn default() -> Self {
        Bounded::input(0.0)
    }
}

impl Number for Bounded {
    fn input(value: f64) -> Self {
        Bounded {
            value,
            magnitude: value.abs(),
            depth: 0,
            floor: f64::NEG_INFINITY,
        }
    }
    fn constant(c: Constant) -> Self {
        Bounded {
            depth: u32::from(!c.exact_in_f32),
            // An exact constant is itself.
            floor: if c.exact_in_f32 {
                c.value
            } else {
                f64::NEG_INFINITY
            },
            ..Bounded::input(c.value)
        }
    }
    fn add(self, other: Self) -> Self {
        Bounded {
            value: self.value + other.value,
            magnitude: self.magnitude + other.magnitude,
            depth: self.depth.max(other.depth) + 1,
            floor: f64::NEG_INFINITY,
        }
        .flushed()
    }
    fn sub(self, other: Self) -> Self {
        Bounded {
            value: self.value - other.value,
            magnitude: self.magnitude + other.magnitude,
            depth: self.depth.max(other.depth) + 1,
            floor: f64::NEG_INFINITY,
        }
        .flushed()
    }
    fn mul(self, other: Self) -> Self {
        Bounded {
            value: self.value * other.value,
            magnitude: self.magnitude * other.magnitude,
            depth: self.depth + other.depth + 1,
            floor: f64::NEG_INFINITY,
        }
        .flushed()
    }
    /// a/b errs relatively by about rel(a) + rel(b) + u, so the magnitude
    /// is M_a·M_b/b² (which is |a/b| for exact inputs).
    fn div(self, other: Self) -> Self {
        Bounded {
            value: self.value / other.value,
            magnitude: self.magnitude * other.magnitude / (other.value * other.value),
            depth: self.depth + other.depth + 1,
            floor: f64::NEG_INFINITY,
        }
        .flushed()
    }
    /// Exact: a sign flip neither rounds nor deepens.
    fn neg(self) -> Self {
        Bounded {
            value: -self.value,
            floor: f64::NEG_INFINITY,
            ..self
        }
    }
    /// The error of the argument carried through the built-in, which is
    /// monotone (|f(x ± e) − f(x)| at the argument's bound e, exact for
    /// it), plus what WGSL lets the built-in err by; max and min err no
    /// more than their worse argument. The result's magnitude is that error
    /// over γ of its depth.
    fn builtin(builtin: Builtin, args: &[Self]) -> Self {
        let values: Vec<f64> = args.iter().map(|x| x.value).collect();
        let value = apply_builtin(builtin, &values);
        let carried = match args {
            [x] => {
                let e = x.error();
                let f = |v: f64| apply_builtin(builtin, &[v]);
                // The roots are read on their domain, x ≥ 0, and every
                // argument no lower than its floor.
                let low = match builtin {
                    Builtin::Sqrt | Builtin::InverseSqrt => (x.value - e).max(0.0),
                    _ => x.value - e,
                }
                .max(x.floor);
                (f(x.value + e) - value).abs().max((f(low) - value).abs())
            }
            // x^p over the box of its arguments' intervals: monotone in
            // each (x ≥ 0), so its corners bound it.
            [x, p] if builtin == Builtin::Pow => {
                let xs = [
                    (x.value - x.error()).max(x.floor).max(0.0),
                    x.value + x.error(),
                ];
                let ps = [(p.value - p.error()).max(p.floor), p.value + p.error()];
                xs.iter()
                    .flat_map(|&x| ps.iter().map(move |&p| x.powf(p)))
                    .map(|corner| (corner - value).abs())
                    .fold(0.0, f64::max)
            }
            // max and min of the arguments' intervals: a floor that holds
            // passes on none of the other argument's error.
            [a, b] => {
                let pick = |x: f64, y: f64| apply_builtin(builtin, &[x, y]);
                let low = pick(
                    (a.value - a.error()).max(a.floor),
                    (b.value - b.error()).max(b.floor),
                );
                let high = pick(a.value + a.error(), b.value + b.error());
                (high - value).max(value - low)
            }
            _ => unreachable!("built-ins take one or two arguments"),
        };
        let (roundings, absolute) = builtin_error(builtin, &values);
        let depth = args.iter().map(|x| x.depth).max().unwrap_or(0) + roundings;
        let error = carried + gamma(roundings) * value.abs() + absolute;
        let magnitude = if error == 0.0 {
            value.abs()
        } else {
            error / gamma(depth)
        };
        let floor = match builtin {
            Builtin::Abs | Builtin::Sqrt | Builtin::InverseSqrt | Builtin::Pow => 0.0,
            Builtin::Max => args
                .iter()
                .map(|x| x.floor)
                .fold(f64::NEG_INFINITY, f64::max),
            Builtin::Min => args.iter().map(|x| x.floor).fold(f64::INFINITY, f64::min),
        };
        Bounded {
            value,
            magnitude,
            depth,
            floor,
        }
    }
    /// WGSL's `fma` is as accurate as `a * b + c`: a driver may round the
    /// product on its own (or lower a lerp it recognises), so the bound
    /// holds both roundings.
    fn fma(self, b: Self, c: Self) -> Self {
        Bounded {
            value: self.value.mul_add(b.value, c.value),
            magnitude: self.magnitude * b.magnitude + c.magnitude,
            depth: (self.depth + b.depth + 1).max(c.depth) + 1,
            floor: f64::NEG_INFINITY,
        }
        .flushed()
    }
    fn value(self) -> f64 {
        self.value
    }
    /// A native is a black box: its outputs get |value| as magnitude and the
    /// deepest input's depth plus the native's own roundings. This bounds
    /// the native's error on exact inputs, which is how validation runs it.
    fn native(inputs: &[Vec<Self>], outputs: Vec<f64>, roundings: u32) -> Vec<Self> {
        let depth = inputs.iter().flatten().map(|b| b.depth).max().unwrap_or(0) + roundings;
        outputs
            .into_iter()
            .map(|value| Bounded {
                value,
                magnitude: value.abs(),
                depth,
                floor: f64::NEG_INFINITY,
            })
            .collect()
    }
}

/// γ_n = n·u/(1 − n·u) at f32's unit roundoff u = 2⁻²⁴.
fn gamma(n: u32) -> f64 {
    let nu = f64::from(n) / f64::from(1u32 << 24);
    nu / (1.0 - nu)
}

/// What WGSL's accuracy table lets `builtin` of `args` err by in f32,
/// beyond its arguments' error: roundings (an ULP is at most two) and an
/// absolute bound. inverseSqrt is 2 ULP; sqrt, inherited from
/// 1/inverseSqrt, 4.5; abs, max and min are exact; pow(x, p) is inherited
/// from exp2(p·log2(x)): log2 errs by 3 ULP, or by 2⁻²¹ on [0.5, 2], the
/// product by one rounding, and exp2(t) by 3 + 2|t| ULP, relative to the
/// result r as ln 2 times the error of t; and 2⁻¹²⁶ more where a GPU
/// flushes a subnormal result to zero (carried through what multiplies it
/// later).
fn builtin_error(builtin: Builtin, args: &[f64]) -> (u32, f64) {
    let ulp = 2.0 / f64::from(1u32 << 24);
    match (builtin, args) {
        (Builtin::Abs | Builtin::Max | Builtin::Min, _) => (0, 0.0),
        (Builtin::InverseSqrt, _) => (4, 0.0),
        (Builtin::Sqrt, _) => (9, 0.0),
        (Builtin::Pow, [x, p]) => {
            let log = x.log2();
            let log_error = if (0.5..=2.0).contains(x) {
                2f64.powi(-21)
            } else {
                3.0 * ulp * log.abs()
            };
            let t = (p * log).abs().min(1e6);
            let exponent_error = p.abs() * log_error + ulp * t;
            let relative = std::f64::consts::LN_2 * exponent_error + (3.0 + 2.0 * t) * ulp;
            (0, relative * x.powf(*p) + f64::from(f32::MIN_POSITIVE))
        }
        _ => unreachable!("{builtin:?} of {} arguments", args.len()),
    }
}
