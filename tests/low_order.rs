//! The low-order forms against formulas written here apart from shgen: the
//! optimised IR (what runs on the GPU) interpreted in f64, on probes made
//! of lights with the independent basis of `reference`.

use crate::common;
use crate::reference;

use std::f64::consts::PI;

use common::random::Random;
use reference::{Quadrature, cos_convolution_f64, sh_eval_f64};
use shgen::exact::degree_order;
use shgen::ir::{FunctionId, Interpreter, Name};
use shgen::methods::{Method, library};
use shgen::passes::{Options, optimize_module};

fn interpreter(bands: u32) -> Interpreter {
    Interpreter::new(&optimize_module(
        &library(bands, &Method::DEFAULT),
        Options::default(),
    ))
}

/// A probe of `bands` bands: a constant `ambient` and the directional
/// lights (direction, intensity), by the reference basis.
fn probe(bands: u32, ambient: f64, lights: &[([f64; 3], f64)]) -> Vec<f64> {
    let mut l = vec![0.0; (bands * bands) as usize];
    l[0] = 2.0 * PI.sqrt() * ambient;
    for (d, w) in lights {
        for (l, y) in l.iter_mut().zip(sh_eval_f64(bands, *d)) {
            *l += w * y;
        }
    }
    l
}

fn random_probe(random: &mut Random, bands: u32) -> Vec<f64> {
    let lights: Vec<([f64; 3], f64)> = (0..3)
        .map(|_| (random.unit(), 0.1 + random.unit_interval()))
        .collect();
    probe(bands, 0.2 * random.unit_interval(), &lights)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// u = (−L_11, −L_1−1, L_10): L(ω) = L00·Y00 + √(3/4π)·u·ω.
fn linear(l: &[f64]) -> [f64; 3] {
    [-l[3], -l[1], l[2]]
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
        "{what}: {a} against {b}"
    );
}

fn run(interpreter: &Interpreter, id: impl Into<FunctionId>, args: &[Vec<f64>]) -> Vec<f64> {
    interpreter.run(id, args).unwrap()
}

#[test]
fn geomerics_is_hazels_formula_non_negative_and_keeps_the_mean_irradiance() {
    let mut random = Random(31);
    let gpu = interpreter(2);
    let sphere = Quadrature::sphere(40);
    for _ in 0..8 {
        let l = random_probe(&mut random, 2);
        let u = linear(&l);
        let length = dot(&u, &u).sqrt();
        // Hazel: R0 = L00·Y00, R1 = u/(2√(3π)), r = |R1|/R0, E = π·R0·(a + (1−a)(p+1)q^p).
        let r0 = l[0] / (2.0 * PI.sqrt());
        let r = (length / (2.0 * (3.0 * PI).sqrt())) / r0;
        let (p, a) = (1.0 + 2.0 * r, (1.0 - r) / (1.0 + r));
        let hazel = |n: [f64; 3]| {
            let q = 0.5 * (1.0 + dot(&u, &n) / length);
            PI * r0 * (a + (1.0 - a) * (p + 1.0) * q.powf(p))
        };
        for _ in 0..16 {
            let n = random.unit();
            let e = run(&gpu, Name::GeomericsIrradiance, &[l.clone(), n.to_vec()])[0];
            close(e, hazel(n), "geomerics");
            assert!(e >= 0.0);
            // The pre-scaled form gives the same.
            let g = run(&gpu, Name::PrescaleGeomerics, std::slice::from_ref(&l));
            let prescaled = run(&gpu, Name::GeomericsIrradiancePrescaled, &[g, n.to_vec()])[0];
            close(prescaled, e, "pre-scaled geomerics");
        }
        // Its mean is the exact mean irradiance, π·L00·Y00.
        let mean = sphere
            .integrate(|n| run(&gpu, Name::GeomericsIrradiance, &[l.clone(), n.to_vec()])[0])
            / (4.0 * PI);
        assert!(
            (mean - PI * r0).abs() <= 1e-5 * PI * r0,
            "{mean} against {}",
            PI * r0
        );
    }
}

