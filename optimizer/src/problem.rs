//! The optimisation problem as data: fixed data of the capsule, the limits, the objective and
//! the law family.

use camdesign::{ContactMaterials, MotionLaw, SliderLoads, TipGeometry};
use capsule::stickslip::WallParams;

use crate::error::OptimizeError;

/// What to optimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// Maximise the duty asymmetry `Δd`.
    Asymmetry,
    /// Maximise the ideal mean thrust (the same optimum as `Asymmetry`, reported in N).
    IdealThrust,
    /// Maximise the viscoelastic (`kv-coulomb`) mean thrust at the operating speed.
    ViscoelasticThrust,
    /// Minimise the ideal thrust's ripple cv.
    MinRipple,
    /// Minimise the peak motor (drive) torque.
    MinPeakTorque,
    /// Minimise the amplitude of the rocking moment of the sliders' inertial forces
    /// ([`crate::rocking_amplitude`], exact), N·m.
    MinRocking,
}

impl Objective {
    /// The spec name.
    pub fn as_str(self) -> &'static str {
        match self {
            Objective::Asymmetry => "asymmetry",
            Objective::IdealThrust => "ideal-thrust",
            Objective::ViscoelasticThrust => "viscoelastic-thrust",
            Objective::MinRipple => "min-ripple",
            Objective::MinPeakTorque => "min-peak-torque",
            Objective::MinRocking => "min-rocking",
        }
    }

    /// True for the objectives that are minimised (min-ripple, min-peak-torque, min-rocking):
    /// their report value is the figure itself, and the best jump count has the least.
    pub fn minimises(self) -> bool {
        matches!(
            self,
            Objective::MinRipple | Objective::MinPeakTorque | Objective::MinRocking
        )
    }
}

/// The motion laws of the oscar family's rise and fall ([`MotionLaw::Line`] for the straight
/// pieces of lines and fillets).
///
/// A smooth piece (any law but the line) runs from corner to corner with zero slope at both
/// ends: its steepest slope is `c_v H / L` (`c_v` = [`MotionLaw::peak_velocity`]), still
/// linear in the lengths for a fixed law, so the fall and rise angle limits stay linear rows.
/// It meets a dwell or another smooth piece tangentially (no fillet there); its smallest
/// radius of curvature (certified, [`camdesign::Smooth::min_radius`]) is what `min_blend`
/// and the follower tip radius (plus [`Limits::min_radius_margin`]) bound. A smooth piece
/// meeting a line piece makes a slope corner, whose exact fillet the jump model builds
/// (`smooth_jump::solve_mixed`), so a line rise with a smooth fall (or the reverse) takes
/// `min_blend > 0` and a follower tip radius like any other pair of laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JumpLaws {
    /// Law of every rise (retraction).
    pub rise: MotionLaw,
    /// Law of every fall (advance).
    pub fall: MotionLaw,
}

impl JumpLaws {
    /// Both pieces lines: the lines-and-fillets family of the LP ([`crate::lp`]).
    pub fn is_lines(&self) -> bool {
        self.rise == MotionLaw::Line && self.fall == MotionLaw::Line
    }

    /// Both pieces smooth: no corner anywhere.
    pub fn is_smooth(&self) -> bool {
        self.rise.has_flat_ends() && self.fall.has_flat_ends()
    }

    /// The motion law of every piece of a closed polyline of `corners` (piece `i` from corner
    /// `i` to corner `i + 1`, the last closing to the first): the rise law where the height
    /// grows, the fall law where it drops, a line where it stays (a dwell).
    pub fn for_pieces(&self, corners: &[(f64, f64)]) -> Vec<MotionLaw> {
        let n = corners.len();
        (0..n)
            .map(|i| {
                let (h0, h1) = (corners[i].1, corners[(i + 1) % n].1);
                if h1 > h0 {
                    self.rise
                } else if h1 < h0 {
                    self.fall
                } else {
                    MotionLaw::Line
                }
            })
            .collect()
    }
}

/// The law family searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Per jump: a straight rise, a straight fall, a dwell, fillets at the three corners.
    Oscar,
    /// Per jump: a straight rise, the fall as `segments` lines of equal height whose slopes
    /// follow `(F0 + k h)^(−p)` (steep where the spring is weak), a dwell, fillets everywhere.
    FallChain {
        /// Number of fall segments, ≥ 2.
        segments: usize,
    },
}

/// Default [`Limits::min_radius_margin`], m (0.01 mm): five times the default STL chordal
/// tolerance (0.002 mm), so the cam surface's sharpest crest is resolved by several chords at
/// that tolerance instead of lying within it of a sharp edge (a cusp), and its offsets have
/// bounded curvature for the exports' arc fits.
pub const DEFAULT_RADIUS_MARGIN: f64 = 0.01e-3;

