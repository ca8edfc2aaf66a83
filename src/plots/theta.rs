//! The plots over the cam angle θ: kinematics, slope angles, thrust, motor torque.

use std::f64::consts::TAU;

use anyhow::bail;
use camdesign::{CamLaw, DriveModel, MotorTorque};
use capsule::IdealThrust;
use plotters::prelude::*;

use super::*;

/// Lift (mm), velocity (mm/s), acceleration (m/s²) and jerk (m/s³, or km/s³ from 10⁴ m/s³) of one slider over a
/// revolution at constant cam speed `omega` (rad/s), in four stacked panels (one series each,
/// no legend), sampled (smooth motion-law pieces densely, so their continuous acceleration and
/// jerk are drawn as curves). Sharp corners show as vertical jumps of the velocity; the
/// impulses of the acceleration at a sharp corner, and of the jerk where the acceleration
/// jumps (a line meeting an arc, a harmonic piece meeting a dwell), are outside the model and
/// not drawn — the panels say so. Where the acceleration is continuous its panel gives the
/// exact peak.
pub fn kinematics_svg(law: &CamLaw, omega: f64) -> anyhow::Result<String> {
    let angles = law_angles(law);
    let ks: Vec<(f64, camdesign::Kinematics)> = angles
        .iter()
        .map(|&t| (t.to_degrees(), law.kinematics(t, omega)))
        .collect();
    let pick = |f: fn(&camdesign::Kinematics) -> f64| -> Vec<(f64, f64)> {
        decimate(
            clean(ks.iter().map(|(d, k)| (*d, f(k)))),
            MAX_POINTS_PER_SERIES,
        )
    };
    let corners = law.corners().len();
    let peaks = crate::pipeline::analyze::kinematic_peaks(law, omega);
    let notes = [
        None,
        (corners > 0).then(|| format!("jumps at the {corners} sharp corner(s)")),
        if corners > 0 {
            Some(format!(
                "impulses at the {corners} sharp corner(s) not drawn"
            ))
        } else {
            peaks
                .acceleration
                .map(|a| format!("continuous, peak {} m/s² (exact)", num(a)))
        },
        (!peaks.continuous).then(|| "impulses where the acceleration jumps not drawn".to_string()),
    ];
    // a jerk of hundreds of thousands of m/s³ reads in km/s³, so its tick labels stay short
    // and clear of the axis name
    let jerk = pick(|k| k.jerk);
    let big = jerk.iter().any(|p| p.1.abs() >= 1e4);
    let (jerk_desc, jerk) = if big {
        (
            "jerk (km/s³)",
            jerk.into_iter().map(|(t, j)| (t, j * 1e-3)).collect(),
        )
    } else {
        ("jerk (m/s³)", jerk)
    };
    let panels = [
        ("lift h (mm)", pick(|k| k.displacement * 1e3)),
        ("velocity (mm/s)", pick(|k| k.velocity * 1e3)),
        ("acceleration (m/s²)", pick(|k| k.acceleration)),
        (jerk_desc, jerk),
    ];
    let title = format!(
        "Slider kinematics at {} rpm (ω = {} rad/s)",
        num(omega * 60.0 / TAU),
        num(omega)
    );
    render((900, 1100), &title, |area| {
        let areas = area.split_evenly((4, 1));
        for ((sub, (desc, pts)), note) in areas.iter().zip(panels).zip(notes) {
            let y = span(pts.iter().map(|p| p.1), 0.0);
            let mut chart = theta_chart(sub, note.as_deref(), y)?;
            theta_mesh(&mut chart, desc)?;
            chart.draw_series(LineSeries::new(pts, PALETTE[0].stroke_width(2)))?;
        }
        Ok(())
    })
}

