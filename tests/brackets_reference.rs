//! The exact brackets against an independent f64 reference (quadrature of
//! recurrence-evaluated SH), value by value and zero by zero.

use crate::reference;

use std::collections::HashMap;
use std::f64::consts::PI;

use proptest::prelude::*;
use reference::{
    Quadrature, Table, cos_convolution_f64, cos_local_f64, cos_zh_f64, cos_zonal_f64, gaunt_f64,
    legendre, project_f64, sh_eval_f64, zonal_local_f64,
};
use shgen::brackets::{self, Bracket, ZonalKernel};
use shgen::exact::{Radical, index};

/// Largest |exact − reference| accepted.
const TOLERANCE: f64 = 1e-12;
/// Reference values at or below this count as zero. Quadrature error is
/// ~1e-15 and the smallest non-zero bracket up to 9 bands is ~4e-5; every
/// reference value must lie outside the gap (ZERO_GAP), so the threshold
/// decides nothing borderline.
const REFERENCE_ZERO: f64 = 1e-10;
const ZERO_GAP: (f64, f64) = (1e-13, 1e-6);

const MAX_BANDS: u32 = 9;

/// Every listed entry of `bracket` matches `reference`, is non-zero there, and
/// comes in strictly ascending index order; every non-zero of `reference` is
/// listed. Returns the number of entries.
fn assert_matches_reference(
    bracket: Bracket,
    bands: u32,
    names: &[&str],
    reference: &Table,
) -> usize {
    assert_lists_reference(bracket, None, bands, names, reference)
}

/// [`assert_matches_reference`] for `bracket` of the zonal function `zonal`.
fn assert_lists_reference(
    bracket: Bracket,
    zonal: Option<ZonalKernel>,
    bands: u32,
    names: &[&str],
    reference: &Table,
) -> usize {
    let mut listed = vec![false; reference.values.len()];
    let mut previous: Option<Vec<usize>> = None;
    let entries = brackets::entries(bracket, bands, zonal).unwrap();
    // Correct rounding is slow and most values repeat across permutations.
    let mut rounded: HashMap<&Radical, f64> = HashMap::new();
    for entry in &entries {
        let entry_names: Vec<&str> = entry.indices.iter().map(|&(name, _)| name).collect();
        assert_eq!(entry_names, names, "{bracket:?} index names");
        let indices: Vec<usize> = entry.indices.iter().map(|&(_, i)| i).collect();
        assert!(
            previous.as_ref().is_none_or(|p| *p < indices),
            "{bracket:?} {bands} bands: {indices:?} out of order"
        );
        let offset = reference.offset(&indices);
        let exact = *rounded
            .entry(&entry.value)
            .or_insert_with(|| entry.value.to_f64());
        let wanted = reference.values[offset];
        assert!(
            (exact - wanted).abs() <= TOLERANCE,
            "{bracket:?} {bands} bands {indices:?}: exact {} = {exact}, reference {wanted}",
            entry.value
        );
        assert!(
            wanted.abs() > REFERENCE_ZERO,
            "{bracket:?} {bands} bands {indices:?}: listed but reference {wanted}"
        );
        listed[offset] = true;
        previous = Some(indices);
    }
    for (offset, (&value, &is_listed)) in reference.values.iter().zip(&listed).enumerate() {
        assert!(
            is_listed || value.abs() <= REFERENCE_ZERO,
            "{bracket:?} {bands} bands: flat index {offset} (dims {:?}) missing, reference {value}",
            reference.dims
        );
        assert!(
            value.abs() < ZERO_GAP.0 || value.abs() > ZERO_GAP.1,
            "{bracket:?} {bands} bands: reference {value} at flat index {offset} is near the zero threshold"
        );
    }
    entries.len()
}

fn zonal_table(bands: u32) -> Table {
    Table {
        dims: vec![bands as usize],
        values: (0..bands).map(cos_zonal_f64).collect(),
    }
}

/// Non-zeros of Γ and K at bands 1..=9: the counts of docs/math.md, with 1 for one band.
const GAUNT_COUNTS: [usize; 9] = [1, 10, 83, 353, 1158, 2907, 6460, 12868, 23621];
const COSINE_MATRIX_COUNTS: [usize; 9] = [1, 6, 19, 42, 77, 126, 191, 274, 377];

#[test]
fn gaunt_matches_reference() {
    for (bands, count) in (1..=MAX_BANDS).zip(GAUNT_COUNTS) {
        let listed =
            assert_matches_reference(Bracket::Gaunt, bands, &["i", "j", "k"], &gaunt_f64(bands));
        assert_eq!(listed, count, "Γ at {bands} bands");
    }
}