/// Limits of the design (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Smallest stroke, m.
    pub stroke_min: f64,
    /// Largest stroke, m (equal to `stroke_min` for an exact stroke).
    pub stroke_max: f64,
    /// Steepest fall (advance) slope angle at the inner contact radius, rad.
    pub max_fall_angle: f64,
    /// Steepest rise (retraction) slope angle at the inner contact radius, rad.
    pub max_rise_angle: f64,
    /// Smallest fillet radius, m.
    pub min_blend: f64,
    /// Margin of every crest above the follower tip radius, m (`[limits]
    /// min_radius_margin_mm`): with a tip of radius `ρ > 0`, every convex fillet and every
    /// smooth piece's certified smallest radius is at least `ρ` plus this, so the cam surface
    /// (the law offset by `ρ`) keeps a crest radius of at least the margin — no near-cusp for
    /// the exports to tessellate or fit ([`DEFAULT_RADIUS_MARGIN`]). Unused without a tip.
    pub min_radius_margin: f64,
    /// Smallest dwell fraction per revolution.
    pub min_dwell_fraction: f64,
    /// Preload range, N.
    pub preload_min: f64,
    /// Preload range, N.
    pub preload_max: f64,
    /// Largest peak drive torque at the cam, N·m (`None` = no limit): the exact maximum of
    /// the motor torque over a revolution ([`camdesign::DriveModel::peak_drive_and_brake`]).
    pub max_motor_torque: Option<f64>,
    /// Largest brake torque at the cam, N·m (`None` = no limit): the magnitude of the most
    /// negative motor torque, where the springs drive the cam back through the gearhead.
    pub max_brake_torque: Option<f64>,
    /// Largest ideal ripple cv (`None` = no limit).
    pub max_ripple_cv: Option<f64>,
    /// Smallest follower contact margin at the operating speed, N (`None` = no check).
    pub min_separation_margin: Option<f64>,
    /// Largest rocking-moment amplitude ([`crate::rocking_amplitude`], exact), N·m
    /// (`None` = no limit).
    pub max_rocking_moment: Option<f64>,
    /// Largest Hertz peak contact pressure between tip and cam at the operating speed, Pa
    /// (`None` = no limit): the exact maximum over a revolution
    /// ([`camdesign::ContactModel::max_pressure`]); needs [`Capsule::contact`].
    pub max_contact_stress: Option<f64>,
    /// Smallest yield margin, the weaker material's yield-onset pressure over the largest
    /// contact pressure (`None` = no limit); needs [`Capsule::contact`].
    pub min_yield_margin: Option<f64>,
}

/// Everything fixed about the capsule (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Capsule {
    /// Number of sliders.
    pub sliders: usize,
    /// Pitch radius, m.
    pub pitch_radius: f64,
    /// Inner contact radius, m.
    pub inner_radius: f64,
    /// Follower tip radius, m: every crest of the law must be at least this round.
    pub tip_radius: f64,
    /// Loads of one slider; its `preload` is replaced by the optimiser's choice.
    pub loads: SliderLoads,
    /// Bearing loss at the cam, N·m.
    pub bearing_loss: f64,
    /// Loss per slider of the ideal model, N.
    pub wall_loss: f64,
    /// Operating cam speed, rad/s.
    pub omega: f64,
    /// Wall parameters for the viscoelastic objective.
    pub wall: WallParams,
    /// The tip's contact shape and the materials, for the contact stress limits (`None`: a
    /// knife edge, no contact stress).
    pub contact: Option<ContactSetup>,
}

/// What the contact stress of a design needs beyond its law and loads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSetup {
    /// The tip's radius (the capsule's `tip_radius`) and shape.
    pub tip: TipGeometry,
    /// The cam's and the tip's materials.
    pub materials: ContactMaterials,
}

/// A whole problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Fixed data.
    pub capsule: Capsule,
    /// Limits.
    pub limits: Limits,
    /// Objective.
    pub objective: Objective,
    /// Family.
    pub family: Family,
    /// Motion laws of the oscar family's rise and fall (lines by default).
    pub laws: JumpLaws,
    /// Jump counts to try.
    pub jumps: Vec<u32>,
}

impl Problem {
    /// The least radius of every crest of the law (convex fillets, and the certified smallest
    /// radius of the smooth pieces), m: the follower tip radius plus
    /// [`Limits::min_radius_margin`] with a tip, 0 without one.
    pub fn min_crest_radius(&self) -> f64 {
        let tip = self.capsule.tip_radius;
        if tip > 0.0 {
            tip + self.limits.min_radius_margin
        } else {
            0.0
        }
    }

