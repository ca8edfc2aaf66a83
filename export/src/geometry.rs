//! The manufacturing geometry of one design, computed once and read by every writer.
//!
//! [`ManufacturingGeometry`] holds the exact pitch law, its offset by the follower tip (the
//! cam surface) and by the tool further (the tool's centre path), and the arc-spline fits of
//! their smooth pieces ([`camdesign::smooth::fit_law`]) with their certified deviations. Each
//! writer reads the curve it draws from it instead of fitting again:
//!
//! | curve | fitted within | read by |
//! |---|---|---|
//! | the pitch law | the fit tolerance | DXF (layer `PITCH`) |
//! | the cam surface | the fit tolerance | DXF (`SURFACE`, `SURFACE_RIN`, `SURFACE_ROUT`) |
//! | the cam surface | half the solid tolerance | STEP (its B-splines take the other half) |
//! | the cam surface, exact | — | STL (sampled with proven bounds), the body checks |
//! | the tool's centre path | the fit tolerance | machining table, G-code |
//! | the tool's centre path, exact | — | the gouge check, the deviation at `r_in`, `r_out` |
//!
//! The surface is fitted twice because the STEP asks a finer tolerance of it (by default
//! 0.01 µm, against the 0.5 µm of `[export] fit_tolerance_mm`). A law without smooth segments
//! is its own fit (deviation `None`), so it is written exactly, as before. Building the stage
//! first refuses near-cusps ([`crate::smooth::check_near_cusp`]), before any fit runs.

use camdesign::CamLaw;
use camdesign::smooth::{LawFit, fit_law};

use crate::body::check_same_pitch;
use crate::error::{ExportError, Quantity};
use crate::smooth::{check_fit_tolerance, check_near_cusp, fitted, has_smooth, max_deviation};
use crate::tool::tool_path;

/// What the geometry stage needs besides the law and its surface (SI: metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometrySettings {
    /// Radius of the tool's section, m: the wire radius plus the spark gap of a wire EDM, or
    /// the cutter radius of a mill (0: the tool's centre path is the surface).
    pub tool_radius: f64,
    /// Tolerance of the arc-spline fits the DXF and the machining path draw, m (the spec's
    /// `[export] fit_tolerance_mm`; [`crate::smooth::DEFAULT_FIT_TOLERANCE`]).
    pub fit_tolerance: f64,
    /// Tolerance of the STEP solid's top faces, m (`step::DEFAULT_FIT_TOLERANCE`): the
    /// surface is fitted to half of it for the solid.
    pub solid_tolerance: f64,
    /// Chordal tolerance of the STL, m: the cam surface's smallest radius must reach it.
    pub chordal_tolerance: f64,
    /// Path tolerance of the machining table, m: the tool path's smallest radius must reach
    /// it.
    pub path_tolerance: f64,
}

/// The exact law, its offsets for the tip and the tool, and their arc-spline fits with the
/// certified deviations, for every file of one design (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct ManufacturingGeometry {
    law: CamLaw,
    surface: CamLaw,
    tool_path: CamLaw,
    settings: GeometrySettings,
    pitch_fit: LawFit,
    surface_fit: LawFit,
    tool_fit: LawFit,
    solid_fit: Option<LawFit>,
}

impl ManufacturingGeometry {
    /// The stage of `law` (the pitch curve) and `surface` (the cam surface,
    /// `law.surface(tip_radius)`).
    ///
    /// Errors, in this order: a surface of another pitch radius
    /// ([`ExportError::PitchMismatch`]), a near-cusp of the surface or of the tool path
    /// ([`ExportError::NearCusp`]), a fit tolerance outside
    /// [`crate::smooth::MIN_FIT_TOLERANCE`]..=[`crate::smooth::MAX_FIT_TOLERANCE`] or a solid
    /// tolerance that is not a positive length ([`ExportError::InvalidInput`]), a valley the
    /// tool does not fit ([`ExportError::Law`], from [`CamLaw::offset_up`]), and a fit that
    /// fails ([`ExportError::SmoothFit`]).
    pub fn new(
        law: &CamLaw,
        surface: &CamLaw,
        settings: &GeometrySettings,
    ) -> Result<ManufacturingGeometry, ExportError> {
        check_same_pitch(law, surface)?;
        check_near_cusp(
            surface,
            settings.tool_radius,
            settings.chordal_tolerance,
            settings.path_tolerance,
        )?;
        check_fit_tolerance(settings.fit_tolerance)?;
        let solid = settings.solid_tolerance;
        if !(solid.is_finite() && solid > 0.0) {
            return Err(ExportError::InvalidInput {
                name: "solid tolerance",
                value: solid,
                quantity: Quantity::Length,
                rule: "must be a finite length above 0".into(),
            });
        }
        let exact_path = tool_path(surface, settings.tool_radius)?;
        let tool_fit = fitted(&exact_path, settings.fit_tolerance)?;
        let pitch_fit = fitted(law, settings.fit_tolerance)?;
        let surface_fit = fitted(surface, settings.fit_tolerance)?;
        let solid_fit = if has_smooth(surface) {
            Some(fit_law(surface, 0.5 * solid)?)
        } else {
            None
        };
        Ok(ManufacturingGeometry {
            law: law.clone(),
            surface: surface.clone(),
            tool_path: exact_path,
            settings: *settings,
            pitch_fit,
            surface_fit,
            tool_fit,
            solid_fit,
        })
    }

