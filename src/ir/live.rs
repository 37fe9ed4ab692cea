//! Register pressure on the IR: the most scalar values live at once while a
//! function runs, its callees expanded where they are called, as a driver's
//! compiler sees the code once it has inlined everything.
//!
//! Parameters are live from the start (a batch kernel loads its record
//! first) to their last use, and the outputs to the end. A value computed
//! from constants alone is folded by any compiler and takes no register; a
//! native's internals count as its arguments and results.

use std::collections::HashMap;

use super::{Function, FunctionId, Module, Op, Operand};

/// One scalar of the expanded program: `None` for one the compiler folds.
type Scalar = Option<usize>;

struct Trace {
    /// For each position, the scalars it defines and uses.
    steps: Vec<(Vec<usize>, Vec<usize>)>,
    next: usize,
}

impl Trace {
    fn fresh(&mut self) -> usize {
        self.next += 1;
        self.next - 1
    }

    /// Expands `id` called with `args` (one scalar per parameter
    /// component) and returns its outputs.
    fn expand(&mut self, module: &Module, id: FunctionId, args: &[Vec<Scalar>]) -> Vec<Scalar> {
        let used = |args: &[Vec<Scalar>]| args.iter().flatten().flatten().copied().collect();
        let Some(function) = module.function(id) else {
            let (_, result) = module.signature(id).expect("the callee is in the module");
            let varying = args.iter().flatten().any(Option::is_some);
            let outputs: Vec<Scalar> = (0..result.components())
                .map(|_| varying.then(|| self.fresh()))
                .collect();
            self.steps
                .push((outputs.iter().flatten().copied().collect(), used(args)));
            return outputs;
        };
        self.expand_function(module, function, args)
    }

    /// Expands `function`'s body called with `args`.
    fn expand_function(
        &mut self,
        module: &Module,
        function: &Function,
        args: &[Vec<Scalar>],
    ) -> Vec<Scalar> {
        let mut values: Vec<Scalar> = Vec::with_capacity(function.body.len());
        let mut results: HashMap<usize, Vec<Scalar>> = HashMap::new();
        let scalar = |o: &Operand, values: &[Scalar], results: &HashMap<usize, Vec<Scalar>>| match o
        {
            Operand::Param { param, component } => args[*param][*component],
            Operand::Const(_) => None,
            Operand::Value(v) => values[*v],
            Operand::Element { call, component } => results[call][*component],
        };
        for (at, op) in function.body.iter().enumerate() {
            match op {
                Op::Call {
                    callee,
                    args: call_args,
                } => {
                    let call_args: Vec<Vec<Scalar>> = call_args
                        .iter()
                        .map(|arg| arg.iter().map(|o| scalar(o, &values, &results)).collect())
                        .collect();
                    let outputs = self.expand(module, *callee, &call_args);
                    results.insert(at, outputs);
                    values.push(None);
                }
                op => {
                    let operands: Vec<usize> = op
                        .operands()
                        .into_iter()
                        .filter_map(|o| scalar(o, &values, &results))
                        .collect();
                    let defined = (!operands.is_empty()).then(|| self.fresh());
                    self.steps.push((defined.into_iter().collect(), operands));
                    values.push(defined);
                }
            }
        }
        function
            .outputs
            .iter()
            .map(|o| scalar(o, &values, &results))
            .collect()
    }
}

/// The most scalar values live at once in `id` of `module`, callees
/// expanded, with its parameters loaded first and its outputs kept to the end.
pub fn max_live(module: &Module, id: FunctionId) -> usize {
    let function = module.function(id);
    match function {
        Some(function) => function_max_live(function, module),
        // A native: its arguments and results.
        None => {
            let (params, result) = module.signature(id).expect("the function is in the module");
            params.iter().map(|p| p.ty().components()).sum::<usize>() + result.components()
        }
    }
}

/// [`max_live`] of `function`, whose callees are in `module` (it need not
/// be there itself: a pass measures the candidates it weighs).
pub fn function_max_live(function: &Function, module: &Module) -> usize {
    let params = &function.params;
    let mut trace = Trace {
        steps: Vec::new(),
        next: 0,
    };
    let args: Vec<Vec<Scalar>> = params
        .iter()
        .map(|p| {
            (0..p.ty().components())
                .map(|_| Some(trace.fresh()))
                .collect()
        })
        .collect();
    let inputs = trace.next;
    let outputs = trace.expand_function(module, function, &args);
    // Where each scalar is last used: the end for an output. A parameter
    // never used is never loaded; a value never used dies where it is made.
    let end = trace.steps.len();
    let mut last: Vec<Option<usize>> = vec![None; trace.next];
    for (at, (defined, used)) in trace.steps.iter().enumerate() {
        for &d in defined {
            last[d] = Some(at);
        }
        for &u in used {
            last[u] = Some(at);
        }
    }
    for o in outputs.into_iter().flatten() {
        last[o] = Some(end);
    }
    let mut dying = vec![0usize; end + 1];
    for &at in last.iter().flatten() {
        dying[at] += 1;
    }
    let mut live = last[..inputs].iter().flatten().count();
    let mut most = live;
    for (at, (defined, _)) in trace.steps.iter().enumerate() {
        live += defined.len();
        most = most.max(live);
        live -= dying[at];
    }
    most
}
