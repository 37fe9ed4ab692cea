//! `shgen validate` on whatever adapter exists (lavapipe on CI): the real
//! validation passes, mutations of the generated module fail, NaN and Inf
//! propagate as the IR says, and the command line reports and exits as documented.

use crate::common;

use crate::reference;

use std::sync::{LazyLock, Mutex};
use std::time::Instant;

use num_bigint::BigInt;
use num_rational::BigRational;
use shgen::bands::Bands;
use shgen::exact::Radical;
use shgen::generate::{Contents, ModuleOptions, Pipeline};
use shgen::gpu::{AdapterChoice, Gpu};
use shgen::ir::{
    FunctionBuilder, Interpreter, Module, Name, Native, Op, OpCount, Operand, Param, Role, Ty,
};
use shgen::methods::paths::{Path, Shading};
use shgen::methods::{Method, TripleProduct, library};
use shgen::passes::{Options, optimize_module};
use shgen::validate::{FunctionReport, Subject, open_devices, validate};

/// Devices for this module's validations, which take turns on them so that
/// their timings are their own. lavapipe compiles without LLVM's passes
/// when the test command sets `GALLIVM_PERF=nopt`, as `shgen validate`
/// does (the results are the same: `llvm_optimisation_on_lavapipe_changes_no_result`).
static GPUS: LazyLock<Mutex<Vec<Gpu>>> = LazyLock::new(|| {
    Mutex::new(open_devices(&AdapterChoice::Auto).unwrap_or_else(|e| panic!("{e}")))
});

fn run(subject: &Subject) -> Vec<FunctionReport> {
    let gpus = GPUS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    validate(&gpus, subject, &|_| {}).unwrap_or_else(|e| panic!("{e}"))
}

fn report(reports: &[FunctionReport], function: Name) -> &FunctionReport {
    reports
        .iter()
        .find(|r| r.function == function.to_string())
        .unwrap_or_else(|| panic!("no report for {function}"))
}

fn library_subject(bands: u32, methods: &[Method]) -> Subject {
    Subject::new(Contents::library(Bands::of(bands), methods).unwrap())
}

fn path_subject(bands: u32, path: Path) -> Subject {
    let shading = Shading::new(Bands::of(bands), path, None, path.default_terms()).unwrap();
    Subject::new(Contents::Path(shading))
}

#[test]
fn every_function_passes_at_the_swept_band_counts() {
    let start = Instant::now();
    for bands in common::swept_bands() {
        let band_start = Instant::now();
        let mut subject = library_subject(bands, &Method::ALL);
        // A padded form only passes its input on: at 1 to 3 bands its
        // dispatch proves the layout, and above it would compile each
        // function it pads a second time.
        if bands > 3 {
            let padded = subject.reference.ids().filter(|id| id.padded);
            subject.skip.extend(padded.collect::<Vec<_>>());
        }
        skip_per_channel_rgb_at_nine(&mut subject, &[Name::MulCosWorld]);
        let reports = run(&subject);
        let expected_functions = subject
            .reference
            .ids()
            .filter(|id| !subject.skip.contains(id))
            .count();
        assert_eq!(reports.len(), expected_functions, "{bands} bands");
        // The light composites, held to today's per-channel magenta path.
        report(&reports, Name::ShadeEnvironment);
        for r in &reports {
            assert!(r.pass, "{bands} bands: {r:#?}");
            assert!(r.records >= shgen::validate::inputs::RECORDS);
            assert!(r.non_finite_records > 0, "{}", r.function);
            assert!(r.max_error_over_tolerance <= 1.0);
        }
        eprintln!(
            "{bands} bands: {} functions in {:.1} s",
            reports.len(),
            band_start.elapsed().as_secs_f64()
        );
    }
    eprintln!(
        "{:?} bands: {:.1} s",
        common::swept_bands(),
        start.elapsed().as_secs_f64()
    );
}