    /// The settings the stage was built with.
    pub fn settings(&self) -> &GeometrySettings {
        &self.settings
    }

    /// The exact pitch law.
    pub fn law(&self) -> &CamLaw {
        &self.law
    }

    /// The exact cam surface: the pitch law offset by the follower tip.
    pub fn surface(&self) -> &CamLaw {
        &self.surface
    }

    /// The exact path of the tool's centre: the surface offset up by the tool radius.
    pub fn tool_path(&self) -> &CamLaw {
        &self.tool_path
    }

    /// The radius of the tool's section, m.
    pub fn tool_radius(&self) -> f64 {
        self.settings.tool_radius
    }

    /// The tolerance of the fits of the pitch law, the surface and the tool path, m.
    pub fn fit_tolerance(&self) -> f64 {
        self.settings.fit_tolerance
    }

    /// The arc-spline fit of the pitch law within [`ManufacturingGeometry::fit_tolerance`]
    /// (the DXF's pitch curve).
    pub fn pitch_fit(&self) -> &LawFit {
        &self.pitch_fit
    }

    /// The arc-spline fit of the cam surface within [`ManufacturingGeometry::fit_tolerance`]
    /// (the DXF's surface curves).
    pub fn surface_fit(&self) -> &LawFit {
        &self.surface_fit
    }

    /// The arc-spline fit of the tool's centre path within
    /// [`ManufacturingGeometry::fit_tolerance`] (the machining table's path).
    pub fn tool_fit(&self) -> &LawFit {
        &self.tool_fit
    }

    /// The arc-spline fit of the cam surface within half the solid tolerance, which the STEP's
    /// top faces follow; `None` when the surface has no smooth segment (the STEP then follows
    /// the exact surface).
    pub fn solid_fit(&self) -> Option<&LawFit> {
        self.solid_fit.as_ref()
    }

    /// The largest certified deviation of the drawn pitch curve and surface (the DXF's) from
    /// the exact ones, m; `None` without smooth segments.
    pub fn drawing_deviation(&self) -> Option<f64> {
        max_deviation(self.pitch_fit.deviation, self.surface_fit.deviation)
    }

    /// The largest certified deviation of a fitted curve the DXF and the machining path draw
    /// from the exact one, m; `None` without smooth segments.
    pub fn fit_deviation(&self) -> Option<f64> {
        max_deviation(self.drawing_deviation(), self.tool_fit.deviation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{MotionLaw, OscarParams, oscar};

    fn settings(tool_radius: f64) -> GeometrySettings {
        GeometrySettings {
            tool_radius,
            fit_tolerance: crate::smooth::DEFAULT_FIT_TOLERANCE,
            solid_tolerance: 1e-8,
            chordal_tolerance: 2e-6,
            path_tolerance: 1e-6,
        }
    }

    #[test]
    fn geometry_fits_each_curve_as_the_writers_did() {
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
        let surface = law.surface(0.0001).unwrap();
        let g = ManufacturingGeometry::new(&law, &surface, &settings(0.00012)).unwrap();
        let tol = crate::smooth::DEFAULT_FIT_TOLERANCE;
        assert_eq!(g.pitch_fit(), &fitted(&law, tol).unwrap());
        assert_eq!(g.surface_fit(), &fitted(&surface, tol).unwrap());
        let path = tool_path(&surface, 0.00012).unwrap();
        assert_eq!(g.tool_path(), &path);
        assert_eq!(g.tool_fit(), &fitted(&path, tol).unwrap());
        assert_eq!(g.solid_fit(), Some(&fit_law(&surface, 0.5e-8).unwrap()));
        let worst = g.fit_deviation().unwrap();
        assert!(worst > 0.0 && worst <= tol, "{worst}");
        assert!(g.drawing_deviation().unwrap() <= worst);
    }

    #[test]
    fn geometry_of_lines_and_arcs_is_the_law_itself() {
        let law = oscar(0.010, &OscarParams::paper(2, 0.0002)).unwrap();
        let surface = law.surface(0.0001).unwrap();
        let g = ManufacturingGeometry::new(&law, &surface, &settings(0.0)).unwrap();
        assert_eq!(&g.pitch_fit().law, &law);
        assert_eq!(&g.surface_fit().law, &surface);
        assert_eq!(g.fit_deviation(), None);
        assert!(g.solid_fit().is_none());
        let mut bad = settings(0.0);
        bad.solid_tolerance = 0.0;
        let e = ManufacturingGeometry::new(&law, &surface, &bad).unwrap_err();
        assert!(matches!(e, ExportError::InvalidInput { .. }), "{e}");
    }
}
