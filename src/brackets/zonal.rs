//! Eq. 11 for any zonal function: K^f_ik = ∫ Y_i Y_k f(z) dω for an f(z)
//! about +z that is one monomial on a cap, or a lobe whose Legendre series
//! has rational coefficients (Henyey–Greenstein), exactly (the paper's
//! future work). A band-limited product sees only f's bands up to
//! l_i + l_k, so such a lobe enters as the polynomial of those bands.

use std::collections::HashMap;
use std::fmt;
use std::sync::{Arc, Mutex};

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::error::excerpt;
use crate::exact::{Cut, Domain, Harmonic, Integrator, Radical, basis};

use super::PairEntry;
use super::gaunt::selection_rules_allow;
use super::lobes;
use super::quadrature;

/// Largest exponent of `cos-pow` and `phong`: the exact integrals stay
/// quick, and f32 holds (S+1)/(2π) and its products.
pub const MAX_EXPONENT: u32 = 4096;

/// A zonal function f(z) about +z: in the normal frame, f·L is the
/// constant sparse matrix K^f applied to L, as K is for the cosine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ZonalKernel {
    /// `cos`: max(0, z), the clamped cosine; K^f is Eq. 11's K.
    Cos,
    /// `cos-pow:K`: max(0, z)^K; K = 0 is the hemisphere.
    CosPow(u32),
    /// `phong:S`: (S+1)/(2π)·max(0, z)^S, the normalised Phong lobe.
    Phong(u32),
    /// `cap:C`: the indicator of z ≥ C, C in [−1, 1].
    Cap(Cut),
    /// `cos-cap:C`: z·[z ≥ C], 0 ≤ C < 1, the cosine seen through a
    /// visibility cone of half-angle acos C around the normal.
    CosCap(Cut),
    /// `hg:G`: the Henyey–Greenstein phase function
    /// (1 − g²)/(4π·(1 + g² − 2g·z)^(3/2)), which integrates to 1 over the
    /// sphere, for a rational g in (−1, 1): f = Σ_l (2l+1)/(4π)·g^l·P_l(z),
    /// so its zonal coefficients are √((2l+1)/(4π))·g^l, exactly.
    Hg(Cut),
    /// `cornette-shanks:G`: the Cornette–Shanks phase function
    /// 3(1 − g²)(1 + z²)/(8π(2 + g²)(1 + g² − 2g·z)^(3/2)) for a rational g in
    /// (−1, 1), which integrates to 1: 3(1 + z²)/(2(2 + g²)) times `hg:G`.
    CornetteShanks(Cut),
    /// `wrap:W`: wrap diffuse, (z + W)/(1 + W)² on z ≥ −W for a rational W
    /// in [0, 1]: the clamped cosine at W = 0, with the cosine's integral π
    /// at every W (the energy-conserving form of "Righting wrap"; Sloan's
    /// (z + W)/(1 + W) is 1 + W times it).
    Wrap(Cut),
    /// `ggx:ALPHA`: GGX of roughness α in (0, 1] about the reflection
    /// vector at normal incidence, D(h)·|∂h/∂ω| = D(h)/(4·(h·ω)) with h
    /// halfway between ω and r: the lobe of the NDF warped to r, without
    /// Smith's G or Fresnel. Its coefficients come from quadrature in f64
    /// (`quadrature::ggx`), each with its error estimate.
    Ggx(Cut),
    /// `schlick:K`: the Schlick phase function (1 − k²)/(4π(1 − k·z)²) for
    /// a rational k in (−1, 1), which integrates to 1; by quadrature in f64
    /// (its integrals hold logarithms).
    Schlick(Cut),
    /// `zh:FILE`: f = Σ_l f_l·Y_l0 for the user's numbers f_l, a JSON array.
    /// Exactness ends at that input: K^f = Σ_l f_l·B_l with exact B_l, each
    /// entry's sum taken in f64.
    Zh(ZhTable),
}

/// The coefficients of a `zh:FILE`, by a handle that fits an identity:
/// the FNV-1a hash of their bits, which also names the functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ZhTable(u64);

/// The tables read so far: the file as written, and its coefficients.
type ZhTables = HashMap<ZhTable, (String, Arc<[f64]>)>;

static ZH_TABLES: Mutex<Option<ZhTables>> = Mutex::new(None);

