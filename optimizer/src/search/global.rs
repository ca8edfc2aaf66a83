//! The global outer search: a deterministic space-filling set of starts over the outer box,
//! evaluated in parallel, then Nelder–Mead refinements (argmin) from the best starts under the
//! problem's nonlinear limits, under none of them (the free optimum) and under each set with
//! one limit dropped, then a final polish from the best verified-feasible design.
//!
//! Every point's designs are a pure function of the point (the LP starts from the same
//! angles whatever was evaluated before), cached by the point's bits, so the set of evaluated
//! designs — and so the result, chosen from all of them by score with the point's bits as the
//! tie-break — is the same for any number of threads.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use std::sync::Mutex;

use rayon::prelude::*;

use super::point::{Search, limit};
use crate::outcome::SearchStop;

/// Nelder–Mead iteration budget of one refinement run.
const MAX_ITERS: u64 = 200;
/// Refinements started per limit set, from its best distinct starts.
const RUNS_PER_SET: usize = 4;
/// Weight of the normalised violation (and of a step outside the unit box) in a run's cost.
const PENALTY: f64 = 10.0;

/// The default number of space-filling starts (`[optimize] starts`).
pub const DEFAULT_STARTS: usize = 256;

/// The default for `min-peak-torque`, whose objective (a maximum over the revolution of a law
/// with searched fillets) has more local minima than the others: with 256 starts a relaxed
/// limit found a law 2.8 % worse than the tighter one's on random limit sets, with 1024 none
/// of 24 pairs did (and each start of it is cheap beside the refinements).
pub const DEFAULT_STARTS_PEAK_TORQUE: usize = 1024;

/// What the global search did for one jump count.
#[derive(Debug, Clone)]
pub(super) struct GlobalRun {
    /// Why each refinement stopped, in a fixed order.
    pub(super) stops: Vec<SearchStop>,
    /// Space-filling starts evaluated.
    pub(super) starts: usize,
    /// Refinement runs.
    pub(super) refinements: usize,
}

/// Points of the scan of one coordinate in a sweep (cheap, costly figures).
const SCAN_POINTS: (usize, usize) = (64, 16);
/// Coordinate sweeps after the refinements.
const SWEEPS: usize = 2;
/// Golden-section steps between two scan points (to about 1e-10 of the coordinate).
const GOLDEN_STEPS: usize = 40;

/// Moves coordinate `i` of `p` to the best point of a scan of `n + 1` points over [0, 1] and
/// a golden-section search between the scan points beside it (the others fixed).
fn sweep(cost: &RunCost, p: &mut [f64], i: usize, n: usize) {
    let at = |x: f64, p: &[f64]| {
        let mut q = p.to_vec();
        q[i] = x;
        cost.at(&q)
    };
    let xs: Vec<f64> = (0..=n).map(|j| j as f64 / n as f64).collect();
    let vals: Vec<f64> = xs.par_iter().map(|&x| at(x, p)).collect();
    let (mut best_x, mut best_v) = (p[i], at(p[i], p));
    for (&x, &v) in xs.iter().zip(&vals) {
        if v < best_v {
            (best_x, best_v) = (x, v);
        }
    }
    // around the best scan point (or the current point, where the scan found nothing better)
    let h = 1.0 / n as f64;
    let (mut a, mut b) = ((best_x - h).max(0.0), (best_x + h).min(1.0));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut e) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fe) = (at(c, p), at(e, p));
    for _ in 0..GOLDEN_STEPS {
        if fc < fe {
            (b, e, fe) = (e, c, fc);
            c = b - g * (b - a);
            fc = at(c, p);
        } else {
            (a, c, fc) = (c, e, fe);
            e = a + g * (b - a);
            fe = at(e, p);
        }
    }
    for (x, v) in [(c, fc), (e, fe)] {
        if v < best_v {
            (best_x, best_v) = (x, v);
        }
    }
    p[i] = best_x;
}

/// The outer coordinates a search moves, and the value of the ones it does not.
#[derive(Debug, Clone)]
pub(super) struct Space {
    /// Indices of the moving coordinates in the full point (fall shape, preload, dwell,
    /// fillet floor).
    active: Vec<usize>,
    /// The full point's fixed values (the preload coordinate 0, the least preload, where
    /// nothing depends on the preload).
    template: Vec<f64>,
}