/// Slope (reversal) angle `β = atan((dh/dθ)/r)` in degrees over a revolution at the contact
/// radii `[r_in, r_p, r_out]` (m), one series per distinct radius (equal radii are drawn once
/// with a merged label), and the limits `(rise_deg, fall_deg)` when given, as horizontal lines
/// at `+rise_deg` (the rise is positive) and `−fall_deg`. The legend lists every series.
pub fn slope_svg(
    law: &CamLaw,
    radii: [f64; 3],
    limits: Option<(f64, f64)>,
) -> anyhow::Result<String> {
    for r in radii {
        if !(r.is_finite() && r > 0.0) {
            bail!("slope plot: contact radius {r} m must be a finite length above 0");
        }
    }
    let names = ["inner", "pitch", "outer"];
    let mut distinct: Vec<(f64, Vec<&str>)> = Vec::new();
    for (r, name) in radii.iter().zip(names) {
        match distinct
            .iter_mut()
            .find(|(q, _)| (q - r).abs() <= 1e-12 * r)
        {
            Some((_, v)) => v.push(name),
            None => distinct.push((*r, vec![name])),
        }
    }
    let angles = law_angles(law);
    let series: Vec<(String, Vec<(f64, f64)>)> = distinct
        .iter()
        .map(|(r, names)| {
            let label = format!("{} r = {} mm", names.join(" = "), num(r * 1e3));
            let pts = angles
                .iter()
                .map(|&t| (t.to_degrees(), law.slope_angle(t, *r).to_degrees()));
            (label, decimate(clean(pts), MAX_POINTS_PER_SERIES))
        })
        .collect();
    let limit_lines: Vec<(String, f64)> = match limits {
        Some((rise, fall)) => vec![
            (format!("rise limit +{}°", num(rise)), rise),
            (format!("fall limit −{}°", num(fall)), -fall),
        ],
        None => Vec::new(),
    };
    let height = 520;
    let entries = series.len() + limit_lines.len();
    let y = span(
        series
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.1))
            .chain(limit_lines.iter().map(|l| l.1)),
        legend_headroom(entries, height),
    );
    render(
        (900, height),
        "Slope angle β = atan(h′(θ) / r)",
        |area| {
            let mut chart = theta_chart(area, None, y)?;
            theta_mesh(&mut chart, "slope angle β (°)")?;
            for (i, (label, pts)) in series.into_iter().enumerate() {
                labelled_line(&mut chart, pts, PALETTE[i], 2, &label)?;
            }
            for (i, (label, v)) in limit_lines.iter().enumerate() {
                let c = PALETTE[3 + i];
                labelled_line(&mut chart, vec![(0.0, *v), (360.0, *v)], c, 1, label)?;
            }
            legend(&mut chart)
        },
    )
}

// ---------------------------------------------------------------------------------------
// thrust and torque

