//! The op counts as an SVG plot (plotters), the paper's Fig. 2.

use plotters::prelude::*;

use super::format::{anchors, distinct, sorted_bands};
use super::{OpsRow, XM_SH_MULTIPLY_MAX_BANDS};
use crate::error::{Error, Result};

/// A plot of total operations against band count on a logarithmic axis: one
/// line per method and the anchors, with a legend. Zero totals, which a
/// logarithmic axis cannot show, are left out.
pub fn svg(rows: &[OpsRow]) -> Result<String> {
    let mut text = String::new();
    draw(rows, &mut text).map_err(|e| Error::internal(format!("cannot draw the plot: {e}")))?;
    Ok(text)
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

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
