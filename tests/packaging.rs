//! shgen as a dependency: what a build script pulls in, and what a release
//! of the crate holds.

use std::process::Command;

/// `cargo ARGS` in this package, with its stdout.
fn cargo(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // The test command's builds are reused: RUSTC_BOOTSTRAP (for
        // libtest's --report-time) would rebuild every crate.
        .env_remove("RUSTC_BOOTSTRAP")
        .output()
        .expect("cargo runs");
    assert!(
        output.status.success(),
        "cargo {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

#[test]
fn without_default_features_there_is_no_gpu_stack_nor_clap() {
    let tree = cargo(&["tree", "--offline", "-e", "normal", "--no-default-features"]);
    assert!(tree.contains("naga v30"), "{tree}");
    for heavy in ["wgpu", "plotters", "png", "indicatif", "clap"] {
        assert!(
            !tree
                .lines()
                .any(|line| line.contains(&format!(" {heavy} v"))),
            "{heavy} in the build-script tree:\n{tree}"
        );
    }
    // The default build has them all.
    let full = cargo(&["tree", "--offline", "-e", "normal"]);
    for crate_name in ["wgpu", "plotters", "clap"] {
        assert!(full.contains(&format!(" {crate_name} v")), "{crate_name}");
    }
}

#[test]
fn a_release_holds_the_sources_and_not_the_generated_tree() {
    let files = cargo(&["package", "--list", "--allow-dirty", "--offline"]);
    for needed in [
        "Cargo.toml",
        "src/lib.rs",
        "templates/module.wgsl",
        "askama.toml",
        "README.md",
    ] {
        assert!(
            files.lines().any(|f| f == needed),
            "{needed} missing:\n{files}"
        );
    }
    assert!(
        !files.lines().any(|f| f.starts_with("generated/")),
        "{files}"
    );
}

#[test]
fn the_build_script_example_is_the_readme_s_and_builds_and_runs() {
    let root = env!("CARGO_MANIFEST_DIR");
    let readme = std::fs::read_to_string(format!("{root}/README.md")).unwrap();
    for file in ["build.rs", "src/main.rs", "Cargo.toml"] {
        let text = std::fs::read_to_string(format!("{root}/examples/build-script/{file}")).unwrap();
        assert!(
            readme.contains(&text),
            "README shows examples/build-script/{file} as it is"
        );
    }
    // Its build script generates the include; its main composes the shader,
    // which naga parses and validates as create_shader_module would.
    let output = Command::new(crate::common::side::binary("shgen-build-script-example"))
        .output()
        .expect("the example runs");
    assert!(output.status.success(), "{output:?}");
    let shader = String::from_utf8(output.stdout).unwrap();
    let (module, _) = shgen::backends::parse(&shader).unwrap_or_else(|e| panic!("{e}"));
    let lit = module
        .functions
        .iter()
        .find(|(_, f)| f.name.as_deref() == Some("lit"));
    assert!(lit.is_some(), "the example's own function");
    assert!(
        module.functions.len() > 10,
        "{} functions",
        module.functions.len()
    );
}

#[test]
fn cargo_install_gives_a_working_shgen() {
    let root = tempfile::tempdir().unwrap();
    // The release build's target directory, which the install then reuses.
    let target = std::env::var("CARGO_TARGET_DIR")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/target").to_string());
    cargo(&[
        "install",
        "--path",
        ".",
        "--offline",
        "--locked",
        "--quiet",
        "--root",
        root.path().to_str().unwrap(),
        "--target-dir",
        &target,
    ]);
    let output = Command::new(root.path().join("bin/shgen"))
        .args(["emit", "--bands", "2", "--include"])
        .output()
        .expect("the installed shgen runs");
    assert!(output.status.success());
    assert!(String::from_utf8_lossy(&output.stdout).contains("fn sh_eval("));
}

#[test]
fn the_stated_msrv_is_the_toolchain_that_ci_runs() {
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let msrv = manifest
        .lines()
        .find_map(|line| line.strip_prefix("rust-version = \""))
        .and_then(|rest| rest.strip_suffix('"'))
        .expect("rust-version in Cargo.toml");
    let rustc = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string()))
        .arg("--version")
        .output()
        .expect("rustc runs");
    let version = String::from_utf8(rustc.stdout).unwrap();
    // CI builds with this toolchain, so the MSRV is checked only while the two agree.
    assert!(
        version.starts_with(&format!("rustc {msrv}.")),
        "rust-version {msrv}, but the tests run on {version}"
    );
}
