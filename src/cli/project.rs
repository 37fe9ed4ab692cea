//! `shgen project`: an HDR environment map to an RGB SH probe.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::Window;
use crate::backends::{self, Lang, Output};
use crate::bands::Bands;
use crate::emit::{self, DEFAULT_PREFIX};
use crate::environment::{
    self, Bounds, Deringing, EncodedValues, Encoding, EncodingError, EngineLayout, EnvironmentMap,
    GridBinding, LayoutValues, Probe, ProbeForm, Projection, Rotation, Source, Target,
    WindowChoice, parse_dimensions,
};
use crate::error::{Error, Result};
use crate::exact::degree_order;
use crate::gpu::{AdapterChoice, Gpu, TimingSource};
use crate::output::{check_outputs, write_outputs};

use super::{parse_bands, write_stdout};

#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("work").args(["maps", "kernel", "sampler"]).required(true).multiple(true)))]
pub struct Args {
    /// Environment maps: Radiance .hdr or OpenEXR, equirectangular (width =
    /// 2·height), a cube strip (+x, −x, +y, −y, +z, −z; 6:1 or 1:6) or a
    /// horizontal cross (4:3). More than one, or a folder of them (its
    /// .hdr and .exr files by name), make a grid (--grid).
    pub(super) maps: Vec<PathBuf>,
    /// Number of bands N (l = 0..N-1), 1 to 16.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_bands)]
    pub(super) bands: Bands,
    /// Scales band l by w_l: none, hann[:W], lanczos[:W] or sinc4[:W]; or
    /// auto[:radiance|irradiance][:hann|lanczos|sinc4], the largest cutoff
    /// (sinc4 by default) whose probe's irradiance (or radiance) is proven
    /// ≥ 0 over the sphere; or constrained[:radiance|irradiance], Sloan's
    /// least-squares change of the coefficients under that constraint
    /// (docs/environment.md, "De-ringing").
    #[arg(long, allow_hyphen_values = true, default_value = "none", value_parser = WindowChoice::parse)]
    pub(super) window: WindowChoice,
    /// Writes the probe as JSON (docs/environment.md, "Probe files"), or
    /// the grid file with --grid.
    #[arg(short, long)]
    pub(super) output: Option<PathBuf>,
    /// Writes the probe's irradiance over the sphere, its window applied, as
    /// an equirectangular 512×256 PNG laid out as the maps are read, red
    /// where a channel is below 0; the radiance with auto:radiance or
    /// constrained:radiance.
    #[arg(long)]
    pub(super) preview: Option<PathBuf>,
    /// What goes to standard output: the spectrum and error, or the probe's JSON.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub(super) format: Format,
    /// Writes the GPU projection kernel at --bands (docs/environment.md, "The projection kernel").
    #[arg(long)]
    pub(super) kernel: Option<PathBuf>,
    /// Writes the grid sampler at --bands for one --encoding
    /// (docs/environment.md, "Probe grids"): sh_decode_probe and
    /// sh_probe_grid_sample.
    #[arg(long)]
    pub(super) sampler: Option<PathBuf>,
    /// The sampler's grid buffer binding, GROUP,BINDING; its batch kernel
    /// takes the next two.
    #[arg(long, default_value = "0,0", value_parser = GridBinding::parse, requires = "sampler")]
    pub(super) grid_binding: GridBinding,
    /// The language of --kernel and --sampler: wgsl, glsl, glsl-es, spirv, msl or hlsl.
    #[arg(long, default_value = Lang::Wgsl.name())]
    pub(super) lang: Lang,
    /// Also projects the map with the kernel on a GPU, and reports its time
    /// and its difference from the CPU's f64 projection; a grid's probes
    /// are then the GPU's, one dispatch per batch of maps.
    #[arg(long, requires = "maps")]
    pub(super) gpu: bool,
    /// Also writes the probe in these forms (a comma list), each made from
    /// the --bands projection: sh, prescaled, l1, l1-prescaled, l2,
    /// l2-prescaled, geomerics, zh3 or zh3-luminance (docs/environment.md, "Probe forms").
    #[arg(long, value_delimiter = ',', requires = "maps")]
    pub(super) form: Vec<ProbeForm>,
    /// Also writes the probe as these engines store it (a comma list):
    /// shgen, filament, threejs, unity or godot (README, "Probes as
    /// engines store them"); the engines' hold up to 3 bands.
    #[arg(long, value_delimiter = ',', requires = "maps")]
    pub(super) layout: Vec<EngineLayout>,
    /// Encodes the probe in these (a comma list), and reports the error each
    /// adds to the irradiance: f32, f16, ratio-unorm8, ratio-f16,
    /// shared-exponent or luma-chroma (docs/environment.md, "Encodings").
    /// A grid and a sampler take one; f32 when none is given.
    #[arg(long, value_delimiter = ',')]
    pub(super) encoding: Vec<Encoding>,
    /// The maps make a grid of NXxNYxNZ probes, in the order given, x fastest.
    #[arg(long, value_parser = parse_dimensions, requires = "bounds")]
    pub(super) grid: Option<[u32; 3]>,
    /// The grid's box, X,Y,Z:X,Y,Z: probe (0, 0, 0) at the first corner, the
    /// last probe at the second.
    #[arg(long, value_parser = Bounds::parse, requires = "grid")]
    pub(super) bounds: Option<Bounds>,
    /// A JSON array of one validity weight per probe of the grid (0 drops
    /// a probe, for one inside a wall).
    #[arg(long, requires = "grid")]
    pub(super) validity: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(super) enum Format {
    Json,
    Table,
}

pub fn run(args: &Args, command_line: String) -> Result<()> {
    let outputs: Vec<&Path> = [&args.output, &args.kernel, &args.sampler, &args.preview]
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
    // Before the maps are read.
    for layout in &args.layout {
        layout
            .check_bands(args.bands.get())
            .map_err(|e| e.context("--layout"))?;
    }
    let maps = super::grid::expand_maps(&args.maps)?;
    if args.grid.is_some() || maps.len() > 1 {
        super::grid::check_grid_args(args, maps.len())?;
    }
    if args.preview.is_some() && maps.is_empty() {
        return Err(Error::usage("--preview draws a map's probe: give the map"));
    }
    // Everything is made before anything is written.
    let kernel = args
        .kernel
        .as_ref()
        .map(|_| kernel(args.bands, args.lang, &command_line))
        .transpose()?;
    let sampler = args
        .sampler
        .as_ref()
        .map(|_| sampler(args, &command_line))
        .transpose()?;
    let (text, json, preview) = match (args.grid, maps.as_slice()) {
        (Some(dimensions), _) => {
            let (text, json) = super::grid::project_grid(args, dimensions, &maps)?;
            (text, Some(json), None)
        }
        (None, [path]) => {
            let (text, json, preview) = project_map(args, path)?;
            (text, Some(json), preview)
        }
        _ => (String::new(), None, None),
    };
    // Standard output first: a failure there leaves no file behind.
    write_stdout(text.as_bytes())?;
    let mut files: Vec<(PathBuf, &[u8])> = Vec::new();
    if let (Some(path), Some(json)) = (&args.output, &json) {
        files.push((path.clone(), json.as_bytes()));
    }
    for (path, output) in [(&args.kernel, &kernel), (&args.sampler, &sampler)] {
        if let (Some(path), Some(output)) = (path, output) {
            files.push((path.clone(), output.as_bytes()));
        }
    }
    if let (Some(path), Some(preview)) = (&args.preview, &preview) {
        files.push((path.clone(), preview));
    }
    write_outputs(&files)
}

/// The one encoding a grid or a sampler takes: f32 when none is given.
pub(super) fn sole_encoding(args: &Args) -> Result<Encoding> {
    match args.encoding.as_slice() {
        [] => Ok(Encoding::F32),
        [one] => Ok(*one),
        _ => Err(Error::usage(
            "a grid or a sampler takes one --encoding, got a list",
        )),
    }
}

/// The projection kernel at `bands` in `lang`.
fn kernel(bands: Bands, lang: Lang, command_line: &str) -> Result<Output> {
    let wgsl = environment::kernel_wgsl(bands, DEFAULT_PREFIX, &emit::header(command_line, bands))?;
    super::translate_kernel(&wgsl, lang, "the projection kernel")
}

/// The grid sampler at `--bands` in `--lang`: GLSL as an include of its
/// functions and the grid buffer, the other languages with the batch kernel.
fn sampler(args: &Args, command_line: &str) -> Result<Output> {
    let encoding = sole_encoding(args)?;
    let wgsl = environment::sampler_wgsl(
        args.bands,
        encoding,
        args.grid_binding,
        DEFAULT_PREFIX,
        &emit::header(command_line, args.bands),
    )?;
    match args.lang {
        Lang::Glsl | Lang::GlslEs => backends::translate(
            &wgsl,
            args.lang,
            &backends::Options {
                include: true,
                guard: Some("probe_grid".to_string()),
                include_globals: vec![format!("{DEFAULT_PREFIX}probe_grid")],
                ..backends::Options::default()
            },
        ),
        lang => super::translate_kernel(&wgsl, lang, "the grid sampler"),
    }
}

/// The report (or JSON) for standard output, the probe's JSON and its
/// preview when asked for.
fn project_map(args: &Args, path: &Path) -> Result<(String, String, Option<Vec<u8>>)> {
    let started = Instant::now();
    let map = environment::load(path)?;
    let loaded = started.elapsed();
    let projection = |window| Projection {
        bands: args.bands,
        window,
        rotation: Rotation::IDENTITY,
    };
    let (window, deringing, probe) = match args.window {
        WindowChoice::Fixed(window) => (
            window,
            None,
            environment::project(&map, &projection(window)),
        ),
        WindowChoice::Auto { target, family } => {
            let plain = environment::project_without_rmse(&map, &projection(Window::NONE));
            let (window, deringing) = Deringing::choose(&plain.coefficients, target, family);
            (
                window,
                Some(deringing),
                environment::project(&map, &projection(window)),
            )
        }
        WindowChoice::Constrained { target } => {
            let mut probe = environment::project_without_rmse(&map, &projection(Window::NONE));
            let (coefficients, deringing) = Deringing::constrain(&probe.coefficients, target);
            probe.rmse = Some(environment::rmse_against(&map, &coefficients));
            probe.coefficients = coefficients;
            (Window::NONE, Some(deringing), probe)
        }
    };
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
    let encodings = args
        .encoding
        .iter()
        .map(|&encoding| {
            let (error, words) = EncodingError::of(encoding, &probe.coefficients)
                .map_err(|e| e.context(format!("--encoding {encoding}")))?;
            Ok(EncodedValues {
                error,
                layout: encoding.layout(),
                words,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let json = environment::probe_json(
        &probe,
        window,
        &source,
        &forms,
        &layouts,
        &encodings,
        deringing.as_ref(),
    );
    let text = match args.format {
        Format::Json => json.clone(),
        Format::Table => {
            let mut text = table(&probe, &source, window, loaded, projected);
            if let Some(deringing) = &deringing {
                text += &format!("\n{}", deringing.text());
            }
            if !encodings.is_empty() {
                let errors: Vec<&EncodingError> = encodings.iter().map(|e| &e.error).collect();
                text += &format!("\n{}", encoding_table(&errors));
            }
            if args.gpu {
                text += &gpu_report(&map, args.bands, &probe)?;
            }
            text
        }
    };
    let preview_target = match args.window {
        WindowChoice::Auto { target, .. } | WindowChoice::Constrained { target } => target,
        WindowChoice::Fixed(_) => Target::Irradiance,
    };
    let preview = args
        .preview
        .as_ref()
        .map(|_| super::preview::preview_png(&probe.coefficients, preview_target))
        .transpose()?;
    Ok((text, json, preview))
}

/// The kernel's time on a GPU, and how far its sums are from the CPU's.
fn gpu_report(map: &EnvironmentMap, bands: Bands, probe: &Probe) -> Result<String> {
    let gpu = Gpu::new(&AdapterChoice::Auto)?;
    let projection = environment::project_on_gpu(&gpu, &[map], bands, GPU_REPEATS)?;
    let (difference, share) = gpu_difference(&projection.coefficients[0], probe);
    Ok(format!(
        "GPU kernel on {}: {:.3} ms a dispatch (median of {GPU_REPEATS}, {}); largest |GPU − CPU| {difference:.2e}, {share:.2e} of the largest coefficient\n",
        gpu.adapter_name(),
        median(&projection.times_ms),
        timing_source(projection.timing_source),
    ))
}

/// Dispatches of the projection kernel whose median `--gpu` reports.
pub(super) const GPU_REPEATS: u32 = 5;

pub(super) fn median(times: &[f64]) -> f64 {
    let mut times = times.to_vec();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

pub(super) fn timing_source(source: TimingSource) -> &'static str {
    match source {
        TimingSource::Timestamps => "GPU timestamps",
        TimingSource::WallClock => "host clock",
    }
}

/// The largest |GPU − CPU| of a probe's coefficients, and its share of
/// the largest coefficient; the window scales the CPU's coefficients, and
/// the kernel's are plain.
pub(super) fn gpu_difference(gpu: &[[f64; 3]], probe: &Probe) -> (f64, f64) {
    let largest = probe
        .coefficients
        .iter()
        .flatten()
        .fold(0.0f64, |m, c| m.max(c.abs()));
    let difference = windowed(gpu, probe)
        .iter()
        .zip(&probe.coefficients)
        .flat_map(|(g, c)| [0, 1, 2].map(|ch| (g[ch] - c[ch]).abs()))
        .fold(0.0f64, f64::max);
    (difference, difference / largest)
}

/// The kernel's plain coefficients `gpu` under the window of the CPU's `probe`.
pub(super) fn windowed(gpu: &[[f64; 3]], probe: &Probe) -> Vec<[f64; 3]> {
    gpu.iter()
        .enumerate()
        .map(|(i, rgb)| rgb.map(|v| v * probe.window_weights[degree_order(i).0 as usize]))
        .collect()
}

/// Each encoding's bytes per probe and the error it adds to the irradiance.
pub(super) fn encoding_table(errors: &[&EncodingError]) -> String {
    let mut out = "| encoding | bytes per probe | irradiance RMSE | of the peak | largest error | of the peak |\n|---|---|---|---|---|---|\n".to_string();
    for e in errors {
        out += &format!(
            "| {} | {} | {:.3e} | {:.2e} | {:.3e} | {:.2e} |\n",
            e.encoding, e.bytes, e.rmse, e.relative_rmse, e.max, e.relative_max
        );
    }
    out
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
    if let Some(rmse) = probe.rmse {
        out += &format!(
            "RMSE of the reconstruction against the map (r, g, b): {:.4e} {:.4e} {:.4e}\n",
            rmse[0], rmse[1], rmse[2]
        );
    }
    out
}
