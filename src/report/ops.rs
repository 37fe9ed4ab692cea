//! Arithmetic cost of each method of T = P_N[L·cos⁺] per band count: the
//! paper's Fig. 2 as a table, CSV, JSON or an SVG plot.
//!
//! Every count is taken on the optimised IR and checked against naga's parse
//! of the emitted WGSL, so the figures are those of the shipped code.

use std::collections::HashMap;

#[cfg(feature = "gpu")]
use plotters::prelude::*;
use serde::Serialize;

use crate::backends;
use crate::bands::Bands;
use crate::brackets::ZonalKernel;
use crate::error::{Error, Result};
use crate::generate::{self, Contents, Request};
use crate::ir::{FunctionId, Module, Name, OpCount, max_live};
use crate::methods::{self, Method, TripleProduct};

/// Published multiply counts of the factored general SH product (Snyder
/// 2006), N = 2..9; see docs/math.md, "Reference numbers".
pub const SNYDER_FACTORED_MULS: [(u32, u64); 8] = [
    (2, 20),
    (3, 120),
    (4, 399),
    (5, 1135),
    (6, 2527),
    (7, 5351),
    (8, 9896),
    (9, 17640),
];

/// DirectXMath's `XMSHMultiply`, defined for N = 2..6 only, carries the same counts.
pub const XM_SH_MULTIPLY_MAX_BANDS: u32 = 6;

/// What a function costs: its operations as generated, and fused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Cost {
    pub mul: u64,
    /// Additions and subtractions.
    pub add: u64,
    pub fma: u64,
    pub div: u64,
    /// mul + add + fma + div.
    pub total: u64,
    /// The instructions left when a·b ± c is fused: the total of the code
    /// `--fma` emits, what an optimising shader compiler executes.
    pub fused: u64,
}

impl Cost {
    fn new(ops: OpCount, fused: OpCount) -> Cost {
        Cost {
            mul: ops.mul,
            add: ops.add,
            fma: ops.fma,
            div: ops.div,
            total: ops.total(),
            fused: fused.total(),
        }
    }

    const CSV_COLUMNS: &str = "mul,add,fma,div,total,fused";

    fn csv(&self) -> String {
        let Cost {
            mul,
            add,
            fma,
            div,
            total,
            fused,
        } = self;
        format!("{mul},{add},{fma},{div},{total},{fused}")
    }
}

/// The cost of one method at one band count. For eq11-rot it includes
/// `normal_frame_angles`, so that the row is the whole cost from
/// (L in world frame, n) to T.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct OpsRow {
    pub method: Method,
    pub bands: u32,
    #[serde(flatten)]
    pub cost: Cost,
    /// The most values live at once in the generated (unfused) code, its
    /// callees expanded ([`crate::ir::max_live`]): its register pressure.
    pub live: usize,
}

/// Binary add/sub/mul and `fma` expressions of each function of `module`, by
/// name, with each callee's count added once per call. Calls are looked up in
/// the top-level block only, which is where shgen's straight-line functions
/// make them.
pub fn naga_counts(module: &naga::Module) -> HashMap<String, OpCount> {
    let mut by_handle: HashMap<naga::Handle<naga::Function>, OpCount> = HashMap::new();
    let mut by_name = HashMap::new();
    // naga keeps functions in dependency order, so callees are counted first.
    for (handle, function) in module.functions.iter() {
        let mut count = OpCount::default();
        for (_, expression) in function.expressions.iter() {
            match expression {
                naga::Expression::Binary {
                    op: naga::BinaryOperator::Multiply,
                    ..
                } => count.mul += 1,
                naga::Expression::Binary {
                    op: naga::BinaryOperator::Add | naga::BinaryOperator::Subtract,
                    ..
                } => count.add += 1,
                naga::Expression::Binary {
                    op: naga::BinaryOperator::Divide,
                    ..
                } => count.div += 1,
                naga::Expression::Math {
                    fun: naga::MathFunction::Fma,
                    ..
                } => count.fma += 1,
                _ => {}
            }
        }
        for statement in function.body.iter() {
            if let naga::Statement::Call { function, .. } = statement {
                count = count + by_handle[function];
            }
        }
        by_handle.insert(handle, count);
        if let Some(name) = &function.name {
            by_name.insert(name.clone(), count);
        }
    }
    by_name
}

