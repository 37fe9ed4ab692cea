//! `shgen ops`: arithmetic operations of each method per band count.

use std::path::PathBuf;

use crate::report::ops;

use crate::brackets::ZonalKernel;
use crate::error::{Error, Result};
use crate::methods;

use crate::output::{check_outputs, write_output};

use super::{
    BandList, MethodSelection, TripleProducts, parse_band_list, parse_triple_products, write_stdout,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// The paper's Fig. 2: band counts down, methods across, with the anchors.
    Table,
    /// One row per method and band count.
    Csv,
    /// An array of {method, bands, mul, add, fma, div, total, fused}.
    Json,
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
    /// Count the products by these zonal functions instead (see `emit
    /// --zonal`), beside eq11 and the triple product; table, csv or json.
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',', value_parser = ZonalKernel::parse, conflicts_with = "svg")]
    zonal: Vec<ZonalKernel>,
    /// Count the triple product instead, by these algorithms (`all`, or a
    /// list of gaunt, factored, rings), beside Snyder's published counts.
    #[arg(long, value_parser = parse_triple_products, conflicts_with_all = ["svg", "zonal"])]
    triple: Option<TripleProducts>,
    /// Count `rotate_matrix` instead, beside Euler angles then zxzxz and a
    /// dense block-diagonal matrix.
    #[arg(long, conflicts_with_all = ["svg", "zonal", "triple"])]
    rotation: bool,
}

pub fn run(args: &Args) -> Result<()> {
    if let Some(path) = &args.svg {
        check_outputs(&[path])?;
    }
    if let Some(TripleProducts(algorithms)) = &args.triple {
        let rows = ops::triple_count(algorithms, &args.bands.0, args.fma)?;
        if rows.is_empty() {
            return Err(Error::usage(format!(
                "the triple product is generated for 1 to {} bands",
                methods::TRIPLE_MAX_BANDS
            )));
        }
        return write_products(args.format, &rows, ops::triple_table);
    }
    if args.rotation {
        let rows = ops::rotation_count(&args.bands.0, args.fma)?;
        return write_products(args.format, &rows, ops::rotation_table);
    }
    if !args.zonal.is_empty() {
        let rows = ops::zonal_count(&args.zonal, &args.bands.0, args.fma)?;
        return write_products(args.format, &rows, ops::zonal_table);
    }
    // Every method supports one band, so this is the whole selection.
    let methods = MethodSelection::resolve(&args.method, 1);
    let rows = ops::count(&methods, &args.bands.0, args.fma)?;
    if rows.is_empty() {
        return Err(Error::usage(
            "no selected method supports the selected band counts",
        ));
    }
    let text = match args.format {
        Format::Table => ops::table(&rows),
        Format::Csv => ops::csv(&rows),
        Format::Json => ops::json(&rows),
    };
    // The plot is made before, and written after, standard output: a
    // failure on either leaves no plot behind.
    let svg = args.svg.as_ref().map(|_| ops::svg(&rows)).transpose()?;
    write_stdout(text.as_bytes())?;
    match (&args.svg, svg) {
        (Some(path), Some(svg)) => write_output(path, svg.as_bytes()),
        _ => Ok(()),
    }
}

fn write_products(
    format: Format,
    rows: &[ops::ProductRow],
    table: fn(&[ops::ProductRow]) -> String,
) -> Result<()> {
    let text = match format {
        Format::Table => table(rows),
        Format::Csv => ops::product_csv(rows),
        Format::Json => ops::product_json(rows),
    };
    write_stdout(text.as_bytes())
}
