//! `shgen forms`: every probe form's cost against its error. The cost is
//! what ACO makes of the form's per-pixel irradiance in one G-buffer pass
//! (`isa` on RADV's null devices) and the floats a probe stores; the
//! error is its irradiance against the irradiance of the map itself,
//! integrated from the texels, over normals of the whole sphere, on four
//! environments (`environment::Synthetic`). A second table sets each
//! low-order function beside the same formula written by hand in
//! SHforHLSL's way, and eval beside Sloan's. Nothing here depends on the
//! machine: the statistics are the compiler's, the errors exact f64.

mod hand;
mod plot;

use rayon::prelude::*;
use serde::Serialize;

use crate::bands::Bands;
use crate::environment::{self, ProbeForm, Projection, Rotation, Synthetic};
use crate::error::Result;
use crate::ir::{FunctionId, Interpreter, Module, Name};
use crate::isa::{self, Author, Form, Front, Row as IsaRow, Target, What};
use crate::methods::registry;

pub use plot::svg;

/// What a run measures.
#[derive(Clone, Debug)]
pub struct Options {
    /// The maps' height in texels (equirectangular, twice as wide).
    pub height: usize,
    /// Normals, on a Fibonacci sphere, at which irradiance is compared.
    pub normals: usize,
    /// The AMD families of RADV's null devices.
    pub families: Vec<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            height: 256,
            normals: 1024,
            families: isa::DEFAULT_FAMILIES.map(str::to_string).to_vec(),
        }
    }
}

/// A form's row of the cost-against-error table.
#[derive(Clone, Debug, Serialize)]
pub struct FormRow {
    /// The form, as `shgen project --form` names it, or its hand version.
    pub form: String,
    /// The function that computes its irradiance, and that function's bands.
    pub shader: String,
    pub bands: u32,
    /// Floats a probe stores in it, RGB.
    pub floats: usize,
    /// The pass's statistics, per family and front end.
    pub cost: Vec<Cost>,
    /// Its irradiance against the map's, per environment.
    pub errors: Vec<FormError>,
}

/// What ACO made of a pass.
#[derive(Clone, Debug, Serialize)]
pub struct Cost {
    pub family: String,
    pub front: Front,
    pub instructions: u64,
    pub vgprs: u64,
    pub inverse_throughput: u64,
}

/// A form's irradiance against the truth on one environment.
#[derive(Clone, Debug, Serialize)]
pub struct FormError {
    pub environment: Synthetic,
    /// √(mean (E − E_map)²) over the normals and channels, over E_map's mean.
    pub relative_rmse: f64,
    /// max |E − E_map| over E_map's largest value.
    pub relative_max: f64,
    /// The share of the normals where a channel of E is negative.
    pub negative_share: f64,
}

/// A function by shgen beside the same formula by hand, per family and front end.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The isa form, or `eval`.
    pub function: String,
    pub bands: u32,
    pub shgen: Vec<Cost>,
    pub hand: Vec<Cost>,
}

/// A whole run.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub height: usize,
    pub normals: usize,
    pub forms: Vec<FormRow>,
    pub comparisons: Vec<Comparison>,
    /// The colour of SHforHLSL's `ApproximateDirectionalLight` over the
    /// least-squares colour `dominant_colour` gives, for any probe.
    pub hand_light_colour_ratio: f64,
}

/// The rows of the cost-against-error table: each form, what it is made
/// from and which pass measures it.
struct Entry {
    label: String,
    /// The form the probe is stored in.
    probe: ProbeForm,
    /// The projection's bands it is made from.
    projected: u32,
    /// The function that reads it, at the include's bands.
    function: FunctionId,
    bands: Bands,
    /// The isa pass and its author.
    pass: Form,
    author: Author,
}

