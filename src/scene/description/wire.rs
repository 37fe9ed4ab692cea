//! The scene file's wire form: what serde reads (`deny_unknown_fields`,
//! arrays of exactly N numbers, a cone's C read exactly), before validation.

use std::path::PathBuf;

use serde::Deserialize;

use crate::brackets::ZonalKernel;
use crate::emit::DEFAULT_PREFIX;
use crate::exact::Cut;

use super::scene::{DirectionalLight, Frame, Lambert, Visibility};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Description {
    pub(super) lights: LightsDescription,
    #[serde(default)]
    pub(super) light_frame: Frame,
    pub(super) visibility: Visibility,
    pub(super) brdf: BrdfDescription,
    #[serde(default)]
    pub(super) dynamic: DynamicDescription,
    pub(super) target: TargetDescription,
    pub(super) outputs: OutputsDescription,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightsDescription {
    #[serde(default)]
    pub(super) spherical: Vec<SphericalDescription>,
    #[serde(default)]
    pub(super) directional: Vec<DirectionalLight>,
    /// An environment map or probe file, relative to the scene file.
    pub(super) environment: Option<EnvironmentDescription>,
}

/// `"file"`, or `{ file = "…", rotation = { axis = […], degrees = … } }`.
#[derive(Deserialize)]
#[serde(
    untagged,
    expecting = "a file name, or { file = \"…\", rotation = { axis = [x, y, z], degrees = D } }"
)]
pub(super) enum EnvironmentDescription {
    File(PathBuf),
    Turned(TurnedEnvironment),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TurnedEnvironment {
    pub(super) file: PathBuf,
    pub(super) rotation: Option<RotationDescription>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RotationDescription {
    #[serde(deserialize_with = "numbers")]
    pub(super) axis: [f64; 3],
    pub(super) degrees: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SphericalDescription {
    #[serde(default, deserialize_with = "optional_numbers")]
    pub(super) position: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "optional_numbers")]
    pub(super) direction: Option<[f64; 3]>,
    pub(super) radius: f64,
    #[serde(deserialize_with = "numbers")]
    pub(super) radiance: [f64; 3],
}

/// C of a visibility cone, exact: a number by its shortest decimal, or a
/// string read as `cos-cap:C` is.
pub(super) fn cone_cos<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Cut, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged, expecting = "a number or a fraction such as \"1/2\"")]
    enum Written {
        Number(f64),
        Text(String),
    }
    let text = match Written::deserialize(deserializer)? {
        Written::Number(x) => format!("{x}"),
        Written::Text(text) => text,
    };
    let kernel =
        ZonalKernel::parse(&format!("cos-cap:{text}")).map_err(serde::de::Error::custom)?;
    match kernel {
        ZonalKernel::CosCap(cut) => Ok(cut),
        _ => unreachable!("a cos-cap spec reads as cos-cap"),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BrdfDescription {
    pub(super) lambert: Option<Lambert>,
    pub(super) phong: Option<PhongDescription>,
    pub(super) lobe: Option<LobeDescription>,
}

/// `[brdf.lobe]`: a fixed zonal specular lobe about r, as `emit --lobe`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LobeDescription {
    pub(super) zonal: String,
    #[serde(default = "white", deserialize_with = "numbers")]
    pub(super) specular: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PhongDescription {
    #[serde(deserialize_with = "numbers")]
    pub(super) exponent: [f64; 2],
    #[serde(default = "white", deserialize_with = "numbers")]
    pub(super) specular: [f64; 3],
}

/// An array of exactly N numbers: TOML's reader would drop the extra
/// elements of a longer one, JSON's refuses them; both refuse now.
pub(super) fn numbers<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<[f64; N], D::Error> {
    let values: Vec<f64> = Vec::deserialize(d)?;
    let count = values.len();
    values.try_into().map_err(|_| {
        serde::de::Error::invalid_length(count, &format!("an array of {N} numbers").as_str())
    })
}

/// [`numbers`] of an optional field.
pub(super) fn optional_numbers<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    numbers(d).map(Some)
}

fn white() -> [f64; 3] {
    [1.0; 3]
}

#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DynamicDescription {
    #[serde(default)]
    pub(super) light: bool,
    /// Defaults to `visibility = "dynamic"`; must agree with it when given.
    pub(super) visibility: Option<bool>,
    #[serde(default)]
    pub(super) normal_frame: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TargetDescription {
    pub(super) bands: Option<u32>,
    pub(super) max_rmse: Option<f64>,
    pub(super) max_bands: Option<u32>,
    pub(super) window: Option<WindowDescription>,
}

/// One window, or with `max_rmse` a list to try.
#[derive(Deserialize)]
#[serde(
    untagged,
    expecting = "a window such as \"hann\" or \"sinc4:9\", or a list of them"
)]
pub(super) enum WindowDescription {
    One(String),
    List(Vec<String>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OutputsDescription {
    pub(super) languages: Vec<String>,
    #[serde(default = "default_prefix")]
    pub(super) prefix: String,
    pub(super) import_path: Option<String>,
    #[serde(default)]
    pub(super) include: bool,
    pub(super) light_buffers: Option<LightBuffersDescription>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightBuffersDescription {
    pub(super) group: u32,
    pub(super) binding: u32,
}

fn default_prefix() -> String {
    DEFAULT_PREFIX.to_string()
}