#[test]
fn cosine_matrix_matches_reference() {
    for (bands, count) in (1..=MAX_BANDS).zip(COSINE_MATRIX_COUNTS) {
        let listed =
            assert_matches_reference(Bracket::CosLocal, bands, &["i", "k"], &cos_local_f64(bands));
        assert_eq!(listed, count, "K at {bands} bands");
    }
}

#[test]
fn zh_brackets_match_reference() {
    for bands in 1..=MAX_BANDS {
        assert_matches_reference(
            Bracket::CosZh,
            bands,
            &["i", "j", "k"],
            &cos_zh_f64(bands, bands),
        );
    }
}

#[test]
fn zh_brackets_below_three_bands_match_reference() {
    for bands in 1..=MAX_BANDS {
        assert_matches_reference(
            Bracket::CosZh3,
            bands,
            &["i", "j", "k"],
            &cos_zh_f64(bands, 3),
        );
    }
}

#[test]
fn zonal_coefficients_match_reference() {
    for bands in 1..=MAX_BANDS {
        assert_matches_reference(Bracket::CosZonal, bands, &["l"], &zonal_table(bands));
    }
}

#[test]
fn convolution_factors_match_reference() {
    for l in 0..16 {
        let exact = brackets::clamped_cosine_convolution(l).to_f64();
        assert!(
            (exact - cos_convolution_f64(l)).abs() <= TOLERANCE,
            "Â_{l} = {exact}"
        );
    }
}

#[test]
fn reference_cosine_matrix_at_three_bands_matches_the_documented_values() {
    let expected: &[((usize, usize), f64)] = &[
        ((0, 0), 0.25),
        ((0, 2), 0.2886751),
        ((2, 0), 0.2886751),
        ((0, 6), 0.1397542),
        ((6, 0), 0.1397542),
        ((1, 1), 0.1875),
        ((3, 3), 0.1875),
        ((1, 5), 0.2236068),
        ((5, 1), 0.2236068),
        ((3, 7), 0.2236068),
        ((7, 3), 0.2236068),
        ((2, 2), 0.375),
        ((2, 6), 0.2581989),
        ((6, 2), 0.2581989),
        ((4, 4), 0.15625),
        ((8, 8), 0.15625),
        ((5, 5), 0.3125),
        ((7, 7), 0.3125),
        ((6, 6), 0.3125),
    ];
    let k = cos_local_f64(3);
    for i in 0..9 {
        for j in 0..9 {
            let wanted = expected
                .iter()
                .find(|(at, _)| *at == (i, j))
                .map_or(0.0, |&(_, v)| v);
            assert!(
                (k.get(&[i, j]) - wanted).abs() < 5e-8,
                "K{i},{j} = {}",
                k.get(&[i, j])
            );
        }
    }
}

#[test]
fn reference_zonal_coefficients_match_the_documented_values() {
    let expected = [
        0.886227, 1.023327, 0.495416, 0.0, -0.110778, 0.0, 0.049927, 0.0, -0.028547,
    ];
    for (l, wanted) in (0..).zip(expected) {
        assert!(
            (cos_zonal_f64(l) - wanted).abs() < 5e-7,
            "z_{l} = {}",
            cos_zonal_f64(l)
        );
    }
}

/// Â_l against the closed form of docs/math.md for the clamped cosine.
#[test]
fn reference_convolution_factors_follow_the_closed_form() {
    for l in 0..16u32 {
        let closed = match l {
            0 => PI,
            1 => 2.0 * PI / 3.0,
            _ if l % 2 == 1 => 0.0,
            _ => {
                let half = l / 2;
                let central = (1..=half).fold(1.0, |c, n| c * f64::from(half + n) / f64::from(n)); // C(l, l/2)
                let sign = if half % 2 == 1 { 1.0 } else { -1.0 };
                2.0 * PI * sign / f64::from((l + 2) * (l - 1)) * central / 2f64.powi(l as i32)
            }
        };
        assert!(
            (cos_convolution_f64(l) - closed).abs() < 1e-14,
            "Â_{l} = {}",
            cos_convolution_f64(l)
        );
    }
}

#[test]
fn sh_matches_the_documented_values_check_values() {
    let d = [0.48, -0.6, 0.64];
    let [x, y, z] = d;
    let wanted = [
        0.2820948,
        -0.4886025 * y,
        0.4886025 * z,
        -0.4886025 * x,
        1.0925484 * x * y,
        -1.0925484 * y * z,
        0.3153916 * (3.0 * z * z - 1.0),
        -1.0925484 * x * z,
        0.5462742 * (x * x - y * y),
    ];
    for (i, (got, want)) in sh_eval_f64(3, d).into_iter().zip(wanted).enumerate() {
        assert!((got - want).abs() < 5e-7, "Y_{i} = {got}, want {want}");
    }
}