fn entries() -> Vec<Entry> {
    let rgb = |name: Name| FunctionId::from(name).rgb();
    let entry = |label: &str, probe, projected, name, bands, pass, author| Entry {
        label: label.to_string(),
        probe,
        projected,
        function: rgb(name),
        bands: Bands::of(bands),
        pass,
        author,
    };
    let mut entries = vec![
        entry(
            "l1",
            ProbeForm::L1,
            2,
            Name::Irradiance,
            2,
            Form::Irradiance,
            Author::Shgen,
        ),
        entry(
            "l1-prescaled",
            ProbeForm::L1Prescaled,
            2,
            Name::IrradiancePrescaled,
            2,
            Form::Prescaled,
            Author::Shgen,
        ),
        entry(
            "geomerics",
            ProbeForm::L1,
            2,
            Name::GeomericsIrradiance,
            2,
            Form::Geomerics,
            Author::Shgen,
        ),
        entry(
            "geomerics-prescaled",
            ProbeForm::Geomerics,
            2,
            Name::GeomericsIrradiancePrescaled,
            2,
            Form::GeomericsPrescaled,
            Author::Shgen,
        ),
        entry(
            "geomerics, SHforHLSL",
            ProbeForm::L1,
            2,
            Name::GeomericsIrradiance,
            2,
            Form::Geomerics,
            Author::Hand,
        ),
        entry(
            "zh3-hallucinate",
            ProbeForm::L1,
            2,
            Name::Zh3HallucinateIrradiance,
            2,
            Form::Zh3Hallucinate,
            Author::Shgen,
        ),
        entry(
            "zh3",
            ProbeForm::Zh3,
            3,
            Name::Zh3Irradiance,
            2,
            Form::Zh3,
            Author::Shgen,
        ),
        entry(
            "zh3-luminance",
            ProbeForm::Zh3Luminance,
            3,
            Name::Zh3LuminanceIrradiance,
            2,
            Form::Zh3Luminance,
            Author::Shgen,
        ),
        entry(
            "l2",
            ProbeForm::L2,
            3,
            Name::Irradiance,
            3,
            Form::Irradiance,
            Author::Shgen,
        ),
        entry(
            "l2-prescaled",
            ProbeForm::L2Prescaled,
            3,
            Name::IrradiancePrescaled,
            3,
            Form::Prescaled,
            Author::Shgen,
        ),
    ];
    for n in 4..=9 {
        entries.push(entry(
            &format!("sh {n} bands, prescaled"),
            ProbeForm::Prescaled,
            n,
            Name::IrradiancePrescaled,
            n,
            Form::Prescaled,
            Author::Shgen,
        ));
    }
    entries
}

/// The most bands any entry is projected to.
const PROJECTED_BANDS: u32 = 9;

/// The eval comparisons' band counts.
const EVAL_BANDS: std::ops::RangeInclusive<u32> = 3..=9;

/// Runs the whole measurement.
pub fn run(options: &Options) -> Result<Report> {
    let normals = fibonacci(options.normals);
    let environments: Vec<Environment> = Synthetic::ALL
        .par_iter()
        .map(|&synthetic| Environment::new(synthetic, options.height, &normals))
        .collect();
    let entries = entries();
    let targets: Vec<Target> = options
        .families
        .iter()
        .map(|f| Target::Radv(f.clone()))
        .collect();
    // Every pass once: the entries', and the comparisons of every form.
    let comparison_bands = [Bands::of(2), Bands::of(3)];
    let mut subjects = isa::form_passes(&Form::ALL, &comparison_bands, &Author::ALL, &Front::ALL)?;
    let prescaled: Vec<Bands> = (4..=PROJECTED_BANDS).map(Bands::of).collect();
    subjects.extend(isa::form_passes(
        &[Form::Prescaled],
        &prescaled,
        &[Author::Shgen],
        &Front::ALL,
    )?);
    // The splat colour at the degrees whose colour varies with the view,
    // 1 to 3 (at degree 0 both are the same three multiply-adds and clamps).
    let splat_bands: Vec<Bands> = (2..=4).map(Bands::of).collect();
    subjects.extend(isa::form_passes(
        &[Form::SplatColour],
        &[Bands::of(4)],
        &Author::ALL,
        &Front::ALL,
    )?);
    let eval_bands: Vec<Bands> = EVAL_BANDS.map(Bands::of).collect();
    subjects.extend(isa::eval_passes(&eval_bands, &Author::ALL, &Front::ALL)?);
    let rows = isa::measure(&targets, &subjects)?;
    let forms = entries
        .par_iter()
        .map(|entry| FormRow {
            form: entry.label.clone(),
            shader: format!("{}{}", crate::emit::DEFAULT_PREFIX, entry.function),
            bands: entry.bands.get(),
            floats: ProbeForm::of(
                entry.probe,
                entry.projected,
                &environments[0].probe.coefficients[..(entry.projected * entry.projected) as usize],
            )
            .map_or(0, |v| v.floats),
            cost: costs(
                &rows,
                |w| {
                    *w == What::Form {
                        form: entry.pass,
                        author: entry.author,
                    }
                },
                entry.bands,
            ),
            errors: environments
                .iter()
                .map(|e| e.error(entry, &normals))
                .collect(),
        })
        .collect();
    let mut comparisons: Vec<Comparison> = Vec::new();
    for form in Form::ALL {
        let bands_of_form = match form {
            Form::SplatColour => splat_bands.as_slice(),
            _ => comparison_bands.as_slice(),
        };
        for &bands in bands_of_form {
            if form.bands(bands) != bands || !form.has_hand_form(bands) {
                continue;
            }
            let of = |author: Author| costs(&rows, |w| *w == What::Form { form, author }, bands);
            comparisons.push(Comparison {
                function: form.name().to_string(),
                bands: bands.get(),
                shgen: of(Author::Shgen),
                hand: of(Author::Hand),
            });
        }
    }
    for bands in eval_bands {
        let of = |author: Author| costs(&rows, |w| *w == What::Eval { author }, bands);
        comparisons.push(Comparison {
            function: "eval".to_string(),
            bands: bands.get(),
            shgen: of(Author::Shgen),
            hand: of(Author::Hand),
        });
    }
    Ok(Report {
        height: options.height,
        normals: options.normals,
        forms,
        comparisons,
        hand_light_colour_ratio: hand::light_colour_ratio(),
    })
}

