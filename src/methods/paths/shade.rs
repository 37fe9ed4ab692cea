//! The IR of each path's `shade` and `shade_rgb`: what [`Shading`] specifies, built.

use crate::brackets;
use crate::brackets::{Window, ZonalKernel, clamped_cosine_convolution, zonal_coefficient};
use crate::exact::{Radical, coefficient_count, degree_order, index};
use crate::ir::{Function, FunctionBuilder, FunctionId, Name, Operand, Role, Ty};

use super::{Path, Shading, products, takes_triple};
use crate::methods::Method;

pub(super) fn shade(shading: Shading) -> Function {
    let (bands, path, method, terms, kernel) = shading.parts();
    let mut f = FunctionBuilder::new(Name::Shade, doc(shading));
    let (local, world) = products(kernel);
    let inv_pi = Radical::pi_power(-2);
    let k = Ty::Array(coefficient_count(bands));
    let sh = Role::Sh { bands };
    if path == Path::Irradiance {
        let l = f.param("l", sh);
        let e = match method {
            Some(_) => {
                let albedo = f.param("albedo", Role::Weight).remove(0);
                let d = f.call(Name::DiffuseLocal, vec![l], Ty::Scalar).remove(0);
                f.mul(albedo, d)
            }
            None => {
                let n = f.param("n", Role::Direction);
                let albedo = f.param("albedo", Role::Weight).remove(0);
                let e = f.call(Name::Irradiance, vec![l, n], Ty::Scalar).remove(0);
                f.mul(albedo, e)
            }
        };
        let radiance = f.linear(vec![(inv_pi, e)]);
        return f.finish(Ty::Scalar, vec![radiance]);
    }
    let Inputs {
        first,
        second,
        normal,
        r,
        s,
        albedo,
        weight,
    } = Inputs::declare(&mut f, &shading, false);
    let albedo = albedo.map(|mut a| a.remove(0));
    if let (Some(packed), false) = (second.clone(), takes_triple(path, method, terms)) {
        // D = ∫ a·b dω = a·b, no product (Eq. 4).
        let d = f.call(Name::Dot, vec![first, packed], Ty::Scalar);
        let diffuse = f.mul(albedo.expect("the diffuse term"), d[0].clone());
        let radiance = f.linear(vec![(inv_pi, diffuse)]);
        return f.finish(Ty::Scalar, vec![radiance]);
    }
    let product = match second {
        Some(second) => f.call(Name::Triple, vec![first, second], k),
        None => first,
    };
    let mut radiance = Vec::new();
    // T, and r in T's frame.
    let (t, r) = match (method, normal) {
        (None, _) => (product, r),
        (Some(Method::Eq11), _) => (f.call(local, vec![product], k), r),
        (Some(Method::Eq11Rot), Some(n)) => {
            let angles = f.call(Name::NormalFrameAngles, vec![n], Ty::Vec4);
            let t = f.call(world, vec![product, angles.clone()], k);
            let r = r.map(|r| f.call(Name::RotateDirection, vec![r, angles], Ty::Vec3));
            (t, r)
        }
        (Some(m), Some(n)) => (f.call(m.function(), vec![product, n], k), r),
        (Some(_), None) => unreachable!("every method but eq11 takes n"),
    };
    if let Some(albedo) = albedo {
        // Eq. 9: ρ_d/π·D = ρ_d·(√(4π)/π)·T_0.
        let diffuse = f.mul(albedo, t[0].clone());
        radiance.push((brackets::diffuse_from_product().mul(&inv_pi), diffuse));
    }
    if let (Some(r), Some(weight)) = (r, weight) {
        let z = lobe_zonal(&mut f, bands, shading.lobe(), s);
        let lobe = f.call(Name::ZhRotate, vec![z, r], k);
        let specular = f.call(Name::Dot, vec![t, lobe], Ty::Scalar).remove(0);
        radiance.push((Radical::one(), f.mul(weight, specular)));
    }
    let radiance = f.linear(radiance);
    f.finish(Ty::Scalar, vec![radiance])
}

/// One line for the emitted code: the path, its method and its inputs.
fn doc(shading: Shading) -> String {
    let (_, path, method, terms, kernel) = shading.parts();
    let with = method.map_or(String::new(), |m| format!(", method {}", m.name()));
    let cone;
    let inputs = match path {
        Path::Magenta if kernel != ZonalKernel::Cos => {
            cone = format!(
                "L and cos separate, visibility the cone of the normal f = {}",
                kernel.formula()
            );
            &cone
        }
        Path::Magenta => "L (SH of incident radiance) and cos separate, no visibility",
        Path::Prt => "L and t_vis = P_N[V·cos⁺] precomputed per vertex",
        Path::CosLight => "t = P_N[L·cos⁺] precomputed per light and visibility v",
        Path::General => "L, visibility v and cos separate",
        Path::Transfer => "t = P_N[L·cos⁺] precomputed per vertex, no visibility",
        Path::Irradiance => "L alone, diffuse only: albedo/π·E(n)",
    };
    let lobe = shading.lobe().map_or(String::new(), |(lobe, window)| {
        let under = match window.is_none() {
            true => String::new(),
            false => format!(" under {window}"),
        };
        format!("; the specular lobe {lobe}{under}, its f_l as constants")
    });
    format!(
        "L_o = {} for one colour channel; path {}{with}: {inputs}{lobe}.",
        terms.radiance(),
        path.name()
    )
}

