//! The low-order forms in a diffuse G-buffer pass, shgen's function beside
//! the same formula written by hand in SHforHLSL's way
//! (`templates/isa_forms_hand.*`), and the pass, include and compilation
//! that `eval`'s subjects share.

use std::sync::Arc;

use askama::Template;
use rayon::prelude::*;
use serde::Serialize;

use crate::backends::Lang;
use crate::bands::Bands;
use crate::emit::{DEFAULT_PREFIX, WORKGROUP_SIZE};
use crate::error::{Error, Result};
use crate::generate::{ModuleOptions, Pipeline};
use crate::ir::{FunctionId, GEOMERICS_COEFFICIENTS, Name, Ty, ZH3_COEFFICIENTS};
use crate::methods::{registry, splat_floats};

use super::spirv::{glslang, naga_spirv, text_of};
use super::subjects::{Front, Subject, What};

crate::vocabulary::vocabulary! {
    "form";
    /// A low-order form of shading by a probe.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum Form {
        /// The irradiance of the N-band SH (by hand at 2 and 3 bands only).
        Irradiance = "irradiance",
        /// The same from the pre-scaled probe (no hand form).
        Prescaled = "prescaled",
        /// Geomerics' non-linear L1 irradiance.
        Geomerics = "geomerics",
        /// The same from the pre-scaled probe (the hand form is the plain one).
        GeomericsPrescaled = "geomerics-prescaled",
        /// ZH3 stored beside L1, each channel about its own axis.
        Zh3 = "zh3",
        /// ZH3 stored beside L1, about the luminance axis.
        Zh3Luminance = "zh3-luminance",
        /// ZH3 hallucinated from L1, about the luminance axis.
        Zh3Hallucinate = "zh3-hallucinate",
        /// The specular term of the probe's dominant light.
        DominantSpecular = "dominant-specular",
        /// The L2 probe at the normal.
        Evaluate = "evaluate",
        /// Two L2 probes blended, every coefficient stored.
        Lerp = "lerp",
        /// L2 truncated to L1, every coefficient stored.
        ToL1 = "to-l1",
        /// An L2 probe dotted with a lobe of one channel.
        Dot = "dot",
        /// A Gaussian splat's colour from its SH of degree N − 1 (at most
        /// 3), beside our rendition of the reference rasteriser's.
        SplatColour = "splat-colour",
    }
}

/// Who wrote a subject's code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Author {
    /// shgen's generated function.
    Shgen,
    /// Written by hand: in SHforHLSL's way for the forms, Sloan's
    /// evaluation for `eval`.
    Hand,
}

impl Author {
    pub const ALL: [Author; 2] = [Author::Shgen, Author::Hand];

    pub fn name(self) -> &'static str {
        match self {
            Author::Shgen => "shgen",
            Author::Hand => "hand",
        }
    }
}

/// What a form's pass takes and writes.
struct Shape {
    bands: Bands,
    /// The probe's parameter: vec4s of the uniform buffer it is built from.
    input: usize,
    /// The shgen function and the hand one, if the hand library has it.
    function: FunctionId,
    hand: Option<&'static str>,
    output: Output,
}

/// What a pass stores per pixel.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Output {
    /// albedo × max(E, 0).
    Irradiance,
    /// The value itself.
    Colour,
    /// This many RGB coefficients.
    Coefficients(usize),
}

