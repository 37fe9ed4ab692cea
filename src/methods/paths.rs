//! The shading paths of the paper's Fig. 3, each one top-level function
//! `shade` returning the outgoing radiance L_o = ρ_d/π·D + k_s·S of one
//! colour channel (call it once per channel, or pass each channel's
//! coefficients separately).
//!
//! Common inputs: `r` is the unit reflection of the view direction about the
//! normal, `s` the Phong exponent, `albedo` ρ_d and `specular` the weight k_s.
//! The specular lobe is F = P_N[(s+1)/(2π)·max(0, r·ω)^s], built at run time
//! by `zh_rotate(phong_zh(s), r)`; S = Σ_k T_k F_k and, by Eq. 9,
//! D = √(4π)·T_0, where T is the product of everything but the lobe.
//! Arrays hold K = N² coefficients in ACN order; n and r are unit vectors
//! and s > −1.
//!
//! On prt and cos-light, T is P_N[L·V·cos⁺] (the triple product of the two
//! packed inputs), and Eq. 9 gives the double product exactly, one multiply
//! instead of K: √(4π)·(a ⊗ b)_0 = Σ_i a_i·b_i since Γ_ij0 = δ_ij/√(4π).
//!
//! | path | `shade` parameters | T |
//! |---|---|---|
//! | `magenta` | `l, n, r, s, albedo, specular` (`l, r, …` for eq11) | method(L, n) |
//! | `prt` | `l, t_vis, r, s, albedo, specular` | L ⊗ t_vis, t_vis = P_N[V·cos⁺] |
//! | `cos-light` | `t, v, r, s, albedo, specular` | t ⊗ V, t = P_N[L·cos⁺] |
//! | `general` | `l, v, n, r, s, albedo, specular` (`l, v, r, …` for eq11) | method(L ⊗ V, n) |
//! | `transfer` | `t, r, s, albedo, specular` | t = P_N[L·cos⁺] precomputed, no visibility |
//! | `irradiance` | `l, n, albedo` (`l, albedo` for eq11) | none: ρ_d/π·E(n), diffuse only |
//!
//! [`Terms`] drops the diffuse or the specular term with its inputs: without
//! the specular term, prt and cos-light need no product, D = a·b.
//!
//! Frames: with eq11-rot, `l` (and `v`) and `r` are in the world frame, and
//! `shade` rotates both into the normal frame of n. With eq11 everything is
//! already in the normal frame (n = +z, so there is no `n`). With eq5, eq10
//! and eq10-l3 everything is in the world frame. For prt and cos-light all
//! inputs share whatever frame the precomputation used.

use serde::Serialize;

use crate::bands::{Bands, MAX_BANDS};
use crate::brackets;
use crate::brackets::{ZonalKernel, clamped_cosine_convolution, zonal_coefficient};
use crate::error::{Error, Result};
use crate::exact::{Cut, Radical, coefficient_count, degree_order, index};
use crate::ir::{Function, FunctionBuilder, FunctionId, Module, Name, Operand, Role, Ty};

use super::irradiance::{diffuse_local, irradiance};
use super::products::mul_zonal;
use super::rgb::per_channel;
use super::rotation::{mul_zonal_world, normal_frame_angles, rotate_direction, rotate_to_world};
use super::zonal::{phong_zh, zh_rotate};
use super::{Method, TRIPLE_MAX_BANDS, dot, eval, triple};

crate::vocabulary::vocabulary! {
    "path";
    /// A path of Fig. 3: which functions are separate SH inputs at run time.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
    pub enum Path {
        /// The paper's evaluation path: L and cos separate, no visibility.
        Magenta = "magenta",
        /// Traditional PRT: the cosine packed with the visibility per vertex.
        Prt = "prt",
        /// The cosine packed with the light; visibility separate (dynamic).
        CosLight = "cos-light",
        /// L, V and cos all separate.
        General = "general",
        /// The cosine packed with the light and no visibility: T precomputed.
        Transfer = "transfer",
        /// The diffuse term alone, E(n) from row 0 of K (Ramamoorthi & Hanrahan at 3 bands).
        Irradiance = "irradiance",
    }
}

