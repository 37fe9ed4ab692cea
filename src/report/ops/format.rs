//! The op counts as tables laid out like the paper's, CSV and JSON.

use serde::Serialize;

use super::{Cost, OpsRow, ProductRow, SNYDER_FACTORED_MULS, XM_SH_MULTIPLY_MAX_BANDS};
use crate::ir::Name;
use crate::methods::{self, Method, TripleProduct};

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
    out += "total: mul + add + fma + div + built-ins as generated; fused: the instructions left once a·b ± c is fused into fma (what --fma emits, and what spirv-opt -O leaves).\n";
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

/// The rotation table: one line per band count, multiplies / total
/// operations per way of turning N bands by a matrix.
pub fn rotation_table(rows: &[ProductRow]) -> String {
    let fused = rows.iter().any(|r| r.cost.fma > 0);
    let (products, lines) = grid(
        rows,
        |r| (r.product.as_str(), r.bands),
        |r| format!("{} / {}", r.cost.mul, r.cost.total),
        |_| Vec::new(),
    );
    let mut header = vec!["N".to_string()];
    header.extend(products.iter().map(|p| p.to_string()));
    let mut out = title(
        fused,
        "SH turned by a 3×3 rotation matrix per band count N: multiplies / total",
    );
    out += &aligned(&header, &lines);
    out += &format!("\n{COUNTED}\n");
    out += &format!(
        "{} takes bands 1 and 2 from the matrix's entries and the rest by zxzxz; {} extracts Euler angles from the matrix and turns every band by zxzxz; dense applies a block-diagonal matrix already built (by formula); {} builds that matrix's blocks from the matrix, once per matrix, so that k sets turned by one matrix cost {} + k·dense against k·{}.\n",
        Name::RotateMatrix,
        Name::RotateMatrixEuler,
        Name::RotationBlocks,
        Name::RotationBlocks,
        Name::RotateMatrix,
    );
    out
}

/// One CSV line per product and band count, with the columns of [`product_json`].
pub fn product_csv(rows: &[ProductRow]) -> String {
    let lines = rows.iter().map(|r| format!("{},{}", r.product, r.bands));
    csv_of("product", lines, rows.iter().map(|r| r.cost))
}

/// `[{"product":…,"bands":…,"mul":…,"add":…,"fma":…,"div":…,"builtin":…,"total":…,"fused":…}, …]`.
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
pub(super) fn anchors(bands: u32) -> (Option<u64>, Option<u64>) {
    let snyder = SNYDER_FACTORED_MULS
        .iter()
        .find(|&&(n, _)| n == bands)
        .map(|&(_, muls)| muls);
    let xm = snyder.filter(|_| bands <= XM_SH_MULTIPLY_MAX_BANDS);
    (snyder, xm)
}

pub(super) fn distinct<T: PartialEq + Copy>(values: impl Iterator<Item = T>) -> Vec<T> {
    let mut out = Vec::new();
    for v in values {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// The band counts of `rows`, ascending.
pub(super) fn sorted_bands<'a, R>(rows: &'a [R], bands: impl Fn(&'a R) -> u32) -> Vec<u32> {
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
            "eq11-rot: {}(l, angles) plus {}(n) ({} mul, {} add, {} inverseSqrt; selects not counted), the full cost from (L world, n) to T.",
            Name::MulCosWorld,
            Name::NormalFrameAngles,
            angles.mul, angles.add, angles.builtin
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

/// `[{"method":"eq11","bands":9,"mul":…,"add":…,"fma":…,"div":…,"builtin":…,"total":…,"fused":…}, …]`, one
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