/// Whether `path` with `method` has an RGB `shade_rgb`: every path whose
/// product can move to the side shared by the channels, that is all but
/// the comparison methods eq5, eq10 and eq10-l3.
pub(super) fn has_rgb_shade(method: Option<Method>) -> bool {
    matches!(method, None | Some(Method::Eq11) | Some(Method::Eq11Rot))
}

/// `shade_rgb`: `shade` on RGB coefficients, one vec3 each, with an RGB
/// albedo, every product applied once to the side that the three channels
/// share (docs/math.md, "Shading many lights and channels").
///
/// L_o,c = albedo_c/π·⟨first_c, d⟩ + specular·⟨first_c, g⟩, with the
/// channel-independent vectors d and g:
/// - transfer: g = F, d = √(4π)·e_0;
/// - prt and cos-light: g = F ⊗ b (Γ is symmetric: ⟨F, a⊗b⟩ = ⟨a, F⊗b⟩), d = b;
/// - magenta with eq11: g = K·F_N, d = row 0 of K (√(4π)·K_i0);
/// - magenta with eq11-rot: both rotated back to the world frame (Rᵀ);
/// - general: b ⊗ the magenta vectors.
///
/// Irradiance: L_o,c = albedo_c/π·E_c(n), Y(n) once.
pub(super) fn shade_rgb(shading: Shading) -> Function {
    let (bands, path, method, terms, kernel) = shading.parts();
    let count = coefficient_count(bands);
    let k = Ty::Array(count);
    let mut f = FunctionBuilder::new(
        FunctionId::from(Name::Shade).rgb(),
        format!(
            "{} RGB: one vec3 per coefficient, albedo per channel, each product once for the three channels.",
            doc(shading).replace(" for one colour channel", "")
        ),
    );
    let (local, _) = products(kernel);
    let inv_pi = Radical::pi_power(-2);
    let rgb = Role::ShRgb { bands };
    let cosine_row = || -> Vec<Operand> {
        // √(4π)·K_i0: z_l of the clamped cosine (or f_l of the kernel) at i = (l, 0).
        let mut row = vec![Operand::Const(Radical::zero()); count];
        for l in 0..bands {
            row[index(l, 0)] = Operand::Const(zonal_coefficient(kernel, l));
        }
        row
    };
    let channel_dot = |f: &mut FunctionBuilder, first: &[Operand], c: usize, w: &[Operand]| {
        let terms = (0..count)
            .map(|i| {
                (
                    Radical::one(),
                    f.mul(first[3 * i + c].clone(), w[i].clone()),
                )
            })
            .collect();
        f.linear(terms)
    };
    if path == Path::Irradiance {
        let l = f.param("l", rgb);
        // 1/π folds into the weights, which the channels share.
        let weights: Vec<Operand> = match method {
            Some(_) => cosine_row()
                .into_iter()
                .map(|w| f.linear(vec![(inv_pi.clone(), w)]))
                .collect(),
            None => {
                let n = f.param("n", Role::Direction);
                let y = f.call(Name::Eval, vec![n], k);
                (0..count)
                    .map(|i| {
                        let convolution = clamped_cosine_convolution(degree_order(i).0);
                        f.linear(vec![(convolution.mul(&inv_pi), y[i].clone())])
                    })
                    .collect()
            }
        };
        let albedo = f.param("albedo", Role::Albedo);
        let out = (0..3)
            .map(|c| {
                let e = channel_dot(&mut f, &l, c, &weights);
                f.mul(albedo[c].clone(), e)
            })
            .collect();
        return f.finish(Ty::Vec3, out);
    }
    let Inputs {
        first,
        second,
        normal,
        r,
        s,
        albedo,
        weight,
    } = Inputs::declare(&mut f, &shading, true);
    let angles = normal
        .clone()
        .map(|n| f.call(Name::NormalFrameAngles, vec![n], Ty::Vec4));
    // The lobe in T's frame, once.
    let lobe = r.map(|r| {
        let r = match &angles {
            Some(angles) => f.call(Name::RotateDirection, vec![r, angles.clone()], Ty::Vec3),
            None => r,
        };
        let z = lobe_zonal(&mut f, bands, shading.lobe(), s);
        f.call(Name::ZhRotate, vec![z, r], k)
    });
    // The vectors that T's cosine product leaves on the lobe's side; D is
    // ⟨first, d⟩ times `d_scale`.
    let mut d_scale = Radical::one();
    let (mut g, mut d) = match method {
        None => {
            let mut e0 = vec![Operand::Const(Radical::zero()); count];
            e0[0] = Operand::Const(Radical::one());
            d_scale = brackets::diffuse_from_product();
            (lobe, e0)
        }
        Some(_) => {
            let g = lobe.map(|lobe| f.call(local, vec![lobe], k));
            match (&angles, &normal) {
                (Some(angles), Some(n)) => {
                    let g = g.map(|g| f.call(Name::RotateToWorld, vec![g, angles.clone()], k));
                    let zonal = (0..bands)
                        .map(|l| Operand::Const(zonal_coefficient(kernel, l)))
                        .collect();
                    let d = f.call(Name::ZhRotate, vec![zonal, n.clone()], k);
                    (g, d)
                }
                _ => (g, cosine_row()),
            }
        }
    };
    if let Some(b) = second {
        match method {
            // prt, cos-light: D = a·b exactly (Eq. 9), S against F ⊗ b.
            None => {
                g = g.map(|g| f.call(Name::Triple, vec![g, b.clone()], k));
                d = b;
                d_scale = Radical::one();
            }
            // general: V ⊗ both vectors.
            Some(_) => {
                g = g.map(|g| f.call(Name::Triple, vec![b.clone(), g], k));
                if terms.diffuse {
                    d = f.call(Name::Triple, vec![b, d], k);
                }
            }
        }
    }
    let out = (0..3)
        .map(|c| {
            let mut radiance = Vec::new();
            if let Some(albedo) = &albedo {
                let diffuse = channel_dot(&mut f, &first, c, &d);
                let scale = inv_pi.mul(&d_scale);
                radiance.push((scale, f.mul(albedo[c].clone(), diffuse)));
            }
            if let (Some(g), Some(weight)) = (&g, &weight) {
                let specular = channel_dot(&mut f, &first, c, g);
                radiance.push((Radical::one(), f.mul(weight.clone(), specular)));
            }
            f.linear(radiance)
        })
        .collect();
    f.finish(Ty::Vec3, out)
}

