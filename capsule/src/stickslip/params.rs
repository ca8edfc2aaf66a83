//! Wall and friction parameters of one slider's contact, and their ranges.

use serde::{Deserialize, Serialize};

use crate::error::{CapsuleError, WallParameter};

/// Wall and friction parameters of one slider's contact, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallParams {
    /// Elongation stiffness of the wall `k_tissue`, N/m (≥ 0; at 0 a wall without a spring:
    /// no elastic force, see the module docs).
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
    /// an error names the parameter ([`CapsuleError::InvalidWallParameter`]).
    pub fn validate(&self) -> Result<(), CapsuleError> {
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
                return Err(CapsuleError::InvalidWallParameter {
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
