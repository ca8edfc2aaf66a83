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
//! [`CamLaw::offset_up`]. The table lists `θ` (deg) against `z_c` (mm) of that path; the
//! machine interpolates linearly between rows, which leaves the vertical gap reported by
//! [`Table::interpolation_error`] on the arcs of the path (on its lines, none).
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

use std::f64::consts::TAU;
use std::io::Write;

use camdesign::{CamLaw, LiftCurve};

use crate::error::{ExportError, Quantity};
use crate::plane::{chord_gap, distance_to_law};
use crate::tool::tool_path;

/// Smallest row step of a table, rad (0.001°).
pub const MIN_STEP: f64 = 1e-3 * std::f64::consts::PI / 180.0;

/// One row of a machining table: the cam angle and the axial position of the tool centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableRow {
    /// Cam angle θ, rad, from 0 to 2π inclusive.
    pub theta: f64,
    /// Axial position of the tool centre, m (the law's `h = 0` is 0).
    pub axial: f64,
}

/// A machining table: rows at a fixed step plus every segment end of the tool path (so its
/// corners and tangent points are exact), from θ = 0 to θ = 360° inclusive.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    tool_radius: f64,
    rows: Vec<TableRow>,
    path: CamLaw,
    interpolation_error: f64,
}

impl Table {
    /// The tool radius the path is offset by, m.
    pub fn tool_radius(&self) -> f64 {
        self.tool_radius
    }

    /// The rows, in increasing θ.
    pub fn rows(&self) -> &[TableRow] {
        &self.rows
    }

    /// The exact tool-centre path the rows sample ([`CamLaw::offset_up`] of the surface).
    pub fn path(&self) -> &CamLaw {
        &self.path
    }

    /// Largest vertical gap between the path and the straight lines between rows, m: what a
    /// machine interpolating linearly in (θ, z) leaves on the arcs of the path.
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

/// The machining table of `surface` (the cam surface, e.g. `law.surface(tip)`) for a tool of
/// radius `tool_radius` (m; for a wire EDM, the wire radius plus the spark gap), with a row
/// every `step` (rad) and at every segment end of the path.
///
/// Errors: a step not in `[MIN_STEP, 2π]`; a valley the tool does not fit
/// ([`ExportError::Law`] with the angle, from [`CamLaw::offset_up`]); a row whose tool centre
/// comes closer to the surface than the tool radius ([`ExportError::Gouge`]: a slot narrower
/// than the tool, which the local offset cannot see).
pub fn machining_table(
    surface: &CamLaw,
    tool_radius: f64,
    step: f64,
) -> Result<Table, ExportError> {
    if !(step.is_finite() && (MIN_STEP..=TAU).contains(&step)) {
        return Err(ExportError::InvalidInput {
            name: "table step",
            value: step,
            quantity: Quantity::Angle,
            rule: format!(
                "must be an angle from {}° to 360°",
                camdesign::LawError::format_number(MIN_STEP.to_degrees())
            ),
        });
    }
    let path = tool_path(surface, tool_radius)?;
    let rp = path.pitch_radius();
    let ends: Vec<f64> = path.segments().iter().map(|g| g.start() / rp).collect();
    let mut theta: Vec<f64> = Vec::with_capacity(ends.len() + (TAU / step) as usize + 2);
    let count = (TAU / step).ceil() as usize;
    let mut e = 0;
    for k in 0..count {
        let t = k as f64 * step;
        while e < ends.len() && ends[e] <= t + 1e-9 {
            theta.push(ends[e]);
            e += 1;
        }
        if theta.last().is_none_or(|&last| t - last > 1e-9) && TAU - t > 1e-9 {
            theta.push(t);
        }
    }
    theta.extend_from_slice(&ends[e..]);
    theta.push(TAU);
    let rows: Vec<TableRow> = theta
        .iter()
        .map(|&t| TableRow {
            theta: t,
            axial: path.h(t),
        })
        .collect();
    if tool_radius > 0.0 {
        for r in &rows {
            let clearance = distance_to_law(surface, 1.0, r.theta * rp, r.axial);
            if clearance < tool_radius - 1e-10 {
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
        rows,
        path,
        interpolation_error,
    })
}

/// How far the surface cut at one radius by the table's tool path departs from the intended
/// surface, along its normal (see the [module docs](self) for the derivation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetDeviation {
    /// The radius, m.
    pub radius: f64,
    /// Deepest cut below the intended surface (gouge), m, ≥ 0.
    pub gouge: f64,
    /// Where the gouge is deepest, rad.
    pub gouge_theta: f64,
    /// Most material left above the intended surface, m, ≥ 0.
    pub excess: f64,
    /// Where the most material is left, rad.
    pub excess_theta: f64,
}

/// The normal deviation `δ` of the cut surface from the intended one on a line of slope
/// `slope = dS/ds` (pitch plane), at the radius `scale · r_p`, for a tool of radius
/// `tool_radius` (m): `d (√((1 + m²) / (1 + m²/k²)) − 1)`; negative is a gouge.
pub fn line_deviation(slope: f64, tool_radius: f64, scale: f64) -> f64 {
    let m2 = slope * slope;
    tool_radius * (((1.0 + m2) / (1.0 + m2 / (scale * scale))).sqrt() - 1.0)
}

/// The deviation left at `radius` (m) by cutting `surface` with the path of a tool of radius
/// `tool_radius` planned at the pitch radius (see the [module docs](self)).
pub fn offset_deviation(
    surface: &CamLaw,
    tool_radius: f64,
    radius: f64,
) -> Result<OffsetDeviation, ExportError> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(ExportError::InvalidInput {
            name: "radius",
            value: radius,
            quantity: Quantity::Length,
            rule: "must be a finite radius above 0".into(),
        });
    }
    let path = tool_path(surface, tool_radius)?;
    let mut dev = OffsetDeviation {
        radius,
        gouge: 0.0,
        gouge_theta: 0.0,
        excess: 0.0,
        excess_theta: 0.0,
    };
    if tool_radius == 0.0 {
        return Ok(dev);
    }
    let k = radius / surface.pitch_radius();
    for g in surface.segments() {
        let n = ((g.length() / (tool_radius / 20.0)).ceil() as usize).clamp(16, 4000);
        for j in 0..=n {
            let s = g.start() + g.length() * j as f64 / n as f64;
            let d = deviation_at(&path, tool_radius, k, s, g.h(s));
            let theta = surface.theta_of(s);
            if -d > dev.gouge {
                (dev.gouge, dev.gouge_theta) = (-d, theta);
            }
            if d > dev.excess {
                (dev.excess, dev.excess_theta) = (d, theta);
            }
        }
    }
    Ok(dev)
}