/// Counts of every method of `methods` at every band count of `bands` that
/// it supports, ordered by method then band count. `fuse_fma` counts the
/// code generated with products fused into their sums (fma, fms, fnma). Band counts are generated in parallel.
pub fn count(methods: &[Method], bands: &[Bands], fuse_fma: bool) -> Result<Vec<OpsRow>> {
    let per_band: Vec<Result<Vec<OpsRow>>> = std::thread::scope(|scope| {
        let workers: Vec<_> = bands
            .iter()
            .map(|&n| scope.spawn(move || rows_at(n, methods, fuse_fma)))
            .collect();
        workers
            .into_iter()
            .map(|w| {
                w.join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
            .collect()
    });
    let mut rows = Vec::new();
    for band_rows in per_band {
        rows.extend(band_rows?);
    }
    rows.sort_by_key(|r| (r.method, r.bands));
    Ok(rows)
}

/// The rows at `bands` of the methods of `methods` that support it.
fn rows_at(bands: Bands, methods: &[Method], fuse_fma: bool) -> Result<Vec<OpsRow>> {
    let supported: Vec<Method> = methods
        .iter()
        .copied()
        .filter(|m| bands.get() <= m.max_bands())
        .collect();
    if supported.is_empty() {
        return Ok(Vec::new());
    }
    let contents = Contents::library(bands, &supported)?;
    let (counts, fused, live) = plain_and_fused(&contents, fuse_fma, None)?;
    let cost = |counts: &HashMap<FunctionId, OpCount>, method: Method| {
        let ops = counts[&method.function().into()];
        match method {
            Method::Eq11Rot => ops + counts[&Name::NormalFrameAngles.into()],
            _ => ops,
        }
    };
    Ok(supported
        .into_iter()
        .map(|method| OpsRow {
            method,
            bands: bands.get(),
            cost: Cost::new(cost(&counts, method), cost(&fused, method)),
            live: live[&method.function().into()],
        })
        .collect())
}

type Counts = HashMap<FunctionId, OpCount>;

/// The checked counts of `contents` as asked (fused when `fuse_fma`), and
/// fused: two optimisations of one unoptimised module; and each function's
/// most live values as asked.
fn plain_and_fused(
    contents: &Contents,
    fuse_fma: bool,
    triple: Option<TripleProduct>,
) -> Result<(Counts, Counts, HashMap<FunctionId, usize>)> {
    let request = |fuse_fma| {
        Request::new(contents.clone())
            .with_include(true)
            .with_fuse_fma(fuse_fma)
            .with_triple(triple)
            .with_command_line("shgen ops")
    };
    let fused_request = request(true);
    let meaning = generate::unoptimised(&fused_request);
    let (fused, fused_live) = checked_counts(&fused_request, &meaning)?;
    let (plain, live) = match fuse_fma {
        true => (fused.clone(), fused_live),
        false => checked_counts(&request(false), &meaning)?,
    };
    Ok((plain, fused, live))
}

/// IR counts of the functions `request` generates from `meaning`, after
/// checking that naga counts the same in the emitted WGSL, and their most
/// live values.
fn checked_counts(
    request: &Request,
    meaning: &Module,
) -> Result<(Counts, HashMap<FunctionId, usize>)> {
    let bands = request.bands();
    let fail = |e: Error| e.context(format!("{bands} bands"));
    let module = generate::optimised(request, meaning);
    let text = generate::wgsl(request, &module).map_err(fail)?;
    let (parsed, _) = backends::parse(&text).map_err(fail)?;
    let ir = OpCount::of_module(&module);
    let naga = naga_counts(&parsed);
    for (name, ir_count) in &ir {
        let emitted = format!("{}{name}", request.prefix());
        if naga.get(&emitted) != Some(ir_count) {
            return Err(Error::internal(format!(
                "{bands} bands: {name} counts {ir_count:?} in the IR but {:?} in naga's parse of the WGSL",
                naga.get(&emitted)
            )));
        }
    }
    let live = module.ids().map(|id| (id, max_live(&module, id))).collect();
    Ok((ir, live))
}

/// The cost of one product at one band count in the zonal and triple tables.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ProductRow {
    /// `mul_cos (eq11)`, `triple (eq5)`, a zonal spec, the spec and
    /// `world`, or a triple-product algorithm.
    pub product: String,
    pub bands: u32,
    #[serde(flatten)]
    pub cost: Cost,
}

/// The products by each zonal function of `kernels` at each band count:
/// `mul_<k>` in the normal frame and `mul_<k>_world` with
/// `normal_frame_angles`, beside eq11's `mul_cos` and the triple product
/// (Eq. 5, up to its 9 bands) that a product by cos·V takes otherwise.
pub fn zonal_count(
    kernels: &[ZonalKernel],
    bands: &[Bands],
    fuse_fma: bool,
) -> Result<Vec<ProductRow>> {
    let mut rows = Vec::new();
    for &n in bands {
        let mut methods = vec![Method::Eq11];
        if n.get() <= Method::Eq5.max_bands() {
            methods.push(Method::Eq5);
        }
        let contents = Contents::library_with_zonal(n, &methods, kernels)?;
        let (counts, fused, _) = plain_and_fused(&contents, fuse_fma, None)?;
        let mut row = |product: String, cost: &dyn Fn(&Counts) -> OpCount| {
            rows.push(ProductRow {
                product,
                bands: n.get(),
                cost: Cost::new(cost(&counts), cost(&fused)),
            })
        };
        row(format!("{} (eq11)", Name::MulCos), &|c| {
            c[&Name::MulCos.into()]
        });
        if counts.contains_key(&Name::Triple.into()) {
            row(format!("{} (eq5)", Name::Triple), &|c| {
                c[&Name::Triple.into()]
            });
        }
        for &kernel in kernels {
            row(kernel.to_string(), &|c| c[&Name::MulZonal(kernel).into()]);
            row(format!("{kernel} world"), &|c| {
                c[&Name::MulZonalWorld(kernel).into()] + c[&Name::NormalFrameAngles.into()]
            });
        }
    }
    Ok(rows)
}

/// The triple product by each algorithm of `algorithms` at each band count
/// of `bands` up to [`methods::TRIPLE_MAX_BANDS`], as eq5's library holds it.
pub fn triple_count(
    algorithms: &[TripleProduct],
    bands: &[Bands],
    fuse_fma: bool,
) -> Result<Vec<ProductRow>> {
    let mut rows = Vec::new();
    for &n in bands
        .iter()
        .filter(|n| n.get() <= methods::TRIPLE_MAX_BANDS)
    {
        let contents = Contents::library(n, &[Method::Eq5])?;
        for &algorithm in algorithms {
            let (counts, fused, _) = plain_and_fused(&contents, fuse_fma, Some(algorithm))?;
            let triple = Name::Triple.into();
            rows.push(ProductRow {
                product: algorithm.name().to_string(),
                bands: n.get(),
                cost: Cost::new(counts[&triple], fused[&triple]),
            });
        }
    }
    Ok(rows)
}

/// The triple table: one line per band count, one column per algorithm
/// (multiplies / total / fused), the default, and Snyder's published multiplies.
pub fn triple_table(rows: &[ProductRow]) -> String {
    let (algorithms, lines) = grid(
        rows,
        |r| (r.product.as_str(), r.bands),
        |r| format!("{} / {} / {}", r.cost.mul, r.cost.total, r.cost.fused),
        |n| {
            vec![
                TripleProduct::default_for(n).name().to_string(),
                anchors(n).0.map_or("-".to_string(), |m| m.to_string()),
            ]
        },
    );
    let mut header = vec!["N".to_string()];
    header.extend(algorithms.iter().map(|a| a.to_string()));
    header.push("default".to_string());
    header.push("Snyder factored†".to_string());
    let mut out = "Operations of the triple product a ⊗ b (Eq. 5) per band count N: multiplies / total / fused\n\n".to_string();
    out += &aligned(&header, &lines);
    out += &format!("\n{COUNTED}\n");
    out += "total: mul + add + fma + div as generated; fused: the instructions left once a·b ± c is fused into fma (what --fma emits, and what spirv-opt -O leaves).\n";
    out += "† Published multiplies of Snyder 2006's factored product (docs/math.md), not computed here.\n";
    out
}

/// The zonal table: one line per band count, one column of total
/// operations per product.
pub fn zonal_table(rows: &[ProductRow]) -> String {
    let fused = rows.iter().any(|r| r.cost.fma > 0);
    let (products, lines) = grid(
        rows,
        |r| (r.product.as_str(), r.bands),
        |r| r.cost.total.to_string(),
        |_| Vec::new(),
    );
    let mut header = vec!["N".to_string()];
    header.extend(products.iter().map(|p| p.to_string()));
    let mut out = title(
        fused,
        "T = P_N[L·f] per band count N, f zonal about the normal",
    );
    out += &aligned(&header, &lines);
    out += &format!("\n{COUNTED}\n");
    out += &format!(
        "A spec alone is its product in the normal frame, mul_zonal_<name>(l); `world` adds the zxzxz rotation and {}(n).\n",
        Name::NormalFrameAngles
    );
    out
}

/// One CSV line per product and band count, with the columns of [`product_json`].
pub fn product_csv(rows: &[ProductRow]) -> String {
    let lines = rows.iter().map(|r| format!("{},{}", r.product, r.bands));
    csv_of("product", lines, rows.iter().map(|r| r.cost))
}

/// `[{"product":…,"bands":…,"mul":…,"add":…,"fma":…,"div":…,"total":…,"fused":…}, …]`.
pub fn product_json(rows: &[ProductRow]) -> String {
    json_lines(rows)
}

/// Right-aligned columns under `header`, ` | ` between them.
fn aligned(header: &[String], lines: &[Vec<String>]) -> String {
    let widths: Vec<usize> = (0..header.len())
        .map(|c| {
            std::iter::once(header)
                .chain(lines.iter().map(Vec::as_slice))
                .map(|l| l[c].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let format_line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(c, &w)| format!("{}{c}", " ".repeat(w - c.chars().count())))
            .collect();
        padded.join(" | ").trim_end().to_string() + "\n"
    };
    let rule: Vec<String> = widths.iter().map(|&w| "-".repeat(w)).collect();
    let mut out = format_line(header);
    out += &rule.join("-+-");
    out += "\n";
    for line in lines {
        out += &format_line(line);
    }
    out
}

/// The published anchors at `bands`: Snyder's factored product and
/// `XMSHMultiply`, both multiplies only.
fn anchors(bands: u32) -> (Option<u64>, Option<u64>) {
    let snyder = SNYDER_FACTORED_MULS
        .iter()
        .find(|&&(n, _)| n == bands)
        .map(|&(_, muls)| muls);
    let xm = snyder.filter(|_| bands <= XM_SH_MULTIPLY_MAX_BANDS);
    (snyder, xm)
}

fn distinct<T: PartialEq + Copy>(values: impl Iterator<Item = T>) -> Vec<T> {
    let mut out = Vec::new();
    for v in values {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// The band counts of `rows`, ascending.
fn sorted_bands<'a, R>(rows: &'a [R], bands: impl Fn(&'a R) -> u32) -> Vec<u32> {
    let mut sorted = distinct(rows.iter().map(bands));
    sorted.sort_unstable();
    sorted
}

/// The columns of a table, each key of `rows` in first-seen order
/// (`key_bands` gives a row's column key and band count), and its lines:
/// one per band count, ascending, with N, each column's `cell` (`-` where
/// no row has it), then `extra(N)`.
fn grid<'a, R, K: PartialEq + Copy>(
    rows: &'a [R],
    key_bands: impl Fn(&'a R) -> (K, u32),
    cell: impl Fn(&R) -> String,
    extra: impl Fn(u32) -> Vec<String>,
) -> (Vec<K>, Vec<Vec<String>>) {
    let keys = distinct(rows.iter().map(|r| key_bands(r).0));
    let lines = sorted_bands(rows, |r| key_bands(r).1)
        .into_iter()
        .map(|n| {
            let mut line = vec![n.to_string()];
            line.extend(keys.iter().map(|&k| {
                rows.iter()
                    .find(|r| key_bands(r) == (k, n))
                    .map_or("-".to_string(), &cell)
            }));
            line.extend(extra(n));
            line
        })
        .collect();
    (keys, lines)
}

fn footer(rows: &[OpsRow]) -> Vec<String> {
    let mut lines = vec![COUNTED.to_string(), FUSED.to_string()];
    if rows.iter().any(|r| r.method == Method::Eq11Rot) {
        let angles = methods::normal_frame_angles().ops;
        lines.push(format!(
            "eq11-rot: {}(l, angles) plus {}(n) ({} mul, {} add; inverseSqrt and selects not counted), the full cost from (L world, n) to T.",
            Name::MulCosWorld,
            Name::NormalFrameAngles,
            angles.mul, angles.add
        ));
    }
    lines.push("† Published anchor figures, not computed here, multiplies only (docs/math.md): Snyder 2006, factored general SH product (published at N=3 and N=7; the rest by the same method); DirectXMath XMSHMultiply, defined for N=2..6.".to_string());
    lines
}

/// The text table: one line per band count, one column per method whose
/// cells are total / fused operations, then the two anchor columns.
pub fn table(rows: &[OpsRow]) -> String {
    let fused = rows.iter().any(|r| r.cost.fma > 0);
    let cell = |v: Option<u64>| v.map_or("-".to_string(), |v| v.to_string());
    let (methods, lines) = grid(
        rows,
        |r| (r.method, r.bands),
        |r| format!("{} / {}", r.cost.total, r.cost.fused),
        |n| {
            let (snyder, xm) = anchors(n);
            vec![cell(snyder), cell(xm)]
        },
    );
    let mut header = vec!["N".to_string()];
    header.extend(methods.iter().map(|m| m.name().to_string()));
    header.push("Snyder factored†".to_string());
    header.push("XMSHMultiply†".to_string());
    let mut out = title(
        fused,
        "T = P_N[L·cos⁺] per band count N (the paper's Fig. 2)",
    );
    out += &aligned(&header, &lines);
    out += "\n";
    for line in footer(rows) {
        out += &line;
        out += "\n";
    }
    out
}

/// One CSV line per method and band count, with the columns of [`json`].
pub fn csv(rows: &[OpsRow]) -> String {
    let lines = rows
        .iter()
        .map(|r| format!("{},{}", r.method.name(), r.bands));
    let text = csv_of("method", lines, rows.iter().map(|r| r.cost));
    // The live values close each line.
    let mut out = String::new();
    for (line, live) in text
        .lines()
        .zip(std::iter::once("live".to_string()).chain(rows.iter().map(|r| r.live.to_string())))
    {
        out += &format!("{line},{live}\n");
    }
    out
}

/// A CSV of `what,bands` then the cost columns, one line per row.
fn csv_of(
    what: &str,
    keys: impl Iterator<Item = String>,
    costs: impl Iterator<Item = Cost>,
) -> String {
    let mut out = format!("{what},bands,{}\n", Cost::CSV_COLUMNS);
    for (key, cost) in keys.zip(costs) {
        out += &format!("{key},{}\n", cost.csv());
    }
    out
}

/// `[{"method":"eq11","bands":9,"mul":…,"add":…,"fma":…,"div":…,"total":…,"fused":…}, …]`, one
/// object per line: computed rows only, the anchors are not in it.
pub fn json(rows: &[OpsRow]) -> String {
    json_lines(rows)
}

/// A JSON array of `rows`, one object per line.
fn json_lines<T: Serialize>(rows: &[T]) -> String {
    let objects: Vec<String> = rows
        .iter()
        .map(|r| serde_json::to_string(r).expect("rows serialise"))
        .collect();
    format!("[\n{}\n]\n", objects.join(",\n"))
}

/// What the second figure of a cell is.
const FUSED: &str = "a / b: a the operations as generated, b the instructions left once a·b ± c is fused into fma (what --fma emits, and what spirv-opt -O leaves).";

/// Where the counts come from, under each table.
const COUNTED: &str =
    "Counted on the optimised IR and checked against naga's parse of the emitted WGSL.";

/// The first line of a table of the operations of `what`, and a blank line.
fn title(fused: bool, what: &str) -> String {
    let operations = if fused {
        "mul + add + fma"
    } else {
        "mul + add"
    };
    format!("Operations ({operations}) of {what}\n\n")
}

/// A plot of total operations against band count on a logarithmic axis: one
/// line per method and the anchors, with a legend. Zero totals, which a
/// logarithmic axis cannot show, are left out.
#[cfg(feature = "gpu")]
pub fn svg(rows: &[OpsRow]) -> Result<String> {
    let mut text = String::new();
    draw(rows, &mut text).map_err(|e| Error::internal(format!("cannot draw the plot: {e}")))?;
    Ok(text)
}

#[cfg(feature = "gpu")]
type DrawResult = Result<(), Box<dyn std::error::Error>>;

#[cfg(feature = "gpu")]
fn draw(rows: &[OpsRow], text: &mut String) -> DrawResult {
    let bands = sorted_bands(rows, |r| r.bands);
    let (first, last) = (bands[0], bands[bands.len() - 1]);
    let anchor_points: Vec<(u32, u64)> = bands
        .iter()
        .filter_map(|&n| anchors(n).0.map(|m| (n, m)))
        .collect();
    let values = rows
        .iter()
        .map(|r| r.cost.total)
        .chain(anchor_points.iter().map(|&(_, m)| m));
    let top = values.max().unwrap_or(1).max(1) as f64;
    let y_range = 1.0..10f64.powf(top.log10().ceil().max(1.0));
    let x_range = first..last.max(first + 1);

    let root = SVGBackend::with_string(text, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Operations of T = P_N[L·cos⁺] per band count",
            ("sans-serif", 22),
        )
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x_range, y_range.log_scale())?;
    chart
        .configure_mesh()
        .x_desc("bands N")
        .y_desc("operations (log scale)")
        .y_label_formatter(&|v| format!("{v:.0}"))
        .x_labels((last - first + 1) as usize)
        .draw()?;

    let methods = distinct(rows.iter().map(|r| r.method));
    for (i, &method) in methods.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let points: Vec<(u32, f64)> = rows
            .iter()
            .filter(|r| r.method == method && r.cost.total > 0)
            .map(|r| (r.bands, r.cost.total as f64))
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?
            .label(method.name())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(PointSeries::of_element(
            points,
            3,
            color.filled(),
            &|c, s, st| Circle::new(c, s, st),
        ))?;
    }

    let snyder: Vec<(u32, f64)> = anchor_points.iter().map(|&(n, m)| (n, m as f64)).collect();
    let xm: Vec<(u32, f64)> = snyder
        .iter()
        .copied()
        .filter(|&(n, _)| n <= XM_SH_MULTIPLY_MAX_BANDS)
        .collect();
    chart
        .draw_series(DashedLineSeries::new(snyder, 8, 4, BLACK.stroke_width(2)))?
        .label("Snyder factored product (published, mul only)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    let hollow = BLACK.stroke_width(1);
    chart
        .draw_series(
            xm.into_iter()
                .map(|p| EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], hollow)),
        )?
        .label("XMSHMultiply (published, mul only)")
        .legend(move |(x, y)| Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], hollow));

    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
