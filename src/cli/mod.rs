//! The `shgen` command line: parsing, dispatch, and one-line errors with exit codes.

mod bench;
mod coeffs;
mod emit;
mod ops;
mod scene;
mod validate;

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};

use crate::brackets::MAX_BANDS;
use crate::methods::Method;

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
    /// Generate shader code: WGSL, GLSL, SPIR-V, MSL or HLSL.
    Emit(emit::Args),
    /// Count the arithmetic of each method per band count (the paper's Fig. 2).
    Ops(ops::Args),
    /// Generate only what a scene needs, with a report of why.
    Scene(scene::Args),
    /// Run every generated function on the GPU and check it against the f64 reference.
    Validate(validate::Args),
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
    /// a named method must.
    pub fn resolve(selection: &[MethodSelection], bands: u32) -> Result<Vec<Method>, Failure> {
        let mut methods = Vec::new();
        for s in selection {
            match s {
                MethodSelection::All => {
                    methods.extend(Method::ALL.iter().filter(|m| bands <= m.max_bands()))
                }
                MethodSelection::One(m) if bands > m.max_bands() => {
                    return Err(Failure::usage(format!(
                        "method {} supports 1 to {} bands, got {bands}",
                        m.name(),
                        m.max_bands()
                    )));
                }
                MethodSelection::One(m) => methods.push(*m),
            }
        }
        methods.sort();
        methods.dedup();
        Ok(methods)
    }
}

/// Writes `bytes` to stdout. A reader that stopped early (`| head`) is no
/// failure: it has what it wanted.
pub fn write_stdout(bytes: &[u8]) -> Result<(), Failure> {
    match std::io::stdout().lock().write_all(bytes) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Failure::other(format!("cannot write to stdout: {e}")))
        }
        _ => Ok(()),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_outputs(&[(path.to_path_buf(), bytes)])
}

/// Writes the named files into `directory`, created when missing, as
/// [`write_outputs`] does.
pub fn write_into(directory: &Path, files: &[(String, &[u8])]) -> Result<(), Failure> {
    std::fs::create_dir_all(directory)
        .map_err(|e| Failure::usage(format!("cannot create {}: {e}", directory.display())))?;
    let paths: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(name, bytes)| (directory.join(name), *bytes))
        .collect();
    write_outputs(&paths)
}

/// Writes every file atomically, and none unless all could be written: each
/// goes to a temporary file beside its path first, and only then is every
/// temporary renamed into place.
pub fn write_outputs(files: &[(PathBuf, &[u8])]) -> Result<(), Failure> {
    let fail = |path: &Path, e: std::io::Error| {
        Failure::usage(format!("cannot write {}: {e}", path.display()))
    };
    let mut written = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let directory = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut file = tempfile::NamedTempFile::new_in(directory).map_err(|e| fail(path, e))?;
        file.write_all(bytes).map_err(|e| fail(path, e))?;
        written.push((file, path));
    }
    for (file, path) in written {
        file.persist(path).map_err(|e| fail(path, e.error))?;
    }
    Ok(())
}

/// The command line as recorded in generated headers.
fn command_line() -> String {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .map(|a| {
            if a.contains(char::is_whitespace) {
                format!("'{a}'")
            } else {
                a
            }
        })
        .collect();
    format!("shgen {}", args.join(" "))
}

/// A failure that ends the program with a one-line message and an exit code.
#[derive(Debug)]
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl Failure {
    /// Bad arguments or input: exit code 2.
    pub fn usage(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }

    /// Anything else that went wrong: exit code 1.
    pub fn other(message: impl Into<String>) -> Self {
        Failure {
            code: 1,
            message: message.into(),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Parses `--bands`: a whole number in 1..=max.
pub fn parse_bands(text: &str, max: u32) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        _ => Err(format!(
            "bands must be a whole number from 1 to {max}, got '{text}'"
        )),
    }
}

/// Band counts, in increasing order without repeats.
#[derive(Clone, Debug)]
pub struct BandList(pub Vec<u32>);

/// Parses `N`, `A..=B` or `A..B`, or a comma-separated list of them, within 1..=MAX_BANDS.
pub fn parse_band_list(text: &str) -> Result<BandList, String> {
    let invalid = || {
        format!(
            "bands must be N, A..=B or A..B (or a comma list of them) within 1..={MAX_BANDS}, got '{text}'"
        )
    };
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
        if first < 1 || first > last || last > MAX_BANDS {
            return Err(invalid());
        }
        bands.extend(first..=last);
    }
    bands.sort_unstable();
    bands.dedup();
    Ok(BandList(bands))
}

/// Runs the command line and returns the exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) if !error.use_stderr() => {
            // --help and --version.
            print!("{error}");
            return 0;
        }
        Err(error) => {
            let rendered = error.render().to_string();
            let line = rendered.lines().next().unwrap_or("invalid arguments");
            let line = line.strip_prefix("error: ").unwrap_or(line);
            eprintln!("shgen: error: {line}");
            return 2;
        }
    };
    let result = match cli.command {
        Command::Bench(args) => bench::run(&args),
        Command::Coeffs(args) => coeffs::run(&args),
        Command::Emit(args) => emit::run(&args, command_line()),
        Command::Ops(args) => ops::run(&args),
        Command::Scene(args) => scene::run(&args, command_line()),
        Command::Validate(args) => validate::run(&args),
    };
    match result {
        Ok(()) => 0,
        Err(failure) => {
            eprintln!("shgen: error: {failure}");
            failure.code
        }
    }
}
