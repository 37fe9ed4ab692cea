//! The expected error of N-band shading for a scene, on the CPU in f64.
//!
//! Shading points sit at the origin (light positions are relative to it),
//! with normals spread over the sphere (one normal, +z, when the lights are
//! given in the normal frame), view directions over the normal's hemisphere
//! and Phong exponents over the scene's range. At each point the lights are
//! projected in the normal frame and shaded with the Eq. 11 math (K, Eq. 9,
//! S = Σ T_k F_k); the reference integrates the BRDF·cos⁺ exactly over
//! stratified rays. Visibility is taken as 1, or as the scene's cone
//! n·ω > C, with K^f of cos-cap:C in place of K. A window scales the lobe's
//! ZH per band, and the sphere lights' where the generated code projects
//! them (`cap_zh`); lights the renderer projects itself stay as they are.

use std::f64::consts::PI;

use rayon::prelude::*;

use crate::bands::Bands;
use crate::brackets::{self, Window, ZonalKernel};
use crate::environment::fibonacci_sphere;
use crate::exact::Cut;
use crate::exact::{coefficient_count, degree_order};
use crate::geometry::{dot, tangents};
use crate::ir::{Interpreter, Module, Name};
use crate::methods::{self, normal_frame_angles_f64};
use crate::report::BandError;

use super::description::{Frame, Scene};

/// Shading points in the sample.
const SAMPLES: usize = 48;
/// Reference rays per light (and over the hemisphere for the environment):
/// STRATA², while the sphere lights' rays stay within [`SPHERE_RAYS`].
const STRATA: usize = 100;
/// The most reference rays of all sphere lights at one shading point: past
/// 100 lights, each light gets fewer strata (at least [`MIN_STRATA`]²), so
/// that a scene of 10,000 lights is measured in about a second.
const SPHERE_RAYS: usize = 1_000_000;
const MIN_STRATA: usize = 8;

/// Strata per side of each sphere light's reference among `lights`.
fn sphere_strata(lights: usize) -> usize {
    let per_light = SPHERE_RAYS / lights.max(1);
    per_light.isqrt().clamp(MIN_STRATA, STRATA)
}

/// One shading point, in its normal frame (n = +z).
struct Sample {
    /// Coefficients [r, g, b] in the normal frame, at the most bands, of the
    /// lights that no window scales.
    light: Vec<[f64; 3]>,
    /// Those of the sphere lights that the generated code projects, which a
    /// window scales.
    spheres: Vec<[f64; 3]>,
    /// Y_i(r) at the reflected view direction, at the most bands.
    reflection: Vec<f64>,
    exponent: f64,
    /// The reference outgoing radiance.
    reference: [f64; 3],
}

/// The samples and the reference of a scene, ready to measure any band count.
pub struct Accuracy {
    samples: Vec<Sample>,
    /// K_ik as (i, k, value), at the most bands.
    k: Vec<(usize, usize, f64)>,
    albedo: [f64; 3],
    specular: [f64; 3],
    /// A fixed lobe's k_l = √(4π/(2l+1))·f_l, at the most bands; none: each
    /// sample's Phong exponent.
    fixed_lobe: Option<Vec<f64>>,
}

impl Accuracy {
    /// What [`Accuracy::error`] measures for `scene`, for reports.
    pub fn description(scene: &Scene) -> String {
        let mut text = format!(
            "the CPU in f64, over {SAMPLES} shading points at the origin with normals over the sphere, {} stratified rays per sphere light",
            sphere_strata(scene.spherical.len()).pow(2)
        );
        if let Some(light) = &scene.environment_map {
            text += &format!(
                ", and the environment map {} itself (its texels, every band) over {} stratified rays about each normal, against its projection at {} bands",
                light.file.display(),
                STRATA * STRATA,
                scene.environment.len().isqrt()
            );
        }
        text
    }

