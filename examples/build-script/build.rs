// The 9-band include, generated at build time into OUT_DIR.
fn main() -> shgen::Result<()> {
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    shgen::Builder::new(9)
        .languages(&[shgen::Lang::Wgsl])
        .channels(shgen::Channels::Rgb)
        .include(true)
        .generate()?
        .write_to(out_dir)
}
