//! Which function a [`Function`](super::Function), a [`Native`](super::Native)
//! or a call means: an identity, not a string. Each function's text name is
//! written here once; the emitter puts the prefix before it.

use std::fmt;

use crate::brackets::ZonalKernel;

/// Every function shgen generates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Name {
    /// Y_i(d).
    Eval,
    /// Σ a_i b_i (Eq. 4).
    Dot,
    /// √(4π)·t_0 (Eq. 9).
    DiffuseFromProduct,
    /// The truncated triple product (Eq. 5).
    Triple,
    /// Eq. 11: K·L in the normal frame.
    MulCos,
    /// The cosine projected around n, then the triple product.
    MulCosEq5,
    /// Eq. 10.
    MulCosEq10,
    /// Eq. 10 with l_j < 3.
    MulCosEq10L3,
    /// zxzxz rotation of a world-frame SH vector into the normal frame.
    RotateZxzxz,
    /// Eq. 11 for a world-frame L.
    MulCosWorld,
    /// The angles of the rotation that takes n to +z (a native).
    NormalFrameAngles,
    /// A direction rotated into the normal frame.
    RotateDirection,
    /// The ZH of a spherical cap.
    CapZh,
    /// The ZH of a normalised Phong lobe.
    PhongZh,
    /// A zonal vector rotated to a direction.
    ZhRotate,
    /// E(n) from world-frame L.
    Irradiance,
    /// Row 0 of K: the diffuse term in the normal frame.
    DiffuseLocal,
    /// A probe's pre-scaled irradiance coefficients, once per probe.
    PrescaleIrradiance,
    /// E(n)/π from pre-scaled coefficients: raw polynomials in n.
    IrradiancePrescaled,
    /// The one top-level function of a path's module.
    Shade,
    /// SH coefficients rotated from the normal frame back to the world frame.
    RotateToWorld,
    /// What a shading point holds for every light: G = K·F_N, albedo/π, angles.
    ShadingPoint,
    /// RGB radiance from a spherical light at a shading point.
    SphereLight,
    /// RGB radiance from a directional light at a shading point.
    DirectionalLight,
    /// RGB radiance from an RGB SH environment in the world frame.
    EnvironmentLight,
    /// One spherical light from (n, r, s, albedo, specular): point and light.
    ShadeSphereLight,
    /// One directional light from (n, r, s, albedo, specular).
    ShadeDirectionalLight,
    /// An RGB SH environment from (n, r, s, albedo, specular).
    ShadeEnvironment,
    /// Eq. 11 for a zonal function f: K^f·L in the normal frame.
    MulZonal(ZonalKernel),
    /// K^f·L for a world-frame L.
    MulZonalWorld(ZonalKernel),
}

impl fmt::Display for Name {
    /// The name in shader code, before the prefix.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            Name::Eval => "eval",
            Name::Dot => "dot",
            Name::DiffuseFromProduct => "diffuse_from_product",
            Name::Triple => "triple",
            Name::MulCos => "mul_cos",
            Name::MulCosEq5 => "mul_cos_eq5",
            Name::MulCosEq10 => "mul_cos_eq10",
            Name::MulCosEq10L3 => "mul_cos_eq10_l3",
            Name::RotateZxzxz => "rotate_zxzxz",
            Name::MulCosWorld => "mul_cos_world",
            Name::NormalFrameAngles => "normal_frame_angles",
            Name::RotateDirection => "rotate_direction",
            Name::CapZh => "cap_zh",
            Name::PhongZh => "phong_zh",
            Name::ZhRotate => "zh_rotate",
            Name::Irradiance => "irradiance",
            Name::DiffuseLocal => "diffuse_local",
            Name::PrescaleIrradiance => "prescale_irradiance",
            Name::IrradiancePrescaled => "irradiance_prescaled",
            Name::Shade => "shade",
            Name::RotateToWorld => "rotate_to_world",
            Name::ShadingPoint => "shading_point",
            Name::SphereLight => "sphere_light",
            Name::DirectionalLight => "directional_light",
            Name::EnvironmentLight => "environment_light",
            Name::ShadeSphereLight => "shade_sphere_light",
            Name::ShadeDirectionalLight => "shade_directional_light",
            Name::ShadeEnvironment => "shade_environment",
            Name::MulZonal(kernel) => return write!(f, "mul_{}", kernel.function_suffix()),
            Name::MulZonalWorld(kernel) => {
                return write!(f, "mul_{}_world", kernel.function_suffix());
            }
        };
        f.write_str(text)
    }
}

/// A function of a module: a generated function whole, its RGB form, or
/// one part of either cut by `passes::split`. Parts get no batch kernel of
/// their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FunctionId {
    pub name: Name,
    /// The RGB form: the function on one vec3 per SH coefficient.
    pub rgb: bool,
    /// Which part, for the pieces of a split function.
    pub part: Option<u32>,
}

impl FunctionId {
    /// The RGB form of `self`.
    pub fn rgb(self) -> FunctionId {
        debug_assert!(
            !self.rgb && self.part.is_none(),
            "an RGB form of a whole function"
        );
        FunctionId { rgb: true, ..self }
    }

    /// Part `index` of `self`.
    pub fn part(self, index: u32) -> FunctionId {
        debug_assert!(self.part.is_none(), "parts are not split again");
        FunctionId {
            part: Some(index),
            ..self
        }
    }

    pub fn is_part(self) -> bool {
        self.part.is_some()
    }
}

impl From<Name> for FunctionId {
    fn from(name: Name) -> FunctionId {
        FunctionId {
            name,
            rgb: false,
            part: None,
        }
    }
}

impl PartialEq<Name> for FunctionId {
    fn eq(&self, name: &Name) -> bool {
        !self.rgb && self.part.is_none() && self.name == *name
    }
}

impl fmt::Display for FunctionId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        if self.rgb {
            f.write_str("_rgb")?;
        }
        match self.part {
            None => Ok(()),
            Some(index) => write!(f, "_part{index}"),
        }
    }
}
