// What a build script does with shgen: the 9-band include in WGSL and GLSL,
// written into OUT_DIR (`cargo run --example build_script` writes into
// target/shgen-example instead).
use shgen::backends::Lang;
use shgen::bands::Bands;
use shgen::generate::{Contents, Request, generate_each};
use shgen::methods::Method;

fn main() -> shgen::error::Result<()> {
    let out = std::env::var_os("OUT_DIR").unwrap_or_else(|| "target/shgen-example".into());
    write_includes(std::path::Path::new(&out))
}

/// The 9-band include in WGSL and GLSL, into `out`.
pub fn write_includes(out: &std::path::Path) -> shgen::error::Result<()> {
    let request = Request {
        include: true,
        ..Request::new(Contents::library(Bands::new(9)?, &Method::DEFAULT)?)
    };
    let outputs = generate_each(&request, &[Lang::Wgsl, Lang::Glsl])?;
    let files: Vec<(String, &[u8])> = [("sh9.wgsl", &outputs[0]), ("sh9.glsl", &outputs[1])]
        .map(|(name, output)| (name.to_string(), output.as_bytes()))
        .to_vec();
    shgen::output::write_into(out, &files)
}
