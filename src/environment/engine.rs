//! Probes as engines store them. Each layout is exact factors on shgen's
//! coefficients: its order, its phase, its normalisation, its pre-scaling
//! and its axes, derived from shgen's exact harmonics and the monomials
//! the engine's shader multiplies (README, "Probes as engines store them").
//! A layout is encoded in f64 and rounded to f32 once; it is decoded by
//! back-substitution, so that a layout that only reorders and negates
//! gives back the same bits.

use std::collections::HashMap;

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::error::{Error, Result};
use crate::exact::{Harmonic, Polynomial, Radical, coefficient_count, degree_order};

crate::vocabulary::vocabulary! {
    "probe layout";
    /// How an engine stores an RGB SH probe.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum EngineLayout {
        /// shgen's: ACN order, the Condon–Shortley phase, plain radiance
        /// coefficients, right-handed with +y up; any band count.
        Shgen = "shgen",
        /// Filament's `iblSH` (1 to 3 bands): pre-scaled, so that Σ
        /// iblSH[i]·p_i(n) is E(n)/π.
        Filament = "filament",
        /// three.js's `LightProbe.sh.coefficients` (9): plain, without
        /// the Condon–Shortley phase; its shader gives E(n).
        Threejs = "threejs",
        /// Unity's `unity_SHAr` to `unity_SHC` (seven float4s): Filament's
        /// values with z negated (left-handed) and packed for ShadeSH9,
        /// which gives E(n)/π.
        Unity = "unity",
        /// Godot's `sh[9]` of a LightmapGI capture: three.js's values
        /// over π; its shader gives E(n)/π.
        Godot = "godot",
    }
}

/// One float a layout stores: Σ factor·L_index of one channel, or 1.
#[derive(Clone, Debug)]
enum Float {
    Sum {
        channel: usize,
        terms: Vec<(Radical, usize)>,
    },
    One,
}

/// The monomials engines multiply their first 9 coefficients by: 1, y, z,
/// x, xy, yz, 3z² − 1, xz, x² − y², as (exponents of x, y, z, coefficient).
const ENGINE_MONOMIALS: [&[([u32; 3], i64)]; 9] = [
    &[([0, 0, 0], 1)],
    &[([0, 1, 0], 1)],
    &[([0, 0, 1], 1)],
    &[([1, 0, 0], 1)],
    &[([1, 1, 0], 1)],
    &[([0, 1, 1], 1)],
    &[([0, 0, 2], 3), ([0, 0, 0], -1)],
    &[([1, 0, 1], 1)],
    &[([2, 0, 0], 1), ([0, 2, 0], -1)],
];

/// c_i with Y_i = c_i·p_i on the sphere, p_i the engines' monomial of
/// coefficient i < 9: shgen's exact normalisation times the integer ratio
/// of its polynomial to p_i.
fn engine_constant(i: usize) -> Radical {
    let (l, m) = degree_order(i);
    let harmonic = Harmonic::new(l, m);
    let polynomial = harmonic.polynomial();
    let mut monomial = Polynomial::default();
    for &(exponents, c) in ENGINE_MONOMIALS[i] {
        monomial.add_term(exponents, BigInt::from(c));
    }
    let (exponents, c) = monomial.terms().next().expect("a monomial has a term");
    let shgen = polynomial
        .terms()
        .find(|(e, _)| *e == exponents)
        .map(|(_, c)| c.clone())
        .unwrap_or_default();
    let ratio = BigRational::new(shgen, c.clone());
    debug_assert!(
        monomial
            .terms()
            .all(|(e, c)| polynomial.terms().any(|(f, d)| f == e
                && BigRational::from(d.clone()) == &ratio * BigRational::from(c.clone()))),
        "Y_{i} is a multiple of its engine monomial"
    );
    harmonic.normalisation().mul(&Radical::from_rational(ratio))
}

