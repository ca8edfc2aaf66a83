//! Viscoelastic stick–slip wall models (the paper's Algorithm 1 and a well-posed Kelvin–Voigt–Coulomb model).
//!
//! Each slider `i` of a capsule drags a patch of wall through friction. The slider's
//! displacement `x_s(t) = h(ωt − φ_i)` is prescribed by the cam (positive backward, DESIGN.md
//! §1); the wall patch is a massless Kelvin–Voigt element of stiffness `k` (N/m) and damping
//! `c` (N·s/m) with displacement `x_w` (positive backward, 0 unstretched). `mu_s N` and
//! `mu_k N` are the static and kinetic friction limits of one slider (N). Every force here is
//! positive backward on the wall, which is positive forward on the capsule: the capsule
//! thrust is `Σ_i F_wall,i` and the wall traction its negative.
//!
//! # `paper`: Algorithm 1, transcribed literally ([`PaperWall`])
//!
//! On samples `x_s(j)`, `j = 0, 1, …` spaced `Δt`, with `α_ret = 1 − e^{−Δt/τ_ret}` and
//! `α_adv = 1 − e^{−Δt/τ_adv}` computed once:
//!
//! ```text
//! Δx = x_s(j) − x_s(j−1);  v_s = Δx/Δt;  α = α_ret if v_s ≥ 0 else α_adv
//! STICK:  x_w(j) = x_w(j−1) + Δx
//!         v_w(j) = (x_w(j) − x_w(j−1))/Δt
//!         F_w(j) = k x_w(j) + c v_w(j);               if |F_w(j)| ≥ mu_s N: mode ← SLIP
//!         F_slider(j) = F_w(j)
//! SLIP:   F_target = mu_k N sign(v_ref)
//!         F_w(j) = F_w(j−1) + α (F_target − F_w(j−1))
//!         x_w(j) = x_w(j−1) + α (F_w(j)/k − x_w(j−1))
//!         v_w(j) = (x_w(j) − x_w(j−1))/Δt;            if |F_w(j)| < |k x_w(j)|: mode ← STICK
//!         F_slider(j) = F_target
//! F_elastic(j) = k x_w(j)
//! ```
//!
//! The paper leaves two points open; camforge settles them so:
//!
//! - `F_target = mu_k N sign(v_wall(i))` uses `v_wall(i)` before it is computed. The default
//!   reference velocity `v_ref` is the slider velocity `v_s` of the step
//!   ([`TargetSign::SliderVelocity`]); the other readings are
//!   [`TargetSign::PreviousWallVelocity`] (`v_w(j−1)`) and [`TargetSign::RelativeVelocity`]
//!   (`v_s − v_w(j−1)`). `sign(0) = 0`, so in a dwell the slipping wall force relaxes to 0.
//! - Initial state: STICK, `x_w = v_w = F_w = 0` at `t = 0` (sample 0), each slider starting
//!   at its own phase `θ = −φ_i`. A mode switch decided at step `j` acts from step `j + 1`
//!   (the mode a step reports is the branch it took).
//!
//! One guard is camforge's own: STICK holds only while `|F_w| < mu_s N`, which no force
//! meets when `mu_s N = 0`, so such a contact starts in SLIP and never re-sticks. Without the
//! guard every re-stick would take one stick step at a force static friction cannot hold, and
//! a frictionless contact (`mu_s N = mu_k N = 0`) would drag the wall along instead of
//! transmitting nothing; with it, that contact gives `F_w ≡ 0` exactly.
//!
//! The model is not derived from a force balance: the relaxation `α` is tied to the sampling
//! step, the slip exit test `|F_w| < |k x_w|` compares two quantities that coincide when the
//! wall has relaxed (so with `α = 1` it is decided by rounding), and a stick step costs a
//! force jump `k Δx` that grows with `Δt`. [`simulate_capsule`] reports when it does not reach
//! a periodic state instead of hiding it.
//!
//! The same exit test makes the printed algorithm run away when the kinetic limit is small
//! beside the static one: when `F_target` is small the slipping `F_w` relaxes faster than
//! `k x_w` follows it, so `|F_w| < |k x_w|` holds a step or two after every break-away and
//! the contact re-sticks; each stick step moves the wall with the slider. On the paper's cam
//! at 10 rpm with `mu_s N = 0.08 N` this happens for `mu_k N` = 0, 1e-9 or 0.05 N alike: one
//! slider's wall force reaches 0.85 N, ten times the stick threshold, within the first
//! revolution (a [`SteadyState::Runaway`]), while `kv-coulomb` settles at 0.0261 N for
//! `mu_k N = 0` (its static limit still holds the wall up to 0.08 N: `mu_k N = 0` alone is
//! not zero friction).
//!
//! # `kv-coulomb`: Kelvin–Voigt wall with Coulomb friction ([`KvCoulombWall`])
//!
//! The slider moves linearly between samples (`v = Δx/Δt` constant within a step). With
//! `F_req = k x_w + c v` the force the wall needs to follow the slider, and
//! `L_s = max(mu_s N, mu_k N)` the static limit:
//!
//! ```text
//! stick:  ẋ_w = v,        F = F_req                    while |F_req| ≤ L_s
//! slip:   c ẋ_w + k x_w = F,   F = s mu_k N            s = sign(v_rel), v_rel = v − ẋ_w
//!         x_w(t) = x_eq + (x_w(0) − x_eq) e^{−t k/c},  x_eq = s mu_k N / k
//! ```
//!
//! - Slip begins the instant `|F_req| > L_s`, in the direction `s = sign(F_req)`; its force
//!   is `s mu_k N`. Then `c v_rel = s (s F_req − mu_k N) > 0`: the relative velocity has the
//!   sign of the friction force, so friction dissipates.
//! - Slip ends (re-stick) the instant `s v_rel` reaches 0 from above, i.e. when
//!   `|F_req|` falls back to `mu_k N`. Within a step `s v_rel(t) = s v − s ẋ_w(0) e^{−tk/c}`
//!   is monotone, so the crossing time is solved exactly (`t = (c/k) ln(s ẋ_w(0) / s v)`);
//!   at a step boundary the slider velocity jumps and the test is made at once.
//! - Within a step both phases are integrated exactly (linear force in stick, the
//!   exponential above in slip, `e^{−Δt k/c}` precomputed): the model is stable at any `Δt`
//!   and any cam speed, and `|F| ≤ L_s` always.
//! - `c = 0`: the wall is a massless spring; in slip `x_w = x_eq` at once and slip ends
//!   when the slider stops or reverses (`s v ≤ 0`).
//! - `mu_s < mu_k` (the paper's data: 0.08 N < 0.14 N): Coulomb friction then has no
//!   consistent slip for `mu_s N < |F_req| < mu_k N` (sliding at `mu_k N` would drive the
//!   wall ahead of the slider, against the relative velocity). camforge resolves it by the
//!   static limit `L_s = max(mu_s N, mu_k N)`: the wall follows the slider until the force it
//!   needs reaches the kinetic limit, and the slider force is continuous at break-away. With
//!   `mu_s > mu_k` (ordinary stiction) the force drops from `mu_s N` to `mu_k N` at
//!   break-away and the wall springs back with time constant `c/k`.
//! - The wall is massless, so the force on the slider equals the wall force
//!   (`F_slider = F_wall = k x_w + c ẋ_w`). Each reported value is the exact mean over its
//!   step `(t_{j−1}, t_j]`; the slip value is the fraction of the step spent slipping.
//!
//! Rigid-wall limit (`k → ∞`): the slider force is `±mu_k N` by the sign of the slider
//! velocity while it moves. In a dwell the stretched wall is held by static friction, so the
//! force stays at the value it had when the slider stopped (the ideal model says 0): on a cam
//! with a dwell after each fall the rigid `kv-coulomb` mean is `n mu_k N (Δd − d_dwell)`.
//!
//! # Capsule simulation ([`simulate_capsule`])
//!
//! All `n` sliders run at constant `ω` with `steps_per_rev` steps per revolution,
//! `Δt = 2π/(ω steps_per_rev)`, sample `j` at `θ_j = 2π j / steps_per_rev` (slider `i` at
//! `h(θ_j − φ_i)`, evaluated exactly from the law once per run), revolution after revolution.
//! Revolution `r` holds samples `j = r·steps … (r+1)·steps − 1` (θ in `[0, 2π)`); sample 0 is
//! the initial state. The summary and the trace are of the last revolution run.
//!
//! - Memory: one revolution of every slider's displacement (`n · steps_per_rev` values, at
//!   most [`MAX_SLIDER_STEPS`] of them: 32 MB), the per-sample capsule sums of one revolution
//!   and the `n` wall states; no per-slider time series is kept. The per-slider values of the
//!   last revolution are recomputed on request from the walls' state at its start
//!   ([`StickSlip::for_each_sample`]), bit for bit as the run computed them.
//!
//! - Periodic steady state: after each revolution the cycle means of the capsule thrust
//!   `Σ F_wall` and of the elastic force `Σ k x_w` are compared with the previous
//!   revolution's. Both must change by at most `tol = abs_tol + rel_tol |mean|`, and so must
//!   the change still to come if the changes keep shrinking at their last ratio `q`
//!   (`|Δ| / (1 − q) ≤ tol`): a slow steady drift is not taken for convergence.
//! - Not converged: `max_revolutions` reached, a non-finite value, or a runaway — a wall or
//!   elastic force beyond [`RUNAWAY_FACTOR`] times `L_s + (c + k Δt) v_max`, more than
//!   friction can hold plus one step's jump (`v_max` the fastest sampled slider speed).
//! - Step check (on by default): a converged run is repeated at twice the steps per
//!   revolution; if that run does not converge or its cycle mean differs by more than
//!   `step_tol · n · L_s`, the run is reported as [`SteadyState::StepSensitive`]. A run that
//!   did not converge is not checked (the check could not change its status).
//!
//! What this finds on the paper's single-jump cam (n = 12, the paper's wall, 3600 steps):
//! Algorithm 1 settles at 10 rpm (`Σ F_wall` 0.963 N, `Σ F_slider` 1.110 N) but from about
//! 14 rpm its state depends on the step, and at 60 rpm it runs away (the wall is ratcheted
//! forward by stick steps faster than it relaxes; the thrust turns negative and reaches tens
//! to hundreds of newtons, far beyond what friction can transmit). `kv-coulomb` settles at
//! every speed (1.082 N at 10 rpm, 1.257 N at 60 rpm).
//!
//! ```
//! use camdesign::{oscar, OscarParams};
//! use camdesign::stickslip::{simulate_capsule, StickSlipSettings, WallModel, WallParams};
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
//! }).unwrap();
//! let omega = 10.0 * std::f64::consts::TAU / 60.0; // 10 rpm
//! let settings = StickSlipSettings::new(WallModel::KvCoulomb, 12, omega);
//! let run = simulate_capsule(&law, &WallParams::PAPER, &settings).unwrap();
//! assert!(run.summary.converged);
//! // below the ideal 12 × 0.14 × Δd ≈ 1.385 N
//! assert!(run.summary.mean_thrust_n > 0.9 && run.summary.mean_thrust_n < 1.385);
//! ```

use std::f64::consts::TAU;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::LawError;
use crate::kinematics::slider_phase;
use crate::law::CamLaw;

/// A run is a runaway when a wall or elastic force exceeds this many times the admissible
/// force scale `L_s + (c + k Δt) v_max` of the run: what friction can hold plus one step's
/// viscous and elastic jump (`kv-coulomb` never exceeds 1).
pub const RUNAWAY_FACTOR: f64 = 4.0;

/// Most slider-steps per revolution of a capsule run, `sliders × steps_per_rev` (1000 sliders
/// at 4000 steps, 12 at 333 333): the run keeps one revolution of every slider's displacement
/// (at most 32 MB; the step check doubles it) and its time grows with the product.
pub const MAX_SLIDER_STEPS: usize = 4_000_000;

/// Most mode switches integrated within one step of [`KvCoulombWall`] (at most five can
/// occur; the bound only guards against non-finite input).
const MAX_EVENTS: usize = 8;

/// `sign(x)` with `sign(0) = 0` (and 0 for NaN), unlike `f64::signum`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn invalid(name: &'static str, value: f64, rule: &str) -> LawError {
    LawError::InvalidInput {
        name,
        value,
        rule: rule.into(),
    }
}

