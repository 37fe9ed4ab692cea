//! Hostile input through the real binary: whatever a user passes reaches
//! no shader text unescaped, every failure is one line with exit 2 and
//! leaves what was there, and numbers are read exactly or refused.

use crate::common;

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;

use common::binary::{failure, shgen};

/// The WGSL at `path` parses and validates; `what` names it in a failure.
fn validates(path: &std::path::Path, what: &str) {
    let text = std::fs::read_to_string(path).expect("the output is written");
    let module = naga::front::wgsl::parse_str(&text)
        .unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(&text)));
    naga::valid::Validator::new(Default::default(), Default::default())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{what}: {e:?}"));
}

/// Runs shgen with `args`; on success the WGSL at `path` must parse and
/// validate, on failure the error is one line and exit 2.
fn survives(args: &[OsString], wgsl: Option<&std::path::Path>) {
    let output = shgen(args);
    if output.status.success() {
        if let Some(path) = wgsl {
            validates(path, &format!("{args:?}"));
        }
    } else {
        let (code, text) = failure(&output);
        assert_eq!(code, 2, "{args:?}: {text}");
    }
}

fn os(parts: &[&str]) -> Vec<OsString> {
    parts.iter().map(OsString::from).collect()
}

/// Strings that end lines, comments or encodings.
fn hostile() -> Vec<OsString> {
    let mut strings: Vec<OsString> = [
        "x\nfn evil() {}\n",
        "a*/b",
        "a//b",
        "\u{2028}fn evil() {}",
        "a\rb",
        "tab\there",
        "",
    ]
    .iter()
    .map(OsString::from)
    .collect();
    strings.push(OsString::from_vec(vec![b'a', 0xff, b'b']));
    strings
}

/// A bench run small enough to finish at once.
const QUICK_BENCH: [&str; 21] = [
    "bench",
    "--time-limit",
    "0",
    "--bands",
    "1",
    "--methods",
    "lights",
    "--width",
    "4",
    "--height",
    "4",
    "--scenes",
    "mixed",
    "--window",
    "none",
    "--compile-for",
    "none",
    "--references",
    "1",
    "--history",
    "none",
];

#[test]
fn no_argument_reaches_the_shader_text_unescaped() {
    let dir = tempfile::tempdir().unwrap();
    for text in hostile() {
        // In the recorded command line, as the output's own name.
        let mut name = text.clone();
        name.push(".wgsl");
        let path = dir.path().join(&name);
        let mut args = os(&["emit", "--bands", "3", "--include", "-o"]);
        args.push(path.clone().into_os_string());
        survives(&args, Some(&path));
        if path.exists() {
            let written = std::fs::read_to_string(&path).unwrap();
            assert!(!written.contains("\nfn evil"), "{text:?} reached the text");
        }
        // As every name flag: refused as a non-identifier, one line.
        for flag in ["--prefix", "--import-path", "--kernel"] {
            let out = dir.path().join("named.wgsl");
            let mut args = os(&["emit", "--bands", "3", "-o"]);
            args.push(out.clone().into_os_string());
            args.push(flag.into());
            args.push(text.clone());
            let output = shgen(&args);
            assert!(!output.status.success(), "{flag} {text:?} was accepted");
            let (code, _) = failure(&output);
            assert_eq!(code, 2, "{flag} {text:?}");
        }
    }
}

#[test]
fn a_missing_argument_is_named() {
    let (code, text) = failure(&shgen(&["emit", "--bands", "3", "--terms", "diffuse"]));
    assert_eq!(code, 2);
    assert!(text.contains("--path"), "{text}");
}

#[test]
fn flags_that_cannot_apply_are_refused() {
    for args in [
        vec![
            "emit",
            "--bands",
            "3",
            "--include",
            "--kernel",
            "sh_eval_kernel",
        ],
        vec![
            "emit",
            "--bands",
            "3",
            "--path",
            "irradiance",
            "--terms",
            "specular",
        ],
    ] {
        let (code, text) = failure(&shgen(&args));
        assert_eq!(code, 2, "{args:?}: {text}");
    }
}

