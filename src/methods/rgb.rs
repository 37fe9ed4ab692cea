//! RGB forms: a function linear in an SH input, on one vec3 per coefficient
//! (`array<vec3<f32>, N²>`, as Filament, three.js and Godot hold SH).
//!
//! The form is built as what it means, the function called once per colour
//! channel; `passes::optimize_module` inlines those calls, and CSE then
//! computes what does not depend on the channel (the rotation's cos mα,
//! Y(n)) once.

use crate::exact::Radical;
use crate::ir::{Function, FunctionBuilder, FunctionId, Module, Operand, Role, Ty};

use super::registry::{self, Entry, Packing, Rgb};

/// Whether `id`'s RGB form takes its SH input, and gives its array result,
/// packed four floats to a vec4 (the registry's [`Rgb::Packed`]): a
/// pre-scaled probe is 3·N² floats, where vec3s in a uniform buffer take
/// 4·N² (std140 pads each to 16 bytes), and a pixel loads fewer of them.
fn packed(id: FunctionId) -> (bool, bool) {
    let packing = registry::entry(id.name).and_then(|entry| match entry.rgb {
        Rgb::Packed(packing) => Some(packing),
        _ => None,
    });
    (
        packing == Some(Packing::Input),
        packing == Some(Packing::Output),
    )
}

/// The RGB form of `entry` at `bands` as its registry entry says, when it
/// has one and `module` holds what it is built from.
pub fn form_of(entry: &Entry, module: &Module, bands: u32) -> Option<Function> {
    let scalar = || module.function(entry.name);
    match entry.rgb {
        Rgb::No => None,
        Rgb::PerChannel | Rgb::Packed(_) => scalar().map(rgb_form),
        Rgb::PerChannelAlso(names) => scalar().map(|f| per_channel(f, names)),
        Rgb::Own(build) | Rgb::Only(build) => Some(build(bands)),
    }
}

/// The RGB form of `f`: its first SH parameter takes one vec3 per
/// coefficient (the others stay scalar: `dot_rgb(l, lobe)`), and an array
/// or scalar result becomes RGB the same way.
///
/// # Panics
/// When `f` has no SH parameter, or a result that is neither an array nor
/// a scalar.
pub fn rgb_form(f: &Function) -> Function {
    per_channel(f, &[])
}

/// [`rgb_form`] in which the parameters named in `also` become RGB too, one
/// channel to each call: a scalar (a path's `albedo`) as a vec3, another SH
/// input (`lerp`'s second probe) as one vec3 per coefficient.
pub fn per_channel(f: &Function, also: &[&str]) -> Function {
    let sh = f
        .params
        .iter()
        .position(|p| p.role.rgb().is_some())
        .unwrap_or_else(|| panic!("{} has no SH parameter", f.id));
    let (packed_input, packed_output) = packed(f.id);
    let layout = if packed_input || packed_output {
        "the pre-scaled coefficients packed four floats to a vec4 (channel c of coefficient k is float 3k + c)"
    } else {
        "one vec3 per SH coefficient"
    };
    let mut g = FunctionBuilder::new(f.id.rgb(), format!("{} Per channel: {layout}.", f.doc));
    // Each parameter, and whether its components are interleaved by channel.
    let args: Vec<(bool, Vec<Operand>)> = f
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| match p.role {
            Role::Sh { bands } if i == sh && packed_input => {
                (true, g.param(&p.name, Role::ShRgbPacked { bands }))
            }
            role if i == sh || also.contains(&p.name.as_str()) => match role.rgb() {
                Some(rgb) => (true, g.param(&p.name, rgb)),
                None if role.ty() == Ty::Scalar => (true, g.param(&p.name, Role::Albedo)),
                None => panic!("{} has no RGB form of {}", f.id, p.name),
            },
            role => (false, g.param(&p.name, role)),
        })
        .collect();
    let channels: Vec<Vec<Operand>> = (0..3)
        .map(|c| {
            let channel_args = args
                .iter()
                .zip(&f.params)
                .map(|((interleaved, arg), scalar)| match interleaved {
                    // A packed array's padding reaches no channel.
                    true => arg
                        .iter()
                        .skip(c)
                        .step_by(3)
                        .take(scalar.ty().components())
                        .cloned()
                        .collect(),
                    false => arg.clone(),
                })
                .collect();
            g.call(f.id, channel_args, f.result)
        })
        .collect();
    let (result, outputs) = match f.result {
        Ty::Array(n) => {
            let result = if packed_output {
                Ty::PackedRgb(n)
            } else {
                Ty::RgbArray(n)
            };
            let mut outputs: Vec<Operand> = (0..n)
                .flat_map(|i| channels.iter().map(move |channel| channel[i].clone()))
                .collect();
            outputs.resize(result.components(), Operand::Const(Radical::zero()));
            (result, outputs)
        }
        Ty::Scalar => (
            Ty::Vec3,
            channels.iter().map(|channel| channel[0].clone()).collect(),
        ),
        other => panic!("{} returns {other:?}, which has no RGB form", f.id),
    };
    g.finish(result, outputs)
}

/// The padded form of `f` (`<name>_padded`) when it takes RGB SH: each RGB SH
/// input one vec4 per coefficient, `.xyz` used, as std140 and std430 lay a
/// vec3 array out and as engines declare probes. It calls `f` with the
/// vec3s, so that a pass passes its uniform array as it is: no copy loop,
/// and the driver reads each coefficient where `f` uses it.
pub fn padded_form(f: &Function) -> Option<Function> {
    if !f.params.iter().any(|p| p.role.padded().is_some()) {
        return None;
    }
    let mut g = FunctionBuilder::new(
        f.id.padded(),
        format!("{} Each RGB coefficient a vec4, .xyz used.", f.doc),
    );
    let args = f
        .params
        .iter()
        .map(|p| g.param(&p.name, p.role.padded().unwrap_or(p.role)))
        .collect();
    let outputs = g.call(f.id, args, f.result);
    Some(g.finish(f.result, outputs))
}
