//! `shgen isa`: registers, spills, waves and instructions from a Vulkan
//! driver's compiler.

use std::path::PathBuf;

use crate::error::Result;
use crate::isa::{self, Front, Pass, Target};
use crate::output::{check_outputs, write_output};

use super::{BandList, parse_band_list, parse_family, write_stdout};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// A table per driver: the main statistics and the compile time.
    Table,
    /// One row per subject and driver, every statistic the driver gives.
    Csv,
    /// An array of rows, every statistic with the driver's description.
    Json,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Subjects {
    /// The batch kernel of every function of the default library.
    Kernels,
    /// Engine-like G-buffer passes: `shading_point`, then `sphere_light`
    /// per light (unrolled), with and without an RGB probe.
    Passes,
    /// Diffuse G-buffer passes by an RGB probe: shgen's irradiance beside
    /// the engines' (see --irradiance).
    Irradiance,
    /// G-buffer passes of the low-order forms (see --forms), shgen's
    /// beside the same formula written by hand in SHforHLSL's way; the
    /// irradiance and prescaled forms at the --bands counts.
    Forms,
    /// Passes that store every Y_i of the normal: shgen's eval beside our
    /// rendition of Sloan's (at the --bands counts).
    Eval,
    /// Passes as users write them: a loop over a uniform array of 2 sphere
    /// lights, and the RGB probe copied in a loop, declared as vec3s, or
    /// passed padded; the environment before or after the lights.
    User,
    /// The probe-grid sampler's batch kernel (`shgen project --sampler`)
    /// in each encoding (see --encoding), at the --bands counts.
    Grid,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Probe {
    /// Sphere lights alone.
    Without,
    /// Sphere lights and `environment_light` with an RGB probe.
    With,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Band counts: N, A..=B, A..B or a comma list of them, within 1..=16.
    #[arg(long, value_parser = parse_band_list, default_value = "9")]
    bands: BandList,
    /// AMD families compiled by RADV on a null device (RADV_FORCE_FAMILY):
    /// navi21 (RDNA2), gfx1100 (RDNA3), or any family Mesa knows.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "navi21,gfx1100",
        value_parser = parse_family,
        conflicts_with = "adapter"
    )]
    family: Vec<String>,
    /// Compile with the machine's own Vulkan adapter instead (discrete first).
    #[arg(long)]
    adapter: bool,
    /// Front ends: naga (WGSL) and glslang (the GLSL include).
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "naga,glslang"
    )]
    front: Vec<Front>,
    /// What to compile: by default kernels and passes, or only the scene's
    /// shader with --scene.
    #[arg(long, value_enum, value_delimiter = ',')]
    subjects: Vec<Subjects>,
    /// The passes' sphere-light counts.
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,8", value_parser = clap::value_parser!(u32).range(1..=64))]
    lights: Vec<u32>,
    /// Also the batch kernel of the shader that `shgen scene FILE` writes.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Also compute shaders of your own: WGSL through naga as wgpu
    /// compiles it, or GLSL (`.comp`, `.glsl`) or HLSL (`.hlsl`) through
    /// glslang with `#include` beside the file.
    #[arg(long)]
    shader: Vec<PathBuf>,
    /// The entry point of the --shader files (WGSL: by default the one
    /// compute entry point; GLSL: main; HLSL: required).
    #[arg(long)]
    entry_point: Option<String>,
    /// The passes with the RGB probe, without, or both.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "without,with"
    )]
    probe: Vec<Probe>,
    /// The irradiance passes' forms: none, filament, threejs, plain, prescaled.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "none,filament,threejs,plain,prescaled"
    )]
    irradiance: Vec<isa::Irradiance>,
    /// The grid sampler's encodings; all when absent.
    #[arg(long, value_enum, value_delimiter = ',')]
    encoding: Vec<crate::environment::Encoding>,
    /// The form passes' forms; all when absent.
    #[arg(long, value_enum, value_delimiter = ',')]
    forms: Vec<isa::Form>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Output file, replaced atomically; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    if let Some(path) = &args.output {
        check_outputs(&[path])?;
    }
    let targets: Vec<Target> = if args.adapter {
        vec![Target::Adapter]
    } else {
        args.family.iter().cloned().map(Target::Radv).collect()
    };
    let fronts: Vec<Front> = Front::ALL
        .into_iter()
        .filter(|f| args.front.contains(f))
        .collect();
    let passes: Vec<Pass> = args
        .probe
        .iter()
        .flat_map(|probe| {
            args.lights.iter().map(|&lights| Pass {
                lights,
                probe: *probe == Probe::With,
            })
        })
        .collect();
    let chosen = match (
        args.subjects.as_slice(),
        &args.scene,
        args.shader.is_empty(),
    ) {
        ([], None, true) => vec![Subjects::Kernels, Subjects::Passes],
        (chosen, _, _) => chosen.to_vec(),
    };
    let mut shaders = Vec::new();
    for path in &args.shader {
        let source = crate::input::read_text(path)?;
        shaders.push(isa::shader(path, &source, args.entry_point.as_deref())?);
    }
    let mut subjects = Vec::new();
    if chosen.contains(&Subjects::Forms) {
        let forms = match args.forms.as_slice() {
            [] => isa::Form::ALL.as_slice(),
            chosen => chosen,
        };
        subjects.extend(isa::form_passes(
            forms,
            &args.bands.0,
            &isa::Author::ALL,
            &fronts,
        )?);
    }
    if chosen.contains(&Subjects::Eval) {
        subjects.extend(isa::eval_passes(&args.bands.0, &isa::Author::ALL, &fronts)?);
    }
    for &bands in &args.bands.0 {
        if chosen.contains(&Subjects::Kernels) {
            subjects.extend(isa::kernels(bands, &fronts)?);
        }
        if chosen.contains(&Subjects::Irradiance) {
            subjects.extend(isa::irradiance_passes(bands, &args.irradiance, &fronts)?);
        }
        if chosen.contains(&Subjects::Passes) {
            subjects.extend(isa::passes(bands, &passes, &fronts)?);
        }
        if chosen.contains(&Subjects::User) {
            subjects.extend(isa::user_passes(bands, &isa::UserPass::ALL, &fronts)?);
        }
        if chosen.contains(&Subjects::Grid) {
            let encodings = match args.encoding.as_slice() {
                [] => crate::environment::Encoding::ALL.as_slice(),
                chosen => chosen,
            };
            subjects.extend(isa::grid_samplers(bands, encodings, &fronts)?);
        }
    }
    if let Some(path) = &args.scene {
        let scene = crate::scene::load(path)?;
        let plan = crate::scene::plan(&scene, "shgen scene", Some(&crate::bench::scene_errors))?;
        let shade = crate::ir::FunctionId::from(crate::ir::Name::Shade);
        subjects.extend(isa::request_kernels(&plan.request, Some(shade), &fronts)?);
    }
    subjects.extend(shaders);
    let rows = isa::measure(&targets, &subjects)?;
    let text = match args.format {
        Format::Table => isa::table(&rows),
        Format::Csv => isa::csv(&rows),
        Format::Json => isa::json(&rows),
    };
    match &args.output {
        Some(path) => write_output(path, text.as_bytes()),
        None => write_stdout(text.as_bytes()),
    }
}