/// ∫ Y_i Y_j dω = δ_ij at 16 bands: tests the recurrence and the quadrature at once.
#[test]
fn reference_sh_is_orthonormal_to_sixteen_bands() {
    let bands = 16;
    let quadrature = Quadrature::sphere(2 * (bands - 1));
    let values: Vec<(Vec<f64>, f64)> = quadrature
        .nodes
        .iter()
        .map(|&(d, w)| (sh_eval_f64(bands, d), w))
        .collect();
    let n = (bands * bands) as usize;
    for i in 0..n {
        for j in i..n {
            let gram: f64 = values.iter().map(|(y, w)| w * y[i] * y[j]).sum();
            let wanted = if i == j { 1.0 } else { 0.0 };
            assert!((gram - wanted).abs() < 1e-13, "<Y_{i}, Y_{j}> = {gram}");
        }
    }
}

/// The projection of L·cos⁺ over the hemisphere is K·L (Eq. 11), with the exact K.
#[test]
fn projection_of_radiance_times_cosine_is_the_exact_cosine_matrix() {
    let bands = 5;
    let n = (bands * bands) as usize;
    let radiance: Vec<f64> = (0..n)
        .map(|i| ((i * 7 + 3) % 11) as f64 / 11.0 - 0.4)
        .collect();
    let projected = project_f64(
        bands,
        |d| {
            d[2] * sh_eval_f64(bands, d)
                .iter()
                .zip(&radiance)
                .map(|(y, l)| y * l)
                .sum::<f64>()
        },
        true,
    );
    let mut via_matrix = vec![0.0; n];
    for e in brackets::clamped_cosine_local(bands) {
        via_matrix[e.k] += e.value.to_f64() * radiance[e.i];
    }
    for (k, (p, m)) in projected.iter().zip(&via_matrix).enumerate() {
        assert!((p - m).abs() < 1e-13, "T_{k}: projected {p}, K·L {m}");
    }
    // Over the whole sphere, projecting an SH function returns it.
    let round_trip = project_f64(
        bands,
        |d| {
            sh_eval_f64(bands, d)
                .iter()
                .zip(&radiance)
                .map(|(y, l)| y * l)
                .sum()
        },
        false,
    );
    for (r, l) in round_trip.iter().zip(&radiance) {
        assert!((r - l).abs() < 1e-13, "round trip {r} vs {l}");
    }
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let norm = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    (norm > 1e-3).then(|| v.map(|c| c / norm))
}

proptest! {
    /// Addition theorem: Σ_m Y_lm(a)·Y_lm(b) = (2l+1)/(4π)·P_l(a·b).
    #[test]
    fn sh_satisfies_the_addition_theorem(
        a in prop::array::uniform3(-1.0f64..1.0),
        b in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let (Some(a), Some(b)) = (unit(a), unit(b)) else { return Ok(()) };
        let bands = 16;
        let (ya, yb) = (sh_eval_f64(bands, a), sh_eval_f64(bands, b));
        let cosine = a.iter().zip(&b).map(|(p, q)| p * q).sum::<f64>().clamp(-1.0, 1.0);
        for l in 0..bands {
            let sum: f64 = (-(l as i32)..=l as i32).map(|m| ya[index(l, m)] * yb[index(l, m)]).sum();
            let wanted = f64::from(2 * l + 1) / (4.0 * PI) * legendre(l, cosine);
            prop_assert!((sum - wanted).abs() < 1e-13, "l = {}: {} vs {}", l, sum, wanted);
        }
    }
}

