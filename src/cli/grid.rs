//! `shgen project` with many maps: a probe grid (docs/environment.md,
//! "Probe grids"), projected on the CPU and, with `--gpu`, by the emitted
//! kernel one dispatch per batch of maps.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::environment::{
    self, EncodingError, EnvironmentMap, GRID_HEADER_WORDS, Probe, ProbeGrid, Projection, Rotation,
    WindowChoice,
};
use crate::error::{Error, Result};
use crate::gpu::{AdapterChoice, Gpu};

use super::project::{
    Args, GPU_REPEATS, encoding_table, gpu_difference, median, sole_encoding, timing_source,
    windowed,
};

/// The maps named: files as given, and each folder's .hdr and .exr
/// files in the order of their names.
pub fn expand_maps(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut maps = Vec::new();
    for path in paths {
        if !path.is_dir() {
            maps.push(path.clone());
            continue;
        }
        let unreadable = |e: std::io::Error| {
            Error::usage(format!(
                "map folder {}: cannot read it: {e}",
                path.display()
            ))
        };
        let mut found: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(unreadable)?
            .map(|entry| entry.map(|e| e.path()).map_err(unreadable))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .filter(|p| {
                p.extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| e.eq_ignore_ascii_case("hdr") || e.eq_ignore_ascii_case("exr"))
            })
            .collect();
        if found.is_empty() {
            return Err(Error::usage(format!(
                "map folder {} holds no .hdr or .exr file",
                path.display()
            )));
        }
        found.sort();
        maps.extend(found);
    }
    Ok(maps)
}

/// What a grid needs of the arguments, before any map is read.
pub fn check_grid_args(args: &Args, maps: usize) -> Result<()> {
    let Some(dimensions) = args.grid else {
        return Err(Error::usage(format!(
            "{maps} maps make a grid: give --grid NXxNYxNZ and --bounds X,Y,Z:X,Y,Z"
        )));
    };
    let probes = dimensions.iter().product::<u32>() as usize;
    if probes != maps {
        return Err(Error::usage(format!(
            "--grid {}x{}x{} holds {probes} probes, got {maps} maps",
            dimensions[0], dimensions[1], dimensions[2]
        )));
    }
    if !matches!(args.window, WindowChoice::Fixed(_)) {
        return Err(Error::usage(
            "--window auto and constrained prove one probe's minimum; a grid takes a fixed window",
        ));
    }
    if !args.form.is_empty() || !args.layout.is_empty() || args.preview.is_some() {
        return Err(Error::usage(
            "--form, --layout and --preview write one probe's file, not a grid's",
        ));
    }
    sole_encoding(args).map(|_| ())
}