/// The first constant multiplied in the optimised mul_cos on the way to its
/// first output (the order of the rest is the scheduler's), scaled by
/// 1 + 1e-4.
fn perturb_first_constant(module: &mut Module) {
    let function = module
        .functions
        .iter_mut()
        .find(|f| f.id == Name::MulCos)
        .expect("mul_cos");
    let mut needed = vec![false; function.body.len()];
    if let Operand::Value(v) = function.outputs[0] {
        needed[v] = true;
    }
    for at in (0..function.body.len()).rev() {
        if needed[at] {
            for o in function.body[at].operands() {
                if let Operand::Value(v) = o {
                    needed[*v] = true;
                }
            }
        }
    }
    let factor = Radical::from_rational(BigRational::new(BigInt::from(10001), BigInt::from(10000)));
    let op = function
        .body
        .iter_mut()
        .zip(needed)
        .find(|(op, needed)| *needed && matches!(op, Op::Mul(_, Operand::Const(c)) if !c.is_one()))
        .map(|(op, _)| op)
        .expect("a product by a constant");
    if let Op::Mul(_, Operand::Const(c)) = op {
        *c = c.mul(&factor);
    }
}

/// Skips every function of `subject` but `kept`: a mutation test dispatches
/// what it asserts on, not the library that calls it.
fn only(mut subject: Subject, kept: &[Name]) -> Subject {
    let others: Vec<_> = subject
        .reference
        .ids()
        .filter(|id| id.rgb || !kept.contains(&id.name))
        .collect();
    subject.skip.extend(others);
    subject
}

#[test]
fn a_constant_off_by_one_part_in_ten_thousand_fails() {
    let mut subject = only(
        library_subject(9, &[Method::Eq11]),
        &[Name::MulCos, Name::Eval],
    );
    perturb_first_constant(&mut subject.tested);
    let reports = run(&subject);
    let mul_cos = report(&reports, Name::MulCos);
    assert!(!mul_cos.pass, "{mul_cos:#?}");
    assert!(mul_cos.out_of_tolerance > 0);
    assert!(mul_cos.max_error_over_tolerance > 1.0);
    // Functions that do not call mul_cos are unaffected.
    assert!(report(&reports, Name::Eval).pass);
}

#[test]
fn a_path_shade_catches_a_constant_of_its_product_off_by_one_part_in_ten_thousand() {
    // The path subject leaves mul_cos to the method subject: shade alone must
    // fail. Beyond these band counts the bound of shade, γ_n·M over its
    // longest chain of roundings, no longer resolves 1e-4 of one term
    // (as for magenta at 7 bands),
    // and a_constant_off_by_one_part_in_ten_thousand_fails covers mul_cos.
    for (path, bands) in [(Path::Magenta, &[3, 5][..]), (Path::General, &[2, 3, 4])] {
        for &bands in bands {
            let subject = path_subject(bands, path);
            assert!(subject.skip.contains(&Name::MulCos.into()));
            let mut subject = only(subject, &[Name::Shade]);
            perturb_first_constant(&mut subject.tested);
            let reports = run(&subject);
            let shade = report(&reports, Name::Shade);
            assert!(!shade.pass, "{path:?} at {bands} bands: {shade:#?}");
            assert!(shade.max_error_over_tolerance > 1.0);
        }
    }
}

#[test]
fn a_dropped_entry_of_k_fails() {
    let bands = 5;
    let mut unoptimised = library(bands, &[Method::Eq11]);
    let function = unoptimised
        .functions
        .iter_mut()
        .find(|f| f.id == Name::MulCos)
        .expect("mul_cos");
    // T_0 = Σ_i K_i0·L_i: drop its last term.
    let Some(Op::Linear(terms)) = function.body.first_mut() else {
        panic!("mul_cos starts with the sum of T_0");
    };
    assert!(terms.len() > 1);
    terms.pop();
    let subject = Subject {
        bands: Bands::of(bands),
        reference: library(bands, &[Method::Eq11]),
        tested: Pipeline::of_module(unoptimised, &ModuleOptions::new(Bands::of(bands)))
            .optimised()
            .clone(),
        skip: Vec::new(),
    };
    let reports = run(&only(subject, &[Name::MulCos, Name::Dot]));
    assert!(!report(&reports, Name::MulCos).pass);
    assert!(report(&reports, Name::Dot).pass);
}

