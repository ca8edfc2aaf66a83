//! Thrust of the capsule in the ideal (friction-limited) model: cycle mean from the duty fractions.

use crate::duty::DutyFractions;

/// Ideal cycle-mean capsule thrust, N: `n (F_ret d_ret − F_adv d_adv − F_loss)` with
/// `F_ret = F_adv = mu_k N = friction_limit` (paper eq. "averageThrust").
pub fn ideal_mean_thrust(
    duty: &DutyFractions,
    sliders: usize,
    friction_limit: f64,
    loss: f64,
) -> f64 {
    sliders as f64 * (friction_limit * duty.asymmetry() - loss)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_mean_of_paper_k1() {
        let d = DutyFractions {
            retract: 0.91,
            advance: 0.09,
            dwell: 0.0,
        };
        assert!((ideal_mean_thrust(&d, 12, 0.14, 0.0) - 12.0 * 0.14 * 0.82).abs() < 1e-12);
        assert!(
            (ideal_mean_thrust(&d, 12, 0.14, 0.01) - 12.0 * (0.14 * 0.82 - 0.01)).abs() < 1e-12
        );
    }
}
