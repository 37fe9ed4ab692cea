//! The `shgen` command line: parsing, dispatch, and one-line errors with exit codes.

mod bench;
mod coeffs;
mod convert;
mod emit;
mod forms;
mod grid;
mod isa;
mod ops;
mod preview;
mod project;
mod rotate;
mod scene;
mod validate;

use std::ffi::OsString;
use std::io::Write;

use clap::{Parser, Subcommand};

use crate::backends::{self, Lang, Output};
use crate::bands::{Bands, MAX_BANDS};
use crate::error::{Error, Result};
use crate::methods::{Method, TripleProduct};

/// Generates exact spherical-harmonics shading code.
#[derive(Parser, Debug)]
#[command(name = "shgen", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Time and measure the error of every method on a built-in scene (Tables 1 and 2).
    Bench(bench::Args),
    /// List the non-zero entries of a precomputed bracket, exactly.
    Coeffs(coeffs::Args),
    /// Convert a probe from one engine's layout to another's.
    Convert(convert::Args),
    /// Generate shader code: WGSL, GLSL, SPIR-V, MSL or HLSL.
    Emit(emit::Args),
    /// Measure every probe form's cost against its irradiance error on four environments.
    Forms(forms::Args),
    /// Compile shaders with a Vulkan driver and report what its compiler made of them.
    Isa(isa::Args),
    /// Count the arithmetic of each method per band count (the paper's Fig. 2).
    Ops(ops::Args),
    /// Project an HDR environment map (.hdr, .exr) to an RGB SH probe.
    Project(project::Args),
    /// Turn a Gaussian splat scene (.ply): positions, normals, orientations and SH.
    Rotate(rotate::Args),
    /// Generate only what a scene needs, with a report of why.
    Scene(scene::Args),
    /// Run every generated function on the GPU and check it against the f64 reference.
    Validate(validate::Args),
}

/// A rotation given as --degrees about --axis, or as --matrix.
#[derive(clap::Args, Debug)]
pub struct TurnArgs {
    /// Turns it by this many degrees about --axis (counter-clockwise
    /// looking down it).
    #[arg(long, requires = "axis", allow_hyphen_values = true)]
    degrees: Option<f64>,
    /// The axis of --degrees: x,y,z in shgen's frame.
    #[arg(
        long,
        value_delimiter = ',',
        requires = "degrees",
        allow_hyphen_values = true
    )]
    axis: Option<Vec<f64>>,
    /// Turns it by a rotation matrix, nine numbers row by row.
    #[arg(
        long,
        value_delimiter = ',',
        conflicts_with = "degrees",
        allow_hyphen_values = true
    )]
    matrix: Option<Vec<f64>>,
}

impl TurnArgs {
    /// The rotation given, if any.
    pub fn rotation(&self) -> Result<Option<crate::environment::Rotation>> {
        use crate::environment::Rotation;
        let turned = match (&self.axis, self.degrees, &self.matrix) {
            (Some(axis), Some(degrees), None) => match axis.as_slice() {
                &[x, y, z] => Rotation::axis_angle([x, y, z], degrees),
                _ => Err(format!("--axis takes 3 numbers, got {}", axis.len())),
            },
            (None, None, Some(matrix)) => match <[f64; 9]>::try_from(matrix.as_slice()) {
                Ok(m) => Rotation::from_rows([
                    [m[0], m[1], m[2]],
                    [m[3], m[4], m[5]],
                    [m[6], m[7], m[8]],
                ]),
                Err(_) => Err(format!("--matrix takes 9 numbers, got {}", matrix.len())),
            },
            _ => return Ok(None),
        };
        turned.map(Some).map_err(Error::usage)
    }
}

/// `--method` values: a method, or `all`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodSelection {
    All,
    One(Method),
}

impl MethodSelection {
    /// Parses `all` or a method name.
    pub fn parse(text: &str) -> Result<MethodSelection, String> {
        if text == "all" {
            return Ok(MethodSelection::All);
        }
        Method::ALL
            .into_iter()
            .find(|m| m.name() == text)
            .map(MethodSelection::One)
            .ok_or_else(|| {
                let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
                format!(
                    "unknown method '{text}': expected all, {}",
                    names.join(", ")
                )
            })
    }

