//! End-to-end tests of the real binary.

use crate::common;

use shgen::Lang;
use std::process::{Command, Output};

use common::binary::{command, failure, shgen};

fn stderr_line(output: &Output) -> String {
    common::binary::failure(output).1
}

/// Runs `args`, which must fail as bad input: exit code 2, one line on
/// stderr, nothing on stdout.
fn rejected(args: &[&str]) {
    let out = shgen(args);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    stderr_line(&out);
    assert!(out.stdout.is_empty(), "{args:?}");
}

#[test]
fn coeffs_json_has_the_documented_shape() {
    let out = shgen(&[
        "coeffs",
        "--bracket",
        "gaunt",
        "--bands",
        "2",
        "--format",
        "json",
    ]);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["bracket"], "gaunt");
    assert_eq!(json["bands"], 2);
    let entries = json["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 10);
    let first = entries[0].as_object().unwrap();
    let keys: Vec<&str> = first.keys().map(String::as_str).collect();
    assert_eq!(keys, ["exact", "i", "j", "k", "value"]);
    assert_eq!(first["exact"], "1/(2*sqrt(pi))");
    assert_eq!(first["value"], 0.28209479177387814);
}

#[test]
fn coeffs_keys_follow_the_bracket() {
    let keys = |bracket: &str| -> Vec<String> {
        let out = shgen(&[
            "coeffs",
            "--bracket",
            bracket,
            "--bands",
            "3",
            "--format",
            "json",
        ]);
        assert!(out.status.success());
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        json["entries"][0]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect()
    };
    assert_eq!(keys("cos-local"), ["exact", "i", "k", "value"]);
    assert_eq!(keys("cos-zonal"), ["exact", "l", "value"]);
    assert_eq!(keys("cos-zh"), ["exact", "i", "j", "k", "value"]);
}

#[test]
fn coeffs_table_lists_exact_values() {
    let out = shgen(&["coeffs", "--bracket", "cos-local", "--bands", "3"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 1 + 19);
    assert!(text.contains("sqrt(1/12)"), "{text}");
}

#[test]
fn bad_band_counts_are_one_line_errors_with_exit_code_two() {
    for bands in ["0", "17", "abc", "-1"] {
        let out = shgen(&["coeffs", "--bracket", "gaunt", "--bands", bands]);
        assert_eq!(out.status.code(), Some(2), "bands {bands}");
        assert!(stderr_line(&out).contains("1 to 16"), "bands {bands}");
    }
}

#[test]
fn emit_writes_a_file_atomically_and_keeps_it_on_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sh.wgsl");
    let path_text = path.to_str().unwrap();
    let out = shgen(&["emit", "--bands", "3", "-o", path_text]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(&path).unwrap();
    assert!(written.contains("fn sh_mul_cos(l: array<f32, 9>) -> array<f32, 9>"));
    assert!(written.contains("// Command: shgen emit --bands 3 -o"));
    // A failing run leaves the existing file as it was, and no temporary behind.
    let out = shgen(&["emit", "--bands", "3", "--prefix", "9x", "-o", path_text]);
    assert_eq!(out.status.code(), Some(2));
    stderr_line(&out);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), written);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn emit_rejects_bad_input_with_exit_code_two() {
    let cases: &[&[&str]] = &[
        &["emit", "--bands", "3", "--lang", "cobol"],
        &["emit", "--bands", "3", "--method", "eq12"],
        &["emit", "--bands", "12", "--method", "eq5"],
        &["emit", "--bands", "0"],
        &["emit", "--bands", "3", "-o", "/nonexistent-dir/sh.wgsl"],
        &["emit", "--bands", "3", "--lang", "glsl"],
        &["emit", "--bands", "3", "--lang", "spirv", "--include"],
        &["emit", "--bands", "3", "--prefix", ""],
    ];
    for args in cases {
        rejected(args);
    }
}

