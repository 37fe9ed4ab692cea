//! Orders a straight-line body so that fewer values are live at once, with
//! no operation added or removed: each operation moves down to just before
//! its first use, operands first, in the order the outputs need them. The
//! driver's compiler keeps the order it is given (docs/isa.md), so this is
//! the order the GPU runs. A function keeps its order unless the new one
//! holds fewer values live at once ([`function_max_live`], callees expanded).

use crate::ir::{Function, Module, Op, Operand, ValueId, function_max_live};

/// `function` reordered when that lowers its most live values, else as it is.
pub fn schedule(function: &Function, module: &Module) -> Function {
    let candidate = sink_to_uses(function);
    if function_max_live(&candidate, module) < function_max_live(function, module) {
        candidate
    } else {
        function.clone()
    }
}

/// The operations an operand reads.
fn source(operand: &Operand) -> Option<ValueId> {
    match operand {
        Operand::Value(v) | Operand::Element { call: v, .. } => Some(*v),
        Operand::Param { .. } | Operand::Const(_) => None,
    }
}

/// Every operation placed just before its first use, depth first from the
/// outputs in order, each operand's producer before the operation.
fn sink_to_uses(function: &Function) -> Function {
    let body = &function.body;
    let mut order: Vec<ValueId> = Vec::with_capacity(body.len());
    let mut placed = vec![false; body.len()];
    // An explicit stack: chains of sums run thousands of operations deep.
    let mut stack: Vec<(ValueId, bool)> = Vec::new();
    let roots = function.outputs.iter().filter_map(source);
    for root in roots {
        stack.push((root, false));
        while let Some((v, operands_done)) = stack.pop() {
            if placed[v] {
                continue;
            }
            if operands_done {
                placed[v] = true;
                order.push(v);
                continue;
            }
            stack.push((v, true));
            // Pushed in reverse, so that the first operand is placed first.
            let operands: Vec<ValueId> =
                body[v].operands().into_iter().filter_map(source).collect();
            for &o in operands.iter().rev() {
                if !placed[o] {
                    stack.push((o, false));
                }
            }
        }
    }
    // What no output reaches (dead code, which DCE has removed) keeps its place after.
    order.extend((0..body.len()).filter(|&v| !placed[v]));
    let mut new_id = vec![0; body.len()];
    for (new, &old) in order.iter().enumerate() {
        new_id[old] = new;
    }
    let renumber = |o: &Operand| match o {
        Operand::Value(v) => Operand::Value(new_id[*v]),
        Operand::Element { call, component } => Operand::Element {
            call: new_id[*call],
            component: *component,
        },
        other => other.clone(),
    };
    Function {
        body: order
            .iter()
            .map(|&old| body[old].map_operands(renumber))
            .collect::<Vec<Op>>(),
        outputs: function.outputs.iter().map(renumber).collect(),
        ..function.clone()
    }
}
