//! Translation of shgen-style WGSL into every target language, checked with the
//! external validators.

use crate::common;

use common::tools::{glslang_validate, spirv_val};
use shgen::backends::{Lang, Options, Output, parse, translate};

/// Shaped like shgen's output: straight-line `let` temporaries, constant indices,
/// `array<f32, 9>` and `vec3<f32>` values, and one batch kernel.
const MODULE: &str = r#"
struct Params {
    count: u32,
}

@group(0) @binding(0) var<storage, read> input: array<f32>;
@group(0) @binding(1) var<storage, read_write> output: array<f32>;
@group(0) @binding(2) var<uniform> params: Params;

const SH_C0: f32 = 0.28209479177387814;

fn sh_dot(a: array<f32, 9>, b: array<f32, 9>) -> f32 {
    let t0 = a[0] * b[0];
    let t1 = fma(a[1], b[1], t0);
    let t2 = fma(a[2], b[2], t1);
    let t3 = fma(a[3], b[3], t2);
    let t4 = fma(a[4], b[4], t3);
    let t5 = fma(a[5], b[5], t4);
    let t6 = fma(a[6], b[6], t5);
    let t7 = fma(a[7], b[7], t6);
    return fma(a[8], b[8], t7);
}

fn sh_eval(d: vec3<f32>) -> array<f32, 9> {
    let x = d.x;
    let y = d.y;
    let z = d.z;
    let xy = x * y;
    let zz = z * z;
    return array<f32, 9>(
        SH_C0,
        -0.4886025119029199 * y,
        0.4886025119029199 * z,
        -0.4886025119029199 * x,
        1.0925484305920792 * xy,
        -1.0925484305920792 * y * z,
        0.31539156525252005 * (3.0 * zz - 1.0),
        -1.0925484305920792 * x * z,
        0.5462742152960396 * (x * x - y * y),
    );
}

fn sh_scale(c: array<f32, 9>, s: f32) -> array<f32, 9> {
    return array<f32, 9>(
        c[0] * s, c[1] * s, c[2] * s, c[3] * s, c[4] * s,
        c[5] * s, c[6] * s, c[7] * s, c[8] * s,
    );
}

fn sh_dominant_direction(c: array<f32, 9>) -> vec3<f32> {
    let v = vec3<f32>(-c[3], -c[1], c[2]);
    return normalize(v);
}

fn load_coefficients(base: u32) -> array<f32, 9> {
    return array<f32, 9>(
        input[base], input[base + 1u], input[base + 2u],
        input[base + 3u], input[base + 4u], input[base + 5u],
        input[base + 6u], input[base + 7u], input[base + 8u],
    );
}

@compute @workgroup_size(64)
fn sh_dot_kernel(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= params.count {
        return;
    }
    let a = load_coefficients(18u * i);
    let b = sh_scale(load_coefficients(18u * i + 9u), 1.0);
    output[i] = sh_dot(a, b);
}
"#;

/// A second kernel, appended to [`MODULE`] to give it two entry points.
const SECOND_KERNEL: &str = r#"
@compute @workgroup_size(64)
fn sh_eval_kernel(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= params.count {
        return;
    }
    let d = vec3<f32>(input[3u * i], input[3u * i + 1u], input[3u * i + 2u]);
    let c = sh_eval(d);
    output[i] = sh_dominant_direction(c).z;
}
"#;

/// The functions of [`MODULE`] alone.
const FUNCTIONS_ONLY: &str = r#"
fn sh_dot(a: array<f32, 9>, b: array<f32, 9>) -> f32 {
    let t0 = a[0] * b[0];
    return fma(a[8], b[8], t0);
}

fn sh_axis(c: array<f32, 9>) -> vec3<f32> {
    return normalize(vec3<f32>(-c[3], -c[1], c[2]));
}
"#;

const ALL_LANGS: [Lang; 6] = [
    Lang::Wgsl,
    Lang::Glsl,
    Lang::GlslEs,
    Lang::Spirv,
    Lang::Msl,
    Lang::Hlsl,
];

fn two_kernels() -> String {
    format!("{MODULE}{SECOND_KERNEL}")
}

fn text(output: Output) -> String {
    match output {
        Output::Text(text) => text,
        Output::Binary(_) => panic!("expected text output"),
    }
}

fn include(wgsl: &str, lang: Lang, guard: Option<&str>) -> String {
    let options = Options {
        include: true,
        guard: guard.map(str::to_string),
        ..Options::default()
    };
    text(translate(wgsl, lang, &options).expect("GLSL include"))
}

