//! ARCHITECTURE.md's layering claims, checked on the source text.

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files
}

/// Whether code (not comments) of `path` names `module` in a path.
fn names(path: &Path, module: &str) -> bool {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|line| !line.trim_start().starts_with("//"))
        .any(|line| {
            line.contains(&format!("crate::{module}")) || line.contains(&format!("{module}::"))
        })
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn only_the_cli_and_the_bench_itself_name_the_bench() {
    // `lib.rs` declares the module; the scene takes the bench as a strategy.
    let allowed = ["bench/", "cli/", "lib.rs"];
    let users: Vec<PathBuf> = rust_files(&src())
        .into_iter()
        .filter(|path| {
            let relative = path
                .strip_prefix(src())
                .unwrap()
                .to_string_lossy()
                .into_owned();
            !allowed.iter().any(|a| relative.starts_with(a)) && names(path, "bench")
        })
        .collect();
    assert!(users.is_empty(), "{users:?}");
}

/// The code of `path` without comments.
fn code(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|line| !line.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn only_the_pipeline_runs_the_passes_and_renders() {
    let pipeline = src().join("generate/pipeline.rs");
    for call in ["optimize_module(", "emit::render(", "split_long_functions("] {
        let callers: Vec<PathBuf> = rust_files(&src())
            .into_iter()
            .filter(|path| {
                let text = code(path);
                text.matches(call).count() > text.matches(&format!("fn {call}")).count()
            })
            .collect();
        assert_eq!(callers, std::slice::from_ref(&pipeline), "{call}");
    }
}

#[test]
fn methods_build_ir_and_run_no_pass() {
    let users: Vec<PathBuf> = rust_files(&src().join("methods"))
        .into_iter()
        .filter(|path| names(path, "passes"))
        .collect();
    assert!(users.is_empty(), "{users:?}");
}

/// The files that define what lib.rs re-exports at the root, and the
/// documented `environment`: the library's stable surface. rustc's
/// `missing_docs` (denied in lib.rs) skips what the `#[doc(hidden)]`
/// stage modules define, re-exported or not, so this checks it instead:
/// every `pub` item and field there has a doc comment.
const API_FILES: [&str; 22] = [
    "builder.rs",
    "error.rs",
    "bands.rs",
    "generate/mod.rs",
    "generate/request.rs",
    "generate/contents.rs",
    "generate/check.rs",
    "generate/pipeline.rs",
    "backends/mod.rs",
    "brackets/window.rs",
    "brackets/zonal.rs",
    "methods/mod.rs",
    "methods/triple.rs",
    "methods/paths/mod.rs",
    "environment/decode.rs",
    "environment/mod.rs",
    "environment/basis.rs",
    "environment/map.rs",
    "environment/project.rs",
    "environment/file.rs",
    "environment/kernel.rs",
    "environment/gpu.rs",
];

#[test]
fn every_public_item_of_the_api_is_documented() {
    let mut undocumented = Vec::new();
    for file in API_FILES {
        let text = std::fs::read_to_string(src().join(file)).unwrap();
        let mut previous = "";
        let mut in_tests = false;
        for (number, line) in text.lines().enumerate() {
            let trimmed = line.trim_start();
            in_tests |= trimmed.starts_with("mod tests");
            let public = [
                "pub fn ",
                "pub struct ",
                "pub enum ",
                "pub const ",
                "pub type ",
            ]
            .iter()
            .any(|p| trimmed.starts_with(p))
                || (trimmed.starts_with("pub ")
                    && trimmed.contains(": ")
                    && trimmed.ends_with(','));
            if public && !in_tests && !previous.starts_with("///") {
                undocumented.push(format!("src/{file}:{}: {trimmed}", number + 1));
            }
            if !trimmed.starts_with("#[") {
                previous = trimmed;
            }
        }
    }
    assert!(
        undocumented.is_empty(),
        "undocumented:\n{}",
        undocumented.join("\n")
    );
}

/// Each name of the command line's vocabulary is spelled once in `src/`,
/// as a string, in its enum's `vocabulary!` table. `methods/registry.rs` spells
/// the emitted functions' names, another namespace (the function
/// `irradiance` is not the path `irradiance`), and `isa/forms.rs` the
/// forms of `shgen isa --forms`, named after those functions.
#[test]
fn every_cli_name_of_the_vocabulary_is_spelled_once() {
    let names: Vec<&str> = shgen::Method::ALL
        .iter()
        .map(|m| m.name())
        .chain(shgen::Path::ALL.iter().map(|p| p.name()))
        .chain(shgen::Channels::ALL.iter().map(|c| c.name()))
        .chain(shgen::Lang::ALL.iter().map(|l| l.name()))
        .chain(shgen::TripleProduct::ALL.iter().map(|t| t.name()))
        .collect();
    let code: Vec<String> = rust_files(&src())
        .iter()
        .filter(|path| !path.ends_with("methods/registry.rs") && !path.ends_with("isa/forms.rs"))
        .map(|path| {
            let text = std::fs::read_to_string(path).unwrap();
            // The code, without comments and unit tests.
            let lines: Vec<&str> = text
                .lines()
                .take_while(|line| line.trim() != "mod tests {")
                .filter(|line| !line.trim_start().starts_with("//"))
                .collect();
            lines.join("\n")
        })
        .collect();
    for name in names {
        let quoted = format!("\"{name}\"");
        let count: usize = code.iter().map(|text| text.matches(&quoted).count()).sum();
        assert_eq!(count, 1, "{quoted} is spelled {count} times in src/");
    }
}

/// The most lines a file of `src/` may have: past it, a file holds more
/// than one job and is split by job.
const MAX_LINES: usize = 600;

#[test]
fn no_source_file_is_over_600_lines() {
    let mut long: Vec<String> = rust_files(&src())
        .into_iter()
        .filter_map(|path| {
            let lines = std::fs::read_to_string(&path).unwrap().lines().count();
            let relative = path.strip_prefix(src()).unwrap().display().to_string();
            (lines > MAX_LINES).then(|| format!("src/{relative}: {lines} lines"))
        })
        .collect();
    long.sort();
    assert!(
        long.is_empty(),
        "over {MAX_LINES} lines (split each by job):\n{}",
        long.join("\n")
    );
}