/// z_l of the specular lobe about +z: `phong_zh(s)`, or the fixed lobe's
/// f_l·w_l as constants.
fn lobe_zonal(
    f: &mut FunctionBuilder,
    bands: u32,
    lobe: Option<(ZonalKernel, Window)>,
    s: Option<Vec<Operand>>,
) -> Vec<Operand> {
    match lobe {
        Some((lobe, window)) => window
            .weights(bands)
            .iter()
            .zip(0..)
            .map(|(w, l)| {
                let f_l = zonal_coefficient(lobe, l);
                Operand::Const(f_l.mul(&Radical::from_rational(w.clone())))
            })
            .collect(),
        None => {
            let s = s.expect("the Phong lobe's exponent");
            f.call(Name::PhongZh, vec![s], Ty::Array(bands as usize))
        }
    }
}

/// The parameters of `shade` and `shade_rgb` on every path but irradiance,
/// in their order.
struct Inputs {
    /// The SH input, RGB in `shade_rgb`.
    first: Vec<Operand>,
    /// The visibility or transfer of prt, cos-light and general.
    second: Option<Vec<Operand>>,
    normal: Option<Vec<Operand>>,
    r: Option<Vec<Operand>>,
    s: Option<Vec<Operand>>,
    /// One component, or three in `shade_rgb`.
    albedo: Option<Vec<Operand>>,
    weight: Option<Operand>,
}

impl Inputs {
    fn declare(f: &mut FunctionBuilder, shading: &Shading, rgb: bool) -> Inputs {
        let (bands, path, method, terms, _) = shading.parts();
        let (first, second) = match path {
            Path::Magenta | Path::Irradiance => ("l", None),
            Path::Prt => ("l", Some("t_vis")),
            Path::CosLight => ("t", Some("v")),
            Path::General => ("l", Some("v")),
            Path::Transfer => ("t", None),
        };
        let sh = Role::Sh { bands };
        let first = f.param(first, if rgb { Role::ShRgb { bands } } else { sh });
        let second = second.map(|name| f.param(name, sh));
        let normal = method
            .filter(|m| *m != Method::Eq11)
            .map(|_| f.param("n", Role::Direction));
        let r = terms.specular.then(|| f.param("r", Role::Direction));
        let s = (terms.specular && shading.lobe().is_none()).then(|| f.param("s", Role::Exponent));
        let albedo_role = if rgb { Role::Albedo } else { Role::Weight };
        let albedo = terms.diffuse.then(|| f.param("albedo", albedo_role));
        let weight = terms
            .specular
            .then(|| f.param("specular", Role::Weight).remove(0));
        Inputs {
            first,
            second,
            normal,
            r,
            s,
            albedo,
            weight,
        }
    }
}
