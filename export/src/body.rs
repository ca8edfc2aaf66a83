//! [`CamBody`]: the ring that carries the cam surface, and the checks shared by the exports.

use std::f64::consts::PI;

use camdesign::{Bend, CamLaw, LawError, LiftCurve, Segment};

use crate::error::{ExportError, Quantity};

/// Thinnest cam body accepted between the top face and the bottom `z = 0`, m (1 µm): an STL
/// stores f32 millimetres, and a thinner wall has faces of almost no area.
pub const MIN_WALL: f64 = 1e-6;

/// The solid that carries a face cam: a hollow ring from `inner_radius` (the bore, for the
/// motor shaft) to `outer_radius`, whose bottom is the plane `z = 0` and whose top face is
/// `z = base_height + surface(θ)` at every radius (a face cam with axial followers has the
/// same height at every radius). SI: metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CamBody {
    /// Bore radius, m.
    pub inner_radius: f64,
    /// Outer radius, m.
    pub outer_radius: f64,
    /// Height of the surface's `h = 0` above the bottom face, m.
    pub base_height: f64,
}

impl CamBody {
    /// Checks the radii (`0 < inner < outer`, finite) and that the base is finite.
    pub fn validate(&self) -> Result<(), ExportError> {
        if !(self.inner_radius.is_finite() && self.inner_radius > 0.0) {
            return Err(ExportError::InvalidInput {
                name: "cam body inner radius",
                value: self.inner_radius,
                quantity: Quantity::Length,
                rule: "must be a finite radius above 0".into(),
            });
        }
        if !(self.outer_radius.is_finite() && self.outer_radius > self.inner_radius) {
            return Err(ExportError::InvalidInput {
                name: "cam body outer radius",
                value: self.outer_radius,
                quantity: Quantity::Length,
                rule: format!(
                    "must be finite and larger than the inner radius {} mm",
                    LawError::format_mm(self.inner_radius)
                ),
            });
        }
        if !self.base_height.is_finite() {
            return Err(ExportError::InvalidInput {
                name: "cam body base height",
                value: self.base_height,
                quantity: Quantity::Length,
                rule: "must be a finite height".into(),
            });
        }
        Ok(())
    }

    /// Checks [`CamBody::validate`] and that the top face `base + surface(θ)` stays at least
    /// [`MIN_WALL`] above the bottom everywhere (the surface goes below 0 by the follower tip
    /// radius where the lift is 0). Returns the thinnest height of the body, m.
    pub fn check_surface(&self, surface: &CamLaw) -> Result<f64, ExportError> {
        self.validate()?;
        let (s, lowest) = lowest_point(surface);
        let thin = self.base_height + lowest;
        if !(thin >= MIN_WALL) {
            return Err(ExportError::BaseTooLow {
                base_mm: self.base_height * 1e3,
                lowest_mm: thin * 1e3,
                theta_deg: surface.theta_of(s).to_degrees(),
                min_wall_mm: MIN_WALL * 1e3,
                needed_mm: (MIN_WALL - lowest) * 1e3,
            });
        }
        Ok(thin)
    }

    /// Exact volume of the body, m³: `½ (R_out² − R_in²) ∫₀^{2π} (base + surface(θ)) dθ`,
    /// with `∫ surface dθ = 2π · mean_lift` computed exactly from the segments (closed form
    /// on lines, arcs and smooth pieces of the pitch curve; on the exact offset of a smooth
    /// piece an adaptive Gauss–Kronrod quadrature to a relative 1e-14, whose error estimate
    /// [`CamBody::volume_error`] gives).
    pub fn exact_volume(&self, surface: &CamLaw) -> f64 {
        let (ri, ro) = (self.inner_radius, self.outer_radius);
        PI * (ro * ro - ri * ri) * (self.base_height + surface.mean_lift())
    }

