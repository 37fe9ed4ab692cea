//! Engine-grade shading on the magenta path: RGB lights, each product on the
//! side that varies neither with the colour channel nor with the light
//! (docs/math.md, "Shading many lights and channels").
//!
//! K is symmetric, so the specular term S = ⟨F_N, K·L_N⟩ = ⟨K·F_N, L_N⟩:
//! `shading_point` computes G = K·F_N once per point from the lobe, which is
//! scalar, and every light and channel then costs one dot product. The
//! diffuse term D = Σ_l z_l^cos·(L_N)_l0 needs only the zonal coefficients of
//! the light in the normal frame.
//!
//! - A spherical or directional light is zonal about its direction d:
//!   L_lm = ẑ_l·Y_lm(d_N) with ẑ_l = √(4π/(2l+1))·z_l (z_l from `cap_zh`, and
//!   ẑ_l = 1 for the N-band projection of a delta). Its direction is rotated
//!   into the normal frame, not its N² coefficients.
//! - An RGB environment in the world frame: ⟨G_N, R·L⟩ = ⟨Rᵀ·G_N, L⟩, so G,
//!   which is scalar, is rotated back to the world frame once instead of L
//!   once per channel; (L_N)_l0 = √(4π/(2l+1))·Σ_m L_lm·Y_lm(n) by the
//!   addition theorem.
//!
//! A shading point is `array<f32, N² + 7>`: G (N²; the specular weight is
//! folded in, and each G_lm is held times its exact [`point_scale`]),
//! albedo/π (3), then the normal frame's angles (cos α, sin α, cos β,
//! sin β) (4).

use serde::Serialize;

use crate::brackets::clamped_cosine_zonal;
use crate::exact::{Radical, coefficient_count, degree_order, index};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

use super::eval::{Form, legendre_scale, stream_legendre};
use super::products::rows;

mod composite;
mod environment;
mod set;
pub use composite::{lights_module, per_channel_module, per_channel_reference};
pub(super) use composite::{shade_directional_light, shade_environment, shade_sphere_light};
pub use environment::environment_light;
pub use set::{LightBuffers, LightSet, MAX_BINDING, MAX_GROUP, UNROLL_LIMIT};

/// The parts of a shading point, by offset.
struct Point {
    g: Vec<Operand>,
    albedo_over_pi: Vec<Operand>,
    angles: Vec<Operand>,
}

impl Point {
    fn split(point: Vec<Operand>, bands: u32) -> Point {
        let count = coefficient_count(bands);
        Point {
            g: point[..count].to_vec(),
            albedo_over_pi: point[count..count + 3].to_vec(),
            angles: point[count + 3..].to_vec(),
        }
    }
}

/// √(4π/(2l+1)): ẑ_l = √(4π/(2l+1))·z_l rotates a zonal function.
fn rotation_factor(l: u32) -> Radical {
    Radical::sqrt(num_rational::BigRational::new(4.into(), (2 * l + 1).into()))
        .mul(&Radical::pi_power(1))
}

/// `shading_point(n, r, s, albedo, specular) -> array<f32, N² + 7>`: G =
/// specular·K·F_N with F_N the normalised Phong lobe of exponent s about
/// the reflection vector r, in the normal frame of n; albedo/π; the angles.
pub fn shading_point(bands: u32) -> Function {
    let count = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        Name::ShadingPoint,
        format!(
            "Once per shading point: G = specular·K·F_N (Phong lobe of exponent s about r, normal frame of n), albedo/π, and {}(n); array<f32, {count} + 7>.",
            Name::NormalFrameAngles
        ),
    );
    let n = f.param("n", Role::Direction);
    let r = f.param("r", Role::Direction);
    let s = f.param("s", Role::Exponent);
    let albedo = f.param("albedo", Role::Albedo);
    let specular = f.param("specular", Role::Weight).remove(0);
    let angles = f.call(Name::NormalFrameAngles, vec![n], Ty::Vec4);
    let r_local = f.call(Name::RotateDirection, vec![r, angles.clone()], Ty::Vec3);
    let zonal = f.call(Name::PhongZh, vec![s], Ty::Array(bands as usize));
    // The specular weight on the N zonal coefficients, not on the N² of G.
    let weighted: Vec<Operand> = zonal
        .into_iter()
        .map(|z| f.mul(specular.clone(), z))
        .collect();
    let g = lobe_times_cosine(&mut f, bands, &weighted, r_local);
    let inv_pi = Radical::pi_power(-2);
    let albedo_over_pi: Vec<Operand> = albedo
        .into_iter()
        .map(|a| f.linear(vec![(inv_pi.clone(), a)]))
        .collect();
    let outputs = g.into_iter().chain(albedo_over_pi).chain(angles).collect();
    f.finish(Ty::Array(count + 7), outputs)
}

/// `total` + `term`, in the order the terms come; the first term alone.
fn accumulate(f: &mut FunctionBuilder, total: &mut Option<Operand>, term: Operand) {
    *total = Some(match total.take() {
        None => term,
        Some(sum) => f.add(sum, term),
    });
}

