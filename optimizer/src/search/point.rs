//! One point of the outer space: the jump LP it poses, the law it builds, that law's exact
//! figures, and how far they are from each nonlinear limit. Shared, thread-safe, by every run
//! of the search (the designs are cached by the point's bits).

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::sync::{Arc, Mutex};

use camdesign::{CamLaw, DriveModel, SliderLoads, TorqueExtreme, polyline_with_laws};
use capsule::IdealThrust;
use capsule::stickslip::{StickSlipSettings, WallModel, simulate_capsule};

use super::{GEOMETRY_SLACK, MARGIN_SLACK, TORQUE_SLACK, mm};
use crate::contact::{ContactFigure, contact_figure};
use crate::lp::{Angles, JumpLp, JumpSolution, LpOutcome, solve_sequential};
use crate::problem::{Family, Objective, Problem};

/// The exact figures of one design that the objective and the nonlinear limits use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Metrics {
    pub(super) asymmetry: f64,
    pub(super) ideal_mean: f64,
    pub(super) ripple_cv: f64,
    /// Exact peak drive torque, N·m.
    pub(super) peak_torque: Option<TorqueExtreme>,
    /// Exact brake torque (magnitude of the most negative motor torque, ≥ 0), N·m.
    pub(super) brake_torque: Option<TorqueExtreme>,
    pub(super) min_margin: Option<f64>,
    pub(super) visco: Option<f64>,
    /// Rocking-moment amplitude, N·m (when the objective or a limit needs it).
    pub(super) rocking: Option<f64>,
    /// The exact largest contact pressure and the yield onset (when a contact limit needs
    /// them); `None` inside where the contact model refuses the design.
    pub(super) contact: Option<Option<ContactFigure>>,
}

/// A design of the outer space, analysed. Nothing here depends on the limits that
/// [`Search::violations`] checks against the metrics (the torque, ripple and rocking bounds),
/// so the re-optimisations that relax one of those share these with the first search.
#[derive(Debug, Clone)]
pub(super) struct Evaluated {
    pub(super) metrics: Metrics,
    pub(super) preload: f64,
    pub(super) solution: JumpSolution,
    pub(super) corners: Vec<(f64, f64)>,
    pub(super) fillets: Vec<f64>,
    /// True when the LP carried the separation bounds on the convex fillets (the design of
    /// the same point without them is the other alternative).
    pub(super) separation_rows: bool,
}

/// The designs of one point: the LP's design without separation rows first, then (when the
/// problem limits the separation margin) the one with them; empty where no law is built.
pub(super) type Alternatives = Arc<Vec<Evaluated>>;

/// Every point evaluated for one jump count, by the bits of its clamped outer point; shared
/// by the runs of a search (and by the searches of relaxed problems).
pub(super) type Designs = Arc<Mutex<HashMap<Vec<u64>, Alternatives>>>;

/// The nonlinear limits, as bits of a mask: a run of the search scores against a subset.
pub(super) mod limit {
    /// `max_motor_torque_mnm`.
    pub const DRIVE: u8 = 1;
    /// `max_brake_torque_mnm`.
    pub const BRAKE: u8 = 2;
    /// `max_ripple_cv`.
    pub const RIPPLE: u8 = 4;
    /// `max_rocking_moment_mnm`.
    pub const ROCKING: u8 = 8;
    /// `min_separation_margin_n`.
    pub const SEPARATION: u8 = 16;
    /// `max_contact_stress_mpa` and `min_yield_margin` (one figure).
    pub const CONTACT: u8 = 32;
}

/// How far a design is from one nonlinear limit.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Miss {
    /// Spec key.
    pub(super) key: &'static str,
    /// The design's figure, in the key's unit.
    pub(super) value: f64,
    /// The limit, in the key's unit.
    pub(super) bound: f64,
    /// The key's unit.
    pub(super) unit: &'static str,
}

/// A point's best design under a set of limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Assessed {
    /// Objective score (larger is better).
    pub(super) score: f64,
    /// Normalised violation of the limits in the mask (0 = meets them).
    pub(super) violation: f64,
    /// Index of the design among the point's alternatives.
    pub(super) alternative: usize,
}

