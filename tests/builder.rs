//! The library API: each Builder writes what the `shgen emit` command in
//! its headers writes, and refuses what the command line refuses.

use crate::common;

use common::binary::shgen;
use common::binary::shgen as shgen_binary;
use shgen::{Builder, Channels, ErrorKind, Lang, Method, Path, Terms, TripleProduct};

/// `text`'s header command, and `text` without that line.
fn split_command(text: &str) -> (String, String) {
    let command = text
        .lines()
        .find_map(|line| line.strip_prefix("// Command: "))
        .expect("a command in the header")
        .to_string();
    let rest: Vec<&str> = text
        .lines()
        .filter(|line| !line.starts_with("// Command: "))
        .collect();
    (command, rest.join("\n"))
}

fn assert_the_recorded_command_writes_the_same(builder: Builder, names: &[&str]) {
    let generated = builder.generate().unwrap();
    let written: Vec<&str> = generated.files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(written, names);
    let first = std::str::from_utf8(generated.files[0].output.as_bytes()).unwrap();
    let (command, _) = split_command(first);
    let dir = tempfile::tempdir().unwrap();
    let mut args: Vec<&str> = command.split(' ').skip(1).collect();
    args.extend(["--out-dir", dir.path().to_str().unwrap()]);
    let output = shgen(&args);
    assert!(
        output.status.success(),
        "{command}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    for file in &generated.files {
        let ours = std::str::from_utf8(file.output.as_bytes()).unwrap();
        let theirs = std::fs::read_to_string(dir.path().join(&file.name)).unwrap();
        assert_eq!(
            split_command(ours).1,
            split_command(&theirs).1,
            "{}",
            file.name
        );
    }
}

#[test]
fn a_library_builder_writes_what_its_command_writes() {
    let builder = Builder::new(3)
        .languages(&[Lang::Wgsl, Lang::Glsl, Lang::Wesl])
        .channels(Channels::Rgb)
        .include(true);
    let generated = builder.clone().generate().unwrap();
    let wgsl = std::str::from_utf8(generated.get(Lang::Wgsl).unwrap().as_bytes()).unwrap();
    assert_eq!(
        split_command(wgsl).0,
        "shgen emit --bands 3 --channels rgb --lang wgsl,glsl,wesl --include"
    );
    // RGB forms only, where a function has two.
    assert!(wgsl.contains("fn sh_mul_cos_rgb(") && !wgsl.contains("fn sh_dot("));
    assert_the_recorded_command_writes_the_same(builder, &["sh3.wgsl", "sh3.glsl", "sh3.wesl"]);
}

#[test]
fn a_path_builder_writes_what_its_command_writes() {
    let builder = Builder::new(5)
        .path(Path::Magenta)
        .methods(&[Method::Eq11])
        .terms(Terms::DIFFUSE)
        .channels(Channels::Scalar)
        .languages(&[Lang::Wgsl, Lang::Glsl])
        .prefix("sh5_");
    let generated = builder.clone().generate().unwrap();
    let glsl = std::str::from_utf8(generated.get(Lang::Glsl).unwrap().as_bytes()).unwrap();
    // The per-channel shade is the GLSL kernel's, and no RGB form is left.
    assert!(glsl.contains("sh5_shade(") && !glsl.contains("shade_rgb"));
    assert_the_recorded_command_writes_the_same(builder, &["magenta5.wgsl", "magenta5.glsl"]);
}

#[test]
fn a_triple_product_builder_writes_what_its_command_writes() {
    let builder = Builder::new(4)
        .path(Path::General)
        .triple(TripleProduct::Rings)
        .fma(true);
    let generated = builder.clone().generate().unwrap();
    let wgsl = std::str::from_utf8(generated.files[0].output.as_bytes()).unwrap();
    assert!(
        wgsl.contains("ring by ring in z"),
        "the rings product's doc comment"
    );
    assert_the_recorded_command_writes_the_same(builder, &["general4.wgsl"]);
}

#[test]
fn write_to_writes_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("nested/out");
    Builder::new(2)
        .languages(&[Lang::Wgsl, Lang::Spirv])
        .kernel("sh_eval_kernel")
        .generate()
        .unwrap()
        .write_to(&out)
        .unwrap();
    assert!(
        std::fs::read_to_string(out.join("sh2.wgsl"))
            .unwrap()
            .contains("fn sh_eval(")
    );
    assert!(!std::fs::read(out.join("sh2.spv")).unwrap().is_empty());
}

