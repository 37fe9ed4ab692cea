//! Generation that models only what a scene needs (`shgen scene`).
//!
//! A scene file ([`load`]) says which lights, visibility, BRDF and dynamics
//! the renderer has, and how accurate the shading must be. `decide` picks
//! the cheapest Fig. 3 path, the Eq. 11 variant and the band count (measured
//! by `shgen bench` or [`Accuracy`] when the target is an RMSE); [`generate()`] emits
//! `shade` and only what it calls, with `report.md` and `report.json`.

mod accuracy;
mod decide;
mod description;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::generate::{Contents, Pipeline, Request};
use crate::ir::{LightLoop, Module, Name, OpCount};
use crate::methods::lights::{Light, LightSet};
use crate::methods::paths::Shading;
use crate::report::{PerPixel, ShaderStatistics, per_pixel};

pub use accuracy::Accuracy;
pub use decide::{BenchErrors, Decision, decide};
pub use description::{
    DirectionalLight, Dynamic, Format, Frame, Lambert, Lobe, Outputs, Phong, Scene, SphericalLight,
    Target, Visibility, load, parse,
};

/// One file that `shgen scene` writes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Artifact {
    /// The file name inside the output directory.
    pub name: String,
    pub bytes: Vec<u8>,
}

/// One emitted function and its op count, callees included.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EmittedFunction {
    /// The name in the emitted code, prefix included.
    pub name: String,
    pub ops: OpCount,
}

/// `report.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub scene: String,
    #[serde(flatten)]
    pub decision: Decision,
    /// With the light list: its operations per pixel for the scene's lights,
    /// and those of the per-channel path for the same lights.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ops_per_pixel: Option<PerPixel>,
    /// The shading function, prefix included, with its parameters.
    pub shading_function: String,
    /// With the lights in storage buffers, where they are bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub light_buffers: Option<LightLoop>,
    /// Every emitted function: exactly what the shading function reaches.
    pub functions: Vec<EmittedFunction>,
    /// What drivers' compilers made of the shading function's batch kernel,
    /// or why nothing was compiled.
    pub compiled: Compilation,
    pub files: Vec<String>,
}

/// The compiler statistics of a scene's shader.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Compilation {
    Statistics(Vec<ShaderStatistics>),
    /// Why no driver compiled it: none was asked for, or none could be opened.
    NotCompiled(String),
}

/// What compiles a scene's shader and reports on it (`shgen scene` passes
/// `shgen isa`'s drivers; a library caller may pass none).
pub type Compiler<'a> = &'a dyn Fn(&Request) -> Result<Vec<ShaderStatistics>>;

/// What a caller lends `shgen scene`: the bench that measures an RMSE
/// target on the GPU, and the drivers that compile the shader. Without
/// them the CPU measures and nothing is compiled.
#[derive(Clone, Copy, Default)]
pub struct Tools<'a> {
    pub bench: Option<BenchErrors<'a>>,
    pub compiler: Option<Compiler<'a>>,
}

/// The shader files of every requested language, then `report.md` and
/// `report.json`, all in memory: nothing is written on error.
/// What a scene decided, and the request of its shader.
pub struct Plan {
    pub decision: Decision,
    pub request: Request,
    /// With the light list, its operations per pixel against the per-channel path.
    pub ops_per_pixel: Option<PerPixel>,
}

/// The decision for `scene`, an RMSE target measured by `bench` where it
/// can, and the request that generates its shader.
pub fn plan(scene: &Scene, command_line: &str, bench: Option<BenchErrors>) -> Result<Plan> {
    let decision = decide(scene, bench)?;
    let in_scene = |e: crate::error::Error| e.context(scene.source.display());
    let (contents, ops_per_pixel) = if decision.light_list {
        let mut set =
            LightSet::new(decision.bands, lights(scene), decision.terms).map_err(in_scene)?;
        if let Some(buffers) = scene.outputs.light_buffers {
            set = set.in_buffers(buffers).map_err(|e| {
                Error::usage(format!("outputs.light_buffers: {}", e.message))
                    .context(scene.source.display())
            })?;
        }
        let ops = per_pixel(&set);
        (Contents::Lights(set), Some(ops))
    } else {
        let shading = Shading::new(
            decision.bands,
            decision.path,
            decision.method,
            decision.terms,
        )
        .and_then(|shading| shading.with_cone(scene.visibility.cone()))
        .and_then(|shading| match &scene.lobe {
            Some(lobe) => shading.with_lobe(lobe.zonal, decision.window),
            None => Ok(shading),
        })
        .map_err(in_scene)?;
        (Contents::Path(shading), None)
    };
    let request = Request::of(contents)
        .languages(&scene.outputs.languages)
        .prefix(&scene.outputs.prefix)
        .import_path(scene.outputs.import_path.as_deref())
        .include(scene.outputs.include)
        .command_line(command_line)
        .window(decision.window);
    Ok(Plan {
        decision,
        request,
        ops_per_pixel,
    })
}

