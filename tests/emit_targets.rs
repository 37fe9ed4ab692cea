//! Every emitted target passes its external validator, and output is
//! deterministic.

use crate::common;

use common::pipeline::{library, optimised_and_wgsl, output, wgsl};
use common::tools::{glslang_validate, glslang_validate_all, spirv_val};
use shgen::backends::{self, Lang, Output};
use shgen::emit::kernel_name;
use shgen::generate::Request;
use shgen::ir::Name;
use shgen::methods::paths::Path;

fn text(output: Output) -> String {
    match output {
        Output::Text(t) => t,
        Output::Binary(_) => panic!("expected text"),
    }
}

fn kernels(module: &shgen::ir::Module) -> Vec<String> {
    // A padded form's kernel is its function's with the vec4s passed on:
    // the GLSL include, which holds it, is compiled whole below.
    module
        .ids()
        .filter(|id| !id.is_part() && !id.padded)
        .map(|id| kernel_name("sh_", id))
        .collect()
}

#[test]
fn spirv_passes_spirv_val_at_the_swept_band_counts() {
    for bands in common::swept_bands() {
        let bytes = match output(&library(bands), Lang::Spirv) {
            Output::Binary(b) => b,
            Output::Text(_) => panic!("SPIR-V is binary"),
        };
        spirv_val(&bytes).unwrap_or_else(|e| panic!("bands {bands}: {e}"));
    }
}

#[test]
fn every_glsl_kernel_compiles_with_glslang() {
    for bands in common::swept_bands() {
        // One WGSL text and one parse per band count, written once per kernel.
        let (module, wgsl) = optimised_and_wgsl(&library(bands));
        let (parsed, info) = backends::parse(&wgsl).unwrap();
        let mut shaders = Vec::new();
        for kernel in kernels(&module) {
            for lang in [Lang::Glsl, Lang::GlslEs] {
                if lang == Lang::GlslEs && ![3, 9].contains(&bands) {
                    continue;
                }
                let options = backends::Options {
                    entry_point: Some(kernel.clone()),
                    ..Default::default()
                };
                let output = backends::write(&parsed, &info, &wgsl, lang, &options).unwrap();
                shaders.push((format!("{kernel} {lang:?}"), text(output)));
            }
        }
        glslang_validate_all(&shaders, "comp").unwrap_or_else(|e| panic!("bands {bands}: {e}"));
    }
}

#[test]
fn glsl_includes_compile_inside_a_shader() {
    for bands in common::swept_bands() {
        let include = text(output(&library(bands).include(true), Lang::Glsl));
        assert!(!include.contains("#version"));
        let n = bands * bands;
        let shader = format!(
            "#version 450\n{include}\nlayout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer Out {{ float data[]; }};\n\
             void main() {{ float y[{n}] = sh_eval(vec3(0.0, 0.0, 1.0)); data[0] = sh_dot(y, sh_mul_cos(y)); }}\n"
        );
        glslang_validate(&shader, "comp").unwrap_or_else(|e| panic!("bands {bands}: {e}"));
    }
}

#[test]
fn output_is_identical_across_runs_for_every_language() {
    for lang in [
        Lang::Wgsl,
        Lang::Glsl,
        Lang::GlslEs,
        Lang::Spirv,
        Lang::Msl,
        Lang::Hlsl,
    ] {
        let request = library(4).kernel(Some("sh_mul_cos_kernel"));
        let first = output(&request, lang);
        let second = output(&request, lang);
        assert_eq!(first.as_bytes(), second.as_bytes(), "{lang:?}");
    }
}

#[test]
fn every_path_emits_in_every_language_and_validates() {
    let mut shaders = Vec::new();
    for path in Path::ALL {
        for bands in [3, 5, 7, 9] {
            let wgsl = wgsl(&Request::new(bands).path(path));
            let options = backends::Options {
                entry_point: Some(kernel_name("sh_", Name::Shade.into())),
                ..Default::default()
            };
            // Parsed once for every language, as `emit --lang all` does.
            let (module, info) = backends::parse(&wgsl).unwrap_or_else(|e| panic!("{e}"));
            let translate = |lang| {
                backends::write(&module, &info, &wgsl, lang, &options)
                    .unwrap_or_else(|e| panic!("{path:?} {bands} {lang:?}: {e}"))
            };
            spirv_val(translate(Lang::Spirv).as_bytes())
                .unwrap_or_else(|e| panic!("{path:?} {bands}: {e}"));
            for lang in [Lang::Glsl, Lang::GlslEs] {
                shaders.push((format!("{path:?} {bands} {lang:?}"), text(translate(lang))));
            }
            for lang in [Lang::Msl, Lang::Hlsl] {
                assert!(!text(translate(lang)).is_empty());
            }
        }
    }
    glslang_validate_all(&shaders, "comp").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn one_glslang_run_names_each_shader_it_rejects() {
    let good = "#version 450\nlayout(local_size_x = 1) in;\nvoid main() {}\n";
    let bad = "#version 450\nlayout(local_size_x = 1) in;\nvoid main() { x = 1; }\n";
    let shaders = [
        ("first", good),
        ("second", bad),
        ("third", good),
        ("fourth", bad),
    ]
    .map(|(label, source)| (label.to_string(), source.to_string()));
    let error = glslang_validate_all(&shaders, "comp").unwrap_err();
    assert!(error.contains(r#"["second", "fourth"]"#), "{error}");
    glslang_validate_all(&shaders[..1], "comp").unwrap();
}