/// The exact factor by which a shading point holds G_lm: √(4π/(2l+1))·s_l|m|,
/// with s the scale of the monic Legendre factor (`Form::Monic`). Folded
/// into K's constants at the shading point, it leaves each light's
/// recurrence one multiply and one fused add per degree, and its bands'
/// sums without their √(4π/(2l+1)).
pub fn point_scale(l: u32, m: i32) -> Radical {
    rotation_factor(l).mul(&legendre_scale(l, m.unsigned_abs()))
}

/// G·[`point_scale`] = K·F_N for the lobe F_N = √(4π/(2l+1))·z_l·Y_lm(d)
/// (as `zh_rotate` makes it), built m-block by m-block: K couples only
/// equal orders, so G's block for ±m is summed as soon as the recurrence
/// has made F's, and F's block dies before the next is made (docs/math.md,
/// "Register pressure"). The lobe is made as z_l·Q_lm·(cos mφ, sin mφ), its
/// scale folded into K's constants with G's.
fn lobe_times_cosine(
    f: &mut FunctionBuilder,
    bands: u32,
    zonal: &[Operand],
    d: Vec<Operand>,
) -> Vec<Operand> {
    let count = coefficient_count(bands);
    let rows = rows(crate::brackets::clamped_cosine_local(bands), count);
    let scale: Vec<Radical> = (0..count)
        .map(|i| {
            let (l, m) = degree_order(i);
            point_scale(l, m)
        })
        .collect();
    let mut lobe: Vec<Option<Operand>> = vec![None; count];
    let mut g = vec![Operand::Const(Radical::zero()); count];
    let direction = [d[0].clone(), d[1].clone(), d[2].clone()];
    stream_legendre(
        f,
        direction,
        bands,
        Form::Monic,
        |f, l, m, q, (cos_m, sin_m)| {
            let zq = f.mul(zonal[l as usize].clone(), q);
            if m == 0 {
                lobe[index(l, 0)] = Some(zq);
            } else {
                let signed = m as i32;
                lobe[index(l, signed)] = Some(f.mul(zq.clone(), cos_m.clone()));
                lobe[index(l, -signed)] = Some(f.mul(zq, sin_m.clone()));
            }
            // Orders ±m are complete at their last degree.
            if l + 1 == bands {
                for k in (0..count).filter(|&k| degree_order(k).1.unsigned_abs() == m) {
                    let terms = rows[k]
                        .iter()
                        .map(|(c, i)| {
                            let input = lobe[*i].clone().expect("K couples only equal orders");
                            (c.mul(&scale[k]).mul(&scale[*i]), input)
                        })
                        .collect();
                    g[k] = f.linear(terms);
                }
            }
        },
    );
    g
}

/// (D, S) of a light zonal about the normal-frame direction `d`, with
/// ẑ_l = √(4π/(2l+1))·z_l from `zonal` (None: a delta, ẑ_l = 1), against
/// the shading point's scaled G (G_lm·[`point_scale`]).
///
/// The harmonics stream m-major into the sums as the recurrence makes them
/// (docs/isa.md, "The IR's live values"): band l's sum closes when m reaches
/// l, and D takes each Y_l0 as it comes, so a light keeps a handful of
/// values live beside G, whatever the band count. With the scale in G,
/// G_lm·Y_lm = (G_lm·scale)·Q_lm·(cos, sin)/√(4π/(2l+1)), so a band's sum
/// takes z_l alone; orders ±m share Q_lm: Q·(G⁺·cos mφ + G⁻·sin mφ).
fn zonal_light(
    f: &mut FunctionBuilder,
    bands: u32,
    g: &[Operand],
    d: Vec<Operand>,
    zonal: Option<&[Operand]>,
) -> (Operand, Operand) {
    let mut sums: Vec<Option<Operand>> = vec![None; bands as usize];
    let mut specular: Option<Operand> = None;
    let mut diffuse: Option<Operand> = None;
    let direction = [d[0].clone(), d[1].clone(), d[2].clone()];
    stream_legendre(
        f,
        direction,
        bands,
        Form::Monic,
        |f, l, m, q, (cos_m, sin_m)| {
            let product = if m == 0 {
                let cosine = clamped_cosine_zonal(l);
                if !cosine.is_zero() {
                    // cos_l·ẑ_l·Y_l0 = cos_l·√(4π/(2l+1))·s_l0·z_l·Q_l0.
                    let factor = cosine.mul(&legendre_scale(l, 0));
                    let term = match zonal {
                        Some(z) => {
                            let zq = f.mul(z[l as usize].clone(), q.clone());
                            f.linear(vec![(factor.mul(&rotation_factor(l)), zq)])
                        }
                        None => f.linear(vec![(factor, q.clone())]),
                    };
                    accumulate(f, &mut diffuse, term);
                }
                f.mul(g[index(l, 0)].clone(), q)
            } else {
                let signed = m as i32;
                let positive = f.mul(g[index(l, signed)].clone(), cos_m.clone());
                let negative = f.mul(g[index(l, -signed)].clone(), sin_m.clone());
                let azimuthal = f.add(positive, negative);
                f.mul(q, azimuthal)
            };
            let band = &mut sums[l as usize];
            accumulate(f, band, product);
            // Band l is complete once its last order, m = l, is in.
            if m == l {
                let sum = band.take().expect("the band has terms");
                let term = match zonal {
                    Some(z) => f.mul(z[l as usize].clone(), sum),
                    None => f.linear(vec![(Radical::one().div(&rotation_factor(l)), sum)]),
                };
                accumulate(f, &mut specular, term);
            }
        },
    );
    let zero = || Operand::Const(Radical::zero());
    (diffuse.unwrap_or_else(zero), specular.unwrap_or_else(zero))
}