#[test]
fn geomerics_of_l1_zero_is_the_ambient_and_of_no_light_zero() {
    let gpu = interpreter(2);
    let ambient = probe(2, 0.7, &[]);
    let none = vec![0.0; 4];
    for n in [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0]] {
        let e = run(
            &gpu,
            Name::GeomericsIrradiance,
            &[ambient.clone(), n.to_vec()],
        )[0];
        close(e, PI * 0.7, "ambient");
        let e = run(&gpu, Name::GeomericsIrradiance, &[none.clone(), n.to_vec()])[0];
        assert_eq!(e, 0.0);
        let z = run(
            &gpu,
            Name::Zh3HallucinateIrradiance,
            &[none.clone(), n.to_vec()],
        )[0];
        assert_eq!(z, 0.0);
    }
}

/// √(4π/5)·Σ_m L_2m·Y_2m(â), â = u/|u|.
fn zonal_coefficient(l: &[f64], axis: [f64; 3]) -> f64 {
    let length = dot(&axis, &axis).sqrt();
    let a = axis.map(|c| c / length);
    let y = sh_eval_f64(3, a);
    (4.0 * PI / 5.0).sqrt() * dot(&l[4..9], &y[4..9])
}

/// E of L1 plus the zonal term (π/4)·z·Y20(â·n), Y20(t) = √(5/16π)(3t² − 1).
fn zh3_irradiance(l: &[f64], z: f64, axis: [f64; 3], n: [f64; 3]) -> f64 {
    let length = dot(&axis, &axis).sqrt();
    let t = dot(&axis, &n) / length;
    let y = sh_eval_f64(2, n);
    let base = cos_convolution_f64(0) * l[0] * y[0]
        + cos_convolution_f64(1) * (l[1] * y[1] + l[2] * y[2] + l[3] * y[3]);
    base + PI / 4.0 * z * (5.0 / (16.0 * PI)).sqrt() * (3.0 * t * t - 1.0)
}

#[test]
fn zh3_projects_band_two_on_the_zonal_harmonic_of_the_l1_axis() {
    let mut random = Random(47);
    let at3 = interpreter(3);
    let at2 = interpreter(2);
    for _ in 0..8 {
        let l = random_probe(&mut random, 3);
        let z = run(&at3, Name::Zh3Project, std::slice::from_ref(&l));
        assert_eq!(&z[..4], &l[..4]);
        close(z[4], zonal_coefficient(&l, linear(&l)), "zh3 coefficient");
        for _ in 0..8 {
            let n = random.unit();
            let e = run(&at2, Name::Zh3Irradiance, &[z.clone(), n.to_vec()])[0];
            close(e, zh3_irradiance(&l, z[4], linear(&l), n), "zh3 irradiance");
        }
    }
    // A probe whose band 2 is zonal about its L1 axis: ZH3 is L2 exactly.
    let d = [0.48, -0.6, 0.64];
    let l = probe(3, 0.3, &[(d, 2.0)]);
    let z = run(&at3, Name::Zh3Project, std::slice::from_ref(&l));
    let n = [0.0, 0.6, 0.8];
    let zh3 = run(&at2, Name::Zh3Irradiance, &[z, n.to_vec()])[0];
    let l2 = run(&at3, Name::Irradiance, &[l, n.to_vec()])[0];
    close(zh3, l2, "a zonal band 2");
}

#[test]
fn zh3_hallucinates_with_the_papers_fit() {
    let mut random = Random(53);
    let gpu = interpreter(2);
    for _ in 0..16 {
        let l = random_probe(&mut random, 2);
        let u = linear(&l);
        let ratio = dot(&u, &u).sqrt() / l[0];
        let z = l[0] * (0.08 * ratio + 0.6 * ratio * ratio);
        let n = random.unit();
        let e = run(
            &gpu,
            Name::Zh3HallucinateIrradiance,
            &[l.clone(), n.to_vec()],
        )[0];
        close(e, zh3_irradiance(&l, z, u, n), "hallucinated zh3");
    }
}

const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

