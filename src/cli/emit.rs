//! `shgen emit`: shader code for band counts, in languages.

use std::path::PathBuf;

use rayon::prelude::*;

use crate::backends::{Lang, Output};
use crate::bands::Bands;
use crate::emit::DEFAULT_PREFIX;
use crate::error::{Error, Result};
use crate::generate::{self, Contents, Request};
use crate::methods::Method;
use crate::methods::paths::{Path, Shading, Terms};

use crate::output::{write_into, write_output};

use super::{BandList, MethodSelection, parse_band_list, write_stdout};

/// `--lang` values: languages in the order given, without repeats.
#[derive(Clone, Debug)]
pub struct Languages(Vec<Lang>);

/// Parses a comma-separated list of language names and `all`.
fn parse_languages(text: &str) -> Result<Languages, String> {
    let mut langs = Vec::new();
    for name in text.split(',').map(str::trim) {
        let named = match name {
            "all" => Lang::ALL.to_vec(),
            name => vec![Lang::from_name(name).map_err(|e| format!("{e}, or all"))?],
        };
        for lang in named {
            if !langs.contains(&lang) {
                langs.push(lang);
            }
        }
    }
    Ok(Languages(langs))
}

/// Parses `--terms`: a comma list of `diffuse` and `specular`.
fn parse_terms(text: &str) -> Result<Terms, String> {
    let mut terms = Terms {
        diffuse: false,
        specular: false,
    };
    for name in text.split(',').map(str::trim) {
        match name {
            "diffuse" => terms.diffuse = true,
            "specular" => terms.specular = true,
            _ => return Err(format!("unknown term '{name}': expected diffuse, specular")),
        }
    }
    Ok(terms)
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Number of bands N (l = 0..N-1), 1 to 16; a list or range (`3,5`, `1..=9`)
    /// writes one file per band count into --out-dir.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_band_list)]
    bands: BandList,
    /// Methods for T = P_N[L·cos⁺]; `all` takes every method that supports the band
    /// count. The default is what an engine uses, eq11 and eq11-rot, with the light-list
    /// functions. With --path, one method (default: the path's own, eq11-rot).
    #[arg(long, value_parser = MethodSelection::parse, value_delimiter = ',')]
    method: Vec<MethodSelection>,
    /// Emit one shading function `shade` for this path of the paper's Fig. 3 instead of
    /// the library.
    #[arg(long, value_enum)]
    path: Option<Path>,
    /// With --path, the terms of L_o that `shade` computes: diffuse, specular or both.
    #[arg(long, requires = "path", default_value = "diffuse,specular", value_parser = parse_terms)]
    terms: Terms,
    /// Target language: wgsl, glsl, glsl-es, spirv, msl or hlsl; a comma list or `all`
    /// writes one file per language into --out-dir.
    #[arg(long, default_value = "wgsl", value_parser = parse_languages)]
    lang: Languages,
    /// Output file, replaced atomically; standard output when absent.
    #[arg(short, long, conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// Directory for one file per band count and language, `sh<N>.<ext>` (the path's
    /// name instead of `sh` with --path); none is replaced until all are written.
    #[arg(long)]
    out_dir: Option<PathBuf>,
    /// Prefix of every function name, so that several band counts can share a shader.
    #[arg(long, default_value = DEFAULT_PREFIX)]
    prefix: String,
    /// naga_oil's `#define_import_path` (WGSL, for Bevy).
    #[arg(long)]
    import_path: Option<String>,
    /// The functions alone, without batch kernels, in the languages that have an
    /// include mode (WGSL and GLSL); the others keep their kernels.
    #[arg(long)]
    include: bool,
    /// The one batch kernel to write. GLSL holds one entry point per shader and
    /// needs it (or --include) when the module has several; SPIR-V, MSL and HLSL
    /// then hold that kernel alone too. With --path, `<prefix>shade_kernel`.
    #[arg(long)]
    kernel: Option<String>,
    /// Fuse a·b + c into fma.
    #[arg(long)]
    fma: bool,
}

pub fn run(args: &Args, command_line: String) -> Result<()> {
    let bands = &args.bands.0;
    let langs = &args.lang.0;
    let several = bands.len() > 1 || langs.len() > 1;
    if several && args.out_dir.is_none() {
        return Err(Error::usage(
            "several band counts or languages need --out-dir DIR",
        ));
    }
    let requests = bands
        .iter()
        .map(|&bands| request(args, bands, &command_line))
        .collect::<Result<Vec<_>, _>>()?;
    // Largest first, so that the longest chain of work starts at once.
    let mut outputs: Vec<Result<Vec<Output>>> = requests
        .par_iter()
        .rev()
        .map(|request| generate::generate_each(request, langs))
        .collect();
    outputs.reverse();
    // The first failure in band order, whichever thread met one first.
    let outputs = outputs
        .into_iter()
        .zip(bands)
        .map(|(output, bands)| match output {
            Err(e) if several => Err(e.context(format!("{bands} bands"))),
            output => output,
        })
        .collect::<Result<Vec<_>, _>>()?;
    let Some(directory) = &args.out_dir else {
        let bytes = outputs[0][0].as_bytes();
        return match &args.output {
            Some(path) => write_output(path, bytes),
            None => write_stdout(bytes),
        };
    };
    let stem = args.path.map_or("sh", Path::name);
    let files: Vec<(String, &[u8])> = requests
        .iter()
        .zip(&outputs)
        .flat_map(|(request, outputs)| {
            langs.iter().zip(outputs).map(move |(lang, output)| {
                let name = format!("{stem}{}.{}", request.bands(), lang.file_extension());
                (name, output.as_bytes())
            })
        })
        .collect();
    write_into(directory, &files)
}

/// What `args` asks for at `bands`, checked.
fn request(args: &Args, bands: Bands, command_line: &str) -> Result<Request> {
    let contents = match args.path {
        Some(path) => {
            let method = match MethodSelection::resolve(&args.method, bands).as_slice() {
                [] => None,
                [method] => Some(*method),
                several => {
                    return Err(Error::usage(format!(
                        "path {} takes one method, got {}",
                        path.name(),
                        several.len()
                    )));
                }
            };
            Contents::Path(Shading::new(bands, path, method, args.terms)?)
        }
        // What an engine uses; the comparison methods when asked for.
        None if args.method.is_empty() => Contents::library(bands, &Method::DEFAULT)?,
        None => Contents::library(bands, &MethodSelection::resolve(&args.method, bands))?,
    };
    Ok(Request {
        contents,
        prefix: args.prefix.clone(),
        import_path: args.import_path.clone(),
        include: args.include,
        kernel: args.kernel.clone(),
        fuse_fma: args.fma,
        command_line: command_line.to_string(),
    })
}