impl Form {
    /// Its pass at `bands`, for the forms of any band count (irradiance,
    /// prescaled); the others have their own.
    fn shape(self, bands: Bands) -> Shape {
        let rgb = |name: Name| FunctionId::from(name).rgb();
        let (fixed, input, function, hand, output) = match self {
            Form::Irradiance => (
                None,
                bands.coefficients(),
                rgb(Name::Irradiance),
                match bands.get() {
                    2 => Some("hand_irradiance_l1"),
                    3 => Some("hand_irradiance_l2"),
                    _ => None,
                },
                Output::Irradiance,
            ),
            Form::Prescaled => (
                None,
                Ty::PackedRgb(bands.coefficients()).components() / 4,
                rgb(Name::IrradiancePrescaled),
                None,
                Output::Irradiance,
            ),
            Form::Geomerics => (
                Some(2),
                4,
                rgb(Name::GeomericsIrradiance),
                Some("hand_geomerics"),
                Output::Irradiance,
            ),
            Form::GeomericsPrescaled => (
                Some(2),
                GEOMERICS_COEFFICIENTS,
                rgb(Name::GeomericsIrradiancePrescaled),
                Some("hand_geomerics"),
                Output::Irradiance,
            ),
            Form::Zh3 => (
                Some(2),
                ZH3_COEFFICIENTS,
                rgb(Name::Zh3Irradiance),
                Some("hand_zh3"),
                Output::Irradiance,
            ),
            Form::Zh3Luminance => (
                Some(2),
                ZH3_COEFFICIENTS,
                rgb(Name::Zh3LuminanceIrradiance),
                Some("hand_zh3_luminance"),
                Output::Irradiance,
            ),
            Form::Zh3Hallucinate => (
                Some(2),
                4,
                rgb(Name::Zh3HallucinateIrradiance),
                Some("hand_zh3_hallucinate"),
                Output::Irradiance,
            ),
            Form::DominantSpecular => (
                Some(2),
                4,
                rgb(Name::DominantSpecular),
                Some("hand_dominant_specular"),
                Output::Colour,
            ),
            Form::Evaluate => (
                Some(3),
                9,
                rgb(Name::Evaluate),
                Some("hand_evaluate_l2"),
                Output::Irradiance,
            ),
            Form::Lerp => (
                Some(3),
                9,
                rgb(Name::Lerp),
                Some("hand_lerp_l2"),
                Output::Coefficients(9),
            ),
            Form::ToL1 => (
                Some(3),
                9,
                rgb(Name::L1Form),
                Some("hand_l2_to_l1"),
                Output::Coefficients(4),
            ),
            Form::Dot => (
                Some(3),
                9,
                rgb(Name::Dot),
                Some("hand_dot_l2"),
                Output::Irradiance,
            ),
            Form::SplatColour => {
                let bands = bands.get().min(SPLAT_MAX_BANDS);
                (
                    Some(bands),
                    splat_floats(bands).div_ceil(4),
                    Name::SplatColour.into(),
                    Some("hand_splat_colour"),
                    Output::Colour,
                )
            }
        };
        Shape {
            bands: fixed.map_or(bands, Bands::of),
            input,
            function,
            hand,
            output,
        }
    }

    /// Its band count, `bands` for the forms of any.
    pub fn bands(self, bands: Bands) -> Bands {
        self.shape(bands).bands
    }

    /// Whether the hand library has it at `bands`.
    pub fn has_hand_form(self, bands: Bands) -> bool {
        self.shape(bands).hand.is_some()
    }
}

/// The splat files' band limit: SH of degree 0 to 3.
const SPLAT_MAX_BANDS: u32 = 4;

/// The pixel's inputs: normal, albedo, reflection, exponent, lerp weight,
/// then a lobe of nine coefficients.
pub(super) const PIXEL_STRIDE: usize = 20;

/// What both form templates fill in.
pub(super) struct PassText {
    /// The uniform probe's vec4s.
    pub(super) probe_vec4s: usize,
    /// Statements that build the arguments from `probe` and the pixel.
    pub(super) arguments: Vec<String>,
    /// The call, an expression.
    pub(super) call: String,
    /// Statements that store the result `e` of pixel `id.x`.
    pub(super) stores: Vec<String>,
    /// The type of `e` in GLSL.
    pub(super) result_type: String,
    pub(super) pixel_stride: usize,
    pub(super) workgroup_size: u32,
    pub(super) entry_point: &'static str,
}

#[derive(Template)]
#[template(path = "isa_forms.wgsl")]
struct WgslForms<'a> {
    include: &'a str,
    hand: &'a str,
    pass: PassText,
}

#[derive(Template)]
#[template(path = "isa_forms.comp")]
struct GlslForms<'a> {
    include: &'a str,
    hand: &'a str,
    pass: PassText,
}

pub(super) const ENTRY_POINT: &str = "form_pass";

