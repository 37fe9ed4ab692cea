//! Exact passes over the IR: constant folding (quotients included),
//! elimination of zero and one, grouping of equal coefficients, lowering of
//! sums, pushing signs into sums, common-subexpression elimination,
//! dead-code elimination, fma fusion, inlining of calls with constant
//! arguments where that lowers the count, scheduling for fewer live values,
//! and splitting of long functions.
//! No pass ever compares a float: zeros and equal constants are decided on
//! exact radicals.

mod inline;
mod lower;
mod negate;
mod reassociate;
mod rewrite;
mod schedule;
mod share;
mod split;

use std::collections::HashMap;

use rayon::prelude::*;

use crate::checks;
use crate::exact::Radical;
use crate::ir::{
    Builtin, Function, FunctionId, Module, Op, OpCount, Operand, check_function, check_module,
};

use rewrite::{Rewriter, rewrite, rewrite_live};

pub use schedule::schedule;
pub use split::split;

/// What the optimizer may do beyond the exact, always-on passes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// Fuse a product into the sums that use it (a·b + c, a·b − c, c − a·b)
    /// when every use of the product is such a sum.
    pub fuse_fma: bool,
}

/// Runs the whole pipeline on every function of `module`, then inlines the
/// calls with constant arguments that it pays to inline. The RGB forms are
/// inlined first, so that CSE computes their channel-independent work
/// once.
pub fn optimize_module(module: &Module, options: Options) -> Module {
    checked_module(module, "building");
    let (best, unfolded): (Vec<Function>, Vec<Function>) = module
        .functions
        .par_iter()
        .map(|f| {
            // A padded form stays a call: it only hands its input over.
            if f.id.rgb && !f.id.padded {
                let inlined = checked(inline::inline(f, module), module, "inline");
                optimize_both(&inlined, module, options)
            } else {
                optimize_both(f, module, options)
            }
        })
        .unzip();
    let module_of = |functions| Module {
        natives: module.natives.clone(),
        functions,
    };
    let (optimised, unfolded) = (module_of(best), module_of(unfolded));
    checked_module(&optimised, "the passes");
    // A callee is inlined as it was before its constant factors were
    // folded: the caller's constants then fold across it afresh.
    let inlined = inline_constant_calls(&optimised, &unfolded, options);
    checked_module(&inlined, "inlining constant calls");
    let scheduled = Module {
        natives: inlined.natives.clone(),
        functions: inlined
            .functions
            .par_iter()
            .map(|f| schedule::schedule(f, &inlined))
            .collect(),
    };
    checked_module(&scheduled, "scheduling");
    scheduled
}

/// Each function that passes a constant to a function of `module`, with
/// those calls inlined (the callees' bodies from `callees`) and optimised
/// again when that lowers its count (callees included): folding then
/// crosses the call, so that a zero argument removes the callee's products
/// by it, as an optimising compiler does after inlining.
fn inline_constant_calls(module: &Module, callees: &Module, options: Options) -> Module {
    let counts = OpCount::of_module(module);
    let passes_constant = |callee: FunctionId, args: &[Vec<Operand>]| {
        module.function(callee).is_some() && args.iter().flatten().any(|o| o.constant().is_some())
    };
    let functions = module
        .functions
        .par_iter()
        .map(|f| {
            let calls_with_constants = f.body.iter().any(
                |op| matches!(op, Op::Call { callee, args } if passes_constant(*callee, args)),
            );
            if !calls_with_constants {
                return f.clone();
            }
            let inlined = checked(
                inline::inline_where(f, callees, &passes_constant),
                module,
                "inline",
            );
            let inlined = optimize(&inlined, module, options);
            if OpCount::of_function(&inlined, &counts).total() < counts[&f.id].total() {
                inlined
            } else {
                f.clone()
            }
        })
        .collect();
    Module {
        natives: module.natives.clone(),
        functions,
    }
}

