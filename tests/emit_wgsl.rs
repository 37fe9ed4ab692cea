//! Emitted WGSL parses and validates with naga, and its arithmetic is the IR's.

use std::collections::HashMap;

use shgen::emit::{self, Options};
use shgen::ir::OpCount;
use shgen::methods::{Method, library};
use shgen::passes::{self, optimize_module};

fn wgsl(bands: u32, include: bool) -> (shgen::ir::Module, String) {
    let module = emit::split_long_functions(&optimize_module(
        &library(bands, &Method::ALL),
        passes::Options::default(),
    ));
    let options = Options {
        prefix: "sh_".to_string(),
        import_path: None,
        include,
        header: emit::header("test", bands),
    };
    let text = emit::wgsl(&module, &options).unwrap();
    (module, text)
}

/// Binary add/sub/mul and fma expressions of each function, callees included.
fn naga_counts(module: &naga::Module) -> HashMap<String, OpCount> {
    let mut counts: HashMap<naga::Handle<naga::Function>, OpCount> = HashMap::new();
    let mut named = HashMap::new();
    for (handle, function) in module.functions.iter() {
        let mut count = OpCount::default();
        for (_, expression) in function.expressions.iter() {
            match expression {
                naga::Expression::Binary {
                    op: naga::BinaryOperator::Multiply,
                    ..
                } => count.mul += 1,
                naga::Expression::Binary {
                    op: naga::BinaryOperator::Add | naga::BinaryOperator::Subtract,
                    ..
                } => count.add += 1,
                naga::Expression::Math {
                    fun: naga::MathFunction::Fma,
                    ..
                } => count.fma += 1,
                _ => {}
            }
        }
        fn calls(block: &naga::Block, out: &mut Vec<naga::Handle<naga::Function>>) {
            for statement in block.iter() {
                if let naga::Statement::Call { function, .. } = statement {
                    out.push(*function);
                }
            }
        }
        let mut callees = Vec::new();
        calls(&function.body, &mut callees);
        for callee in callees {
            count = count + counts[&callee];
        }
        counts.insert(handle, count);
        named.insert(function.name.clone().unwrap(), count);
    }
    named
}

#[test]
fn every_band_count_parses_validates_and_counts_the_same() {
    for bands in 1..=9 {
        let (module, text) = wgsl(bands, false);
        let parsed = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&text)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&parsed)
        .unwrap_or_else(|e| panic!("bands {bands}: {e:?}"));
        let ir = OpCount::of_module(&module);
        let naga = naga_counts(&parsed);
        for f in &module.functions {
            assert_eq!(
                ir[&f.name],
                naga[&format!("sh_{}", f.name)],
                "bands {bands} {}",
                f.name
            );
        }
        if bands == 3 {
            std::fs::write("/tmp/sh3.wgsl", &text).unwrap();
        }
    }
}
