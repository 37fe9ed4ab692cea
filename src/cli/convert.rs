//! `shgen convert`: a probe from one engine's layout to another's.

use std::path::PathBuf;

use serde::Deserialize;

use crate::environment::{EngineLayout, Rotation, rotate_probe};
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
    /// Turns the probe by this many degrees about --axis (counter-clockwise
    /// looking down it), as projecting its map under the rotation would.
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
    /// Turns the probe by a rotation matrix, nine numbers row by row.
    #[arg(
        long,
        value_delimiter = ',',
        conflicts_with = "degrees",
        allow_hyphen_values = true
    )]
    matrix: Option<Vec<f64>>,
    /// Writes the rows as JSON, replaced atomically; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// The rotation that --degrees and --axis, or --matrix, give.
fn rotation(args: &Args) -> Result<Option<Rotation>> {
    let turned = match (&args.axis, args.degrees, &args.matrix) {
        (Some(axis), Some(degrees), None) => match axis.as_slice() {
            &[x, y, z] => Rotation::axis_angle([x, y, z], degrees),
            _ => Err(format!("--axis takes 3 numbers, got {}", axis.len())),
        },
        (None, None, Some(matrix)) => match <[f64; 9]>::try_from(matrix.as_slice()) {
            Ok(m) => {
                Rotation::from_rows([[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]])
            }
            Err(_) => Err(format!("--matrix takes 9 numbers, got {}", matrix.len())),
        },
        _ => return Ok(None),
    };
    turned.map(Some).map_err(Error::usage)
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
    let rotation = rotation(args)?;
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
