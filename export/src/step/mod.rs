//! STEP (ISO 10303-21, AP214): the cam ring as one closed B-rep solid, in millimetres.
//!
//! # The solid
//!
//! The [`CamBody`] ring from `R_in` to `R_out`, bottom `z = 0`, top `z = base + S(θ)` with `S`
//! the cam surface (`law.surface(tip)`, the same curve the STL's top face follows), the same
//! at every radius. Its faces:
//!
//! - the bottom: a `PLANE` bounded by the two circles (one `CIRCLE` arc per law piece);
//! - the outer wall and the bore: `CYLINDRICAL_SURFACE`s, one face per law piece, each bounded
//!   by a circle arc at `z = 0`, two vertical `LINE`s and the top edge;
//! - the top: one face per law piece (segment of `S`), a `B_SPLINE_SURFACE_WITH_KNOTS` of
//!   degree 1 radially and 5 along θ, ruled along the radial lines as the exact face is
//!   ([`PieceFit`] has the fit and its error); neighbouring pieces share the radial `LINE` at
//!   their joint (the crests and valleys), and the top face shares its two B-spline edges with
//!   the walls.
//!
//! A smooth segment of the surface (a motion-law piece offset by the tip) is replaced by its
//! arc-spline fit ([`camdesign::smooth::fit_law`], fitted to the exact offset curve, with a
//! certified deviation) within half the tolerance, and its lines and arcs are fitted as above
//! within the other half: the two bounds add ([`CamSolid::fit_error`]), so every top face
//! stays within the tolerance of the exact one. A surface without smooth segments is fitted
//! as before, with the whole tolerance.
//!
//! A law piece shorter than [`MIN_PIECE_LENGTH`] joins the piece before it (its faces would be
//! narrower than the law's own joint tolerance); a law of one piece is cut in two at its middle,
//! so that no face meets itself.
//!
//! # Volume
//!
//! By the divergence theorem with `F = (0, 0, z)`, only the top faces count (the bottom has
//! `z = 0`, the walls `n_z = 0`); on a fitted top face `σ = r(u) c(θ) + z(θ) e_z`, so
//! `V = ½ (R_out² − R_in²) Σ ∫ z (c_x c_y' − c_y c_x') dθ` ([`CamSolid::volume`], exact for the
//! polynomials written). The exact solid has `π (R_out² − R_in²) (base + mean S)`
//! ([`CamBody::exact_volume`]).

mod error;
mod fit;
mod part21;

use std::f64::consts::TAU;

use camdesign::smooth::LawFit;
use camdesign::{CamLaw, LiftCurve};

use crate::body::CamBody;
use crate::geometry::ManufacturingGeometry;

pub use self::error::StepError;
pub use self::fit::PieceFit;

/// Default largest distance of the written top face from the exact one, m (0.01 µm).
pub const DEFAULT_FIT_TOLERANCE: f64 = 1e-8;

/// Finest fit tolerance accepted, m (0.1 nm).
pub const MIN_FIT_TOLERANCE: f64 = 1e-10;

/// Coarsest fit tolerance accepted, m (10 µm).
pub const MAX_FIT_TOLERANCE: f64 = 1e-5;

/// Shortest law piece that gets faces of its own, m along `s = r_p θ` (the law's C0 joint
/// tolerance, [`camdesign::GEOMETRY_TOLERANCE`]).
pub const MIN_PIECE_LENGTH: f64 = camdesign::GEOMETRY_TOLERANCE;

/// Longest B-spline span, rad, whatever the radius and tolerance.
const MAX_SPAN: f64 = std::f64::consts::PI / 8.0;

/// One top face: the law segment it follows, its span in θ and its fit.
#[derive(Debug, Clone, PartialEq)]
pub struct TopFace {
    /// Index of the surface segment (the first one, if a shorter one joined it).
    pub segment: usize,
    /// Start angle, rad.
    pub theta_start: f64,
    /// End angle, rad (the last face ends at exactly 2π).
    pub theta_end: f64,
    /// The B-spline fit of the face.
    pub fit: PieceFit,
}

/// The cam ring as a B-rep: the body, the top faces in order of θ (their joints are the
/// vertices of the top face) and the fit tolerance they meet.
#[derive(Debug, Clone, PartialEq)]
pub struct CamSolid {
    body: CamBody,
    faces: Vec<TopFace>,
    joints: Vec<End>,
    tolerance: f64,
    arc_deviation: Option<f64>,
}

use self::fit::End;

