//! Design-space sweeps of the ideal model, as in the paper's simulation figures: the duty map
//! (mean normalised thrust over `(d_ret, d_adv)`) and ripple maps (cv over `Δd × k × n`, or
//! over the whole `(d_ret, d_adv)` triangle). Parallel over the grid with rayon.
//!
//! Each grid point is the sharp `k`-jump law with per-jump rise `d_ret/k`, fall `d_adv/k` and
//! dwell `(1 − d_ret − d_adv)/k`, whose motion phases are built directly (no geometry needed:
//! the ideal model depends on the phases only), and is evaluated exactly by
//! [`IdealThrust::from_phases`] with `mu_k N = 1`, no loss, reduced to one jump on
//! `n / gcd(k, n)` sliders ([`evaluate`]: the cost of a cell does not grow with `k`).
//!
//! The grid cells are generated lazily ([`cells`]) and evaluated a chunk at a time
//! ([`for_each_chunk`]), so a sweep streamed to its output holds one chunk of points, not the
//! whole map; [`duty_map`] and [`ripple_map`] collect the same points into a vector.

use std::f64::consts::TAU;

use camdesign::{Motion, MotionPhase};
use rayon::prelude::*;

use crate::thrust::IdealThrust;

/// One grid point of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Jumps per revolution `k`.
    pub jumps: u32,
    /// Sliders `n`.
    pub sliders: usize,
    /// Retract fraction.
    pub retract: f64,
    /// Advance fraction.
    pub advance: f64,
    /// Mean thrust / (n mu_k N).
    pub mean_normalized: f64,
    /// Ripple `std / |mean|`; NaN when the mean is 0.
    pub ripple_cv: f64,
    /// Peak-to-peak of the normalised thrust.
    pub peak_to_peak_normalized: f64,
    /// Local maxima per revolution.
    pub peaks_per_rev: usize,
}

impl SweepPoint {
    /// Duty asymmetry `Δd`.
    pub fn asymmetry(&self) -> f64 {
        self.retract - self.advance
    }
}

/// Motion phases of the sharp `k`-jump law with the given duty fractions (zero-length phases
/// are left out; an all-dwell law is one dwell phase).
pub fn jump_phases(jumps: u32, retract: f64, advance: f64) -> Vec<MotionPhase> {
    let k = jumps.max(1) as f64;
    // rounding of 1 − d_ret − d_adv must not leave a sliver of dwell
    let dwell = if 1.0 - retract - advance > 1e-12 {
        1.0 - retract - advance
    } else {
        0.0
    };
    let mut out = Vec::with_capacity(3 * jumps as usize);
    for j in 0..jumps.max(1) {
        let mut t = TAU * j as f64 / k;
        for (frac, motion) in [
            (retract, Motion::Retract),
            (advance, Motion::Advance),
            (dwell, Motion::Dwell),
        ] {
            let len = TAU * frac / k;
            if len > 0.0 {
                match out.last_mut() {
                    Some(MotionPhase { motion: m, end, .. }) if *m == motion => *end = t + len,
                    _ => out.push(MotionPhase {
                        start: t,
                        end: t + len,
                        motion,
                    }),
                }
            }
            t += len;
        }
    }
    if out.is_empty() {
        out.push(MotionPhase {
            start: 0.0,
            end: TAU,
            motion: Motion::Dwell,
        });
    }
    if let Some(last) = out.last_mut() {
        last.end = TAU;
    }
    out
}

/// Greatest common divisor (`gcd(0, b) = b`).
fn gcd(mut a: usize, mut b: usize) -> usize {
    while a != 0 {
        (a, b) = (b % a, a);
    }
    b
}

