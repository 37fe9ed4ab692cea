//! The emitted grid sampler on the GPU against the f64 trilinear
//! reference, in every encoding, at the grid's corners, edges and faces,
//! inside and outside it; `shgen project` into a grid, and bad grids.

use crate::common;

use common::random::Random;

use shgen::bands::Bands;
use shgen::environment::{Bounds, Encoding, ProbeGrid, sample_on_gpu, sampler_wgsl};
use shgen::exact::{coefficient_count, degree_order};
use shgen::gpu::{AdapterChoice, Gpu};

/// Probes a non-negative radiance could give: L0 in [0.5, 2] per channel,
/// each other coefficient within a third of its bound √(2l+1)·L0.
fn probes(count: usize, bands: u32, stream: &mut Random) -> Vec<Vec<[f64; 3]>> {
    (0..count)
        .map(|_| {
            let l0 = [0, 1, 2].map(|_| 0.5 + 1.5 * stream.unit_interval());
            (0..coefficient_count(bands))
                .map(|i| {
                    let l = degree_order(i).0;
                    if l == 0 {
                        return l0;
                    }
                    let bound = f64::from(2 * l + 1).sqrt() / 3.0;
                    l0.map(|c| c * bound * (2.0 * stream.unit_interval() - 1.0))
                })
                .collect()
        })
        .collect()
}

/// The box's corners, edge middles and face centres, the probes' own
/// points, points just inside and outside, far outside, and random inside.
fn positions(bounds: Bounds, dimensions: [u32; 3], stream: &mut Random) -> Vec<[f32; 3]> {
    let at = |f: [f64; 3]| -> [f32; 3] {
        [0, 1, 2].map(|a| {
            let (low, high) = (f64::from(bounds.min[a]), f64::from(bounds.max[a]));
            (low + f[a] * (high - low)) as f32
        })
    };
    let mut points = Vec::new();
    let marks = [-2.0, -1e-3, 0.0, 0.5, 1.0, 1.0 + 1e-3, 3.0];
    for x in marks {
        for y in marks {
            for z in marks {
                points.push(at([x, y, z]));
            }
        }
    }
    for i in 0..dimensions[0] {
        for j in 0..dimensions[1] {
            for k in 0..dimensions[2] {
                let f = |n: u32, d: u32| {
                    if d > 1 {
                        f64::from(n) / f64::from(d - 1)
                    } else {
                        0.0
                    }
                };
                points.push(at([
                    f(i, dimensions[0]),
                    f(j, dimensions[1]),
                    f(k, dimensions[2]),
                ]));
            }
        }
    }
    points.extend((0..64).map(|_| {
        at([
            stream.unit_interval(),
            stream.unit_interval(),
            stream.unit_interval(),
        ])
    }));
    points
}