    /// Prepares the measurement of `scene` for band counts up to
    /// `max_bands`, with the sphere lights projected by the generated code
    /// (so under its window) when `projects_spheres`.
    pub fn new(scene: &Scene, max_bands: u32, projects_spheres: bool) -> Self {
        let cone = scene.visibility.cone();
        let kernel = cone.map_or(ZonalKernel::Cos, ZonalKernel::CosCap);
        let cone_cos = cone.map_or(0.0, Cut::to_f64);
        let albedo = scene.lambert.as_ref().map_or([0.0; 3], |l| l.albedo);
        let fixed = scene.lobe.as_ref().map(|l| l.zonal);
        let specular = match (&scene.phong, &scene.lobe) {
            (Some(p), _) => p.specular,
            (None, Some(l)) => l.specular,
            (None, None) => [0.0; 3],
        };
        let env_bands = scene.environment.len().isqrt() as u32;
        let eval_bands = max_bands.max(env_bands);
        let mut module = Module::default();
        module.add(methods::eval(eval_bands));
        if env_bands > 0 {
            module.add(methods::rotate_zxzxz(env_bands));
        }
        let interpreter = Interpreter::new(&module);
        let eval = |d: [f64; 3]| {
            interpreter
                .run(Name::Eval, &[d.to_vec()])
                .expect("the interpreter runs the IR")
        };
        let count = coefficient_count(max_bands);
        let env_count = scene.environment.len();
        // Y over the upper hemisphere, for the environment's reference.
        let hemisphere: Vec<([f64; 3], Vec<f64>)> = if env_count > 0 {
            stratified(STRATA, |u, v| {
                let z = u;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let phi = 2.0 * PI * v;
                let d = [r * phi.cos(), r * phi.sin(), z];
                (d, eval(d)[..env_count].to_vec())
            })
        } else {
            Vec::new()
        };
        let normals = match scene.light_frame {
            Frame::Local => vec![[0.0, 0.0, 1.0]; SAMPLES],
            Frame::World => fibonacci_sphere(SAMPLES),
        };
        let (min_s, max_s) = scene
            .phong
            .as_ref()
            .map_or((1.0, 1.0), |p| (p.exponent_min, p.exponent_max));
        // Per sphere: cos α and √(4π/(2l+1))·z_l of its cap, once per band.
        let caps: Vec<(f64, Vec<f64>)> = scene
            .spherical
            .iter()
            .map(|sphere| {
                let cos_alpha = (1.0 - sphere.sin_half_angle.powi(2)).sqrt();
                let rotated = (0..max_bands)
                    .map(|l| cap_zonal(l, cos_alpha) / brackets::y_l0_scale(l))
                    .collect();
                (cos_alpha, rotated)
            })
            .collect();
        let strata = sphere_strata(scene.spherical.len());
        let map_light = scene
            .environment_map
            .as_ref()
            .map(|light| (light, light.rotation.inverse()));
        let samples = normals
            .par_iter()
            .enumerate()
            .map(|(j, &normal)| {
                let angles = normal_frame_angles_f64(normal);
                let rotation = rotation_matrix(angles);
                let golden = (j as f64 * 0.618_033_988_749_895).fract();
                let beta = (j as f64 + 0.5) / SAMPLES as f64 * 75f64.to_radians();
                let gamma = 2.0 * PI * golden;
                let view = [
                    beta.sin() * gamma.cos(),
                    beta.sin() * gamma.sin(),
                    beta.cos(),
                ];
                let reflected = [-view[0], -view[1], view[2]];
                let exponent = min_s * (max_s / min_s).powf(golden);
                let brdf_cos = |w: [f64; 3]| -> [f64; 3] {
                    let cos = if w[2] > cone_cos { w[2] } else { 0.0 };
                    let lobe = match fixed {
                        Some(kernel) => kernel.value(dot(reflected, w)),
                        None => {
                            (exponent + 1.0) / (2.0 * PI)
                                * dot(reflected, w).max(0.0).powf(exponent)
                        }
                    };
                    [0, 1, 2].map(|c| (albedo[c] / PI + specular[c] * lobe) * cos)
                };
                let mut light = vec![[0.0; 3]; count];
                let mut spheres = vec![[0.0; 3]; count];
                let mut reference = [0.0; 3];
                for (sphere, (cos_alpha, rotated)) in scene.spherical.iter().zip(&caps) {
                    let cos_alpha = *cos_alpha;
                    let d = apply(&rotation, sphere.direction);
                    let y = eval(d);
                    let projected = match projects_spheres {
                        true => &mut spheres,
                        false => &mut light,
                    };
                    for (i, coefficient) in projected.iter_mut().enumerate() {
                        let zh = rotated[degree_order(i).0 as usize] * y[i];
                        add_scaled(coefficient, sphere.radiance, zh);
                    }
                    let (e1, e2) = tangents(d);
                    let weight = 2.0 * PI * (1.0 - cos_alpha) / (strata * strata) as f64;
                    for f in stratified(strata, |u, v| {
                        let z = 1.0 - u * (1.0 - cos_alpha);
                        let r = (1.0 - z * z).max(0.0).sqrt();
                        let phi = 2.0 * PI * v;
                        let w = [0, 1, 2]
                            .map(|a| z * d[a] + r * (phi.cos() * e1[a] + phi.sin() * e2[a]));
                        brdf_cos(w)
                    }) {
                        for c in 0..3 {
                            reference[c] += sphere.radiance[c] * f[c] * weight;
                        }
                    }
                }
                for directional in &scene.directional {
                    let d = apply(&rotation, directional.direction);
                    let y = eval(d);
                    let f = brdf_cos(d);
                    for (coefficient, yi) in light.iter_mut().zip(&y) {
                        add_scaled(coefficient, directional.radiance, *yi);
                    }
                    for c in 0..3 {
                        reference[c] += directional.radiance[c] * f[c];
                    }
                }
                if env_count > 0 {
                    let local: Vec<Vec<f64>> = (0..3)
                        .map(|c| {
                            let channel: Vec<f64> =
                                scene.environment.iter().map(|rgb| rgb[c]).collect();
                            interpreter
                                .run(Name::RotateZxzxz, &[channel, angles.to_vec()])
                                .expect("the interpreter runs the IR")
                        })
                        .collect();
                    for (i, coefficient) in light.iter_mut().enumerate().take(env_count) {
                        for c in 0..3 {
                            coefficient[c] += local[c][i];
                        }
                    }
                    let weight = 2.0 * PI / (STRATA * STRATA) as f64;
                    for (w, y) in &hemisphere {
                        let f = brdf_cos(*w);
                        // A map is its own truth: its texels, every band.
                        let radiance = match &map_light {
                            Some((light, back)) => {
                                let world = apply(&transposed(&rotation), *w);
                                light.map.radiance_at(back.apply(world)).map(f64::from)
                            }
                            None => {
                                [0, 1, 2].map(|c| y.iter().zip(&local[c]).map(|(a, b)| a * b).sum())
                            }
                        };
                        for c in 0..3 {
                            reference[c] += radiance[c] * f[c] * weight;
                        }
                    }
                }
                Sample {
                    light,
                    spheres,
                    reflection: eval(reflected)[..count].to_vec(),
                    exponent,
                    reference,
                }
            })
            .collect();
        let k = brackets::zonal_local(kernel, max_bands)
            .into_iter()
            .map(|e| (e.i, e.k, e.value.to_f64()))
            .collect();
        let fixed_lobe = fixed.map(|kernel| {
            (0..max_bands)
                .map(|l| brackets::zonal_coefficient(kernel, l).to_f64() / brackets::y_l0_scale(l))
                .collect()
        });
        Accuracy {
            samples,
            k,
            albedo,
            specular,
            fixed_lobe,
        }
    }

