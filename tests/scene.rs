//! `shgen scene` end to end: the example scenes' decisions, the emitted
//! functions, and bad files.

use crate::common;

use std::path::{Path, PathBuf};

use common::naga_count::reachable_from;
use proptest::prelude::*;
use shgen::generate::Request;
use shgen::ir::{Name, OpCount};
use shgen::methods::Method;
use shgen::scene::{Format, parse};

use common::binary::shgen;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

/// Runs the scene and returns the parsed report.
fn run_scene(scene: &Path, out: &Path) -> serde_json::Value {
    let output = shgen(&[
        "scene",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let report = std::fs::read_to_string(out.join("report.json")).unwrap();
    assert!(out.join("report.md").exists());
    serde_json::from_str(&report).unwrap()
}

/// Checks that the WGSL holds exactly the report's functions, and that those
/// are exactly what the shading function reaches.
fn check_emitted_functions(report: &serde_json::Value, wgsl: &Path) {
    let text = std::fs::read_to_string(wgsl).unwrap();
    // naga_oil's directive is no WGSL.
    let text: String = text
        .lines()
        .filter(|line| !line.starts_with("#define_import_path"))
        .map(|line| format!("{line}\n"))
        .collect();
    let (module, _) = shgen::backends::parse(&text).unwrap();
    let mut emitted: Vec<String> = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .collect();
    emitted.sort();
    let mut reported = function_names(report);
    reported.sort();
    assert_eq!(emitted, reported);
    let shade = report["shading_function"].as_str().unwrap();
    let shade = &shade[..shade.find('(').unwrap()];
    // A path's module holds its RGB shade too; a light set's shade is RGB.
    let rgb = format!("{shade}_rgb");
    let roots: Vec<&str> = [shade, rgb.as_str()]
        .into_iter()
        .filter(|name| emitted.iter().any(|e| e == name))
        .collect();
    assert_eq!(reachable_from(&module, &roots), emitted);
}

fn function_names(report: &serde_json::Value) -> Vec<String> {
    report["functions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap().to_string())
        .collect()
}

fn decision(report: &serde_json::Value) -> (String, String, u64) {
    (
        report["path"].as_str().unwrap().to_string(),
        report["method"].as_str().unwrap_or("none").to_string(),
        report["bands"].as_u64().unwrap(),
    )
}

fn function_ops(report: &serde_json::Value, name: &str) -> serde_json::Value {
    report["functions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["name"] == name)
        .unwrap_or_else(|| panic!("{name} is reported"))["ops"]
        .clone()
}

fn rmse_at(report: &serde_json::Value, bands: u64) -> f64 {
    report["expected_rmse"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["bands"] == bands)
        .unwrap_or_else(|| panic!("no error at {bands} bands"))["rmse"]
        .as_f64()
        .unwrap()
}

/// The rows of `shgen bench --scene SCENE --methods eq11` at `bands` under `window`.
fn bench_eq11(scene: &Path, bands: &str, window: &str) -> Vec<serde_json::Value> {
    let out = tempfile::tempdir().unwrap();
    let output = shgen(&[
        "bench",
        "--scene",
        scene.to_str().unwrap(),
        "--bands",
        bands,
        "--methods",
        "eq11",
        "--window",
        window,
        "--out",
        out.path().to_str().unwrap(),
        // The RMSE against the first reference alone is compared: no other
        // reference, no timing, no compiler statistics.
        "--references",
        "1",
        "--time-limit",
        "0",
        "--compile-for",
        "none",
        "--history",
        "none",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("results.json")).unwrap())
            .unwrap();
    results["scenes"][0]["rows"].as_array().unwrap().clone()
}

/// `text` as a scene file named `name` in a new folder, with the folder.
fn scene_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

#[test]
fn paper_scene_takes_the_light_list_of_the_magenta_path_at_nine_bands() {
    let out = tempfile::tempdir().unwrap();
    let report = run_scene(&example("paper.toml"), out.path());
    assert_eq!(decision(&report), ("magenta".into(), "eq11-rot".into(), 9));
    assert_eq!(report["light_list"], true);
    assert_eq!(
        report["shading_function"],
        "sh_shade(n, r, s, albedo, specular, sphere0_direction, sphere0_cos_half, \
         sphere0_radiance, sphere1_direction, sphere1_cos_half, sphere1_radiance)"
    );
    check_emitted_functions(&report, &out.path().join("paper.wgsl"));
    assert!(out.path().join("paper.glsl").exists());
    // The shader on RDNA2's and RDNA3's compiler, through both front ends:
    // two sphere lights at 9 bands fit without a spill.
    let statistics = report["compiled"]["statistics"]
        .as_array()
        .expect("compiled");
    assert_eq!(statistics.len(), 4, "{statistics:?}");
    for s in statistics {
        assert_eq!(s["spilled_vgprs"], 0, "{s}");
        assert_eq!(s["spilled_sgprs"], 0, "{s}");
        assert!(s["vgprs"].as_u64().unwrap() <= 132, "{s}");
    }
    let markdown = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(markdown.contains("| navi21 | glslang | "), "{markdown}");
    // G = K·F and the lights' harmonics are streamed into the light-list
    // functions, so neither mul_cos nor eval is called.
    let functions = report["functions"].as_array().unwrap();
    for name in ["sh_mul_cos", "sh_eval"] {
        assert!(functions.iter().all(|f| f["name"] != name), "{name}");
    }
    // The counts are those of the library's same functions.
    let request = Request::new(9).methods(&[Method::Eq11Rot]);
    let counts = OpCount::of_module(&crate::common::pipeline::optimised(&request));
    let reported = |name: Name| -> OpCount {
        serde_json::from_value(function_ops(&report, &format!("sh_{name}"))).unwrap()
    };
    for name in [Name::ShadingPoint, Name::SphereLight] {
        assert_eq!(reported(name), counts[&name.into()], "{name}");
    }
    // Two RGB sphere lights: the point once, each light once.
    let total = |ops: &serde_json::Value| -> u64 {
        serde_json::from_value::<OpCount>(ops.clone())
            .unwrap()
            .total()
    };
    let per_pixel = &report["ops_per_pixel"];
    let light_list = total(&per_pixel["light_list"]);
    assert_eq!(
        light_list,
        reported(Name::Shade).total(),
        "the shading function is the light list"
    );
    assert!(light_list <= 2_100, "{light_list}");
    assert_eq!(
        light_list,
        (reported(Name::ShadingPoint) + reported(Name::SphereLight) * 2).total() + 3,
        "the point, two lights and the three adds of their sum"
    );
    assert!(total(&per_pixel["per_channel"]) > 7 * light_list);
    let markdown = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(markdown.contains("| light list |") && markdown.contains("| per channel |"));
    assert_eq!(report["expected_rmse"].as_array().unwrap().len(), 1);
    assert!(rmse_at(&report, 9) > 0.0);
}

#[test]
fn paper_scene_with_max_rmse_gets_the_fewest_bands_that_shgen_bench_confirms() {
    let out = tempfile::tempdir().unwrap();
    let scene = example("paper-rmse.toml");
    let report = run_scene(&scene, out.path());
    let (path, method, bands) = decision(&report);
    assert_eq!((path.as_str(), method.as_str()), ("magenta", "eq11-rot"));
    assert!((2..=9).contains(&bands), "{bands}");
    assert!(
        report["measured_by"]
            .as_str()
            .unwrap()
            .starts_with("shgen bench --scene")
    );
    assert_eq!(report["expected_rmse"].as_array().unwrap().len(), 9);
    check_emitted_functions(&report, &out.path().join("paper-rmse.wgsl"));

    // shgen bench on the same file, at the chosen band count and one fewer.
    let rows = bench_eq11(&scene, &format!("{},{bands}", bands - 1), "none");
    let measured = |b: u64| {
        rows.iter().find(|r| r["bands"] == b).unwrap()["rmse_x100"]
            .as_f64()
            .unwrap()
            / 100.0
    };
    let max_rmse = 0.0025;
    assert!(
        measured(bands) <= max_rmse,
        "{} at {bands} bands",
        measured(bands)
    );
    assert!(
        measured(bands - 1) > max_rmse,
        "{} at {} bands",
        measured(bands - 1),
        bands - 1
    );
    assert_same_rmse(measured(bands), rmse_at(&report, bands), "");
}

/// The bench reports RMSE × 100, the scene the RMSE: the same f64 but for
/// the rounding of the scaling.
fn assert_same_rmse(bench: f64, scene: f64, what: &str) {
    assert!(
        (bench - scene).abs() <= 1e-12 * scene.abs(),
        "{what}: bench {bench}, scene {scene}"
    );
}

#[test]
fn max_rmse_tries_the_windows_in_order_as_shgen_bench_measures_them() {
    let text = std::fs::read_to_string(example("paper-rmse.toml"))
        .unwrap()
        .replace(
            "max_bands = 9",
            "max_bands = 9\nwindow = [\"sinc4\", \"none\"]",
        );
    let (dir, scene) = scene_file("paper-rmse.toml", &text);
    let report = run_scene(&scene, &dir.path().join("out"));
    let tried = report["expected_rmse"].as_array().unwrap();
    assert_eq!(tried.len(), 2 * 9, "every band count under both windows");
    let entry = |bands: u64, window: &str| {
        tried
            .iter()
            .find(|e| e["bands"] == bands && e["window"] == window)
            .unwrap()
    };
    let at = |bands: u64, window: &str| entry(bands, window)["rmse"].as_f64().unwrap();
    // The first (bands, window), band counts outer, that reaches max_rmse.
    let max_rmse = 0.0025;
    let chosen = tried
        .iter()
        .find(|e| e["rmse"].as_f64().unwrap() <= max_rmse)
        .unwrap();
    let (bands, window) = (
        report["bands"].as_u64().unwrap(),
        report["window"].as_str().unwrap(),
    );
    assert_eq!(
        (
            chosen["bands"].as_u64().unwrap(),
            chosen["window"].as_str().unwrap()
        ),
        (bands, window)
    );
    // sinc4 blurs the highlights: it costs accuracy at every band count from 2.
    for b in 2..=9 {
        assert!(at(b, "sinc4") > at(b, "none"), "{b} bands");
    }
    let wgsl = std::fs::read_to_string(dir.path().join("out/paper-rmse.wgsl")).unwrap();
    assert_eq!(wgsl.contains("Windowed by sinc4"), window == "sinc4");

    // shgen bench renders the same numbers.
    for row in bench_eq11(&scene, &bands.to_string(), "sinc4") {
        let window = row["window"].as_str().unwrap();
        assert_same_rmse(
            row["rmse_x100"].as_f64().unwrap() / 100.0,
            at(bands, window),
            window,
        );
        for ringing in ["negative_share", "most_negative"] {
            assert_eq!(row[ringing], entry(bands, window)[ringing], "{window}");
        }
    }
}

#[test]
fn a_window_scales_the_lobe_of_a_path_and_changes_its_expected_error() {
    let plain = std::fs::read_to_string(example("prt.toml")).unwrap();
    let (dir, scene) = scene_file(
        "prt.toml",
        &plain.replace("[target]", "[target]\nwindow = \"hann\""),
    );
    let report = run_scene(&scene, &dir.path().join("out"));
    assert_eq!(report["window"], "hann");
    assert_eq!(report["window_reason"], "given by target.window");
    let plain_report = run_scene(&example("prt.toml"), &dir.path().join("plain"));
    assert_eq!(plain_report["window"], "none");
    let bands = report["bands"].as_u64().unwrap();
    let (windowed, unwindowed) = (rmse_at(&report, bands), rmse_at(&plain_report, bands));
    assert!(windowed != unwindowed, "{windowed} against {unwindowed}");
    // The windowed lobe rings less deep over the same shading points.
    let most_negative = |report: &serde_json::Value| {
        report["expected_rmse"][0]["most_negative"]
            .as_f64()
            .unwrap()
    };
    assert!(
        most_negative(&plain_report) < 0.0 && most_negative(&report) > most_negative(&plain_report),
        "{} against {}",
        most_negative(&report),
        most_negative(&plain_report)
    );
    let wgsl = std::fs::read_to_string(dir.path().join("out/prt.wgsl")).unwrap();
    assert!(wgsl.contains("Windowed by hann"));
    check_emitted_functions(&report, &dir.path().join("out/prt.wgsl"));
}

#[test]
fn diffuse_environment_takes_the_irradiance_path_with_row_zero_of_k() {
    let out = tempfile::tempdir().unwrap();
    let report = run_scene(&example("environment.toml"), out.path());
    let (path, method, bands) = decision(&report);
    assert_eq!((path.as_str(), method.as_str()), ("irradiance", "none"));
    assert_eq!(report["shading_function"], "sh_shade(l, n, albedo)");
    // The fewest bands under max_rmse = 0.01, measured on the CPU (the bench
    // has no environment light).
    assert!(
        report["measured_by"]
            .as_str()
            .unwrap()
            .starts_with("the CPU")
    );
    assert!(rmse_at(&report, bands) <= 0.01);
    if bands > 1 {
        assert!(rmse_at(&report, bands - 1) > 0.01);
    }
    // The environment has 3 bands, so 3-band shading is exact up to the reference's rays.
    assert!(rmse_at(&report, 3) < 1e-4);
    let mut functions = function_names(&report);
    functions.sort();
    assert_eq!(
        functions,
        ["sh_eval", "sh_irradiance", "sh_shade", "sh_shade_rgb"],
        "no product"
    );
    check_emitted_functions(&report, &out.path().join("environment.wgsl"));
    assert!(out.path().join("environment.spv").exists());
}

#[test]
fn static_visibility_takes_the_prt_path() {
    let out = tempfile::tempdir().unwrap();
    let report = run_scene(&example("prt.toml"), out.path());
    assert_eq!(decision(&report), ("prt".into(), "none".into(), 5));
    assert_eq!(
        report["shading_function"],
        "prt_shade(l, t_vis, r, s, albedo, specular)"
    );
    assert!(function_names(&report).contains(&"prt_triple".to_string()));
    check_emitted_functions(&report, &out.path().join("prt.wgsl"));
    assert!(out.path().join("prt.metal").exists());
}

#[test]
fn fully_dynamic_scene_takes_the_general_path() {
    let out = tempfile::tempdir().unwrap();
    let report = run_scene(&example("dynamic.toml"), out.path());
    assert_eq!(decision(&report), ("general".into(), "eq11-rot".into(), 4));
    // Phong alone: no albedo and no diffuse term.
    assert_eq!(
        report["shading_function"],
        "sh_shade(l, v, n, r, s, specular)"
    );
    assert!(function_names(&report).contains(&"sh_triple".to_string()));
    check_emitted_functions(&report, &out.path().join("dynamic.wgsl"));
    let wgsl = std::fs::read_to_string(out.path().join("dynamic.wgsl")).unwrap();
    assert!(wgsl.contains("#define_import_path scene::dynamic"));
    assert!(out.path().join("dynamic.hlsl").exists());
}

const GOOD: &str = r#"visibility = "none"
[[lights.spherical]]
position = [0, 0, 3]
radius = 1
radiance = [1, 1, 1]
[brdf.lambert]
albedo = [0.5, 0.5, 0.5]
[target]
bands = 3
[outputs]
languages = ["wgsl"]
"#;

/// Runs a bad scene: exit 2, one stderr line, nothing in the output directory.
fn rejected(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bad.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("out");
    let output = shgen(&[
        "scene",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr:?}");
    assert!(!out.exists(), "nothing written");
    stderr
}

#[test]
fn good_scene_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("good.toml");
    std::fs::write(&scene, GOOD).unwrap();
    let report = run_scene(&scene, &dir.path().join("out"));
    assert_eq!(decision(&report).0, "irradiance");
}

#[test]
fn unknown_key_is_rejected_with_its_position() {
    let stderr = rejected(&GOOD.replace("radius = 1", "radius = 1\nradios = 2"));
    assert!(
        stderr.contains("bad.toml:5:1: unknown field `radios`"),
        "{stderr}"
    );
}

#[test]
fn wrong_type_is_rejected_with_its_position() {
    let stderr = rejected(&GOOD.replace("radius = 1", "radius = \"big\""));
    assert!(
        stderr.contains("bad.toml:4:10: invalid type: string"),
        "{stderr}"
    );
}

#[test]
fn impossible_values_are_rejected() {
    let cases = [
        (
            GOOD.replace("radius = 1", "radius = -1"),
            "radius must be positive",
        ),
        (
            GOOD.replace("[target]", "[brdf.phong]\nexponent = [0.5, 8]\n[target]"),
            "exponent must be at least 1",
        ),
        (
            GOOD.replace("bands = 3", "bands = 0"),
            "target.bands must be at least 1",
        ),
        (
            GOOD.replace("bands = 3", "max_rmse = 0\nmax_bands = 4"),
            "max_rmse must be positive",
        ),
        (
            GOOD.replace("visibility = \"none\"", "visibility = \"dynamic\"")
                .replace("bands = 3", "bands = 10")
                .replace("[target]", "[dynamic]\nlight = true\n[target]"),
            "target.bands must be 1 to 9 for the general path",
        ),
        (
            GOOD.replace("bands = 3", "bands = 3\nwindow = \"box:3\""),
            "target.window: unknown window 'box'",
        ),
        (
            GOOD.replace("bands = 3", "bands = 3\nwindow = 3"),
            "bad.toml:10:10: a window such as \"hann\" or \"sinc4:9\", or a list of them",
        ),
        (
            GOOD.replace("visibility = \"none\"", "visibility = { cone_cos = true }"),
            "bad.toml:1:14: a number or a fraction such as \"1/2\"",
        ),
        (
            GOOD.replace("bands = 3", "bands = 3\nwindow = [\"hann\", \"none\"]"),
            "target.window: with target.bands, one window",
        ),
        (
            GOOD.replace("bands = 3", "max_rmse = 0.1\nmax_bands = 4\nwindow = []"),
            "target.window is an empty list",
        ),
        (
            GOOD.replace(
                "bands = 3",
                "max_rmse = 0.1\nmax_bands = 4\nwindow = [\"hann\", \"hann\"]",
            ),
            "target.window: 'hann' appears twice",
        ),
        (
            GOOD.replace("bands = 3", "bands = 3\nwindow = \"hann\""),
            "this scene's code has neither",
        ),
        (
            GOOD.replace(r#"["wgsl"]"#, "[\"spirv\"]\nimport_path = \"my::sh\""),
            "outputs.import_path is for wgsl, which outputs.languages lacks",
        ),
        (
            GOOD.replace(r#"["wgsl"]"#, "[\"spirv\", \"msl\"]\ninclude = true"),
            "outputs.include is for wgsl, wesl, glsl and glsl-es, which outputs.languages lacks",
        ),
    ];
    for (text, expected) in cases {
        let stderr = rejected(&text);
        assert!(stderr.contains(expected), "{expected}: {stderr}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn parser_never_panics_on_strings(text in "\\PC*") {
        for format in [Format::Toml, Format::Json] {
            if let Err(e) = parse(&text, format, Path::new("p.toml")) {
                prop_assert!(!e.message.contains('\n'));
            }
        }
    }

    #[test]
    fn parser_never_panics_on_mutated_scenes(cut in 0..GOOD.len(), insert in "[\\[\\]=\"a-z0-9., \n-]{0,12}") {
        let mut text = GOOD.to_string();
        text.insert_str(text.floor_char_boundary(cut), &insert);
        for format in [Format::Toml, Format::Json] {
            if let Err(e) = parse(&text, format, Path::new("p.toml")) {
                prop_assert!(!e.message.contains('\n'));
            }
        }
    }
}

/// A scene of `count` small sphere lights spread over the sky above the
/// ground (golden-angle spiral, elevations above 30°), glossy and diffuse.
fn many_lights(count: usize, languages: &str) -> String {
    let mut text = String::from("visibility = \"none\"\n");
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    for i in 0..count {
        let z = 0.5 + 0.5 * (i as f64 + 0.5) / count as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = golden * i as f64;
        text += &format!(
            "[[lights.spherical]]\ndirection = [{:.5}, {:.5}, {z:.5}]\nradius = 0.02\nradiance = [1.0, 0.9, 0.8]\n",
            r * phi.cos(),
            r * phi.sin()
        );
    }
    text + &format!(
        "[brdf.lambert]\nalbedo = [0.6, 0.5, 0.4]\n\
         [brdf.phong]\nexponent = [4.0, 64.0]\nspecular = [0.3, 0.3, 0.3]\n\
         [dynamic]\nlight = true\n[target]\nbands = 9\n\
         [outputs]\nlanguages = [{languages}]\ninclude = true\n"
    )
}

#[test]
fn ten_thousand_lights_loop_over_one_buffer_in_code_that_validates() {
    let (dir, scene) = scene_file(
        "many.toml",
        &many_lights(10_000, r#""wgsl", "glsl", "spirv", "msl", "hlsl""#),
    );
    let out = dir.path().join("out");
    let report = run_scene(&scene, &out);
    assert_eq!(
        report["shading_function"],
        "sh_shade(p, n, r, s, albedo, specular)"
    );
    assert_eq!(report["light_buffers"]["group"], 0);
    assert_eq!(report["light_buffers"]["sphere_binding"], 3);
    let wgsl = std::fs::read_to_string(out.join("many.wgsl")).unwrap();
    assert!(wgsl.len() < 100_000, "{} bytes of WGSL", wgsl.len());
    assert!(wgsl.contains("arrayLength(&sh_sphere_lights)"));
    // Per pixel: one shading point, then each light by the loop.
    let per_pixel = report["ops_per_pixel"]["light_list"]["mul"]
        .as_u64()
        .unwrap();
    assert!(
        per_pixel > 10_000 * 100,
        "{per_pixel} multiplies for 10,000 lights"
    );
    common::tools::spirv_val(&std::fs::read(out.join("many.spv")).unwrap()).unwrap();
    // The include holds the buffer at the binding the kernels give it.
    let include = std::fs::read_to_string(out.join("many.glsl")).unwrap();
    assert!(
        include.contains("layout(std430, binding = 3) readonly buffer"),
        "{include}"
    );
    let shader = format!(
        "#version 450\n{include}\nlayout(local_size_x = 64) in;\n\
         layout(std430, binding = 0) buffer Out {{ vec3 result[]; }};\n\
         void main() {{ result[gl_GlobalInvocationID.x] = sh_shade(vec3(0.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), 8.0, vec3(0.5), 0.3); }}\n"
    );
    common::tools::glslang_validate(&shader, "comp").unwrap();
    for lang in ["metal", "hlsl"] {
        let text = std::fs::read_to_string(out.join(format!("many.{lang}"))).unwrap();
        assert!(text.len() < 100_000, "{lang}: {} bytes", text.len());
    }
}

#[test]
fn light_buffers_put_even_two_lights_in_a_loop_at_the_given_bindings() {
    let paper = std::fs::read_to_string(example("paper.toml")).unwrap();
    let (dir, scene) = scene_file(
        "bound.toml",
        &(paper + "light_buffers = { group = 1, binding = 5 }\n"),
    );
    let out = dir.path().join("out");
    let report = run_scene(&scene, &out);
    assert_eq!(report["light_buffers"]["group"], 1);
    assert_eq!(report["light_buffers"]["sphere_binding"], 5);
    let wgsl = std::fs::read_to_string(out.join("bound.wgsl")).unwrap();
    assert!(
        wgsl.contains("@group(1) @binding(5) var<storage, read> sh_sphere_lights"),
        "{wgsl}"
    );
    // Without the key, paper.toml's two lights stay parameters.
    let unrolled = run_scene(&example("paper.toml"), &dir.path().join("paper"));
    assert!(unrolled.get("light_buffers").is_none());
    // A negative group, one past WebGPU's limits, and the batch kernels' bindings.
    for buffers in [
        "{ group = -1, binding = 5 }",
        "{ group = 4, binding = 5 }",
        "{ group = 0, binding = 999 }",
        "{ group = 0, binding = 1 }",
    ] {
        let (_, bad) = scene_file(
            "bad.toml",
            &(std::fs::read_to_string(example("paper.toml")).unwrap()
                + &format!("light_buffers = {buffers}\n")),
        );
        let output = shgen(&[
            "scene",
            bad.to_str().unwrap(),
            "-o",
            dir.path().join("bad").to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{buffers}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{buffers}: {stderr}");
        assert!(!dir.path().join("bad").exists());
    }
}

/// A sky map with a sun, 128×64 OpenEXR, written into `dir`.
fn sky_map(dir: &Path) -> PathBuf {
    use shgen::environment::{EnvironmentMap, Layout};
    let map = EnvironmentMap::render(Layout::Equirect, 64, |d| {
        let sun = [0.3, 0.8, -0.52];
        let toward = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
        let glow = if toward > 0.97 { 30.0 } else { 0.0 };
        [
            0.5 + 0.4 * d[1] + glow,
            0.6 + 0.3 * d[1] + glow,
            0.9 + 0.5 * d[1].max(0.0) + glow,
        ]
    });
    let path = dir.join("sky.exr");
    common::maps::save_map(&path, &map);
    path
}

const SKY_SCENE: &str = r#"
visibility = "none"
[lights]
environment = { file = "sky.exr", rotation = { axis = [1, 0, 0], degrees = 90 } }
[brdf.lambert]
albedo = [0.6, 0.5, 0.4]
[brdf.phong]
exponent = [4, 16]
specular = [0.3, 0.3, 0.3]
[dynamic]
light = true
[target]
max_rmse = 0.05
max_bands = 9
[outputs]
languages = ["wgsl"]
"#;

#[test]
fn an_environment_map_scene_takes_its_bands_from_max_rmse_as_the_bench_measures_it() {
    let dir = tempfile::tempdir().unwrap();
    sky_map(dir.path());
    let scene = dir.path().join("sky.toml");
    std::fs::write(&scene, SKY_SCENE).unwrap();
    let out = dir.path().join("out");
    let report = run_scene(&scene, &out);
    let (path, _, bands) = decision(&report);
    assert_eq!(path, "magenta");
    assert!(
        report["measured_by"]
            .as_str()
            .unwrap()
            .starts_with("shgen bench --scene"),
        "{}",
        report["measured_by"]
    );
    assert!((2..=9).contains(&bands), "{bands}");
    // The bench's reference samples the map; its RMSE is the report's.
    let rows = bench_eq11(&scene, &format!("{},{bands}", bands - 1), "none");
    let measured = |b: u64| {
        rows.iter().find(|r| r["bands"] == b).unwrap()["rmse_x100"]
            .as_f64()
            .unwrap()
            / 100.0
    };
    assert_eq!(measured(bands), rmse_at(&report, bands));
    assert_eq!(measured(bands - 1), rmse_at(&report, bands - 1));
    assert!(measured(bands) <= 0.05 && measured(bands - 1) > 0.05);
    // A probe file turns as its map would: the scene takes the rotation.
    std::fs::write(
        dir.path().join("probe.json"),
        "[[1, 1, 1], [0, 0.5, 0], [0, 0, 0], [0, 0, 0]]",
    )
    .unwrap();
    let turned = SKY_SCENE.replace("sky.exr", "probe.json");
    std::fs::write(&scene, turned).unwrap();
    let output = shgen(&[
        "scene",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn without_the_bench_an_environment_map_is_its_own_reference_on_the_cpu() {
    let dir = tempfile::tempdir().unwrap();
    sky_map(dir.path());
    // A directional light keeps the bench out: the CPU measures.
    let text = SKY_SCENE.replace(
        "[brdf.lambert]",
        "[[lights.directional]]\ndirection = [0, 0, 1]\nradiance = [0.1, 0.1, 0.1]\n[brdf.lambert]",
    );
    let scene = dir.path().join("sky.toml");
    std::fs::write(&scene, text).unwrap();
    let report = run_scene(&scene, &dir.path().join("out"));
    let how = report["measured_by"].as_str().unwrap();
    assert!(
        how.contains("the environment map") && how.contains("sky.exr"),
        "{how}"
    );
    let (_, _, bands) = decision(&report);
    assert!(rmse_at(&report, bands) <= 0.05 && rmse_at(&report, bands - 1) > 0.05);
    // The map's sun lies past any band limit: the error never reaches 0.
    assert!(rmse_at(&report, 9) > 1e-3);
}

#[test]
fn a_scene_names_a_zonal_lobe_and_shades_it_without_an_exponent() {
    let lobe = |zonal: &str| {
        GOOD.replace(
            "[target]",
            &format!("[brdf.lobe]\nzonal = \"{zonal}\"\nspecular = [0.5, 0.5, 0.5]\n[target]"),
        )
        .replace("bands = 3", "bands = 5")
    };
    // phong:8 as a fixed lobe is the Phong lobe of s = 8: the same expected error.
    let (dir, fixed) = scene_file("fixed.toml", &lobe("phong:8"));
    let fixed = run_scene(&fixed, &dir.path().join("fixed"));
    let phong = GOOD
        .replace(
            "[target]",
            "[brdf.phong]\nexponent = [8, 8]\nspecular = [0.5, 0.5, 0.5]\n[target]",
        )
        .replace("bands = 3", "bands = 5");
    let (dir_phong, phong) = scene_file("phong.toml", &phong);
    let phong = run_scene(&phong, &dir_phong.path().join("phong"));
    let (a, b) = (rmse_at(&fixed, 5), rmse_at(&phong, 5));
    assert!((a - b).abs() <= 1e-9 * b, "{a} against {b}");
    // GGX under hann with a moving light: the per-channel magenta path,
    // shade without s.
    let (dir, scene) = scene_file(
        "ggx.toml",
        &format!(
            "{}\n[dynamic]\nlight = true\n",
            lobe("ggx:1/2").replace("bands = 5", "bands = 5\nwindow = \"hann\"")
        ),
    );
    let report = run_scene(&scene, &dir.path().join("out"));
    assert_eq!(decision(&report).0, "magenta");
    assert_eq!(report["light_list"], false);
    assert!(
        report["light_list_reason"]
            .as_str()
            .unwrap()
            .contains("fixed lobe")
    );
    let wgsl_path = dir.path().join("out/ggx.wgsl");
    let wgsl = std::fs::read_to_string(&wgsl_path).unwrap();
    assert!(
        wgsl.contains("the specular lobe ggx:1/2 under hann"),
        "{wgsl}"
    );
    assert!(!wgsl.contains("s: f32"), "no exponent");
    check_emitted_functions(&report, &wgsl_path);
    for (text, says) in [
        (
            lobe("ggx:1/2").replace(
                "[brdf.lobe]",
                "[brdf.phong]\nexponent = [2, 8]\n[brdf.lobe]",
            ),
            "phong or lobe, not both",
        ),
        (lobe("ggx:0"), "brdf.lobe.zonal: ggx:0: α must be in (0, 1]"),
        (lobe("zh:missing.json"), "brdf.lobe.zonal: cannot read"),
    ] {
        let error = rejected(&text);
        assert!(error.contains(says), "{error}");
    }
}
