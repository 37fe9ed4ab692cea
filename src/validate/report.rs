//! Text renderings of validation results: one line per function, and markdown.

use super::check::F32_UNIT_ROUNDOFF;
use super::{FunctionReport, Report, triple_suffix};
use crate::ir::Name;
use crate::methods::TripleProduct;

/// Column titles of [`table_line`].
pub const TABLE_HEADER: &str =
    "bands  function                  max_abs    max_rel    tolerance  nan/inf  result";

/// `bands  function  max_abs  max_rel  tolerance(max)  nan/inf  pass/FAIL`.
pub fn table_line(r: &FunctionReport) -> String {
    format!(
        "{:>5}  {:<24}  {:<9.3e}  {:<9.3e}  {:<9.3e}  {:<7}  {}",
        r.bands,
        r.function,
        r.max_abs,
        r.max_rel,
        r.max_tolerance,
        if r.non_finite_mismatches == 0 {
            "ok"
        } else {
            "FAIL"
        },
        if r.pass { "pass" } else { "FAIL" },
    )
}

fn function_title(r: &FunctionReport) -> String {
    match r.method {
        Some(method) => format!("{} ({method})", r.function),
        None => r.function.clone(),
    }
}

impl Report {
    /// A markdown table of f32 error against the f64 reference, per function and band.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "# shgen validate\n\nAdapter: {}. f32 on the GPU against the f64 evaluation of the exact brackets; \
             scaled error is |error| / Σ|terms| (compare with u = 2⁻²⁴ ≈ 6.0e-8). \
             Total {:.1} s.\n\n",
            self.adapter, self.seconds
        );
        out += "| function | bands | max abs error | worst input | max rel error | worst input | max scaled error | worst input | error / tolerance | nan/inf | result |\n";
        out += "|---|---|---|---|---|---|---|---|---|---|---|\n";
        for r in &self.functions {
            out += &format!(
                "| {} | {} | {:.3e} | {} | {:.3e} | {} | {:.3e} | {} | {:.3} | {} | {} |\n",
                function_title(r),
                r.bands,
                r.max_abs,
                r.max_abs_input,
                r.max_rel,
                r.max_rel_input,
                r.max_scaled,
                r.max_scaled_input,
                r.max_error_over_tolerance,
                if r.non_finite_mismatches == 0 {
                    "ok".to_string()
                } else {
                    format!("{} mismatches", r.non_finite_mismatches)
                },
                if r.pass { "pass" } else { "**FAIL**" },
            );
        }
        out + &self.triple_markdown()
    }

    /// The worst scaled error of `triple` per algorithm and band count, when
    /// `validate --triple` ran them, with each one's ratio to Gaunt's.
    fn triple_markdown(&self) -> String {
        let worst = |algorithm: TripleProduct, bands: u32| {
            let name = format!("{}{}", Name::Triple, triple_suffix(algorithm));
            self.functions
                .iter()
                .find(|r| r.function == name && r.bands.get() == bands)
                .map(|r| r.max_scaled)
        };
        let mut bands: Vec<u32> = self.functions.iter().map(|r| r.bands.get()).collect();
        bands.dedup();
        bands.retain(|&n| TripleProduct::ALL.iter().any(|&a| worst(a, n).is_some()));
        if bands.is_empty() {
            return String::new();
        }
        let names: Vec<&str> = TripleProduct::ALL.iter().map(|a| a.name()).collect();
        let mut out = format!(
            "\n## Triple-product algorithms\n\nWorst scaled error of `triple` by each algorithm, against the unoptimised Gaunt product on the same inputs, in units of u = 2⁻²⁴, with the ratio to Gaunt's:\n\n| bands | {} |\n|---|{}\n",
            names.join(" | "),
            "---|".repeat(names.len())
        );
        for n in bands {
            let gaunt = worst(TripleProduct::Gaunt, n);
            let cells: Vec<String> = TripleProduct::ALL
                .iter()
                .map(|&a| match (worst(a, n), gaunt) {
                    (Some(e), Some(g)) if g > 0.0 => {
                        format!("{:.2} u (×{:.2})", e / F32_UNIT_ROUNDOFF, e / g)
                    }
                    (Some(e), _) => format!("{:.2} u", e / F32_UNIT_ROUNDOFF),
                    (None, _) => "-".to_string(),
                })
                .collect();
            out += &format!("| {n} | {} |\n", cells.join(" | "));
        }
        out
    }
}
