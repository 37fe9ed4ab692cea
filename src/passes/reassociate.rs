//! Exact reassociation of constant factors: each value is carried as an
//! exact constant times a base value, and the constant is applied only
//! where a use needs it, so that chains such as ((z·a)·z·b − c)·d become
//! (z·z − c/(ab))·(abd) and x + x then ·c becomes x·2c. The folded
//! constants are products of radicals, computed exactly and rounded once
//! at emission. A value used more than once is applied at once, so that
//! its uses share it, unless each use is a product that a constant scales
//! again; the optimiser keeps the result only where it has fewer
//! operations.

use crate::exact::Radical;
use crate::ir::{Function, Op, Operand, ValueId};

/// A value as scale·base, base an operand of the new body.
#[derive(Clone)]
enum Scaled {
    Constant(Radical),
    Value {
        base: Operand,
        scale: Radical,
    },
    /// A call's results, which keep their own values.
    Call(ValueId),
}

struct Builder {
    body: Vec<Op>,
}

impl Builder {
    fn emit(&mut self, op: Op) -> Operand {
        self.body.push(op);
        Operand::Value(self.body.len() - 1)
    }

    /// The value itself: its scale applied. s·(p ± k) becomes p·s ± k·s,
    /// which a GPU fuses into one instruction.
    fn apply(&mut self, value: &Scaled) -> Operand {
        match value {
            Scaled::Constant(c) => Operand::Const(c.clone()),
            Scaled::Value { base, scale } if scale.is_one() => base.clone(),
            Scaled::Value { base, scale } => {
                let shifted = match base {
                    Operand::Value(v) => match &self.body[*v] {
                        Op::Add(p, Operand::Const(k)) => Some((p.clone(), k.clone(), false)),
                        Op::Sub(p, Operand::Const(k)) => Some((p.clone(), k.clone(), true)),
                        _ => None,
                    },
                    _ => None,
                };
                let scale_by =
                    |b: &mut Builder, x: Operand| b.emit(Op::Mul(x, Operand::Const(scale.clone())));
                match shifted {
                    Some((p, k, subtract)) => {
                        let product = scale_by(self, p);
                        let k = Operand::Const(k.mul(scale));
                        self.emit(if subtract {
                            Op::Sub(product, k)
                        } else {
                            Op::Add(product, k)
                        })
                    }
                    None => scale_by(self, base.clone()),
                }
            }
            Scaled::Call(_) => panic!("a call result used as a scalar"),
        }
    }
}

fn unscaled(base: Operand) -> Scaled {
    Scaled::Value {
        base,
        scale: Radical::one(),
    }
}

/// `function` with its constant factors carried to where they are needed,
/// when that lowers its operation count (the caller simplifies it again).
pub fn reassociate(function: &Function) -> Function {
    let mut uses = vec![0usize; function.body.len()];
    let mut users: Vec<Vec<ValueId>> = vec![Vec::new(); function.body.len()];
    for (u, op) in function.body.iter().enumerate() {
        for o in op.operands() {
            if let Operand::Value(v) | Operand::Element { call: v, .. } = o {
                uses[*v] += 1;
                users[*v].push(u);
            }
        }
    }
    for o in &function.outputs {
        if let Operand::Value(v) | Operand::Element { call: v, .. } = o {
            uses[*v] += 1;
        }
    }
    // A value whose every use is a product, each used once and then by a
    // constant, carries its scale on: each use's constant takes it.
    let rescaled_by_every_use = |v: ValueId| {
        users[v].len() == uses[v]
            && users[v].iter().all(|&u| {
                let product = matches!(&function.body[u], Op::Mul(a, b)
                    if a.constant().is_none() && b.constant().is_none());
                product
                    && uses[u] == 1
                    && users[u].iter().all(|&w| {
                        matches!(&function.body[w], Op::Mul(a, b)
                            if a.constant().is_some() || b.constant().is_some())
                    })
            })
    };

    let mut b = Builder { body: Vec::new() };
    let mut values: Vec<Scaled> = Vec::with_capacity(function.body.len());
    let read = |o: &Operand, values: &[Scaled]| -> Scaled {
        match o {
            Operand::Const(c) => Scaled::Constant(c.clone()),
            Operand::Param { .. } => unscaled(o.clone()),
            Operand::Value(v) => values[*v].clone(),
            Operand::Element { call, component } => match &values[*call] {
                Scaled::Call(new) => unscaled(Operand::Element {
                    call: *new,
                    component: *component,
                }),
                _ => panic!("an element of a non-call"),
            },
        }
    };
    for (v, op) in function.body.iter().enumerate() {
        let value = match op {
            Op::Mul(x, y) => {
                let (x, y) = (read(x, &values), read(y, &values));
                product(&mut b, x, y)
            }
            Op::Div(x, y) => match (read(x, &values), read(y, &values)) {
                (Scaled::Value { base, scale }, Scaled::Constant(c)) if !c.is_zero() => {
                    Scaled::Value {
                        base,
                        scale: scale.div(&c),
                    }
                }
                (x, y) => {
                    let (x, y) = (b.apply(&x), b.apply(&y));
                    unscaled(b.emit(Op::Div(x, y)))
                }
            },
            Op::Add(x, y) => {
                let (x, y) = (read(x, &values), read(y, &values));
                sum(&mut b, x, y, false)
            }
            Op::Sub(x, y) => {
                let (x, y) = (read(x, &values), read(y, &values));
                sum(&mut b, x, y, true)
            }
            Op::Call { callee, args } => {
                let args = args
                    .iter()
                    .map(|arg| arg.iter().map(|o| b.apply(&read(o, &values))).collect())
                    .collect();
                let Operand::Value(new) = b.emit(Op::Call {
                    callee: *callee,
                    args,
                }) else {
                    unreachable!("emit makes a value")
                };
                Scaled::Call(new)
            }
            other => {
                let op = other.map_operands(|o| b.apply(&read(o, &values)));
                unscaled(b.emit(op))
            }
        };
        // A value used more than once is applied here, once for its uses.
        let value = match value {
            Scaled::Value { .. } if uses[v] > 1 && !rescaled_by_every_use(v) => {
                unscaled(b.apply(&value))
            }
            value => value,
        };
        values.push(value);
    }
    let outputs = function
        .outputs
        .iter()
        .map(|o| b.apply(&read(o, &values)))
        .collect();
    Function {
        body: b.body,
        outputs,
        ..function.clone()
    }
}

