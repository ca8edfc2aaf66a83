//! SVG plots of a design (DESIGN.md §7): slider kinematics, slope angles, ideal and
//! viscoelastic thrust, motor torque, and the duty and ripple maps of the ideal model.
//!
//! Every function is pure: it returns the SVG text (plotters' `SVGBackend::with_string`) and
//! the caller writes the file, atomically (`output::write_atomic`). Inputs are SI (m, rad, N,
//! N·m); the plots show mm, degrees, mN·m where that reads better, with the unit on the axis.
//! The cam angle θ is on the x axis in degrees, 0 to 360.
//!
//! Density: a series holds at most [`MAX_POINTS_PER_SERIES`] points. Curves of a law are
//! sampled on a uniform grid of [`LAW_SAMPLES`] angles plus, for every segment, the points
//! just after its start and just before its end (so a corner is drawn as a vertical jump,
//! not a smeared slope) and [`ARC_SAMPLES`] interior points on each arc. Longer series are
//! decimated per pixel column (first, lowest, highest and last point of each of
//! `MAX_POINTS_PER_SERIES / 4` columns), which keeps every jump and extreme. Non-finite
//! points are dropped (the line joins across them), so no `NaN` reaches the SVG.
//!
//! Text is emitted as SVG `<text>` (no font libraries); its layout is estimated, so long
//! labels may overlap slightly in some viewers.

mod contact;
mod locomotion;
mod maps;
mod theta;

pub use self::contact::contact_svg;
pub use self::locomotion::{SpeedLoad, speed_load_svg};
pub use self::maps::{RIPPLE_CV_CAP, duty_map_svg, ripple_map_svg};
pub use self::theta::{kinematics_svg, slope_svg, thrust_svg, torque_svg, torque_without_assist};

use std::f64::consts::TAU;

use anyhow::bail;
use camdesign::{CamLaw, LiftCurve, Segment};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Most points drawn per series (after decimation).
pub const MAX_POINTS_PER_SERIES: usize = 4000;
/// Uniform samples per revolution for curves of a law (0.125°).
pub const LAW_SAMPLES: usize = 2880;
/// Interior samples per arc segment, on top of the uniform grid.
pub const ARC_SAMPLES: usize = 24;
/// Interior samples on each smooth motion-law piece, on top of the uniform grid (its
/// continuous acceleration and jerk drawn as curves, however short the piece).
pub const SMOOTH_SAMPLES: usize = 96;
/// Offset from a joint at which a curve is evaluated on either side of it, rad.
const JOINT_EPS: f64 = 1e-9;

const FONT: &str = "sans-serif";
const TITLE_SIZE: i32 = 24;
const LABEL_SIZE: i32 = 16;
const CAPTION_SIZE: i32 = 16;

/// Series colours (a colour-blind-safe palette: blue, orange, green, red, purple, brown).
const PALETTE: [RGBColor; 6] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
];
const GREY: RGBColor = RGBColor(0x80, 0x80, 0x80);
const GRID: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);
const NO_DATA: RGBColor = RGBColor(0xbb, 0xbb, 0xbb);

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type DrawError = DrawingAreaErrorKind<std::io::Error>;
type ThetaChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickAxis, RangedCoordf64>>;

/// A linear axis over `[lo, hi]` with the given tick values (plotters' own f64 axis picks
/// "nice" steps such as 50°, and its key-point decorator has no label formatter).
#[derive(Debug, Clone)]
struct TickAxis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ranged for TickAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.lo) / (self.hi - self.lo);
        (limit.0 as f64 + f * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let max = hint.max_num_points().max(1);
        let every = self.ticks.len().div_ceil(max).max(1);
        self.ticks.iter().copied().step_by(every).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// A sampled trace over cam angle, for [`thrust_svg`] (e.g. a viscoelastic run's
/// `trace.theta()` and `trace.wall_sum()`).
#[derive(Debug, Clone, Copy)]
pub struct Trace<'a> {
    /// Cam angles, rad, in `[0, 2π)`, increasing.
    pub theta: &'a [f64],
    /// Values at those angles, N. Extra samples beyond the shorter of the two are ignored.
    pub values: &'a [f64],
    /// Legend label, e.g. `"kv-coulomb Σ F_wall"`.
    pub label: &'a str,
}

