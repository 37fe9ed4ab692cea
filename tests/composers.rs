//! The includes composed into users' shaders by the composers engines use:
//! the WESL reference linker, naga_oil, plain concatenation (raw wgpu),
//! GLSL `#include` through glslangValidator and HLSL `#include` through
//! glslang's HLSL front end. Each user's shader is the README's snippet
//! (tests/snippets/) with a batch kernel around it; it is dispatched on
//! wgpu and checked by `validate_composed` against the f64 reference of
//! `shade_sphere_light`, at 3 and 9 bands.

use crate::common;

use std::path::Path;
use std::process::Command;
use std::sync::{LazyLock, Mutex};

use common::binary::shgen;
use common::tools::spirv_val;
use shgen::bands::Bands;
use shgen::generate::Contents;
use shgen::gpu::{AdapterChoice, Gpu, Shader, SpirV};
use shgen::ir::Name;
use shgen::validate::{Subject, validate_composed};
use shgen::{Lang, Method};

/// One device; scripts/test sets XDG_RUNTIME_DIR, which the tests here
/// leave alone since they run commands on other threads meanwhile.
static GPU: LazyLock<Mutex<Gpu>> =
    LazyLock::new(|| Mutex::new(Gpu::new(&AdapterChoice::Auto).unwrap_or_else(|e| panic!("{e}"))));

const BANDS: [u32; 2] = [3, 9];

/// An engine's note in the README: the command that writes the include, and
/// the user's snippet that uses it, both at 9 bands.
pub(crate) struct Note {
    pub(crate) command: &'static str,
    pub(crate) snippet: &'static str,
}

pub(crate) const WESL: Note = Note {
    command: "shgen emit --bands 9 --lang wesl --channels rgb -o sh9.wesl",
    snippet: include_str!("snippets/bevy.wesl"),
};
pub(crate) const NAGA_OIL: Note = Note {
    command: "shgen emit --bands 9 --include --channels rgb --import-path sh9 -o sh9.wgsl",
    snippet: include_str!("snippets/naga_oil.wgsl"),
};
/// What the build-script example's build.rs writes, and its main.rs.
pub(crate) const WGPU: Note = Note {
    command: "shgen emit --bands 9 --include --channels rgb -o sh9.wgsl",
    snippet: include_str!("../examples/build-script/src/main.rs"),
};
pub(crate) const GLSL: Note = Note {
    command: "shgen emit --bands 9 --lang glsl --include --channels rgb -o sh9.glsl",
    snippet: include_str!("snippets/glsl.comp"),
};
pub(crate) const HLSL: Note = Note {
    command: "shgen emit --bands 9 --lang hlsl --kernel sh_shade_sphere_light_kernel -o sh9.hlsl",
    snippet: include_str!("snippets/hlsl.hlsl"),
};

/// At 3 bands: its arrays are 9 floats.
pub(crate) const UNITY: Note = Note {
    command: "shgen emit --bands 3 --lang hlsl --channels scalar --kernel sh_mul_cos_world_kernel -o sh3.hlsl",
    snippet: include_str!("snippets/unity.hlsl"),
};

impl Note {
    /// Runs the note's command at `bands` into `dir`; the file's name.
    pub(crate) fn emit(&self, bands: u32, dir: &Path) -> String {
        let command = at_bands(self.command, bands);
        let mut args: Vec<&str> = command.split(' ').skip(1).collect();
        let file = args.pop().expect("a file after -o").to_string();
        let path = dir.join(&file);
        args.push(path.to_str().unwrap());
        let output = shgen(&args);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        file
    }

    pub(crate) fn snippet_at(&self, bands: u32) -> String {
        at_bands(self.snippet, bands)
    }
}

/// `text` written for 9 bands, at `bands`: the module, file and size names.
pub(crate) fn at_bands(text: &str, bands: u32) -> String {
    text.replace("sh9", &format!("sh{bands}"))
        .replace("--bands 9", &format!("--bands {bands}"))
}

/// The shgen function every snippet wraps, and its reference.
fn subject(bands: u32) -> Subject {
    Subject::new(Contents::library(Bands::new(bands).unwrap(), &[Method::Eq11Rot]).unwrap())
}

/// Dispatches `entry_point` of `shader` and asserts that it matches the reference.
fn check(bands: u32, shader: Shader, entry_point: &str, composer: &str) {
    let gpu = GPU.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let report = validate_composed(
        &gpu,
        &subject(bands),
        Name::ShadeSphereLight.into(),
        shader,
        entry_point,
    )
    .unwrap_or_else(|e| panic!("{composer} at {bands} bands: {e}"));
    assert!(report.records > 0 && report.non_finite_records > 0);
    assert!(
        report.pass,
        "{composer} at {bands} bands: error/tolerance {} at {}, {} out of tolerance, {} non-finite mismatches",
        report.max_error_over_tolerance,
        report.worst_input,
        report.out_of_tolerance,
        report.non_finite_mismatches
    );
}

