//! What `shgen isa` compiles: the batch kernels that validation dispatches,
//! and engine-like G-buffer passes over the light-list functions, each
//! through naga (WGSL) and through glslang (the GLSL include), and a
//! user's shader.

use std::sync::Arc;

use askama::Template;
use serde::Serialize;

use crate::backends::{self, Lang};
use crate::bands::Bands;
use crate::emit::{self, DEFAULT_PREFIX, WORKGROUP_SIZE};
use crate::error::{Error, Result};
use crate::generate::{ModuleOptions, Pipeline, Request};
use crate::ir::{FunctionId, Name};
use crate::methods::registry;

use super::irradiance::Irradiance;
use super::spirv::{glslang, glslang_file, naga_spirv, text_of};

/// The compiler front end that made the SPIR-V.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Front {
    /// shgen's WGSL through naga's SPIR-V writer, as wgpu does.
    Naga,
    /// shgen's GLSL through glslang (`glslangValidator -V`), as Vulkan
    /// engines written in GLSL do.
    Glslang,
}

impl Front {
    pub const ALL: [Front; 2] = [Front::Naga, Front::Glslang];

    pub fn name(self) -> &'static str {
        match self {
            Front::Naga => "naga",
            Front::Glslang => "glslang",
        }
    }
}

/// An engine-like compute pass: per pixel, `shading_point` once, then
/// `sphere_light` for each of `lights` sphere lights, unrolled, and
/// `environment_light` with an RGB probe when `probe`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Pass {
    pub lights: u32,
    pub probe: bool,
}

impl Pass {
    /// `2 lights`, `2 lights + probe`.
    pub fn name(self) -> String {
        let plural = if self.lights == 1 { "" } else { "s" };
        let probe = if self.probe { " + probe" } else { "" };
        format!("{} light{plural}{probe}", self.lights)
    }
}

/// What a subject is.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum What {
    /// The batch kernel of one emitted function.
    Kernel {
        function: String,
    },
    Pass(Pass),
    /// A diffuse G-buffer pass by an RGB probe.
    Irradiance {
        form: Irradiance,
    },
    /// A G-buffer pass of a low-order form, by shgen or by hand.
    Form {
        form: super::Form,
        author: super::Author,
    },
    /// A pass that stores every Y_i of the normal, by shgen's eval or by
    /// our rendition of Sloan's.
    Eval {
        author: super::Author,
    },
    /// A pass as users write it, with a light loop and a probe.
    User(super::UserPass),
    /// The grid sampler's batch kernel, its probes in one encoding.
    GridSample {
        encoding: crate::environment::Encoding,
    },
    /// A compute shader of the user's own, from a file.
    Shader {
        file: String,
    },
}

impl What {
    pub fn name(&self) -> String {
        match self {
            What::Kernel { function } => format!("{function} kernel"),
            What::Pass(pass) => format!("pass, {}", pass.name()),
            What::Irradiance { form } => format!("irradiance, {}", form.name()),
            What::Form { form, author } => format!("form, {form}, {}", author.name()),
            What::Eval { author } => format!("eval, {}", author.name()),
            What::User(pass) => format!("user, {}", pass.name()),
            What::GridSample { encoding } => format!("grid sample, {encoding}"),
            What::Shader { file } => file.clone(),
        }
    }
}

/// One compute shader to compile.
#[derive(Clone, Debug)]
pub struct Subject {
    pub what: What,
    pub bands: Bands,
    pub front: Front,
    pub spirv: Arc<Vec<u32>>,
    pub entry_point: String,
    /// For a kernel, its function's most live values on the IR, fused into
    /// fma as the driver fuses it ([`crate::ir::max_live`]), to set beside
    /// the driver's count.
    pub ir_live: Option<usize>,
}

/// The batch kernel of every function of the default library at `bands`
/// (what `shgen emit --bands N` writes and validation dispatches), through
/// each front end of `fronts`.
pub fn kernels(bands: Bands, fronts: &[Front]) -> Result<Vec<Subject>> {
    request_kernels(&Request::new(bands.get()), None, fronts)
}

