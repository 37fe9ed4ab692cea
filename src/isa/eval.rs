//! `eval` beside our rendition of Sloan's evaluation ("Efficient Spherical
//! Harmonic Evaluation", JCGT 2013), in a pass that stores all N² values.

use std::sync::Arc;

use rayon::prelude::*;

use crate::backends::Lang;
use crate::bands::Bands;
use crate::emit::{DEFAULT_PREFIX, WORKGROUP_SIZE};
use crate::error::Result;
use crate::exact::{Harmonic, coefficient_count, index};
use crate::ir::{FunctionId, Name};

use super::forms::{Author, ENTRY_POINT, PIXEL_STRIDE, PassText, compile, entry_point, include_of};
use super::spirv::text_of;
use super::subjects::{Front, Subject, What};

/// `eval` at each band count of `bands`, by shgen and by our rendition of
/// Sloan's evaluation, in a pass that stores all N² values, through each
/// front end of `fronts`.
pub fn eval_passes(bands: &[Bands], authors: &[Author], fronts: &[Front]) -> Result<Vec<Subject>> {
    let includes: Vec<(Bands, Vec<crate::backends::Output>)> = bands
        .par_iter()
        .map(|&n| Ok((n, include_of(n, FunctionId::from(Name::Eval))?)))
        .collect::<Result<_>>()?;
    let tasks: Vec<_> = includes
        .iter()
        .flat_map(|(n, generated)| {
            authors.iter().flat_map(move |&author| {
                fronts
                    .iter()
                    .map(move |&front| (*n, generated, author, front))
            })
        })
        .collect();
    tasks
        .into_par_iter()
        .map(|(n, generated, author, front)| {
            let count = n.coefficients();
            let vec4s = count.div_ceil(4);
            let lang = match front {
                Front::Naga => Lang::Wgsl,
                Front::Glslang => Lang::Glsl,
            };
            let function = match author {
                Author::Shgen => format!("{DEFAULT_PREFIX}{}", Name::Eval),
                Author::Hand => "sloan_eval".to_string(),
            };
            let value = |i: usize| {
                if i < count {
                    format!("e[{i}]")
                } else {
                    "0.0".to_string()
                }
            };
            let vec4 = if lang == Lang::Glsl {
                "vec4"
            } else {
                "vec4<f32>"
            };
            let stores = (0..vec4s)
                .map(|j| {
                    format!(
                        "color[id.x * {vec4s}u + {j}u] = {vec4}({}, {}, {}, {});",
                        value(4 * j),
                        value(4 * j + 1),
                        value(4 * j + 2),
                        value(4 * j + 3)
                    )
                })
                .collect();
            let pass = PassText {
                probe_vec4s: 1,
                arguments: Vec::new(),
                call: format!("{function}(n)"),
                stores,
                result_type: format!("float[{count}]"),
                pixel_stride: PIXEL_STRIDE,
                workgroup_size: WORKGROUP_SIZE,
                entry_point: ENTRY_POINT,
            };
            let sloan = sloan_eval(n.get(), lang);
            let spirv = compile(
                front,
                pass,
                text_of(&generated[usize::from(lang == Lang::Glsl)])?,
                &format!("sh{n}.glsl"),
                &sloan,
            )?;
            Ok(Subject {
                what: What::Eval { author },
                bands: n,
                front,
                spirv: Arc::new(spirv),
                entry_point: entry_point(front),
                ir_live: None,
            })
        })
        .collect()
}

/// Our rendition of Sloan's generated evaluation at `bands` in `lang`:
/// per order m, the complex power (x + iy)^m by repeated multiplication,
/// and the Legendre factor as a polynomial in z up to l = m + 3 (from
/// z² once), the three-term recurrence beyond; f32 literals.
pub fn sloan_eval(bands: u32, lang: Lang) -> String {
    let count = coefficient_count(bands);
    let glsl = lang == Lang::Glsl;
    let mut lines = Vec::new();
    let mut assign = |name: &str, value: String| {
        lines.push(if glsl {
            format!("    float {name} = {value};")
        } else {
            format!("    let {name} = {value};")
        });
    };
    let literal = |value: f64| {
        let text = format!("{:?}", value as f32);
        if text.contains(['.', 'e']) {
            text
        } else {
            format!("{text}.0")
        }
    };
    if bands > 2 {
        assign("z2", "d.z * d.z".to_string());
    }
    for m in 0..bands {
        if m == 1 {
            assign("c1", "d.x".to_string());
            assign("s1", "d.y".to_string());
        } else if m > 1 {
            assign(
                &format!("c{m}"),
                format!("d.x * c{} - d.y * s{}", m - 1, m - 1),
            );
            assign(
                &format!("s{m}"),
                format!("d.x * s{} + d.y * c{}", m - 1, m - 1),
            );
        }
        for l in m..bands {
            let q = legendre_polynomial(l, m);
            let value = match l - m {
                0 => literal(q[0]),
                1 => format!("{} * d.z", literal(q[1])),
                2 => format!("{} * z2 + {}", literal(q[2]), literal(q[0])),
                3 => format!("d.z * ({} * z2 + {})", literal(q[3]), literal(q[1])),
                _ => {
                    let (a, b) = recurrence(l, m);
                    format!(
                        "{} * d.z * p{}_{m} + {} * p{}_{m}",
                        literal(a),
                        l - 1,
                        literal(b),
                        l - 2
                    )
                }
            };
            assign(&format!("p{l}_{m}"), value);
        }
    }
    let mut values = vec![String::new(); count];
    for m in 0..bands as i32 {
        for l in m as u32..bands {
            if m == 0 {
                values[index(l, 0)] = format!("p{l}_0");
            } else {
                values[index(l, m)] = format!("p{l}_{m} * c{m}");
                values[index(l, -m)] = format!("p{l}_{m} * s{m}");
            }
        }
    }
    let body = lines.join("\n");
    let values = values.join(", ");
    if glsl {
        format!(
            "float[{count}] sloan_eval(vec3 d) {{\n{body}\n    return float[{count}]({values});\n}}\n"
        )
    } else {
        format!(
            "fn sloan_eval(d: vec3<f32>) -> array<f32, {count}> {{\n{body}\n    return array<f32, {count}>({values});\n}}\n"
        )
    }
}

/// The coefficients by power of z of √(q/π)·Q_lm(z), the Legendre factor
/// of Y_l,±m with its normalisation (the Condon–Shortley sign included).
fn legendre_polynomial(l: u32, m: u32) -> Vec<f64> {
    let harmonic = Harmonic::new(l, m as i32);
    let scale = harmonic.normalisation().to_f64();
    harmonic
        .legendre
        .iter()
        .map(|c| scale * c.to_string().parse::<f64>().expect("an integer"))
        .collect()
}

/// (a, b) with p_lm = a·z·p_{l−1,m} + b·p_{l−2,m} for the normalised factors.
fn recurrence(l: u32, m: u32) -> (f64, f64) {
    let (l, m) = (f64::from(l), f64::from(m));
    let a = ((4.0 * l * l - 1.0) / (l * l - m * m)).sqrt();
    let b = -(((l - 1.0) * (l - 1.0) - m * m) * (2.0 * l + 1.0)
        / ((2.0 * l - 3.0) * (l * l - m * m)))
        .sqrt();
    (a, b)
}
