//! The bench kernels: templates/bench.wgsl around the generated functions.

use askama::Template;

use crate::brackets;
use crate::emit;
use crate::exact::degree_order;
use crate::generate::{self, Request};
use crate::ir::{Module, OpCount};
use crate::methods::{self, Method, NORMAL_FRAME_ANGLES_WGSL};
use crate::passes;

use super::{BenchError, Diffuse, Series};

/// Prefix of the generated SH functions inside the bench shader.
const PREFIX: &str = "sh_";

/// What one kernel computes per hit pixel.
pub(super) enum Kernel {
    /// Ray cast and light loop only: the cost of everything but the SH work.
    Baseline,
    /// The stratified Monte Carlo reference.
    Reference,
    /// One series at a band count.
    Shading { series: Series, bands: u32 },
}

#[derive(Template)]
#[template(path = "bench.wgsl")]
struct BenchTemplate {
    functions: String,
    frame_angles: String,
    bands: u32,
    coefficients: usize,
    shading: Option<Glue>,
    reference: bool,
}

/// The method-dependent lines of `shade`, and the unrolled helper bodies.
struct Glue {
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
    pub(super) fn shader(&self) -> Result<Shader, BenchError> {
        let mut template = BenchTemplate {
            functions: String::new(),
            frame_angles: NORMAL_FRAME_ANGLES_WGSL.replace("{prefix}", "bench_"),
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
                    methods: vec![series.method],
                    include: true,
                    prefix: PREFIX.to_string(),
                    command_line: "shgen bench".to_string(),
                    ..Request::new(bands)
                };
                let module = generate::module(&request).map_err(|e| BenchError(e.0))?;
                let mut functions =
                    generate::wgsl(&request, &module).map_err(|e| BenchError(e.0))?;
                if series.diffuse == Diffuse::IrradianceMap {
                    functions += &three_band_eval()?;
                }
                ops = Some(OpCount::of_module(&module)[series.method.function_name()]);
                template.functions = functions;
                template.bands = bands;
                template.coefficients = (bands * bands) as usize;
                template.shading = Some(glue(series, bands));
            }
        }
        let wgsl = template
            .render()
            .map_err(|e| BenchError(format!("bench template: {e}")))?;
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
            format!("{PREFIX}mul_cos(l)"),
        ),
        Method::Eq11Rot => (
            "cap.direction".to_string(),
            in_normal_frame("reflected"),
            format!("{PREFIX}mul_cos_world(l, angles)"),
        ),
        world => (
            "cap.direction".to_string(),
            "reflected".to_string(),
            format!("{PREFIX}{}(l, n)", world.function_name()),
        ),
    };
    let frame_normal = if series.method == Method::Eq11 {
        "vec3<f32>(0.0, 0.0, 1.0)"
    } else {
        "n"
    };
    let (diffuse, irradiance_map) = match series.diffuse {
        Diffuse::FromProduct => (format!("{PREFIX}diffuse_from_product(t)"), None),
        Diffuse::IrradianceMap => (
            format!("irradiance_map(l, {frame_normal})"),
            Some(irradiance_terms()),
        ),
    };
    Glue {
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
fn three_band_eval() -> Result<String, BenchError> {
    let mut module = Module::default();
    module.add(methods::eval(3));
    let options = emit::Options {
        prefix: "irr3_".to_string(),
        import_path: None,
        include: true,
        header: Vec::new(),
    };
    emit::wgsl(
        &passes::optimize_module(&module, passes::Options::default()),
        &options,
    )
    .map_err(|e| BenchError(e.0))
}

/// A WGSL f32 literal.
fn float(value: f64) -> String {
    format!("{:?}f", value as f32)
}
