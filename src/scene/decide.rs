//! The choice of a Fig. 3 path, a method and a band count for a scene.

use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::Window;
use crate::error::{Error, Result};
use crate::methods::Method;
use crate::methods::paths::{Path, Terms};
use crate::report::BandError;

use super::accuracy::Accuracy;
use super::description::{Frame, Scene, Target, Visibility};

/// What to generate for a scene, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Decision {
    pub path: Path,
    pub path_reason: &'static str,
    pub method: Option<Method>,
    pub method_reason: &'static str,
    /// The terms of L_o the BRDF has.
    pub terms: Terms,
    /// The light-list functions over the scene's lights, RGB in one call,
    /// instead of the path's per-channel `shade`.
    pub light_list: bool,
    pub light_list_reason: &'static str,
    pub bands: Bands,
    pub bands_reason: String,
    /// The window of the lobe's and the projected sphere lights' ZH.
    pub window: Window,
    pub window_reason: String,
    /// How `expected_rmse` was measured.
    pub measured_by: String,
    /// The visibility of the reference rays.
    pub reference_visibility: String,
    /// Every band count and window tried, in order.
    pub expected_rmse: Vec<BandError>,
}

/// Whether the lights stay put in the normal frame, so that anything built
/// from L and the cosine can be precomputed per vertex.
fn light_static_in_normal_frame(scene: &Scene) -> bool {
    !scene.dynamic.light && !scene.dynamic.normal_frame
}

/// The cheapest Fig. 3 path that fits what the scene has dynamic.
pub fn choose_path(scene: &Scene) -> (Path, &'static str) {
    match scene.visibility {
        Visibility::None if !terms(scene).specular => (
            Path::Irradiance,
            "diffuse-only BRDF without visibility: D needs row 0 of K alone, no product",
        ),
        Visibility::Static => (
            Path::Prt,
            "visibility is static: the transfer V·cos⁺ is precomputed per vertex (PRT)",
        ),
        Visibility::Dynamic if light_static_in_normal_frame(scene) => (
            Path::CosLight,
            "the light is static in the normal frame: L·cos⁺ is precomputed per vertex, times the dynamic visibility",
        ),
        Visibility::None if light_static_in_normal_frame(scene) => (
            Path::Transfer,
            "the light is static in the normal frame and nothing occludes it: T = L·cos⁺ is precomputed per vertex",
        ),
        Visibility::Dynamic => (
            Path::General,
            "visibility and light are both dynamic: L, V and the cosine are projected separately",
        ),
        Visibility::None => (
            Path::Magenta,
            "no visibility and a light that moves in the normal frame: T = L·cos⁺ at run time",
        ),
        Visibility::Cone(_) => (
            Path::Magenta,
            "visibility is a cone about the normal: cos⁺·V is zonal, so T = K^f·L is one constant sparse matrix (cos-cap), and D follows from T_0 by Eq. 9",
        ),
    }
}

/// Eq. 11 without rotation when lights and lobe live in a static normal
/// frame; none on the paths whose products are precomputed.
pub fn choose_method(scene: &Scene, path: Path) -> (Option<Method>, &'static str) {
    let local = scene.light_frame == Frame::Local && !scene.dynamic.normal_frame;
    match (path, local) {
        (Path::Prt | Path::CosLight | Path::Transfer, _) => (
            None,
            "the cosine is packed in a precomputed input: no product with it at run time",
        ),
        (Path::Irradiance, true) => (
            Some(Method::Eq11),
            "lights are given in the static normal frame: D is row 0 of K, no rotation",
        ),
        (Path::Irradiance, false) => (
            None,
            "lights are in the world frame: row 0 of K rotated to n, E(n) = Σ Â_l·L_lm·Y_lm(n)",
        ),
        (_, true) => (
            Some(Method::Eq11),
            "lights are given in the normal frame, which is static: Eq. 11 needs no rotation",
        ),
        (_, false) if scene.light_frame == Frame::Local => (
            Some(Method::Eq11Rot),
            "the normal frame is dynamic: lights are rotated into it by zxzxz",
        ),
        (_, false) => (
            Some(Method::Eq11Rot),
            "lights are given in the world frame: they are rotated into the normal frame by zxzxz",
        ),
    }
}

/// Whether the light-list functions serve the scene, and why: on the
/// magenta path with world-frame lights, each light costs one dot product
/// against G = K·F_N, RGB included.
pub fn choose_light_list(scene: &Scene, path: Path) -> (bool, &'static str) {
    if path != Path::Magenta {
        (
            false,
            "only the magenta path has a light list: the other paths take precomputed SH",
        )
    } else if let Visibility::Cone(_) = scene.visibility {
        (
            false,
            "the light list's G = K·F_N has no visibility: the per-channel path takes the cone's matrix",
        )
    } else if scene.lobe.is_some() {
        (
            false,
            "the light list takes a Phong exponent: a fixed lobe is shaded by the per-channel path",
        )
    } else if scene.light_frame != Frame::World {
        (
            false,
            "the lights are given in the normal frame: the per-channel path takes them as they are",
        )
    } else {
        (
            true,
            "spherical, directional and environment lights in the world frame: G = K·F_N once per point, then one dot product per light, RGB",
        )
    }
}

