//! Duty fractions: the exact shares of a revolution spent retracting, advancing and dwelling.

use crate::curve::{LiftCurve, SlopeSplit};
use crate::law::CamLaw;

/// Fractions of one revolution with rising (retract), falling (advance) and flat (dwell)
/// lift. They sum to 1. Exact: lines by the sign of their slope, arcs split at their apex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DutyFractions {
    /// `d_ret`: share with `dh/dθ > 0` (the slider retracts).
    pub retract: f64,
    /// `d_adv`: share with `dh/dθ < 0` (the slider advances).
    pub advance: f64,
    /// `d_dwell`: share with `dh/dθ = 0`.
    pub dwell: f64,
}

impl DutyFractions {
    /// Duty asymmetry `Δd = d_ret − d_adv`.
    pub fn asymmetry(&self) -> f64 {
        self.retract - self.advance
    }
}

impl CamLaw {
    /// Exact duty fractions of the law.
    pub fn duty(&self) -> DutyFractions {
        let total = self
            .segments()
            .iter()
            .fold(SlopeSplit::default(), |acc, g| acc + g.slope_split());
        let l = self.period();
        DutyFractions {
            retract: total.rising / l,
            advance: total.falling / l,
            dwell: total.flat / l,
        }
    }
}