#[test]
fn every_language_translates() {
    for lang in ALL_LANGS {
        let output = translate(MODULE, lang, &Options::default())
            .unwrap_or_else(|e| panic!("{lang:?}: {e}"));
        assert_eq!(
            matches!(output, Output::Binary(_)),
            lang == Lang::Spirv,
            "{lang:?}"
        );
        assert!(!output.as_bytes().is_empty(), "{lang:?}");
    }
}

/// naga has no MSL or HLSL front end, so the two are checked for what they
/// must hold: the kernel as an entry point, and every function it calls.
#[test]
fn msl_and_hlsl_hold_the_kernel_and_every_function() {
    let functions = ["sh_dot", "sh_eval", "sh_scale", "sh_dominant_direction"];
    let msl = text(translate(MODULE, Lang::Msl, &Options::default()).unwrap());
    assert!(msl.contains("kernel void sh_dot_kernel("), "{msl}");
    let hlsl = text(translate(MODULE, Lang::Hlsl, &Options::default()).unwrap());
    assert!(hlsl.contains("[numthreads(64, 1, 1)]"), "{hlsl}");
    assert!(hlsl.contains("void sh_dot_kernel("), "{hlsl}");
    for output in [&msl, &hlsl] {
        for function in functions {
            assert!(
                output.contains(&format!(" {function}(")),
                "{function} missing:\n{output}"
            );
        }
    }
    // Two kernels, one chosen: the other is gone from both.
    let chosen = Options {
        entry_point: Some("sh_eval_kernel".to_string()),
        ..Options::default()
    };
    for lang in [Lang::Msl, Lang::Hlsl] {
        let output = text(translate(&two_kernels(), lang, &chosen).unwrap());
        assert!(output.contains("sh_eval_kernel("), "{lang:?}");
        assert!(!output.contains("sh_dot_kernel("), "{lang:?}");
    }
}

#[test]
fn wgsl_passes_through_unchanged() {
    let output = translate(MODULE, Lang::Wgsl, &Options::default()).unwrap();
    assert_eq!(output, Output::Text(MODULE.to_string()));
}

#[test]
fn spirv_passes_spirv_val() {
    let Output::Binary(bytes) = translate(MODULE, Lang::Spirv, &Options::default()).unwrap() else {
        panic!("SPIR-V must be binary");
    };
    assert_eq!(bytes.len() % 4, 0);
    assert_eq!(bytes[0..4], 0x0723_0203u32.to_le_bytes(), "magic number");
    assert_eq!(bytes[4..8], 0x0001_0300u32.to_le_bytes(), "SPIR-V 1.3");
    spirv_val(&bytes).unwrap();
}

#[test]
fn spirv_has_no_debug_instructions() {
    // naga's default flags add names in debug builds only; ours never do, so debug
    // and release builds write the same bytes.
    const DEBUG_OPCODES: [u32; 6] = [3, 5, 6, 7, 8, 330]; // Source, Name, MemberName, String, Line, ModuleProcessed
    let output = translate(MODULE, Lang::Spirv, &Options::default()).unwrap();
    let words: Vec<u32> = output
        .as_bytes()
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes(w.try_into().unwrap()))
        .collect();
    let mut at = 5; // after the header
    while at < words.len() {
        let (count, opcode) = (words[at] >> 16, words[at] & 0xffff);
        assert!(
            !DEBUG_OPCODES.contains(&opcode),
            "opcode {opcode} at word {at}"
        );
        assert!(count > 0, "zero-length instruction at word {at}");
        at += count as usize;
    }
    assert_eq!(at, words.len());
}

#[test]
fn msl_and_hlsl_bind_every_resource() {
    let msl = text(translate(MODULE, Lang::Msl, &Options::default()).unwrap());
    assert!(msl.starts_with("// language: metal2.0\n"), "{msl}");
    for slot in [
        "[[buffer(0)]]",
        "[[buffer(1)]]",
        "[[buffer(2)]]",
        "[[buffer(3)]]",
    ] {
        assert!(msl.contains(slot), "{slot} missing:\n{msl}");
    }
    assert!(!msl.contains("fake"), "{msl}");
    let hlsl = text(translate(MODULE, Lang::Hlsl, &Options::default()).unwrap());
    for register in [
        "register(t0)",
        "register(u1)",
        "register(b2)",
        "[numthreads(64, 1, 1)]",
    ] {
        assert!(hlsl.contains(register), "{register} missing:\n{hlsl}");
    }
}

