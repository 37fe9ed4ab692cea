//! `shgen convert`: a probe from one engine's layout to another's.

use std::path::PathBuf;

use serde::Deserialize;

use crate::environment::{EngineLayout, rotate_probe};
use crate::error::{Error, Result};
use crate::output::{check_outputs, write_output};

use super::write_stdout;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The probe: a JSON array of the rows the --from layout stores, or a
    /// probe file of `shgen project` (its coefficients for shgen, else its
    /// layout of that name, from --layout).
    file: PathBuf,
    /// The layout of the probe read: shgen, filament, threejs, unity or godot.
    #[arg(long)]
    from: EngineLayout,
    /// The layout of the probe written.
    #[arg(long)]
    to: EngineLayout,
    #[command(flatten)]
    turn: super::TurnArgs,
    /// Writes the rows as JSON, replaced atomically; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Written {
    Rows(Vec<Vec<f64>>),
    ProbeFile {
        coefficients: Vec<Vec<f64>>,
        #[serde(default)]
        layouts: Vec<WrittenLayout>,
    },
}

#[derive(Deserialize)]
struct WrittenLayout {
    name: String,
    rows: Vec<Vec<f64>>,
}

pub fn run(args: &Args) -> Result<()> {
    let outputs: Vec<&std::path::Path> = args.output.iter().map(PathBuf::as_path).collect();
    check_outputs(&outputs)?;
    let rotation = args.turn.rotation()?;
    let file = args.file.display();
    let text = crate::input::read_text(&args.file)?;
    let written: Written = serde_json::from_str(&text).map_err(|e| {
        Error::usage(format!(
            "{file}: not an array of rows nor a probe file: {e}"
        ))
    })?;
    let rows = match written {
        Written::Rows(rows) => rows,
        Written::ProbeFile { coefficients, .. } if args.from == EngineLayout::Shgen => coefficients,
        Written::ProbeFile { layouts, .. } => layouts
            .into_iter()
            .find(|l| l.name == args.from.name())
            .map(|l| l.rows)
            .ok_or_else(|| {
                Error::usage(format!(
                    "{file} holds no probe in layout {} (shgen project --layout {})",
                    args.from, args.from
                ))
            })?,
    };
    let coefficients = args.from.decode(&rows).map_err(|e| e.context(&file))?;
    let coefficients = match rotation {
        Some(rotation) => rotate_probe(&coefficients, &rotation),
        None => coefficients,
    };
    let converted = args
        .to
        .encode(&coefficients)
        .map_err(|e| e.context(&file))?;
    if let Some(at) = converted
        .iter()
        .position(|row| row.iter().any(|v| !v.is_finite()))
    {
        return Err(Error::usage(format!(
            "{file}: row {at} in layout {} is beyond f32's range",
            args.to
        )));
    }
    let json = serde_json::to_string_pretty(&converted).expect("rows serialise") + "\n";
    match &args.output {
        Some(path) => write_output(path, json.as_bytes()),
        None => write_stdout(json.as_bytes()),
    }
}
