//! Smooth motion-law pieces in the exports: the arc-spline fit of a law for the files that
//! draw lines and arcs (DXF, machining table and G-code, STEP), and the bounds the files that
//! sample the exact law use (STL).
//!
//! The fit is [`camdesign::smooth::fit_law`]: every smooth segment — of the pitch law, of the
//! cam surface (offset by the tip radius) and of the tool path (offset further by the tool)
//! — is replaced by tangent-continuous lines and arcs fitted to that exact curve directly,
//! with a certified vertical deviation (which bounds the normal distance), so every exact
//! routine for lines and arcs applies unchanged, and a law without smooth segments is
//! exported exactly as before.

use camdesign::smooth::{LawFit, RADIUS_REL_TOLERANCE, SmoothSpan, fit_law};
use camdesign::{CamLaw, LawError, LiftCurve, Segment};

use crate::error::{ExportError, Quantity};

/// Default arc-spline fit tolerance, m (0.0005 mm): the spec's `[export] fit_tolerance_mm`.
pub const DEFAULT_FIT_TOLERANCE: f64 = camdesign::smooth::DEFAULT_FIT_TOLERANCE;

/// Finest fit tolerance accepted, m (1 nm).
pub const MIN_FIT_TOLERANCE: f64 = 1e-9;

/// Coarsest fit tolerance accepted, m (0.1 mm).
pub const MAX_FIT_TOLERANCE: f64 = 1e-4;

/// True when the law has a smooth segment.
pub fn has_smooth(law: &CamLaw) -> bool {
    law.segments()
        .iter()
        .any(|g| matches!(g, Segment::Smooth(_)))
}

/// Checks a fit tolerance: finite, from [`MIN_FIT_TOLERANCE`] to [`MAX_FIT_TOLERANCE`].
pub fn check_fit_tolerance(tolerance: f64) -> Result<(), ExportError> {
    if tolerance.is_finite() && (MIN_FIT_TOLERANCE..=MAX_FIT_TOLERANCE).contains(&tolerance) {
        return Ok(());
    }
    Err(ExportError::InvalidInput {
        name: "fit tolerance",
        value: tolerance,
        quantity: Quantity::Length,
        rule: format!(
            "must be a length from {} mm to {} mm",
            LawError::format_mm(MIN_FIT_TOLERANCE),
            LawError::format_mm(MAX_FIT_TOLERANCE)
        ),
    })
}

/// The law of lines and arcs that the DXF, the machining path and the STEP draw for `law`,
/// every smooth segment fitted within `tolerance` (m); see the [module docs](self).
pub fn fitted(law: &CamLaw, tolerance: f64) -> Result<LawFit, ExportError> {
    check_fit_tolerance(tolerance)?;
    Ok(fit_law(law, tolerance)?)
}

/// The certified deviation of the arc-spline fit of `law` within `tolerance` (m), m; `None`
/// when the law has no smooth segment (nothing is fitted).
pub fn fit_deviation(law: &CamLaw, tolerance: f64) -> Result<Option<f64>, ExportError> {
    if !has_smooth(law) {
        check_fit_tolerance(tolerance)?;
        return Ok(None);
    }
    Ok(fitted(law, tolerance)?.deviation)
}