#[test]
fn spirv_of_each_chosen_kernel_passes_spirv_val() {
    let wgsl = two_kernels();
    for kernel in ["sh_dot_kernel", "sh_eval_kernel"] {
        let options = Options {
            entry_point: Some(kernel.to_string()),
            ..Options::default()
        };
        let output = translate(&wgsl, Lang::Spirv, &options).unwrap();
        spirv_val(output.as_bytes()).unwrap_or_else(|e| panic!("{kernel}: {e}"));
    }
}

#[test]
fn glsl_kernels_pass_glslang() {
    for (lang, version) in [
        (Lang::Glsl, "#version 450 core\n"),
        (Lang::GlslEs, "#version 310 es\n"),
    ] {
        let glsl = text(translate(MODULE, lang, &Options::default()).unwrap());
        assert!(glsl.starts_with(version), "{lang:?}:\n{glsl}");
        assert!(glsl.contains("local_size_x = 64"), "{lang:?}:\n{glsl}");
        glslang_validate(&glsl, "comp").unwrap_or_else(|e| panic!("{lang:?}: {e}\n{glsl}"));
    }
}

#[test]
fn glsl_keeps_function_names_and_numbers_bindings() {
    let glsl = text(translate(MODULE, Lang::Glsl, &Options::default()).unwrap());
    // What the kernel reaches keeps its name; the rest is not written.
    for name in ["float sh_dot(", "sh_scale(", "load_coefficients("] {
        assert!(glsl.contains(name), "{name} missing:\n{glsl}");
    }
    for name in ["sh_eval(", "sh_dominant_direction("] {
        assert!(!glsl.contains(name), "{name} written:\n{glsl}");
    }
    for binding in ["binding = 0", "binding = 1", "binding = 2"] {
        assert!(glsl.contains(binding), "{binding} missing:\n{glsl}");
    }
}

#[test]
fn glsl_needs_a_chosen_kernel_when_there_are_several() {
    let wgsl = two_kernels();
    let error = translate(&wgsl, Lang::Glsl, &Options::default()).unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("sh_dot_kernel") && message.contains("sh_eval_kernel"),
        "{message}"
    );
    assert!(!message.contains('\n'), "{message}");

    let options = Options {
        entry_point: Some("sh_eval_kernel".to_string()),
        ..Options::default()
    };
    for lang in [Lang::Glsl, Lang::GlslEs] {
        let glsl = text(translate(&wgsl, lang, &options).unwrap());
        glslang_validate(&glsl, "comp").unwrap_or_else(|e| panic!("{lang:?}: {e}\n{glsl}"));
    }
}

#[test]
fn unknown_entry_point_is_an_error_listing_the_kernels() {
    let options = Options {
        entry_point: Some("missing".to_string()),
        ..Options::default()
    };
    for lang in [Lang::Glsl, Lang::Spirv, Lang::Msl, Lang::Hlsl] {
        let message = translate(MODULE, lang, &options).unwrap_err().to_string();
        assert!(
            message.contains("missing") && message.contains("sh_dot_kernel"),
            "{message}"
        );
    }
}

#[test]
fn glsl_include_holds_only_the_functions() {
    let glsl = include(MODULE, Lang::Glsl, None);
    assert!(
        glsl.starts_with("#ifndef SHGEN_SH_DOT_GLSL\n#define SHGEN_SH_DOT_GLSL\n"),
        "{glsl}"
    );
    assert!(
        glsl.trim_end().ends_with("#endif // SHGEN_SH_DOT_GLSL"),
        "{glsl}"
    );
    for name in [
        "float sh_dot(",
        "sh_eval(",
        "sh_scale(",
        "sh_dominant_direction(",
        "SH_C0",
    ] {
        assert!(glsl.contains(name), "{name} missing:\n{glsl}");
    }
    // The kernel, its resources, their struct, and the buffer-reading helper stay out.
    for absent in [
        "#version",
        "main",
        "layout",
        "buffer",
        "Params",
        "load_coefficients",
        "_group_",
    ] {
        assert!(!glsl.contains(absent), "{absent} present:\n{glsl}");
    }
}