#[test]
fn a_failed_write_leaves_every_file_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("sh4.wgsl")).unwrap();
    std::fs::write(d.join("sh3.wgsl"), "OLD").unwrap();
    for bands in ["3,4", "1..=4"] {
        let output = shgen(&["emit", "--bands", bands, "--out-dir", d.to_str().unwrap()]);
        let (code, _) = failure(&output);
        assert_eq!(code, 2);
        assert_eq!(std::fs::read_to_string(d.join("sh3.wgsl")).unwrap(), "OLD");
        assert!(!d.join("sh1.wgsl").exists() && !d.join("sh2.wgsl").exists());
    }
    let leftovers: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 2, "{leftovers:?}");
    // A scene writes its shaders and reports all or none.
    let pw = d.join("pw");
    std::fs::create_dir_all(pw.join("report.json")).unwrap();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml");
    let (code, _) = failure(&shgen(&["scene", scene, "-o", pw.to_str().unwrap()]));
    assert_eq!(code, 2);
    let left: Vec<_> = std::fs::read_dir(&pw)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("report.json")],
        "{left:?}"
    );
}

#[test]
fn standard_output_fails_before_any_file_is_written() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("n.svg");
    let output = common::binary::command()
        .args(["ops", "--bands", "3", "--svg", svg.to_str().unwrap()])
        .stdout(full)
        .output()
        .unwrap();
    let (code, _) = failure(&output);
    assert_eq!(code, 2);
    assert!(!svg.exists());
    // The bench writes its results only once its table is out; the
    // reference cache alone may stay.
    let out = dir.path().join("bench");
    let output = common::binary::command()
        .args(QUICK_BENCH)
        .args(["--out", out.to_str().unwrap()])
        .stdout(
            std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap(),
        )
        .output()
        .unwrap();
    let (code, _) = failure(&output);
    assert_eq!(code, 2);
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        left.iter().all(|name| name.starts_with("reference-")),
        "{left:?}"
    );
}

#[test]
fn a_symbolic_link_output_is_replaced_and_its_target_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.wgsl");
    std::fs::write(&target, "OLD").unwrap();
    let link = dir.path().join("link.wgsl");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let output = shgen(&["emit", "--bands", "2", "-o", link.to_str().unwrap()]);
    assert!(output.status.success());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "OLD");
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_file()
    );
    assert!(
        std::fs::read_to_string(&link)
            .unwrap()
            .contains("fn sh_eval")
    );
}

#[test]
fn numbers_are_read_exactly_or_refused() {
    // A long decimal is exact: 18446745 is no cap's cosine, and says so.
    let (code, text) = failure(&shgen(&[
        "emit",
        "--bands",
        "3",
        "--zonal",
        "cap:18446745.000000000000",
    ]));
    assert_eq!(code, 2);
    assert!(!text.contains("226145129"), "{text}");
    // Too many digits in lowest terms: a range error, not a wrapped value.
    let (code, text) = failure(&shgen(&[
        "emit",
        "--bands",
        "3",
        "--zonal",
        "cap:1/99999999999999999999",
    ]));
    assert_eq!(code, 2);
    assert!(text.contains("out of range"), "{text}");
    // zh values whose products overflow f32 are refused, not written as inf.
    let dir = tempfile::tempdir().unwrap();
    let zh = dir.path().join("zh.json");
    std::fs::write(&zh, "[1e308, 1e308, 1e308]").unwrap();
    let spec = format!("zh:{}", zh.display());
    let (code, text) = failure(&shgen(&["emit", "--bands", "3", "--zonal", &spec]));
    assert_eq!(code, 2, "{text}");
}