/// The batch kernel around `lit` in WGSL: each record holds
/// shade_sphere_light's 18 parameters, each result its 3 components.
pub(crate) const WGSL_KERNEL: &str = "
@group(0) @binding(0) var<storage, read> records: array<f32>;
@group(0) @binding(1) var<storage, read_write> results: array<f32>;
@group(0) @binding(2) var<uniform> batch: vec4<u32>;

fn v3(at: u32) -> vec3f {
    return vec3f(records[at], records[at + 1u], records[at + 2u]);
}

@compute @workgroup_size(64)
fn lit_kernel(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= batch.x {
        return;
    }
    let at = id.x * 18u;
    let c = lit(v3(at), v3(at + 3u), records[at + 6u], v3(at + 7u), records[at + 10u],
        v3(at + 11u), records[at + 14u], v3(at + 15u));
    results[id.x * 3u] = c.x;
    results[id.x * 3u + 1u] = c.y;
    results[id.x * 3u + 2u] = c.z;
}
";

pub(crate) const GLSL_KERNEL: &str = "
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Records { float records[]; };
layout(std430, set = 0, binding = 1) buffer Results { float results[]; };
layout(std140, set = 0, binding = 2) uniform Batch { uvec4 batch; };

vec3 v3(uint at) { return vec3(records[at], records[at + 1], records[at + 2]); }

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= batch.x) { return; }
    uint at = id * 18;
    vec3 c = lit(v3(at), v3(at + 3), records[at + 6], v3(at + 7), records[at + 10],
        v3(at + 11), records[at + 14], v3(at + 15));
    results[id * 3] = c.x;
    results[id * 3 + 1] = c.y;
    results[id * 3 + 2] = c.z;
}
";

/// The include's own batch buffers (t0, u1, b2), read by the user's kernel.
pub(crate) const HLSL_KERNEL: &str = "
float3 v3(uint at) { return asfloat(sh_batch_input.Load3(at * 4)); }
float f1(uint at) { return asfloat(sh_batch_input.Load(at * 4)); }

[numthreads(64, 1, 1)]
void lit_kernel(uint3 id : SV_DispatchThreadID) {
    if (id.x >= sh_batch.count) { return; }
    uint at = id.x * 18;
    float3 c = lit(v3(at), v3(at + 3), f1(at + 6), v3(at + 7), f1(at + 10), v3(at + 11),
        f1(at + 14), v3(at + 15));
    sh_batch_output.Store3(id.x * 12, asuint(c));
}
";

#[test]
fn the_readme_shows_each_note_as_the_tests_run_it() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for note in [&WESL, &NAGA_OIL, &WGPU, &GLSL, &HLSL, &UNITY] {
        assert!(
            readme.contains(note.command),
            "README lacks {}",
            note.command
        );
        assert!(
            readme.contains(note.snippet),
            "README lacks the snippet\n{}",
            note.snippet
        );
    }
}

#[test]
fn the_wesl_reference_linker_links_the_wesl_module() {
    let linker = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/wesl");
    assert!(
        Path::new(linker).join("node_modules/wesl").is_dir(),
        "the WESL linker is missing: npm ci --prefix tests/wesl (scripts/test runs it)"
    );
    for bands in BANDS {
        let dir = tempfile::tempdir().unwrap();
        let file = WESL.emit(bands, dir.path());
        assert_eq!(file, format!("sh{bands}.{}", Lang::Wesl.file_extension()));
        let root = format!("{}{WGSL_KERNEL}", WESL.snippet_at(bands));
        std::fs::write(dir.path().join("main.wesl"), root).unwrap();
        let output = Command::new("node")
            .arg(format!("{linker}/link.mjs"))
            .arg(dir.path())
            .output()
            .expect("node runs");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let linked = String::from_utf8(output.stdout).unwrap();
        // The linker keeps what the user's module reaches, no import left.
        assert!(!linked.contains("import "), "{linked}");
        assert!(!linked.contains("fn sh_mul_cos_rgb("), "tree-shaken");
        check(bands, Shader::Wgsl(&linked), "lit_kernel", "WESL");
    }
}