/// Folds, lowers every [`Op::Linear`], shares common subexpressions and
/// drops dead code in `function`, whose callees are in `module`.
pub fn optimize(function: &Function, module: &Module, options: Options) -> Function {
    optimize_both(function, module, options).0
}

/// [`optimize`], and the same without exact reassociation.
fn optimize_both(function: &Function, module: &Module, options: Options) -> (Function, Function) {
    let check = |f: Function, pass: &str| checked(f, module, pass);
    let mut f = check(rewrite(function, simplify), "simplify");
    f = check(rewrite(&f, lower::lower_linear), "lower_linear");
    f = check(rewrite(&f, simplify), "simplify");
    f = check(negate::push_negations(&f), "push_negations");
    f = check(eliminate_common_subexpressions(&f), "CSE");
    // What CSE made equal folds again (x·y + y·x is 2·(x·y)).
    f = check(rewrite(&f, simplify), "simplify");
    f = check(eliminate_common_subexpressions(&f), "CSE");
    f = check(eliminate_dead_code(&f), "DCE");
    let finish = |f: Function| match options.fuse_fma {
        true => check(eliminate_dead_code(&fuse_fma(&f)), "fuse_fma"),
        false => f,
    };
    // Reassociation is kept where the finished function, fused or not,
    // has fewer operations.
    let folded = finish(shared_factors(&fold_constant_factors(&f, module), module));
    let plain = finish(shared_factors(&f, module));
    if arithmetic(&folded) < arithmetic(&plain) {
        (folded, plain)
    } else {
        (plain.clone(), plain)
    }
}

/// Arithmetic operations of `function`'s own body (calls are not counted).
fn arithmetic(function: &Function) -> usize {
    function
        .body
        .iter()
        .filter(|op| !matches!(op, Op::Call { .. }))
        .count()
}

/// `function` with its constant factors reassociated exactly
/// ([`reassociate::reassociate`]) and simplified again.
fn fold_constant_factors(function: &Function, module: &Module) -> Function {
    let check = |f: Function, pass: &str| checked(f, module, pass);
    let f = check(reassociate::reassociate(function), "reassociate");
    let f = check(rewrite(&f, simplify), "simplify");
    let f = check(eliminate_common_subexpressions(&f), "CSE");
    check(eliminate_dead_code(&f), "DCE")
}

/// `function` with the constant factors of its scaled products shared
/// ([`share::share_scaled_factors`]), where that leaves fewer operations.
fn shared_factors(function: &Function, module: &Module) -> Function {
    let check = |f: Function, pass: &str| checked(f, module, pass);
    let Some(f) = share::share_scaled_factors(function) else {
        return function.clone();
    };
    let f = check(f, "share_scaled_factors");
    let f = check(negate::push_negations(&f), "push_negations");
    let f = check(eliminate_common_subexpressions(&f), "CSE");
    let f = check(eliminate_dead_code(&f), "DCE");
    if arithmetic(&f) < arithmetic(function) {
        f
    } else {
        function.clone()
    }
}

/// `function` after `pass`, checked when [`checks::enabled`].
///
/// # Panics
/// When the pass left the function malformed: a bug in the pass.
fn checked(function: Function, module: &Module, pass: &str) -> Function {
    if checks::enabled()
        && let Err(e) = check_function(&function, &|id| module.signature(id))
    {
        panic!("after {pass}: {e}");
    }
    function
}

/// Longest function body emitted before splitting. naga's WGSL front end
/// (type resolution) and its MSL writer are quadratic in the length of one
/// function; emitting bands 1..9 in every language is fastest near 1,000.
pub const MAX_STATEMENTS: usize = 1000;

/// Splits long functions so that no body exceeds [`MAX_STATEMENTS`].
pub fn split_long_functions(module: &Module) -> Module {
    let split = Module {
        natives: module.natives.clone(),
        functions: module
            .functions
            .iter()
            .flat_map(|f| split(f, MAX_STATEMENTS))
            .collect(),
    };
    checked_module(&split, "split");
    split
}