/// The batch kernels of `request`'s module (only `only`'s when given),
/// through each front end of `fronts`.
pub fn request_kernels(
    request: &Request,
    only: Option<FunctionId>,
    fronts: &[Front],
) -> Result<Vec<Subject>> {
    let checked = request.check()?;
    let pipeline = Pipeline::new(&checked);
    let module = pipeline.optimised();
    // The driver fuses a product into the sums that use it, so the live
    // values it holds are those of the fused code.
    let fused_request = request.clone().fuse_fma(true).check()?;
    let fused_pipeline = Pipeline::new(&fused_request);
    let fused = fused_pipeline.optimised();
    let text = pipeline.kernels_wgsl()?;
    let (parsed, info) = backends::parse(&text)?;
    // A light loop's `shade` is emitted from a template, outside the IR.
    let light_loop = checked.contents().light_loop();
    let looped = light_loop.map(|_| FunctionId::from(crate::ir::Name::Shade));
    let functions: Vec<FunctionId> = module
        .ids()
        .chain(looped)
        .filter(|id| !id.is_part() && only.is_none_or(|only| only == *id))
        .collect();
    let mut subjects = Vec::new();
    for &front in fronts {
        let shared = match front {
            Front::Naga => Some(Arc::new(naga_spirv(&parsed, &info, &text, None)?)),
            Front::Glslang => None,
        };
        for &id in &functions {
            let entry_point = emit::kernel_name(checked.prefix(), id);
            let spirv = match &shared {
                Some(words) => words.clone(),
                None => {
                    let options = backends::Options {
                        entry_point: Some(entry_point.clone()),
                        ..Default::default()
                    };
                    let glsl = backends::write(&parsed, &info, &text, Lang::Glsl, &options)?;
                    Arc::new(glslang(text_of(&glsl)?, &[])?)
                }
            };
            subjects.push(Subject {
                what: What::Kernel {
                    function: format!("{}{id}", checked.prefix()),
                },
                bands: checked.bands(),
                front,
                spirv,
                entry_point: match front {
                    Front::Naga => entry_point,
                    Front::Glslang => "main".to_string(),
                },
                ir_live: (Some(id) != looped).then(|| crate::ir::max_live(fused, id)),
            });
        }
    }
    Ok(subjects)
}

/// The light-list functions an engine-like pass calls.
const PASS_CALLS: [Name; 3] = [
    Name::ShadingPoint,
    Name::SphereLight,
    Name::EnvironmentLight,
];

/// The engine-like passes `passes` at `bands`, through each front end of
/// `fronts`. Each includes the default include's functions that it calls
/// and what they reach, as `shgen scene` emits only what a scene needs:
/// the driver compiles the same code as with the whole include (it never
/// sees an uncalled function), and glslang parses a quarter of the text.
pub fn passes(bands: Bands, passes: &[Pass], fronts: &[Front]) -> Result<Vec<Subject>> {
    let generated = light_include(bands)?;
    let (wgsl, glsl) = (text_of(&generated[0])?, text_of(&generated[1])?);
    let include_name = format!("sh{bands}.glsl");
    let mut subjects = Vec::new();
    for &pass in passes {
        if pass.lights == 0 {
            return Err(Error::usage("a pass needs at least one sphere light"));
        }
        for &front in fronts {
            let shape = PassShape::new(bands, pass);
            let spirv = match front {
                Front::Naga => {
                    let source = WgslPass {
                        include: wgsl,
                        shape,
                    }
                    .render()
                    .map_err(|e| Error::internal(format!("template: {e}")))?;
                    let (parsed, info) = backends::parse(&source)?;
                    naga_spirv(&parsed, &info, &source, None)?
                }
                Front::Glslang => {
                    let source = GlslPass {
                        include: &include_name,
                        shape,
                    }
                    .render()
                    .map_err(|e| Error::internal(format!("template: {e}")))?;
                    glslang(&source, &[(&include_name, glsl)])?
                }
            };
            subjects.push(Subject {
                what: What::Pass(pass),
                bands,
                front,
                spirv: Arc::new(spirv),
                entry_point: match front {
                    Front::Naga => PASS_ENTRY_POINT.to_string(),
                    Front::Glslang => "main".to_string(),
                },
                ir_live: None,
            });
        }
    }
    Ok(subjects)
}

const PASS_ENTRY_POINT: &str = "shade_pass";

/// The WGSL and GLSL includes of the light-list functions a pass calls at
/// `bands`, with `environment_light`'s padded form, and what they reach.
pub(super) fn light_include(bands: Bands) -> Result<Vec<backends::Output>> {
    let options = ModuleOptions {
        languages: vec![Lang::Wgsl, Lang::Glsl],
        ..ModuleOptions::new(bands)
    };
    let mut module = registry::module_of(&PASS_CALLS, bands.get());
    let environment = module
        .function(Name::EnvironmentLight)
        .and_then(crate::methods::padded_form)
        .expect("environment_light takes RGB SH");
    module.add(environment);
    Pipeline::of_module(module, &options).outputs()
}

