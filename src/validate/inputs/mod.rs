//! Inputs of the validation batches: for each parameter [`Role`], labelled
//! hard cases and a seeded random generator.
//!
//! Extension point: a new kind of parameter (as `CapCosine`, `Exponent` and
//! `Zonal` were) is one more [`Role`] variant, given by the builder that
//! declares the parameter, with its hard cases and its random draw here.
//!
//! `probes` makes the probe-like parameters' values from lights,
//! `coefficients` the labelled SH cases computed once per band count, and
//! `directions` the hard directions; this file draws the records.

mod coefficients;
mod directions;
mod probes;
mod rotations;

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use crate::ir::Role;

use coefficients::{
    TINT, grazing_caps, magnitudes, random_shading_point, shading_points, zonal_lobes,
};
use directions::{angles_of, hard_directions, normalise};
use probes::{Lights, hard_probes, probe_value, random_lights};
use rotations::{column_major_f32, from_quaternion, hard_rotations};

/// Finite records per function, hard cases included.
pub const RECORDS: usize = 512;

/// One call's arguments, exactly as the GPU receives them, and what they are.
#[derive(Clone, Debug)]
pub struct Record {
    pub label: String,
    pub args: Vec<Vec<f32>>,
}

impl Record {
    /// The arguments widened to f64 (exactly).
    pub fn args_f64(&self) -> Vec<Vec<f64>> {
        self.args
            .iter()
            .map(|arg| arg.iter().map(|&x| f64::from(x)).collect())
            .collect()
    }
}

/// Labelled hard cases for a parameter called `name` of role `role`.
fn hard_cases(role: Role, name: &str) -> Vec<(String, Vec<f32>)> {
    match role {
        Role::Direction => hard_directions()
            .into_iter()
            .map(|(label, d)| (format!("{name} {label}"), to_f32(&d)))
            .collect(),
        Role::Position => [[0.0; 3], [1.0, -2.0, 0.5], [1e3, 0.0, -1e3]]
            .iter()
            .map(|p| (format!("{name} = {p:?}"), to_f32(p)))
            .collect(),
        Role::FrameAngles => hard_directions()
            .into_iter()
            .map(|(label, n)| (format!("angles of normal {label}"), angles_of(n)))
            .collect(),
        Role::Rotation => hard_rotations()
            .into_iter()
            .map(|(label, m)| (format!("{name} {label}"), column_major_f32(&m)))
            .collect(),
        Role::Sh { bands } => {
            let mut cases = magnitudes(name, role.ty().components());
            cases.extend(
                grazing_caps(bands)
                    .iter()
                    .map(|(label, values)| (format!("{name} {label}"), to_f32(values))),
            );
            cases
        }
        Role::Zonal { bands } => {
            let mut cases = magnitudes(name, role.ty().components());
            cases.extend(
                zonal_lobes(bands)
                    .iter()
                    .map(|(label, values)| (format!("{name} of {label}"), to_f32(values))),
            );
            cases
        }
        Role::ShRgb { bands } | Role::ShRgbPacked { bands } | Role::ShRgbPadded { bands } => {
            let mut cases = magnitudes(name, role.ty().components());
            let padding = role.ty().components() - 3 * (bands * bands) as usize;
            // Grazing caps, tinted differently per channel.
            cases.extend(grazing_caps(bands).iter().map(|(label, values)| {
                let mut rgb: Vec<f64> = values.iter().flat_map(|&v| TINT.map(|t| t * v)).collect();
                rgb.resize(rgb.len() + padding, 0.0);
                (format!("{name} tinted {label}"), to_f32(&rgb))
            }));
            cases
        }
        Role::Radiance => [[0.0; 3], [1.0; 3], [1e-6; 3], [1e6, 1.0, 1e-6], TINT]
            .iter()
            .map(|rgb| (format!("{name} = {rgb:?}"), to_f32(rgb)))
            .collect(),
        Role::Albedo => [[0.0; 3], [1.0; 3], [0.6, 0.5, 0.4]]
            .iter()
            .map(|rgb| (format!("{name} = {rgb:?}"), to_f32(rgb)))
            .collect(),
        Role::ShadingPoint { bands } => shading_points(bands)
            .iter()
            .map(|(label, values)| (format!("{name} of {label}"), to_f32(values)))
            .collect(),
        Role::Carried { count } => magnitudes(name, count),
        Role::Splat { .. } | Role::BandBlocks { .. } => magnitudes(name, role.ty().components()),
        Role::Exponent => [1.0, 10.0, 100.0, 1e3, 1e4]
            .iter()
            .map(|&s: &f64| (format!("{name} = {s}"), vec![s as f32]))
            .collect(),
        Role::Weight => [0.0, 0.5, 1.0]
            .iter()
            .map(|&w: &f64| (format!("{name} = {w}"), vec![w as f32]))
            .collect(),
        Role::CapCosine => [1e-3, 1e-2, 0.1, 0.5, 1.0, FRAC_PI_2]
            .iter()
            .map(|&alpha: &f64| (format!("cap α = {alpha}"), vec![alpha.cos() as f32]))
            .collect(),
        Role::Probe { .. }
        | Role::ProbeRgb { .. }
        | Role::ProbeRgbPadded { .. }
        | Role::Zh3 { .. }
        | Role::Geomerics { .. } => hard_probes()
            .into_iter()
            .map(|(label, lights)| (format!("{name} of {label}"), probe_value(role, &lights)))
            .collect(),
    }
}

