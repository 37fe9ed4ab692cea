//! What a scene's rows sum up to: the orderings of its series by RMSE,
//! Eq. 5 against Eq. 11 at the paper's band count, and the time per
//! operation.

use crate::bands::Bands;
use crate::methods::{Method, TripleProduct};

use super::options::{RESOLUTION_X100, RESOLVED_STANDARD_ERRORS};
use super::results::{Ordering, Ratio, Row, TRACKS_WITHIN, TimePerOp};
use super::series::Diffuse;
use super::stats::Ratio as TimeRatio;
use super::{PAPER_BANDS, PAPER_RATIO};

/// The mean of `values` and their sample standard deviation (0 for one value).
pub(super) fn mean_and_deviation(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, variance.sqrt())
}

/// At each band count, the series by their mean RMSE over the references, and each neighbouring
/// pair's gap as a paired difference over the same references.
pub(super) fn orderings(rows: &[Row]) -> Vec<Ordering> {
    let mut bands: Vec<Bands> = rows.iter().map(|r| r.bands).collect();
    bands.sort();
    bands.dedup();
    let mut out = Vec::new();
    for b in bands {
        let mut ranked: Vec<&Row> = rows.iter().filter(|r| r.bands == b).collect();
        let mean = |r: &Row| mean_and_deviation(&r.rmse_by_reference_x100).0;
        ranked.sort_by(|x, y| mean(x).total_cmp(&mean(y)));
        for pair in ranked.windows(2) {
            let (lower, higher) = (pair[0], pair[1]);
            let gaps: Vec<f64> = higher
                .rmse_by_reference_x100
                .iter()
                .zip(&lower.rmse_by_reference_x100)
                .map(|(h, l)| h - l)
                .collect();
            let (gap_x100, deviation) = mean_and_deviation(&gaps);
            // The standard error of the mean gap.
            let uncertainty_x100 = deviation / (gaps.len() as f64).sqrt();
            out.push(Ordering {
                bands: b,
                lower: lower.series.clone(),
                higher: higher.series.clone(),
                gap_x100,
                uncertainty_x100,
                resolved: gaps.len() > 1
                    && gap_x100 > RESOLVED_STANDARD_ERRORS * uncertainty_x100
                    && gap_x100 > RESOLUTION_X100,
            });
        }
    }
    out
}

/// Eq. 5 against Eq. 11 in `rows`, with `eq5_ops` the operations of Eq. 5
/// at [`PAPER_BANDS`] by each triple product.
pub(super) fn eq5_over_eq11(
    rows: &[Row],
    shading_time: Option<TimeRatio>,
    triple: Option<TripleProduct>,
    eq5_ops: impl FnOnce() -> Vec<(TripleProduct, u64)>,
) -> Option<Ratio> {
    let find = |method: Method| {
        rows.iter().find(|r| {
            r.method == Some(method) && r.diffuse == Diffuse::FromProduct && r.bands == PAPER_BANDS
        })
    };
    let (eq5, eq11) = (find(Method::Eq5)?, find(Method::Eq11)?);
    let eq11_ops = eq11.ops.total() as f64;
    let ops_by_triple = eq5_ops()
        .into_iter()
        .map(|(t, ops)| (t, ops as f64 / eq11_ops))
        .collect();
    Some(Ratio {
        bands: PAPER_BANDS,
        triple: triple.unwrap_or(TripleProduct::default_for(PAPER_BANDS.get())),
        shading_time: shading_time?,
        ops: eq5.ops.total() as f64 / eq11_ops,
        ops_by_triple,
        paper_time: PAPER_RATIO,
    })
}

pub(super) fn time_per_op(rows: &[Row]) -> Option<TimePerOp> {
    let at: Vec<&Row> = rows
        .iter()
        .filter(|r| r.bands == PAPER_BANDS && r.window.is_none())
        .collect();
    let by = |r: &&Row| r.ps_per_op.value;
    let fastest = at.iter().min_by(|a, b| by(a).total_cmp(&by(b)))?;
    let slowest = at.iter().max_by(|a, b| by(a).total_cmp(&by(b)))?;
    let spread = slowest.ps_per_op.over(fastest.ps_per_op);
    Some(TimePerOp {
        bands: PAPER_BANDS,
        fastest: fastest.series.clone(),
        fastest_ps: by(fastest),
        slowest: slowest.series.clone(),
        slowest_ps: by(slowest),
        spread,
        tracks: spread.value < TRACKS_WITHIN,
    })
}
