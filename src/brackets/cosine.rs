use num_bigint::BigInt;
use num_rational::BigRational;

use crate::exact::{Domain, Harmonic, Integrator, Radical};

use super::{PairEntry, TripleEntry, ZonalKernel, gaunt, zonal_local};

/// z_l = ∫_{z≥0} Y_l0 · z dω, the zonal coefficients of the clamped cosine.
pub fn clamped_cosine_zonal(l: u32) -> Radical {
    Integrator::new(Domain::UPPER_HEMISPHERE).product(&[&Harmonic::new(l, 0)], 1)
}

/// Â_l = √(4π/(2l+1))·z_l, the convolution factor of the clamped cosine.
pub fn clamped_cosine_convolution(l: u32) -> Radical {
    zh_rotation_factor(l).mul(&clamped_cosine_zonal(l))
}

/// √(4π/(2l+1)), the factor of the ZH rotation c_lm = √(4π/(2l+1))·z_l·Y_lm(d).
fn zh_rotation_factor(l: u32) -> Radical {
    Radical::sqrt(BigRational::new(BigInt::from(4), BigInt::from(2 * l + 1)))
        .mul(&Radical::pi_power(1))
}

/// √(4π), the factor of Eq. 9: ∫ f g dω = √(4π)·(f ⊗ g)_0.
pub fn diffuse_from_product() -> Radical {
    Radical::from_integer(2).mul(&Radical::pi_power(1))
}

/// The non-zero K_ik = ∫_{z≥0} Y_i Y_k z dω, sorted by (i, k): the
/// zonal matrix of the clamped cosine.
pub fn clamped_cosine_local(bands: u32) -> Vec<PairEntry> {
    zonal_local(ZonalKernel::Cos, bands)
}

/// The Eq. 10 brackets Γ_{i,j,k}·√(4π/(2l_j+1))·z_{l_j} for all i, k below
/// bands² and j with l_j < min(bands, cosine_bands), sorted.
pub fn clamped_cosine_zh(bands: u32, cosine_bands: u32) -> Vec<TripleEntry> {
    let limit = bands.min(cosine_bands);
    let factors: Vec<Radical> = (0..limit).map(clamped_cosine_convolution).collect();
    let lj = |j: usize| crate::exact::degree_order(j).0;
    gaunt(bands)
        .iter()
        .filter(|e| lj(e.j) < limit && !factors[lj(e.j) as usize].is_zero())
        .map(|e| TripleEntry {
            value: e.value.mul(&factors[lj(e.j) as usize]),
            ..*e
        })
        .collect()
}