/// A random value for a parameter called `name` of role `role`, and its label.
fn random_value(role: Role, name: &str, random: &mut Random) -> (String, Vec<f32>) {
    match role {
        Role::Direction => (format!("random {name}"), to_f32(&random.direction())),
        Role::Position => {
            let p = random.direction().map(|c| c * 10.0 * random.uniform());
            (format!("random {name}"), to_f32(&p))
        }
        Role::FrameAngles => (
            "angles of a random normal".to_string(),
            angles_of(random.direction()),
        ),
        Role::Rotation => (
            format!("random {name}"),
            column_major_f32(&from_quaternion(random.quaternion())),
        ),
        Role::Sh { .. }
        | Role::ShRgb { .. }
        | Role::ShRgbPacked { .. }
        | Role::ShRgbPadded { .. }
        | Role::Zonal { .. }
        | Role::Splat { .. }
        | Role::BandBlocks { .. }
        | Role::Carried { .. } => {
            // Log-uniform over the radiance range; the label names the decade.
            let exponent = random.uniform() * 12.0 - 6.0;
            let scale = 10f64.powf(exponent);
            let values: Vec<f64> = (0..role.ty().components())
                .map(|_| random.signed() * scale)
                .collect();
            let label = format!("random {name}, magnitude ~1e{}", exponent.round());
            (label, to_f32(&values))
        }
        Role::Exponent => {
            // Log-uniform from diffuse-like to mirror-like lobes.
            let s = 10f64.powf(random.uniform() * 4.0);
            (format!("random {name} ~{s:.0}"), vec![s as f32])
        }
        Role::Weight => (format!("random {name}"), vec![random.uniform() as f32]),
        Role::Albedo => (
            format!("random {name}"),
            to_f32(&[random.uniform(), random.uniform(), random.uniform()]),
        ),
        Role::Radiance => {
            // Log-uniform per channel over the radiance range.
            let rgb = [(); 3].map(|_| 10f64.powf(random.uniform() * 12.0 - 6.0));
            (format!("random {name}"), to_f32(&rgb))
        }
        Role::ShadingPoint { bands } => {
            let (label, values) = random_shading_point(bands, random);
            (format!("{name} of {label}"), to_f32(&values))
        }
        Role::Probe { .. }
        | Role::ProbeRgb { .. }
        | Role::ProbeRgbPadded { .. }
        | Role::Zh3 { .. }
        | Role::Geomerics { .. } => {
            let lights = random_lights(random);
            (
                format!("{name} of {} random lights", lights.directional.len()),
                probe_value(role, &lights),
            )
        }
        Role::CapCosine => {
            // Log-uniform from tiny lights to a hemisphere.
            let alpha = 1e-3 * (FRAC_PI_2 / 1e-3).powf(random.uniform());
            (
                format!("random cap α ~{alpha:.1e}"),
                vec![alpha.cos() as f32],
            )
        }
    }
}

