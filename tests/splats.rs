//! `shgen rotate` end to end: a Gaussian splat file turned and turned back,
//! and malformed files refused with one line.

use crate::common;

use common::binary::{failure, shgen};
use shgen::environment::{Basis, Rotation};
use shgen::methods::splat_index;
use shgen::splats::SplatFile;

/// A file of `count` splats of SH `degree` with values from a fixed LCG.
fn random_file(count: usize, degree: usize, normals: bool) -> SplatFile {
    let mut file = SplatFile::new(count, degree, normals);
    let mut state = 0x9e37_79b9_7f4a_7c15u64 + degree as u64;
    for v in file.values.iter_mut() {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *v = ((state >> 40) as f32 / (1u64 << 24) as f32) * 4.0 - 2.0;
    }
    file
}

fn run(args: &[&std::ffi::OsStr]) -> std::process::Output {
    let output = shgen(args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// Channel `c` of splat `k`'s colour (before the +0.5 and the clamp) from d.
fn colour(file: &SplatFile, basis: &Basis, k: usize, c: usize, d: [f64; 3]) -> f64 {
    let splat = &file.values[k * file.stride()..(k + 1) * file.stride()];
    // f_dc and f_rest are adjacent in the files these tests write.
    let dc = file.index("f_dc_0").unwrap();
    let mut y = vec![0.0; 16];
    basis.eval(d, &mut y);
    let coefficient = |i: usize| f64::from(splat[dc + splat_index(4, i, c)]);
    (0..16).map(|i| coefficient(i) * y[i]).sum()
}

/// A million splats of degree 3, turned by R and then by Rᵀ: each splat
/// comes back within f32 rounding, and in between, it looks from R·d as it
/// looked from d, at R·p.
#[test]
fn a_million_splats_turned_and_turned_back_are_the_scene_again() {
    let dir = tempfile::tempdir().unwrap();
    let [original, turned, back] =
        ["original.ply", "turned.ply", "back.ply"].map(|n| dir.path().join(n));
    let file = random_file(1_000_000, 3, true);
    std::fs::write(&original, file.bytes()).unwrap();
    let r = Rotation::axis_angle([1.0, -2.0, 0.5], 73.0).unwrap();
    let rows = r.rows();
    let matrix: Vec<String> = rows.iter().flatten().map(|v| format!("{v:.17}")).collect();
    let inverse: Vec<String> = r
        .inverse()
        .rows()
        .iter()
        .flatten()
        .map(|v| format!("{v:.17}"))
        .collect();
    let output = run(&[
        "rotate".as_ref(),
        original.as_os_str(),
        "--matrix".as_ref(),
        matrix.join(",").as_ref(),
        "-o".as_ref(),
        turned.as_os_str(),
    ]);
    let report = String::from_utf8_lossy(&output.stderr);
    assert!(
        report.contains("1000000 splats of SH degree 3") && report.contains("per million"),
        "{report}"
    );
    run(&[
        "rotate".as_ref(),
        turned.as_os_str(),
        "--matrix".as_ref(),
        inverse.join(",").as_ref(),
        "-o".as_ref(),
        back.as_os_str(),
    ]);

    let read =
        |path: &std::path::Path| SplatFile::parse(&std::fs::read(path).unwrap(), "test").unwrap();
    let (middle, end) = (read(&turned), read(&back));
    let largest = file
        .values
        .iter()
        .zip(&end.values)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max);
    assert!(largest < 2e-5, "back within {largest}");

    let basis = Basis::new(4);
    let x = file.index("x").unwrap();
    for k in [0, 1, 999_999] {
        let p = [0, 1, 2].map(|i| f64::from(file.values[k * file.stride() + x + i]));
        let moved = [0, 1, 2].map(|i| f64::from(middle.values[k * middle.stride() + x + i]));
        let expected = r.apply(p);
        for i in 0..3 {
            assert!(
                (moved[i] - expected[i]).abs() < 1e-5,
                "splat {k} at {moved:?}, not {expected:?}"
            );
        }
        for d in [[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [-0.48, 0.6, -0.64]] {
            for c in 0..3 {
                let before = colour(&file, &basis, k, c, d);
                let after = colour(&middle, &basis, k, c, r.apply(d));
                assert!(
                    (before - after).abs() < 1e-5,
                    "splat {k} channel {c} from {d:?}: {before} then {after}"
                );
            }
        }
    }
}

/// Each malformed file: exit 2, one line naming what is wrong, no output.
#[test]
fn a_malformed_splat_file_is_one_line_and_exit_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = random_file(10, 3, false).bytes();
    let header_end = good.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = String::from_utf8(good[..header_end].to_vec()).unwrap();
    let body = &good[header_end..];
    let with_header = |text: String| [text.as_bytes(), body].concat();
    let mut nan = good.clone();
    nan[header_end + 4 * 7..header_end + 4 * 8].copy_from_slice(&f32::NAN.to_le_bytes());
    let degree_four: String = (45..72)
        .map(|k| format!("property float f_rest_{k}\n"))
        .collect();
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("truncated", good[..good.len() - 5].to_vec(), "truncated"),
        (
            "trailing bytes",
            [good.as_slice(), &[0; 4]].concat(),
            "bytes after the 10 splats",
        ),
        (
            "not a ply",
            b"hello\nend_header\n".to_vec(),
            "not a PLY file",
        ),
        (
            "no header end",
            b"ply\nformat binary_little_endian 1.0\n".to_vec(),
            "no end_header",
        ),
        (
            "ascii",
            with_header(header.replace("binary_little_endian", "ascii")),
            "format ascii",
        ),
        (
            "a double",
            with_header(header.replace("property float opacity", "property double opacity")),
            "opacity is double",
        ),
        (
            "a list",
            with_header(
                header.replace("property float opacity", "property list uchar int opacity"),
            ),
            "no lists",
        ),
        (
            "out of order",
            with_header(header.replace("f_rest_3\n", "f_rest_x\n")),
            "in order",
        ),
        (
            "degree 4",
            with_header(header.replace(
                "property float opacity",
                &format!("{degree_four}property float opacity"),
            )),
            "72 f_rest properties",
        ),
        (
            "no rotation",
            with_header(header.replace("property float rot_3\n", "")),
            "no property rot_3",
        ),
        ("NaN", nan, "splat 0: f_rest_1 is NaN"),
    ];
    for (what, bytes, message) in cases {
        let input = dir.path().join("in.ply");
        let output = dir.path().join("out.ply");
        std::fs::write(&input, &bytes).unwrap();
        let run = shgen(&[
            "rotate".as_ref(),
            input.as_os_str(),
            "--axis".as_ref(),
            "0,0,1".as_ref(),
            "--degrees".as_ref(),
            "90".as_ref(),
            "-o".as_ref(),
            output.as_os_str(),
        ]);
        let (code, line) = failure(&run);
        assert_eq!(code, 2, "{what}: {line}");
        assert!(line.contains(message), "{what}: {line}");
        assert!(!output.exists(), "{what}: an output was written");
    }
}