/// Â_l, the clamped cosine's zonal factor of band l < 3: π, 2π/3, π/4.
fn cosine_factor(l: u32) -> Radical {
    let rational = |n: i64, d: i64| Radical::from_rational(BigRational::new(n.into(), d.into()));
    let q = match l {
        0 => rational(1, 1),
        1 => rational(2, 3),
        _ => rational(1, 4),
    };
    q.mul(&Radical::pi_power(2))
}

/// The sign that negating z gives coefficient i (Unity's left-handed axes).
fn z_mirror(i: usize) -> Radical {
    let (l, m) = degree_order(i);
    let odd = (l - m.unsigned_abs()) % 2 == 1;
    Radical::from_integer(if odd { -1 } else { 1 })
}

impl EngineLayout {
    /// The most bands the layout holds.
    pub fn max_bands(self) -> u32 {
        match self {
            EngineLayout::Shgen => 16,
            _ => 3,
        }
    }

    /// Refuses a probe of more bands than the layout holds.
    pub fn check_bands(self, bands: u32) -> Result<()> {
        if bands > self.max_bands() {
            return Err(Error::usage(format!(
                "layout {self} holds at most {} bands, the probe has {bands}",
                self.max_bands()
            )));
        }
        Ok(())
    }

    /// The bands a layout's values hold, from its row count.
    fn bands_of_rows(self, rows: usize) -> Option<u32> {
        match self {
            EngineLayout::Shgen | EngineLayout::Filament => {
                (1..=self.max_bands()).find(|&n| coefficient_count(n) == rows)
            }
            _ => (rows == self.rows(3).len()).then_some(3),
        }
    }

    /// The factor on shgen's coefficient i in the layout's one-coefficient
    /// floats.
    fn factor(self, i: usize) -> Radical {
        let (l, _) = degree_order(i);
        let inverse_pi = Radical::pi_power(-2);
        let sign = || Radical::from_integer(engine_constant(i).signum().into());
        let prescaled = || cosine_factor(l).mul(&engine_constant(i)).mul(&inverse_pi);
        match self {
            EngineLayout::Shgen => Radical::one(),
            EngineLayout::Threejs => sign(),
            EngineLayout::Godot => sign().mul(&inverse_pi),
            EngineLayout::Filament => prescaled(),
            EngineLayout::Unity => prescaled().mul(&z_mirror(i)),
        }
    }

    /// The floats of the layout for a probe of `bands` bands, row by row.
    fn rows(self, bands: u32) -> Vec<Vec<Float>> {
        let count = coefficient_count(bands);
        let term = |i: usize, scale: i64| {
            (i < count).then(|| (self.factor(i).mul(&Radical::from_integer(scale)), i))
        };
        let sum = |channel: usize, terms: Vec<Option<(Radical, usize)>>| Float::Sum {
            channel,
            terms: terms.into_iter().flatten().collect(),
        };
        let rgb = |i: usize| (0..3).map(|c| sum(c, vec![term(i, 1)])).collect();
        match self {
            EngineLayout::Shgen | EngineLayout::Filament => (0..count).map(rgb).collect(),
            EngineLayout::Threejs | EngineLayout::Godot => (0..9).map(rgb).collect(),
            EngineLayout::Unity => {
                // ShadeSH9: SHA·(x, y, z, 1) + SHB·(xy, yz, z², zx) + SHC·(x² − y²),
                // so the −1 of 3z² − 1 moves into SHA.w.
                let a = (0..3).map(|c| {
                    vec![
                        sum(c, vec![term(3, 1)]),
                        sum(c, vec![term(1, 1)]),
                        sum(c, vec![term(2, 1)]),
                        sum(c, vec![term(0, 1), term(6, -1)]),
                    ]
                });
                let b = (0..3).map(|c| {
                    vec![
                        sum(c, vec![term(4, 1)]),
                        sum(c, vec![term(5, 1)]),
                        sum(c, vec![term(6, 3)]),
                        sum(c, vec![term(7, 1)]),
                    ]
                });
                let c = vec![
                    (0..3)
                        .map(|c| sum(c, vec![term(8, 1)]))
                        .chain([Float::One])
                        .collect(),
                ];
                a.chain(b).chain(c).collect()
            }
        }
    }

