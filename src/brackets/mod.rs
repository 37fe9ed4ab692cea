//! The precomputed brackets of the paper, exactly: the Gaunt tensor (Eq. 5),
//! the clamped-cosine matrix K of the normal frame (Eq. 11), the ZH-rotation
//! brackets (Eq. 10), the clamped-cosine zonal coefficients and √(4π) (Eq. 9).

mod cosine;
mod gaunt;
mod lobes;
mod pointwise;
mod prescale;
mod quadrature;
mod rings;
mod window;
mod zonal;

use serde::Serialize;

use crate::exact::Radical;

pub use cosine::{
    clamped_cosine_convolution, clamped_cosine_local, clamped_cosine_zh, clamped_cosine_zonal,
    diffuse_from_product,
};
pub use gaunt::gaunt;
pub use prescale::{monomials, packed, prescale_probe, prescale_rows};
pub(crate) use quadrature::gauss_legendre;
pub use quadrature::{NUMERIC_COEFFICIENTS, Numeric, y_l0_scale};
pub use rings::{RingRule, ring_rule};
pub use window::{Window, WindowKind};
pub use zonal::{MAX_EXPONENT, ZhTable, ZonalKernel, zonal_coefficient, zonal_local};

/// Γ_ijk or a bracket with the same three indices.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TripleEntry {
    pub i: usize,
    pub j: usize,
    pub k: usize,
    pub value: Radical,
}

/// K_ik.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PairEntry {
    pub i: usize,
    pub k: usize,
    pub value: Radical,
}

/// The brackets that `shgen coeffs` lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Bracket {
    /// Γ_ijk = ∫ Y_i Y_j Y_k dω (Eq. 5).
    Gaunt,
    /// K_ik = ∫_{z≥0} Y_i Y_k z dω (Eq. 11).
    CosLocal,
    /// Γ_ijk·√(4π/(2l_j+1))·z_{l_j} (Eq. 10).
    CosZh,
    /// The Eq. 10 bracket restricted to l_j < 3.
    CosZh3,
    /// z_l of the clamped cosine.
    CosZonal,
    /// K^f_ik = ∫ Y_i Y_k f(z) dω for a zonal function f (`--zonal`).
    Zonal,
    /// f_l = ∫ Y_l0 f(z) dω, the zonal coefficients of f (`--zonal`).
    ZonalCoefficients,
    /// P_ki of the pre-scaled irradiance: b_k = Σ_i P_ki·L_i, with k the
    /// monomial x^a·y^b·z^c of `prescale_irradiance`'s order (a, b, c).
    Prescale,
}

/// One non-zero entry of any bracket, with the indices it has.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// (name, value) pairs: i/j/k, i/k, or l.
    pub indices: Vec<(&'static str, usize)>,
    pub value: Radical,
}

/// The non-zero entries of `bracket` at `bands` bands, in index order;
/// `zonal` is the function of [`Bracket::Zonal`], and only of it.
pub fn entries(
    bracket: Bracket,
    bands: u32,
    zonal: Option<ZonalKernel>,
) -> Result<Vec<Entry>, String> {
    let pairs = |p: Vec<PairEntry>| -> Vec<Entry> {
        p.into_iter()
            .map(|e| Entry {
                indices: vec![("i", e.i), ("k", e.k)],
                value: e.value,
            })
            .collect()
    };
    match (bracket, zonal) {
        (Bracket::Zonal, Some(kernel)) => Ok(pairs(zonal_local(kernel, bands))),
        (Bracket::ZonalCoefficients, Some(kernel)) => Ok((0..bands)
            .map(|l| (l, zonal_coefficient(kernel, l)))
            .filter(|(_, f)| !f.is_zero())
            .map(|(l, value)| Entry {
                indices: vec![("l", l as usize)],
                value,
            })
            .collect()),
        (Bracket::Zonal | Bracket::ZonalCoefficients, None) => Err(format!(
            "--bracket {} needs --zonal SPEC",
            bracket_name(bracket)
        )),
        (_, Some(_)) => Err("--zonal is for --bracket zonal or zonal-coefficients".to_string()),
        (bracket, None) => Ok(fixed_entries(bracket, bands, pairs)),
    }
}

/// `zonal` or `zonal-coefficients`, as `--bracket` takes it.
fn bracket_name(bracket: Bracket) -> String {
    serde_json::to_value(bracket)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .expect("a bracket serialises to its name")
}

fn fixed_entries(
    bracket: Bracket,
    bands: u32,
    pairs: impl Fn(Vec<PairEntry>) -> Vec<Entry>,
) -> Vec<Entry> {
    let triples = |t: &[TripleEntry]| -> Vec<Entry> {
        t.iter()
            .map(|e| Entry {
                indices: vec![("i", e.i), ("j", e.j), ("k", e.k)],
                value: e.value.clone(),
            })
            .collect()
    };
    match bracket {
        Bracket::Gaunt => triples(&gaunt(bands)),
        Bracket::CosZh => triples(&clamped_cosine_zh(bands, bands)),
        Bracket::CosZh3 => triples(&clamped_cosine_zh(bands, 3)),
        Bracket::CosLocal => pairs(clamped_cosine_local(bands)),
        Bracket::CosZonal => (0..bands)
            .map(|l| (l, clamped_cosine_zonal(l)))
            .filter(|(_, z)| !z.is_zero())
            .map(|(l, value)| Entry {
                indices: vec![("l", l as usize)],
                value,
            })
            .collect(),
        Bracket::Prescale => prescale_rows(bands)
            .into_iter()
            .enumerate()
            .flat_map(|(k, row)| {
                let [a, b, c] = monomials(bands)[k];
                row.into_iter().map(move |(i, value)| Entry {
                    indices: vec![
                        ("k", k),
                        ("i", i),
                        ("a", a as usize),
                        ("b", b as usize),
                        ("c", c as usize),
                    ],
                    value,
                })
            })
            .collect(),
        Bracket::Zonal | Bracket::ZonalCoefficients => {
            unreachable!("entries passes the zonal kernel")
        }
    }
}
