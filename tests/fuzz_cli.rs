//! A fuzz harness on stable Rust: proptest draws command lines and mutated
//! scene files and runs them through the binary's entry point, with the
//! contract as the oracle. Every run either succeeds, and then its WGSL
//! parses and validates, or fails with exit 2 (usage) or 3 (no adapter)
//! and exactly one line on stderr; it never panics nor exits 1. `emit`
//! writes to a path drawn from a new file, a link to a device (replaced,
//! the device left alone), a device and a FIFO (refused, left alone);
//! `project` reads a map drawn from a good one, maps whose headers lie,
//! and one at the top of f32's range. No run may take more than 10 s of
//! the machine (CPU time over its cores) nor 1 GB (`SHGEN_FUZZ_COST=1`
//! prints each run's cost). The budget is fixed:
//! `SHGEN_FUZZ_CASES` command lines (32 by default) and a third as many
//! scenes, which compile their shader too.

use crate::common;

use std::os::unix::fs::FileTypeExt;
use std::path::Path;

use common::binary::shgen_measured;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("SHGEN_FUZZ_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(32)
}

/// Values that sit on every edge the parsers have: valid ones, out of
/// range, overflowing, non-finite, hostile text.
const TOKENS: &[&str] = &[
    "1",
    "2",
    "3",
    "0",
    "-1",
    "17",
    "1..=3",
    "3..1",
    "2,3",
    "all",
    "none",
    "wgsl",
    "glsl",
    "spirv",
    "msl",
    "hlsl",
    "wesl",
    "glsl-es",
    "eq11",
    "eq5",
    "eq11-rot",
    "magenta",
    "irradiance",
    "prt",
    "cos",
    "cap:1/2",
    "cap:0.999999999999",
    "cap:18446745.000000000000",
    "cap:1/0",
    "cos-pow:3",
    "phong:64",
    "cos-cap:-1/3",
    "hann",
    "hann:3",
    "lanczos:1/2",
    "sinc4",
    "rgb",
    "scalar",
    "both",
    "diffuse",
    "specular",
    "sh_",
    "x\ny",
    "*/",
    "//",
    "1e39",
    "nan",
    "inf",
    "-0",
    "\u{2028}",
    "sh_eval_kernel",
    "gaunt",
    "rings",
    "factored",
    "cos-local",
    "prescale",
    // Every line break WGSL knows: LF (above), VT, FF, CR, NEL, LS, PS.
    "a\u{b}b",
    "a\u{c}b",
    "a\rb",
    "a\u{85}b",
    "a\u{2029}b",
    // Names that a target reserves.
    "gl_",
    "a__b",
];

/// [`TOKENS`] and huge ones: names and decimals far past their limits.
fn tokens() -> Vec<String> {
    let mut tokens: Vec<String> = TOKENS.iter().map(|t| t.to_string()).collect();
    tokens.push("a".repeat(5000));
    tokens.push(format!("cap:0.{}", "1".repeat(5000)));
    tokens.push(format!("0.{}", "9".repeat(5000)));
    tokens
}

/// Where `emit` writes: nothing there yet, a link to a device, a device,
/// a FIFO.
const OUTPUTS: [&str; 4] = ["new", "link", "device", "fifo"];

/// Puts the drawn kind of output at `path`.
fn place_output(kind: &str, path: &Path) {
    let made = match kind {
        "link" => {
            std::os::unix::fs::symlink("/dev/null", path).unwrap();
            return;
        }
        "device" => std::process::Command::new("mknod")
            .arg(path)
            .args(["c", "1", "3"])
            .status(),
        "fifo" => std::process::Command::new("mkfifo").arg(path).status(),
        _ => return,
    };
    assert!(made.unwrap().success(), "{kind} at {path:?}");
}

/// The maps `project` reads: a good one, headers that claim far more
/// texels than follow or than a map may hold, a truncated scanline, the
/// top of f32's range (RGBE exponent 255), and a link to an endless device.
const MAPS: [&str; 6] = ["good", "huge", "short", "truncated", "top", "zero"];

/// Writes the drawn map into `dir`; its path.
fn write_map(kind: &str, dir: &Path) -> String {
    let path = dir.join(format!("{kind}.hdr"));
    let header = |width: u32, height: u32| {
        format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n").into_bytes()
    };
    let bytes = match kind {
        "good" => [header(4, 2), [128u8, 128, 128, 129].repeat(8)].concat(),
        "huge" => [header(200_000, 100_000), [128u8, 128, 128, 129].repeat(8)].concat(),
        "short" => [header(64, 32), [128u8, 128, 128, 129].repeat(8)].concat(),
        "truncated" => [header(4, 2), vec![1, 1, 1, 128, 2]].concat(),
        "top" => [header(4, 2), [255u8; 4].repeat(8)].concat(),
        _ => {
            std::os::unix::fs::symlink("/dev/zero", &path).unwrap();
            return path.to_str().unwrap().to_string();
        }
    };
    std::fs::write(&path, bytes).unwrap();
    path.to_str().unwrap().to_string()
}

const FLAGS: &[&str] = &[
    "--bands",
    "--lang",
    "--method",
    "--path",
    "--zonal",
    "--terms",
    "--lobe",
    "--channels",
    "--prefix",
    "--import-path",
    "--kernel",
    "--triple",
    "--window",
    "--include",
    "--fma",
    "--format",
    "--bracket",
];

