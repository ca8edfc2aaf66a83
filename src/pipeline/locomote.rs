//! `locomote`: the free capsule's speed at its load, the speed–load curve and the stall load,
//! with both wall models.

use rayon::prelude::*;

use capsule::locomotion::{Gait, Load, LocomotionSettings, locomote as run_gait, stall_load};
use capsule::stickslip::{StickSlipSettings, WallModel, simulate_capsule};

use super::simulate::check_work;
use super::torque::{TorqueOptions, analyse};
use crate::error::BadArgument;
use crate::json::locomote::{
    CurvePoint, LocomoteModels, LocomoteReport, ModelLocomotion, TargetSpeed,
};
use crate::spec::{Design, Spec};

/// What `camforge locomote`'s flags set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocomoteOptions {
    /// The constant load, N (`None`: `[load]` drag plus tether).
    pub load_n: Option<f64>,
    /// Points of the speed–load curve from 0 to the stall load (0: no curve; else ≥ 2).
    pub curve: usize,
    /// A capsule speed to find the cam speed for, mm/s.
    pub target_mm_s: Option<f64>,
    /// The length whose travel time is reported, mm.
    pub length_mm: f64,
    /// Cam speed, rpm (`None`: `[drive] speed_rpm`).
    pub rpm: Option<f64>,
    /// Steps per revolution to start the step check from.
    pub steps_per_rev: usize,
}

impl Default for LocomoteOptions {
    /// The command line's defaults: the spec's load and speed, no curve, the paper's 1.6 m
    /// of colon, 3600 steps per revolution.
    fn default() -> Self {
        LocomoteOptions {
            load_n: None,
            curve: 0,
            target_mm_s: None,
            length_mm: 1600.0,
            rpm: None,
            steps_per_rev: 3600,
        }
    }
}

/// The stall load's bisection tolerance as a share of the wall's holding capacity `n L_s`
/// (a quarter of the step check's default tolerance).
pub const STALL_TOLERANCE: f64 = 0.0025;

/// Most points of a speed–load curve.
pub const MAX_CURVE_POINTS: usize = 200;

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The free capsule of a spec with both wall models: its speed at the load, the stall load,
/// the clamped thrust beside it, the curve and the cam speed for a target speed. The models
/// and the curve's points run in parallel.
pub fn locomote(spec: &Spec, options: &LocomoteOptions) -> anyhow::Result<LocomoteReport> {
    locomote_design(spec, &spec.design, options)
}

