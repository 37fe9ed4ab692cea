//! `shgen project`: an HDR environment map to an RGB SH probe.

use std::path::PathBuf;
use std::time::Instant;

use crate::Window;
use crate::backends::{Lang, Output};
use crate::bands::Bands;
use crate::emit::{self, DEFAULT_PREFIX};
use crate::environment::{
    self, EngineLayout, EnvironmentMap, LayoutValues, Probe, ProbeForm, Projection, Rotation,
    Source,
};
use crate::error::{Error, Result};
use crate::exact::degree_order;
use crate::gpu::{AdapterChoice, Gpu, TimingSource};
use crate::output::{check_outputs, write_outputs};

use super::{parse_bands, write_stdout};

#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("work").args(["map", "kernel"]).required(true).multiple(true)))]
pub struct Args {
    /// Environment map: Radiance .hdr or OpenEXR, equirectangular (width =
    /// 2·height), a cube strip (+x, −x, +y, −y, +z, −z; 6:1 or 1:6) or a
    /// horizontal cross (4:3).
    map: Option<PathBuf>,
    /// Number of bands N (l = 0..N-1), 1 to 16.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_bands)]
    bands: Bands,
    /// Scales band l by w_l: none, hann[:W], lanczos[:W] or sinc4[:W].
    #[arg(long, allow_hyphen_values = true, default_value = "none", value_parser = Window::parse)]
    window: Window,
    /// Writes the probe as JSON (docs/environment.md, "Probe files").
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// What goes to standard output: the spectrum and error, or the probe's JSON.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Writes the GPU projection kernel at --bands (docs/environment.md, "The projection kernel").
    #[arg(long)]
    kernel: Option<PathBuf>,
    /// The kernel's language: wgsl, glsl, glsl-es, spirv, msl or hlsl.
    #[arg(long, default_value = Lang::Wgsl.name(), requires = "kernel")]
    lang: Lang,
    /// Also projects the map with the kernel on a GPU, and reports its time
    /// and its difference from the CPU's f64 projection.
    #[arg(long, requires = "map")]
    gpu: bool,
    /// Also writes the probe in these forms (a comma list), each made from
    /// the --bands projection: sh, prescaled, l1, l1-prescaled, l2,
    /// l2-prescaled, geomerics, zh3 or zh3-luminance (docs/environment.md, "Probe forms").
    #[arg(long, value_delimiter = ',', requires = "map")]
    form: Vec<ProbeForm>,
    /// Also writes the probe as these engines store it (a comma list):
    /// shgen, filament, threejs, unity or godot (README, "Probes as
    /// engines store them"); the engines' hold up to 3 bands.
    #[arg(long, value_delimiter = ',', requires = "map")]
    layout: Vec<EngineLayout>,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Format {
    Json,
    Table,
}

pub fn run(args: &Args, command_line: String) -> Result<()> {
    let outputs: Vec<&std::path::Path> = [&args.output, &args.kernel]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    check_outputs(&outputs)?;
    if let Some(form) = args.form.iter().find(|f| args.bands.get() < f.min_bands()) {
        return Err(Error::usage(format!(
            "--form {form} needs a projection of {} bands or more, got --bands {}",
            form.min_bands(),
            args.bands
        )));
    }
    // Before the map is read.
    for layout in &args.layout {
        layout
            .check_bands(args.bands.get())
            .map_err(|e| e.context("--layout"))?;
    }
    // Everything is made before anything is written.
    let kernel = args
        .kernel
        .as_ref()
        .map(|_| kernel(args.bands, args.lang, &command_line))
        .transpose()?;
    let mut text = String::new();
    let mut json = None;
    if let Some(path) = &args.map {
        let (probe_text, probe_json) = project_map(args, path)?;
        text = probe_text;
        json = Some(probe_json);
    }
    // Standard output first: a failure there leaves no file behind.
    write_stdout(text.as_bytes())?;
    let mut files: Vec<(PathBuf, &[u8])> = Vec::new();
    if let (Some(path), Some(json)) = (&args.output, &json) {
        files.push((path.clone(), json.as_bytes()));
    }
    if let (Some(path), Some(kernel)) = (&args.kernel, &kernel) {
        files.push((path.clone(), kernel.as_bytes()));
    }
    write_outputs(&files)
}

/// The projection kernel at `bands` in `lang`.
fn kernel(bands: Bands, lang: Lang, command_line: &str) -> Result<Output> {
    let wgsl = environment::kernel_wgsl(bands, DEFAULT_PREFIX, &emit::header(command_line, bands))?;
    super::translate_kernel(&wgsl, lang, "the projection kernel")
}

/// The report (or JSON) for standard output and the probe's JSON.
fn project_map(args: &Args, path: &std::path::Path) -> Result<(String, String)> {
    let started = Instant::now();
    let map = environment::load(path)?;
    let loaded = started.elapsed();
    let projection = Projection {
        bands: args.bands,
        window: args.window,
        rotation: Rotation::IDENTITY,
    };
    let probe = environment::project(&map, &projection);
    environment::check_within_f32(&probe.coefficients, path)?;
    let projected = started.elapsed() - loaded;
    let source = Source {
        file: path.display().to_string(),
        layout: map.layout(),
        width: map.width(),
        height: map.height(),
    };
    let forms = args
        .form
        .iter()
        .map(|form| form.of(args.bands.get(), &probe.coefficients))
        .collect::<Result<Vec<_>>>()?;
    let layouts = args
        .layout
        .iter()
        .map(|&name| {
            let rows = name.encode(&probe.coefficients)?;
            Ok(LayoutValues { name, rows })
        })
        .collect::<Result<Vec<_>>>()?;
    let json = environment::probe_json(&probe, args.window, &source, &forms, &layouts);
    let text = match args.format {
        Format::Json => json.clone(),
        Format::Table => {
            let mut text = table(&probe, &source, args.window, loaded, projected);
            if args.gpu {
                text += &gpu_report(&map, args.bands, &probe)?;
            }
            text
        }
    };
    Ok((text, json))
}

/// The kernel's time on a GPU, and how far its sums are from the CPU's.
fn gpu_report(map: &EnvironmentMap, bands: Bands, probe: &Probe) -> Result<String> {
    const REPEATS: u32 = 5;
    let gpu = Gpu::new(&AdapterChoice::Auto)?;
    let projection = environment::project_on_gpu(&gpu, &[map], bands, REPEATS)?;
    let mut times = projection.times_ms.clone();
    times.sort_by(f64::total_cmp);
    // The window scales the CPU's coefficients; the kernel's are plain.
    let largest = probe
        .coefficients
        .iter()
        .flatten()
        .fold(0.0f64, |m, c| m.max(c.abs()));
    let mut difference = 0.0f64;
    for (i, (g, c)) in projection.coefficients[0]
        .iter()
        .zip(&probe.coefficients)
        .enumerate()
    {
        let weight = probe.window_weights[degree_order(i).0 as usize];
        for ch in 0..3 {
            difference = difference.max((g[ch] * weight - c[ch]).abs());
        }
    }
    Ok(format!(
        "GPU kernel on {}: {:.3} ms a dispatch (median of {REPEATS}, {}); largest |GPU − CPU| {:.2e}, {:.2e} of the largest coefficient\n",
        gpu.adapter_name(),
        times[times.len() / 2],
        match projection.timing_source {
            TimingSource::Timestamps => "GPU timestamps",
            TimingSource::WallClock => "host clock",
        },
        difference,
        difference / largest,
    ))
}

fn table(
    probe: &Probe,
    source: &Source,
    window: Window,
    loaded: std::time::Duration,
    projected: std::time::Duration,
) -> String {
    let layout = serde_json::to_value(source.layout).expect("a layout serialises");
    let mut out = format!(
        "{}: {} {}×{}, read in {:.2} s, projected to {} bands (window {window}) in {:.2} s\n\n",
        source.file,
        layout.as_str().unwrap_or_default(),
        source.width,
        source.height,
        loaded.as_secs_f64(),
        probe.bands.get(),
        projected.as_secs_f64(),
    );
    out += "| band | energy r | energy g | energy b | share of the map's energy |\n|---|---|---|---|---|\n";
    let share = |e: [f64; 3]| (e[0] + e[1] + e[2]) / probe.map_energy.iter().sum::<f64>();
    let mut held = [0.0; 3];
    for (l, e) in probe.energy_per_band.iter().enumerate() {
        out += &format!(
            "| {l} | {:.4e} | {:.4e} | {:.4e} | {:.3e} |\n",
            e[0],
            e[1],
            e[2],
            share(*e)
        );
        for ch in 0..3 {
            held[ch] += e[ch];
        }
    }
    let rest = [0, 1, 2].map(|ch| (probe.map_energy[ch] - held[ch]).max(0.0));
    out += &format!(
        "| ≥ {} | {:.4e} | {:.4e} | {:.4e} | {:.3e} |\n\n",
        probe.bands.get(),
        rest[0],
        rest[1],
        rest[2],
        share(rest)
    );
    out += &format!(
        "RMSE of the reconstruction against the map (r, g, b): {:.4e} {:.4e} {:.4e}\n",
        probe.rmse[0], probe.rmse[1], probe.rmse[2]
    );
    out
}
