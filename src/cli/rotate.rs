//! `shgen rotate`: a Gaussian splat scene turned, as one .ply into another,
//! and the bulk kernel that turns its SH, in any language.

use std::path::{Path, PathBuf};

use crate::backends::Lang;
use crate::bands::Bands;
use crate::emit;
use crate::error::{Error, Result};
use crate::output::{check_outputs, write_outputs};
use crate::splats::{MAX_SPLAT_BYTES, SplatFile, rotate};

use super::parse_bands;

#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("work").args(["file", "kernel"]).required(true).multiple(true)))]
pub struct Args {
    /// The splat file: a binary little-endian .ply as 3D Gaussian splatting
    /// writes it, SH of degree 0 to 3.
    file: Option<PathBuf>,
    #[command(flatten)]
    turn: super::TurnArgs,
    /// The turned file, replaced atomically.
    #[arg(short, long, requires = "file")]
    output: Option<PathBuf>,
    /// Turn the SH on the CPU even where a GPU adapter is found.
    #[arg(long, requires = "file")]
    cpu: bool,
    /// Writes the bulk kernel that turns a buffer of splats' SH by one
    /// rotation's band blocks, at --bands (docs/cli.md, "shgen rotate").
    #[arg(long, requires = "bands")]
    kernel: Option<PathBuf>,
    /// The kernel's SH bands: 2 to 4 (SH degree 1 to 3).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_bands, requires = "kernel")]
    bands: Option<Bands>,
    /// The kernel's language: wgsl, glsl, glsl-es, spirv, msl or hlsl.
    #[arg(long, default_value = Lang::Wgsl.name(), requires = "kernel")]
    lang: Lang,
}

pub fn run(args: &Args, command_line: String) -> Result<()> {
    let outputs: Vec<&Path> = [&args.output, &args.kernel]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    check_outputs(&outputs)?;
    // Everything is made before anything is written.
    let kernel = match (&args.kernel, args.bands) {
        (Some(_), Some(bands)) => {
            let header = emit::header(&command_line, bands);
            let wgsl = crate::splats::kernel_wgsl(bands, &header)?;
            Some(super::translate_kernel(
                &wgsl,
                args.lang,
                "the bulk rotation kernel",
            )?)
        }
        _ => None,
    };
    let turned = args
        .file
        .as_deref()
        .map(|file| turn(args, file))
        .transpose()?;
    let mut files: Vec<(PathBuf, &[u8])> = Vec::new();
    if let (Some(path), Some(bytes)) = (&args.output, &turned) {
        files.push((path.clone(), bytes));
    }
    if let (Some(path), Some(kernel)) = (&args.kernel, &kernel) {
        files.push((path.clone(), kernel.as_bytes()));
    }
    write_outputs(&files)
}

/// The bytes of `file` turned, its time reported on standard error.
fn turn(args: &Args, file: &Path) -> Result<Vec<u8>> {
    if args.output.is_none() {
        return Err(Error::usage(format!(
            "shgen rotate {} needs -o OUT, the turned file",
            file.display()
        )));
    }
    let rotation = args
        .turn
        .rotation()?
        .ok_or_else(|| Error::usage("shgen rotate needs --matrix, or --axis with --degrees"))?;
    let name = file.display().to_string();
    let bytes = crate::input::read_bytes(file, MAX_SPLAT_BYTES)?;
    let mut splats = SplatFile::parse(&bytes, &name)?;
    drop(bytes);
    // No adapter is no error: the CPU turns the SH then.
    let gpu = match args.cpu {
        true => None,
        false => crate::gpu::Gpu::new(&crate::gpu::AdapterChoice::Auto).ok(),
    };
    let timing = rotate(&mut splats, &rotation, gpu.as_ref())?;
    let place = match (timing.kernel_seconds, &gpu) {
        (Some(kernel), Some(gpu)) => format!(
            "the SH by the bulk kernel on {}, its dispatches {:.3} s per million",
            gpu.adapter_name(),
            kernel * 1e6 / timing.splats.max(1) as f64
        ),
        _ => "on the CPU".to_string(),
    };
    eprintln!(
        "{} splats of SH degree {} turned in {:.3} s, {:.3} s per million ({place})",
        timing.splats,
        splats.degree(),
        timing.seconds,
        timing.per_million()
    );
    Ok(splats.bytes())
}