/// Capsule thrust over a revolution: top panel, the ideal thrust as its exact step function
/// (drawn from the steps, not sampled), its exact mean as a horizontal line, and each
/// `traces` entry (viscoelastic runs; pass `&[]` for none, or leave out a run that did not
/// converge); bottom panel, the numbers of retracting and advancing sliders `n_ret`, `n_adv`
/// as step lines. Both panels have a legend: `3 + traces.len()` series on top, 2 below.
pub fn thrust_svg(ideal: &IdealThrust, traces: &[Trace<'_>]) -> anyhow::Result<String> {
    let steps = ideal.steps();
    let ideal_pts = decimate(
        step_points(steps.iter().map(|s| (s.start, s.end, s.thrust))),
        MAX_POINTS_PER_SERIES,
    );
    let ret_pts = decimate(
        step_points(steps.iter().map(|s| (s.start, s.end, s.retracting as f64))),
        MAX_POINTS_PER_SERIES,
    );
    let adv_pts = decimate(
        step_points(steps.iter().map(|s| (s.start, s.end, s.advancing as f64))),
        MAX_POINTS_PER_SERIES,
    );
    let trace_pts: Vec<(String, Vec<(f64, f64)>)> = traces
        .iter()
        .map(|t| {
            let pts = t
                .theta
                .iter()
                .zip(t.values)
                .map(|(th, v)| (th.to_degrees(), *v));
            (
                t.label.to_string(),
                decimate(clean(pts), MAX_POINTS_PER_SERIES),
            )
        })
        .collect();
    let top_h = 440;
    let top_y = span(
        ideal_pts
            .iter()
            .map(|p| p.1)
            .chain([ideal.mean])
            .chain(trace_pts.iter().flat_map(|(_, p)| p.iter().map(|q| q.1))),
        legend_headroom(2 + trace_pts.len(), top_h),
    );
    let counts = ret_pts.iter().chain(&adv_pts).map(|p| p.1);
    let (c_lo, c_hi) = counts.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (c_lo, c_hi) = if c_lo <= c_hi {
        (c_lo, c_hi)
    } else {
        (0.0, 1.0)
    };
    let bottom_h = 300;
    let c_span = (c_hi - c_lo).max(1.0);
    let bottom_y = (
        c_lo - 0.5,
        c_hi + 0.5 + c_span * legend_headroom(2, bottom_h) + 0.5,
    );
    let n = steps.len() / ideal.period_steps().len().max(1);
    let title = format!(
        "Capsule thrust, n = {n} sliders, μk N = {} N per slider",
        num(ideal.friction_limit())
    );
    render((900, top_h + bottom_h + 40), &title, |area| {
        let (top, bottom) = area.split_vertically(top_h);
        let mut chart = theta_chart(&top, None, top_y)?;
        theta_mesh(&mut chart, "capsule thrust (N)")?;
        labelled_line(&mut chart, ideal_pts, BLACK, 2, "ideal (exact steps)")?;
        labelled_line(
            &mut chart,
            vec![(0.0, ideal.mean), (360.0, ideal.mean)],
            GREY,
            2,
            &format!("ideal mean {} N (exact)", num(ideal.mean)),
        )?;
        for (i, (label, pts)) in trace_pts.into_iter().enumerate() {
            labelled_line(&mut chart, pts, PALETTE[(i + 1) % PALETTE.len()], 2, &label)?;
        }
        legend(&mut chart)?;
        let mut chart = theta_chart(&bottom, None, bottom_y)?;
        theta_mesh(&mut chart, "sliders")?;
        labelled_line(&mut chart, ret_pts, PALETTE[0], 2, "retracting n_ret")?;
        labelled_line(&mut chart, adv_pts, PALETTE[3], 2, "advancing n_adv")?;
        legend(&mut chart)
    })
}

/// The motor torque without the springs' assist at the angles `theta` (rad): every slider's
/// torque clipped at 0 (a falling slider gives nothing back — what a grooved cam or a one-way
/// drive would ask for), summed, plus the constant `bearing_loss` (N·m; the spec's
/// `bearing_loss_mnm`, which [`DriveModel`] does not expose). N·m. Its maximum over the
/// samples of [`DriveModel::motor_torque`] is `MotorTorque::peak_without_assist`.
pub fn torque_without_assist(
    model: &DriveModel<'_>,
    omega: f64,
    theta: &[f64],
    bearing_loss: f64,
) -> Vec<f64> {
    let n = model.sliders();
    theta
        .iter()
        .map(|&t| {
            bearing_loss
                + (0..n)
                    .map(|i| {
                        let phi = camdesign::slider_phase(i, n);
                        model.slider_state(t - phi, omega).torque.max(0.0)
                    })
                    .sum::<f64>()
        })
        .collect()
}

/// Motor torque (mN·m) over a revolution: the sampled torque with the springs' assist (what
/// the motor sees), optionally the torque without the assist (`without_assist`, N·m at the
/// same angles as `torque.theta`; compute it with [`torque_without_assist`]), and the exact
/// mean `torque.mean` as a horizontal line. Legend: 2 or 3 series.
pub fn torque_svg(torque: &MotorTorque, without_assist: Option<&[f64]>) -> anyhow::Result<String> {
    let to_pts = |vals: &[f64]| {
        decimate(
            clean(
                torque
                    .theta
                    .iter()
                    .zip(vals)
                    .map(|(t, v)| (t.to_degrees(), v * 1e3)),
            ),
            MAX_POINTS_PER_SERIES,
        )
    };
    let with = to_pts(&torque.torque);
    let without = without_assist.map(to_pts);
    let height = 520;
    let entries = 2 + usize::from(without.is_some());
    let y = span(
        with.iter()
            .chain(without.iter().flatten())
            .map(|p| p.1)
            .chain([torque.mean * 1e3, 0.0]),
        legend_headroom(entries, height),
    );
    render((900, height), "Motor torque over one revolution", |area| {
        let mut chart = theta_chart(area, None, y)?;
        theta_mesh(&mut chart, "motor torque (mN·m)")?;
        if let Some(pts) = without {
            labelled_line(
                &mut chart,
                pts,
                PALETTE[1],
                2,
                "without the assist (sampled)",
            )?;
        }
        labelled_line(
            &mut chart,
            with,
            PALETTE[0],
            2,
            "with the spring assist (sampled)",
        )?;
        let m = torque.mean * 1e3;
        labelled_line(
            &mut chart,
            vec![(0.0, m), (360.0, m)],
            GREY,
            2,
            &format!("mean {} mN·m (exact)", num(m)),
        )?;
        legend(&mut chart)
    })
}