/// x·y: the scales multiply, a constant joins the scale.
fn product(b: &mut Builder, x: Scaled, y: Scaled) -> Scaled {
    match (x, y) {
        (Scaled::Constant(c), Scaled::Constant(d)) => Scaled::Constant(c.mul(&d)),
        (Scaled::Constant(c), Scaled::Value { base, scale })
        | (Scaled::Value { base, scale }, Scaled::Constant(c)) => Scaled::Value {
            base,
            scale: scale.mul(&c),
        },
        (Scaled::Value { base: p, scale: s }, Scaled::Value { base: q, scale: t }) => {
            Scaled::Value {
                base: b.emit(Op::Mul(p, q)),
                scale: s.mul(&t),
            }
        }
        _ => panic!("a call result used as a scalar"),
    }
}

/// x ± y at the scale of x: s·p ± t·q = s·(p ± (t/s)·q), and s·p ± k =
/// s·(p ± k/s); a value plus itself doubles its scale.
fn sum(b: &mut Builder, x: Scaled, y: Scaled, subtract: bool) -> Scaled {
    let combine = |b: &mut Builder, p: Operand, q: Operand| {
        b.emit(if subtract {
            Op::Sub(p, q)
        } else {
            Op::Add(p, q)
        })
    };
    match (x, y) {
        (Scaled::Value { base: p, scale: s }, Scaled::Value { base: q, scale: t }) => {
            if p == q && s == t {
                return if subtract {
                    Scaled::Constant(Radical::zero())
                } else {
                    Scaled::Value {
                        base: p,
                        scale: s.mul(&Radical::from_integer(2)),
                    }
                };
            }
            if s == t {
                return Scaled::Value {
                    base: combine(b, p, q),
                    scale: s,
                };
            }
            if s == t.neg() {
                let base = b.emit(if subtract {
                    Op::Add(p, q)
                } else {
                    Op::Sub(p, q)
                });
                return Scaled::Value { base, scale: s };
            }
            // The side at scale one stays as it is; otherwise q comes to p's scale.
            if s.is_one() || !t.is_one() {
                let q = b.apply(&Scaled::Value {
                    base: q,
                    scale: t.div(&s),
                });
                Scaled::Value {
                    base: combine(b, p, q),
                    scale: s,
                }
            } else {
                let p = b.apply(&Scaled::Value { base: p, scale: s });
                unscaled(combine(b, p, q))
            }
        }
        (Scaled::Value { base, scale }, Scaled::Constant(k)) if !scale.is_one() => Scaled::Value {
            base: combine(b, base, Operand::Const(k.div(&scale))),
            scale,
        },
        (x, y) => {
            let (p, q) = (b.apply(&x), b.apply(&y));
            unscaled(combine(b, p, q))
        }
    }
}
