//! Property tests of the exact rocking-moment amplitude on random oscar laws (lines with
//! fillets, or rises and falls of random motion laws) and slider counts: the amplitude plus its
//! proven gap bounds every sample of a dense series of 10⁶ angles per revolution, and `|M|` at
//! the reported angle is the amplitude; the gap is below 1e-9 of the amplitude plus 1e-9 of
//! the gross moment `Σ_i m |a_i| r_p` (what a balanced design, whose moment cancels, is
//! resolved to).

use std::f64::consts::TAU;

use camdesign::{
    CamLaw, MotionLaw, OscarParams, oscar, rocking_moment_amplitude, rocking_moment_at,
    slider_phase,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Samples per revolution of the brute force.
const DENSE: usize = 1_000_000;

/// A random capsule for the rocking moment.
#[derive(Debug, Clone)]
struct Case {
    law: CamLaw,
    sliders: usize,
    mass: f64,
    omega: f64,
}

prop_compose! {
    /// A filleted oscar law, or (when `smooth`) one of random motion laws, without sharp
    /// corners (a law that has them is discarded: its amplitude is +∞, tested elsewhere).
    fn case_strategy()(
        jumps in 1u32..=4,
        r_p in 0.006f64..0.012,
        stroke in 0.003f64..0.010,
        advance_share in 0.05f64..0.5,
        dwell_share in 0.0f64..0.15,
        blend in 0.000_05f64..0.000_8,
        smooth in any::<bool>(),
        rise_pick in 1usize..7,
        fall_pick in 1usize..7,
        sliders in 1usize..=16,
        mass in 0.000_2f64..0.003,
        omega in 0.3f64..30.0,
    ) -> Option<Case> {
        let period = 1.0 / jumps as f64;
        let (rise_law, fall_law) = if smooth {
            (MotionLaw::ALL[rise_pick], MotionLaw::ALL[fall_pick])
        } else {
            (MotionLaw::Line, MotionLaw::Line)
        };
        let advance = advance_share * period;
        let dwell = dwell_share * period;
        if period - advance - dwell < 0.1 * period {
            return None;
        }
        let params = OscarParams {
            jumps,
            stroke,
            advance_fraction: advance,
            dwell_fraction: dwell,
            blend: if smooth { 0.0 } else { blend },
            rise_law,
            fall_law,
        };
        let law = oscar(r_p, &params).ok()?;
        law.corners().is_empty().then_some(Case { law, sliders, mass, omega })
    }
}

/// `|M|` at θ, the gross moment `Σ_i m |a_i| r_p` and the sample's own round-off: a sum of
/// `n` terms, each with the round-off of its angle `θ − φ_i` (a few ulps of 2π, times
/// `|da_i/dθ|`) and of its closed form.
fn moment(c: &Case, theta: f64) -> (f64, f64, f64) {
    let k = c.mass * c.omega * c.omega * c.law.pitch_radius();
    let (mut x, mut y, mut gross, mut own) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..c.sliders {
        let phi = slider_phase(i, c.sliders);
        let st = c.law.eval(theta - phi);
        let f = k * st.d2h;
        x += f * phi.sin();
        y -= f * phi.cos();
        gross += f.abs();
        own += 8.0 * f64::EPSILON * k * (st.d2h.abs() + TAU * st.d3h.abs());
    }
    (x.hypot(y), gross, own)
}

fn check(c: &Case) -> Result<(), TestCaseError> {
    let amp = rocking_moment_amplitude(&c.law, c.sliders, c.mass, c.omega).unwrap();
    prop_assert!(amp.value.is_finite() && amp.gap >= 0.0, "{amp:?}");
    let mut gross: f64 = 0.0;
    for j in 0..DENSE {
        let th = TAU * j as f64 / DENSE as f64;
        let (m, g, own) = moment(c, th);
        gross = gross.max(g);
        prop_assert!(
            m <= amp.value + amp.gap + own,
            "|M| = {m:e} at {th} rad above {:e} + gap {:e} ({amp:?})",
            amp.value,
            amp.gap
        );
    }
    prop_assert!(
        amp.gap <= 1e-9 * (amp.value + gross),
        "{amp:?}, gross moment {gross:e}"
    );
    prop_assert!(amp.at_theta >= 0.0 && amp.at_theta < TAU / c.sliders as f64);
    // attained at its angle: one-sided where an acceleration steps, so a hair either side
    // (not at the angle itself: it may be a joint that a law with k-fold symmetry hands to
    // several sliders a few ulps apart, which the amplitude takes to coincide and a point
    // evaluation exactly there does not; the steepest fillet end moves |M| by 2e5 of itself
    // per radian)
    let e = 1e-10;
    let (x, y) = rocking_moment_at(&c.law, c.sliders, c.mass, c.omega, amp.at_theta);
    let (m_at, g_at, _) = moment(c, amp.at_theta);
    prop_assert!((x.hypot(y) - m_at).abs() <= 1e-12 * g_at);
    let (here, own) =
        [-e, e]
            .iter()
            .map(|d| moment(c, amp.at_theta + d))
            .fold(
                (0.0, 0.0),
                |b, (m, _, own)| if m > b.0 { (m, own) } else { b },
            );
    prop_assert!(
        (here - amp.value).abs() <= amp.gap + 1e-4 * amp.value + own,
        "|M| at {} rad is {here:e}, amplitude {amp:?}",
        amp.at_theta
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn rocking_amplitude_bounds_a_dense_series_and_is_attained(case in case_strategy()) {
        prop_assume!(case.is_some());
        check(&case.unwrap())?;
    }
}
