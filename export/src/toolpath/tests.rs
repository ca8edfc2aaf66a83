//! Tests of the machining table and of the deviation at other radii.

use super::deviation::deviation_at;
use super::*;
use camdesign::{OscarParams, Segment, oscar, polyline};

const RP: f64 = 0.010;

fn blended(blend: f64) -> CamLaw {
    oscar(RP, &OscarParams::paper(1, blend)).unwrap()
}

/// The exact sagitta of every step, brute force: the largest distance from points of the
/// chord to the path and from points of the path to the chord.
fn sampled_deviation(t: &Table) -> f64 {
    let rp = t.path().pitch_radius();
    let mut worst: f64 = 0.0;
    for w in t.rows().windows(2) {
        let (a, b) = (w[0], w[1]);
        let (x0, x1) = (a.theta * rp, b.theta * rp);
        let (dx, dz) = (x1 - x0, b.axial - a.axial);
        let len2 = dx * dx + dz * dz;
        for j in 0..=40 {
            let u = j as f64 / 40.0;
            let th = a.theta + u * (b.theta - a.theta);
            // path point to chord
            let (px, pz) = (th * rp, t.path().h(th.min(TAU - 1e-15)));
            let v = (((px - x0) * dx + (pz - a.axial) * dz) / len2).clamp(0.0, 1.0);
            let d = (px - x0 - v * dx).hypot(pz - a.axial - v * dz);
            worst = worst.max(d);
            // chord point to path
            let (cx, cz) = (x0 + u * dx, a.axial + u * dz);
            worst = worst.max(crate::plane::distance_to_law(t.path(), 1.0, cx, cz));
        }
    }
    worst
}

#[test]
fn machining_table_rows_follow_the_offset_path() {
    let surface = blended(0.0002).surface(0.0002).unwrap();
    let d = 0.00012;
    let t = machining_table(&surface, d, 1e-6, 10f64.to_radians()).unwrap();
    let rows = t.rows();
    assert_eq!(rows[0].theta, 0.0);
    assert_eq!(rows[rows.len() - 1].theta, TAU);
    assert_eq!(rows[0].axial, rows[rows.len() - 1].axial);
    assert!(rows.windows(2).all(|w| w[1].theta > w[0].theta));
    assert!(
        rows.windows(2)
            .all(|w| w[1].theta - w[0].theta <= 10f64.to_radians() + 1e-15)
    );
    // every segment end of the path is a row
    for g in t.path().segments() {
        let th = g.start() / RP;
        assert!(rows.iter().any(|r| r.theta == th), "no row at {th}");
    }
    // few rows on the lines, many on the arcs: the 300° rise takes 30 steps of 10°
    let on_lines = rows
        .windows(2)
        .filter(|w| {
            let mid = 0.5 * (w[0].theta + w[1].theta) * RP;
            matches!(
                t.path()
                    .segments()
                    .iter()
                    .find(|g| g.start() <= mid && mid <= g.end()),
                Some(Segment::Line(_))
            )
        })
        .count();
    assert!(on_lines < 50, "{on_lines} steps on lines of {}", rows.len());
    // every arc takes at least ⌈span / δ⌉ steps, δ = 2 acos(1 − ¾ tol / R)
    let arc_steps: usize = t
        .path()
        .segments()
        .iter()
        .filter_map(|g| match g {
            Segment::Arc(a) => {
                let (lo, hi) = crate::plane::arc_span(a);
                Some(((hi - lo) / (2.0 * (1.0 - 0.75e-6 / a.radius).acos())).ceil() as usize)
            }
            Segment::Line(_) | Segment::Smooth(_) => None,
        })
        .sum();
    assert!(arc_steps > 4);
    assert!(
        rows.len() - 1 - on_lines >= arc_steps,
        "{} rows",
        rows.len()
    );
    // in the dwell the tool centre is d above the surface
    let dwell = surface
        .segments()
        .iter()
        .filter(|g| matches!(g, Segment::Line(l) if l.slope() == 0.0))
        .max_by(|a, b| a.length().total_cmp(&b.length()))
        .unwrap();
    let th = 0.5 * (dwell.start() + dwell.end()) / RP;
    assert!((t.path().h(th) - (surface.h(th) + d)).abs() < 1e-15);
    let csv = t.to_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("theta_deg,axial_mm"));
    assert_eq!(
        lines.next(),
        Some(format!("0.000000,{:.6}", rows[0].axial * 1e3).as_str())
    );
    assert_eq!(csv.lines().count(), rows.len() + 1);
    assert!(csv.ends_with(&format!("360.000000,{:.6}\n", rows[0].axial * 1e3)));
    // the proven deviation bounds the sampled one, is nearly reached, and meets the budget
    let sampled = sampled_deviation(&t);
    let e = t.deviation();
    assert!(
        e >= sampled - 1e-15 && e < 1.01 * sampled + 1e-12,
        "{e} vs {sampled}"
    );
    assert!(e <= (1.0 - ROUNDING_BUDGET) * 1e-6);
    assert!(t.interpolation_error() >= e * 0.999);
    // a finer tolerance takes more rows and keeps to it
    let fine = machining_table(&surface, d, 1e-7, 10f64.to_radians()).unwrap();
    assert!(fine.rows().len() > rows.len());
    assert!(sampled_deviation(&fine) <= 0.75e-7);
}