    /// The methods selected at `bands`: `all` keeps those that support it,
    /// a named method stays, for the request to check.
    pub fn resolve(selection: &[MethodSelection], bands: u32) -> Vec<Method> {
        let mut methods = Vec::new();
        for s in selection {
            match s {
                MethodSelection::All => {
                    methods.extend(Method::ALL.iter().filter(|m| bands <= m.max_bands()))
                }
                MethodSelection::One(m) => methods.push(*m),
            }
        }
        methods.sort();
        methods.dedup();
        methods
    }
}

/// The algorithms of `--triple`.
#[derive(Clone, Debug)]
pub struct TripleProducts(pub Vec<TripleProduct>);

/// `all` or a comma list of algorithm names.
pub fn parse_triple_products(text: &str) -> std::result::Result<TripleProducts, String> {
    if text == "all" {
        return Ok(TripleProducts(TripleProduct::ALL.to_vec()));
    }
    text.split(',')
        .map(|name| {
            TripleProduct::ALL
                .into_iter()
                .find(|t| t.name() == name)
                .ok_or_else(|| {
                    let names: Vec<&str> = TripleProduct::ALL.iter().map(|t| t.name()).collect();
                    format!(
                        "unknown triple product '{name}': expected all, {}",
                        names.join(", ")
                    )
                })
        })
        .collect::<std::result::Result<_, _>>()
        .map(TripleProducts)
}

/// Writes `bytes` to stdout. A reader that stopped early (`| head`) is no
/// failure: it has what it wanted.
pub fn write_stdout(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Error::usage(format!("cannot write to stdout: {e}")))
        }
        _ => Ok(()),
    }
}

/// Parses an AMD family of `--family`: one RADV knows, refused as the
/// arguments are read rather than when a compiler opens.
pub fn parse_family(text: &str) -> Result<String, String> {
    crate::isa::known_family(text).map(|()| text.to_string())
}

/// The command line as recorded in generated headers: every argument as
/// given, quoted when it holds whitespace, and lossy where it is not UTF-8.
fn command_line(args: &[OsString]) -> String {
    let args: Vec<String> = args
        .iter()
        .skip(1)
        .map(|a| {
            let a = a.to_string_lossy();
            if a.contains(char::is_whitespace) {
                format!("'{a}'")
            } else {
                a.into_owned()
            }
        })
        .collect();
    format!("shgen {}", args.join(" "))
}

/// A kernel's WGSL in `lang`; `what` names it where WESL, which holds
/// functions alone, is asked for.
pub fn translate_kernel(wgsl: &str, lang: Lang, what: &str) -> Result<Output> {
    if matches!(lang, Lang::Wesl) {
        return Err(Error::usage(format!(
            "{what} is an entry point, which WESL's include has none of: use wgsl"
        )));
    }
    backends::translate(wgsl, lang, &backends::Options::default())
}

/// Parses `--bands`: a whole number in 1..=[`MAX_BANDS`].
pub fn parse_bands(text: &str) -> Result<Bands, String> {
    text.parse::<u32>()
        .ok()
        .and_then(|n| Bands::new(n).ok())
        .ok_or_else(|| format!("bands must be a whole number from 1 to {MAX_BANDS}, got '{text}'"))
}

/// Band counts, in increasing order without repeats.
#[derive(Clone, Debug)]
pub struct BandList(pub Vec<Bands>);

/// Parses `N`, `A..=B` or `A..B`, or a comma-separated list of them, within 1..=MAX_BANDS.
pub fn parse_band_list(text: &str) -> Result<BandList, String> {
    let numbers = parse_band_numbers(text)?;
    if numbers.iter().any(|n| !(1..=MAX_BANDS).contains(n)) {
        return Err(band_list_syntax(text));
    }
    Ok(BandList(numbers.into_iter().map(Bands::of).collect()))
}

