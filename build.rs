//! Records the commit shgen is built from, for the figures its reports
//! carry (`shgen bench`'s results name their machine and build). Outside a
//! git checkout (a packaged crate) it is `unknown`.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let output = Command::new("git").args(args).output().ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).trim().to_string())
}

fn main() {
    let commit = git(&["rev-parse", "--short=7", "HEAD"]).unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=SHGEN_COMMIT={commit}");
    // A new commit moves HEAD, or the branch it names: a loose ref, or the
    // packed refs. Only files that exist are watched (cargo reruns a build
    // script on every build for a missing one).
    let branch = git(&["rev-parse", "--symbolic-full-name", "HEAD"]);
    let watched = [
        Some("HEAD".to_string()),
        branch,
        Some("packed-refs".to_string()),
    ];
    for name in watched.into_iter().flatten() {
        if let Some(path) = git(&["rev-parse", "--git-path", &name])
            && std::path::Path::new(&path).is_file()
        {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