/// Evaluates one grid point, exactly, at a cost that does not grow with `k`.
///
/// The `k`-jump law repeats every `2π/k`, so slider `i` of `n` sees it at the offset
/// `i k/n` of a jump, modulo one jump. With `g = gcd(k, n)` and `n' = n/g` these offsets are
/// the multiples of `1/n'`, each taken by `g` sliders, so the capsule thrust is
/// `T_{k,n}(θ) = g T_{1,n'}(k θ)`: the single-jump law with the same fractions on `n'`
/// sliders, its angle compressed `k` times. Its mean and spread per slider and its ripple are
/// those of `(1, n')`; it has `k` times the peaks per revolution. The exact event-driven
/// evaluation of `(1, n')` ([`IdealThrust::from_phases`]) then costs its `3` events and `n'`
/// look-ups instead of the `3k` events of the `k`-jump law.
pub fn evaluate(jumps: u32, sliders: usize, retract: f64, advance: f64) -> SweepPoint {
    let k = jumps.max(1);
    let g = gcd(k as usize, sliders.max(1));
    let reduced = sliders.max(1) / g;
    let t = IdealThrust::from_phases(&jump_phases(1, retract, advance), reduced, 1.0, 0.0);
    // per slider of the whole capsule: g T_{1,n'} over n = g n' sliders
    let n = sliders as f64;
    let g = g as f64;
    SweepPoint {
        jumps,
        sliders,
        retract,
        advance,
        mean_normalized: g * t.mean / n,
        ripple_cv: t.ripple_cv().unwrap_or(f64::NAN),
        peak_to_peak_normalized: g * t.peak_to_peak() / n,
        peaks_per_rev: t.peaks_per_rev * k as usize,
    }
}

/// `grid` equally spaced values from `lo` to `hi` inclusive.
pub fn linspace(lo: f64, hi: f64, grid: usize) -> Vec<f64> {
    match grid {
        0 => Vec::new(),
        1 => vec![lo],
        g => (0..g)
            .map(|i| lo + (hi - lo) * i as f64 / (g - 1) as f64)
            .collect(),
    }
}

/// The lattice of `(d_ret, d_adv)` a sweep walks for each `k` and `n`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Lattice {
    /// Every point of a `grid × grid` lattice of `[0, 1]²` with `d_ret + d_adv ≤ 1`
    /// (`grid (grid + 1) / 2` points; the duty map).
    Triangle,
    /// No dwell: `Δd` on `grid` values over `[−1, 1]`, `d_ret = (1 + Δd)/2`,
    /// `d_adv = (1 − Δd)/2` (the paper's Fig. 5b).
    DwellFree,
}

impl Lattice {
    /// Points of the lattice for one `(k, n)`.
    pub fn points(self, grid: usize) -> u64 {
        let g = grid as u64;
        match self {
            Lattice::Triangle => g * (g + 1) / 2,
            Lattice::DwellFree => g,
        }
    }
}

/// One grid cell of a sweep: `(k, n, d_ret, d_adv)`.
pub type Cell = (u32, usize, f64, f64);

/// The cells of a sweep in output order (`k`, then `n`, then the lattice), generated lazily:
/// [`Lattice::points`]`(grid)` cells per `(k, n)`.
pub fn cells<'a>(
    lattice: Lattice,
    grid: usize,
    jumps: &'a [u32],
    sliders: &'a [usize],
) -> Cells<'a> {
    let (lo, hi) = match lattice {
        Lattice::Triangle => (0.0, 1.0),
        Lattice::DwellFree => (-1.0, 1.0),
    };
    Cells {
        lattice,
        axis: linspace(lo, hi, grid),
        jumps,
        sliders,
        pair: 0,
        i: 0,
        j: 0,
    }
}

/// Iterator over the cells of a sweep ([`cells`]).
#[derive(Debug, Clone)]
pub struct Cells<'a> {
    lattice: Lattice,
    axis: Vec<f64>,
    jumps: &'a [u32],
    sliders: &'a [usize],
    /// Index of the current `(k, n)`, `k`-major.
    pair: usize,
    i: usize,
    j: usize,
}

