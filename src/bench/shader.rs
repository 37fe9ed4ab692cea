//! The bench kernels: templates/bench.wgsl (the ray cast, the light loop
//! and the reference) around the generated functions, which do every piece
//! of SH work. The glue here only names which functions a series calls.

use std::collections::HashMap;

use askama::Template;

use crate::bands::Bands;
use crate::brackets::{Window, ZonalKernel};
use crate::emit::DEFAULT_PREFIX as PREFIX;
use crate::error::{Error, Result};
use crate::exact::Cut;
use crate::generate::{ModuleOptions, Pipeline};
use crate::ir::{FunctionId, Module, Name, OpCount};
use crate::methods::lights::lights_module;
use crate::methods::paths::{Path, Shading, Terms};
use crate::methods::{
    self, Method, TripleProduct, cap_zh, normal_frame_angles, rotate_direction, rotate_zxzxz,
};

use super::scene::Scene;
use super::series::fitted_ggx;
use super::{Diffuse, Series};

/// Prefix of the 3-band irradiance path of the irradiance-map series.
const IRRADIANCE_PREFIX: &str = "irr3_";

/// What one kernel computes per hit pixel.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum Kernel {
    /// Ray cast and light loop only: the cost of everything but the SH work.
    Baseline,
    /// The stratified Monte Carlo reference.
    Reference,
    /// One series at a band count, its lights' and lobes' ZH under `window`.
    Shading {
        series: Series,
        bands: Bands,
        window: Window,
    },
}

#[derive(Template)]
#[template(path = "bench.wgsl")]
struct BenchTemplate {
    functions: String,
    shading: Option<Glue>,
    reference: bool,
}

/// The lines of `shade` that call the generated functions: once per pixel
/// (`setup`), once per light (`per_light`, with `cap` the light's cap) and
/// once for the environment, after the lights.
struct Glue {
    setup: Vec<String>,
    per_light: Vec<String>,
    environment: Vec<String>,
}

/// A kernel's WGSL (entry point `main`) and, for shading kernels, what its
/// generated functions cost.
pub(super) struct Shader {
    pub wgsl: String,
    pub ops: Option<Ops>,
}

/// Operations of a shading kernel's generated functions.
#[derive(Clone, Copy, Debug)]
pub(super) struct Ops {
    /// The series' product per light: the method's function, or `sphere_light`.
    pub product: OpCount,
    /// What runs once per pixel.
    pub setup: OpCount,
    /// What runs once per light.
    pub per_light: OpCount,
}

impl Kernel {
    /// The kernel's WGSL for `scene`: through its visibility cone, and
    /// shading its environment when it has one. `triple`, when given,
    /// replaces each band count's default triple product.
    pub(super) fn shader(&self, scene: &Scene, triple: Option<TripleProduct>) -> Result<Shader> {
        let cone = scene.cone;
        let mut template = BenchTemplate {
            functions: String::new(),
            shading: None,
            reference: false,
        };
        let mut ops = None;
        match *self {
            Kernel::Baseline => {}
            Kernel::Reference => template.reference = true,
            Kernel::Shading {
                series,
                bands,
                window,
            } => {
                let lobe = lobe(series, scene.ggx)?;
                let calls = Calls::of(series, bands, cone, scene.environment.is_some(), lobe)?;
                let mut counts = Vec::new();
                for (k, (prefix, module)) in calls.modules.iter().enumerate() {
                    // The series' module takes the triple product and the
                    // window; the irradiance map's has 3 bands and no ZH.
                    let options = ModuleOptions {
                        prefix: prefix.to_string(),
                        triple: triple.filter(|_| k == 0),
                        window: if k == 0 { window } else { Window::NONE },
                        ..ModuleOptions::new(bands)
                    };
                    let pipeline = Pipeline::of_module(module.clone(), &options);
                    template.functions += &pipeline.functions()?;
                    counts.push(OpCount::of_module(pipeline.optimised()));
                }
                ops = Some(calls.ops(&counts));
                template.shading = Some(calls.glue);
            }
        }
        let wgsl = template
            .render()
            .map_err(|e| Error::internal(format!("bench template: {e}")))?;
        Ok(Shader { wgsl, ops })
    }
}

/// The fixed specular lobe `series` shades a scene with: GGX of the
/// scene's α, or the fit of it; none for Phong, whose exponent is a parameter.
fn lobe(series: Series, ggx: Option<Cut>) -> Result<Option<ZonalKernel>> {
    match (series, ggx) {
        (Series::FittedGgx, Some(alpha)) => Ok(Some(fitted_ggx(alpha.to_f64()))),
        (Series::FittedGgx, None) => Err(Error::usage(format!(
            "{} fits a GGX lobe: it shades the ggx scenes only",
            series.name()
        ))),
        (Series::Lights, Some(_)) => Err(Error::usage(
            "the light list takes a Phong exponent: it does not shade the ggx scenes",
        )),
        (_, ggx) => Ok(ggx.map(ZonalKernel::Ggx)),
    }
}

