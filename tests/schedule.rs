//! The scheduling pass: fewer values live at once, the same operations and
//! the same results.

use shgen::ir::{
    FunctionBuilder, Interpreter, Module, Name, OpCount, Role, Ty, function_max_live, max_live,
};
use shgen::methods::{Method, library};
use shgen::passes::{Options, optimize_module, schedule};

/// Σ_i (2·a_i)·(3·a_i), with every product made first and summed after:
/// all products live at once until the sum takes them.
fn made_early_summed_late(count: usize) -> Module {
    let mut f = FunctionBuilder::new(Name::Dot, "products first, sum last");
    let a = f.param("a", Role::Sh { bands: 3 });
    let doubled: Vec<_> = (0..count)
        .map(|i| {
            f.mul(
                a[i % 9].clone(),
                shgen::ir::Operand::Const(shgen::exact::Radical::from_integer(2)),
            )
        })
        .collect();
    let tripled: Vec<_> = (0..count)
        .map(|i| {
            f.mul(
                a[i % 9].clone(),
                shgen::ir::Operand::Const(shgen::exact::Radical::from_integer(3)),
            )
        })
        .collect();
    let products: Vec<_> = doubled
        .into_iter()
        .zip(tripled)
        .map(|(x, y)| f.mul(x, y))
        .collect();
    let mut sum = products[0].clone();
    for p in &products[1..] {
        sum = f.add(sum, p.clone());
    }
    let mut module = Module::default();
    module.add(f.finish(Ty::Scalar, vec![sum]));
    module
}

#[test]
fn sinking_to_first_uses_lowers_the_live_values_and_keeps_the_result() {
    let module = made_early_summed_late(9);
    let function = &module.functions[0];
    let scheduled = schedule(function, &module);
    let before = function_max_live(function, &module);
    let after = function_max_live(&scheduled, &module);
    assert!(after < before, "{after} live values, {before} before");
    assert!(
        after <= 9 + 3,
        "the inputs and a few partial values: {after}"
    );
    let counts = |f: &shgen::ir::Function| OpCount::of_function(f, &Default::default());
    assert_eq!(counts(&scheduled), counts(function));
    let input: Vec<f64> = (0..9).map(|i| 0.25 * i as f64 - 1.0).collect();
    let mut rescheduled = Module::default();
    rescheduled.add(scheduled);
    let run = |m: &Module| {
        Interpreter::new(m)
            .run(Name::Dot, std::slice::from_ref(&input))
            .unwrap()
    };
    assert_eq!(run(&rescheduled), run(&module));
}

#[test]
fn an_order_that_streams_already_is_kept() {
    let module = made_early_summed_late(9);
    let streamed = schedule(&module.functions[0], &module);
    let mut once = Module::default();
    once.add(streamed.clone());
    assert_eq!(schedule(&streamed, &once), streamed);
}

#[test]
fn scheduling_the_library_twice_changes_nothing() {
    for bands in [3, 9] {
        let module = optimize_module(&library(bands, &Method::DEFAULT), Options::default());
        for function in &module.functions {
            // The pass keeps an order only when it lowers the measure, so
            // scheduling again changes nothing.
            let again = schedule(function, &module);
            assert_eq!(
                function_max_live(&again, &module),
                max_live(&module, function.id),
                "{} at {bands} bands",
                function.id
            );
        }
    }
}

#[test]
fn outputs_ordered_by_the_parameters_they_free_lower_mul_cos() {
    // mul_cos's outputs as listed keep most of l live until the last band;
    // taken greedily by the parameters each frees, 134 live values become 111.
    let module = optimize_module(&library(9, &Method::DEFAULT), Options::default());
    let live = max_live(&module, Name::MulCos.into());
    assert!(live <= 112, "mul_cos at 9 bands: {live} live values");
}