    /// The error estimate of [`CamBody::exact_volume`], m³: `½ (R_out² − R_in²) / r_p` times
    /// the quadratures' error estimates of the areas of the offset smooth segments (0 for a
    /// law of lines, arcs and pitch smooth pieces, whose areas are closed form).
    pub fn volume_error(&self, surface: &CamLaw) -> f64 {
        let (ri, ro) = (self.inner_radius, self.outer_radius);
        let area_error: f64 = surface
            .segments()
            .iter()
            .map(|g| match g {
                Segment::Smooth(p) => p.area_with_error().1,
                _ => 0.0,
            })
            .sum();
        0.5 * (ro * ro - ri * ri) * area_error / surface.pitch_radius()
    }
}

/// Lowest point `(s, h)` of a law: at a segment end or at the bottom of a valley arc (a
/// smooth segment, whole or clipped, offset or not, is monotone: lowest at an end).
pub(crate) fn lowest_point(law: &CamLaw) -> (f64, f64) {
    let mut best = (0.0, f64::INFINITY);
    let mut take = |s: f64, h: f64| {
        if h < best.1 {
            best = (s, h);
        }
    };
    for g in law.segments() {
        take(g.start(), g.h_start());
        take(g.end(), g.h_end());
        if let Segment::Arc(a) = g
            && a.bend == Bend::Concave
            && a.cs > a.s0
            && a.cs < a.s1
        {
            take(a.cs, a.ch - a.radius);
        }
    }
    best
}

/// Checks that a surface and its pitch law share one pitch radius.
pub(crate) fn check_same_pitch(law: &CamLaw, surface: &CamLaw) -> Result<(), ExportError> {
    let (a, b) = (law.pitch_radius(), surface.pitch_radius());
    if (a - b).abs() > 1e-12 * a.max(b) {
        return Err(ExportError::PitchMismatch {
            law_mm: a * 1e3,
            surface_mm: b * 1e3,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{OscarParams, oscar};

    fn law() -> CamLaw {
        oscar(
            0.01,
            &OscarParams {
                jumps: 1,
                stroke: 0.01,
                advance_fraction: 0.085,
                dwell_fraction: 0.03,
                blend: 0.001,
                rise_law: camdesign::MotionLaw::Line,
                fall_law: camdesign::MotionLaw::Line,
            },
        )
        .unwrap()
    }

    #[test]
    fn cambody_base_must_clear_the_offset_surface() {
        let surf = law().surface(0.0005).unwrap();
        let body = CamBody {
            inner_radius: 0.006,
            outer_radius: 0.012,
            base_height: 0.0004,
        };
        let e = body.check_surface(&surf).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("comes down to -0.1 mm")
                && msg.contains("use a base height of at least 0.501 mm"),
            "{msg}"
        );
        assert!(matches!(e, ExportError::BaseTooLow { lowest_mm, .. } if lowest_mm < 0.0));
        let ok = CamBody {
            base_height: 0.004,
            ..body
        };
        assert!((ok.check_surface(&surf).unwrap() - 0.0035).abs() < 1e-15);
        let bad = CamBody {
            outer_radius: 0.005,
            ..ok
        };
        assert!(matches!(
            bad.validate(),
            Err(ExportError::InvalidInput {
                name: "cam body outer radius",
                ..
            })
        ));
    }

    #[test]
    fn cambody_exact_volume_of_flat_ring() {
        let flat = camdesign::CamLaw::new(
            0.01,
            vec![Segment::Line(camdesign::Line::new(
                0.0,
                0.002,
                std::f64::consts::TAU * 0.01,
                0.002,
            ))],
        )
        .unwrap();
        let body = CamBody {
            inner_radius: 0.006,
            outer_radius: 0.012,
            base_height: 0.004,
        };
        let v = PI * (0.012f64.powi(2) - 0.006f64.powi(2)) * 0.006;
        assert!((body.exact_volume(&flat) - v).abs() < 1e-18);
        assert_eq!(lowest_point(&flat).1, 0.002);
    }
}
