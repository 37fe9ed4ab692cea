//! The projection L_lm = Σ_texels L_t·Y_lm(ω_t)·Ω_t, its spectrum, and how
//! well the band-limited result reconstructs the map.

use std::f64::consts::PI;

use rayon::prelude::*;
use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::Window;
use crate::error::{Error, Result};
use crate::exact::{coefficient_count, degree_order};

use super::basis::Basis;
use super::map::EnvironmentMap;

/// A rotation of the environment: the probe sees the map turned by it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation([[f64; 3]; 3]);

impl Rotation {
    /// No turn.
    pub const IDENTITY: Rotation = Rotation([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);

    /// `degrees` about `axis` (any non-zero length), counter-clockwise
    /// looking down the axis.
    pub fn axis_angle(axis: [f64; 3], degrees: f64) -> Result<Rotation, String> {
        let length = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if !(length.is_finite() && length > 0.0 && degrees.is_finite()) {
            return Err("a rotation needs a finite non-zero axis and finite degrees".to_string());
        }
        let [x, y, z] = axis.map(|c| c / length);
        let (s, c) = degrees.to_radians().sin_cos();
        let t = 1.0 - c;
        Ok(Rotation([
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]))
    }

    /// A rotation matrix given row by row: orthonormal within 1e-6 (as a
    /// matrix written with 7 digits is) with determinant 1, not a mirror.
    pub fn from_rows(rows: [[f64; 3]; 3]) -> Result<Rotation, String> {
        if rows.iter().flatten().any(|v| !v.is_finite()) {
            return Err("a rotation matrix needs finite entries".to_string());
        }
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        for i in 0..3 {
            for j in 0..3 {
                let expected = if i == j { 1.0 } else { 0.0 };
                if (dot(rows[i], rows[j]) - expected).abs() > 1e-6 {
                    return Err(format!(
                        "the matrix is not a rotation: rows {i} and {j} have the dot product {:e}",
                        dot(rows[i], rows[j])
                    ));
                }
            }
        }
        let [a, b, c] = rows;
        let cross = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        if dot(cross, c) < 0.0 {
            return Err("the matrix is a mirror (determinant −1), not a rotation".to_string());
        }
        Ok(Rotation(rows))
    }

    /// The matrix, row by row.
    pub fn rows(&self) -> [[f64; 3]; 3] {
        self.0
    }

    /// The rotation back.
    pub fn inverse(&self) -> Rotation {
        let m = self.0;
        Rotation([0, 1, 2].map(|i| [m[0][i], m[1][i], m[2][i]]))
    }

    /// `d` turned.
    pub fn apply(&self, d: [f64; 3]) -> [f64; 3] {
        self.0
            .map(|row| row[0] * d[0] + row[1] * d[1] + row[2] * d[2])
    }
}

/// What to project to.
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    /// The probe's band count N: N² coefficients.
    pub bands: Bands,
    /// Scales band l of the coefficients by w_l.
    pub window: Window,
    /// The probe sees the map turned by it.
    pub rotation: Rotation,
}

/// An RGB SH probe projected from a map.
#[derive(Clone, Debug, Serialize)]
pub struct Probe {
    /// Its band count N.
    pub bands: Bands,
    /// L_lm·w_l as [r, g, b], ACN order.
    pub coefficients: Vec<[f64; 3]>,
    /// w_l of the window, per band.
    pub window_weights: Vec<f64>,
    /// Σ_m L_lm² per band l, before the window: the map's spectrum.
    pub energy_per_band: Vec<[f64; 3]>,
    /// ∫ L² over the sphere: what the bands hold of it, and the rest.
    pub map_energy: [f64; 3],
    /// √(∫ (L − L_N)² dω / 4π): the map against the probe's
    /// reconstruction; [`project_without_rmse`] leaves it out.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rmse: Option<[f64; 3]>,
}

/// Checks that every coefficient of a projection of the map at `file` is
/// within f32's range (|c| ≤ f32::MAX, compared exactly), as the shaders
/// take them: a map whose texels sit at the top of that range (an RGBE
/// exponent of 255, an EXR at f32::MAX) projects beyond it, and is refused.
pub fn check_within_f32(coefficients: &[[f64; 3]], file: &std::path::Path) -> Result<()> {
    for (i, c) in coefficients.iter().enumerate() {
        if let Some(ch) =
            (0..3).find(|&ch| !(c[ch].is_finite() && c[ch].abs() <= f64::from(f32::MAX)))
        {
            return Err(Error::usage(format!(
                "environment map {}: coefficient {i} ({}) is {:e}, beyond f32's range",
                file.display(),
                ["r", "g", "b"][ch],
                c[ch]
            )));
        }
    }
    Ok(())
}

