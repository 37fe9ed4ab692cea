//! The IR of every method, optimised, run by the f64 interpreter against the exact brackets.

use shgen::brackets;
use shgen::exact::coefficient_count;
use shgen::ir::{Interpreter, Module, Name, OpCount};
use shgen::methods::{Method, library};
use shgen::passes::{Options, optimize_module};

fn optimised(bands: u32) -> Module {
    optimize_module(&library(bands, &Method::ALL), Options::default())
}

fn pseudo_random(seed: u64, n: usize) -> Vec<f64> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        })
        .collect()
}

#[test]
fn mul_cos_matches_the_cosine_matrix() {
    for bands in 1..=9 {
        let n = coefficient_count(bands);
        let module = optimised(bands);
        let run = Interpreter::new(&module);
        let l = pseudo_random(bands as u64, n);
        let got = run.run(Name::MulCos, std::slice::from_ref(&l)).unwrap();
        let mut want = vec![0.0; n];
        for e in brackets::clamped_cosine_local(bands) {
            want[e.k] += e.value.to_f64() * l[e.i];
        }
        for k in 0..n {
            assert!(
                (got[k] - want[k]).abs() < 1e-12,
                "bands {bands} k {k}: {} vs {}",
                got[k],
                want[k]
            );
        }
    }
}

#[test]
fn triple_matches_the_gaunt_tensor() {
    for bands in 1..=9 {
        let n = coefficient_count(bands);
        let module = optimised(bands);
        let run = Interpreter::new(&module);
        let a = pseudo_random(10 + bands as u64, n);
        let b = pseudo_random(20 + bands as u64, n);
        let got = run.run(Name::Triple, &[a.clone(), b.clone()]).unwrap();
        let mut want = vec![0.0; n];
        for e in brackets::gaunt(bands).iter() {
            want[e.k] += e.value.to_f64() * a[e.i] * b[e.j];
        }
        for k in 0..n {
            assert!(
                (got[k] - want[k]).abs() < 1e-12,
                "bands {bands} k {k}: {} vs {}",
                got[k],
                want[k]
            );
        }
    }
}

#[test]
fn eq11_at_nine_bands_uses_at_most_the_non_zeros_of_k() {
    let counts = OpCount::of_module(&optimised(9));
    let count = counts[&Name::MulCos.into()];
    eprintln!(
        "mul_cos 9: {count:?}; triple 9: {:?}",
        counts[&Name::Triple.into()]
    );
    assert!(count.mul <= 377, "{count:?}");
}

#[test]
fn the_test_run_checks_the_ir_after_every_pass() {
    assert!(
        shgen::checks::enabled(),
        "run the tests through scripts/test, which sets SHGEN_CHECK_IR"
    );
}

#[test]
fn the_ir_check_finds_what_a_broken_pass_would_leave() {
    use shgen::ir::{FunctionBuilder, Op, Operand, Role, Ty, check_module};
    // dot(a, b) at 2 bands, well formed, then broken one way at a time.
    let module = || {
        let mut m = Module::default();
        m.add(shgen::methods::dot(2));
        m
    };
    assert!(check_module(&module()).is_ok());
    let broken = |edit: &dyn Fn(&mut shgen::ir::Function)| {
        let mut m = module();
        edit(&mut m.functions[0]);
        check_module(&m).unwrap_err().message
    };
    let message = broken(&|f| f.body[0] = Op::Mul(Operand::Value(5), Operand::Value(0)));
    assert!(message.contains("read before it is defined"), "{message}");
    let message = broken(&|f| {
        f.body[0] = Op::Mul(
            Operand::Param {
                param: 0,
                component: 4,
            },
            Operand::Value(0),
        )
    });
    assert!(message.contains("component 4 of parameter a"), "{message}");
    let message = broken(&|f| f.outputs.push(Operand::Value(0)));
    assert!(message.contains("2 outputs for a result of 1"), "{message}");
    // A call with the wrong number of components, and one to a function defined after it.
    let mut caller = FunctionBuilder::new(Name::Shade, "calls dot");
    let a = caller.param("a", Role::Sh { bands: 2 });
    let d = caller.call(Name::Dot, vec![a.clone(), a[..3].to_vec()], Ty::Scalar);
    let caller = caller.finish(Ty::Scalar, d);
    let mut m = module();
    m.add(caller.clone());
    let message = check_module(&m).unwrap_err().message;
    assert!(
        message.contains("passes 3 components to dot's b of 4"),
        "{message}"
    );
    let mut m = Module::default();
    m.add(caller);
    m.add(shgen::methods::dot(2));
    let message = check_module(&m).unwrap_err().message;
    assert!(
        message.contains("calls dot, which is not defined before it"),
        "{message}"
    );
}
