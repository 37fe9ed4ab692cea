//! Arithmetic cost of each method of T = P_N[L·cos⁺] per band count: the
//! paper's Fig. 2 as a table, CSV, JSON or an SVG plot.
//!
//! Every count is taken on the optimised IR and checked against naga's parse
//! of the emitted WGSL, so the figures are those of the shipped code.

use std::collections::HashMap;

use serde::Serialize;

use crate::backends;
use crate::bands::Bands;
use crate::brackets::ZonalKernel;
use crate::error::{Error, Result};
use crate::generate::{Contents, ModuleOptions, Pipeline, Request};
use crate::ir::{FunctionId, Module, Name, OpCount, max_live};
use crate::methods::{self, Method, TripleProduct};

mod format;
#[cfg(feature = "gpu")]
mod plot;

pub use format::{
    csv, json, product_csv, product_json, rotation_table, table, triple_table, zonal_table,
};
#[cfg(feature = "gpu")]
pub use plot::svg;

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
    /// Built-ins: square roots, inverse square roots, magnitudes, clamps,
    /// exp2 and log2 (eq11-rot's `normal_frame_angles` takes one
    /// inverseSqrt).
    pub builtin: u64,
    /// mul + add + fma + div + builtin.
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
            builtin: ops.builtin,
            total: ops.total(),
            fused: fused.total(),
        }
    }

    const CSV_COLUMNS: &str = "mul,add,fma,div,builtin,total,fused";

    fn csv(&self) -> String {
        let Cost {
            mul,
            add,
            fma,
            div,
            builtin,
            total,
            fused,
        } = self;
        format!("{mul},{add},{fma},{div},{builtin},{total},{fused}")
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

/// Binary add/sub/mul, `fma` and built-in expressions of each function of `module`, by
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
                naga::Expression::Math {
                    fun:
                        naga::MathFunction::Sqrt
                        | naga::MathFunction::InverseSqrt
                        | naga::MathFunction::Abs
                        | naga::MathFunction::Max
                        | naga::MathFunction::Min
                        | naga::MathFunction::Pow,
                    ..
                } => count.builtin += 1,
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
    let checked = Request::of(contents.clone()).triple(triple).check()?;
    let meaning = Pipeline::new(&checked).meaning().clone();
    let bands = contents.bands();
    let (fused, fused_live) = checked_counts(&meaning, bands, true)?;
    let (plain, live) = match fuse_fma {
        true => (fused.clone(), fused_live),
        false => checked_counts(&meaning, bands, false)?,
    };
    Ok((plain, fused, live))
}

/// IR counts of the functions the pipeline makes of `meaning` at `bands`
/// (fused when `fuse_fma`), after checking that naga counts the same in
/// the emitted WGSL, and their most live values.
fn checked_counts(
    meaning: &Module,
    bands: Bands,
    fuse_fma: bool,
) -> Result<(Counts, HashMap<FunctionId, usize>)> {
    let fail = |e: Error| e.context(format!("{bands} bands"));
    let options = ModuleOptions {
        fuse_fma,
        ..ModuleOptions::new(bands)
    };
    let pipeline = Pipeline::of_module(meaning.clone(), &options);
    let module = pipeline.optimised();
    let text = pipeline.wgsl().map_err(fail)?;
    let (parsed, _) = backends::parse(&text).map_err(fail)?;
    let ir = OpCount::of_module(module);
    let naga = naga_counts(&parsed);
    for (name, ir_count) in &ir {
        let emitted = format!("{}{name}", options.prefix);
        if naga.get(&emitted) != Some(ir_count) {
            return Err(Error::internal(format!(
                "{bands} bands: {name} counts {ir_count:?} in the IR but {:?} in naga's parse of the WGSL",
                naga.get(&emitted)
            )));
        }
    }
    let live = module.ids().map(|id| (id, max_live(module, id))).collect();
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

/// `rotate_matrix` at each band count, beside the textbook path it is
/// measured against (Euler angles from the matrix, then zxzxz:
/// `rotate_matrix_euler`), a dense block-diagonal matrix applied
/// (Σ(2l+1)² multiplies, by formula) and what building its blocks from the
/// matrix costs (`rotation_blocks`, from 2 bands), once per matrix.
pub fn rotation_count(bands: &[Bands], fuse_fma: bool) -> Result<Vec<ProductRow>> {
    let mut rows = Vec::new();
    for &n in bands {
        let mut names = vec![Name::RotateMatrix, Name::RotateMatrixEuler];
        if n.get() >= 2 {
            names.push(Name::RotationBlocks);
        }
        let meaning = methods::registry::module_of(&names, n.get());
        let (plain, _) = checked_counts(&meaning, n, fuse_fma)?;
        let (fused, _) = checked_counts(&meaning, n, true)?;
        for &name in &names[..2] {
            rows.push(ProductRow {
                product: name.to_string(),
                bands: n.get(),
                cost: Cost::new(plain[&name.into()], fused[&name.into()]),
            });
        }
        let sizes = (0..n.get()).map(|l| u64::from(2 * l + 1));
        let (entries, sums) = sizes.fold((0, 0), |(e, s), k| (e + k * k, s + k * (k - 1)));
        let dense = |fuse: bool| match fuse {
            true => OpCount {
                mul: entries - sums,
                fma: sums,
                ..OpCount::default()
            },
            false => OpCount {
                mul: entries,
                add: sums,
                ..OpCount::default()
            },
        };
        rows.push(ProductRow {
            product: "dense".to_string(),
            bands: n.get(),
            cost: Cost::new(dense(fuse_fma), dense(true)),
        });
        let blocks = Name::RotationBlocks.into();
        rows.push(ProductRow {
            product: Name::RotationBlocks.to_string(),
            bands: n.get(),
            cost: match n.get() {
                1 => Cost::new(OpCount::default(), OpCount::default()),
                _ => Cost::new(plain[&blocks], fused[&blocks]),
            },
        });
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
