//! `shgen forms`: every probe form's cost against its error.

use std::path::PathBuf;

use crate::error::Result;
use crate::forms::{self, Options};
use crate::output::{check_outputs, write_outputs};

use super::{parse_family, write_stdout};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The environments' height in texels (equirectangular, twice as wide), 32 to 2048.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(32..=2048))]
    height: u32,
    /// Normals at which irradiance is compared, 64 to 65536.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(64..=65536))]
    normals: u32,
    /// AMD families compiled by RADV on a null device.
    #[arg(long, value_delimiter = ',', default_value = "navi21,gfx1100", value_parser = parse_family)]
    family: Vec<String>,
    /// Also writes forms.md, forms.json and forms.svg into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let names = ["forms.md", "forms.json", "forms.svg"];
    if let Some(dir) = &args.out {
        let paths = names.map(|name| dir.join(name));
        check_outputs(&paths.each_ref().map(PathBuf::as_path))?;
    }
    let report = forms::run(&Options {
        height: args.height as usize,
        normals: args.normals as usize,
        families: args.family.clone(),
    })?;
    let markdown = forms::markdown(&report);
    let files = match &args.out {
        Some(dir) => vec![
            (dir.join(names[0]), markdown.clone().into_bytes()),
            (dir.join(names[1]), forms::json(&report).into_bytes()),
            (dir.join(names[2]), forms::svg(&report)?.into_bytes()),
        ],
        None => Vec::new(),
    };
    write_stdout(markdown.as_bytes())?;
    let borrowed: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(p, b)| (p.clone(), b.as_slice()))
        .collect();
    write_outputs(&borrowed)
}
