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

use std::f64::consts::TAU;

use anyhow::bail;
use camdesign::sweep::SweepPoint;
use camdesign::{CamLaw, DriveModel, IdealThrust, LiftCurve, MotorTorque, Segment};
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

/// Four significant digits, without exponent for ordinary magnitudes.
fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    // round to four significant digits first, so 9.999999999999998 reads 10.00
    let v: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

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
        if let Segment::Arc(_) = g {
            t.extend((1..ARC_SAMPLES).map(|j| a + (b - a) * j as f64 / ARC_SAMPLES as f64));
        }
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

/// Lift (mm), velocity (mm/s), acceleration (m/s²) and jerk (m/s³) of one slider over a
/// revolution at constant cam speed `omega` (rad/s), in four stacked panels (one series each,
/// no legend). Sharp corners show as vertical jumps of the velocity; the impulses of the
/// acceleration at a sharp corner, and of the jerk where the acceleration jumps (a line
/// meeting an arc), are outside the model and not drawn — the panels say so.
pub fn kinematics_svg(law: &CamLaw, omega: f64) -> anyhow::Result<String> {
    let angles = law_angles(law);
    let ks: Vec<(f64, camdesign::Kinematics)> = angles
        .iter()
        .map(|&t| (t.to_degrees(), law.kinematics(t, omega)))
        .collect();
    let pick = |f: fn(&camdesign::Kinematics) -> f64| -> Vec<(f64, f64)> {
        decimate(
            clean(ks.iter().map(|(d, k)| (*d, f(k)))),
            MAX_POINTS_PER_SERIES,
        )
    };
    let corners = law.corners().len();
    let has_arcs = law.segments().iter().any(|g| matches!(g, Segment::Arc(_)));
    let notes = [
        None,
        (corners > 0).then(|| format!("jumps at the {corners} sharp corner(s)")),
        (corners > 0).then(|| format!("impulses at the {corners} sharp corner(s) not drawn")),
        (corners > 0 || has_arcs)
            .then(|| "impulses where the acceleration jumps not drawn".to_string()),
    ];
    let panels = [
        ("lift h (mm)", pick(|k| k.displacement * 1e3)),
        ("velocity (mm/s)", pick(|k| k.velocity * 1e3)),
        ("acceleration (m/s²)", pick(|k| k.acceleration)),
        ("jerk (m/s³)", pick(|k| k.jerk)),
    ];
    let title = format!(
        "Slider kinematics at {} rpm (ω = {} rad/s)",
        num(omega * 60.0 / TAU),
        num(omega)
    );
    render((900, 1100), &title, |area| {
        let areas = area.split_evenly((4, 1));
        for ((sub, (desc, pts)), note) in areas.iter().zip(panels).zip(notes) {
            let y = span(pts.iter().map(|p| p.1), 0.0);
            let mut chart = theta_chart(sub, note.as_deref(), y)?;
            theta_mesh(&mut chart, desc)?;
            chart.draw_series(LineSeries::new(pts, PALETTE[0].stroke_width(2)))?;
        }
        Ok(())
    })
}