/// The command line and a builder on the same options: each pair either
/// writes the same bytes or fails with the same one-line message.
#[test]
fn the_command_line_and_a_builder_accept_and_refuse_alike() {
    let cases: Vec<(&[&str], Builder)> = vec![
        (&["--bands", "3"], Builder::new(3)),
        (&["--bands", "0"], Builder::new(0)),
        (&["--bands", "17"], Builder::new(17)),
        (
            &[
                "--bands",
                "3",
                "--path",
                "irradiance",
                "--terms",
                "diffuse,specular",
            ],
            Builder::new(3).path(Path::Irradiance).terms(Terms::BOTH),
        ),
        (
            &["--bands", "3", "--path", "irradiance", "--terms", "diffuse"],
            Builder::new(3).path(Path::Irradiance).terms(Terms::DIFFUSE),
        ),
        (
            &["--bands", "3", "--path", "irradiance"],
            Builder::new(3).path(Path::Irradiance),
        ),
        (
            &["--bands", "3", "--terms", "diffuse"],
            Builder::new(3).terms(Terms::DIFFUSE),
        ),
        (
            &["--bands", "3", "--path", "magenta", "--method", "eq11,eq5"],
            Builder::new(3)
                .path(Path::Magenta)
                .methods(&[Method::Eq5, Method::Eq11]),
        ),
        (
            &["--bands", "3", "--path", "magenta", "--zonal", "cos"],
            Builder::new(3)
                .path(Path::Magenta)
                .zonal(&[shgen::ZonalKernel::parse("cos").unwrap()]),
        ),
        (
            &[
                "--bands", "3", "--path", "magenta", "--lobe", "ggx:1/5", "--window", "hann",
            ],
            Builder::new(3)
                .path(Path::Magenta)
                .lobe(shgen::ZonalKernel::parse("ggx:1/5").unwrap())
                .window(shgen::Window::parse("hann").unwrap()),
        ),
        (
            &["--bands", "3", "--lobe", "hg:1/2"],
            Builder::new(3).lobe(shgen::ZonalKernel::parse("hg:1/2").unwrap()),
        ),
        (
            &["--bands", "3", "--path", "irradiance", "--lobe", "hg:1/2"],
            Builder::new(3)
                .path(Path::Irradiance)
                .lobe(shgen::ZonalKernel::parse("hg:1/2").unwrap()),
        ),
        (
            &["--bands", "12", "--method", "eq5"],
            Builder::new(12).methods(&[Method::Eq5]),
        ),
        (
            &["--bands", "3", "--triple", "gaunt"],
            Builder::new(3).triple(TripleProduct::Gaunt),
        ),
        (
            &["--bands", "3", "--method", "eq11", "--window", "hann"],
            Builder::new(3)
                .methods(&[Method::Eq11])
                .window(shgen::Window::parse("hann").unwrap()),
        ),
        (
            &["--bands", "3", "--kernel", "nope"],
            Builder::new(3).kernel("nope"),
        ),
        (
            &["--bands", "3", "--lang", "glsl"],
            Builder::new(3).languages(&[Lang::Glsl]),
        ),
        (
            &["--bands", "3", "--lang", "wesl", "--import-path", "a::b"],
            Builder::new(3).languages(&[Lang::Wesl]).import_path("a::b"),
        ),
        (
            &["--bands", "3", "--include", "--kernel", "sh_eval_kernel"],
            Builder::new(3).include(true).kernel("sh_eval_kernel"),
        ),
        (
            &["--bands", "2", "--prefix", "9no"],
            Builder::new(2).prefix("9no"),
        ),
        (
            &[
                "--bands",
                "2",
                "--lang",
                "glsl",
                "--include",
                "--channels",
                "rgb",
            ],
            Builder::new(2)
                .languages(&[Lang::Glsl])
                .include(true)
                .channels(shgen::Channels::Rgb),
        ),
    ];
    let mut accepted = 0;
    for (args, builder) in cases {
        let command = format!("shgen emit {}", args.join(" "));
        let output = shgen_binary(&[&["emit"], args].concat());
        match builder.command_line(&command).generate() {
            Ok(generated) => {
                assert!(
                    output.status.success(),
                    "{command}: {}",
                    String::from_utf8_lossy(&output.stderr)
                );
                assert_eq!(
                    output.stdout,
                    generated.files[0].output.as_bytes(),
                    "{command}"
                );
                accepted += 1;
            }
            Err(error) => {
                assert_eq!(error.kind, ErrorKind::Usage, "{command}: {error}");
                let stderr = String::from_utf8_lossy(&output.stderr);
                assert_eq!(output.status.code(), Some(2), "{command}: {stderr}");
                assert_eq!(stderr, format!("shgen: error: {error}\n"), "{command}");
            }
        }
    }
    assert_eq!(accepted, 5);
}