impl Space {
    /// The space the problem with only the limits in `mask` searches: so that a limit set
    /// with a limit dropped repeats that problem's search point for point.
    pub(super) fn of(search: &Search, mask: u8) -> Space {
        let mut active = vec![0];
        if search.preload_matters_under(mask) {
            active.push(1);
        }
        if search.searches_dwell() {
            active.push(2);
        }
        if search.searches_fillets_under(mask) {
            active.push(3);
        }
        Space {
            active,
            template: vec![1.0, 0.0, 0.0, 0.0],
        }
    }

    fn dims(&self) -> usize {
        self.active.len()
    }

    /// The full point of active coordinates `p` (not clamped).
    fn full(&self, p: &[f64]) -> Vec<f64> {
        let mut u = self.template.clone();
        for (&i, &x) in self.active.iter().zip(p) {
            u[i] = x;
        }
        u
    }

    /// The space-filling starts: the box's corners, its centre and `n` Halton points
    /// (bases 2, 3, 5, 7), as full points.
    fn starts(&self, n: usize) -> Vec<Vec<f64>> {
        let d = self.dims();
        let mut pts: Vec<Vec<f64>> = (0..1usize << d)
            .map(|c| (0..d).map(|i| ((c >> i) & 1) as f64).collect())
            .collect();
        pts.push(vec![0.5; d]);
        const BASES: [u64; 4] = [2, 3, 5, 7];
        for k in 1..=n as u64 {
            pts.push((0..d).map(|i| radical_inverse(k, BASES[i])).collect());
        }
        pts.iter().map(|p| self.full(p)).collect()
    }
}

/// The van der Corput radical inverse of `k` in `base`, in [0, 1).
fn radical_inverse(mut k: u64, base: u64) -> f64 {
    let (mut inv, mut f) = (0.0, 1.0 / base as f64);
    while k > 0 {
        inv += (k % base) as f64 * f;
        k /= base;
        f /= base as f64;
    }
    inv
}

/// A run's cost: minus the score of the point's best design under the run's limits, plus the
/// penalty of their violation and of a step outside the unit box.
/// It also keeps the best point it met that meets the problem's own limits (`full`), where a
/// finishing polish starts.
struct RunCost<'s, 'a> {
    search: &'s Search<'a>,
    space: &'s Space,
    mask: u8,
    full: u8,
    best: Mutex<Option<(f64, Vec<f64>)>>,
}

impl<'s, 'a> RunCost<'s, 'a> {
    fn new(search: &'s Search<'a>, space: &'s Space, mask: u8, full: u8) -> Self {
        RunCost {
            search,
            space,
            mask,
            full,
            best: Mutex::new(None),
        }
    }

    fn at(&self, p: &[f64]) -> f64 {
        let outside: f64 = p.iter().map(|&x| (x - x.clamp(0.0, 1.0)).abs()).sum();
        let alts = self.search.point(&self.space.full(p));
        let scored = self.search.assess(&alts, self.mask);
        let full = if self.full == self.mask {
            scored
        } else {
            self.search.assess(&alts, self.full)
        };
        if outside == 0.0
            && let Some(f) = full
            && f.violation == 0.0
            && f.score > -1e2
        {
            let mut best = self.best.lock().expect("no panic holds the lock");
            // ties by the point, so the record does not depend on the order of evaluation
            let better = best
                .as_ref()
                .is_none_or(|(s, q)| f.score > *s || (f.score == *s && p < q.as_slice()));
            if better {
                *best = Some((f.score, p.to_vec()));
            }
        }
        match scored {
            None => 1e3 + outside,
            Some(a) => -a.score + PENALTY * a.violation + PENALTY * outside,
        }
    }

    fn best(self) -> Option<(f64, Vec<f64>)> {
        self.best.into_inner().expect("no panic holds the lock")
    }
}

/// The best point a run met that meets the problem's limits: its score and active coordinates.
type RunBest = Option<(f64, Vec<f64>)>;

