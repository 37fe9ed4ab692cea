//! `shgen coeffs`: the non-zero entries of a bracket, exact and as f64.

use std::collections::HashMap;

use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::{self, Bracket, ZonalKernel};
use crate::error::{Error, Result};
use crate::exact::Radical;

use super::{parse_bands, write_stdout};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which bracket to list.
    #[arg(long, value_enum)]
    bracket: Bracket,
    /// Number of bands N (l = 0..N-1), 1 to 16.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_bands)]
    bands: Bands,
    /// With `--bracket zonal` or `zonal-coefficients`, the zonal function f(z) about +z: `cos`,
    /// `cos-pow:K`, `phong:S`, `cap:C`, `cos-cap:C` (C rational: `1/2`,
    /// `0.25`), `hg:G` (Henyey–Greenstein, g rational in (−1, 1)),
    /// `cornette-shanks:G`, `wrap:W` (W rational in [0, 1]), `ggx:ALPHA`
    /// (α rational in (0, 1]), `schlick:K` (k rational in (−1, 1)) or
    /// `zh:FILE` (a JSON array of zonal coefficients f_l). ggx's and
    /// schlick's f_l come from quadrature in f64: `zonal-coefficients`
    /// gives each one's error estimate.
    #[arg(long, allow_hyphen_values = true, value_parser = ZonalKernel::parse)]
    zonal: Option<ZonalKernel>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Format {
    Json,
    Table,
}

#[derive(Serialize)]
struct Listing {
    bracket: Bracket,
    #[serde(skip_serializing_if = "Option::is_none")]
    zonal: Option<String>,
    bands: Bands,
    entries: Vec<Row>,
}

#[derive(Serialize)]
struct Row {
    #[serde(skip_serializing_if = "Option::is_none")]
    i: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    j: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    k: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    l: Option<usize>,
    exact: String,
    value: f64,
    /// A quadrature's error estimate (`ggx`, `schlick`).
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<f64>,
}

pub fn run(args: &Args) -> Result<()> {
    let entries =
        brackets::entries(args.bracket, args.bands.get(), args.zonal).map_err(Error::usage)?;
    // The zonal coefficients of a lobe by quadrature carry its error.
    let errors = match (args.bracket, args.zonal) {
        (
            Bracket::ZonalCoefficients,
            Some(kernel @ (ZonalKernel::Ggx(_) | ZonalKernel::Schlick(_))),
        ) => kernel.numeric().map(|n| n.errors),
        _ => None,
    };
    // Symmetric brackets repeat each value up to six times: round it once.
    let mut printed: HashMap<&Radical, (String, f64)> = HashMap::new();
    let rows: Vec<Row> = entries
        .iter()
        .map(|e| {
            let index = |name: &str| e.indices.iter().find(|(n, _)| *n == name).map(|&(_, v)| v);
            let (exact, value) = printed
                .entry(&e.value)
                .or_insert_with(|| (e.value.to_string(), e.value.to_f64()))
                .clone();
            Row {
                i: index("i"),
                j: index("j"),
                k: index("k"),
                l: index("l"),
                exact,
                value,
                error: errors.as_ref().zip(index("l")).map(|(errors, l)| errors[l]),
            }
        })
        .collect();
    let text = match args.format {
        Format::Json => {
            let listing = Listing {
                bracket: args.bracket,
                zonal: args.zonal.map(|kernel| kernel.to_string()),
                bands: args.bands,
                entries: rows,
            };
            serde_json::to_string_pretty(&listing).expect("listing serialises") + "\n"
        }
        Format::Table => table(&entries, &rows),
    };
    write_stdout(text.as_bytes())
}

fn table(entries: &[brackets::Entry], rows: &[Row]) -> String {
    let names: Vec<&str> = entries
        .first()
        .map(|e| e.indices.iter().map(|(n, _)| *n).collect())
        .unwrap_or_default();
    let exact_width = rows.iter().map(|r| r.exact.len()).max().unwrap_or(5).max(5);
    let mut out = String::new();
    for name in &names {
        out += &format!("{name:>4} ");
    }
    let with_errors = rows.iter().any(|r| r.error.is_some());
    out += &format!(" {:<exact_width$}  value", "exact");
    out += if with_errors {
        "                    error\n"
    } else {
        "\n"
    };
    for (entry, row) in entries.iter().zip(rows) {
        for (_, v) in &entry.indices {
            out += &format!("{v:>4} ");
        }
        out += &format!(" {:<exact_width$}  {:e}", row.exact, row.value);
        out += &match row.error {
            Some(error) => format!("  {error:.1e}\n"),
            None => "\n".to_string(),
        };
    }
    out
}
