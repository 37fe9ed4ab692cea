//! The IR of every method, optimised, run by the f64 interpreter against the exact brackets.

use shgen::brackets;
use shgen::exact::coefficient_count;
use shgen::ir::{Interpreter, Module, OpCount};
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
        let got = run.run("mul_cos", std::slice::from_ref(&l)).unwrap();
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
        let got = run.run("triple", &[a.clone(), b.clone()]).unwrap();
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
    let count = counts["mul_cos"];
    eprintln!("mul_cos 9: {count:?}; triple 9: {:?}", counts["triple"]);
    assert!(count.mul <= 377, "{count:?}");
}