/// The operations of eq5's product, `mul_cos_eq5`, at `bands` by `triple`,
/// as a shading kernel counts them.
pub(super) fn eq5_ops(bands: Bands, triple: TripleProduct) -> OpCount {
    let module = methods::library(bands.get(), &[Method::Eq5]);
    let options = ModuleOptions {
        triple: Some(triple),
        ..ModuleOptions::new(bands)
    };
    OpCount::of_module(Pipeline::of_module(module, &options).optimised())[&Name::MulCosEq5.into()]
}

/// The first `bands`² of the scalar SH `name` as an array.
fn first_bands(name: &str, bands: u32) -> String {
    let first: Vec<String> = (0..bands * bands).map(|i| format!("{name}[{i}]")).collect();
    format!("array<f32, {}>({})", bands * bands, first.join(", "))
}

/// The first `bands`² coefficients of the environment's SH, component
/// `swizzle` of each, comma-separated.
fn environment_sh(bands: Bands, swizzle: &str) -> String {
    let count = bands.get() * bands.get();
    let items: Vec<String> = (0..count)
        .map(|i| format!("environment_sh[{i}].{swizzle}"))
        .collect();
    items.join(", ")
}

/// The series' own module, the first.
fn module_of<'a>(modules: &'a mut [(&'static str, Module)]) -> &'a mut Module {
    &mut modules[0].1
}

/// A function's call under its prefix.
fn call(prefix: &str, name: Name, args: &str) -> String {
    format!("{prefix}{name}({args})")
}

/// What a series emits and calls.
struct Calls {
    /// Unoptimised modules with their prefixes.
    modules: Vec<(&'static str, Module)>,
    glue: Glue,
    /// The product's function, and the calls per pixel and per light, each
    /// with its prefix's module.
    product: (usize, Name),
    setup: Vec<(usize, Name)>,
    per_light: Vec<(usize, Name)>,
}

impl Calls {
    /// What `series` calls at `bands`, through `cone`, with an environment
    /// when `environment`.
    fn of(
        series: Series,
        bands: Bands,
        cone: Option<Cut>,
        environment: bool,
        lobe: Option<ZonalKernel>,
    ) -> Result<Calls> {
        match (series, cone) {
            (Series::Lights, None) => Ok(Calls::lights(bands, environment)),
            (Series::PerChannel { .. } | Series::FittedGgx, _) => Calls::per_channel(
                series.method().expect("a per-channel series has a method"),
                series.diffuse(),
                bands,
                cone,
                environment,
                lobe,
            ),
            (Series::Lights, Some(_)) => Err(Error::usage(
                "the light list has no visibility cone; the eq11 and eq11-rot series have",
            )),
        }
    }

    /// `shading_point` once, `sphere_light` per light, and
    /// `environment_light` once when `environment`.
    fn lights(bands: Bands, environment: bool) -> Calls {
        let mut roots = vec![Name::ShadingPoint.into(), Name::SphereLight.into()];
        let mut setup_calls = vec![(0, Name::ShadingPoint)];
        let mut environment_lines = Vec::new();
        if environment {
            roots.push(Name::EnvironmentLight.into());
            setup_calls.push((0, Name::EnvironmentLight));
            let probe = environment_sh(bands, "xyz");
            environment_lines.push(format!(
                "radiance += {};",
                call(
                    PREFIX,
                    Name::EnvironmentLight,
                    &format!("point, array<vec3<f32>, {}>({probe})", bands.get().pow(2))
                )
            ));
        }
        let module = lights_module(bands.get()).reachable_from(&roots);
        let setup = format!(
            "let point = {};",
            call(
                PREFIX,
                Name::ShadingPoint,
                "n, reflected, material.exponent, material.albedo, material.specular"
            )
        );
        let per_light = format!(
            "radiance += {};",
            call(
                PREFIX,
                Name::SphereLight,
                "point, cap.direction, cap.cos_half, lights[j].colour"
            )
        );
        Calls {
            modules: vec![(PREFIX, module)],
            glue: Glue {
                setup: vec![setup],
                per_light: vec![per_light],
                environment: environment_lines,
            },
            product: (0, Name::SphereLight),
            setup: setup_calls,
            per_light: vec![(0, Name::SphereLight)],
        }
    }

    /// The magenta path's `shade` of `method` per colour channel and light,
    /// on the light's SH from `cap_zh` and `zh_rotate`; with the irradiance
    /// map, its specular term only, and the 3-band irradiance path for D.
    fn per_channel(
        method: Method,
        diffuse: Diffuse,
        bands: Bands,
        cone: Option<Cut>,
        environment: bool,
        lobe: Option<ZonalKernel>,
    ) -> Result<Calls> {
        let local = method == Method::Eq11;
        let terms = match diffuse {
            Diffuse::FromProduct => Terms::BOTH,
            Diffuse::IrradianceMap => Terms::SPECULAR,
        };
        let mut shading =
            Shading::new(bands, Path::Magenta, Some(method), terms)?.with_cone(cone)?;
        if let Some(lobe) = lobe {
            shading = shading.with_lobe(lobe, Window::NONE)?;
        }
        // A fixed lobe takes no exponent.
        let exponent = match lobe {
            Some(_) => "",
            None => "material.exponent, ",
        };
        let mut module = shading.module();
        module.add(cap_zh(bands.get()));
        let mut setup_lines = Vec::new();
        let mut setup = Vec::new();
        let mut per_light = vec![(0, Name::CapZh), (0, Name::ZhRotate)];
        let (direction, reflected) = if local {
            module.add_native(normal_frame_angles());
            module.add(rotate_direction());
            let angles = call(PREFIX, Name::NormalFrameAngles, "n");
            setup_lines.push(format!("let angles = {angles};"));
            let r = call(PREFIX, Name::RotateDirection, "reflected, angles");
            setup_lines.push(format!("let r_local = {r};"));
            setup.extend([(0, Name::NormalFrameAngles), (0, Name::RotateDirection)]);
            per_light.push((0, Name::RotateDirection));
            (
                call(PREFIX, Name::RotateDirection, "cap.direction, angles"),
                "r_local",
            )
        } else {
            ("cap.direction".to_string(), "reflected")
        };
        let zonal = call(PREFIX, Name::CapZh, "cap.cos_half");
        let mut lines = vec![format!(
            "let l = {};",
            call(PREFIX, Name::ZhRotate, &format!("{zonal}, {direction}"))
        )];
        let normal = if local { "" } else { "n, " };
        let mut modules = vec![(PREFIX, module)];
        // Channel c's shading of the SH `l` (its first 3 bands `l3`).
        let channel = |c: &str, l: &str, l3: &str| {
            let specular = call(
                PREFIX,
                Name::Shade,
                &match diffuse {
                    Diffuse::FromProduct => format!(
                        "{l}, {normal}{reflected}, {exponent}material.albedo.{c}, material.specular"
                    ),
                    Diffuse::IrradianceMap => {
                        format!("{l}, {normal}{reflected}, {exponent}material.specular")
                    }
                },
            );
            match diffuse {
                Diffuse::FromProduct => specular,
                Diffuse::IrradianceMap => {
                    let irradiance = call(
                        IRRADIANCE_PREFIX,
                        Name::Shade,
                        &format!("{l3}, {normal}material.albedo.{c}"),
                    );
                    format!("{irradiance} + {specular}")
                }
            }
        };
        let channels: Vec<String> = ["x", "y", "z"]
            .into_iter()
            .map(|c| channel(c, "l", "l3"))
            .collect();
        per_light.extend([(0, Name::Shade); 3]);
        if diffuse == Diffuse::IrradianceMap {
            // Ramamoorthi and Hanrahan's map reads the 9 coefficients of 3 bands.
            let irradiance = Shading::new(
                Bands::of(3),
                Path::Irradiance,
                local.then_some(Method::Eq11),
                Terms::DIFFUSE,
            )?;
            modules.push((IRRADIANCE_PREFIX, irradiance.module()));
            lines.push(format!("let l3 = {};", first_bands("l", 3)));
            per_light.extend([(1, Name::Shade); 3]);
        }
        // The environment's SH per channel, in the frame `shade` takes it,
        // shaded once after the lights.
        let mut environment_lines = Vec::new();
        if environment {
            if local {
                module_of(&mut modules).add(rotate_zxzxz(bands.get()));
            }
            let mut shaded = Vec::new();
            for c in ["x", "y", "z"] {
                let world = format!(
                    "array<f32, {}>({})",
                    bands.get().pow(2),
                    environment_sh(bands, c)
                );
                let sh = match local {
                    true => call(PREFIX, Name::RotateZxzxz, &format!("{world}, angles")),
                    false => world,
                };
                environment_lines.push(format!("let environment_{c} = {sh};"));
                setup.extend(local.then_some((0, Name::RotateZxzxz)));
                setup.push((0, Name::Shade));
                if diffuse == Diffuse::IrradianceMap {
                    environment_lines.push(format!(
                        "let environment3_{c} = {};",
                        first_bands(&format!("environment_{c}"), 3)
                    ));
                    setup.push((1, Name::Shade));
                }
                shaded.push(channel(
                    c,
                    &format!("environment_{c}"),
                    &format!("environment3_{c}"),
                ));
            }
            environment_lines.push(format!("radiance += vec3<f32>({});", shaded.join(", ")));
        }
        lines.push(format!(
            "radiance += lights[j].colour * vec3<f32>({});",
            channels.join(", ")
        ));
        Ok(Calls {
            modules,
            glue: Glue {
                setup: setup_lines,
                per_light: lines,
                environment: environment_lines,
            },
            product: (0, shading.product().expect("a method forms T")),
            setup,
            per_light,
        })
    }

    /// The costs, from the op counts of each optimised module.
    fn ops(&self, counts: &[HashMap<FunctionId, OpCount>]) -> Ops {
        let sum = |calls: &[(usize, Name)]| {
            calls
                .iter()
                .map(|&(module, name)| counts[module][&FunctionId::from(name)])
                .fold(OpCount::default(), |a, b| a + b)
        };
        Ops {
            product: sum(&[self.product]),
            setup: sum(&self.setup),
            per_light: sum(&self.per_light),
        }
    }
}