impl CamSolid {
    /// Builds the solid of `body` whose top face is `base + surface(θ)`, with every top face
    /// within `tolerance` (m) of the exact surface.
    ///
    /// Errors: a body that is not a ring or a base too low for the surface
    /// ([`StepError::Body`]), a tolerance outside [`MIN_FIT_TOLERANCE`]..[`MAX_FIT_TOLERANCE`],
    /// a segment that cannot be fitted ([`StepError::FitFailed`]).
    pub fn new(surface: &CamLaw, body: &CamBody, tolerance: f64) -> Result<CamSolid, StepError> {
        body.check_surface(surface)?;
        check_tolerance(tolerance)?;
        // Smooth segments: half of the tolerance to their arc-spline fit, half to the
        // B-splines of its lines and arcs (see the module docs).
        let fit = if crate::smooth::has_smooth(surface) {
            Some(
                camdesign::smooth::fit_law(surface, 0.5 * tolerance)
                    .map_err(|e| StepError::Body(e.into()))?,
            )
        } else {
            None
        };
        CamSolid::on(surface, fit.as_ref(), body, tolerance)
    }

    /// The solid of `body` whose top face is `base + surface(θ)` for the surface of a
    /// manufacturing geometry, its top faces following the stage's fit of the surface within
    /// half the solid tolerance ([`ManufacturingGeometry::solid_fit`]) instead of a fit of
    /// their own: the same solid as [`CamSolid::new`] of the surface and the stage's
    /// [`GeometrySettings::solid_tolerance`](crate::geometry::GeometrySettings::solid_tolerance).
    ///
    /// Errors: those of [`CamSolid::new`] but the fit's, which the stage has made.
    pub fn from_geometry(
        geometry: &ManufacturingGeometry,
        body: &CamBody,
    ) -> Result<CamSolid, StepError> {
        let surface = geometry.surface();
        let tolerance = geometry.settings().solid_tolerance;
        body.check_surface(surface)?;
        check_tolerance(tolerance)?;
        CamSolid::on(surface, geometry.solid_fit(), body, tolerance)
    }

    /// The solid of `surface` (exact) whose top faces follow `fit` (its arc-spline fit within
    /// half of `tolerance`, `None` without smooth segments), the body and the tolerance checked.
    fn on(
        surface: &CamLaw,
        fit: Option<&LawFit>,
        body: &CamBody,
        tolerance: f64,
    ) -> Result<CamSolid, StepError> {
        let (surface, arc_deviation, tolerance_of_faces) = match fit {
            Some(fit) => (&fit.law, fit.deviation, 0.5 * tolerance),
            None => (surface, None, tolerance),
        };
        let tolerance_asked = tolerance;
        let tolerance = tolerance_of_faces;
        let rp = surface.pitch_radius();
        let segs = surface.segments();
        // (segment, s_start, s_end) of each face
        let mut pieces: Vec<(usize, f64, f64)> = Vec::with_capacity(segs.len());
        for (i, g) in segs.iter().enumerate() {
            let s0 = if i == 0 { 0.0 } else { g.start() };
            match pieces.last_mut() {
                Some(last) if g.end() - s0 < MIN_PIECE_LENGTH => last.2 = g.end(),
                Some(last) if last.2 - last.1 < MIN_PIECE_LENGTH => {
                    // a vanishing first piece: this one starts where it started
                    *last = (i, last.1, g.end());
                }
                _ => pieces.push((i, s0, g.end())),
            }
        }
        if pieces.len() == 1 {
            let (i, a, b) = pieces[0];
            let mid = 0.5 * (a + b);
            pieces = vec![(i, a, mid), (i, mid, b)];
        }
        let base = body.base_height;
        let n = pieces.len();
        let joints: Vec<End> = pieces
            .iter()
            .enumerate()
            .map(|(j, &(i, s0, _))| {
                let theta = if j == 0 { 0.0 } else { s0 / rp };
                let (sin, cos) = theta.sin_cos();
                End {
                    theta,
                    point: [cos, sin, base + segs[i].h(s0)],
                }
            })
            .collect();
        // the circle's remainder bound R_out √2 Δ⁶ / 46080 stays below 1 % of the tolerance
        let max_span = (0.01 * tolerance * 46080.0
            / (std::f64::consts::SQRT_2 * body.outer_radius))
            .powf(1.0 / 6.0)
            .min(MAX_SPAN);
        let mut faces = Vec::with_capacity(n);
        for (j, &(i, _, _)) in pieces.iter().enumerate() {
            let start = joints[j];
            let end = if j + 1 == n {
                End {
                    theta: TAU,
                    ..joints[0]
                }
            } else {
                joints[j + 1]
            };
            let sixth = |a: f64, b: f64| fit::sixth_derivative_bound(&segs[i], rp, a, b);
            let fit = PieceFit::fit(
                &segs[i],
                &sixth,
                rp,
                base,
                [start, end],
                tolerance,
                max_span,
            )
            .map_err(|e| StepError::FitFailed {
                index: i,
                theta_deg: e.theta.to_degrees(),
                tolerance_mm: tolerance * 1e3,
                error_mm: e.error * 1e3,
                spans: e.spans,
            })?;
            faces.push(TopFace {
                segment: i,
                theta_start: start.theta,
                theta_end: end.theta,
                fit,
            });
        }
        Ok(CamSolid {
            body: *body,
            faces,
            joints,
            tolerance: tolerance_asked,
            arc_deviation,
        })
    }

