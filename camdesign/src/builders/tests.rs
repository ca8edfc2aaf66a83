use super::*;
use crate::LiftCurve;
use crate::error::Parameter;
use crate::smooth::RADIUS_REL_TOLERANCE;
use approx::assert_relative_eq;

const R: f64 = 0.010;

#[test]
fn polyline_sharp_triangle_exact() {
    let law = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.0, 0.0]).unwrap();
    assert_eq!(law.segments().len(), 2);
    assert_relative_eq!(law.h(1.5), 0.005, epsilon = 1e-15);
    assert_relative_eq!(law.dh_dtheta(1.0), 0.01 / 3.0, epsilon = 1e-15);
}

#[test]
fn polyline_fillet_is_tangent_with_right_radius() {
    let law = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.002, 0.001]).unwrap();
    // corner 0 is split across θ = 0: arc, line, arc, line, arc
    assert_eq!(law.segments().len(), 5);
    let mut arcs = 0;
    for g in law.segments() {
        if let Segment::Arc(a) = g {
            arcs += 1;
            // the centre is at distance R from both adjacent lines
            assert!(a.radius == 0.002 || a.radius == 0.001);
        }
    }
    assert_eq!(arcs, 3);
    assert!(law.corners().is_empty(), "every corner filleted");
    // the crest arc apex lies below the sharp corner
    let (_, hi) = law.lift_range();
    assert!(hi < 0.01 && hi > 0.0099);
}

#[test]
fn polyline_fillet_centre_distance_to_lines() {
    // one corner at (θ=3, h=10 mm); line from origin and line to (2π·R, 0)
    let law = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.0, 0.002]).unwrap();
    let a = law
        .segments()
        .iter()
        .find_map(|g| {
            if let Segment::Arc(a) = g {
                Some(*a)
            } else {
                None
            }
        })
        .unwrap();
    let dist = |s0: f64, h0: f64, s1: f64, h1: f64| {
        let (ds, dh) = (s1 - s0, h1 - h0);
        ((a.cs - s0) * dh - (a.ch - h0) * ds).abs() / ds.hypot(dh)
    };
    assert_relative_eq!(dist(0.0, 0.0, 3.0 * R, 0.01), 0.002, epsilon = 1e-15);
    assert_relative_eq!(dist(3.0 * R, 0.01, TAU * R, 0.0), 0.002, epsilon = 1e-15);
    assert_eq!(a.bend, Bend::Convex);
}

#[test]
fn polyline_fillet_too_large_names_corners() {
    let err = polyline(
        R,
        &[(0.0, 0.0), (0.1, 0.001), (3.0, 0.01)],
        &[0.0, 0.05, 0.05],
    )
    .unwrap_err();
    match err {
        LawError::FilletTooLarge {
            first,
            second,
            over_mm,
            first_fit_mm,
            ..
        } => {
            assert_eq!((first, second), (0, 1));
            assert!(over_mm > 0.0);
            assert!(first_fit_mm == 0.0);
        }
        e => panic!("wrong error {e}"),
    }
    // the suggested radii fit
    if let Err(LawError::FilletTooLarge {
        first_fit_mm,
        second_fit_mm,
        ..
    }) = polyline(
        R,
        &[(0.0, 0.0), (2.0, 0.01), (2.1, 0.0)],
        &[0.0, 0.01, 0.01],
    ) {
        let ok = polyline(
            R,
            &[(0.0, 0.0), (2.0, 0.01), (2.1, 0.0)],
            &[
                0.0,
                first_fit_mm * 1e-3 * 0.999,
                second_fit_mm * 1e-3 * 0.999,
            ],
        );
        assert!(ok.is_ok(), "{ok:?}");
    } else {
        panic!("expected a fillet error");
    }
}

