use crate::exact::Radical;
use crate::ir::{Op, Operand};

use super::rewrite::Rewriter;

/// A value and whether it enters the sum negated.
type Signed = (bool, Operand);

/// Lowers Σ c·x to binary operations. Terms whose coefficients are equal up
/// to sign share one multiply: c·a − c·b → c·(a − b). Coefficients ±1 need
/// no multiply, and signs become subtractions.
pub fn lower_linear(rw: &mut Rewriter, op: Op) -> Operand {
    let Op::Linear(terms) = op else {
        return rw.emit(op);
    };
    // Groups by |c| in first-appearance order, so output is deterministic.
    let mut groups: Vec<(Radical, Vec<Signed>)> = Vec::new();
    let mut constants: Vec<Signed> = Vec::new();
    for (c, x) in terms {
        let negative = c.signum() < 0;
        if x.constant().is_some_and(Radical::is_one) {
            constants.push((negative, Operand::Const(c.abs())));
            continue;
        }
        let magnitude = c.abs();
        match groups.iter_mut().find(|(g, _)| *g == magnitude) {
            Some((_, members)) => members.push((negative, x)),
            None => groups.push((magnitude, vec![(negative, x)])),
        }
    }
    let mut parts: Vec<Signed> = Vec::new();
    for (magnitude, members) in groups {
        let (negative, inner) = signed_sum(rw, members);
        let scaled = if magnitude.is_one() {
            inner
        } else {
            rw.emit(Op::Mul(inner, Operand::Const(magnitude)))
        };
        parts.push((negative, scaled));
    }
    parts.extend(constants);
    let (negative, total) = signed_sum(rw, parts);
    if negative {
        rw.emit(Op::Mul(total, Operand::Const(Radical::from_integer(-1))))
    } else {
        total
    }
}

/// Adds signed values, starting from a positive one so that only the
/// result's overall sign may remain: returns (negated, |sum|).
fn signed_sum(rw: &mut Rewriter, mut members: Vec<Signed>) -> Signed {
    let flip = members.iter().all(|(negative, _)| *negative);
    if flip {
        members
            .iter_mut()
            .for_each(|(negative, _)| *negative = false);
    }
    let first = members
        .iter()
        .position(|(negative, _)| !negative)
        .expect("a positive member");
    let (_, mut acc) = members.remove(first);
    for (negative, x) in members {
        acc = rw.emit(if negative {
            Op::Sub(acc, x)
        } else {
            Op::Add(acc, x)
        });
    }
    (flip, acc)
}
