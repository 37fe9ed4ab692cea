//! The choice of a Fig. 3 path, a method and a band count for a scene.

use serde::Serialize;

use crate::brackets::{self, MAX_BANDS};
use crate::exact::coefficient_count;
use crate::ir::{Function, FunctionBuilder, Ty};
use crate::methods::Method;

use super::accuracy::Accuracy;
use super::description::{Frame, Scene, SceneError, Target, Visibility};

/// The paths of the paper's Fig. 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingPath {
    /// T = L·cos⁺ at run time, then D and S (the paper's evaluation path).
    Magenta,
    /// Transfer V·cos⁺ precomputed per vertex.
    Prt,
    /// L·cos⁺ precomputed per vertex, times a dynamic visibility.
    CosLight,
    /// L, V and the cosine projected separately.
    General,
    /// The diffuse term alone (Ramamoorthi and Hanrahan at 3 bands).
    Irradiance,
}

impl ShadingPath {
    pub fn name(self) -> &'static str {
        match self {
            ShadingPath::Magenta => "magenta",
            ShadingPath::Prt => "prt",
            ShadingPath::CosLight => "cos-light",
            ShadingPath::General => "general",
            ShadingPath::Irradiance => "irradiance",
        }
    }
}

/// The expected RMSE at one band count.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BandError {
    pub bands: u32,
    pub rmse: f64,
}

/// What to generate for a scene, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Decision {
    pub path: ShadingPath,
    pub path_reason: &'static str,
    pub method: Method,
    pub method_reason: &'static str,
    pub bands: u32,
    pub bands_reason: String,
    /// Every band count tried, in order.
    pub expected_rmse: Vec<BandError>,
}

/// The cheapest Fig. 3 path that fits what the scene has dynamic.
pub fn choose_path(scene: &Scene) -> (ShadingPath, &'static str) {
    let light_moves_in_normal_frame = scene.dynamic.light || scene.dynamic.normal_frame;
    match scene.visibility {
        Visibility::None if scene.phong.is_none() => (
            ShadingPath::Irradiance,
            "diffuse-only BRDF without visibility: D needs row 0 of K alone, no product",
        ),
        Visibility::Static => (
            ShadingPath::Prt,
            "visibility is static: the transfer V·cos⁺ is precomputed per vertex (PRT)",
        ),
        _ if !light_moves_in_normal_frame => (
            ShadingPath::CosLight,
            "the light is static in the normal frame: L·cos⁺ is precomputed per vertex",
        ),
        Visibility::Dynamic => (
            ShadingPath::General,
            "visibility and light are both dynamic: L, V and the cosine are projected separately",
        ),
        Visibility::None => (
            ShadingPath::Magenta,
            "no visibility and a light that moves in the normal frame: T = L·cos⁺ at run time",
        ),
    }
}

/// Eq. 11 without rotation when lights and lobe live in a static normal frame.
pub fn choose_method(scene: &Scene) -> (Method, &'static str) {
    match (scene.light_frame, scene.dynamic.normal_frame) {
        (Frame::Local, false) => (
            Method::Eq11,
            "lights are given in the normal frame, which is static: Eq. 11 needs no rotation",
        ),
        (Frame::Local, true) => (
            Method::Eq11Rot,
            "the normal frame is dynamic: lights are rotated into it by zxzxz",
        ),
        (Frame::World, _) => (
            Method::Eq11Rot,
            "lights are given in the world frame: they are rotated into the normal frame by zxzxz",
        ),
    }
}

/// The functions (without prefix) the shading of `path` calls; the emitted
/// module is restricted to them and what they call.
pub fn root_functions(scene: &Scene, path: ShadingPath, method: Method) -> Vec<&'static str> {
    let diffuse = scene.lambert.is_some();
    let specular = scene.phong.is_some();
    let rotation: &[&'static str] = match method {
        Method::Eq11Rot => &["normal_frame_angles"],
        _ => &[],
    };
    let mut roots: Vec<&'static str> = Vec::new();
    match path {
        ShadingPath::Irradiance => {
            roots.push(DIFFUSE_LOCAL);
            if method == Method::Eq11Rot {
                roots.push("rotate_zxzxz");
            }
            roots.extend(rotation);
        }
        ShadingPath::Magenta | ShadingPath::General => {
            if path == ShadingPath::General {
                // L ⊗ V before the product with the cosine.
                roots.push("triple");
            }
            roots.push(method.function_name());
            roots.extend(rotation);
            if diffuse {
                roots.push("diffuse_from_product");
            }
            if specular {
                roots.extend(["eval", "dot"]);
            }
        }
        ShadingPath::CosLight if !scene.dynamic.visibility => {
            // T is precomputed: D = √(4π)·T_0 and S = T·F.
            if diffuse {
                roots.push("diffuse_from_product");
            }
            if specular {
                roots.extend(["eval", "dot"]);
            }
        }
        ShadingPath::CosLight | ShadingPath::Prt => {
            // A precomputed P (L·cos⁺ or V·cos⁺) meets the run-time Q (V or L):
            // D = P·Q and S = (P ⊗ Q)·F.
            if diffuse {
                roots.push("dot");
            }
            if specular {
                roots.extend(["triple", "eval", "dot"]);
            }
        }
    }
    let mut unique = Vec::new();
    for root in roots {
        if !unique.contains(&root) {
            unique.push(root);
        }
    }
    unique
}

