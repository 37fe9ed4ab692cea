//! An f64 reference for the brackets, written apart from `shgen::exact`:
//! spherical harmonics by stable recurrences and integrals by Gauss–Legendre
//! × uniform-φ quadrature. Only the ACN indexing comes from the crate.
//!
//! Directions are unit vectors; the convention is that of docs/math.md (real,
//! orthonormal, Condon–Shortley phase, ACN order).

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use std::f64::consts::PI;

use shgen::exact::{degree_order, index};

/// The real SH Y_0 … Y_{bands²−1} at the unit direction `d`.
///
/// Y_lm = √2·Q_l^m(z)·Re (x+iy)^m and Y_l,−m = √2·Q_l^m(z)·Im (x+iy)^m,
/// with Q_l^m = K_lm·P_l^m / sin^m θ. Q follows the normalised associated
/// Legendre recurrences (stable forward in l), and (x+iy)^m is built by
/// complex multiplication, so no division by sin θ and no cos(mφ) call.
pub fn sh_eval_f64(bands: u32, d: [f64; 3]) -> Vec<f64> {
    let [x, y, z] = d;
    let mut out = vec![0.0; (bands * bands) as usize];
    let mut diagonal = 1.0 / (4.0 * PI).sqrt(); // Q_m^m
    let (mut re, mut im) = (1.0, 0.0); // (x+iy)^m
    for m in 0..bands {
        if m > 0 {
            let mf = f64::from(m);
            diagonal *= -((2.0 * mf + 1.0) / (2.0 * mf)).sqrt();
            (re, im) = (re * x - im * y, re * y + im * x);
        }
        let (mut previous, mut current) = (0.0, diagonal); // Q_{l−1}^m, Q_l^m
        for l in m..bands {
            let mi = m as i32;
            if m == 0 {
                out[index(l, 0)] = current;
            } else {
                out[index(l, mi)] = 2f64.sqrt() * current * re;
                out[index(l, -mi)] = 2f64.sqrt() * current * im;
            }
            let (next_l, mf) = (f64::from(l + 1), f64::from(m));
            let a = ((4.0 * next_l * next_l - 1.0) / (next_l * next_l - mf * mf)).sqrt();
            let b = if l == m {
                0.0
            } else {
                let lf = f64::from(l);
                ((lf * lf - mf * mf) / (4.0 * lf * lf - 1.0)).sqrt()
            };
            (previous, current) = (current, a * (z * current - b * previous));
        }
    }
    out
}

/// The Legendre polynomial P_l(t), by Bonnet's recurrence.
pub fn legendre(l: u32, t: f64) -> f64 {
    let (mut previous, mut current) = (0.0, 1.0);
    for n in 0..l {
        let nf = f64::from(n);
        (previous, current) = (
            current,
            ((2.0 * nf + 1.0) * t * current - nf * previous) / (nf + 1.0),
        );
    }
    current
}

