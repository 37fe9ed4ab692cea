//! Probe-like parameters (`Probe`, `ProbeRgb`, `Zh3`, `Geomerics`): the
//! lights they hold, projected per channel and put in their form by the
//! registry's own builders in the interpreter.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use super::directions::{hard_directions, normalise};
use super::{Random, to_f32};
use crate::cache::{PerKey, shared};
use crate::ir::{Interpreter, Name, Role};
use crate::methods::registry;

/// What a probe-like parameter holds: the lights of each channel (a
/// constant radiance and directional lights) projected, and for ZH3 or
/// Geomerics parameters put in their form by the registry's own builder.
#[derive(Clone, Debug)]
pub(super) struct Lights {
    /// Per channel: the constant radiance.
    pub(super) ambient: [f64; 3],
    /// Directional lights: unit direction and per-channel intensity.
    pub(super) directional: Vec<([f64; 3], [f64; 3])>,
}

/// Probes of the hard cases: the constant alone (L1 = 0), a single
/// directional light along each hard direction, a light beside a constant,
/// a light whose channels are 1, 10⁻⁷ and 0 (L0 ≈ 0 and L0 = 0 in a
/// channel: f32's relative precision, where squares stay normal),
/// opposing lights (L1 = 0 again), no light at all, and the radiance
/// range's ends.
pub(super) fn hard_probes() -> Vec<(String, Lights)> {
    let white = [1.0; 3];
    let lights = |directional: Vec<([f64; 3], [f64; 3])>, ambient: f64| Lights {
        ambient: [ambient; 3],
        directional,
    };
    let mut probes = vec![
        ("a constant radiance".to_string(), lights(Vec::new(), 1.0)),
        ("no light".to_string(), lights(Vec::new(), 0.0)),
        (
            "opposing lights".to_string(),
            lights(
                vec![([0.0, 0.0, 1.0], white), ([0.0, 0.0, -1.0], white)],
                0.0,
            ),
        ),
        (
            "a light beside a constant".to_string(),
            lights(vec![(normalise([1.0, 2.0, 2.0]), [3.0; 3])], 0.5),
        ),
        (
            "a light of channels 1, 1e-7, 0".to_string(),
            lights(vec![([0.0, 1.0, 0.0], [1.0, 1e-7, 0.0])], 0.0),
        ),
        (
            "a light of 1e6".to_string(),
            lights(vec![([0.6, 0.0, 0.8], [1e6; 3])], 0.0),
        ),
        ("a constant of 1e-6".to_string(), lights(Vec::new(), 1e-6)),
    ];
    for (label, d) in hard_directions() {
        probes.push((format!("a light {label}"), lights(vec![(d, white)], 0.0)));
    }
    probes
}

/// A probe of 1 to 4 random directional lights, log-uniform per channel,
/// over a constant of a random share of them.
pub(super) fn random_lights(random: &mut Random) -> Lights {
    let count = 1 + (random.uniform() * 4.0) as usize;
    let directional = (0..count)
        .map(|_| {
            let scale = 10f64.powf(random.uniform() * 8.0 - 4.0);
            let colour = [(); 3].map(|_| scale * (0.1 + random.uniform()));
            (random.direction(), colour)
        })
        .collect();
    let ambient = [(); 3].map(|_| random.uniform() * random.uniform());
    Lights {
        ambient,
        directional,
    }
}

/// The value of a parameter of `role` for the probe of `lights`.
pub(super) fn probe_value(role: Role, lights: &Lights) -> Vec<f32> {
    let (bands, form, rgb) = match role {
        Role::Probe { bands } => (bands, None, false),
        Role::ProbeRgb { bands } | Role::ProbeRgbPadded { bands } => (bands, None, true),
        Role::Zh3 { rgb } => (3, Some(Name::Zh3Project), rgb),
        Role::Geomerics { rgb } => (2, Some(Name::PrescaleGeomerics), rgb),
        other => unreachable!("{other:?} is no probe"),
    };
    let channels: Vec<Vec<f64>> = (0..if rgb { 3 } else { 1 })
        .map(|c| {
            let probe = project_lights(lights, c, bands);
            match form {
                None => probe,
                Some(form) => probe_interpreter(bands)
                    .run(form, &[probe])
                    .expect("the interpreter runs the IR"),
            }
        })
        .collect();
    let per_channel = channels[0].len();
    let values: Vec<f64> = (0..per_channel)
        .flat_map(|i| channels.iter().map(move |channel| channel[i]))
        .collect();
    to_f32(&values)
}

/// Channel `c` of `lights` projected to `bands` bands: the constant k has
/// L00 = 2√π·k, a light along d of intensity w adds w·Y_i(d).
fn project_lights(lights: &Lights, c: usize, bands: u32) -> Vec<f64> {
    let interpreter = probe_interpreter(bands);
    let mut l = vec![0.0; (bands * bands) as usize];
    l[0] = 2.0 * PI.sqrt() * lights.ambient[c];
    for (d, colour) in &lights.directional {
        let y = interpreter
            .run(Name::Eval, &[d.to_vec()])
            .expect("the interpreter runs the IR");
        for (l, y) in l.iter_mut().zip(y) {
            *l += colour[c] * y;
        }
    }
    l
}

/// The f64 interpreter of eval and the low-order forms' projections at
/// `bands`, made once.
fn probe_interpreter(bands: u32) -> Arc<Interpreter> {
    static CACHE: PerKey<Interpreter> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, |bands| {
        let mut roots = vec![Name::Eval];
        roots.extend(match bands {
            2 => vec![Name::PrescaleGeomerics],
            3 => vec![Name::Zh3Project],
            _ => Vec::new(),
        });
        Interpreter::new(&registry::module_of(&roots, bands))
    })
}
