//! Verification of a design from scratch: the law rebuilt from its corners and fillets (what a
//! spec carries), re-analysed, and every limit checked on the exact figures.

use camdesign::{CamLaw, DriveModel, SliderLoads, polyline_with_laws};
use capsule::IdealThrust;
use serde::Serialize;

use crate::problem::Problem;

fn mm(v: f64) -> f64 {
    v * 1e3
}

/// One verified limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// Spec key of the limit.
    pub limit: String,
    /// The design's value, in the key's unit.
    pub value: f64,
    /// The bound, in the key's unit.
    pub bound: f64,
    /// Allowance of the comparison, in the key's unit: an upper bound holds when
    /// `value ≤ bound + tolerance`, a lower bound when `value ≥ bound − tolerance`. Zero for
    /// every inequality (the optimiser keeps its designs a relative 1e-9 inside the bounds so
    /// that the exact figures meet them); negative where the check is stricter than the bound
    /// (the torque checks subtract the proven error bound of the exact extreme, so a ✓ means
    /// the true extreme meets the bound); 1e-6 mm only for the equality `stroke_mm`, which
    /// rounding cannot meet to the last digit.
    pub tolerance: f64,
    /// Whether it holds.
    pub ok: bool,
}

/// Verifies a law from scratch against every limit.
pub fn verify(
    problem: &Problem,
    corners: &[(f64, f64)],
    fillets: &[f64],
    preload: f64,
) -> (Option<CamLaw>, Vec<Check>) {
    let c = &problem.capsule;
    let l = &problem.limits;
    let mut checks = Vec::new();
    let laws = problem.laws.for_pieces(corners);
    let law = match polyline_with_laws(c.pitch_radius, corners, fillets, &laws) {
        Ok(law) => law,
        Err(e) => {
            checks.push(Check {
                limit: format!("law builds ({e})"),
                value: 0.0,
                bound: 0.0,
                tolerance: 0.0,
                ok: false,
            });
            return (None, checks);
        }
    };
    let mut push = |limit: &str, value: f64, bound: f64, tolerance: f64, ok: bool| {
        checks.push(Check {
            limit: limit.to_string(),
            value,
            bound,
            tolerance,
            ok,
        });
    };
    let stroke = mm(law.stroke());
    if l.stroke_min == l.stroke_max {
        push(
            "stroke_mm",
            stroke,
            mm(l.stroke_min),
            1e-6,
            (stroke - mm(l.stroke_min)).abs() <= 1e-6,
        );
    } else {
        push(
            "stroke_min_mm",
            stroke,
            mm(l.stroke_min),
            0.0,
            stroke >= mm(l.stroke_min),
        );
        push(
            "stroke_max_mm",
            stroke,
            mm(l.stroke_max),
            0.0,
            stroke <= mm(l.stroke_max),
        );
    }
    let fall = law.max_fall_angle(c.inner_radius).to_degrees();
    push(
        "max_fall_angle_deg",
        fall,
        l.max_fall_angle.to_degrees(),
        0.0,
        fall <= l.max_fall_angle.to_degrees(),
    );
    let rise = law.max_rise_angle(c.inner_radius).to_degrees();
    push(
        "max_rise_angle_deg",
        rise,
        l.max_rise_angle.to_degrees(),
        0.0,
        rise <= l.max_rise_angle.to_degrees(),
    );
    let radii = law.radii();
    let smallest = radii
        .min_convex
        .unwrap_or(f64::INFINITY)
        .min(radii.min_concave.unwrap_or(f64::INFINITY));
    let smallest = if smallest.is_finite() {
        mm(smallest)
    } else {
        f64::INFINITY
    };
    push(
        "min_blend_mm",
        smallest,
        mm(l.min_blend),
        0.0,
        smallest >= mm(l.min_blend),
    );
    if c.tip_radius > 0.0 {
        let crest = radii.min_convex.map_or(f64::INFINITY, mm);
        let followed = law.surface(c.tip_radius).is_ok();
        push(
            "follower.tip_radius_mm",
            crest,
            mm(c.tip_radius),
            0.0,
            followed && crest >= mm(c.tip_radius),
        );
        if l.min_radius_margin > 0.0 {
            // the cam surface's sharpest crest: the pitch crest less the tip radius
            let margin = crest - mm(c.tip_radius);
            push(
                "min_radius_margin_mm",
                margin,
                mm(l.min_radius_margin),
                0.0,
                crest >= mm(problem.min_crest_radius()),
            );
        }
    }
    let dwell = law.duty().dwell;
    push(
        "min_dwell_fraction",
        dwell,
        l.min_dwell_fraction,
        0.0,
        dwell >= l.min_dwell_fraction,
    );
    push(
        "preload_min_n",
        preload,
        l.preload_min,
        0.0,
        preload >= l.preload_min,
    );
    push(
        "preload_max_n",
        preload,
        l.preload_max,
        0.0,
        preload <= l.preload_max,
    );
    let loads = SliderLoads { preload, ..c.loads };
    match DriveModel::new(&law, c.sliders, loads, c.bearing_loss, c.inner_radius) {
        Ok(model) => {
            if let Some(min) = l.min_separation_margin {
                let g = model.separation(c.omega).min_margin;
                push("min_separation_margin_n", g, min, 0.0, g >= min);
            }
            if l.max_motor_torque.is_some() || l.max_brake_torque.is_some() {
                let (drive, brake) = model.peak_drive_and_brake(c.omega);
                if let Some(max) = l.max_motor_torque {
                    push(
                        "max_motor_torque_mnm",
                        drive.value * 1e3,
                        max * 1e3,
                        -drive.gap * 1e3,
                        drive.value + drive.gap <= max,
                    );
                }
                if let Some(max) = l.max_brake_torque {
                    let b = (-brake.value).max(0.0);
                    push(
                        "max_brake_torque_mnm",
                        b * 1e3,
                        max * 1e3,
                        -brake.gap * 1e3,
                        b + brake.gap <= max,
                    );
                }
            }
        }
        // only a limit that needs the drive model fails without it
        Err(e)
            if l.min_separation_margin.is_some()
                || l.max_motor_torque.is_some()
                || l.max_brake_torque.is_some() =>
        {
            push(&format!("drive model ({e})"), 0.0, 0.0, 0.0, false)
        }
        Err(_) => {}
    }
    if let Some(max) = l.max_ripple_cv {
        let cv = IdealThrust::new(&law, c.sliders, c.loads.wall_friction, c.wall_loss)
            .ripple_cv()
            .unwrap_or(f64::INFINITY);
        push("max_ripple_cv", cv, max, 0.0, cv <= max);
    }
    if let Some(max) = l.max_rocking_moment {
        // exact: the value plus its proven gap must meet the bound, as for the torque limits
        let (r, gap) = camdesign::rocking_moment_amplitude(&law, c.sliders, c.loads.mass, c.omega)
            .map_or((f64::INFINITY, 0.0), |a| (a.value, a.gap));
        push(
            "max_rocking_moment_mnm",
            r * 1e3,
            max * 1e3,
            -gap * 1e3,
            r + gap <= max,
        );
    }
    if l.max_contact_stress.is_some() || l.min_yield_margin.is_some() {
        // exact: the attained largest pressure plus its proven gap must meet the bounds
        match crate::contact::contact_figure(c, &law, preload) {
            Ok(f) => {
                if let Some(max) = l.max_contact_stress {
                    push(
                        "max_contact_stress_mpa",
                        f.pressure * 1e-6,
                        max * 1e-6,
                        -f.gap * 1e-6,
                        f.bound <= max,
                    );
                }
                if let Some(min) = l.min_yield_margin {
                    let margin = f.yield_margin();
                    push("min_yield_margin", margin, min, 0.0, margin >= min);
                }
            }
            Err(e) => push(&format!("contact model ({e})"), 0.0, 0.0, 0.0, false),
        }
    }
    (Some(law), checks)
}