/// One Nelder–Mead refinement from `start` (active coordinates) with initial steps `step`,
/// under the limits `mask`; with the best point it met that meets the limits `full`.
fn refine(
    search: &Search,
    space: &Space,
    (mask, full): (u8, u8),
    start: &[f64],
    step: f64,
) -> (SearchStop, RunBest) {
    let d = start.len();
    let mut simplex = vec![start.to_vec()];
    for i in 0..d {
        let mut v = start.to_vec();
        v[i] = if v[i] + step <= 1.0 {
            v[i] + step
        } else {
            v[i] - step
        };
        simplex.push(v);
    }
    let cost = RunCost::new(search, space, mask, full);
    // the start itself is a point of the run
    cost.at(start);
    let cost = std::sync::Arc::new(cost);
    let stop = match NelderMead::new(simplex).with_sd_tolerance(1e-11) {
        Ok(nm) => match Executor::new(Shared(std::sync::Arc::clone(&cost)), nm)
            .configure(|s| s.max_iters(MAX_ITERS))
            .run()
        {
            Ok(res) => SearchStop::from_status(res.state().get_termination_status()),
            Err(e) => SearchStop::Error(e.to_string()),
        },
        Err(e) => SearchStop::Error(format!("setup: {e}")),
    };
    let best = std::sync::Arc::try_unwrap(cost)
        .ok()
        .and_then(RunCost::best);
    (stop, best)
}

/// A run's cost shared with the executor (which takes its problem by value).
struct Shared<'s, 'a>(std::sync::Arc<RunCost<'s, 'a>>);

impl CostFunction for Shared<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.0.at(p))
    }
}

/// The finish from one start: a Nelder–Mead polish under the problem's limits, then coordinate
/// sweeps (a scan of each coordinate with the others fixed, and a golden-section search
/// between the scan points around its best), which reach the cusps that a piecewise objective
/// such as the ripple has along the lines where a span is a whole number of slider spacings.
///
/// It scores under the limits `mask` of the set whose runs found the start (so that a problem
/// with one more limit, which repeats that set, repeats this finish exactly), and keeps the
/// best point that meets the problem's limits `full`.
fn finish(
    search: &Search,
    space: &Space,
    (mask, full): (u8, u8),
    start: &[f64],
    step: f64,
    scan: usize,
) -> (Vec<SearchStop>, usize) {
    let (stop, best) = refine(search, space, (mask, full), start, step);
    let mut p = best.map_or_else(|| start.to_vec(), |b| b.1);
    let cost = RunCost::new(search, space, mask, full);
    for _ in 0..SWEEPS {
        for i in 0..space.dims() {
            sweep(&cost, &mut p, i, scan);
        }
    }
    (vec![stop], 1 + SWEEPS)
}

/// The limit sets the refinements score against: the problem's, none (the free optimum), and
/// the problem's with each one dropped (so that a limit the free or a one-less optimum meets
/// gives that optimum back).
fn limit_sets(active: u8) -> Vec<u8> {
    let mut sets = vec![active];
    if active != 0 {
        sets.push(0);
    }
    if active.count_ones() >= 2 {
        for bit in [
            limit::DRIVE,
            limit::BRAKE,
            limit::RIPPLE,
            limit::ROCKING,
            limit::SEPARATION,
            limit::CONTACT,
        ] {
            if active & bit != 0 {
                sets.push(active & !bit);
            }
        }
    }
    sets
}

/// How much of the search to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Reach {
    /// The whole search: space-filling starts, refinements under every limit set, the polish.
    Global,
    /// Only the polish from the best design of the cache under the problem's limits: for a
    /// re-optimisation whose limits differ slightly from a search already in the cache (the
    /// finite-difference gains of a binding limit).
    Local,
}