// The vocabulary table takes no `#[default]` on a variant.
#[allow(clippy::derivable_impls)]
impl Default for Path {
    fn default() -> Self {
        Path::Magenta
    }
}

/// The terms of L_o = ρ_d/π·D + k_s·S that `shade` computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Terms {
    /// albedo/π·D, from the product (Eq. 9).
    pub diffuse: bool,
    /// specular·S, the lobe against the product.
    pub specular: bool,
}

impl Terms {
    /// L_o = albedo/π·D + specular·S.
    pub const BOTH: Terms = Terms {
        diffuse: true,
        specular: true,
    };

    /// The diffuse term alone.
    pub const DIFFUSE: Terms = Terms {
        diffuse: true,
        specular: false,
    };

    /// The specular term alone.
    pub const SPECULAR: Terms = Terms {
        diffuse: false,
        specular: true,
    };

    /// The `--terms` value.
    pub fn names(self) -> &'static str {
        match (self.diffuse, self.specular) {
            (true, true) => "diffuse,specular",
            (true, false) => "diffuse",
            _ => "specular",
        }
    }

    /// L_o in the names of `shade`'s inputs.
    pub fn radiance(self) -> &'static str {
        match (self.diffuse, self.specular) {
            (true, true) => "albedo/π·D + specular·S",
            (true, false) => "albedo/π·D",
            _ => "specular·S",
        }
    }
}

impl Path {
    /// The method used when none is given: eq11-rot for the paths that
    /// multiply by the cosine at run time (world-frame input, exact cosine,
    /// the fewest operations of the world-frame methods), none for the others.
    /// Irradiance takes eq11 alone, for L in the normal frame.
    pub fn default_method(self) -> Option<Method> {
        match self {
            Path::Magenta | Path::General => Some(Method::Eq11Rot),
            Path::Prt | Path::CosLight | Path::Transfer | Path::Irradiance => None,
        }
    }

    /// The most bands of this path with `method`.
    pub fn max_bands(self, method: Option<Method>) -> u32 {
        match (self, method) {
            (Path::Magenta | Path::Irradiance, Some(m)) => m.max_bands(),
            (Path::General, Some(m)) => m.max_bands().min(TRIPLE_MAX_BANDS),
            (Path::Transfer | Path::Irradiance, None) => MAX_BANDS,
            _ => TRIPLE_MAX_BANDS,
        }
    }

    /// Whether this path runs at `bands` with its default method.
    pub fn supports(self, bands: Bands) -> bool {
        bands.get() <= self.max_bands(self.default_method())
    }
}

/// A path with its method and terms, checked to exist at a band count:
/// what a path's module is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shading {
    bands: Bands,
    path: Path,
    method: Option<Method>,
    terms: Terms,
    /// What the light is multiplied by: the clamped cosine, or the cosine
    /// through a visibility cone.
    kernel: ZonalKernel,
}

impl Shading {
    /// `path` at `bands` with `method` (none: [`Path::default_method`]),
    /// computing `terms`, or why that combination does not exist.
    /// Irradiance computes the diffuse term alone whatever `terms` say.
    pub fn new(bands: Bands, path: Path, method: Option<Method>, terms: Terms) -> Result<Shading> {
        let method = match (path, path.default_method(), method) {
            (Path::Irradiance, _, Some(Method::Eq11)) => Some(Method::Eq11),
            (Path::Irradiance, _, Some(m)) => {
                return Err(Error::usage(format!(
                    "path irradiance takes no method or eq11 (L in the normal frame), got {}",
                    m.name()
                )));
            }
            (_, None, Some(m)) => {
                return Err(Error::usage(format!(
                    "path {} takes no method, got {}",
                    path.name(),
                    m.name()
                )));
            }
            (_, default, given) => given.or(default),
        };
        let high = path.max_bands(method);
        if bands.get() > high {
            let with = method.map_or(String::new(), |m| format!(" with method {}", m.name()));
            return Err(Error::usage(format!(
                "path {}{with} supports 1 to {high} bands, got {bands}",
                path.name()
            )));
        }
        if !terms.diffuse && !terms.specular {
            return Err(Error::usage(format!(
                "{} needs the diffuse or the specular term",
                Name::Shade
            )));
        }
        if path == Path::Irradiance && !terms.diffuse {
            return Err(Error::usage(
                "path irradiance computes the diffuse term alone; the specular term does not apply",
            ));
        }
        let terms = if path == Path::Irradiance {
            Terms::DIFFUSE
        } else {
            terms
        };
        Ok(Shading {
            bands,
            path,
            method,
            terms,
            kernel: ZonalKernel::Cos,
        })
    }