/// A compute shader of the user's: `source`, read from `file`, WGSL
/// through naga as wgpu compiles it, or through glslang GLSL (a `.comp` or
/// `.glsl` file) or HLSL (`.hlsl`), its `#include`s resolved beside the
/// file. Its entry point is `entry_point`, or for WGSL its only compute
/// entry point, for GLSL `main`; HLSL needs it named.
pub fn shader(file: &std::path::Path, source: &str, entry_point: Option<&str>) -> Result<Subject> {
    let extension = file.extension().and_then(|e| e.to_str()).unwrap_or("");
    let glslang_language = match extension {
        "comp" => Some(false),
        e if e == Lang::Glsl.file_extension() => Some(false),
        e if e == Lang::Hlsl.file_extension() => Some(true),
        _ => None,
    };
    let name = file.display().to_string();
    let (front, spirv, entry_point) = if let Some(hlsl) = glslang_language {
        let directory = file.parent().unwrap_or(std::path::Path::new("."));
        let entry = match (hlsl, entry_point) {
            (_, Some(entry)) => entry,
            (false, None) => "main",
            (true, None) => {
                return Err(Error::usage(format!(
                    "{name} is HLSL: name its entry point with --entry-point"
                )));
            }
        };
        let words = glslang_file(source, directory, hlsl.then_some(entry))?;
        (Front::Glslang, words, entry.to_string())
    } else {
        let (parsed, info) = backends::parse(source).map_err(|e| e.context(&name))?;
        let entry = match entry_point {
            Some(entry) => entry.to_string(),
            None => {
                let compute: Vec<&naga::EntryPoint> = parsed
                    .entry_points
                    .iter()
                    .filter(|e| e.stage == naga::ShaderStage::Compute)
                    .collect();
                match compute.as_slice() {
                    [one] => one.name.clone(),
                    _ => {
                        return Err(Error::usage(format!(
                            "{name} has {} compute entry points: name one with --entry-point",
                            compute.len()
                        )));
                    }
                }
            }
        };
        let words = naga_spirv(&parsed, &info, source, Some(&entry))?;
        (Front::Naga, words, entry)
    };
    Ok(Subject {
        what: What::Shader { file: name },
        bands: Bands::of(1),
        front,
        spirv: Arc::new(spirv),
        entry_point,
        ir_live: None,
    })
}

/// The grid sampler's batch kernel at `bands` in each of `encodings`
/// (what `shgen project --sampler` writes), through each front end of
/// `fronts`: the kernel as naga's SPIR-V, or naga's GLSL of it through glslang.
pub fn grid_samplers(
    bands: Bands,
    encodings: &[crate::environment::Encoding],
    fronts: &[Front],
) -> Result<Vec<Subject>> {
    let entry = crate::environment::sampler_entry_point(DEFAULT_PREFIX);
    let mut subjects = Vec::new();
    for &encoding in encodings {
        let wgsl = crate::environment::sampler_wgsl(
            bands,
            encoding,
            crate::environment::GridBinding::default(),
            DEFAULT_PREFIX,
            &[],
        )?;
        let (module, info) = backends::parse(&wgsl)?;
        for &front in fronts {
            let (spirv, entry_point) = match front {
                Front::Naga => (
                    naga_spirv(&module, &info, &wgsl, Some(&entry))?,
                    entry.clone(),
                ),
                Front::Glslang => {
                    let options = backends::Options {
                        entry_point: Some(entry.clone()),
                        ..Default::default()
                    };
                    let glsl = backends::write(&module, &info, &wgsl, Lang::Glsl, &options)?;
                    (glslang(text_of(&glsl)?, &[])?, "main".to_string())
                }
            };
            subjects.push(Subject {
                what: What::GridSample { encoding },
                bands,
                front,
                spirv: Arc::new(spirv),
                entry_point,
                ir_live: None,
            });
        }
    }
    Ok(subjects)
}

/// What both pass templates fill in.
#[derive(Clone, Copy)]
struct PassShape {
    lights: u32,
    probe: bool,
    coefficients: usize,
    point_size: usize,
    pixel_stride: u32,
    workgroup_size: u32,
    prefix: &'static str,
    entry_point: &'static str,
}

impl PassShape {
    fn new(bands: Bands, pass: Pass) -> PassShape {
        PassShape {
            lights: pass.lights,
            probe: pass.probe,
            coefficients: bands.coefficients(),
            point_size: bands.coefficients() + 7,
            // Position, normal, reflection (3 each), exponent, albedo (3), specular.
            pixel_stride: 14,
            workgroup_size: WORKGROUP_SIZE,
            prefix: DEFAULT_PREFIX,
            entry_point: PASS_ENTRY_POINT,
        }
    }
}

#[derive(Template)]
#[template(path = "isa_pass.wgsl")]
struct WgslPass<'a> {
    include: &'a str,
    shape: PassShape,
}

#[derive(Template)]
#[template(path = "isa_pass.comp")]
struct GlslPass<'a> {
    include: &'a str,
    shape: PassShape,
}
