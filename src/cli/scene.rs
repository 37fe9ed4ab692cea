//! `shgen scene`: the shader code and reports that one scene needs.

use std::path::PathBuf;

use crate::scene;

use crate::error::Result;
use crate::output::{check_output_folder, write_into};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene description: TOML, or JSON for a `.json` file.
    file: PathBuf,
    /// Output directory, created when missing; none of its files is replaced until
    /// all are written.
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: &Args, command_line: String) -> Result<()> {
    check_output_folder(&args.output)?;
    let scene = scene::load(&args.file)?;
    // Everything is generated before the first file is written.
    let tools = scene::Tools {
        bench: Some(&crate::bench::scene_errors),
        compiler: Some(&crate::isa::shade_statistics),
    };
    let artifacts = scene::generate(&scene, &command_line, tools)?;
    let files: Vec<(String, &[u8])> = artifacts
        .iter()
        .map(|artifact| (artifact.name.clone(), artifact.bytes.as_slice()))
        .collect();
    write_into(&args.output, &files)
}
