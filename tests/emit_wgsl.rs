//! Emitted WGSL parses and validates with naga, and its arithmetic is the IR's.

use shgen::emit::{self, Options};
use shgen::ir::OpCount;
use shgen::methods::{Method, library};
use shgen::passes::{self, optimize_module};
use shgen::report::ops::naga_counts;

fn wgsl(bands: u32, include: bool) -> (shgen::ir::Module, String) {
    let module = emit::split_long_functions(&optimize_module(
        &library(bands, &Method::ALL),
        passes::Options::default(),
    ));
    let options = Options {
        prefix: "sh_".to_string(),
        import_path: None,
        include,
        header: emit::header("test", bands),
    };
    let text = emit::wgsl(&module, &options).unwrap();
    (module, text)
}

#[test]
fn every_band_count_parses_validates_and_counts_the_same() {
    for bands in 1..=9 {
        let (module, text) = wgsl(bands, false);
        let parsed = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&text)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&parsed)
        .unwrap_or_else(|e| panic!("bands {bands}: {e:?}"));
        let ir = OpCount::of_module(&module);
        let naga = naga_counts(&parsed);
        for f in &module.functions {
            assert_eq!(
                ir[&f.name],
                naga[&format!("sh_{}", f.name)],
                "bands {bands} {}",
                f.name
            );
        }
        if bands == 3 {
            std::fs::write("/tmp/sh3.wgsl", &text).unwrap();
        }
    }
}
