//! shgen as a dependency: what a build script pulls in, and what a release
//! of the crate holds.

use std::process::Command;

/// The build-script example, compiled into this test too.
#[allow(dead_code)]
mod example {
    include!("../examples/build_script.rs");
}

/// `cargo ARGS` in this package, with its stdout.
fn cargo(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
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
fn the_build_script_example_is_the_readme_s_and_writes_the_include() {
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/build_script.rs"
    ))
    .unwrap();
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        readme.contains(&example),
        "README shows examples/build_script.rs as it is"
    );
    // The example's own code, into a temporary directory as its OUT_DIR.
    let out = tempfile::tempdir().unwrap();
    example::write_includes(out.path()).unwrap();
    let wgsl = std::fs::read_to_string(out.path().join("sh9.wgsl")).unwrap();
    assert!(wgsl.contains("fn sh_shading_point("));
    let glsl = std::fs::read_to_string(out.path().join("sh9.glsl")).unwrap();
    assert!(glsl.contains("#ifndef"));
}
