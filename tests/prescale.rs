//! The pre-scaled irradiance convention against the plain one: the same
//! E(n)/π from b = P·L and raw monomials in n, at every band count.

use crate::common;

use common::binary::shgen;
use shgen::brackets::{monomials, packed, prescale_probe};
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
fn the_packed_cpu_probe_is_what_the_rgb_prescale_returns() {
    // Three bands: 27 floats in 7 vec4s, the last lane padding.
    let bands = 3;
    let mut module = module(bands);
    module.add(shgen::methods::rgb_form(&prescale_irradiance(bands)));
    let count = coefficient_count(bands);
    let rgb: Vec<[f64; 3]> = (0..count)
        .map(|i| [i as f64 * 0.1, 1.0 - i as f64 * 0.05, (i % 3) as f64])
        .collect();
    let flat: Vec<f64> = rgb.iter().flatten().copied().collect();
    let emitted = Interpreter::new(&module)
        .run(
            shgen::ir::FunctionId::from(Name::PrescaleIrradiance).rgb(),
            &[flat],
        )
        .unwrap();
    let packed = packed(&prescale_probe(bands, &rgb));
    assert_eq!(packed.len(), 7);
    let cpu: Vec<f64> = packed.iter().flatten().copied().collect();
    assert_eq!(emitted.len(), cpu.len());
    for (k, (e, c)) in emitted.iter().zip(&cpu).enumerate() {
        assert!((e - c).abs() < 1e-14, "float {k}: {e} against {c}");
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

/// The pre-scaled pair composed in the user's own kernel, on the GPU,
/// against the plain irradiance path's f64 reference and tolerance, with
/// validate's hard cases (poles, axes, grazing normals, radiance from 1e-6
/// to 1e6).
#[test]
fn the_prescaled_pair_on_the_gpu_passes_as_the_plain_shade_rgb() {
    use shgen::bands::Bands;
    use shgen::generate::{Channels, Contents};
    use shgen::gpu::{AdapterChoice, Gpu, Shader};
    use shgen::ir::FunctionId;
    use shgen::methods::paths::{Path, Shading, Terms};
    use shgen::validate::{Subject, validate_composed};
    use shgen::{Builder, Lang};

    let gpu = Gpu::new(&AdapterChoice::Auto).unwrap_or_else(|e| panic!("{e}"));
    for bands in [2, 3, 9] {
        let count = coefficient_count(bands);
        let include = Builder::new(bands)
            .channels(Channels::Rgb)
            .include(true)
            .generate()
            .unwrap();
        let Some(shgen::Output::Text(include)) = include.get(Lang::Wgsl) else {
            panic!("WGSL text")
        };
        let stride = 3 * count + 6;
        let entries: Vec<String> = (0..count).map(|i| format!("v3(at + {}u)", 3 * i)).collect();
        let kernel = format!(
            "{include}
@group(0) @binding(0) var<storage, read> records: array<f32>;
@group(0) @binding(1) var<storage, read_write> results: array<f32>;
@group(0) @binding(2) var<uniform> batch: vec4<u32>;

fn v3(at: u32) -> vec3f {{
    return vec3f(records[at], records[at + 1u], records[at + 2u]);
}}

@compute @workgroup_size(64)
fn prescaled_kernel(@builtin(global_invocation_id) id: vec3<u32>) {{
    if id.x >= batch.x {{
        return;
    }}
    let at = id.x * {stride}u;
    let l = array<vec3f, {count}>({entries});
    let b = sh_prescale_irradiance_rgb(l);
    let c = v3(at + {albedo}u) * sh_irradiance_prescaled_rgb(b, v3(at + {normal}u));
    results[id.x * 3u] = c.x;
    results[id.x * 3u + 1u] = c.y;
    results[id.x * 3u + 2u] = c.z;
}}
",
            entries = entries.join(", "),
            normal = 3 * count,
            albedo = 3 * count + 3,
        );
        let shading =
            Shading::new(Bands::of(bands), Path::Irradiance, None, Terms::DIFFUSE).unwrap();
        let subject = Subject::new(Contents::Path(shading));
        let report = validate_composed(
            &gpu,
            &subject,
            FunctionId::from(Name::Shade).rgb(),
            Shader::Wgsl(&kernel),
            "prescaled_kernel",
        )
        .unwrap_or_else(|e| panic!("{bands} bands: {e}"));
        assert!(report.records > 0);
        // Every finite record within validate's tolerance. With NaN or Inf
        // radiance the pre-scaled form may give NaN where the plain one
        // gives ±Inf, since b mixes coefficients of both signs: both are
        // non-finite, and the README says so.
        assert!(
            report.out_of_tolerance == 0 && report.max_error_over_tolerance <= 1.0,
            "{bands} bands: error/tolerance {} at {}, {} out of tolerance",
            report.max_error_over_tolerance,
            report.worst_input,
            report.out_of_tolerance,
        );
    }
}
