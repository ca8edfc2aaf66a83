//! The capsule runner: every slider against the wall, revolution after revolution, the
//! step check and its refinement.

use std::f64::consts::TAU;

use crate::error::CapsuleError;
use camdesign::{CamLaw, slider_phase};

use super::kv_coulomb::{KvConsts, KvCoulombWall, KvState};
use super::outcome::Replay;
use super::paper::{PaperConsts, PaperState};
use super::samples::displacement_table;
use super::{
    PaperWall, RUNAWAY_FACTOR, SteadyState, StickSlip, StickSlipSettings, StickSlipSummary,
    StickSlipTrace, Wall, WallParams, check_dt,
};

/// Runs the capsule's `n` sliders against the wall at constant cam speed until a periodic
/// steady state (see the module docs). `Err` only for bad input; a run that does not settle
/// is reported by `summary.converged = false` and `summary.status`.
///
/// With `settings.step_check` a converged run is repeated at twice the steps per revolution.
/// The two runs agree when both converged and their cycle means differ by at most
/// `step_tol · n · L_s`; then the run at the requested steps is reported, with the check's
/// mean in `step_check_mean_n` and the difference (check − run) in `step_change_n`.
/// When they do not agree (the check run did not settle, or gave another mean):
///
/// - with `settings.refine` (default) the steps are doubled again, run after run, while
///   `sliders × steps` stays within `max_slider_steps`, until two successive runs agree
///   (a run that does not settle is no verdict: Algorithm 1 can fail to settle at one step
///   and settle at a finer one). The finest run is reported: its `steps_per_rev` is the one
///   used, `step_check_mean_n` the mean of the run at half its steps and `step_change_n`
///   the difference of the two, finer minus coarser. When the cap comes first the finest
///   run made is reported as [`SteadyState::StepCapReached`] (never converged);
/// - without, the run is reported as [`SteadyState::StepSensitive`].
///
/// `Err` also when `sliders × steps_per_rev` exceeds `max_slider_steps`
/// (at most [`super::MAX_SLIDER_STEPS`]).
pub fn simulate_capsule(
    law: &CamLaw,
    wall: &WallParams,
    settings: &StickSlipSettings,
) -> Result<StickSlip, CapsuleError> {
    wall.validate()?;
    settings.validate()?;
    let mut run = run_model(law, wall, settings)?;
    if !(settings.step_check && run.summary.status == SteadyState::Converged) {
        return Ok(run);
    }
    let allowed = settings.step_tol * settings.sliders as f64 * wall.kv_static_limit();
    let at = |steps: usize| {
        let s = StickSlipSettings {
            steps_per_rev: steps,
            step_check: false,
            ..*settings
        };
        run_model(law, wall, &s)
    };
    // two successive runs agree when both settled to cycle means within the tolerance
    let agree = |coarse: &StickSlip, fine: &StickSlip| {
        coarse.summary.status == SteadyState::Converged
            && fine.summary.status == SteadyState::Converged
            && (fine.summary.mean_thrust_n - coarse.summary.mean_thrust_n).abs() <= allowed
    };
    let compared = |fine: &mut StickSlip, coarse: &StickSlip| {
        let s = &mut fine.summary;
        let c = coarse.summary.mean_thrust_n;
        s.step_check_mean_n = Some(c);
        s.step_change_n = Some(s.mean_thrust_n - c);
    };
    // the check run at twice the steps (it may exceed the cap: it is only compared, and
    // reported only when a refinement follows it within the cap)
    let mut finest = at(2 * settings.steps_per_rev)?;
    let s = &mut run.summary;
    s.step_check_mean_n = Some(finest.summary.mean_thrust_n);
    s.step_change_n = Some(finest.summary.mean_thrust_n - s.mean_thrust_n);
    if agree(&run, &finest) {
        return Ok(run);
    }
    if !settings.refine {
        let s = &mut run.summary;
        s.status = SteadyState::StepSensitive;
        s.converged = false;
        return Ok(run);
    }
    // refine: double the steps until two successive runs agree, within the cap (a run that
    // does not settle is not a verdict: Algorithm 1 can fail to settle at one step and
    // settle at a finer one)
    compared(&mut finest, &run);
    loop {
        let next = finest.summary.steps_per_rev.checked_mul(2).filter(|&m| {
            m.checked_mul(settings.sliders)
                .is_some_and(|w| w <= settings.max_slider_steps)
        });
        let Some(next) = next else {
            // the cap comes first: the finest run made, flagged
            let s = &mut finest.summary;
            s.status = SteadyState::StepCapReached;
            s.converged = false;
            return Ok(finest);
        };
        let coarse = finest;
        finest = at(next)?;
        compared(&mut finest, &coarse);
        if agree(&coarse, &finest) {
            return Ok(finest);
        }
    }
}

