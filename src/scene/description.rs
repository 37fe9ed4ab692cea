//! The scene file (TOML, or JSON by extension) and its validation into a [`Scene`].

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::backends::Lang;
use crate::bands::{Bands, MAX_BANDS};
use crate::brackets::{Window, ZonalKernel};
use crate::emit::DEFAULT_PREFIX;
use crate::environment::{EnvironmentMap, Projection, Rotation};
use crate::error::{Error, Result};
use crate::exact::Cut;
use crate::methods::lights::LightBuffers;

/// The syntax of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Toml,
    Json,
}

impl Format {
    /// JSON for a `.json` file, TOML otherwise.
    pub fn of_path(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Format::Json,
            _ => Format::Toml,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Description {
    lights: LightsDescription,
    #[serde(default)]
    light_frame: Frame,
    visibility: Visibility,
    brdf: BrdfDescription,
    #[serde(default)]
    dynamic: DynamicDescription,
    target: TargetDescription,
    outputs: OutputsDescription,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightsDescription {
    #[serde(default)]
    spherical: Vec<SphericalDescription>,
    #[serde(default)]
    directional: Vec<DirectionalLight>,
    /// An environment map or probe file, relative to the scene file.
    environment: Option<EnvironmentDescription>,
}

/// `"file"`, or `{ file = "…", rotation = { axis = […], degrees = … } }`.
#[derive(Deserialize)]
#[serde(
    untagged,
    expecting = "a file name, or { file = \"…\", rotation = { axis = [x, y, z], degrees = D } }"
)]
enum EnvironmentDescription {
    File(PathBuf),
    Turned(TurnedEnvironment),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TurnedEnvironment {
    file: PathBuf,
    rotation: Option<RotationDescription>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RotationDescription {
    #[serde(deserialize_with = "numbers")]
    axis: [f64; 3],
    degrees: f64,
}

/// An environment map that a scene's environment light was projected from.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMapLight {
    pub file: PathBuf,
    pub map: std::sync::Arc<EnvironmentMap>,
    /// The scene sees the map turned by it.
    pub rotation: Rotation,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphericalDescription {
    #[serde(default, deserialize_with = "optional_numbers")]
    position: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "optional_numbers")]
    direction: Option<[f64; 3]>,
    radius: f64,
    #[serde(deserialize_with = "numbers")]
    radiance: [f64; 3],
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

/// C of a visibility cone, exact: a number by its shortest decimal, or a
/// string read as `cos-cap:C` is.
fn cone_cos<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Cut, D::Error> {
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
struct BrdfDescription {
    lambert: Option<Lambert>,
    phong: Option<PhongDescription>,
}

/// The diffuse lobe ρ_d/π.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Lambert {
    #[serde(deserialize_with = "numbers")]
    pub albedo: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PhongDescription {
    #[serde(deserialize_with = "numbers")]
    exponent: [f64; 2],
    #[serde(default = "white", deserialize_with = "numbers")]
    specular: [f64; 3],
}

/// An array of exactly N numbers: TOML's reader would drop the extra
/// elements of a longer one, JSON's refuses them; both refuse now.
fn numbers<'de, D: serde::Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let values: Vec<f64> = Vec::deserialize(d)?;
    let count = values.len();
    values.try_into().map_err(|_| {
        serde::de::Error::invalid_length(count, &format!("an array of {N} numbers").as_str())
    })
}

/// [`numbers`] of an optional field.
fn optional_numbers<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    numbers(d).map(Some)
}

fn white() -> [f64; 3] {
    [1.0; 3]
}

#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DynamicDescription {
    #[serde(default)]
    light: bool,
    /// Defaults to `visibility = "dynamic"`; must agree with it when given.
    visibility: Option<bool>,
    #[serde(default)]
    normal_frame: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetDescription {
    bands: Option<u32>,
    max_rmse: Option<f64>,
    max_bands: Option<u32>,
    window: Option<WindowDescription>,
}

/// One window, or with `max_rmse` a list to try.
#[derive(Deserialize)]
#[serde(
    untagged,
    expecting = "a window such as \"hann\" or \"sinc4:9\", or a list of them"
)]
enum WindowDescription {
    One(String),
    List(Vec<String>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputsDescription {
    languages: Vec<String>,
    #[serde(default = "default_prefix")]
    prefix: String,
    import_path: Option<String>,
    #[serde(default)]
    include: bool,
    light_buffers: Option<LightBuffersDescription>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightBuffersDescription {
    group: u32,
    binding: u32,
}

fn default_prefix() -> String {
    DEFAULT_PREFIX.to_string()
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
    /// a probe file's, or a map's projected at [`MAX_BANDS`].
    pub environment: Vec<[f64; 3]>,
    /// The map they were projected from, when there is one.
    pub environment_map: Option<EnvironmentMapLight>,
    pub light_frame: Frame,
    pub visibility: Visibility,
    pub lambert: Option<Lambert>,
    pub phong: Option<Phong>,
    pub dynamic: Dynamic,
    pub target: Target,
    pub outputs: Outputs,
}

/// Reads and validates the scene file at `path`.
pub fn load(path: &Path) -> Result<Scene> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::usage(format!("cannot read {}: {e}", path.display())))?;
    parse(&text, Format::of_path(path), path)
}

/// Parses and validates scene `text` that came from `source` (which locates
/// the environment file and names the scene in messages).
pub fn parse(text: &str, format: Format, source: &Path) -> Result<Scene> {
    let name = source.display();
    let description: Description = match format {
        Format::Toml => toml::from_str(text).map_err(|e| {
            let (line, column) = e
                .span()
                .map_or((1, 1), |span| line_column(text, span.start));
            Error::usage(format!("{name}:{line}:{column}: {}", one_line(e.message())))
        })?,
        Format::Json => serde_json::from_str(text).map_err(|e| {
            let message = e.to_string();
            let message = message
                .rsplit_once(" at line ")
                .map_or(message.as_str(), |(m, _)| m);
            Error::usage(format!(
                "{name}:{}:{}: {}",
                e.line(),
                e.column(),
                one_line(message)
            ))
        })?,
    };
    validate(description, source).map_err(|e| Error::usage(format!("{name}: {e}")))
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..text.floor_char_boundary(offset.min(text.len()))];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn validate(d: Description, source: &Path) -> Result<Scene, String> {
    let spherical = d
        .lights
        .spherical
        .iter()
        .enumerate()
        .map(|(i, light)| spherical_light(light, &format!("lights.spherical[{i}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let directional = d
        .lights
        .directional
        .iter()
        .enumerate()
        .map(|(i, light)| {
            let key = format!("lights.directional[{i}]");
            non_negative(&light.radiance, &format!("{key}.radiance"))?;
            Ok(DirectionalLight {
                direction: unit(light.direction, &format!("{key}.direction"))?,
                radiance: light.radiance,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let directory = source.parent().unwrap_or(Path::new(""));
    let (environment, environment_map) = match &d.lights.environment {
        Some(described) => environment_light(described, directory)?,
        None => (Vec::new(), None),
    };
    if spherical.is_empty() && directional.is_empty() && environment.is_empty() {
        return Err("lights: the scene has no light".to_string());
    }
    let lambert = d.brdf.lambert;
    if let Some(l) = &lambert {
        non_negative(&l.albedo, "brdf.lambert.albedo")?;
    }
    let phong = d.brdf.phong.map(phong).transpose()?;
    if lambert.is_none() && phong.is_none() {
        return Err("brdf: expected lambert, phong or both".to_string());
    }
    let is_dynamic = d.visibility == Visibility::Dynamic;
    if let Some(v) = d.dynamic.visibility
        && v != is_dynamic
    {
        return Err(format!(
            "dynamic.visibility = {v} contradicts visibility = \"{}\"",
            if is_dynamic {
                "dynamic"
            } else {
                "none or static"
            }
        ));
    }
    Ok(Scene {
        source: source.to_path_buf(),
        spherical,
        directional,
        environment,
        environment_map,
        light_frame: d.light_frame,
        visibility: d.visibility,
        lambert,
        phong,
        dynamic: Dynamic {
            light: d.dynamic.light,
            visibility: is_dynamic,
            normal_frame: d.dynamic.normal_frame,
        },
        target: target(&d.target)?,
        outputs: outputs(d.outputs)?,
    })
}

fn spherical_light(light: &SphericalDescription, key: &str) -> Result<SphericalLight, String> {
    within_f32(&[light.radius], &format!("{key}.radius"))?;
    if light.radius <= 0.0 {
        return Err(format!(
            "{key}.radius must be positive, got {}",
            light.radius
        ));
    }
    non_negative(&light.radiance, &format!("{key}.radiance"))?;
    let (direction, sin_half_angle) = match (light.position, light.direction) {
        (Some(position), None) => {
            within_f32(&position, &format!("{key}.position"))?;
            let distance = length(position);
            if distance.partial_cmp(&light.radius) != Some(std::cmp::Ordering::Greater) {
                return Err(format!(
                    "{key}: the light must not contain the shading point at the origin (radius {} ≥ distance {distance})",
                    light.radius
                ));
            }
            (
                unit(position, &format!("{key}.position"))?,
                light.radius / distance,
            )
        }
        (None, Some(direction)) => {
            if light.radius >= 1.0 {
                return Err(format!(
                    "{key}.radius is the sine of the half-angle with a direction and must be below 1, got {}",
                    light.radius
                ));
            }
            (unit(direction, &format!("{key}.direction"))?, light.radius)
        }
        _ => {
            return Err(format!(
                "{key}: expected exactly one of position and direction"
            ));
        }
    };
    Ok(SphericalLight {
        direction,
        sin_half_angle,
        radiance: light.radiance,
    })
}

fn phong(p: PhongDescription) -> Result<Phong, String> {
    let [min, max] = p.exponent;
    within_f32(&p.exponent, "brdf.phong.exponent")?;
    if min < 1.0 {
        return Err(format!("brdf.phong.exponent must be at least 1, got {min}"));
    }
    if max < min {
        return Err(format!(
            "brdf.phong.exponent must be [min, max] with max ≥ min, got [{min}, {max}]"
        ));
    }
    non_negative(&p.specular, "brdf.phong.specular")?;
    Ok(Phong {
        exponent_min: min,
        exponent_max: max,
        specular: p.specular,
    })
}

fn target(t: &TargetDescription) -> Result<Target, String> {
    let positive_bands = |n: u32, key: &str| {
        if n == 0 {
            Err(format!("target.{key} must be at least 1, got 0"))
        } else {
            Ok(n)
        }
    };
    let windows = match &t.window {
        None => vec![Window::NONE],
        Some(WindowDescription::One(spec)) => vec![window(spec)?],
        Some(WindowDescription::List(specs)) if specs.is_empty() => {
            return Err("target.window is an empty list".to_string());
        }
        Some(WindowDescription::List(specs)) => {
            let windows = specs
                .iter()
                .map(|s| window(s))
                .collect::<Result<Vec<_>, _>>()?;
            if let Some(twice) = windows
                .iter()
                .find(|w| windows.iter().filter(|v| v == w).count() > 1)
            {
                return Err(format!("target.window: '{twice}' appears twice"));
            }
            windows
        }
    };
    match (t.bands, t.max_rmse, t.max_bands) {
        (Some(bands), None, None) => {
            let [window] = windows[..] else {
                return Err(
                    "target.window: with target.bands, one window; a list is tried with max_rmse"
                        .to_string(),
                );
            };
            Ok(Target::Bands {
                bands: positive_bands(bands, "bands")?,
                window,
            })
        }
        (None, Some(max_rmse), Some(max_bands)) => {
            within_f32(&[max_rmse], "target.max_rmse")?;
            if max_rmse <= 0.0 {
                return Err(format!("target.max_rmse must be positive, got {max_rmse}"));
            }
            Ok(Target::MaxRmse {
                max_rmse,
                max_bands: positive_bands(max_bands, "max_bands")?,
                windows,
            })
        }
        _ => Err("target: expected bands, or max_rmse with max_bands".to_string()),
    }
}

fn window(spec: &str) -> Result<Window, String> {
    Window::parse(spec).map_err(|e| format!("target.window: {e}"))
}

fn outputs(o: OutputsDescription) -> Result<Outputs, String> {
    if o.languages.is_empty() {
        return Err("outputs.languages is empty".to_string());
    }
    let mut languages = Vec::new();
    for name in &o.languages {
        let lang = name
            .parse::<Lang>()
            .map_err(|e| format!("outputs.languages: {e}"))?;
        if languages.contains(&lang) {
            return Err(format!("outputs.languages: '{name}' appears twice"));
        }
        languages.push(lang);
    }
    if o.import_path.is_some() && !languages.contains(&Lang::Wgsl) {
        return Err("outputs.import_path is for wgsl, which outputs.languages lacks".to_string());
    }
    if o.include && !languages.iter().any(|lang| lang.has_include_mode()) {
        return Err(
            "outputs.include is for wgsl, wesl, glsl and glsl-es, which outputs.languages lacks"
                .to_string(),
        );
    }
    Ok(Outputs {
        languages,
        prefix: o.prefix,
        import_path: o.import_path,
        include: o.include,
        light_buffers: o.light_buffers.map(|b| LightBuffers {
            group: b.group,
            binding: b.binding,
        }),
    })
}

/// The environment light's coefficients, and its map when it has one: a
/// `.json` file holds coefficients, any other an HDR map, projected at
/// [`MAX_BANDS`] under its rotation.
fn environment_light(
    described: &EnvironmentDescription,
    directory: &Path,
) -> Result<(Vec<[f64; 3]>, Option<EnvironmentMapLight>), String> {
    let (file, rotation) = match described {
        EnvironmentDescription::File(file) => (file, None),
        EnvironmentDescription::Turned(t) => (&t.file, t.rotation.as_ref()),
    };
    let path = directory.join(file);
    let rotation = rotation
        .map(|r| {
            Rotation::axis_angle(r.axis, r.degrees)
                .map_err(|e| format!("lights.environment.rotation: {e}"))
        })
        .transpose()?;
    if path.extension().is_some_and(|e| e == "json") {
        if rotation.is_some() {
            return Err(
                "lights.environment.rotation turns an environment map; a probe file's coefficients are taken as they are"
                    .to_string(),
            );
        }
        return Ok((environment(&path)?, None));
    }
    let map = load_map(&path)?;
    let rotation = rotation.unwrap_or(Rotation::IDENTITY);
    let projection = Projection {
        bands: Bands::of(MAX_BANDS),
        window: Window::NONE,
        rotation,
    };
    let coefficients = crate::environment::project(&map, &projection).coefficients;
    let light = EnvironmentMapLight {
        file: path,
        map: std::sync::Arc::new(map),
        rotation,
    };
    Ok((coefficients, Some(light)))
}

#[cfg(feature = "maps")]
fn load_map(path: &Path) -> Result<EnvironmentMap, String> {
    crate::environment::load(path).map_err(|e| e.to_string())
}

#[cfg(not(feature = "maps"))]
fn load_map(path: &Path) -> Result<EnvironmentMap, String> {
    Err(format!(
        "environment map {}: reading .hdr and .exr files needs shgen's `maps` feature",
        path.display()
    ))
}

/// Reads an environment file: a JSON array of n² [r, g, b] coefficients, n in 1..=16.
fn environment(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read environment {}: {e}", path.display()))?;
    let coefficients = crate::environment::read_coefficients(&text).map_err(|e| {
        format!(
            "environment {}: expected a probe file or a JSON array of [r, g, b] SH coefficients: {}",
            path.display(),
            one_line(&e.to_string())
        )
    })?;
    let bands = coefficients.len().isqrt();
    if bands == 0 || bands * bands != coefficients.len() || bands > 16 {
        return Err(format!(
            "environment {}: expected n² coefficients for n in 1..=16, got {}",
            path.display(),
            coefficients.len()
        ));
    }
    if coefficients
        .iter()
        .flatten()
        .any(|c| !(c.is_finite() && c.abs() <= f64::from(f32::MAX)))
    {
        return Err(format!(
            "environment {}: coefficients must be finite and within f32",
            path.display()
        ));
    }
    Ok(coefficients)
}

fn length(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Every value finite and within f32's range: the shaders take f32.
fn within_f32(values: &[f64], key: &str) -> Result<(), String> {
    match values
        .iter()
        .find(|v| !(v.is_finite() && v.abs() <= f64::from(f32::MAX)))
    {
        Some(v) => Err(format!(
            "{key} must be finite and within f32 (at most {:e} in magnitude), got {v}",
            f32::MAX
        )),
        None => Ok(()),
    }
}

fn unit(v: [f64; 3], key: &str) -> Result<[f64; 3], String> {
    within_f32(&v, key)?;
    let n = length(v);
    if !(n.is_finite() && n > 0.0) {
        return Err(format!("{key} must be a finite non-zero vector, got {v:?}"));
    }
    Ok(v.map(|c| c / n))
}

fn non_negative(rgb: &[f64; 3], key: &str) -> Result<(), String> {
    within_f32(rgb, key)?;
    if rgb.iter().all(|c| *c >= 0.0) {
        Ok(())
    } else {
        Err(format!(
            "{key} must be three finite values ≥ 0, got {rgb:?}"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
visibility = "none"
[lights]
directional = [{ direction = [0, 0, 1], radiance = [1, 1, 1] }]
[brdf.lambert]
albedo = [0.5, 0.5, 0.5]
[target]
bands = 3
[outputs]
languages = ["wgsl"]
"#;

    fn parse_toml(text: &str) -> Result<Scene> {
        parse(text, Format::Toml, Path::new("s.toml"))
    }

    #[test]
    fn minimal_scene_parses_with_defaults() {
        let scene = parse_toml(MINIMAL).unwrap();
        assert_eq!(
            scene.target,
            Target::Bands {
                bands: 3,
                window: Window::NONE
            }
        );
        assert_eq!(scene.outputs.prefix, DEFAULT_PREFIX);
        assert_eq!(scene.light_frame, Frame::World);
        assert_eq!(scene.dynamic, Dynamic::default());
    }

    #[test]
    fn unknown_key_gives_its_line_and_column() {
        let text = MINIMAL.replace("bands = 3", "bands = 3\ncolour = 1");
        let error = parse_toml(&text).unwrap_err().message;
        assert!(
            error.starts_with("s.toml:9:1: unknown field `colour`"),
            "{error}"
        );
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\nçd", 5), (2, 2));
        assert_eq!(line_column("x", 0), (1, 1));
    }

    #[test]
    fn json_errors_have_line_and_column() {
        let error = parse("{\n  \"lights\": 3}", Format::Json, Path::new("s.json"))
            .unwrap_err()
            .message;
        assert!(error.starts_with("s.json:2:"), "{error}");
        assert!(!error.contains(" at line "), "{error}");
    }

    #[test]
    fn contradicting_dynamic_visibility_is_rejected() {
        let text = format!("{MINIMAL}\n[dynamic]\nvisibility = true\n");
        let error = parse_toml(&text).unwrap_err().message;
        assert!(error.contains("contradicts"), "{error}");
    }

    #[test]
    fn numbers_beyond_f32_or_not_finite_are_refused_by_field() {
        let spherical = |light: &str| {
            MINIMAL.replace(
                "directional = [{ direction = [0, 0, 1], radiance = [1, 1, 1] }]",
                &format!("spherical = [{light}]"),
            )
        };
        let cases = [
            (
                spherical("{ position = [nan, 0, 5], radius = 0.5, radiance = [1, 1, 1] }"),
                "lights.spherical[0].position must be finite and within f32",
            ),
            (
                spherical("{ position = [0, 0, 5], radius = 0.5, radiance = [1e39, 1, 1] }"),
                "lights.spherical[0].radiance must be finite and within f32",
            ),
            (
                spherical("{ direction = [0, 0, 1], radius = inf, radiance = [1, 1, 1] }"),
                "lights.spherical[0].radius must be finite and within f32",
            ),
            (
                MINIMAL.replace("radiance = [1, 1, 1]", "radiance = [1, -inf, 1]"),
                "lights.directional[0].radiance must be finite and within f32",
            ),
            (
                MINIMAL.replace("albedo = [0.5, 0.5, 0.5]", "albedo = [0.5, 1e300, 0.5]"),
                "brdf.lambert.albedo must be finite and within f32",
            ),
        ];
        for (text, reason) in cases {
            let error = parse_toml(&text).unwrap_err().message;
            assert!(error.contains(reason), "{error}");
        }
        // The largest f32 itself is accepted.
        let largest = MINIMAL.replace("radiance = [1, 1, 1]", "radiance = [3.4028234e38, 1, 1]");
        assert!(parse_toml(&largest).is_ok());
    }
}