/// Checks `module` after `stage` when [`checks::enabled`].
///
/// # Panics
/// When `stage` left the module malformed: a bug in that stage.
pub fn checked_module(module: &Module, stage: &str) {
    if checks::enabled()
        && let Err(e) = check_module(module)
    {
        panic!("after {stage}: {e}");
    }
}

fn is_zero(o: &Operand) -> bool {
    o.constant().is_some_and(Radical::is_zero)
}

fn is_one(o: &Operand) -> bool {
    o.constant().is_some_and(Radical::is_one)
}

/// Exact constant folding and elimination of zero and one.
fn simplify(rw: &mut Rewriter, op: Op) -> Operand {
    match op {
        Op::Mul(a, b) => {
            if let (Some(x), Some(y)) = (a.constant(), b.constant()) {
                Operand::Const(x.mul(y))
            } else if is_zero(&a) || is_zero(&b) {
                Operand::Const(Radical::zero())
            } else if is_one(&a) {
                b
            } else if is_one(&b) {
                a
            } else if let Some((x, product)) =
                fold_constant_factor(rw, &a, &b).or_else(|| fold_constant_factor(rw, &b, &a))
            {
                simplify(rw, Op::Mul(x, Operand::Const(product)))
            } else {
                rw.emit(Op::Mul(a, b))
            }
        }
        Op::Add(a, b) => {
            if is_zero(&a) {
                return b;
            }
            if is_zero(&b) {
                return a;
            }
            if let Some(x) = negated(rw, &b) {
                return simplify(rw, Op::Sub(a, x));
            }
            if let Some(x) = negated(rw, &a) {
                return simplify(rw, Op::Sub(b, x));
            }
            // x + x = 2x, which a constant factor then absorbs.
            if a == b && a.constant().is_none() {
                return simplify(rw, Op::Mul(a, Operand::Const(Radical::from_integer(2))));
            }
            match (a.constant(), b.constant()) {
                (Some(x), Some(y)) => match x.checked_add(y) {
                    Some(sum) => Operand::Const(sum),
                    None => rw.emit(Op::Add(a, b)),
                },
                _ => rw.emit(Op::Add(a, b)),
            }
        }
        Op::Sub(a, b) => {
            if is_zero(&b) {
                return a;
            }
            if let Some(x) = negated(rw, &b) {
                return simplify(rw, Op::Add(a, x));
            }
            if a == b {
                return Operand::Const(Radical::zero());
            }
            match (a.constant(), b.constant()) {
                (Some(x), Some(y)) => match x.checked_add(&y.neg()) {
                    Some(difference) => Operand::Const(difference),
                    None => rw.emit(Op::Sub(a, b)),
                },
                _ => rw.emit(Op::Sub(a, b)),
            }
        }
        Op::Div(a, b) => match (a.constant(), b.constant()) {
            (Some(x), Some(y)) if !y.is_zero() => Operand::Const(x.div(y)),
            _ if is_one(&b) => a,
            _ => rw.emit(Op::Div(a, b)),
        },
        Op::Fma(a, b, c) => {
            let product = simplify(rw, Op::Mul(a, b));
            simplify(rw, Op::Add(product, c))
        }
        Op::Fms(a, b, c) => {
            let product = simplify(rw, Op::Mul(a, b));
            simplify(rw, Op::Sub(product, c))
        }
        Op::Fnma(a, b, c) => {
            let product = simplify(rw, Op::Mul(a, b));
            simplify(rw, Op::Sub(c, product))
        }
        Op::Linear(terms) => simplify_linear(rw, terms),
        Op::Builtin(builtin, args) => simplify_builtin(rw, builtin, args),
        Op::Call { .. } => unreachable!("calls are copied by the rewriter"),
    }
}