/// Runs `shgen emit ARGS --out-dir DIR`, which must succeed.
fn emit_into(dir: &std::path::Path, args: &[&str]) {
    let dir = dir.to_str().expect("a UTF-8 temporary path");
    let out = shgen(&[&["emit"], args, &["--out-dir", dir]].concat());
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `bytes` without the `// Command:` header line of a text output, which
/// records the arguments; binary output (SPIR-V) has no header.
fn without_command_line(bytes: &[u8]) -> Vec<u8> {
    match std::str::from_utf8(bytes) {
        Ok(text) => text
            .lines()
            .filter(|line| !line.starts_with("// Command: "))
            .collect::<Vec<_>>()
            .join("\n")
            .into_bytes(),
        Err(_) => bytes.to_vec(),
    }
}

#[test]
fn emit_writes_every_band_count_and_language_of_one_run_into_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let out_text = out_dir.to_str().unwrap();
    let langs = "wgsl,glsl,spirv,msl";
    let args = [
        "emit",
        "--bands",
        "2..=3",
        "--lang",
        langs,
        "--include",
        "--out-dir",
        out_text,
    ];
    let out = shgen(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<String> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "sh2.glsl",
            "sh2.metal",
            "sh2.spv",
            "sh2.wgsl",
            "sh3.glsl",
            "sh3.metal",
            "sh3.spv",
            "sh3.wgsl"
        ]
    );
    // Each file is what a run of that band count and language alone writes:
    // include mode where the language has one, kernels in the others.
    for bands in ["2", "3"] {
        for (lang, extension, include) in [
            ("wgsl", "wgsl", true),
            ("glsl", "glsl", true),
            ("spirv", "spv", false),
            ("msl", "metal", false),
        ] {
            let mut alone = vec!["emit", "--bands", bands, "--lang", lang];
            if include {
                alone.push("--include");
            }
            let expected = shgen(&alone);
            assert!(expected.status.success());
            let written = std::fs::read(out_dir.join(format!("sh{bands}.{extension}"))).unwrap();
            assert_eq!(
                without_command_line(&written),
                without_command_line(&expected.stdout),
                "{bands} bands, {lang}"
            );
        }
    }
    // The header records the one command that wrote them all.
    let wgsl = std::fs::read_to_string(out_dir.join("sh3.wgsl")).unwrap();
    assert!(
        wgsl.contains(&format!("// Command: shgen {}", args.join(" "))),
        "{wgsl}"
    );
}

#[test]
fn emit_reports_the_first_failure_in_band_and_language_order() {
    // Every output fails: GLSL needs one kernel and the library has several.
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    let args = [
        "emit",
        "--bands",
        "9,10",
        "--lang",
        "glsl-es,glsl",
        "--out-dir",
        out_dir,
    ];
    let first = stderr_line(&shgen(&args));
    assert!(
        first.starts_with("shgen: error: 9 bands: glsl-es: GLSL writes one entry point"),
        "{first}"
    );
    for _ in 0..3 {
        assert_eq!(stderr_line(&shgen(&args)), first);
    }
}

#[test]
fn emit_takes_all_within_a_list_of_languages_once_each() {
    let dir = tempfile::tempdir().unwrap();
    emit_into(
        dir.path(),
        &["--bands", "2", "--lang", "msl,all,wgsl", "--include"],
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 7);
}

#[test]
fn emit_names_a_paths_files_after_the_path() {
    let dir = tempfile::tempdir().unwrap();
    emit_into(
        dir.path(),
        &["--bands", "3,5", "--path", "prt", "--lang", "wgsl,glsl"],
    );
    for bands in [3, 5] {
        let wgsl = std::fs::read_to_string(dir.path().join(format!("prt{bands}.wgsl"))).unwrap();
        assert!(wgsl.contains("fn sh_shade("), "{bands} bands");
        // GLSL holds one entry point: the path's defaults to the kernel of sh_shade.
        let glsl = std::fs::read_to_string(dir.path().join(format!("prt{bands}.glsl"))).unwrap();
        assert!(
            glsl.contains("void main()") && glsl.contains("sh_shade("),
            "{bands} bands"
        );
    }
}