// ---------------------------------------------------------------------------------------
// helpers

/// Renders a titled SVG of `size` pixels; `draw` fills the area below the title.
fn render(
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area<'_>) -> Result<(), DrawError>,
) -> anyhow::Result<String> {
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        let result = (|| -> Result<(), DrawError> {
            root.fill(&WHITE)?;
            let body = root.titled(title, (FONT, TITLE_SIZE))?;
            draw(&body)?;
            root.present()
        })();
        if let Err(e) = result {
            bail!("cannot draw the plot `{title}`: {e}");
        }
    }
    // `opacity="1"` and a rectangle's `stroke="none"` are SVG's defaults
    Ok(compact_polylines(&s)
        .replace(" opacity=\"1\"", "")
        .replace(" stroke=\"none\"", ""))
}

/// Shrinks every `points="…"` list of the SVG (integer pixel pairs, as plotters writes
/// them): drops repeated points and the middle of three collinear points that lies between
/// its neighbours. The drawing is unchanged (a jump down and back up on one pixel column
/// keeps its extremes); dense samples of a straight line become its two ends.
fn compact_polylines(svg: &str) -> String {
    const KEY: &str = " points=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find(KEY) {
        let start = i + KEY.len();
        let Some(len) = rest[start..].find('"') else {
            break;
        };
        out.push_str(&rest[..start]);
        let list = &rest[start..start + len];
        let parsed: Option<Vec<(i64, i64)>> = list
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
            .collect();
        match parsed {
            Some(pts) => {
                let mut kept: Vec<(i64, i64)> = Vec::with_capacity(pts.len());
                for p in pts {
                    if kept.last() == Some(&p) {
                        continue;
                    }
                    if let [.., a, b] = kept[..] {
                        let (u, v) = ((b.0 - a.0, b.1 - a.1), (p.0 - b.0, p.1 - b.1));
                        let cross = u.0 * v.1 - u.1 * v.0;
                        let dot = u.0 * v.0 + u.1 * v.1;
                        if cross == 0 && dot > 0 {
                            kept.pop();
                        }
                    }
                    kept.push(p);
                }
                for (x, y) in kept {
                    out.push_str(&format!("{x},{y} "));
                }
            }
            None => out.push_str(list),
        }
        rest = &rest[start + len..];
    }
    out.push_str(rest);
    out
}

use crate::format::axis_label as num;

