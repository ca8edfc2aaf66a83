//! Slider kinematics at constant cam speed, and the phase of each slider.

use std::f64::consts::TAU;

use crate::law::CamLaw;

/// State of a slider following the law at constant cam speed `ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Displacement `x = h`, m (positive backward, towards the spring).
    pub displacement: f64,
    /// Velocity `ω dh/dθ`, m/s.
    pub velocity: f64,
    /// Acceleration `ω² d²h/dθ²`, m/s².
    pub acceleration: f64,
    /// Jerk `ω³ d³h/dθ³`, m/s³.
    pub jerk: f64,
}

/// Phase `φ_i = 2π i / n` of slider `i` (0-based) of `n`, rad: it sees `h(θ − φ_i)`.
pub fn slider_phase(i: usize, n: usize) -> f64 {
    TAU * i as f64 / n as f64
}

impl CamLaw {
    /// Kinematics of a slider at cam angle `theta` for cam speed `omega` (rad/s).
    pub fn kinematics(&self, theta: f64, omega: f64) -> Kinematics {
        let e = self.eval(theta);
        Kinematics {
            displacement: e.h,
            velocity: omega * e.dh,
            acceleration: omega * omega * e.d2h,
            jerk: omega * omega * omega * e.d3h,
        }
    }

    /// Kinematics of slider `i` of `n` at cam angle `theta`.
    pub fn slider_kinematics(&self, i: usize, n: usize, theta: f64, omega: f64) -> Kinematics {
        self.kinematics(theta - slider_phase(i, n), omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Segment;
    use approx::assert_relative_eq;

    #[test]
    fn kinematics_are_time_derivatives_on_an_arc() {
        let p = crate::OscarParams {
            jumps: 1,
            stroke: 0.01,
            advance_fraction: 0.085,
            dwell_fraction: 0.0,
            blend: 0.003,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        };
        let law = crate::oscar(0.01, &p).unwrap();
        let arc = law
            .segments()
            .iter()
            .find_map(|g| match g {
                Segment::Arc(a) if a.bend == crate::Bend::Convex => Some(*a),
                _ => None,
            })
            .unwrap();
        let th = 0.5 * (arc.s0 + arc.s1) / 0.01;
        let omega = 3.0;
        let dt = 1e-6;
        let at = |t: f64| law.kinematics(th + omega * t, omega);
        let k = at(0.0);
        assert_relative_eq!(
            k.velocity,
            (at(dt).displacement - at(-dt).displacement) / (2.0 * dt),
            epsilon = 1e-9
        );
        assert_relative_eq!(
            k.acceleration,
            (at(dt).velocity - at(-dt).velocity) / (2.0 * dt),
            max_relative = 1e-6
        );
        assert_relative_eq!(
            k.jerk,
            (at(dt).acceleration - at(-dt).acceleration) / (2.0 * dt),
            max_relative = 1e-5
        );
        assert!(k.acceleration < 0.0, "a crest decelerates the retraction");
    }

    #[test]
    fn kinematics_of_a_ramp() {
        let law = crate::polyline(0.01, &[(0.0, 0.0), (4.0, 0.008)], &[0.0, 0.0]).unwrap();
        let k = law.kinematics(1.0, 2.0);
        assert_relative_eq!(k.displacement, 0.002, epsilon = 1e-15);
        assert_relative_eq!(k.velocity, 2.0 * 0.008 / 4.0, epsilon = 1e-15);
        assert_eq!(k.acceleration, 0.0);
        assert_eq!(k.jerk, 0.0);
        let k3 = law.slider_kinematics(3, 12, 1.0 + slider_phase(3, 12), 2.0);
        assert_relative_eq!(k3.displacement, k.displacement, epsilon = 1e-15);
    }
}
