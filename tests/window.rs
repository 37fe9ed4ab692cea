//! Windows against ringing: the weights follow their closed forms, and
//! `emit --window` scales each band of `cap_zh` and `phong_zh` by them.

mod common;

use common::binary::shgen;
use shgen::brackets::Window;
use shgen::ir::{Interpreter, Module, Name};
use shgen::methods::{cap_zh, phong_zh, windowed_cap_zh, windowed_phong_zh};

fn run(function: shgen::ir::Function, input: f64) -> Vec<f64> {
    let mut module = Module::default();
    let name = function.id;
    module.add(function);
    Interpreter::new(&module).run(name, &[vec![input]]).unwrap()
}

#[test]
fn each_band_of_the_zh_helpers_is_scaled_by_the_closed_form_weight() {
    let bands = 9;
    for spec in ["hann:9", "hann:6", "lanczos:9", "sinc4:9", "sinc4:11/2"] {
        let window = Window::parse(spec).unwrap();
        for (windowed, plain, input) in [
            (windowed_cap_zh(bands, window), cap_zh(bands), 0.3),
            (windowed_phong_zh(bands, window), phong_zh(bands), 40.0),
        ] {
            let (ours, theirs) = (run(windowed, input), run(plain, input));
            for l in 0..bands {
                let want = window.closed_form(l) * theirs[l as usize];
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