#[test]
fn zonal_matrices_match_an_independent_quadrature() {
    // (spec, lower end of the cap, degree of f there, f).
    type F = fn(f64) -> f64;
    let kernels: [(&str, f64, u32, F); 11] = [
        ("cos", 0.0, 1, |z| z),
        ("cos-pow:0", 0.0, 0, |_| 1.0),
        ("cos-pow:2", 0.0, 2, |z| z * z),
        ("phong:8", 0.0, 8, |z| 9.0 / (2.0 * PI) * z.powi(8)),
        ("cap:0", 0.0, 0, |_| 1.0),
        ("cap:-1/3", -1.0 / 3.0, 0, |_| 1.0),
        ("cos-cap:1/2", 0.5, 1, |z| z),
        ("cos-cap:0.25", 0.25, 1, |z| z),
        ("wrap:0", 0.0, 1, |z| z),
        ("wrap:1/2", -0.5, 1, |z| (z + 0.5) / 2.25),
        ("wrap:1", -1.0, 1, |z| (z + 1.0) / 4.0),
    ];
    for (spec, lower, degree, f) in kernels {
        let kernel = ZonalKernel::parse(spec).unwrap();
        for bands in [3, 6, 9] {
            let reference = zonal_local_f64(bands, lower, degree, f);
            assert_lists_reference(Bracket::Zonal, Some(kernel), bands, &["i", "k"], &reference);
        }
    }
    // zh: f = Σ f_l·Y_l0 from a file, over the whole sphere.
    let coefficients = [0.9, -0.4, 0.7, 0.0, 0.25, -0.125];
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lobe.json");
    std::fs::write(&file, serde_json::to_string(&coefficients).unwrap()).unwrap();
    let kernel = ZonalKernel::parse(&format!("zh:{}", file.display())).unwrap();
    let f = move |z: f64| -> f64 {
        coefficients
            .iter()
            .enumerate()
            .map(|(l, c)| c * ((2 * l + 1) as f64 / (4.0 * PI)).sqrt() * legendre(l as u32, z))
            .sum()
    };
    for bands in [3, 6, 9] {
        let reference = zonal_local_f64(bands, -1.0, coefficients.len() as u32 - 1, f);
        assert_lists_reference(Bracket::Zonal, Some(kernel), bands, &["i", "k"], &reference);
    }
    // hg: the Henyey–Greenstein lobe itself, not its series. It is not a
    // polynomial, so the rule's degree is high: Gauss–Legendre's error falls
    // as ρ^(−2n) with ρ ≥ 1.11 for |g| ≤ 9/10 (the pole at z = (1 + g²)/2g).
    // Cornette–Shanks is 3(1 + z²)/(2(2 + g²)) times it.
    let hg = |g: f64, z: f64| (1.0 - g * g) / (4.0 * PI * (1.0 + g * g - 2.0 * g * z).powf(1.5));
    for (spec, g, degree, cornette_shanks) in [
        ("hg:1/2", 0.5, 80, false),
        ("hg:-3/4", -0.75, 160, false),
        ("hg:9/10", 0.9, 400, false),
        ("cornette-shanks:1/2", 0.5, 80, true),
        ("cornette-shanks:-9/10", -0.9, 400, true),
    ] {
        let kernel = ZonalKernel::parse(spec).unwrap();
        let f = move |z: f64| {
            let scale = if cornette_shanks {
                3.0 * (1.0 + z * z) / (2.0 * (2.0 + g * g))
            } else {
                1.0
            };
            scale * hg(g, z)
        };
        for bands in [3, 6, 9] {
            let reference = zonal_local_f64(bands, -1.0, degree, f);
            assert_lists_reference(Bracket::Zonal, Some(kernel), bands, &["i", "k"], &reference);
        }
    }
    // cos is Eq. 11's K, entry for entry.
    for bands in [3, 6, 9] {
        assert_eq!(
            brackets::entries(Bracket::Zonal, bands, ZonalKernel::parse("cos").ok()).unwrap(),
            brackets::entries(Bracket::CosLocal, bands, None).unwrap()
        );
    }
}

/// K^f_ik = ∫ Y_i Y_k f dω for a zonal f given by its angle θ from +z, by
/// composite Gauss–Legendre in θ (not z, in which the sharp lobes and
/// GGX's 1/√(1 + z) are hard), on panels graded from width `h` at θ = 0,
/// times 4N equally spaced azimuths, exact for the products' cos mφ.
fn theta_local_f64(bands: u32, h: f64, f: impl Fn(f64) -> f64) -> Table {
    let n = (bands * bands) as usize;
    let rule = reference::gauss_legendre(24);
    let mut edges = vec![0.0];
    let mut edge = h.min(PI);
    while edge < PI {
        edges.push(edge);
        edge *= 1.5;
    }
    edges.push(PI);
    let azimuths = 4 * bands as usize;
    let mut values = vec![0.0; n * n];
    for panel in edges.windows(2) {
        let (centre, half) = ((panel[0] + panel[1]) / 2.0, (panel[1] - panel[0]) / 2.0);
        for &(t, w) in &rule {
            let theta = centre + half * t;
            let weight = half * w * theta.sin() * f(theta) * 2.0 * PI / azimuths as f64;
            for a in 0..azimuths {
                let phi = 2.0 * PI * (a as f64 + 0.5) / azimuths as f64;
                let d = [
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                ];
                let y = sh_eval_f64(bands, d);
                for i in 0..n {
                    for k in 0..n {
                        values[i * n + k] += weight * y[i] * y[k];
                    }
                }
            }
        }
    }
    Table {
        dims: vec![n, n],
        values,
    }
}