/// The most bands the roots support: the triple product stops at 9.
fn band_limit(roots: &[&str]) -> u32 {
    if roots.contains(&"triple") {
        9
    } else {
        MAX_BANDS
    }
}

/// The name of [`diffuse_local`].
pub const DIFFUSE_LOCAL: &str = "diffuse_local";

/// `diffuse_local(l) -> f32`: D = √(4π)·Σ_i K_i0 L_i for L in the normal
/// frame, row 0 of K with the factor of Eq. 9 folded in.
pub fn diffuse_local(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        DIFFUSE_LOCAL,
        "D = ∫ L·cos⁺ dω = √(4π)·Σ_i K_i0 L_i in the normal frame (row 0 of Eq. 11, Eq. 9).",
    );
    let l = f.param("l", Ty::Array(coefficient_count(bands)));
    let scale = brackets::diffuse_from_product();
    let terms = brackets::clamped_cosine_local(bands)
        .into_iter()
        .filter(|e| e.k == 0)
        .map(|e| (e.value.mul(&scale), l[e.i].clone()))
        .collect();
    let d = f.linear(terms);
    f.finish(Ty::Scalar, vec![d])
}

/// Chooses the path, the method and the band count of `scene`.
pub fn decide(scene: &Scene) -> Result<Decision, SceneError> {
    let (path, path_reason) = choose_path(scene);
    let (method, method_reason) = choose_method(scene);
    let limit = band_limit(&root_functions(scene, path, method));
    let fail = |message: String| SceneError(format!("{}: {message}", scene.source.display()));
    let (bands, bands_reason, expected_rmse) = match scene.target {
        Target::Bands(bands) => {
            if bands > limit {
                return Err(fail(format!(
                    "target.bands must be 1 to {limit} for the {} path, got {bands}",
                    path.name()
                )));
            }
            let rmse = Accuracy::new(scene, bands).rmse(bands);
            (
                bands,
                "given by target.bands".to_string(),
                vec![BandError { bands, rmse }],
            )
        }
        Target::MaxRmse {
            max_rmse,
            max_bands,
        } => {
            if max_bands > limit {
                return Err(fail(format!(
                    "target.max_bands must be 1 to {limit} for the {} path, got {max_bands}",
                    path.name()
                )));
            }
            // The irradiance path is the 3-band one whenever the target allows 3 bands.
            let floor = if path == ShadingPath::Irradiance {
                max_bands.min(3)
            } else {
                1
            };
            let accuracy = Accuracy::new(scene, max_bands);
            let mut tried = Vec::new();
            let mut chosen = None;
            for bands in 1..=max_bands {
                let rmse = accuracy.rmse(bands);
                tried.push(BandError { bands, rmse });
                if bands >= floor && rmse <= max_rmse {
                    chosen = Some(bands);
                    break;
                }
            }
            let Some(bands) = chosen else {
                let best = tried
                    .iter()
                    .min_by(|a, b| a.rmse.total_cmp(&b.rmse))
                    .expect("at least one band count");
                return Err(fail(format!(
                    "no band count up to {max_bands} reaches max_rmse = {max_rmse} (best {:.3e} at {} bands)",
                    best.rmse, best.bands
                )));
            };
            let reason = if path == ShadingPath::Irradiance && bands == 3 {
                format!("the irradiance path's 3 bands meet max_rmse = {max_rmse}")
            } else {
                format!("the fewest bands whose expected RMSE is at most max_rmse = {max_rmse}")
            };
            (bands, reason, tried)
        }
    };
    Ok(Decision {
        path,
        path_reason,
        method,
        method_reason,
        bands,
        bands_reason,
        expected_rmse,
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::ir::{Interpreter, Module, OpCount};
    use crate::methods;
    use crate::passes;
    use crate::scene::description::{Format, parse};

    /// A scene with `extra` top-level keys, `brdf` tables and `dynamic` flags.
    fn scene(extra: &str, brdf: &str, dynamic: &str) -> Scene {
        let text = format!(
            "{extra}\n[[lights.spherical]]\ndirection = [0, 0, 1]\nradius = 0.5\nradiance = [1, 1, 1]\n\
             {brdf}\n[dynamic]\n{dynamic}\n[target]\nbands = 3\n[outputs]\nlanguages = [\"wgsl\"]\n"
        );
        parse(&text, Format::Toml, Path::new("t.toml")).unwrap()
    }

    const DIFFUSE: &str = "[brdf.lambert]\nalbedo = [1, 1, 1]";
    const GLOSSY: &str = "[brdf.lambert]\nalbedo = [1, 1, 1]\n[brdf.phong]\nexponent = [2, 8]";

    #[test]
    fn paths_follow_what_is_dynamic() {
        let cases = [
            (
                "visibility = \"none\"",
                DIFFUSE,
                "light = true",
                ShadingPath::Irradiance,
            ),
            (
                "visibility = \"static\"",
                GLOSSY,
                "light = true",
                ShadingPath::Prt,
            ),
            (
                "visibility = \"dynamic\"",
                GLOSSY,
                "",
                ShadingPath::CosLight,
            ),
            ("visibility = \"none\"", GLOSSY, "", ShadingPath::CosLight),
            (
                "visibility = \"dynamic\"",
                GLOSSY,
                "light = true",
                ShadingPath::General,
            ),
            (
                "visibility = \"dynamic\"",
                GLOSSY,
                "normal_frame = true",
                ShadingPath::General,
            ),
            (
                "visibility = \"none\"",
                GLOSSY,
                "light = true",
                ShadingPath::Magenta,
            ),
        ];
        for (extra, brdf, dynamic, path) in cases {
            assert_eq!(
                choose_path(&scene(extra, brdf, dynamic)).0,
                path,
                "{extra} {dynamic}"
            );
        }
    }

    #[test]
    fn eq11_needs_no_rotation_only_in_a_static_normal_frame() {
        let method = |extra: &str, dynamic: &str| {
            choose_method(&scene(
                &format!("{extra}\nvisibility = \"none\""),
                GLOSSY,
                dynamic,
            ))
            .0
        };
        assert_eq!(
            method("light_frame = \"local\"", "light = true"),
            Method::Eq11
        );
        assert_eq!(
            method("light_frame = \"local\"", "normal_frame = true"),
            Method::Eq11Rot
        );
        assert_eq!(method("light_frame = \"world\"", ""), Method::Eq11Rot);
    }

    #[test]
    fn diffuse_only_scenes_get_no_product() {
        let s = scene(
            "visibility = \"none\"\nlight_frame = \"local\"",
            DIFFUSE,
            "",
        );
        let (path, _) = choose_path(&s);
        let (method, _) = choose_method(&s);
        assert_eq!(root_functions(&s, path, method), [DIFFUSE_LOCAL]);
        let decision = decide(&s).unwrap();
        assert_eq!((decision.bands, decision.method), (3, Method::Eq11));
    }

    #[test]
    fn diffuse_local_is_row_zero_of_k_times_sqrt_4pi() {
        let bands = 5;
        let mut module = Module::default();
        module.add(methods::mul_cos(bands));
        module.add(diffuse_local(bands));
        let interpreter = Interpreter::new(&module);
        let l: Vec<f64> = (0..25).map(|i| (f64::from(i) * 0.37).sin()).collect();
        let t = interpreter
            .run("mul_cos", std::slice::from_ref(&l))
            .unwrap();
        let d = interpreter.run(DIFFUSE_LOCAL, &[l]).unwrap();
        let expected = brackets::diffuse_from_product().to_f64() * t[0];
        assert!((d[0] - expected).abs() < 1e-12, "{} vs {expected}", d[0]);
        // At 3 bands: K_00, K_20, K_60, one multiply each (Ramamoorthi and Hanrahan).
        let mut optimised = Module::default();
        optimised.add(passes::optimize(
            &diffuse_local(3),
            passes::Options::default(),
        ));
        let count = OpCount::of_module(&optimised)[DIFFUSE_LOCAL];
        assert_eq!((count.mul, count.add), (3, 2));
    }
}
