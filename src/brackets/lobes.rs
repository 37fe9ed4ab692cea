//! The zonal lobes given by a series rather than one monomial: phase
//! functions whose Legendre coefficients are rational (Henyey–Greenstein,
//! Cornette–Shanks) and wrap diffuse. Each is written as Σ scale·z^power on
//! its cap, cut at the bands a product can see, for `zonal`'s integrals.

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::exact::{Cut, Radical};

/// The bands 0..=`degree` of the Henyey–Greenstein lobe of asymmetry `g`,
/// Σ_l (2l+1)/(4π)·g^l·P_l(z), as Σ a_j·z^j with each a_j = (rational)/π.
pub(super) fn henyey_greenstein(g: BigRational, degree: u32) -> Vec<(Radical, u32)> {
    // P_l's coefficients by (l+1)·P_{l+1} = (2l+1)·z·P_l − l·P_{l−1}.
    let mut previous: Vec<BigRational> = Vec::new();
    let mut current = vec![BigRational::from(BigInt::from(1))];
    let mut sum = vec![BigRational::from(BigInt::from(0)); degree as usize + 1];
    let mut g_power = BigRational::from(BigInt::from(1));
    for l in 0..=degree {
        let weight = BigRational::new(BigInt::from(2 * l + 1), BigInt::from(4)) * &g_power;
        for (j, c) in current.iter().enumerate() {
            sum[j] += c * &weight;
        }
        let mut next = vec![BigRational::from(BigInt::from(0)); current.len() + 1];
        for (j, c) in current.iter().enumerate() {
            next[j + 1] += c * BigRational::from(BigInt::from(2 * l + 1));
        }
        for (j, c) in previous.iter().enumerate() {
            next[j] -= c * BigRational::from(BigInt::from(l));
        }
        let divisor = BigRational::from(BigInt::from(l + 1));
        previous = std::mem::replace(
            &mut current,
            next.into_iter().map(|c| c / &divisor).collect(),
        );
        g_power *= &g;
    }
    let one_over_pi = Radical::pi_power(-2);
    (0u32..)
        .zip(sum)
        .filter(|(_, a)| !num_traits::Zero::is_zero(a))
        .map(|(j, a)| (Radical::from_rational(a).mul(&one_over_pi), j))
        .collect()
}

/// Cornette–Shanks, 3(1 + z²)/(2(2 + g²)) times Henyey–Greenstein, to band
/// `degree`: band l of the product takes hg's bands up to l + 2, so hg is
/// cut two bands later.
pub(super) fn cornette_shanks(g: BigRational, degree: u32) -> Vec<(Radical, u32)> {
    let two = BigRational::from(BigInt::from(2));
    let scale =
        Radical::from_rational(BigRational::from(BigInt::from(3)) / (&two * (&two + &g * &g)));
    henyey_greenstein(g, degree + 2)
        .into_iter()
        .flat_map(|(a, j)| {
            let a = a.mul(&scale);
            [(a.clone(), j), (a, j + 2)]
        })
        .collect()
}

/// Wrap diffuse, (z + W)/(1 + W)² = z/(1 + W)² + W/(1 + W)², on z ≥ −W.
pub(super) fn wrap(w: Cut) -> (Vec<(Radical, u32)>, Cut) {
    let one = BigRational::from(BigInt::from(1));
    let scale = &one / ((&one + w.value()) * (&one + w.value()));
    let terms = vec![
        (Radical::from_rational(scale.clone()), 1),
        (Radical::from_rational(scale * w.value()), 0),
    ];
    let lower = Cut::new(-w.numer(), w.denom()).expect("−W is a cut");
    (terms, lower)
}

#[cfg(test)]
mod tests {
    use num_bigint::BigInt;
    use num_rational::BigRational;

    use super::super::zonal::{ZonalKernel, zonal_coefficient, zonal_local};
    use crate::exact::Radical;

    #[test]
    fn henyey_greenstein_has_the_coefficients_g_to_the_l() {
        for (spec, g) in [("hg:1/2", (1, 2)), ("hg:-3/4", (-3, 4)), ("hg:0", (0, 1))] {
            let kernel = ZonalKernel::parse(spec).unwrap();
            assert_eq!(kernel.to_string(), spec);
            let g = BigRational::new(BigInt::from(g.0), BigInt::from(g.1));
            for l in 0..9u32 {
                // √((2l+1)/(4π))·g^l.
                let expected =
                    Radical::sqrt(BigRational::new(BigInt::from(2 * l + 1), BigInt::from(4)))
                        .mul(&Radical::pi_power(-1))
                        .mul(&Radical::from_rational(num_traits::pow(
                            g.clone(),
                            l as usize,
                        )));
                assert_eq!(zonal_coefficient(kernel, l), expected, "{spec}, l = {l}");
            }
        }
        // g = 0 is the uniform 1/(4π): K^f is the identity over 4π.
        for e in zonal_local(ZonalKernel::parse("hg:0").unwrap(), 3) {
            assert_eq!(e.i, e.k);
            assert_eq!(
                e.value,
                Radical::pi_power(-2).mul(&Radical::from_rational(BigRational::new(
                    BigInt::from(1),
                    BigInt::from(4)
                )))
            );
        }
        for (spec, says) in [
            ("hg:1", "g must be in (-1, 1)"),
            ("hg:-1", "g must be in (-1, 1)"),
            ("hg:3/2", "g must be in (-1, 1)"),
            ("hg", "hg needs :G"),
            ("hg:x", "is not a rational number"),
        ] {
            let error = ZonalKernel::parse(spec).unwrap_err();
            assert!(error.contains(says), "{spec}: {error}");
        }
    }

    #[test]
    fn cornette_shanks_integrates_to_one() {
        // f_0 = ∫ Y_00·f dω = 1/√(4π) for a phase function.
        for spec in [
            "cornette-shanks:0",
            "cornette-shanks:1/2",
            "cornette-shanks:-9/10",
        ] {
            let kernel = ZonalKernel::parse(spec).unwrap();
            assert_eq!(kernel.to_string(), spec);
            let half = Radical::from_rational(BigRational::new(BigInt::from(1), BigInt::from(2)));
            assert_eq!(
                zonal_coefficient(kernel, 0),
                Radical::pi_power(-1).mul(&half),
                "{spec}"
            );
        }
        let error = ZonalKernel::parse("cornette-shanks:1").unwrap_err();
        assert!(error.contains("g must be in (-1, 1)"), "{error}");
    }

    #[test]
    fn wrap_is_the_cosine_at_zero_and_keeps_its_integral() {
        for bands in [1, 3, 6] {
            assert_eq!(
                zonal_local(ZonalKernel::parse("wrap:0").unwrap(), bands),
                zonal_local(ZonalKernel::Cos, bands)
            );
        }
        // f_0 = ∫ Y_00·f dω = π/√(4π) = √π/2 at every W.
        let half = Radical::from_rational(BigRational::new(BigInt::from(1), BigInt::from(2)));
        for spec in ["wrap:0", "wrap:1/2", "wrap:1"] {
            let kernel = ZonalKernel::parse(spec).unwrap();
            assert_eq!(kernel.to_string(), spec);
            assert_eq!(
                zonal_coefficient(kernel, 0),
                Radical::pi_power(1).mul(&half),
                "{spec}"
            );
        }
        for (spec, says) in [
            ("wrap:-1/4", "W must be in [0, 1]"),
            ("wrap:2", "W must be in [0, 1]"),
            ("wrap", "wrap needs :W"),
        ] {
            let error = ZonalKernel::parse(spec).unwrap_err();
            assert!(error.contains(says), "{spec}: {error}");
        }
    }
}
