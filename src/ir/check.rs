//! The IR's well-formedness, checked after every pass when
//! [`crate::checks::enabled`]: a broken function fails at the pass that
//! broke it, not later in `emit` or `count`.

use std::collections::HashSet;

use crate::error::{Error, Result};

use super::{Function, FunctionId, Module, Op, Operand, Param, Ty};

/// What a call site needs of its callee: parameters and result.
pub type Signature<'a> = (&'a [Param], Ty);

/// Checks `module`: ids are unique, every callee comes before its callers,
/// and every function is well formed.
pub fn check_module(module: &Module) -> Result<()> {
    let mut seen: HashSet<FunctionId> = module.natives.iter().map(|n| n.id).collect();
    if seen.len() != module.natives.len() {
        return Err(Error::internal("IR check: a native appears twice"));
    }
    for function in &module.functions {
        check_function(function, &|callee| {
            if !seen.contains(&callee) {
                return None;
            }
            module.signature(callee)
        })?;
        if !seen.insert(function.id) {
            return Err(Error::internal(format!(
                "IR check: {} appears twice",
                function.id
            )));
        }
    }
    Ok(())
}

/// Checks one function against the signatures `callee` knows: every
/// operand refers to a parameter component, a constant, or a value defined
/// before it; every call passes each parameter its number of components;
/// the outputs fill the result.
pub fn check_function<'a>(
    function: &Function,
    callee: &dyn Fn(FunctionId) -> Option<Signature<'a>>,
) -> Result<()> {
    let fail = |at: String, what: String| {
        Err(Error::internal(format!(
            "IR check: {} at {at}: {what}",
            function.id
        )))
    };
    let mut results: Vec<Option<Ty>> = Vec::with_capacity(function.body.len());
    for (position, op) in function.body.iter().enumerate() {
        let at = || format!("v{position}");
        for operand in op.operands() {
            if let Err(what) = check_operand(function, &results, operand) {
                return fail(at(), what);
            }
        }
        let result = match op {
            Op::Call { callee: id, args } => {
                let Some((params, result)) = callee(*id) else {
                    return fail(at(), format!("calls {id}, which is not defined before it"));
                };
                if args.len() != params.len() {
                    return fail(
                        at(),
                        format!(
                            "calls {id} with {} arguments, not {}",
                            args.len(),
                            params.len()
                        ),
                    );
                }
                for (arg, param) in args.iter().zip(params) {
                    if arg.len() != param.ty().components() {
                        return fail(
                            at(),
                            format!(
                                "passes {} components to {id}'s {} of {}",
                                arg.len(),
                                param.name,
                                param.ty().components()
                            ),
                        );
                    }
                }
                Some(result)
            }
            _ => None,
        };
        results.push(result);
    }
    if function.outputs.len() != function.result.components() {
        return fail(
            "the result".to_string(),
            format!(
                "{} outputs for a result of {} components",
                function.outputs.len(),
                function.result.components()
            ),
        );
    }
    for operand in &function.outputs {
        if let Err(what) = check_operand(function, &results, operand) {
            return fail("the result".to_string(), what);
        }
    }
    Ok(())
}

/// `Ok` when `operand` is defined, given the call results so far.
fn check_operand(
    function: &Function,
    results: &[Option<Ty>],
    operand: &Operand,
) -> std::result::Result<(), String> {
    match *operand {
        Operand::Const(_) => Ok(()),
        Operand::Param { param, component } => match function.params.get(param) {
            Some(p) if component < p.ty().components() => Ok(()),
            Some(p) => Err(format!("component {component} of parameter {}", p.name)),
            None => Err(format!("parameter {param} of {}", function.params.len())),
        },
        Operand::Value(value) => match results.get(value) {
            Some(None) => Ok(()),
            Some(Some(_)) => Err(format!("v{value} is a call, read as a scalar")),
            None => Err(format!("v{value} is read before it is defined")),
        },
        Operand::Element { call, component } => match results.get(call) {
            Some(Some(ty)) if component < ty.components() => Ok(()),
            Some(Some(_)) => Err(format!("component {component} of the call v{call}")),
            Some(None) => Err(format!("v{call} is not a call")),
            None => Err(format!("v{call} is read before it is defined")),
        },
    }
}
