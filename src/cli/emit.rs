//! `shgen emit`: shader code for a band count, in one language.

use std::path::PathBuf;

use crate::backends::{Lang, Output};
use crate::brackets::MAX_BANDS;
use crate::emit;
use crate::generate::{self, Request};
use crate::methods::paths::{Path, Terms};

use super::{Failure, MethodSelection, parse_bands, write_output, write_stdout};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Number of bands N (l = 0..N-1), 1 to 16.
    #[arg(long, allow_hyphen_values = true, value_parser = |s: &str| parse_bands(s, MAX_BANDS))]
    bands: u32,
    /// Methods for T = P_N[L·cos⁺]; `all` (the default) takes every method that supports
    /// the band count. With --path, one method (default: the path's own, eq11-rot).
    #[arg(long, value_parser = MethodSelection::parse, value_delimiter = ',')]
    method: Vec<MethodSelection>,
    /// Emit one shading function `shade` for this path of the paper's Fig. 3 instead of
    /// the library.
    #[arg(long, value_enum)]
    path: Option<Path>,
    /// Target language.
    #[arg(long, value_enum, default_value_t = Lang::Wgsl)]
    lang: Lang,
    /// Output file, replaced atomically; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Prefix of every function name, so that several band counts can share a shader.
    #[arg(long, default_value = "sh_")]
    prefix: String,
    /// naga_oil's `#define_import_path` (WGSL, for Bevy).
    #[arg(long)]
    import_path: Option<String>,
    /// The functions alone, without batch kernels (WGSL and GLSL).
    #[arg(long)]
    include: bool,
    /// The batch kernel to write in GLSL, which holds one entry point per shader.
    #[arg(long)]
    kernel: Option<String>,
    /// Fuse a·b + c into fma.
    #[arg(long)]
    fma: bool,
}

pub fn run(args: &Args, command_line: String) -> Result<(), Failure> {
    let methods = match (args.path, args.method.is_empty()) {
        (Some(_), true) => Vec::new(),
        (None, true) => MethodSelection::resolve(&[MethodSelection::All], args.bands)?,
        (_, false) => MethodSelection::resolve(&args.method, args.bands)?,
    };
    let request = Request {
        bands: args.bands,
        methods,
        path: args.path,
        terms: Terms::BOTH,
        lang: args.lang,
        prefix: args.prefix.clone(),
        import_path: args.import_path.clone(),
        include: args.include,
        // A path's GLSL holds the kernel of its one top-level function.
        kernel: args
            .kernel
            .clone()
            .or_else(|| args.path.map(|_| emit::kernel_name(&args.prefix, "shade"))),
        fuse_fma: args.fma,
        command_line,
    };
    let output = generate::generate(&request).map_err(|e| Failure::usage(e.0))?;
    let bytes = match &output {
        Output::Text(text) => text.as_bytes(),
        Output::Binary(bytes) => bytes.as_slice(),
    };
    match &args.output {
        Some(path) => write_output(path, bytes),
        None => write_stdout(bytes),
    }
}