#[test]
fn machining_table_rejects_tools_that_do_not_fit() {
    let surface = blended(0.0002);
    let table = |d: f64, tol: f64, step: f64| machining_table(&surface, d, tol, step);
    let e = table(0.0003, 1e-6, 0.01).unwrap_err();
    assert!(e.to_string().contains("does not fit the valley"), "{e}");
    assert!(table(0.0001, 1e-6, 0.0).is_err());
    assert!(table(0.0001, 1e-6, f64::NAN).is_err());
    assert!(table(0.0001, f64::NAN, 0.01).is_err());
    assert!(table(0.0001, 1e-9, 0.01).is_err());
    assert!(table(0.0001, 1.0, 0.01).is_err());
    // the step is shown in degrees, not radians
    let e = table(0.0001, 1e-6, 0.0005f64.to_radians()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "table step = 0.0005°: must be an angle from 0.001° to 360°"
    );
    // a slot narrower than the tool: the local offset is fine, the clearance check is not
    let slot = polyline(
        RP,
        &[(0.0, 0.003), (1.0, 0.003), (1.0002, 0.0), (1.0004, 0.003)],
        &[0.0, 0.0, 0.0, 0.0],
    )
    .unwrap();
    let e = machining_table(&slot, 0.0002, 1e-6, 0.01).map(|t| t.rows().len());
    assert!(
        matches!(e, Err(ExportError::Gouge { .. }) | Err(ExportError::Law(_))),
        "{e:?}"
    );
}

#[test]
fn rounding_error_closed_form() {
    // 0.5e-5° at 10 mm and 0.5e-5 mm
    let want = (0.5e-5 * 0.01 * std::f64::consts::PI / 180.0).hypot(0.5e-8);
    assert!((rounding_error(0.01, 5, 5) - want).abs() < 1e-20);
}

#[test]
fn line_deviation_closed_form_matches_geometry_mid_flank() {
    // a sharp sawtooth: the middle of its fall is far from every corner
    let law = polyline(RP, &[(0.0, 0.0), (5.0, 0.01)], &[0.0, 0.0]).unwrap();
    let d = 0.0002;
    let path = law.offset_up(d).unwrap();
    let fall = law
        .segments()
        .iter()
        .find_map(|g| match g {
            Segment::Line(l) if l.slope() < 0.0 => Some(*l),
            _ => None,
        })
        .unwrap();
    let s = 0.5 * (fall.s0 + fall.s1);
    for k in [0.6, 0.9, 1.0, 1.1, 1.4] {
        let got = deviation_at(&path, d, k, s, fall.h(s));
        let want = line_deviation(fall.slope(), d, k);
        assert!((got - want).abs() < 1e-12, "k = {k}: {got} vs {want}");
    }
    assert!(line_deviation(1.87, d, 0.9) < 0.0);
    assert!(line_deviation(1.87, d, 1.1) > 0.0);
    assert_eq!(line_deviation(0.0, d, 0.5), 0.0);
    // towards a vertical flank: d (k − 1)
    assert!((line_deviation(1e6, d, 0.8) - d * (0.8 - 1.0)).abs() < 1e-12);
}

#[test]
fn offset_deviation_at_contact_radii_of_the_paper_cam() {
    let law = blended(0.0005);
    let surface = law.surface(0.0001).unwrap();
    let d = 0.00012;
    let [inner, outer] = contact_deviation(&surface, d, 0.009, 0.011).unwrap();
    // inside the pitch radius the tool gouges the steep fall, outside it leaves material
    let fall = 0.010 / (TAU * RP * 0.085);
    assert!(
        inner.gouge >= -line_deviation(fall, d, 0.9) * 0.999,
        "{inner:?}"
    );
    assert!(inner.gouge < d * 0.1 + 1e-9, "{inner:?}");
    assert!(
        outer.excess >= line_deviation(fall, d, 1.1) * 0.999,
        "{outer:?}"
    );
    assert!(outer.excess < d * 0.1 + 1e-9, "{outer:?}");
    // the worst gouge at r_in is on the fall (the rise is ~10°, the dwell flat)
    let th = inner.gouge_theta.to_degrees();
    assert!(th > 300.0 && th < 360.0, "{th}");
    let at_pitch = offset_deviation(&surface, d, RP).unwrap();
    assert!(
        at_pitch.gouge < 1e-15 && at_pitch.excess < 1e-15,
        "{at_pitch:?}"
    );
    let none = offset_deviation(&surface, 0.0, 0.009).unwrap();
    assert_eq!((none.gouge, none.excess), (0.0, 0.0));
}
