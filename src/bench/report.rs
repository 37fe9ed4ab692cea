//! results.json, results.csv, results.md and speed_vs_error.svg.

use std::collections::BTreeSet;

use plotters::prelude::*;

use super::{Diffuse, Results, Row, SceneResults, Series};
use crate::bands::Bands;
use crate::error::{Error, Result};
use crate::methods::Method;

/// results.json, results.csv, results.md and speed_vs_error.svg, by name.
pub(super) fn files(results: &Results) -> Result<Vec<(String, Vec<u8>)>> {
    let json = serde_json::to_string_pretty(results).expect("results serialise") + "\n";
    Ok(vec![
        ("results.json".to_string(), json.into_bytes()),
        ("results.csv".to_string(), csv(results).into_bytes()),
        ("results.md".to_string(), markdown(results).into_bytes()),
        ("speed_vs_error.svg".to_string(), svg(results)?.into_bytes()),
    ])
}

fn csv(results: &Results) -> String {
    let mut text = String::from(
        "scene,series,method,diffuse,window,bands,ms_median,ms_uncertainty,spread,runs,repeats,sh_ms,sh_uncertainty_ms,sh_at_most_ms,ps_per_op,ps_per_op_uncertainty,rmse_x100,rmse_uncertainty_x100,negative_share,most_negative,mul,add,fma,ops_per_pixel,adapter\n",
    );
    for scene in &results.scenes {
        for r in &scene.rows {
            let diffuse = match r.diffuse {
                Diffuse::FromProduct => "from-product",
                Diffuse::IrradianceMap => "irradiance-map",
            };
            // A resolved difference has a value and an uncertainty, a bound an upper bound.
            let (sh_ms, sh_uncertainty, sh_at_most) = match r.sh_time {
                super::Difference::Resolved { ms, uncertainty_ms } => (
                    format!("{ms:.4}"),
                    format!("{uncertainty_ms:.4}"),
                    String::new(),
                ),
                super::Difference::Below { at_most_ms } => {
                    (String::new(), String::new(), format!("{at_most_ms:.4}"))
                }
            };
            text += &format!(
                "\"{}\",{},{},{diffuse},{},{},{:.4},{:.4},{:.4},{},{},{sh_ms},{sh_uncertainty},{sh_at_most},{:.3},{:.3},{:.4},{:.4},{:.6},{:.6},{},{},{},{},\"{}\"\n",
                scene.scene.replace('"', "\"\""),
                r.series,
                r.method.map_or("none", Method::name),
                r.window,
                r.bands,
                r.timing.median_ms,
                r.timing.uncertainty_ms,
                r.timing.spread,
                r.timing.runs,
                r.repeats,
                r.ps_per_op.value,
                r.ps_per_op.uncertainty,
                r.error.rmse_x100,
                r.rmse_uncertainty_x100,
                r.error.negative_share,
                r.error.most_negative,
                r.ops.mul,
                r.ops.add,
                r.ops.fma,
                r.ops_per_pixel.total(),
                results.adapter.replace('"', "\"\""),
            );
        }
    }
    text
}

/// The paper's row label of a series.
fn label(r: &Row) -> String {
    let method = match r.method {
        Some(Method::Eq5) => "Eq. 5",
        Some(Method::Eq10) => "Eq. 10",
        Some(Method::Eq10L3) => "Eq. 10 (l_j < 3)",
        Some(Method::Eq11) => "Eq. 11",
        Some(Method::Eq11Rot) => "Eq. 11 (w. rotation)",
        None => "Eq. 11, light list (RGB)",
    };
    match r.diffuse {
        Diffuse::FromProduct => format!("{method} `{}`", r.series),
        Diffuse::IrradianceMap => format!("{method} + irradiance map `{}`", r.series),
    }
}

/// The first row of each series, in first-seen order.
fn series_of<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Vec<&'a Row> {
    let mut series: Vec<&Row> = Vec::new();
    for r in rows {
        if !series.iter().any(|s| s.series == r.series) {
            series.push(r);
        }
    }
    series
}