/// The terms of L_o that the BRDF has.
pub fn terms(scene: &Scene) -> Terms {
    Terms {
        diffuse: scene.lambert.is_some(),
        specular: scene.phong.is_some() || scene.lobe.is_some(),
    }
}

/// What measures a scene's RMSE at each of `bands` under each of `windows`
/// as `shgen bench --scene` does, so that both agree, with a line saying
/// how; `None` when it cannot render the scene. The CLI lends the bench's
/// (on the GPU); without one the CPU measures.
pub type BenchErrors<'a> =
    &'a dyn Fn(&Scene, &[Bands], &[Window]) -> Result<Option<(String, Vec<BandError>)>>;

/// The RMSE at each of `bands` under each of `windows`, band counts outer,
/// and how it was measured: by `bench` when given, it can render the
/// scene and it windows what the emitted code windows (the light list, or
/// no window), else on the CPU.
fn measure(
    scene: &Scene,
    bands: &[Bands],
    windows: &[Window],
    light_list: bool,
    bench: Option<BenchErrors>,
) -> Result<(String, Vec<BandError>)> {
    // The bench projects every sphere light by cap_zh, and so under the
    // window, as the light list does; the paths take the lights as given.
    let bench_agrees = light_list || windows.iter().all(|w| w.is_none());
    if let Some(bench) = bench
        && bench_agrees
        && let Some(measured) = bench(scene, bands, windows)?
    {
        return Ok(measured);
    }
    let max_bands = bands.iter().map(|b| b.get()).max().unwrap_or(1);
    let accuracy = Accuracy::new(scene, max_bands, light_list);
    let errors = bands
        .iter()
        .flat_map(|&bands| windows.iter().map(move |&window| (bands, window)))
        .map(|(bands, window)| accuracy.error(bands, window))
        .collect();
    Ok((Accuracy::description(scene), errors))
}