/// A design of the cache, ranked.
#[derive(Debug, Clone)]
pub(super) struct Ranked {
    /// The bits of its clamped outer point.
    pub(super) key: Vec<u64>,
    /// The design.
    pub(super) design: Evaluated,
    /// Its score.
    pub(super) score: f64,
}

/// A jump solution built into a law.
pub(super) struct Built {
    solution: JumpSolution,
    corners: Vec<(f64, f64)>,
    fillets: Vec<f64>,
    law: CamLaw,
}

/// The evaluation context of one jump count.
pub(super) struct Search<'a> {
    pub(super) problem: &'a Problem,
    pub(super) jumps: u32,
    base: JumpLp,
    /// Every design evaluated (shared with the searches of relaxed problems).
    pub(super) designs: Designs,
}

impl<'a> Search<'a> {
    /// A search that looks designs up in (and adds them to) `designs`, which must come from
    /// searches of the same problem up to the torque and ripple bounds.
    pub(super) fn with_designs(problem: &'a Problem, jumps: u32, designs: Designs) -> Search<'a> {
        let c = &problem.capsule;
        let l = &problem.limits;
        let period = mm(TAU * c.pitch_radius / jumps as f64);
        let (ratio, share) = match problem.family {
            Family::Oscar => (vec![1.0], vec![1.0]),
            Family::FallChain { segments } => {
                (vec![1.0; segments], vec![1.0 / segments as f64; segments])
            }
        };
        let slope = |angle: f64| c.inner_radius * angle.tan() / c.pitch_radius;
        let base = JumpLp {
            period,
            stroke: if l.stroke_min == l.stroke_max {
                (mm(l.stroke_min), mm(l.stroke_max))
            } else {
                (
                    mm(l.stroke_min) * (1.0 + GEOMETRY_SLACK),
                    mm(l.stroke_max) * (1.0 - GEOMETRY_SLACK),
                )
            },
            fall_slope_max: slope(l.max_fall_angle) * (1.0 - GEOMETRY_SLACK),
            rise_slope_max: slope(l.max_rise_angle) * (1.0 - GEOMETRY_SLACK),
            separation_bounds: vec![None; ratio.len()],
            fall_ratio: ratio,
            fall_share: share,
            min_blend: mm(l.min_blend) * (1.0 + GEOMETRY_SLACK),
            min_crest: mm(problem.min_crest_radius()) * (1.0 + GEOMETRY_SLACK),
            min_dwell: l.min_dwell_fraction * period * (1.0 + GEOMETRY_SLACK),
        };
        Search {
            problem,
            jumps,
            base,
            designs,
        }
    }

    pub(super) fn preload_of(&self, u: f64) -> f64 {
        let l = &self.problem.limits;
        l.preload_min + u.clamp(0.0, 1.0) * (l.preload_max - l.preload_min)
    }

    /// Whether the preload is chosen exactly for each law rather than searched: for the
    /// min-peak-torque objective where nothing else depends on the preload (the oscar family,
    /// whose LP does not use it, and no brake, separation, rocking or contact limit). The motor torque
    /// at every angle is affine in the preload (each slider's force is `P + k h` plus terms
    /// free of `P`, times a factor of the angle), so the peak drive torque is a maximum of
    /// affine functions of `P`, convex, and a golden-section search over the preload range
    /// finds its minimum to round-off. Widening the range can then only lower it.
    pub(super) fn exact_preload(&self) -> bool {
        let p = self.problem;
        let l = &p.limits;
        p.objective == Objective::MinPeakTorque
            && l.preload_max > l.preload_min
            && p.family == Family::Oscar
            && l.max_brake_torque.is_none()
            && l.min_separation_margin.is_none()
            && l.max_rocking_moment.is_none()
            && l.max_contact_stress.is_none()
            && l.min_yield_margin.is_none()
    }

    /// The preload in the limits' range with the least exact peak drive torque for `law`
    /// (see [`Search::exact_preload`]): golden-section search on the convex peak, to
    /// `1e-12` of the range, the lower preload on ties.
    fn best_preload(&self, law: &CamLaw) -> f64 {
        let p = self.problem;
        let c = &p.capsule;
        let l = &p.limits;
        let peak = |preload: f64| {
            let loads = SliderLoads { preload, ..c.loads };
            DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius)
                .map_or(f64::INFINITY, |m| m.peak_drive(c.omega).value)
        };
        let (mut a, mut b) = (l.preload_min, l.preload_max);
        let tol = 1e-12 * (b - a);
        // a convex peak that does not fall from an end falls nowhere beyond it: most laws
        // are settled by two evaluations at one end
        let lo = peak(a);
        if peak(a + tol) >= lo {
            return a;
        }
        let hi = peak(b);
        if peak(b - tol) >= hi {
            return b;
        }
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c1, mut c2) = (b - g * (b - a), a + g * (b - a));
        let (mut f1, mut f2) = (peak(c1), peak(c2));
        while b - a > tol {
            if f1 <= f2 {
                (b, c2, f2) = (c2, c1, f1);
                c1 = b - g * (b - a);
                f1 = peak(c1);
            } else {
                (a, c1, f1) = (c1, c2, f2);
                c2 = a + g * (b - a);
                f2 = peak(c2);
            }
        }
        let mut best = (if f1 <= f2 { c1 } else { c2 }, f1.min(f2));
        for (end, f) in [(l.preload_min, lo), (l.preload_max, hi)] {
            if f <= best.1 {
                best = (end, f);
            }
        }
        best.0
    }

    /// Whether the outer space has a third coordinate, the dwell: for the objectives that are
    /// not served by the LP's longest rise (min-ripple, min-peak-torque), more dwell than the
    /// least can be better, so the outer search chooses it.
    pub(super) fn searches_dwell(&self) -> bool {
        matches!(
            self.problem.objective,
            Objective::MinRipple | Objective::MinPeakTorque | Objective::MinRocking
        )
    }

    /// The LP for a point of the outer space: fall shape, preload and dwell (`0` = the least
    /// dwell the limits allow, `1` = half the jump period).
    fn lp_for(&self, shape: f64, preload: f64, dwell: f64, fillet: f64) -> JumpLp {
        let mut lp = self.base.clone();
        let shape = shape.clamp(0.0, 1.0);
        let extra = (0.5 * lp.period - lp.min_dwell).max(0.0);
        lp.min_dwell += dwell.clamp(0.0, 1.0) * extra;
        // the fillet floor: an absolute radius (a quarter of the period times the coordinate
        // squared), so that a floor one limit set reaches is the same radius in another
        let floor = 0.25 * lp.period * fillet.clamp(0.0, 1.0).powi(2);
        lp.min_blend = lp.min_blend.max(floor * (1.0 + GEOMETRY_SLACK));
        lp.min_crest = lp.min_crest.max(lp.min_blend);
        match self.problem.family {
            Family::Oscar => {
                // the fall's slope from the least that still makes the stroke within a jump
                // (the fall takes the whole period) to the limit, geometrically: an absolute
                // range, so that a fall one limit set allows is in the family of every looser
                // one, with the same resolution at every steepness
                let least = (lp.stroke.0 / lp.period).min(lp.fall_slope_max);
                let slope = if self.problem.objective == Objective::MinPeakTorque {
                    // up to a fixed 89° (the limit's slope beyond it), so that a looser fall
                    // limit keeps every point of a tighter one: this objective's optimum is
                    // inside the range, not at the limit
                    let top = lp.fall_slope_max
                        * (89f64.to_radians().tan()
                            / self.problem.limits.max_fall_angle.tan().max(1e-9))
                        .max(1.0);
                    (least * (top / least).powf(shape)).min(lp.fall_slope_max)
                } else {
                    least * (lp.fall_slope_max / least).powf(shape)
                };
                lp.fall_ratio = vec![(slope / lp.fall_slope_max).min(1.0)];
            }
            Family::FallChain { segments } => {
                // slope ∝ (F0 + k h)^(−p), p = 3 (1 − shape): shape 1 is the straight fall
                let p = 3.0 * (1.0 - shape);
                let k = self.problem.capsule.loads.spring_rate;
                let h_top = self.problem.limits.stroke_max;
                let force =
                    |j: usize| preload + k * h_top * (1.0 - (j as f64 + 0.5) / segments as f64);
                let bottom = force(segments - 1);
                lp.fall_ratio = (0..segments)
                    .map(|j| (bottom / force(j)).powf(p).min(1.0))
                    .collect();
            }
        }
        lp
    }

    fn separation_bounds(
        &self,
        preload: f64,
        sol: Option<&JumpSolution>,
        a: &Angles,
        lp: &JumpLp,
    ) -> Vec<Option<f64>> {
        let c = &self.problem.capsule;
        let lim = &self.problem.limits;
        let m = lp.pieces();
        let mut out = vec![None; m];
        let (Some(margin), true) = (lim.min_separation_margin, c.loads.mass > 0.0) else {
            return out;
        };
        let l = &c.loads;
        let inertia = l.mass * c.omega * c.omega * c.pitch_radius * c.pitch_radius; // N·m
        let fr = l.wall_friction + l.guide_friction;
        let convex = JumpLp::convex_corners(a);
        // heights of the corners, m
        let (h_top, h_c): (f64, Vec<f64>) = match sol {
            Some(s) => {
                let mut h = s.h;
                let mut hc = Vec::new();
                for j in 0..m - 1 {
                    h -= s.hj[j];
                    hc.push(h / 1e3);
                }
                (s.h / 1e3, hc)
            }
            None => (
                lim.stroke_min,
                (1..m)
                    .map(|j| lim.stroke_min * (1.0 - j as f64 / m as f64))
                    .collect(),
            ),
        };
        let bound = |a_force: f64, cos_a: f64| {
            let avail = a_force - margin - MARGIN_SLACK;
            (avail > 0.0).then(|| mm(inertia / (cos_a.powi(3) * avail)))
        };
        // the crest: both tangent points (rise side retracting, fall side advancing)
        let rho_b = sol.map_or(lp.min_blend, |s| s.rho[1]) / 1e3;
        let top = h_top - rho_b * (1.0 - a.falls[0].cos().min(a.rise.cos()));
        let fall_side = bound(preload + l.spring_rate * top - fr, a.falls[0].cos());
        let rise_side = bound(preload + l.spring_rate * top + fr, a.rise.cos());
        out[0] = match (fall_side, rise_side) {
            (Some(x), Some(y)) => Some(x.max(y)),
            _ => None,
        };
        for j in 0..m - 1 {
            if convex[2 + j] {
                out[1 + j] = bound(preload + l.spring_rate * h_c[j] - fr, a.falls[j + 1].cos());
            }
        }
        out
    }

    /// Corners and fillets of the whole law (rad, m) from a jump solution.
    pub(super) fn law_of(&self, s: &JumpSolution) -> (Vec<(f64, f64)>, Vec<f64>) {
        let r_p = self.problem.capsule.pitch_radius;
        let m = s.l.len();
        let mut corners = Vec::new();
        let mut fillets = Vec::new();
        let to = |x_mm: f64| x_mm / 1e3 / r_p;
        let no_dwell = s.lw < 1e-9;
        for j in 0..self.jumps {
            let o = j as f64 * self.base.period;
            corners.push((to(o), 0.0));
            fillets.push(
                if no_dwell {
                    s.rho[0].max(s.rho[m + 1])
                } else {
                    s.rho[0]
                } / 1e3,
            );
            let mut x = o + s.lr;
            let mut h = s.h;
            corners.push((to(x), h / 1e3));
            fillets.push(s.rho[1] / 1e3);
            for i in 0..m {
                x += s.l[i];
                h -= s.hj[i];
                if i + 1 < m {
                    corners.push((to(x), h / 1e3));
                    fillets.push(s.rho[2 + i] / 1e3);
                }
            }
            if !no_dwell {
                corners.push((to(x), 0.0));
                fillets.push(s.rho[m + 1] / 1e3);
            }
        }
        (corners, fillets)
    }

    pub(super) fn metrics(&self, law: &CamLaw, preload: f64, steps_check: bool) -> Metrics {
        let p = self.problem;
        let c = &p.capsule;
        let duty = law.duty();
        let ideal = IdealThrust::new(law, c.sliders, c.loads.wall_friction, c.wall_loss);
        let loads = SliderLoads { preload, ..c.loads };
        let need_drive =
            p.limits.max_motor_torque.is_some() || p.objective == Objective::MinPeakTorque;
        let need_brake = p.limits.max_brake_torque.is_some();
        let need_sep = p.limits.min_separation_margin.is_some();
        let unbounded = TorqueExtreme {
            value: f64::INFINITY,
            at_theta: 0.0,
            gap: 0.0,
        };
        let (peak_torque, brake_torque, min_margin) =
            match DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius) {
                Ok(model) => {
                    let (drive, brake) = match (need_drive, need_brake) {
                        (true, true) => {
                            let (d, b) = model.peak_drive_and_brake(c.omega);
                            (Some(d), Some(b))
                        }
                        (true, false) => (Some(model.peak_drive(c.omega)), None),
                        (false, true) => (None, Some(model.peak_brake(c.omega))),
                        (false, false) => (None, None),
                    };
                    // the brake as a magnitude
                    let brake = brake.map(|b| TorqueExtreme {
                        value: (-b.value).max(0.0),
                        ..b
                    });
                    (
                        drive,
                        brake,
                        need_sep.then(|| model.separation(c.omega).min_margin),
                    )
                }
                Err(_) => (
                    need_drive.then_some(unbounded),
                    need_brake.then_some(unbounded),
                    need_sep.then_some(f64::NEG_INFINITY),
                ),
            };
        let visco = (p.objective == Objective::ViscoelasticThrust).then(|| {
            let mut s = StickSlipSettings::new(WallModel::KvCoulomb, c.sliders, c.omega);
            s.steps_per_rev = if steps_check { 3600 } else { 720 };
            s.step_check = steps_check;
            match simulate_capsule(law, &c.wall, &s) {
                Ok(run) if run.summary.converged => run.summary.mean_thrust_n,
                _ => f64::NEG_INFINITY,
            }
        });
        let rocking = (p.objective == Objective::MinRocking
            || p.limits.max_rocking_moment.is_some())
        .then(|| crate::rocking::rocking_amplitude(law, c.sliders, c.loads.mass, c.omega));
        let contact = (p.limits.max_contact_stress.is_some()
            || p.limits.min_yield_margin.is_some())
        .then(|| contact_figure(c, law, preload).ok());
        Metrics {
            contact,
            rocking,
            asymmetry: duty.asymmetry(),
            ideal_mean: ideal.mean,
            ripple_cv: ideal.ripple_cv().unwrap_or(f64::INFINITY),
            peak_torque,
            brake_torque,
            min_margin,
            visco,
        }
    }

    pub(super) fn score(&self, m: &Metrics, preload: f64) -> f64 {
        let base = match self.problem.objective {
            Objective::Asymmetry => m.asymmetry,
            Objective::IdealThrust => m.ideal_mean,
            Objective::ViscoelasticThrust => m.visco.unwrap_or(f64::NEG_INFINITY),
            Objective::MinRipple => -m.ripple_cv,
            Objective::MinPeakTorque => -m.peak_torque.map_or(f64::INFINITY, |t| t.value),
            Objective::MinRocking => -m.rocking.unwrap_or(f64::INFINITY) / self.rocking_unit(),
        };
        // ties go to the lower preload (less torque, same geometry)
        base - 1e-9 * preload / self.problem.limits.preload_max.max(1.0)
    }

    /// The moment the rocking objective is scored in, N·m: `m ω² r_p H_max` (the sliders'
    /// mass at the speed over the pitch radius and the stroke), so that the search's cost is
    /// of order 1 whatever the units make of it (its convergence test is absolute).
    pub(super) fn rocking_unit(&self) -> f64 {
        let c = &self.problem.capsule;
        let unit =
            c.loads.mass * c.omega * c.omega * c.pitch_radius * self.problem.limits.stroke_max;
        if unit > 0.0 { unit } else { 1.0 }
    }

    /// True when a design's figures are cheap (closed forms of the law only: no torque,
    /// separation, rocking or viscoelastic simulation), so the search can afford more starts.
    pub(super) fn cheap(&self) -> bool {
        let p = self.problem;
        let l = &p.limits;
        !(l.max_motor_torque.is_some()
            || l.max_brake_torque.is_some()
            || l.min_separation_margin.is_some()
            || l.max_rocking_moment.is_some()
            || l.max_contact_stress.is_some()
            || l.min_yield_margin.is_some()
            || matches!(
                p.objective,
                Objective::MinPeakTorque | Objective::MinRocking | Objective::ViscoelasticThrust
            ))
    }

    /// Whether the search, for the problem with only the limits in `mask`, moves a floor under
    /// the fillet radii: where the rocking moment or the contact stress is limited, or the
    /// rocking or the peak torque minimised, on a law with fillets (the LP alone takes the
    /// smallest fillets, whose accelerations rock the capsule most, whose corners load the
    /// motor most and whose crest presses the tip hardest).
    pub(super) fn searches_fillets_under(&self, mask: u8) -> bool {
        let p = self.problem;
        !p.laws.is_smooth()
            && (mask & (limit::ROCKING | limit::CONTACT) != 0
                || matches!(
                    p.objective,
                    Objective::MinRocking | Objective::MinPeakTorque
                ))
    }

    /// Whether anything the search scores or checks, for the problem with only the limits in
    /// `mask`, depends on the preload: a torque limit or objective, or the separation margin,
    /// or the fall chain's shape, over a preload range that is not a single value (and the
    /// preload is not chosen exactly, see [`Search::exact_preload`]). Elsewhere the least
    /// preload is as good as any (the score prefers it on ties). A limit set of the search
    /// with some limits dropped searches the space that problem would.
    pub(super) fn preload_matters_under(&self, mask: u8) -> bool {
        let p = self.problem;
        let l = &p.limits;
        l.preload_max > l.preload_min
            && !self.exact_preload()
            && (matches!(p.family, Family::FallChain { .. })
                || mask & (limit::DRIVE | limit::BRAKE | limit::SEPARATION) != 0
                || p.objective == Objective::MinPeakTorque)
    }

    /// The nonlinear limits the problem sets, as a mask of [`limit`] bits.
    pub(super) fn active_limits(&self) -> u8 {
        let l = &self.problem.limits;
        let mut mask = 0;
        for (bit, on) in [
            (limit::DRIVE, l.max_motor_torque.is_some()),
            (limit::BRAKE, l.max_brake_torque.is_some()),
            (limit::RIPPLE, l.max_ripple_cv.is_some()),
            (limit::ROCKING, l.max_rocking_moment.is_some()),
            (limit::SEPARATION, l.min_separation_margin.is_some()),
            (
                limit::CONTACT,
                l.max_contact_stress.is_some() || l.min_yield_margin.is_some(),
            ),
        ] {
            if on {
                mask |= bit;
            }
        }
        mask
    }

    /// Violations (normalised, 0 when met) of the nonlinear limits in `mask`, with each miss.
    pub(super) fn violations(&self, m: &Metrics, mask: u8) -> (f64, Vec<Miss>) {
        let l = &self.problem.limits;
        let mut v = 0.0;
        let mut misses = Vec::new();
        let on = |bit: u8| mask & bit != 0;
        for (bit, key, max, t) in [
            (
                limit::DRIVE,
                "max_motor_torque_mnm",
                l.max_motor_torque,
                m.peak_torque,
            ),
            (
                limit::BRAKE,
                "max_brake_torque_mnm",
                l.max_brake_torque,
                m.brake_torque,
            ),
        ] {
            if let (true, Some(max), Some(t)) = (on(bit), max, t) {
                // the proven bound of the true extreme, against the limit less a slack
                let over = t.value + t.gap - max * (1.0 - TORQUE_SLACK);
                if over > 0.0 {
                    v += (over / max.max(1e-6)).min(1e6);
                    misses.push(Miss {
                        key,
                        value: (t.value + t.gap) * 1e3,
                        bound: max * 1e3,
                        unit: "mN·m",
                    });
                }
            }
        }
        if let (true, Some(max)) = (on(limit::RIPPLE), l.max_ripple_cv)
            && m.ripple_cv > max * (1.0 - GEOMETRY_SLACK)
        {
            v += ((m.ripple_cv - max * (1.0 - GEOMETRY_SLACK)) / max.max(1e-6)).min(1e6);
            misses.push(Miss {
                key: "max_ripple_cv",
                value: m.ripple_cv,
                bound: max,
                unit: "",
            });
        }
        if let (true, Some(max), Some(r)) = (on(limit::ROCKING), l.max_rocking_moment, m.rocking)
            && r > max * (1.0 - TORQUE_SLACK)
        {
            v += ((r - max * (1.0 - TORQUE_SLACK)) / max).min(1e6);
            misses.push(Miss {
                key: "max_rocking_moment_mnm",
                value: r * 1e3,
                bound: max * 1e3,
                unit: "mN·m",
            });
        }
        if let (true, Some(min), Some(g)) =
            (on(limit::SEPARATION), l.min_separation_margin, m.min_margin)
            && g < min + MARGIN_SLACK
        {
            v += (min + MARGIN_SLACK - g).min(1e6);
            misses.push(Miss {
                key: "min_separation_margin_n",
                value: g,
                bound: min,
                unit: "N",
            });
        }
        if on(limit::CONTACT)
            && let Some(figure) = m.contact
        {
            // a design the contact model refuses (a crest no rounder than the tip) misses
            // every contact limit by a large margin
            let (bound, margin) =
                figure.map_or((f64::INFINITY, 0.0), |f| (f.bound, f.yield_margin()));
            if let Some(max) = l.max_contact_stress
                && bound > max * (1.0 - TORQUE_SLACK)
            {
                v += ((bound - max * (1.0 - TORQUE_SLACK)) / max).min(1e6);
                misses.push(Miss {
                    key: "max_contact_stress_mpa",
                    value: bound * 1e-6,
                    bound: max * 1e-6,
                    unit: "MPa",
                });
            }
            if let Some(min) = l.min_yield_margin
                && margin < min * (1.0 + TORQUE_SLACK)
            {
                v += ((min * (1.0 + TORQUE_SLACK) - margin) / min).min(1e6);
                misses.push(Miss {
                    key: "min_yield_margin",
                    value: margin,
                    bound: min,
                    unit: "",
                });
            }
        }
        (v, misses)
    }

    /// The best design of a point's alternatives under the limits in `mask`: the best score
    /// among those that meet them, else the least violation (`None` where no law was built).
    /// The design with separation rows counts only where `mask` holds the separation limit,
    /// so a run that ignores separation scores exactly what the problem without it scores.
    pub(super) fn assess(&self, alts: &[Evaluated], mask: u8) -> Option<Assessed> {
        let mut best: Option<Assessed> = None;
        for (i, e) in alts.iter().enumerate() {
            if e.separation_rows && mask & limit::SEPARATION == 0 {
                continue;
            }
            let score = self.score(&e.metrics, e.preload);
            let score = if score.is_finite() { score } else { -1e2 };
            let (violation, _) = self.violations(&e.metrics, mask);
            let a = Assessed {
                score,
                violation,
                alternative: i,
            };
            let better = match best {
                None => true,
                Some(b) => {
                    if (a.violation == 0.0) != (b.violation == 0.0) {
                        a.violation == 0.0
                    } else if a.violation == 0.0 {
                        a.score > b.score
                    } else {
                        a.violation < b.violation
                    }
                }
            };
            if better {
                best = Some(a);
            }
        }
        best
    }

    /// Solves the LP for an outer point and builds its law.
    pub(super) fn design(
        &self,
        shape: f64,
        preload: f64,
        dwell: f64,
        fillet: f64,
        separation_rows: bool,
    ) -> Result<Built, Box<LpOutcome>> {
        let mut lp = self.lp_for(shape, preload, dwell, fillet);
        let cold = Angles {
            rise: (lp.stroke.0 / (0.8 * lp.period)).atan(),
            falls: lp
                .fall_ratio
                .iter()
                .map(|r| (r * lp.fall_slope_max).atan())
                .collect(),
        };
        // always the same start: the sequential LP can settle on different fixed points from
        // different starts, and a point of the outer space must give one design whatever was
        // evaluated before it (a warm start from the last point halves the LP rounds but makes
        // the design depend on the search's history)
        let start = cold;
        let lp_for_bounds = lp.clone();
        let laws = &self.problem.laws;
        let out = if laws.is_lines() {
            solve_sequential(&mut lp, start, |s, a| {
                if separation_rows {
                    self.separation_bounds(preload, s, a, &lp_for_bounds)
                } else {
                    vec![None; lp_for_bounds.pieces()]
                }
            })
            .0
        } else {
            crate::smooth_jump::solve(&lp, laws)
        };
        match out {
            LpOutcome::Solved(s) => {
                let (corners, fillets) = self.law_of(&s);
                let pieces = laws.for_pieces(&corners);
                match polyline_with_laws(
                    self.problem.capsule.pitch_radius,
                    &corners,
                    &fillets,
                    &pieces,
                ) {
                    Ok(law) => Ok(Built {
                        solution: s,
                        corners,
                        fillets,
                        law,
                    }),
                    Err(e) => Err(Box::new(LpOutcome::Failed(e.to_string()))),
                }
            }
            other => Err(Box::new(other)),
        }
    }

    /// Up to `n` designs of the cache that meet the limits in `mask`, best score first (ties
    /// by the point's bits, so the order does not depend on how the cache was filled).
    pub(super) fn best_feasible(&self, mask: u8, n: usize) -> Vec<Ranked> {
        let designs = self.designs.lock().expect("no panic holds the lock");
        let mut all: Vec<Ranked> = designs
            .iter()
            .filter_map(|(key, alts)| {
                let a = self.assess(alts, mask)?;
                (a.violation == 0.0 && a.score > -1e2).then(|| Ranked {
                    key: key.clone(),
                    design: alts[a.alternative].clone(),
                    score: a.score,
                })
            })
            .collect();
        all.sort_by(|a, b| b.score.total_cmp(&a.score).then(a.key.cmp(&b.key)));
        all.truncate(n);
        all
    }

    /// The design of the cache nearest to meeting the limits in `mask` (least normalised
    /// violation), with its misses; `None` when no law was built.
    pub(super) fn nearest_miss(&self, mask: u8) -> Option<(f64, Vec<Miss>)> {
        let designs = self.designs.lock().expect("no panic holds the lock");
        let mut best: Option<(f64, &Vec<u64>, Vec<Miss>)> = None;
        for (key, alts) in designs.iter() {
            let Some(a) = self.assess(alts, mask) else {
                continue;
            };
            let closer = best
                .as_ref()
                .is_none_or(|(v, k, _)| a.violation < *v || (a.violation == *v && key < *k));
            if closer {
                let (_, misses) = self.violations(&alts[a.alternative].metrics, mask);
                best = Some((a.violation, key, misses));
            }
        }
        best.map(|(v, _, m)| (v, m))
    }

    /// The designs of the point `u` (clamped into the unit box), looked up or made and cached.
    pub(super) fn point(&self, u: &[f64]) -> Alternatives {
        let key: Vec<u64> = u.iter().map(|&x| x.clamp(0.0, 1.0).to_bits()).collect();
        if let Some(p) = self
            .designs
            .lock()
            .expect("no panic holds the lock")
            .get(&key)
        {
            return Arc::clone(p);
        }
        let p = Arc::new(self.alternatives(u));
        self.designs
            .lock()
            .expect("no panic holds the lock")
            .entry(key)
            .or_insert(p)
            .clone()
    }

    /// Designs and analyses the clamped point `u`: the LP's design without separation rows,
    /// and, when the separation margin is limited on a lines law and that design breaks it,
    /// the design whose convex fillets carry the separation bounds (a conservative lower bound
    /// on their radii, so it can be worse than the first where that one keeps contact).
    fn alternatives(&self, u: &[f64]) -> Vec<Evaluated> {
        let (shape, pu) = (u[0].clamp(0.0, 1.0), u[1].clamp(0.0, 1.0));
        let dwell = u.get(2).copied().unwrap_or(0.0).clamp(0.0, 1.0);
        let fillet = u.get(3).copied().unwrap_or(0.0).clamp(0.0, 1.0);
        let exact = self.exact_preload();
        let preload = if exact {
            self.problem.limits.preload_min
        } else {
            self.preload_of(pu)
        };
        let with_rows = self.problem.limits.min_separation_margin.is_some()
            && self.problem.laws.is_lines()
            && self.problem.capsule.loads.mass > 0.0;
        let mut out = Vec::new();
        for rows in [false, true] {
            // the design with separation rows only where the one without breaks the margin
            let needed = out.first().is_none_or(|e: &Evaluated| {
                let (_, misses) = self.violations(&e.metrics, limit::SEPARATION);
                !misses.is_empty()
            });
            if rows && !(with_rows && needed) {
                continue;
            }
            if let Ok(Built {
                solution,
                corners,
                fillets,
                law,
            }) = self.design(shape, preload, dwell, fillet, rows)
            {
                let preload = if exact {
                    self.best_preload(&law)
                } else {
                    preload
                };
                out.push(Evaluated {
                    metrics: self.metrics(&law, preload, false),
                    preload,
                    solution,
                    corners,
                    fillets,
                    separation_rows: rows,
                });
            }
        }
        out
    }
}
