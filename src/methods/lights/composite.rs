//! The `shade_*` composites (a shading point and one light together), the
//! light-list module, and the per-channel reference that validation holds
//! the composites to: the magenta path's `shade` with eq11-rot per channel.

use crate::bands::Bands;
use crate::exact::coefficient_count;
use crate::ir::{Function, FunctionBuilder, Module, Name, Operand, Role, Ty};

use super::super::Method;
use super::super::paths::{Path, Shading, Terms};
use super::super::registry::{self, Family};
use super::Light;

/// The parameters of one shading point, as `shading_point` takes them.
fn point_params(f: &mut FunctionBuilder) -> Vec<Vec<Operand>> {
    vec![
        f.param("n", Role::Direction),
        f.param("r", Role::Direction),
        f.param("s", Role::Exponent),
        f.param("albedo", Role::Albedo),
        f.param("specular", Role::Weight),
    ]
}

/// `shade_<light>(n, r, s, albedo, specular, light…) -> vec3`: one light at
/// one point, the point's setup and the light's function together.
fn composite(bands: u32, light: Light) -> Function {
    let count = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        light.composite(),
        format!(
            "L_o (RGB) of one light: {}({}(n, r, s, albedo, specular), …).",
            light.function(),
            Name::ShadingPoint
        ),
    );
    let point_args = point_params(&mut f);
    let light_args = light.params(&mut f, bands);
    let point = f.call(Name::ShadingPoint, point_args, Ty::Array(count + 7));
    let args = std::iter::once(point).chain(light_args).collect();
    let out = f.call(light.function(), args, Ty::Vec3);
    f.finish(Ty::Vec3, out)
}

/// The same composite computed the old way: today's magenta `shade`
/// (eq11-rot, world frame) once per colour channel, on the light's SH.
fn per_channel(bands: u32, light: Light) -> Function {
    let count = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        light.composite(),
        "The light shaded per channel by the magenta path with eq11-rot.",
    );
    let [n, r, s, albedo, specular]: [Vec<Operand>; 5] =
        point_params(&mut f).try_into().expect("five parameters");
    let light_args = light.params(&mut f, bands);
    // The light's SH in the world frame, per channel.
    let channels: Vec<Vec<Operand>> = match light {
        Light::Environment => (0..3)
            .map(|c| {
                (0..count)
                    .map(|i| light_args[0][3 * i + c].clone())
                    .collect()
            })
            .collect(),
        Light::Sphere | Light::Directional => {
            let shape = match light {
                Light::Sphere => {
                    let z = f.call(
                        Name::CapZh,
                        vec![light_args[1].clone()],
                        Ty::Array(bands as usize),
                    );
                    f.call(
                        Name::ZhRotate,
                        vec![z, light_args[0].clone()],
                        Ty::Array(count),
                    )
                }
                _ => f.call(Name::Eval, vec![light_args[0].clone()], Ty::Array(count)),
            };
            let radiance = light_args.last().expect("a radiance");
            (0..3)
                .map(|c| {
                    shape
                        .iter()
                        .map(|x| f.mul(radiance[c].clone(), x.clone()))
                        .collect()
                })
                .collect()
        }
    };
    let out = channels
        .into_iter()
        .enumerate()
        .map(|(c, l)| {
            let args = vec![
                l,
                n.clone(),
                r.clone(),
                s.clone(),
                vec![albedo[c].clone()],
                specular.clone(),
            ];
            f.call(Name::Shade, args, Ty::Scalar).remove(0)
        })
        .collect();
    f.finish(Ty::Vec3, out)
}

pub(in crate::methods) fn shade_sphere_light(bands: u32) -> Function {
    composite(bands, Light::Sphere)
}

pub(in crate::methods) fn shade_directional_light(bands: u32) -> Function {
    composite(bands, Light::Directional)
}

pub(in crate::methods) fn shade_environment(bands: u32) -> Function {
    composite(bands, Light::Environment)
}

/// The light-list functions at `bands` (the registry's [`Family::Lights`]),
/// unoptimised, after eval and mul_cos, with what they call.
pub fn lights_module(bands: u32) -> Module {
    let lights = registry::REGISTRY
        .iter()
        .filter(|entry| entry.family == Family::Lights)
        .map(|entry| entry.name);
    let roots: Vec<Name> = [Name::Eval, Name::MulCos]
        .into_iter()
        .chain(lights)
        .collect();
    registry::module_of(&roots, bands)
}

/// [`lights_module`] with each composite computed the old way, per channel
/// by the magenta path with eq11-rot: the reference that validation holds
/// the new functions to. The magenta path's functions come along.
pub fn per_channel_module(bands: u32) -> Module {
    per_channel_reference(&lights_module(bands), bands)
}

/// `module` (holding the light-list functions at `bands`) with each
/// composite replaced by its per-channel computation, and the magenta
/// path's functions that those call.
pub fn per_channel_reference(module: &Module, bands: u32) -> Module {
    let mut module = module.clone();
    module
        .functions
        .retain(|f| Light::ALL.iter().all(|light| f.id != light.composite()));
    let magenta = Shading::new(
        Bands::of(bands),
        Path::Magenta,
        Some(Method::Eq11Rot),
        Terms::BOTH,
    )
    .expect("magenta with eq11-rot runs at every band count")
    .module();
    for native in magenta.natives {
        module.add_native(native);
    }
    for function in magenta.functions {
        module.add(function);
    }
    for light in Light::ALL {
        module.add(per_channel(bands, light));
    }
    module
}