/// The lobes of issue 39's hard cases: GGX down to α = 10⁻³ (narrower than
/// any band limit), the Schlick phase function and Henyey–Greenstein to
/// |g| = 99/100, against the θ rule above at 3, 6 and 9 bands.
#[test]
fn sharp_lobes_match_a_quadrature_in_theta() {
    let ggx = |alpha: f64| {
        move |theta: f64| {
            // D(cos(θ/2))/(4cos(θ/2)), with 1 − cos²(θ/2) = sin²(θ/2) kept exact.
            let (s, c) = (theta / 2.0).sin_cos();
            let a2 = alpha * alpha;
            let denominator = a2 + (1.0 - a2) * s * s;
            a2 / (PI * denominator * denominator) / (4.0 * c)
        }
    };
    let schlick = |k: f64| {
        move |theta: f64| {
            let s = (theta / 2.0).sin();
            // 1 − k·cos θ = (1 − k) + 2k·sin²(θ/2).
            let base = (1.0 - k) + 2.0 * k * s * s;
            (1.0 - k * k) / (4.0 * PI * base * base)
        }
    };
    let hg = |g: f64| {
        move |theta: f64| {
            let s = (theta / 2.0).sin();
            // 1 + g² − 2g·cos θ = (1 − g)² + 4g·sin²(θ/2).
            let base = (1.0 - g) * (1.0 - g) + 4.0 * g * s * s;
            (1.0 - g * g) / (4.0 * PI * base.powf(1.5))
        }
    };
    type Lobe = Box<dyn Fn(f64) -> f64>;
    let lobes: Vec<(&str, f64, Lobe)> = vec![
        ("ggx:1/1000", 1e-3, Box::new(ggx(1e-3))),
        ("ggx:1/20", 0.05, Box::new(ggx(0.05))),
        ("ggx:0.2", 0.2, Box::new(ggx(0.2))),
        ("ggx:1/2", 0.5, Box::new(ggx(0.5))),
        ("ggx:1", 1.0, Box::new(ggx(1.0))),
        ("schlick:0", 1.0, Box::new(schlick(0.0))),
        ("schlick:1/2", 0.5, Box::new(schlick(0.5))),
        ("schlick:99/100", 0.1, Box::new(schlick(0.99))),
        ("schlick:-99/100", 0.1, Box::new(schlick(-0.99))),
        ("hg:99/100", 0.01, Box::new(hg(0.99))),
        ("hg:-99/100", 0.01, Box::new(hg(-0.99))),
    ];
    for (spec, h, f) in &lobes {
        let kernel = ZonalKernel::parse(spec).unwrap();
        for bands in [3, 6, 9] {
            // A backward lobe peaks at θ = π: the rule grades from 0, so
            // mirror it (z → −z) and its entries by (−1)^(l_i + l_k).
            let backward = spec.contains(":-");
            let reference = if backward {
                let mut table = theta_local_f64(bands, *h, |t| f(PI - t));
                let n = (bands * bands) as usize;
                for i in 0..n {
                    for k in 0..n {
                        let parity =
                            shgen::exact::degree_order(i).0 + shgen::exact::degree_order(k).0;
                        if parity % 2 == 1 {
                            table.values[i * n + k] = -table.values[i * n + k];
                        }
                    }
                }
                table
            } else {
                theta_local_f64(bands, *h, f)
            };
            // Every entry, listed or not: a lobe this narrow has entries
            // far below any zero threshold (∫Y²f ~ α² at 10⁻⁶ for ggx:1/1000).
            let n = (bands * bands) as usize;
            let mut listed = vec![0.0; n * n];
            for entry in brackets::entries(Bracket::Zonal, bands, Some(kernel)).unwrap() {
                let (i, k) = (entry.indices[0].1, entry.indices[1].1);
                listed[i * n + k] = entry.value.to_f64();
            }
            for (offset, (got, wanted)) in listed.iter().zip(&reference.values).enumerate() {
                assert!(
                    (got - wanted).abs() <= TOLERANCE,
                    "{spec} at {bands} bands, entry ({}, {}): {got} against {wanted}",
                    offset / n,
                    offset % n
                );
            }
        }
    }
}