#[test]
fn a_scene_array_of_the_wrong_length_names_its_field() {
    let paper =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to) in [
        (
            "position = [2.0, 3.0, 4.0]",
            "position = [2.0, 3.0, 4.0, \"junk\", {a = 1}]",
        ),
        (
            "radiance = [4.0, 3.8, 3.5]",
            "radiance = [4.0, 3.8, 3.5, -7.0]",
        ),
        ("exponent = [4.0, 64.0]", "exponent = [4.0, 64.0, nan]"),
        ("albedo = [0.6, 0.5, 0.4]", "albedo = [0.6, 0.5]"),
    ] {
        let scene = dir.path().join("bad.toml");
        std::fs::write(&scene, paper.replace(from, to)).unwrap();
        let out = dir.path().join("out");
        let output = shgen(&[
            "scene",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        let (code, text) = failure(&output);
        assert_eq!(code, 2, "{to}: {text}");
        let field = from.split(' ').next().unwrap();
        // The field by name, or its line and column in the file.
        assert!(
            text.contains(field) || text.contains("bad.toml:"),
            "{to}: {text}"
        );
        assert!(!out.exists(), "{to}");
    }
}

#[test]
fn hostile_scene_strings_are_one_line_errors() {
    let paper =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for value in ["a\\nb", "x*/fn evil() {}//", "\\u2028", "a\\u0000b"] {
        for key in ["prefix", "import_path"] {
            let scene = dir.path().join("strings.toml");
            std::fs::write(&scene, format!("{paper}\n{key} = \"{value}\"\n")).unwrap();
            let out = dir.path().join("out");
            let output = shgen(&[
                "scene",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ]);
            let (code, text) = failure(&output);
            assert_eq!(code, 2, "{key} = {value}: {text}");
            assert!(!out.exists(), "{key} = {value}");
        }
        // Every other string of a scene: each replaces its value in paper.toml.
        for (key, from, to) in [
            (
                "target.window",
                "bands = 9",
                format!("bands = 9\nwindow = \"{value}\""),
            ),
            (
                "visibility",
                "visibility = \"none\"",
                format!("visibility = \"{value}\""),
            ),
            (
                "light_frame",
                "visibility = \"none\"",
                format!("visibility = \"none\"\nlight_frame = \"{value}\""),
            ),
            (
                "outputs.languages",
                "\"wgsl\", \"glsl\"",
                format!("\"wgsl\", \"{value}\""),
            ),
            (
                "lights.environment",
                "visibility = \"none\"",
                format!("visibility = \"none\"\n[lights]\nenvironment = \"{value}\""),
            ),
        ] {
            let scene = dir.path().join("strings.toml");
            assert!(paper.contains(from), "{key}");
            std::fs::write(&scene, paper.replacen(from, &to, 1)).unwrap();
            let out = dir.path().join("out");
            let (code, text) = failure(&shgen(&[
                "scene",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ]));
            assert_eq!(code, 2, "{key} = {value}: {text}");
            assert!(!out.exists(), "{key} = {value}");
        }
    }
}

/// What a command wrote in `dir` validates: WGSL by naga, SPIR-V by
/// spirv-val, and no text holds a line that a hostile string began.
fn written_output_validates(dir: &std::path::Path, what: &str) {
    for entry in walk(dir) {
        let bytes = std::fs::read(&entry).unwrap();
        match entry.extension().and_then(|e| e.to_str()) {
            Some("spv") => {
                common::tools::spirv_val(&bytes).unwrap_or_else(|e| panic!("{what}: {e}"))
            }
            Some("wgsl") => validates(&entry, what),
            _ => {}
        }
        assert!(
            !String::from_utf8_lossy(&bytes).contains("\nfn evil"),
            "{what}: {entry:?}"
        );
    }
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    entries
        .flatten()
        .flat_map(|e| {
            let path = e.path();
            if path.is_dir() {
                walk(&path)
            } else {
                vec![path]
            }
        })
        .collect()
}

#[test]
fn every_flag_takes_hostile_strings() {
    // Each command small enough to finish at once should it accept the
    // string: the paper's scene at 2 bands, not 9, whose shading function
    // the accepted runs would compile on ACO (2 s each).
    let maps = tempfile::tempdir().unwrap();
    let paper = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml"))
        .unwrap()
        .replacen("bands = 9", "bands = 2", 1);
    let small_scene = maps.path().join("paper-2.toml");
    std::fs::write(&small_scene, paper).unwrap();
    let paper = small_scene.to_str().unwrap();
    let map = maps.path().join("sky.exr");
    common::maps::save(&map, 4, 2, &[[1.0; 3]; 8]);
    let map = map.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["project", "--bands", "2"], ""),
        (vec!["project", map, "--bands", "2"], "-o"),
        (vec!["project", "--bands", "2"], "--kernel"),
        (vec!["project", map, "--bands", "2"], "--window"),
        (vec!["project", map, "--bands", "2"], "--format"),
        (vec!["project", map], "--bands"),
        (
            vec!["project", "--bands", "2", "--kernel", "{out}/k.wgsl"],
            "--lang",
        ),
        (
            vec!["emit", "--bands", "3", "--lang", "wgsl,spirv"],
            "--out-dir",
        ),
        (vec!["emit", "--bands", "3"], "-o"),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--prefix",
        ),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--import-path",
        ),
        (
            vec![
                "emit",
                "--bands",
                "3",
                "--lang",
                "spirv",
                "-o",
                "{out}/x.spv",
            ],
            "--kernel",
        ),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--zonal",
        ),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--window",
        ),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--triple",
        ),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--method",
        ),
        (vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"], "--path"),
        (vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"], "--lang"),
        (
            vec!["emit", "--bands", "3", "-o", "{out}/x.wgsl"],
            "--channels",
        ),
        (vec!["emit", "-o", "{out}/x.wgsl"], "--bands"),
        (
            vec![
                "emit",
                "--bands",
                "3",
                "--path",
                "magenta",
                "-o",
                "{out}/x.wgsl",
            ],
            "--terms",
        ),
        (vec!["ops", "--bands", "3"], "--svg"),
        (vec!["ops"], "--bands"),
        (vec!["ops", "--bands", "3"], "--zonal"),
        (vec!["ops", "--bands", "3"], "--format"),
        (vec!["coeffs", "--bands", "3"], "--bracket"),
        (vec!["coeffs", "--bands", "3", "--bracket", "k"], "--zonal"),
        (vec!["scene", paper], "-o"),
        (vec!["scene", "-o", "{out}/scene"], ""),
        (
            vec![
                "isa",
                "--bands",
                "2",
                "--subjects",
                "kernels",
                "--front",
                "naga",
            ],
            "--family",
        ),
        (
            vec![
                "isa",
                "--bands",
                "2",
                "--subjects",
                "kernels",
                "--front",
                "naga",
                "--family",
                "navi21",
            ],
            "-o",
        ),
        (QUICK_BENCH.to_vec(), "--out"),
        (QUICK_BENCH.to_vec(), "--scene"),
    ];
    for text in hostile() {
        for (command, flag) in &cases {
            let dir = tempfile::tempdir().unwrap();
            let out = dir.path().to_str().unwrap();
            let mut args: Vec<OsString> = command
                .iter()
                .map(|a| OsString::from(a.replace("{out}", out)))
                .collect();
            // A path flag gets the hostile name inside the temporary folder.
            let value = if ["-o", "--out-dir", "--svg", "--out", "--kernel", ""].contains(flag) {
                dir.path().join(&text).into_os_string()
            } else {
                text.clone()
            };
            if !flag.is_empty() {
                args.push(flag.into());
            }
            args.push(value);
            let what = format!("{command:?} {flag} {text:?}");
            let output = shgen(&args);
            if output.status.success() {
                written_output_validates(dir.path(), &what);
            } else {
                let (code, _) = failure(&output);
                assert_eq!(code, 2, "{what}");
            }
        }
    }
}

