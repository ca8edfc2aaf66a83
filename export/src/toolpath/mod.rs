//! Machining table for a rotary-axis wire EDM or a 4-axis mill: the cam angle θ against the
//! axial position of the tool centre, and the error that path leaves away from the pitch radius.
//!
//! # The tool and its path
//!
//! The tool is a cylinder of radius `d` whose axis is the radial line at angle `θ_c` and
//! height `z_c`: an end mill on a 4-axis mill with its axis radial, cutting the face with its
//! side, or an EDM wire stretched radially (then `d` = wire radius + spark gap). The part turns
//! on the rotary axis (θ) and the tool moves along the cam axis (z). In the developed plane of
//! the pitch radius the tool's section is a circle of radius `d`, and its centre must follow
//! the cam surface offset UP (away from the material) by `d`, normal to the surface:
//! [`CamLaw::offset_up`]. The table lists `θ` (deg) against `z_c` (mm) of that path, and
//! the G-code writer (`export::gcode`) writes the same rows as `G1 A… Z…` moves.
//!
//! # Spacing of the rows (a proven bound)
//!
//! The path is lines and circular arcs in the developed plane `(r_p θ, z)`, and a machine
//! that interpolates A and Z linearly moves along the chord between two rows. The rows are
//! every segment end of the path; a line needs no more (its chord is the line); an arc of
//! radius `R` and angular span `Δ` is cut into `n` equal angles `Δ/n`, each chord within the
//! sagitta `R (1 − cos(Δ / 2n))` of the arc (the Hausdorff distance between a chord and its
//! arc, exact), with `n` the least that keeps it at most the tolerance less the rounding of
//! the written numbers ([`ROUNDING_BUDGET`]). So few rows on lines and many on arcs of small
//! radius, which are the steep ones of a blended fall. A step along θ larger than `max_step`
//! is split further (a controller's look-ahead or a human reader may want that; the default
//! of the spec is 10°).
//!
//! # The error at other radii (derivation)
//!
//! A face cam has the same `S(θ)` at every radius `r`, and the same table cuts every radius.
//! In the developed plane of `r`, `x = r θ`, both the intended surface and the tool path are
//! the pitch-plane curves scaled along x by `k = r / r_p`; the tool's section there is still
//! (to within `(d/r)²/6` relative, from `r sin Δθ ≈ r Δθ`) a circle of radius `d`. A scaled
//! normal offset is no longer a normal offset: the cut surface at `r` (the envelope of those
//! circles) is not the intended surface scaled.
//!
//! On a line of slope `m = dS/ds` the path lies a vertical distance `d √(1 + m²)` above the
//! surface. At radius `r` both are lines of slope `m / k`, still that far apart vertically,
//! and the envelope of the circles is the parallel line `d √(1 + m²/k²)` below the path, so
//! the cut surface deviates from the intended one, along its normal, by
//!
//! ```text
//! δ(r) = d · ( √((1 + m²) / (1 + m²/k²)) − 1 ),   k = r / r_p     ([`line_deviation`])
//! ```
//!
//! negative (a gouge: the tool cuts too deep) inside the pitch radius where `k < 1` and the
//! slope steepens, positive (material left) outside. It grows with the slope, towards
//! `d (k − 1)` on a vertical flank. Around a sharp crest of the surface the tool centre rolls
//! on a circle of radius `d`, which at `r` becomes an ellipse of semi-axes `k d` and `d`: at
//! the crest point the cut is `d (1 − k)` off. On arcs there is no closed form.
//!
//! [`offset_deviation`] measures it on the geometry: for points `X` of the intended surface at
//! radius `r` (every segment sampled at least every `d / 20` along s, and its ends), the
//! signed clearance `δ(X) = dist(X, path at r) − d` is the normal distance by which the tool
//! misses X (> 0, material left) or passes through it (< 0, gouge). The same quantity at the
//! pitch radius is subtracted, so that only the effect of the radius is counted: it is 0 but
//! in a sharp valley of the surface, where the tool leaves its own radius as a fillet at every
//! radius. Distances to lines are exact; to the elliptical arcs they are minimised numerically
//! (to about 1e-12 of their size).

