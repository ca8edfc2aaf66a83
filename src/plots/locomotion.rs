//! The free capsule's speed against load, one line per wall model.

use plotters::prelude::*;

use super::*;

/// One wall model's speed–load curve for [`speed_load_svg`].
#[derive(Debug, Clone, Copy)]
pub struct SpeedLoad<'a> {
    /// Legend label, e.g. `"kv-coulomb"`.
    pub label: &'a str,
    /// `(load N, speed m/s)` points, load increasing (non-finite points are dropped).
    pub points: &'a [(f64, f64)],
    /// The stall load, N, marked on the load axis when given.
    pub stall_n: Option<f64>,
}

/// The speed–load curves (mm/s against N), with each stall load marked and the paper's
/// measured 3.08 mm/s as a grey line. An empty curve draws nothing but its legend entry.
pub fn speed_load_svg(curves: &[SpeedLoad<'_>]) -> anyhow::Result<String> {
    let series: Vec<Vec<(f64, f64)>> = curves
        .iter()
        .map(|c| clean(c.points.iter().map(|&(f, v)| (f, v * 1e3))))
        .collect();
    let height = 520;
    let x_hi = series
        .iter()
        .flatten()
        .map(|p| p.0)
        .chain(curves.iter().filter_map(|c| c.stall_n))
        .fold(0.0f64, f64::max)
        .max(0.1)
        * 1.05;
    let y = span(
        series.iter().flatten().map(|p| p.1).chain([0.0, 3.08]),
        legend_headroom(curves.len() + 1, height),
    );
    render((900, height), "Free capsule: speed against load", |area| {
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .set_label_area_size(LabelAreaPosition::Left, 70)
            .set_label_area_size(LabelAreaPosition::Bottom, 50)
            .build_cartesian_2d(0.0..x_hi, y.0..y.1)?;
        chart
            .configure_mesh()
            .light_line_style(GRID)
            .bold_line_style(GRID)
            .x_desc("constant load (N)")
            .y_desc("mean speed (mm/s)")
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .x_label_formatter(&|v| super::tick(*v))
            .y_label_formatter(&|v| super::tick(*v))
            .draw()?;
        let paper = GREY.stroke_width(1);
        chart
            .draw_series(LineSeries::new(vec![(0.0, 3.08), (x_hi, 3.08)], paper))?
            .label("the paper's measured 3.08 mm/s")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], paper));
        for (i, (c, pts)) in curves.iter().zip(series).enumerate() {
            let style = PALETTE[i % PALETTE.len()].stroke_width(2);
            let marks = pts.clone();
            let label = match c.stall_n {
                Some(s) => format!("{} (simulated; stall {} N)", c.label, num(s)),
                None => format!("{} (did not settle)", c.label),
            };
            chart
                .draw_series(LineSeries::new(pts, style))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            chart.draw_series(
                marks
                    .into_iter()
                    .map(|p| Circle::new(p, 3, PALETTE[i % PALETTE.len()].filled())),
            )?;
            if let Some(s) = c.stall_n {
                chart.draw_series(std::iter::once(TriangleMarker::new(
                    (s, 0.0),
                    6,
                    PALETTE[i % PALETTE.len()].filled(),
                )))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, LABEL_SIZE))
            .draw()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_load_svg_draws_both_curves_and_no_nan() {
        let a = [(0.0, 1.4e-3), (0.5, 1.1e-3), (1.16, f64::NAN)];
        let svg = speed_load_svg(&[
            SpeedLoad {
                label: "kv-coulomb",
                points: &a,
                stall_n: Some(1.16),
            },
            SpeedLoad {
                label: "paper",
                points: &[],
                stall_n: None,
            },
        ])
        .unwrap();
        assert!(
            svg.starts_with("<svg") && !svg.contains("NaN"),
            "{}",
            &svg[..80]
        );
        assert!(svg.contains("stall 1.160 N") && svg.contains("paper (did not settle)"));
    }
}