/// Checks `(name, value, strictly positive, rule)` entries: finite and `> 0` or `≥ 0`.
fn check_ranges(checks: &[(&'static str, f64, bool, &str)]) -> Result<(), LawError> {
    for &(name, v, strictly, rule) in checks {
        let ok = v.is_finite() && if strictly { v > 0.0 } else { v >= 0.0 };
        if !ok {
            return Err(invalid(name, v, rule));
        }
    }
    Ok(())
}

/// Which wall model a capsule simulation runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallModel {
    /// The paper's Algorithm 1, transcribed literally ([`PaperWall`]); name `paper`.
    Paper,
    /// Kelvin–Voigt wall with Coulomb friction, integrated exactly ([`KvCoulombWall`]);
    /// name `kv-coulomb`.
    KvCoulomb,
}

impl WallModel {
    /// Every model, in documentation order.
    pub const ALL: [WallModel; 2] = [WallModel::Paper, WallModel::KvCoulomb];

    /// The model's name: `paper` or `kv-coulomb`.
    pub fn as_str(self) -> &'static str {
        match self {
            WallModel::Paper => "paper",
            WallModel::KvCoulomb => "kv-coulomb",
        }
    }
}

impl fmt::Display for WallModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for WallModel {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        WallModel::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| format!("unknown wall model `{s}`: expected `paper` or `kv-coulomb`"))
    }
}

/// Which velocity sets the sign of `F_target = mu_k N sign(·)` in the slip branch of
/// Algorithm 1 (the paper writes `v_wall(i)`, which is not yet known there).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TargetSign {
    /// The slider velocity `v_s = Δx_slider/Δt` of the step (default): the friction limit
    /// follows the cam's motion, as the paper's slip law `mu_k N sgn(v_slider)` states.
    #[default]
    SliderVelocity,
    /// The wall velocity of the previous step, `v_wall(i − 1)`: the literal symbol, lagged.
    PreviousWallVelocity,
    /// The relative velocity `v_s − v_wall(i − 1)`, as in the paper's `sgn(v_rel)`.
    RelativeVelocity,
}

/// Wall and friction parameters of one slider's contact, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallParams {
    /// Elongation stiffness of the wall `k_tissue`, N/m (≥ 0; `paper` needs > 0, at 0
    /// `kv-coulomb` is a purely viscous wall).
    pub stiffness: f64,
    /// Viscous damping of the wall `c_tissue`, N·s/m (≥ 0).
    pub damping: f64,
    /// Static friction limit `mu_s N` of one slider, N (≥ 0; at 0 the `paper` contact never
    /// sticks).
    pub static_limit: f64,
    /// Kinetic friction limit `mu_k N` of one slider, N (≥ 0).
    pub friction_limit: f64,
    /// Relaxation time while the slider retracts (`v_s ≥ 0`), `tau_ret`, s (> 0; `paper` only).
    pub tau_retract: f64,
    /// Relaxation time while the slider advances (`v_s < 0`), `tau_adv`, s (> 0; `paper` only).
    pub tau_advance: f64,
}

impl WallParams {
    /// The paper's identified colon wall: `k = 130 N/m`, `c = 6 N·s/m`, `mu_s N = 0.08 N`,
    /// `mu_k N = 0.14 N`, `tau_ret = 0.45 s`, `tau_adv = 0.02 s`.
    pub const PAPER: WallParams = WallParams {
        stiffness: 130.0,
        damping: 6.0,
        static_limit: 0.08,
        friction_limit: 0.14,
        tau_retract: 0.45,
        tau_advance: 0.02,
    };

    /// Checks every parameter's range (the relaxation times are checked for both models);
    /// an error names the parameter ([`LawError::InvalidWallParameter`]). A stiffness of 0
    /// passes here (a purely viscous wall for `kv-coulomb`); `paper` refuses it when run.
    pub fn validate(&self) -> Result<(), LawError> {
        use WallParameter as P;
        // (parameter, value, must be strictly positive, rule)
        let checks = [
            (
                P::Stiffness,
                self.stiffness,
                false,
                "must be a finite stiffness ≥ 0 N/m",
            ),
            (
                P::Damping,
                self.damping,
                false,
                "must be a finite damping ≥ 0 N·s/m",
            ),
            (
                P::StaticLimit,
                self.static_limit,
                false,
                "must be a finite force ≥ 0 N",
            ),
            (
                P::FrictionLimit,
                self.friction_limit,
                false,
                "must be a finite force ≥ 0 N",
            ),
            (
                P::TauRetract,
                self.tau_retract,
                true,
                "must be a finite time above 0 s",
            ),
            (
                P::TauAdvance,
                self.tau_advance,
                true,
                "must be a finite time above 0 s",
            ),
        ];
        for (parameter, value, strictly, rule) in checks {
            let ok = value.is_finite() && if strictly { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(LawError::InvalidWallParameter {
                    parameter,
                    value,
                    rule: rule.into(),
                });
            }
        }
        Ok(())
    }

    /// Static limit of the `kv-coulomb` model, `L_s = max(mu_s N, mu_k N)`, N.
    pub fn kv_static_limit(&self) -> f64 {
        self.static_limit.max(self.friction_limit)
    }
}

/// One field of [`WallParams`], as named in an [`LawError::InvalidWallParameter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum WallParameter {
    /// [`WallParams::stiffness`].
    Stiffness,
    /// [`WallParams::damping`].
    Damping,
    /// [`WallParams::static_limit`].
    StaticLimit,
    /// [`WallParams::friction_limit`].
    FrictionLimit,
    /// [`WallParams::tau_retract`].
    TauRetract,
    /// [`WallParams::tau_advance`].
    TauAdvance,
}

impl WallParameter {
    /// The parameter in words, as messages name it (`wall stiffness`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            WallParameter::Stiffness => "wall stiffness",
            WallParameter::Damping => "wall damping",
            WallParameter::StaticLimit => "static friction limit",
            WallParameter::FrictionLimit => "kinetic friction limit",
            WallParameter::TauRetract => "retraction relaxation time",
            WallParameter::TauAdvance => "advance relaxation time",
        }
    }
}

impl fmt::Display for WallParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

fn check_dt(dt: f64) -> Result<(), LawError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(invalid("time step", dt, "must be a finite time above 0 s"));
    }
    Ok(())
}

/// One slider's contact over one step, as a wall model reports it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallSample {
    /// Wall force `F_wall`, N (positive backward on the wall = forward thrust on the capsule).
    pub wall: f64,
    /// Force the slider transmits, `F_slider`, N (same sign convention).
    pub slider: f64,
    /// Elastic force of the wall `k x_w`, N.
    pub elastic: f64,
    /// Share of the step spent slipping: 0 or 1 for `paper`, in `[0, 1]` for `kv-coulomb`.
    pub slip: f64,
}

/// A single slider's wall contact, stepped along its displacement samples.
pub trait WallContact {
    /// Advances one step to the slider displacement `x_slider` (m, positive backward) and
    /// reports the step.
    fn step(&mut self, x_slider: f64) -> WallSample;

    /// Current wall displacement `x_w`, m.
    fn wall_displacement(&self) -> f64;

    /// Whether the contact slips at the start of the next step.
    fn is_slipping(&self) -> bool;
}

/// The paper's Algorithm 1 for one slider, transcribed literally (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperWall {
    k: f64,
    c: f64,
    mu_s: f64,
    mu_k: f64,
    inv_dt: f64,
    alpha_ret: f64,
    alpha_adv: f64,
    target: TargetSign,
    slip: bool,
    x_slider: f64,
    x_wall: f64,
    v_wall: f64,
    f_wall: f64,
}

impl PaperWall {
    /// The documented initial state (STICK, or SLIP when `mu_s N = 0`; `x_w = v_w = F_w = 0`)
    /// with the slider at `x_slider0` (m), for a fixed step `dt` (s). A wall stiffness of 0
    /// is refused ([`LawError::InvalidWallParameter`]): the slip branch relaxes `x_w`
    /// towards `F_w / k`.
    pub fn new(
        params: &WallParams,
        dt: f64,
        x_slider0: f64,
        target: TargetSign,
    ) -> Result<PaperWall, LawError> {
        params.validate()?;
        check_paper_wall(params)?;
        check_dt(dt)?;
        if !x_slider0.is_finite() {
            return Err(invalid(
                "initial slider displacement",
                x_slider0,
                "must be finite",
            ));
        }
        Ok(PaperWall {
            k: params.stiffness,
            c: params.damping,
            mu_s: params.static_limit,
            mu_k: params.friction_limit,
            inv_dt: 1.0 / dt,
            alpha_ret: -(-dt / params.tau_retract).exp_m1(),
            alpha_adv: -(-dt / params.tau_advance).exp_m1(),
            target,
            // STICK needs |F_w| < mu_s N: no force meets that when mu_s N = 0
            slip: params.static_limit == 0.0,
            x_slider: x_slider0,
            x_wall: 0.0,
            v_wall: 0.0,
            f_wall: 0.0,
        })
    }

    /// Relaxation factors `(α_ret, α_adv) = (1 − e^{−Δt/τ_ret}, 1 − e^{−Δt/τ_adv})`.
    pub fn alphas(&self) -> (f64, f64) {
        (self.alpha_ret, self.alpha_adv)
    }

    /// Wall velocity of the last step `v_w`, m/s.
    pub fn wall_velocity(&self) -> f64 {
        self.v_wall
    }

    /// Wall force of the last step `F_w`, N.
    pub fn wall_force(&self) -> f64 {
        self.f_wall
    }
}

impl WallContact for PaperWall {
    #[inline]
    fn step(&mut self, x_slider: f64) -> WallSample {
        let dx = x_slider - self.x_slider;
        self.x_slider = x_slider;
        let v_s = dx * self.inv_dt;
        let alpha = if v_s >= 0.0 {
            self.alpha_ret
        } else {
            self.alpha_adv
        };
        let (x_prev, f_prev) = (self.x_wall, self.f_wall);
        let slipping = self.slip;
        let (x_w, f_w, f_slider);
        if !slipping {
            x_w = x_prev + dx;
            self.v_wall = (x_w - x_prev) * self.inv_dt;
            f_w = self.k * x_w + self.c * self.v_wall;
            if f_w.abs() >= self.mu_s {
                self.slip = true;
            }
            f_slider = f_w;
        } else {
            let v_ref = match self.target {
                TargetSign::SliderVelocity => v_s,
                TargetSign::PreviousWallVelocity => self.v_wall,
                TargetSign::RelativeVelocity => v_s - self.v_wall,
            };
            let f_target = self.mu_k * sign(v_ref);
            f_w = f_prev + alpha * (f_target - f_prev);
            let x_target = f_w / self.k;
            x_w = x_prev + alpha * (x_target - x_prev);
            self.v_wall = (x_w - x_prev) * self.inv_dt;
            if f_w.abs() < (self.k * x_w).abs() && self.mu_s > 0.0 {
                self.slip = false;
            }
            f_slider = f_target;
        }
        self.x_wall = x_w;
        self.f_wall = f_w;
        WallSample {
            wall: f_w,
            slider: f_slider,
            elastic: self.k * x_w,
            slip: if slipping { 1.0 } else { 0.0 },
        }
    }

    fn wall_displacement(&self) -> f64 {
        self.x_wall
    }

    fn is_slipping(&self) -> bool {
        self.slip
    }
}

/// Kelvin–Voigt wall with Coulomb friction for one slider, integrated exactly per step
/// (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct KvCoulombWall {
    k: f64,
    c: f64,
    limit: f64,
    mu_k: f64,
    dt: f64,
    inv_dt: f64,
    /// Relaxation time `c/k`, s.
    t_relax: f64,
    /// `e^{−Δt k/c}` (0 when c = 0).
    decay: f64,
    /// `(c/k)(1 − e^{−Δt k/c})`, s.
    gain: f64,
    slip: bool,
    dir: f64,
    x_slider: f64,
    x_wall: f64,
}

/// Integrals over one step of [`KvCoulombWall`].
#[derive(Default)]
struct StepSums {
    impulse: f64,
    elastic: f64,
    slip_time: f64,
}