/// With `tools.compiler`, the report gives what it made of the shading function.
pub fn generate(scene: &Scene, command_line: &str, tools: Tools) -> Result<Vec<Artifact>> {
    let Plan {
        decision,
        request,
        ops_per_pixel,
    } = plan(scene, command_line, tools.bench)?;
    let in_scene = |e: crate::error::Error| e.context(scene.source.display());
    let checked = request.check().map_err(in_scene)?;
    let pipeline = Pipeline::new(&checked);
    let module = pipeline.optimised();
    let stem = scene
        .source
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scene");
    let languages = &scene.outputs.languages;
    let outputs = pipeline.outputs().map_err(in_scene)?;
    let mut artifacts: Vec<Artifact> = languages
        .iter()
        .zip(outputs)
        .map(|(lang, output)| Artifact {
            name: format!("{stem}.{}", lang.file_extension()),
            bytes: output.as_bytes().to_vec(),
        })
        .collect();
    let compiled = match tools.compiler {
        Some(compile) => match compile(&request) {
            Ok(statistics) => Compilation::Statistics(statistics),
            Err(e) => Compilation::NotCompiled(e.message),
        },
        None => Compilation::NotCompiled("no compiler was asked for".to_string()),
    };
    let report = report(
        scene,
        decision,
        ops_per_pixel,
        module,
        checked.contents().light_loop(),
        compiled,
        &artifacts,
    );
    artifacts.push(Artifact {
        name: "report.md".to_string(),
        bytes: markdown(&report, &scene.outputs.prefix).into_bytes(),
    });
    let mut json = serde_json::to_string_pretty(&report).expect("the report serialises");
    json.push('\n');
    artifacts.push(Artifact {
        name: "report.json".to_string(),
        bytes: json.into_bytes(),
    });
    Ok(artifacts)
}

/// The scene's lights, in the order `shade` takes them.
fn lights(scene: &Scene) -> Vec<Light> {
    let spheres = scene.spherical.iter().map(|_| Light::Sphere);
    let directional = scene.directional.iter().map(|_| Light::Directional);
    let environment = (!scene.environment.is_empty()).then_some(Light::Environment);
    spheres.chain(directional).chain(environment).collect()
}

fn report(
    scene: &Scene,
    decision: Decision,
    ops_per_pixel: Option<PerPixel>,
    module: &Module,
    light_loop: Option<&LightLoop>,
    compiled: Compilation,
    shaders: &[Artifact],
) -> Report {
    let prefix = &scene.outputs.prefix;
    let counts = OpCount::of_module(module);
    let params: Vec<String> = match light_loop {
        Some(l) => l.params(),
        None => module
            .signature(Name::Shade)
            .expect("every scene has its shading function")
            .0
            .to_vec(),
    }
    .into_iter()
    .map(|p| p.name)
    .collect();
    Report {
        scene: scene.source.display().to_string(),
        decision,
        ops_per_pixel,
        shading_function: format!("{prefix}{}({})", Name::Shade, params.join(", ")),
        light_buffers: light_loop.cloned(),
        functions: module
            .ids()
            .map(|id| EmittedFunction {
                name: format!("{prefix}{id}"),
                ops: counts[&id],
            })
            .collect(),
        compiled,
        files: shaders.iter().map(|a| a.name.clone()).collect(),
    }
}