fn command_line() -> impl Strategy<Value = Vec<String>> {
    let command = prop::sample::select(vec!["emit", "ops", "coeffs", "project"]);
    let flag = (prop::sample::select(FLAGS), prop::sample::select(tokens()));
    (command, prop::collection::vec(flag, 0..5)).prop_map(|(command, flags)| {
        let mut args = vec![command.to_string()];
        if command == "project" {
            args.extend(["--bands".to_string(), "2".to_string()]);
        }
        for (flag, value) in flags {
            if command == "project" && !matches!(flag, "--window" | "--format") {
                continue;
            }
            args.push(flag.to_string());
            if !matches!(flag, "--include" | "--fma") {
                args.push(value);
            }
        }
        args
    })
}

/// Checks the contract on one run, and returns its exit code; the WGSL at
/// `wgsl`, when written, must validate.
fn holds(args: &[String], wgsl: Option<&Path>) -> Result<i32, TestCaseError> {
    let (output, cost) = shgen_measured(args);
    // Issue 37's bound on any input: 10 s on this machine alone and 1 GB.
    // CPU time over the cores, which other tests running beside it do not
    // inflate as they do the wall time.
    let cores = std::thread::available_parallelism().map_or(1, usize::from) as f64;
    let alone = cost.cpu.as_secs_f64() / cores;
    prop_assert!(
        alone < 10.0,
        "{:?} took {:.1} s of CPU per core",
        args,
        alone
    );
    prop_assert!(
        cost.peak_bytes < 1 << 30,
        "{:?} peaked at {} bytes",
        args,
        cost.peak_bytes
    );
    if std::env::var_os("SHGEN_FUZZ_COST").is_some() {
        eprintln!(
            "cost {:.2} s wall, {alone:.2} s CPU per core, {} MB {:?}",
            cost.wall.as_secs_f64(),
            cost.peak_bytes >> 20,
            args
        );
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    match output.status.code() {
        Some(0) => {
            if let Some(path) = wgsl.filter(|p| p.exists())
                && let Ok(text) = std::fs::read_to_string(path)
                && text.contains("fn ")
            {
                let module = naga::front::wgsl::parse_str(&text)
                    .map_err(|e| TestCaseError::fail(format!("{args:?}: {}", e.message())))?;
                naga::valid::Validator::new(Default::default(), Default::default())
                    .validate(&module)
                    .map_err(|e| TestCaseError::fail(format!("{args:?}: {e:?}")))?;
            }
            Ok(0)
        }
        Some(code @ (2 | 3)) => {
            prop_assert_eq!(stderr.lines().count(), 1, "{:?}: {}", args, stderr);
            prop_assert!(
                stderr.starts_with("shgen: error: "),
                "{:?}: {}",
                args,
                stderr
            );
            Ok(code)
        }
        code => Err(TestCaseError::fail(format!(
            "{args:?}: exit {code:?}: {stderr}"
        ))),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn command_lines_keep_the_contract(
        args in command_line(),
        output in prop::sample::select(OUTPUTS.to_vec()),
        map in prop::sample::select(MAPS.to_vec()),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.wgsl");
        let mut args = args;
        let node = args[0] == "emit" && matches!(output, "device" | "fifo");
        if args[0] == "emit" {
            place_output(output, &out);
            args.extend(["-o".to_string(), out.to_str().unwrap().to_string()]);
        }
        if args[0] == "project" {
            args.insert(1, write_map(map, dir.path()));
            let json = dir.path().join("probe.json");
            args.extend(["-o".to_string(), json.to_str().unwrap().to_string()]);
        }
        let code = holds(&args, if node { None } else { Some(&out) })?;
        if node {
            // Refused, and left as it was.
            prop_assert_ne!(code, 0, "{:?} wrote over a {}", args, output);
            let kind = std::fs::symlink_metadata(&out).unwrap().file_type();
            prop_assert!(kind.is_char_device() || kind.is_fifo(), "{:?}: {:?}", args, kind);
        }
        let null = std::fs::metadata("/dev/null").unwrap().file_type();
        prop_assert!(null.is_char_device(), "/dev/null is no longer a device");
        if args[0] == "project" && matches!(map, "huge" | "short" | "truncated" | "top" | "zero") {
            prop_assert_eq!(code, 2, "{:?} read a bad map", args);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 3, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenes_keep_the_contract(
        line in 0usize..40,
        token in prop::sample::select(tokens()),
        kind in 0u8..3,
    ) {
        let paper = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml")).unwrap();
        let mut lines: Vec<String> = paper.lines().map(String::from).collect();
        let at = line % lines.len();
        match kind {
            // A value replaced by the token, as a number or a string.
            0 => if let Some((key, _)) = lines[at].clone().split_once('=') {
                lines[at] = format!("{key}= {token}");
            },
            1 => if let Some((key, _)) = lines[at].clone().split_once('=') {
                lines[at] = format!("{key}= {:?}", token);
            },
            // A line dropped.
            _ => { lines.remove(at); }
        }
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("fuzzed.toml");
        std::fs::write(&scene, lines.join("\n")).unwrap();
        let out = dir.path().join("out");
        let args: Vec<String> = ["scene", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]
            .iter().map(|s| s.to_string()).collect();
        holds(&args, Some(&out.join("fuzzed.wgsl")))?;
    }
}