impl KvCoulombWall {
    /// Starts in stick with the wall unstretched (`x_w = 0`) and the slider at `x_slider0`
    /// (m), for a fixed step `dt` (s). The relaxation times of `params` are not used.
    pub fn new(params: &WallParams, dt: f64, x_slider0: f64) -> Result<KvCoulombWall, LawError> {
        params.validate()?;
        check_dt(dt)?;
        if !x_slider0.is_finite() {
            return Err(invalid(
                "initial slider displacement",
                x_slider0,
                "must be finite",
            ));
        }
        let (k, c) = (params.stiffness, params.damping);
        // k = 0: no spring, the wall never relaxes (T = ∞); the slip branch integrates
        // c ẋ_w = s mu_k N directly and needs neither factor
        let t_relax = if k > 0.0 { c / k } else { f64::INFINITY };
        let (decay, gain) = if k == 0.0 {
            (1.0, dt)
        } else if c > 0.0 {
            let e = (-dt / t_relax).exp();
            (e, -t_relax * (-dt / t_relax).exp_m1())
        } else {
            (0.0, 0.0)
        };
        Ok(KvCoulombWall {
            k,
            c,
            limit: params.kv_static_limit(),
            mu_k: params.friction_limit,
            dt,
            inv_dt: 1.0 / dt,
            t_relax,
            decay,
            gain,
            slip: false,
            dir: 0.0,
            x_slider: x_slider0,
            x_wall: 0.0,
        })
    }

    /// Direction of the current slip (`±1`), 0 before the first slip.
    pub fn slip_direction(&self) -> f64 {
        self.dir
    }

    /// Stick over at most `rem` s at slider velocity `v`. Returns the time used and whether
    /// it switched at once; switches to slip when the required force leaves `±L_s` (at once
    /// if `check_start` and it is out already).
    #[inline]
    fn stick(&mut self, v: f64, rem: f64, check_start: bool, sums: &mut StepSums) -> (f64, bool) {
        let (k, limit) = (self.k, self.limit);
        let f0 = k * self.x_wall + self.c * v;
        if check_start && f0.abs() > limit {
            self.slip = true;
            self.dir = sign(f0);
            return (0.0, true);
        }
        let kv = k * v;
        let f1 = f0 + kv * rem;
        let t = if f1.abs() <= limit || kv == 0.0 {
            rem
        } else {
            let s = sign(f1);
            let t = ((s * limit - f0) / kv).clamp(0.0, rem);
            self.slip = true;
            self.dir = s;
            t
        };
        sums.impulse += (f0 + 0.5 * kv * t) * t;
        sums.elastic += (k * self.x_wall + 0.5 * kv * t) * t;
        self.x_wall += v * t;
        (t, false)
    }

    /// Slip over at most `rem` s at slider velocity `v`. Returns the time used and whether
    /// it switched at once; re-sticks when `s v_rel` reaches 0 (at once if `check_start` and
    /// it is ≤ 0 already).
    #[inline]
    fn slide(&mut self, v: f64, rem: f64, check_start: bool, sums: &mut StepSums) -> (f64, bool) {
        let (k, c, mu_k, s) = (self.k, self.c, self.mu_k, self.dir);
        let a = s * v;
        if k == 0.0 {
            return self.slide_viscous(v, rem, check_start, sums);
        }
        let x_eq = s * mu_k / k;
        if c == 0.0 {
            // massless spring: relaxed at once, slips while the slider moves along s
            self.x_wall = x_eq;
            if check_start && a <= 0.0 {
                self.slip = false;
                return (0.0, true);
            }
            sums.impulse += s * mu_k * rem;
            sums.elastic += s * mu_k * rem;
            sums.slip_time += rem;
            return (rem, false);
        }
        // c s v_rel = s F_req − mu_k N
        let gap = s * (k * self.x_wall + c * v) - mu_k;
        if check_start && (gap < 0.0 || (gap == 0.0 && a <= 0.0)) {
            self.slip = false;
            return (0.0, true);
        }
        // s v_rel(t) = a − b e^{−t/T}, b = s ẋ_w(0): it falls to 0 within the step only when
        // the slider moves against s and the wall springs back faster (b < a < 0).
        let mut t = rem;
        let mut restick = false;
        if a < 0.0 {
            let num = s * k * self.x_wall - mu_k; // −c b
            let den = -c * a; // −c a > 0
            if num > den {
                let tc = self.t_relax * (num.ln() - den.ln());
                if tc < rem {
                    t = tc.max(0.0);
                    restick = true;
                }
            } else {
                t = 0.0;
                restick = true;
            }
        }
        let (e, g) = if t == self.dt {
            (self.decay, self.gain)
        } else {
            let z = -t / self.t_relax;
            (z.exp(), -self.t_relax * z.exp_m1())
        };
        let x0 = self.x_wall;
        sums.impulse += s * mu_k * t;
        sums.elastic += k * (x_eq * t + (x0 - x_eq) * g);
        sums.slip_time += t;
        self.x_wall = x_eq + (x0 - x_eq) * e;
        if restick {
            self.slip = false;
        }
        (t, false)
    }
}

impl KvCoulombWall {
    /// Slip of a wall without a spring (`k = 0`): `c ẋ_w = s mu_k N`, so
    /// `s v_rel = s v − mu_k N / c` is constant within the step and slip ends only at a
    /// step boundary, when `c s v_rel = s c v − mu_k N` is no longer positive (or at once
    /// with `c = 0`, where no force can be needed: the wall then offers none).
    #[inline]
    fn slide_viscous(
        &mut self,
        v: f64,
        rem: f64,
        check_start: bool,
        sums: &mut StepSums,
    ) -> (f64, bool) {
        let (c, mu_k, s) = (self.c, self.mu_k, self.dir);
        let gap = s * c * v - mu_k;
        if c == 0.0 || (check_start && (gap < 0.0 || (gap == 0.0 && s * v <= 0.0))) {
            self.slip = false;
            return (0.0, true);
        }
        sums.impulse += s * mu_k * rem;
        sums.slip_time += rem;
        self.x_wall += s * mu_k / c * rem;
        (rem, false)
    }
}

impl WallContact for KvCoulombWall {
    #[inline]
    fn step(&mut self, x_slider: f64) -> WallSample {
        let v = (x_slider - self.x_slider) * self.inv_dt;
        self.x_slider = x_slider;
        let mut sums = StepSums::default();
        let mut rem = self.dt;
        // After a switch inside the step the new mode is consistent by construction: its
        // switch-back test at that instant is skipped (it would only see rounding).
        let mut check_start = true;
        for event in 0..=MAX_EVENTS {
            // the last pass (never reached with finite input) finishes the step unchecked
            let check = check_start && event < MAX_EVENTS;
            let (used, at_once) = if self.slip {
                self.slide(v, rem, check, &mut sums)
            } else {
                self.stick(v, rem, check, &mut sums)
            };
            rem -= used;
            if !(rem > 0.0) {
                break;
            }
            check_start = at_once;
        }
        let wall = sums.impulse * self.inv_dt;
        WallSample {
            wall,
            slider: wall,
            elastic: sums.elastic * self.inv_dt,
            slip: sums.slip_time * self.inv_dt,
        }
    }

    fn wall_displacement(&self) -> f64 {
        self.x_wall
    }

    fn is_slipping(&self) -> bool {
        self.slip
    }
}

/// Either wall model behind one type (dispatch by `match`).
#[derive(Debug, Clone, PartialEq)]
pub enum Wall {
    /// Algorithm 1.
    Paper(PaperWall),
    /// Kelvin–Voigt wall with Coulomb friction.
    KvCoulomb(KvCoulombWall),
}

impl Wall {
    /// A wall of the given model in its initial state (`target` is used by `paper` only).
    pub fn new(
        model: WallModel,
        params: &WallParams,
        dt: f64,
        x_slider0: f64,
        target: TargetSign,
    ) -> Result<Wall, LawError> {
        Ok(match model {
            WallModel::Paper => Wall::Paper(PaperWall::new(params, dt, x_slider0, target)?),
            WallModel::KvCoulomb => Wall::KvCoulomb(KvCoulombWall::new(params, dt, x_slider0)?),
        })
    }
}

impl From<PaperWall> for Wall {
    fn from(w: PaperWall) -> Wall {
        Wall::Paper(w)
    }
}

impl From<KvCoulombWall> for Wall {
    fn from(w: KvCoulombWall) -> Wall {
        Wall::KvCoulomb(w)
    }
}

impl WallContact for Wall {
    #[inline]
    fn step(&mut self, x_slider: f64) -> WallSample {
        match self {
            Wall::Paper(w) => w.step(x_slider),
            Wall::KvCoulomb(w) => w.step(x_slider),
        }
    }

    fn wall_displacement(&self) -> f64 {
        match self {
            Wall::Paper(w) => w.wall_displacement(),
            Wall::KvCoulomb(w) => w.wall_displacement(),
        }
    }

    fn is_slipping(&self) -> bool {
        match self {
            Wall::Paper(w) => w.is_slipping(),
            Wall::KvCoulomb(w) => w.is_slipping(),
        }
    }
}

/// Runs one slider's contact along a displacement series `xs` (m, spaced `dt` s) from the
/// model's initial state at `xs[0]`. Element 0 of the result is that initial state (all
/// zero); element `j` reports the step ending at `xs[j]`.
pub fn simulate_series(
    model: WallModel,
    params: &WallParams,
    dt: f64,
    target: TargetSign,
    xs: &[f64],
) -> Result<Vec<WallSample>, LawError> {
    let Some(&x0) = xs.first() else {
        return Ok(Vec::new());
    };
    let mut wall = Wall::new(model, params, dt, x0, target)?;
    let mut out = Vec::with_capacity(xs.len());
    out.push(WallSample::default());
    out.extend(xs[1..].iter().map(|&x| wall.step(x)));
    Ok(out)
}

/// Settings of a capsule stick–slip run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickSlipSettings {
    /// Wall model.
    pub model: WallModel,
    /// Number of sliders `n` (≥ 1), at phases `φ_i = 2π i/n`.
    pub sliders: usize,
    /// Cam speed `ω`, rad/s (> 0).
    pub omega: f64,
    /// Steps per revolution (≥ 8, and `sliders × steps_per_rev ≤` [`MAX_SLIDER_STEPS`]);
    /// `Δt = 2π/(ω steps_per_rev)`.
    pub steps_per_rev: usize,
    /// Largest number of revolutions run (≥ 2).
    pub max_revolutions: usize,
    /// Absolute tolerance on the change of a cycle mean between revolutions, N.
    pub abs_tol: f64,
    /// Relative tolerance on the change of a cycle mean between revolutions.
    pub rel_tol: f64,
    /// Sign reading of Algorithm 1's `F_target` (`paper` only).
    pub target_sign: TargetSign,
    /// Repeat a converged run at twice the steps per revolution and refuse a result that
    /// depends on the step (see [`simulate_capsule`]). Triples the cost.
    pub step_check: bool,
    /// Allowed change of the cycle mean in the step check, as a share of the friction
    /// capacity `n L_s`.
    pub step_tol: f64,
    /// When the step check fails, double the steps per revolution until two successive runs
    /// agree (within `max_slider_steps`) instead of reporting
    /// [`SteadyState::StepSensitive`] (see [`simulate_capsule`]).
    pub refine: bool,
    /// Cap on `sliders × steps_per_rev` of the requested run and of every refinement run
    /// (≥ 1, at most [`MAX_SLIDER_STEPS`]).
    pub max_slider_steps: usize,
}

impl StickSlipSettings {
    /// Default steps per revolution (0.1° per step).
    pub const DEFAULT_STEPS_PER_REV: usize = 3600;
    /// Default cap on revolutions.
    pub const DEFAULT_MAX_REVOLUTIONS: usize = 200;
    /// Default absolute tolerance, N.
    pub const DEFAULT_ABS_TOL: f64 = 1e-6;
    /// Default relative tolerance.
    pub const DEFAULT_REL_TOL: f64 = 1e-6;
    /// Default step-check tolerance, share of `n L_s`.
    pub const DEFAULT_STEP_TOL: f64 = 0.01;

    /// Settings with the defaults: 3600 steps per revolution, at most 200 revolutions,
    /// tolerance `1e-6 N + 1e-6 |mean|`, `F_target` by the slider velocity, step check on
    /// with tolerance `0.01 n L_s` and refinement up to [`MAX_SLIDER_STEPS`] slider-steps.
    pub fn new(model: WallModel, sliders: usize, omega: f64) -> StickSlipSettings {
        StickSlipSettings {
            model,
            sliders,
            omega,
            steps_per_rev: Self::DEFAULT_STEPS_PER_REV,
            max_revolutions: Self::DEFAULT_MAX_REVOLUTIONS,
            abs_tol: Self::DEFAULT_ABS_TOL,
            rel_tol: Self::DEFAULT_REL_TOL,
            target_sign: TargetSign::default(),
            step_check: true,
            step_tol: Self::DEFAULT_STEP_TOL,
            refine: true,
            max_slider_steps: MAX_SLIDER_STEPS,
        }
    }

