//! The scene parser on arbitrary bytes, as TOML and as JSON: it must return
//! a scene or a one-line error, never panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use shgen::scene::{Format, parse};

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        for format in [Format::Toml, Format::Json] {
            if let Err(error) = parse(text, format, Path::new("fuzz.toml")) {
                assert!(!error.0.contains('\n'), "{error}");
            }
        }
    }
});