    /// The magenta path with visibility a cone of half-angle acos `cone`
    /// around the normal: T = K^f·L for f = cos⁺·[z ≥ cone] (`cos-cap`), D
    /// from T_0 by Eq. 9 and S = ⟨T, F⟩ as for the cosine. No cone leaves
    /// the shading as it is.
    pub fn with_cone(self, cone: Option<Cut>) -> Result<Shading> {
        let Some(cone) = cone else {
            return Ok(self);
        };
        let kernel = ZonalKernel::parse(&format!("cos-cap:{cone}")).map_err(Error::usage)?;
        if self.path != Path::Magenta
            || !matches!(self.method, Some(Method::Eq11 | Method::Eq11Rot))
        {
            return Err(Error::usage(
                "a visibility cone is for the magenta path with eq11 or eq11-rot",
            ));
        }
        Ok(Shading { kernel, ..self })
    }

    /// The function the light is multiplied by.
    pub fn kernel(self) -> ZonalKernel {
        self.kernel
    }

    /// Bands as a count, path, method, terms and kernel.
    fn parts(self) -> (u32, Path, Option<Method>, Terms, ZonalKernel) {
        (
            self.bands.get(),
            self.path,
            self.method,
            self.terms,
            self.kernel,
        )
    }

    /// The function that forms T, if the path forms it at run time.
    pub fn product(self) -> Option<Name> {
        let (local, world) = products(self.kernel);
        self.method.map(|method| match method {
            Method::Eq11 => local,
            Method::Eq11Rot => world,
            other => other.function(),
        })
    }

    /// The band count.
    pub fn bands(self) -> Bands {
        self.bands
    }

    /// The Fig. 3 path.
    pub fn path(self) -> Path {
        self.path
    }

    /// The method, after the path's default.
    pub fn method(self) -> Option<Method> {
        self.method
    }

    /// The terms of L_o it computes.
    pub fn terms(self) -> Terms {
        self.terms
    }

    /// The module: `shade` and exactly the functions it reaches, unoptimised.
    pub fn module(self) -> Module {
        let Shading {
            bands,
            path,
            method,
            terms,
            kernel,
        } = self;
        let bands = bands.get();
        // What `shade` calls, in dependency order; reachable_from drops the rest.
        let mut module = Module::default();
        module.add(eval(bands));
        module.add(dot(bands));
        if terms.specular {
            module.add(phong_zh(bands));
            module.add(zh_rotate(bands));
        }
        if takes_triple(path, method, terms) {
            module.add(triple(bands));
        }
        match (path, method) {
            (Path::Irradiance, Some(_)) => module.add(diffuse_local(bands)),
            (Path::Irradiance, None) => module.add(irradiance(bands)),
            (_, Some(method)) => method.add_to(&mut module, bands),
            (_, None) => {}
        }
        if kernel != ZonalKernel::Cos {
            module.add(mul_zonal(kernel, bands));
            if method == Some(Method::Eq11Rot) {
                module.add(mul_zonal_world(kernel, bands));
            }
        }
        if method == Some(Method::Eq11Rot) {
            module.add_native(normal_frame_angles());
            module.add(rotate_direction());
            module.add(rotate_to_world(bands));
            // shade_rgb rotates row 0 of K to n.
            module.add(zh_rotate(bands));
        }
        let shade = shade(self);
        let rgb = has_rgb_shade(method).then(|| shade_rgb(self));
        module.add(shade);
        let mut roots = vec![FunctionId::from(Name::Shade)];
        if let Some(rgb) = rgb {
            roots.push(rgb.id);
            module.add(rgb);
        }
        module.reachable_from(&roots)
    }