/// The larger of two optional deviations (`None` only when both are).
pub fn max_deviation(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

/// A proven bound of `|d²Y/dx²|` over a smooth segment (its whole piece), 1/m:
/// `Y'' = h''(σ) / (1 + δκ(σ))` with `|h''| ≤ c_a |Δh|/Δs²` (exact) and
/// `1 + δκ ≥ 1 − |δ|/r_min` (`r_min` the certified lower bound of the pitch radius of
/// curvature, [`camdesign::smooth::Smooth::min_radius`]). Infinite where the offset is not
/// proven regular.
pub(crate) fn second_derivative_bound(p: &SmoothSpan) -> f64 {
    let peak = p.piece.peak_d2h();
    if p.offset == 0.0 || peak == 0.0 {
        return peak;
    }
    let r = p.piece.min_radius(RADIUS_REL_TOLERANCE).lower;
    let stretch = 1.0 - p.offset.abs() / r;
    if stretch > 0.0 {
        peak / stretch
    } else {
        f64::INFINITY
    }
}

/// Below this stretch `1 − |δ|/r_min` of an offset, [`second_derivative_bounds`] splits the
/// span into [`LOCAL_CELLS`] cells with their own bounds (above it, one cell: the whole-piece
/// bound is within a factor 2 of the local ones).
const LOCAL_STRETCH: f64 = 0.5;

/// Cells of [`second_derivative_bounds`] where the offset is tight.
const LOCAL_CELLS: usize = 256;

/// Proven bounds of `|d²Y/dx²|` over cells covering the clip of a smooth segment, in order:
/// `(x_a, x_b, M)`. One cell with [`second_derivative_bound`] where that bound is not
/// inflated by the offset (stretch `1 − |δ|/r_min ≥ ½`); else [`LOCAL_CELLS`] equal cells in
/// `x`, each with `M = sup|h''| / s_min`, where `s_min` is a lower bound of the stretch
/// `1 + δκ(σ)` over the cell's pitch abscissae `[σ_a, σ_b]`: `1 + δκ` is Lipschitz in `σ`
/// with constant `|δ| sup|κ'|`, `κ' = h'''/w³ − 3h'h''²/w⁵` (`w ≥ 1`), so
/// `|κ'| ≤ sup|h'''| + 3 sup|h'| sup|h''|²`, and its minimum over the cell is at least
/// `min(1 + δκ(σ_a), 1 + δκ(σ_b)) − |δ| sup|κ'| (σ_b − σ_a)/2`. A cell where that is not
/// positive keeps the whole-piece bound. Near a tight crest of the cam surface (a tip close
/// to the crest radius) only the cells at the crest carry the large bound, instead of the
/// whole piece.
pub(crate) fn second_derivative_bounds(p: &SmoothSpan) -> Vec<(f64, f64, f64)> {
    let global = second_derivative_bound(p);
    let peak = p.piece.peak_d2h();
    let tight =
        p.offset != 0.0 && peak > 0.0 && (!global.is_finite() || global > peak / LOCAL_STRETCH);
    if !tight {
        return vec![(p.s0, p.s1, global)];
    }
    let piece = &p.piece;
    let delta = p.offset.abs();
    let lipschitz = delta * (piece.peak_d3h() + 3.0 * piece.steepest_slope() * peak * peak);
    let stretch = |sigma: f64| 1.0 + p.offset * piece.curvature(sigma);
    let n = LOCAL_CELLS;
    let x = |k: usize| {
        if k == n {
            p.s1
        } else {
            p.s0 + (p.s1 - p.s0) * k as f64 / n as f64
        }
    };
    let mut out = Vec::with_capacity(n);
    let mut sigma_a = p.sigma(p.s0);
    let mut stretch_a = stretch(sigma_a);
    for k in 0..n {
        let sigma_b = p.sigma(x(k + 1));
        let stretch_b = stretch(sigma_b);
        let low = stretch_a.min(stretch_b) - lipschitz * 0.5 * (sigma_b - sigma_a).abs();
        let m = if low > 0.0 {
            (peak / low).min(global)
        } else {
            global
        };
        out.push((x(k), x(k + 1), m));
        sigma_a = sigma_b;
        stretch_a = stretch_b;
    }
    out
}

/// Refuses near-cusps quickly, before any fit or tessellation: every smooth segment of the
/// exact cam surface `surface` (pitch pieces offset by the tip radius) must keep a smallest
/// radius of curvature of at least `chordal_tolerance` (m), and its offset by the tool of
/// radius `tool` (the tool's centre path, `surface.offset_up(tool)`) at least
/// `path_tolerance`.
///
/// The offset by `δ` of a piece whose certified smallest radius is `r`
/// ([`camdesign::Smooth::min_radius`], the same on its crest and its valley: the laws are
/// point symmetric) has its smallest radius `r − |δ|` on the side the offset tightens. Below
/// the tolerance the offset is within the tolerance of a sharp edge — a cusp at that
/// tolerance — and its curvature bound `h''/(1 − |δ|/r)`, which the STL's triangle count and
/// the arc fits' grids follow, grows without bound: a 0.3 mm tip on a harmonic fall whose
/// radius is 0.3 mm to rounding asked for about 8e12 triangles after minutes of fitting.
/// A crest of the surface `[limits] min_radius_margin_mm` (0.01 mm by default) above the tip
/// passes at the default chordal tolerance (0.002 mm). The check is one certified radius per
/// piece (milliseconds). Errors: [`ExportError::NearCusp`] naming the angle and the keys.
pub fn check_near_cusp(
    surface: &CamLaw,
    tool: f64,
    chordal_tolerance: f64,
    path_tolerance: f64,
) -> Result<(), ExportError> {
    let mut radii: Vec<(camdesign::Smooth, camdesign::smooth::RadiusBound)> = Vec::new();
    for g in surface.segments() {
        let Segment::Smooth(span) = g else {
            continue;
        };
        let canonical = span.piece.shifted(-span.piece.s0);
        let r = match radii.iter().find(|(p, _)| *p == canonical) {
            Some((_, r)) => *r,
            None => {
                let r = span.piece.min_radius(RADIUS_REL_TOLERANCE);
                radii.push((canonical, r));
                r
            }
        };
        for (offset, tolerance, is_tool) in [
            (span.offset, chordal_tolerance, false),
            (span.offset - tool, path_tolerance, true),
        ] {
            if offset == 0.0 || (is_tool && tool == 0.0) {
                continue;
            }
            let radius = r.lower - offset.abs();
            if radius >= tolerance {
                continue;
            }
            // `r.s` is on the first half, where κ has the sign of Δh: a rise's valley, a
            // fall's crest; a positive offset tightens the crests
            let crest_first = span.piece.rise() < 0.0;
            let s = if (offset > 0.0) == crest_first {
                r.s
            } else {
                span.piece.s0 + span.piece.s1 - r.s
            };
            return Err(ExportError::NearCusp {
                theta_deg: surface.theta_of(s).to_degrees().rem_euclid(360.0),
                law: span.piece.law.name(),
                tool: is_tool,
                pitch_radius_mm: r.lower * 1e3,
                offset_mm: offset.abs() * 1e3,
                radius_mm: radius * 1e3,
                tolerance_mm: tolerance * 1e3,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{MotionLaw, OscarParams, oscar};

    /// The paper's cam with a cycloidal rise and a harmonic fall, and its fall's certified
    /// smallest radius, m.
    fn harmonic_fall() -> (CamLaw, f64) {
        let law = oscar(
            0.010,
            &OscarParams {
                jumps: 1,
                stroke: 0.010,
                advance_fraction: 0.085,
                dwell_fraction: 0.005714,
                blend: 0.0,
                rise_law: MotionLaw::Cycloidal,
                fall_law: MotionLaw::Harmonic,
            },
        )
        .unwrap();
        let r = law
            .segments()
            .iter()
            .find_map(|g| match g {
                Segment::Smooth(p) if p.piece.rise() < 0.0 => {
                    Some(p.piece.min_radius(RADIUS_REL_TOLERANCE).lower)
                }
                _ => None,
            })
            .unwrap();
        (law, r)
    }

    #[test]
    fn second_derivative_bounds_cover_the_sampled_curvature_of_a_tight_offset() {
        let (law, r) = harmonic_fall();
        // a tip 98 % of the fall's crest radius: the whole-piece bound is 50 times the pitch's
        let surface = law.surface(0.98 * r).unwrap();
        let mut tight = 0;
        for g in surface.segments() {
            let Segment::Smooth(p) = g else { continue };
            let cells = second_derivative_bounds(p);
            assert_eq!(cells.first().unwrap().0, p.s0);
            assert_eq!(cells.last().unwrap().1, p.s1);
            let global = second_derivative_bound(p);
            if cells.len() > 1 {
                tight += 1;
                // most cells are far below the whole-piece bound
                let low = cells.iter().filter(|c| c.2 < 0.1 * global).count();
                assert!(low > cells.len() / 2, "{low} of {}", cells.len());
            }
            for (xa, xb, m) in cells {
                assert!(m <= global);
                for i in 0..=50 {
                    let x = xa + (xb - xa) * i as f64 / 50.0;
                    let ypp = g.d2h(x).abs();
                    assert!(ypp <= m * (1.0 + 1e-9), "{ypp} > {m} at {x}");
                }
            }
        }
        assert!(tight > 0, "the fall's offset is tight");
    }

    #[test]
    fn check_near_cusp_refuses_a_crest_at_the_tip_radius_and_passes_a_margin() {
        let (law, r) = harmonic_fall();
        let tip = r - 1e-12;
        let surface = law.surface(tip).unwrap();
        let e = check_near_cusp(&surface, 0.0, 2e-6, 1e-6).unwrap_err();
        match &e {
            ExportError::NearCusp {
                theta_deg,
                law,
                tool,
                radius_mm,
                ..
            } => {
                assert!(!tool && *law == "harmonic");
                assert!(*radius_mm < 1e-8, "{radius_mm}");
                // the harmonic fall's crest is at its start (its curvature is largest at the
                // ends): the fall starts at 360° (1 − 0.085 − 0.005714)
                assert!((theta_deg - 327.3430).abs() < 1e-3, "{theta_deg}");
            }
            other => panic!("{other}"),
        }
        assert!(e.to_string().contains("limits.min_radius_margin_mm"), "{e}");
        // 0.01 mm above the tip passes at 2 µm, and a tool that tightens the valleys too much
        // is refused at the path tolerance
        let surface = law.surface(r - 1e-5).unwrap();
        check_near_cusp(&surface, 0.0, 2e-6, 1e-6).unwrap();
        let tool = (r - 1e-5) + (r - 1e-12);
        let e = check_near_cusp(&surface, tool, 2e-6, 1e-6).unwrap_err();
        assert!(matches!(e, ExportError::NearCusp { tool: true, .. }), "{e}");
    }
}
