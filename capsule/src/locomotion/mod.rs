//! The free capsule: its position found at every step from the balance of the wall forces
//! with the load, for both wall models, run to a periodic gait ([`locomote`]).
//!
//! # The model
//!
//! The capsule's axial position `X(t)` (m, forward positive) is unknown. Slider `i` sits at
//! `x_i(θ) = h(θ − φ_i)` behind the capsule's datum (positive backward, DESIGN.md §1), so its
//! displacement relative to the wall, positive backward, is `u_i = x_i − X`: the wall models
//! of [`crate::stickslip`] see `u_i` where the clamped capsule has `x_i`. Per step
//! `(t_{j−1}, t_j]` the slider steps `Δx_i` are known from the law and the capsule's step `ΔX`
//! solves the quasi-static balance
//!
//! ```text
//! G(ΔX) = Σ_i F_wall,i(Δx_i − ΔX) − F_load(V) − m (V − V_prev)/Δt = 0,   V = ΔX/Δt
//! ```
//!
//! with `F_wall,i` what the wall model reports for the step (`kv-coulomb`: the exact mean over
//! the step; `paper`: Algorithm 1's value at its end), `F_load(V) = F_0 + c_v V` ([`Load`]) and
//! `m` the capsule's mass (0: quasi-static). Each `F_wall,i` is non-decreasing in the slider's
//! backward step and the load non-decreasing in `V`, so `G` is non-increasing in `ΔX`: the
//! root is bracketed (from the previous step's `ΔX`, doubling outwards) and found by
//! regula falsi (Illinois) safeguarded by bisection to the last few ulps of `ΔX`; the
//! balance is then met to rounding.
//!
//! `G` jumps where friction is set-valued: a slipping `paper` slider's `F_target =
//! mu_k N sign(v_s)` switches sign as its relative velocity crosses 0 (on a line law every
//! retracting slider crosses at the same `ΔX`, where they hold the capsule), and a nearly
//! rigid `kv-coulomb` wall is nearly a jump. There the bracket closes on the jump `[a, b]`
//! with `G(a) > 0 > G(b)`, and camforge takes the convex combination of the two one-sided
//! steps, weight `w = G(a)/(G(a) − G(b))` on `b`: the wall forces, the wall displacements
//! and `ΔX` are blended so that the balance holds exactly; the friction force of the sliders
//! at zero relative velocity is the value in `[−mu_k N, mu_k N]` that the balance needs (the
//! set-valued Coulomb law). Mode flags are taken from the nearer side.
//!
//! When no `ΔX` balances (a constant load beyond what every slider can hold, `n L_s`, with
//! neither mass nor viscous load to bound the motion) the run stops as
//! [`SteadyState::Runaway`]: the capsule is driven back without bound.
//!
//! # Gait and convergence
//!
//! The run starts with the capsule at rest (`X = 0`) and the walls as `simulate` starts
//! them, and runs revolution after revolution. The gait is periodic when the distance per
//! revolution `D` and the cycle mean of `Σ k x_w` settle, with the test of
//! [`crate::stickslip::simulate_capsule`] (a change within the tolerance, and so the change
//! still to come at the last ratio): `D` within `distance_tol + rel_tol |D|`, the elastic
//! mean within `abs_tol + rel_tol |mean|`. The step check and its refinement are
//! `simulate`'s: a converged run is repeated at twice the steps; two runs agree when both
//! converged and their `D` differ by at most `step_tol` times the kinematic distance per
//! revolution; otherwise the steps are doubled (with `refine`) until two successive runs
//! agree within `max_slider_steps`, else [`SteadyState::StepCapReached`] (or, without
//! refinement, [`SteadyState::StepSensitive`]).
//!
//! # Kinematic speed
//!
//! With rigid walls that hold, every retracting slider stands still on the wall and the
//! capsule moves at their speed: for a law of straight rises that is
//! `V_kin = R f / d_ret`, `R` the total rise per revolution (`k H`), `f = ω/2π`, `d_ret` the
//! retract duty; per revolution `R / d_ret`. `R` is half the law's total variation.
//!
//! ```
//! use camdesign::{oscar, MotionLaw, OscarParams};
//! use capsule::locomotion::{locomote, Load, LocomotionSettings};
//! use capsule::stickslip::{WallModel, WallParams};
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
//!     rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
//! }).unwrap();
//! let omega = 10.0 * std::f64::consts::TAU / 60.0; // 10 rpm
//! let settings = LocomotionSettings::new(WallModel::KvCoulomb, 12, omega);
//! let gait = locomote(&law, &WallParams::PAPER, &Load::NONE, &settings).unwrap();
//! assert!(gait.converged);
//! // 0.770 of the rigid wall's 11 mm per revolution: the wall stretches (docs/models.md)
//! assert!(gait.speed_ratio > 0.76 && gait.speed_ratio < 0.78);
//! ```

