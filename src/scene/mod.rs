//! Generation that models only what a scene needs (`shgen scene`).
//!
//! A scene file ([`load`]) says which lights, visibility, BRDF and dynamics
//! the renderer has, and how accurate the shading must be. [`decide`] picks
//! the cheapest Fig. 3 path, the Eq. 11 variant and the band count (measured
//! by `shgen bench` or [`Accuracy`] when the target is an RMSE); [`generate()`] emits
//! `shade` and only what it calls, with `report.md` and `report.json`.

mod accuracy;
mod decide;
mod description;
mod measure;

use serde::Serialize;

use crate::error::Result;
use crate::generate::{self, Contents, Request};
use crate::ir::{Module, Name, OpCount};
use crate::methods::paths::Shading;

pub use accuracy::Accuracy;
pub use decide::{Decision, decide};
pub use description::{
    DirectionalLight, Dynamic, Format, Frame, Lambert, Outputs, Phong, Scene, SphericalLight,
    Target, Visibility, load, parse,
};
pub use measure::bench_scene;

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
    /// The shading function, prefix included, with its parameters.
    pub shading_function: String,
    /// Every emitted function: exactly what the shading function reaches.
    pub functions: Vec<EmittedFunction>,
    pub files: Vec<String>,
}

/// The shader files of every requested language, then `report.md` and
/// `report.json`, all in memory: nothing is written on error.
pub fn generate(scene: &Scene, command_line: &str) -> Result<Vec<Artifact>> {
    let decision = decide(scene)?;
    let in_scene = |e: crate::error::Error| e.context(scene.source.display());
    let prefix = &scene.outputs.prefix;
    let shading = Shading::new(
        decision.bands,
        decision.path,
        decision.method,
        decision.terms,
    )
    .map_err(in_scene)?;
    let request = Request {
        contents: Contents::Path(shading),
        prefix: prefix.clone(),
        import_path: scene.outputs.import_path.clone(),
        include: scene.outputs.include,
        kernel: None,
        fuse_fma: false,
        command_line: command_line.to_string(),
    };
    let module = generate::module(&request);
    let stem = scene
        .source
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scene");
    let languages = &scene.outputs.languages;
    let outputs = generate::from_module(&request, &module, languages).map_err(in_scene)?;
    let mut artifacts: Vec<Artifact> = languages
        .iter()
        .zip(outputs)
        .map(|(lang, output)| Artifact {
            name: format!("{stem}.{}", lang.file_extension()),
            bytes: output.as_bytes().to_vec(),
        })
        .collect();
    let report = report(scene, decision, &module, &artifacts);
    artifacts.push(Artifact {
        name: "report.md".to_string(),
        bytes: markdown(&report).into_bytes(),
    });
    let mut json = serde_json::to_string_pretty(&report).expect("the report serialises");
    json.push('\n');
    artifacts.push(Artifact {
        name: "report.json".to_string(),
        bytes: json.into_bytes(),
    });
    Ok(artifacts)
}

fn report(scene: &Scene, decision: Decision, module: &Module, shaders: &[Artifact]) -> Report {
    let prefix = &scene.outputs.prefix;
    let counts = OpCount::of_module(module);
    let (params, _) = module
        .signature(Name::Shade)
        .expect("every scene has its shading function");
    let params: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
    Report {
        scene: scene.source.display().to_string(),
        decision,
        shading_function: format!("{prefix}{}({})", Name::Shade, params.join(", ")),
        functions: module
            .ids()
            .map(|id| EmittedFunction {
                name: format!("{prefix}{id}"),
                ops: counts[&id],
            })
            .collect(),
        files: shaders.iter().map(|a| a.name.clone()).collect(),
    }
}

fn markdown(report: &Report) -> String {
    let d = &report.decision;
    let mut text = format!(
        "# Scene {}\n\n\
         - **Path:** {} — {}.\n\
         - **Method:** {} — {}.\n\
         - **Bands:** {} — {}.\n\
         - **Shading function:** `{}`, L_o = {}.\n\n\
         ## Expected error\n\n\
         RMSE of the outgoing radiance against 10,000 stratified rays per light \
         (visibility taken as 1), measured by {}.\n\n\
         | bands | RMSE |\n|---|---|\n",
        report.scene,
        d.path.name(),
        d.path_reason,
        d.method.map_or("none", |m| m.name()),
        d.method_reason,
        d.bands,
        d.bands_reason,
        report.shading_function,
        d.terms.radiance(),
        d.measured_by,
    );
    for e in &d.expected_rmse {
        text += &format!("| {} | {:.4e} |\n", e.bands, e.rmse);
    }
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
