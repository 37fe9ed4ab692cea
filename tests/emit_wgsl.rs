//! Emitted WGSL parses and validates with naga, and its arithmetic is the IR's.

use crate::common;

use common::naga_count::assert_counts_agree;
use common::pipeline::library;

fn wgsl(bands: u32, include: bool) -> (shgen::ir::Module, String) {
    common::pipeline::optimised_and_wgsl(&library(bands).include(include))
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

/// The fragment-shader example of docs/cli.md compiles against the 9-band include.
#[test]
fn the_docs_light_list_example_compiles() {
    let docs =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/cli.md")).unwrap();
    let start = docs
        .find("A fragment shader with two sphere lights")
        .expect("the example is in docs/cli.md");
    let block = &docs[start..];
    let code = block
        .split("```wgsl\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("a wgsl block");
    let include = common::pipeline::wgsl(&shgen::generate::Request::new(9).include(true));
    shgen::backends::parse(&format!("{include}\n{code}")).unwrap_or_else(|e| panic!("{e}"));
}