/// The bulk kernel on the GPU and the CPU's threads turn the SH alike, to
/// f32 rounding, at every degree but 0 (which does not turn).
#[test]
fn the_gpu_kernel_and_the_cpu_turn_the_sh_alike() {
    let dir = tempfile::tempdir().unwrap();
    for degree in 1..=3 {
        let file = random_file(10_000, degree, false);
        let input = dir.path().join("in.ply");
        std::fs::write(&input, file.bytes()).unwrap();
        let turned = |cpu: bool| {
            let output = dir.path().join(format!("out-{cpu}.ply"));
            let mut args: Vec<&std::ffi::OsStr> = vec![
                "rotate".as_ref(),
                input.as_os_str(),
                "--axis".as_ref(),
                "0.3,-1,2".as_ref(),
                "--degrees".as_ref(),
                "-131".as_ref(),
                "-o".as_ref(),
                output.as_os_str(),
            ];
            if cpu {
                args.push("--cpu".as_ref());
            }
            let report = String::from_utf8_lossy(&run(&args).stderr).into_owned();
            assert_eq!(report.contains("bulk kernel"), !cpu, "{report}");
            SplatFile::parse(&std::fs::read(&output).unwrap(), "test").unwrap()
        };
        let (gpu, cpu) = (turned(false), turned(true));
        let largest = gpu
            .values
            .iter()
            .zip(&cpu.values)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(largest < 4e-6, "degree {degree}: {largest}");
    }
}

