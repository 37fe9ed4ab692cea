//! Exact reassociation of constant factors: the folded forms have fewer
//! operations and compute the same values as the unoptimised function.

use shgen::exact::Radical;
use shgen::ir::{FunctionBuilder, Interpreter, Module, Name, OpCount, Operand, Role, Ty};
use shgen::passes::{Options, optimize_module};

fn constant(n: i64, d: i64) -> Operand {
    Operand::Const(Radical::from_rational(num_rational::BigRational::new(
        n.into(),
        d.into(),
    )))
}

/// `outputs(n)` of a direction n as one function, unoptimised and optimised.
fn both(
    outputs: impl FnOnce(&mut FunctionBuilder, &[Operand]) -> Vec<Operand>,
) -> (Module, Module) {
    let mut f = FunctionBuilder::new(Name::Eval, "a test body");
    let n = f.param("n", Role::Direction);
    let out = outputs(&mut f, &n);
    let count = out.len();
    let mut module = Module::default();
    module.add(f.finish(Ty::Array(count), out));
    let optimised = optimize_module(&module, Options::default());
    (module, optimised)
}

fn total(module: &Module) -> u64 {
    OpCount::of_module(module)[&Name::Eval.into()].total()
}

fn same_values(a: &Module, b: &Module) {
    for n in [[0.6, 0.0, 0.8], [0.0, 1.0, 0.0], [0.48, 0.6, 0.64]] {
        let run = |m: &Module| Interpreter::new(m).run(Name::Eval, &[n.to_vec()]).unwrap();
        for (x, y) in run(a).iter().zip(run(b)) {
            assert!((x - y).abs() <= 1e-15 * x.abs().max(1.0), "{x} against {y}");
        }
    }
}

#[test]
fn a_chain_of_constant_factors_folds_into_one() {
    // ((z·a)·z·b − c)·d: five operations unfolded, z·z·(abd) − cd after.
    let (plain, optimised) = both(|f, n| {
        let za = f.mul(n[2].clone(), constant(1, 3));
        let zz = f.mul(za, n[2].clone());
        let b = f.mul(zz, constant(5, 7));
        let shifted = f.sub(b, constant(1, 11));
        vec![f.mul(shifted, constant(2, 13))]
    });
    assert_eq!(total(&optimised), 3, "z·z, one constant, one shift");
    same_values(&plain, &optimised);
}

#[test]
fn a_sum_with_itself_doubles_the_scale() {
    // (x·y + x·y)·c: x·y·2c.
    let (plain, optimised) = both(|f, n| {
        let xy = f.mul(n[0].clone(), n[1].clone());
        let twice = f.add(xy.clone(), xy);
        vec![f.mul(twice, constant(3, 7))]
    });
    assert_eq!(total(&optimised), 2);
    same_values(&plain, &optimised);
}

#[test]
fn products_scaled_by_one_constant_share_it_with_a_common_factor() {
    // x + c·(x·y) and z − c·(z·y): c·y once, then x·(c·y) and z·(c·y),
    // the sign taken by the difference: five operations instead of six.
    let (plain, optimised) = both(|f, n| {
        let xy = f.mul(n[0].clone(), n[1].clone());
        let scaled = f.mul(xy, constant(3, 7));
        let first = f.add(n[0].clone(), scaled);
        let zy = f.mul(n[2].clone(), n[1].clone());
        let scaled = f.mul(zy, constant(-3, 7));
        let second = f.add(n[2].clone(), scaled);
        vec![first, second]
    });
    assert_eq!(total(&optimised), 5);
    same_values(&plain, &optimised);
}