/// Series in first-seen order, band counts ascending, and a cell per pair.
fn table(rows: &[Row], cell: impl Fn(&Row) -> String) -> String {
    let bands: BTreeSet<Bands> = rows.iter().map(|r| r.bands).collect();
    let mut text = String::from("| Eq. for SH product |");
    for b in &bands {
        text += &format!(" {b} |");
    }
    text += "\n|---|";
    text += &"---:|".repeat(bands.len());
    text += "\n";
    for first in series_of(rows) {
        let rows: Vec<&Row> = rows.iter().filter(|r| r.series == first.series).collect();
        text += &format!("| {} |", label(rows[0]));
        for b in &bands {
            match rows.iter().find(|r| r.bands == *b) {
                Some(r) => text += &format!(" {} |", cell(r)),
                None => text += " – |",
            }
        }
        text += "\n";
    }
    text
}

/// Table 1: a row per series and band count, a column per scene, each cell
/// the RMSE ×10² ± its standard error.
fn table_1(results: &Results) -> String {
    let all = || results.scenes.iter().flat_map(|s| &s.rows);
    let bands: BTreeSet<Bands> = all().map(|r| r.bands).collect();
    let series = series_of(all());
    let mut text = String::from("| Eq. for SH product | N |");
    for scene in &results.scenes {
        text += &format!(" {} |", scene.scene);
    }
    text += "\n|---|---:|";
    text += &"---:|".repeat(results.scenes.len());
    text += "\n";
    fn row<'a>(scene: &'a SceneResults, first: &Row, bands: Bands) -> Option<&'a Row> {
        (scene.rows.iter()).find(|r| r.series == first.series && r.bands == bands)
    }
    for b in &bands {
        for first in &series {
            // A series that no scene shades at this band count has no row.
            if results
                .scenes
                .iter()
                .all(|scene| row(scene, first, *b).is_none())
            {
                continue;
            }
            text += &format!("| {} | {b} |", label(first));
            for scene in &results.scenes {
                match row(scene, first, *b) {
                    Some(r) => {
                        text += &format!(
                            " {:.3} ± {:.3} |",
                            r.error.rmse_x100, r.rmse_uncertainty_x100
                        )
                    }
                    None => text += " – |",
                }
            }
            text += "\n";
        }
    }
    text
}

/// "3, 4 and 5", or the one seed.
fn seeds(seeds: &[u32]) -> String {
    let names: Vec<String> = seeds.iter().map(u32::to_string).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => names.join(""),
    }
}

/// One line per band count: the series from lowest RMSE to highest, with
/// each gap ± its uncertainty.
fn orderings(scene: &SceneResults) -> String {
    let mut bands: Vec<Bands> = scene.orderings.iter().map(|o| o.bands).collect();
    bands.dedup();
    let mut text = String::new();
    for b in bands {
        let pairs: Vec<&super::Ordering> =
            scene.orderings.iter().filter(|o| o.bands == b).collect();
        let mut line = format!("- {b} bands: `{}`", pairs[0].lower);
        for o in pairs {
            let relation = if o.resolved { "<" } else { "≈" };
            line += &format!(
                " {relation} `{}` (+{:.1e} ± {:.1e})",
                o.higher, o.gap_x100, o.uncertainty_x100
            );
        }
        text += &line;
        text += "\n";
    }
    text
}

