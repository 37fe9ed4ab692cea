//! `shgen emit`: shader code for band counts, in languages.

use std::path::PathBuf;

use crate::backends::Lang;
use crate::brackets::{Window, ZonalKernel};
use crate::builder::Builder;
use crate::emit::DEFAULT_PREFIX;
use crate::error::{Error, Result};
use crate::generate::Channels;
use crate::methods::TripleProduct;
use crate::methods::paths::{Path, Terms};
use crate::output::{check_output_folder, check_outputs, write_output};

use super::{MethodSelection, parse_band_numbers, write_stdout};

/// `--bands`: the numbers, checked by each band count's request.
#[derive(Clone, Debug)]
struct BandNumbers(Vec<u32>);

fn parse_bands_of_emit(text: &str) -> Result<BandNumbers, String> {
    parse_band_numbers(text).map(BandNumbers)
}

/// `--lang` values: languages in the order given, without repeats.
#[derive(Clone, Debug)]
pub struct Languages(Vec<Lang>);

/// Parses a comma-separated list of language names and `all`.
fn parse_languages(text: &str) -> Result<Languages, String> {
    let mut langs = Vec::new();
    for name in text.split(',').map(str::trim) {
        let named = match name {
            "all" => Lang::ALL.to_vec(),
            name => vec![name.parse::<Lang>().map_err(|e| format!("{e}, or all"))?],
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
    #[arg(long, allow_hyphen_values = true, value_parser = parse_bands_of_emit)]
    bands: BandNumbers,
    /// Methods for T = P_N[L·cos⁺]; `all` takes every method that supports the band
    /// count. The default is what an engine uses, eq11 and eq11-rot, with the light-list
    /// functions. With --path, one method (default: the path's own, eq11-rot).
    #[arg(long, value_parser = MethodSelection::parse, value_delimiter = ',')]
    method: Vec<MethodSelection>,
    /// Emit one shading function `shade` for this path of the paper's Fig. 3 instead of
    /// the library.
    #[arg(long, value_enum)]
    path: Option<Path>,
    /// Zonal functions f(z) about the normal, each adding `mul_<name>(l)`
    /// (T = K^f·L, exact) and `mul_<name>_world(l, angles)` to the library:
    /// cos, cos-pow:K, phong:S, cap:C, cos-cap:C (C rational, `1/2` or `0.25`),
    /// hg:G (Henyey–Greenstein, g rational in (−1, 1)), cornette-shanks:G,
    /// wrap:W (wrap diffuse, W rational in [0, 1]), ggx:ALPHA (GGX about the
    /// reflection vector, α rational in (0, 1]), schlick:K (the Schlick
    /// phase function, k rational in (−1, 1)), zh:FILE (a JSON array of
    /// zonal coefficients f_l). ggx's and schlick's f_l are by quadrature in
    /// f64, each within 10⁻¹² (`shgen coeffs --bracket zonal-coefficients`).
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',', value_parser = ZonalKernel::parse)]
    zonal: Vec<ZonalKernel>,
    /// With --path, the terms of L_o that `shade` computes: diffuse, specular
    /// or both (the default); the irradiance path computes diffuse alone.
    #[arg(long, value_parser = parse_terms)]
    terms: Option<Terms>,
    /// With --path, the specular lobe about r: a zonal function as --zonal
    /// takes it (ggx:ALPHA, hg:G, phong:S, zh:FILE, …), its f_l constants
    /// under --window, in place of the Phong lobe of the exponent `s`,
    /// which `shade` then does not take.
    #[arg(long, allow_hyphen_values = true, value_parser = ZonalKernel::parse)]
    lobe: Option<ZonalKernel>,
    /// Target language: wgsl, wesl (the functions alone, to import from a WESL
    /// package), glsl, glsl-es, spirv, msl or hlsl; a comma list or `all`
    /// writes one file per language into --out-dir.
    #[arg(long, default_value = Lang::Wgsl.name(), value_parser = parse_languages)]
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
    /// include mode (WGSL and GLSL; WESL always is one); the others keep their kernels.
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
    /// The algorithm of the triple product (eq5, and the prt, cos-light and
    /// general paths): `gaunt` (each Γ_ijk once), `factored` (pairs sharing
    /// |Γ| summed first) or `rings` (exact convolution ring by ring). By
    /// default, the fewest operations at each band count.
    #[arg(long, value_enum)]
    triple: Option<TripleProduct>,
    /// Scale the ZH of lights (`cap_zh`) and lobes (`phong_zh`) per band
    /// against ringing: none, or hann, lanczos or sinc4 with the cutoff W in
    /// bands as `hann:W` (W an integer or p/q), or alone for W = the band
    /// count. The weights fold into the constants.
    #[arg(long, default_value = "none", value_parser = Window::parse)]
    window: Window,
    /// The forms of the functions that come in two: `scalar` (one channel at
    /// a time, as Unity and Unreal hold SH), `rgb` (the `_rgb` forms, one
    /// vec3 per coefficient) or `both`.
    #[arg(long, value_enum, default_value_t = Channels::Both)]
    channels: Channels,
}

pub fn run(args: &Args, command_line: String) -> Result<()> {
    let bands = &args.bands.0;
    let langs = &args.lang.0;
    if (bands.len() > 1 || langs.len() > 1) && args.out_dir.is_none() {
        return Err(Error::usage(
            "several band counts or languages need --out-dir DIR",
        ));
    }
    match (&args.out_dir, &args.output) {
        (Some(directory), _) => check_output_folder(directory)?,
        (None, Some(path)) => check_outputs(&[path])?,
        (None, None) => {}
    }
    let builders: Vec<Builder> = bands
        .iter()
        .map(|&bands| builder(args, bands, &command_line))
        .collect();
    let generated = Builder::generate_all(&builders)?;
    match (&args.out_dir, &args.output) {
        (Some(directory), _) => generated.write_to(directory),
        (None, Some(path)) => write_output(path, generated.files[0].output.as_bytes()),
        (None, None) => write_stdout(generated.files[0].output.as_bytes()),
    }
}

/// What `args` asks for at `bands`.
fn builder(args: &Args, bands: u32, command_line: &str) -> Builder {
    let mut builder = Builder::new(bands)
        .methods(&MethodSelection::resolve(&args.method, bands))
        .zonal(&args.zonal)
        .channels(args.channels)
        .languages(&args.lang.0)
        .prefix(&args.prefix)
        .include(args.include)
        .fma(args.fma)
        .window(args.window)
        .command_line(command_line);
    if let Some(triple) = args.triple {
        builder = builder.triple(triple);
    }
    if let Some(path) = args.path {
        builder = builder.path(path);
    }
    if let Some(terms) = args.terms {
        builder = builder.terms(terms);
    }
    if let Some(lobe) = args.lobe {
        builder = builder.lobe(lobe);
    }
    if let Some(import_path) = &args.import_path {
        builder = builder.import_path(import_path);
    }
    if let Some(kernel) = &args.kernel {
        builder = builder.kernel(kernel);
    }
    builder
}
