//! `shgen scene`: the shader code and reports that one scene needs.

use std::path::PathBuf;

use crate::scene;

use super::{Failure, write_output};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene description: TOML, or JSON for a `.json` file.
    file: PathBuf,
    /// Output directory, created when missing; its files are replaced atomically.
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: &Args, command_line: String) -> Result<(), Failure> {
    let scene = scene::load(&args.file).map_err(|e| Failure::usage(e.0))?;
    // Everything is generated before the first file is written.
    let artifacts = scene::generate(&scene, &command_line).map_err(|e| Failure::usage(e.0))?;
    std::fs::create_dir_all(&args.output)
        .map_err(|e| Failure::usage(format!("cannot create {}: {e}", args.output.display())))?;
    for artifact in &artifacts {
        write_output(&args.output.join(&artifact.name), &artifact.bytes)?;
    }
    Ok(())
}