/// Inputs that never end or block (a character device, a FIFO, a link to
/// either) are refused before they are read: exit 2, one line naming the file.
#[test]
fn endless_and_blocking_inputs_are_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.json");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.unwrap().success(), "mkfifo");
    for (name, file) in [
        ("sky.json", "/dev/zero"),
        ("sky.hdr", "/dev/zero"),
        ("pipe.json", fifo.to_str().unwrap()),
    ] {
        std::os::unix::fs::symlink(file, dir.path().join(name)).unwrap();
    }
    let scene = |environment: &str| {
        let path = dir.path().join(format!("{environment}.toml"));
        let text = format!(
            "visibility = \"none\"\n[lights]\nenvironment = \"{environment}\"\n[brdf.lambert]\nalbedo = [0.8, 0.8, 0.8]\n[target]\nmax_rmse = 0.01\n[outputs]\nlanguages = [\"wgsl\"]\n"
        );
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    let zh_zero = "zh:/dev/zero".to_string();
    let zh_fifo = format!("zh:{}", fifo.display());
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["scene".into(), "/dev/zero".into(), "-o".into(), out.into()],
            "/dev/zero",
        ),
        (
            vec![
                "scene".into(),
                fifo.to_str().unwrap().into(),
                "-o".into(),
                out.into(),
            ],
            "fifo.json",
        ),
        (
            vec!["scene".into(), scene("sky.json"), "-o".into(), out.into()],
            "sky.json",
        ),
        (
            vec!["scene".into(), scene("pipe.json"), "-o".into(), out.into()],
            "pipe.json",
        ),
        (
            vec![
                "emit".into(),
                "--bands".into(),
                "2".into(),
                "--zonal".into(),
                zh_zero,
                "-o".into(),
                format!("{out}.wgsl"),
            ],
            "/dev/zero",
        ),
        (
            vec![
                "emit".into(),
                "--bands".into(),
                "2".into(),
                "--zonal".into(),
                zh_fifo,
                "-o".into(),
                format!("{out}.wgsl"),
            ],
            "fifo.json",
        ),
        (
            vec![
                "project".into(),
                dir.path().join("sky.hdr").to_str().unwrap().into(),
                "--bands".into(),
                "2".into(),
                "-o".into(),
                format!("{out}.json"),
            ],
            "sky.hdr",
        ),
    ];
    for (args, named) in cases {
        let (code, message) = failure(&shgen(&args));
        assert_eq!(code, 2, "{args:?}: {message}");
        assert!(message.contains(named), "{args:?} names {named}: {message}");
        assert!(
            message.contains("not a regular file"),
            "{args:?}: {message}"
        );
    }
    assert!(std::fs::read_dir(dir.path()).unwrap().all(|entry| {
        !entry
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with("out")
    }));
}