/// Most zonal coefficients a file may hold: l = 0..=30, all that a product
/// at 16 bands can see (l ≤ 2·15).
pub const MAX_ZH_COEFFICIENTS: usize = 31;

impl ZhTable {
    /// Reads the JSON array of numbers in `path`, each within f32's range
    /// (|f_l| ≤ f32::MAX, compared exactly): every command that reads a
    /// table refuses the same ones here.
    fn read(path: &str) -> Result<ZhTable, String> {
        let text =
            crate::input::read_text(std::path::Path::new(path)).map_err(|e| e.to_string())?;
        let values: Vec<f64> = serde_json::from_str(&text)
            .map_err(|e| format!("zh:{path}: expected a JSON array of numbers: {e}"))?;
        if values.is_empty() || values.len() > MAX_ZH_COEFFICIENTS {
            return Err(format!(
                "zh:{path}: expected 1 to {MAX_ZH_COEFFICIENTS} coefficients, got {}",
                values.len()
            ));
        }
        if let Some(l) = values.iter().position(|v| !v.is_finite()) {
            return Err(format!("zh:{path}: coefficient {l} is not finite"));
        }
        if let Some(l) = values.iter().position(|v| v.abs() > f64::from(f32::MAX)) {
            return Err(format!(
                "zh:{path}: coefficient {l}, {:e}, is beyond f32's range",
                values[l]
            ));
        }
        Ok(ZhTable::of(path, values))
    }

    /// The table of `values`, finite and within f32, which `source` names
    /// in messages and formulas (a file, or where they come from).
    pub fn of(source: &str, values: Vec<f64>) -> ZhTable {
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for byte in values.iter().flat_map(|v| v.to_bits().to_le_bytes()) {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
        let table = ZhTable(hash);
        let mut tables = ZH_TABLES.lock().expect("no reader panics holding it");
        tables
            .get_or_insert_with(HashMap::new)
            .insert(table, (source.to_string(), values.into()));
        table
    }

    fn entry(self) -> (String, Arc<[f64]>) {
        let tables = ZH_TABLES.lock().expect("no reader panics holding it");
        tables
            .as_ref()
            .and_then(|t| t.get(&self))
            .cloned()
            .expect("a table is read before it is named")
    }

    /// f_0, f_1, … as read.
    pub fn coefficients(self) -> Arc<[f64]> {
        self.entry().1
    }
}

impl ZonalKernel {
    /// Reads a spec: `cos`, `cos-pow:K`, `phong:S`, `cap:C`, `cos-cap:C`,
    /// `hg:G`, `cornette-shanks:G`, `wrap:W`, `ggx:ALPHA`, `schlick:K` or
    /// `zh:FILE`.
    pub fn parse(spec: &str) -> Result<ZonalKernel, String> {
        let (kind, argument) = match spec.split_once(':') {
            Some((kind, argument)) => (kind, Some(argument)),
            None => (spec, None),
        };
        let exponent = |what: &str| -> Result<u32, String> {
            let text = argument.ok_or_else(|| format!("{kind} needs :{what}"))?;
            match text.parse::<u32>() {
                Ok(k) if k <= MAX_EXPONENT => Ok(k),
                _ => Err(format!(
                    "{kind}:{}: {what} must be an integer from 0 to {MAX_EXPONENT}",
                    excerpt(text)
                )),
            }
        };
        // The spec's rational, written `letter` in the spec and `variable`
        // in the formula, within [low, 1] (`(` or `)` where an end is
        // excluded: ±1 is a delta for a phase function's g).
        let rational = |(letter, variable): (&str, &str),
                        low: i64,
                        open: (bool, bool)|
         -> Result<Cut, String> {
            let text = argument.ok_or_else(|| format!("{kind} needs :{letter}"))?;
            let c = Cut::parse(text).map_err(|e| format!("{kind}:{}: {e}", excerpt(text)))?;
            let (v, one) = (c.value(), BigRational::from(BigInt::from(1)));
            let low_value = BigRational::from(BigInt::from(low));
            if v < low_value || v > one || (open.0 && v == low_value) || (open.1 && v == one) {
                let (left, right) = (
                    if open.0 { "(" } else { "[" },
                    if open.1 { ")" } else { "]" },
                );
                return Err(format!(
                    "{kind}:{c}: {variable} must be in {left}{low}, 1{right}"
                ));
            }
            Ok(c)
        };
        // A phase function's asymmetry: `hg:G`, for the g of its formula.
        const G: (&str, &str) = ("G", "g");
        match kind {
            "cos" if argument.is_none() => Ok(ZonalKernel::Cos),
            "cos-pow" => Ok(ZonalKernel::CosPow(exponent("K")?)),
            "phong" => Ok(ZonalKernel::Phong(exponent("S")?)),
            "cap" => Ok(ZonalKernel::Cap(rational(("C", "C"), -1, (false, false))?)),
            "cos-cap" => Ok(ZonalKernel::CosCap(rational(("C", "C"), 0, (false, true))?)),
            "hg" => Ok(ZonalKernel::Hg(rational(G, -1, (true, true))?)),
            "cornette-shanks" => Ok(ZonalKernel::CornetteShanks(rational(G, -1, (true, true))?)),
            "wrap" => Ok(ZonalKernel::Wrap(rational(("W", "W"), 0, (false, false))?)),
            "ggx" => Ok(ZonalKernel::Ggx(rational(
                ("ALPHA", "α"),
                0,
                (true, false),
            )?)),
            "schlick" => Ok(ZonalKernel::Schlick(rational(
                ("K", "k"),
                -1,
                (true, true),
            )?)),
            "zh" => {
                let path = argument.ok_or_else(|| "zh needs :FILE".to_string())?;
                Ok(ZonalKernel::Zh(ZhTable::read(path)?))
            }
            _ => Err(format!(
                "unknown zonal function '{}': expected cos, cos-pow:K, phong:S, cap:C, cos-cap:C, hg:G, cornette-shanks:G, wrap:W, ggx:ALPHA, schlick:K or zh:FILE",
                excerpt(spec)
            )),
        }
    }