/// |c| of an exact constant, |−x| = |x|, ||x|| = |x| and max(x, x) = x;
/// every other built-in is kept as it is.
fn simplify_builtin(rw: &mut Rewriter, builtin: Builtin, args: Vec<Operand>) -> Operand {
    match (builtin, args.as_slice()) {
        (Builtin::Abs, [x]) => {
            if let Some(c) = x.constant() {
                return Operand::Const(c.abs());
            }
            if let Some(inner) = negated(rw, x) {
                return simplify_builtin(rw, Builtin::Abs, vec![inner]);
            }
            if let Operand::Value(v) = x
                && matches!(rw.op(*v), Op::Builtin(Builtin::Abs, _))
            {
                return x.clone();
            }
            rw.emit(Op::Builtin(builtin, args))
        }
        (Builtin::Max | Builtin::Min, [a, b]) if a == b => a.clone(),
        _ => rw.emit(Op::Builtin(builtin, args)),
    }
}

/// (x, c) when `value` is x·c for a constant c.
fn scaled_by_constant(rw: &Rewriter, value: &Operand) -> Option<(Operand, Radical)> {
    let Operand::Value(v) = value else {
        return None;
    };
    match rw.op(*v) {
        Op::Mul(x, Operand::Const(c)) | Op::Mul(Operand::Const(c), x) => {
            Some((x.clone(), c.clone()))
        }
        _ => None,
    }
}

/// x when `value` is x·(−1): a sum absorbs the sign as a subtraction.
fn negated(rw: &Rewriter, value: &Operand) -> Option<Operand> {
    scaled_by_constant(rw, value)
        .filter(|(_, c)| c.is_minus_one())
        .map(|(x, _)| x)
}

/// (x·c)·d → x·(c·d): for `value` = x·c and `factor` = d, returns (x, c·d).
fn fold_constant_factor(
    rw: &Rewriter,
    value: &Operand,
    factor: &Operand,
) -> Option<(Operand, Radical)> {
    let d = factor.constant()?;
    scaled_by_constant(rw, value).map(|(x, c)| (x, c.mul(d)))
}

/// Merges constants and repeated operands, drops zero terms.
fn simplify_linear(rw: &mut Rewriter, terms: Vec<(Radical, Operand)>) -> Operand {
    let unit = Operand::Const(Radical::one());
    let mut merged: Vec<(Radical, Operand)> = Vec::new();
    for (c, x) in terms {
        let (c, x) = match x.constant() {
            Some(k) => (c.mul(k), unit.clone()),
            None => (c, x),
        };
        if c.is_zero() {
            continue;
        }
        let same = merged
            .iter_mut()
            .find(|(d, y)| *y == x && d.checked_add(&c).is_some());
        match same {
            Some((d, _)) => *d = d.checked_add(&c).expect("checked above"),
            None => merged.push((c, x)),
        }
    }
    merged.retain(|(c, _)| !c.is_zero());
    match merged.as_slice() {
        [] => Operand::Const(Radical::zero()),
        [(c, x)] if *x == unit => Operand::Const(c.clone()),
        [(c, x)] if c.is_one() => x.clone(),
        [(c, x)] => rw.emit(Op::Mul(x.clone(), Operand::Const(c.clone()))),
        _ => rw.emit(Op::Linear(merged)),
    }
}

/// Shares identical operations; sums and products are keyed up to the
/// order of their operands.
fn eliminate_common_subexpressions(function: &Function) -> Function {
    let mut seen: HashMap<Op, Operand> = HashMap::with_capacity(function.body.len());
    rewrite(function, |rw, op| {
        let key = match op.clone() {
            Op::Add(a, b) if b < a => Op::Add(b, a),
            Op::Mul(a, b) if b < a => Op::Mul(b, a),
            Op::Fma(a, b, c) if b < a => Op::Fma(b, a, c),
            Op::Fms(a, b, c) if b < a => Op::Fms(b, a, c),
            Op::Fnma(a, b, c) if b < a => Op::Fnma(b, a, c),
            Op::Builtin(builtin @ (Builtin::Max | Builtin::Min), args) if args[1] < args[0] => {
                Op::Builtin(builtin, vec![args[1].clone(), args[0].clone()])
            }
            other => other,
        };
        if let Some(existing) = seen.get(&key) {
            return existing.clone();
        }
        let value = rw.emit(op);
        seen.insert(key, value.clone());
        value
    })
}