#[test]
fn naga_oil_composes_the_include_by_its_import_path() {
    for bands in BANDS {
        let dir = tempfile::tempdir().unwrap();
        let file = NAGA_OIL.emit(bands, dir.path());
        let user = dir.path().join("user.wgsl");
        std::fs::write(
            &user,
            format!("{}{WGSL_KERNEL}", NAGA_OIL.snippet_at(bands)),
        )
        .unwrap();
        // naga_oil 0.23 (the release for naga 30) in a crate of its own,
        // tests/naga-oil, so that its dependencies leave the main build alone.
        let output = Command::new(common::side::binary("shgen-naga-oil-compose"))
            .arg(dir.path().join(&file))
            .arg(&user)
            .output()
            .expect("the composer runs");
        assert!(
            output.status.success(),
            "{bands} bands: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let wgsl = String::from_utf8(output.stdout).unwrap();
        check(bands, Shader::Wgsl(&wgsl), "lit_kernel", "naga_oil");
    }
}

#[test]
fn raw_wgpu_concatenates_the_include_and_the_users_code() {
    // The example's WGSL string, joined as its main joins it.
    let lit = WGPU
        .snippet
        .split("const LIT: &str = \"")
        .nth(1)
        .and_then(|rest| rest.split("\";").next())
        .expect("the example's LIT");
    assert!(WGPU.snippet.contains(r#"format!("{SH9}{LIT}")"#));
    for bands in BANDS {
        let dir = tempfile::tempdir().unwrap();
        let file = WGPU.emit(bands, dir.path());
        let include = std::fs::read_to_string(dir.path().join(file)).unwrap();
        let source = format!("{include}{lit}{WGSL_KERNEL}");
        check(bands, Shader::Wgsl(&source), "lit_kernel", "concatenation");
    }
}

/// Compiles `source` in `dir` with `glslangValidator -V` and `extra` flags,
/// validates the SPIR-V with spirv-val, and returns its words, which must
/// bind as the batch kernels do.
fn glslang(dir: &Path, file: &str, source: &str, extra: &[&str]) -> Vec<u32> {
    let path = dir.join(file);
    std::fs::write(&path, source).unwrap();
    let spv = dir.join("user.spv");
    let output = Command::new("glslangValidator")
        .args(["-V", "--target-env", "vulkan1.1", "-S", "comp"])
        .args(extra)
        .arg(&path)
        .arg("-o")
        .arg(&spv)
        .output()
        .expect("glslangValidator runs (Debian's glslang-tools)");
    assert!(
        output.status.success(),
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    let bytes = std::fs::read(spv).unwrap();
    spirv_val(&bytes).unwrap();
    bytes
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes(w.try_into().unwrap()))
        .collect()
}

#[test]
fn glslang_compiles_a_users_shader_that_includes_the_glsl() {
    for bands in BANDS {
        let dir = tempfile::tempdir().unwrap();
        GLSL.emit(bands, dir.path());
        let user = format!("{}{GLSL_KERNEL}", GLSL.snippet_at(bands));
        let words = glslang(dir.path(), "user.comp", &user, &[]);
        // SAFETY: spirv-val passed it, and GLSL_KERNEL binds as the batch kernels.
        let spirv = unsafe { SpirV::new(&words) };
        check(bands, Shader::SpirV(spirv), "main", "GLSL #include");
    }
}

#[test]
fn glslang_compiles_a_users_hlsl_that_includes_the_hlsl() {
    for bands in BANDS {
        let dir = tempfile::tempdir().unwrap();
        HLSL.emit(bands, dir.path());
        let user = format!("{}{HLSL_KERNEL}", HLSL.snippet_at(bands));
        let words = glslang(dir.path(), "user.hlsl", &user, &["-D", "-e", "lit_kernel"]);
        // SAFETY: spirv-val passed it; glslang binds register tN, uN, bN at N,
        // and the include's are the batch kernels' 0, 1, 2.
        let spirv = unsafe { SpirV::new(&words) };
        check(bands, Shader::SpirV(spirv), "lit_kernel", "HLSL #include");
    }
}

#[test]
fn glslang_compiles_a_per_channel_hlsl_shader() {
    let dir = tempfile::tempdir().unwrap();
    UNITY.emit(3, dir.path());
    let user = format!(
        "{}{}",
        UNITY.snippet,
        "
[numthreads(1, 1, 1)]
void irradiance_kernel() {
    float l[9] = { 1, 0, 0, 1, 0, 0, 0, 0, 0 };
    sh_batch_output.Store3(0, asuint(irradiance(l, l, l, float3(0, 0, 1))));
}
"
    );
    glslang(
        dir.path(),
        "user.hlsl",
        &user,
        &["-D", "-e", "irradiance_kernel"],
    );
}