    /// The part of the function names after `mul_`: one name per kernel,
    /// and no two kernels share one. C = p/q is `p_q` (`m` before a
    /// negative p), an integer C is `p`.
    pub fn function_suffix(self) -> String {
        let cut = |c: Cut| {
            let sign = if c.numer() < 0 { "m" } else { "" };
            match c.denom() {
                1 => format!("{sign}{}", c.numer().unsigned_abs()),
                q => format!("{sign}{}_{q}", c.numer().unsigned_abs()),
            }
        };
        match self {
            ZonalKernel::Cos => "zonal_cos".to_string(),
            ZonalKernel::CosPow(k) => format!("zonal_cos_pow{k}"),
            ZonalKernel::Phong(s) => format!("zonal_phong{s}"),
            ZonalKernel::Cap(c) => format!("zonal_cap_{}", cut(c)),
            ZonalKernel::CosCap(c) => format!("zonal_cos_cap_{}", cut(c)),
            ZonalKernel::Hg(g) => format!("zonal_hg_{}", cut(g)),
            ZonalKernel::CornetteShanks(g) => format!("zonal_cornette_shanks_{}", cut(g)),
            ZonalKernel::Wrap(w) => format!("zonal_wrap_{}", cut(w)),
            ZonalKernel::Ggx(a) => format!("zonal_ggx_{}", cut(a)),
            ZonalKernel::Schlick(k) => format!("zonal_schlick_{}", cut(k)),
            ZonalKernel::Zh(table) => format!("zonal_zh_{:016x}", table.0),
        }
    }

    /// f, or its bands up to `degree`, as Σ scale·z^power on the cap
    /// z ≥ lower; `None` for the kernels given by f64 coefficients.
    fn polynomial(self, degree: u32) -> Option<(Vec<(Radical, u32)>, Cut)> {
        let whole_sphere = || Cut::new(-1, 1).expect("−1");
        match self {
            ZonalKernel::Hg(g) => {
                return Some((lobes::henyey_greenstein(g.value(), degree), whole_sphere()));
            }
            ZonalKernel::CornetteShanks(g) => {
                return Some((lobes::cornette_shanks(g.value(), degree), whole_sphere()));
            }
            ZonalKernel::Wrap(w) => return Some(lobes::wrap(w)),
            _ => {}
        }
        let (scale, power, lower) = self.monomial()?;
        Some((vec![(scale, power)], lower))
    }

