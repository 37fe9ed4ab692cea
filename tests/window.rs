//! Windows against ringing: the weights follow their closed forms, and
//! `emit --window` scales each band of `cap_zh` and `phong_zh` by them.

use crate::common;

use common::binary::shgen;
use num_traits::ToPrimitive;
use shgen::brackets::Window;
use shgen::ir::{Interpreter, Module, Name};
use shgen::methods::{cap_zh, phong_zh, windowed_cap_zh, windowed_phong_zh};

/// w_l at `bands` bands by its closed form in f64, from the spec `kind:W`
/// or `kind` (W = bands): the independent reference.
fn closed_form(spec: &str, l: u32, bands: u32) -> f64 {
    let (kind, cutoff) = spec.split_once(':').unwrap_or((spec, ""));
    let cutoff: f64 = match cutoff.split_once('/') {
        _ if cutoff.is_empty() => f64::from(bands),
        Some((p, q)) => p.parse::<f64>().unwrap() / q.parse::<f64>().unwrap(),
        None => cutoff.parse().unwrap(),
    };
    let x = f64::from(l) / cutoff;
    if l == 0 {
        return 1.0;
    }
    if x >= 1.0 {
        return 0.0;
    }
    let theta = std::f64::consts::PI * x;
    let sinc = theta.sin() / theta;
    match kind {
        "hann" => (1.0 + theta.cos()) / 2.0,
        "lanczos" => sinc,
        "sinc4" => sinc.powi(4),
        _ => unreachable!("{kind}"),
    }
}

#[test]
fn the_weights_follow_their_closed_forms() {
    for spec in [
        "hann:6",
        "hann:9",
        "lanczos:9",
        "sinc4:9",
        "sinc4:7/2",
        "hann:3",
        "hann",
        "lanczos",
        "sinc4",
    ] {
        let window = Window::parse(spec).unwrap();
        for bands in [1, 3, 9, 16] {
            for (l, ours) in (0..).zip(window.weights(bands)) {
                let ours = ours.to_f64().unwrap();
                let closed = closed_form(spec, l, bands);
                assert!(
                    (ours - closed).abs() <= 4.0 * f64::EPSILON,
                    "{spec} at {bands} bands, l = {l}: {ours} against {closed}"
                );
            }
        }
    }
}

fn run(function: shgen::ir::Function, input: f64) -> Vec<f64> {
    let mut module = Module::default();
    let name = function.id;
    module.add(function);
    Interpreter::new(&module).run(name, &[vec![input]]).unwrap()
}

#[test]
fn each_band_of_the_zh_helpers_is_scaled_by_the_closed_form_weight() {
    let bands = 9;
    for spec in [
        "hann:9",
        "hann:6",
        "lanczos:9",
        "sinc4:9",
        "sinc4:11/2",
        "hann",
    ] {
        let window = Window::parse(spec).unwrap();
        for (windowed, plain, input) in [
            (windowed_cap_zh(bands, window), cap_zh(bands), 0.3),
            (windowed_phong_zh(bands, window), phong_zh(bands), 40.0),
        ] {
            let (ours, theirs) = (run(windowed, input), run(plain, input));
            for l in 0..bands {
                let want = closed_form(spec, l, bands) * theirs[l as usize];
                let got = ours[l as usize];
                assert!(
                    (got - want).abs() <= 1e-13 * theirs[l as usize].abs(),
                    "{spec}, band {l}: {got} against {want}"
                );
            }
        }
    }
}

#[test]
fn emit_folds_the_window_and_refuses_it_without_a_zh_helper() {
    let plain = shgen(&["emit", "--bands", "5"]);
    let windowed = shgen(&["emit", "--bands", "5", "--window", "hann:4"]);
    assert!(plain.status.success() && windowed.status.success());
    let text = String::from_utf8(windowed.stdout).unwrap();
    assert!(text.contains("Windowed by hann:4") && text.contains("--window hann:4"));
    // hann:4 keeps no band 4: cap_zh's last output is an exact zero.
    let last_output = |text: &str| {
        let function = &text[text.find(&format!("fn sh_{}(", Name::CapZh)).unwrap()..];
        let body = &function[..function.find("\n}").unwrap()];
        body.ends_with(", 0.0f);")
    };
    assert!(last_output(&text), "hann:4 zeroes band 4");
    assert!(!last_output(&String::from_utf8(plain.stdout).unwrap()));
    for (args, needle) in [
        (
            &[
                "emit", "--bands", "5", "--method", "eq11", "--window", "hann:4",
            ][..],
            "does not hold",
        ),
        (
            &["emit", "--bands", "5", "--window", "box:3"][..],
            "unknown window 'box'",
        ),
        (
            &["emit", "--bands", "5", "--window", "hann:0"][..],
            "window cutoff",
        ),
    ] {
        let (code, stderr) = common::binary::failure(&shgen(args));
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}