    /// Time step `Δt = 2π/(ω steps_per_rev)`, s.
    pub fn dt(&self) -> f64 {
        TAU / (self.omega * self.steps_per_rev as f64)
    }

    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), LawError> {
        if self.sliders == 0 {
            return Err(invalid("sliders", 0.0, "must be at least 1"));
        }
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return Err(invalid(
                "cam speed",
                self.omega,
                "must be a finite speed above 0 rad/s",
            ));
        }
        if self.steps_per_rev < 8 {
            return Err(invalid(
                "steps per revolution",
                self.steps_per_rev as f64,
                "must be at least 8",
            ));
        }
        if self.max_slider_steps == 0 || self.max_slider_steps > MAX_SLIDER_STEPS {
            return Err(invalid(
                "slider-step cap",
                self.max_slider_steps as f64,
                &format!("must be at least 1 and at most {MAX_SLIDER_STEPS}"),
            ));
        }
        let cap = self.max_slider_steps;
        let work = self.sliders.checked_mul(self.steps_per_rev);
        if work.is_none_or(|w| w > cap) {
            return Err(invalid(
                "sliders × steps per revolution",
                self.sliders as f64 * self.steps_per_rev as f64,
                &format!("must be at most {cap}"),
            ));
        }
        if self.max_revolutions < 2 {
            return Err(invalid(
                "max revolutions",
                self.max_revolutions as f64,
                "must be at least 2 (convergence compares consecutive revolutions)",
            ));
        }
        check_ranges(&[
            (
                "absolute tolerance",
                self.abs_tol,
                false,
                "must be a finite force ≥ 0 N",
            ),
            (
                "relative tolerance",
                self.rel_tol,
                false,
                "must be finite and ≥ 0",
            ),
            (
                "step-check tolerance",
                self.step_tol,
                false,
                "must be finite and ≥ 0",
            ),
        ])?;
        if !(self.abs_tol > 0.0 || self.rel_tol > 0.0) {
            return Err(invalid(
                "tolerance",
                0.0,
                "the absolute or the relative tolerance must be above 0",
            ));
        }
        Ok(())
    }
}

/// How a capsule run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteadyState {
    /// The cycle means settled within the tolerance.
    Converged,
    /// `max_revolutions` ran without the means settling.
    MaxRevolutions,
    /// A force or displacement became NaN or infinite.
    NonFinite,
    /// A force left `RUNAWAY_FACTOR` times the run's force scale.
    Runaway,
    /// The run settled, but the check run at half the step did not settle or gave another
    /// cycle mean, and refinement was off: the result is an artefact of the step.
    StepSensitive,
    /// The run settled, but refinement reached the cap on `sliders × steps per revolution`
    /// before two successive runs agreed: the figures (of the finest run) still depend on
    /// the step.
    StepCapReached,
}

impl SteadyState {
    /// The status's name: `converged`, `max-revolutions`, `non-finite`, `runaway`,
    /// `step-sensitive` or `step-cap-reached`.
    pub fn as_str(self) -> &'static str {
        match self {
            SteadyState::Converged => "converged",
            SteadyState::MaxRevolutions => "max-revolutions",
            SteadyState::NonFinite => "non-finite",
            SteadyState::Runaway => "runaway",
            SteadyState::StepSensitive => "step-sensitive",
            SteadyState::StepCapReached => "step-cap-reached",
        }
    }
}

impl fmt::Display for SteadyState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Figures of a capsule run over its last revolution (forces in N, forward positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StickSlipSummary {
    /// Wall model run.
    pub model: WallModel,
    /// Whether a periodic steady state was reached (`status == converged`).
    pub converged: bool,
    /// How the run ended.
    pub status: SteadyState,
    /// Revolutions run.
    pub revolutions: usize,
    /// Number of sliders.
    pub sliders: usize,
    /// Cam speed, rad/s.
    pub omega_rad_s: f64,
    /// Steps per revolution.
    pub steps_per_rev: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Cycle mean of the capsule thrust `Σ_i F_wall,i`, N.
    pub mean_thrust_n: f64,
    /// Cycle mean of the traction on the wall, `−mean_thrust_n`, N.
    pub mean_wall_traction_n: f64,
    /// Cycle mean of `Σ_i F_slider,i`, N.
    pub mean_slider_force_n: f64,
    /// Cycle mean of `Σ_i k x_w,i`, N.
    pub mean_elastic_n: f64,
    /// Ripple: standard deviation over the magnitude of the mean of the capsule thrust trace,
    /// `std / |mean|` (≥ 0, as the ideal model's; NaN when the mean is 0: the cv is
    /// undefined).
    pub ripple_cv: f64,
    /// Half the peak-to-peak of the capsule thrust trace, N.
    pub ripple_half_p2p_n: f64,
    /// Share of slider-steps spent slipping, in `[0, 1]`.
    pub slip_fraction: f64,
    /// Change of the cycle mean thrust from the revolution before the last, N (NaN after
    /// fewer than two revolutions: there is nothing to compare).
    pub last_change_n: f64,
    /// Largest `|F_wall|` or `|k x_w|` of one slider over the last revolution, N.
    pub peak_force_n: f64,
    /// The runaway bound of the run, [`RUNAWAY_FACTOR`] `· (L_s + (c + k Δt) v_max)`, N: a
    /// `peak_force_n` above it is a [`SteadyState::Runaway`].
    pub runaway_bound_n: f64,
    /// Cycle mean thrust of the run this one was compared with, N: the check run at twice
    /// the steps per revolution, or after a refinement the run at half the steps (`None`
    /// without `step_check`, or when the run did not converge and was not checked).
    pub step_check_mean_n: Option<f64>,
    /// Difference of the cycle mean thrusts of the last two runs compared, finer minus
    /// coarser, N (`None` when `step_check_mean_n` is).
    pub step_change_n: Option<f64>,
}

/// The last revolution of a capsule run, sample by sample: the capsule sums (the per-slider
/// values are recomputed by [`StickSlip::for_each_sample`]).
///
/// Sample `j` (`0 ≤ j < steps`) is at `θ_j = 2π j / steps` and absolute time `t`; it reports
/// the step ending there (`paper`: the values at that sample; `kv-coulomb`: exact means over
/// the step).
#[derive(Debug, Clone, PartialEq)]
pub struct StickSlipTrace {
    theta: Vec<f64>,
    time: Vec<f64>,
    wall_sum: Vec<f64>,
    slider_sum: Vec<f64>,
    elastic_sum: Vec<f64>,
}

impl StickSlipTrace {
    /// Number of samples (steps per revolution).
    pub fn len(&self) -> usize {
        self.theta.len()
    }

    /// Whether the trace has no samples (never, for a trace from [`simulate_capsule`]).
    pub fn is_empty(&self) -> bool {
        self.theta.is_empty()
    }

    /// Cam angle of each sample, rad, in `[0, 2π)`.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// Absolute time of each sample since the start of the run, s.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// Capsule thrust `Σ_i F_wall,i`, N, per sample.
    pub fn wall_sum(&self) -> &[f64] {
        &self.wall_sum
    }

    /// `Σ_i F_slider,i`, N, per sample.
    pub fn slider_sum(&self) -> &[f64] {
        &self.slider_sum
    }

    /// `Σ_i k x_w,i`, N, per sample.
    pub fn elastic_sum(&self) -> &[f64] {
        &self.elastic_sum
    }
}

/// One sample of the last revolution with every slider's contact
/// ([`StickSlip::for_each_sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow<'a> {
    /// Sample index `j` within the revolution.
    pub index: usize,
    /// Cam angle `θ_j`, rad, in `[0, 2π)`.
    pub theta: f64,
    /// Absolute time since the start of the run, s.
    pub time: f64,
    /// Each slider's contact over the step ending at this sample, by slider index.
    pub sliders: &'a [WallSample],
}

/// What [`StickSlip::for_each_sample`] needs to recompute the last revolution.
#[derive(Debug, Clone, PartialEq)]
struct Replay {
    law: CamLaw,
    /// The walls at the start of the last revolution.
    start: Vec<Wall>,
    /// The last revolution is the first (its sample 0 is the initial state).
    first_revolution: bool,
}

/// Result of [`simulate_capsule`]: the summary figures and the last revolution's trace.
#[derive(Debug, Clone, PartialEq)]
pub struct StickSlip {
    /// Figures over the last revolution.
    pub summary: StickSlipSummary,
    /// The last revolution's capsule sums, sample by sample.
    pub trace: StickSlipTrace,
    replay: Replay,
}