/// Gauss–Legendre (node, weight) pairs on [−1, 1], exact for degree 2·count−1.
pub fn gauss_legendre(count: usize) -> Vec<(f64, f64)> {
    let (n, degree) = (count as f64, count as u32);
    let derivative =
        |t: f64| n * (t * legendre(degree, t) - legendre(degree - 1, t)) / (t * t - 1.0);
    (0..count)
        .map(|i| {
            let mut t = (PI * (i as f64 + 0.75) / (n + 0.5)).cos();
            for _ in 0..100 {
                let step = legendre(degree, t) / derivative(t);
                t -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            (t, 2.0 / ((1.0 - t * t) * derivative(t).powi(2)))
        })
        .collect()
}

/// Weighted directions on the sphere or the upper hemisphere z ≥ 0.
pub struct Quadrature {
    pub nodes: Vec<([f64; 3], f64)>,
}

impl Quadrature {
    /// Exact on the whole sphere for polynomials in x, y, z of total degree ≤ `degree`.
    pub fn sphere(degree: u32) -> Self {
        Self::product(degree, gauss_legendre(degree as usize / 2 + 1))
    }

    /// Exact on z ≥ 0 for polynomials in x, y, z of total degree ≤ `degree`.
    pub fn upper_hemisphere(degree: u32) -> Self {
        let on_unit = gauss_legendre(degree as usize / 2 + 1);
        Self::product(
            degree,
            on_unit
                .into_iter()
                .map(|(t, w)| ((t + 1.0) / 2.0, w / 2.0))
                .collect(),
        )
    }

    /// Exact on the cap z ≥ `lower` for polynomials of total degree ≤ `degree`.
    pub fn cap(degree: u32, lower: f64) -> Self {
        let half = (1.0 - lower) / 2.0;
        let on_unit = gauss_legendre(degree as usize / 2 + 1);
        Self::product(
            degree,
            on_unit
                .into_iter()
                .map(|(t, w)| (lower + (t + 1.0) * half, w * half))
                .collect(),
        )
    }

    /// x^a y^b z^c = ρ^(a+b)·trig·z^c: a uniform rule of degree+1 points in φ
    /// integrates every trig term of order ≤ a+b exactly, and what remains
    /// after it, (1−z²)^((a+b)/2)·z^c, has degree ≤ `degree` in z.
    fn product(degree: u32, z_rule: Vec<(f64, f64)>) -> Self {
        let azimuths = degree as usize + 1;
        let azimuth_weight = 2.0 * PI / azimuths as f64;
        let mut nodes = Vec::with_capacity(z_rule.len() * azimuths);
        for (z, w) in z_rule {
            let rho = (1.0 - z * z).sqrt();
            for a in 0..azimuths {
                let phi = azimuth_weight * a as f64;
                nodes.push(([rho * phi.cos(), rho * phi.sin(), z], w * azimuth_weight));
            }
        }
        Quadrature { nodes }
    }

    pub fn integrate(&self, f: impl Fn([f64; 3]) -> f64) -> f64 {
        self.nodes.iter().map(|&(d, w)| w * f(d)).sum()
    }

    /// ∫ f·Y_i dω over this domain, for i below bands².
    pub fn project(&self, bands: u32, f: impl Fn([f64; 3]) -> f64) -> Vec<f64> {
        let mut out = vec![0.0; (bands * bands) as usize];
        for &(d, w) in &self.nodes {
            let weighted = w * f(d);
            for (o, y) in out.iter_mut().zip(sh_eval_f64(bands, d)) {
                *o += weighted * y;
            }
        }
        out
    }

    /// Y_i at every node, one row per coefficient, each row weighted by `row_weight`.
    fn weighted_rows(
        &self,
        bands: u32,
        row_weight: impl Fn([f64; 3], f64) -> f64,
    ) -> Vec<Vec<f64>> {
        let mut rows = vec![Vec::with_capacity(self.nodes.len()); (bands * bands) as usize];
        for &(d, w) in &self.nodes {
            let weight = row_weight(d, w);
            for (row, y) in rows.iter_mut().zip(sh_eval_f64(bands, d)) {
                row.push(weight * y);
            }
        }
        rows
    }
}

/// ∫ f·Y_i dω (over z ≥ 0 when `hemisphere_only`), exact when f is a
/// polynomial of degree ≤ 2·(bands−1)+1, e.g. L·V·cos⁺ with L, V in `bands` bands.
pub fn project_f64(bands: u32, f: impl Fn([f64; 3]) -> f64, hemisphere_only: bool) -> Vec<f64> {
    let degree = 3 * bands.saturating_sub(1) + 1;
    let quadrature = if hemisphere_only {
        Quadrature::upper_hemisphere(degree)
    } else {
        Quadrature::sphere(degree)
    };
    quadrature.project(bands, f)
}

/// A dense row-major array of reference values.
pub struct Table {
    pub dims: Vec<usize>,
    pub values: Vec<f64>,
}

impl Table {
    pub fn offset(&self, indices: &[usize]) -> usize {
        assert_eq!(indices.len(), self.dims.len(), "index rank");
        indices
            .iter()
            .zip(&self.dims)
            .fold(0, |offset, (&i, &dim)| {
                assert!(i < dim, "index {i} out of {dim}");
                offset * dim + i
            })
    }

    pub fn get(&self, indices: &[usize]) -> f64 {
        self.values[self.offset(indices)]
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Γ_ijk = ∫ Y_i Y_j Y_k dω for i, j, k below bands², dims [n, n, n].
///
/// Each sorted triple i ≤ j ≤ k is summed once over the nodes and copied to
/// its permutations.
pub fn gaunt_f64(bands: u32) -> Table {
    let n = (bands * bands) as usize;
    let quadrature = Quadrature::sphere(3 * bands.saturating_sub(1));
    let plain = quadrature.weighted_rows(bands, |_, _| 1.0);
    let weighted = quadrature.weighted_rows(bands, |_, w| w);
    let mut table = Table {
        dims: vec![n; 3],
        values: vec![0.0; n * n * n],
    };
    let mut pair = vec![0.0; quadrature.nodes.len()];
    for (i, weighted_i) in weighted.iter().enumerate() {
        for j in i..n {
            for (p, (a, b)) in pair.iter_mut().zip(weighted_i.iter().zip(&plain[j])) {
                *p = a * b;
            }
            for (k, plain_k) in plain.iter().enumerate().skip(j) {
                let value = dot(&pair, plain_k);
                for [a, b, c] in [
                    [i, j, k],
                    [i, k, j],
                    [j, i, k],
                    [j, k, i],
                    [k, i, j],
                    [k, j, i],
                ] {
                    let offset = table.offset(&[a, b, c]);
                    table.values[offset] = value;
                }
            }
        }
    }
    table
}

/// K_ik = ∫_{z≥0} Y_i Y_k z dω for i, k below bands², dims [n, n].
pub fn cos_local_f64(bands: u32) -> Table {
    zonal_local_f64(bands, 0.0, 1, |z| z)
}

/// ∫_{z ≥ lower} Y_i Y_k f(z) dω for i, k below bands², dims [n, n], for f
/// a polynomial of degree ≤ `f_degree` on the cap.
pub fn zonal_local_f64(bands: u32, lower: f64, f_degree: u32, f: impl Fn(f64) -> f64) -> Table {
    let n = (bands * bands) as usize;
    let quadrature = Quadrature::cap(2 * bands.saturating_sub(1) + f_degree, lower);
    let plain = quadrature.weighted_rows(bands, |_, _| 1.0);
    let weighted = quadrature.weighted_rows(bands, |d, w| w * f(d[2]));
    let values = (0..n)
        .flat_map(|i| {
            (0..n)
                .map(|k| dot(&weighted[i], &plain[k]))
                .collect::<Vec<_>>()
        })
        .collect();
    Table {
        dims: vec![n, n],
        values,
    }
}

/// z_l = 2π ∫₀¹ Y_l0(t)·t dt, the zonal coefficients of the clamped cosine.
pub fn cos_zonal_f64(l: u32) -> f64 {
    let rule = gauss_legendre(l as usize / 2 + 2);
    let integral: f64 = rule
        .into_iter()
        .map(|(s, w)| {
            let t = (s + 1.0) / 2.0;
            let direction = [(1.0 - t * t).sqrt(), 0.0, t];
            w / 2.0 * sh_eval_f64(l + 1, direction)[index(l, 0)] * t
        })
        .sum();
    2.0 * PI * integral
}

/// Â_l = √(4π/(2l+1))·z_l, the convolution factor of the clamped cosine.
pub fn cos_convolution_f64(l: u32) -> f64 {
    (4.0 * PI / f64::from(2 * l + 1)).sqrt() * cos_zonal_f64(l)
}

/// Γ_ijk·Â_{l_j} where l_j < cosine_bands, else 0 (the Eq. 10 bracket), dims [n, n, n].
pub fn cos_zh_f64(bands: u32, cosine_bands: u32) -> Table {
    let mut table = gaunt_f64(bands);
    let n = (bands * bands) as usize;
    let factors: Vec<f64> = (0..n)
        .map(|j| {
            let l = degree_order(j).0;
            if l < cosine_bands {
                cos_convolution_f64(l)
            } else {
                0.0
            }
        })
        .collect();
    for (offset, value) in table.values.iter_mut().enumerate() {
        *value *= factors[offset / n % n];
    }
    table
}

/// Gauss–Legendre (node, weight) pairs mapped from [−1, 1] to [a, b].
fn gauss_on(rule: &[(f64, f64)], a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
    let (middle, half) = ((a + b) / 2.0, (b - a) / 2.0);
    rule.iter()
        .map(move |&(t, w)| (middle + half * t, half * w))
}

/// Y_l0(t) = √((2l+1)/4π)·P_l(t).
fn zonal_harmonic(l: u32, t: f64) -> f64 {
    (f64::from(2 * l + 1) / (4.0 * PI)).sqrt() * legendre(l, t)
}

/// z_l, l < bands, of the indicator of the cap of half-angle `alpha` about
/// +z: 2π ∫₀^α Y_l0(cos θ)·sin θ dθ, by Gauss–Legendre in θ (the integrand
/// is smooth in θ, so small caps keep their relative accuracy).
pub fn cap_zonal_f64(bands: u32, alpha: f64) -> Vec<f64> {
    let rule = gauss_legendre(40);
    (0..bands)
        .map(|l| {
            2.0 * PI
                * gauss_on(&rule, 0.0, alpha)
                    .map(|(theta, w)| w * zonal_harmonic(l, theta.cos()) * theta.sin())
                    .sum::<f64>()
        })
        .collect()
}

/// z_l, l < bands, of the normalized Phong lobe (s+1)/(2π)·max(0, cos θ)^s
/// about +z: (s+1)·∫₀¹ t^s·Y_l0(t) dt, by 20-point Gauss–Legendre panels
/// graded dyadically towards t = 0 (where t^s is not smooth for fractional s)
/// and towards t = 1 (where the lobe of a large s lives, within 1/s).
pub fn phong_zonal_f64(bands: u32, s: f64) -> Vec<f64> {
    let rule = gauss_legendre(20);
    // Panels in u = 1 − t for t ≥ ½, in t below, so that neither loses digits.
    let dyadic: Vec<f64> = (1..50).map(|k| 0.5f64.powi(k)).chain([0.0]).collect();
    let mut pieces: Vec<(f64, f64, bool)> = Vec::new();
    for pair in dyadic.windows(2) {
        pieces.push((pair[1], pair[0], false)); // t in [2^-(k+1), 2^-k]
        pieces.push((pair[1], pair[0], true)); // u in the same range
    }
    (0..bands)
        .map(|l| {
            let integral: f64 = pieces
                .iter()
                .flat_map(|&(a, b, near_one)| {
                    gauss_on(&rule, a, b).map(move |(x, w)| {
                        let (t, power) = if near_one {
                            (1.0 - x, (s * (-x).ln_1p()).exp())
                        } else {
                            (x, x.powf(s))
                        };
                        w * power * zonal_harmonic(l, t)
                    })
                })
                .sum();
            (s + 1.0) * integral
        })
        .collect()
}

/// Coefficients of Σ_l z_l·Y_l0(d·ω), the zonal z rotated to the axis d,
/// projected by quadrature over the sphere.
pub fn rotated_zonal_f64(z: &[f64], d: [f64; 3]) -> Vec<f64> {
    let bands = z.len() as u32;
    let value = |w: [f64; 3]| {
        let t = d[0] * w[0] + d[1] * w[1] + d[2] * w[2];
        (0..bands)
            .map(|l| z[l as usize] * zonal_harmonic(l, t))
            .sum::<f64>()
    };
    Quadrature::sphere(2 * bands.saturating_sub(1)).project(bands, value)
}

/// Σ_i c_i·Y_i(d).
pub fn sh_value_f64(coefficients: &[f64], d: [f64; 3]) -> f64 {
    let bands = (coefficients.len() as f64).sqrt() as u32;
    dot(&sh_eval_f64(bands, d), coefficients)
}

/// Exact on the hemisphere n·ω ≥ 0 for polynomials of degree ≤ `degree`:
/// the upper-hemisphere rule carried by a rotation that takes +z to n.
pub fn hemisphere_about(n: [f64; 3], degree: u32) -> Quadrature {
    let helper = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let along = dot(&helper, &n);
    let t1 = normalised([
        helper[0] - along * n[0],
        helper[1] - along * n[1],
        helper[2] - along * n[2],
    ]);
    let t2 = [
        n[1] * t1[2] - n[2] * t1[1],
        n[2] * t1[0] - n[0] * t1[2],
        n[0] * t1[1] - n[1] * t1[0],
    ];
    let local = Quadrature::upper_hemisphere(degree);
    Quadrature {
        nodes: local
            .nodes
            .into_iter()
            .map(|([x, y, z], w)| {
                let d = [0, 1, 2].map(|i| x * t1[i] + y * t2[i] + z * n[i]);
                (d, w)
            })
            .collect(),
    }
}

pub fn normalised(v: [f64; 3]) -> [f64; 3] {
    let r = dot(&v, &v).sqrt();
    v.map(|c| c / r)
}