fn run_model(
    law: &CamLaw,
    wall: &WallParams,
    settings: &StickSlipSettings,
) -> Result<StickSlip, CapsuleError> {
    let dt = settings.dt();
    check_dt(dt)?;
    let n = settings.sliders;
    match settings.model {
        super::WallModel::Paper => {
            let consts = PaperConsts::new(wall, dt, settings.target_sign)?;
            run_capsule(law, wall, settings, |_| {
                Ok(PaperBank {
                    consts,
                    slip: vec![consts.initial().slip; n],
                    x_wall: vec![0.0; n],
                    v_wall: vec![0.0; n],
                    f_wall: vec![0.0; n],
                })
            })
        }
        super::WallModel::KvCoulomb => run_capsule(law, wall, settings, |x0| {
            let (consts, state) = KvCoulombWall::new(wall, dt, x0[0])?.parts();
            Ok(KvBank {
                consts,
                slip: vec![state.slip; n],
                dir: vec![state.dir; n],
                x_wall: vec![state.x_wall; n],
            })
        }),
    }
}

/// The capsule sums of one step of every slider.
#[derive(Debug, Clone, Copy, Default)]
struct RowSums {
    wall: f64,
    slider: f64,
    elastic: f64,
    slip: f64,
    /// Largest `|F_wall|` or `|elastic|` of one slider.
    peak: f64,
}

impl RowSums {
    #[inline(always)]
    fn add(&mut self, s: &super::WallSample) {
        self.wall += s.wall;
        self.slider += s.slider;
        self.elastic += s.elastic;
        self.slip += s.slip;
        self.peak = self.peak.max(s.wall.abs()).max(s.elastic.abs());
    }
}

/// Every slider's wall of one run, stepped one sample at a time across the sliders.
trait WallBank: Clone {
    /// Steps every slider from its displacement in `prev` to that in `now` (one value per
    /// slider) and sums the step, slider by slider in index order.
    fn step_row(&mut self, prev: &[f64], now: &[f64]) -> RowSums;

    /// Largest `|k x_w|` of one slider now.
    fn peak_elastic(&self, k: f64) -> f64;

    /// The walls as single-slider contacts, the sliders at `x` (for the replay).
    fn walls(&self, x: &[f64]) -> Vec<Wall>;
}

/// Algorithm 1 for every slider: the shared constants and the state as arrays.
#[derive(Debug, Clone)]
struct PaperBank {
    consts: PaperConsts,
    slip: Vec<bool>,
    x_wall: Vec<f64>,
    v_wall: Vec<f64>,
    f_wall: Vec<f64>,
}

