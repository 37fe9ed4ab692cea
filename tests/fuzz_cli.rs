//! A fuzz harness on stable Rust: proptest draws command lines and mutated
//! scene files and runs them through the binary's entry point, with the
//! contract as the oracle. Every run either succeeds, and then its WGSL
//! parses and validates, or fails with exit 2 (usage) or 3 (no adapter)
//! and exactly one line on stderr; it never panics nor exits 1. The budget
//! is fixed: `SHGEN_FUZZ_CASES` command lines (32 by default) and a third
//! as many scenes, which compile their shader too.

use crate::common;

use std::path::Path;

use common::binary::shgen;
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
];

const FLAGS: &[&str] = &[
    "--bands",
    "--lang",
    "--method",
    "--path",
    "--zonal",
    "--terms",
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
    let command = prop::sample::select(vec!["emit", "ops", "coeffs"]);
    let flag = (prop::sample::select(FLAGS), prop::sample::select(TOKENS));
    (command, prop::collection::vec(flag, 0..5)).prop_map(|(command, flags)| {
        let mut args = vec![command.to_string()];
        for (flag, value) in flags {
            args.push(flag.to_string());
            if !matches!(flag, "--include" | "--fma") {
                args.push(value.to_string());
            }
        }
        args
    })
}

/// Checks the contract on one run; the WGSL at `wgsl`, when written, must validate.
fn holds(args: &[String], wgsl: Option<&Path>) -> Result<(), TestCaseError> {
    let output = shgen(args);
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
            Ok(())
        }
        Some(2 | 3) => {
            prop_assert_eq!(stderr.lines().count(), 1, "{:?}: {}", args, stderr);
            prop_assert!(
                stderr.starts_with("shgen: error: "),
                "{:?}: {}",
                args,
                stderr
            );
            Ok(())
        }
        code => Err(TestCaseError::fail(format!(
            "{args:?}: exit {code:?}: {stderr}"
        ))),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn command_lines_keep_the_contract(args in command_line()) {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.wgsl");
        let mut args = args;
        if args[0] == "emit" {
            args.extend(["-o".to_string(), out.to_str().unwrap().to_string()]);
        }
        holds(&args, Some(&out))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 3, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenes_keep_the_contract(
        line in 0usize..40,
        token in prop::sample::select(TOKENS),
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