impl Iterator for Cells<'_> {
    type Item = Cell;

    fn next(&mut self) -> Option<Cell> {
        let g = self.axis.len();
        let m = self.sliders.len();
        while self.pair < self.jumps.len() * m {
            let (k, n) = (self.jumps[self.pair / m], self.sliders[self.pair % m]);
            match self.lattice {
                Lattice::DwellFree => {
                    if self.i < g {
                        let dd = self.axis[self.i];
                        self.i += 1;
                        return Some((k, n, 0.5 * (1.0 + dd), 0.5 * (1.0 - dd)));
                    }
                }
                Lattice::Triangle => {
                    while self.i < g {
                        let r = self.axis[self.i];
                        while self.j < g {
                            let a = self.axis[self.j];
                            self.j += 1;
                            if r + a <= 1.0 + 1e-12 {
                                return Some((k, n, r, a.min(1.0 - r).max(0.0)));
                            }
                        }
                        self.i += 1;
                        self.j = 0;
                    }
                }
            }
            self.pair += 1;
            self.i = 0;
            self.j = 0;
        }
        None
    }
}

/// Cells evaluated per chunk by [`for_each_chunk`] when the caller has no preference.
pub const CHUNK: usize = 1 << 16;

/// Evaluates `cells` in parallel, `chunk` (≥ 1) at a time, and hands each chunk's points to
/// `sink` in order; stops at the first error `sink` returns. `progress` is called with the
/// number of cells done after each chunk. Memory: one chunk of cells and points.
pub fn for_each_chunk<E>(
    cells: impl Iterator<Item = Cell>,
    chunk: usize,
    progress: &(dyn Fn(usize) + Sync),
    mut sink: impl FnMut(&[SweepPoint]) -> Result<(), E>,
) -> Result<(), E> {
    let chunk = chunk.max(1);
    let mut cells = cells.peekable();
    let mut batch: Vec<Cell> = Vec::with_capacity(chunk);
    let mut points: Vec<SweepPoint> = Vec::with_capacity(chunk);
    let mut done = 0;
    while cells.peek().is_some() {
        batch.clear();
        batch.extend(cells.by_ref().take(chunk));
        batch
            .par_iter()
            .with_min_len(256)
            .map(|&(k, n, r, a)| evaluate(k, n, r, a))
            .collect_into_vec(&mut points);
        done += batch.len();
        progress(done);
        sink(&points)?;
    }
    Ok(())
}

