//! `shgen validate`: every generated function on the GPU against the f64 reference.

use std::path::PathBuf;
use std::time::Instant;

use crate::brackets::ZonalKernel;
use crate::error::{Error, Result};
use crate::generate::Contents;
use crate::gpu::AdapterChoice;
use crate::ir::Name;
use crate::methods::TRIPLE_MAX_BANDS;
use crate::methods::paths::{Path, Shading};
use crate::output::{check_outputs, write_outputs};
use crate::validate::{self, BandTime, FunctionReport, Report, Subject, TABLE_HEADER, table_line};

use super::{
    BandList, MethodSelection, TripleProducts, parse_band_list, parse_triple_products, write_stdout,
};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Band counts: N, A..=B, A..B or a comma list of them, within 1..=16.
    #[arg(long, value_parser = parse_band_list, default_value = "1..=9")]
    bands: BandList,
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
    /// with their default methods, at the band counts each supports.
    #[arg(long, value_parser = parse_path, value_delimiter = ',')]
    path: Vec<Vec<Path>>,
    /// Also validate the products by these zonal functions (see `emit --zonal`).
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',', value_parser = ZonalKernel::parse)]
    zonal: Vec<ZonalKernel>,
    /// Also validate the triple product by these algorithms (`all`, or a
    /// list of gaunt, factored, rings) against the Gaunt reference, at the
    /// band counts up to 9.
    #[arg(long, value_parser = parse_triple_products)]
    triple: Option<TripleProducts>,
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

/// One line of the table on stdout. A closed pipe (`| head`) is no failure:
/// validation goes on, and the JSON, the report and the exit code still come.
fn say(line: &str) {
    let _ = write_stdout(format!("{line}\n").as_bytes());
}

/// Mesa's switch for lavapipe's LLVM passes, read when the first device is made.
const LAVAPIPE_PERF: &str = "GALLIVM_PERF";

pub fn run(args: &Args) -> Result<()> {
    let outputs: Vec<&std::path::Path> = [&args.json, &args.report]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    check_outputs(&outputs)?;
    let start = Instant::now();
    // Validation needs the kernels' results, not their speed: lavapipe skips
    // LLVM's optimisation passes unless the user set the variable. The
    // results are the same bit for bit (tests/validate.rs), and the cold run
    // over bands 1..9 takes a third of the time.
    // SAFETY: nothing has started another thread yet.
    unsafe { super::set_unless_set(LAVAPIPE_PERF, "nopt") };
    let choice = match &args.adapter {
        Some(name) => AdapterChoice::Named(name.clone()),
        None => AdapterChoice::Auto,
    };
    // Every request is checked before the first device opens.
    let plan = args
        .bands
        .0
        .iter()
        .map(|&bands| {
            let methods = MethodSelection::resolve(&args.method, bands.get());
            let paths: Vec<Shading> = args
                .path
                .iter()
                .flatten()
                .filter(|p| p.supports(bands))
                .map(|&p| Shading::new(bands, p, None, p.default_terms()))
                .collect::<Result<_>>()?;
            let library = Contents::library_with_zonal(bands, &methods, &args.zonal)?;
            Ok((bands, library, paths))
        })
        .collect::<Result<Vec<_>>>()?;
    let gpus = validate::open_devices(&choice)?;
    let adapter = gpus[0].adapter_name();
    say(&format!("adapter: {adapter}"));
    say(TABLE_HEADER);
    // Validates `subject`; `suffix` tags its lines and its function names.
    let run = |subject: &Subject, suffix: &str| -> Result<Vec<FunctionReport>> {
        let mut reports = validate::validate(&gpus, subject, &|r| {
            say(&format!("{}{suffix}", table_line(r)))
        })?;
        for r in &mut reports {
            r.function.push_str(suffix);
        }
        Ok(reports)
    };
    let mut functions = Vec::new();
    let mut band_seconds = Vec::new();
    for (bands, library, paths) in plan {
        let band_start = Instant::now();
        let library = Subject::new(library);
        // The zonal helpers come with eq11-rot's light functions; else alone.
        let has_zonal = library.tested.function(Name::CapZh).is_some();
        functions.extend(run(&library, "")?);
        if !has_zonal {
            functions.extend(run(&Subject::zonal(bands), " [zonal]")?);
        }
        for shading in paths {
            let name = format!(" [{}]", shading.path().name());
            functions.extend(run(&Subject::new(Contents::Path(shading)), &name)?);
        }
        let algorithms = args.triple.as_ref().map_or(&[][..], |t| t.0.as_slice());
        for &algorithm in algorithms
            .iter()
            .filter(|_| bands.get() <= TRIPLE_MAX_BANDS)
        {
            let subject = Subject::triple(bands, algorithm);
            functions.extend(run(&subject, &validate::triple_suffix(algorithm))?);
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
    say(&format!(
        "time: {:.1} s ({})",
        report.seconds,
        timings.join(", ")
    ));
    // Both files or neither.
    let json = serde_json::to_string_pretty(&report).expect("report serialises") + "\n";
    let markdown = report.markdown();
    let mut files: Vec<(PathBuf, &[u8])> = Vec::new();
    if let Some(path) = &args.json {
        files.push((path.clone(), json.as_bytes()));
    }
    if let Some(path) = &args.report {
        files.push((path.clone(), markdown.as_bytes()));
    }
    write_outputs(&files)?;
    if failed == 0 {
        say(&format!("all {} functions pass", report.functions.len()));
        Ok(())
    } else {
        Err(Error::device(format!(
            "{failed} of {} functions FAIL",
            report.functions.len()
        )))
    }
}
