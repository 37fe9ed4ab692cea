//! `shgen bench`: time and error of every method on the built-in scene.

use std::io::IsTerminal;
use std::path::PathBuf;

use crate::bench::{self, Options, Series, TableScene};
use crate::brackets::Window;
use crate::error::Result;
use crate::gpu::AdapterChoice;
use crate::methods::TripleProduct;

use super::{BandList, MethodSelection, parse_band_list, parse_family, write_stdout};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Band counts to run: a comma list of counts and ranges (`3,5,7,9`, `2..=9`).
    #[arg(long, default_value = "3,5,7,9", value_parser = parse_band_list)]
    bands: BandList,
    /// Series: all, a method (shaded per colour channel), irrmap (Eq. 5 specular with the
    /// 3-band irradiance map for diffuse), lights (the RGB light-list functions), or
    /// fitted-ggx (Eq. 11 with SHforHLSL's fitted GGX lobe, in the ggx scenes at 2 and 3 bands).
    #[arg(long, value_delimiter = ',', default_value = "all", value_parser = parse_series)]
    methods: Vec<Vec<Series>>,
    /// Image width in pixels (the paper: 1920).
    #[arg(long, default_value_t = bench::DEFAULT_WIDTH)]
    width: u32,
    /// Image height in pixels (the paper: 968).
    #[arg(long, default_value_t = bench::DEFAULT_HEIGHT)]
    height: u32,
    /// Output folder; the reference is cached there.
    #[arg(long, default_value = bench::DEFAULT_OUT)]
    out: PathBuf,
    /// Use the adapter whose name contains this text.
    #[arg(long)]
    adapter: Option<String>,
    /// Seed of the reference's jitter.
    #[arg(long, default_value_t = bench::DEFAULT_SEED)]
    seed: u32,
    /// Also render the reference with this seed and report its distance to the first.
    #[arg(long)]
    check_seed: Option<u32>,
    /// Measure each RMSE against this many references (seeds `--seed`,
    /// `--seed` + 1, …): their spread gives each RMSE's and each gap's
    /// uncertainty.
    #[arg(long, default_value_t = bench::DEFAULT_REFERENCES)]
    references: u32,
    /// The built-in scenes to render, each a column of Table 1: mixed
    /// (Fig. 1a), diffuse (1b), glossy (1c), horizon (lights straddling it),
    /// and ggx-0.2 and ggx-0.5 (mixed's lights on GGX of that α).
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_values_t = TableScene::ALL,
        conflicts_with = "scene"
    )]
    scenes: Vec<TableScene>,
    /// A `shgen scene` file whose spherical lights and BRDF replace the built-in ones.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// The triple product of the eq5 and irrmap series (see `emit --triple`);
    /// by default, the fewest operations at each band count.
    #[arg(long, value_enum)]
    triple: Option<TripleProduct>,
    /// Windows against ringing (see `emit --window`), a comma list: each
    /// renders the eq11 series again, and the Fig. 5 case, under it.
    /// `none` renders no window.
    #[arg(long, value_delimiter = ',', value_parser = Window::parse, default_value = bench::DEFAULT_WINDOWS)]
    window: Vec<Window>,
    /// AMD families whose compiler (ACO on RADV's null device, as `shgen
    /// isa`) reports each series' kernel beside its time; `none` for none.
    #[arg(long, value_delimiter = ',', default_value = "navi21,gfx1100", value_parser = parse_compile_for)]
    compile_for: Vec<String>,
    /// The most seconds to time one shading pass while its runs spread by more than 3% (at least 5 runs are timed; each dispatch repeats the shading up to 20 ms, or a fifth of this limit)
    #[arg(long, default_value_t = bench::DEFAULT_TIME_LIMIT.as_secs_f64(), value_parser = parse_seconds)]
    time_limit: f64,
    /// Compare this run with the earlier run in this folder (its results.json): per scene, the
    /// paired ratios and their two series' times, each resolved or not beyond both runs' intervals.
    #[arg(long, value_name = "EARLIER_OUT")]
    compare: Option<PathBuf>,
    /// With --compare, compare two finished runs instead of running: this folder's
    /// results.json against --compare's. Prints the comparison and writes nothing.
    #[arg(long, value_name = "LATER_OUT", requires = "compare")]
    against: Option<PathBuf>,
    /// Make one series slower on purpose, SERIES=FACTOR (`eq11=1.3`): each timed shading
    /// shades its samples FACTOR times, as a regression would, to check what --compare resolves.
    #[arg(long, value_parser = parse_slow_down)]
    slow_down: Option<bench::SlowDown>,
    /// The machine's history of runs, a JSON Lines file the run reads and joins: how far the
    /// paired figures moved between its runs widens their intervals. `none` for none; by
    /// default `shgen/bench-history.jsonl` in the user's cache folder.
    #[arg(long, value_name = "FILE")]
    history: Option<PathBuf>,
}

