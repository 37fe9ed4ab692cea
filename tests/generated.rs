//! `generated/` holds the committed include files for 2..9 bands, and each
//! Fig. 3 path's shading function at 3, 5, 7 and 9 bands; this test
//! regenerates them and fails on any byte difference.
//!
//! Refresh with `UPDATE_EXPECT=1 cargo test --release --test integration generated::`.

use std::path::PathBuf;

use shgen::backends::{Lang, Output};
use shgen::generate::Request;
use shgen::methods::paths::Path;

/// The committed files: (path under generated/, request, language).
fn golden_files() -> Vec<(PathBuf, Request, Lang)> {
    let mut files = Vec::new();
    for bands in 2..=9 {
        for (lang, dir) in [(Lang::Wgsl, "wgsl"), (Lang::Glsl, "glsl")] {
            let request = Request::new(bands).include(true).command_line(&format!(
                "shgen emit --bands {bands} --lang {dir} --include"
            ));
            let path = PathBuf::from(format!("{dir}/sh{bands}.{}", lang.file_extension()));
            files.push((path, request, lang));
        }
    }
    for path_kind in Path::ALL {
        for bands in [3, 5, 7, 9] {
            for (lang, dir) in [(Lang::Wgsl, "wgsl"), (Lang::Glsl, "glsl")] {
                let request = Request::new(bands)
                    .path(path_kind)
                    .include(true)
                    .command_line(&format!(
                        "shgen emit --bands {bands} --path {} --lang {dir} --include",
                        path_kind.name()
                    ));
                let file = format!(
                    "paths/{dir}/{}{bands}.{}",
                    path_kind.name(),
                    lang.file_extension()
                );
                files.push((PathBuf::from(file), request, lang));
            }
        }
    }
    files
}

#[test]
fn generated_files_are_up_to_date() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("generated");
    let update = std::env::var_os("UPDATE_EXPECT").is_some();
    let mut stale = Vec::new();
    for (path, request, lang) in golden_files() {
        let Output::Text(text) = crate::common::pipeline::output(&request, lang) else {
            panic!("text output")
        };
        let full = root.join(&path);
        if update {
            std::fs::create_dir_all(full.parent().unwrap()).unwrap();
            std::fs::write(&full, &text).unwrap();
            continue;
        }
        match std::fs::read_to_string(&full) {
            Ok(committed) if committed == text => {}
            _ => stale.push(path.display().to_string()),
        }
    }
    assert!(
        stale.is_empty(),
        "stale generated files (refresh with UPDATE_EXPECT=1): {stale:?}"
    );
}

/// naga's namer ends a name that ends in a digit with `_` in GLSL, HLSL and
/// MSL (`sh_to_l1` became `sh_to_l1_`), so no function a user calls may end
/// in one: each keeps its WGSL name in every language. Only the parts of a
/// split function, which the whole calls, do.
#[test]
fn every_function_a_user_calls_keeps_its_name_in_every_language() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("generated");
    for bands in [2, 3, 9] {
        let wgsl = std::fs::read_to_string(root.join(format!("wgsl/sh{bands}.wgsl"))).unwrap();
        let glsl = std::fs::read_to_string(root.join(format!("glsl/sh{bands}.glsl"))).unwrap();
        let (module, info) = shgen::backends::parse(&wgsl).unwrap();
        let translated = |lang| {
            let options = shgen::backends::Options::default();
            match shgen::backends::write(&module, &info, &wgsl, lang, &options).unwrap() {
                Output::Text(text) => text,
                Output::Binary(_) => panic!("{lang:?} is text"),
            }
        };
        let (hlsl, msl) = (translated(Lang::Hlsl), translated(Lang::Msl));
        let called: Vec<&str> = module
            .functions
            .iter()
            .filter_map(|(_, f)| f.name.as_deref())
            .filter(|name| !name.contains("_part"))
            .collect();
        assert!(called.len() > 40, "{bands} bands: {called:?}");
        for name in called {
            assert!(!name.ends_with(|c: char| c.is_ascii_digit()), "{name}");
            for (lang, text) in [("GLSL", &glsl), ("HLSL", &hlsl), ("MSL", &msl)] {
                assert!(text.contains(&format!(" {name}(")), "{lang} lacks {name}");
            }
        }
    }
}