/// Slope (reversal) angle `β = atan((dh/dθ)/r)` in degrees over a revolution at the contact
/// radii `[r_in, r_p, r_out]` (m), one series per distinct radius (equal radii are drawn once
/// with a merged label), and the limits `(rise_deg, fall_deg)` when given, as horizontal lines
/// at `+rise_deg` (the rise is positive) and `−fall_deg`. The legend lists every series.
pub fn slope_svg(
    law: &CamLaw,
    radii: [f64; 3],
    limits: Option<(f64, f64)>,
) -> anyhow::Result<String> {
    for r in radii {
        if !(r.is_finite() && r > 0.0) {
            bail!("slope plot: contact radius {r} m must be a finite length above 0");
        }
    }
    let names = ["inner", "pitch", "outer"];
    let mut distinct: Vec<(f64, Vec<&str>)> = Vec::new();
    for (r, name) in radii.iter().zip(names) {
        match distinct
            .iter_mut()
            .find(|(q, _)| (q - r).abs() <= 1e-12 * r)
        {
            Some((_, v)) => v.push(name),
            None => distinct.push((*r, vec![name])),
        }
    }
    let angles = law_angles(law);
    let series: Vec<(String, Vec<(f64, f64)>)> = distinct
        .iter()
        .map(|(r, names)| {
            let label = format!("{} r = {} mm", names.join(" = "), num(r * 1e3));
            let pts = angles
                .iter()
                .map(|&t| (t.to_degrees(), law.slope_angle(t, *r).to_degrees()));
            (label, decimate(clean(pts), MAX_POINTS_PER_SERIES))
        })
        .collect();
    let limit_lines: Vec<(String, f64)> = match limits {
        Some((rise, fall)) => vec![
            (format!("rise limit +{}°", num(rise)), rise),
            (format!("fall limit −{}°", num(fall)), -fall),
        ],
        None => Vec::new(),
    };
    let height = 520;
    let entries = series.len() + limit_lines.len();
    let y = span(
        series
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.1))
            .chain(limit_lines.iter().map(|l| l.1)),
        legend_headroom(entries, height),
    );
    render(
        (900, height),
        "Slope angle β = atan(h′(θ) / r)",
        |area| {
            let mut chart = theta_chart(area, None, y)?;
            theta_mesh(&mut chart, "slope angle β (°)")?;
            for (i, (label, pts)) in series.into_iter().enumerate() {
                labelled_line(&mut chart, pts, PALETTE[i], 2, &label)?;
            }
            for (i, (label, v)) in limit_lines.iter().enumerate() {
                let c = PALETTE[3 + i];
                labelled_line(&mut chart, vec![(0.0, *v), (360.0, *v)], c, 1, label)?;
            }
            legend(&mut chart)
        },
    )
}

// ---------------------------------------------------------------------------------------
// thrust and torque