//!
//! # Smooth motion-law pieces
//!
//! A smooth segment of the surface (a cycloidal, polynomial, … piece offset by the tip) has an
//! exact tool path too: the piece offset by `ρ − d` ([`CamLaw::offset_up`]). The table fits
//! that exact path directly with tangent-continuous lines and arcs within
//! `[export] fit_tolerance_mm` ([`crate::smooth`], [`machining_table_fitted`]), with a
//! certified deviation `ε`, and spaces the rows on the fitted path as above with the chord
//! budget `(1 − ROUNDING_BUDGET) · tolerance − ε`: every straight move is within its sagitta of
//! the fitted path, which is within `ε` of the exact one, so within `tolerance` less the
//! rounding budget of it ([`Table::deviation`] reports sagitta + `ε`). The gouge check measures
//! the rows against the exact surface, allowing them `ε` closer than the tool radius.

use std::f64::consts::TAU;
use std::io::Write;

use camdesign::smooth::LawFit;
use camdesign::{CamLaw, LiftCurve, Segment};

use crate::error::{ExportError, Quantity};
use crate::geometry::ManufacturingGeometry;
use crate::plane::{chord_gap, distance_to_law};
use crate::tool::tool_path;

mod deviation;

pub use self::deviation::{
    OffsetDeviation, contact_deviation, contact_deviation_from, line_deviation, offset_deviation,
};

/// Smallest largest-step of a table, rad (0.001°).
pub const MIN_STEP: f64 = 1e-3 * std::f64::consts::PI / 180.0;

/// Default path tolerance, m (1 µm): the spec's `[export] path_tolerance_mm = 0.001`.
pub const DEFAULT_PATH_TOLERANCE: f64 = 1e-6;

/// Finest path tolerance accepted, m (0.1 µm).
pub const MIN_PATH_TOLERANCE: f64 = 1e-7;

/// Coarsest path tolerance accepted, m (0.1 mm).
pub const MAX_PATH_TOLERANCE: f64 = 1e-4;

/// Share of the tolerance left to the rounding of the written numbers: the chords of the
/// exact rows keep within `(1 − ROUNDING_BUDGET)` of it, and twice the rounding of the
/// coarsest file (the G-code, [`DECIMALS`]; twice, as a row that rounds onto the one before
/// is left out of the program) must fit in the rest.
pub const ROUNDING_BUDGET: f64 = 0.25;

/// Decimals of the `A` (degree) and `Z` (mm) words of the G-code written from a table
/// (`export::gcode::DECIMALS`, re-exported there): the coarsest rounding of a row, which the
/// table's spacing budgets for ([`ROUNDING_BUDGET`], [`rounding_error`]).
pub const DECIMALS: i32 = 5;

/// Most rows a table may have.
pub const MAX_ROWS: usize = 5_000_000;

/// One row of a machining table: the cam angle and the axial position of the tool centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableRow {
    /// Cam angle θ, rad, from 0 to 2π inclusive.
    pub theta: f64,
    /// Axial position of the tool centre, m (the law's `h = 0` is 0).
    pub axial: f64,
}

/// A machining table: the rows of the tool-centre path (see the [module docs](self)), from
/// θ = 0 to θ = 360° inclusive.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    tool_radius: f64,
    tolerance: f64,
    rows: Vec<TableRow>,
    path: CamLaw,
    deviation: f64,
    interpolation_error: f64,
    fit_deviation: Option<f64>,
}

impl Table {
    /// The tool radius the path is offset by, m.
    pub fn tool_radius(&self) -> f64 {
        self.tool_radius
    }

    /// The path tolerance the rows were spaced for, m.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The rows, in increasing θ.
    pub fn rows(&self) -> &[TableRow] {
        &self.rows
    }

    /// The tool-centre path of lines and arcs the rows sample: [`CamLaw::offset_up`] of the
    /// surface, exact on a law of lines and arcs; its smooth segments replaced by their
    /// arc-spline fits ([`Table::fit_deviation`]) otherwise.
    pub fn path(&self) -> &CamLaw {
        &self.path
    }