#[test]
fn emit_output_does_not_depend_on_the_number_of_threads() {
    // The same relative --out-dir, so that the recorded command lines agree.
    let run = |threads: &str| {
        let dir = tempfile::tempdir().unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_shgen"))
            .args([
                "emit",
                "--bands",
                "1..=5",
                "--lang",
                "all",
                "--kernel",
                "sh_mul_cos_kernel",
            ])
            .args(["--out-dir", "out"])
            .current_dir(dir.path())
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut files: Vec<(std::ffi::OsString, Vec<u8>)> =
            std::fs::read_dir(dir.path().join("out"))
                .unwrap()
                .map(|e| {
                    let e = e.unwrap();
                    (e.file_name(), std::fs::read(e.path()).unwrap())
                })
                .collect();
        files.sort();
        files
    };
    let one = run("1");
    assert_eq!(one.len(), 5 * Lang::ALL.len());
    let three = run("3");
    assert_eq!(one.len(), three.len());
    for ((name, a), (other, b)) in one.iter().zip(&three) {
        assert_eq!(name, other);
        assert!(a == b, "{name:?} differs between 1 and 3 threads");
    }
}

#[test]
fn emit_of_several_outputs_fails_before_writing_any() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let out_text = out_dir.to_str().unwrap();
    let cases: &[&[&str]] = &[
        // Several outputs need a directory.
        &["emit", "--bands", "2,3"],
        &[
            "emit",
            "--bands",
            "2",
            "--lang",
            "wgsl,glsl",
            "-o",
            "x.wgsl",
        ],
        &[
            "emit",
            "--bands",
            "2",
            "--lang",
            "wgsl,cobol",
            "--out-dir",
            out_text,
        ],
        // The eq5 kernel exists at 9 bands but not at 10: 9 generates, then 10
        // fails, and nothing is written.
        &[
            "emit",
            "--bands",
            "9,10",
            "--lang",
            "glsl",
            "--kernel",
            "sh_mul_cos_eq5_kernel",
            "--out-dir",
            out_text,
        ],
        // eq5 stops at 9 bands: the whole run fails, 8 and 9 included.
        &[
            "emit",
            "--bands",
            "8..=10",
            "--method",
            "eq5",
            "--out-dir",
            out_text,
        ],
        // No language of the list has an include mode.
        &[
            "emit",
            "--bands",
            "2",
            "--lang",
            "spirv,msl",
            "--include",
            "--out-dir",
            out_text,
        ],
        &[
            "emit",
            "--bands",
            "2,3",
            "--lang",
            "wgsl,spirv",
            "--import-path",
            "a b",
            "--out-dir",
            out_text,
        ],
    ];
    for args in cases {
        rejected(args);
        assert!(!out_dir.exists(), "{args:?} wrote {out_dir:?}");
    }
}

#[test]
fn emit_modes_shape_the_output() {
    let text = |args: &[&str]| String::from_utf8(shgen(args).stdout).unwrap();
    let include = text(&["emit", "--bands", "2", "--include"]);
    assert!(!include.contains("@compute"));
    let full = text(&["emit", "--bands", "2"]);
    assert!(full.contains("@compute @workgroup_size(64)\nfn sh_mul_cos_kernel("));
    let bevy = text(&[
        "emit",
        "--bands",
        "2",
        "--include",
        "--import-path",
        "shgen::sh2",
    ]);
    assert!(bevy.starts_with("#define_import_path shgen::sh2\n"));
    let prefixed = text(&["emit", "--bands", "2", "--include", "--prefix", "sh2_"]);
    assert!(prefixed.contains("fn sh2_eval(") && !prefixed.contains("fn sh_eval("));
    let glsl = text(&["emit", "--bands", "2", "--lang", "glsl", "--include"]);
    assert!(glsl.contains("#ifndef SHGEN_SH_2_GLSL") && !glsl.contains("#version"));
    let kernel = text(&[
        "emit",
        "--bands",
        "2",
        "--lang",
        "glsl",
        "--kernel",
        "sh_eval_kernel",
    ]);
    assert!(kernel.starts_with("#version 450"));
    let spirv = shgen(&["emit", "--bands", "2", "--lang", "spirv"]).stdout;
    assert_eq!(&spirv[..4], &0x0723_0203u32.to_le_bytes());
}