mod balance;
mod run;
mod stall;

use serde::Serialize;

use crate::error::CapsuleError;
use crate::stickslip::{SteadyState, StickSlipSettings, WallModel};

pub use self::run::locomote;
pub use self::stall::{StallLoad, stall_load};

/// The load the capsule pulls: a constant drag, a viscous drag and a tether over a bend, SI.
/// Positive loads resist forward motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Load {
    /// Constant drag `F_d`, N (≥ 0): the capsule body's friction while it moves forward, a
    /// load cell's pull.
    pub drag: f64,
    /// Viscous drag `c_v`, N·s/m (≥ 0): the force `c_v V`, of the sign of the speed.
    pub viscous: f64,
    /// Tether tension at its free end `F_0`, N (≥ 0).
    pub tether_base: f64,
    /// Angle the tether wraps over the bends of the bowel `θ_w`, rad (≥ 0).
    pub tether_wrap: f64,
    /// Friction coefficient of the tether on the wall `μ_t` (≥ 0): capstan law
    /// `F = F_0 e^{μ_t θ_w}`.
    pub tether_friction: f64,
}

impl Load {
    /// No load.
    pub const NONE: Load = Load {
        drag: 0.0,
        viscous: 0.0,
        tether_base: 0.0,
        tether_wrap: 0.0,
        tether_friction: 0.0,
    };

    /// A constant load `F` (N) alone.
    pub fn constant_n(f: f64) -> Load {
        Load {
            drag: f,
            ..Load::NONE
        }
    }

    /// The tether's tension at the capsule, capstan law `F_0 e^{μ_t θ_w}`, N.
    pub fn tether(&self) -> f64 {
        self.tether_base * (self.tether_friction * self.tether_wrap).exp()
    }

    /// The speed-independent part of the load, drag plus tether, N.
    pub fn constant(&self) -> f64 {
        self.drag + self.tether()
    }

    /// The load at speed `v` (m/s), `F_d + F_0 e^{μ_t θ_w} + c_v v`, N.
    pub fn at(&self, v: f64) -> f64 {
        self.constant() + self.viscous * v
    }

    /// The same load with its constant part replaced by `f` (N): the drag set to `f`, no
    /// tether; the viscous part kept (the speed–load curve's points).
    pub fn with_constant(&self, f: f64) -> Load {
        Load {
            drag: f,
            tether_base: 0.0,
            ..*self
        }
    }

    /// Checks every field is finite and ≥ 0 (the drag may be any finite force: a negative
    /// one pushes the capsule) and the tether's tension is finite.
    pub fn validate(&self) -> Result<(), CapsuleError> {
        let check = |name: &'static str, v: f64, nonneg: bool| {
            if v.is_finite() && (!nonneg || v >= 0.0) {
                Ok(())
            } else {
                Err(CapsuleError::InvalidInput {
                    name,
                    value: v,
                    rule: if nonneg {
                        "must be finite and ≥ 0".into()
                    } else {
                        "must be finite".into()
                    },
                })
            }
        };
        check("drag", self.drag, false)?;
        check("viscous drag", self.viscous, true)?;
        check("tether base tension", self.tether_base, true)?;
        check("tether wrap angle", self.tether_wrap, true)?;
        check("tether friction", self.tether_friction, true)?;
        check("tether tension", self.tether(), true)
    }
}