/// The costs of the rows whose subject `what` matches at `bands`.
fn costs(rows: &[IsaRow], what: impl Fn(&What) -> bool, bands: Bands) -> Vec<Cost> {
    rows.iter()
        .filter(|r| what(&r.what) && r.bands == bands.get())
        .map(|r| {
            let get = |name| r.get(name).unwrap_or(0.0) as u64;
            Cost {
                family: r.target.clone(),
                front: r.front,
                instructions: get("Instructions"),
                vgprs: get("VGPRs"),
                inverse_throughput: get("Inverse Throughput"),
            }
        })
        .collect()
}

/// One environment: its projection and its irradiance at the normals.
struct Environment {
    synthetic: Synthetic,
    probe: environment::Probe,
    /// E_map(n) per normal.
    truth: Vec<[f64; 3]>,
}

impl Environment {
    fn new(synthetic: Synthetic, height: usize, normals: &[[f64; 3]]) -> Environment {
        let map = synthetic.map(height);
        let probe = environment::project(
            &map,
            &Projection {
                bands: Bands::of(PROJECTED_BANDS),
                window: crate::Window::NONE,
                rotation: Rotation::IDENTITY,
            },
        );
        let mut texels: Vec<([f64; 3], [f64; 3])> = Vec::new();
        map.for_each_texel(|d, omega, radiance| {
            if radiance.iter().any(|&c| c > 0.0) {
                texels.push((d, radiance.map(|c| f64::from(c) * omega)));
            }
        });
        let truth = normals
            .par_iter()
            .map(|n| {
                let mut e = [0.0; 3];
                for (d, weighted) in &texels {
                    let cosine = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
                    if cosine > 0.0 {
                        for c in 0..3 {
                            e[c] += weighted[c] * cosine;
                        }
                    }
                }
                e
            })
            .collect();
        Environment {
            synthetic,
            probe,
            truth,
        }
    }

    /// The error of `entry`'s irradiance on this environment.
    fn error(&self, entry: &Entry, normals: &[[f64; 3]]) -> FormError {
        let n2 = (entry.projected * entry.projected) as usize;
        let coefficients = &self.probe.coefficients[..n2];
        let irradiance: Vec<[f64; 3]> = match entry.author {
            Author::Hand => normals
                .iter()
                .map(|n| hand::geomerics(coefficients, *n))
                .collect(),
            Author::Shgen => {
                let values = entry
                    .probe
                    .of(entry.projected, coefficients)
                    .expect("every entry's form comes from its projection")
                    .values;
                let mut module = Module::default();
                registry::add_rgb_with_callees(&mut module, entry.function.name, entry.bands.get());
                let interpreter = Interpreter::new(&module);
                let (params, _) = module
                    .signature(entry.function)
                    .expect("the function is built");
                let mut probe: Vec<f64> = values.iter().flatten().copied().collect();
                probe.resize(params[0].ty().components(), 0.0);
                // The pre-scaled irradiance is E/π.
                let scale = match entry.function.name {
                    Name::IrradiancePrescaled => std::f64::consts::PI,
                    _ => 1.0,
                };
                normals
                    .iter()
                    .map(|n| {
                        let out = interpreter
                            .run(entry.function, &[probe.clone(), n.to_vec()])
                            .expect("the interpreter runs the IR");
                        [0, 1, 2].map(|c| scale * out[c])
                    })
                    .collect()
            }
        };
        let scale = |f: fn(f64, f64) -> f64, start: f64| {
            self.truth.iter().flatten().fold(start, |a, &b| f(a, b))
        };
        let mean = scale(|a, b| a + b, 0.0) / (3 * self.truth.len()) as f64;
        let peak = scale(f64::max, 0.0);
        let mut squares = 0.0;
        let mut largest: f64 = 0.0;
        let mut negative = 0;
        for (e, t) in irradiance.iter().zip(&self.truth) {
            for c in 0..3 {
                squares += (e[c] - t[c]).powi(2);
                largest = largest.max((e[c] - t[c]).abs());
            }
            negative += usize::from(e.iter().any(|&c| c < 0.0));
        }
        FormError {
            environment: self.synthetic,
            relative_rmse: (squares / (3 * self.truth.len()) as f64).sqrt() / mean,
            relative_max: largest / peak,
            negative_share: negative as f64 / self.truth.len() as f64,
        }
    }
}