    /// The RMSE of the outgoing radiance at `bands` bands under `window`,
    /// over the sample and the channels, and its ringing over the sample.
    pub fn error(&self, bands: Bands, window: Window) -> BandError {
        let count = coefficient_count(bands.get());
        let weights: Vec<f64> = window.weights(bands.get()).iter().map(to_f64).collect();
        let weight = |i: usize| weights[degree_order(i).0 as usize];
        let sqrt_4pi = brackets::diffuse_from_product().to_f64();
        let mut squares = 0.0;
        let mut negative = 0usize;
        let mut most_negative = 0.0f64;
        for sample in &self.samples {
            let light: Vec<[f64; 3]> = (0..count)
                .map(|i| {
                    let mut l = sample.light[i];
                    add_scaled(&mut l, sample.spheres[i], weight(i));
                    l
                })
                .collect();
            let mut t = vec![[0.0; 3]; count];
            for &(i, k, value) in self.k.iter().filter(|e| e.0 < count && e.1 < count) {
                add_scaled(&mut t[k], light[i], value);
            }
            let lobe = match &self.fixed_lobe {
                Some(k) => k[..bands.get() as usize].to_vec(),
                None => phong_zonal(sample.exponent, bands.get()),
            };
            let mut specular = [0.0; 3];
            for (i, ti) in t.iter().enumerate() {
                let f = weight(i) * lobe[degree_order(i).0 as usize] * sample.reflection[i];
                add_scaled(&mut specular, *ti, f);
            }
            let shaded = [0, 1, 2].map(|c| {
                let diffuse = sqrt_4pi * t[0][c];
                self.albedo[c] / PI * diffuse + self.specular[c] * specular[c]
            });
            squares += (0..3)
                .map(|c| (shaded[c] - sample.reference[c]).powi(2))
                .sum::<f64>();
            let least = shaded.into_iter().fold(f64::INFINITY, f64::min);
            if least < 0.0 {
                negative += 1;
                most_negative = most_negative.min(least);
            }
        }
        let points = self.samples.len();
        BandError {
            bands,
            window,
            rmse: (squares / (3 * points) as f64).sqrt(),
            negative_share: negative as f64 / points as f64,
            most_negative,
        }
    }
}

fn to_f64(value: &num_rational::BigRational) -> f64 {
    num_traits::ToPrimitive::to_f64(value).expect("a window weight is in [0, 1]")
}

/// sum += rgb·scale.
fn add_scaled(sum: &mut [f64; 3], rgb: [f64; 3], scale: f64) {
    for (s, c) in sum.iter_mut().zip(rgb) {
        *s += c * scale;
    }
}

