//! The law as the report states it: its corners (θ, h), fillets and piece laws, the fall span
//! and the steepest slopes, and what the optimiser chose beyond the law (the preload, the jump
//! count).

use camdesign::{CamLaw, Motion, MotionLaw};

/// One corner of the law and the piece that starts there (to the next corner, the last one
/// closing to 360°).
#[derive(Debug, Clone, PartialEq)]
pub struct LawCorner {
    /// Cam angle of the corner, degrees.
    pub theta_deg: f64,
    /// Lift at the corner (of the sharp polyline, before its fillet), mm.
    pub h_mm: f64,
    /// Fillet radius at the corner, mm (0: sharp).
    pub fillet_mm: f64,
    /// Motion law of the piece from this corner to the next (`line`, `cycloidal`, …).
    pub law: String,
    /// What the piece does: `rise` (retract), `fall` (advance) or `dwell`.
    pub motion: &'static str,
    /// Angle the piece spans, degrees.
    pub span_deg: f64,
    /// Steepest slope angle of the piece at the inner contact radius, degrees (of the sharp
    /// piece; its fillets only make it less steep).
    pub steepest_deg: f64,
}

/// The law table of the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LawTable {
    /// The corners, in order from θ = 0.
    pub corners: Vec<LawCorner>,
    /// The angle per revolution where the slider falls (advances), degrees, exact (fillets
    /// included).
    pub fall_span_deg: f64,
    /// The angle per revolution where it rises (retracts), degrees, exact.
    pub rise_span_deg: f64,
    /// The angle per revolution of dwell, degrees, exact.
    pub dwell_span_deg: f64,
    /// Inner contact radius the slope angles are taken at, mm.
    pub inner_radius_mm: f64,
    /// Steepest fall angle of the law at the inner contact radius, degrees, exact.
    pub steepest_fall_deg: f64,
    /// Steepest rise angle there, degrees, exact.
    pub steepest_rise_deg: f64,
    /// How the figures were rounded for `design.toml` (empty when they are the spec's own).
    pub rounding: String,
}

impl LawTable {
    /// The table of a law given by its sharp corners `(θ rad, h m)`, fillet radii (m) and piece
    /// laws (one per corner; missing ones are lines), with `law` the law they build and
    /// `inner_radius` (m) where the slope angles are taken.
    pub fn new(
        corners: &[(f64, f64)],
        fillets: &[f64],
        laws: &[MotionLaw],
        law: &CamLaw,
        inner_radius: f64,
    ) -> LawTable {
        let n = corners.len();
        let rows = (0..n)
            .map(|i| {
                let (t0, h0) = corners[i];
                let (t1, h1) = if i + 1 < n {
                    corners[i + 1]
                } else {
                    (corners[0].0 + std::f64::consts::TAU, corners[0].1)
                };
                let piece = laws.get(i).copied().unwrap_or(MotionLaw::Line);
                let (dt, dh) = (t1 - t0, h1 - h0);
                let motion = if dh.abs() <= 1e-12 {
                    "dwell"
                } else if dh > 0.0 {
                    "rise"
                } else {
                    "fall"
                };
                let steepest = if dt > 0.0 && motion != "dwell" {
                    (piece.peak_velocity() * dh.abs() / (inner_radius * dt))
                        .atan()
                        .to_degrees()
                } else {
                    0.0
                };
                LawCorner {
                    theta_deg: t0.to_degrees(),
                    h_mm: h0 * 1e3,
                    fillet_mm: fillets.get(i).copied().unwrap_or(0.0) * 1e3,
                    law: if motion == "dwell" {
                        "line"
                    } else {
                        piece.name()
                    }
                    .to_string(),
                    motion,
                    span_deg: dt.to_degrees(),
                    steepest_deg: steepest,
                }
            })
            .collect();
        let (mut rise, mut fall, mut dwell) = (0.0, 0.0, 0.0);
        for p in law.motion_phases() {
            let span = (p.end - p.start).to_degrees();
            match p.motion {
                Motion::Retract => rise += span,
                Motion::Advance => fall += span,
                Motion::Dwell => dwell += span,
            }
        }
        LawTable {
            corners: rows,
            fall_span_deg: fall,
            rise_span_deg: rise,
            dwell_span_deg: dwell,
            inner_radius_mm: inner_radius * 1e3,
            steepest_fall_deg: law.max_fall_angle(inner_radius).to_degrees(),
            steepest_rise_deg: law.max_rise_angle(inner_radius).to_degrees(),
            rounding: String::new(),
        }
    }
}

/// A figure the optimiser chose beyond the law's corners (the preload, the jump count), with
/// what the spec gave.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chosen {
    /// What it is, e.g. `spring preload F0`.
    pub quantity: String,
    /// The chosen value with its unit, formatted.
    pub value: String,
    /// What the spec said (its start or its range), formatted.
    pub spec: String,
}