#[test]
fn polyline_rejects_bad_corners() {
    assert!(matches!(
        polyline(R, &[(0.1, 0.0), (1.0, 0.01)], &[0.0; 2]),
        Err(LawError::BadCorner { corner: 0, .. })
    ));
    assert!(matches!(
        polyline(R, &[(0.0, 0.0), (0.0, 0.01)], &[0.0; 2]),
        Err(LawError::BadCorner { corner: 1, .. })
    ));
    assert!(matches!(
        polyline(R, &[(0.0, 0.0), (7.0, 0.01)], &[0.0; 2]),
        Err(LawError::BadCorner { corner: 1, .. })
    ));
    assert!(matches!(
        polyline(R, &[(0.0, 0.0), (1.0, -0.01)], &[0.0; 2]),
        Err(LawError::BadCorner { corner: 1, .. })
    ));
    assert!(matches!(
        polyline(R, &[(0.0, 0.0)], &[0.0]),
        Err(LawError::BadCorner { .. })
    ));
    assert!(matches!(
        polyline(R, &[(0.0, 0.0), (1.0, 0.01)], &[0.0]),
        Err(LawError::InvalidInput { .. })
    ));
    assert!(matches!(
        polyline(R, &[(0.0, 0.0), (1.0, 0.01)], &[0.0, -1.0]),
        Err(LawError::BadCorner { corner: 1, .. })
    ));
}

/// Issue 10.6: corners one ulp apart were "0.000000° follows 0.000000°".
#[test]
fn polyline_close_corners_show_their_difference() {
    let t = 0.5_f64;
    let next = f64::from_bits(t.to_bits() + 1);
    let e = polyline(R, &[(0.0, 0.0), (next, 0.01), (t, 0.0)], &[0.0; 3]).unwrap_err();
    let msg = e.to_string();
    let (a, b) = (all_digits(next.to_degrees()), all_digits(t.to_degrees()));
    assert_ne!(a, b);
    assert!(msg.contains(&a) && msg.contains(&b), "{msg}");
    let e = polyline(R, &[(0.0, 0.0), (t, 0.01), (t, 0.0)], &[0.0; 3]).unwrap_err();
    assert!(e.to_string().contains("coincides with corner 1"), "{e}");
}

fn fraction_error(p: &OscarParams) -> Option<Parameter> {
    match oscar(R, p) {
        Err(LawError::BadParameter { parameter, .. }) => Some(parameter),
        Ok(_) => None,
        Err(e) => panic!("{p:?}: not a parameter error: {e}"),
    }
}

