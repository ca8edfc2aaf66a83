//! One step of the free capsule: the capsule's step `ΔX` that balances the wall forces with
//! the load (see the module docs of [`super`]).

use crate::stickslip::WallSample;
use crate::stickslip::kv_coulomb::{KvConsts, KvState};
use crate::stickslip::paper::{PaperConsts, PaperState};

/// A wall model's step as a pure function of one slider's state and its backward step
/// relative to the wall.
pub(super) trait StepModel: Sync {
    /// One slider's wall state.
    type State: Copy + Send + Sync;

    /// The state after a step `du` (m, backward relative to the wall) and what it reports.
    fn step(&self, st: Self::State, du: f64) -> (Self::State, WallSample);

    /// The state `(1 − w) a + w b` of the continuous parts, the flags of the nearer side.
    fn blend(a: Self::State, b: Self::State, w: f64) -> Self::State;
}

fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + w * (b - a)
}

impl StepModel for PaperConsts {
    type State = PaperState;

    #[inline]
    fn step(&self, st: PaperState, du: f64) -> (PaperState, WallSample) {
        self.advance(st, du)
    }

    fn blend(a: PaperState, b: PaperState, w: f64) -> PaperState {
        PaperState {
            slip: if w < 0.5 { a.slip } else { b.slip },
            x_wall: lerp(a.x_wall, b.x_wall, w),
            v_wall: lerp(a.v_wall, b.v_wall, w),
            f_wall: lerp(a.f_wall, b.f_wall, w),
        }
    }
}

impl StepModel for KvConsts {
    type State = KvState;

    #[inline]
    fn step(&self, mut st: KvState, du: f64) -> (KvState, WallSample) {
        let s = self.advance(&mut st, self.velocity(du));
        (st, s)
    }

    fn blend(a: KvState, b: KvState, w: f64) -> KvState {
        let near = if w < 0.5 { a } else { b };
        KvState {
            x_wall: lerp(a.x_wall, b.x_wall, w),
            ..near
        }
    }
}

/// The sums of one balanced step.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct StepSums {
    /// `Σ F_wall`, N.
    pub(super) wall: f64,
    /// `Σ k x_w` (step means as the model reports them), N.
    pub(super) elastic: f64,
    /// `Σ slip`.
    pub(super) slip: f64,
    /// `|G|` left, N.
    pub(super) residual: f64,
}

/// Most evaluations of `G` in one step's bracket search and root finding.
const MAX_EVALS: usize = 400;

/// `Σ_i F_wall,i(dx_i − d)`.
fn wall_sum<M: StepModel>(m: &M, states: &[M::State], dx: &[f64], d: f64) -> f64 {
    states
        .iter()
        .zip(dx)
        .map(|(&st, &x)| m.step(st, x - d).1.wall)
        .sum()
}

/// Finds the capsule's step `ΔX` of one step and moves the states on. `dx` are the sliders'
/// steps, `external(ΔX)` the load plus inertia at that step (non-decreasing), `guess` where
/// to start (the previous step's `ΔX`), `scale` a length to start the bracket with (> 0).
/// `None` when no `ΔX` balances within the bracket search.
pub(super) fn balance_step<M: StepModel>(
    m: &M,
    states: &mut [M::State],
    dx: &[f64],
    external: impl Fn(f64) -> f64,
    guess: f64,
    scale: f64,
) -> Option<(f64, StepSums)> {
    let g = |d: f64| wall_sum(m, states, dx, d) - external(d);
    let mut evals = 0usize;
    let g0 = g(guess);
    evals += 1;
    if !g0.is_finite() {
        return None;
    }
    // bracket: a with G(a) > 0 below b with G(b) < 0 (G non-increasing)
    let (mut a, mut fa, mut b, mut fb);
    let mut exact = None;
    if g0 == 0.0 {
        exact = Some(guess);
        (a, fa, b, fb) = (guess, 0.0, guess, 0.0);
    } else {
        let dir = if g0 > 0.0 { 1.0 } else { -1.0 };
        let mut h = scale;
        let (mut x0, mut f0) = (guess, g0);
        loop {
            let x1 = guess + dir * h;
            let f1 = g(x1);
            evals += 1;
            if !f1.is_finite() || evals > MAX_EVALS / 2 {
                return None;
            }
            if f1 == 0.0 {
                exact = Some(x1);
                (a, fa, b, fb) = (x1, 0.0, x1, 0.0);
                break;
            }
            if (f1 > 0.0) != (f0 > 0.0) {
                (a, fa, b, fb) = if dir > 0.0 {
                    (x0, f0, x1, f1)
                } else {
                    (x1, f1, x0, f0)
                };
                break;
            }
            (x0, f0) = (x1, f1);
            h *= 2.0;
        }
        // Illinois regula falsi, every third try a bisection (the bracket at least halves)
        let mut side = 0i8;
        let mut tries = 0usize;
        while exact.is_none() && evals < MAX_EVALS {
            let tiny = 4.0 * f64::EPSILON * a.abs().max(b.abs()) + f64::MIN_POSITIVE;
            if !(b - a > tiny) {
                break;
            }
            tries += 1;
            let mut x = (a * fb - b * fa) / (fb - fa);
            if !(x > a && x < b) || tries.is_multiple_of(3) {
                x = 0.5 * (a + b);
            }
            let fx = g(x);
            evals += 1;
            if fx == 0.0 {
                exact = Some(x);
                break;
            }
            if fx > 0.0 {
                (a, fa) = (x, fx);
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                (b, fb) = (x, fx);
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
        }
        // the halved values are not G's: evaluate the ends again for the blend
        if exact.is_none() {
            fa = g(a);
            fb = g(b);
        }
    }
    let mut sums = StepSums::default();
    let d = match exact {
        Some(d) => {
            for (st, &x) in states.iter_mut().zip(dx) {
                let (next, s) = m.step(*st, x - d);
                *st = next;
                sums.wall += s.wall;
                sums.elastic += s.elastic;
                sums.slip += s.slip;
            }
            d
        }
        None => {
            // the bracket closed on [a, b]: blend the one-sided steps so that G = 0
            let w = if fa > 0.0 && fb < 0.0 {
                fa / (fa - fb)
            } else if fa.abs() <= fb.abs() {
                0.0
            } else {
                1.0
            };
            for (st, &x) in states.iter_mut().zip(dx) {
                let (na, sa) = m.step(*st, x - a);
                let (nb, sb) = m.step(*st, x - b);
                *st = M::blend(na, nb, w);
                sums.wall += lerp(sa.wall, sb.wall, w);
                sums.elastic += lerp(sa.elastic, sb.elastic, w);
                sums.slip += lerp(sa.slip, sb.slip, w);
            }
            lerp(a, b, w)
        }
    };
    sums.residual = (sums.wall - external(d)).abs();
    Some((d, sums))
}