    /// Checks the data.
    pub fn validate(&self) -> Result<(), OptimizeError> {
        let l = &self.limits;
        let bad = |name, value: f64, rule: &str| {
            Err(OptimizeError::InvalidInput {
                name,
                value,
                rule: rule.into(),
            })
        };
        if !(l.stroke_min > 0.0 && l.stroke_max >= l.stroke_min && l.stroke_max.is_finite()) {
            return bad(
                "stroke_mm",
                l.stroke_min * 1e3,
                "needs 0 < stroke_min ≤ stroke_max",
            );
        }
        for (name, a) in [
            ("max_fall_angle_deg", l.max_fall_angle),
            ("max_rise_angle_deg", l.max_rise_angle),
        ] {
            if !(a > 0.0 && a < std::f64::consts::FRAC_PI_2) {
                return bad(
                    name,
                    a.to_degrees(),
                    "must lie strictly between 0 and 90 degrees",
                );
            }
        }
        if !(l.min_blend.is_finite() && l.min_blend >= 0.0) {
            return bad("min_blend_mm", l.min_blend * 1e3, "must be ≥ 0");
        }
        if !(l.min_radius_margin.is_finite() && l.min_radius_margin >= 0.0) {
            return bad(
                "min_radius_margin_mm",
                l.min_radius_margin * 1e3,
                "must be ≥ 0",
            );
        }
        if !(l.min_dwell_fraction >= 0.0 && l.min_dwell_fraction < 1.0) {
            return bad(
                "min_dwell_fraction",
                l.min_dwell_fraction,
                "must lie in [0, 1)",
            );
        }
        if !(l.preload_min >= 0.0 && l.preload_max >= l.preload_min && l.preload_max.is_finite()) {
            return bad(
                "preload_min_n",
                l.preload_min,
                "needs 0 ≤ preload_min ≤ preload_max",
            );
        }
        for (name, v) in [
            ("max_motor_torque_mnm", l.max_motor_torque),
            ("max_brake_torque_mnm", l.max_brake_torque),
        ] {
            if let Some(t) = v
                && !(t.is_finite() && t > 0.0)
            {
                return bad(name, t * 1e3, "must be a finite number > 0");
            }
        }
        if self.jumps.is_empty() || self.jumps.iter().any(|&k| k == 0 || k > 360) {
            return bad("jumps", 0.0, "give jump counts from 1 to 360");
        }
        if let Family::FallChain { segments } = self.family
            && !(2..=12).contains(&segments)
        {
            return bad("fall_segments", segments as f64, "must lie in 2..=12");
        }
        if !self.laws.is_lines() && self.family != Family::Oscar {
            return bad(
                "fall_segments",
                0.0,
                "the fall-chain family is a chain of lines: smooth rise and fall laws belong to the oscar family",
            );
        }
        if let Some(m) = l.max_rocking_moment
            && !(m.is_finite() && m > 0.0)
        {
            return bad(
                "max_rocking_moment_mnm",
                m * 1e3,
                "must be a finite number > 0",
            );
        }
        for (name, v, unit) in [
            ("max_contact_stress_mpa", l.max_contact_stress, 1e-6),
            ("min_yield_margin", l.min_yield_margin, 1.0),
        ] {
            if let Some(x) = v {
                if !(x.is_finite() && x > 0.0) {
                    return bad(name, x * unit, "must be a finite number > 0");
                }
                if self.capsule.contact.is_none() {
                    return bad(
                        name,
                        x * unit,
                        "a contact stress limit needs the tip's contact shape and materials (a round tip: tip_radius_mm > 0)",
                    );
                }
            }
        }
        let rocking = self.objective == Objective::MinRocking || l.max_rocking_moment.is_some();
        if rocking && !(self.capsule.loads.mass > 0.0) {
            return bad(
                "mass_g",
                self.capsule.loads.mass * 1e3,
                "the rocking moment is the sliders' mass times their acceleration: give the follower a mass (follower.mass_g > 0)",
            );
        }
        let c = &self.capsule;
        if c.sliders == 0 || !(c.pitch_radius > 0.0) || !(c.inner_radius > 0.0) || !(c.omega > 0.0)
        {
            return bad(
                "capsule",
                c.sliders as f64,
                "needs sliders ≥ 1, radii > 0 and a speed > 0",
            );
        }
        c.loads
            .validate()
            .map_err(|e| OptimizeError::InvalidInput {
                name: "loads",
                value: 0.0,
                rule: e.to_string(),
            })?;
        Ok(())
    }
}
