//! The f64 interpreter of a module's functions, in plain f64, in f64 that
//! folds products with an exact zero, and in the bounded-error model
//! (`bounded`).

mod bounded;

pub use bounded::Bounded;

use std::collections::HashMap;

use num_rational::BigRational;

use super::{Builtin, FunctionId, Module, Op, Operand};
use crate::error::Error;
use crate::exact::Radical;

/// Runs the functions of a module in f64, for tests and references.
/// Constants are rounded to f64 once, when the interpreter is made.
pub struct Interpreter {
    functions: HashMap<FunctionId, Compiled>,
    natives: HashMap<FunctionId, CompiledNative>,
}

/// Extra roundings allowed to every output of a native, beyond its counted
/// operations: WGSL lets `inverseSqrt` and `sqrt` err by 2 ULP, up to 4u.
pub const NATIVE_BUILTIN_ROUNDINGS: u32 = 4;

struct Compiled {
    shapes: Vec<usize>,
    body: Vec<Step>,
    outputs: Vec<Source>,
}

struct CompiledNative {
    eval: fn(&[Vec<f64>]) -> Vec<f64>,
    roundings: u32,
}

#[derive(Clone, Copy)]
struct Constant {
    value: f64,
    exact_in_f32: bool,
}

#[derive(Clone, Copy)]
enum Source {
    Param(usize, usize),
    Const(Constant),
    Value(usize),
    Element(usize, usize),
}

enum Step {
    Add(Source, Source),
    Sub(Source, Source),
    Mul(Source, Source),
    Div(Source, Source),
    Fma(Source, Source, Source),
    Fms(Source, Source, Source),
    Fnma(Source, Source, Source),
    Linear(Vec<(Constant, Source)>),
    Builtin(Builtin, Vec<Source>),
    Call(FunctionId, Vec<Vec<Source>>),
}

/// The arithmetic an interpretation runs in.
trait Number: Copy + Default {
    fn input(value: f64) -> Self;
    fn constant(c: Constant) -> Self;
    fn add(self, other: Self) -> Self;
    fn sub(self, other: Self) -> Self;
    fn mul(self, other: Self) -> Self;
    fn div(self, other: Self) -> Self;
    fn fma(self, b: Self, c: Self) -> Self;
    fn neg(self) -> Self;
    fn builtin(builtin: Builtin, args: &[Self]) -> Self;
    fn value(self) -> f64;
    /// The outputs of a native from its f64 `outputs` on these `inputs`.
    fn native(inputs: &[Vec<Self>], outputs: Vec<f64>, roundings: u32) -> Vec<Self>;
}

impl Number for f64 {
    fn input(value: f64) -> Self {
        value
    }
    fn constant(c: Constant) -> Self {
        c.value
    }
    fn add(self, other: Self) -> Self {
        self + other
    }
    fn sub(self, other: Self) -> Self {
        self - other
    }
    fn mul(self, other: Self) -> Self {
        self * other
    }
    fn div(self, other: Self) -> Self {
        self / other
    }
    fn fma(self, b: Self, c: Self) -> Self {
        self.mul_add(b, c)
    }
    fn neg(self) -> Self {
        -self
    }
    fn builtin(builtin: Builtin, args: &[Self]) -> Self {
        apply_builtin(builtin, args)
    }
    fn value(self) -> f64 {
        self
    }
    fn native(_: &[Vec<Self>], outputs: Vec<f64>, _: u32) -> Vec<Self> {
        outputs
    }
}

/// f64 arithmetic in which a product with an exact zero is zero, even when
/// the other factor is NaN or infinite.
#[derive(Clone, Copy, Default)]
struct ZeroFolding(f64);

impl ZeroFolding {
    fn product(self, other: Self) -> f64 {
        if self.0 == 0.0 || other.0 == 0.0 {
            0.0
        } else {
            self.0 * other.0
        }
    }
}

