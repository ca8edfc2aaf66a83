//! A DC motor with a gearhead driving the cam: its output torque–speed line and the cam speed
//! at which it covers a torque demand.

use crate::error::{LawError, Parameter};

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
    /// A motor from its data, checked by [`Motor::validate`].
    pub fn new(
        stall_torque: f64,
        no_load_speed: f64,
        gear_ratio: f64,
        gear_efficiency: f64,
        max_output_torque: f64,
    ) -> Result<Motor, LawError> {
        let m = Motor {
            stall_torque,
            no_load_speed,
            gear_ratio,
            gear_efficiency,
            max_output_torque,
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks the values: each finite and in range, and the derived figures of the output line
    /// — the output stall torque `η G T_s`, the cam's no-load speed `ω_0 / G` and the line's
    /// slope `η G² T_s / ω_0` — finite normal numbers, so that every figure of
    /// [`Motor::operating_point`] is finite. A [`LawError::BadParameter`] names the parameter
    /// and the bound it must meet given the others.
    pub fn validate(&self) -> Result<(), LawError> {
        let bad = |parameter, value: f64, rule: String| {
            Err(LawError::BadParameter {
                parameter,
                value,
                rule,
            })
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(self.stall_torque) {
            return bad(
                Parameter::StallTorque,
                self.stall_torque,
                "must be a finite torque above 0 N·m".into(),
            );
        }
        if !positive(self.gear_ratio) {
            return bad(
                Parameter::GearRatio,
                self.gear_ratio,
                "must be a finite ratio above 0".into(),
            );
        }
        if !(self.gear_efficiency > 0.0 && self.gear_efficiency <= 1.0) {
            return bad(
                Parameter::GearEfficiency,
                self.gear_efficiency,
                "must lie in (0, 1]".into(),
            );
        }
        if !positive(self.max_output_torque) {
            return bad(
                Parameter::MaxOutputTorque,
                self.max_output_torque,
                "must be a finite torque above 0 N·m".into(),
            );
        }
        let (g, eta) = (self.gear_ratio, self.gear_efficiency);
        let tau0 = eta * g * self.stall_torque;
        if !(tau0.is_finite() && tau0 >= f64::MIN_POSITIVE) {
            let (lo, hi) = (f64::MIN_POSITIVE / (eta * g), f64::MAX / (eta * g));
            return bad(
                Parameter::StallTorque,
                self.stall_torque,
                format!(
                    "the output stall torque η G T_s = {} N·m is not a normal finite number: with gear ratio {} and efficiency {}, the stall torque must lie in [{}, {}] N·m",
                    LawError::format_number(tau0),
                    LawError::format_number(g),
                    LawError::format_number(eta),
                    LawError::format_number(lo),
                    LawError::format_number(hi)
                ),
            );
        }
        // ω_0 / G ≥ MIN_POSITIVE and η G² T_s / ω_0 = τ0 G / ω_0 ≤ MAX
        let least = (g * f64::MIN_POSITIVE).max(tau0 / f64::MAX * g);
        let w = self.no_load_speed;
        let w0c = w / g;
        let most = f64::MAX * g.min(1.0);
        if !(w >= least
            && w <= most
            && w0c >= f64::MIN_POSITIVE
            && w0c.is_finite()
            && (tau0 / w0c).is_finite())
        {
            return bad(
                Parameter::NoLoadSpeed,
                w,
                format!(
                    "must lie in [{}, {}] rad/s: outside it the cam's no-load speed ω_0/G or the slope η G² T_s/ω_0 of the torque–speed line is not a normal finite number (gear ratio {}, output stall torque {} N·m)",
                    LawError::format_number(least),
                    LawError::format_number(most),
                    LawError::format_number(g),
                    LawError::format_number(tau0)
                ),
            );
        }
        Ok(())
    }

    /// Cam speed with no load, rad/s.
    pub fn no_load_cam_speed(&self) -> f64 {
        self.no_load_speed / self.gear_ratio
    }

    /// Output torque available at cam speed `omega`: the line from `η G T_stall` at standstill to
    /// 0 at the no-load speed, capped by the gearhead limit, N·m. Finite for every motor and
    /// speed: 0 from the no-load speed on (and for a NaN speed), the line's value clamped to
    /// `[0, max_output_torque]` below it.
    pub fn available(&self, omega: f64) -> f64 {
        let w0 = self.no_load_cam_speed();
        // `!(a < b)` is also true for NaN
        if !(omega < w0) {
            return 0.0;
        }
        let tau0 = self.gear_efficiency * self.gear_ratio * self.stall_torque;
        let line = tau0 * (1.0 - (omega / w0).max(0.0));
        if line.is_nan() {
            return 0.0;
        }
        line.clamp(0.0, self.max_output_torque.max(0.0))
    }

    /// The cam speed where the available torque equals `demand(speed)` (bisection, 80 steps),
    /// or a stall with its deficit. Every figure is finite for a motor that passes
    /// [`Motor::validate`] and a finite demand.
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

    /// Issue 10.5: `no_load_rpm = 5e-324` gave `available: NaN`, `stalls: false` against a
    /// 488 mN·m demand. The constructor refuses it naming the no-load speed, and the
    /// operating point of the unchecked motor is finite (a stall).
    #[test]
    fn subnormal_no_load_speed_is_refused_and_finite() {
        for w in [5e-324, 0.0, 1e-310, f64::MIN_POSITIVE] {
            let m = Motor {
                no_load_speed: w,
                ..motor()
            };
            match Motor::new(2.9e-3, w, 256.0, 0.6, 0.1) {
                Err(LawError::BadParameter {
                    parameter: Parameter::NoLoadSpeed,
                    ..
                }) => {}
                other => panic!("ω0 = {w:e}: {other:?}"),
            }
            let op = m.operating_point(|_| 0.488);
            assert!(op.available.is_finite() && op.demand.is_finite() && op.deficit.is_finite());
            assert!(op.stalls, "ω0 = {w:e}: {op:?}");
        }
        // a line whose slope overflows: η G² T_s / ω0 > MAX
        let e = Motor::new(1e300, 1e-5, 1e3, 1.0, f64::MAX).unwrap_err();
        assert!(
            matches!(
                e,
                LawError::BadParameter {
                    parameter: Parameter::NoLoadSpeed,
                    ..
                }
            ),
            "{e}"
        );
        // an output stall torque that overflows names the stall torque
        let e = Motor::new(1e306, 1.0, 1e3, 1.0, f64::MAX).unwrap_err();
        assert!(
            matches!(
                e,
                LawError::BadParameter {
                    parameter: Parameter::StallTorque,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().starts_with("stall torque = 1e306: "), "{e}");
    }
}