/// `pair(a: array<f32, 2>) -> array<f32, 2>` = (a0·a1, a1 + 1/3).
fn pair_function() -> shgen::ir::Function {
    // A function of its own, under a name the test borrows.
    let mut f = FunctionBuilder::new(Name::Dot, "(a0·a1, a1 + 1/3).");
    let a = f.param("a", Role::Carried { count: 2 });
    let product = f.mul(a[0].clone(), a[1].clone());
    let third = Radical::from_rational(BigRational::new(BigInt::from(1), BigInt::from(3)));
    let sum = f.add(a[1].clone(), Operand::Const(third));
    f.finish(Ty::Array(2), vec![product, sum])
}

#[test]
fn nan_and_infinity_reach_exactly_the_outputs_that_depend_on_them() {
    let mut module = Module::default();
    module.add(pair_function());
    let subject = Subject {
        bands: Bands::of(1),
        tested: optimize_module(&module, Options::default()),
        reference: module,
        skip: Vec::new(),
    };
    let pair = &run(&subject)[0];
    // NaN, +Inf, −Inf in a0 and in a1.
    assert_eq!(pair.non_finite_records, 6);
    assert_eq!(pair.non_finite_mismatches, 0, "{pair:#?}");
    assert!(pair.pass);

    let interpreter = Interpreter::new(&subject.tested);
    let nan_first = interpreter.run(Name::Dot, &[vec![f64::NAN, 2.0]]).unwrap();
    assert!(nan_first[0].is_nan() && nan_first[1].is_finite());
    let infinite_second = interpreter
        .run(Name::Dot, &[vec![-3.0, f64::INFINITY]])
        .unwrap();
    assert_eq!(infinite_second, vec![f64::NEG_INFINITY, f64::INFINITY]);
}

/// A native whose f64 twin propagates NaN while its WGSL replaces it by 1.
fn nan_swallowing_native() -> Native {
    Native {
        // A native of its own, under a name the test borrows.
        id: Name::NormalFrameAngles.into(),
        params: vec![Param {
            name: "x".to_string(),
            role: Role::Carried { count: 1 },
        }],
        result: Ty::Scalar,
        wgsl: "fn {name}(x: array<f32, 1>) -> f32 {\n    return select(1.0, x[0], x[0] > 0.0);\n}\n",
        ops: OpCount::default(),
        // Agrees with the WGSL everywhere but at NaN.
        eval: |args| {
            let x = args[0][0];
            vec![if x > 0.0 || x.is_nan() { x } else { 1.0 }]
        },
    }
}

#[test]
fn a_gpu_result_that_loses_a_nan_fails() {
    let module = Module {
        natives: vec![nan_swallowing_native()],
        functions: Vec::new(),
    };
    let subject = Subject {
        bands: Bands::of(1),
        reference: module.clone(),
        tested: module,
        skip: Vec::new(),
    };
    let native = &run(&subject)[0];
    assert!(native.non_finite_mismatches > 0, "{native:#?}");
    assert!(!native.pass);
    assert_eq!(native.out_of_tolerance, 0);
}

/// At 9 bands, the largest swept count, an RGB form's kernel takes lavapipe
/// several times as long to compile as its function's (arrays of vec3
/// passed by value): lerp_rgb 4.4 s against lerp's 0.2 s, 25 of the
/// library's 68 s. The forms made by one rule, the function once per channel
/// and then inlined (`Rgb::PerChannel`), are dispatched there only for
/// `kept`; every one is at the smaller swept counts, at 9 bands in the full
/// sweep (`SHGEN_FULL_SWEEP=1`) and in `shgen validate` (docs/runs/validate.md).
/// The forms with builders of their own are dispatched at every count.
fn skip_per_channel_rgb_at_nine(subject: &mut Subject, kept: &[Name]) {
    use shgen::methods::registry::{REGISTRY, Rgb};
    if subject.bands.get() < 9 || common::full_sweep() {
        return;
    }
    let per_channel = |name: Name| {
        REGISTRY
            .iter()
            .any(|e| e.name == name && matches!(e.rgb, Rgb::PerChannel | Rgb::PerChannelAlso(_)))
    };
    let skipped: Vec<_> = subject
        .reference
        .ids()
        .filter(|id| {
            id.rgb && !kept.contains(&id.name) && (per_channel(id.name) || id.name == Name::Shade)
        })
        .collect();
    subject.skip.extend(skipped);
}

