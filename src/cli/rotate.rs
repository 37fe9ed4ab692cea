//! `shgen rotate`: a Gaussian splat scene turned, as one .ply into another.

use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::output::{check_outputs, write_output};
use crate::splats::{MAX_SPLAT_BYTES, SplatFile, rotate};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The splat file: a binary little-endian .ply as 3D Gaussian splatting
    /// writes it, SH of degree 0 to 3.
    file: PathBuf,
    #[command(flatten)]
    turn: super::TurnArgs,
    /// The turned file, replaced atomically.
    #[arg(short, long)]
    output: PathBuf,
    /// Turn the SH on the CPU even where a GPU adapter is found.
    #[arg(long)]
    cpu: bool,
}

pub fn run(args: &Args) -> Result<()> {
    check_outputs(&[args.output.as_path()])?;
    let rotation = args
        .turn
        .rotation()?
        .ok_or_else(|| Error::usage("shgen rotate needs --matrix, or --axis with --degrees"))?;
    let name = args.file.display().to_string();
    let bytes = crate::input::read_bytes(&args.file, MAX_SPLAT_BYTES)?;
    let mut file = SplatFile::parse(&bytes, &name)?;
    drop(bytes);
    // No adapter is no error: the CPU turns the SH then.
    let gpu = match args.cpu {
        true => None,
        false => crate::gpu::Gpu::new(&crate::gpu::AdapterChoice::Auto).ok(),
    };
    let timing = rotate(&mut file, &rotation, gpu.as_ref())?;
    write_output(&args.output, &file.bytes())?;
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
        file.degree(),
        timing.seconds,
        timing.per_million()
    );
    Ok(())
}
