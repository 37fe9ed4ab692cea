//! Probes as engines store them: every layout round-trips, and each engine's
//! shader formula, in our rendition from its source, gives shgen's
//! irradiance from the layout's values; `project --layout` and `convert`
//! through the real binary.

use crate::common;

use common::binary::{failure, shgen};
use common::random::Random;
use shgen::environment::{Basis, EngineLayout};

/// A probe of `bands` bands with values exact in f32, as a file holds them.
fn probe(bands: u32, random: &mut Random) -> Vec<[f64; 3]> {
    (0..bands * bands)
        .map(|_| [(); 3].map(|_| f64::from(random.next() as f32)))
        .collect()
}

/// E(n) per channel, Σ Â_l·L_i·Y_i(n) in f64.
fn irradiance(coefficients: &[[f64; 3]], n: [f64; 3]) -> [f64; 3] {
    let bands = (coefficients.len() as f64).sqrt() as u32;
    let mut y = vec![0.0; coefficients.len()];
    Basis::new(bands).eval(n, &mut y);
    let cosine = [
        std::f64::consts::PI,
        2.0 * std::f64::consts::PI / 3.0,
        std::f64::consts::PI / 4.0,
    ];
    let mut e = [0.0; 3];
    for (i, c) in coefficients.iter().enumerate() {
        let l = (i as f64).sqrt() as usize;
        for ch in 0..3 {
            e[ch] += cosine[l] * c[ch] * y[i];
        }
    }
    e
}

#[test]
fn every_layout_round_trips() {
    let mut random = Random(7);
    for layout in EngineLayout::ALL {
        for bands in 1..=layout.max_bands().min(9) {
            for _ in 0..20 {
                let original = probe(bands, &mut random);
                let rows = layout.encode(&original).unwrap();
                let rows: Vec<Vec<f64>> = rows
                    .iter()
                    .map(|row| row.iter().map(|&v| f64::from(v)).collect())
                    .collect();
                let decoded = layout.decode(&rows).unwrap();
                for (i, (d, o)) in decoded.iter().zip(&original).enumerate() {
                    for ch in 0..3 {
                        let exact = matches!(layout, EngineLayout::Shgen | EngineLayout::Threejs);
                        if exact {
                            // Reordered and negated: the same bits.
                            assert_eq!(
                                (d[ch] as f32).to_bits(),
                                (o[ch] as f32).to_bits(),
                                "{layout} {i}"
                            );
                            continue;
                        }
                        // One rounding of the stored float; Unity's SHA.w
                        // holds L0 less a share of L6.
                        let held = match (layout, i) {
                            (EngineLayout::Unity, 0) if bands == 3 => {
                                o[ch].abs() + original[6][ch].abs()
                            }
                            _ => o[ch].abs(),
                        };
                        assert!(
                            (d[ch] - o[ch]).abs() <= held * f64::from(f32::EPSILON),
                            "{layout} {bands} bands, coefficient {i}: {} against {}",
                            d[ch],
                            o[ch]
                        );
                    }
                }
            }
        }
    }
}

/// Filament's `surface_light_indirect.fs`, Unity's SHEvalLinearL0L1 +
/// SHEvalLinearL2 and Godot's monomials: 1, y, z, x, xy, yz, 3z² − 1, xz,
/// x² − y².
fn monomials([x, y, z]: [f64; 3]) -> [f64; 9] {
    [
        1.0,
        y,
        z,
        x,
        y * x,
        y * z,
        3.0 * z * z - 1.0,
        z * x,
        x * x - y * y,
    ]
}

/// three.js's `shGetIrradianceAt` (lights_pars_begin.glsl.js), its constants
/// as it writes them: E(n).
fn threejs_irradiance(sh: &[Vec<f64>], [x, y, z]: [f64; 3]) -> [f64; 3] {
    let terms = [
        0.886227,
        2.0 * 0.511664 * y,
        2.0 * 0.511664 * z,
        2.0 * 0.511664 * x,
        2.0 * 0.429043 * x * y,
        2.0 * 0.429043 * y * z,
        0.743125 * z * z - 0.247708,
        2.0 * 0.429043 * x * z,
        0.429043 * (x * x - y * y),
    ];
    [0, 1, 2].map(|ch| (0..9).map(|i| sh[i][ch] * terms[i]).sum())
}