/// A splat's SH from the uniform's floats with constant indices, in `lang`:
/// as shgen takes it (the .ply's layout, `floats` of them) or as the
/// reference rasteriser holds it (one vec3 per coefficient, 16, the
/// floats coefficient-major and zero past `floats`), called at the pixel's
/// n (the splat) and r (the camera).
fn splat_arguments(bands: u32, author: Author, lang: Lang) -> (Vec<String>, Vec<String>) {
    const LANES: [&str; 4] = ["x", "y", "z", "w"];
    let floats = splat_floats(bands);
    let float = |j: usize| match j < floats {
        true => format!("probe[{}].{}", j / 4, LANES[j % 4]),
        false => "0.0".to_string(),
    };
    match author {
        Author::Shgen => {
            let items: Vec<String> = (0..floats).map(float).collect();
            let line = match lang {
                Lang::Glsl => format!(
                    "float sh[{floats}] = float[{floats}]({});",
                    items.join(", ")
                ),
                _ => format!("let sh = array<f32, {floats}>({});", items.join(", ")),
            };
            (vec![line], ["sh", "n", "r"].map(String::from).to_vec())
        }
        Author::Hand => {
            let vec3 = match lang {
                Lang::Glsl => "vec3",
                _ => "vec3<f32>",
            };
            let items: Vec<String> = (0..16)
                .map(|i| {
                    format!(
                        "{vec3}({}, {}, {})",
                        float(3 * i),
                        float(3 * i + 1),
                        float(3 * i + 2)
                    )
                })
                .collect();
            let line = match lang {
                Lang::Glsl => format!("vec3 sh[16] = vec3[16]({});", items.join(", ")),
                _ => format!("let sh = array<vec3<f32>, 16>({});", items.join(", ")),
            };
            let degree = (bands - 1).to_string();
            (
                vec![line],
                vec![degree, "sh".into(), "n".into(), "r".into()],
            )
        }
    }
}

/// The arrays a form's function takes, built from the uniform probe with
/// constant indices, in `lang`.
fn arguments(form: Form, input: usize, lang: Lang) -> (usize, Vec<String>, Vec<&'static str>) {
    let array = |name: &str, count: usize, first: usize| -> String {
        let items: Vec<String> = (first..first + count)
            .map(|i| format!("probe[{i}].xyz"))
            .collect();
        match lang {
            Lang::Glsl => format!(
                "vec3 {name}[{count}] = vec3[{count}]({});",
                items.join(", ")
            ),
            _ => format!(
                "let {name} = array<vec3<f32>, {count}>({});",
                items.join(", ")
            ),
        }
    };
    match form {
        Form::Lerp => (
            2 * input,
            vec![array("a", input, 0), array("b", input, input)],
            vec!["a", "b", "t"],
        ),
        Form::Dot => {
            let items: Vec<String> = (0..9)
                .map(|i| format!("gbuffer[p + {}u]", 11 + i))
                .collect();
            let lobe = match lang {
                Lang::Glsl => format!("float lobe[9] = float[9]({});", items.join(", ")),
                _ => format!("let lobe = array<f32, 9>({});", items.join(", ")),
            };
            (input, vec![array("l", input, 0), lobe], vec!["l", "lobe"])
        }
        Form::DominantSpecular => (input, vec![array("l", input, 0)], vec!["l", "n", "r", "s"]),
        Form::ToL1 => (input, vec![array("l", input, 0)], vec!["l"]),
        // The pre-scaled probe is the uniform array itself, packed.
        Form::Prescaled => (input, Vec::new(), vec!["probe", "n"]),
        _ => (input, vec![array("l", input, 0)], vec!["l", "n"]),
    }
}

/// The stores of `e` for a pass writing `output`.
fn stores(output: Output, lang: Lang) -> Vec<String> {
    let vec4 = match lang {
        Lang::Glsl => "vec4",
        _ => "vec4<f32>",
    };
    let zero = match lang {
        Lang::Glsl => "vec3(0.0)",
        _ => "vec3<f32>(0.0)",
    };
    match output {
        Output::Irradiance => vec![format!(
            "color[id.x] = {vec4}(albedo * max(e, {zero}), 1.0);"
        )],
        Output::Colour => vec![format!("color[id.x] = {vec4}(e, 1.0);")],
        Output::Coefficients(count) => (0..count)
            .map(|i| format!("color[id.x * {count}u + {i}u] = {vec4}(e[{i}], 1.0);"))
            .collect(),
    }
}

