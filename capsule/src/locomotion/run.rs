//! The free capsule's run: revolution after revolution to a periodic gait, the step check
//! and its refinement.

use std::f64::consts::TAU;

use camdesign::{CamLaw, LiftCurve, slider_phase};

use super::balance::{StepModel, balance_step};
use super::{Gait, Load, LocomotionSettings};
use crate::error::CapsuleError;
use crate::stickslip::capsule::settled;
use crate::stickslip::kv_coulomb::KvCoulombWall;
use crate::stickslip::paper::PaperConsts;
use crate::stickslip::samples::displacement_table;
use crate::stickslip::{RUNAWAY_FACTOR, SteadyState, WallModel, WallParams, check_dt};

/// Runs the free capsule's `n` sliders against the wall under `load` at constant cam speed
/// until a periodic gait (see the module docs). `Err` only for bad input; a run that does
/// not settle is reported by `converged = false` and `status`.
pub fn locomote(
    law: &CamLaw,
    wall: &WallParams,
    load: &Load,
    settings: &LocomotionSettings,
) -> Result<Gait, CapsuleError> {
    wall.validate()?;
    load.validate()?;
    settings.validate()?;
    let run_at = |steps: usize| {
        let mut s = *settings;
        s.run.steps_per_rev = steps;
        run_model(law, wall, load, &s)
    };
    let mut run = run_at(settings.run.steps_per_rev)?;
    let r = &settings.run;
    if !(r.step_check && run.status == SteadyState::Converged) {
        return Ok(run);
    }
    let allowed = r.step_tol * run.kinematic_per_rev_m.abs();
    let agree = |coarse: &Gait, fine: &Gait| {
        coarse.status == SteadyState::Converged
            && fine.status == SteadyState::Converged
            && (fine.distance_per_rev_m - coarse.distance_per_rev_m).abs() <= allowed
    };
    let compared = |fine: &mut Gait, coarse: &Gait| {
        fine.step_check_per_rev_m = Some(coarse.distance_per_rev_m);
        fine.step_change_m = Some(fine.distance_per_rev_m - coarse.distance_per_rev_m);
    };
    let mut finest = run_at(2 * r.steps_per_rev)?;
    run.step_check_per_rev_m = Some(finest.distance_per_rev_m);
    run.step_change_m = Some(finest.distance_per_rev_m - run.distance_per_rev_m);
    if agree(&run, &finest) {
        return Ok(run);
    }
    if !r.refine {
        run.status = SteadyState::StepSensitive;
        run.converged = false;
        return Ok(run);
    }
    compared(&mut finest, &run);
    loop {
        let next = finest.steps_per_rev.checked_mul(2).filter(|&m| {
            m.checked_mul(r.sliders)
                .is_some_and(|w| w <= r.max_slider_steps)
        });
        let Some(next) = next else {
            finest.status = SteadyState::StepCapReached;
            finest.converged = false;
            return Ok(finest);
        };
        let coarse = finest;
        finest = run_at(next)?;
        compared(&mut finest, &coarse);
        if agree(&coarse, &finest) {
            return Ok(finest);
        }
    }
}

fn run_model(
    law: &CamLaw,
    wall: &WallParams,
    load: &Load,
    settings: &LocomotionSettings,
) -> Result<Gait, CapsuleError> {
    let r = &settings.run;
    let dt = r.dt();
    check_dt(dt)?;
    let n = r.sliders;
    match r.model {
        WallModel::Paper => {
            let consts = PaperConsts::new(wall, dt, r.target_sign)?;
            let init = consts.initial();
            run_gait(law, load, settings, &consts, vec![init; n])
        }
        WallModel::KvCoulomb => {
            let (consts, state) = KvCoulombWall::new(wall, dt, 0.0)?.parts();
            run_gait(law, load, settings, &consts, vec![state; n])
        }
    }
}