    /// shgen's RGB coefficients in this layout, each float rounded to f32
    /// once from f64.
    pub fn encode(self, coefficients: &[[f64; 3]]) -> Result<Vec<Vec<f32>>> {
        let bands = (1..=16)
            .find(|&n| coefficient_count(n) == coefficients.len())
            .ok_or_else(|| {
                Error::usage(format!(
                    "{} coefficients are no band count's",
                    coefficients.len()
                ))
            })?;
        self.check_bands(bands)?;
        Ok(self
            .rows(bands)
            .iter()
            .map(|row| {
                row.iter()
                    .map(|float| match float {
                        Float::One => 1.0,
                        Float::Sum { channel, terms } => terms
                            .iter()
                            .map(|(factor, i)| factor.to_f64() * coefficients[*i][*channel])
                            .sum::<f64>()
                            as f32,
                    })
                    .collect()
            })
            .collect())
    }

    /// shgen's RGB coefficients from the layout's `rows`, in f64.
    pub fn decode(self, rows: &[Vec<f64>]) -> Result<Vec<[f64; 3]>> {
        let bands = self.bands_of_rows(rows.len()).ok_or_else(|| {
            Error::usage(format!(
                "layout {self} has no probe of {} rows{}",
                rows.len(),
                match self {
                    EngineLayout::Shgen | EngineLayout::Filament => " (1, 4, 9, … rows: a square)",
                    _ => "",
                }
            ))
        })?;
        let layout = self.rows(bands);
        for (at, (row, floats)) in rows.iter().zip(&layout).enumerate() {
            if row.len() != floats.len() {
                return Err(Error::usage(format!(
                    "layout {self}: row {at} has {} values, expected {}",
                    row.len(),
                    floats.len()
                )));
            }
        }
        // Each float of one unknown coefficient gives it; Unity's SHA.w
        // then gives L0 once SHB.z has given L6.
        let mut known: HashMap<(usize, usize), f64> = HashMap::new();
        loop {
            let mut progress = false;
            for (row, floats) in rows.iter().zip(&layout) {
                for (&value, float) in row.iter().zip(floats) {
                    let Float::Sum { channel, terms } = float else {
                        continue;
                    };
                    let unknown: Vec<&(Radical, usize)> = terms
                        .iter()
                        .filter(|(_, i)| !known.contains_key(&(*i, *channel)))
                        .collect();
                    if let [(factor, i)] = unknown.as_slice() {
                        let rest: f64 = terms
                            .iter()
                            .filter(|(_, j)| j != i)
                            .map(|(f, j)| f.to_f64() * known[&(*j, *channel)])
                            .sum();
                        known.insert((*i, *channel), (value - rest) / factor.to_f64());
                        progress = true;
                    }
                }
            }
            if !progress {
                break;
            }
        }
        (0..coefficient_count(bands))
            .map(|i| {
                let channel = |c| known.get(&(i, c)).copied();
                match (channel(0), channel(1), channel(2)) {
                    (Some(r), Some(g), Some(b)) => Ok([r, g, b]),
                    _ => Err(Error::internal(format!(
                        "layout {self} does not determine coefficient {i}"
                    ))),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_engine_constants_are_the_published_ones() {
        // Filament's IndirectLight.h tabulates Â_l·c_i/π.
        let published = [
            0.282095, -0.325735, 0.325735, -0.325735, 0.273137, -0.273137, 0.078848, -0.273137,
            0.136569,
        ];
        for (i, p) in published.iter().enumerate() {
            let factor = EngineLayout::Filament.factor(i).to_f64();
            assert!((factor - p).abs() < 1e-6, "{i}: {factor} against {p}");
        }
    }
}
