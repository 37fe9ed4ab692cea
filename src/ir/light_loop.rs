//! A `shade` that loops over lights held in storage buffers, for light
//! counts past unrolling. The IR is straight-line, so the loop itself is a
//! template of `emit`; what it calls are IR functions of the module.

use serde::Serialize;

use super::{Name, Param, Role, Ty};

/// Which buffers a [`LightLoop`] reads, where they are bound, and what
/// its `shade` takes besides them.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct LightLoop {
    pub bands: u32,
    /// `shade` takes an albedo (else the diffuse term is zero).
    pub diffuse: bool,
    /// A buffer of sphere lights, at this binding.
    pub sphere_binding: Option<u32>,
    /// A buffer of directional lights, at this binding.
    pub directional_binding: Option<u32>,
    /// `shade` takes one RGB SH environment.
    pub environment: bool,
    /// The bind group of the light buffers.
    pub group: u32,
}

/// Where the light buffers go unless a scene says otherwise: after the
/// batch kernels' three bindings of group 0.
pub const DEFAULT_LIGHT_BINDING: u32 = 3;

/// The size in bytes of one sphere or directional light in its buffer
/// (std430 and WGSL's storage layout): two vec3 at offsets 0 and 16.
pub const LIGHT_STRIDE: usize = 32;

/// The names, after the prefix, of the sphere and directional lights'
/// buffers and record structs.
pub const SPHERE_LIGHTS: &str = "sphere_lights";
pub const DIRECTIONAL_LIGHTS: &str = "directional_lights";
pub const SPHERE_LIGHT: &str = "SphereLight";
pub const DIRECTIONAL_LIGHT: &str = "DirectionalLight";

impl LightLoop {
    /// The names of its buffers under `prefix`.
    pub fn buffer_names(&self, prefix: &str) -> Vec<String> {
        let sphere = self.sphere_binding.map(|_| SPHERE_LIGHTS);
        let directional = self.directional_binding.map(|_| DIRECTIONAL_LIGHTS);
        sphere
            .into_iter()
            .chain(directional)
            .map(|name| format!("{prefix}{name}"))
            .collect()
    }

    /// The parameters of its `shade`: the world position first, then
    /// those of `shading_point`, then the environment.
    pub fn params(&self) -> Vec<Param> {
        let param = |name: &str, role| Param {
            name: name.to_string(),
            role,
        };
        let mut params = vec![
            param("p", Role::Position),
            param("n", Role::Direction),
            param("r", Role::Direction),
            param("s", Role::Exponent),
        ];
        if self.diffuse {
            params.push(param("albedo", Role::Albedo));
        }
        params.push(param("specular", Role::Weight));
        if self.environment {
            params.push(param("environment_l", Role::ShRgb { bands: self.bands }));
        }
        params
    }

    pub fn result(&self) -> Ty {
        Ty::Vec3
    }

    /// The IR functions its `shade` calls, in call order.
    pub fn callees(&self) -> Vec<Name> {
        let mut names = vec![Name::ShadingPoint];
        if self.sphere_binding.is_some() {
            names.push(Name::SphereLight);
        }
        if self.directional_binding.is_some() {
            names.push(Name::DirectionalLight);
        }
        if self.environment {
            names.push(Name::EnvironmentLight);
        }
        names
    }
}
