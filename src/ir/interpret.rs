use std::collections::HashMap;
use std::fmt;

use super::{Module, NativeEval, Op, Operand};

/// Why a function could not be run.
#[derive(Debug, PartialEq, Eq)]
pub struct InterpretError(pub String);

impl fmt::Display for InterpretError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// Runs the functions of a module in f64, for tests and references.
/// Constants are rounded to f64 once, when the interpreter is made.
pub struct Interpreter {
    functions: HashMap<String, Compiled>,
    natives: HashMap<String, NativeEval>,
}

struct Compiled {
    shapes: Vec<usize>,
    body: Vec<Step>,
    outputs: Vec<Source>,
}

#[derive(Clone, Copy)]
enum Source {
    Param(usize, usize),
    Const(f64),
    Value(usize),
    Element(usize, usize),
}

enum Step {
    Add(Source, Source),
    Sub(Source, Source),
    Mul(Source, Source),
    Div(Source, Source),
    Fma(Source, Source, Source),
    Linear(Vec<(f64, Source)>),
    Call(String, Vec<Vec<Source>>),
}

impl Interpreter {
    pub fn new(module: &Module) -> Self {
        let mut constants = HashMap::new();
        let mut source = |o: &Operand| match o {
            Operand::Param { param, component } => Source::Param(*param, *component),
            Operand::Const(c) => {
                Source::Const(*constants.entry(c.clone()).or_insert_with(|| c.to_f64()))
            }
            Operand::Value(v) => Source::Value(*v),
            Operand::Element { call, component } => Source::Element(*call, *component),
        };
        let mut functions = HashMap::new();
        for function in &module.functions {
            let body = function
                .body
                .iter()
                .map(|op| match op {
                    Op::Add(a, b) => Step::Add(source(a), source(b)),
                    Op::Sub(a, b) => Step::Sub(source(a), source(b)),
                    Op::Mul(a, b) => Step::Mul(source(a), source(b)),
                    Op::Div(a, b) => Step::Div(source(a), source(b)),
                    Op::Fma(a, b, c) => Step::Fma(source(a), source(b), source(c)),
                    Op::Linear(terms) => {
                        Step::Linear(terms.iter().map(|(c, x)| (c.to_f64(), source(x))).collect())
                    }
                    Op::Call { callee, args } => Step::Call(
                        callee.clone(),
                        args.iter()
                            .map(|arg| arg.iter().map(&mut source).collect())
                            .collect(),
                    ),
                })
                .collect();
            let outputs = function.outputs.iter().map(&mut source).collect();
            let shapes = function.params.iter().map(|p| p.ty.components()).collect();
            functions.insert(
                function.name.clone(),
                Compiled {
                    shapes,
                    body,
                    outputs,
                },
            );
        }
        let natives = module
            .natives
            .iter()
            .map(|n| (n.name.clone(), n.eval))
            .collect();
        Interpreter { functions, natives }
    }

    /// Runs `name`; `args` holds the components of each parameter.
    pub fn run(&self, name: &str, args: &[Vec<f64>]) -> Result<Vec<f64>, InterpretError> {
        if let Some(native) = self.natives.get(name) {
            return Ok(native(args));
        }
        let function = self
            .functions
            .get(name)
            .ok_or_else(|| InterpretError(format!("no function named {name}")))?;
        let shapes: Vec<usize> = args.iter().map(Vec::len).collect();
        if shapes != function.shapes {
            return Err(InterpretError(format!(
                "{name} takes parameters of sizes {:?}, got {shapes:?}",
                function.shapes
            )));
        }
        let mut scalars = vec![0.0f64; function.body.len()];
        let mut aggregates: Vec<Vec<f64>> = vec![Vec::new(); function.body.len()];
        let read = |s: Source, scalars: &[f64], aggregates: &[Vec<f64>]| match s {
            Source::Param(p, c) => args[p][c],
            Source::Const(v) => v,
            Source::Value(v) => scalars[v],
            Source::Element(call, c) => aggregates[call][c],
        };
        for (id, step) in function.body.iter().enumerate() {
            let r = |s: &Source| read(*s, &scalars, &aggregates);
            match step {
                Step::Add(a, b) => scalars[id] = r(a) + r(b),
                Step::Sub(a, b) => scalars[id] = r(a) - r(b),
                Step::Mul(a, b) => scalars[id] = r(a) * r(b),
                Step::Div(a, b) => scalars[id] = r(a) / r(b),
                Step::Fma(a, b, c) => scalars[id] = r(a).mul_add(r(b), r(c)),
                Step::Linear(terms) => scalars[id] = terms.iter().map(|(c, x)| c * r(x)).sum(),
                Step::Call(callee, call_args) => {
                    let values: Vec<Vec<f64>> = call_args
                        .iter()
                        .map(|arg| arg.iter().map(r).collect())
                        .collect();
                    aggregates[id] = self.run(callee, &values)?;
                }
            }
        }
        Ok(function
            .outputs
            .iter()
            .map(|s| read(*s, &scalars, &aggregates))
            .collect())
    }
}