/// A `zh:` table's path reaches the functions' doc comments: none of WGSL's
/// line breaks in it ends a comment (LF, VT, FF, CR, NEL, LS, PS).
#[test]
fn a_zh_path_with_line_breaks_injects_no_code() {
    let dir = tempfile::tempdir().unwrap();
    for brk in [
        "\n", "\u{b}", "\u{c}", "\r", "\u{85}", "\u{2028}", "\u{2029}",
    ] {
        // The issue's reproducer: `zh:DIR/BREAK//.json`, whose `//` would
        // open a comment again after the injected line.
        let folder = dir.path().join(format!("z{brk}const_assert true;{brk}"));
        std::fs::create_dir_all(folder.join(brk)).unwrap();
        std::fs::write(folder.join(brk).join(".json"), "[1, 0.5]").unwrap();
        let spec = format!("zh:{}/{brk}//.json", folder.display());
        for (lang, file) in [("wgsl", "o.wgsl"), ("glsl", "o.glsl")] {
            let out = dir.path().join(file);
            let mut args = os(&["emit", "--bands", "2", "--lang", lang, "-o"]);
            args.push(out.clone().into());
            args.extend(os(&["--zonal", &spec]));
            if lang == "glsl" {
                args.push("--include".into());
            }
            let output = shgen(&args);
            assert!(
                output.status.success(),
                "{brk:?} {lang}: {}",
                String::from_utf8_lossy(&output.stderr)
            );
            let text = std::fs::read_to_string(&out).unwrap();
            let injected = text
                .lines()
                .flat_map(|line| line.split(['\u{b}', '\u{c}', '\u{85}', '\u{2028}', '\u{2029}']))
                .any(|line| line.trim_start().starts_with("const_assert"));
            assert!(!injected, "{brk:?} {lang}: a line of code from the path");
            if lang == "wgsl" {
                validates(&out, &format!("{brk:?}"));
            }
        }
    }
}

/// Makes a node at `path` with `mknod` (a character device, 1 7 as
/// /dev/full) or `mkfifo`: shgen runs as root in the test command.
fn node(path: &std::path::Path, kind: &str) {
    let made = match kind {
        "fifo" => std::process::Command::new("mkfifo").arg(path).status(),
        _ => std::process::Command::new("mknod")
            .arg(path)
            .args(["c", "1", "7"])
            .status(),
    };
    assert!(made.unwrap().success(), "{kind} at {path:?}");
}

/// The issue's reproducer: an output path that is a device (or a FIFO) is
/// refused, one line and exit 2, and left as it was, by every command that
/// writes (the one writer checks); a link to a device is replaced and the
/// device left alone.
#[test]
fn a_device_at_an_output_path_is_refused_and_left_alone() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sky.exr");
    common::maps::save(&map, 4, 2, &[[1.0; 3]; 8]);
    let map = map.to_str().unwrap();
    for kind in ["device", "fifo"] {
        let full = dir.path().join(kind);
        node(&full, kind);
        let full = full.to_str().unwrap();
        for args in [
            vec!["emit", "--bands", "2", "-o", full],
            vec!["ops", "--bands", "2", "--svg", full],
            vec!["project", map, "--bands", "2", "-o", full],
            vec!["project", "--bands", "2", "--kernel", full],
        ] {
            let (code, text) = failure(&shgen(&args));
            assert_eq!(code, 2, "{args:?}: {text}");
            assert!(text.contains("not a regular file"), "{args:?}: {text}");
            let left = std::fs::symlink_metadata(full).unwrap().file_type();
            assert!(
                left.is_char_device() || left.is_fifo(),
                "{args:?}: {left:?}"
            );
        }
    }
    let link = dir.path().join("null.wgsl");
    std::os::unix::fs::symlink("/dev/null", &link).unwrap();
    let output = shgen(&["emit", "--bands", "2", "-o", link.to_str().unwrap()]);
    assert!(output.status.success());
    assert!(std::fs::symlink_metadata(&link).unwrap().is_file());
    let null = std::fs::metadata("/dev/null").unwrap().file_type();
    assert!(null.is_char_device());
}

