//! Hertz contact stress between the follower tip and the cam surface at every angle, its exact
//! largest value over a revolution, the yield margin and a surface-fatigue life estimate.
//!
//! # Geometry
//! The law is the path of the tip's centre (the pitch curve); the cam surface is its offset by
//! the tip radius `ρ`, and both share their normals. In the developed plane at `r_p` the pitch
//! curve has the signed curvature `κ = −h''/(1 + h'²)^{3/2}` (convex, a crest, positive), so
//! the cam surface under the tip has the radius `ρ_cam = 1/κ − ρ` (a crest arc `R` becomes
//! `R − ρ`, a valley `−R` becomes `−(R + ρ)`, a line stays straight) and the effective radius
//! `1/R* = 1/ρ + 1/ρ_cam` is, in closed form,
//! `R* = ρ (1 − ρ κ) = ρ (1 + ρ h''/(1 + h'²)^{3/2})`: `ρ` on a flank, below it on a crest,
//! above it in a valley. A crest no rounder than the tip (`1/κ ≤ ρ`) would put an edge on the
//! surface (`R* = 0`, unbounded stress): the tip could not follow it (an undercut), refused.
//! A sharp valley corner of the pitch curve is a conformal contact (the surface there is an
//! arc of radius `ρ` about the corner, `R* = ∞`): Hertz does not apply, its pressure is the
//! least of the revolution, and it is left out of the extremes (as the torque leaves out the
//! corners' impulses). Radii are taken in the developed plane at `r_p`, as the torque's slope.
//!
//! # Force
//! The normal force on the surface is the torque model's: the axial contact force `F_c` of
//! the force balance (spring, preload, wall and guide friction, inertia) over
//! `cos β − μ_c sin β` with `tan β = h'` (the tip's friction opposes its crossing in `+s`), so
//! `N = F_c √(1 + h'²) / (1 − μ_c h')`: large on a rise the cam drives, small on a fall the
//! spring drives. Where the slider has left the cam (`F_c < 0`) there is no contact.
//!
//! # Stress and exactness
//! A cylinder tip (axis radial) makes a line contact over the contact band
//! `L = r_out − r_in`; a sphere, or a crowned cylinder, a point contact ([`hertz`]). Both
//! peak pressures grow with the one quantity `Q = N / R*` (`p₀ ∝ √Q` on a line, `∝ Q^{1/3}` at
//! a point), so the largest pressure of the revolution is the largest `Q` over one slider's
//! pieces (the torque's, cut where the motion, the torque sign and contact change): on a line
//! piece `Q` is affine (ends only); on a curved piece a branch and bound encloses `Q` and `Q'`
//! over each cell by interval arithmetic on the derivative bounds of the segment kind, keeps
//! the cell ends' values and discards a cell once the bound `max Q ≤ Q(x) + Q'_max t` ∧
//! `Q(y) − Q'_min (w − t)` is within [`CONTACT_TOLERANCE`] of the best value found. The
//! maximum is attained at its reported angle and no more than that below the true one.
//!
//! # Life
//! An S–N line through the weaker material's allowable contact pressure at
//! [`LIFE_REFERENCE_CYCLES`] with the exponent [`LIFE_EXPONENT`] (the ISO 6336-2 pitting
//! life factor of steels, `Z_N = (5·10⁷/N)^{0.0756}`), capped at [`LIFE_CAP_CYCLES`]: an
//! estimate; 0 cycles where the pressure reaches the yield onset (it yields on the first pass). The cam surface's most loaded point meets a slider `n` times per revolution, the
//! tip its peak once per period of the law.

pub mod hertz;
mod interval;
pub mod materials;

use std::f64::consts::{PI, TAU};

use self::hertz::{HertzStress, LINE_YIELD_ONSET, POINT_YIELD_ONSET, line_contact, point_contact};
use self::interval::{Dual, Iv};
use self::materials::Material;
use crate::curve::LiftCurve;
use crate::error::LawError;
use crate::segment::Segment;
use crate::torque::DriveModel;
use crate::torque::pieces::{Forces, SliderPiece, TorquePiece};

/// Relative tolerance to which the largest contact pressure is proven.
pub const CONTACT_TOLERANCE: f64 = 1e-9;
/// The number of cycles at which the allowable contact pressure holds (ISO 6336's knee for
/// steels), cycles.
pub const LIFE_REFERENCE_CYCLES: f64 = 5e7;
/// Exponent `m` of the S–N line `N = N_ref (p_allow / p₀)^m` of the life estimate:
/// `1/0.0756`, the slope of ISO 6336-2's pitting life factor for through-hardened and
/// case-hardened steels between 10⁵ and 5·10⁷ cycles.
pub const LIFE_EXPONENT: f64 = 13.22;
/// Longest life the estimate states, cycles (ISO 6336-2's curves end at 10¹⁰).
pub const LIFE_CAP_CYCLES: f64 = 1e10;

