//! The pre-scaled irradiance convention against the plain one: the same
//! E(n)/π from b = P·L and raw monomials in n, at every band count.

mod common;

use common::binary::shgen;
use shgen::brackets::{monomials, prescale_probe};
use shgen::exact::coefficient_count;
use shgen::ir::{Interpreter, Module, Name};
use shgen::methods::{eval, irradiance, irradiance_prescaled, prescale_irradiance};

fn module(bands: u32) -> Module {
    let mut module = Module::default();
    for f in [
        eval(bands),
        irradiance(bands),
        prescale_irradiance(bands),
        irradiance_prescaled(bands),
    ] {
        module.add(f);
    }
    module
}

/// A unit direction and coefficients from a fixed sequence.
fn sample(seed: u64, count: usize) -> (Vec<f64>, Vec<f64>) {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let d = [next(), next(), next()];
    let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    let l = (0..count).map(|_| next()).collect();
    (d.iter().map(|x| x / norm).collect(), l)
}

#[test]
fn the_prescaled_irradiance_equals_the_plain_one_over_pi() {
    for bands in (1..=9).chain([12, 16]) {
        assert_eq!(monomials(bands).len(), coefficient_count(bands));
        let module = module(bands);
        let run = Interpreter::new(&module);
        // The axes, the poles and just off them, a grazing normal, and random ones.
        let tiny = 1e-7_f64;
        let hard: Vec<Vec<f64>> = vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
            vec![0.0, 0.0, -1.0],
            vec![tiny, 0.0, (1.0 - tiny * tiny).sqrt()],
            vec![0.6, 0.8, 0.0],
        ];
        for seed in 0..14 {
            let (random, l) = sample(seed + 100 * bands as u64, coefficient_count(bands));
            let n = hard.get(seed as usize).cloned().unwrap_or(random);
            let plain = run.run(Name::Irradiance, &[l.clone(), n.clone()]).unwrap()[0]
                / std::f64::consts::PI;
            let b = run
                .run(Name::PrescaleIrradiance, std::slice::from_ref(&l))
                .unwrap();
            let prescaled = run.run(Name::IrradiancePrescaled, &[b, n]).unwrap()[0];
            let scale = l.iter().map(|x| x.abs()).sum::<f64>();
            assert!(
                (plain - prescaled).abs() <= 1e-12 * scale,
                "{bands} bands, seed {seed}: {plain} against {prescaled}"
            );
        }
    }
}

#[test]
fn the_cpu_prescale_of_a_probe_is_the_emitted_one() {
    let bands = 3;
    let module = module(bands);
    let run = Interpreter::new(&module);
    let count = coefficient_count(bands);
    let rgb: Vec<[f64; 3]> = (0..count)
        .map(|i| [i as f64 * 0.1, 1.0 - i as f64 * 0.05, (i % 3) as f64])
        .collect();
    let cpu = prescale_probe(bands, &rgb);
    for c in 0..3 {
        let channel: Vec<f64> = rgb.iter().map(|v| v[c]).collect();
        let emitted = run.run(Name::PrescaleIrradiance, &[channel]).unwrap();
        for k in 0..count {
            assert!((cpu[k][c] - emitted[k]).abs() < 1e-14, "k {k} channel {c}");
        }
    }
}

#[test]
fn coeffs_prints_the_prescale_factors_exactly() {
    let output = shgen(&["coeffs", "--bracket", "prescale", "--bands", "3"]);
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).unwrap();
    // b_0 = L_0/(2√π) − √5/(16√π)·L_6 − √15/(16√π)·L_8: the constant term
    // takes the z² and x² parts of Y_20 and Y_22.
    assert!(text.contains("1/(2*sqrt(pi))"), "{text}");
    assert!(text.contains("-sqrt(5/256)/sqrt(pi)"), "{text}");
    assert_eq!(text.lines().count(), 1 + 12, "{text}");
}