impl Number for ZeroFolding {
    fn input(value: f64) -> Self {
        ZeroFolding(value)
    }
    fn constant(c: Constant) -> Self {
        ZeroFolding(c.value)
    }
    fn add(self, other: Self) -> Self {
        ZeroFolding(self.0 + other.0)
    }
    fn sub(self, other: Self) -> Self {
        ZeroFolding(self.0 - other.0)
    }
    fn mul(self, other: Self) -> Self {
        ZeroFolding(self.product(other))
    }
    fn div(self, other: Self) -> Self {
        ZeroFolding(self.0 / other.0)
    }
    fn fma(self, b: Self, c: Self) -> Self {
        ZeroFolding(self.product(b) + c.0)
    }
    fn neg(self) -> Self {
        ZeroFolding(-self.0)
    }
    fn builtin(builtin: Builtin, args: &[Self]) -> Self {
        let values: Vec<f64> = args.iter().map(|x| x.0).collect();
        ZeroFolding(apply_builtin(builtin, &values))
    }
    fn value(self) -> f64 {
        self.0
    }
    fn native(_: &[Vec<Self>], outputs: Vec<f64>, _: u32) -> Vec<Self> {
        outputs.into_iter().map(ZeroFolding).collect()
    }
}

/// `builtin` of `args` in f64.
fn apply_builtin(builtin: Builtin, args: &[f64]) -> f64 {
    match (builtin, args) {
        (Builtin::Sqrt, [x]) => x.sqrt(),
        (Builtin::InverseSqrt, [x]) => 1.0 / x.sqrt(),
        (Builtin::Abs, [x]) => x.abs(),
        (Builtin::Max, [a, b]) => a.max(*b),
        (Builtin::Min, [a, b]) => a.min(*b),
        (Builtin::Pow, [x, p]) => x.powf(*p),
        _ => unreachable!("{builtin:?} of {} arguments", args.len()),
    }
}

fn compile_constant(c: &Radical) -> Constant {
    let value = c.to_f64();
    let exact_in_f32 = c
        .to_rational()
        .is_some_and(|q| BigRational::from_float(c.to_f32()) == Some(q));
    Constant {
        value,
        exact_in_f32,
    }
}