/// Settings of a free-capsule run: those of a clamped run, the capsule's mass and the
/// distance tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocomotionSettings {
    /// Model, sliders, cam speed, steps, revolutions, tolerances, step check and refinement,
    /// as a clamped run's (see [`StickSlipSettings`]); `abs_tol` is the elastic mean's.
    pub run: StickSlipSettings,
    /// The capsule's mass, kg (≥ 0; 0 = quasi-static).
    pub mass: f64,
    /// Absolute tolerance on the change of the distance per revolution, m (> 0).
    pub distance_tol: f64,
}

impl LocomotionSettings {
    /// Default absolute tolerance on the distance per revolution, m (1 nm).
    pub const DEFAULT_DISTANCE_TOL: f64 = 1e-9;

    /// A quasi-static capsule with the clamped run's defaults
    /// ([`StickSlipSettings::new`]) and 1 nm per revolution.
    pub fn new(model: WallModel, sliders: usize, omega: f64) -> LocomotionSettings {
        LocomotionSettings {
            run: StickSlipSettings::new(model, sliders, omega),
            mass: 0.0,
            distance_tol: Self::DEFAULT_DISTANCE_TOL,
        }
    }

    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), CapsuleError> {
        self.run.validate()?;
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err(CapsuleError::InvalidInput {
                name: "capsule mass",
                value: self.mass,
                rule: "must be a finite mass ≥ 0 kg".into(),
            });
        }
        if !(self.distance_tol.is_finite() && self.distance_tol > 0.0) {
            return Err(CapsuleError::InvalidInput {
                name: "distance tolerance",
                value: self.distance_tol,
                rule: "must be a finite distance above 0 m".into(),
            });
        }
        Ok(())
    }
}

/// The gait of a free capsule over its last revolution (SI; forward positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gait {
    /// Wall model run.
    pub model: WallModel,
    /// A periodic gait was reached (`status == converged`).
    pub converged: bool,
    /// How the run ended.
    pub status: SteadyState,
    /// Revolutions run.
    pub revolutions: usize,
    /// Steps per revolution of the run reported (after refinement: the finest).
    pub steps_per_rev: usize,
    /// Cam speed, rad/s.
    pub omega_rad_s: f64,
    /// Distance the capsule moved over the last revolution, m.
    pub distance_per_rev_m: f64,
    /// Mean speed over the last revolution, m/s.
    pub mean_speed_m_s: f64,
    /// Kinematic distance per revolution `R / d_ret`, m.
    pub kinematic_per_rev_m: f64,
    /// Kinematic speed `V_kin = R f / d_ret`, m/s.
    pub kinematic_speed_m_s: f64,
    /// `mean_speed / V_kin` (NaN when `V_kin = 0`).
    pub speed_ratio: f64,
    /// Share of slider-steps spent slipping.
    pub slip_fraction: f64,
    /// Cycle mean of `Σ F_wall`, N: the load it carries (with the inertia's mean, 0).
    pub mean_wall_force_n: f64,
    /// Cycle mean of the load `F_load(V)`, N.
    pub mean_load_n: f64,
    /// Cycle mean of `Σ k x_w`, N.
    pub mean_elastic_n: f64,
    /// Largest `|G|` left at a step's balance, N (rounding).
    pub max_residual_n: f64,
    /// Change of the distance per revolution over the last revolution, m (NaN after one).
    pub last_change_m: f64,
    /// Distance per revolution of the run this one was compared with (step check), m.
    pub step_check_per_rev_m: Option<f64>,
    /// Finer minus coarser distance per revolution of the last two runs compared, m.
    pub step_change_m: Option<f64>,
}

#[cfg(test)]
mod tests;
