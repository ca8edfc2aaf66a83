//! The heat maps of the ideal model over the duty fractions: the duty map and the ripple map.

use anyhow::bail;
use capsule::sweep::SweepPoint;
use plotters::prelude::*;

use super::*;

fn ramp(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let m = stops.len() - 1;
    let x = t * m as f64;
    let i = (x.floor() as usize).min(m - 1);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Diverging blue–white–red (ColorBrewer RdBu reversed) over `[−1, 1]`.
fn diverging(t: f64) -> RGBColor {
    ramp(
        &[
            (0x21, 0x66, 0xac),
            (0x92, 0xc5, 0xde),
            (0xf7, 0xf7, 0xf7),
            (0xf4, 0xa5, 0x82),
            (0xb2, 0x18, 0x2b),
        ],
        0.5 * (t + 1.0),
    )
}

/// Sequential (viridis) over `[0, 1]`.
fn sequential(t: f64) -> RGBColor {
    ramp(
        &[
            (0x44, 0x01, 0x54),
            (0x3b, 0x52, 0x8b),
            (0x21, 0x91, 0x8c),
            (0x5e, 0xc9, 0x62),
            (0xfd, 0xe7, 0x25),
        ],
        t,
    )
}

/// Smallest positive gap between sorted distinct values (1 when there is none).
fn lattice_step(values: &mut Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
    values
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .min(1.0)
}

/// A vertical colour bar for `colour(v)` over `[lo, hi]`.
fn colour_bar(
    area: &Area<'_>,
    caption: &str,
    (lo, hi): (f64, f64),
    colour: &dyn Fn(f64) -> RGBColor,
) -> Result<(), DrawError> {
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_top(30)
        .margin_bottom(48)
        .caption(caption, (FONT, LABEL_SIZE))
        .set_label_area_size(LabelAreaPosition::Right, 62)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&|v| super::tick(*v))
        .label_style((FONT, LABEL_SIZE))
        .draw()?;
    let bands = 64;
    chart.draw_series((0..bands).map(|j| {
        let v0 = lo + (hi - lo) * j as f64 / bands as f64;
        let v1 = lo + (hi - lo) * (j + 1) as f64 / bands as f64;
        Rectangle::new([(0.0, v0), (1.0, v1)], colour(0.5 * (v0 + v1)).filled())
    }))?;
    Ok(())
}

/// Heat map of the mean normalised ideal thrust `T / (n μk N)` (which equals `Δd` exactly)
/// over the duty fractions `(d_ret, d_adv)` of a [`capsule::sweep::duty_map`], one cell per
/// grid point, on a diverging blue–white–red scale symmetric about 0, with a colour bar.
/// Only the first point's `(k, n)` slice is drawn (the sweep may hold several; the mean does
/// not depend on them). `design`, when given, marks the design's `(d_ret, d_adv)`.
/// An empty sweep is an error. The SVG holds one `<rect>` per cell (about 90 bytes each).
pub fn duty_map_svg(points: &[SweepPoint], design: Option<(f64, f64)>) -> anyhow::Result<String> {
    let Some(first) = points.first() else {
        bail!("duty map: the sweep holds no points");
    };
    let slice: Vec<&SweepPoint> = points
        .iter()
        .filter(|p| p.jumps == first.jumps && p.sliders == first.sliders)
        .filter(|p| p.retract.is_finite() && p.advance.is_finite() && p.mean_normalized.is_finite())
        .collect();
    if slice.is_empty() {
        bail!("duty map: no point with finite fractions and mean");
    }
    let step = {
        let mut v: Vec<f64> = slice.iter().flat_map(|p| [p.retract, p.advance]).collect();
        lattice_step(&mut v)
    };
    let half = 0.5 * step;
    let bound = slice
        .iter()
        .map(|p| p.mean_normalized.abs())
        .fold(0.0, f64::max);
    let bound = if bound > 0.0 { bound } else { 1.0 };
    let (x_lo, x_hi) = slice
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.retract), b.max(p.retract))
        });
    let (y_lo, y_hi) = slice
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.advance), b.max(p.advance))
        });
    let title = format!(
        "Duty map: ideal mean thrust / (n μk N), k = {}, n = {}",
        first.jumps, first.sliders
    );
    render((860, 720), &title, |area| {
        let (map, bar) = area.split_horizontally(740);
        let mut chart = ChartBuilder::on(&map)
            .margin(8)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((x_lo - half)..(x_hi + half), (y_lo - half)..(y_hi + half))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("retract fraction d_ret")
            .y_desc("advance fraction d_adv")
            .x_label_formatter(&|v| super::tick(*v))
            .y_label_formatter(&|v| super::tick(*v))
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .draw()?;
        chart.draw_series(slice.iter().map(|p| {
            let c = diverging(p.mean_normalized / bound);
            Rectangle::new(
                [
                    (p.retract - half, p.advance - half),
                    (p.retract + half, p.advance + half),
                ],
                c.filled(),
            )
        }))?;
        if let Some((r, a)) = design.filter(|d| d.0.is_finite() && d.1.is_finite()) {
            chart.draw_series([Circle::new((r, a), 7, BLACK.stroke_width(2))])?;
            chart.draw_series([Text::new("design", (r, a), (FONT, LABEL_SIZE))])?;
        }
        colour_bar(&bar, "T / (n μk N)", (-bound, bound), &|v| {
            diverging(v / bound)
        })
    })
}

/// Largest ripple cv on the colour scale of [`ripple_map_svg`]; larger values get the top
/// colour (the colour bar says so).
pub const RIPPLE_CV_CAP: f64 = 1.0;