/// `count` unit vectors spread evenly over the sphere (a Fibonacci lattice).
fn fibonacci(count: usize) -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..count)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
            let r = (1.0 - y * y).sqrt();
            let phi = golden * i as f64;
            [r * phi.cos(), y, r * phi.sin()]
        })
        .collect()
}

/// A cost cell: instructions / VGPRs of `family`, the front ends' when they
/// differ, naga's then glslang's.
fn cost_cell(costs: &[Cost], family: &str, value: fn(&Cost) -> String) -> String {
    let of = |front: Front| {
        costs
            .iter()
            .find(|c| c.family == family && c.front == front)
            .map(value)
    };
    match (of(Front::Naga), of(Front::Glslang)) {
        (Some(a), Some(b)) if a == b => a,
        (Some(a), Some(b)) => format!("{a} · {b}"),
        (Some(a), None) | (None, Some(a)) => a,
        (None, None) => "-".to_string(),
    }
}

/// The two tables as Markdown, with what they measure.
pub fn markdown(report: &Report) -> String {
    let families: Vec<String> = families(report);
    let mut out = String::new();
    out += &format!(
        "Irradiance of each probe form against the map's own (integrated from its {}×{} texels) at {} normals over the sphere: relative RMSE, largest error over the peak, and the share of normals with a negative channel, in %. Cost: ACO instructions / VGPRs of the form's G-buffer pass (`shgen isa --subjects forms`), naga · glslang where they differ.\n\n",
        2 * report.height,
        report.height,
        report.normals
    );
    let mut header = vec!["form".to_string(), "floats".to_string()];
    header.extend(families.iter().cloned());
    header.extend(
        Synthetic::ALL
            .iter()
            .map(|e| format!("{e}: rmse / max / neg")),
    );
    out += &table_head(&header);
    for row in &report.forms {
        let mut cells = vec![
            format!("{} (`{}`, {})", row.form, row.shader, row.bands),
            row.floats.to_string(),
        ];
        for family in &families {
            cells.push(cost_cell(&row.cost, family, |c| {
                format!("{} / {}", c.instructions, c.vgprs)
            }));
        }
        for e in &row.errors {
            cells.push(format!(
                "{:.2} / {:.2} / {:.1}",
                100.0 * e.relative_rmse,
                100.0 * e.relative_max,
                100.0 * e.negative_share
            ));
        }
        out += &table_line(&cells);
    }
    out += "\nshgen beside the same formula written by hand in SHforHLSL's way (eval: our rendition of Sloan's evaluation; splat-colour: of the 3DGS reference rasteriser's `computeColorFromSH`), in the same pass: ACO instructions / inverse-throughput cycles, naga · glslang where they differ.\n\n";
    let mut header = vec!["function".to_string(), "N".to_string()];
    for family in &families {
        header.push(format!("{family} shgen"));
        header.push(format!("{family} hand"));
    }
    out += &table_head(&header);
    for c in &report.comparisons {
        let mut cells = vec![c.function.clone(), c.bands.to_string()];
        for family in &families {
            let cell = |costs: &[Cost]| {
                cost_cell(costs, family, |c| {
                    format!("{} / {}", c.instructions, c.inverse_throughput)
                })
            };
            cells.push(cell(&c.shgen));
            cells.push(cell(&c.hand));
        }
        out += &table_line(&cells);
    }
    out += &format!(
        "\nSHforHLSL's `ApproximateDirectionalLight` colour is {:.4} times the least-squares colour of `dominant_colour`, for any L1 probe.\n",
        report.hand_light_colour_ratio
    );
    out
}

fn families(report: &Report) -> Vec<String> {
    let mut families: Vec<String> = Vec::new();
    for c in report.forms.iter().flat_map(|r| &r.cost) {
        if !families.contains(&c.family) {
            families.push(c.family.clone());
        }
    }
    families
}

fn table_head(header: &[String]) -> String {
    let rule: Vec<&str> = header.iter().map(|_| "---").collect();
    format!("| {} |\n|{}|\n", header.join(" | "), rule.join("|"))
}

fn table_line(cells: &[String]) -> String {
    format!("| {} |\n", cells.join(" | "))
}

/// The report as pretty JSON.
pub fn json(report: &Report) -> String {
    let mut text = serde_json::to_string_pretty(report).expect("the report serialises");
    text.push('\n');
    text
}