/// Most cells of one piece's branch and bound.
const MAX_CELLS: usize = 200_000;

/// The contact shape of the follower tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TipShape {
    /// A cylinder whose axis is radial: a line contact of the given length (the contact band
    /// `r_out − r_in`), m.
    Cylinder {
        /// Contact length, m.
        length: f64,
    },
    /// A point contact: a sphere (`transverse_radius` = the tip radius) or a crowned cylinder
    /// (the crown radius), m.
    Point {
        /// Radius of the tip across the sliding direction, m.
        transverse_radius: f64,
    },
}

/// The follower tip: its radius in the developed plane and its shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipGeometry {
    /// Tip radius `ρ` in the developed plane (the law's offset), m.
    pub radius: f64,
    /// Contact shape.
    pub shape: TipShape,
}

/// The materials of the cam and the tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMaterials {
    /// The cam.
    pub cam: Material,
    /// The follower tip.
    pub tip: Material,
}

/// The largest contact pressure of a revolution, proven to [`CONTACT_TOLERANCE`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactExtreme {
    /// Peak Hertz pressure `p₀`, Pa (attained at `at_theta`).
    pub pressure: f64,
    /// Cam angle of it for the slider at phase 0, rad, in `[0, 2π)`.
    pub at_theta: f64,
    /// Proven bound of the true largest pressure minus `pressure`, Pa.
    pub gap: f64,
}

/// The contact at one point of the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Normal force on the surface, N (0 where the slider has left the cam).
    pub normal_force: f64,
    /// Effective radius `R*`, m.
    pub effective_radius: f64,
    /// Radius of the cam surface under the tip, m: positive convex, negative concave, `None`
    /// where it is straight.
    pub cam_radius: Option<f64>,
    /// The Hertz stresses.
    pub stress: HertzStress,
}

/// The fatigue life estimate of the most loaded contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FatigueLife {
    /// Cycles of the peak pressure to pitting (an estimate), capped at [`LIFE_CAP_CYCLES`].
    pub cycles: f64,
    /// The same in hours at the drive speed (`None` at speed 0).
    pub hours: Option<f64>,
    /// Which part it is (`"cam"` or `"tip"`: the shorter life of the two).
    pub part: &'static str,
    /// True when the cap bounds it.
    pub capped: bool,
}

/// The contact stress of a design over a revolution.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactReport {
    /// The largest pressure and where.
    pub max: ContactExtreme,
    /// The contact where the pressure is largest.
    pub at_max: ContactPoint,
    /// Contact modulus `E*`, Pa.
    pub contact_modulus: f64,
    /// Peak pressure at which the weaker material starts to yield, Pa (`1.67 σ_y` line,
    /// `1.60 σ_y` point).
    pub yield_onset: f64,
    /// Yield onset over the largest pressure (above 1: no yield).
    pub yield_margin: f64,
    /// The weaker material's allowable contact pressure, Pa.
    pub allowable: f64,
    /// Allowable over the largest pressure.
    pub fatigue_margin: f64,
    /// Life estimate.
    pub life: FatigueLife,
    /// Sample angles, rad.
    pub theta: Vec<f64>,
    /// Peak pressure of the slider at phase 0 at the samples, Pa.
    pub pressure: Vec<f64>,
}

/// The contact stress model of a drive: its law and loads, the tip and the materials.
#[derive(Debug, Clone)]
pub struct ContactModel<'a> {
    drive: &'a DriveModel<'a>,
    tip: TipGeometry,
    materials: ContactMaterials,
    e_star: f64,
}

fn invalid(name: &'static str, value: f64, rule: String) -> LawError {
    LawError::InvalidInput { name, value, rule }
}