fn collect(
    cells: impl Iterator<Item = Cell>,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<SweepPoint> {
    let mut out = Vec::new();
    let _ = for_each_chunk(cells, CHUNK, progress, |p| {
        out.extend_from_slice(p);
        Ok::<(), ()>(())
    });
    out
}

/// The duty map: every `(d_ret, d_adv)` on a `grid × grid` lattice of `[0, 1]²` with
/// `d_ret + d_adv ≤ 1`, for each `k` and `n` ([`Lattice::Triangle`]). `progress` is called
/// with the number of points done so far.
pub fn duty_map(
    grid: usize,
    jumps: &[u32],
    sliders: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<SweepPoint> {
    collect(cells(Lattice::Triangle, grid, jumps, sliders), progress)
}

/// The ripple map of the paper's Fig. 5b: no dwell, `Δd` on `grid` values over `[−1, 1]`
/// (`d_ret = (1 + Δd)/2`, `d_adv = (1 − Δd)/2`), for each `k` and `n`
/// ([`Lattice::DwellFree`]).
pub fn ripple_map(
    grid: usize,
    jumps: &[u32],
    sliders: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<SweepPoint> {
    collect(cells(Lattice::DwellFree, grid, jumps, sliders), progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use camdesign::{OscarParams, oscar};

    #[test]
    fn sweep_point_matches_built_law() {
        let law = oscar(0.01, &OscarParams::paper(2, 0.0)).unwrap();
        let d = law.duty();
        let p = evaluate(2, 12, d.retract, d.advance);
        let t = IdealThrust::new(&law, 12, 1.0, 0.0);
        assert_relative_eq!(p.mean_normalized, t.mean / 12.0, max_relative = 1e-12);
        assert_relative_eq!(p.ripple_cv, t.ripple_cv().unwrap(), max_relative = 1e-9);
        assert_eq!(p.peaks_per_rev, t.peaks_per_rev);
    }

    #[test]
    fn duty_map_mean_is_asymmetry() {
        let pts = duty_map(21, &[1, 3], &[5, 12], &|_| {});
        // 21·22/2 lattice points of the triangle per (k, n)
        assert_eq!(pts.len(), 4 * 231);
        for p in &pts {
            assert_relative_eq!(p.mean_normalized, p.asymmetry(), epsilon = 1e-12);
        }
    }

    #[test]
    fn cells_count_and_order() {
        for g in [1, 2, 3, 21, 101, 2001] {
            for (lattice, jumps, sliders) in [
                (Lattice::Triangle, vec![1, 3], vec![5, 12, 13]),
                (Lattice::DwellFree, vec![2], vec![1]),
            ] {
                let all: Vec<Cell> = cells(lattice, g, &jumps, &sliders).collect();
                let pairs = (jumps.len() * sliders.len()) as u64;
                assert_eq!(
                    all.len() as u64,
                    pairs * lattice.points(g),
                    "{lattice:?} {g}"
                );
                // k-major, then n; every cell a valid pair of fractions
                assert_eq!((all[0].0, all[0].1), (jumps[0], sliders[0]));
                assert!(all.windows(2).all(|w| (w[0].0, w[0].1) <= (w[1].0, w[1].1)));
                assert!(
                    all.iter()
                        .all(|c| c.2 >= 0.0 && c.3 >= 0.0 && c.2 + c.3 <= 1.0 + 1e-12)
                );
            }
        }
        assert_eq!(cells(Lattice::Triangle, 0, &[1], &[12]).count(), 0);
        assert_eq!(cells(Lattice::DwellFree, 5, &[], &[12]).count(), 0);
    }

    #[test]
    fn chunks_stream_the_same_points_and_stop_on_error() {
        let whole = duty_map(31, &[1, 2], &[7, 12], &|_| {});
        let mut streamed = Vec::new();
        let mut sizes = Vec::new();
        for_each_chunk(
            cells(Lattice::Triangle, 31, &[1, 2], &[7, 12]),
            100,
            &|_| {},
            |p| {
                sizes.push(p.len());
                streamed.extend_from_slice(p);
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        // (Debug text, as NaN ≠ NaN: a zero mean has no cv)
        assert!(format!("{streamed:?}") == format!("{whole:?}"));
        assert_eq!(whole.len(), 4 * 496);
        assert!(sizes[..sizes.len() - 1].iter().all(|&n| n == 100));
        let done = std::sync::Mutex::new(Vec::new());
        let mut calls = 0;
        let r = for_each_chunk(
            cells(Lattice::DwellFree, 50, &[1], &[12]),
            10,
            &|d| done.lock().unwrap().push(d),
            |_| {
                calls += 1;
                if calls == 2 { Err("stop") } else { Ok(()) }
            },
        );
        assert_eq!((r, calls), (Err("stop"), 2));
        assert_eq!(*done.lock().unwrap(), vec![10, 20]);
    }

    #[test]
    fn ripple_map_zero_when_phases_tile_the_spacing() {
        // n = 12, k = 1, no dwell: Δd = 1 − 2 d_adv; d_adv = m/12 puts every switch on the
        // slider lattice, so the counts never change
        let pts = ripple_map(13, &[1], &[12], &|_| {});
        for p in pts
            .iter()
            .filter(|p| p.asymmetry().abs() > 1e-9 && p.advance > 1e-9 && p.retract > 1e-9)
        {
            assert!(p.ripple_cv < 1e-9, "{p:?}");
        }
        // between lattice points the ripple is not zero
        let p = evaluate(1, 12, 0.5 * (1.0 + 0.77), 0.5 * (1.0 - 0.77));
        assert!(p.ripple_cv > 1e-3);
    }
}
