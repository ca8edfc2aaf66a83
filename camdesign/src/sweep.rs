//! Design-space sweeps of the ideal model, as in the paper's simulation figures: the duty map
//! (mean normalised thrust over `(d_ret, d_adv)`) and ripple maps (cv over `Δd × k × n`, or
//! over the whole `(d_ret, d_adv)` triangle). Parallel over the grid with rayon.
//!
//! Each grid point is the sharp `k`-jump law with per-jump rise `d_ret/k`, fall `d_adv/k` and
//! dwell `(1 − d_ret − d_adv)/k`, whose motion phases are built directly (no geometry needed:
//! the ideal model depends on the phases only), and is evaluated exactly by
//! [`IdealThrust::from_phases`] with `mu_k N = 1`, no loss.

use std::f64::consts::TAU;

use rayon::prelude::*;

use crate::thrust::{IdealThrust, Motion, MotionPhase};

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

/// Evaluates one grid point.
pub fn evaluate(jumps: u32, sliders: usize, retract: f64, advance: f64) -> SweepPoint {
    let t = IdealThrust::from_phases(&jump_phases(jumps, retract, advance), sliders, 1.0, 0.0);
    let n = sliders as f64;
    SweepPoint {
        jumps,
        sliders,
        retract,
        advance,
        mean_normalized: t.mean / n,
        ripple_cv: t.ripple_cv().unwrap_or(f64::NAN),
        peak_to_peak_normalized: t.peak_to_peak() / n,
        peaks_per_rev: t.peaks_per_rev,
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

/// The duty map: every `(d_ret, d_adv)` on a `grid × grid` lattice of `[0, 1]²` with
/// `d_ret + d_adv ≤ 1`, for each `k` and `n`. `progress` is called with the number of points
/// done so far (from the worker threads).
pub fn duty_map(
    grid: usize,
    jumps: &[u32],
    sliders: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<SweepPoint> {
    let axis = linspace(0.0, 1.0, grid);
    let mut cells = Vec::new();
    for &k in jumps {
        for &n in sliders {
            for &r in &axis {
                for &a in &axis {
                    if r + a <= 1.0 + 1e-12 {
                        cells.push((k, n, r, (a).min(1.0 - r).max(0.0)));
                    }
                }
            }
        }
    }
    run(&cells, progress)
}

/// The ripple map of the paper's Fig. 5b: no dwell, `Δd` on `grid` values over `[−1, 1]`
/// (`d_ret = (1 + Δd)/2`, `d_adv = (1 − Δd)/2`), for each `k` and `n`.
pub fn ripple_map(
    grid: usize,
    jumps: &[u32],
    sliders: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<SweepPoint> {
    let axis = linspace(-1.0, 1.0, grid);
    let mut cells = Vec::new();
    for &k in jumps {
        for &n in sliders {
            for &dd in &axis {
                cells.push((k, n, 0.5 * (1.0 + dd), 0.5 * (1.0 - dd)));
            }
        }
    }
    run(&cells, progress)
}

fn run(cells: &[(u32, usize, f64, f64)], progress: &(dyn Fn(usize) + Sync)) -> Vec<SweepPoint> {
    let done = std::sync::atomic::AtomicUsize::new(0);
    cells
        .par_chunks(4096)
        .flat_map_iter(|chunk| {
            let out: Vec<SweepPoint> = chunk
                .iter()
                .map(|&(k, n, r, a)| evaluate(k, n, r, a))
                .collect();
            let d = done.fetch_add(chunk.len(), std::sync::atomic::Ordering::Relaxed) + chunk.len();
            progress(d);
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OscarParams, oscar};
    use approx::assert_relative_eq;

    #[test]
    fn sweep_point_matches_built_law() {
        let law = oscar(
            0.01,
            &OscarParams {
                jumps: 2,
                stroke: 0.01,
                advance_fraction: 0.085,
                dwell_fraction: 0.005714,
                blend: 0.0,
            },
        )
        .unwrap();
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