    /// f as scale·z^power on the cap z ≥ lower; `None` for the series.
    fn monomial(self) -> Option<(Radical, u32, Cut)> {
        let one = Radical::from_integer(1);
        Some(match self {
            ZonalKernel::Cos => (one, 1, Cut::ZERO),
            ZonalKernel::CosPow(k) => (one, k, Cut::ZERO),
            ZonalKernel::Phong(s) => {
                let half = BigRational::new(BigInt::from(s + 1), BigInt::from(2));
                (
                    Radical::from_rational(half).mul(&Radical::pi_power(-2)),
                    s,
                    Cut::ZERO,
                )
            }
            ZonalKernel::Cap(c) => (one, 0, c),
            ZonalKernel::CosCap(c) => (one, 1, c),
            ZonalKernel::Hg(_)
            | ZonalKernel::CornetteShanks(_)
            | ZonalKernel::Wrap(_)
            | ZonalKernel::Ggx(_)
            | ZonalKernel::Schlick(_)
            | ZonalKernel::Zh(_) => return None,
        })
    }

    /// The f64 coefficients f_0, f_1, … of a kernel without an exact
    /// polynomial (`zh`, `ggx`, `schlick`), with each one's error estimate
    /// (0 for a `zh` table, exact as read); `None` for the others.
    pub fn numeric(self) -> Option<quadrature::Numeric> {
        let value = |c: Cut| num_traits::ToPrimitive::to_f64(&c.value()).expect("a finite cut");
        Some(match self {
            ZonalKernel::Ggx(alpha) => quadrature::ggx(value(alpha)),
            ZonalKernel::Schlick(k) => quadrature::schlick(value(k)),
            ZonalKernel::Zh(table) => {
                let coefficients = table.coefficients().to_vec();
                let errors = vec![0.0; coefficients.len()];
                quadrature::Numeric {
                    coefficients,
                    errors,
                }
            }
            _ => return None,
        })
    }

    /// In words, for doc comments: `max(0, z)^2`.
    pub fn formula(self) -> String {
        match self {
            ZonalKernel::Cos => "max(0, z)".to_string(),
            ZonalKernel::CosPow(k) => format!("max(0, z)^{k}"),
            ZonalKernel::Phong(s) => format!("({}/(2π))·max(0, z)^{s}", s + 1),
            ZonalKernel::Cap(c) => format!("[z ≥ {c}]"),
            ZonalKernel::CosCap(c) => format!("z·[z ≥ {c}]"),
            ZonalKernel::Hg(g) => format!("(1 − g²)/(4π·(1 + g² − 2g·z)^(3/2)) with g = {g}"),
            ZonalKernel::CornetteShanks(g) => {
                format!("3(1 − g²)(1 + z²)/(8π(2 + g²)(1 + g² − 2g·z)^(3/2)) with g = {g}")
            }
            ZonalKernel::Wrap(w) => format!("max(0, z + {w})/(1 + {w})²"),
            ZonalKernel::Ggx(a) => format!(
                "GGX D(h)/(4·(h·ω)) about r with α = {a}, h halfway between ω and r (its f_l by quadrature in f64)"
            ),
            ZonalKernel::Schlick(k) => {
                format!("(1 − k²)/(4π(1 − k·z)²) with k = {k} (its f_l by quadrature in f64)")
            }
            ZonalKernel::Zh(table) => format!(
                "Σ_l f_l·Y_l0 with the f_l of {} (exact only from that input on)",
                table.entry().0
            ),
        }
    }
}

impl fmt::Display for ZonalKernel {
    /// The spec, as `parse` reads it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ZonalKernel::Cos => write!(f, "cos"),
            ZonalKernel::CosPow(k) => write!(f, "cos-pow:{k}"),
            ZonalKernel::Phong(s) => write!(f, "phong:{s}"),
            ZonalKernel::Cap(c) => write!(f, "cap:{c}"),
            ZonalKernel::CosCap(c) => write!(f, "cos-cap:{c}"),
            ZonalKernel::Hg(g) => write!(f, "hg:{g}"),
            ZonalKernel::CornetteShanks(g) => write!(f, "cornette-shanks:{g}"),
            ZonalKernel::Wrap(w) => write!(f, "wrap:{w}"),
            ZonalKernel::Ggx(a) => write!(f, "ggx:{a}"),
            ZonalKernel::Schlick(k) => write!(f, "schlick:{k}"),
            ZonalKernel::Zh(table) => write!(f, "zh:{}", table.entry().0),
        }
    }
}

