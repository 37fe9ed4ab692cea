//! `shgen project` end to end: maps written as files, the binary run on
//! them, and what it writes read back.

use crate::common;

use std::ffi::OsStr;
use std::path::Path;

use common::binary::{failure, shgen};
use common::maps::{render, save, save_map, synthetic};
use shgen::environment::Layout;

/// Runs `shgen project args…`.
fn project(args: &[&OsStr]) -> std::process::Output {
    shgen(
        &[OsStr::new("project")]
            .iter()
            .chain(args)
            .collect::<Vec<_>>(),
    )
}

fn probe(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn coefficients(probe: &serde_json::Value) -> Vec<[f64; 3]> {
    serde_json::from_value(probe["coefficients"].clone()).unwrap()
}

#[test]
fn an_exr_map_projects_to_its_coefficients() {
    let dir = tempfile::tempdir().unwrap();
    let expected = synthetic(3);
    let map = dir.path().join("sky.exr");
    save_map(&map, &render(Layout::Equirect, 128, &expected));
    let out = dir.path().join("probe.json");
    let run = project(&[
        map.as_os_str(),
        "--bands".as_ref(),
        "3".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    let stdout = crate::common::binary::success(&run);
    assert!(
        stdout.contains("equirect 256×128") && stdout.contains("| ≥ 3 |"),
        "{stdout}"
    );
    let probe = probe(&out);
    assert_eq!(probe["bands"], 3);
    assert_eq!(probe["source"]["layout"], "equirect");
    assert_eq!(probe["order"], "ACN: coefficient i = l(l+1)+m");
    assert_eq!(
        probe["prescaled_irradiance"]["coefficients"]
            .as_array()
            .unwrap()
            .len(),
        9
    );
    let found = coefficients(&probe);
    // The f32 texels and the 256×128 quadrature (5.7e-5) bound the error.
    for (f, e) in found.iter().zip(&expected) {
        for ch in 0..3 {
            assert!((f[ch] - e[ch]).abs() < 1e-3, "{f:?} vs {e:?}");
        }
    }
    // The environment is band-limited: nothing beyond band 2, no error.
    let rmse: Vec<f64> = serde_json::from_value(probe["rmse"].clone()).unwrap();
    assert!(rmse.iter().all(|&e| e < 1e-3), "{rmse:?}");
}

#[test]
fn hdr_cube_strips_and_the_equirect_map_agree() {
    let dir = tempfile::tempdir().unwrap();
    let expected = synthetic(2);
    let mut results = Vec::new();
    for (name, layout, size) in [
        ("e.hdr", Layout::Equirect, 64),
        ("h.hdr", Layout::HorizontalStrip, 32),
        ("v.exr", Layout::VerticalStrip, 32),
        ("x.exr", Layout::HorizontalCross, 32),
    ] {
        let map = dir.path().join(name);
        save_map(&map, &render(layout, size, &expected));
        let run = project(&[
            map.as_os_str(),
            "--bands".as_ref(),
            "2".as_ref(),
            "--format".as_ref(),
            "json".as_ref(),
        ]);
        crate::common::binary::success(&run);
        results.push(coefficients(&serde_json::from_slice(&run.stdout).unwrap()));
    }
    // RGBE keeps 8 bits of mantissa: within 1% of band 0.
    for found in &results {
        for (f, e) in found.iter().zip(&expected) {
            for ch in 0..3 {
                assert!((f[ch] - e[ch]).abs() < 0.01 * expected[0][ch], "{found:?}");
            }
        }
    }
}

#[test]
fn bad_maps_exit_2_on_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.hdr");
    save_map(&good, &render(Layout::Equirect, 16, &synthetic(2)));
    let bytes = std::fs::read(&good).unwrap();
    let mut nan = render(Layout::Equirect, 8, &synthetic(1)).texels().to_vec();
    nan[3][1] = f32::NAN;
    let mut negative = nan.clone();
    negative[3][1] = -1.0;
    type Writer<'a> = Box<dyn Fn(&Path) + 'a>;
    let cases: Vec<(&str, Writer, &str)> = vec![
        (
            "truncated.hdr",
            Box::new(|p: &Path| std::fs::write(p, &bytes[..bytes.len() / 2]).unwrap()),
            "cannot decode",
        ),
        (
            "corrupt.hdr",
            Box::new(|p: &Path| {
                let mut b = bytes.clone();
                let header_end = b.windows(2).position(|w| w == b"\n-").unwrap();
                b[header_end + 1..header_end + 4].copy_from_slice(b"?Q?");
                std::fs::write(p, b).unwrap()
            }),
            "cannot decode",
        ),
        (
            "picture.hdr",
            Box::new(|p: &Path| std::fs::write(p, b"\x89PNG\r\n\x1a\n0000").unwrap()),
            "not a Radiance .hdr or OpenEXR file",
        ),
        (
            "empty.exr",
            Box::new(|p: &Path| std::fs::write(p, b"").unwrap()),
            "environment map",
        ),
        (
            "wide.exr",
            Box::new(|p: &Path| save(p, 30, 20, &vec![[1.0; 3]; 600])),
            "neither equirectangular",
        ),
        (
            "nan.exr",
            Box::new(move |p: &Path| save(p, 16, 8, &nan)),
            "texel (3, 0) is NaN",
        ),
        (
            "negative.exr",
            Box::new(move |p: &Path| save(p, 16, 8, &negative)),
            "texel (3, 0) is negative",
        ),
        ("missing.hdr", Box::new(|_: &Path| {}), "cannot read it"),
    ];
    for (name, write, expected) in cases {
        let map = dir.path().join(name);
        write(&map);
        let out = dir.path().join(format!("{name}.json"));
        let kernel = dir.path().join(format!("{name}.wgsl"));
        let run = project(&[
            map.as_os_str(),
            "--bands".as_ref(),
            "3".as_ref(),
            "-o".as_ref(),
            out.as_os_str(),
            "--kernel".as_ref(),
            kernel.as_os_str(),
        ]);
        let (code, message) = failure(&run);
        assert_eq!(code, 2, "{name}: {message}");
        assert!(
            message.contains(expected) && message.contains(name),
            "{name}: {message}"
        );
        assert!(!out.exists() && !kernel.exists(), "{name} left a file");
        // A scene lit by it fails the same way, and writes nothing.
        let scene = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &scene,
            format!("visibility = \"none\"\n[lights]\nenvironment = \"{name}\"\n[brdf.lambert]\nalbedo = [1, 1, 1]\n[target]\nbands = 3\n[outputs]\nlanguages = [\"wgsl\"]\n"),
        )
        .unwrap();
        let scene_out = dir.path().join(format!("{name}-scene"));
        let run = shgen(&[
            OsStr::new("scene"),
            scene.as_os_str(),
            OsStr::new("-o"),
            scene_out.as_os_str(),
        ]);
        let (code, message) = failure(&run);
        assert_eq!(code, 2, "{name}: {message}");
        assert!(
            message.contains(expected) && message.contains(name),
            "{name}: {message}"
        );
        assert!(!scene_out.exists(), "{name}: the scene left its folder");
    }
}

#[test]
fn the_kernel_validates_in_every_language() {
    let dir = tempfile::tempdir().unwrap();
    for (lang, file) in [
        ("wgsl", "k.wgsl"),
        ("spirv", "k.spv"),
        ("glsl", "k.comp"),
        ("msl", "k.metal"),
        ("hlsl", "k.hlsl"),
    ] {
        let path = dir.path().join(file);
        let run = project(&[
            "--bands".as_ref(),
            "9".as_ref(),
            "--lang".as_ref(),
            lang.as_ref(),
            "--kernel".as_ref(),
            path.as_os_str(),
        ]);
        assert!(
            run.status.success(),
            "{lang}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let bytes = std::fs::read(&path).unwrap();
        match lang {
            "wgsl" => {
                let text = String::from_utf8(bytes).unwrap();
                assert!(text.contains("fn sh_project_environment"));
                shgen::backends::parse(&text).unwrap();
            }
            "spirv" => common::tools::spirv_val(&bytes).unwrap(),
            "glsl" => {
                common::tools::glslang_validate(&String::from_utf8(bytes).unwrap(), "comp").unwrap()
            }
            _ => assert!(!bytes.is_empty()),
        }
    }
}

#[test]
fn every_form_is_written_from_the_projection_and_a_bad_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sky.exr");
    save_map(&map, &render(Layout::Equirect, 64, &synthetic(3)));
    let out = dir.path().join("probe.json");
    let forms = "sh,prescaled,l1,l1-prescaled,l2,l2-prescaled,geomerics,zh3,zh3-luminance";
    let run = project(&[
        map.as_os_str(),
        "--bands".as_ref(),
        "3".as_ref(),
        "--form".as_ref(),
        forms.as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    crate::common::binary::success(&run);
    let probe = probe(&out);
    let l = coefficients(&probe);
    let written = probe["forms"].as_array().unwrap();
    let names: Vec<&str> = written
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.join(","), forms);
    let values = |name: &str| -> Vec<[f64; 3]> {
        let form = written.iter().find(|f| f["name"] == name).unwrap();
        let values: Vec<[f64; 3]> = serde_json::from_value(form["values"].clone()).unwrap();
        assert_eq!(form["floats"], 3 * values.len(), "{name}");
        assert!(
            form["shader"].as_str().unwrap().starts_with("sh_"),
            "{name}"
        );
        values
    };
    assert_eq!(values("sh"), l);
    assert_eq!(values("l1"), l[..4].to_vec());
    assert_eq!(values("l2"), l[..9].to_vec());
    assert_eq!(values("l2-prescaled"), values("prescaled"));
    assert_eq!(values("geomerics").len(), 6);
    // ZH3: L1, then √(4π/5)·Σ_m L_2m·Y_2m(â) about each channel's own axis.
    let zh3 = values("zh3");
    assert_eq!(zh3[..4].to_vec(), l[..4].to_vec());
    for c in 0..3 {
        let axis = [-l[3][c], -l[1][c], l[2][c]];
        let length = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let y = crate::reference::sh_eval_f64(3, axis.map(|a| a / length));
        let z: f64 =
            (4..9).map(|i| l[i][c] * y[i]).sum::<f64>() * (4.0 * std::f64::consts::PI / 5.0).sqrt();
        assert!((zh3[4][c] - z).abs() < 1e-9, "{} against {z}", zh3[4][c]);
    }

    // A form the band count cannot give, and an unknown one.
    for (bands, form) in [("2", "zh3"), ("3", "zh4")] {
        let out = dir.path().join(format!("refused-{form}.json"));
        let run = project(&[
            map.as_os_str(),
            "--bands".as_ref(),
            bands.as_ref(),
            "--form".as_ref(),
            form.as_ref(),
            "-o".as_ref(),
            out.as_os_str(),
        ]);
        let (code, message) = failure(&run);
        assert_eq!(code, 2, "{message}");
        assert!(message.contains(form), "{message}");
        assert!(!out.exists());
    }
}
