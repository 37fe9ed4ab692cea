use std::collections::HashMap;

use crate::ir::{Function, Op, Operand, Param, Role, Ty, ValueId};

/// Splits a function longer than `max_ops` operations into consecutive
/// parts, so that no emitted function is long (naga's WGSL parser is
/// quadratic in the length of one function). Values that cross a cut are
/// passed on in one array. Arithmetic is unchanged: the parts hold exactly
/// the operations of the original, and the original becomes a chain of calls.
///
/// Returns the parts, then the rewritten function.
pub fn split(function: &Function, max_ops: usize) -> Vec<Function> {
    assert!(max_ops > 0);
    let n = function.body.len();
    if n <= max_ops {
        return vec![function.clone()];
    }
    // The last position that reads each crossing value; outputs read at n.
    let mut last_use: HashMap<Operand, usize> = HashMap::new();
    for (position, op) in function.body.iter().enumerate() {
        for o in op.operands() {
            if is_local(o) {
                last_use.insert(o.clone(), position);
            }
        }
    }
    for o in function.outputs.iter().filter(|o| is_local(o)) {
        last_use.insert(o.clone(), n);
    }
    let cuts: Vec<usize> = (0..n).step_by(max_ops).chain([n]).collect();
    let crossing = |cut: usize| -> Vec<Operand> {
        let mut live: Vec<Operand> = last_use
            .iter()
            .filter(|(o, last)| defined_at(o) < cut && **last >= cut)
            .map(|(o, _)| o.clone())
            .collect();
        live.sort();
        live
    };
    let mut parts = Vec::new();
    let mut outer_body: Vec<Op> = Vec::new();
    let outer_args = function.param_operands();
    let mut live_in: Vec<Operand> = Vec::new();
    for (index, window) in cuts.windows(2).enumerate() {
        let (start, end) = (window[0], window[1]);
        let last = end == n;
        let live_out = if last {
            function.outputs.clone()
        } else {
            crossing(end)
        };
        let part = extract(function, index, start, end, &live_in, &live_out);
        let mut args = outer_args.clone();
        if !live_in.is_empty() {
            let previous = outer_body.len() - 1;
            args.push(
                (0..live_in.len())
                    .map(|component| Operand::Element {
                        call: previous,
                        component,
                    })
                    .collect(),
            );
        }
        outer_body.push(Op::Call {
            callee: part.id,
            args,
        });
        parts.push(part);
        live_in = live_out;
    }
    let final_call = outer_body.len() - 1;
    let outputs = (0..function.outputs.len())
        .map(|component| Operand::Element {
            call: final_call,
            component,
        })
        .collect();
    parts.push(Function {
        body: outer_body,
        outputs,
        ..function.clone()
    });
    parts
}

fn is_local(o: &Operand) -> bool {
    matches!(o, Operand::Value(_) | Operand::Element { .. })
}

fn defined_at(o: &Operand) -> ValueId {
    match o {
        Operand::Value(v) | Operand::Element { call: v, .. } => *v,
        _ => 0,
    }
}

/// The operations start..end as a function of the original parameters and
/// the values `live_in`, returning `live_out`.
fn extract(
    function: &Function,
    index: usize,
    start: usize,
    end: usize,
    live_in: &[Operand],
    live_out: &[Operand],
) -> Function {
    let mut params = function.params.clone();
    let carried = params.len();
    if !live_in.is_empty() {
        params.push(Param {
            name: "carried".to_string(),
            role: Role::Carried {
                count: live_in.len(),
            },
        });
    }
    let position: HashMap<&Operand, usize> =
        live_in.iter().enumerate().map(|(i, o)| (o, i)).collect();
    let local = |o: &Operand| -> Operand {
        if let Some(&component) = position.get(o) {
            return Operand::Param {
                param: carried,
                component,
            };
        }
        match o {
            Operand::Value(v) => Operand::Value(v - start),
            Operand::Element { call, component } => Operand::Element {
                call: call - start,
                component: *component,
            },
            other => other.clone(),
        }
    };
    let body = function.body[start..end]
        .iter()
        .map(|op| op.map_operands(&local))
        .collect();
    Function {
        id: function.id.part(index as u32),
        doc: format!("Part {index} of {}.", function.id),
        params,
        result: Ty::Array(live_out.len()),
        body,
        outputs: live_out.iter().map(&local).collect(),
    }
}
