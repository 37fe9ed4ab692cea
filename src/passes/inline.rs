//! Inlining: calls to functions of the module replaced by the callee's
//! body, so that CSE sees across what were separate calls (the RGB forms
//! compute their channel-independent work once this way) and folding sees
//! a callee's constant arguments. Calls to natives stay.

use crate::ir::{Function, FunctionId, Module, Op, Operand};

/// Whether to inline a call to a function of the module, given its arguments.
pub type Selection<'a> = &'a (dyn Fn(FunctionId, &[Vec<Operand>]) -> bool + Sync);

/// `function` with its calls, and theirs, inlined from `module`.
pub fn inline(function: &Function, module: &Module) -> Function {
    inline_where(function, module, &|_, _| true)
}

/// `function` with the calls that `select` picks inlined from `module`,
/// and the calls in their bodies that it picks once their arguments are bound.
pub fn inline_where(function: &Function, module: &Module, select: Selection) -> Function {
    let args = function.param_operands();
    let mut body = Vec::new();
    let outputs = expand(&mut body, function, &args, module, select);
    Function {
        body,
        outputs,
        ..function.clone()
    }
}

/// Appends `f`'s body to `body` with its parameters bound to `args`, and
/// returns its outputs there.
fn expand(
    body: &mut Vec<Op>,
    f: &Function,
    args: &[Vec<Operand>],
    module: &Module,
    select: Selection,
) -> Vec<Operand> {
    // What each operation of `f` became: its value, or its call's components.
    let mut mapped: Vec<Vec<Operand>> = Vec::with_capacity(f.body.len());
    let map = |o: &Operand, mapped: &[Vec<Operand>]| match o {
        Operand::Param { param, component } => args[*param][*component].clone(),
        Operand::Value(v) => mapped[*v][0].clone(),
        Operand::Element { call, component } => mapped[*call][*component].clone(),
        constant => constant.clone(),
    };
    for op in &f.body {
        let result = match op {
            Op::Call { callee, args } => {
                let args: Vec<Vec<Operand>> = args
                    .iter()
                    .map(|arg| arg.iter().map(|o| map(o, &mapped)).collect())
                    .collect();
                match module.function(*callee) {
                    Some(function) if select(*callee, &args) => {
                        expand(body, function, &args, module, select)
                    }
                    _ => {
                        let (_, result) =
                            module.signature(*callee).expect("a callee of the module");
                        body.push(Op::Call {
                            callee: *callee,
                            args,
                        });
                        let call = body.len() - 1;
                        (0..result.components())
                            .map(|component| Operand::Element { call, component })
                            .collect()
                    }
                }
            }
            arithmetic => {
                body.push(arithmetic.map_operands(|o| map(o, &mapped)));
                vec![Operand::Value(body.len() - 1)]
            }
        };
        mapped.push(result);
    }
    f.outputs.iter().map(|o| map(o, &mapped)).collect()
}