/// Issue 10.6: fractions too small for distinct corners gave messages about corners
/// (θ = 360°) or joints (a lift jump of 10 mm) that the user never wrote.
#[test]
fn oscar_refuses_fractions_below_the_geometry_tolerance() {
    let least = OscarParams::min_fraction(R);
    for k in [1u32, 2, 7, 360] {
        let per = 1.0 / k as f64;
        let ok = OscarParams {
            advance_fraction: 0.3 * per,
            dwell_fraction: 0.0,
            ..OscarParams::paper(k, 0.0)
        };
        for w in [1e-300, 1e-20, 1e-17, 1e-12, 0.9 * least] {
            let p = OscarParams {
                dwell_fraction: w,
                ..ok
            };
            assert_eq!(
                fraction_error(&p),
                Some(Parameter::DwellFraction),
                "k {k}, w {w:e}"
            );
        }
        for a in [
            1e-300,
            1e-17,
            1e-12,
            0.9 * least,
            per - 1e-14,
            per - 0.9 * least,
        ] {
            let p = OscarParams {
                advance_fraction: a,
                ..ok
            };
            assert_eq!(
                fraction_error(&p),
                Some(Parameter::AdvanceFraction),
                "k {k}, a {a:e}"
            );
        }
        // a dwell that leaves no room for the rise names the dwell
        let p = OscarParams {
            dwell_fraction: per - 0.3 * per - 0.5 * least,
            ..ok
        };
        assert_eq!(fraction_error(&p), Some(Parameter::DwellFraction), "k {k}");
        // the least fraction shown in the message passes
        let shown = least * (1.0 + 1e-5);
        for p in [
            OscarParams {
                advance_fraction: shown,
                ..ok
            },
            OscarParams {
                dwell_fraction: shown,
                ..ok
            },
            OscarParams {
                advance_fraction: per - shown,
                ..ok
            },
        ] {
            assert_eq!(fraction_error(&p), None, "{p:?}");
        }
    }
    let e = oscar(
        R,
        &OscarParams {
            advance_fraction: 1e-12,
            ..OscarParams::paper(1, 0.0)
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("advance fraction = 1e-12: the fall of a jump spans")
            && e.contains("must be at least 1.59157e-8"),
        "{e}"
    );
}

#[test]
fn oscar_sharp_law_matches_definition() {
    let p = OscarParams {
        jumps: 2,
        stroke: 0.01,
        advance_fraction: 0.085,
        dwell_fraction: 0.01,
        blend: 0.0,
        rise_law: crate::MotionLaw::Line,
        fall_law: crate::MotionLaw::Line,
    };
    let law = oscar(R, &p).unwrap();
    assert_eq!(law.segments().len(), 6);
    let d = law.duty();
    assert_relative_eq!(d.retract, 2.0 * (0.5 - 0.085 - 0.01), epsilon = 1e-12);
    assert_relative_eq!(d.advance, 0.17, epsilon = 1e-12);
    assert_relative_eq!(d.dwell, 0.02, epsilon = 1e-12);
    assert_relative_eq!(law.stroke(), 0.01, epsilon = 1e-15);
    // the top of the first rise
    assert_relative_eq!(law.h(TAU * (0.5 - 0.095)), 0.01, epsilon = 1e-15);
    // w = 0 drops the closing corner
    let p0 = OscarParams {
        dwell_fraction: 0.0,
        ..p
    };
    assert_eq!(p0.corners().len(), 4);
    assert_eq!(oscar(R, &p0).unwrap().segments().len(), 4);
}

#[test]
fn oscar_blended_law_is_tangent_everywhere() {
    let p = OscarParams::paper(3, 0.0002);
    let law = oscar(R, &p).unwrap();
    assert!(law.corners().is_empty());
    for w in law.segments().windows(2) {
        assert_relative_eq!(w[0].end(), w[1].start(), epsilon = 1e-12);
        assert_relative_eq!(w[0].h_end(), w[1].h_start(), epsilon = 1e-12);
        assert_relative_eq!(
            w[0].dh(w[0].end()).atan(),
            w[1].dh(w[1].start()).atan(),
            epsilon = 1e-9
        );
    }
}

#[test]
fn oscar_small_fillets_on_steep_falls_are_tangent() {
    // slopes of ~160 with a 1 µm fillet: the arc ends' round-off is allowed for
    for (k, a) in [(1u32, 0.002), (360, 0.001)] {
        let p = OscarParams {
            jumps: k,
            stroke: 0.01,
            advance_fraction: a,
            dwell_fraction: 0.0,
            blend: 1e-6,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        };
        let law = oscar(R, &p).unwrap_or_else(|e| panic!("k = {k}: {e}"));
        assert!(law.corners().is_empty());
    }
}

#[test]
fn polyline_with_line_laws_is_polyline() {
    let c = [(0.0, 0.0), (2.0, 0.01), (3.0, 0.002)];
    let f = [0.001, 0.002, 0.0005];
    assert_eq!(
        polyline_with_laws(R, &c, &f, &[MotionLaw::Line; 3]).unwrap(),
        polyline(R, &c, &f).unwrap()
    );
    assert!(matches!(
        polyline_with_laws(R, &c, &f, &[MotionLaw::Line; 2]),
        Err(LawError::InvalidInput { .. })
    ));
}

#[test]
fn polyline_smooth_pieces_run_corner_to_corner() {
    // smooth rise, dwell, smooth fall, dwell: every corner tangent, fillets ignored
    let c = [(0.0, 0.0), (2.0, 0.01), (3.0, 0.01), (4.0, 0.0)];
    let laws = [
        MotionLaw::Poly345,
        MotionLaw::Line,
        MotionLaw::Cycloidal,
        MotionLaw::Line,
    ];
    let law = polyline_with_laws(R, &c, &[0.001; 4], &laws).unwrap();
    assert!(law.corners().is_empty());
    assert_eq!(law.segments().len(), 4);
    let d = law.duty();
    assert_relative_eq!(d.retract, 2.0 / TAU, epsilon = 1e-15);
    assert_relative_eq!(d.advance, 1.0 / TAU, epsilon = 1e-15);
    // steepest fall c_v Δh / Δs, rise likewise
    assert_relative_eq!(
        law.max_fall_angle(R).tan(),
        2.0 * 0.01 / R,
        max_relative = 1e-14
    );
    assert_relative_eq!(
        law.max_rise_angle(R).tan(),
        1.875 * 0.01 / (2.0 * R),
        max_relative = 1e-14
    );
    assert_relative_eq!(law.h(1.0), 0.005, epsilon = 1e-15);
}

#[test]
fn polyline_slope_corner_next_to_a_smooth_piece() {
    // smooth rise into a sloped line fall: a sharp crest corner at corner 1, a sharp
    // valley at corner 0 (the fall line meets the rise's flat start)
    let c = [(0.0, 0.0), (4.0, 0.01)];
    let laws = [MotionLaw::Cycloidal, MotionLaw::Line];
    let law = polyline_with_laws(R, &c, &[0.0; 2], &laws).unwrap();
    assert_eq!(law.corners().len(), 2);
    assert!(law.corners()[1].is_convex());
    assert_eq!(law.corners()[1].slope_in, 0.0);
    // below the fillet threshold is sharp
    assert_eq!(
        polyline_with_laws(R, &c, &[1e-7, 1e-7], &laws)
            .unwrap()
            .corners()
            .len(),
        2
    );
    // the exact fillets: tangent to the line and the curve, at their radius from both
    for f in [[0.0, 0.001], [0.0005, 0.002], [0.003, 0.0002]] {
        let law = polyline_with_laws(R, &c, &f, &laws).unwrap();
        assert_eq!(law.corners().len(), usize::from(f[0] == 0.0));
        let rise = Smooth::new(0.0, 0.0, 4.0 * R, 0.01, MotionLaw::Cycloidal).unwrap();
        let fall = Line::new(4.0 * R, 0.01, TAU * R, 0.0);
        for g in law.segments() {
            let Segment::Arc(a) = g else { continue };
            assert!(a.radius == f[0] || a.radius == f[1]);
            // the centre of the fillet split at θ = 0 may lie a period on: both copies
            let (ns, nh) = fall.down_normal();
            let to_line = [0.0, -TAU * R]
                .map(|w| {
                    let l = fall.shifted(w);
                    ((l.s0 - a.cs) * ns + (l.h0 - a.ch) * nh).abs()
                })
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            assert_relative_eq!(to_line, a.radius, max_relative = 1e-9);
            let to_curve = (0..=200_000)
                .map(|k| 4.0 * R * k as f64 / 200_000.0)
                .flat_map(|s| [0.0, TAU * R].map(|w| (s + w - a.cs).hypot(rise.h(s) - a.ch)))
                .fold(f64::INFINITY, f64::min);
            assert_relative_eq!(to_curve, a.radius, max_relative = 1e-6);
        }
        // the rise keeps its closed form on its clip
        let span = law
            .segments()
            .iter()
            .find_map(|g| match g {
                Segment::Smooth(p) => Some(*p),
                _ => None,
            })
            .unwrap();
        assert_eq!(span.piece, rise);
        assert!(span.s0 >= 0.0 && span.s1 < 4.0 * R);
    }
    // larger than the curve allows at the crest: refused naming the corner
    let rmin = Smooth::new(0.0, 0.0, 4.0 * R, 0.01, MotionLaw::Cycloidal)
        .unwrap()
        .min_radius(RADIUS_REL_TOLERANCE)
        .lower;
    let e = polyline_with_laws(R, &c, &[0.0, 1.1 * rmin], &laws).unwrap_err();
    assert!(matches!(e, LawError::BadCorner { corner: 1, .. }), "{e}");
    assert!(e.to_string().contains("cycloidal piece 0"), "{e}");
}

#[test]
fn oscar_smooth_rise_and_fall() {
    for (rise, fall) in [
        (MotionLaw::Cycloidal, MotionLaw::Cycloidal),
        (MotionLaw::Poly4567, MotionLaw::ModifiedSine),
        (MotionLaw::ModifiedTrapezoid, MotionLaw::Harmonic),
    ] {
        for w in [0.0, 0.02] {
            let p = OscarParams {
                rise_law: rise,
                fall_law: fall,
                dwell_fraction: w,
                ..OscarParams::paper(2, 0.0)
            };
            let law = oscar(R, &p).unwrap();
            assert!(law.corners().is_empty(), "{rise} {fall} {w}");
            let d = law.duty();
            assert_relative_eq!(d.advance, 2.0 * 0.085, epsilon = 1e-14);
            assert_relative_eq!(d.dwell, 2.0 * w, epsilon = 1e-14);
            let (sr, sf) = p.steepest_slopes(R);
            assert_relative_eq!(law.max_fall_angle(R).tan(), sf, max_relative = 1e-14);
            assert_relative_eq!(law.max_rise_angle(R).tan(), sr, max_relative = 1e-14);
            assert_relative_eq!(
                sf,
                fall.peak_velocity() * 0.01 / (TAU * R * 0.085),
                max_relative = 1e-15
            );
            // blend bounds the smallest radius of curvature
            let rmin = law.radii().min_convex.unwrap();
            let fine = OscarParams {
                blend: 0.99 * rmin,
                ..p
            };
            assert_eq!(oscar(R, &fine).unwrap(), law);
            let coarse = OscarParams {
                blend: 1.01 * rmin,
                ..p
            };
            assert!(matches!(
                oscar(R, &coarse),
                Err(LawError::BadParameter { .. })
            ));
        }
    }
    // a smooth rise meeting a line fall: sharp, or filleted exactly
    let p = OscarParams {
        rise_law: MotionLaw::Cycloidal,
        ..OscarParams::paper(1, 0.0)
    };
    assert_eq!(oscar(R, &p).unwrap().corners().len(), 2);
    let blended = oscar(R, &OscarParams { blend: 2e-4, ..p }).unwrap();
    assert!(blended.corners().is_empty());
    assert_eq!(blended.radii().min_convex, Some(2e-4));
    // the fillets' falling parts lengthen the advance a little, as with lines
    let adv = blended.duty().advance;
    assert!(adv > 0.085 && adv < 0.09, "{adv}");
}

#[test]
fn oscar_rejects_out_of_range() {
    let ok = OscarParams {
        jumps: 1,
        stroke: 0.01,
        advance_fraction: 0.085,
        dwell_fraction: 0.0,
        blend: 0.0,
        rise_law: crate::MotionLaw::Line,
        fall_law: crate::MotionLaw::Line,
    };
    assert!(oscar(R, &OscarParams { jumps: 0, ..ok }).is_err());
    assert!(
        oscar(
            R,
            &OscarParams {
                advance_fraction: 1.2,
                ..ok
            }
        )
        .is_err()
    );
    assert!(
        oscar(
            R,
            &OscarParams {
                advance_fraction: 0.0,
                ..ok
            }
        )
        .is_err()
    );
    assert!(
        oscar(
            R,
            &OscarParams {
                dwell_fraction: 0.95,
                ..ok
            }
        )
        .is_err()
    );
    assert!(oscar(R, &OscarParams { stroke: -1.0, ..ok }).is_err());
    assert!(
        oscar(
            R,
            &OscarParams {
                blend: f64::NAN,
                ..ok
            }
        )
        .is_err()
    );
    assert!(matches!(
        oscar(R, &OscarParams { blend: 0.5, ..ok }),
        Err(LawError::FilletTooLarge { .. })
    ));
}