/// Applies f at the centres of `strata` × `strata` cells of [0, 1]².
fn stratified<T>(strata: usize, mut f: impl FnMut(f64, f64) -> T) -> Vec<T> {
    let centre = |a: usize| (a as f64 + 0.5) / strata as f64;
    (0..strata * strata)
        .map(|cell| f(centre(cell / strata), centre(cell % strata)))
        .collect()
}

/// R = Ry(β)·Rz(α) from (cos α, sin α, cos β, sin β), as `rotate_zxzxz` takes it.
fn rotation_matrix([ca, sa, cb, sb]: [f64; 4]) -> [[f64; 3]; 3] {
    [
        [cb * ca, -cb * sa, sb],
        [sa, ca, 0.0],
        [-sb * ca, sb * sa, cb],
    ]
}

fn transposed(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [m[0][i], m[1][i], m[2][i]])
}

fn apply(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    m.map(|row| dot(row, v))
}

/// Legendre P_0..=P_n at x.
fn legendre(n: u32, x: f64) -> Vec<f64> {
    let mut p = vec![1.0, x];
    for l in 1..n as usize {
        let lf = l as f64;
        p.push(((2.0 * lf + 1.0) * x * p[l] - lf * p[l - 1]) / (lf + 1.0));
    }
    p.truncate(n as usize + 1);
    p
}

/// z_l of a unit-radiance spherical cap about +z with cos α = `cos_alpha` (docs/math.md, "Spherical cap").
fn cap_zonal(l: u32, cos_alpha: f64) -> f64 {
    if l == 0 {
        return PI.sqrt() * (1.0 - cos_alpha);
    }
    let p = legendre(l + 1, cos_alpha);
    (PI / f64::from(2 * l + 1)).sqrt() * (p[l as usize - 1] - p[l as usize + 1])
}

/// k_l = √(4π/(2l+1))·z_l = (s+1)·I_l(s) of the normalized Phong lobe
/// (s+1)/(2π)·max(0, cos θ)^s, by I_l = (s−l+2)/(s+l+1)·I_{l−2}.
fn phong_zonal(exponent: f64, bands: u32) -> Vec<f64> {
    let mut integrals: Vec<f64> = Vec::with_capacity(bands as usize);
    for l in 0..bands as usize {
        let value = match l {
            0 => 1.0 / (exponent + 1.0),
            1 => 1.0 / (exponent + 2.0),
            _ => {
                let lf = l as f64;
                (exponent - lf + 2.0) / (exponent + lf + 1.0) * integrals[l - 2]
            }
        };
        integrals.push(value);
    }
    integrals.iter().map(|i| (exponent + 1.0) * i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_matrix_matches_rotate_zxzxz() {
        let bands = 4;
        let mut module = Module::default();
        module.add(methods::eval(bands));
        module.add(methods::rotate_zxzxz(bands));
        let interpreter = Interpreter::new(&module);
        let d = [0.48, -0.6, 0.64];
        let world = interpreter.run(Name::Eval, &[d.to_vec()]).unwrap();
        for normal in fibonacci_sphere(7) {
            let angles = normal_frame_angles_f64(normal);
            let local = interpreter
                .run(Name::RotateZxzxz, &[world.clone(), angles.to_vec()])
                .unwrap();
            let direct = interpreter
                .run(Name::Eval, &[apply(&rotation_matrix(angles), d).to_vec()])
                .unwrap();
            for (a, b) in local.iter().zip(&direct) {
                assert!((a - b).abs() < 1e-12, "{a} vs {b} at {normal:?}");
            }
            let n = apply(&rotation_matrix(angles), normal);
            assert!((n[2] - 1.0).abs() < 1e-12, "n maps to +z");
        }
    }

    #[test]
    fn phong_exponent_one_is_the_clamped_cosine_over_pi() {
        // Â_l/π for l = 0..4: 1, 2/3, 1/4, 0, −1/24.
        let k = phong_zonal(1.0, 5);
        let expected = [1.0, 2.0 / 3.0, 0.25, 0.0, -1.0 / 24.0];
        for (got, want) in k.iter().zip(expected) {
            assert!((got - want).abs() < 1e-15, "{k:?}");
        }
    }

    #[test]
    fn cap_and_phong_zonals_match_closed_forms() {
        // A hemisphere cap (cos α = 0) has z_1 = √(π/3)·(P_0 − P_2)(0) = √(π/3)·1.5.
        assert!((cap_zonal(1, 0.0) - (PI / 3.0).sqrt() * 1.5).abs() < 1e-15);
        // s = 1 is the clamped cosine over π: (s+1)·I_l = Â_l/π.
        let zonal = phong_zonal(1.0, 5);
        for (l, value) in zonal.iter().enumerate() {
            let a = brackets::clamped_cosine_convolution(l as u32).to_f64() / PI;
            assert!((value - a).abs() < 1e-15, "l = {l}: {value} vs {a}");
        }
    }
}
