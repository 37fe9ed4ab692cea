//! Pushing signs outward: x·(−1) factors move through products and
//! differences until a sum or difference absorbs them (a + (−b) = a − b,
//! −(a − b) = b − a), so that the zxzxz rotation's ±1 entries cost nothing.

use crate::exact::Radical;
use crate::ir::{Function, Op, Operand};

use super::rewrite::{Rewriter, rewrite};
use super::{arithmetic, negated, scaled_by_constant, simplify};

/// One forward pass; its result is kept only where it has fewer operations.
pub fn push_negations(function: &Function) -> Function {
    let has_negation = function.body.iter().any(|op| {
        matches!(op, Op::Mul(_, Operand::Const(c)) | Op::Mul(Operand::Const(c), _) if c.is_minus_one())
    });
    if !has_negation {
        return function.clone();
    }
    let pushed = super::eliminate_dead_code(&rewrite(function, push));
    if arithmetic(&pushed) < arithmetic(function) {
        pushed
    } else {
        function.clone()
    }
}

fn push(rw: &mut Rewriter, op: Op) -> Operand {
    let quotient = matches!(op, Op::Div(..));
    match op {
        Op::Mul(x, Operand::Const(c)) | Op::Mul(Operand::Const(c), x) if c.is_minus_one() => {
            negate(rw, x)
        }
        Op::Mul(a, b) | Op::Div(a, b) => {
            let (x, negative_x) = strip(rw, a);
            let (y, negative_y) = strip(rw, b);
            let magnitude = if quotient {
                simplify(rw, Op::Div(x, y))
            } else {
                simplify(rw, Op::Mul(x, y))
            };
            signed(rw, magnitude, negative_x != negative_y)
        }
        Op::Add(a, b) if is_negation(rw, &a) && is_negation(rw, &b) => {
            let ((x, _), (y, _)) = (strip(rw, a), strip(rw, b));
            let sum = simplify(rw, Op::Add(x, y));
            negate(rw, sum)
        }
        Op::Sub(a, b) if is_negation(rw, &a) => {
            // −x − b = −(x + b); −x − (−y) = y − x.
            let (x, _) = strip(rw, a);
            match strip(rw, b) {
                (y, true) => simplify(rw, Op::Sub(y, x)),
                (y, false) => {
                    let sum = simplify(rw, Op::Add(x, y));
                    negate(rw, sum)
                }
            }
        }
        other => simplify(rw, other),
    }
}

/// Whether `o` is a value x·(−1).
fn is_negation(rw: &Rewriter, o: &Operand) -> bool {
    negated(rw, o).is_some()
}

/// (x, true) for o = x·(−1), else (o, false).
fn strip(rw: &Rewriter, o: Operand) -> (Operand, bool) {
    match negated(rw, &o) {
        Some(x) => (x, true),
        None => (o, false),
    }
}

fn signed(rw: &mut Rewriter, o: Operand, negative: bool) -> Operand {
    if negative { negate(rw, o) } else { o }
}

/// −o, as cheaply as its definition allows.
fn negate(rw: &mut Rewriter, o: Operand) -> Operand {
    if let Some(c) = o.constant() {
        return Operand::Const(c.neg());
    }
    // −(x·c) = x·(−c), which is x itself for c = −1.
    if let Some((x, c)) = scaled_by_constant(rw, &o) {
        return simplify(rw, Op::Mul(x, Operand::Const(c.neg())));
    }
    if let Operand::Value(v) = o {
        match rw.op(v).clone() {
            Op::Sub(a, b) => return simplify(rw, Op::Sub(b, a)),
            // −(x·c + b) = x·(−c) − b.
            Op::Add(a, b) => {
                for (scaled, other) in [(a.clone(), b.clone()), (b, a)] {
                    if scaled_by_constant(rw, &scaled).is_some() {
                        let flipped = negate(rw, scaled);
                        return simplify(rw, Op::Sub(flipped, other));
                    }
                }
            }
            _ => {}
        }
    }
    rw.emit(Op::Mul(o, Operand::Const(Radical::from_integer(-1))))
}