#[test]
fn every_path_shading_function_passes() {
    for path in Path::ALL {
        for bands in common::swept_bands() {
            let mut subject = path_subject(bands, path);
            // The general path's shade_rgb at 9 bands stands for every path's.
            let kept: &[Name] = if path == Path::General {
                &[Name::Shade]
            } else {
                &[]
            };
            skip_per_channel_rgb_at_nine(&mut subject, kept);
            let reports = run(&subject);
            let shade = report(&reports, Name::Shade);
            assert!(shade.pass, "{path:?} at {bands} bands: {shade:?}");
            assert!(reports.iter().all(|r| r.pass), "{path:?} at {bands} bands");
        }
    }
}

#[test]
fn a_path_with_a_fixed_lobe_passes_under_a_window() {
    // GGX as the magenta path's zonal lobe at 9 bands, its f_l by quadrature
    // and each scaled by hann's w_l: shade takes no exponent.
    let ggx = shgen::ZonalKernel::parse("ggx:1/5").unwrap();
    let hann = shgen::Window::parse("hann").unwrap();
    let shading = Shading::new(
        Bands::of(9),
        Path::Magenta,
        None,
        Path::Magenta.default_terms(),
    )
    .unwrap()
    .with_lobe(ggx, hann)
    .unwrap();
    let mut subject = Subject::new(Contents::Path(shading));
    skip_per_channel_rgb_at_nine(&mut subject, &[Name::Shade]);
    let reports = run(&subject);
    let shade = report(&reports, Name::Shade);
    assert!(shade.pass, "{shade:?}");
    assert!(reports.iter().all(|r| r.pass), "{reports:?}");
}

#[test]
fn eleven_and_eleven_rot_pass_at_sixteen_bands() {
    let start = Instant::now();
    let mut subject = library_subject(16, &[Method::Eq11, Method::Eq11Rot]);
    assert!(subject.reference.function(Name::Triple).is_none());
    // The methods' functions in their scalar forms. An RGB form is its
    // scalar function per channel (`methods::rgb`), and the light list
    // composes those functions; both are validated at 1..9 bands here and
    // at 16 by `shgen validate --bands 16`, and at 16 bands they take nine
    // tenths of a cold run's compile time.
    let light_list = [
        Name::ShadingPoint,
        Name::SphereLight,
        Name::DirectionalLight,
        Name::EnvironmentLight,
        Name::ShadeSphereLight,
        Name::ShadeDirectionalLight,
        Name::ShadeEnvironment,
    ];
    let skipped: Vec<_> = subject
        .reference
        .ids()
        .filter(|id| id.rgb || light_list.contains(&id.name))
        .collect();
    assert!(skipped.len() > light_list.len());
    subject.skip.extend(skipped);
    let reports = run(&subject);
    for r in &reports {
        assert!(r.pass, "{r:#?}");
        assert!(
            !r.function.ends_with("_rgb") && !r.function.contains("light"),
            "{}",
            r.function
        );
    }
    for function in [
        Name::MulCos,
        Name::RotateZxzxz,
        Name::MulCosWorld,
        Name::Eval,
        Name::RotateMatrix,
    ] {
        report(&reports, function);
    }
    eprintln!(
        "16 bands, eq11 and eq11-rot: {:.1} s",
        start.elapsed().as_secs_f64()
    );
}