/// ∫ Π factors · Σ scale·z^power dω over `domain`: every term shares the
/// factors' √ and power of π, so the sum is one radical.
fn integrate_terms(
    integrator: &mut Integrator,
    factors: &[&Harmonic],
    terms: &[(Radical, u32)],
) -> Radical {
    terms.iter().fold(Radical::zero(), |sum, (scale, power)| {
        let term = integrator.product(factors, *power).mul(scale);
        sum.checked_add(&term)
            .expect("terms of one integrand share their radical")
    })
}

/// f_l = ∫ Y_l0 f(z) dω, the zonal coefficients of f: √(4π)·K^f_{(l,0),0}.
pub fn zonal_coefficient(kernel: ZonalKernel, l: u32) -> Radical {
    let Some((terms, lower)) = kernel.polynomial(l) else {
        let numeric = kernel.numeric().expect("a kernel without a polynomial");
        return numeric
            .coefficients
            .get(l as usize)
            .map_or(Radical::zero(), |&f| from_f64(f));
    };
    integrate_terms(
        &mut Integrator::new(Domain::Above(lower)),
        &[&Harmonic::new(l, 0)],
        &terms,
    )
}

/// The non-zero K^f_ik = ∫ Y_i Y_k f(z) dω, sorted by (i, k). Only
/// m_i = m_k survive the azimuthal integral; the rest are decided exactly.
pub fn zonal_local(kernel: ZonalKernel, bands: u32) -> Vec<PairEntry> {
    // Y_i·Y_k holds bands up to 2(N − 1): f's higher bands integrate to zero.
    let Some((terms, lower)) = kernel.polynomial(2 * bands.saturating_sub(1)) else {
        return numeric_local(kernel, bands);
    };
    let mut integrator = Integrator::new(Domain::Above(lower));
    equal_order_pairs(bands, |hi, hk| {
        let value = integrate_terms(&mut integrator, &[hi, hk], &terms);
        (!value.is_zero()).then_some(value)
    })
}

/// The entries `entry(Y_i, Y_k)` gives for the pairs with m_i = m_k (the
/// others vanish in the azimuthal integral), sorted by (i, k).
fn equal_order_pairs(
    bands: u32,
    mut entry: impl FnMut(&Harmonic, &Harmonic) -> Option<Radical>,
) -> Vec<PairEntry> {
    let harmonics = basis(bands);
    let mut entries = Vec::new();
    for (i, hi) in harmonics.iter().enumerate() {
        for (k, hk) in harmonics.iter().enumerate() {
            if hi.m == hk.m
                && let Some(value) = entry(hi, hk)
            {
                entries.push(PairEntry { i, k, value });
            }
        }
    }
    entries
}

/// The exact rational value of `x`, a finite f64.
fn from_f64(x: f64) -> Radical {
    Radical::from_rational(BigRational::from_float(x).expect("a finite coefficient"))
}