/// The form passes of `forms` (each at its own band count, or for the
/// forms of any band count at each of `bands`) by each author of
/// `authors` that wrote it, through each front end of `fronts`.
pub fn form_passes(
    forms: &[Form],
    bands: &[Bands],
    authors: &[Author],
    fronts: &[Front],
) -> Result<Vec<Subject>> {
    let mut shapes: Vec<(Form, Shape)> = Vec::new();
    for &form in forms {
        for &n in bands {
            let shape = form.shape(n);
            if !shapes
                .iter()
                .any(|(f, s)| *f == form && s.bands == shape.bands)
            {
                shapes.push((form, shape));
            }
        }
    }
    let shapes: Vec<(Form, Shape, Vec<crate::backends::Output>)> = shapes
        .into_par_iter()
        .map(|(form, shape)| {
            let generated = include_of(shape.bands, shape.function)?;
            Ok((form, shape, generated))
        })
        .collect::<Result<_>>()?;
    let mut tasks = Vec::new();
    for (form, shape, generated) in &shapes {
        for &author in authors {
            let hand = match (author, shape.hand) {
                (Author::Hand, None) => continue,
                (_, hand) => hand.unwrap_or_default(),
            };
            for &front in fronts {
                tasks.push((*form, shape, generated, author, hand, front));
            }
        }
    }
    // glslang runs a process per shader: the passes are made in parallel.
    tasks
        .into_par_iter()
        .map(|(form, shape, generated, author, hand, front)| {
            let lang = match front {
                Front::Naga => Lang::Wgsl,
                Front::Glslang => Lang::Glsl,
            };
            let input = match (form, author) {
                // The hand library has no pre-scaled form: it takes L1.
                (Form::GeomericsPrescaled, Author::Hand) => 4,
                _ => shape.input,
            };
            let (probe_vec4s, arguments, names) = match form {
                Form::SplatColour => {
                    let (lines, names) = splat_arguments(shape.bands.get(), author, lang);
                    (input, lines, names)
                }
                _ => {
                    let (vec4s, lines, names) = arguments(form, input, lang);
                    (vec4s, lines, names.into_iter().map(String::from).collect())
                }
            };
            let call = match author {
                Author::Shgen => {
                    format!("{DEFAULT_PREFIX}{}({})", shape.function, names.join(", "))
                }
                Author::Hand => format!("{hand}({})", names.join(", ")),
            };
            let pass = PassText {
                probe_vec4s,
                arguments,
                call,
                stores: stores(shape.output, lang),
                result_type: match shape.output {
                    Output::Coefficients(count) => format!("vec3[{count}]"),
                    Output::Irradiance | Output::Colour => "vec3".to_string(),
                },
                pixel_stride: PIXEL_STRIDE,
                workgroup_size: WORKGROUP_SIZE,
                entry_point: ENTRY_POINT,
            };
            let spirv = compile(
                front,
                pass,
                text_of(&generated[usize::from(lang == Lang::Glsl)])?,
                &format!("sh{}.glsl", shape.bands),
                hand_text(front),
            )?;
            Ok(Subject {
                what: What::Form { form, author },
                bands: shape.bands,
                front,
                spirv: Arc::new(spirv),
                entry_point: entry_point(front),
                ir_live: None,
            })
        })
        .collect()
}

/// The WGSL and GLSL include of `function` at `bands` and what it calls
/// alone, as `shgen scene` emits only what a scene needs: the driver
/// compiles the same code as with the whole include.
pub(super) fn include_of(
    bands: Bands,
    function: FunctionId,
) -> Result<Vec<crate::backends::Output>> {
    let mut module = crate::ir::Module::default();
    match function.rgb {
        true => registry::add_rgb_with_callees(&mut module, function.name, bands.get()),
        false => registry::add_with_callees(&mut module, function.name, bands.get()),
    }
    let options = ModuleOptions {
        languages: vec![Lang::Wgsl, Lang::Glsl],
        ..ModuleOptions::new(bands)
    };
    Pipeline::of_module(module, &options).outputs()
}

fn hand_text(front: Front) -> &'static str {
    match front {
        Front::Naga => include_str!("../../templates/isa_forms_hand.wgsl"),
        Front::Glslang => include_str!("../../templates/isa_forms_hand.glsl"),
    }
}

pub(super) fn entry_point(front: Front) -> String {
    match front {
        Front::Naga => ENTRY_POINT.to_string(),
        Front::Glslang => "main".to_string(),
    }
}

/// The pass `pass` with `include` (named `include_name` for glslang's
/// `#include`) and `hand` beside it, through `front`.
pub(super) fn compile(
    front: Front,
    pass: PassText,
    include: &str,
    include_name: &str,
    hand: &str,
) -> Result<Vec<u32>> {
    let template = |e: askama::Error| Error::internal(format!("template: {e}"));
    match front {
        Front::Naga => {
            let source = WgslForms {
                include,
                hand,
                pass,
            }
            .render()
            .map_err(template)?;
            let (parsed, info) = crate::backends::parse(&source)?;
            naga_spirv(&parsed, &info, &source, None)
        }
        Front::Glslang => {
            let source = GlslForms {
                include: include_name,
                hand,
                pass,
            }
            .render()
            .map_err(template)?;
            glslang(&source, &[(include_name, include)])
        }
    }
}
