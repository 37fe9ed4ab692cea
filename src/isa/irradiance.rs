//! The diffuse G-buffer passes by an RGB probe: shgen's irradiance beside
//! our renditions of Filament's and three.js's (`templates/isa_irradiance.*`).

use std::sync::Arc;

use askama::Template;
use serde::Serialize;

use crate::backends::{self, Lang};
use crate::bands::Bands;
use crate::builder::Builder;
use crate::emit::{DEFAULT_PREFIX, WORKGROUP_SIZE};
use crate::error::{Error, Result};

use super::spirv::{glslang, naga_spirv, text_of};
use super::subjects::{Front, Subject, What};

/// How a diffuse G-buffer pass computes the irradiance of an RGB probe:
/// shgen's, or an engine's published formula (our own renditions of them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Irradiance {
    /// No SH: the loads and stores alone.
    None,
    /// Filament's `irradianceSH`: coefficients pre-scaled on the CPU, basis
    /// 1, y, z, x, yx, yz, 3z²−1, zx, x²−y² (2 and 3 bands).
    Filament,
    /// three.js's `shGetIrradianceAt`: plain coefficients, Ramamoorthi and
    /// Hanrahan's constants in the shader (2 and 3 bands).
    Threejs,
    /// shgen's `shade_rgb` of the irradiance path: plain coefficients.
    Plain,
    /// shgen's `irradiance_prescaled_rgb`: coefficients pre-scaled once per
    /// probe by `prescale_irradiance_rgb`.
    Prescaled,
}

impl Irradiance {
    /// The template's key, and the `--irradiance` name.
    pub fn name(self) -> &'static str {
        match self {
            Irradiance::None => "none",
            Irradiance::Filament => "filament",
            Irradiance::Threejs => "threejs",
            Irradiance::Plain => "plain",
            Irradiance::Prescaled => "prescaled",
        }
    }

    fn description(self) -> &'static str {
        match self {
            Irradiance::None => "none, the loads and stores alone",
            Irradiance::Filament => "Filament's irradianceSH, pre-scaled coefficients",
            Irradiance::Threejs => "three.js's shGetIrradianceAt, plain coefficients",
            Irradiance::Plain => "shgen's shade_rgb, plain coefficients",
            Irradiance::Prescaled => "shgen's irradiance_prescaled_rgb, pre-scaled coefficients",
        }
    }

    /// The engines' formulas exist at 2 and 3 bands only.
    pub fn supports(self, bands: Bands) -> bool {
        match self {
            Irradiance::Filament | Irradiance::Threejs => matches!(bands.get(), 2 | 3),
            _ => true,
        }
    }
}

const IRRADIANCE_ENTRY_POINT: &str = "irradiance_pass";

/// The diffuse G-buffer passes of `forms` at `bands` (the engines' at 2 and
/// 3 bands only), through each front end of `fronts`.
pub fn irradiance_passes(
    bands: Bands,
    forms: &[Irradiance],
    fronts: &[Front],
) -> Result<Vec<Subject>> {
    // shade_rgb is the irradiance path's; irradiance_prescaled_rgb is the library's.
    let path = Builder::new(bands.get())
        .path(crate::methods::paths::Path::Irradiance)
        .channels(crate::generate::Channels::Rgb)
        .languages(&[Lang::Wgsl, Lang::Glsl])
        .include(true)
        .prefix(DEFAULT_PREFIX)
        .generate()?;
    let library = Builder::new(bands.get())
        .channels(crate::generate::Channels::Rgb)
        .languages(&[Lang::Wgsl, Lang::Glsl])
        .include(true)
        .generate()?;
    let mut subjects = Vec::new();
    for &form in forms.iter().filter(|f| f.supports(bands)) {
        let generated = match form {
            Irradiance::Plain => Some(&path),
            Irradiance::Prescaled => Some(&library),
            _ => None,
        };
        for &front in fronts {
            let shape = IrradianceShape {
                form: form.name(),
                form_name: form.description(),
                coefficients: bands.coefficients(),
                probe_vec4s: match form {
                    Irradiance::Prescaled => {
                        crate::ir::Ty::PackedRgb(bands.coefficients()).components() / 4
                    }
                    _ => bands.coefficients(),
                },
                workgroup_size: WORKGROUP_SIZE,
                prefix: DEFAULT_PREFIX,
                entry_point: IRRADIANCE_ENTRY_POINT,
            };
            let template = |e: askama::Error| Error::internal(format!("template: {e}"));
            let spirv = match front {
                Front::Naga => {
                    let include = match generated {
                        Some(g) => text_of(g.get(Lang::Wgsl).expect("generated"))?,
                        None => "",
                    };
                    let source = WgslIrradiance { include, shape }
                        .render()
                        .map_err(template)?;
                    let (parsed, info) = backends::parse(&source)?;
                    naga_spirv(&parsed, &info, &source, None)?
                }
                Front::Glslang => {
                    let name = format!("sh{bands}.glsl");
                    let (include, files) = match generated {
                        Some(g) => (
                            name.as_str(),
                            vec![(
                                name.as_str(),
                                text_of(g.get(Lang::Glsl).expect("generated"))?,
                            )],
                        ),
                        None => ("", Vec::new()),
                    };
                    let source = GlslIrradiance { include, shape }
                        .render()
                        .map_err(template)?;
                    glslang(&source, &files)?
                }
            };
            subjects.push(Subject {
                what: What::Irradiance { form },
                bands,
                front,
                spirv: Arc::new(spirv),
                entry_point: match front {
                    Front::Naga => IRRADIANCE_ENTRY_POINT.to_string(),
                    Front::Glslang => "main".to_string(),
                },
                ir_live: None,
            });
        }
    }
    Ok(subjects)
}

/// What both irradiance templates fill in.
#[derive(Clone, Copy)]
struct IrradianceShape {
    form: &'static str,
    form_name: &'static str,
    coefficients: usize,
    /// The probe's vec4s: one per coefficient, or the pre-scaled probe packed.
    probe_vec4s: usize,
    workgroup_size: u32,
    prefix: &'static str,
    entry_point: &'static str,
}

#[derive(Template)]
#[template(path = "isa_irradiance.wgsl")]
struct WgslIrradiance<'a> {
    include: &'a str,
    shape: IrradianceShape,
}

#[derive(Template)]
#[template(path = "isa_irradiance.comp")]
struct GlslIrradiance<'a> {
    include: &'a str,
    shape: IrradianceShape,
}