/// radiance ⊙ (albedo/π·D + S), per channel.
fn rgb(
    f: &mut FunctionBuilder,
    albedo_over_pi: &[Operand],
    d: &Operand,
    s: &Operand,
    radiance: &[Operand],
) -> Vec<Operand> {
    (0..3)
        .map(|c| {
            let diffuse = f.mul(albedo_over_pi[c].clone(), d.clone());
            let sum = f.add(diffuse, s.clone());
            f.mul(radiance[c].clone(), sum)
        })
        .collect()
}

/// `sphere_light(point, direction, cos_half, radiance) -> vec3`: a sphere of
/// uniform RGB radiance seen under the half-angle α (cos α = `cos_half`)
/// in the world direction `direction`.
pub fn sphere_light(bands: u32) -> Function {
    let doc = format!(
        "RGB radiance from a spherical light: world direction d, cos of its half-angle, RGB radiance; ZH by {}.",
        Name::CapZh
    );
    light_about_direction(Name::SphereLight, doc, bands, true)
}

/// `directional_light(point, direction, radiance) -> vec3`: the N-band
/// projection of a delta of RGB irradiance `radiance` from `direction`.
pub fn directional_light(bands: u32) -> Function {
    let doc = "RGB radiance from a directional light: world direction d and RGB irradiance, the N-band projection of a delta.";
    light_about_direction(Name::DirectionalLight, doc, bands, false)
}

/// A light zonal about its world direction, rotated into the normal frame:
/// a sphere's ZH from its `cos_half` by `cap_zh` (`sphere`), or a delta's.
fn light_about_direction(name: Name, doc: impl Into<String>, bands: u32, sphere: bool) -> Function {
    let mut f = FunctionBuilder::new(name, doc);
    let point = Point::split(f.param("point", Role::ShadingPoint { bands }), bands);
    let direction = f.param("direction", Role::Direction);
    let cos_half = sphere.then(|| f.param("cos_half", Role::CapCosine));
    let radiance = f.param("radiance", Role::Radiance);
    let local = f.call(
        Name::RotateDirection,
        vec![direction, point.angles.clone()],
        Ty::Vec3,
    );
    let zonal = cos_half.map(|c| f.call(Name::CapZh, vec![c], Ty::Array(bands as usize)));
    let (d, s) = zonal_light(&mut f, bands, &point.g, local, zonal.as_deref());
    let out = rgb(&mut f, &point.albedo_over_pi, &d, &s, &radiance);
    f.finish(Ty::Vec3, out)
}

/// A kind of light of the light list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Light {
    Sphere,
    Directional,
    Environment,
}

impl Light {
    pub const ALL: [Light; 3] = [Light::Sphere, Light::Directional, Light::Environment];

    /// The prefix of its parameters in a light set's `shade`.
    fn name(self) -> &'static str {
        match self {
            Light::Sphere => "sphere",
            Light::Directional => "directional",
            Light::Environment => "environment",
        }
    }

    /// The light-list function that shades one light of this kind.
    pub fn function(self) -> Name {
        match self {
            Light::Sphere => Name::SphereLight,
            Light::Directional => Name::DirectionalLight,
            Light::Environment => Name::EnvironmentLight,
        }
    }

    fn composite(self) -> Name {
        match self {
            Light::Sphere => Name::ShadeSphereLight,
            Light::Directional => Name::ShadeDirectionalLight,
            Light::Environment => Name::ShadeEnvironment,
        }
    }

    fn params(self, f: &mut FunctionBuilder, bands: u32) -> Vec<Vec<Operand>> {
        self.params_named(f, bands, "")
    }

    /// Its parameters, each name after `prefix`.
    fn params_named(self, f: &mut FunctionBuilder, bands: u32, prefix: &str) -> Vec<Vec<Operand>> {
        let mut param = |name: &str, role| f.param(&format!("{prefix}{name}"), role);
        match self {
            Light::Sphere => vec![
                param("direction", Role::Direction),
                param("cos_half", Role::CapCosine),
                param("radiance", Role::Radiance),
            ],
            Light::Directional => vec![
                param("direction", Role::Direction),
                param("radiance", Role::Radiance),
            ],
            Light::Environment => vec![param("l", Role::ShRgb { bands })],
        }
    }
}