/// Where a light loop's buffers are bound and what their records hold.
fn light_buffers_markdown(l: &LightLoop, shading_function: &str, prefix: &str) -> String {
    let mut text = format!(
        "\n## Light buffers\n\n`{shading_function}` loops over the lights in storage buffers of bind group {}, {} bytes per light (WGSL storage and std430 layout), however many the engine binds:\n\n",
        l.group,
        crate::ir::LIGHT_STRIDE
    );
    if let Some(binding) = l.sphere_binding {
        text += &format!(
            "- binding {binding}: `array<{prefix}SphereLight>`, each world position (vec3), radius (f32) and RGB radiance (vec3); `p` is the shading point's world position.\n"
        );
    }
    if let Some(binding) = l.directional_binding {
        text += &format!(
            "- binding {binding}: `array<{prefix}DirectionalLight>`, each unit world direction to the light (vec3) and RGB irradiance (vec3).\n"
        );
    }
    text
}

/// `report.md`, its names under `prefix`.
fn markdown(report: &Report, prefix: &str) -> String {
    let d = &report.decision;
    let mut text = format!(
        "# Scene {}\n\n\
         - **Path:** {} — {}.\n\
         - **Method:** {} — {}.\n\
         - **Light list:** {} — {}.\n\
         - **Bands:** {} — {}.\n\
         - **Window:** {} — {}.\n\
         - **Shading function:** `{}`, L_o = {}.\n\n\
         ## Expected error\n\n\
         RMSE of the outgoing radiance against a stratified reference over each light \
         ({}), measured by {}; and its ringing, the share of shading points (pixels, \
         when the bench measures) with a negative channel and the most negative \
         radiance.\n\n\
         | bands | window | RMSE | negative | most negative |\n|---|---|---|---|---|\n",
        report.scene,
        d.path.name(),
        d.path_reason,
        d.method.map_or("none", |m| m.name()),
        d.method_reason,
        if d.light_list { "yes" } else { "no" },
        d.light_list_reason,
        d.bands,
        d.bands_reason,
        d.window,
        d.window_reason,
        report.shading_function,
        d.terms.radiance(),
        d.reference_visibility,
        d.measured_by,
    );
    for e in &d.expected_rmse {
        text += &format!(
            "| {} | {} | {:.4e} | {:.1}% | {:.3e} |\n",
            e.bands,
            e.window,
            e.rmse,
            100.0 * e.negative_share,
            e.most_negative
        );
    }
    if let Some(ops) = &report.ops_per_pixel {
        text += &format!(
            "\n## Operations per pixel\n\n\
             For the scene's lights, RGB: the light list against the magenta path with eq11-rot \
             once per light and colour channel.\n\n\
             | | mul | add | fma | div | total |\n|---|---|---|---|---|---|\n\
             | light list | {} | {} | {} | {} | {} |\n\
             | per channel | {} | {} | {} | {} | {} |\n",
            ops.light_list.mul,
            ops.light_list.add,
            ops.light_list.fma,
            ops.light_list.div,
            ops.light_list.total(),
            ops.per_channel.mul,
            ops.per_channel.add,
            ops.per_channel.fma,
            ops.per_channel.div,
            ops.per_channel.total(),
        );
    }
    if let Some(l) = &report.light_buffers {
        text += &light_buffers_markdown(l, &report.shading_function, prefix);
    }
    text += "\n## On the GPU's compiler\n\nThe batch kernel of the shading function, compiled by AMD's ACO on RADV's null devices (`shgen isa`): RDNA2 (navi21) and RDNA3 (gfx1100), WGSL through naga and the GLSL through glslang.\n\n";
    text += &match &report.compiled {
        Compilation::Statistics(rows) => ShaderStatistics::markdown(rows),
        Compilation::NotCompiled(why) => format!("Not compiled: {why}.\n"),
    };
    text += "\n## Emitted functions\n\nExactly what the shading function reaches; ops include callees.\n\n| function | mul | add | fma | div | total |\n|---|---|---|---|---|---|\n";
    for f in &report.functions {
        text += &format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            f.name,
            f.ops.mul,
            f.ops.add,
            f.ops.fma,
            f.ops.div,
            f.ops.total()
        );
    }
    text += &format!("\nFiles: {}.\n", report.files.join(", "));
    text
}
