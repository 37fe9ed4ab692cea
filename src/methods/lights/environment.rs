//! `environment_light`: an RGB SH environment in the world frame, G rotated
//! back band by band and each rotated band taken at once.

use crate::brackets::clamped_cosine_zonal;
use crate::exact::{Radical, index};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

use super::super::eval::{Form, Legendre, complex_step};
use super::super::rotation::{x90_band_product, z_rotation_band};
use super::{Point, accumulate, point_scale, rotation_factor};

/// `environment_light(point, l: array<vec3<f32>, N²>) -> vec3`: an RGB SH
/// environment in the world frame. G is rotated back to the world frame
/// once, and D reads the zonal coefficients of L about n.
///
/// Band by band, so that nothing waits: band l of G is rotated (R⁻¹ =
/// Z(−α)·X(−90°)·Z(−β)·X(+90°), the point's scale folded into the first
/// X's constants), and at once, for each of its coefficients, the three
/// channels of L take their part of S and, where cos_l ≠ 0, of D with
/// Y_lm(n) from recurrences carried in l for every order.
pub fn environment_light(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::EnvironmentLight,
        "RGB radiance from an RGB SH environment in the world frame: ⟨Rᵀ·G, L⟩ per channel, and D from the zonal coefficients of L about n.",
    );
    let point = Point::split(f.param("point", Role::ShadingPoint { bands }), bands);
    let l = f.param("l", Role::ShRgb { bands });
    let [cos_a, sin_a, cos_b, sin_b] = [0, 1, 2, 3].map(|i| point.angles[i].clone());
    // The rotation's powers (cos mα, sin mα) and (cos mβ, sin mβ), and
    // sin^m θ for Y(n), each made when a band first needs it.
    let unit = || {
        (
            Operand::Const(Radical::one()),
            Operand::Const(Radical::zero()),
        )
    };
    let mut alpha: (Vec<Operand>, Vec<Operand>) = (vec![unit().0], vec![unit().1]);
    let mut beta = alpha.clone();
    // n = (sin θ cos φ, sin θ sin φ, cos θ) with α = −φ and β = −θ:
    // Y_l,±m(n) = P̃_lm(cos θ)·sin^m θ·(cos mα, −sin mα).
    let sin_theta = f.linear(vec![(Radical::from_integer(-1), sin_b.clone())]);
    let mut sin_power = Operand::Const(Radical::one());
    let mut legendre: Vec<Legendre> = Vec::new();
    let mut specular: [Option<Operand>; 3] = [None, None, None];
    let mut diffuse: [Option<Operand>; 3] = [None, None, None];
    for degree in 0..bands {
        if degree > 0 {
            for (powers, (c, s)) in [
                (&mut alpha, (&cos_a, &sin_a)),
                (&mut beta, (&cos_b, &sin_b)),
            ] {
                let last = (
                    powers.0[degree as usize - 1].clone(),
                    powers.1[degree as usize - 1].clone(),
                );
                let (cos_m, sin_m) = complex_step(&mut f, c, s, &last);
                powers.0.push(cos_m);
                powers.1.push(sin_m);
            }
            sin_power = f.mul(sin_power, sin_theta.clone());
        }
        let first = index(degree, -(degree as i32));
        let size = 2 * degree as usize + 1;
        let divisors: Vec<Radical> = (0..size)
            .map(|j| point_scale(degree, j as i32 - degree as i32))
            .collect();
        let mut band = x90_band_product(
            &mut f,
            &point.g[first..first + size],
            degree,
            false,
            Some(&divisors),
        );
        z_rotation_band(&mut f, &mut band, degree, &beta, true);
        let mut band = x90_band_product(&mut f, &band, degree, true, None);
        z_rotation_band(&mut f, &mut band, degree, &alpha, true);
        for (j, world) in band.iter().enumerate() {
            for c in 0..3 {
                let product = f.mul(world.clone(), l[3 * (first + j) + c].clone());
                accumulate(&mut f, &mut specular[c], product);
            }
        }
        // Y_l,m(n) for every order m ≤ l, each recurrence one degree on.
        legendre.push(Legendre::new(degree, Form::Normalised));
        let cosine = clamped_cosine_zonal(degree);
        let mut zonal: [Option<Operand>; 3] = [None, None, None];
        for (m, recurrence) in legendre.iter_mut().enumerate() {
            let start = f.linear(vec![(
                Legendre::first(m as u32, Form::Normalised),
                sin_power.clone(),
            )]);
            let value = recurrence.next(&mut f, &cos_b, start);
            if cosine.is_zero() {
                continue;
            }
            let orders: Vec<(i32, Operand)> = match m {
                0 => vec![(0, value)],
                m => {
                    let positive = f.mul(value.clone(), alpha.0[m].clone());
                    let negative = f.mul(value, alpha.1[m].clone());
                    let negative = f.linear(vec![(Radical::from_integer(-1), negative)]);
                    vec![(m as i32, positive), (-(m as i32), negative)]
                }
            };
            for (order, y) in orders {
                let i = index(degree, order);
                for c in 0..3 {
                    let product = f.mul(l[3 * i + c].clone(), y.clone());
                    accumulate(&mut f, &mut zonal[c], product);
                }
            }
        }
        if !cosine.is_zero() {
            let factor = cosine.mul(&rotation_factor(degree));
            for c in 0..3 {
                let sum = zonal[c].take().expect("the band has terms");
                let term = f.linear(vec![(factor.clone(), sum)]);
                accumulate(&mut f, &mut diffuse[c], term);
            }
        }
    }
    let out = (0..3)
        .map(|c| {
            let d = diffuse[c].take().expect("band 0 has a diffuse term");
            let s = specular[c].take().expect("band 0 has a specular term");
            let diffuse = f.mul(point.albedo_over_pi[c].clone(), d);
            f.add(diffuse, s)
        })
        .collect();
    f.finish(Ty::Vec3, out)
}