/// [`locomote`] of a design `d` of the spec (the optimum, in `design`); errors are located in
/// the spec.
pub fn locomote_design(
    spec: &Spec,
    d: &Design,
    options: &LocomoteOptions,
) -> anyhow::Result<LocomoteReport> {
    let rpm = d.speed(options.rpm)?;
    check_work(d.sliders, options.steps_per_rev)?;
    if let Some(f) = options.load_n
        && !f.is_finite()
    {
        return Err(BadArgument(format!("--load-n {f}: must be a finite force in N")).into());
    }
    if options.curve == 1 || options.curve > MAX_CURVE_POINTS {
        return Err(BadArgument(format!(
            "--curve {}: must be 0 (no curve) or 2 to {MAX_CURVE_POINTS} points",
            options.curve
        ))
        .into());
    }
    if let Some(v) = options.target_mm_s
        && !(v.is_finite() && v > 0.0)
    {
        return Err(BadArgument(format!("--target-mm-s {v}: must be a speed above 0 mm/s")).into());
    }
    if !(options.length_mm.is_finite() && options.length_mm > 0.0) {
        return Err(BadArgument(format!(
            "--length-mm {}: must be a length above 0 mm",
            options.length_mm
        ))
        .into());
    }
    let load = match options.load_n {
        Some(f) => d.load.with_constant(f),
        None => d.load,
    };
    let wall = d.wall_params();
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let settings = |model: WallModel, omega: f64| {
        let mut s = LocomotionSettings::new(model, d.sliders, omega);
        s.run.steps_per_rev = options.steps_per_rev;
        s.mass = d.capsule_mass;
        s
    };
    let wall_error = |e: capsule::CapsuleError| {
        anyhow::Error::from(spec.error_at(crate::keys::wall_error_key(&e).as_str(), e.to_string()))
    };
    let motor_power = |rpm: f64| -> Option<f64> {
        d.loads?;
        let (t, _) = analyse(
            spec,
            d,
            &TorqueOptions {
                rpm: Some(rpm),
                samples: 360,
            },
            false,
        )
        .ok()?;
        Some(t.torque.mean_nm * rpm * std::f64::consts::TAU / 60.0)
    };
    let model_report = |model: WallModel| -> anyhow::Result<ModelLocomotion> {
        let s = settings(model, omega);
        let g = run_gait(&d.law, &wall, &load, &s).map_err(wall_error)?;
        let capacity = d.sliders as f64 * wall.kv_static_limit();
        let stall = stall_load(
            &d.law,
            &wall,
            &load,
            &s,
            STALL_TOLERANCE * capacity.max(1e-9),
        )
        .map_err(wall_error)?;
        let mut clamped_settings = StickSlipSettings::new(model, d.sliders, omega);
        clamped_settings.steps_per_rev = options.steps_per_rev;
        let clamped = simulate_capsule(&d.law, &wall, &clamped_settings).map_err(wall_error)?;
        let stall_n = stall.converged.then_some(stall.load_n);
        let curve = match stall_n {
            Some(top) if options.curve >= 2 => (0..options.curve)
                .into_par_iter()
                .map(|j| {
                    let f = top * j as f64 / (options.curve - 1) as f64;
                    let p = run_gait(&d.law, &wall, &load.with_constant(f), &s)?;
                    Ok(CurvePoint {
                        load_n: f,
                        speed_mm_s: p.converged.then_some(p.mean_speed_m_s * 1e3),
                        converged: p.converged,
                    })
                })
                .collect::<Result<Vec<_>, capsule::CapsuleError>>()
                .map_err(wall_error)?,
            _ => Vec::new(),
        };
        let target = match options.target_mm_s {
            None => None,
            Some(v) => Some(
                target_speed(v / 1e3, &g, &|omega| {
                    run_gait(&d.law, &wall, &load, &settings(model, omega))
                })
                .map_err(wall_error)?,
            )
            .map(|(rpm, speed)| {
                let motor_max_rpm = rpm.and_then(|r| {
                    let (t, _) = analyse(
                        spec,
                        d,
                        &TorqueOptions {
                            rpm: Some(r),
                            samples: 360,
                        },
                        false,
                    )
                    .ok()?;
                    t.motor?.operating_rpm
                });
                TargetSpeed {
                    rpm,
                    speed_mm_s: speed.map(|v| v * 1e3),
                    motor_max_rpm,
                    within_motor: match (rpm, motor_max_rpm) {
                        (Some(r), Some(m)) => Some(r <= m),
                        _ => None,
                    },
                }
            }),
        };
        let ok = g.converged;
        let keep = |v: f64| if ok { finite(v) } else { None };
        let power = g.mean_load_n * g.mean_speed_m_s;
        Ok(ModelLocomotion {
            converged: ok,
            status: g.status,
            revolutions: g.revolutions,
            steps_per_rev: g.steps_per_rev,
            speed_mm_s: keep(g.mean_speed_m_s * 1e3),
            mm_per_rev: keep(g.distance_per_rev_m * 1e3),
            speed_ratio: keep(g.speed_ratio),
            slip_fraction: keep(g.slip_fraction),
            step_change_mm_per_rev: g.step_change_m.and_then(finite).map(|v| v * 1e3),
            power_mw: keep(power * 1e3),
            efficiency: if ok {
                motor_power(rpm)
                    .filter(|&p| p > 0.0)
                    .and_then(|p| finite(power / p))
            } else {
                None
            },
            traverse_time_min: (ok && g.mean_speed_m_s > 0.0)
                .then(|| options.length_mm / 1e3 / g.mean_speed_m_s / 60.0),
            stall_load_n: stall_n,
            stall_tolerance_n: stall.tolerance_n,
            clamped_thrust_n: clamped
                .summary
                .converged
                .then_some(clamped.summary.mean_thrust_n),
            curve,
            target,
        })
    };
    let (kv, paper) = rayon::join(
        || model_report(WallModel::KvCoulomb),
        || model_report(WallModel::Paper),
    );
    let kin = run_gait(
        &d.law,
        &wall,
        &Load::NONE,
        &LocomotionSettings {
            run: StickSlipSettings {
                max_revolutions: 2,
                step_check: false,
                steps_per_rev: options.steps_per_rev,
                ..StickSlipSettings::new(WallModel::KvCoulomb, d.sliders, omega)
            },
            ..settings(WallModel::KvCoulomb, omega)
        },
    )
    .map_err(wall_error)?;
    Ok(LocomoteReport {
        name: d.name.clone(),
        load_n: load.constant(),
        viscous_n_per_mm_s: load.viscous / 1e3,
        mass_g: d.capsule_mass * 1e3,
        rpm,
        kinematic_mm_per_rev: kin.kinematic_per_rev_m * 1e3,
        kinematic_speed_mm_s: kin.kinematic_speed_m_s * 1e3,
        length_mm: options.length_mm,
        models: LocomoteModels {
            kv_coulomb: kv?,
            paper: paper?,
        },
    })
}

/// The cam speed (rpm) at which the gait moves at `v` (m/s), and the speed it gives there:
/// from the distance per revolution at the spec's speed, `ω = 2π v / D`, corrected twice by
/// the distance per revolution found at the last guess (`D` is nearly independent of the cam
/// speed). `None` when the gait does not move forward or did not settle at the spec's speed.
fn target_speed(
    v: f64,
    at_spec: &Gait,
    run: &dyn Fn(f64) -> Result<Gait, capsule::CapsuleError>,
) -> Result<(Option<f64>, Option<f64>), capsule::CapsuleError> {
    if !at_spec.converged {
        // no distance per revolution to start from
        return Ok((None, None));
    }
    let mut d = at_spec.distance_per_rev_m;
    let mut out = (None, None);
    for _ in 0..3 {
        if !(d > 0.0) {
            return Ok((None, None));
        }
        let omega = std::f64::consts::TAU * v / d;
        if !(omega.is_finite() && omega * 60.0 / std::f64::consts::TAU <= 100_000.0) {
            return Ok((None, None));
        }
        let g = run(omega)?;
        d = g.distance_per_rev_m;
        out = (
            Some(omega * 60.0 / std::f64::consts::TAU),
            g.converged.then_some(g.mean_speed_m_s),
        );
    }
    Ok(out)
}