impl WallBank for PaperBank {
    #[inline]
    fn step_row(&mut self, prev: &[f64], now: &[f64]) -> RowSums {
        let n = self.slip.len();
        let (prev, now) = (&prev[..n], &now[..n]);
        let (x_wall, v_wall, f_wall) = (
            &mut self.x_wall[..n],
            &mut self.v_wall[..n],
            &mut self.f_wall[..n],
        );
        let mut sums = RowSums::default();
        for i in 0..n {
            let state = PaperState {
                slip: self.slip[i],
                x_wall: x_wall[i],
                v_wall: v_wall[i],
                f_wall: f_wall[i],
            };
            let (next, sample) = self.consts.advance(state, now[i] - prev[i]);
            self.slip[i] = next.slip;
            x_wall[i] = next.x_wall;
            v_wall[i] = next.v_wall;
            f_wall[i] = next.f_wall;
            sums.add(&sample);
        }
        sums
    }

    fn peak_elastic(&self, k: f64) -> f64 {
        peak_elastic(&self.x_wall, k)
    }

    fn walls(&self, x: &[f64]) -> Vec<Wall> {
        (0..self.slip.len())
            .map(|i| {
                let state = PaperState {
                    slip: self.slip[i],
                    x_wall: self.x_wall[i],
                    v_wall: self.v_wall[i],
                    f_wall: self.f_wall[i],
                };
                Wall::Paper(PaperWall::from_parts(self.consts, state, x[i]))
            })
            .collect()
    }
}

/// The largest elastic force `|k x_wall|` over the sliders' wall displacements.
fn peak_elastic(x_wall: &[f64], k: f64) -> f64 {
    x_wall.iter().fold(0.0, |m: f64, &x| m.max((k * x).abs()))
}

/// The Kelvin–Voigt–Coulomb walls of every slider: the shared constants and the state as
/// arrays (each step integrates its own events).
#[derive(Debug, Clone)]
struct KvBank {
    consts: KvConsts,
    slip: Vec<bool>,
    dir: Vec<f64>,
    x_wall: Vec<f64>,
}

impl WallBank for KvBank {
    #[inline]
    fn step_row(&mut self, prev: &[f64], now: &[f64]) -> RowSums {
        let n = self.slip.len();
        let (prev, now) = (&prev[..n], &now[..n]);
        let (dir, x_wall) = (&mut self.dir[..n], &mut self.x_wall[..n]);
        let mut sums = RowSums::default();
        for i in 0..n {
            let mut state = KvState {
                slip: self.slip[i],
                dir: dir[i],
                x_wall: x_wall[i],
            };
            let v = self.consts.velocity(now[i] - prev[i]);
            let sample = self.consts.advance(&mut state, v);
            self.slip[i] = state.slip;
            dir[i] = state.dir;
            x_wall[i] = state.x_wall;
            sums.add(&sample);
        }
        sums
    }

    fn peak_elastic(&self, k: f64) -> f64 {
        peak_elastic(&self.x_wall, k)
    }

    fn walls(&self, x: &[f64]) -> Vec<Wall> {
        (0..self.slip.len())
            .map(|i| {
                let state = KvState {
                    slip: self.slip[i],
                    dir: self.dir[i],
                    x_wall: self.x_wall[i],
                };
                Wall::KvCoulomb(KvCoulombWall::from_parts(self.consts, state, x[i]))
            })
            .collect()
    }
}

/// Convergence test of one cycle mean: `change` is its change over the last revolution,
/// `previous` the change before (NaN if none). The change must be within `tol`, and so must
/// the change still to come when the changes shrink geometrically, `|Δ_r| / (1 − q)` with
/// `q = |Δ_r| / |Δ_{r−1}|`; a change below `tol / 1000` passes outright (rounding floor).
pub(crate) fn settled(change: f64, previous: f64, tol: f64) -> bool {
    let d = change.abs();
    if !(d <= tol) {
        return false;
    }
    if d <= 1e-3 * tol {
        return true;
    }
    let q = d / previous.abs();
    q < 1.0 && d / (1.0 - q) <= tol
}