/// Every command checks its outputs, and parses its choices, before its
/// work: `isa -o FOLDER` and an unknown `--compile-for` fail at once (they
/// took 53 s and 96 s), and nothing is left behind.
#[test]
fn outputs_and_choices_are_checked_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("adir");
    std::fs::create_dir(&folder).unwrap();
    let file = dir.path().join("afile");
    std::fs::write(&file, "OLD").unwrap();
    let (folder, file) = (folder.to_str().unwrap(), file.to_str().unwrap());
    let missing = dir.path().join("no/such/folder/x.md");
    let missing = missing.to_str().unwrap();
    let out = dir.path().join("bout");
    let out = out.to_str().unwrap();
    let paper = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["isa", "-o", folder], "adir"),
        (vec!["isa", "--family", "bogus"], "bogus"),
        (
            vec!["bench", "--out", out, "--compile-for", "bogus"],
            "bogus",
        ),
        (vec!["bench", "--out", file], "afile"),
        (vec!["forms", "--family", "navi21,bogus"], "bogus"),
        (vec!["forms", "--out", missing], "x.md"),
        (vec!["validate", "--json", folder], "adir"),
        (vec!["validate", "--report", missing], "x.md"),
        (vec!["scene", paper, "-o", file], "afile"),
        (vec!["emit", "--bands", "2", "--out-dir", file], "afile"),
    ];
    for (args, named) in cases {
        let started = std::time::Instant::now();
        let (code, text) = failure(&shgen(&args));
        let seconds = started.elapsed().as_secs_f64();
        assert_eq!(code, 2, "{args:?}: {text}");
        assert!(text.contains(named), "{args:?} names {named}: {text}");
        assert!(seconds < 10.0, "{args:?} took {seconds:.1} s");
        assert!(!std::path::Path::new(out).exists(), "{args:?}");
    }
    assert_eq!(std::fs::read_to_string(file).unwrap(), "OLD");
    assert_eq!(std::fs::read_dir(folder).unwrap().count(), 0);
}

/// The issue's reproducer: a bench image whose buffers pass wgpu's
/// default limits is refused before anything is made (it failed with exit
/// 1 and left `bout/`).
#[test]
fn a_bench_image_beyond_the_buffer_limit_is_refused_before_anything_is_made() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bout");
    // The G-buffer's 48 bytes a pixel in wgpu's default 128 MiB binding.
    assert_eq!(shgen::bench::max_pixels(), (128 << 20) / 48);
    assert!(2048 * 1365 <= shgen::bench::max_pixels() && 2048 * 1366 > shgen::bench::max_pixels());
    let side = (shgen::bench::max_side() + 1).to_string();
    for (width, height) in [("65536", "65536"), ("2048", "1366"), ("1", side.as_str())] {
        let args = [
            "bench",
            "--time-limit",
            "0",
            "--bands",
            "1",
            "--methods",
            "eq11",
            "--scenes",
            "mixed",
            "--window",
            "none",
            "--compile-for",
            "none",
            "--references",
            "1",
            "--out",
            out.to_str().unwrap(),
            "--width",
            width,
            "--height",
            height,
        ];
        let (code, text) = failure(&shgen(&args));
        assert_eq!(code, 2, "{width}x{height}: {text}");
        assert!(text.contains("at most 2796202 pixels"), "{text}");
        assert!(!out.exists(), "{width}x{height} left {out:?}");
    }
}