    /// Largest distance between the straight moves through the rows and the exact path, in
    /// the developed plane at `r_p`, m: the largest sagitta of a step from [`Table::path`]
    /// (exact; 0 on lines), plus [`Table::fit_deviation`] where the path has smooth
    /// segments (a proven bound then). The written numbers' rounding adds at most
    /// [`rounding_error`].
    pub fn deviation(&self) -> f64 {
        self.deviation + self.fit_deviation.unwrap_or(0.0)
    }

    /// The largest sagitta of a step from [`Table::path`], m (exact).
    pub fn chord_deviation(&self) -> f64 {
        self.deviation
    }

    /// The certified deviation of [`Table::path`]'s arc-spline fits from the exact tool path,
    /// m; `None` when the path has no smooth segment (then [`Table::path`] is exact).
    pub fn fit_deviation(&self) -> Option<f64> {
        self.fit_deviation
    }

    /// Largest vertical gap between [`Table::path`] and the straight lines between rows, m
    /// (at least [`Table::chord_deviation`]: it is measured along z, not normal to the path).
    pub fn interpolation_error(&self) -> f64 {
        self.interpolation_error
    }

    /// The table as CSV: a header `theta_deg,axial_mm`, then one row per line with 6
    /// decimals (1e-6°, 1 nm).
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(24 * (self.rows.len() + 1));
        s.push_str("theta_deg,axial_mm\n");
        for r in &self.rows {
            s.push_str(&format!(
                "{:.6},{:.6}\n",
                r.theta.to_degrees(),
                r.axial * 1e3
            ));
        }
        s
    }

    /// Writes [`Table::to_csv`] to `out`.
    pub fn write_csv(&self, out: &mut impl Write) -> Result<(), ExportError> {
        out.write_all(self.to_csv().as_bytes())?;
        Ok(())
    }
}

/// Largest distance, m, by which rounding θ to `deg_decimals` decimals of a degree and the
/// axial position to `mm_decimals` decimals of a millimetre moves a point of the developed
/// plane at the pitch radius `rp` (m): half a unit of the last place of each, combined.
pub fn rounding_error(rp: f64, deg_decimals: i32, mm_decimals: i32) -> f64 {
    let a = 0.5 * 10f64.powi(-deg_decimals) * rp * std::f64::consts::PI / 180.0;
    let z = 0.5 * 10f64.powi(-mm_decimals) * 1e-3;
    a.hypot(z)
}

/// The machining table of `surface` (the cam surface, e.g. `law.surface(tip)`) for a tool of
/// radius `tool_radius` (m; for a wire EDM, the wire radius plus the spark gap): rows spaced
/// so that the straight moves between them stay within `tolerance` (m) of the exact path, in
/// steps of θ of at most `max_step` (rad); see the [module docs](self).
///
/// Errors: a tolerance outside [`MIN_PATH_TOLERANCE`]..=[`MAX_PATH_TOLERANCE`] or finer than
/// twice the G-code's rounding at this pitch radius; a step not in `[MIN_STEP, 2π]`; more than
/// [`MAX_ROWS`] rows; a valley the tool does not fit ([`ExportError::Law`] with the angle,
/// from [`CamLaw::offset_up`]); a row whose tool centre comes closer to the surface than the
/// tool radius ([`ExportError::Gouge`]: a slot narrower than the tool, which the local offset
/// cannot see).
pub fn machining_table(
    surface: &CamLaw,
    tool_radius: f64,
    tolerance: f64,
    max_step: f64,
) -> Result<Table, ExportError> {
    machining_table_fitted(
        surface,
        tool_radius,
        tolerance,
        crate::smooth::DEFAULT_FIT_TOLERANCE,
        max_step,
    )
}