/// `shgen rotate --kernel`: the bulk kernel at degrees 1 to 3 in every
/// language that holds an entry point, checked by naga, spirv-val and
/// glslang; WESL, a degree without a turn and a failing scene beside it
/// are one line, exit 2, and nothing written.
#[test]
fn the_bulk_kernel_is_written_in_every_language_and_refused_where_it_cannot_be() {
    let dir = tempfile::tempdir().unwrap();
    for bands in ["2", "3", "4"] {
        for (lang, file) in [
            ("wgsl", "k.wgsl"),
            ("spirv", "k.spv"),
            ("glsl", "k.comp"),
            ("glsl-es", "k.es.comp"),
            ("msl", "k.metal"),
            ("hlsl", "k.hlsl"),
        ] {
            let path = dir.path().join(format!("{bands}-{file}"));
            run(&[
                "rotate".as_ref(),
                "--kernel".as_ref(),
                path.as_os_str(),
                "--bands".as_ref(),
                bands.as_ref(),
                "--lang".as_ref(),
                lang.as_ref(),
            ]);
            let bytes = std::fs::read(&path).unwrap();
            let text = || String::from_utf8(bytes.clone()).unwrap();
            match lang {
                "wgsl" => {
                    assert!(text().contains("fn sh_rotate_splats("));
                    shgen::backends::parse(&text()).unwrap();
                }
                "spirv" => common::tools::spirv_val(&bytes).unwrap(),
                "glsl" | "glsl-es" => common::tools::glslang_validate(&text(), "comp").unwrap(),
                _ => assert!(text().contains("sh_rotate_splat"), "{lang}"),
            }
        }
    }
    let kernel = dir.path().join("refused.wgsl");
    let turned = dir.path().join("out.ply");
    let scene = dir.path().join("truncated.ply");
    std::fs::write(&scene, &random_file(4, 2, false).bytes()[..100]).unwrap();
    let cases: [(Vec<&std::ffi::OsStr>, &str); 3] = [
        (
            vec!["--bands".as_ref(), "1".as_ref()],
            "SH degree 1 to 3, --bands 2 to 4, got --bands 1",
        ),
        (
            vec![
                "--bands".as_ref(),
                "3".as_ref(),
                "--lang".as_ref(),
                "wesl".as_ref(),
            ],
            "WESL",
        ),
        (
            vec![
                "--bands".as_ref(),
                "3".as_ref(),
                scene.as_os_str(),
                "--axis".as_ref(),
                "0,0,1".as_ref(),
                "--degrees".as_ref(),
                "9".as_ref(),
                "-o".as_ref(),
                turned.as_os_str(),
            ],
            "truncated",
        ),
    ];
    for (extra, message) in cases {
        let mut args: Vec<&std::ffi::OsStr> =
            vec!["rotate".as_ref(), "--kernel".as_ref(), kernel.as_os_str()];
        args.extend(extra);
        let (code, line) = failure(&shgen(&args));
        assert_eq!(code, 2, "{line}");
        assert!(line.contains(message), "{line}");
        assert!(!kernel.exists() && !turned.exists(), "{line}");
    }
}