    /// [`Shading::module`] with `shade_rgb` computed the old way, `shade`
    /// once per colour channel: what validation holds `shade_rgb` to.
    pub fn reference_module(self) -> Module {
        let mut module = self.module();
        let rgb = FunctionId::from(Name::Shade).rgb();
        if let Some(position) = module.functions.iter().position(|f| f.id == rgb) {
            let shade = module
                .function(Name::Shade)
                .expect("a path has its shading function");
            module.functions[position] = per_channel(shade, &["albedo"]);
        }
        module
    }
}

/// Whether `shade` forms the product L·V (or L·t_vis, t·v): not when a
/// precomputed path without a method needs only the diffuse term, D = a·b.
fn takes_triple(path: Path, method: Option<Method>, terms: Terms) -> bool {
    matches!(path, Path::Prt | Path::CosLight | Path::General)
        && (method.is_some() || terms.specular)
}

/// The product by `kernel` in the normal frame, and for world-frame L.
fn products(kernel: ZonalKernel) -> (Name, Name) {
    match kernel {
        ZonalKernel::Cos => (Name::MulCos, Name::MulCosWorld),
        kernel => (Name::MulZonal(kernel), Name::MulZonalWorld(kernel)),
    }
}

fn shade(shading: Shading) -> Function {
    let (bands, path, method, terms, kernel) = shading.parts();
    let mut f = FunctionBuilder::new(Name::Shade, doc(path, method, terms, kernel));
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
    } = Inputs::declare(&mut f, bands, path, method, terms, false);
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
    if let (Some(s), Some(r), Some(weight)) = (s, r, weight) {
        let z = f.call(Name::PhongZh, vec![s], Ty::Array(bands as usize));
        let lobe = f.call(Name::ZhRotate, vec![z, r], k);
        let specular = f.call(Name::Dot, vec![t, lobe], Ty::Scalar).remove(0);
        radiance.push((Radical::one(), f.mul(weight, specular)));
    }
    let radiance = f.linear(radiance);
    f.finish(Ty::Scalar, vec![radiance])
}

/// One line for the emitted code: the path, its method and its inputs.
fn doc(path: Path, method: Option<Method>, terms: Terms, kernel: ZonalKernel) -> String {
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
    format!(
        "L_o = {} for one colour channel; path {}{with}: {inputs}.",
        terms.radiance(),
        path.name()
    )
}

/// Whether `path` with `method` has an RGB `shade_rgb`: every path whose
/// product can move to the side shared by the channels, that is all but
/// the comparison methods eq5, eq10 and eq10-l3.
fn has_rgb_shade(method: Option<Method>) -> bool {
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
fn shade_rgb(shading: Shading) -> Function {
    let (bands, path, method, terms, kernel) = shading.parts();
    let count = coefficient_count(bands);
    let k = Ty::Array(count);
    let mut f = FunctionBuilder::new(
        FunctionId::from(Name::Shade).rgb(),
        format!(
            "{} RGB: one vec3 per coefficient, albedo per channel, each product once for the three channels.",
            doc(path, method, terms, kernel).replace(" for one colour channel", "")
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
    } = Inputs::declare(&mut f, bands, path, method, terms, true);
    let angles = normal
        .clone()
        .map(|n| f.call(Name::NormalFrameAngles, vec![n], Ty::Vec4));
    // The lobe in T's frame, once.
    let lobe = r.zip(s).map(|(r, s)| {
        let r = match &angles {
            Some(angles) => f.call(Name::RotateDirection, vec![r, angles.clone()], Ty::Vec3),
            None => r,
        };
        let z = f.call(Name::PhongZh, vec![s], Ty::Array(bands as usize));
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
    fn declare(
        f: &mut FunctionBuilder,
        bands: u32,
        path: Path,
        method: Option<Method>,
        terms: Terms,
        rgb: bool,
    ) -> Inputs {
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
        let (r, s) = terms
            .specular
            .then(|| (f.param("r", Role::Direction), f.param("s", Role::Exponent)))
            .unzip();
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
