//! The workspace crates the tests run beside shgen (the build-script
//! example and naga_oil's composer), built once per test run exactly as
//! `scripts/test` builds them: both in one invocation of the `side`
//! profile. A `cargo run -p` of one of them would resolve the proc macros'
//! features for that crate alone and rebuild them (a minute, cold).

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

/// The crates, as `scripts/test` names them.
const CRATES: [&str; 2] = ["shgen-build-script-example", "shgen-naga-oil-compose"];

/// The path of `name`'s binary (one of [`CRATES`]), built if it is not yet.
pub fn binary(name: &str) -> PathBuf {
    assert!(CRATES.contains(&name), "{name} is not a side crate");
    static BUILT: OnceLock<PathBuf> = OnceLock::new();
    let folder = BUILT.get_or_init(|| {
        let mut build = Command::new(env!("CARGO"));
        build.args(["build", "--profile", "side", "--offline", "--quiet"]);
        for name in CRATES {
            build.args(["-p", name]);
        }
        let output = build
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            // RUSTC_BOOTSTRAP (for libtest's --report-time) would rebuild every crate.
            .env_remove("RUSTC_BOOTSTRAP")
            .output()
            .expect("cargo runs");
        assert!(
            output.status.success(),
            "cargo build --profile side: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
            || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"),
            PathBuf::from,
        );
        target.join("side")
    });
    folder.join(name)
}