#[test]
fn glsl_include_compiles_inside_a_shader() {
    let caller = "
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Results { float results[]; };
void main() {
    float c[9] = sh_scale(sh_eval(vec3(0.0, 0.6, 0.8)), 2.0);
    results[0] = sh_dot(c, c);
    results[1] = sh_dominant_direction(c).y;
}
";
    let headers = [
        (Lang::Glsl, "#version 450\n"),
        (
            Lang::GlslEs,
            "#version 310 es\nprecision highp float;\nprecision highp int;\n",
        ),
    ];
    for (lang, header) in headers {
        let library = include(MODULE, lang, None);
        // Included twice, as a header might be: the guard must hold.
        let shader = format!("{header}{library}{library}{caller}");
        glslang_validate(&shader, "comp").unwrap_or_else(|e| panic!("{lang:?}: {e}\n{shader}"));
    }
}

#[test]
fn glsl_include_guard_comes_from_the_option() {
    let glsl = include(FUNCTIONS_ONLY, Lang::Glsl, Some("sh l2-basis"));
    assert!(
        glsl.starts_with("#ifndef SHGEN_SH_L2_BASIS_GLSL\n"),
        "{glsl}"
    );
    assert!(glsl.contains("sh_axis("), "{glsl}");
}

#[test]
fn modules_without_kernels() {
    for lang in [Lang::Wgsl, Lang::Msl, Lang::Hlsl] {
        let output = text(translate(FUNCTIONS_ONLY, lang, &Options::default()).unwrap());
        assert!(output.contains("sh_axis"), "{lang:?}:\n{output}");
    }
    let spirv = translate(FUNCTIONS_ONLY, Lang::Spirv, &Options::default()).unwrap_err();
    assert!(spirv.to_string().contains("kernel"), "{spirv}");
    let glsl = translate(FUNCTIONS_ONLY, Lang::Glsl, &Options::default()).unwrap_err();
    assert!(glsl.to_string().contains("include mode"), "{glsl}");
}

#[test]
fn include_mode_is_only_for_glsl() {
    let options = Options {
        include: true,
        ..Options::default()
    };
    for lang in [Lang::Wgsl, Lang::Spirv, Lang::Msl, Lang::Hlsl] {
        assert!(translate(MODULE, lang, &options).is_err(), "{lang:?}");
    }
}

#[test]
fn translating_twice_gives_identical_bytes() {
    let wgsl = two_kernels();
    let include = Options {
        include: true,
        ..Options::default()
    };
    let chosen = Options {
        entry_point: Some("sh_eval_kernel".to_string()),
        ..Options::default()
    };
    let all = Options::default();
    let glsl = |lang| matches!(lang, Lang::Glsl | Lang::GlslEs);
    for lang in ALL_LANGS {
        // GLSL writes one of the two kernels only when chosen; only GLSL has an include.
        for (options, fails) in [
            (&all, glsl(lang)),
            (&chosen, false),
            (&include, !glsl(lang)),
        ] {
            let first = translate(&wgsl, lang, options);
            assert_eq!(first.is_err(), fails, "{lang:?} {options:?}: {first:?}");
            if let Ok(first) = first {
                let second = translate(&wgsl, lang, options).unwrap();
                assert_eq!(first.as_bytes(), second.as_bytes(), "{lang:?} {options:?}");
            }
        }
    }
}

#[test]
fn invalid_wgsl_is_a_one_line_error() {
    let broken = [
        "fn f() -> f32 { return 1.0 }",                   // syntax
        "fn f() -> f32 { return 1u; }",                   // type
        "fn f(a: array<f32, 9>) -> f32 { return a[9]; }", // constant index out of range
    ];
    for wgsl in broken {
        let error = parse(wgsl).unwrap_err().to_string();
        assert!(error.starts_with("WGSL "), "{error}");
        assert!(!error.contains('\n'), "{error}");
        for lang in ALL_LANGS {
            assert!(
                translate(wgsl, lang, &Options::default()).is_err(),
                "{lang:?}"
            );
        }
    }
}

#[test]
fn language_names_match_between_cli_and_json() {
    // Every language naga writes, and WESL, which generate writes as WGSL.
    let mut translated = Lang::ALL.to_vec();
    translated.retain(|&lang| lang != Lang::Wesl);
    assert_eq!(translated, ALL_LANGS);
    for lang in Lang::ALL {
        let cli = lang.name();
        assert_eq!(serde_json::to_string(&lang).unwrap(), format!("\"{cli}\""));
        assert_eq!(cli.parse::<Lang>(), Ok(lang));
    }
    assert_eq!(Lang::GlslEs.name(), "glsl-es");
    assert!("glsl_es".parse::<Lang>().unwrap_err().contains("glsl-es"));
    assert_eq!(Lang::Spirv.file_extension(), "spv");
}