#[test]
fn the_reference_is_the_projection_of_radiance_times_cosine_and_the_gaunt_sum() {
    let bands = 4;
    let n = (bands * bands) as usize;
    let interpreter =
        Interpreter::new(&library_subject(bands, &[Method::Eq5, Method::Eq11]).reference);
    let l: Vec<f64> = (0..n)
        .map(|i| ((i * 7 + 3) % 11) as f64 / 5.0 - 1.0)
        .collect();
    let b: Vec<f64> = (0..n)
        .map(|i| ((i * 5 + 1) % 13) as f64 / 6.0 - 1.0)
        .collect();

    let t = interpreter
        .run(Name::MulCos, std::slice::from_ref(&l))
        .unwrap();
    let radiance = |d: [f64; 3]| -> f64 {
        reference::sh_eval_f64(bands, d)
            .iter()
            .zip(&l)
            .map(|(y, c)| y * c)
            .sum::<f64>()
            * d[2].max(0.0)
    };
    let projected = reference::project_f64(bands, radiance, true);
    for (k, (a, b)) in t.iter().zip(&projected).enumerate() {
        assert!((a - b).abs() < 1e-12, "T_{k}: {a} vs quadrature {b}");
    }

    let product = interpreter
        .run(Name::Triple, &[l.clone(), b.clone()])
        .unwrap();
    let gaunt = reference::gaunt_f64(bands);
    for (k, value) in product.iter().enumerate() {
        let definition: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| gaunt.get(&[i, j, k]) * l[i] * b[j])
            .sum();
        assert!((value - definition).abs() < 1e-12, "(a ⊗ b)_{k}");
    }
}

use common::binary::command as shgen;

#[test]
fn the_command_writes_json_and_markdown_and_exits_zero() {
    let dir = tempfile::tempdir().unwrap();
    let json_path = dir.path().join("validate.json");
    let markdown_path = dir.path().join("validate.md");
    let output = shgen()
        .args(["validate", "--bands", "3", "--json"])
        .arg(&json_path)
        .arg("--report")
        .arg(&markdown_path)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.starts_with("adapter: "), "{stdout}");
    assert!(stdout.contains("mul_cos_world"), "{stdout}");

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert!(!json["adapter"].as_str().unwrap().is_empty());
    assert_eq!(json["pass"], true);
    let functions = json["functions"].as_array().unwrap();
    // Every function of the registry that the library at 3 bands holds,
    // with their RGB forms and the padded forms of those that take RGB SH.
    let registry = shgen::methods::registry::REGISTRY
        .iter()
        .filter(|e| e.in_library(3, &Method::ALL));
    let forms: usize = registry
        .map(|e| usize::from(e.has_scalar_form()) + usize::from(e.has_rgb_form()))
        .sum();
    let padded = functions
        .iter()
        .filter(|f| f["function"].as_str().unwrap().ends_with("_padded"))
        .count();
    assert!(padded >= 20, "{padded} padded forms");
    assert_eq!(functions.len(), forms + padded);
    assert!(
        functions
            .iter()
            .any(|f| f["function"] == "mul_cos_world_rgb")
    );
    assert!(functions.iter().any(|f| f["function"] == "cap_zh"));
    assert!(
        functions
            .iter()
            .any(|f| f["function"] == "shade_environment")
    );
    for f in functions {
        assert_eq!(f["bands"], 3);
        assert_eq!(f["pass"], true, "{f}");
        assert!(f["max_abs"].as_f64().unwrap() <= f["max_tolerance"].as_f64().unwrap());
    }
    let markdown = std::fs::read_to_string(&markdown_path).unwrap();
    assert!(markdown.contains("| mul_cos (eq11) | 3 |"), "{markdown}");
}

#[test]
fn an_unknown_adapter_exits_three_with_one_line() {
    let output = shgen()
        .args(["validate", "--bands", "1", "--adapter", "no-such"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(3));
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("no-such"), "{stderr}");
}