impl<'a> ContactModel<'a> {
    /// Builds the model. Refuses a knife edge (tip radius 0), a contact length or transverse
    /// radius ≤ 0, material data out of range, and a law whose crests are not rounder than
    /// the tip (an edge on the surface: unbounded stress).
    pub fn new(
        drive: &'a DriveModel<'a>,
        tip: TipGeometry,
        materials: ContactMaterials,
    ) -> Result<ContactModel<'a>, LawError> {
        if !(tip.radius.is_finite() && tip.radius > 0.0) {
            return Err(invalid(
                "tip radius",
                tip.radius,
                "must be above 0 for a contact stress: a knife edge has an unbounded Hertz pressure".into(),
            ));
        }
        match tip.shape {
            TipShape::Cylinder { length } if !(length.is_finite() && length > 0.0) => {
                return Err(invalid(
                    "outer contact radius",
                    length,
                    "a cylinder tip needs a contact band: the outer contact radius must exceed the inner one".into(),
                ));
            }
            TipShape::Point { transverse_radius }
                if !(transverse_radius.is_finite() && transverse_radius > 0.0) =>
            {
                return Err(invalid(
                    "crown radius",
                    transverse_radius,
                    "must be above 0".into(),
                ));
            }
            _ => {}
        }
        for (part, m) in [("cam", &materials.cam), ("tip", &materials.tip)] {
            let ok = m.youngs_modulus.is_finite()
                && m.youngs_modulus > 0.0
                && m.poisson.is_finite()
                && (0.0..0.5).contains(&m.poisson)
                && m.yield_strength.is_finite()
                && m.yield_strength > 0.0
                && m.allowable_contact.is_finite()
                && m.allowable_contact > 0.0;
            if !ok {
                return Err(invalid(
                    "material",
                    m.youngs_modulus,
                    format!(
                        "the {part}'s material needs E > 0, 0 ≤ ν < 0.5, a yield strength and an allowable contact pressure above 0 (the value is its E, Pa)"
                    ),
                ));
            }
        }
        let law = drive.law();
        let radii = law.radii();
        if let Some(c) = law.corners().iter().find(|c| c.is_convex()) {
            return Err(invalid(
                "tip radius",
                tip.radius,
                format!(
                    "the law has a sharp crest corner at θ = {}°: no round tip can follow it (an edge on the cam, unbounded contact stress); blend it with a fillet larger than the tip",
                    LawError::format_theta(law.theta_of(c.s).to_degrees())
                ),
            ));
        }
        if let Some(r) = radii.min_convex
            && r <= tip.radius * (1.0 + 1e-9)
        {
            return Err(invalid(
                "tip radius",
                tip.radius,
                format!(
                    "the law's sharpest crest has a radius of {} mm, no larger than the tip: the cam surface would have an edge there (unbounded contact stress)",
                    LawError::format_number(r * 1e3)
                ),
            ));
        }
        Ok(ContactModel {
            drive,
            tip,
            e_star: hertz::contact_modulus(&materials.cam, &materials.tip),
            materials,
        })
    }

    /// The contact modulus `E*`, Pa.
    pub fn contact_modulus(&self) -> f64 {
        self.e_star
    }

    /// `R*` of the tip on a law of slope `h1` and second derivative `h2` at a point, m.
    fn effective_radius(&self, h1: f64, h2: f64) -> f64 {
        let rho = self.tip.radius;
        let q = (1.0 + h1 * h1).sqrt();
        rho * (1.0 + rho * h2 / (q * q * q))
    }

    /// The Hertz stresses under the normal force `n` (N) with the effective radius `r` (m).
    fn stress_of(&self, n: f64, r: f64) -> HertzStress {
        let mu = self.drive.loads().contact_friction;
        match self.tip.shape {
            TipShape::Cylinder { length } => line_contact(n, r, length, self.e_star, mu),
            TipShape::Point { transverse_radius } => {
                point_contact(n, r, transverse_radius, self.e_star, mu)
            }
        }
    }

    /// The peak pressure of the quantity `Q = N / R*` (N/m), Pa (increasing in `Q`).
    fn pressure_of_q(&self, q: f64) -> f64 {
        let q = q.max(0.0);
        match self.tip.shape {
            TipShape::Cylinder { length } => (q * self.e_star / (PI * length)).sqrt(),
            TipShape::Point { transverse_radius } => {
                (6.0 * q * self.e_star * self.e_star / (PI.powi(3) * transverse_radius)).cbrt()
            }
        }
    }

    /// The contact at law abscissa `s` of segment `g` with the force balance `balance` (N).
    fn point_of(&self, g: &Segment, s: f64, balance: f64) -> ContactPoint {
        let (h1, h2) = (g.dh(s), g.d2h(s));
        let mu = self.drive.loads().contact_friction;
        let n = balance.max(0.0) * (1.0 + h1 * h1).sqrt() / (1.0 - mu * h1);
        let r = self.effective_radius(h1, h2);
        let kappa = -h2 / (1.0 + h1 * h1).powf(1.5);
        let cam_radius = (kappa != 0.0).then(|| 1.0 / kappa - self.tip.radius);
        ContactPoint {
            normal_force: n,
            effective_radius: r,
            cam_radius,
            stress: self.stress_of(n, r),
        }
    }

    /// The contact of the slider at phase 0 at cam angle `theta` and speed `omega` (rad/s).
    pub fn contact_at(&self, theta: f64, omega: f64) -> ContactPoint {
        let law = self.drive.law();
        let (i, s) = law.locate(theta);
        let g = &law.segments()[i];
        let balance = self.drive.slider_state(theta, omega).balance;
        self.point_of(g, s, balance)
    }

    /// `Q = N / R*` of a contact piece at `s`, N/m.
    fn q_at(&self, f: &Forces, p: &SliderPiece, s: f64) -> f64 {
        let g = &p.seg;
        let (h1, h2) = (g.dh(s), g.d2h(s));
        let b = f.balance(g, s, p.motion).max(0.0);
        b * (1.0 + h1 * h1).sqrt() / ((1.0 - f.mu * h1) * self.effective_radius(h1, h2))
    }

    /// Enclosures of `Q` and `Q'` over the cell `[a, b]` of a contact piece.
    fn q_cell(&self, f: &Forces, p: &SliderPiece, a: f64, b: f64) -> Dual {
        let g = &p.seg;
        let d = g.bounds(a, b);
        let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
        let h = Iv::around(g.h(m), d.d1 * r);
        let h1 = Iv::around(g.dh(m), d.d2 * r);
        let h2 = Iv::around(g.d2h(m), d.d3 * r);
        let h3 = Iv::around(g.d3h(m), d.d4 * r);
        let (x, x1, x2) = (Dual::new(h, h1), Dual::new(h1, h2), Dual::new(h2, h3));
        let one = Dual::constant(1.0);
        let rho = self.tip.radius;
        let force = Dual::constant(f.a0(p.motion)) + x * f.k + x2 * f.c;
        let q = (one + x1 * x1).sqrt();
        let den = one - x1 * f.mu;
        let reff = (one + x2 * rho / (q * q * q)) * rho;
        force * q / (den * reff)
    }

    /// The largest `Q` over one piece, with its abscissa and the proven gap.
    fn piece_max(&self, f: &Forces, p: &SliderPiece) -> (f64, f64, f64) {
        let (fa, fb) = (self.q_at(f, p, p.s0), self.q_at(f, p, p.s1));
        let mut best = if fa >= fb { (fa, p.s0) } else { (fb, p.s1) };
        if p.straight {
            return (best.0, best.1, 0.0);
        }
        let mut gap: f64 = 0.0;
        let mut stack = vec![(p.s0, fa, p.s1, fb)];
        let mut cells = 0;
        while let Some((x, fx, y, fy)) = stack.pop() {
            cells += 1;
            let w = y - x;
            let e = self.q_cell(f, p, x, y).d;
            let ub = if !(e.lo.is_finite() && e.hi.is_finite()) {
                f64::INFINITY
            } else if e.lo >= 0.0 {
                fy
            } else if e.hi <= 0.0 {
                fx
            } else {
                // the two Lipschitz lines from the ends meet at the bound
                let (up, down) = (e.hi, -e.lo);
                (fx * down + fy * up + up * down * w) / (up + down)
            };
            let tol = CONTACT_TOLERANCE * best.0.abs();
            if ub <= best.0 + tol {
                gap = gap.max(ub - best.0);
                continue;
            }
            let mid = 0.5 * (x + y);
            if mid <= x || mid >= y || cells >= MAX_CELLS {
                gap = gap.max(ub - best.0);
                continue;
            }
            let fm = self.q_at(f, p, mid);
            if fm > best.0 {
                best = (fm, mid);
            }
            stack.push((x, fx, mid, fm));
            stack.push((mid, fm, y, fy));
        }
        (best.0, best.1, gap.max(0.0))
    }

    /// The largest peak pressure over a revolution at cam speed `omega` (rad/s), proven to
    /// [`CONTACT_TOLERANCE`], with its angle (every slider sees the same law: the slider at
    /// phase 0 stands for all).
    pub fn max_pressure(&self, omega: f64) -> ContactExtreme {
        self.max_with_point(omega).0
    }

    /// [`ContactModel::max_pressure`] and the contact where it is attained (on the piece
    /// that attains it: at a joint, the side that does).
    fn max_with_point(&self, omega: f64) -> (ContactExtreme, ContactPoint) {
        let (pieces, f) = self.drive.slider_pieces(omega);
        let r = self.drive.law().pitch_radius();
        let mut best: Option<(f64, f64, &SliderPiece)> = None;
        let mut upper: f64 = 0.0;
        for p in pieces.iter().filter(|p| p.contact) {
            let (q, s, gap) = self.piece_max(&f, p);
            upper = upper.max(q + gap);
            if best.is_none_or(|b| q > b.0) {
                best = Some((q, s, p));
            }
        }
        let Some((q, s, p)) = best else {
            let zero = self.stress_of(0.0, self.tip.radius);
            let point = ContactPoint {
                normal_force: 0.0,
                effective_radius: self.tip.radius,
                cam_radius: None,
                stress: zero,
            };
            let ex = ContactExtreme {
                pressure: 0.0,
                at_theta: 0.0,
                gap: 0.0,
            };
            return (ex, point);
        };
        let p0 = self.pressure_of_q(q);
        let mut at = (s / r).rem_euclid(TAU);
        if at >= TAU {
            at = 0.0;
        }
        let point = self.point_of(&p.seg, s, f.balance(&p.seg, s, p.motion));
        let ex = ContactExtreme {
            pressure: p0,
            at_theta: at,
            gap: (self.pressure_of_q(upper.max(q)) - p0).max(0.0),
        };
        (ex, point)
    }

    /// The yield onset of the weaker material for this contact shape, Pa.
    pub fn yield_onset(&self) -> f64 {
        let sy = self
            .materials
            .cam
            .yield_strength
            .min(self.materials.tip.yield_strength);
        match self.tip.shape {
            TipShape::Cylinder { .. } => LINE_YIELD_ONSET * sy,
            TipShape::Point { .. } => POINT_YIELD_ONSET * sy,
        }
    }

    /// The life estimate of a peak pressure `p0` (Pa) at speed `omega` (rad/s): the shorter of
    /// the cam's (`n` cycles per revolution) and the tip's (`tip_cycles_per_rev`); 0 cycles
    /// where `p0` reaches the yield onset (the surface yields on the first pass: no fatigue
    /// line holds there).
    pub fn life(&self, p0: f64, omega: f64, tip_cycles_per_rev: usize) -> FatigueLife {
        let revs_per_hour = omega / TAU * 3600.0;
        let yields = p0 >= self.yield_onset();
        let of = |allow: f64, per_rev: f64, part: &'static str| {
            let raw = if yields {
                0.0
            } else if p0 > 0.0 {
                LIFE_REFERENCE_CYCLES * (allow / p0).powf(LIFE_EXPONENT)
            } else {
                f64::INFINITY
            };
            let capped = !(raw < LIFE_CAP_CYCLES);
            let cycles = raw.min(LIFE_CAP_CYCLES);
            let hours = (revs_per_hour > 0.0).then(|| cycles / (per_rev * revs_per_hour));
            FatigueLife {
                cycles,
                hours,
                part,
                capped,
            }
        };
        let cam = of(
            self.materials.cam.allowable_contact,
            self.drive.sliders() as f64,
            "cam",
        );
        let tip = of(
            self.materials.tip.allowable_contact,
            tip_cycles_per_rev.max(1) as f64,
            "tip",
        );
        let h = |l: &FatigueLife| l.hours.unwrap_or(l.cycles);
        if h(&tip) < h(&cam) { tip } else { cam }
    }

    /// The contact stress over a revolution at speed `omega` (rad/s): the exact largest
    /// pressure, the margins and the life estimate, and the pressure sampled at `samples`
    /// angles for plots.
    pub fn report(&self, omega: f64, samples: usize, tip_cycles_per_rev: usize) -> ContactReport {
        let (max, at_max) = self.max_with_point(omega);
        let m = samples.max(1);
        let theta: Vec<f64> = (0..m).map(|j| TAU * j as f64 / m as f64).collect();
        let pressure = theta
            .iter()
            .map(|&t| self.contact_at(t, omega).stress.pressure)
            .collect();
        let yield_onset = self.yield_onset();
        let allowable = self
            .materials
            .cam
            .allowable_contact
            .min(self.materials.tip.allowable_contact);
        let ratio = |a: f64| {
            if max.pressure > 0.0 {
                a / max.pressure
            } else {
                f64::MAX
            }
        };
        ContactReport {
            at_max,
            contact_modulus: self.e_star,
            yield_onset,
            yield_margin: ratio(yield_onset),
            allowable,
            fatigue_margin: ratio(allowable),
            life: self.life(max.pressure, omega, tip_cycles_per_rev),
            max,
            theta,
            pressure,
        }
    }
}

#[cfg(test)]
mod tests;