/// Keeps finite points only.
fn clean(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .into_iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// Decimates a series sorted by x to at most `max` points: per column of x, the first,
/// lowest, highest and last point (in their original order).
fn decimate(points: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max || max < 4 {
        return points;
    }
    let columns = max / 4;
    let x0 = points[0].0;
    let x1 = points[points.len() - 1].0;
    let width = (x1 - x0) / columns as f64;
    if !(width > 0.0) {
        return points.into_iter().take(max).collect();
    }
    let column = |x: f64| (((x - x0) / width) as usize).min(columns - 1);
    let mut out = Vec::with_capacity(max);
    let mut i = 0;
    while i < points.len() {
        let c = column(points[i].0);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < points.len() && column(points[j].0) == c {
            if points[j].1 < points[lo].1 {
                lo = j;
            }
            if points[j].1 > points[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let mut keep = [i, lo, hi, j - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(points[k]);
                last = k;
            }
        }
        i = j;
    }
    out
}

/// A finite, non-empty y range covering `values`, padded by 5 % (10 % of the magnitude, or
/// ±1, for a constant), with `headroom` extra space above as a share of the span (room for a
/// legend).
fn span(values: impl IntoIterator<Item = f64>, headroom: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo <= hi) {
        return (-1.0, 1.0 + 2.0 * headroom);
    }
    let scale = lo.abs().max(hi.abs());
    let (lo, hi) = if hi - lo <= 1e-9 * scale || hi - lo < 1e-300 {
        let pad = if scale > 1e-300 { 0.1 * scale } else { 1.0 };
        (lo - pad, hi + pad)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    };
    (lo, hi + headroom * (hi - lo))
}

/// Headroom for a legend of `entries` lines inside a panel `height` pixels high.
fn legend_headroom(entries: usize, height: u32) -> f64 {
    let need = 22.0 * entries as f64 + 16.0;
    let plot = (height as f64 - 70.0).max(60.0);
    let share = (need / plot).min(0.75);
    share / (1.0 - share)
}

/// Cam angles at which to draw a law: the uniform grid, both sides of every joint, and
/// interior points of every arc; sorted, within `[0, 2π)`.
fn law_angles(law: &CamLaw) -> Vec<f64> {
    let r = law.pitch_radius();
    let mut t: Vec<f64> = (0..LAW_SAMPLES)
        .map(|j| TAU * j as f64 / LAW_SAMPLES as f64)
        .collect();
    for g in law.segments() {
        let (a, b) = (g.start() / r, g.end() / r);
        t.push(a + JOINT_EPS.min(0.25 * (b - a)));
        t.push(b - JOINT_EPS.min(0.25 * (b - a)));
        let inner = match g {
            Segment::Arc(_) => ARC_SAMPLES,
            Segment::Smooth(_) => SMOOTH_SAMPLES,
            Segment::Line(_) => 0,
        };
        t.extend((1..inner).map(|j| a + (b - a) * j as f64 / inner as f64));
    }
    t.retain(|v| (0.0..TAU).contains(v));
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// Points of a step function `[start, end) → value` (angles in rad) as a polyline in degrees.
fn step_points(steps: impl IntoIterator<Item = (f64, f64, f64)>) -> Vec<(f64, f64)> {
    let mut pts = Vec::new();
    for (a, b, v) in steps {
        pts.push((a.to_degrees(), v));
        pts.push((b.to_degrees(), v));
    }
    clean(pts)
}

fn theta_axis() -> TickAxis {
    TickAxis {
        lo: 0.0,
        hi: 360.0,
        ticks: (0..=12).map(|i| 30.0 * i as f64).collect(),
    }
}

/// A chart over θ ∈ [0°, 360°] and `y`.
fn theta_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: Option<&str>,
    y: (f64, f64),
) -> Result<ThetaChart<'a, 'b>, DrawError> {
    let mut b = ChartBuilder::on(area);
    b.margin(8).x_label_area_size(40).y_label_area_size(80);
    if let Some(c) = caption {
        b.caption(c, (FONT, CAPTION_SIZE));
    }
    b.build_cartesian_2d(theta_axis(), y.0..y.1)
}

/// A tick label: [`crate::format::clean`] (`12`, not `12.0`; `0`, not `-0.0`).
pub(crate) fn tick(v: f64) -> String {
    crate::format::clean(v)
}

fn theta_mesh(chart: &mut ThetaChart<'_, '_>, y_desc: &str) -> Result<(), DrawError> {
    chart
        .configure_mesh()
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .x_labels(13)
        .x_desc("cam angle θ (°)")
        .y_desc(y_desc)
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| tick(*v))
        .draw()
}

fn legend<'a, 'b: 'a>(chart: &mut ThetaChart<'a, 'b>) -> Result<(), DrawError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, LABEL_SIZE))
        .draw()
}

/// Draws a labelled line series with its legend entry.
fn labelled_line(
    chart: &mut ThetaChart<'_, '_>,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
    label: &str,
) -> Result<(), DrawError> {
    let style = color.stroke_width(width);
    chart
        .draw_series(LineSeries::new(points, style))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
    Ok(())
}

// ---------------------------------------------------------------------------------------
// kinematics and slope

#[cfg(test)]
mod tests;
