//! The rocking moment the optimiser minimises or bounds: the amplitude of the transverse
//! moment of the sliders' inertial forces, sampled, with one revolution's samples reduced to
//! one slider period.

use std::f64::consts::TAU;

use camdesign::CamLaw;

/// Samples per revolution of [`rocking_amplitude`] (rounded up to a multiple of the slider
/// count): 0.05° apart.
pub const ROCKING_SAMPLES: usize = 7200;

/// The sample count [`rocking_amplitude`] uses for `sliders` sliders: [`ROCKING_SAMPLES`]
/// rounded up to a multiple of `sliders`, so that one slider period holds a whole number of
/// samples.
pub fn rocking_samples(sliders: usize) -> usize {
    let n = sliders.max(1);
    ROCKING_SAMPLES.div_ceil(n) * n
}

/// Amplitude of the rocking moment, N·m: the largest `|M(θ)|` of
/// `M = Σ m a_i r_p (sin φ_i, −cos φ_i)` (slider `i` at `φ_i = 2π i/n` with acceleration
/// `a_i = ω² d²h/dθ²(θ − φ_i)`) over the [`rocking_samples`] angles `θ_j = 2π j/S` of a
/// revolution — **sampled**: the sup between samples may be slightly larger. It is the
/// figure of [`camdesign::rocking_moment_amplitude`] with `S` samples: turning the cam by
/// `2π/n` permutes the sliders and turns `M` by `2π/n`, so `|M|` repeats every `2π/n` and
/// the first `S/n` samples give the same maximum (`n` times fewer evaluations).
///
/// A law with sharp corners has impulsive accelerations there (an unbounded moment no sample
/// sees): its amplitude is `+∞`. With zero mass it is 0.
pub fn rocking_amplitude(law: &CamLaw, sliders: usize, mass: f64, omega: f64) -> f64 {
    if !law.corners().is_empty() && mass > 0.0 {
        return f64::INFINITY;
    }
    let n = sliders.max(1);
    let total = rocking_samples(n);
    let r = law.pitch_radius();
    let phases: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| {
            let phi = camdesign::slider_phase(i, n);
            (phi, phi.sin(), phi.cos())
        })
        .collect();
    let mut amp: f64 = 0.0;
    for j in 0..total / n {
        let th = TAU * j as f64 / total as f64;
        let (mut mx, mut my) = (0.0, 0.0);
        for &(phi, sn, cs) in &phases {
            let a = omega * omega * law.eval(th - phi).d2h;
            mx += mass * a * r * sn;
            my -= mass * a * r * cs;
        }
        amp = amp.max(mx.hypot(my));
    }
    amp
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use camdesign::{MotionLaw, OscarParams, oscar};

    fn law(blend: f64, rise: MotionLaw, fall: MotionLaw, w: f64) -> CamLaw {
        oscar(
            0.010,
            &OscarParams {
                jumps: 1,
                stroke: 0.010,
                advance_fraction: 0.12,
                dwell_fraction: w,
                blend,
                rise_law: rise,
                fall_law: fall,
            },
        )
        .unwrap()
    }

    #[test]
    fn one_slider_period_gives_the_whole_revolution() {
        for (n, law) in [
            (12, law(0.0008, MotionLaw::Line, MotionLaw::Line, 0.02)),
            (
                7,
                law(0.0, MotionLaw::Cycloidal, MotionLaw::ModifiedSine, 0.0),
            ),
            (5, law(0.0, MotionLaw::Poly345, MotionLaw::Cycloidal, 0.03)),
        ] {
            let omega = 10.0;
            let fast = rocking_amplitude(&law, n, 0.0015, omega);
            let full =
                camdesign::rocking_moment_amplitude(&law, n, 0.0015, omega, rocking_samples(n));
            assert!(fast > 0.0);
            assert_relative_eq!(fast, full, max_relative = 1e-9);
        }
    }

    #[test]
    fn sharp_corners_are_unbounded_and_no_mass_is_nothing() {
        let sharp = law(0.0, MotionLaw::Line, MotionLaw::Line, 0.02);
        assert_eq!(rocking_amplitude(&sharp, 12, 0.0015, 1.0), f64::INFINITY);
        assert_eq!(rocking_amplitude(&sharp, 12, 0.0, 1.0), 0.0);
        let smooth = law(0.0, MotionLaw::Cycloidal, MotionLaw::Cycloidal, 0.02);
        assert_eq!(rocking_amplitude(&smooth, 12, 0.0, 1.0), 0.0);
    }

    #[test]
    fn a_smooth_fall_rocks_less_than_a_filleted_line_fall_of_the_same_timing() {
        // same rise, fall and dwell spans; the line law's fillets of 0.8 mm
        let omega = TAU * 10.0 / 60.0;
        let lines = rocking_amplitude(
            &law(0.0008, MotionLaw::Line, MotionLaw::Line, 0.02),
            12,
            0.0015,
            omega,
        );
        let smooth = rocking_amplitude(
            &law(0.0, MotionLaw::Cycloidal, MotionLaw::Cycloidal, 0.02),
            12,
            0.0015,
            omega,
        );
        assert!(smooth < 0.5 * lines, "smooth {smooth} lines {lines}");
    }

    #[test]
    fn the_moment_scales_with_mass_and_speed_squared() {
        let l = law(0.0, MotionLaw::Cycloidal, MotionLaw::Cycloidal, 0.01);
        let a = rocking_amplitude(&l, 12, 0.001, 2.0);
        assert_relative_eq!(
            rocking_amplitude(&l, 12, 0.003, 2.0),
            3.0 * a,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            rocking_amplitude(&l, 12, 0.001, 6.0),
            9.0 * a,
            max_relative = 1e-12
        );
    }
}
