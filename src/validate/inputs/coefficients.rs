//! The labelled SH cases: shading points of the light list, the zonal
//! coefficients of real lobes and grazing caps (each computed once per band
//! count in the interpreter), and coefficients at each decade of magnitude.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;
use std::sync::{Arc, Mutex};

use super::directions::hard_directions;
use super::{Random, to_f32};
use crate::cache::{PerKey, shared};
use crate::ir::{Interpreter, Name};
use crate::methods;

/// A hard case's label and its SH coefficients.
type LabelledCoefficients = (String, Vec<f64>);

/// A colour whose channels differ by orders of magnitude.
pub(super) const TINT: [f64; 3] = [1.0, 0.25, 4.0];

/// Shading points of `shading_point` at `bands`: every hard normal, with a
/// reflection vector near it and far from it, glossy and broad lobes.
pub(super) fn shading_points(bands: u32) -> Arc<[LabelledCoefficients]> {
    static CACHE: PerKey<[LabelledCoefficients]> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, compute_shading_points)
}

/// The f64 interpreter of the light-list functions at `bands`, made once.
fn light_interpreter(bands: u32) -> Arc<Interpreter> {
    static CACHE: PerKey<Interpreter> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, |bands| {
        Interpreter::new(&methods::lights::lights_module(bands))
    })
}

fn compute_shading_points(bands: u32) -> Vec<LabelledCoefficients> {
    let interpreter = &light_interpreter(bands);
    let mut points = Vec::new();
    for (label, n) in hard_directions() {
        for (s, r) in [(1.0, [0.6, 0.0, 0.8]), (1e4, n)] {
            let args = [
                n.to_vec(),
                r.to_vec(),
                vec![s],
                vec![0.6, 0.5, 0.4],
                vec![1.0],
            ];
            let point = interpreter
                .run(Name::ShadingPoint, &args)
                .expect("the interpreter runs the IR");
            points.push((format!("normal {label}, s = {s}"), point));
        }
    }
    points
}

/// A shading point of a random normal, reflection vector, exponent, albedo
/// and specular weight.
pub(super) fn random_shading_point(bands: u32, random: &mut Random) -> LabelledCoefficients {
    let interpreter = &light_interpreter(bands);
    let s = 10f64.powf(random.uniform() * 4.0);
    let args = [
        random.direction().to_vec(),
        random.direction().to_vec(),
        vec![s],
        vec![random.uniform(), random.uniform(), random.uniform()],
        vec![random.uniform()],
    ];
    let point = interpreter
        .run(Name::ShadingPoint, &args)
        .expect("the interpreter runs the IR");
    (format!("a random point, s ~{s:.0}"), point)
}

/// `count` random signed values at each decade of [`MAGNITUDE_DECADES`].
pub(super) fn magnitudes(name: &str, count: usize) -> Vec<(String, Vec<f32>)> {
    let mut random = Random::new(0x5eed ^ count as u64);
    MAGNITUDE_DECADES
        .iter()
        .map(|&decade| {
            let scale = 10f64.powi(decade);
            let values: Vec<f64> = (0..count).map(|_| random.signed() * scale).collect();
            (format!("{name} magnitude 1e{decade}"), to_f32(&values))
        })
        .collect()
}

/// The zonal coefficients of real lobes at `bands`: unit caps from 10⁻³ rad
/// to a hemisphere, and normalised Phong lobes from s = 1 to 10⁴.
pub(super) fn zonal_lobes(bands: u32) -> Arc<[LabelledCoefficients]> {
    static CACHE: PerKey<[LabelledCoefficients]> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, compute_zonal_lobes)
}

fn compute_zonal_lobes(bands: u32) -> Vec<LabelledCoefficients> {
    let module = methods::zonal_module(bands);
    let interpreter = Interpreter::new(&module);
    let caps = [1e-3, 0.1, 0.5, FRAC_PI_2].into_iter().map(|alpha: f64| {
        let zonal = interpreter.run(Name::CapZh, &[vec![alpha.cos()]]);
        (
            format!("cap α = {alpha}"),
            zonal.expect("the interpreter runs the IR"),
        )
    });
    let lobes = [1.0, 100.0, 1e4].into_iter().map(|s: f64| {
        let zonal = interpreter.run(Name::PhongZh, &[vec![s]]);
        (
            format!("Phong lobe s = {s}"),
            zonal.expect("the interpreter runs the IR"),
        )
    });
    caps.chain(lobes).collect()
}

/// Unit-radiance caps whose centre sits 5° above the horizon of n = +z,
/// with half-angles 0.1 and 0.5 rad, so they straddle it, and a cap of
/// 10⁻³ rad on the horizon itself: the SH of grazing lights at `bands`.
pub(super) fn grazing_caps(bands: u32) -> Arc<[LabelledCoefficients]> {
    // Every N²-coefficient parameter of every function at a band count asks.
    static CACHE: PerKey<[LabelledCoefficients]> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, compute_grazing_caps)
}

fn compute_grazing_caps(bands: u32) -> Vec<LabelledCoefficients> {
    let module = methods::zonal_module(bands);
    let interpreter = Interpreter::new(&module);
    let elevation = 5f64.to_radians();
    [(elevation, 0.1), (elevation, 0.5), (0.0, 1e-3)]
        .into_iter()
        .map(|(elevation, alpha): (f64, f64)| {
            let zonal = interpreter
                .run(Name::CapZh, &[vec![alpha.cos()]])
                .expect("the interpreter runs the IR");
            let centre = vec![elevation.cos(), 0.0, elevation.sin()];
            let coefficients = interpreter
                .run(Name::ZhRotate, &[zonal, centre])
                .expect("the interpreter runs the IR");
            let label = format!("grazing cap α = {alpha} at {:.0}°", elevation.to_degrees());
            (label, coefficients)
        })
        .collect()
}

/// Decades of the labelled coefficient magnitudes.
const MAGNITUDE_DECADES: [i32; 5] = [-6, -3, 0, 3, 6];
