//! The contact stress plot: the Hertz peak pressure over θ with the yield onset and the
//! allowable.

use super::*;
use crate::json::ContactJson;

/// The Hertz peak pressure of one slider over a revolution (sampled), with the exact largest
/// value marked at its angle, the weaker material's yield onset and its allowable contact
/// pressure as horizontal lines (MPa; labels to 1 MPa, angles to 0.1°).
pub fn contact_svg(c: &ContactJson) -> anyhow::Result<String> {
    let pts = decimate(
        clean(
            c.theta_deg
                .iter()
                .copied()
                .zip(c.pressure_mpa.iter().copied()),
        ),
        MAX_POINTS_PER_SERIES,
    );
    let height = 520;
    let y = span(
        pts.iter().map(|p| p.1).chain([
            c.max_pressure_mpa,
            c.yield_onset_mpa,
            c.allowable_mpa,
            0.0,
        ]),
        legend_headroom(4, height),
    );
    render(
        (900, height),
        "Hertz contact pressure, tip on cam",
        |area| {
            let mut chart = theta_chart(area, None, y)?;
            theta_mesh(&mut chart, "peak contact pressure p₀ (MPa)")?;
            labelled_line(
                &mut chart,
                pts,
                PALETTE[0],
                2,
                &format!(
                    "p₀ of one slider (sampled); max {} MPa at {}° (exact)",
                    crate::format::to_resolution(c.max_pressure_mpa, 1.0),
                    crate::format::to_resolution(c.max_pressure_at_deg, 0.1)
                ),
            )?;
            for (v, color, label) in [
                (c.yield_onset_mpa, PALETTE[3], "yield onset"),
                (c.allowable_mpa, PALETTE[1], "allowable at 5·10⁷ cycles"),
            ] {
                labelled_line(
                    &mut chart,
                    vec![(0.0, v), (360.0, v)],
                    color,
                    1,
                    &format!("{label} {} MPa", crate::format::to_resolution(v, 1.0)),
                )?;
            }
            chart.draw_series(std::iter::once(Circle::new(
                (c.max_pressure_at_deg, c.max_pressure_mpa),
                5,
                PALETTE[0].filled(),
            )))?;
            legend(&mut chart)
        },
    )
}
