//! A DC motor with a gearhead driving the cam: its output torque–speed line and the cam speed
//! at which it covers a torque demand.

use crate::error::LawError;

/// A DC motor with gearhead (SI: N·m, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Stall torque at the motor shaft, N·m.
    pub stall_torque: f64,
    /// No-load speed at the motor shaft, rad/s.
    pub no_load_speed: f64,
    /// Gear ratio (motor turns per cam turn).
    pub gear_ratio: f64,
    /// Gearhead efficiency in (0, 1].
    pub gear_efficiency: f64,
    /// Largest torque the gearhead may carry at its output, N·m.
    pub max_output_torque: f64,
}

/// Where the motor settles on a demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Cam speed where the available torque meets the demand, rad/s (`None` if it stalls).
    pub speed: Option<f64>,
    /// True when even at standstill the motor cannot cover the demand.
    pub stalls: bool,
    /// Demand at the operating speed (or at standstill when it stalls), N·m.
    pub demand: f64,
    /// Available output torque there, N·m.
    pub available: f64,
    /// Demand minus available at standstill when it stalls (else 0), N·m.
    pub deficit: f64,
}

impl Motor {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), LawError> {
        let bad = |name, value: f64, rule: &str| {
            Err(LawError::InvalidInput {
                name,
                value,
                rule: rule.into(),
            })
        };
        if !(self.stall_torque.is_finite() && self.stall_torque > 0.0) {
            return bad("stall torque", self.stall_torque, "must be above 0");
        }
        if !(self.no_load_speed.is_finite() && self.no_load_speed > 0.0) {
            return bad("no-load speed", self.no_load_speed, "must be above 0");
        }
        if !(self.gear_ratio.is_finite() && self.gear_ratio > 0.0) {
            return bad("gear ratio", self.gear_ratio, "must be above 0");
        }
        if !(self.gear_efficiency > 0.0 && self.gear_efficiency <= 1.0) {
            return bad(
                "gear efficiency",
                self.gear_efficiency,
                "must lie in (0, 1]",
            );
        }
        if !(self.max_output_torque.is_finite() && self.max_output_torque > 0.0) {
            return bad(
                "max output torque",
                self.max_output_torque,
                "must be above 0",
            );
        }
        Ok(())
    }

    /// Cam speed with no load, rad/s.
    pub fn no_load_cam_speed(&self) -> f64 {
        self.no_load_speed / self.gear_ratio
    }

    /// Output torque available at cam speed `omega`: the line from `η G T_stall` at standstill to
    /// 0 at the no-load speed, capped by the gearhead limit, N·m.
    pub fn available(&self, omega: f64) -> f64 {
        let line = self.gear_efficiency
            * self.gear_ratio
            * self.stall_torque
            * (1.0 - omega / self.no_load_cam_speed());
        line.clamp(0.0, self.max_output_torque)
    }

    /// The cam speed where the available torque equals `demand(speed)` (bisection, 80 steps),
    /// or a stall with its deficit.
    pub fn operating_point(&self, demand: impl Fn(f64) -> f64) -> OperatingPoint {
        let d0 = demand(0.0);
        let a0 = self.available(0.0);
        if d0 > a0 {
            return OperatingPoint {
                speed: None,
                stalls: true,
                demand: d0,
                available: a0,
                deficit: d0 - a0,
            };
        }
        let (mut lo, mut hi) = (0.0, self.no_load_cam_speed());
        if self.available(hi) - demand(hi) >= 0.0 {
            lo = hi;
        } else {
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if self.available(mid) - demand(mid) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        OperatingPoint {
            speed: Some(lo),
            stalls: false,
            demand: demand(lo),
            available: self.available(lo),
            deficit: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn motor() -> Motor {
        Motor {
            stall_torque: 2.9e-3,
            no_load_speed: 14_700.0 / 60.0 * std::f64::consts::TAU,
            gear_ratio: 256.0,
            gear_efficiency: 0.6,
            max_output_torque: 0.1,
        }
    }

    #[test]
    fn operating_point_on_the_line() {
        let m = motor();
        // uncapped line for a small demand: T = η G Ts (1 − ω/ω0) = d  →  ω = ω0 (1 − d/(η G Ts))
        let d = 0.05;
        let op = m.operating_point(|_| d);
        let w0 = m.no_load_cam_speed();
        assert_relative_eq!(
            op.speed.unwrap(),
            w0 * (1.0 - d / (0.6 * 256.0 * 2.9e-3)),
            max_relative = 1e-12
        );
        assert!(!op.stalls);
        // demand above the gearhead cap stalls
        let op = m.operating_point(|_| 0.2);
        assert!(op.stalls);
        assert_relative_eq!(op.deficit, 0.1, max_relative = 1e-12);
        // a speed-dependent demand
        let op = m.operating_point(|w| 0.01 + 0.001 * w);
        let w = op.speed.unwrap();
        assert_relative_eq!(m.available(w), 0.01 + 0.001 * w, max_relative = 1e-9);
        assert!(
            Motor {
                gear_efficiency: 1.5,
                ..m
            }
            .validate()
            .is_err()
        );
    }
}
