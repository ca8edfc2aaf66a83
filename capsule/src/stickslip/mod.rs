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
//! A wall without a spring (`k = 0`, valid: `k ≥ 0`) has no elastic force (`k x_w = 0`);
//! Algorithm 1's slip branch relaxes `x_w` towards `F_w / k`, which it then does not have, so
//! camforge lets the wall creep as its dashpot instead, `x_w(j) = x_w(j−1) + Δt F_w(j)/c`
//! (not at all when `c = 0` too). The stick force is the viscous `c v_w` alone, and the exit
//! test `|F_w| < |k x_w| = 0` never passes: a contact that breaks away slips from then on.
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
//! `h(θ_j − φ_i)`, evaluated exactly from the law once per run, each slider walking the
//! law's segments in order), revolution after revolution. The sliders' wall states are held
//! as arrays across the sliders and stepped one sample at a time for all of them.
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
//!   revolution; the two agree when both converged and their cycle means differ by at most
//!   `step_tol · n · L_s`. When they do not, the steps are doubled again until two successive
//!   runs agree, within the cap `max_slider_steps` on `n · steps_per_rev`, and the finest run
//!   is reported (its `steps_per_rev`, and `step_change_n` the change of the last doubling);
//!   when the cap comes first the status is [`SteadyState::StepCapReached`], and without
//!   refinement [`SteadyState::StepSensitive`]. A run that did not converge is not checked
//!   (the check could not change its status).
//!
//! What this finds on the paper's single-jump cam (n = 12, the paper's wall, 3600 steps):
//! Algorithm 1 settles at 10 rpm (`Σ F_wall` 0.963 N, `Σ F_slider` 1.110 N) but from about
//! 14 rpm its state depends on the step, and at 60 rpm it runs away (the wall is ratcheted
//! forward by stick steps faster than it relaxes; the thrust turns negative and reaches tens
//! to hundreds of newtons, far beyond what friction can transmit). `kv-coulomb` settles at
//! every speed (1.082 N at 10 rpm, 1.257 N at 60 rpm).
//!
//! On the design `examples/oscar-k1.toml` makes (fall 80°, fillets 0.15 mm) at 10 rpm
//! Algorithm 1 gives −0.225 N at 3600 steps and 1.119 N at 7200, does not settle at 14 400
//! or 28 800 (200 revolutions), and gives 1.1173 N at 57 600 and 1.1185 N at 115 200, where
//! the refinement stops; `kv-coulomb` gives 1.253 N at every step.
//!
//! ```
//! use camdesign::{oscar, MotionLaw, OscarParams};
//! use capsule::stickslip::{simulate_capsule, StickSlipSettings, WallModel, WallParams};
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
//!     rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
//! }).unwrap();
//! let omega = 10.0 * std::f64::consts::TAU / 60.0; // 10 rpm
//! let settings = StickSlipSettings::new(WallModel::KvCoulomb, 12, omega);
//! let run = simulate_capsule(&law, &WallParams::PAPER, &settings).unwrap();
//! assert!(run.summary.converged);
//! // below the ideal 12 × 0.14 × Δd ≈ 1.385 N
//! assert!(run.summary.mean_thrust_n > 0.9 && run.summary.mean_thrust_n < 1.385);
//! ```

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::CapsuleError;

pub(crate) mod capsule;
mod contact;
pub(crate) mod kv_coulomb;
mod outcome;
pub(crate) mod paper;
mod params;
pub(crate) mod samples;
mod settings;

pub use crate::error::WallParameter;
pub use capsule::simulate_capsule;
pub use contact::{Wall, WallContact, WallSample, simulate_series};
pub use kv_coulomb::KvCoulombWall;
pub use outcome::{StickSlip, StickSlipSummary, StickSlipTrace, TraceRow};
pub use paper::PaperWall;
pub use params::WallParams;
pub use settings::{SteadyState, StickSlipSettings};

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

fn invalid(name: &'static str, value: f64, rule: &str) -> CapsuleError {
    CapsuleError::InvalidInput {
        name,
        value,
        rule: rule.into(),
    }
}

/// Checks `(name, value, strictly positive, rule)` entries: finite and `> 0` or `≥ 0`.
fn check_ranges(checks: &[(&'static str, f64, bool, &str)]) -> Result<(), CapsuleError> {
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

pub(crate) fn check_dt(dt: f64) -> Result<(), CapsuleError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(invalid("time step", dt, "must be a finite time above 0 s"));
    }
    Ok(())
}