/// The tables of results.md.
pub fn markdown(results: &Results) -> String {
    let machine = &results.machine;
    let threads = match &machine.host.lp_num_threads {
        Some(threads) => format!(", LP_NUM_THREADS={threads}"),
        None => String::new(),
    };
    let mut text = format!(
        "Machine: {}, {} cores{threads}; commit {}.\n\n",
        machine.host.cpu, machine.host.cores, machine.commit
    );
    text += &format!(
        "Adapter: {} (timing: {}). Image {}×{}; references: up to {} stratified samples per light and \
         pixel (seeds {}).\n\n",
        results.adapter,
        results.timing_source,
        results.width,
        results.height,
        results.reference_samples_per_light,
        seeds(&results.reference_seeds)
    );
    text += &format!(
        "RMSE (×10²) against the reference of seed {}, as in Table 1, one column per scene, ± the \
         standard deviation of the RMSE over the {} references:\n\n",
        results.seed,
        results.reference_seeds.len()
    );
    text += &table_1(results);
    text += &format!(
        "\nOrder by RMSE at each band count. Each gap is the mean paired difference against the \
         same references ± its standard error, so the reference's noise largely cancels; `<` is claimed where the gap exceeds \
         {} standard errors and {:e}, `≈` where it does not.\n",
        super::RESOLVED_STANDARD_ERRORS,
        super::RESOLUTION_X100
    );
    for scene in &results.scenes {
        text += &format!(
            "\nScene {} ({} spherical lights{}, {}; reference {} samples per light and pixel):\n\n",
            scene.scene,
            scene.lights,
            scene.environment.as_ref().map_or(String::new(), |file| format!(
                " and the environment map {file} (its texels sampled over each normal's hemisphere)"
            )),
            scene.visibility,
            scene.reference_samples_per_light
        );
        text += &orderings(scene);
    }
    for scene in &results.scenes {
        text += &format!(
            "\nShading time on scene {} (ms), as in Table 2: a pass that shades the G-buffer's {} \
             covered pixels, rendered once, with the emitted functions; the median over dispatches \
             timed until their spread is below {:.0}% of it (or {:.1} s passed), ± its 95% \
             interval. Baseline (the light loop with no SH work): {} ms.\n\n",
            scene.scene,
            scene.covered_pixels,
            100.0 * super::stats::TARGET_SPREAD,
            results.time_limit_s,
            scene.baseline.display()
        );
        text += &table(&scene.rows, |r| r.timing.display());
        text += &format!(
            "\nThe SH work alone on scene {}: shading time less the baseline (ms), `< x` where the \
             two are within their uncertainty:\n\n",
            scene.scene
        );
        text += &table(&scene.rows, |r| r.sh_time.display());
        text += &format!(
            "\nTime per operation on scene {} (ps per operation per covered pixel: the shading time \
             over the operations per pixel):\n\n",
            scene.scene
        );
        text += &table(&scene.rows, |r| {
            format!("{:.2} ± {:.2}", r.ps_per_op.value, r.ps_per_op.uncertainty)
        });
        if let Some(t) = &scene.time_per_op {
            text += &format!(
                "\nAt {} bands the time per operation runs from {:.2} ps (`{}`) to {:.2} ps (`{}`), \
                 {}×: time {} operations within {}×.\n",
                t.bands,
                t.fastest_ps,
                t.fastest,
                t.slowest_ps,
                t.slowest,
                t.spread.display(),
                if t.tracks { "tracks" } else { "does not track" },
                super::TRACKS_WITHIN
            );
        }
        if let Some(r) = &scene.lights_over_eq11_rot {
            text += &format!(
                "\nThe light list over per-channel eq11-rot at {} bands: shading time {}×.\n",
                super::PAPER_BANDS,
                r.display()
            );
        }
        if scene.rows.iter().any(|r| !r.compiled.is_empty()) {
            text += &format!(
                "\nThe same kernels on the GPU's compiler ({}; `shgen isa`): VGPRs / waves per \
                 SIMD / instructions / inverse throughput (cycles per wave), {}:\n\n",
                results.compiled_by,
                scene.rows[0]
                    .compiled
                    .iter()
                    .map(|c| c.target.as_str())
                    .collect::<Vec<_>>()
                    .join(" then ")
            );
            text += &table(&scene.rows, |r| {
                r.compiled
                    .iter()
                    .map(|c| {
                        let spilled = c.spilled_vgprs + c.spilled_sgprs;
                        let spills = match spilled {
                            0 => String::new(),
                            n => format!(" ({n} spilled)"),
                        };
                        format!(
                            "{}/{}/{}/{}{spills}",
                            c.vgprs, c.waves, c.instructions, c.inverse_throughput
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            });
        }
        text += &format!(
            "\nRinging on scene {}: the share of covered pixels with a negative channel, and the \
             most negative radiance:\n\n",
            scene.scene
        );
        text += &table(&scene.rows, |r| {
            format!(
                "{:.1}% ({:.3})",
                100.0 * r.error.negative_share,
                r.error.most_negative
            )
        });
        if let Some(ratio) = &scene.ratio {
            let by_triple: Vec<String> = ratio
                .ops_by_triple
                .iter()
                .map(|(t, r)| format!("{r:.1}× with {}", t.name()))
                .collect();
            let between = scene
                .paired
                .iter()
                .find(|p| {
                    p.numerator == Series::product(Method::Eq5).name()
                        && p.denominator == Series::product(Method::Eq11).name()
                })
                .and_then(|p| p.between_runs);
            let interval = match between {
                Some(b) => format!(
                    "the wider of the 95% comparison intervals that its replicas' spread and \
                     this machine's {} runs in its history give",
                    b.runs
                ),
                None => "the 95% comparison interval that its replicas' spread gives, which \
                         holds within this run only: no earlier run of this machine's is in its \
                         history to show the spread between runs"
                    .to_string(),
            };
            text += &format!(
                "\nEq. 5 / Eq. 11 at {} bands, Eq. 5 by the {} triple product: shading time {}× \
                 (the ratio of each pass's fastest round of {} blocks timed across the run, ± \
                 {interval}), operations {:.1}× ({}); paper (RTX 2080, 1920×968) \
                 {:.1}× (836.34/6.09), against a naive Eq. 5.\n",
                ratio.bands,
                ratio.triple.name(),
                ratio.shading_time.display(),
                super::BLOCKS,
                ratio.ops,
                by_triple.join(", "),
                ratio.paper_time
            );
        }
    }
    if let Some(across) = &results.eq11_across_scenes {
        let scenes: Vec<String> = across
            .ns_per_pixel
            .iter()
            .map(|(scene, t)| format!("{scene} {} ns", t.display()))
            .collect();
        text += &format!(
            "\n`{}` at {} bands per covered pixel, the scenes' shading passes timed in turn: {}; the \
             slowest over the fastest {}×.\n",
            across.series,
            across.bands,
            scenes.join(", "),
            across.spread.display()
        );
    }
    if let Some(first) = results.scenes.first() {
        text += "\nOperations (mul + add + fma) of the series' product, per light and pixel \
                 (per channel too for the per-channel series):\n\n";
        text += &table(&first.rows, |r| r.ops.total().to_string());
        for scene in &results.scenes {
            text += &format!(
                "\nOperations per pixel for scene {}'s {} lights, RGB: per-channel series shade each \
                 light three times; the light list sets up the point once:\n\n",
                scene.scene, scene.lights
            );
            text += &table(&scene.rows, |r| r.ops_per_pixel.total().to_string());
        }
    }
    if !results.ringing.is_empty() {
        text += "\nRinging (Fig. 5, one light behind a sphere, Eq. 11 specular): RMSE×10², the \
                 share of covered pixels with negative radiance and the most negative radiance, \
                 with diffuse from the 3-band irradiance map or from the product, per window \
                 (`hann` alone has W = N):\n\n\
                 | N | window | irradiance map: RMSE×10² | negative | most negative | from the product: RMSE×10² | negative | most negative |\n\
                 |---:|---|---:|---:|---:|---:|---:|---:|\n";
        for r in &results.ringing {
            let cells = |i: &super::ImageError| {
                format!(
                    "{:.3} | {:.1}% | {:.4}",
                    i.rmse_x100,
                    100.0 * i.negative_share,
                    i.most_negative
                )
            };
            text += &format!(
                "| {} | {} | {} | {} |\n",
                r.bands,
                r.window,
                cells(&r.irradiance_map),
                cells(&r.from_product)
            );
        }
    }
    if let Some(check) = &results.reference_check {
        text += &format!(
            "\nReference convergence: scene {}'s reference with seed {} differs by RMSE×10² {:.4}.\n",
            results.scenes[0].scene, check.seed, check.rmse_x100
        );
    }
    if let Some(comparison) = &results.comparison {
        text += &super::comparison_markdown(comparison);
    }
    text
}

/// Median time against RMSE, both logarithmic: one panel per scene, one
/// line per series with points labelled by band count (a windowed series
/// dotted, with hollow squares), and the panel's Pareto front (no other
/// point both faster and more accurate) dashed in black.
fn svg(results: &Results) -> Result<String> {
    let fail = |e: &dyn std::fmt::Display| Error::internal(format!("plotting: {e}"));
    let series: Vec<(&str, bool)> = series_of(results.scenes.iter().flat_map(|s| &s.rows))
        .into_iter()
        .map(|r| (r.series.as_str(), !r.window.is_none()))
        .collect();
    let panels = results.scenes.len().max(1);
    let (rows, columns) = if panels == 1 {
        (1, 1)
    } else {
        (panels.div_ceil(2), 2)
    };
    let mut text = String::new();
    {
        let size = if panels == 1 {
            (900, 600)
        } else {
            (1400, 500 * rows as u32)
        };
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let title = format!("{}×{}, {}", results.width, results.height, results.adapter);
        let root = root
            .titled(&title, ("sans-serif", 18))
            .map_err(|e| fail(&e))?;
        for (scene, area) in results
            .scenes
            .iter()
            .zip(root.split_evenly((rows, columns)))
        {
            let times = scene.rows.iter().map(|r| r.timing.median_ms);
            let errors = scene.rows.iter().map(|r| r.error.rmse_x100);
            let (t_min, t_max) =
                times.fold((f64::MAX, f64::MIN), |(lo, hi), t| (lo.min(t), hi.max(t)));
            let (e_min, e_max) =
                errors.fold((f64::MAX, f64::MIN), |(lo, hi), e| (lo.min(e), hi.max(e)));
            let mut chart = ChartBuilder::on(&area)
                .caption(format!("scene {}", scene.scene), ("sans-serif", 16))
                .margin(16)
                .x_label_area_size(40)
                .y_label_area_size(56)
                .build_cartesian_2d(
                    ((t_min * 0.8).max(1e-6)..t_max * 1.25).log_scale(),
                    ((e_min * 0.8).max(1e-6)..e_max * 1.25).log_scale(),
                )
                .map_err(|e| fail(&e))?;
            chart
                .configure_mesh()
                .x_desc("time (ms, median)")
                .y_desc("RMSE ×10²")
                .draw()
                .map_err(|e| fail(&e))?;
            for (index, &(name, windowed)) in series.iter().enumerate() {
                let colour = Palette99::pick(index).to_rgba();
                let points: Vec<(f64, f64, u32)> = scene
                    .rows
                    .iter()
                    .filter(|r| r.series == name)
                    .map(|r| (r.timing.median_ms, r.error.rmse_x100, r.bands.get()))
                    .collect();
                let line = points.iter().map(|&(t, e, _)| (t, e));
                let drawn = match windowed {
                    false => chart.draw_series(LineSeries::new(line, colour.stroke_width(2))),
                    true => {
                        chart.draw_series(DashedLineSeries::new(line, 2, 4, colour.stroke_width(2)))
                    }
                };
                let label = match windowed {
                    false => name.to_string(),
                    true => format!("{name} (windowed)"),
                };
                drawn
                    .map_err(|e| fail(&e))?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
                chart
                    .draw_series(points.iter().map(|&(t, e, bands)| {
                        let marker: DynElement<_, _> = match windowed {
                            false => Circle::new((0, 0), 4, colour.filled()).into_dyn(),
                            true => Rectangle::new([(-4, -4), (4, 4)], colour.stroke_width(2))
                                .into_dyn(),
                        };
                        EmptyElement::at((t, e))
                            + marker
                            + Text::new(bands.to_string(), (6, -14), ("sans-serif", 13))
                    }))
                    .map_err(|e| fail(&e))?;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    pareto_front(&scene.rows),
                    6,
                    4,
                    BLACK.stroke_width(1),
                ))
                .map_err(|e| fail(&e))?
                .label("Pareto front")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE.mix(0.9))
                .draw()
                .map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(text)
}

/// The (time, RMSE) points that no other point beats in both, by time.
fn pareto_front(rows: &[Row]) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.timing.median_ms, r.error.rmse_x100))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for p in points {
        if front.last().is_none_or(|last| p.1 < last.1) {
            front.push(p);
        }
    }
    front
}