/// [`offset_deviation`] at the inner and outer contact radii of the follower tip, in that
/// order: the worst errors the table leaves on the track the follower runs on.
pub fn contact_deviation(
    surface: &CamLaw,
    tool_radius: f64,
    inner_radius: f64,
    outer_radius: f64,
) -> Result<[OffsetDeviation; 2], ExportError> {
    Ok([
        offset_deviation(surface, tool_radius, inner_radius)?,
        offset_deviation(surface, tool_radius, outer_radius)?,
    ])
}

/// Signed clearance of the intended surface point `(s, h)` (pitch plane) from the tool at the
/// radius `k r_p`, less the same at the pitch radius, m.
fn deviation_at(path: &CamLaw, d: f64, k: f64, s: f64, h: f64) -> f64 {
    let at_r = distance_to_law(path, k, k * s, h) - d;
    let at_pitch = distance_to_law(path, 1.0, s, h) - d;
    at_r - at_pitch
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{OscarParams, Segment, oscar, polyline};

    const RP: f64 = 0.010;

    fn blended(blend: f64) -> CamLaw {
        oscar(RP, &OscarParams::paper(1, blend)).unwrap()
    }

    #[test]
    fn machining_table_rows_follow_the_offset_path() {
        let surface = blended(0.0002).surface(0.0002).unwrap();
        let d = 0.00012;
        let t = machining_table(&surface, d, 0.5f64.to_radians()).unwrap();
        let rows = t.rows();
        assert_eq!(rows[0].theta, 0.0);
        assert_eq!(rows[rows.len() - 1].theta, TAU);
        assert_eq!(rows[0].axial, rows[rows.len() - 1].axial);
        assert!(rows.windows(2).all(|w| w[1].theta > w[0].theta));
        assert!(rows.len() >= 720 && rows.len() <= 720 + t.path().segments().len() + 1);
        // every segment end of the path is a row
        for g in t.path().segments() {
            let th = g.start() / RP;
            assert!(rows.iter().any(|r| r.theta == th), "no row at {th}");
        }
        // in the dwell the tool centre is d above the surface
        let dwell = rows
            .iter()
            .find(|r| (r.theta.to_degrees() - 359.0).abs() < 1e-9)
            .unwrap();
        assert!((dwell.axial - (surface.h(dwell.theta) + d)).abs() < 1e-15);
        let csv = t.to_csv();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("theta_deg,axial_mm"));
        assert_eq!(
            lines.next(),
            Some(format!("0.000000,{:.6}", rows[0].axial * 1e3).as_str())
        );
        assert_eq!(csv.lines().count(), rows.len() + 1);
        assert!(csv.ends_with(&format!("360.000000,{:.6}\n", rows[0].axial * 1e3)));
        // the gap of linear interpolation between rows, sampled, is the reported one
        let mut sampled: f64 = 0.0;
        for w in rows.windows(2) {
            for j in 1..50 {
                let u = j as f64 / 50.0;
                let th = w[0].theta + u * (w[1].theta - w[0].theta);
                let lin = w[0].axial + u * (w[1].axial - w[0].axial);
                sampled = sampled.max((t.path().h(th) - lin).abs());
            }
        }
        let e = t.interpolation_error();
        assert!(
            e >= sampled && e < sampled * 1.01 + 1e-12,
            "{e} vs {sampled}"
        );
        let coarse = machining_table(&surface, d, 5f64.to_radians()).unwrap();
        assert!(coarse.interpolation_error() >= t.interpolation_error());
    }

    #[test]
    fn machining_table_rejects_tools_that_do_not_fit() {
        let surface = blended(0.0002);
        let e = machining_table(&surface, 0.0003, 0.01).unwrap_err();
        assert!(e.to_string().contains("does not fit the valley"), "{e}");
        assert!(machining_table(&surface, 0.0001, 0.0).is_err());
        assert!(machining_table(&surface, 0.0001, f64::NAN).is_err());
        // the step is shown in degrees, not radians
        let e = machining_table(&surface, 0.0001, 0.0005f64.to_radians()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "table step = 0.0005°: must be an angle from 0.001° to 360°"
        );
        // a slot narrower than the tool: the local offset is fine, the clearance check is not
        let slot = polyline(
            RP,
            &[(0.0, 0.003), (1.0, 0.003), (1.0002, 0.0), (1.0004, 0.003)],
            &[0.0, 0.0, 0.0, 0.0],
        )
        .unwrap();
        let e = machining_table(&slot, 0.0002, 0.01).map(|t| t.rows().len());
        assert!(
            matches!(e, Err(ExportError::Gouge { .. }) | Err(ExportError::Law(_))),
            "{e:?}"
        );
    }

    #[test]
    fn line_deviation_closed_form_matches_geometry_mid_flank() {
        // a sharp sawtooth: the middle of its fall is far from every corner
        let law = polyline(RP, &[(0.0, 0.0), (5.0, 0.01)], &[0.0, 0.0]).unwrap();
        let d = 0.0002;
        let path = law.offset_up(d).unwrap();
        let fall = law
            .segments()
            .iter()
            .find_map(|g| match g {
                Segment::Line(l) if l.slope() < 0.0 => Some(*l),
                _ => None,
            })
            .unwrap();
        let s = 0.5 * (fall.s0 + fall.s1);
        for k in [0.6, 0.9, 1.0, 1.1, 1.4] {
            let got = deviation_at(&path, d, k, s, fall.h(s));
            let want = line_deviation(fall.slope(), d, k);
            assert!((got - want).abs() < 1e-12, "k = {k}: {got} vs {want}");
        }
        assert!(line_deviation(1.87, d, 0.9) < 0.0);
        assert!(line_deviation(1.87, d, 1.1) > 0.0);
        assert_eq!(line_deviation(0.0, d, 0.5), 0.0);
        // towards a vertical flank: d (k − 1)
        assert!((line_deviation(1e6, d, 0.8) - d * (0.8 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn offset_deviation_at_contact_radii_of_the_paper_cam() {
        let law = blended(0.0005);
        let surface = law.surface(0.0001).unwrap();
        let d = 0.00012;
        let [inner, outer] = contact_deviation(&surface, d, 0.009, 0.011).unwrap();
        // inside the pitch radius the tool gouges the steep fall, outside it leaves material
        let fall = 0.010 / (TAU * RP * 0.085);
        assert!(
            inner.gouge >= -line_deviation(fall, d, 0.9) * 0.999,
            "{inner:?}"
        );
        assert!(inner.gouge < d * 0.1 + 1e-9, "{inner:?}");
        assert!(
            outer.excess >= line_deviation(fall, d, 1.1) * 0.999,
            "{outer:?}"
        );
        assert!(outer.excess < d * 0.1 + 1e-9, "{outer:?}");
        // the worst gouge at r_in is on the fall (the rise is ~10°, the dwell flat)
        let th = inner.gouge_theta.to_degrees();
        assert!(th > 300.0 && th < 360.0, "{th}");
        let at_pitch = offset_deviation(&surface, d, RP).unwrap();
        assert!(
            at_pitch.gouge < 1e-15 && at_pitch.excess < 1e-15,
            "{at_pitch:?}"
        );
        let none = offset_deviation(&surface, 0.0, 0.009).unwrap();
        assert_eq!((none.gouge, none.excess), (0.0, 0.0));
    }
}