impl Interpreter {
    pub fn new(module: &Module) -> Self {
        let mut constants = HashMap::new();
        let mut constant = |c: &Radical| {
            *constants
                .entry(c.clone())
                .or_insert_with(|| compile_constant(c))
        };
        let mut functions = HashMap::new();
        for function in &module.functions {
            let mut source = |o: &Operand| match o {
                Operand::Param { param, component } => Source::Param(*param, *component),
                Operand::Const(c) => Source::Const(constant(c)),
                Operand::Value(v) => Source::Value(*v),
                Operand::Element { call, component } => Source::Element(*call, *component),
            };
            let body = function
                .body
                .iter()
                .map(|op| match op {
                    Op::Add(a, b) => Step::Add(source(a), source(b)),
                    Op::Sub(a, b) => Step::Sub(source(a), source(b)),
                    Op::Mul(a, b) => Step::Mul(source(a), source(b)),
                    Op::Div(a, b) => Step::Div(source(a), source(b)),
                    Op::Fma(a, b, c) => Step::Fma(source(a), source(b), source(c)),
                    Op::Fms(a, b, c) => Step::Fms(source(a), source(b), source(c)),
                    Op::Fnma(a, b, c) => Step::Fnma(source(a), source(b), source(c)),
                    Op::Linear(terms) => Step::Linear(
                        terms
                            .iter()
                            .map(|(c, x)| (compile_constant(c), source(x)))
                            .collect(),
                    ),
                    Op::Builtin(builtin, args) => {
                        Step::Builtin(*builtin, args.iter().map(&mut source).collect())
                    }
                    Op::Call { callee, args } => Step::Call(
                        *callee,
                        args.iter()
                            .map(|arg| arg.iter().map(&mut source).collect())
                            .collect(),
                    ),
                })
                .collect();
            let outputs = function.outputs.iter().map(&mut source).collect();
            let shapes = function
                .params
                .iter()
                .map(|p| p.ty().components())
                .collect();
            functions.insert(
                function.id,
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
            .map(|n| {
                let compiled = CompiledNative {
                    eval: n.eval,
                    roundings: n.ops.total() as u32 + NATIVE_BUILTIN_ROUNDINGS,
                };
                (n.id, compiled)
            })
            .collect();
        Interpreter { functions, natives }
    }

    /// Runs `id`; `args` holds the components of each parameter.
    pub fn run(&self, id: impl Into<FunctionId>, args: &[Vec<f64>]) -> Result<Vec<f64>, Error> {
        self.execute(id.into(), args)
    }

    /// Like [`Interpreter::run`], but a product with an exact zero is zero
    /// even when the other factor is NaN or infinite, as a shader compiler
    /// that assumes finite values may fold it (WGSL allows that).
    pub fn run_folding_zero_products(
        &self,
        id: impl Into<FunctionId>,
        args: &[Vec<f64>],
    ) -> Result<Vec<f64>, Error> {
        let inputs: Vec<Vec<ZeroFolding>> = args
            .iter()
            .map(|arg| arg.iter().copied().map(ZeroFolding).collect())
            .collect();
        Ok(self
            .execute(id.into(), &inputs)?
            .into_iter()
            .map(|x| x.0)
            .collect())
    }

    /// Runs `id` on exact inputs `args` and bounds what an f32 evaluation
    /// of the same operations may err by, per output (see [`Bounded`]).
    pub fn run_bounded(
        &self,
        id: impl Into<FunctionId>,
        args: &[Vec<f64>],
    ) -> Result<Vec<Bounded>, Error> {
        let inputs: Vec<Vec<Bounded>> = args
            .iter()
            .map(|arg| arg.iter().copied().map(Bounded::input).collect())
            .collect();
        self.execute(id.into(), &inputs)
    }

    fn execute<N: Number>(&self, id: FunctionId, args: &[Vec<N>]) -> Result<Vec<N>, Error> {
        if let Some(native) = self.natives.get(&id) {
            let values: Vec<Vec<f64>> = args
                .iter()
                .map(|arg| arg.iter().map(|x| x.value()).collect())
                .collect();
            return Ok(N::native(args, (native.eval)(&values), native.roundings));
        }
        let function = self
            .functions
            .get(&id)
            .ok_or_else(|| Error::internal(format!("no function {id}")))?;
        let shapes: Vec<usize> = args.iter().map(Vec::len).collect();
        if shapes != function.shapes {
            return Err(Error::internal(format!(
                "{id} takes parameters of sizes {:?}, got {shapes:?}",
                function.shapes
            )));
        }
        let mut scalars = vec![N::default(); function.body.len()];
        let mut aggregates: Vec<Vec<N>> = vec![Vec::new(); function.body.len()];
        let read = |s: Source, scalars: &[N], aggregates: &[Vec<N>]| match s {
            Source::Param(p, c) => args[p][c],
            Source::Const(c) => N::constant(c),
            Source::Value(v) => scalars[v],
            Source::Element(call, c) => aggregates[call][c],
        };
        for (id, step) in function.body.iter().enumerate() {
            let r = |s: &Source| read(*s, &scalars, &aggregates);
            match step {
                Step::Add(a, b) => scalars[id] = r(a).add(r(b)),
                Step::Sub(a, b) => scalars[id] = r(a).sub(r(b)),
                Step::Mul(a, b) => scalars[id] = r(a).mul(r(b)),
                Step::Div(a, b) => scalars[id] = r(a).div(r(b)),
                Step::Fma(a, b, c) => scalars[id] = r(a).fma(r(b), r(c)),
                Step::Fms(a, b, c) => scalars[id] = r(a).fma(r(b), r(c).neg()),
                Step::Fnma(a, b, c) => scalars[id] = r(a).neg().fma(r(b), r(c)),
                Step::Linear(terms) => {
                    scalars[id] = terms
                        .iter()
                        .map(|(c, x)| N::constant(*c).mul(r(x)))
                        .reduce(N::add)
                        .unwrap_or_else(|| N::input(0.0))
                }
                Step::Builtin(builtin, builtin_args) => {
                    let values: Vec<N> = builtin_args.iter().map(r).collect();
                    scalars[id] = N::builtin(*builtin, &values);
                }
                Step::Call(callee, call_args) => {
                    let values: Vec<Vec<N>> = call_args
                        .iter()
                        .map(|arg| arg.iter().map(r).collect())
                        .collect();
                    aggregates[id] = self.execute(*callee, &values)?;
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
