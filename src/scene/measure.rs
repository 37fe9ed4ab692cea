//! A scene as `shgen bench` renders it: the built-in geometry under the
//! scene's lights and BRDF, which [`bench::band_errors`] measures on the
//! GPU against the bench's 10,000-ray reference.

use crate::bench::{self, Light, Material};
use crate::error::{Error, Result};

use super::description::{Frame, Scene};

/// How far from the origin [`bench_scene`] puts a described light.
pub const LIGHT_DISTANCE: f64 = 20.0;

/// The built-in geometry under the spherical lights and with the BRDF of
/// `scene`, or why the bench cannot render it. The lights are caps seen
/// from the origin, so each one sits `LIGHT_DISTANCE` out along its
/// direction with the radius that keeps its solid angle there. The spheres
/// take the lowest, the geometric-mean and the highest Phong exponent, the
/// ground the lowest.
pub fn bench_scene(scene: &Scene) -> Result<bench::Scene> {
    let name = scene.source.display().to_string();
    let unsupported = if !scene.directional.is_empty() {
        Some("directional lights")
    } else if !scene.environment.is_empty() {
        Some("an environment light")
    } else if scene.light_frame == Frame::Local {
        Some("lights in the normal frame")
    } else if scene.spherical.is_empty() {
        Some("no spherical light")
    } else {
        None
    };
    if let Some(what) = unsupported {
        return Err(Error::usage(format!(
            "{name}: bench renders world-frame spherical lights only, the scene has {what}"
        )));
    }
    let specular = match &scene.phong {
        Some(p) if p.specular.iter().any(|&c| c != p.specular[0]) => {
            return Err(Error::usage(format!(
                "{name}: bench needs the same Phong specular in every channel, got {:?}",
                p.specular
            )));
        }
        Some(p) => p.specular[0] as f32,
        None => 0.0,
    };
    let albedo = scene
        .lambert
        .as_ref()
        .map_or([0.0; 3], |l| l.albedo.map(|c| c as f32));
    let (low, high) = scene
        .phong
        .as_ref()
        .map_or((1.0, 1.0), |p| (p.exponent_min, p.exponent_max));
    let materials = [low, (low * high).sqrt(), high]
        .map(|exponent| Material {
            albedo,
            specular,
            exponent: exponent as f32,
        })
        .to_vec();
    let lights = scene
        .spherical
        .iter()
        .map(|l| Light {
            position: l.direction.map(|c| (c * LIGHT_DISTANCE) as f32),
            radius: (l.sin_half_angle * LIGHT_DISTANCE) as f32,
            colour: l.radiance.map(|c| c as f32),
        })
        .collect();
    Ok(bench::Scene {
        cone: scene.visibility.cone(),
        ..bench::Scene::built_in_geometry(name, lights, materials)
    })
}
