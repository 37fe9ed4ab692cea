//! Every method of T = P_N[L·cos⁺] against an independent f64 reference
//! by quadrature: eq11 is the exact projection; eq5, eq10 and eq10-l3
//! differ from it by exactly what truncating the cosine predicts.

use crate::common;
use crate::reference;

use common::random::Random;
use reference::{Quadrature, cos_convolution_f64, hemisphere_about, sh_eval_f64};
use shgen::exact::{coefficient_count, degree_order};
use shgen::ir::{Interpreter, Name};
use shgen::methods::{Method, library};
use shgen::passes::{Options, optimize_module};

fn interpreter(bands: u32) -> Interpreter {
    Interpreter::new(&optimize_module(
        &library(bands, &Method::ALL),
        Options::default(),
    ))
}

/// P_N[L·cos⁺_n] by quadrature over the hemisphere about n.
fn exact_projection(bands: u32, l: &[f64], n: [f64; 3]) -> Vec<f64> {
    let q = hemisphere_about(n, 2 * bands - 1);
    q.project(bands, |d| {
        let cos = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        dot(&sh_eval_f64(bands, d), l) * cos
    })
}

/// P_N[L·P_M(cos_n)]: the cosine first projected to M bands around n.
fn truncated_projection(bands: u32, cosine_bands: u32, l: &[f64], n: [f64; 3]) -> Vec<f64> {
    let y_n = sh_eval_f64(cosine_bands, n);
    let cosine: Vec<f64> = (0..y_n.len())
        .map(|j| cos_convolution_f64(degree_order(j).0) * y_n[j])
        .collect();
    let q = Quadrature::sphere(2 * (bands - 1) + cosine_bands - 1);
    q.project(bands, |d| {
        dot(&sh_eval_f64(bands, d), l) * dot(&sh_eval_f64(cosine_bands, d), &cosine)
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn eq11_is_the_exact_projection_of_l_times_the_clamped_cosine() {
    let mut random = Random(11);
    for bands in 2..=9 {
        let run = interpreter(bands);
        for _ in 0..4 {
            let l = random.vector(coefficient_count(bands));
            let got = run.run(Name::MulCos, std::slice::from_ref(&l)).unwrap();
            let want = exact_projection(bands, &l, [0.0, 0.0, 1.0]);
            assert!(max_abs_difference(&got, &want) < 1e-6, "bands {bands}");
            assert!(
                max_abs_difference(&got, &want) < 1e-12,
                "bands {bands}: tighter than required"
            );
        }
    }
}

#[test]
fn cosine_truncating_methods_differ_from_eq11_by_the_truncation() {
    let mut random = Random(5);
    for bands in 2..=9 {
        let run = interpreter(bands);
        for _ in 0..2 {
            let l = random.vector(coefficient_count(bands));
            let n = random.unit();
            let exact = exact_projection(bands, &l, n);
            for (method, cosine_bands) in [
                (Method::Eq5, bands),
                (Method::Eq10, bands),
                (Method::Eq10L3, bands.min(3)),
            ] {
                let got = run
                    .run(method.function(), &[l.clone(), n.to_vec()])
                    .unwrap();
                let own_definition = truncated_projection(bands, cosine_bands, &l, n);
                assert!(
                    max_abs_difference(&got, &own_definition) < 1e-11,
                    "{method:?} at {bands} bands is not P_N[L·P_{cosine_bands}(cos)]"
                );
                // The truncation is visible, so an accidentally exact method fails.
                let predicted: Vec<f64> = own_definition
                    .iter()
                    .zip(&exact)
                    .map(|(t, e)| t - e)
                    .collect();
                let actual: Vec<f64> = got.iter().zip(&exact).map(|(t, e)| t - e).collect();
                assert!(
                    predicted.iter().any(|d| d.abs() > 1e-4),
                    "{method:?} {bands}: no truncation"
                );
                assert!(
                    max_abs_difference(&actual, &predicted) < 1e-11,
                    "{method:?} {bands}"
                );
            }
        }
    }
}
