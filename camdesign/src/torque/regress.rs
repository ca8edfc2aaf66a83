//! Regression tests of the torque extremes on laws found by the property tests.

use super::*;
use crate::smooth::{MotionLaw, Smooth, SmoothSpan};
use crate::{Arc, Bend, Line};

/// Two jumps of filleted lines with 22 µm fillets: each fall (88.6° at the inner radius) ends
/// in a valley fillet where, with a 0.2 g slider at 8.1 rad/s, `|dτ/ds|` reaches 2e11 N·m/m:
/// one ulp of `s` there moves the −361 N·m of a slider by 1e-9 of itself. Both sliders enter
/// that fillet at the same angle.
fn steep_fillet_law() -> CamLaw {
    CamLaw::new(
        0.006,
        vec![
            Segment::Arc(Arc {
                cs: -2.0146006978637157e-6,
                ch: 2.178516891041636e-5,
                radius: 2.178516891041636e-5,
                s0: 0.0,
                s1: 1.9804360557209747e-6,
                bend: Bend::Concave,
            }),
            Segment::Line(Line {
                s0: 1.9804360557209747e-6,
                h0: 3.694441785078218e-7,
                s1: 0.016056601164895365,
                h1: 0.0029953089421172756,
            }),
            Segment::Arc(Arc {
                cs: 0.01606059620164895,
                ch: 0.002973893217385367,
                radius: 2.178516891041636e-5,
                s0: 0.016056601164895365,
                s1: 0.01608237482848513,
                bend: Bend::Convex,
            }),
            Segment::Line(Line {
                s0: 0.01608237482848513,
                h0: 0.0029744270690368222,
                s1: 0.016154764964189418,
                h1: 2.1251317258961127e-5,
            }),
            Segment::Arc(Arc {
                cs: 0.016176543591025598,
                ch: 2.178516891041636e-5,
                radius: 2.178516891041636e-5,
                s0: 0.016154764964189418,
                s1: 0.0161765435910256,
                bend: Bend::Concave,
            }),
            Segment::Line(Line {
                s0: 0.0161765435910256,
                h0: 0.0,
                s1: 0.018847541320840894,
                h1: 0.0,
            }),
            Segment::Arc(Arc {
                cs: 0.018847541320840894,
                ch: 2.178516891041636e-5,
                radius: 2.178516891041636e-5,
                s0: 0.018847541320840894,
                s1: 0.01885153635759448,
                bend: Bend::Concave,
            }),
            Segment::Line(Line {
                s0: 0.01885153635759448,
                h0: 3.694441785078218e-7,
                s1: 0.034906157086434124,
                h1: 0.0029953089421172756,
            }),
            Segment::Arc(Arc {
                cs: 0.03491015212318771,
                ch: 0.002973893217385367,
                radius: 2.178516891041636e-5,
                s0: 0.034906157086434124,
                s1: 0.03493193075002389,
                bend: Bend::Convex,
            }),
            Segment::Line(Line {
                s0: 0.03493193075002389,
                h0: 0.0029744270690368222,
                s1: 0.03500432088572818,
                h1: 2.125131725896115e-5,
            }),
            Segment::Arc(Arc {
                cs: 0.03502609951256436,
                ch: 2.1785168910416357e-5,
                radius: 2.178516891041636e-5,
                s0: 0.03500432088572818,
                s1: 0.03502609951256436,
                bend: Bend::Concave,
            }),
            Segment::Line(Line {
                s0: 0.03502609951256436,
                h0: 0.0,
                s1: 0.03769709724237966,
                h1: 0.0,
            }),
            Segment::Arc(Arc {
                cs: 0.03769709724237966,
                ch: 2.178516891041636e-5,
                radius: 2.178516891041636e-5,
                s0: 0.03769709724237966,
                s1: 0.03769911184307752,
                bend: Bend::Concave,
            }),
        ],
    )
    .expect("a valid law")
}

#[test]
fn extreme_at_a_steep_fillet_end_is_its_one_sided_value() {
    let law = steep_fillet_law();
    let loads = SliderLoads {
        mass: 0.0002,
        spring_rate: 1000.0,
        preload: 0.5,
        wall_friction: 0.0,
        guide_friction: 0.0,
        contact_friction: 0.0,
    };
    let omega = 8.099_009_004_047_424;
    let model = DriveModel::new(&law, 2, loads, 0.0, 0.0036).expect("no self-locking");
    let min = model.torque_extremes(omega).min;
    let motor = |t: f64| -> f64 {
        (0..2)
            .map(|i| {
                model
                    .slider_state(t - crate::slider_phase(i, 2), omega)
                    .torque
            })
            .sum()
    };
    // every double within 64 ulps of the angle: none beyond the proven bound, and the value
    // attained (the sliders both exactly at the fillet's start)
    let mut lowest = f64::INFINITY;
    let mut t = f64::from_bits(min.at_theta.to_bits() - 64);
    for _ in 0..=128 {
        lowest = lowest.min(motor(t));
        t = f64::from_bits(t.to_bits() + 1);
    }
    assert!(
        lowest >= min.value - min.gap,
        "{lowest} beyond {} − {}",
        min.value,
        min.gap
    );
    assert!(
        (lowest - min.value).abs() <= 1e-12 * min.value.abs(),
        "{lowest} vs {}",
        min.value
    );
    assert!(min.gap <= 3.01e-10 * min.value.abs());
}

/// A line rise and a 34 µm Poly345 fall of 3 mm: with a 0.2 g slider at 6.4 rad/s contact is
/// lost inside the fall, and the smallest balance (−5.1 N, inside the piece) was reported
/// 2e-10 N above the minimum a dense scan finds.
#[test]
fn smallest_balance_of_a_steep_smooth_fall_is_its_minimum() {
    let r = 0.008_359_829_018_297_767;
    let (a, b) = (0.052_492_174_069_982_56, 0.052_526_354_858_302_07);
    let fall = Smooth::new(a, 0.003, b, 0.0, MotionLaw::Poly345).expect("a valid piece");
    let law = CamLaw::new(
        r,
        vec![
            Segment::Line(Line::new(0.0, 0.0, a, 0.003)),
            Segment::Smooth(SmoothSpan::new(fall)),
        ],
    )
    .expect("a valid law");
    let loads = SliderLoads {
        mass: 0.0002,
        spring_rate: 1000.0,
        preload: 0.5,
        wall_friction: 0.0,
        guide_friction: 0.0,
        contact_friction: 0.0,
    };
    let omega = 6.363_990_517_177_53;
    let model = DriveModel::new(&law, 2, loads, 0.0, 0.005).expect("no self-locking");
    let sep = model.separation(omega);
    let n = 400_000;
    let lowest = (0..=n)
        .map(|k| {
            let s = a + (b - a) * k as f64 / n as f64;
            model.slider_state(s / r, omega).balance
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        sep.min_margin <= lowest + 1e-12 * lowest.abs(),
        "{} above the scanned {lowest}",
        sep.min_margin
    );
    let at = model.slider_state(sep.at_theta, omega).balance;
    assert!((at - sep.min_margin).abs() <= 1e-12 * lowest.abs());
}
