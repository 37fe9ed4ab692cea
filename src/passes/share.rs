//! Sharing a constant factor between scaled products: c·(a·b) and
//! ±c·(a·d) become (c·a)·b and ±(c·a)·d, so that c·a is made once and a
//! group of g products costs g + 1 operations instead of 2g. Signs go to
//! the sums that use the products. The constants are compared exactly.

use std::collections::HashMap;

use crate::exact::Radical;
use crate::ir::{Function, Op, Operand, ValueId};

use super::rewrite::rewrite_indexed;

/// `scale·(factors[0]·factors[1])` at `value`, its inner product used by
/// nothing else.
struct ScaledProduct {
    value: ValueId,
    factors: [Operand; 2],
    negative: bool,
}

/// How one scaled product is rewritten: `shared`'s factor times the other
/// factor (`factors[other]`), negated if its scale was negative.
#[derive(Clone, Copy)]
struct Rewrite {
    shared: usize,
    other: usize,
    negative: bool,
}

/// `function` with constant factors shared as the module doc says, or
/// `None` when no two scaled products share a factor; the caller pushes
/// the signs and keeps the result where it has fewer operations.
pub fn share_scaled_factors(function: &Function) -> Option<Function> {
    let mut uses = vec![0usize; function.body.len()];
    let operands = function.body.iter().flat_map(Op::operands);
    for o in operands.chain(&function.outputs) {
        if let Operand::Value(v) | Operand::Element { call: v, .. } = o {
            uses[*v] += 1;
        }
    }
    // Scaled products by the magnitude of their scale, in order of first use.
    let mut groups: Vec<(Radical, Vec<ScaledProduct>)> = Vec::new();
    for (value, op) in function.body.iter().enumerate() {
        let (Op::Mul(Operand::Value(inner), Operand::Const(scale))
        | Op::Mul(Operand::Const(scale), Operand::Value(inner))) = op
        else {
            continue;
        };
        let Op::Mul(a, b) = &function.body[*inner] else {
            continue;
        };
        if uses[*inner] != 1 || a.constant().is_some() || b.constant().is_some() {
            continue;
        }
        let magnitude = scale.abs();
        if magnitude.is_one() || magnitude.is_zero() {
            continue;
        }
        let product = ScaledProduct {
            value,
            factors: [a.clone(), b.clone()],
            negative: scale.signum() < 0,
        };
        match groups.iter_mut().find(|(m, _)| *m == magnitude) {
            Some((_, members)) => members.push(product),
            None => groups.push((magnitude, vec![product])),
        }
    }
    // Greedily, the factor most products of a group share, while two do.
    let mut shared: Vec<Radical> = Vec::new();
    let mut plan: HashMap<ValueId, Rewrite> = HashMap::new();
    for (magnitude, mut open) in groups {
        loop {
            let mut counts: Vec<(&Operand, usize)> = Vec::new();
            for product in &open {
                let [a, b] = &product.factors;
                for factor in if a == b { vec![a] } else { vec![a, b] } {
                    match counts.iter_mut().find(|(f, _)| *f == factor) {
                        Some((_, n)) => *n += 1,
                        None => counts.push((factor, 1)),
                    }
                }
            }
            // The most shared factor, the first on a tie.
            let Some(best) = counts
                .iter()
                .enumerate()
                .max_by_key(|&(at, &(_, n))| (n, std::cmp::Reverse(at)))
                .filter(|(_, (_, n))| *n >= 2)
                .map(|(_, (f, _))| (*f).clone())
            else {
                break;
            };
            let index = shared.len();
            shared.push(magnitude.clone());
            open.retain(|product| {
                let Some(position) = product.factors.iter().position(|f| *f == best) else {
                    return true;
                };
                let rewrite = Rewrite {
                    shared: index,
                    other: 1 - position,
                    negative: product.negative,
                };
                plan.insert(product.value, rewrite);
                false
            });
        }
    }
    if plan.is_empty() {
        return None;
    }
    let mut made: Vec<Option<Operand>> = vec![None; shared.len()];
    Some(rewrite_indexed(
        function,
        &vec![true; function.body.len()],
        |rw, id, op| {
            let Some(rewrite) = plan.get(&id).copied() else {
                return rw.emit(op);
            };
            let (Op::Mul(Operand::Value(inner), _) | Op::Mul(_, Operand::Value(inner))) = &op
            else {
                unreachable!("a planned value is a scaled product");
            };
            let Op::Mul(a, b) = rw.op(*inner).clone() else {
                unreachable!("the inner product is copied as it was");
            };
            let factors = [a, b];
            let factor = made[rewrite.shared].get_or_insert_with(|| {
                let magnitude = Operand::Const(shared[rewrite.shared].clone());
                rw.emit(Op::Mul(factors[1 - rewrite.other].clone(), magnitude))
            });
            let product = rw.emit(Op::Mul(factor.clone(), factors[rewrite.other].clone()));
            if rewrite.negative {
                rw.emit(Op::Mul(product, Operand::Const(Radical::from_integer(-1))))
            } else {
                product
            }
        },
    ))
}
