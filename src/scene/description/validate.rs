//! Validation of a scene file's wire form into a [`Scene`]: every number
//! finite and within f32, directions made unit, and the rules between
//! fields, each refusal naming its key.

use std::path::Path;

use crate::backends::Lang;
use crate::brackets::{Window, ZonalKernel};
use crate::methods::lights::LightBuffers;

use super::environment::environment_light;
use super::scene::{
    DirectionalLight, Dynamic, Lobe, Outputs, Phong, Scene, SphericalLight, Target, Visibility,
};
use super::wire::{
    Description, LobeDescription, OutputsDescription, PhongDescription, SphericalDescription,
    TargetDescription, WindowDescription,
};

pub(super) fn validate(d: Description, source: &Path) -> Result<Scene, String> {
    // The outputs' names first: projecting an environment map takes long.
    let outputs = outputs(d.outputs)?;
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
    let lobe = d.brdf.lobe.map(|l| lobe(l, directory)).transpose()?;
    if phong.is_some() && lobe.is_some() {
        return Err("brdf: phong or lobe, not both: each is the specular term".to_string());
    }
    if lambert.is_none() && phong.is_none() && lobe.is_none() {
        return Err("brdf: expected lambert, phong or lobe".to_string());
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
        lobe,
        dynamic: Dynamic {
            light: d.dynamic.light,
            visibility: is_dynamic,
            normal_frame: d.dynamic.normal_frame,
        },
        target: target(&d.target)?,
        outputs,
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

/// A `zh:FILE` lobe's file is found beside the scene, as its environment's is.
fn lobe(l: LobeDescription, directory: &Path) -> Result<Lobe, String> {
    let spec = match l.zonal.strip_prefix("zh:") {
        Some(file) => format!("zh:{}", directory.join(file).display()),
        None => l.zonal,
    };
    let zonal = ZonalKernel::parse(&spec).map_err(|e| format!("brdf.lobe.zonal: {e}"))?;
    non_negative(&l.specular, "brdf.lobe.specular")?;
    Ok(Lobe {
        zonal,
        specular: l.specular,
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
    crate::emit::check_prefix_spelling(&o.prefix, "outputs.prefix")?;
    if let Some(import_path) = &o.import_path {
        crate::emit::check_length(
            import_path,
            "outputs.import_path",
            crate::emit::MAX_NAME_CHARS,
        )?;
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