/// Chooses the path, the method, the band count and the window of `scene`;
/// an RMSE target is measured by `bench` where it can render the scene.
pub fn decide(scene: &Scene, bench: Option<BenchErrors>) -> Result<Decision> {
    let (path, path_reason) = choose_path(scene);
    let (method, method_reason) = choose_method(scene, path);
    let (light_list, light_list_reason) = choose_light_list(scene, path);
    let terms = terms(scene);
    let limit = path.max_bands(method);
    let fail = |message: String| Error::usage(format!("{}: {message}", scene.source.display()));
    let (key, max_bands, windows) = match &scene.target {
        Target::Bands { bands, window } => ("bands", *bands, std::slice::from_ref(window)),
        Target::MaxRmse {
            max_bands, windows, ..
        } => ("max_bands", *max_bands, windows.as_slice()),
    };
    if max_bands > limit {
        return Err(fail(format!(
            "target.{key} must be 1 to {limit} for the {} path, got {max_bands}",
            path.name()
        )));
    }
    let projects_spheres = light_list && !scene.spherical.is_empty();
    if let Some(window) = windows.iter().find(|w| !w.is_none())
        && !(terms.specular || projects_spheres)
    {
        return Err(fail(format!(
            "target.window = \"{window}\" scales the ZH of the specular lobe or of sphere lights the light list projects, and this scene's code has neither"
        )));
    }
    let (bands, window, bands_reason, measured_by, expected_rmse) = match scene.target {
        Target::Bands { bands, window } => {
            let bands = Bands::of(bands);
            let (measured_by, expected) = measure(scene, &[bands], &[window], light_list, None)?;
            (
                bands,
                window,
                "given by target.bands".to_string(),
                measured_by,
                expected,
            )
        }
        Target::MaxRmse { max_rmse, .. } => {
            let all: Vec<Bands> = Bands::up_to(Bands::of(max_bands)).collect();
            let (measured_by, tried) = measure(scene, &all, windows, light_list, bench)?;
            let Some(chosen) = tried.iter().find(|e| e.rmse <= max_rmse) else {
                let best = tried
                    .iter()
                    .min_by(|a, b| a.rmse.total_cmp(&b.rmse))
                    .expect("at least one band count");
                let under = match windows {
                    [window] if window.is_none() => String::new(),
                    _ => format!(" under any of target.window (best under {})", best.window),
                };
                return Err(fail(format!(
                    "no band count up to {max_bands} reaches max_rmse = {max_rmse}{under} (best {:.3e} at {} bands)",
                    best.rmse, best.bands
                )));
            };
            (
                chosen.bands,
                chosen.window,
                format!("the fewest bands whose measured RMSE is at most max_rmse = {max_rmse}"),
                measured_by,
                tried,
            )
        }
    };
    let window_reason = match windows {
        [window] if window.is_none() => "no target.window".to_string(),
        [_] => "given by target.window".to_string(),
        _ => format!("the first of target.window that reaches max_rmse at {bands} bands"),
    };
    Ok(Decision {
        path,
        path_reason,
        method,
        method_reason,
        terms,
        light_list,
        light_list_reason,
        bands,
        bands_reason,
        window,
        window_reason,
        measured_by,
        reference_visibility: scene
            .visibility
            .cone()
            .map_or("visibility taken as 1".to_string(), |cut| {
                format!("visibility the cone n·ω > {cut}")
            }),
        expected_rmse,
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path as FilePath;

    use super::*;
    use crate::scene::description::{Format, parse};

    /// A scene with `extra` top-level keys, `brdf` tables and `dynamic` flags.
    fn scene(extra: &str, brdf: &str, dynamic: &str) -> Scene {
        let text = format!(
            "{extra}\n[[lights.spherical]]\ndirection = [0, 0, 1]\nradius = 0.5\nradiance = [1, 1, 1]\n\
             {brdf}\n[dynamic]\n{dynamic}\n[target]\nbands = 3\n[outputs]\nlanguages = [\"wgsl\"]\n"
        );
        parse(&text, Format::Toml, FilePath::new("t.toml")).unwrap()
    }

    const DIFFUSE: &str = "[brdf.lambert]\nalbedo = [1, 1, 1]";
    const GLOSSY: &str = "[brdf.lambert]\nalbedo = [1, 1, 1]\n[brdf.phong]\nexponent = [2, 8]";

    #[test]
    fn paths_follow_what_is_dynamic() {
        let cases = [
            ("none", DIFFUSE, "light = true", Path::Irradiance),
            ("static", GLOSSY, "light = true", Path::Prt),
            ("dynamic", GLOSSY, "", Path::CosLight),
            ("none", GLOSSY, "", Path::Transfer),
            ("dynamic", GLOSSY, "light = true", Path::General),
            ("dynamic", GLOSSY, "normal_frame = true", Path::General),
            ("none", GLOSSY, "light = true", Path::Magenta),
            ("none", GLOSSY, "normal_frame = true", Path::Magenta),
        ];
        for (visibility, brdf, dynamic, path) in cases {
            let s = scene(&format!("visibility = \"{visibility}\""), brdf, dynamic);
            assert_eq!(choose_path(&s).0, path, "{visibility} {dynamic}");
        }
    }

    #[test]
    fn eq11_needs_no_rotation_only_in_a_static_normal_frame() {
        let method = |frame: &str, dynamic: &str, brdf: &str| {
            let s = scene(
                &format!("light_frame = \"{frame}\"\nvisibility = \"none\""),
                brdf,
                dynamic,
            );
            choose_method(&s, choose_path(&s).0).0
        };
        assert_eq!(method("local", "light = true", GLOSSY), Some(Method::Eq11));
        assert_eq!(
            method("local", "normal_frame = true", GLOSSY),
            Some(Method::Eq11Rot)
        );
        assert_eq!(
            method("world", "light = true", GLOSSY),
            Some(Method::Eq11Rot)
        );
        // Diffuse only: row 0 of K in the normal frame, or E(n) in the world.
        assert_eq!(method("local", "light = true", DIFFUSE), Some(Method::Eq11));
        assert_eq!(method("world", "light = true", DIFFUSE), None);
        // The transfer path has its cosine precomputed.
        assert_eq!(method("world", "", GLOSSY), None);
    }

    #[test]
    fn the_terms_are_the_brdfs_lobes() {
        let s = scene("visibility = \"none\"", DIFFUSE, "");
        assert_eq!(
            terms(&s),
            Terms {
                diffuse: true,
                specular: false
            }
        );
        assert_eq!(
            terms(&scene("visibility = \"none\"", GLOSSY, "")),
            Terms::BOTH
        );
    }

    #[test]
    fn bands_beyond_the_path_are_rejected() {
        let s = scene("visibility = \"static\"", GLOSSY, "").clone();
        let too_many = Scene {
            target: Target::Bands {
                bands: 10,
                window: Window::NONE,
            },
            ..s
        };
        assert_eq!(
            decide(&too_many, None).unwrap_err().message,
            "t.toml: target.bands must be 1 to 9 for the prt path, got 10"
        );
    }
}