fn run_gait<M: StepModel>(
    law: &CamLaw,
    load: &Load,
    settings: &LocomotionSettings,
    model: &M,
    mut states: Vec<M::State>,
) -> Result<Gait, CapsuleError> {
    let r = &settings.run;
    let n = r.sliders;
    let steps = r.steps_per_rev;
    let dt = r.dt();
    let theta: Vec<f64> = (0..steps).map(|j| TAU * j as f64 / steps as f64).collect();
    let phi: Vec<f64> = (0..n).map(|i| slider_phase(i, n)).collect();
    let xs = displacement_table(law, &theta, &phi);
    let row = |j: usize| &xs[j * n..(j + 1) * n];
    let rise = total_rise(law);
    let d_ret = law.duty().retract;
    let kinematic_per_rev = if d_ret > 0.0 { rise / d_ret } else { 0.0 };
    let f = r.omega / TAU;
    let step_scale = (0..steps)
        .map(|j| {
            let prev = row((j + steps - 1) % steps);
            row(j)
                .iter()
                .zip(prev)
                .fold(0.0, |m: f64, (&x, &p)| m.max((x - p).abs()))
        })
        .fold(0.0, f64::max)
        .max(1e-12);
    // a capsule driven back further per revolution than this many kinematic distances (or
    // strokes) has no gait: it is a runaway
    let runaway = RUNAWAY_FACTOR * kinematic_per_rev.max(rise);

    let mut dx = vec![0.0; n];
    let mut status = SteadyState::MaxRevolutions;
    let mut revolutions = 0;
    let (mut dist, mut wall_mean, mut elastic_mean, mut load_mean, mut slip) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut residual = 0.0f64;
    let mut prev: Option<(f64, f64)> = None;
    let mut prev_changes = (f64::NAN, f64::NAN);
    let mut last_change = f64::NAN;
    let (mut v_prev, mut d_prev) = (0.0, 0.0);
    let mass = settings.mass;
    let tol_d = |d: f64| settings.distance_tol + r.rel_tol * d.abs();
    let tol_f = |m: f64| r.abs_tol + r.rel_tol * m.abs();
    'revs: for rev in 0..r.max_revolutions {
        (dist, wall_mean, elastic_mean, load_mean, slip) = (0.0, 0.0, 0.0, 0.0, 0.0);
        residual = 0.0;
        // sample 0 of the run is the initial state (all zero)
        let first = usize::from(rev == 0);
        for j in first..steps {
            let (now, before) = (row(j), row((j + steps - 1) % steps));
            for ((d, &a), &b) in dx.iter_mut().zip(now).zip(before) {
                *d = a - b;
            }
            let vp = v_prev;
            let external = |d: f64| {
                let v = d / dt;
                load.at(v) + mass * (v - vp) / dt
            };
            let Some((d, sums)) =
                balance_step(model, &mut states, &dx, external, d_prev, step_scale)
            else {
                status = SteadyState::Runaway;
                revolutions = rev + 1;
                break 'revs;
            };
            dist += d;
            wall_mean += sums.wall;
            elastic_mean += sums.elastic;
            load_mean += load.at(d / dt);
            slip += sums.slip;
            residual = residual.max(sums.residual);
            v_prev = d / dt;
            d_prev = d;
        }
        revolutions = rev + 1;
        let k = steps as f64;
        (wall_mean, elastic_mean, load_mean) = (wall_mean / k, elastic_mean / k, load_mean / k);
        if !(dist.is_finite() && elastic_mean.is_finite()) {
            status = SteadyState::NonFinite;
            break;
        }
        if dist < -runaway {
            status = SteadyState::Runaway;
            break;
        }
        if let Some((pd, pe)) = prev {
            let changes = (dist - pd, elastic_mean - pe);
            last_change = changes.0;
            if settled(changes.0, prev_changes.0, tol_d(dist))
                && settled(changes.1, prev_changes.1, tol_f(elastic_mean))
            {
                status = SteadyState::Converged;
                break;
            }
            prev_changes = changes;
        }
        prev = Some((dist, elastic_mean));
    }
    let v_kin = kinematic_per_rev * f;
    let speed = dist * f;
    Ok(Gait {
        model: r.model,
        converged: status == SteadyState::Converged,
        status,
        revolutions,
        steps_per_rev: steps,
        omega_rad_s: r.omega,
        distance_per_rev_m: dist,
        mean_speed_m_s: speed,
        kinematic_per_rev_m: kinematic_per_rev,
        kinematic_speed_m_s: v_kin,
        speed_ratio: if v_kin > 0.0 { speed / v_kin } else { f64::NAN },
        slip_fraction: slip / (n * steps) as f64,
        mean_wall_force_n: wall_mean,
        mean_load_n: load_mean,
        mean_elastic_n: elastic_mean,
        max_residual_n: residual,
        last_change_m: last_change,
        step_check_per_rev_m: None,
        step_change_m: None,
    })
}

/// The law's total rise per revolution `R`, half its total variation: each segment's
/// variation over 64 equal pieces (exact on lines and on every monotone piece; on an arc
/// with its apex inside, within `(Δs)²/(8 R)` of it).
pub(super) fn total_rise(law: &CamLaw) -> f64 {
    const PIECES: usize = 64;
    let tv: f64 = law
        .segments()
        .iter()
        .map(|g| {
            let (a, b) = (g.start(), g.end());
            let mut prev = g.h(a);
            (1..=PIECES)
                .map(|q| {
                    let s = if q == PIECES {
                        b
                    } else {
                        a + (b - a) * q as f64 / PIECES as f64
                    };
                    let h = g.h(s);
                    let d = (h - prev).abs();
                    prev = h;
                    d
                })
                .sum::<f64>()
        })
        .sum();
    0.5 * tv
}
