//! Exact arithmetic: radicals ±√r·π^(h/2), exact real spherical harmonics,
//! exact integrals, and correct rounding to f32 and f64.

mod cut;
mod integrate;
mod radical;
mod rounding;
mod sh;

pub use cut::Cut;
pub use integrate::{
    Domain, Integrator, azimuthal_integral, integrate_polynomial, monomial_integral, z_moment,
};
pub use radical::{Radical, rational_sqrt};
pub use rounding::{Format, pi_interval, round_enclosed, round_rational};
pub use sh::{
    Harmonic, Polynomial, band_count, basis, binomial, coefficient_count, degree_order, factorial,
    index,
};