/// Projects `map` to SH as `projection` asks, and measures the
/// reconstruction against the map.
pub fn project(map: &EnvironmentMap, projection: &Projection) -> Probe {
    let mut probe = project_without_rmse(map, projection);
    let basis = Basis::new(projection.bands.get());
    probe.rmse = Some(reconstruction_rmse(
        map,
        &basis,
        &probe.coefficients,
        projection.rotation,
    ));
    probe
}

/// [`project`] without the reconstruction's RMSE, which takes a second
/// pass over the texels: what a grid's probes need.
pub fn project_without_rmse(map: &EnvironmentMap, projection: &Projection) -> Probe {
    let bands = projection.bands.get();
    let count = coefficient_count(bands);
    let basis = Basis::new(bands);
    let geometry = map.geometry();
    let texels = map.texels();
    let width = map.width();
    let rotation = projection.rotation;
    // Per row, [Σ L·Y·Ω for each coefficient and channel] then ∫ L².
    let sums = (0..geometry.rows())
        .into_par_iter()
        .fold(
            || vec![0.0; 3 * count + 3],
            |mut sums, row| {
                let mut y = vec![0.0; count];
                geometry.row(row, |column, direction, omega| {
                    let radiance = texels[row * width + column].map(f64::from);
                    basis.eval(rotation.apply(direction), &mut y);
                    let weighted = radiance.map(|c| c * omega);
                    let (coefficients, energy) = sums.split_at_mut(3 * count);
                    for (sum, y) in coefficients.chunks_exact_mut(3).zip(&y) {
                        sum[0] += weighted[0] * y;
                        sum[1] += weighted[1] * y;
                        sum[2] += weighted[2] * y;
                    }
                    for ch in 0..3 {
                        energy[ch] += weighted[ch] * radiance[ch];
                    }
                });
                sums
            },
        )
        .reduce(|| vec![0.0; 3 * count + 3], add);
    let projected: Vec<[f64; 3]> = (0..count)
        .map(|i| [sums[3 * i], sums[3 * i + 1], sums[3 * i + 2]])
        .collect();
    let mut energy_per_band = vec![[0.0; 3]; bands as usize];
    for (i, c) in projected.iter().enumerate() {
        let band = &mut energy_per_band[degree_order(i).0 as usize];
        for ch in 0..3 {
            band[ch] += c[ch] * c[ch];
        }
    }
    let weights: Vec<f64> = projection
        .window
        .weights(bands)
        .iter()
        .map(|w| num_traits::ToPrimitive::to_f64(w).expect("a weight in [0, 1]"))
        .collect();
    let coefficients: Vec<[f64; 3]> = projected
        .iter()
        .enumerate()
        .map(|(i, c)| c.map(|c| c * weights[degree_order(i).0 as usize]))
        .collect();
    Probe {
        bands: projection.bands,
        coefficients,
        window_weights: weights,
        energy_per_band,
        map_energy: [sums[3 * count], sums[3 * count + 1], sums[3 * count + 2]],
        rmse: None,
    }
}

fn add(mut a: Vec<f64>, b: Vec<f64>) -> Vec<f64> {
    for (a, b) in a.iter_mut().zip(b) {
        *a += b;
    }
    a
}

/// The solid-angle-weighted RMS of L − Σ c_i·Y_i over `map`'s texels,
/// per channel, for coefficients made some other way than by [`project`].
pub fn rmse_against(map: &EnvironmentMap, coefficients: &[[f64; 3]]) -> [f64; 3] {
    let bands = crate::exact::band_count(coefficients.len());
    reconstruction_rmse(map, &Basis::new(bands), coefficients, Rotation::IDENTITY)
}

/// The solid-angle-weighted RMS of L − Σ c_i·Y_i over the map's texels.
fn reconstruction_rmse(
    map: &EnvironmentMap,
    basis: &Basis,
    coefficients: &[[f64; 3]],
    rotation: Rotation,
) -> [f64; 3] {
    let geometry = map.geometry();
    let (texels, width) = (map.texels(), map.width());
    let squared = (0..geometry.rows())
        .into_par_iter()
        .fold(
            || vec![0.0; 3],
            |mut squared, row| {
                let mut y = vec![0.0; coefficients.len()];
                geometry.row(row, |column, direction, omega| {
                    basis.eval(rotation.apply(direction), &mut y);
                    let mut value = [0.0; 3];
                    for (c, y) in coefficients.iter().zip(&y) {
                        value[0] += c[0] * y;
                        value[1] += c[1] * y;
                        value[2] += c[2] * y;
                    }
                    let radiance = texels[row * width + column];
                    for ch in 0..3 {
                        let error = f64::from(radiance[ch]) - value[ch];
                        squared[ch] += error * error * omega;
                    }
                });
                squared
            },
        )
        .reduce(|| vec![0.0; 3], add);
    [0, 1, 2].map(|ch| (squared[ch] / (4.0 * PI)).sqrt())
}
