//! `shgen ops`: arithmetic operations of each method per band count.

use std::io::Write;
use std::path::PathBuf;

use crate::brackets::MAX_BANDS;
use crate::report::ops;

use super::{Failure, MethodSelection, write_output};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// The paper's Fig. 2: band counts down, methods across, with the anchors.
    Table,
    /// One row per method and band count.
    Csv,
    /// An array of {method, bands, mul, add, fma, total}.
    Json,
}

/// Band counts, in increasing order without repeats.
#[derive(Clone, Debug)]
struct BandList(Vec<u32>);

/// Parses `N`, `A..=B` or `A..B`, or a comma-separated list of them, within 1..=MAX_BANDS.
fn parse_band_list(text: &str) -> Result<BandList, String> {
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

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Band counts: N, A..=B, A..B or a comma list of them, within 1..=16.
    /// Each method is counted at the band counts it supports.
    #[arg(long, value_parser = parse_band_list, default_value = "1..=9")]
    bands: BandList,
    /// Methods to count; `all` takes every method.
    #[arg(long, value_parser = MethodSelection::parse, value_delimiter = ',', default_value = "all")]
    method: Vec<MethodSelection>,
    /// Output format on standard output.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Also plot total operations against band count (log scale) into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Count the code generated with a·b + c fused into fma.
    #[arg(long)]
    fma: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    // Every method supports one band, so this is the whole selection.
    let methods = MethodSelection::resolve(&args.method, 1)?;
    let rows = ops::count(&methods, &args.bands.0, args.fma)
        .map_err(|e| Failure::other(format!("internal error: {e}")))?;
    if rows.is_empty() {
        return Err(Failure::usage(
            "no selected method supports the selected band counts",
        ));
    }
    if let Some(path) = &args.svg {
        let svg = ops::svg(&rows).map_err(|e| Failure::other(e.0))?;
        write_output(path, svg.as_bytes())?;
    }
    let text = match args.format {
        Format::Table => ops::table(&rows),
        Format::Csv => ops::csv(&rows),
        Format::Json => ops::json(&rows),
    };
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|e| Failure::other(format!("cannot write to stdout: {e}")))
}
