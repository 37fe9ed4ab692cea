//! The bench kernels: templates/bench.wgsl around the generated functions.

use askama::Template;

use crate::bands::Bands;
use crate::brackets;
use crate::emit::{self, DEFAULT_PREFIX as PREFIX};
use crate::error::{Error, Result};
use crate::exact::degree_order;
use crate::generate::{self, Contents, Request};
use crate::ir::{Module, Name, OpCount};
use crate::methods::{self, Method};
use crate::passes;

use super::{Diffuse, Series};

/// Prefix of the 3-band harmonics of the irradiance map.
const IRRADIANCE_PREFIX: &str = "irr3_";

/// What one kernel computes per hit pixel.
pub(super) enum Kernel {
    /// Ray cast and light loop only: the cost of everything but the SH work.
    Baseline,
    /// The stratified Monte Carlo reference.
    Reference,
    /// One series at a band count.
    Shading { series: Series, bands: Bands },
}

#[derive(Template)]
#[template(path = "bench.wgsl")]
struct BenchTemplate {
    functions: String,
    bands: u32,
    coefficients: usize,
    shading: Option<Glue>,
    reference: bool,
}

/// The method-dependent lines of `shade`, and the unrolled helper bodies.
struct Glue {
    eval: String,
    dot: String,
    frame_angles: String,
    irradiance_eval: String,
    legendre: Vec<String>,
    cap_terms: Vec<String>,
    rotated_terms: Vec<String>,
    phong_terms: Vec<String>,
    irradiance_map: Option<Vec<String>>,
    light_direction: String,
    lobe_direction: String,
    product: String,
    diffuse: String,
}

/// A kernel's WGSL (entry point `main`) and, for shading kernels, the
/// operation count of the method's function.
pub(super) struct Shader {
    pub wgsl: String,
    pub ops: Option<OpCount>,
}

impl Kernel {
    pub(super) fn shader(&self) -> Result<Shader> {
        let mut template = BenchTemplate {
            functions: String::new(),
            bands: 1,
            coefficients: 1,
            shading: None,
            reference: false,
        };
        let mut ops = None;
        match *self {
            Kernel::Baseline => {}
            Kernel::Reference => template.reference = true,
            Kernel::Shading { series, bands } => {
                let request = Request {
                    include: true,
                    command_line: "shgen bench".to_string(),
                    ..Request::new(Contents::library(bands, &[series.method])?)
                };
                let mut module = generate::module(&request);
                // The light loop takes the frame angles of every normal.
                module.add_native(methods::normal_frame_angles());
                let mut functions = generate::wgsl(&request, &module)?;
                if series.diffuse == Diffuse::IrradianceMap {
                    functions += &three_band_eval()?;
                }
                ops = Some(OpCount::of_module(&module)[&series.method.function().into()]);
                template.functions = functions;
                template.bands = bands.get();
                template.coefficients = bands.coefficients();
                template.shading = Some(glue(series, bands.get()));
            }
        }
        let wgsl = template
            .render()
            .map_err(|e| Error::internal(format!("bench template: {e}")))?;
        Ok(Shader { wgsl, ops })
    }
}

fn glue(series: Series, bands: u32) -> Glue {
    let coefficients = bands * bands;
    let in_normal_frame = |direction: &str| format!("to_normal_frame(angles, {direction})");
    // Eq. 11 takes L in the normal frame; its rotated variant rotates world L there.
    // F always lives in the frame of T.
    let (light_direction, lobe_direction, product) = match series.method {
        Method::Eq11 => (
            in_normal_frame("cap.direction"),
            in_normal_frame("reflected"),
            format!("{PREFIX}{}(l)", Name::MulCos),
        ),
        Method::Eq11Rot => (
            "cap.direction".to_string(),
            in_normal_frame("reflected"),
            format!("{PREFIX}{}(l, angles)", Name::MulCosWorld),
        ),
        world => (
            "cap.direction".to_string(),
            "reflected".to_string(),
            format!("{PREFIX}{}(l, n)", world.function()),
        ),
    };
    let frame_normal = if series.method == Method::Eq11 {
        "vec3<f32>(0.0, 0.0, 1.0)"
    } else {
        "n"
    };
    let (diffuse, irradiance_map) = match series.diffuse {
        Diffuse::FromProduct => (format!("{PREFIX}{}(t)", Name::DiffuseFromProduct), None),
        Diffuse::IrradianceMap => (
            format!("irradiance_map(l, {frame_normal})"),
            Some(irradiance_terms()),
        ),
    };
    Glue {
        eval: format!("{PREFIX}{}", Name::Eval),
        dot: format!("{PREFIX}{}", Name::Dot),
        frame_angles: format!("{PREFIX}{}", Name::NormalFrameAngles),
        irradiance_eval: format!("{IRRADIANCE_PREFIX}{}", Name::Eval),
        legendre: (1..bands)
            .map(|l| {
                // (l+1)·P_{l+1} = (2l+1)·t·P_l − l·P_{l−1}.
                let next = f64::from(l + 1);
                let a = f64::from(2 * l + 1) / next;
                let b = f64::from(l) / next;
                format!(
                    "let p{} = {} * t * p{l} - {} * p{};",
                    l + 1,
                    float(a),
                    float(b),
                    l - 1
                )
            })
            .collect(),
        cap_terms: (0..bands)
            .map(|l| {
                if l == 0 {
                    format!("{} * one_minus_t", float(2.0 * std::f64::consts::PI))
                } else {
                    let factor = 2.0 * std::f64::consts::PI / f64::from(2 * l + 1);
                    format!("{} * (p{} - p{})", float(factor), l - 1, l + 1)
                }
            })
            .collect(),
        rotated_terms: (0..coefficients as usize)
            .map(|i| format!("y[{i}] * k[{}]", degree_order(i).0))
            .collect(),
        phong_terms: (0..bands)
            .map(|l| format!("phong_zonal[base + {l}u]"))
            .collect(),
        irradiance_map,
        light_direction,
        lobe_direction,
        product,
        diffuse,
    }
}

/// Â_l·L_i·Y_i(n) for the 9 coefficients of 3 bands.
fn irradiance_terms() -> Vec<String> {
    (0..9)
        .map(|i| {
            let convolution = brackets::clamped_cosine_convolution(degree_order(i).0);
            format!("{} * l[{i}] * y[{i}]", float(convolution.to_f64()))
        })
        .collect()
}

/// `irr3_eval(d)`, the 3-band harmonics for the irradiance map, generated
/// like every other SH function.
fn three_band_eval() -> Result<String> {
    let mut module = Module::default();
    module.add(methods::eval(3));
    let options = emit::Options {
        prefix: IRRADIANCE_PREFIX.to_string(),
        import_path: None,
        include: true,
        header: Vec::new(),
    };
    emit::wgsl(
        &passes::optimize_module(&module, passes::Options::default()),
        &options,
    )
}

/// A WGSL f32 literal.
fn float(value: f64) -> String {
    format!("{:?}f", value as f32)
}