/// Godot's LightmapGI capture in scene_forward_clustered.glsl, before the
/// albedo: E(n)/π.
fn godot_irradiance(sh: &[Vec<f64>], [x, y, z]: [f64; 3]) -> [f64; 3] {
    let (c1, c2, c3, c4, c5) = (0.429043, 0.511664, 0.743125, 0.886227, 0.247708);
    [0, 1, 2].map(|ch| {
        let s = |i: usize| sh[i][ch];
        c1 * s(8) * (x * x - y * y) + c3 * s(6) * z * z + c4 * s(0) - c5 * s(6)
            + 2.0 * c1 * s(4) * x * y
            + 2.0 * c1 * s(7) * x * z
            + 2.0 * c1 * s(5) * y * z
            + 2.0 * c2 * s(3) * x
            + 2.0 * c2 * s(1) * y
            + 2.0 * c2 * s(2) * z
    })
}

/// Filament's `iblSH` evaluation: E(n)/π.
fn filament_irradiance(sh: &[Vec<f64>], n: [f64; 3]) -> [f64; 3] {
    let p = monomials(n);
    [0, 1, 2].map(|ch| sh.iter().zip(p).map(|(c, p)| c[ch] * p).sum())
}

/// Unity's ShadeSH9 on unity_SHAr..unity_SHC for a normal in Unity's
/// left-handed axes: E(n)/π.
fn unity_shade_sh9(sh: &[Vec<f64>], [x, y, z]: [f64; 3]) -> [f64; 3] {
    let dot = |a: &[f64], b: [f64; 4]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    let normal = [x, y, z, 1.0];
    let vb = [x * y, y * z, z * z, z * x];
    let vc = x * x - y * y;
    [0, 1, 2].map(|ch| dot(&sh[ch], normal) + dot(&sh[3 + ch], vb) + sh[6][ch] * vc)
}

#[test]
fn each_layout_gives_its_engines_irradiance() {
    let mut random = Random(11);
    for _ in 0..200 {
        let original = probe(3, &mut random);
        let n = random.unit();
        let e = irradiance(&original, n);
        let scale: f64 = original.iter().flatten().map(|c| c.abs()).sum();
        let rows = |layout: EngineLayout| -> Vec<Vec<f64>> {
            layout
                .encode(&original)
                .unwrap()
                .iter()
                .map(|row| row.iter().map(|&v| f64::from(v)).collect())
                .collect()
        };
        let pi = std::f64::consts::PI;
        let unity_normal = [n[0], n[1], -n[2]];
        // The engines' own constants have 6 digits; the pre-scaled layouts
        // none, so their error is the f32 rounding of the values alone.
        let cases = [
            (
                "threejs",
                threejs_irradiance(&rows(EngineLayout::Threejs), n),
                e,
                2e-6,
            ),
            (
                "godot",
                godot_irradiance(&rows(EngineLayout::Godot), n),
                e.map(|v| v / pi),
                2e-6,
            ),
            (
                "filament",
                filament_irradiance(&rows(EngineLayout::Filament), n),
                e.map(|v| v / pi),
                3e-7,
            ),
            (
                "unity",
                unity_shade_sh9(&rows(EngineLayout::Unity), unity_normal),
                e.map(|v| v / pi),
                3e-7,
            ),
        ];
        for (engine, got, expected, tolerance) in cases {
            for ch in 0..3 {
                assert!(
                    (got[ch] - expected[ch]).abs() <= tolerance * scale,
                    "{engine} at {n:?}: {} against {}",
                    got[ch],
                    expected[ch]
                );
            }
        }
    }
}

#[test]
fn project_writes_the_layouts_and_convert_reads_them() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sky.exr");
    let texels: Vec<[f32; 3]> = (0..32 * 16)
        .map(|i| [1.0 + (i % 7) as f32, 0.5, (i / 32) as f32 * 0.1])
        .collect();
    common::maps::save(&map, 32, 16, &texels);
    let probe = dir.path().join("probe.json");
    let output = shgen(&[
        "project",
        map.to_str().unwrap(),
        "--bands",
        "3",
        "--layout",
        "unity,threejs",
        "-o",
        probe.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&probe).unwrap()).unwrap();
    let layouts = json["layouts"].as_array().unwrap();
    assert_eq!(layouts[0]["name"], "unity");
    assert_eq!(layouts[0]["rows"].as_array().unwrap().len(), 7);
    assert_eq!(layouts[1]["rows"].as_array().unwrap().len(), 9);
    // The file's Unity layout back to shgen's coefficients, then to three.js's.
    let convert = |from: &str, to: &str, input: &std::path::Path| {
        let output = shgen(&[
            "convert",
            input.to_str().unwrap(),
            "--from",
            from,
            "--to",
            to,
        ]);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        serde_json::from_slice::<Vec<Vec<f64>>>(&output.stdout).unwrap()
    };
    let coefficients = dir.path().join("coefficients.json");
    std::fs::write(
        &coefficients,
        serde_json::to_string(&convert("unity", "shgen", &probe)).unwrap(),
    )
    .unwrap();
    let threejs = convert("shgen", "threejs", &coefficients);
    let written: Vec<Vec<f64>> = serde_json::from_value(layouts[1]["rows"].clone()).unwrap();
    for (a, b) in threejs.iter().flatten().zip(written.iter().flatten()) {
        assert!((a - b).abs() <= 4e-7 * (1.0 + b.abs()), "{a} against {b}");
    }
}

