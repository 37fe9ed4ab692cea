//! A validated scene and its parts: the lights, visibility, BRDF, dynamics,
//! target and outputs that `decide` and `generate` take.

use std::path::PathBuf;

use serde::Deserialize;

use crate::backends::Lang;
use crate::brackets::{Window, ZonalKernel};
use crate::environment::{EnvironmentMap, Rotation};
use crate::exact::Cut;
use crate::methods::lights::LightBuffers;

use super::wire::{cone_cos, numbers};

/// An environment map that a scene's environment light was projected from.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMapLight {
    pub file: PathBuf,
    pub map: std::sync::Arc<EnvironmentMap>,
    /// The scene sees the map turned by it.
    pub rotation: Rotation,
}

/// A light at infinity from one direction (world or local, see [`Frame`]).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DirectionalLight {
    #[serde(deserialize_with = "numbers")]
    pub direction: [f64; 3],
    #[serde(deserialize_with = "numbers")]
    pub radiance: [f64; 3],
}

/// The frame the lights are given in.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// Object space; every shading point has its own normal.
    #[default]
    World,
    /// The normal frame (n = +z) of the shading points.
    Local,
}

/// How visibility enters the shading.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Visibility {
    None,
    /// Precomputed per vertex.
    Static,
    Dynamic,
    /// `{ cone_cos = C }`: light arrives from within the cone n·ω > C about
    /// each normal (cone ambient occlusion, a height field's horizon), with
    /// C rational in [0, 1), a number or a string such as "1/2".
    #[serde(rename = "cone_cos", deserialize_with = "cone_cos")]
    Cone(Cut),
}

impl Visibility {
    /// C of the cone, if visibility is one.
    pub fn cone(self) -> Option<Cut> {
        match self {
            Visibility::Cone(cut) => Some(cut),
            _ => None,
        }
    }
}

/// The diffuse lobe ρ_d/π.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Lambert {
    #[serde(deserialize_with = "numbers")]
    pub albedo: [f64; 3],
}

/// A sphere light seen from the shading points, which sit at the origin.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalLight {
    /// Unit direction to the centre.
    pub direction: [f64; 3],
    /// sin α of the cap's half-angle α.
    pub sin_half_angle: f64,
    pub radiance: [f64; 3],
}

/// The normalized Phong lobe (s+1)/(2π)·max(0, r·ω)^s with s over a range.
#[derive(Clone, Debug, PartialEq)]
pub struct Phong {
    pub exponent_min: f64,
    pub exponent_max: f64,
    pub specular: [f64; 3],
}

/// A fixed zonal specular lobe about the reflection vector (`[brdf.lobe]`):
/// `specular`·f(r·ω), f any zonal function `emit --lobe` takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Lobe {
    pub zonal: ZonalKernel,
    pub specular: [f64; 3],
}

/// What is dynamic at run time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dynamic {
    pub light: bool,
    pub visibility: bool,
    pub normal_frame: bool,
}

/// The accuracy the generated code must reach.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    Bands {
        bands: u32,
        window: Window,
    },
    /// The fewest bands up to `max_bands` at which one of `windows` (the
    /// first in their order) gives an expected RMSE of at most `max_rmse`.
    MaxRmse {
        max_rmse: f64,
        max_bands: u32,
        windows: Vec<Window>,
    },
}

/// What to write.
#[derive(Clone, Debug, PartialEq)]
pub struct Outputs {
    pub languages: Vec<Lang>,
    pub prefix: String,
    pub import_path: Option<String>,
    pub include: bool,
    /// Where the light list's storage buffers go, when the scene asks for
    /// them; past [`UNROLL_LIMIT`](crate::methods::lights::UNROLL_LIMIT) lights they go to [`LightBuffers::default`].
    pub light_buffers: Option<LightBuffers>,
}

/// A validated scene. Band limits, which depend on the chosen path, are
/// checked by `super::decide`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The file it came from, for messages.
    pub source: PathBuf,
    pub spherical: Vec<SphericalLight>,
    pub directional: Vec<DirectionalLight>,
    /// Environment SH coefficients [r, g, b] in ACN order (a square count):
    /// a probe file's, or a map's projected at [`MAX_BANDS`](crate::bands::MAX_BANDS).
    pub environment: Vec<[f64; 3]>,
    /// The map they were projected from, when there is one.
    pub environment_map: Option<EnvironmentMapLight>,
    pub light_frame: Frame,
    pub visibility: Visibility,
    pub lambert: Option<Lambert>,
    pub phong: Option<Phong>,
    /// In place of `phong`, a fixed zonal lobe.
    pub lobe: Option<Lobe>,
    pub dynamic: Dynamic,
    pub target: Target,
    pub outputs: Outputs,
}