#[test]
fn a_reader_that_stops_early_is_no_error() {
    use std::io::Read;
    // 23,621 Gaunt entries: far more than a pipe holds.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_shgen"))
        .args(["coeffs", "--bracket", "gaunt", "--bands", "9"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(0));
    assert_eq!(String::from_utf8_lossy(&output.stderr), "");
}

#[test]
fn bench_refuses_an_empty_image_and_a_missing_adapter_with_their_codes() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_str().unwrap();
    let (code, line) = failure(&shgen(&["bench", "--width", "0", "--out", dir]));
    assert_eq!(code, 2, "{line}");
    assert!(line.contains("must not be empty"), "{line}");
    let (code, line) = failure(&shgen(&[
        "bench",
        "--bands",
        "3",
        "--adapter",
        "no-such-adapter",
        "--out",
        dir,
    ]));
    assert_eq!(code, 3, "{line}");
    assert!(line.contains("no GPU adapter"), "{line}");
    // No Vulkan driver at all: the same code.
    let output = command()
        .args(["bench", "--bands", "3", "--out", dir])
        .env("VK_ICD_FILENAMES", "/nonexistent.json")
        .env("VK_DRIVER_FILES", "/nonexistent.json")
        .output()
        .unwrap();
    let (code, line) = failure(&output);
    assert_eq!(code, 3, "{line}");
    assert_eq!(
        std::fs::read_dir(dir).unwrap().count(),
        0,
        "nothing written"
    );
}

#[test]
fn an_unknown_kernel_is_refused_in_every_language() {
    for lang in ["wgsl", "glsl", "glsl-es", "spirv", "msl", "hlsl"] {
        let (code, line) = failure(&shgen(&[
            "emit", "--bands", "3", "--lang", lang, "--kernel", "nosuch",
        ]));
        assert_eq!(code, 2, "{lang}: {line}");
        assert!(line.contains("no kernel named `nosuch`"), "{lang}: {line}");
        assert!(line.contains("sh_mul_cos_kernel"), "{lang}: {line}");
    }
    let known = shgen(&[
        "emit",
        "--bands",
        "3",
        "--lang",
        "wgsl",
        "--kernel",
        "sh_mul_cos_kernel",
    ]);
    assert!(known.status.success());
}

/// Runs `shgen args…` under `umask 022`.
fn with_umask_022(args: &[&str]) -> std::process::Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg("umask 022 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_shgen"))
        .args(args)
        .output()
        .unwrap()
}

#[cfg(unix)]
#[test]
fn written_files_get_the_mode_of_a_plain_create_and_replaced_ones_keep_theirs() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let mode =
        |path: &std::path::Path| std::fs::metadata(path).unwrap().permissions().mode() & 0o777;
    let file = dir.path().join("sh3.wgsl");
    let file_arg = file.to_str().unwrap();
    assert!(
        with_umask_022(&["emit", "--bands", "3", "-o", file_arg])
            .status
            .success()
    );
    assert_eq!(mode(&file), 0o644);
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o640)).unwrap();
    assert!(
        with_umask_022(&["emit", "--bands", "2", "-o", file_arg])
            .status
            .success()
    );
    assert_eq!(mode(&file), 0o640, "a replaced file keeps its mode");
    assert!(std::fs::read_to_string(&file).unwrap().contains("2 bands"));
    // The same writer serves every output directory.
    let out = dir.path().join("out");
    let out_arg = out.to_str().unwrap();
    let run = with_umask_022(&["emit", "--bands", "2,3", "--out-dir", out_arg]);
    assert!(run.status.success());
    for name in ["sh2.wgsl", "sh3.wgsl"] {
        assert_eq!(mode(&out.join(name)), 0o644, "{name}");
    }
}

#[cfg(unix)]
#[test]
fn an_argument_that_is_not_utf8_is_a_usage_error() {
    use std::ffi::OsStr;
    use std::os::unix::ffi::OsStrExt;
    let odd = OsStr::from_bytes(b"--prefix=\xff");
    let output = shgen(&[
        OsStr::new("emit"),
        OsStr::new("--bands"),
        OsStr::new("3"),
        odd,
    ]);
    let (code, line) = failure(&output);
    assert_eq!(code, 2, "{line}");
    // A file name that is not UTF-8 is fine, and the header records it lossily.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(OsStr::from_bytes(b"sh-\xff.wgsl"));
    let output = shgen(&[
        OsStr::new("emit"),
        OsStr::new("--bands"),
        OsStr::new("2"),
        OsStr::new("-o"),
        file.as_os_str(),
    ]);
    assert!(output.status.success(), "{output:?}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("sh-\u{fffd}.wgsl"), "{}", &text[..300]);
}
