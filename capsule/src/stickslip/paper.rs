//! The paper's Algorithm 1 for one slider ([`PaperWall`]), and the step it shares with the
//! capsule runner's arrays of sliders.

use crate::error::CapsuleError;

use super::{TargetSign, WallContact, WallParams, WallSample, check_dt, invalid, sign};

/// What every slider of a `paper` run shares: the wall, the friction limits and the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PaperConsts {
    k: f64,
    c: f64,
    mu_s: f64,
    mu_k: f64,
    inv_dt: f64,
    /// `Δt / c` (0 when `c = 0`): the creep of a wall without a spring, `k = 0`.
    dt_over_c: f64,
    alpha_ret: f64,
    alpha_adv: f64,
    target: TargetSign,
}

/// One slider's Algorithm 1 state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PaperState {
    /// SLIP (else STICK) from the next step on.
    pub(crate) slip: bool,
    /// `x_w`, m.
    pub(crate) x_wall: f64,
    /// `v_w`, m/s.
    pub(crate) v_wall: f64,
    /// `F_w`, N.
    pub(crate) f_wall: f64,
}

impl PaperConsts {
    /// Checks the inputs and precomputes the relaxation factors.
    pub(crate) fn new(
        params: &WallParams,
        dt: f64,
        target: TargetSign,
    ) -> Result<PaperConsts, CapsuleError> {
        params.validate()?;
        check_dt(dt)?;
        let c = params.damping;
        Ok(PaperConsts {
            k: params.stiffness,
            c,
            mu_s: params.static_limit,
            mu_k: params.friction_limit,
            inv_dt: 1.0 / dt,
            dt_over_c: if c > 0.0 { dt / c } else { 0.0 },
            alpha_ret: -(-dt / params.tau_retract).exp_m1(),
            alpha_adv: -(-dt / params.tau_advance).exp_m1(),
            target,
        })
    }

    /// The documented initial state: STICK (SLIP when `mu_s N = 0`), `x_w = v_w = F_w = 0`.
    pub(crate) fn initial(&self) -> PaperState {
        PaperState {
            // STICK needs |F_w| < mu_s N: no force meets that when mu_s N = 0
            slip: self.mu_s == 0.0,
            x_wall: 0.0,
            v_wall: 0.0,
            f_wall: 0.0,
        }
    }

    /// One step of Algorithm 1 for a slider displacement step `dx` (m): the new state and
    /// what the step reports. The one implementation of the step, used by [`PaperWall`] and
    /// by the capsule runner alike (so that they agree bit for bit).
    #[inline(always)]
    pub(crate) fn advance(&self, st: PaperState, dx: f64) -> (PaperState, WallSample) {
        let v_s = dx * self.inv_dt;
        let alpha = if v_s >= 0.0 {
            self.alpha_ret
        } else {
            self.alpha_adv
        };
        let (x_prev, f_prev) = (st.x_wall, st.f_wall);
        if !st.slip {
            let x_w = x_prev + dx;
            let v_w = (x_w - x_prev) * self.inv_dt;
            let f_w = self.k * x_w + self.c * v_w;
            let next = PaperState {
                slip: f_w.abs() >= self.mu_s,
                x_wall: x_w,
                v_wall: v_w,
                f_wall: f_w,
            };
            let sample = WallSample {
                wall: f_w,
                slider: f_w,
                elastic: self.k * x_w,
                slip: 0.0,
            };
            (next, sample)
        } else {
            let v_ref = match self.target {
                TargetSign::SliderVelocity => v_s,
                TargetSign::PreviousWallVelocity => st.v_wall,
                TargetSign::RelativeVelocity => v_s - st.v_wall,
            };
            let f_target = self.mu_k * sign(v_ref);
            let f_w = f_prev + alpha * (f_target - f_prev);
            let x_w = if self.k > 0.0 {
                let x_target = f_w / self.k;
                x_prev + alpha * (x_target - x_prev)
            } else {
                // no spring to relax towards: the wall creeps as its dashpot, c ẋ_w = F_w
                x_prev + self.dt_over_c * f_w
            };
            let v_w = (x_w - x_prev) * self.inv_dt;
            let next = PaperState {
                slip: !(f_w.abs() < (self.k * x_w).abs() && self.mu_s > 0.0),
                x_wall: x_w,
                v_wall: v_w,
                f_wall: f_w,
            };
            let sample = WallSample {
                wall: f_w,
                slider: f_target,
                elastic: self.k * x_w,
                slip: 1.0,
            };
            (next, sample)
        }
    }
}

/// The paper's Algorithm 1 for one slider, transcribed literally (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperWall {
    consts: PaperConsts,
    state: PaperState,
    x_slider: f64,
}

impl PaperWall {
    /// The documented initial state (STICK, or SLIP when `mu_s N = 0`; `x_w = v_w = F_w = 0`)
    /// with the slider at `x_slider0` (m), for a fixed step `dt` (s). A wall stiffness of 0
    /// is a wall without a spring (see the module docs).
    pub fn new(
        params: &WallParams,
        dt: f64,
        x_slider0: f64,
        target: TargetSign,
    ) -> Result<PaperWall, CapsuleError> {
        let consts = PaperConsts::new(params, dt, target)?;
        if !x_slider0.is_finite() {
            return Err(invalid(
                "initial slider displacement",
                x_slider0,
                "must be finite",
            ));
        }
        Ok(PaperWall {
            consts,
            state: consts.initial(),
            x_slider: x_slider0,
        })
    }

    /// A wall of the given constants and state with the slider at `x_slider` (the capsule
    /// runner's replay).
    pub(crate) fn from_parts(consts: PaperConsts, state: PaperState, x_slider: f64) -> PaperWall {
        PaperWall {
            consts,
            state,
            x_slider,
        }
    }

    /// Relaxation factors `(α_ret, α_adv) = (1 − e^{−Δt/τ_ret}, 1 − e^{−Δt/τ_adv})`.
    pub fn alphas(&self) -> (f64, f64) {
        (self.consts.alpha_ret, self.consts.alpha_adv)
    }

    /// Wall velocity of the last step `v_w`, m/s.
    pub fn wall_velocity(&self) -> f64 {
        self.state.v_wall
    }

    /// Wall force of the last step `F_w`, N.
    pub fn wall_force(&self) -> f64 {
        self.state.f_wall
    }
}

impl WallContact for PaperWall {
    #[inline]
    fn step(&mut self, x_slider: f64) -> WallSample {
        let dx = x_slider - self.x_slider;
        self.x_slider = x_slider;
        let (state, sample) = self.consts.advance(self.state, dx);
        self.state = state;
        sample
    }

    fn wall_displacement(&self) -> f64 {
        self.state.x_wall
    }

    fn is_slipping(&self) -> bool {
        self.state.slip
    }
}