    /// The cam body.
    pub fn body(&self) -> &CamBody {
        &self.body
    }

    /// The top faces, in order of θ from 0.
    pub fn top_faces(&self) -> &[TopFace] {
        &self.faces
    }

    /// The fit tolerance asked for, m.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The largest distance of a written top face from the exact one, m: the lift error
    /// (proven on lines and arcs, [`PieceFit::lift_error`]) plus the proven bound of the circle
    /// at `R_out`, plus [`CamSolid::arc_deviation`] where the surface has smooth segments.
    pub fn fit_error(&self) -> f64 {
        self.faces
            .iter()
            .map(|f| f.fit.lift_error() + f.fit.circle_error(self.body.outer_radius))
            .fold(0.0, f64::max)
            + self.arc_deviation.unwrap_or(0.0)
    }

    /// The certified deviation of the arc-spline fit of the surface's smooth segments, which
    /// the top faces follow, from the exact surface, m; `None` without smooth segments.
    pub fn arc_deviation(&self) -> Option<f64> {
        self.arc_deviation
    }

    /// Volume enclosed by the written B-rep, m³ (exact for its polynomials; see the module
    /// docs).
    pub fn volume(&self) -> f64 {
        let (ri, ro) = (self.body.inner_radius, self.body.outer_radius);
        0.5 * (ro * ro - ri * ri) * self.faces.iter().map(|f| f.fit.swept_moment()).sum::<f64>()
    }

    /// The solid as a STEP file (AP214, mm), with `name` as the product's name.
    pub fn to_step(&self, name: &str) -> String {
        part21::write(self, name)
    }
}

/// A tolerance of the solid: from [`MIN_FIT_TOLERANCE`] to [`MAX_FIT_TOLERANCE`].
fn check_tolerance(tolerance: f64) -> Result<(), StepError> {
    if !(MIN_FIT_TOLERANCE..=MAX_FIT_TOLERANCE).contains(&tolerance) {
        return Err(StepError::BadTolerance {
            tolerance_mm: tolerance * 1e3,
            min_mm: MIN_FIT_TOLERANCE * 1e3,
            max_mm: MAX_FIT_TOLERANCE * 1e3,
        });
    }
    Ok(())
}

/// The STEP file (AP214, mm) of the cam `body` whose top face is `base + surface(θ)`, fitted
/// to [`DEFAULT_FIT_TOLERANCE`], with `name` as the product's name: the same inputs as
/// [`crate::stl::tessellate`] (the surface, the body) and the spec's name.
///
/// ```
/// use camdesign::{oscar, OscarParams};
/// use export::{CamBody, step};
///
/// let law = oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap();
/// let surface = law.surface(0.0).unwrap();
/// let body = CamBody { inner_radius: 0.006, outer_radius: 0.012, base_height: 0.004 };
/// let text = step::step_string(&surface, &body, "OSCAR single-jump cam").unwrap();
/// assert!(text.starts_with("ISO-10303-21;"));
/// let solid = step::CamSolid::new(&surface, &body, step::DEFAULT_FIT_TOLERANCE).unwrap();
/// let exact = body.exact_volume(&surface);
/// assert!((solid.volume() - exact).abs() < 1e-6 * exact);
/// ```
pub fn step_string(surface: &CamLaw, body: &CamBody, name: &str) -> Result<String, StepError> {
    Ok(CamSolid::new(surface, body, DEFAULT_FIT_TOLERANCE)?.to_step(name))
}
