//! What a wall model reports per step, the stepping trait, and the two models behind one type.

use crate::error::CapsuleError;

use super::{KvCoulombWall, PaperWall, TargetSign, WallModel, WallParams};

/// One slider's contact over one step, as a wall model reports it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallSample {
    /// Wall force `F_wall`, N (positive backward on the wall = forward thrust on the capsule).
    pub wall: f64,
    /// Force the slider transmits, `F_slider`, N (same sign convention).
    pub slider: f64,
    /// Elastic force of the wall `k x_w`, N.
    pub elastic: f64,
    /// Share of the step spent slipping: 0 or 1 for `paper`, in `[0, 1]` for `kv-coulomb`.
    pub slip: f64,
}

/// A single slider's wall contact, stepped along its displacement samples.
pub trait WallContact {
    /// Advances one step to the slider displacement `x_slider` (m, positive backward) and
    /// reports the step.
    fn step(&mut self, x_slider: f64) -> WallSample;

    /// Current wall displacement `x_w`, m.
    fn wall_displacement(&self) -> f64;

    /// Whether the contact slips at the start of the next step.
    fn is_slipping(&self) -> bool;
}

/// Either wall model behind one type (dispatch by `match`).
#[derive(Debug, Clone, PartialEq)]
pub enum Wall {
    /// Algorithm 1.
    Paper(PaperWall),
    /// Kelvin–Voigt wall with Coulomb friction.
    KvCoulomb(KvCoulombWall),
}

impl Wall {
    /// A wall of the given model in its initial state (`target` is used by `paper` only).
    pub fn new(
        model: WallModel,
        params: &WallParams,
        dt: f64,
        x_slider0: f64,
        target: TargetSign,
    ) -> Result<Wall, CapsuleError> {
        Ok(match model {
            WallModel::Paper => Wall::Paper(PaperWall::new(params, dt, x_slider0, target)?),
            WallModel::KvCoulomb => Wall::KvCoulomb(KvCoulombWall::new(params, dt, x_slider0)?),
        })
    }
}

impl From<PaperWall> for Wall {
    fn from(w: PaperWall) -> Wall {
        Wall::Paper(w)
    }
}

impl From<KvCoulombWall> for Wall {
    fn from(w: KvCoulombWall) -> Wall {
        Wall::KvCoulomb(w)
    }
}

impl WallContact for Wall {
    #[inline]
    fn step(&mut self, x_slider: f64) -> WallSample {
        match self {
            Wall::Paper(w) => w.step(x_slider),
            Wall::KvCoulomb(w) => w.step(x_slider),
        }
    }

    fn wall_displacement(&self) -> f64 {
        match self {
            Wall::Paper(w) => w.wall_displacement(),
            Wall::KvCoulomb(w) => w.wall_displacement(),
        }
    }

    fn is_slipping(&self) -> bool {
        match self {
            Wall::Paper(w) => w.is_slipping(),
            Wall::KvCoulomb(w) => w.is_slipping(),
        }
    }
}

/// Runs one slider's contact along a displacement series `xs` (m, spaced `dt` s) from the
/// model's initial state at `xs[0]`. Element 0 of the result is that initial state (all
/// zero); element `j` reports the step ending at `xs[j]`.
pub fn simulate_series(
    model: WallModel,
    params: &WallParams,
    dt: f64,
    target: TargetSign,
    xs: &[f64],
) -> Result<Vec<WallSample>, CapsuleError> {
    let Some(&x0) = xs.first() else {
        return Ok(Vec::new());
    };
    let mut wall = Wall::new(model, params, dt, x0, target)?;
    let mut out = Vec::with_capacity(xs.len());
    out.push(WallSample::default());
    out.extend(xs[1..].iter().map(|&x| wall.step(x)));
    Ok(out)
}
