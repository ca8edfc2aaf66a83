//! The stall load: the constant load at which the free capsule's mean speed is 0.

use camdesign::CamLaw;
use serde::Serialize;

use super::{Gait, Load, LocomotionSettings, locomote};
use crate::error::CapsuleError;
use crate::stickslip::{SteadyState, WallParams};

/// The stall load of [`stall_load`] and how it was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StallLoad {
    /// The constant load at which the distance per revolution changes sign, N (the middle
    /// of the last bracket).
    pub load_n: f64,
    /// Half the width of the last bracket, N.
    pub tolerance_n: f64,
    /// Every run the bisection made converged (a run that drives the capsule back without
    /// bound counts as backward and as settled); `false`: it stopped at the first that did
    /// not, and `load_n` is no stall load.
    pub converged: bool,
    /// Runs made.
    pub runs: usize,
}

/// Whether a gait moves the capsule forward (a runaway is backward).
fn forward(g: &Gait) -> bool {
    g.status != SteadyState::Runaway && g.distance_per_rev_m > 0.0
}

/// Whether a run's verdict is one the bisection may trust.
fn settled(g: &Gait) -> bool {
    g.converged || g.status == SteadyState::Runaway
}

/// The constant load at which the capsule stalls: bisection on the load's constant part
/// (`load`'s drag replaced, its tether dropped, its viscous part kept) between 0 and the
/// wall's holding capacity `n L_s`, on the sign of the distance per revolution, to
/// `tolerance_n` (N, > 0). Every step is a full run with its step check
/// ([`locomote`]); the speed falls with the load, so the sign changes once. When the capsule
/// does not move forward unloaded the stall load is 0. The search stops at the first run that
/// does not settle (`converged = false`, the bracket so far).
pub fn stall_load(
    law: &CamLaw,
    wall: &WallParams,
    load: &Load,
    settings: &LocomotionSettings,
    tolerance_n: f64,
) -> Result<StallLoad, CapsuleError> {
    if !(tolerance_n.is_finite() && tolerance_n > 0.0) {
        return Err(CapsuleError::InvalidInput {
            name: "stall load tolerance",
            value: tolerance_n,
            rule: "must be a finite force above 0 N".into(),
        });
    }
    let at = |f: f64| locomote(law, wall, &load.with_constant(f), settings);
    let zero = at(0.0)?;
    let mut converged = settled(&zero);
    let mut runs = 1;
    if !converged || !forward(&zero) {
        return Ok(StallLoad {
            load_n: 0.0,
            tolerance_n: 0.0,
            converged,
            runs,
        });
    }
    let (mut lo, mut hi) = (0.0, settings.run.sliders as f64 * wall.kv_static_limit());
    while hi - lo > 2.0 * tolerance_n {
        let mid = 0.5 * (lo + hi);
        let g = at(mid)?;
        runs += 1;
        converged &= settled(&g);
        if !converged {
            // a verdict from a gait that did not settle is no verdict: stop here
            break;
        }
        if forward(&g) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(StallLoad {
        load_n: 0.5 * (lo + hi),
        tolerance_n: 0.5 * (hi - lo),
        converged,
        runs,
    })
}
