//! The error of a scene measured by `shgen bench`: the built-in geometry
//! under the scene's lights and BRDF, rendered on the GPU against the
//! bench's 10,000-ray reference.

use crate::bench::{self, Light, Material, Options, Series, Sphere};
use crate::methods::Method;

use super::decide::BandError;
use super::description::{Frame, Scene};

/// How far from the origin [`bench_scene`] puts a described light.
pub const LIGHT_DISTANCE: f64 = 20.0;

/// The built-in geometry under the spherical lights and with the BRDF of
/// `scene`, or why the bench cannot render it. The lights are caps seen
/// from the origin, so each one sits `LIGHT_DISTANCE` out along its
/// direction with the radius that keeps its solid angle there. The spheres
/// take the lowest, the geometric-mean and the highest Phong exponent, the
/// ground the lowest.
pub fn bench_scene(scene: &Scene) -> Result<bench::Scene, String> {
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
        return Err(format!(
            "{name}: bench renders world-frame spherical lights only, the scene has {what}"
        ));
    }
    let specular = match &scene.phong {
        Some(p) if p.specular.iter().any(|&c| c != p.specular[0]) => {
            return Err(format!(
                "{name}: bench needs the same Phong specular in every channel, got {:?}",
                p.specular
            ));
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
    let standard = bench::Scene::standard();
    let spheres = standard
        .spheres
        .iter()
        .zip(0..)
        .map(|(s, material)| Sphere { material, ..*s })
        .collect();
    Ok(bench::Scene {
        name,
        spheres,
        ground_material: 0,
        lights,
        materials,
        ..standard
    })
}

/// The RMSE of Eq. 11 (exact cosine, the error of the band limit alone) at
/// 1..=`max_bands` bands, as `shgen bench --scene` reports it at its default
/// size and seed, and a line saying so.
pub fn with_bench(scene: bench::Scene, max_bands: u32) -> Result<(String, Vec<BandError>), String> {
    let out = tempfile::tempdir().map_err(|e| format!("cannot make a bench folder: {e}"))?;
    let options = Options {
        bands: (1..=max_bands).collect(),
        series: vec![Series::product(Method::Eq11Rot)],
        out: out.path().to_path_buf(),
        scene: Some(scene),
        ..Options::default()
    };
    let (adapter, rows) = bench::errors(&options).map_err(|e| e.0)?;
    let errors = rows
        .into_iter()
        .map(|row| BandError {
            bands: row.bands,
            rmse: row.rmse_x100 / 100.0,
        })
        .collect();
    let how = format!(
        "shgen bench --scene at {}×{}, seed {}, eq11-rot, on {}",
        options.width, options.height, options.seed, adapter
    );
    Ok((how, errors))
}