/// [`machining_table`] with the tolerance `fit_tolerance` (m) of the arc-spline fit of the
/// smooth segments of the tool path (see the [module docs](self#smooth-motion-law-pieces)):
/// the chords are spaced to `(1 − ROUNDING_BUDGET) · tolerance` less the fit's certified
/// deviation, so the moves stay within `tolerance` of the exact path. Unused by a surface of
/// lines and arcs.
///
/// Errors: those of [`machining_table`]; a fit tolerance outside
/// [`crate::smooth::MIN_FIT_TOLERANCE`]..=[`crate::smooth::MAX_FIT_TOLERANCE`], or (with
/// smooth segments) not below `(1 − ROUNDING_BUDGET) · tolerance`.
pub fn machining_table_fitted(
    surface: &CamLaw,
    tool_radius: f64,
    tolerance: f64,
    fit_tolerance: f64,
    max_step: f64,
) -> Result<Table, ExportError> {
    check_table(surface, tolerance, fit_tolerance, max_step)?;
    let exact_path = tool_path(surface, tool_radius)?;
    let fit = crate::smooth::fitted(&exact_path, fit_tolerance)?;
    table_on(surface, tool_radius, tolerance, max_step, &fit)
}

/// The machining table of a manufacturing geometry: [`machining_table_fitted`] of its
/// surface, tool radius and fit tolerance, with the rows spaced on the stage's fit of the
/// tool path ([`ManufacturingGeometry::tool_fit`]) instead of a fit of its own — the same
/// table.
///
/// Errors: those of [`machining_table_fitted`] but the ones the stage has refused already.
pub fn machining_table_from(
    geometry: &ManufacturingGeometry,
    tolerance: f64,
    max_step: f64,
) -> Result<Table, ExportError> {
    let surface = geometry.surface();
    check_table(surface, tolerance, geometry.fit_tolerance(), max_step)?;
    table_on(
        surface,
        geometry.tool_radius(),
        tolerance,
        max_step,
        geometry.tool_fit(),
    )
}

/// The checks of [`machining_table_fitted`] on its settings, in its order.
fn check_table(
    surface: &CamLaw,
    tolerance: f64,
    fit_tolerance: f64,
    max_step: f64,
) -> Result<(), ExportError> {
    if !(max_step.is_finite() && (MIN_STEP..=TAU).contains(&max_step)) {
        return Err(ExportError::InvalidInput {
            name: "table step",
            value: max_step,
            quantity: Quantity::Angle,
            rule: format!(
                "must be an angle from {}° to 360°",
                camdesign::LawError::format_number(MIN_STEP.to_degrees())
            ),
        });
    }
    crate::smooth::check_fit_tolerance(fit_tolerance)?;
    let rp = surface.pitch_radius();
    let rounding = rounding_error(rp, DECIMALS, DECIMALS);
    if !(tolerance.is_finite()
        && (MIN_PATH_TOLERANCE..=MAX_PATH_TOLERANCE).contains(&tolerance)
        && 2.0 * rounding <= ROUNDING_BUDGET * tolerance)
    {
        return Err(ExportError::InvalidInput {
            name: "path tolerance",
            value: tolerance,
            quantity: Quantity::Length,
            rule: format!(
                "must be a length from {} mm to {} mm, and at least {} mm at this pitch radius (the program's {} decimals round by up to {} mm)",
                camdesign::LawError::format_mm(MIN_PATH_TOLERANCE),
                camdesign::LawError::format_mm(MAX_PATH_TOLERANCE),
                camdesign::LawError::format_mm(2.0 * rounding / ROUNDING_BUDGET),
                DECIMALS,
                camdesign::LawError::format_mm(rounding),
            ),
        });
    }
    let chord_budget = (1.0 - ROUNDING_BUDGET) * tolerance;
    let smooth = crate::smooth::has_smooth(surface);
    if smooth && !(fit_tolerance < chord_budget) {
        return Err(ExportError::InvalidInput {
            name: "fit tolerance",
            value: fit_tolerance,
            quantity: Quantity::Length,
            rule: format!(
                "must be below {} mm, three quarters of the path tolerance {} mm: the arc-spline fit of the smooth pieces and the chords through the rows share that budget",
                camdesign::LawError::format_mm(chord_budget),
                camdesign::LawError::format_mm(tolerance)
            ),
        });
    }
    Ok(())
}

