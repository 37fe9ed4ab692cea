//! Products by zonal functions (`--zonal`): the specs, the emitted
//! functions, their op counts, and their validation on the GPU.

use crate::common;

use std::sync::{LazyLock, Mutex};

use common::binary::{failure, shgen};
use shgen::bands::Bands;
use shgen::brackets::ZonalKernel;
use shgen::exact::Cut;
use shgen::generate::Contents;
use shgen::gpu::AdapterChoice;
use shgen::ir::{FunctionId, Name};
use shgen::methods::paths::Shading;
use shgen::report::ops;
use shgen::validate::{Subject, open_devices, validate};
use shgen::{Builder, Lang, Method, Path, Terms};

/// The kinds the README's op table lists.
const SPECS: [&str; 4] = ["cos-cap:1/2", "cap:0", "cos-pow:2", "phong:8"];

fn kernels() -> Vec<ZonalKernel> {
    SPECS.map(|s| ZonalKernel::parse(s).unwrap()).to_vec()
}

fn stdout(args: &[&str]) -> String {
    let output = shgen(args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// `coeffs --bracket zonal-coefficients` lists f_l exactly: for
/// Henyey–Greenstein √((2l+1)/(4π))·g^l, for g = −1/2 of alternating sign.
#[test]
fn coeffs_lists_the_henyey_greenstein_coefficients_exactly() {
    let output = shgen(&[
        "coeffs",
        "--bands",
        "5",
        "--bracket",
        "zonal-coefficients",
        "--zonal",
        "hg:-1/2",
        "--format",
        "json",
    ]);
    assert!(output.status.success(), "{output:?}");
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let entries = json["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 5, "{json}");
    for (l, entry) in entries.iter().enumerate() {
        let g_l = (-0.5f64).powi(l as i32);
        let wanted = ((2 * l + 1) as f64 / (4.0 * std::f64::consts::PI)).sqrt() * g_l;
        let value = entry["value"].as_f64().unwrap();
        assert!((value - wanted).abs() < 1e-15, "l = {l}: {entry}");
    }
    assert_eq!(entries[1]["exact"], "-sqrt(3/16)/sqrt(pi)", "{json}");
}

#[test]
fn bad_specs_exit_2_with_one_line() {
    for (args, says) in [
        (
            vec![
                "coeffs",
                "--bracket",
                "zonal",
                "--bands",
                "3",
                "--zonal",
                "cap:2",
            ],
            "C must be in [-1, 1]",
        ),
        (
            vec![
                "coeffs",
                "--bracket",
                "zonal",
                "--bands",
                "3",
                "--zonal",
                "cos-cap:1",
            ],
            "C must be in [0, 1)",
        ),
        (
            vec!["emit", "--bands", "3", "--zonal", "hg:1"],
            "g must be in (-1, 1)",
        ),
        (
            vec!["emit", "--bands", "3", "--zonal", "wrap:-1/2"],
            "W must be in [0, 1]",
        ),
        (
            vec!["emit", "--bands", "3", "--zonal", "ggx:0"],
            "α must be in (0, 1]",
        ),
        (
            vec!["validate", "--bands", "3", "--zonal", "ggx:-1/5"],
            "α must be in (0, 1]",
        ),
        (
            vec!["emit", "--bands", "3", "--zonal", "schlick:1"],
            "k must be in (-1, 1)",
        ),
        (
            vec!["emit", "--bands", "3", "--zonal", "cornette-shanks:-1"],
            "g must be in (-1, 1)",
        ),
        (
            vec!["coeffs", "--bands", "3", "--bracket", "zonal-coefficients"],
            "--bracket zonal-coefficients needs --zonal SPEC",
        ),
        (
            vec!["validate", "--bands", "3", "--zonal", "hg:-5/4"],
            "g must be in (-1, 1)",
        ),
        (
            vec![
                "coeffs",
                "--bracket",
                "zonal",
                "--bands",
                "3",
                "--zonal",
                "cos-pow:1.5",
            ],
            "K must be an integer",
        ),
        (
            vec![
                "coeffs",
                "--bracket",
                "zonal",
                "--bands",
                "3",
                "--zonal",
                "phong:-2",
            ],
            "S must be an integer",
        ),
        (
            vec!["coeffs", "--bracket", "zonal", "--bands", "3"],
            "--bracket zonal needs --zonal SPEC",
        ),
        (
            vec![
                "coeffs",
                "--bracket",
                "gaunt",
                "--bands",
                "3",
                "--zonal",
                "cos",
            ],
            "--zonal is for --bracket zonal",
        ),
        (
            vec!["emit", "--bands", "3", "--zonal", "cap:x"],
            "is not a rational number",
        ),
        (
            vec![
                "emit", "--bands", "3", "--path", "magenta", "--zonal", "cap:0",
            ],
            "zonal products are for the library",
        ),
    ] {
        let (code, line) = failure(&shgen(&args));
        assert_eq!(code, 2, "{args:?}");
        assert!(line.contains(says), "{args:?}: {line}");
    }
}

#[test]
fn zh_files_are_read_or_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        format!("zh:{}", path.display())
    };
    let too_many = format!("[{}]", vec!["1"; 32].join(","));
    for (spec, says) in [
        (
            write("words.json", "[1, \"a\"]"),
            "expected a JSON array of numbers",
        ),
        (
            write("empty.json", "[]"),
            "expected 1 to 31 coefficients, got 0",
        ),
        (write("many.json", &too_many), "got 32"),
        ("zh:/no/such/file.json".to_string(), "No such file"),
    ] {
        let (code, line) = failure(&shgen(&[
            "coeffs",
            "--bracket",
            "zonal",
            "--bands",
            "3",
            "--zonal",
            &spec,
        ]));
        assert_eq!(code, 2, "{spec}");
        assert!(line.contains(says), "{spec}: {line}");
    }
    // The same numbers in two files give one name; other numbers another.
    let a = ZonalKernel::parse(&write("a.json", "[1, 0.5]")).unwrap();
    let b = ZonalKernel::parse(&write("b.json", "[1.0, 0.5]")).unwrap();
    let c = ZonalKernel::parse(&write("c.json", "[1, 0.25]")).unwrap();
    assert_eq!(a.function_suffix(), b.function_suffix());
    assert_ne!(a.function_suffix(), c.function_suffix());
    // The emitted doc says where exactness ends.
    let wgsl = stdout(&[
        "emit",
        "--bands",
        "2",
        "--include",
        "--method",
        "eq11",
        "--zonal",
        &write("d.json", "[1, 0.5]"),
    ]);
    assert!(wgsl.contains("exact only from that input on"), "{wgsl}");
}

#[test]
fn coeffs_lists_the_exact_entries() {
    let table = stdout(&[
        "coeffs",
        "--bracket",
        "zonal",
        "--zonal",
        "cos-cap:1/2",
        "--bands",
        "2",
    ]);
    // K^f_00 = ∫_{z≥1/2} z/(4π) dω = (1/2)(1 − 1/4)/2 = 3/16.
    assert!(
        table
            .lines()
            .any(|l| l.split_whitespace().collect::<Vec<_>>() == ["0", "0", "3/16", "1.875e-1"]),
        "{table}"
    );
    let json = stdout(&[
        "coeffs",
        "--bracket",
        "zonal",
        "--zonal",
        "phong:8",
        "--bands",
        "2",
        "--format",
        "json",
    ]);
    let json: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(json["zonal"], "phong:8");
    // The normalised lobe integrates to 1: K^f_00 = 1/(4π).
    assert_eq!(json["entries"][0]["exact"], "1/(4*pi)");
}

#[test]
fn emit_adds_each_product_in_both_frames_and_channel_forms() {
    let generated = Builder::new(3)
        .methods(&[Method::Eq11])
        .zonal(&kernels())
        .include(true)
        .generate()
        .unwrap();
    let wgsl = String::from_utf8(generated.get(Lang::Wgsl).unwrap().as_bytes().to_vec()).unwrap();
    for name in [
        "zonal_cos_cap_1_2",
        "zonal_cap_0",
        "zonal_cos_pow2",
        "zonal_phong8",
    ] {
        for form in ["", "_rgb", "_world", "_world_rgb"] {
            assert!(
                wgsl.contains(&format!("fn sh_mul_{name}{form}(")),
                "{name}{form}"
            );
        }
    }
    // The header records the specs as given.
    assert!(wgsl.contains("--zonal cos-cap:1/2,cap:0,cos-pow:2,phong:8 "));
    // `cos` is Eq. 11: the same body as mul_cos.
    let with_cos = Builder::new(5)
        .methods(&[Method::Eq11])
        .zonal(&[ZonalKernel::Cos])
        .include(true)
        .generate()
        .unwrap();
    let text = String::from_utf8(with_cos.get(Lang::Wgsl).unwrap().as_bytes().to_vec()).unwrap();
    let body = |name: &str| {
        let start = text.find(&format!("fn {name}(")).unwrap();
        let open = start + text[start..].find('{').unwrap();
        let close = open + text[open..].find("\n}\n").unwrap();
        text[open..close].to_string()
    };
    assert_eq!(body("sh_mul_zonal_cos"), body("sh_mul_cos"));
}

#[test]
fn ops_counts_each_product_beside_eq11_and_the_triple_product() {
    let bands: Vec<Bands> = [3, 9].map(Bands::of).to_vec();
    let mut with_cos = kernels();
    with_cos.push(ZonalKernel::Cos);
    let rows = ops::zonal_count(&with_cos, &bands, false).unwrap();
    let total = |product: &str, n: u32| {
        rows.iter()
            .find(|r| r.product == product && r.bands == n)
            .unwrap_or_else(|| panic!("{product} at {n}"))
            .cost
            .total
    };
    for n in [3, 9] {
        assert_eq!(total("cos", n), total("mul_cos (eq11)", n), "{n} bands");
        for spec in SPECS {
            // A constant sparse matrix: far below the triple product.
            let margin = if n == 9 { 15 } else { 5 };
            assert!(
                total(spec, n) * margin < total("triple (eq5)", n),
                "{spec} at {n}"
            );
            assert!(total(&format!("{spec} world"), n) > total(spec, n));
        }
    }
    let table = ops::zonal_table(&rows);
    assert!(table.contains("| cos-cap:1/2 |"), "{table}");
}

static GPUS: LazyLock<Mutex<Vec<shgen::gpu::Gpu>>> = LazyLock::new(|| {
    Mutex::new(open_devices(&AdapterChoice::Auto).unwrap_or_else(|e| panic!("{e}")))
});

#[test]
fn the_products_pass_validation_at_3_and_9_bands() {
    let gpus = GPUS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    for bands in [3, 9] {
        let contents =
            Contents::library_with_zonal(Bands::of(bands), &[Method::Eq11], &kernels()).unwrap();
        let mut subject = Subject::new(contents);
        // The library's own functions are validate.rs's. The RGB forms (each
        // product per channel, `methods::rgb`) at 3 bands, where they cost
        // least: at 9 they took half of this test's cold compile time. Their
        // padded forms only pass their input on, as every padded form
        // that validate.rs dispatches does.
        let is_zonal =
            |id: &FunctionId| matches!(id.name, Name::MulZonal(_) | Name::MulZonalWorld(_));
        let forms = if bands == 3 { 4 } else { 2 };
        subject.skip.extend(
            subject
                .reference
                .ids()
                .filter(|id| !is_zonal(id) || id.padded || (id.rgb && bands != 3)),
        );
        let reports = validate(&gpus, &subject, &|_| {}).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(reports.len(), SPECS.len() * forms, "{bands} bands");
        for r in reports {
            assert!(
                r.pass && r.records > 0,
                "{} at {bands} bands: {}",
                r.function,
                r.max_error_over_tolerance
            );
        }
    }
}

#[test]
fn a_shading_through_a_visibility_cone_passes_validation() {
    let gpus = GPUS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    for (bands, method) in [(3, Method::Eq11), (9, Method::Eq11Rot)] {
        let shading = Shading::new(Bands::of(bands), Path::Magenta, Some(method), Terms::BOTH)
            .unwrap()
            .with_cone(Cut::new(1, 2))
            .unwrap();
        let kernel = ZonalKernel::CosCap(Cut::new(1, 2).unwrap());
        let product = match method {
            Method::Eq11 => Name::MulZonal(kernel),
            _ => Name::MulZonalWorld(kernel),
        };
        assert_eq!(shading.product(), Some(product));
        assert!(shading.module().function(product).is_some());
        // shade, and shade_rgb against shade per channel.
        let reports = validate(&gpus, &Subject::new(Contents::Path(shading)), &|_| {})
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(reports.iter().any(|r| r.function == "shade_rgb"));
        for r in reports {
            assert!(
                r.pass,
                "{} at {bands} bands: {}",
                r.function, r.max_error_over_tolerance
            );
        }
    }
    // Only the magenta path with Eq. 11 takes a cone.
    let prt = Shading::new(Bands::of(3), Path::Prt, None, Terms::BOTH).unwrap();
    assert!(prt.with_cone(Cut::new(1, 2)).is_err());
}

#[test]
fn a_scene_with_a_cone_emits_the_cos_cap_product() {
    let dir = tempfile::tempdir().unwrap();
    let cone = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cone.toml");
    let output = shgen(&["scene", cone, "-o", dir.path().to_str().unwrap()]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let wgsl = std::fs::read_to_string(dir.path().join("cone.wgsl")).unwrap();
    assert!(wgsl.contains("fn sh_mul_zonal_cos_cap_1_2_world("));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["path"], "magenta");
    assert_eq!(report["light_list"], false);
    // A cone outside [0, 1) is refused with one line.
    let text = std::fs::read_to_string(cone).unwrap();
    for (written, says) in [
        ("1.5", "C must be in [0, 1)"),
        ("\"x\"", "not a rational number"),
    ] {
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, text.replace("\"1/2\"", written)).unwrap();
        let (code, line) = failure(&shgen(&[
            "scene",
            bad.to_str().unwrap(),
            "-o",
            dir.path().to_str().unwrap(),
        ]));
        assert_eq!(code, 2);
        assert!(line.contains(says), "{line}");
    }
    // A number is read by its decimal digits: 0.5 is 1/2 (at 3 bands, which
    // name the same product).
    let half = dir.path().join("half.toml");
    let half_text = text
        .replace("\"1/2\"", "0.5")
        .replace("bands = 9", "bands = 3");
    assert_ne!(half_text, text.replace("\"1/2\"", "0.5"));
    std::fs::write(&half, half_text).unwrap();
    let out = dir.path().join("half");
    assert!(
        shgen(&["scene", half.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .status
            .success()
    );
    assert!(
        std::fs::read_to_string(out.join("half.wgsl"))
            .unwrap()
            .contains("mul_zonal_cos_cap_1_2")
    );
}
