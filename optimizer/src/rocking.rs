//! The rocking moment the optimiser minimises or bounds: the exact amplitude of the transverse
//! moment of the sliders' inertial forces ([`camdesign::rocking_moment_amplitude`]).

use camdesign::CamLaw;

/// Amplitude of the rocking moment, N·m: the largest `|M(θ)|` over a revolution of
/// `M = Σ m a_i r_p (sin φ_i, −cos φ_i)` (slider `i` at `φ_i = 2π i/n` with acceleration
/// `a_i = ω² d²h/dθ²(θ − φ_i)`), **exact**: [`camdesign::rocking_moment_amplitude`]'s value,
/// proven by branch and bound between the breakpoints to within
/// [`camdesign::EXTREME_TOLERANCE`] relative (its gap), independent of any sample count.
///
/// A law with sharp corners has impulsive accelerations there: its amplitude is `+∞`, never a
/// design. With zero mass it is 0. A law that is not a pitch law (offset smooth pieces, which
/// the optimiser never builds) has no rocking figure: `+∞` too.
pub fn rocking_amplitude(law: &CamLaw, sliders: usize, mass: f64, omega: f64) -> f64 {
    camdesign::rocking_moment_amplitude(law, sliders, mass, omega)
        .map_or(f64::INFINITY, |a| a.value)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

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
    fn the_amplitude_bounds_a_dense_series_and_is_attained() {
        for (n, law) in [
            (12, law(0.0008, MotionLaw::Line, MotionLaw::Line, 0.02)),
            (
                7,
                law(0.0, MotionLaw::Cycloidal, MotionLaw::ModifiedSine, 0.0),
            ),
            (5, law(0.0, MotionLaw::Poly345, MotionLaw::Cycloidal, 0.03)),
        ] {
            let omega = 10.0;
            let exact = camdesign::rocking_moment_amplitude(&law, n, 0.0015, omega).unwrap();
            let fast = rocking_amplitude(&law, n, 0.0015, omega);
            assert!(fast > 0.0);
            assert_eq!(fast, exact.value);
            let dense = (0..100_000)
                .map(|j| {
                    let th = TAU * j as f64 / 100_000.0;
                    let (x, y) = camdesign::rocking_moment_at(&law, n, 0.0015, omega, th);
                    x.hypot(y)
                })
                .fold(0.0, f64::max);
            assert!(dense <= exact.value + exact.gap, "{dense} {exact:?}");
            // attained at its angle (one-sided where an acceleration steps there)
            let here = [-1e-11, 0.0, 1e-11]
                .iter()
                .map(|d| {
                    let th = exact.at_theta + d;
                    let (x, y) = camdesign::rocking_moment_at(&law, n, 0.0015, omega, th);
                    x.hypot(y)
                })
                .fold(0.0, f64::max);
            assert_relative_eq!(here, fast, max_relative = 1e-6);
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