impl StickSlip {
    /// Calls `f` with every sample of the last revolution in order, each with every slider's
    /// [`WallSample`], and stops at the first error `f` returns. The samples are recomputed
    /// from the walls' state at the start of that revolution, exactly as the run computed
    /// them (their sums are the trace's, bit for bit); the memory used is `O(sliders)`.
    pub fn for_each_sample<E>(
        &self,
        mut f: impl FnMut(TraceRow<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        let r = &self.replay;
        let n = r.start.len();
        let mut walls = r.start.clone();
        let phi: Vec<f64> = (0..n).map(|i| slider_phase(i, n)).collect();
        let mut row = vec![WallSample::default(); n];
        for (j, (&theta, &time)) in self.trace.theta.iter().zip(&self.trace.time).enumerate() {
            // sample 0 of the run is the initial state
            if !(r.first_revolution && j == 0) {
                for ((s, w), &p) in row.iter_mut().zip(&mut walls).zip(&phi) {
                    *s = w.step(r.law.h(theta - p));
                }
            }
            f(TraceRow {
                index: j,
                theta,
                time,
                sliders: &row,
            })?;
        }
        Ok(())
    }
}

/// Runs the capsule's `n` sliders against the wall at constant cam speed until a periodic
/// steady state (see the module docs). `Err` only for bad input; a run that does not settle
/// is reported by `summary.converged = false` and `summary.status`.
///
/// With `settings.step_check` a converged run is repeated at twice the steps per revolution.
/// The two runs agree when both converged and their cycle means differ by at most
/// `step_tol · n · L_s`; then the run at the requested steps is reported, with the check's
/// mean in `step_check_mean_n` and the difference (check − run) in `step_change_n`.
/// When they do not agree:
///
/// - with `settings.refine` (default) the steps are doubled again, run after run, while
///   `sliders × steps` stays within `max_slider_steps`, until two successive runs agree; the
///   finest run is reported (its `steps_per_rev` is the one used, `step_check_mean_n` the
///   mean of the run before it, `step_change_n` the difference of the two). When the cap
///   comes first the finest run made is reported as [`SteadyState::StepCapReached`];
/// - without, the run is reported as [`SteadyState::StepSensitive`].
///
/// `Err` also when `sliders × steps_per_rev` exceeds `max_slider_steps`
/// (at most [`MAX_SLIDER_STEPS`]), and for `paper` with a wall stiffness of 0
/// ([`LawError::InvalidWallParameter`]: Algorithm 1 divides by it).
pub fn simulate_capsule(
    law: &CamLaw,
    wall: &WallParams,
    settings: &StickSlipSettings,
) -> Result<StickSlip, LawError> {
    wall.validate()?;
    settings.validate()?;
    if settings.model == WallModel::Paper {
        check_paper_wall(wall)?;
    }
    let mut run = run_model(law, wall, settings)?;
    if !(settings.step_check && run.summary.status == SteadyState::Converged) {
        return Ok(run);
    }
    let allowed = settings.step_tol * settings.sliders as f64 * wall.kv_static_limit();
    let at = |steps: usize| {
        let s = StickSlipSettings {
            steps_per_rev: steps,
            step_check: false,
            ..*settings
        };
        run_model(law, wall, &s)
    };
    // the check run at twice the steps (it may exceed the cap, as it always has: it is only
    // compared, and reported only when a refinement follows it within the cap)
    let mut coarse_mean = run.summary.mean_thrust_n;
    let mut finest = at(2 * settings.steps_per_rev)?;
    let agree = |coarse_ok: bool, coarse: f64, fine: &StickSlip| {
        coarse_ok
            && fine.summary.status == SteadyState::Converged
            && (fine.summary.mean_thrust_n - coarse).abs() <= allowed
    };
    if agree(true, coarse_mean, &finest) {
        let s = &mut run.summary;
        s.step_check_mean_n = Some(finest.summary.mean_thrust_n);
        s.step_change_n = Some(finest.summary.mean_thrust_n - coarse_mean);
        return Ok(run);
    }
    if !settings.refine {
        let s = &mut run.summary;
        s.step_check_mean_n = Some(finest.summary.mean_thrust_n);
        s.step_change_n = Some(finest.summary.mean_thrust_n - coarse_mean);
        s.status = SteadyState::StepSensitive;
        s.converged = false;
        return Ok(run);
    }
    // refine: double the steps until two successive runs agree, within the cap
    let cap = settings.max_slider_steps;
    loop {
        let steps = finest.summary.steps_per_rev;
        let coarse_ok = finest.summary.status == SteadyState::Converged;
        coarse_mean = finest.summary.mean_thrust_n;
        let next = steps
            .checked_mul(2)
            .filter(|&m| m.checked_mul(settings.sliders).is_some_and(|w| w <= cap));
        let Some(next) = next else {
            // the cap comes first: the finest run made, flagged
            let s = &mut finest.summary;
            s.status = SteadyState::StepCapReached;
            s.converged = false;
            return Ok(finest);
        };
        let fine = at(next)?;
        let done = agree(coarse_ok, coarse_mean, &fine);
        finest = fine;
        let s = &mut finest.summary;
        s.step_check_mean_n = Some(coarse_mean);
        s.step_change_n = Some(s.mean_thrust_n - coarse_mean);
        if done {
            return Ok(finest);
        }
    }
}

/// Algorithm 1 divides by the wall stiffness (`x_target = F_w / k`): `paper` needs `k > 0`.
fn check_paper_wall(wall: &WallParams) -> Result<(), LawError> {
    if wall.stiffness > 0.0 {
        return Ok(());
    }
    Err(LawError::InvalidWallParameter {
        parameter: WallParameter::Stiffness,
        value: wall.stiffness,
        rule: "must be above 0 N/m for the `paper` model (Algorithm 1 relaxes the wall towards \
               F_w / k); `kv-coulomb` takes 0 (a purely viscous wall)"
            .into(),
    })
}

fn run_model(
    law: &CamLaw,
    wall: &WallParams,
    settings: &StickSlipSettings,
) -> Result<StickSlip, LawError> {
    let dt = settings.dt();
    check_dt(dt)?;
    let target = settings.target_sign;
    match settings.model {
        WallModel::Paper => run_capsule(law, wall, settings, |x0| {
            PaperWall::new(wall, dt, x0, target)
        }),
        WallModel::KvCoulomb => {
            run_capsule(law, wall, settings, |x0| KvCoulombWall::new(wall, dt, x0))
        }
    }
}

/// Convergence test of one cycle mean: `change` is its change over the last revolution,
/// `previous` the change before (NaN if none). The change must be within `tol`, and so must
/// the change still to come when the changes shrink geometrically, `|Δ_r| / (1 − q)` with
/// `q = |Δ_r| / |Δ_{r−1}|`; a change below `tol / 1000` passes outright (rounding floor).
fn settled(change: f64, previous: f64, tol: f64) -> bool {
    let d = change.abs();
    if !(d <= tol) {
        return false;
    }
    if d <= 1e-3 * tol {
        return true;
    }
    let q = d / previous.abs();
    q < 1.0 && d / (1.0 - q) <= tol
}

fn run_capsule<W: WallContact + Clone + Into<Wall>>(
    law: &CamLaw,
    params: &WallParams,
    settings: &StickSlipSettings,
    make: impl Fn(f64) -> Result<W, LawError>,
) -> Result<StickSlip, LawError> {
    let n = settings.sliders;
    let steps = settings.steps_per_rev;
    let dt = settings.dt();
    let theta: Vec<f64> = (0..steps).map(|j| TAU * j as f64 / steps as f64).collect();
    // one revolution of each slider's displacement, exact from the law (n · steps is bounded
    // by MAX_SLIDER_STEPS, so this table is at most 32 MB, 64 MB for the step check's run)
    let mut xs = vec![0.0; n * steps];
    for i in 0..n {
        let phi = slider_phase(i, n);
        for (x, &th) in xs[i * steps..(i + 1) * steps].iter_mut().zip(&theta) {
            *x = law.h(th - phi);
        }
    }
    let mut walls = (0..n)
        .map(|i| make(xs[i * steps]))
        .collect::<Result<Vec<W>, LawError>>()?;
    // admissible force scale: what friction can hold, plus a step's viscous and elastic jump
    let v_max = (0..n * steps)
        .map(|q| {
            let (i, j) = (q / steps, q % steps);
            let prev = xs[i * steps + (j + steps - 1) % steps];
            (xs[q] - prev).abs() / dt
        })
        .fold(0.0, f64::max);
    let scale = params.kv_static_limit() + (params.damping + params.stiffness * dt) * v_max;
    let bound = RUNAWAY_FACTOR * scale;

    // the capsule sums of the current revolution and the walls at its start: all the summary
    // needs, and enough to recompute the last revolution slider by slider
    let mut wall_sum = vec![0.0; steps];
    let mut slider_sum = vec![0.0; steps];
    let mut elastic_sum = vec![0.0; steps];
    let mut slip_total = 0.0;
    let mut peak = 0.0f64;
    let mut start = walls.clone();

    let mut status = SteadyState::MaxRevolutions;
    let mut revolutions = 0;
    let mut prev_means: Option<(f64, f64)> = None;
    let mut prev_changes = (f64::NAN, f64::NAN);
    let mut last_change = f64::NAN;
    let tol = |m: f64| settings.abs_tol + settings.rel_tol * m.abs();
    for rev in 0..settings.max_revolutions {
        start.clone_from(&walls);
        wall_sum.fill(0.0);
        slider_sum.fill(0.0);
        elastic_sum.fill(0.0);
        slip_total = 0.0;
        peak = 0.0;
        for (i, w) in walls.iter_mut().enumerate() {
            let x = &xs[i * steps..(i + 1) * steps];
            // sample 0 of the run is the initial state (all zero)
            let first = usize::from(rev == 0);
            for j in first..steps {
                let s = w.step(x[j]);
                wall_sum[j] += s.wall;
                slider_sum[j] += s.slider;
                elastic_sum[j] += s.elastic;
                slip_total += s.slip;
                peak = peak.max(s.wall.abs()).max(s.elastic.abs());
            }
            peak = peak.max((params.stiffness * w.wall_displacement()).abs());
        }
        revolutions = rev + 1;
        let mean_thrust = mean(&wall_sum);
        let mean_elastic = mean(&elastic_sum);
        if !(mean_thrust.is_finite() && mean_elastic.is_finite() && peak.is_finite()) {
            status = SteadyState::NonFinite;
            break;
        }
        if peak > bound {
            status = SteadyState::Runaway;
            break;
        }
        if let Some((pt, pe)) = prev_means {
            let changes = (mean_thrust - pt, mean_elastic - pe);
            last_change = changes.0;
            if settled(changes.0, prev_changes.0, tol(mean_thrust))
                && settled(changes.1, prev_changes.1, tol(mean_elastic))
            {
                status = SteadyState::Converged;
                break;
            }
            prev_changes = changes;
        }
        prev_means = Some((mean_thrust, mean_elastic));
    }
    drop(xs);

    let mean_thrust = mean(&wall_sum);
    let (lo, hi) = wall_sum
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
            (lo.min(f), hi.max(f))
        });
    let var = wall_sum
        .iter()
        .map(|&f| (f - mean_thrust) * (f - mean_thrust))
        .sum::<f64>()
        / steps as f64;
    let t0 = (revolutions - 1) as f64 * steps as f64 * dt;
    let summary = StickSlipSummary {
        model: settings.model,
        converged: status == SteadyState::Converged,
        status,
        revolutions,
        sliders: n,
        omega_rad_s: settings.omega,
        steps_per_rev: steps,
        dt_s: dt,
        mean_thrust_n: mean_thrust,
        // 0 − x, not −x: a zero thrust is a zero traction, not −0
        mean_wall_traction_n: 0.0 - mean_thrust,
        mean_slider_force_n: mean(&slider_sum),
        mean_elastic_n: mean(&elastic_sum),
        ripple_cv: if mean_thrust == 0.0 {
            f64::NAN
        } else {
            var.sqrt() / mean_thrust.abs()
        },
        ripple_half_p2p_n: 0.5 * (hi - lo),
        slip_fraction: slip_total / (n * steps) as f64,
        last_change_n: last_change,
        peak_force_n: peak,
        runaway_bound_n: bound,
        step_check_mean_n: None,
        step_change_n: None,
    };
    let trace = StickSlipTrace {
        time: (0..steps).map(|j| t0 + j as f64 * dt).collect(),
        theta,
        wall_sum,
        slider_sum,
        elastic_sum,
    };
    let replay = Replay {
        law: law.clone(),
        start: start.into_iter().map(Into::into).collect(),
        first_revolution: revolutions == 1,
    };
    Ok(StickSlip {
        summary,
        trace,
        replay,
    })
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OscarParams, ideal_mean_thrust, oscar};

    /// The paper's single-jump cam (k = 1, Δd ≈ 0.824, a short dwell after the fall).
    fn paper_cam() -> CamLaw {
        oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap()
    }

    /// The same cam without its dwell; its corners fall on the samples at 3600 steps.
    fn no_dwell_cam() -> CamLaw {
        oscar(
            0.010,
            &OscarParams {
                jumps: 1,
                stroke: 0.010,
                advance_fraction: 0.085,
                dwell_fraction: 0.0,
                blend: 0.0,
            },
        )
        .unwrap()
    }

    fn rpm(r: f64) -> f64 {
        r * TAU / 60.0
    }

    fn run(
        law: &CamLaw,
        model: WallModel,
        wall: &WallParams,
        speed_rpm: f64,
        steps: usize,
        step_check: bool,
    ) -> StickSlip {
        let mut s = StickSlipSettings::new(model, 12, rpm(speed_rpm));
        s.steps_per_rev = steps;
        s.step_check = step_check;
        simulate_capsule(law, wall, &s).unwrap()
    }

    /// Friction capacity of the 12-slider capsule with the paper's wall, `n L_s`, N.
    const CAPACITY: f64 = 12.0 * 0.14;

    // ---------------------------------------------------------------------------------------
    // paper: Algorithm 1
    // ---------------------------------------------------------------------------------------

    #[test]
    fn paper_wall_pure_stick_is_kelvin_voigt() {
        let p = WallParams::PAPER;
        let dt = 1e-3;
        // 0.1 mm amplitude: |k x| ≤ 0.013 N, |c v| ≤ 0.006 N, far below mu_s N = 0.08 N
        let x = |j: usize| 0.002 + 1e-4 * (j as f64 * 0.01).sin();
        let mut w = PaperWall::new(&p, dt, x(0), TargetSign::SliderVelocity).unwrap();
        for j in 1..2000 {
            let s = w.step(x(j));
            let xw = x(j) - x(0);
            let v = (x(j) - x(j - 1)) / dt;
            assert!((s.wall - (p.stiffness * xw + p.damping * v)).abs() < 1e-12);
            assert!((s.elastic - p.stiffness * xw).abs() < 1e-12);
            assert_eq!(s.slider, s.wall);
            assert_eq!(s.slip, 0.0);
            assert!(!w.is_slipping());
        }
    }

    #[test]
    fn paper_wall_initial_state_and_switch_acts_next_step() {
        let p = WallParams::PAPER;
        let (dt, v0, x0) = (0.01, 0.002, 0.003);
        let mut w = PaperWall::new(&p, dt, x0, TargetSign::SliderVelocity).unwrap();
        assert!(!w.is_slipping());
        assert_eq!(
            (w.wall_displacement(), w.wall_velocity(), w.wall_force()),
            (0.0, 0.0, 0.0)
        );
        // stick: F(j) = k v0 j dt + c v0 = 0.0026 j + 0.012 reaches mu_s N = 0.08 at j = 27
        let m = ((p.static_limit - p.damping * v0) / (p.stiffness * v0 * dt)).ceil() as usize;
        assert_eq!(m, 27);
        let x = |j: usize| x0 + v0 * dt * j as f64;
        for j in 1..m {
            let s = w.step(x(j));
            assert_eq!(s.slip, 0.0);
            assert!(s.wall < p.static_limit);
            assert!(!w.is_slipping(), "step {j}");
        }
        // step m decides the switch but is still computed as stick ...
        let sm = w.step(x(m));
        assert_eq!(sm.slip, 0.0);
        assert!(sm.wall >= p.static_limit);
        assert_eq!(sm.slider, sm.wall);
        assert!(w.is_slipping());
        let xm = w.wall_displacement();
        assert!((xm - v0 * dt * m as f64).abs() < 1e-15);
        // ... and step m + 1 slips: F relaxes towards mu_k N sign(v_s) with α_ret
        let (alpha, _) = w.alphas();
        let s1 = w.step(x(m + 1));
        assert_eq!(s1.slip, 1.0);
        assert_eq!(s1.slider, p.friction_limit);
        let f1 = sm.wall + alpha * (p.friction_limit - sm.wall);
        assert!((s1.wall - f1).abs() < 1e-15);
        let x1 = xm + alpha * (f1 / p.stiffness - xm);
        assert!((w.wall_displacement() - x1).abs() < 1e-18);
        assert!((s1.elastic - p.stiffness * x1).abs() < 1e-15);
    }

    #[test]
    fn paper_wall_alphas_are_the_exact_exponential_factors() {
        let p = WallParams::PAPER;
        let dt = 1.0 / 600.0;
        let w = PaperWall::new(&p, dt, 0.0, TargetSign::default()).unwrap();
        let (ar, aa) = w.alphas();
        assert!((ar - (1.0 - (-dt / 0.45).exp())).abs() < 1e-15);
        assert!((aa - (1.0 - (-dt / 0.02).exp())).abs() < 1e-15);
    }

    #[test]
    fn paper_capsule_rigid_instant_wall_gives_ideal_mean() {
        // k huge, c = 0, τ tiny (α = 1): every step slips at mu_k N sign(v_s)
        let wall = WallParams {
            stiffness: 1e6,
            damping: 0.0,
            tau_retract: 1e-9,
            tau_advance: 1e-9,
            ..WallParams::PAPER
        };
        for (law, tol) in [(paper_cam(), 1e-3), (no_dwell_cam(), 1e-9)] {
            let ideal = ideal_mean_thrust(&law.duty(), 12, 0.14, 0.0);
            let r = run(&law, WallModel::Paper, &wall, 10.0, 3600, true);
            assert!(r.summary.converged, "{:?}", r.summary.status);
            // paper cam 1.384172 N against the ideal 1.384800 N: the corners fall between
            // samples; the no-dwell cam's corners are sampled and it gives 1.3944 N exactly
            assert!(
                (r.summary.mean_thrust_n - ideal).abs() < tol * ideal,
                "{} vs {ideal}",
                r.summary.mean_thrust_n
            );
            assert_eq!(r.summary.slip_fraction, 1.0);
            r.for_each_sample(|row| {
                for f in row.sliders.iter().map(|s| s.slider) {
                    assert!(
                        f == 0.0 || (f.abs() - 0.14).abs() < 1e-15,
                        "slider force {f} is not 0 or ±mu_k N"
                    );
                }
                Ok::<(), ()>(())
            })
            .unwrap();
        }
    }

    #[test]
    fn paper_capsule_paper_numbers_at_10_rpm() {
        // Found (3600 steps/rev): Σ F_wall = 0.9635 N (wall traction −0.9635 N),
        // Σ F_slider = 1.1099 N, Σ k x_w = 0.8927 N, slip fraction 0.848, ripple cv 0.066,
        // half peak-to-peak 0.107 N; the 7200-step check gives 0.9631 N.
        // The paper reports 1.13 N capsule thrust and 1.05 N wall traction at an unknown
        // speed: the slider-force mean is within 2 % of the former.
        let r = run(
            &paper_cam(),
            WallModel::Paper,
            &WallParams::PAPER,
            10.0,
            3600,
            true,
        );
        let s = r.summary;
        assert!(s.converged, "{:?}", s.status);
        assert!(s.revolutions <= 10);
        assert!(
            (0.90..1.05).contains(&s.mean_thrust_n),
            "{}",
            s.mean_thrust_n
        );
        assert_eq!(s.mean_wall_traction_n, -s.mean_thrust_n);
        assert!(
            (s.mean_slider_force_n - 1.13).abs() < 0.05,
            "{}",
            s.mean_slider_force_n
        );
        assert!(s.mean_elastic_n < s.mean_thrust_n);
        assert!(s.mean_slider_force_n < ideal_mean_thrust(&paper_cam().duty(), 12, 0.14, 0.0));
        assert!(
            (0.80..0.90).contains(&s.slip_fraction),
            "{}",
            s.slip_fraction
        );
        assert!((0.03..0.12).contains(&s.ripple_cv), "{}", s.ripple_cv);
        assert!((s.step_check_mean_n.unwrap() - s.mean_thrust_n).abs() < 1e-3);
    }

    #[test]
    fn paper_capsule_at_60_rpm_is_never_silently_wrong() {
        let law = paper_cam();
        // Found: at 60 rpm Algorithm 1 runs away at 900–7200 steps (Σ F_wall ≈ −24 N after
        // 4 revolutions at 3600 steps); at 50 steps it settles at 1.016 N but the 100-step
        // check runs away: step-sensitive.
        for steps in [50, 900, 3600, 7200] {
            let r = run(
                &law,
                WallModel::Paper,
                &WallParams::PAPER,
                60.0,
                steps,
                true,
            );
            let s = r.summary;
            if s.converged {
                let fine = run(
                    &law,
                    WallModel::Paper,
                    &WallParams::PAPER,
                    60.0,
                    4 * steps,
                    false,
                );
                assert!(fine.summary.converged);
                assert!(
                    (fine.summary.mean_thrust_n - s.mean_thrust_n).abs() < 0.02 * CAPACITY,
                    "{steps} steps: converged at {} but {} at 4× the steps",
                    s.mean_thrust_n,
                    fine.summary.mean_thrust_n
                );
            } else {
                assert_ne!(s.status, SteadyState::Converged);
            }
        }
        let d = simulate_capsule(
            &law,
            &WallParams::PAPER,
            &StickSlipSettings::new(WallModel::Paper, 12, rpm(60.0)),
        )
        .unwrap()
        .summary;
        assert!(!d.converged);
        assert_eq!(d.status, SteadyState::Runaway);
        // the runaway is reported, not hidden: beyond what friction can transmit
        assert!(d.mean_thrust_n < -CAPACITY, "{}", d.mean_thrust_n);
    }

    #[test]
    fn paper_capsule_step_check_flags_step_artefacts() {
        // A rigid wall relaxing in 0.1 ms: after the dwell the relaxed wall re-sticks and the
        // next stick step costs k Δx, a force set by the step: 18 N at 3600 steps.
        let wall = WallParams {
            stiffness: 1e6,
            damping: 0.0,
            tau_retract: 1e-4,
            tau_advance: 1e-4,
            ..WallParams::PAPER
        };
        let mut settings = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
        settings.refine = false;
        let s = simulate_capsule(&paper_cam(), &wall, &settings)
            .unwrap()
            .summary;
        assert_eq!(s.status, SteadyState::StepSensitive);
        assert!(!s.converged);
        assert!(s.mean_thrust_n > 2.0 * CAPACITY, "{}", s.mean_thrust_n);
        let fine = s.step_check_mean_n.unwrap();
        assert!((fine - s.mean_thrust_n).abs() > 0.01 * CAPACITY);
        // without the check the same run claims convergence
        let unchecked = run(&paper_cam(), WallModel::Paper, &wall, 10.0, 3600, false).summary;
        assert!(unchecked.converged);
        assert_eq!(unchecked.step_check_mean_n, None);
    }

    #[test]
    fn paper_target_sign_readings_differ() {
        let law = paper_cam();
        let at = |t: TargetSign| {
            let mut s = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
            s.target_sign = t;
            simulate_capsule(&law, &WallParams::PAPER, &s)
                .unwrap()
                .summary
        };
        let slider = at(TargetSign::SliderVelocity);
        assert_eq!(TargetSign::default(), TargetSign::SliderVelocity);
        // Found at 10 rpm: v_s − v_w(i−1) settles at Σ F_wall = 0.9673 N (Σ F_slider
        // 1.0627 N); the lagged v_w(i−1) runs away (the sign lags the reversals).
        let relative = at(TargetSign::RelativeVelocity);
        assert!(relative.converged);
        assert!((relative.mean_thrust_n - slider.mean_thrust_n).abs() < 0.02);
        assert!((relative.mean_slider_force_n - slider.mean_slider_force_n).abs() > 0.02);
        let lagged = at(TargetSign::PreviousWallVelocity);
        assert!(!lagged.converged, "{:?}", lagged.status);
    }

    // ---------------------------------------------------------------------------------------
    // kv-coulomb
    // ---------------------------------------------------------------------------------------

    #[test]
    fn kv_wall_pure_stick_is_kelvin_voigt() {
        let p = WallParams::PAPER;
        let dt = 1e-3;
        let x = |j: usize| 0.002 + 1e-4 * (j as f64 * 0.01).sin();
        let mut w = KvCoulombWall::new(&p, dt, x(0)).unwrap();
        for j in 1..2000 {
            let s = w.step(x(j));
            // the step mean of k x_w + c v with x_w moving linearly with the slider
            let mid = 0.5 * ((x(j - 1) - x(0)) + (x(j) - x(0)));
            let v = (x(j) - x(j - 1)) / dt;
            assert!((s.wall - (p.stiffness * mid + p.damping * v)).abs() < 1e-12);
            assert!((s.elastic - p.stiffness * mid).abs() < 1e-12);
            assert_eq!(s.slider, s.wall);
            assert_eq!(s.slip, 0.0);
        }
        assert!((w.wall_displacement() - (x(1999) - x(0))).abs() < 1e-15);
    }

    #[test]
    fn kv_wall_slip_relaxes_exactly() {
        let p = WallParams::PAPER;
        let (k, c, fk) = (p.stiffness, p.damping, p.friction_limit);
        let (dt, v0) = (0.01, 0.002);
        let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
        // stick until k v0 t + c v0 = L_s = mu_k N (mu_s < mu_k), then relax towards mu_k N / k
        let tb = (fk - c * v0) / (k * v0);
        let (xb, xeq, t_relax) = (v0 * tb, fk / k, c / k);
        for j in 1..=300 {
            let (t0, t1) = ((j - 1) as f64 * dt, j as f64 * dt);
            let s = w.step(v0 * t1);
            if t1 <= tb {
                assert_eq!(s.slip, 0.0);
                assert!((w.wall_displacement() - v0 * t1).abs() < 1e-15);
            } else if t0 >= tb {
                assert_eq!(s.slip, 1.0);
                assert!((s.wall - fk).abs() < 1e-15);
                let exact = xeq + (xb - xeq) * (-(t1 - tb) / t_relax).exp();
                assert!((w.wall_displacement() - exact).abs() < 1e-15, "step {j}");
            } else {
                // the break happens inside this step
                assert!((s.slip - (t1 - tb) / dt).abs() < 1e-9);
                let stick = (k * v0 * 0.5 * (t0 + tb) + c * v0) * (tb - t0);
                assert!((s.wall - (stick + fk * (t1 - tb)) / dt).abs() < 1e-12);
            }
            assert!(w.is_slipping() == (t1 > tb));
        }
        assert_eq!(w.slip_direction(), 1.0);
    }

    /// A piecewise-linear slider motion (rise, hold, fast fall, hold) with breakpoints on a
    /// 2.5 ms grid, m.
    fn ramp_motion(t: f64) -> f64 {
        let knots = [
            (0.0, 0.0),
            (0.4, 0.004),
            (0.5, 0.004),
            (0.8, 0.0),
            (1.5, 0.0),
        ];
        for w in knots.windows(2) {
            let ((t0, x0), (t1, x1)) = (w[0], w[1]);
            if t <= t1 {
                return x0 + (x1 - x0) * (t - t0) / (t1 - t0);
            }
        }
        0.0
    }

    #[test]
    fn kv_wall_is_exact_for_piecewise_linear_motion() {
        let stiction = WallParams {
            static_limit: 0.2,
            ..WallParams::PAPER
        };
        let spring = WallParams {
            damping: 0.0,
            ..WallParams::PAPER
        };
        for p in [WallParams::PAPER, stiction, spring] {
            let (coarse, fine) = (0.01, 0.0025);
            let mut wc = KvCoulombWall::new(&p, coarse, 0.0).unwrap();
            let mut wf = KvCoulombWall::new(&p, fine, 0.0).unwrap();
            let mut slipped = 0.0;
            for j in 1..=150 {
                let sc = wc.step(ramp_motion(j as f64 * coarse));
                let mut mean_fine = 0.0;
                for q in 1..=4 {
                    let t = ((j - 1) * 4 + q) as f64 * fine;
                    mean_fine += 0.25 * wf.step(ramp_motion(t)).wall;
                }
                assert!(
                    (sc.wall - mean_fine).abs() < 1e-12,
                    "step {j}: {} vs {mean_fine}",
                    sc.wall
                );
                assert!((wc.wall_displacement() - wf.wall_displacement()).abs() < 1e-15);
                assert!(sc.wall.abs() <= p.kv_static_limit() + 1e-15);
                slipped += sc.slip;
            }
            // both directions of slip occurred
            assert!(slipped > 10.0, "{slipped}");
            assert_eq!(wc.slip_direction(), -1.0);
        }
    }

    #[test]
    fn kv_wall_stiction_drops_to_kinetic() {
        let p = WallParams {
            static_limit: 0.2,
            ..WallParams::PAPER
        };
        let (dt, v0) = (0.01, 0.002);
        let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
        let samples: Vec<WallSample> = (1..=400).map(|j| w.step(v0 * dt * j as f64)).collect();
        let first = samples.iter().position(|s| s.slip > 0.0).unwrap();
        // the stick force climbs to mu_s N = 0.2 N (the step before the break ends within a
        // step's rise k v0 dt of it), then the slider force is mu_k N
        let peak = samples.iter().map(|s| s.wall).fold(0.0, f64::max);
        assert!(peak <= 0.2 + 1e-15 && peak > 0.2 - p.stiffness * v0 * dt);
        for s in &samples[first + 1..] {
            assert!((s.wall - 0.14).abs() < 1e-15);
        }
        // the wall springs back from k x_w = 0.2 − c v0 = 0.188 N to mu_k N
        let el: Vec<f64> = samples[first + 1..].iter().map(|s| s.elastic).collect();
        assert!(el[0] > 0.14 && el.windows(2).all(|w| w[1] <= w[0]));
        assert!((p.stiffness * w.wall_displacement() - 0.14).abs() < 1e-12);
    }

    #[test]
    fn kv_wall_mu_s_below_mu_k_breaks_at_kinetic_limit() {
        let p = WallParams::PAPER; // mu_s N = 0.08 N < mu_k N = 0.14 N
        let (dt, v0) = (0.01, 0.002);
        let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
        let samples: Vec<WallSample> = (1..=200).map(|j| w.step(v0 * dt * j as f64)).collect();
        let first = samples.iter().position(|s| s.slip > 0.0).unwrap();
        // stick carries the force well past mu_s N up to mu_k N, without a jump
        assert!(samples[first - 1].wall > 0.14 - p.stiffness * v0 * dt);
        assert!(samples[..first].iter().all(|s| s.slip == 0.0));
        let jump = samples
            .windows(2)
            .map(|w| (w[1].wall - w[0].wall).abs())
            .fold(0.0, f64::max);
        assert!(jump <= p.stiffness * v0 * dt + 1e-15, "{jump}");
    }

    #[test]
    fn kv_wall_re_sticks_on_reversal() {
        let p = WallParams::PAPER;
        let (k, c) = (p.stiffness, p.damping);
        let (dt, v0) = (0.01, 0.002);
        let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
        let mut x = 0.0;
        for _ in 0..200 {
            x += v0 * dt;
            w.step(x);
        }
        assert!(w.is_slipping());
        let xw = w.wall_displacement();
        // reverse: s v_rel < 0 at once, the wall sticks and the force falls at k v0
        x -= v0 * dt;
        let s = w.step(x);
        assert_eq!(s.slip, 0.0);
        assert!((s.wall - (k * (xw - 0.5 * v0 * dt) - c * v0)).abs() < 1e-12);
        let mut last = s;
        for _ in 0..300 {
            x -= v0 * dt;
            last = w.step(x);
        }
        assert_eq!(w.slip_direction(), -1.0);
        assert!((last.wall + 0.14).abs() < 1e-15);
    }

    #[test]
    fn kv_wall_massless_spring_is_the_limit_of_small_damping() {
        let spring = WallParams {
            damping: 0.0,
            ..WallParams::PAPER
        };
        let tiny = WallParams {
            damping: 1e-9,
            ..WallParams::PAPER
        };
        let dt = 0.01;
        let mut a = KvCoulombWall::new(&spring, dt, 0.0).unwrap();
        let mut b = KvCoulombWall::new(&tiny, dt, 0.0).unwrap();
        for j in 1..=150 {
            let x = ramp_motion(j as f64 * dt);
            let (sa, sb) = (a.step(x), b.step(x));
            assert!((sa.wall - sb.wall).abs() < 1e-8, "step {j}");
            assert!((sa.elastic - sb.elastic).abs() < 1e-8, "step {j}");
            if a.is_slipping() && sa.slip == 1.0 {
                // relaxed at once: x_w = ±mu_k N / k
                assert_eq!(a.wall_displacement().abs(), 0.14 / 130.0);
            }
        }
    }

    #[test]
    fn kv_capsule_bounded_at_high_speed_and_coarse_steps() {
        let law = paper_cam();
        for (speed, steps) in [
            (60.0, 3600),
            (60.0, 50),
            (10.0, 50),
            (600.0, 50),
            (600.0, 3600),
        ] {
            let r = run(
                &law,
                WallModel::KvCoulomb,
                &WallParams::PAPER,
                speed,
                steps,
                false,
            );
            assert!(r.summary.converged, "{speed} rpm, {steps} steps");
            r.for_each_sample(|row| {
                assert!(row.sliders.iter().all(|s| s.wall.abs() <= 0.14 + 1e-15));
                Ok::<(), ()>(())
            })
            .unwrap();
            assert!(r.trace.wall_sum().iter().all(|f| f.abs() <= CAPACITY));
            // Found: 1.2566 N (60 rpm), 1.2061 N (60 rpm, 50 steps), 1.0621 N (10 rpm, 50
            // steps), 1.3899 N (600 rpm): above the ideal 1.3848 N, since the wall cannot
            // follow the 8.5 ms fall and the dwell carries a forward force.
            let m = r.summary.mean_thrust_n;
            assert!(m > 0.9 && m < CAPACITY, "{speed} rpm, {steps} steps: {m}");
        }
    }

    #[test]
    fn kv_capsule_converges_to_ideal_as_stiffness_grows() {
        let at = |law: &CamLaw, k: f64| {
            let wall = WallParams {
                stiffness: k,
                ..WallParams::PAPER
            };
            let s = run(law, WallModel::KvCoulomb, &wall, 10.0, 3600, true).summary;
            assert!(s.converged);
            s.mean_thrust_n
        };
        // no dwell: the error n mu_k N · O(mu_k N / (k H)) falls tenfold per decade of k:
        // 0.0039, 0.00038, 0.000038 N
        let law = no_dwell_cam();
        let ideal = ideal_mean_thrust(&law.duty(), 12, 0.14, 0.0);
        let err: Vec<f64> = [1e4, 1e5, 1e6]
            .iter()
            .map(|&k| (at(&law, k) - ideal).abs())
            .collect();
        assert!(err[1] < 0.15 * err[0] && err[2] < 0.15 * err[1], "{err:?}");
        assert!(err[2] < 1e-4 * ideal);
        // a dwell after the fall holds the last friction force (−mu_k N) where the ideal model
        // says 0: the rigid mean is n mu_k N (Δd − d_dwell) = 1.3752 N (found 1.374765 N)
        let law = paper_cam();
        let d = law.duty();
        let held = 12.0 * 0.14 * (d.asymmetry() - d.dwell);
        let m = at(&law, 1e6);
        assert!((m - held).abs() < 1e-3 * held, "{m} vs {held}");
        assert!((m - ideal_mean_thrust(&d, 12, 0.14, 0.0)).abs() < 12.0 * 0.14 * d.dwell + 1e-3);
    }

    #[test]
    fn kv_capsule_nearly_speed_independent_at_low_speed() {
        // Found: 1.07717 N at 2 rpm, 1.07820 N at 5 rpm, 1.08191 N at 10 rpm (slip fraction
        // 0.783, 0.788, 0.796); the damper stiffens the wall as the speed grows: 1.2566 N at
        // 60 rpm, 1.3765 N at 120 rpm.
        let law = paper_cam();
        let at = |r: f64| {
            let s = run(
                &law,
                WallModel::KvCoulomb,
                &WallParams::PAPER,
                r,
                3600,
                true,
            )
            .summary;
            assert!(s.converged);
            s.mean_thrust_n
        };
        let (m2, m5, m10, m60) = (at(2.0), at(5.0), at(10.0), at(60.0));
        let lo = m2.min(m5).min(m10);
        let hi = m2.max(m5).max(m10);
        assert!(hi - lo < 0.01 * lo, "{m2} {m5} {m10}");
        assert!(m2 < m5 && m5 < m10 && m10 < m60);
        assert!((1.07..1.09).contains(&m10), "{m10}");
    }

    #[test]
    fn kv_capsule_step_size_converges() {
        let law = paper_cam();
        let at = |r: f64, steps: usize| {
            let s = run(
                &law,
                WallModel::KvCoulomb,
                &WallParams::PAPER,
                r,
                steps,
                false,
            )
            .summary;
            assert!(s.converged);
            s.mean_thrust_n
        };
        // 10 rpm: 1.081997 (900), 1.081913 (3600), 1.081880 N (14400)
        let (a, b, c) = (at(10.0, 1800), at(10.0, 3600), at(10.0, 7200));
        assert!((a - b).abs() < 1e-4 && (b - c).abs() < 1e-4, "{a} {b} {c}");
        // 60 rpm: 1.25529 (900), 1.25662 (3600), 1.25738 N (14400)
        let (a, b) = (at(60.0, 1800), at(60.0, 3600));
        assert!((a - b).abs() < 2e-3, "{a} {b}");
    }

    #[test]
    fn kv_capsule_elastic_mean_equals_thrust_mean() {
        // over a periodic revolution ∫ c ẋ_w dt = 0, and the massless wall passes the slider
        // force on unchanged
        let r = run(
            &paper_cam(),
            WallModel::KvCoulomb,
            &WallParams::PAPER,
            10.0,
            3600,
            true,
        );
        let s = r.summary;
        assert!(s.converged);
        assert!((s.mean_elastic_n - s.mean_thrust_n).abs() < 1e-9);
        assert_eq!(s.mean_slider_force_n, s.mean_thrust_n);
        // Found: slip fraction 0.7955, ripple cv 0.061, half peak-to-peak 0.116 N
        assert!(
            (0.75..0.85).contains(&s.slip_fraction),
            "{}",
            s.slip_fraction
        );
    }

    // ---------------------------------------------------------------------------------------
    // capsule run, settings and names
    // ---------------------------------------------------------------------------------------

    #[test]
    fn capsule_trace_matches_summary() {
        let mut st = StickSlipSettings::new(WallModel::KvCoulomb, 3, rpm(10.0));
        st.steps_per_rev = 360;
        let r = simulate_capsule(&paper_cam(), &WallParams::PAPER, &st).unwrap();
        let (s, t) = (&r.summary, &r.trace);
        assert_eq!((t.len(), t.is_empty()), (360, false));
        let dt = st.dt();
        assert_eq!(s.dt_s, dt);
        let mut slip = 0.0;
        let mut rows = 0;
        r.for_each_sample(|row| {
            let j = row.index;
            assert_eq!(j, rows);
            rows += 1;
            assert_eq!((row.theta, row.time), (t.theta()[j], t.time()[j]));
            assert!((t.theta()[j] - TAU * j as f64 / 360.0).abs() < 1e-15);
            assert_eq!(row.sliders.len(), 3);
            // recomputed exactly as the run computed them: the sums agree bit for bit
            let sum = |f: fn(&WallSample) -> f64| row.sliders.iter().map(f).fold(0.0, |a, v| a + v);
            assert_eq!(t.wall_sum()[j], sum(|s| s.wall));
            assert_eq!(t.slider_sum()[j], sum(|s| s.slider));
            assert_eq!(t.elastic_sum()[j], sum(|s| s.elastic));
            assert!(row.sliders.iter().all(|s| (0.0..=1.0).contains(&s.slip)));
            slip += sum(|s| s.slip);
            Ok::<(), ()>(())
        })
        .unwrap();
        assert_eq!(rows, 360);
        // the callback's error stops the replay
        let mut seen = 0;
        assert_eq!(
            r.for_each_sample(|row| {
                seen += 1;
                if row.index == 9 {
                    Err(row.index)
                } else {
                    Ok(())
                }
            }),
            Err(9)
        );
        assert_eq!(seen, 10);
        assert!(t.theta().iter().all(|&th| (0.0..TAU).contains(&th)));
        let t_last = (s.revolutions * 360 - 1) as f64 * dt;
        assert!((t.time()[359] - t_last).abs() < 1e-9);
        assert!((t.time()[1] - t.time()[0] - dt).abs() < 1e-12);
        let m = mean(t.wall_sum());
        assert!((s.mean_thrust_n - m).abs() < 1e-15);
        assert!((s.mean_elastic_n - mean(t.elastic_sum())).abs() < 1e-15);
        let (lo, hi) = t
            .wall_sum()
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &f| (a.min(f), b.max(f)));
        assert!((s.ripple_half_p2p_n - 0.5 * (hi - lo)).abs() < 1e-15);
        let sd = (t.wall_sum().iter().map(|f| (f - m) * (f - m)).sum::<f64>() / 360.0).sqrt();
        assert!((s.ripple_cv - sd / m).abs() < 1e-12);
        assert!((s.slip_fraction - slip / 1080.0).abs() < 1e-12);
    }

    #[test]
    fn settled_rejects_steady_drift() {
        let tol = 2e-6;
        assert!(settled(0.0, f64::NAN, tol));
        assert!(settled(1e-10, 1e-10, tol), "rounding floor");
        assert!(settled(1e-7, 1e-6, tol), "geometric, ratio 0.1");
        assert!(
            !settled(1.5e-6, 1.6e-6, tol),
            "ratio 0.94: 2.4e-5 still to come"
        );
        assert!(!settled(1e-6, 1e-6, tol), "steady drift");
        assert!(!settled(1e-6, f64::NAN, tol), "needs a previous change");
        assert!(!settled(3e-6, 1e-3, tol));
        assert!(!settled(f64::NAN, 1.0, tol));
    }

    #[test]
    fn wall_params_reject_bad_input() {
        let bad = |p: WallParams| match p.validate() {
            Err(LawError::InvalidWallParameter { parameter, .. }) => parameter.as_str(),
            other => panic!("{other:?}"),
        };
        let p = WallParams::PAPER;
        assert!(p.validate().is_ok());
        // 0 N/m is valid (≥ 0): a wall without a spring
        assert!(
            WallParams {
                stiffness: 0.0,
                ..p
            }
            .validate()
            .is_ok()
        );
        assert_eq!(
            bad(WallParams {
                stiffness: -1.0,
                ..p
            }),
            "wall stiffness"
        );
        assert_eq!(bad(WallParams { damping: -1.0, ..p }), "wall damping");
        assert_eq!(
            bad(WallParams {
                static_limit: f64::NAN,
                ..p
            }),
            "static friction limit"
        );
        assert_eq!(
            bad(WallParams {
                friction_limit: f64::INFINITY,
                ..p
            }),
            "kinetic friction limit"
        );
        assert_eq!(
            bad(WallParams {
                tau_retract: 0.0,
                ..p
            }),
            "retraction relaxation time"
        );
        assert_eq!(
            bad(WallParams {
                tau_advance: -0.1,
                ..p
            }),
            "advance relaxation time"
        );
        assert!(PaperWall::new(&p, 0.0, 0.0, TargetSign::default()).is_err());
        assert!(KvCoulombWall::new(&p, f64::NAN, 0.0).is_err());
        assert!(KvCoulombWall::new(&p, 0.01, f64::INFINITY).is_err());
        assert_eq!(p.kv_static_limit(), 0.14);
    }

    #[test]
    fn settings_reject_bad_input() {
        let law = paper_cam();
        let ok = StickSlipSettings::new(WallModel::Paper, 12, 1.0);
        let bad = |s: StickSlipSettings| match simulate_capsule(&law, &WallParams::PAPER, &s) {
            Err(LawError::InvalidInput { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert!(ok.validate().is_ok());
        assert_eq!(bad(StickSlipSettings { sliders: 0, ..ok }), "sliders");
        assert_eq!(bad(StickSlipSettings { omega: 0.0, ..ok }), "cam speed");
        assert_eq!(
            bad(StickSlipSettings {
                omega: f64::NAN,
                ..ok
            }),
            "cam speed"
        );
        assert_eq!(
            bad(StickSlipSettings {
                steps_per_rev: 4,
                ..ok
            }),
            "steps per revolution"
        );
        assert_eq!(
            bad(StickSlipSettings {
                max_revolutions: 1,
                ..ok
            }),
            "max revolutions"
        );
        assert_eq!(
            bad(StickSlipSettings {
                abs_tol: -1.0,
                ..ok
            }),
            "absolute tolerance"
        );
        assert_eq!(
            bad(StickSlipSettings {
                abs_tol: 0.0,
                rel_tol: 0.0,
                ..ok
            }),
            "tolerance"
        );
        assert_eq!(
            bad(StickSlipSettings {
                step_tol: f64::NAN,
                ..ok
            }),
            "step-check tolerance"
        );
        let wall = WallParams {
            stiffness: -1.0,
            ..WallParams::PAPER
        };
        assert!(simulate_capsule(&law, &wall, &ok).is_err());
    }

    #[test]
    fn simulate_series_matches_stepping() {
        let xs: Vec<f64> = (0..500).map(|j| ramp_motion(j as f64 * 0.003)).collect();
        for model in WallModel::ALL {
            let out = simulate_series(model, &WallParams::PAPER, 0.003, TargetSign::default(), &xs)
                .unwrap();
            assert_eq!(out.len(), xs.len());
            assert_eq!(out[0], WallSample::default());
            let mut w = Wall::new(
                model,
                &WallParams::PAPER,
                0.003,
                xs[0],
                TargetSign::default(),
            )
            .unwrap();
            for (j, &x) in xs.iter().enumerate().skip(1) {
                assert_eq!(out[j], w.step(x));
            }
        }
        assert!(
            simulate_series(
                WallModel::Paper,
                &WallParams::PAPER,
                0.01,
                TargetSign::default(),
                &[]
            )
            .unwrap()
            .is_empty()
        );
    }

    /// The paper cam at 10 rpm with the given friction limits, both models, step check on.
    fn low_friction(mu_k: f64, mu_s: f64) -> [StickSlipSummary; 2] {
        let wall = WallParams {
            friction_limit: mu_k,
            static_limit: mu_s,
            ..WallParams::PAPER
        };
        WallModel::ALL.map(|m| run(&paper_cam(), m, &wall, 10.0, 3600, true).summary)
    }

    #[test]
    fn frictionless_contact_transmits_nothing() {
        // mu_s N = mu_k N = 0: the paper contact never sticks, so it never moves the wall
        for (mu_k, mu_s) in [(0.0, 0.0), (1e-9, 0.0)] {
            for s in low_friction(mu_k, mu_s) {
                let what = format!("{} at mu_k N = {mu_k}", s.model);
                assert_eq!(s.status, SteadyState::Converged, "{what}");
                let all = [
                    s.mean_thrust_n,
                    s.mean_slider_force_n,
                    s.mean_elastic_n,
                    s.ripple_half_p2p_n,
                    s.last_change_n,
                ];
                assert!(all.iter().all(|v| v.is_finite()), "{what}: {s:?}");
                // bounded by what friction can transmit: n mu_k N
                for v in &all[..3] {
                    assert!(v.abs() <= 12.0 * mu_k, "{what}: {v}");
                }
                assert!(s.peak_force_n <= mu_k + 1e-18, "{what}: {}", s.peak_force_n);
                assert!(s.step_check_mean_n.unwrap().abs() <= 12.0 * mu_k);
                if mu_k == 0.0 {
                    // exactly nothing; the cv of a zero mean is undefined (NaN, documented)
                    assert_eq!(s.mean_thrust_n, 0.0, "{what}");
                    assert_eq!(s.peak_force_n, 0.0, "{what}");
                    assert!(s.ripple_cv.is_nan());
                } else {
                    assert!(s.ripple_cv.is_finite(), "{what}");
                }
            }
        }
        let w = PaperWall::new(
            &WallParams {
                static_limit: 0.0,
                ..WallParams::PAPER
            },
            0.01,
            0.0,
            TargetSign::default(),
        )
        .unwrap();
        assert!(w.is_slipping());
    }

    #[test]
    fn low_kinetic_limit_runs_algorithm_1_away_honestly() {
        // mu_k N = 0 or 1e-9 beside mu_s N = 0.08: not zero friction (static friction holds
        // the wall up to 0.08 N). Algorithm 1 re-sticks a step or two after every break-away
        // and its stick steps drag the wall with the slider: a runaway in the first
        // revolution, reported with finite figures (no 0/0: `last_change_n` is NaN because
        // there was no second revolution to compare). kv-coulomb settles, bounded by its
        // static limit. Found: kv-coulomb 0.026140 N at both.
        let mut kv_means = Vec::new();
        for mu_k in [0.0, 1e-9] {
            let [paper, kv] = low_friction(mu_k, 0.08);
            assert_eq!(paper.status, SteadyState::Runaway, "mu_k N = {mu_k}");
            assert_eq!(paper.revolutions, 1);
            assert!(paper.last_change_n.is_nan());
            assert_eq!(
                paper.step_check_mean_n, None,
                "not checked: did not converge"
            );
            for v in [
                paper.mean_thrust_n,
                paper.mean_elastic_n,
                paper.peak_force_n,
                paper.runaway_bound_n,
            ] {
                assert!(v.is_finite(), "{paper:?}");
            }
            // ten times the stick threshold: no friction can transmit that
            assert!(paper.peak_force_n > paper.runaway_bound_n);
            assert!(paper.peak_force_n > 10.0 * 0.08, "{}", paper.peak_force_n);
            assert_eq!(kv.status, SteadyState::Converged, "mu_k N = {mu_k}");
            assert!(kv.peak_force_n <= 0.08 + 1e-15);
            assert!(kv.mean_thrust_n > 0.0 && kv.mean_thrust_n < 12.0 * 0.08);
            kv_means.push(kv.mean_thrust_n);
        }
        assert!((kv_means[0] - 0.02614).abs() < 1e-5, "{kv_means:?}");
        assert!((kv_means[1] - kv_means[0]).abs() < 1e-7, "{kv_means:?}");
    }

    #[test]
    fn replay_of_a_first_revolution_starts_from_the_initial_state() {
        let wall = WallParams {
            friction_limit: 0.0,
            ..WallParams::PAPER
        };
        let st = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
        let r = simulate_capsule(&paper_cam(), &wall, &st).unwrap();
        assert_eq!(
            (r.summary.status, r.summary.revolutions),
            (SteadyState::Runaway, 1)
        );
        let t = &r.trace;
        let mut peak = 0.0f64;
        r.for_each_sample(|row| {
            if row.index == 0 {
                assert!(row.sliders.iter().all(|s| *s == WallSample::default()));
                assert_eq!(row.time, 0.0);
            }
            let sum = row.sliders.iter().fold(0.0, |a, s| a + s.wall);
            assert_eq!(sum, t.wall_sum()[row.index]);
            for s in row.sliders {
                peak = peak.max(s.wall.abs()).max(s.elastic.abs());
            }
            Ok::<(), ()>(())
        })
        .unwrap();
        // the samples' peak; the summary's also counts the walls' final state
        assert!(peak <= r.summary.peak_force_n && peak > 0.9 * r.summary.peak_force_n);
    }

    #[test]
    fn settings_bound_the_work_per_revolution() {
        let law = paper_cam();
        let mut s = StickSlipSettings::new(WallModel::KvCoulomb, 1000, rpm(10.0));
        s.steps_per_rev = MAX_SLIDER_STEPS / 1000;
        assert!(s.validate().is_ok());
        s.steps_per_rev += 1;
        match simulate_capsule(&law, &WallParams::PAPER, &s) {
            Err(LawError::InvalidInput { name, value, rule }) => {
                assert_eq!(name, "sliders × steps per revolution");
                assert_eq!(value, 4_001_000.0);
                assert!(rule.contains("4000000"), "{rule}");
            }
            other => panic!("{other:?}"),
        }
        // no overflow
        s.sliders = usize::MAX;
        assert!(s.validate().is_err());
    }

    #[test]
    fn wall_model_names_round_trip() {
        for m in WallModel::ALL {
            assert_eq!(m.as_str().parse::<WallModel>().unwrap(), m);
            assert_eq!(m.to_string(), m.as_str());
        }
        assert_eq!(WallModel::KvCoulomb.as_str(), "kv-coulomb");
        assert_eq!(WallModel::Paper.as_str(), "paper");
        assert!(
            "kv".parse::<WallModel>()
                .unwrap_err()
                .contains("kv-coulomb")
        );
        assert_eq!(SteadyState::StepSensitive.to_string(), "step-sensitive");
        assert_eq!(SteadyState::MaxRevolutions.as_str(), "max-revolutions");
    }
}