/// What `--bands` takes, and what it got.
fn band_list_syntax(text: &str) -> String {
    format!(
        "bands must be N, A..=B or A..B (or a comma list of them) within 1..={MAX_BANDS}, got '{text}'"
    )
}

/// The numbers of `N`, `A..=B` or `A..B`, or a comma-separated list of
/// them, in increasing order without repeats, none checked against the
/// band limits: `shgen emit` leaves those to its request, as a builder does.
pub fn parse_band_numbers(text: &str) -> Result<Vec<u32>, String> {
    let invalid = || band_list_syntax(text);
    let number = |s: &str| s.trim().parse::<u32>().map_err(|_| invalid());
    let mut bands = Vec::new();
    for item in text.split(',') {
        let (first, last) = if let Some((a, b)) = item.split_once("..=") {
            (number(a)?, number(b)?)
        } else if let Some((a, b)) = item.split_once("..") {
            let end = number(b)?;
            (number(a)?, end.checked_sub(1).ok_or_else(invalid)?)
        } else {
            let n = number(item)?;
            (n, n)
        };
        if first > last || last > 1024 {
            return Err(invalid());
        }
        bands.extend(first..=last);
    }
    bands.sort_unstable();
    bands.dedup();
    Ok(bands)
}

/// clap's error on one line: what it says before its usage, the lines
/// joined (so that "the following required arguments were not provided:"
/// names them), escaped.
fn clap_message(error: &clap::Error) -> String {
    let rendered = error.render().to_string();
    let said: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let text = said.join(" ");
    let text = text.strip_prefix("error: ").unwrap_or(&text);
    crate::error::one_line(if text.is_empty() {
        "invalid arguments"
    } else {
        text
    })
}

/// Sets a variable the driver reads, unless the user has set it.
///
/// # Safety
/// No other thread may run: the process's environment is not locked.
unsafe fn set_unless_set(name: &str, value: impl AsRef<std::ffi::OsStr>) {
    if std::env::var_os(name).is_none() {
        // SAFETY: the caller's.
        unsafe { std::env::set_var(name, value) };
    }
}

/// Runs the command line and returns the exit code.
pub fn main() -> i32 {
    // The Vulkan loader writes two lines to stderr without a runtime
    // directory; one of the process's own keeps errors to one line.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = std::env::temp_dir().join("shgen-xdg");
        if std::fs::create_dir_all(&dir).is_ok() {
            // SAFETY: the process has one thread here, before any other starts.
            unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
        }
    }
    let args: Vec<OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(error) if !error.use_stderr() => {
            // --help and --version; a standard output that fails is a
            // usage error, as any other write to it.
            return match write_stdout(error.to_string().as_bytes()) {
                Ok(()) => 0,
                Err(error) => report(&error),
            };
        }
        Err(error) => return report(&Error::usage(clap_message(&error))),
    };
    let result = match cli.command {
        Command::Bench(args) => bench::run(&args),
        Command::Coeffs(args) => coeffs::run(&args),
        Command::Convert(args) => convert::run(&args),
        Command::Rotate(rotate) => rotate::run(&rotate, command_line(&args)),
        Command::Emit(emit) => emit::run(&emit, command_line(&args)),
        Command::Forms(args) => forms::run(&args),
        Command::Isa(args) => isa::run(&args),
        Command::Ops(args) => ops::run(&args),
        Command::Project(project) => project::run(&project, command_line(&args)),
        Command::Scene(scene) => scene::run(&scene, command_line(&args)),
        Command::Validate(args) => validate::run(&args),
    };
    match result {
        Ok(()) => 0,
        Err(error) => report(&error),
    }
}

/// Prints `error` on its one line; its kind's exit code. A standard error
/// that cannot take the line (full, closed) changes nothing: the exit code
/// still says what failed.
fn report(error: &Error) -> i32 {
    let _ = writeln!(std::io::stderr(), "shgen: error: {error}");
    error.exit_code()
}