fn parse_slow_down(text: &str) -> Result<bench::SlowDown, String> {
    let (series, factor) = text
        .split_once('=')
        .ok_or_else(|| format!("expected SERIES=FACTOR, as eq11=1.3, got '{text}'"))?;
    let series = match parse_series(series)?.as_slice() {
        [one] => *one,
        _ => return Err(format!("'{series}': one series, not all")),
    };
    match factor.parse::<f64>() {
        Ok(factor) if (1.0..=bench::MAX_SLOW_DOWN).contains(&factor) => {
            Ok(bench::SlowDown { series, factor })
        }
        _ => Err(format!(
            "expected a factor from 1 to {}, got '{factor}'",
            bench::MAX_SLOW_DOWN
        )),
    }
}

/// `none` or an AMD family, as `--family` takes it.
fn parse_compile_for(text: &str) -> Result<String, String> {
    match text {
        "none" => Ok(text.to_string()),
        _ => parse_family(text).map_err(|e| e + ", or none"),
    }
}

fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(seconds) if seconds.is_finite() && (0.0..=3600.0).contains(&seconds) => Ok(seconds),
        _ => Err(format!("expected seconds from 0 to 3600, got '{text}'")),
    }
}

fn parse_series(text: &str) -> Result<Vec<Series>, String> {
    match text {
        "irrmap" => return Ok(vec![Series::TRADITIONAL]),
        "lights" => return Ok(vec![Series::Lights]),
        "fitted-ggx" => return Ok(vec![Series::FittedGgx]),
        _ => {}
    }
    match MethodSelection::parse(text).map_err(|e| e + ", irrmap, lights, fitted-ggx")? {
        MethodSelection::All => Ok(Series::all()),
        MethodSelection::One(method) => Ok(vec![Series::product(method)]),
    }
}

/// lavapipe's threads where the user has not set them: on one thread a pass
/// times its own work, where on every core it also times whether the host
/// lets the second thread share the dispatch (docs/bench.md, "One thread").
const LAVAPIPE_THREADS: &str = "1";

pub fn run(args: &Args) -> Result<()> {
    if let (Some(earlier), Some(later)) = (&args.compare, &args.against) {
        let earlier = bench::Figures::read(earlier, "--compare")?;
        let later = bench::Figures::read(later, "--against")?;
        let comparison = bench::compare(&earlier, &later);
        return write_stdout(
            bench::comparison_markdown(&comparison)
                .trim_start()
                .as_bytes(),
        );
    }
    // SAFETY: the command line has started no other thread yet; the driver
    // reads the variable when the run opens its device.
    unsafe { super::set_unless_set(bench::LP_NUM_THREADS, LAVAPIPE_THREADS) };
    let mut series: Vec<Series> = Vec::new();
    for s in args.methods.iter().flatten() {
        if !series.contains(s) {
            series.push(*s);
        }
    }
    let bands = args.bands.0.clone();
    let scenes = match &args.scene {
        Some(path) => vec![bench::Scene::from_description(&crate::scene::load(path)?)?],
        None => args.scenes.iter().map(|s| s.scene()).collect(),
    };
    let options = Options {
        bands,
        series,
        width: args.width,
        height: args.height,
        out: args.out.clone(),
        adapter: match &args.adapter {
            Some(name) => AdapterChoice::Named(name.clone()),
            None => AdapterChoice::Auto,
        },
        seed: args.seed,
        check_seed: args.check_seed,
        references: args.references,
        progress: std::io::stdout().is_terminal(),
        scenes,
        triple: args.triple,
        windows: args.window.clone(),
        time_limit: std::time::Duration::from_secs_f64(args.time_limit),
        compile_for: args
            .compile_for
            .iter()
            .filter(|f| f.as_str() != "none")
            .cloned()
            .collect(),
        slow_down: args.slow_down,
        compare: args.compare.clone(),
        history: match &args.history {
            Some(path) if path.as_os_str() == "none" => None,
            Some(path) => Some(path.clone()),
            None => bench::default_history(),
        },
    };
    let run = bench::run(&options)?;
    // Standard output first: if it fails, no file is written.
    write_stdout(bench::markdown(&run.results).as_bytes())?;
    run.write(&options.out)
}