fn to_f32(values: &[f64]) -> Vec<f32> {
    values.iter().map(|&v| v as f32).collect()
}

/// The finite records of a function with `params`: each hard case of each
/// parameter with the others random, then random records up to [`RECORDS`].
/// Deterministic for a given `seed`.
pub fn finite_records(kinds: &[(String, Role)], seed: u64) -> Vec<Record> {
    let mut random = Random::new(seed);
    let draw = |random: &mut Random| -> Vec<(String, Vec<f32>)> {
        kinds
            .iter()
            .map(|(name, role)| random_value(*role, name, random))
            .collect()
    };
    let mut records = Vec::with_capacity(RECORDS);
    for (position, (name, kind)) in kinds.iter().enumerate() {
        for (label, value) in hard_cases(*kind, name) {
            let mut args: Vec<Vec<f32>> = draw(&mut random).into_iter().map(|(_, v)| v).collect();
            args[position] = value;
            records.push(Record { label, args });
        }
    }
    records.extend(aligned_records(kinds, &mut random));
    while records.len() < RECORDS {
        let drawn = draw(&mut random);
        let label = drawn
            .iter()
            .map(|(label, _)| label.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let args = drawn.into_iter().map(|(_, v)| v).collect();
        records.push(Record { label, args });
    }
    records
}

/// For a function of a probe and directions: a single light along d with
/// every direction along d, opposite it and across it, for d an axis, a
/// diagonal and a pole's neighbour; the other parameters random.
fn aligned_records(kinds: &[(String, Role)], random: &mut Random) -> Vec<Record> {
    let is_probe = |role: &Role| {
        matches!(
            role,
            Role::Probe { .. }
                | Role::ProbeRgb { .. }
                | Role::ProbeRgbPadded { .. }
                | Role::Zh3 { .. }
                | Role::Geomerics { .. }
        )
    };
    if !kinds.iter().any(|(_, role)| is_probe(role))
        || !kinds.iter().any(|(_, role)| *role == Role::Direction)
    {
        return Vec::new();
    }
    let axes = [
        ("+z", [0.0, 0.0, 1.0]),
        ("-x", [-1.0, 0.0, 0.0]),
        ("a diagonal", normalise([1.0, -1.0, 1.0])),
        ("1e-7 from +z", normalise([1e-7, 0.0, 1.0])),
    ];
    let mut records = Vec::new();
    for (axis, d) in axes {
        let across = normalise([d[1] - d[2], d[2] - d[0], d[0] - d[1]]);
        let lights = Lights {
            ambient: [0.0; 3],
            directional: vec![(d, [1.0, 0.5, 0.25])],
        };
        for (relation, n) in [
            ("along", d),
            ("opposite", d.map(|c| -c)),
            ("across", across),
        ] {
            let args = kinds
                .iter()
                .map(|(name, role)| match role {
                    role if is_probe(role) => probe_value(*role, &lights),
                    Role::Direction => to_f32(&n),
                    role => random_value(*role, name, random).1,
                })
                .collect();
            records.push(Record {
                label: format!("a light along {axis}, directions {relation} it"),
                args,
            });
        }
    }
    records
}

/// Records with one NaN, +Inf or −Inf in the first or last component of
/// one parameter, the rest random.
pub fn non_finite_records(kinds: &[(String, Role)], seed: u64) -> Vec<Record> {
    let mut random = Random::new(seed ^ 0x0dd);
    let mut records = Vec::new();
    for (position, (name, kind)) in kinds.iter().enumerate() {
        let last = kind.ty().components() - 1;
        let slots = if last == 0 { vec![0] } else { vec![0, last] };
        for component in slots {
            for (special, text) in [
                (f32::NAN, "NaN"),
                (f32::INFINITY, "+Inf"),
                (f32::NEG_INFINITY, "-Inf"),
            ] {
                let mut args: Vec<Vec<f32>> = kinds
                    .iter()
                    .map(|(name, role)| random_value(*role, name, &mut random).1)
                    .collect();
                args[position][component] = special;
                records.push(Record {
                    label: format!("{text} in {name}[{component}]"),
                    args,
                });
            }
        }
    }
    records
}

/// SplitMix64: small, seeded and reproducible across platforms.
struct Random(u64);

impl Random {
    fn new(seed: u64) -> Self {
        Random(seed)
    }

    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1).
    fn signed(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }

    /// A unit quaternion uniform over the rotations (Shoemake).
    fn quaternion(&mut self) -> [f64; 4] {
        let (u, a, b) = (self.uniform(), TAU * self.uniform(), TAU * self.uniform());
        let (s, t) = ((1.0 - u).sqrt(), u.sqrt());
        [s * a.sin(), s * a.cos(), t * b.sin(), t * b.cos()]
    }

    /// Uniform on the unit sphere.
    fn direction(&mut self) -> [f64; 3] {
        let z = self.signed();
        let phi = 2.0 * PI * self.uniform();
        let rho = (1.0 - z * z).sqrt();
        [rho * phi.cos(), rho * phi.sin(), z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Interpreter, Module, Name};
    use crate::methods;

    #[test]
    fn caps_span_tiny_lights_to_the_hemisphere() {
        let records = finite_records(&[("cos_alpha".to_string(), Role::CapCosine)], 1);
        let cosine = |label: &str| {
            records
                .iter()
                .find(|r| r.label.contains(label))
                .unwrap_or_else(|| panic!("no record {label}"))
                .args[0][0]
        };
        assert_eq!(cosine("cap α = 0.001"), (1e-3f64).cos() as f32);
        assert_eq!(cosine("cap α = 1.5707963267948966"), FRAC_PI_2.cos() as f32);
        assert!(records.iter().all(|r| (0.0..=1.0).contains(&r.args[0][0])));
    }

    #[test]
    fn zonal_vectors_get_zonal_lobes_even_when_their_length_is_a_square() {
        // 4 bands: z has 4 components, which would also be 2 bands of SH.
        let records = finite_records(&[("z".to_string(), Role::Zonal { bands: 4 })], 1);
        assert!(records.iter().all(|r| !r.label.contains("grazing")));
        let hemisphere = records
            .iter()
            .find(|r| r.label == format!("z of cap α = {FRAC_PI_2}"))
            .expect("the hemisphere's zonal coefficients");
        // z_0 = 2π(1 − cos α)/√(4π) = √π for α = π/2.
        assert!((f64::from(hemisphere.args[0][0]) - PI.sqrt()).abs() < 1e-6);
        assert!(
            records
                .iter()
                .any(|r| r.label == "z of Phong lobe s = 10000")
        );
    }

    #[test]
    fn grazing_caps_put_light_on_both_sides_of_the_horizon() {
        let records = finite_records(&[("l".to_string(), Role::Sh { bands: 4 })], 1);
        let cap = records
            .iter()
            .find(|r| r.label.contains("grazing cap α = 0.5"))
            .expect("a grazing cap");
        // Radiance of the 4-band projection just above and just below the horizon.
        let l: Vec<f64> = cap.args[0].iter().map(|&x| f64::from(x)).collect();
        let mut module = Module::default();
        module.add(methods::eval(4));
        let eval = Interpreter::new(&module);
        let radiance = |z: f64| {
            let y = eval
                .run(Name::Eval, &[vec![(1.0 - z * z).sqrt(), 0.0, z]])
                .unwrap();
            y.iter().zip(&l).map(|(a, b)| a * b).sum::<f64>()
        };
        assert!(radiance(0.2) > 0.1 && radiance(-0.1) > 0.1);
    }
}