/// The table of `surface` for a tool of radius `tool_radius` whose centre path, fitted, is
/// `fit`, its settings checked ([`check_table`]).
fn table_on(
    surface: &CamLaw,
    tool_radius: f64,
    tolerance: f64,
    max_step: f64,
    fit: &LawFit,
) -> Result<Table, ExportError> {
    let rp = surface.pitch_radius();
    let chord_budget = (1.0 - ROUNDING_BUDGET) * tolerance;
    let fit_deviation = fit.deviation;
    let path = fit.law.clone();
    let sagitta_max = chord_budget - fit_deviation.unwrap_or(0.0);
    let mut theta: Vec<f64> = Vec::new();
    let mut deviation: f64 = 0.0;
    for g in path.segments() {
        let (t0, t1) = (g.start() / rp, g.end() / rp);
        // equal arc angles on arcs, then equal θ on what is still longer than max_step
        let (pieces, sag) = match g {
            // (the fitted path has lines and arcs only)
            Segment::Line(_) | Segment::Smooth(_) => (1, 0.0),
            Segment::Arc(a) => {
                let (lo, hi) = crate::plane::arc_span(a);
                let span = hi - lo;
                // R (1 − cos(δ/2)) ≤ sag  ⇔  δ ≤ 2 acos(1 − sag / R)
                let ratio = (1.0 - sagitta_max / a.radius).max(-1.0);
                let delta = 2.0 * ratio.acos();
                let n = (span / delta).ceil().max(1.0);
                (n as usize, a.radius * (1.0 - (0.5 * span / n).cos()))
            }
        };
        let by_step = ((t1 - t0) / max_step).ceil().max(1.0) as usize;
        if theta.len() + pieces.max(by_step) > MAX_ROWS {
            return Err(ExportError::InvalidInput {
                name: "path tolerance",
                value: tolerance,
                quantity: Quantity::Length,
                rule: format!(
                    "gives more than {MAX_ROWS} rows on this path: use a coarser tolerance"
                ),
            });
        }
        deviation = deviation.max(sag);
        let mut here: Vec<f64> = match g {
            Segment::Line(_) | Segment::Smooth(_) => vec![t0],
            Segment::Arc(a) => {
                let (lo, hi) = crate::plane::arc_span(a);
                (0..pieces)
                    .map(|j| {
                        if j == 0 {
                            return t0;
                        }
                        let u = j as f64 / pieces as f64;
                        // s grows with the angle in a valley, falls on a crest
                        let phi = match a.bend {
                            camdesign::Bend::Concave => lo + u * (hi - lo),
                            camdesign::Bend::Convex => hi - u * (hi - lo),
                        };
                        (a.cs + a.radius * phi.cos()) / rp
                    })
                    .collect()
            }
        };
        here.push(t1);
        for w in here.windows(2) {
            let (a, b) = (w[0], w[1]);
            let m = ((b - a) / max_step).ceil().max(1.0) as usize;
            for j in 0..m {
                theta.push(if j == 0 {
                    a
                } else {
                    a + (b - a) * j as f64 / m as f64
                });
            }
        }
    }
    theta.push(TAU);
    theta.dedup_by(|b, a| *b <= *a);
    let rows: Vec<TableRow> = theta
        .iter()
        .map(|&t| TableRow {
            theta: t,
            axial: path.h(t),
        })
        .collect();
    if tool_radius > 0.0 {
        // a row of a fitted path may lie its fit deviation nearer the exact surface
        let slack = 1e-10 + fit_deviation.unwrap_or(0.0);
        for r in &rows {
            let clearance = distance_to_law(surface, 1.0, r.theta * rp, r.axial);
            if clearance < tool_radius - slack {
                return Err(ExportError::Gouge {
                    theta_deg: r.theta.to_degrees(),
                    tool_mm: tool_radius * 1e3,
                    clearance_mm: clearance * 1e3,
                });
            }
        }
    }
    let interpolation_error = theta
        .windows(2)
        .map(|w| chord_gap(&path, w[0], w[1]))
        .fold(0.0, f64::max);
    Ok(Table {
        tool_radius,
        tolerance,
        rows,
        path,
        deviation,
        interpolation_error,
        fit_deviation,
    })
}

#[cfg(test)]
mod tests;