/// Capsule thrust over a revolution: top panel, the ideal thrust as its exact step function
/// (drawn from the steps, not sampled), its exact mean as a horizontal line, and each
/// `traces` entry (viscoelastic runs; pass `&[]` for none, or leave out a run that did not
/// converge); bottom panel, the numbers of retracting and advancing sliders `n_ret`, `n_adv`
/// as step lines. Both panels have a legend: `3 + traces.len()` series on top, 2 below.
pub fn thrust_svg(ideal: &IdealThrust, traces: &[Trace<'_>]) -> anyhow::Result<String> {
    let steps = ideal.steps();
    let ideal_pts = decimate(
        step_points(steps.iter().map(|s| (s.start, s.end, s.thrust))),
        MAX_POINTS_PER_SERIES,
    );
    let ret_pts = decimate(
        step_points(steps.iter().map(|s| (s.start, s.end, s.retracting as f64))),
        MAX_POINTS_PER_SERIES,
    );
    let adv_pts = decimate(
        step_points(steps.iter().map(|s| (s.start, s.end, s.advancing as f64))),
        MAX_POINTS_PER_SERIES,
    );
    let trace_pts: Vec<(String, Vec<(f64, f64)>)> = traces
        .iter()
        .map(|t| {
            let pts = t
                .theta
                .iter()
                .zip(t.values)
                .map(|(th, v)| (th.to_degrees(), *v));
            (
                t.label.to_string(),
                decimate(clean(pts), MAX_POINTS_PER_SERIES),
            )
        })
        .collect();
    let top_h = 440;
    let top_y = span(
        ideal_pts
            .iter()
            .map(|p| p.1)
            .chain([ideal.mean])
            .chain(trace_pts.iter().flat_map(|(_, p)| p.iter().map(|q| q.1))),
        legend_headroom(2 + trace_pts.len(), top_h),
    );
    let counts = ret_pts.iter().chain(&adv_pts).map(|p| p.1);
    let (c_lo, c_hi) = counts.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (c_lo, c_hi) = if c_lo <= c_hi {
        (c_lo, c_hi)
    } else {
        (0.0, 1.0)
    };
    let bottom_h = 300;
    let c_span = (c_hi - c_lo).max(1.0);
    let bottom_y = (
        c_lo - 0.5,
        c_hi + 0.5 + c_span * legend_headroom(2, bottom_h) + 0.5,
    );
    let n = steps.len() / ideal.period_steps().len().max(1);
    let title = format!(
        "Capsule thrust, n = {n} sliders, μk N = {} N per slider",
        num(ideal.friction_limit())
    );
    render((900, top_h + bottom_h + 40), &title, |area| {
        let (top, bottom) = area.split_vertically(top_h);
        let mut chart = theta_chart(&top, None, top_y)?;
        theta_mesh(&mut chart, "capsule thrust (N)")?;
        labelled_line(&mut chart, ideal_pts, BLACK, 2, "ideal (exact steps)")?;
        labelled_line(
            &mut chart,
            vec![(0.0, ideal.mean), (360.0, ideal.mean)],
            GREY,
            2,
            &format!("ideal mean {} N (exact)", num(ideal.mean)),
        )?;
        for (i, (label, pts)) in trace_pts.into_iter().enumerate() {
            labelled_line(&mut chart, pts, PALETTE[(i + 1) % PALETTE.len()], 2, &label)?;
        }
        legend(&mut chart)?;
        let mut chart = theta_chart(&bottom, None, bottom_y)?;
        theta_mesh(&mut chart, "sliders")?;
        labelled_line(&mut chart, ret_pts, PALETTE[0], 2, "retracting n_ret")?;
        labelled_line(&mut chart, adv_pts, PALETTE[3], 2, "advancing n_adv")?;
        legend(&mut chart)
    })
}

/// The motor torque without the springs' assist at the angles `theta` (rad): every slider's
/// torque clipped at 0 (a falling slider gives nothing back — what a grooved cam or a one-way
/// drive would ask for), summed, plus the constant `bearing_loss` (N·m; the spec's
/// `bearing_loss_mnm`, which [`DriveModel`] does not expose). N·m. Its maximum over the
/// samples of [`DriveModel::motor_torque`] is `MotorTorque::peak_without_assist`.
pub fn torque_without_assist(
    model: &DriveModel<'_>,
    omega: f64,
    theta: &[f64],
    bearing_loss: f64,
) -> Vec<f64> {
    let n = model.sliders();
    theta
        .iter()
        .map(|&t| {
            bearing_loss
                + (0..n)
                    .map(|i| {
                        let phi = camdesign::slider_phase(i, n);
                        model.slider_state(t - phi, omega).torque.max(0.0)
                    })
                    .sum::<f64>()
        })
        .collect()
}

/// Motor torque (mN·m) over a revolution: the sampled torque with the springs' assist (what
/// the motor sees), optionally the torque without the assist (`without_assist`, N·m at the
/// same angles as `torque.theta`; compute it with [`torque_without_assist`]), and the exact
/// mean `torque.mean` as a horizontal line. Legend: 2 or 3 series.
pub fn torque_svg(torque: &MotorTorque, without_assist: Option<&[f64]>) -> anyhow::Result<String> {
    let to_pts = |vals: &[f64]| {
        decimate(
            clean(
                torque
                    .theta
                    .iter()
                    .zip(vals)
                    .map(|(t, v)| (t.to_degrees(), v * 1e3)),
            ),
            MAX_POINTS_PER_SERIES,
        )
    };
    let with = to_pts(&torque.torque);
    let without = without_assist.map(to_pts);
    let height = 520;
    let entries = 2 + usize::from(without.is_some());
    let y = span(
        with.iter()
            .chain(without.iter().flatten())
            .map(|p| p.1)
            .chain([torque.mean * 1e3, 0.0]),
        legend_headroom(entries, height),
    );
    render((900, height), "Motor torque over one revolution", |area| {
        let mut chart = theta_chart(area, None, y)?;
        theta_mesh(&mut chart, "motor torque (mN·m)")?;
        if let Some(pts) = without {
            labelled_line(
                &mut chart,
                pts,
                PALETTE[1],
                2,
                "without the assist (sampled)",
            )?;
        }
        labelled_line(
            &mut chart,
            with,
            PALETTE[0],
            2,
            "with the spring assist (sampled)",
        )?;
        let m = torque.mean * 1e3;
        labelled_line(
            &mut chart,
            vec![(0.0, m), (360.0, m)],
            GREY,
            2,
            &format!("mean {} mN·m (exact)", num(m)),
        )?;
        legend(&mut chart)
    })
}

// ---------------------------------------------------------------------------------------
// heat maps

/// Linear interpolation through colour stops at equal spacing over `t ∈ [0, 1]`.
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
/// over the duty fractions `(d_ret, d_adv)` of a [`camdesign::sweep::duty_map`], one cell per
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

/// Heat map of the ideal ripple cv (std / |mean|) of a [`camdesign::sweep::ripple_map`]:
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

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{OscarParams, SliderLoads, oscar, polyline};

    fn paper_k1(blend: f64) -> CamLaw {
        oscar(0.010, &OscarParams::paper(1, blend)).unwrap()
    }

    /// Well-formed, finite SVG holding `title`; returns the number of `<polyline` elements
    /// that are not axes or ticks (plotters draws those black, 1 px wide): data series and
    /// legend samples.
    fn check(svg: &str, title: &str) -> usize {
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{}",
            &svg[..80]
        );
        assert!(svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains(title), "title {title:?} missing");
        assert!(!svg.contains("NaN"), "NaN in the SVG");
        assert!(!svg.contains("inf"), "inf in the SVG");
        svg.lines()
            .filter(|l| l.starts_with("<polyline"))
            .filter(|l| !l.contains(r##"stroke="#000000" stroke-width="1""##))
            .count()
    }

    #[test]
    fn compact_polylines_drops_repeats_and_straight_runs_only() {
        let svg = r#"<polyline fill="none" points="0,0 1,1 1,1 2,2 3,2 3,9 3,1 4,1 "/>"#;
        assert_eq!(
            compact_polylines(svg),
            r#"<polyline fill="none" points="0,0 2,2 3,2 3,9 3,1 4,1 "/>"#
        );
        assert_eq!(compact_polylines("<svg>x</svg>"), "<svg>x</svg>");
    }

    #[test]
    fn kinematics_svg_four_panels_with_sharp_corner_jumps() {
        let law = paper_k1(0.0);
        let svg = kinematics_svg(&law, TAU * 10.0 / 60.0).unwrap();
        assert_eq!(check(&svg, "Slider kinematics at 10.00 rpm"), 4);
        assert!(svg.contains("lift h (mm)") && svg.contains("jerk (m/s³)"));
        assert!(svg.contains("sharp corner"));
        assert!(svg.len() < 200_000, "{} bytes", svg.len());
    }

    #[test]
    fn kinematics_svg_of_blended_law_and_zero_speed() {
        let law = paper_k1(0.0005);
        let svg = kinematics_svg(&law, 3.0).unwrap();
        assert_eq!(check(&svg, "Slider kinematics"), 4);
        assert!(!svg.contains("sharp corner"));
        let svg = kinematics_svg(&law, 0.0).unwrap();
        assert_eq!(check(&svg, "Slider kinematics at 0 rpm"), 4);
    }

    #[test]
    fn law_angles_straddle_every_joint() {
        let law = paper_k1(0.0005);
        let t = law_angles(&law);
        let r = law.pitch_radius();
        for g in law.segments() {
            let a = g.start() / r;
            assert!(t.iter().any(|&v| v > a && v - a <= 2e-9), "after {a}");
            let b = g.end() / r;
            assert!(t.iter().any(|&v| v < b && b - v <= 2e-9), "before {b}");
        }
        assert!(t.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn decimate_keeps_extremes_and_bounds_size() {
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|i| {
                let x = i as f64 / 100_000.0;
                (x, if i == 54_321 { 10.0 } else { x.sin() })
            })
            .collect();
        let d = decimate(pts.clone(), MAX_POINTS_PER_SERIES);
        assert!(d.len() <= MAX_POINTS_PER_SERIES);
        assert!(d.contains(&pts[54_321]));
        assert_eq!(d[0], pts[0]);
        assert_eq!(*d.last().unwrap(), *pts.last().unwrap());
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn span_of_constant_and_empty_is_finite_and_open() {
        let (lo, hi) = span([1.12, 1.12], 0.0);
        assert!(lo < 1.12 && hi > 1.12);
        let (lo, hi) = span([0.0; 3], 0.0);
        assert_eq!((lo, hi), (-1.0, 1.0));
        let (lo, hi) = span([f64::NAN], 0.5);
        assert!(lo.is_finite() && hi.is_finite() && lo < hi);
    }

    #[test]
    fn slope_svg_series_and_limits() {
        let law = paper_k1(0.0);
        let svg = slope_svg(&law, [0.009, 0.010, 0.011], Some((45.0, 70.0))).unwrap();
        // 3 radii + 2 limits, each a line and a legend sample
        assert_eq!(check(&svg, "Slope angle"), 10);
        assert!(svg.contains("rise limit +45.00°") && svg.contains("fall limit −70.00°"));
        assert!(svg.contains("inner r = 9.000 mm"));
        let svg = slope_svg(&law, [0.01; 3], None).unwrap();
        assert_eq!(check(&svg, "Slope angle"), 2);
        assert!(svg.contains("inner = pitch = outer r = 10.00 mm"));
        assert!(slope_svg(&law, [0.0, 0.01, 0.01], None).is_err());
    }

    #[test]
    fn thrust_svg_exact_steps_and_traces() {
        let law = paper_k1(0.0);
        let ideal = IdealThrust::new(&law, 12, 0.14, 0.0);
        let svg = thrust_svg(&ideal, &[]).unwrap();
        assert_eq!(check(&svg, "Capsule thrust, n = 12 sliders"), 2 * (2 + 2));
        assert!(svg.contains("ideal mean 1.385 N (exact)"));
        let theta: Vec<f64> = (0..3600).map(|j| TAU * j as f64 / 3600.0).collect();
        let vals: Vec<f64> = theta.iter().map(|t| 1.0 + 0.1 * t.sin()).collect();
        let mut with_nan = vals.clone();
        with_nan[7] = f64::NAN;
        with_nan[8] = f64::INFINITY;
        let traces = [
            Trace {
                theta: &theta,
                values: &vals,
                label: "kv-coulomb Σ F_wall",
            },
            Trace {
                theta: &theta,
                values: &with_nan,
                label: "paper Σ F_wall",
            },
        ];
        let svg = thrust_svg(&ideal, &traces).unwrap();
        assert_eq!(check(&svg, "Capsule thrust"), 2 * (4 + 2));
        assert!(svg.contains("kv-coulomb Σ F_wall"));
    }

    #[test]
    fn thrust_svg_of_constant_and_zero_thrust() {
        // one slider always advancing of ten: constant thrust
        let law = polyline(0.01, &[(0.0, 0.0), (TAU * 0.9, 0.01)], &[0.0, 0.0]).unwrap();
        let ideal = IdealThrust::new(&law, 10, 0.14, 0.0);
        assert!(ideal.std < 1e-12);
        assert_eq!(
            check(&thrust_svg(&ideal, &[]).unwrap(), "Capsule thrust"),
            8
        );
        let ideal = IdealThrust::new(&law, 10, 0.0, 0.0);
        assert_eq!(
            check(&thrust_svg(&ideal, &[]).unwrap(), "μk N = 0 N per slider"),
            8
        );
    }

    fn torque_model(law: &CamLaw) -> (MotorTorque, Vec<f64>) {
        let loads = SliderLoads {
            mass: 0.0015,
            spring_rate: 5000.0,
            preload: 2.0,
            wall_friction: 0.14,
            guide_friction: 0.02,
            contact_friction: 0.0,
        };
        let model = DriveModel::new(law, 12, loads, 0.0, 0.009).unwrap();
        let omega = TAU * 10.0 / 60.0;
        let t = model.motor_torque(omega, 3600);
        let without = torque_without_assist(&model, omega, &t.theta, 0.0);
        (t, without)
    }

    #[test]
    fn torque_svg_with_and_without_assist() {
        let law = paper_k1(0.0005);
        let (t, without) = torque_model(&law);
        let peak = without.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!((peak - t.peak_without_assist).abs() <= 1e-9 * peak.abs());
        let svg = torque_svg(&t, Some(&without)).unwrap();
        assert_eq!(check(&svg, "Motor torque over one revolution"), 6);
        assert!(svg.contains("mN·m (exact)"));
        let svg = torque_svg(&t, None).unwrap();
        assert_eq!(check(&svg, "Motor torque"), 4);
    }

    #[test]
    fn torque_svg_of_empty_trace() {
        let t = MotorTorque {
            theta: vec![],
            torque: vec![],
            mean: 0.0,
            min: 0.0,
            max: 0.0,
            rms: 0.0,
            peak_without_assist: 0.0,
            assist_energy: 0.0,
            work_per_rev: 0.0,
        };
        // the empty torque series draws nothing; its legend sample, the mean and its sample do
        assert_eq!(check(&torque_svg(&t, None).unwrap(), "Motor torque"), 3);
    }

    #[test]
    fn duty_map_svg_cells_bar_and_marker() {
        let pts = camdesign::sweep::duty_map(11, &[1, 2], &[12], &|_| {});
        let svg = duty_map_svg(&pts, Some((0.91, 0.085))).unwrap();
        check(&svg, "Duty map");
        assert!(svg.contains("k = 1, n = 12"));
        // 66 cells of the k = 1 slice, 64 colour-bar bands, the background and frame rects
        let rects = svg.matches("<rect").count();
        assert!((66 + 64..66 + 64 + 6).contains(&rects), "{rects} rects");
        assert!(svg.contains("<circle") && svg.contains(">\ndesign\n"));
        assert!(duty_map_svg(&[], None).is_err());
        // a single point and a constant map still draw
        let one = [camdesign::sweep::evaluate(1, 12, 0.5, 0.5)];
        check(&duty_map_svg(&one, None).unwrap(), "Duty map");
    }

    #[test]
    fn ripple_map_svg_rows_by_n_or_k() {
        let pts = camdesign::sweep::ripple_map(41, &[1, 2], &[3, 12, 24], &|_| {});
        let svg = ripple_map_svg(&pts, Some(0.824)).unwrap();
        check(&svg, "Ripple map: ideal thrust cv over Δd and n, k = 1");
        assert!(svg.contains("sliders n"));
        let rects = svg.matches("<rect").count();
        assert!((3 * 41 + 64..3 * 41 + 64 + 6).contains(&rects), "{rects}");
        // Δd = 0 has mean 0: a grey cell and the caption says why
        assert!(svg.contains("cv undefined"));
        let single_n = camdesign::sweep::ripple_map(21, &[1, 2, 3], &[12], &|_| {});
        let svg = ripple_map_svg(&single_n, None).unwrap();
        check(&svg, "cv over Δd and k, n = 12");
        assert!(ripple_map_svg(&[], None).is_err());
        let with_dwell = [camdesign::sweep::evaluate(1, 12, 0.5, 0.2)];
        assert!(ripple_map_svg(&with_dwell, None).is_err());
    }
}