/// Drops every operation that no output depends on.
fn eliminate_dead_code(function: &Function) -> Function {
    let mut live = vec![false; function.body.len()];
    let mark = |o: &Operand, live: &mut Vec<bool>| match o {
        Operand::Value(v) | Operand::Element { call: v, .. } => live[*v] = true,
        _ => {}
    };
    function.outputs.iter().for_each(|o| mark(o, &mut live));
    for id in (0..function.body.len()).rev() {
        if live[id] {
            function.body[id]
                .operands()
                .into_iter()
                .for_each(|o| mark(o, &mut live));
        }
    }
    rewrite_live(function, &live, |rw, op| rw.emit(op))
}

/// a·b ± c and c − a·b → one fused instruction, for every product whose
/// uses are all sums that can take it: the multiply then disappears. A
/// product with another use stays, so fusing it anywhere would only trade
/// an add for an fma.
fn fuse_fma(function: &Function) -> Function {
    // For each value, the (op, operand position) of each use; outputs block fusion.
    let mut uses: Vec<Vec<(usize, usize)>> = vec![Vec::new(); function.body.len()];
    let mut blocked = vec![false; function.body.len()];
    for (id, op) in function.body.iter().enumerate() {
        for (position, o) in op.operands().into_iter().enumerate() {
            if let Operand::Value(v) = o {
                uses[*v].push((id, position));
            }
        }
    }
    for o in &function.outputs {
        if let Operand::Value(v) = o {
            blocked[*v] = true;
        }
    }
    // The sum each product fuses into, by the sum's index: (product, position).
    let mut claims: HashMap<usize, (usize, usize)> = HashMap::new();
    for (v, op) in function.body.iter().enumerate() {
        if !matches!(op, Op::Mul(..)) || blocked[v] || uses[v].is_empty() {
            continue;
        }
        let fusable = uses[v].iter().all(|&(sum, _)| {
            matches!(function.body[sum], Op::Add(..) | Op::Sub(..))
                && !claims.contains_key(&sum)
                && uses[v].iter().filter(|(s, _)| *s == sum).count() == 1
        });
        if fusable {
            for &(sum, position) in &uses[v] {
                claims.insert(sum, (v, position));
            }
        }
    }
    let factors = |v: usize| match &function.body[v] {
        Op::Mul(a, b) => (a.clone(), b.clone()),
        _ => unreachable!("only products are claimed"),
    };
    // A constant takes a sign for free; a negated value is a source modifier.
    let subtracted = |(a, b): (Operand, Operand), x: &Operand| match (a.constant(), b.constant()) {
        (_, Some(c)) => Op::Fma(a.clone(), Operand::Const(c.neg()), x.clone()),
        (Some(c), _) => Op::Fma(Operand::Const(c.neg()), b.clone(), x.clone()),
        _ => Op::Fnma(a, b, x.clone()),
    };
    let fused: Vec<Op> = function
        .body
        .iter()
        .enumerate()
        .map(|(id, op)| match (op, claims.get(&id)) {
            (Op::Add(x, y), Some(&(v, position))) => {
                let (a, b) = factors(v);
                Op::Fma(a, b, if position == 0 { y.clone() } else { x.clone() })
            }
            (Op::Sub(x, _), Some(&(v, 1))) => subtracted(factors(v), x),
            (Op::Sub(_, y), Some(&(v, _))) => {
                let (a, b) = factors(v);
                match y.constant() {
                    Some(c) => Op::Fma(a, b, Operand::Const(c.neg())),
                    None => Op::Fms(a, b, y.clone()),
                }
            }
            _ => op.clone(),
        })
        .collect();
    Function {
        body: fused,
        ..function.clone()
    }
}