#[test]
fn the_sampler_matches_the_f64_trilinear_reference_in_every_encoding() {
    let gpu = Gpu::new(&AdapterChoice::Auto).unwrap();
    let mut stream = Random(0x5eed);
    let bounds = Bounds::parse("-1,0,2.5:3,0.5,6").unwrap();
    for (e, encoding) in Encoding::ALL.into_iter().enumerate() {
        // A grid one probe thick along x, at 2 bands, for two of them.
        let thin = matches!(encoding, Encoding::F32 | Encoding::RatioUnorm8);
        let shapes: &[(u32, [u32; 3])] = if thin {
            &[(3, [3, 2, 4]), (2, [1, 3, 2])]
        } else {
            &[(3, [3, 2, 4])]
        };
        for &(bands, dimensions) in shapes {
            let count = dimensions.iter().product::<u32>() as usize;
            let probes = probes(count, bands, &mut stream);
            // Every other encoding with validity: one probe out, one half in.
            let validity = (e % 2 == 1).then(|| {
                let mut weights = vec![1.0; count];
                weights[1] = 0.0;
                weights[count - 1] = 0.5;
                weights
            });
            let grid = ProbeGrid::new(encoding, dimensions, bounds, &probes, validity).unwrap();
            let points = positions(bounds, dimensions, &mut stream);
            let samples = sample_on_gpu(&gpu, &grid, &points).unwrap();
            let scale = (0..count)
                .flat_map(|_| probes.iter().flatten().flatten())
                .fold(0.0f64, |m, c| m.max(c.abs()));
            for (point, sample) in points.iter().zip(&samples) {
                let reference = grid.sample(*point);
                for (k, (s, r)) in sample.iter().zip(&reference).enumerate() {
                    for ch in 0..3 {
                        let error = (f64::from(s[ch]) - r[ch]).abs();
                        assert!(
                            error <= 4e-6 * scale,
                            "{encoding:?} at {bands} bands, {point:?}, coefficient {k}: GPU {} vs f64 {}",
                            s[ch],
                            r[ch]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_sampler_translates_to_every_language() {
    for encoding in Encoding::ALL {
        let wgsl = sampler_wgsl(Bands::of(3), encoding, Default::default(), "sh_", &[]).unwrap();
        for lang in [
            shgen::backends::Lang::Glsl,
            shgen::backends::Lang::GlslEs,
            shgen::backends::Lang::Spirv,
            shgen::backends::Lang::Msl,
            shgen::backends::Lang::Hlsl,
        ] {
            shgen::backends::translate(&wgsl, lang, &Default::default())
                .unwrap_or_else(|e| panic!("{encoding:?} in {lang:?}: {e}"));
        }
    }
}

/// Writes 64 small cube strips into `dir`, map k lit by `synthetic` with
/// its L0 scaled by 1 + k/64.
fn sixty_four_maps(dir: &std::path::Path) {
    for k in 0..64 {
        let mut coefficients = common::maps::synthetic(3);
        coefficients[0] = coefficients[0].map(|c| c * (1.0 + f64::from(k) / 64.0));
        let map = common::maps::render(
            shgen::environment::Layout::HorizontalStrip,
            8,
            &coefficients,
        );
        common::maps::save_map(&dir.join(format!("probe{k:02}.exr")), &map);
    }
}

fn project(args: &[&std::ffi::OsStr]) -> std::process::Output {
    let mut all = vec![std::ffi::OsStr::new("project")];
    all.extend_from_slice(args);
    common::binary::shgen(&all)
}

#[test]
fn sixty_four_maps_project_to_a_grid_in_one_gpu_run() {
    let dir = tempfile::tempdir().unwrap();
    let maps = dir.path().join("maps");
    std::fs::create_dir(&maps).unwrap();
    sixty_four_maps(&maps);
    let out = dir.path().join("grid.json");
    let run = project(&[
        maps.as_os_str(),
        "--bands".as_ref(),
        "3".as_ref(),
        "--grid".as_ref(),
        "4x4x4".as_ref(),
        "--bounds".as_ref(),
        "0,0,0:6,3,3".as_ref(),
        "--encoding".as_ref(),
        "f16".as_ref(),
        "--gpu".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    let stdout = crate::common::binary::success(&run);
    assert!(
        stdout.contains("1 dispatch of the projection kernel") && stdout.contains("ms per probe"),
        "{stdout}"
    );
    let grid: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(grid["dimensions"], serde_json::json!([4, 4, 4]));
    assert_eq!(
        grid["maps"][1].as_str().unwrap(),
        maps.join("probe01.exr").to_str().unwrap()
    );
    let buffer: Vec<u32> = serde_json::from_value(grid["buffer"].clone()).unwrap();
    let words = Encoding::F16.words(3);
    assert_eq!(buffer.len(), 12 + 64 * words);
    assert_eq!(&buffer[..4], &[4, 4, 4, 0]);
    for k in 0..64 {
        // The CPU's f64 projection of the map as saved, against the GPU's
        // in binary16.
        let map = shgen::environment::load(&maps.join(format!("probe{k:02}.exr"))).unwrap();
        let cpu = shgen::environment::project(
            &map,
            &shgen::environment::Projection {
                bands: Bands::of(3),
                window: shgen::Window::NONE,
                rotation: shgen::environment::Rotation::IDENTITY,
            },
        );
        let probe = Encoding::F16.decode(&buffer[12 + k * words..12 + (k + 1) * words], 3);
        for (i, (p, c)) in probe.iter().zip(&cpu.coefficients).enumerate() {
            for ch in 0..3 {
                assert!(
                    (p[ch] - c[ch]).abs() <= 1e-3 * c[ch].abs() + 1e-6,
                    "probe {k}, coefficient {i}: {p:?} vs {c:?}"
                );
            }
        }
    }
}

#[test]
fn bad_grids_exit_2_naming_the_file_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let maps = dir.path().join("maps");
    std::fs::create_dir(&maps).unwrap();
    for k in 0..4 {
        let map = common::maps::render(
            shgen::environment::Layout::HorizontalStrip,
            8,
            &common::maps::synthetic(2),
        );
        common::maps::save_map(&maps.join(format!("m{k}.exr")), &map);
    }
    let wide = dir.path().join("wide.exr");
    common::maps::save_map(
        &wide,
        &common::maps::render(
            shgen::environment::Layout::HorizontalStrip,
            16,
            &common::maps::synthetic(2),
        ),
    );
    let broken = dir.path().join("broken.hdr");
    std::fs::write(&broken, b"#?RADIANCE\n").unwrap();
    let validity = dir.path().join("validity.json");
    std::fs::write(&validity, "[1, 1, 1]").unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let m = |k: usize| maps.join(format!("m{k}.exr")).into_os_string();
    let out = dir.path().join("grid.json");
    let sampler = dir.path().join("sampler.wgsl");
    let cases: Vec<(Vec<std::ffi::OsString>, &str)> = vec![
        (vec![m(0), m(1), m(2), wide.clone().into()], "wide.exr"),
        (vec![m(0), m(1), broken.clone().into(), m(3)], "broken.hdr"),
        (
            vec![m(0), m(1), m(2), dir.path().join("gone.exr").into()],
            "gone.exr",
        ),
        (vec![empty.clone().into()], "holds no .hdr or .exr"),
        (vec![m(0), m(1), m(2)], "holds 4 probes, got 3 maps"),
        (
            vec![
                maps.clone().into(),
                "--validity".into(),
                validity.clone().into(),
            ],
            "validity needs 4",
        ),
        (
            vec![maps.clone().into(), "--encoding".into(), "f16,f32".into()],
            "one --encoding",
        ),
        (
            vec![maps.clone().into(), "--encoding".into(), "f8".into()],
            "f8",
        ),
        (
            vec![maps.clone().into(), "--layout".into(), "frostbite".into()],
            "frostbite",
        ),
    ];
    for (extra, expected) in cases {
        let mut args: Vec<std::ffi::OsString> = extra;
        for a in [
            "--bands",
            "3",
            "--grid",
            "2x2x1",
            "--bounds",
            "0,0,0:1,1,1",
            "-o",
        ] {
            args.push(a.into());
        }
        args.push(out.clone().into());
        args.push("--sampler".into());
        args.push(sampler.clone().into());
        let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
        let run = project(&refs);
        let (code, message) = common::binary::failure(&run);
        assert_eq!(code, 2, "{expected}: {message}");
        assert!(message.contains(expected), "{expected}: {message}");
        assert!(!out.exists() && !sampler.exists(), "{expected} left a file");
    }
    // Many maps without --grid.
    let run = project(&[maps.as_os_str(), "--bands".as_ref(), "3".as_ref()]);
    let (code, message) = common::binary::failure(&run);
    assert_eq!(code, 2);
    assert!(message.contains("4 maps make a grid"), "{message}");
}

#[test]
fn the_sampler_validates_in_every_language() {
    let dir = tempfile::tempdir().unwrap();
    let mut glsl = Vec::new();
    for encoding in Encoding::ALL {
        for (lang, file) in [
            ("wgsl", "s.wgsl"),
            ("spirv", "s.spv"),
            ("glsl", "s.glsl"),
            ("glsl-es", "s.es.glsl"),
            ("msl", "s.metal"),
            ("hlsl", "s.hlsl"),
        ] {
            let path = dir.path().join(format!("{encoding}-{file}"));
            let run = project(&[
                "--bands".as_ref(),
                "3".as_ref(),
                "--encoding".as_ref(),
                encoding.name().as_ref(),
                "--lang".as_ref(),
                lang.as_ref(),
                "--grid-binding".as_ref(),
                "1,4".as_ref(),
                "--sampler".as_ref(),
                path.as_os_str(),
            ]);
            assert!(
                run.status.success(),
                "{encoding} {lang}: {}",
                String::from_utf8_lossy(&run.stderr)
            );
            let bytes = std::fs::read(&path).unwrap();
            match lang {
                "wgsl" => {
                    let text = String::from_utf8(bytes).unwrap();
                    assert!(
                        text.contains("@group(1) @binding(4) var<storage, read> sh_probe_grid")
                    );
                    shgen::backends::parse(&text).unwrap();
                }
                "spirv" => common::tools::spirv_val(&bytes).unwrap(),
                "glsl" | "glsl-es" => {
                    let include = String::from_utf8(bytes).unwrap();
                    assert!(!include.contains("void main"), "{include}");
                    let version = if lang == "glsl" {
                        "#version 450\n"
                    } else {
                        "#version 310 es\nprecision highp float;\nprecision highp int;\n"
                    };
                    glsl.push((
                        format!("{encoding} {lang}"),
                        format!("{version}{include}\nlayout(local_size_x = 1) in;\nlayout(std430, binding = 5) buffer Out {{ vec4 data[]; }};\nvoid main() {{ vec3 c[9] = sh_probe_grid_sample(vec3(0.5)); data[0] = vec4(c[8], 1.0); }}\n"),
                    ));
                }
                _ => assert!(
                    String::from_utf8(bytes)
                        .unwrap()
                        .contains("sh_probe_grid_sample")
                ),
            }
        }
    }
    common::tools::glslang_validate_all(&glsl, "comp").unwrap();
}