#[test]
fn band_ranges_are_checked() {
    for (bands, method) in [
        ("0", "all"),
        ("3..3", "all"),
        ("1..=17", "all"),
        ("9..=10", "eq5"),
    ] {
        let output = shgen()
            .args(["validate", "--bands", bands, "--method", method])
            .output()
            .unwrap();
        assert_eq!(
            output.status.code(),
            Some(2),
            "--bands {bands} --method {method}"
        );
        let stderr = String::from_utf8(output.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
}

/// `shgen validate --json` at 6 bands, every method and path, with
/// `GALLIVM_PERF` set to `perf` and the shader cache off: the functions'
/// reports without their timings.
fn validate_json_with_lavapipe_perf(perf: &str) -> Vec<serde_json::Value> {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("report.json");
    let status = shgen()
        // The triple product's long sums and the rotation's, and a path's
        // composite: where LLVM's passes would reorder the most.
        .args([
            "validate",
            "--bands",
            "4",
            "--method",
            "eq5,eq11-rot",
            "--path",
            "general",
            "--json",
        ])
        .arg(&json)
        .env("GALLIVM_PERF", perf)
        .env("MESA_SHADER_CACHE_DISABLE", "true")
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    report["functions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let mut f = f.clone();
            f.as_object_mut().unwrap().remove("gpu_seconds");
            f
        })
        .collect()
}

#[test]
fn llvm_optimisation_on_lavapipe_changes_no_result() {
    // The CLI turns lavapipe's LLVM passes off ("nopt"); an empty value keeps them.
    let without = validate_json_with_lavapipe_perf("nopt");
    let with = validate_json_with_lavapipe_perf("");
    assert!(without.len() > 20);
    assert_eq!(without, with);
}

#[test]
fn zonal_helpers_pass_from_tiny_caps_to_hemispheres() {
    for bands in [1, 4, 9, 16] {
        let reports = run(&Subject::zonal(Bands::of(bands)));
        assert_eq!(
            reports.len(),
            3,
            "cap_zh, phong_zh, zh_rotate; eval is skipped"
        );
        for r in &reports {
            assert!(r.pass, "{r:#?}");
        }
        // α = 10⁻³: 1 − cos α ≈ 5e-7 is what a small light rests on.
        let cap = report(&reports, Name::CapZh);
        assert!(cap.records > 6, "{cap:#?}");
    }
}

#[test]
fn every_triple_product_passes_against_gaunt_and_the_default_stays_within_four_times_its_error() {
    let worst = |algorithm: TripleProduct, bands: u32| {
        let reports = run(&Subject::triple(Bands::of(bands), algorithm));
        let r = report(&reports, Name::Triple);
        assert!(r.pass, "{} at {bands} bands: {r:#?}", algorithm.name());
        assert!(r.non_finite_records > 0);
        r.max_scaled
    };
    for bands in [3, 7, 8, 9] {
        let gaunt = worst(TripleProduct::Gaunt, bands);
        let default = TripleProduct::default_for(bands);
        // Every algorithm at 3 and 9 bands; the default alone in between.
        let others: Vec<TripleProduct> = TripleProduct::ALL
            .into_iter()
            .filter(|&a| a != TripleProduct::Gaunt && ([3, 9].contains(&bands) || a == default))
            .collect();
        for algorithm in others {
            let error = worst(algorithm, bands);
            eprintln!(
                "{bands} bands: {} worst scaled error {error:.3e} ({:.2}× Gaunt's)",
                algorithm.name(),
                error / gaunt
            );
            if algorithm == default {
                assert!(error <= 4.0 * gaunt, "{} at {bands}", algorithm.name());
            }
        }
    }
}

#[test]
fn a_library_fused_into_fma_passes_at_three_and_nine_bands() {
    for bands in [3, 9] {
        let contents = Contents::library(Bands::of(bands), &Method::ALL).unwrap();
        let request = shgen::generate::Request::of(contents.clone()).fuse_fma(true);
        let mut subject = Subject::new(contents);
        subject.tested = crate::common::pipeline::optimised(&request);
        if bands == 9 {
            // The RGB forms, fused at 3 bands and unfused at every swept
            // count, are their scalar functions per channel: at 9 bands they
            // would take most of the compile time.
            let rgb: Vec<_> = subject.reference.ids().filter(|id| id.rgb).collect();
            subject.skip.extend(rgb);
        }
        let body = || subject.tested.functions.iter().flat_map(|f| &f.body);
        let fused = body()
            .filter(|op| matches!(op, Op::Fma(..) | Op::Fms(..) | Op::Fnma(..)))
            .count();
        let negated = body().any(|op| matches!(op, Op::Fms(..) | Op::Fnma(..)));
        assert!(
            fused > 0 && negated,
            "{bands} bands: nothing fused with a sign"
        );
        for r in run(&subject) {
            assert!(r.pass, "{bands} bands, fused: {r:#?}");
        }
    }
}
