//! `LightSet`: a fixed set of lights with one RGB `shade`, what `shgen
//! scene` emits, unrolled or looping over storage buffers.

use crate::bands::Bands;
use crate::error::{Error, Result};
use crate::exact::{Radical, coefficient_count};
use crate::ir::{
    DEFAULT_LIGHT_BINDING, Function, FunctionBuilder, FunctionId, LightLoop, Module, Name, Operand,
    Role, Ty,
};

use super::{Light, lights_module};
use crate::methods::paths::Terms;

/// A fixed set of lights at a shading point: what `shgen scene` emits for
/// a scene's lights. Up to [`UNROLL_LIMIT`] sphere and directional lights,
/// one `shade(n, r, s[, albedo], specular, lights…) -> vec3` that takes each
/// light as parameters; past it, or with buffers asked for, a `shade` that
/// loops over them in storage buffers ([`LightLoop`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LightSet {
    bands: Bands,
    lights: Vec<Light>,
    diffuse: bool,
    light_loop: Option<LightLoop>,
}

/// The most sphere and directional lights a light set takes as parameters
/// of an unrolled `shade`. Past it the loop holds fewer registers: the
/// scene's batch kernel at 9 bands on ACO (navi21) needs 112, 128, 136 and
/// 168 VGPRs unrolled for 1, 2, 3 and 8 sphere lights (8, 8, 6 and 6
/// waves), the loop 120 (8 waves) for any count (docs/isa.md).
pub const UNROLL_LIMIT: usize = 2;

/// The last bind group and binding a light buffer may take: WebGPU's
/// default `maxBindGroups` (4) and `maxBindingsPerBindGroup` (1,000).
pub const MAX_GROUP: u32 = 3;
pub const MAX_BINDING: u32 = 999;

/// Where a light set's buffers are bound: group, and the binding of the
/// first buffer (sphere lights, then directional lights).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LightBuffers {
    pub group: u32,
    pub binding: u32,
}

impl Default for LightBuffers {
    fn default() -> Self {
        LightBuffers {
            group: 0,
            binding: DEFAULT_LIGHT_BINDING,
        }
    }
}

impl LightSet {
    /// `lights` at `bands`, with the diffuse term or not (the specular lobe
    /// is what `shading_point` is built on), or why not.
    pub fn new(bands: Bands, lights: Vec<Light>, terms: Terms) -> Result<LightSet> {
        if lights.is_empty() {
            return Err(Error::usage("a light set needs at least one light"));
        }
        if !terms.specular {
            return Err(Error::usage(
                "a light set needs the specular term; the irradiance path serves diffuse-only BRDFs",
            ));
        }
        let mut set = LightSet {
            bands,
            lights,
            diffuse: terms.diffuse,
            light_loop: None,
        };
        let buffered = set
            .lights
            .iter()
            .filter(|&&l| l != Light::Environment)
            .count();
        if buffered > UNROLL_LIMIT {
            set = set.in_buffers(LightBuffers::default())?;
        }
        Ok(set)
    }

    /// The same lights read from storage buffers bound at `buffers`, by a
    /// `shade` that loops over them.
    /// `buffers` must fit WebGPU's default limits (groups 0 to 3, bindings
    /// 0 to 999) and leave group 0's bindings 0 to 2 to the batch kernels.
    pub fn in_buffers(mut self, buffers: LightBuffers) -> Result<LightSet> {
        let has = |kind: Light| self.lights.contains(&kind);
        let count = [Light::Sphere, Light::Directional]
            .into_iter()
            .filter(|&kind| has(kind))
            .count() as u32;
        let last = u64::from(buffers.binding) + u64::from(count.max(1)) - 1;
        let batch_kernels = buffers.group == 0 && buffers.binding < DEFAULT_LIGHT_BINDING;
        if buffers.group > MAX_GROUP || last > u64::from(MAX_BINDING) || batch_kernels {
            return Err(Error::usage(format!(
                "light buffers at group {}, binding {}: the group must be 0 to {MAX_GROUP} and the bindings 0 to {MAX_BINDING} (WebGPU's default limits), and group 0's bindings 0 to {} are the batch kernels'",
                buffers.group,
                buffers.binding,
                DEFAULT_LIGHT_BINDING - 1
            )));
        }
        let mut next = buffers.binding;
        let mut binding = |present: bool| {
            present.then(|| {
                next += 1;
                next - 1
            })
        };
        self.light_loop = Some(LightLoop {
            bands: self.bands.get(),
            diffuse: self.diffuse,
            sphere_binding: binding(has(Light::Sphere)),
            directional_binding: binding(has(Light::Directional)),
            environment: has(Light::Environment),
            group: buffers.group,
        });
        Ok(self)
    }

    pub fn bands(&self) -> Bands {
        self.bands
    }

    /// Its lights, in the order `shade` takes them.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The loop over light buffers, when the lights are read from them.
    pub fn light_loop(&self) -> Option<&LightLoop> {
        self.light_loop.as_ref()
    }

    /// The functions `shade` calls, as roots of the module.
    pub fn roots(&self) -> Vec<FunctionId> {
        match &self.light_loop {
            Some(l) => l.callees().into_iter().map(FunctionId::from).collect(),
            None => vec![Name::Shade.into()],
        }
    }

    /// `shade` and exactly the functions it reaches, unoptimised; with a
    /// light loop, what the loop calls (the loop is emitted from a template).
    pub fn module(&self) -> Module {
        let mut module = lights_module(self.bands.get());
        if self.light_loop.is_none() {
            module.add(self.shade());
        }
        module.reachable_from(&self.roots())
    }

    fn shade(&self) -> Function {
        let bands = self.bands.get();
        let count = coefficient_count(bands);
        let kinds: Vec<&str> = self.lights.iter().map(|l| l.name()).collect();
        let mut f = FunctionBuilder::new(
            Name::Shade,
            format!(
                "L_o (RGB) at a shading point lit by {}: {} once, then each light.",
                kinds.join(", "),
                Name::ShadingPoint
            ),
        );
        let n = f.param("n", Role::Direction);
        let r = f.param("r", Role::Direction);
        let s = f.param("s", Role::Exponent);
        let albedo = if self.diffuse {
            f.param("albedo", Role::Albedo)
        } else {
            vec![Operand::Const(Radical::zero()); 3]
        };
        let specular = f.param("specular", Role::Weight);
        let mut seen = Vec::new();
        let light_args: Vec<(Light, Vec<Vec<Operand>>)> = self
            .lights
            .iter()
            .map(|&light| {
                let k = seen.iter().filter(|&&l| l == light).count();
                seen.push(light);
                let prefix = format!("{}{k}_", light.name());
                (light, light.params_named(&mut f, bands, &prefix))
            })
            .collect();
        let point = f.call(
            Name::ShadingPoint,
            vec![n, r, s, albedo, specular],
            Ty::Array(count + 7),
        );
        let mut total: Option<Vec<Operand>> = None;
        for (light, args) in light_args {
            let args = std::iter::once(point.clone()).chain(args).collect();
            let rgb = f.call(light.function(), args, Ty::Vec3);
            total = Some(match total {
                None => rgb,
                Some(sum) => sum.into_iter().zip(rgb).map(|(a, b)| f.add(a, b)).collect(),
            });
        }
        f.finish(Ty::Vec3, total.expect("at least one light"))
    }
}