/// The issue's reproducer: two outputs at one path, however spelt, are
/// refused before the work, and nothing is written (the probe was lost
/// under the kernel).
#[test]
fn two_outputs_at_one_path_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("m.exr");
    common::maps::save(&map, 4, 2, &[[1.0; 3]; 8]);
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    for (first, second) in [
        ("x.json", "./x.json"),
        ("x.json", "x.json"),
        ("sub/../x.json", "x.json"),
    ] {
        for args in [
            vec![
                "project", "m.exr", "--bands", "2", "-o", first, "--kernel", second,
            ],
            vec!["validate", "--json", first, "--report", second],
        ] {
            let output = common::binary::command()
                .args(&args)
                .current_dir(dir.path())
                .output()
                .unwrap();
            let (code, text) = failure(&output);
            assert_eq!(code, 2, "{args:?}: {text}");
            assert!(text.contains("the same file"), "{args:?}: {text}");
            assert!(!dir.path().join("x.json").exists(), "{args:?}");
        }
    }
    // Two names of one folder are two outputs still: different files.
    let output = common::binary::command()
        .args(["project", "m.exr", "--bands", "2", "-o", "x.json"])
        .args(["--kernel", "sub/x.json"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(output.status.success());
    assert!(dir.path().join("x.json").exists() && dir.path().join("sub/x.json").exists());
}

/// The issue's reproducer: a standard error or output that cannot be
/// written is a clean failure, never a panic (exit 101).
#[test]
fn a_full_standard_stream_is_a_clean_failure() {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let output = common::binary::command()
        .args(["emit", "--bands", "0"])
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    for args in [
        vec!["emit", "--bands", "2"],
        vec!["--help"],
        vec!["--version"],
    ] {
        let output = common::binary::command()
            .args(&args)
            .stdout(full())
            .output()
            .unwrap();
        let (code, text) = failure(&output);
        assert_eq!(code, 2, "{args:?}: {text}");
        assert!(text.contains("stdout"), "{args:?}: {text}");
        // Both streams full: the exit code alone says it.
        let output = common::binary::command()
            .args(&args)
            .stdout(full())
            .stderr(full())
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{args:?}");
    }
}

/// The issue's reproducers: a 10 MB prefix (killed at 5.6 GB) and a 10 MB
/// `cone_cos` (never finished) in a scene, and names too long on the
/// command line, are refused at once in one short line naming the field.
#[test]
fn huge_names_and_decimals_are_refused_at_once() {
    let paper =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let huge = "1".repeat(10 << 20);
    let prefix = format!("{paper}prefix = \"a{huge}\"\n");
    let cone = paper.replacen(
        "visibility = \"none\"",
        &format!("visibility = {{ cone_cos = \"0.{huge}\" }}"),
        1,
    );
    // "0.5" and zeros: 128 characters are read, 129 refused.
    let half = |chars: usize| format!("0.5{}", "0".repeat(chars - 3));
    let past_limit = paper.replacen(
        "visibility = \"none\"",
        &format!("visibility = {{ cone_cos = \"{}\" }}", half(129)),
        1,
    );
    for (scene, named) in [
        (prefix, "outputs.prefix"),
        (cone, "128 characters"),
        (past_limit, "128 characters"),
    ] {
        let path = dir.path().join("huge.toml");
        std::fs::write(&path, scene).unwrap();
        let out = dir.path().join("out");
        let started = std::time::Instant::now();
        let (code, text) = failure(&shgen(&[
            "scene",
            path.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]));
        let seconds = started.elapsed().as_secs_f64();
        assert_eq!(code, 2, "{text}");
        assert!(text.contains(named), "{text}");
        assert!(text.len() < 500, "a short line: {} bytes", text.len());
        assert!(seconds < 5.0, "{named}: {seconds:.1} s");
        assert!(!out.exists());
    }
    let out = dir.path().join("x.wgsl");
    let cut = format!("cos-cap:{}", half(128));
    let args = [
        "emit",
        "--bands",
        "2",
        "--zonal",
        &cut,
        "-o",
        out.to_str().unwrap(),
    ];
    let output = shgen(&args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::remove_file(&out).unwrap();
    // The command line: --prefix, --import-path and --kernel.
    let long = "a".repeat(100_000);
    for (flag, limit) in [("--prefix", 64), ("--import-path", 256), ("--kernel", 256)] {
        for name in [long.clone(), "a".repeat(limit + 1)] {
            let args = [
                "emit",
                "--bands",
                "2",
                "-o",
                out.to_str().unwrap(),
                flag,
                &name,
            ];
            let started = std::time::Instant::now();
            let (code, text) = failure(&shgen(&args));
            assert_eq!(code, 2, "{flag}: {text}");
            assert!(text.contains(flag), "{flag}: {text}");
            assert!(text.contains(&format!("the {limit} it may have")), "{text}");
            assert!(started.elapsed().as_secs_f64() < 5.0, "{flag}");
            assert!(!out.exists());
        }
    }
}

/// The issue's reproducers: a prefix GLSL cannot hold (over 1024
/// characters, reserved `gl_`, a `__`) is refused in every language, one
/// line; the longest prefix shgen takes compiles in glslang.
#[test]
fn names_a_target_cannot_hold_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("l.glsl");
    let out = out.to_str().unwrap();
    let too_long = "a".repeat(1025);
    for (prefix, says) in [
        (too_long.as_str(), "characters"),
        ("gl_", "gl_"),
        ("gl_x", "gl_"),
        ("a__b", "__"),
        ("sh__", "__"),
    ] {
        for lang in ["glsl", "wgsl"] {
            let args = [
                "emit",
                "--bands",
                "2",
                "--prefix",
                prefix,
                "--lang",
                lang,
                "--include",
                "-o",
                out,
            ];
            let (code, text) = failure(&shgen(&args));
            assert_eq!(code, 2, "{prefix} {lang}: {text}");
            assert!(text.contains("--prefix") && text.contains(says), "{text}");
            assert!(!std::path::Path::new(out).exists());
        }
    }
    let scene = dir.path().join("gl.toml");
    let paper =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml")).unwrap();
    std::fs::write(&scene, format!("{paper}prefix = \"gl_\"\n")).unwrap();
    let (code, text) = failure(&shgen(&["scene", scene.to_str().unwrap(), "-o", out]));
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("outputs.prefix"), "{text}");
    // The longest prefix, with the longest kind of name it makes.
    let prefix = "p".repeat(shgen::emit::MAX_PREFIX_CHARS);
    let kernel = format!("{prefix}mul_zonal_cos_cap_1_3_world_kernel");
    let args = [
        "emit",
        "--bands",
        "2",
        "--prefix",
        &prefix,
        "--lang",
        "glsl",
        "--zonal",
        "cos-cap:1/3",
        "--kernel",
        &kernel,
        "-o",
        out,
    ];
    let output = shgen(&args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let glsl = std::fs::read_to_string(out).unwrap();
    assert!(glsl.contains(&kernel));
    common::tools::glslang_validate(&glsl, "comp").unwrap();
}

/// The issue's reproducers: numbers past f32 are refused alike: a zh table
/// of 1e39 by coeffs as by emit and ops (coeffs listed 2.82e38), and maps
/// whose texels sit at the top of f32's range (RGBE exponent 255, EXR at
/// f32::MAX), which project beyond it, by project and scene.
#[test]
fn numbers_past_f32_are_refused_alike() {
    let dir = tempfile::tempdir().unwrap();
    let zh = dir.path().join("zh.json");
    std::fs::write(&zh, "[1, 1e39]").unwrap();
    let spec = format!("zh:{}", zh.display());
    let mut messages = Vec::new();
    for args in [
        vec![
            "coeffs",
            "--bracket",
            "zonal",
            "--bands",
            "2",
            "--zonal",
            &spec,
        ],
        vec!["emit", "--bands", "2", "--zonal", &spec],
        vec!["ops", "--bands", "2", "--zonal", &spec],
    ] {
        let (code, text) = failure(&shgen(&args));
        assert_eq!(code, 2, "{args:?}: {text}");
        assert!(
            text.contains("coefficient 1, 1e39, is beyond f32's range"),
            "{text}"
        );
        messages.push(text.rsplit_once(": zh:").unwrap().1.to_string());
    }
    assert!(messages.windows(2).all(|m| m[0] == m[1]), "{messages:?}");
    // f32::MAX itself is in range, and f32's shortest spelling of it,
    // 3.4028235e38, is past it: the comparison is exact.
    let coeffs = [
        "coeffs",
        "--bracket",
        "zonal",
        "--bands",
        "2",
        "--zonal",
        &spec,
    ];
    std::fs::write(&zh, format!("[1, {:e}]", f64::from(f32::MAX))).unwrap();
    assert!(shgen(&coeffs).status.success());
    std::fs::write(&zh, format!("[1, {:e}]", f32::MAX)).unwrap();
    assert_eq!(failure(&shgen(&coeffs)).0, 2);
    // Maps at the top of the range.
    let exr = dir.path().join("top.exr");
    common::maps::save(&exr, 4, 2, &[[f32::MAX; 3]; 8]);
    let hdr = dir.path().join("top.hdr");
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n".to_vec();
    bytes.extend([255u8; 4].repeat(8));
    std::fs::write(&hdr, bytes).unwrap();
    for map in [&exr, &hdr] {
        let name = map.file_name().unwrap().to_str().unwrap();
        let out = dir.path().join("probe.json");
        let args = [
            "project",
            map.to_str().unwrap(),
            "--bands",
            "2",
            "-o",
            out.to_str().unwrap(),
        ];
        let (code, text) = failure(&shgen(&args));
        assert_eq!(code, 2, "{name}: {text}");
        assert!(
            text.contains(name) && text.contains("beyond f32's range"),
            "{text}"
        );
        assert!(!out.exists());
        let scene = dir.path().join("lit.toml");
        std::fs::write(
            &scene,
            format!(
                "visibility = \"none\"\n[lights]\nenvironment = \"{name}\"\n[brdf.lambert]\nalbedo = [0.8, 0.8, 0.8]\n[target]\nbands = 3\n[outputs]\nlanguages = [\"wgsl\"]\n"
            ),
        )
        .unwrap();
        let out = dir.path().join("out");
        let (code, text) = failure(&shgen(&[
            "scene",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]));
        assert_eq!(code, 2, "{name}: {text}");
        assert!(
            text.contains(name) && text.contains("beyond f32's range"),
            "{text}"
        );
        assert!(!out.exists());
    }
}