/// Heat map of the ideal ripple cv (std / |mean|) of a [`capsule::sweep::ripple_map`]:
/// x = `Δd` (dwell-free points only, `d_ret + d_adv = 1`, as in the paper's Fig. 5b), one
/// row per slider count `n` for the first point's `k` — or, when the sweep holds a single `n`,
/// one row per `k` for that `n`. Sequential (viridis) scale from 0 to the largest cv, capped
/// at [`RIPPLE_CV_CAP`]; cells where the mean is 0 (cv undefined) are grey. `design_asymmetry`,
/// when given, is drawn as a vertical line. An empty sweep, or one without dwell-free points,
/// is an error.
pub fn ripple_map_svg(
    points: &[SweepPoint],
    design_asymmetry: Option<f64>,
) -> anyhow::Result<String> {
    let free: Vec<&SweepPoint> = points
        .iter()
        .filter(|p| (p.retract + p.advance - 1.0).abs() <= 1e-9 && p.asymmetry().is_finite())
        .collect();
    let Some(first) = free.first() else {
        if points.is_empty() {
            bail!("ripple map: the sweep holds no points");
        }
        bail!("ripple map: the sweep holds no dwell-free points (d_ret + d_adv = 1)");
    };
    let mut ns: Vec<usize> = free
        .iter()
        .filter(|p| p.jumps == first.jumps)
        .map(|p| p.sliders)
        .collect();
    ns.sort_unstable();
    ns.dedup();
    let by_n = ns.len() > 1;
    let (rows, slice, row_of, axis_name, title): (Vec<String>, Vec<&SweepPoint>, Vec<usize>, _, _) =
        if by_n {
            let slice: Vec<&SweepPoint> = free
                .iter()
                .copied()
                .filter(|p| p.jumps == first.jumps)
                .collect();
            let row_of = slice
                .iter()
                .map(|p| ns.binary_search(&p.sliders).unwrap_or(0))
                .collect();
            (
                ns.iter().map(|n| n.to_string()).collect(),
                slice,
                row_of,
                "sliders n",
                format!(
                    "Ripple map: ideal thrust cv over Δd and n, k = {}",
                    first.jumps
                ),
            )
        } else {
            let slice: Vec<&SweepPoint> = free
                .iter()
                .copied()
                .filter(|p| p.sliders == first.sliders)
                .collect();
            let mut ks: Vec<u32> = slice.iter().map(|p| p.jumps).collect();
            ks.sort_unstable();
            ks.dedup();
            let row_of = slice
                .iter()
                .map(|p| ks.binary_search(&p.jumps).unwrap_or(0))
                .collect();
            (
                ks.iter().map(|k| k.to_string()).collect(),
                slice,
                row_of,
                "jumps k",
                format!(
                    "Ripple map: ideal thrust cv over Δd and k, n = {}",
                    first.sliders
                ),
            )
        };
    let step = {
        let mut v: Vec<f64> = slice.iter().map(|p| p.asymmetry()).collect();
        lattice_step(&mut v)
    };
    let half = 0.5 * step;
    let max_cv = slice
        .iter()
        .map(|p| p.ripple_cv)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let top = if max_cv > 0.0 {
        max_cv.min(RIPPLE_CV_CAP)
    } else {
        1e-3
    };
    let clipped = max_cv > RIPPLE_CV_CAP;
    let (x_lo, x_hi) = slice
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.asymmetry()), b.max(p.asymmetry()))
        });
    let n_rows = rows.len();
    let any_nan = slice.iter().any(|p| !p.ripple_cv.is_finite());
    let caption = match (clipped, any_nan) {
        (true, true) => Some(format!(
            "cv above {RIPPLE_CV_CAP} drawn at the top colour; grey: mean 0, cv undefined"
        )),
        (true, false) => Some(format!("cv above {RIPPLE_CV_CAP} drawn at the top colour")),
        (false, true) => Some("grey: mean 0, cv undefined".to_string()),
        (false, false) => None,
    };
    render((860, 640), &title, |area| {
        let (map, bar) = area.split_horizontally(740);
        let y_axis = TickAxis {
            lo: -0.5,
            hi: n_rows as f64 - 0.5,
            ticks: (0..n_rows).map(|i| i as f64).collect(),
        };
        let mut b = ChartBuilder::on(&map);
        b.margin(8).x_label_area_size(44).y_label_area_size(64);
        if let Some(c) = &caption {
            b.caption(c, (FONT, CAPTION_SIZE));
        }
        let mut chart = b.build_cartesian_2d((x_lo - half)..(x_hi + half), y_axis)?;
        let label = |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                rows.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("duty asymmetry Δd = d_ret − d_adv (no dwell)")
            .y_desc(axis_name)
            .y_labels(20)
            .y_label_formatter(&label)
            .x_label_formatter(&|v| super::tick(*v))
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .draw()?;
        chart.draw_series(slice.iter().zip(&row_of).map(|(p, &row)| {
            let c = if p.ripple_cv.is_finite() {
                sequential(p.ripple_cv / top)
            } else {
                NO_DATA
            };
            let (x, y) = (p.asymmetry(), row as f64);
            Rectangle::new([(x - half, y - 0.5), (x + half, y + 0.5)], c.filled())
        }))?;
        if let Some(dd) = design_asymmetry.filter(|v| v.is_finite()) {
            chart.draw_series(LineSeries::new(
                [(dd, -0.5), (dd, n_rows as f64 - 0.5)],
                BLACK.stroke_width(2),
            ))?;
        }
        colour_bar(&bar, "ripple cv", (0.0, top), &|v| sequential(v / top))
    })
}
