//! A scene's environment light: a probe file's coefficients turned by its
//! rotation, or an HDR map loaded and projected at 16 bands under it.

use std::path::Path;

use crate::bands::{Bands, MAX_BANDS};
use crate::brackets::Window;
use crate::environment::{EnvironmentMap, Projection, Rotation};

use super::one_line;
use super::scene::EnvironmentMapLight;
use super::wire::EnvironmentDescription;

/// The environment light's coefficients, and its map when it has one: a
/// `.json` file holds coefficients, any other an HDR map, projected at
/// [`MAX_BANDS`] under its rotation.
pub(super) fn environment_light(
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
        // A probe file turns as its map would have under the rotation.
        let coefficients = environment(&path)?;
        return Ok(match rotation {
            Some(rotation) => (
                crate::environment::rotate_probe(&coefficients, &rotation),
                None,
            ),
            None => (coefficients, None),
        });
    }
    let map = load_map(&path)?;
    let rotation = rotation.unwrap_or(Rotation::IDENTITY);
    let projection = Projection {
        bands: Bands::of(MAX_BANDS),
        window: Window::NONE,
        rotation,
    };
    let coefficients = crate::environment::project(&map, &projection).coefficients;
    crate::environment::check_within_f32(&coefficients, &path).map_err(|e| e.to_string())?;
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
    let text = crate::input::read_text(path).map_err(|e| e.to_string())?;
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