fn run_capsule<B: WallBank>(
    law: &CamLaw,
    params: &WallParams,
    settings: &StickSlipSettings,
    make: impl FnOnce(&[f64]) -> Result<B, CapsuleError>,
) -> Result<StickSlip, CapsuleError> {
    let n = settings.sliders;
    let steps = settings.steps_per_rev;
    let dt = settings.dt();
    let theta: Vec<f64> = (0..steps).map(|j| TAU * j as f64 / steps as f64).collect();
    let phi: Vec<f64> = (0..n).map(|i| slider_phase(i, n)).collect();
    // one revolution of each slider's displacement, exact from the law, sample-major
    // (n · steps is bounded by MAX_SLIDER_STEPS, so this table is at most 32 MB, 64 MB for
    // the step check's run)
    let xs = displacement_table(law, &theta, &phi);
    let row = |j: usize| &xs[j * n..(j + 1) * n];
    let mut walls = make(row(0))?;
    // admissible force scale: what friction can hold, plus a step's viscous and elastic jump
    let v_max = (0..steps)
        .map(|j| {
            let prev = row((j + steps - 1) % steps);
            row(j)
                .iter()
                .zip(prev)
                .fold(0.0, |m: f64, (&x, &p)| m.max((x - p).abs() / dt))
        })
        .fold(0.0, f64::max);
    let scale = params.kv_static_limit() + (params.damping + params.stiffness * dt) * v_max;
    let bound = RUNAWAY_FACTOR * scale;

    // the capsule sums of the current revolution and the walls at its start: all the summary
    // needs, and enough to recompute the last revolution slider by slider
    let mut wall_sum = vec![0.0; steps];
    let mut slider_sum = vec![0.0; steps];
    let mut elastic_sum = vec![0.0; steps];
    let mut slip_total = 0.0;
    let mut peak = 0.0f64;
    let mut start = walls.clone();

    let mut status = SteadyState::MaxRevolutions;
    let mut revolutions = 0;
    let mut prev_means: Option<(f64, f64)> = None;
    let mut prev_changes = (f64::NAN, f64::NAN);
    let mut last_change = f64::NAN;
    let tol = |m: f64| settings.abs_tol + settings.rel_tol * m.abs();
    for rev in 0..settings.max_revolutions {
        start.clone_from(&walls);
        slip_total = 0.0;
        peak = 0.0;
        // sample 0 of the run is the initial state (all zero)
        let first = usize::from(rev == 0);
        for j in first..steps {
            let sums = walls.step_row(row((j + steps - 1) % steps), row(j));
            wall_sum[j] = sums.wall;
            slider_sum[j] = sums.slider;
            elastic_sum[j] = sums.elastic;
            slip_total += sums.slip;
            peak = peak.max(sums.peak);
        }
        peak = peak.max(walls.peak_elastic(params.stiffness));
        revolutions = rev + 1;
        let mean_thrust = mean(&wall_sum);
        let mean_elastic = mean(&elastic_sum);
        if !(mean_thrust.is_finite() && mean_elastic.is_finite() && peak.is_finite()) {
            status = SteadyState::NonFinite;
            break;
        }
        if peak > bound {
            status = SteadyState::Runaway;
            break;
        }
        if let Some((pt, pe)) = prev_means {
            let changes = (mean_thrust - pt, mean_elastic - pe);
            last_change = changes.0;
            if settled(changes.0, prev_changes.0, tol(mean_thrust))
                && settled(changes.1, prev_changes.1, tol(mean_elastic))
            {
                status = SteadyState::Converged;
                break;
            }
            prev_changes = changes;
        }
        prev_means = Some((mean_thrust, mean_elastic));
    }
    // the sliders at the start of the last revolution: the initial sample, or the last
    let first_revolution = revolutions == 1;
    let replay_start = start.walls(row(if first_revolution { 0 } else { steps - 1 }));
    drop(xs);

    let mean_thrust = mean(&wall_sum);
    let (lo, hi) = wall_sum
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
            (lo.min(f), hi.max(f))
        });
    let var = wall_sum
        .iter()
        .map(|&f| (f - mean_thrust) * (f - mean_thrust))
        .sum::<f64>()
        / steps as f64;
    let t0 = (revolutions - 1) as f64 * steps as f64 * dt;
    let summary = StickSlipSummary {
        model: settings.model,
        converged: status == SteadyState::Converged,
        status,
        revolutions,
        sliders: n,
        omega_rad_s: settings.omega,
        steps_per_rev: steps,
        dt_s: dt,
        mean_thrust_n: mean_thrust,
        // 0 − x, not −x: a zero thrust is a zero traction, not −0
        mean_wall_traction_n: 0.0 - mean_thrust,
        mean_slider_force_n: mean(&slider_sum),
        mean_elastic_n: mean(&elastic_sum),
        // std / |mean|, as the ideal model's (NaN at mean 0: undefined)
        ripple_cv: if mean_thrust == 0.0 {
            f64::NAN
        } else {
            var.sqrt() / mean_thrust.abs()
        },
        ripple_half_p2p_n: 0.5 * (hi - lo),
        slip_fraction: slip_total / (n * steps) as f64,
        last_change_n: last_change,
        peak_force_n: peak,
        runaway_bound_n: bound,
        step_check_mean_n: None,
        step_change_n: None,
    };
    let trace = StickSlipTrace {
        time: (0..steps).map(|j| t0 + j as f64 * dt).collect(),
        theta,
        wall_sum,
        slider_sum,
        elastic_sum,
    };
    let replay = Replay {
        law: law.clone(),
        start: replay_start,
        first_revolution,
    };
    Ok(StickSlip {
        summary,
        trace,
        replay,
    })
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stickslip::samples::{SliderCursor, segment_starts};
    use camdesign::{OscarParams, oscar, polyline};

    #[test]
    fn settled_rejects_steady_drift() {
        let tol = 1e-6;
        assert!(settled(0.0, f64::NAN, tol));
        assert!(settled(1e-10, 1e-10, tol), "rounding floor");
        assert!(settled(1e-7, 1e-6, tol), "geometric, ratio 0.1");
        assert!(
            !settled(1.5e-6, 1.6e-6, tol),
            "above the tolerance outright"
        );
        assert!(!settled(1e-6, 1e-6, tol), "steady drift");
    }

    /// The walking table is `CamLaw::h`, bit for bit, on laws of lines and of fillets, with
    /// slider counts that do and do not divide the steps.
    #[test]
    fn displacement_table_is_the_law_bit_for_bit() {
        let deg = |d: f64| d.to_radians();
        let laws = [
            oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap(),
            oscar(0.010, &OscarParams::paper(3, 0.0002)).unwrap(),
            polyline(
                0.010,
                &[(0.0, 0.0), (deg(347.97), 0.01002), (deg(359.22), 0.0)],
                &[0.00015, 0.00015, 0.00015],
            )
            .unwrap(),
        ];
        for law in &laws {
            for (n, steps) in [(12, 3600), (7, 1000), (1, 8), (13, 997)] {
                let theta: Vec<f64> = (0..steps).map(|j| TAU * j as f64 / steps as f64).collect();
                let phi: Vec<f64> = (0..n).map(|i| slider_phase(i, n)).collect();
                let xs = displacement_table(law, &theta, &phi);
                for (j, &th) in theta.iter().enumerate() {
                    for (i, &p) in phi.iter().enumerate() {
                        assert_eq!(
                            xs[j * n + i].to_bits(),
                            law.h(th - p).to_bits(),
                            "n {n}, steps {steps}, j {j}, i {i}"
                        );
                    }
                }
            }
            // any angle, also outside (−2π, 2π) and in random order
            let starts = segment_starts(law);
            let mut c = SliderCursor::default();
            for q in 0..2000 {
                let th = ((q * 7919) % 2000) as f64 * 0.02 - 20.0;
                assert_eq!(c.h(law, &starts, th).to_bits(), law.h(th).to_bits(), "{th}");
            }
        }
    }
}
