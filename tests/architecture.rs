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

#[test]
fn methods_build_ir_and_run_no_pass() {
    let users: Vec<PathBuf> = rust_files(&src().join("methods"))
        .into_iter()
        .filter(|path| names(path, "passes"))
        .collect();
    assert!(users.is_empty(), "{users:?}");
}
