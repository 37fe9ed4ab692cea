//! The exact brackets against the reference numbers of docs/math.md, and the
//! exact identities they must satisfy.

use num_bigint::BigInt;
use num_rational::BigRational;
use shgen::brackets::{self, Bracket};
use shgen::exact::{Domain, Harmonic, Radical, basis, index, integrate_polynomial};

fn rational(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

#[test]
fn gaunt_non_zero_counts_match_the_documented_values() {
    let expected = [10, 83, 353, 1158, 2907, 6460, 12868, 23621];
    for (bands, want) in (2..=9).zip(expected) {
        assert_eq!(brackets::gaunt(bands).len(), want, "bands {bands}");
    }
}

#[test]
fn cosine_matrix_non_zero_counts_match_the_documented_values() {
    let expected = [6, 19, 42, 77, 126, 191, 274, 377];
    for (bands, want) in (2..=9).zip(expected) {
        assert_eq!(
            brackets::clamped_cosine_local(bands).len(),
            want,
            "bands {bands}"
        );
    }
}

#[test]
fn cosine_matrix_at_three_bands_matches_the_documented_values() {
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
    let k = brackets::clamped_cosine_local(3);
    assert_eq!(k.len(), expected.len());
    for &((i, j), want) in expected {
        let entry = k
            .iter()
            .find(|e| e.i == i && e.k == j)
            .unwrap_or_else(|| panic!("K{i},{j} missing"));
        assert!(
            (entry.value.to_f64() - want).abs() < 5e-8,
            "K{i},{j} = {}",
            entry.value
        );
    }
    // The rational ones are exact, and K0,2 = 1/(2√3) exactly.
    let at = |i: usize, j: usize| {
        k.iter()
            .find(|e| e.i == i && e.k == j)
            .unwrap()
            .value
            .clone()
    };
    assert_eq!(at(0, 0), Radical::from_rational(rational(1, 4)));
    assert_eq!(at(4, 4), Radical::from_rational(rational(5, 32)));
    assert_eq!(at(0, 2), Radical::sqrt(rational(1, 12)));
}

#[test]
fn clamped_cosine_zonal_coefficients_match_the_documented_values() {
    let expected = [
        0.886227, 1.023327, 0.495416, 0.0, -0.110778, 0.0, 0.049927, 0.0, -0.028547,
    ];
    for (l, want) in expected.iter().enumerate() {
        let z = brackets::clamped_cosine_zonal(l as u32);
        assert!((z.to_f64() - want).abs() < 5e-7, "z_{l} = {z}");
    }
}

#[test]
fn odd_zonal_coefficients_above_one_are_exactly_zero() {
    for l in (3..=31).step_by(2) {
        assert!(brackets::clamped_cosine_zonal(l).is_zero(), "z_{l}");
    }
}

#[test]
fn convolution_factors_follow_the_closed_form() {
    // Â_l = 2π·(−1)^(l/2−1)/((l+2)(l−1)) · l!/(2^l·((l/2)!)²) for even l ≥ 2.
    assert_eq!(
        brackets::clamped_cosine_convolution(0),
        Radical::pi_power(2)
    );
    assert_eq!(
        brackets::clamped_cosine_convolution(1),
        Radical::from_rational(rational(2, 3)).mul(&Radical::pi_power(2))
    );
    for l in (2..=16u32).step_by(2) {
        let half = shgen::exact::factorial(l / 2);
        let magnitude = BigRational::new(
            BigInt::from(2) * shgen::exact::factorial(l),
            BigInt::from((l + 2) * (l - 1)) * (BigInt::from(1) << l) * &half * &half,
        );
        let signed = if (l / 2 - 1) % 2 == 0 {
            magnitude
        } else {
            -magnitude
        };
        let want = Radical::from_rational(signed).mul(&Radical::pi_power(2));
        assert_eq!(brackets::clamped_cosine_convolution(l), want, "l = {l}");
    }
}

#[test]
fn irradiance_weights_match_ramamoorthi_hanrahan() {
    // √(4π)·K_0i at 3 bands weights L_i in the irradiance at n = +z. R&H's
    // constants have six decimals, so each weight is good to about 1e-6.
    let (c1, c2, c3, c4, c5) = (0.429043, 0.511664, 0.743125, 0.886227, 0.247708);
    let scale = brackets::diffuse_from_product();
    let k = brackets::clamped_cosine_local(3);
    let row0 = |i: usize| {
        k.iter()
            .find(|e| e.i == 0 && e.k == i)
            .map(|e| e.value.mul(&scale).to_f64())
            .unwrap_or(0.0)
    };
    // R&H: E(n) = c1 L22 (x²−y²) + c3 L20 z² + c4 L00 − c5 L20 + 2 c1 (L2−2 xy + L21 xz + L2−1 yz)
    //            + 2 c2 (L11 x + L1−1 y + L10 z). At n = +z only m = 0 terms survive.
    assert!((row0(index(0, 0)) - c4).abs() < 2.5e-6);
    assert!((row0(index(1, 0)) - 2.0 * c2).abs() < 2.5e-6);
    assert!((row0(index(2, 0)) - (c3 - c5)).abs() < 2.5e-6);
    for (l, m) in [(1, -1), (1, 1), (2, -2), (2, -1), (2, 1), (2, 2)] {
        assert_eq!(row0(index(l, m)), 0.0, "({l},{m})");
    }
    // c1 is the m = ±2 weight seen off-axis: Â_2·Y_22 normalisation.
    let a2 = brackets::clamped_cosine_convolution(2).to_f64();
    let y22 = Harmonic::new(2, 2).normalisation().to_f64();
    assert!((a2 * y22 - c1).abs() < 2.5e-6);
    // √(4π) = 3.5449077018110320546…, whose nearest f64 has these bits.
    assert_eq!(scale.to_f64().to_bits(), 0x400c_5bf8_91b4_ef6b);
}

#[test]
fn gaunt_with_constant_harmonic_is_exactly_delta_over_sqrt_four_pi() {
    let bands = 6;
    let one_over = Radical::one().div(&brackets::diffuse_from_product());
    let gaunt = brackets::gaunt(bands);
    let n = (bands * bands) as usize;
    for i in 0..n {
        for j in 0..n {
            let found = gaunt.iter().find(|e| e.i == i && e.j == j && e.k == 0);
            if i == j {
                assert_eq!(found.map(|e| &e.value), Some(&one_over), "Γ{i},{j},0");
            } else {
                assert!(found.is_none(), "Γ{i},{j},0 must be zero");
            }
        }
    }
}

#[test]
fn cosine_matrix_is_exactly_symmetric_and_diagonal_in_m() {
    let k = brackets::clamped_cosine_local(9);
    for e in &k {
        let mirror = k
            .iter()
            .find(|t| t.i == e.k && t.k == e.i)
            .expect("mirror entry");
        assert_eq!(mirror.value, e.value);
        assert_eq!(
            shgen::exact::degree_order(e.i).1,
            shgen::exact::degree_order(e.k).1
        );
    }
}

#[test]
fn separable_integration_agrees_with_monomial_integration() {
    // Γ and K through x, y, z polynomials and the closed-form monomial integrals.
    let harmonics = basis(4);
    let gaunt = brackets::gaunt(4);
    for (a, ha) in harmonics.iter().enumerate().step_by(3) {
        for (b, hb) in harmonics.iter().enumerate().step_by(2) {
            for (c, hc) in harmonics.iter().enumerate() {
                let p = ha.polynomial().mul(&hb.polynomial()).mul(&hc.polynomial());
                let integral = Radical::from_rational(integrate_polynomial(&p, Domain::Sphere))
                    .mul(&Radical::pi_power(2))
                    .mul(&ha.normalisation())
                    .mul(&hb.normalisation())
                    .mul(&hc.normalisation());
                let listed = gaunt
                    .iter()
                    .find(|e| e.i == a && e.j == b && e.k == c)
                    .map(|e| e.value.clone())
                    .unwrap_or_else(Radical::zero);
                assert_eq!(listed, integral, "Γ{a},{b},{c}");
            }
        }
    }
}

#[test]
fn every_bracket_supports_sixteen_bands() {
    for bracket in [Bracket::CosLocal, Bracket::CosZonal, Bracket::CosZh3] {
        assert!(!brackets::entries(bracket, 16, None).unwrap().is_empty());
    }
}

#[test]
fn radicals_print_and_round_exactly() {
    assert_eq!(Radical::sqrt(rational(3, 16)).to_string(), "sqrt(3/16)");
    let r = Radical::sqrt(rational(5, 7))
        .neg()
        .mul(&Radical::pi_power(-1));
    assert_eq!(r.to_string(), "-sqrt(5/7)/sqrt(pi)");
    assert_eq!(Radical::pi_power(1).to_string(), "sqrt(pi)");
    assert_eq!(Radical::from_rational(rational(1, 4)).to_string(), "1/4");
    let gaunt_000 = Radical::sqrt(rational(1, 4)).mul(&Radical::pi_power(-1));
    assert_eq!(gaunt_000.to_string(), "1/(2*sqrt(pi))");
    let a1 = Radical::from_rational(rational(2, 3)).mul(&Radical::pi_power(2));
    assert_eq!(a1.to_string(), "2*pi/3");
    assert_eq!(Radical::pi_power(2).to_f64(), std::f64::consts::PI);
    assert_eq!(Radical::pi_power(2).to_f32(), std::f32::consts::PI);
    assert_eq!(
        Radical::sqrt(rational(2, 1)).to_f64(),
        std::f64::consts::SQRT_2
    );
    assert_eq!(
        Radical::sqrt(rational(1, 2)).to_f32(),
        std::f32::consts::FRAC_1_SQRT_2
    );
    assert_eq!(Radical::pi_power(-2).to_f64(), std::f64::consts::FRAC_1_PI);
    assert_eq!(
        Radical::from_rational(rational(1, 3)).to_f32(),
        1.0f32 / 3.0
    );
}