/// The grid's report (or JSON) for standard output and its file.
pub fn project_grid(
    args: &Args,
    dimensions: [u32; 3],
    paths: &[PathBuf],
) -> Result<(String, String)> {
    let encoding = sole_encoding(args)?;
    let started = Instant::now();
    let maps = paths
        .iter()
        .map(|p| environment::load(p))
        .collect::<Result<Vec<_>>>()?;
    check_one_size(&maps, paths)?;
    let loaded = started.elapsed();
    let WindowChoice::Fixed(window) = args.window else {
        unreachable!("check_grid_args refuses auto and constrained")
    };
    let projection = Projection {
        bands: args.bands,
        window,
        rotation: Rotation::IDENTITY,
    };
    let cpu: Vec<Probe> = maps
        .iter()
        .zip(paths)
        .map(|(map, path)| {
            let probe = environment::project_without_rmse(map, &projection);
            environment::check_within_f32(&probe.coefficients, path)?;
            Ok(probe)
        })
        .collect::<Result<_>>()?;
    let cpu_seconds = (started.elapsed() - loaded).as_secs_f64();
    let first = &maps[0];
    let mut text = format!(
        "{} maps of {}×{} ({}), a {}x{}x{} grid, read in {:.2} s, projected to {} bands (window {})\n\n",
        maps.len(),
        first.width(),
        first.height(),
        serde_json::to_value(first.layout())
            .expect("a layout serialises")
            .as_str()
            .unwrap_or_default(),
        dimensions[0],
        dimensions[1],
        dimensions[2],
        loaded.as_secs_f64(),
        args.bands.get(),
        window,
    );
    text += &format!(
        "- CPU (f64, {} threads): {:.3} ms per probe\n",
        rayon::current_num_threads(),
        1e3 * cpu_seconds / maps.len() as f64
    );
    let mut probes: Vec<Vec<[f64; 3]>> = cpu.iter().map(|p| p.coefficients.clone()).collect();
    if args.gpu {
        let gpu = Gpu::new(&AdapterChoice::Auto)?;
        let map_refs: Vec<&EnvironmentMap> = maps.iter().collect();
        let projection = environment::project_on_gpu(&gpu, &map_refs, args.bands, GPU_REPEATS)?;
        let largest = projection
            .coefficients
            .iter()
            .zip(&cpu)
            .map(|(g, c)| gpu_difference(g, c).1)
            .fold(0.0f64, f64::max);
        text += &format!(
            "- GPU on {}: {} dispatch{} of the projection kernel, {:.3} ms per probe (median of {GPU_REPEATS}, {}); largest |GPU − CPU| {largest:.2e} of a probe's largest coefficient\n",
            gpu.adapter_name(),
            projection.dispatches,
            if projection.dispatches == 1 { "" } else { "es" },
            median(&projection.times_ms) / maps.len() as f64,
            timing_source(projection.timing_source),
        );
        // The grid holds the GPU's probes, windowed as the CPU's are.
        probes = projection
            .coefficients
            .iter()
            .zip(&cpu)
            .map(|(g, c)| windowed(g, c))
            .collect();
    }
    let errors = probes
        .iter()
        .zip(paths)
        .map(|(p, path)| {
            EncodingError::of(encoding, p)
                .map(|(e, _)| e)
                .map_err(|e| e.context(format!("--encoding {encoding}, {}", path.display())))
        })
        .collect::<Result<Vec<_>>>()?;
    let validity = args.validity.as_deref().map(read_validity).transpose()?;
    let bounds = args.bounds.expect("clap requires --bounds with --grid");
    let grid = ProbeGrid::new(encoding, dimensions, bounds, &probes, validity)?;
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    let json = grid.json(&names);
    let words = grid.buffer().len();
    text += &format!(
        "\n{}\nThe grid's buffer: {} bytes ({GRID_HEADER_WORDS} header words, then {} per probe{}).\n",
        encoding_table(&[&worst(&errors)]),
        4 * words,
        encoding.words(args.bands.get()),
        if args.validity.is_some() {
            ", then the validity weights"
        } else {
            ""
        },
    );
    Ok(match args.format {
        super::project::Format::Json => (json.clone(), json),
        super::project::Format::Table => (text, json),
    })
}

/// Every map of the first's size and layout, or an error naming the first
/// that differs.
fn check_one_size(maps: &[EnvironmentMap], paths: &[PathBuf]) -> Result<()> {
    let shape = |m: &EnvironmentMap| (m.width(), m.height(), m.layout());
    let first = shape(&maps[0]);
    match maps.iter().zip(paths).find(|(m, _)| shape(m) != first) {
        Some((map, path)) => Err(Error::usage(format!(
            "environment map {}: {}×{}, where {} is {}×{}: a grid's maps share one size and layout",
            path.display(),
            map.width(),
            map.height(),
            paths[0].display(),
            first.0,
            first.1
        ))),
        None => Ok(()),
    }
}

/// The grid's error: the RMSE over every probe's normals, the largest
/// error of any, each share the largest of any probe's.
fn worst(errors: &[EncodingError]) -> EncodingError {
    let mean_square = |f: fn(&EncodingError) -> f64| {
        (errors.iter().map(|e| f(e).powi(2)).sum::<f64>() / errors.len() as f64).sqrt()
    };
    let largest = |f: fn(&EncodingError) -> f64| errors.iter().map(f).fold(0.0, f64::max);
    EncodingError {
        rmse: mean_square(|e| e.rmse),
        relative_rmse: largest(|e| e.relative_rmse),
        max: largest(|e| e.max),
        relative_max: largest(|e| e.relative_max),
        ..errors[0].clone()
    }
}

/// A JSON array of validity weights.
fn read_validity(path: &Path) -> Result<Vec<f32>> {
    let text = crate::input::read_text(path)?;
    serde_json::from_str::<Vec<f32>>(&text)
        .map_err(|e| Error::usage(format!("validity {}: {e}", path.display())))
}
