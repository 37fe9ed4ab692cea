//! Text renderings of validation results: one line per function, and markdown.

use super::{FunctionReport, Report};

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
        out
    }
}
