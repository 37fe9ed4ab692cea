//! `shgen validate`: every generated function on the GPU against the f64 reference.

use std::path::PathBuf;
use std::time::Instant;

use crate::brackets::MAX_BANDS;
use crate::gpu::AdapterChoice;
use crate::methods::paths::Path;
use crate::validate::{self, BandTime, Report, Subject, TABLE_HEADER, table_line};

use super::{Failure, MethodSelection, parse_bands, write_output};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Band counts: `N`, `A..B` (B excluded) or `A..=B`, within 1 to 16.
    #[arg(long, value_parser = parse_band_range, default_value = "1..=9")]
    bands: BandRange,
    /// Methods; `all` takes, at each band count, every method that supports it.
    #[arg(long, value_parser = MethodSelection::parse, value_delimiter = ',', default_value = "all")]
    method: Vec<MethodSelection>,
    /// The adapter whose name contains this text (ignoring case); the best one when absent.
    #[arg(long)]
    adapter: Option<String>,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Also write a markdown table of the errors to this file.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Also validate the `shade` function of these Fig. 3 paths (or `all`)
    /// with their default methods, from 2 bands up (irradiance: 3 only).
    #[arg(long, value_parser = parse_path, value_delimiter = ',')]
    path: Vec<Vec<Path>>,
}

fn parse_path(text: &str) -> Result<Vec<Path>, String> {
    if text == "all" {
        return Ok(Path::ALL.to_vec());
    }
    Path::ALL
        .into_iter()
        .find(|p| p.name() == text)
        .map(|p| vec![p])
        .ok_or_else(|| {
            let names: Vec<&str> = Path::ALL.iter().map(|p| p.name()).collect();
            format!("unknown path '{text}': expected all, {}", names.join(", "))
        })
}

/// Band counts from `first` to `last`, both included.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BandRange {
    first: u32,
    last: u32,
}

/// Parses `N`, `A..B` or `A..=B` into band counts within 1..=16.
fn parse_band_range(text: &str) -> Result<BandRange, String> {
    let endpoint = |s: &str| parse_bands(s.trim(), MAX_BANDS);
    let (first, last) = if let Some((a, b)) = text.split_once("..=") {
        (endpoint(a)?, endpoint(b)?)
    } else if let Some((a, b)) = text.split_once("..") {
        let end = b
            .trim()
            .parse::<u32>()
            .map_err(|_| format!("bands range end must be a whole number, got '{b}'"))?;
        (endpoint(a)?, endpoint(&end.saturating_sub(1).to_string())?)
    } else {
        let n = endpoint(text)?;
        (n, n)
    };
    if first > last {
        return Err(format!("bands range '{text}' is empty"));
    }
    Ok(BandRange { first, last })
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let start = Instant::now();
    let choice = match &args.adapter {
        Some(name) => AdapterChoice::Named(name.clone()),
        None => AdapterChoice::Auto,
    };
    let fail = |e: validate::ValidateError| Failure {
        code: e.exit_code(),
        message: e.to_string(),
    };
    let plan = (args.bands.first..=args.bands.last)
        .map(|bands| Ok((bands, MethodSelection::resolve(&args.method, bands)?)))
        .collect::<Result<Vec<_>, Failure>>()?;
    let gpus = validate::open_devices(&choice).map_err(|e| fail(e.into()))?;
    let adapter = gpus[0].adapter_name();
    println!("adapter: {adapter}");
    println!("{TABLE_HEADER}");
    let mut functions = Vec::new();
    let mut band_seconds = Vec::new();
    for (bands, methods) in plan {
        let band_start = Instant::now();
        let subject = Subject::new(bands, &methods).map_err(fail)?;
        let reports = validate::validate(&gpus, &subject, &|r| println!("{}", table_line(r)))
            .map_err(fail)?;
        functions.extend(reports);
        let paths = args.path.iter().flatten().filter(|p| match p {
            Path::Irradiance => bands == 3,
            _ => bands >= 2,
        });
        for &path in paths {
            let subject = Subject::for_path(bands, path).map_err(fail)?;
            let mut reports = validate::validate(&gpus, &subject, &|r| {
                println!("{} [{}]", table_line(r), path.name())
            })
            .map_err(fail)?;
            for r in &mut reports {
                r.function = format!("{} [{}]", r.function, path.name());
            }
            functions.extend(reports);
        }
        band_seconds.push(BandTime {
            bands,
            seconds: band_start.elapsed().as_secs_f64(),
        });
    }
    let failed = functions.iter().filter(|r| !r.pass).count();
    let report = Report {
        adapter,
        pass: failed == 0,
        functions,
        band_seconds,
        seconds: start.elapsed().as_secs_f64(),
    };
    let timings: Vec<String> = report
        .band_seconds
        .iter()
        .map(|b| format!("{}: {:.1} s", b.bands, b.seconds))
        .collect();
    println!("time: {:.1} s ({})", report.seconds, timings.join(", "));
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report).expect("report serialises") + "\n";
        write_output(path, json.as_bytes())?;
    }
    if let Some(path) = &args.report {
        write_output(path, report.markdown().as_bytes())?;
    }
    if failed == 0 {
        println!("all {} functions pass", report.functions.len());
        Ok(())
    } else {
        Err(Failure::other(format!(
            "{failed} of {} functions FAIL",
            report.functions.len()
        )))
    }
}