#[test]
fn rgb_zh3_takes_the_luminance_axis_for_every_channel() {
    let mut random = Random(59);
    let at3 = interpreter(3);
    let at2 = interpreter(2);
    let rgb = |name: Name| FunctionId::from(name).rgb();
    let channels: Vec<Vec<f64>> = (0..3).map(|_| random_probe(&mut random, 3)).collect();
    let interleave = |count: usize| -> Vec<f64> {
        (0..count)
            .flat_map(|i| channels.iter().map(move |c| c[i]))
            .collect()
    };
    let axis = [0, 1, 2].map(|k| {
        (0..3)
            .map(|c| LUMINANCE[c] * linear(&channels[c])[k])
            .sum::<f64>()
    });
    let z = run(&at3, rgb(Name::Zh3LuminanceProject), &[interleave(9)]);
    for c in 0..3 {
        close(
            z[12 + c],
            zonal_coefficient(&channels[c], axis),
            "luminance zh3",
        );
    }
    let n = random.unit();
    let e = run(
        &at2,
        rgb(Name::Zh3LuminanceIrradiance),
        &[z.clone(), n.to_vec()],
    );
    for c in 0..3 {
        close(
            e[c],
            zh3_irradiance(&channels[c], z[12 + c], axis, n),
            "luminance irradiance",
        );
    }
    // The hallucination about the same axis: r_c = |u_c·â|/L0_c.
    let e = run(
        &at2,
        rgb(Name::Zh3HallucinateIrradiance),
        &[interleave(4), n.to_vec()],
    );
    let length = dot(&axis, &axis).sqrt();
    for c in 0..3 {
        let along = dot(&linear(&channels[c]), &axis).abs() / length;
        let ratio = along / channels[c][0];
        let z = channels[c][0] * (0.08 * ratio + 0.6 * ratio * ratio);
        close(
            e[c],
            zh3_irradiance(&channels[c], z, axis, n),
            "hallucinated luminance",
        );
    }
}

#[test]
fn the_dominant_light_of_one_light_is_that_light() {
    let gpu = interpreter(2);
    let d = [0.36, 0.48, -0.8];
    let l = probe(2, 0.0, &[(d, 5.0)]);
    let direction = run(&gpu, Name::DominantDirection, std::slice::from_ref(&l));
    for k in 0..3 {
        close(direction[k], d[k], "direction");
    }
    let colour = run(&gpu, Name::DominantColour, &[l.clone(), d.to_vec()])[0];
    close(colour, 5.0, "colour");
    // Its specular: c·(s + 1)/(2π)·(r·d)^s·(n·d).
    let (n, r, s) = ([0.0, 0.6, -0.8], [0.6, 0.0, -0.8], 20.0);
    let specular = run(
        &gpu,
        Name::DominantSpecular,
        &[l, n.to_vec(), r.to_vec(), vec![s]],
    )[0];
    let expected = 5.0 * (s + 1.0) / (2.0 * PI) * dot(&r, &d).powf(s) * dot(&n, &d);
    close(specular, expected, "specular");
}

#[test]
fn the_linear_helpers_are_their_definitions() {
    let mut random = Random(61);
    for bands in [2, 3, 5] {
        let gpu = interpreter(bands);
        let count = (bands * bands) as usize;
        let (a, b) = (random.vector(count), random.vector(count));
        let d = random.unit();
        close(
            run(&gpu, Name::Evaluate, &[a.clone(), d.to_vec()])[0],
            dot(&a, &sh_eval_f64(bands, d)),
            "evaluate",
        );
        let t = 0.3;
        let lerped = run(&gpu, Name::Lerp, &[a.clone(), b.clone(), vec![t]]);
        let convolved = run(&gpu, Name::ConvolveCos, std::slice::from_ref(&a));
        for i in 0..count {
            close(lerped[i], a[i] + t * (b[i] - a[i]), "lerp");
            close(
                convolved[i],
                cos_convolution_f64(degree_order(i).0) * a[i],
                "convolve_cos",
            );
        }
        if bands >= 3 {
            assert_eq!(
                run(&gpu, Name::L1Form, std::slice::from_ref(&a)),
                a[..4].to_vec()
            );
        }
    }
}

#[test]
fn the_low_order_forms_are_in_the_include_at_the_bands_they_need() {
    for bands in 1..=4 {
        let module = library(bands, &Method::DEFAULT);
        let has = |name: Name| module.function(name).is_some();
        assert_eq!(has(Name::GeomericsIrradiance), bands >= 2, "{bands}");
        assert_eq!(has(Name::Zh3Project), bands >= 3, "{bands}");
        assert_eq!(has(Name::L1Form), bands >= 3, "{bands}");
        assert!(has(Name::Evaluate) && has(Name::Lerp) && has(Name::ConvolveCos));
        let rgb = |name: Name| module.function(FunctionId::from(name).rgb()).is_some();
        assert_eq!(rgb(Name::Zh3LuminanceIrradiance), bands >= 2);
        assert!(module.function(Name::Zh3LuminanceIrradiance).is_none());
    }
}