#[test]
fn bad_layouts_and_probes_are_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sky.exr");
    common::maps::save(&map, 4, 2, &[[1.0; 3]; 8]);
    let out = dir.path().join("out.json");
    let rows = dir.path().join("rows.json");
    std::fs::write(&rows, "[[1, 2, 3], [4, 5]]").unwrap();
    let square = dir.path().join("square.json");
    std::fs::write(&square, "[[1, 2, 3], [4, 5, 6]]").unwrap();
    let (map, out_path, rows, square) = (
        map.to_str().unwrap(),
        out.to_str().unwrap(),
        rows.to_str().unwrap(),
        square.to_str().unwrap(),
    );
    for (args, says) in [
        (
            vec![
                "project", map, "--bands", "2", "--layout", "unreal", "-o", out_path,
            ],
            "unreal",
        ),
        (
            vec![
                "project", map, "--bands", "4", "--layout", "unity", "-o", out_path,
            ],
            "at most 3 bands",
        ),
        (
            vec![
                "convert", rows, "--from", "shgen", "--to", "unity", "-o", out_path,
            ],
            "rows.json",
        ),
        (
            vec![
                "convert", square, "--from", "threejs", "--to", "shgen", "-o", out_path,
            ],
            "square.json",
        ),
        (
            vec![
                "convert", map, "--from", "godot", "--to", "shgen", "-o", out_path,
            ],
            "sky.exr",
        ),
        (
            vec![
                "convert",
                square,
                "--from",
                "shgen",
                "--to",
                "shgen",
                "--matrix",
                "1,0,0,0,1,0,0,0,-1",
                "-o",
                out_path,
            ],
            "mirror",
        ),
        (
            vec![
                "convert",
                square,
                "--from",
                "shgen",
                "--to",
                "shgen",
                "--axis",
                "1,0",
                "--degrees",
                "3",
                "-o",
                out_path,
            ],
            "3 numbers",
        ),
    ] {
        let (code, text) = failure(&shgen(&args));
        assert_eq!(code, 2, "{args:?}: {text}");
        assert!(text.contains(says), "{args:?}: {text}");
        assert!(!out.exists(), "{args:?} wrote {out:?}");
    }
}

/// `convert --axis --degrees` turns the probe; turning it back gives it
/// again, within the f32 rounding of the file between.
#[test]
fn convert_turns_a_probe_and_back() {
    let dir = tempfile::tempdir().unwrap();
    let mut random = Random(3);
    let original = probe(3, &mut random);
    let input = dir.path().join("probe.json");
    std::fs::write(&input, serde_json::to_string(&original).unwrap()).unwrap();
    let turned = dir.path().join("turned.json");
    let run = |args: &[&str]| {
        let output = shgen(args);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        output.stdout
    };
    let (input, turned_path) = (input.to_str().unwrap(), turned.to_str().unwrap());
    let common = [
        "convert", "--from", "shgen", "--to", "shgen", "--axis", "1,2,3",
    ];
    run(&[&common[..], &["--degrees", "33", input, "-o", turned_path]].concat());
    let written: Vec<Vec<f64>> = serde_json::from_slice(&std::fs::read(&turned).unwrap()).unwrap();
    assert!(
        written
            .iter()
            .flatten()
            .zip(original.iter().flatten())
            .any(|(a, b)| (a - b).abs() > 1e-3)
    );
    let back: Vec<Vec<f64>> =
        serde_json::from_slice(&run(
            &[&common[..], &["--degrees", "-33", turned_path]].concat()
        ))
        .unwrap();
    let scale: f64 = original.iter().flatten().map(|c| c.abs()).sum();
    for (a, b) in back.iter().flatten().zip(original.iter().flatten()) {
        assert!(
            (a - b).abs() <= 4.0 * f64::from(f32::EPSILON) * scale,
            "{a} against {b}"
        );
    }
}