/// Runs the global search of one jump count: every design it evaluates lands in the search's
/// cache, from which the caller picks the best.
pub(super) fn run(search: &Search, starts: Option<usize>, reach: Reach) -> GlobalRun {
    let cheap = search.cheap();
    let pick = |(a, b): (usize, usize)| if cheap { a } else { b };
    let starts = starts.unwrap_or(
        if search.problem.objective == crate::problem::Objective::MinPeakTorque {
            DEFAULT_STARTS_PEAK_TORQUE
        } else {
            DEFAULT_STARTS
        },
    );
    let runs_per_set = RUNS_PER_SET;
    let active = search.active_limits();
    // the space of each limit set (that of the problem with only those limits), with its
    // starts evaluated once per distinct space
    let sets = limit_sets(active);
    let spaces: Vec<Space> = sets.iter().map(|&m| Space::of(search, m)).collect();
    let mut distinct: Vec<&Space> = Vec::new();
    for sp in &spaces {
        if !distinct.iter().any(|d| d.active == sp.active) {
            distinct.push(sp);
        }
    }
    let starts_of: Vec<(Vec<Vec<f64>>, Vec<_>)> = distinct
        .iter()
        .map(|sp| {
            let points = if reach == Reach::Global {
                sp.starts(starts)
            } else {
                Vec::new()
            };
            let alts: Vec<_> = points.par_iter().map(|u| search.point(u)).collect();
            (points, alts)
        })
        .collect();
    let space = &spaces[0];
    let step_of = |sp: &Space| 0.5 / (starts.max(1) as f64).powf(1.0 / sp.dims() as f64);
    let mut runs: Vec<(u8, usize, Vec<f64>, f64)> = Vec::new();
    for (si, (&mask, sp)) in sets.iter().zip(&spaces).enumerate() {
        let di = distinct
            .iter()
            .position(|d| d.active == sp.active)
            .expect("every space is among the distinct ones");
        let (points, alts) = &starts_of[di];
        let mut ranked: Vec<(f64, usize)> = alts
            .iter()
            .enumerate()
            .filter_map(|(i, a)| {
                search
                    .assess(a, mask)
                    .map(|s| (-s.score + PENALTY * s.violation, i))
            })
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(_, i) in ranked.iter().take(runs_per_set) {
            let start: Vec<f64> = sp.active.iter().map(|&k| points[i][k]).collect();
            if !runs.iter().any(|r| r.0 == mask && r.2 == start) {
                runs.push((mask, si, start, step_of(sp)));
            }
        }
    }
    let done: Vec<(SearchStop, RunBest)> = runs
        .par_iter()
        .map(|(mask, si, start, step)| refine(search, &spaces[*si], (*mask, active), start, *step))
        .collect();
    let mut stops: Vec<SearchStop> = done.iter().map(|d| d.0.clone()).collect();
    let mut refinements = runs.len();
    // the finish from the best point of each limit set's runs that meets the problem's limits
    // (and, for a re-optimisation, from the best design of the cache): so a problem with one
    // more limit, which its optimum meets, repeats the finish of the problem without it
    let mut finishes: Vec<(u8, usize, Vec<f64>)> = Vec::new();
    for (si, &mask) in sets.iter().enumerate() {
        let best = runs
            .iter()
            .zip(&done)
            .filter(|(r, _)| r.0 == mask)
            .filter_map(|(_, d)| d.1.clone())
            .fold(None::<(f64, Vec<f64>)>, |acc, b| match acc {
                Some(a) if a.0 > b.0 || (a.0 == b.0 && a.1 <= b.1) => Some(a),
                _ => Some(b),
            });
        if let Some((_, p)) = best
            && !finishes.iter().any(|f| f.0 == mask && f.2 == p)
        {
            finishes.push((mask, si, p));
        }
    }
    if finishes.is_empty()
        && let Some(b) = search.best_feasible(active, 1).into_iter().next()
    {
        finishes.push((
            active,
            0,
            space
                .active
                .iter()
                .map(|&k| f64::from_bits(b.key[k]))
                .collect(),
        ));
    }
    let scan = pick(SCAN_POINTS);
    let finished: Vec<(Vec<SearchStop>, usize)> = finishes
        .par_iter()
        .map(|(mask, si, p)| {
            let sp = &spaces[*si];
            finish(search, sp, (*mask, active), p, 0.25 * step_of(sp), scan)
        })
        .collect();
    for (s, n) in finished {
        stops.extend(s);
        refinements += n;
    }
    GlobalRun {
        stops,
        starts: starts_of.iter().map(|s| s.0.len()).sum(),
        refinements,
    }
}
