//! Emitted WGSL parses and validates with naga, and its arithmetic is the IR's.

mod common;

use common::naga_count::assert_counts_agree;
use shgen::emit::{self, Options};
use shgen::methods::{Method, library};
use shgen::passes::{self, optimize_module};

fn wgsl(bands: u32, include: bool) -> (shgen::ir::Module, String) {
    let module = emit::split_long_functions(&optimize_module(
        &library(bands, &Method::ALL),
        passes::Options::default(),
    ));
    let options = Options {
        prefix: "sh_".to_string(),
        import_path: None,
        include,
        header: emit::header("test", shgen::bands::Bands::of(bands)),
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
        assert_counts_agree(&module, &parsed, &format!("bands {bands}"));
    }
}