/// K^f_ik = Σ_l f_l·∫ Y_i Y_k Y_l0 dω for a kernel of f64 coefficients
/// (`zh`, `ggx`, `schlick`): each B_l entry exact, the sum over l in f64
/// from their roundings. An entry is zero exactly when every term is
/// (f_l = 0 or an exact zero of B_l).
fn numeric_local(kernel: ZonalKernel, bands: u32) -> Vec<PairEntry> {
    let f = kernel
        .numeric()
        .expect("a kernel without a polynomial")
        .coefficients;
    let zonal: Vec<Harmonic> = (0..f.len() as u32).map(|l| Harmonic::new(l, 0)).collect();
    let mut integrator = Integrator::new(Domain::Sphere);
    equal_order_pairs(bands, |hi, hk| {
        let terms: Vec<f64> = f
            .iter()
            .zip(&zonal)
            .filter(|(fl, yl)| **fl != 0.0 && selection_rules_allow(hi, yl, hk))
            .map(|(fl, yl)| (fl, integrator.product(&[hi, yl, hk], 0)))
            .filter(|(_, b)| !b.is_zero())
            .map(|(fl, b)| fl * b.to_f64())
            .collect();
        (!terms.is_empty()).then(|| from_f64(terms.iter().sum()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_read_back_as_written() {
        for spec in [
            "cos",
            "cos-pow:0",
            "cos-pow:2",
            "phong:8",
            "cap:0",
            "cap:-1/3",
            "cap:1",
            "cos-cap:1/2",
            "ggx:1/5",
            "ggx:1",
            "schlick:-1/2",
        ] {
            assert_eq!(ZonalKernel::parse(spec).unwrap().to_string(), spec);
        }
        assert_eq!(
            ZonalKernel::parse("cap:0.25").unwrap(),
            ZonalKernel::Cap(Cut::new(1, 4).unwrap())
        );
    }

    #[test]
    fn bad_specs_say_why() {
        for (spec, says) in [
            ("cap:2", "C must be in [-1, 1]"),
            ("cap:-3/2", "C must be in [-1, 1]"),
            ("cos-cap:1", "C must be in [0, 1)"),
            ("cos-cap:-1/2", "C must be in [0, 1)"),
            ("cos-pow:1.5", "K must be an integer"),
            ("phong:-1", "S must be an integer"),
            ("phong", "phong needs :S"),
            ("cap:x", "is not a rational number"),
            ("cos:2", "unknown zonal function"),
            ("sin", "unknown zonal function"),
            ("ggx:0", "α must be in (0, 1]"),
            ("ggx:3/2", "α must be in (0, 1]"),
            ("ggx", "ggx needs :ALPHA"),
            ("schlick:-1", "k must be in (-1, 1)"),
            ("schlick:1", "k must be in (-1, 1)"),
        ] {
            let error = ZonalKernel::parse(spec).unwrap_err();
            assert!(error.contains(says), "{spec}: {error}");
            assert!(!error.contains('\n'));
        }
    }

    #[test]
    fn function_names_are_distinct() {
        let kernels = [
            "cos",
            "cos-pow:1",
            "cos-pow:12",
            "phong:1",
            "phong:12",
            "cap:1/2",
            "cap:-1/2",
            "cap:1",
            "cap:-1",
            "cap:0",
            "cap:1/12",
            "cap:-1/12",
            "cos-cap:1/2",
            "cos-cap:0",
            "hg:1/2",
            "hg:-1/2",
            "wrap:1/2",
            "wrap:1",
            "cornette-shanks:1/2",
            "ggx:1/2",
            "schlick:1/2",
            "schlick:-1/2",
        ]
        .map(|s| ZonalKernel::parse(s).unwrap().function_suffix());
        let mut sorted = kernels.to_vec();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), kernels.len(), "{kernels:?}");
    }

    #[test]
    fn the_same_function_written_three_ways_gives_one_matrix() {
        for bands in [1, 3, 6] {
            let k = zonal_local(ZonalKernel::Cos, bands);
            assert_eq!(
                zonal_local(ZonalKernel::CosCap(Cut::ZERO), bands),
                k,
                "{bands} bands"
            );
            assert_eq!(zonal_local(ZonalKernel::CosPow(1), bands), k);
        }
    }

    #[test]
    fn zonal_coefficients_are_row_0_of_the_matrix() {
        let kernel = ZonalKernel::parse("cos-cap:1/3").unwrap();
        let matrix = zonal_local(kernel, 5);
        let sqrt_4pi = super::super::diffuse_from_product();
        for l in 0..5 {
            let i = crate::exact::index(l, 0);
            let k0 = matrix
                .iter()
                .find(|e| e.i == i && e.k == 0)
                .map_or(Radical::zero(), |e| e.value.clone());
            assert_eq!(zonal_coefficient(kernel, l), k0.mul(&sqrt_4pi), "l = {l}");
        }
        assert_eq!(
            zonal_coefficient(ZonalKernel::Cos, 4),
            super::super::clamped_cosine_zonal(4)
        );
    }

    #[test]
    fn the_full_cap_is_the_identity() {
        // [z ≥ −1] = 1, and the basis is orthonormal.
        let entries = zonal_local(ZonalKernel::Cap(Cut::new(-1, 1).unwrap()), 4);
        assert_eq!(entries.len(), 16);
        for e in entries {
            assert_eq!(e.i, e.k);
            assert_eq!(e.value, Radical::from_integer(1));
        }
    }
}
