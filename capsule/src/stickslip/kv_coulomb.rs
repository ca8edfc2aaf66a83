//! The Kelvin–Voigt wall with Coulomb friction for one slider ([`KvCoulombWall`]).

use crate::error::CapsuleError;

use super::{MAX_EVENTS, WallContact, WallParams, WallSample, check_dt, invalid, sign};

/// What every slider of a `kv-coulomb` run shares: the wall, the friction limits, the step
/// and its precomputed relaxation factors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct KvConsts {
    k: f64,
    c: f64,
    limit: f64,
    mu_k: f64,
    dt: f64,
    inv_dt: f64,
    /// Relaxation time `c/k`, s.
    t_relax: f64,
    /// `e^{−Δt k/c}` (0 when c = 0).
    decay: f64,
    /// `(c/k)(1 − e^{−Δt k/c})`, s.
    gain: f64,
}

/// One slider's `kv-coulomb` state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct KvState {
    /// Slipping at the start of the next step.
    pub(crate) slip: bool,
    /// Sign of the current slip (`±1`), 0 before the first slip.
    pub(crate) dir: f64,
    /// `x_w`, m.
    pub(crate) x_wall: f64,
}

/// Kelvin–Voigt wall with Coulomb friction for one slider, integrated exactly per step
/// (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct KvCoulombWall {
    consts: KvConsts,
    state: KvState,
    x_slider: f64,
}

/// Integrals over one step of [`KvCoulombWall`].
#[derive(Default)]
struct StepSums {
    impulse: f64,
    elastic: f64,
    slip_time: f64,
}

impl KvCoulombWall {
    /// Starts in stick with the wall unstretched (`x_w = 0`) and the slider at `x_slider0`
    /// (m), for a fixed step `dt` (s). The relaxation times of `params` are not used.
    pub fn new(
        params: &WallParams,
        dt: f64,
        x_slider0: f64,
    ) -> Result<KvCoulombWall, CapsuleError> {
        params.validate()?;
        check_dt(dt)?;
        if !x_slider0.is_finite() {
            return Err(invalid(
                "initial slider displacement",
                x_slider0,
                "must be finite",
            ));
        }
        let (k, c) = (params.stiffness, params.damping);
        // k = 0: no spring, the wall never relaxes (T = ∞); the slip branch integrates
        // c ẋ_w = s mu_k N directly and needs neither factor
        let t_relax = if k > 0.0 { c / k } else { f64::INFINITY };
        let (decay, gain) = if k == 0.0 {
            (1.0, dt)
        } else if c > 0.0 {
            let e = (-dt / t_relax).exp();
            (e, -t_relax * (-dt / t_relax).exp_m1())
        } else {
            (0.0, 0.0)
        };
        Ok(KvCoulombWall {
            consts: KvConsts {
                k,
                c,
                limit: params.kv_static_limit(),
                mu_k: params.friction_limit,
                dt,
                inv_dt: 1.0 / dt,
                t_relax,
                decay,
                gain,
            },
            state: KvState::default(),
            x_slider: x_slider0,
        })
    }

    /// The shared constants and the state (the capsule runner's arrays).
    pub(crate) fn parts(&self) -> (KvConsts, KvState) {
        (self.consts, self.state)
    }

    /// A wall of the given constants and state with the slider at `x_slider` (the capsule
    /// runner's replay).
    pub(crate) fn from_parts(consts: KvConsts, state: KvState, x_slider: f64) -> KvCoulombWall {
        KvCoulombWall {
            consts,
            state,
            x_slider,
        }
    }

    /// Direction of the current slip (`±1`), 0 before the first slip.
    pub fn slip_direction(&self) -> f64 {
        self.state.dir
    }
}

impl KvConsts {
    /// Stick over at most `rem` s at slider velocity `v`. Returns the time used and whether
    /// it switched at once; switches to slip when the required force leaves `±L_s` (at once
    /// if `check_start` and it is out already).
    #[inline]
    fn stick(
        &self,
        st: &mut KvState,
        v: f64,
        rem: f64,
        check_start: bool,
        sums: &mut StepSums,
    ) -> (f64, bool) {
        let (k, limit) = (self.k, self.limit);
        let f0 = k * st.x_wall + self.c * v;
        if check_start && f0.abs() > limit {
            st.slip = true;
            st.dir = sign(f0);
            return (0.0, true);
        }
        let kv = k * v;
        let f1 = f0 + kv * rem;
        let t = if f1.abs() <= limit || kv == 0.0 {
            rem
        } else {
            let s = sign(f1);
            let t = ((s * limit - f0) / kv).clamp(0.0, rem);
            st.slip = true;
            st.dir = s;
            t
        };
        sums.impulse += (f0 + 0.5 * kv * t) * t;
        sums.elastic += (k * st.x_wall + 0.5 * kv * t) * t;
        st.x_wall += v * t;
        (t, false)
    }

    /// Slip over at most `rem` s at slider velocity `v`. Returns the time used and whether
    /// it switched at once; re-sticks when `s v_rel` reaches 0 (at once if `check_start` and
    /// it is ≤ 0 already).
    #[inline]
    fn slide(
        &self,
        st: &mut KvState,
        v: f64,
        rem: f64,
        check_start: bool,
        sums: &mut StepSums,
    ) -> (f64, bool) {
        let (k, c, mu_k, s) = (self.k, self.c, self.mu_k, st.dir);
        let a = s * v;
        if k == 0.0 {
            return self.slide_viscous(st, v, rem, check_start, sums);
        }
        let x_eq = s * mu_k / k;
        if c == 0.0 {
            // massless spring: relaxed at once, slips while the slider moves along s
            st.x_wall = x_eq;
            if check_start && a <= 0.0 {
                st.slip = false;
                return (0.0, true);
            }
            sums.impulse += s * mu_k * rem;
            sums.elastic += s * mu_k * rem;
            sums.slip_time += rem;
            return (rem, false);
        }
        // c s v_rel = s F_req − mu_k N
        let gap = s * (k * st.x_wall + c * v) - mu_k;
        if check_start && (gap < 0.0 || (gap == 0.0 && a <= 0.0)) {
            st.slip = false;
            return (0.0, true);
        }
        // s v_rel(t) = a − b e^{−t/T}, b = s ẋ_w(0): it falls to 0 within the step only when
        // the slider moves against s and the wall springs back faster (b < a < 0).
        let mut t = rem;
        let mut restick = false;
        if a < 0.0 {
            let num = s * k * st.x_wall - mu_k; // −c b
            let den = -c * a; // −c a > 0
            if num > den {
                let tc = self.t_relax * (num.ln() - den.ln());
                if tc < rem {
                    t = tc.max(0.0);
                    restick = true;
                }
            } else {
                t = 0.0;
                restick = true;
            }
        }
        let (e, g) = if t == self.dt {
            (self.decay, self.gain)
        } else {
            let z = -t / self.t_relax;
            (z.exp(), -self.t_relax * z.exp_m1())
        };
        let x0 = st.x_wall;
        sums.impulse += s * mu_k * t;
        sums.elastic += k * (x_eq * t + (x0 - x_eq) * g);
        sums.slip_time += t;
        st.x_wall = x_eq + (x0 - x_eq) * e;
        if restick {
            st.slip = false;
        }
        (t, false)
    }

    /// Slip of a wall without a spring (`k = 0`): `c ẋ_w = s mu_k N`, so
    /// `s v_rel = s v − mu_k N / c` is constant within the step and slip ends only at a
    /// step boundary, when `c s v_rel = s c v − mu_k N` is no longer positive (or at once
    /// with `c = 0`, where no force can be needed: the wall then offers none).
    #[inline]
    fn slide_viscous(
        &self,
        st: &mut KvState,
        v: f64,
        rem: f64,
        check_start: bool,
        sums: &mut StepSums,
    ) -> (f64, bool) {
        let (c, mu_k, s) = (self.c, self.mu_k, st.dir);
        let gap = s * c * v - mu_k;
        if c == 0.0 || (check_start && (gap < 0.0 || (gap == 0.0 && s * v <= 0.0))) {
            st.slip = false;
            return (0.0, true);
        }
        sums.impulse += s * mu_k * rem;
        sums.slip_time += rem;
        st.x_wall += s * mu_k / c * rem;
        (rem, false)
    }
}

impl KvConsts {
    /// One step at slider velocity `v` (m/s, constant within the step): the state moves on
    /// and the step's exact means are returned. The one implementation of the step, used by
    /// [`KvCoulombWall`] and by the capsule runner alike (so that they agree bit for bit).
    #[inline]
    pub(crate) fn advance(&self, st: &mut KvState, v: f64) -> WallSample {
        let mut sums = StepSums::default();
        let mut rem = self.dt;
        // After a switch inside the step the new mode is consistent by construction: its
        // switch-back test at that instant is skipped (it would only see rounding).
        let mut check_start = true;
        for event in 0..=MAX_EVENTS {
            // the last pass (never reached with finite input) finishes the step unchecked
            let check = check_start && event < MAX_EVENTS;
            let (used, at_once) = if st.slip {
                self.slide(st, v, rem, check, &mut sums)
            } else {
                self.stick(st, v, rem, check, &mut sums)
            };
            rem -= used;
            if !(rem > 0.0) {
                break;
            }
            check_start = at_once;
        }
        let wall = sums.impulse * self.inv_dt;
        WallSample {
            wall,
            slider: wall,
            elastic: sums.elastic * self.inv_dt,
            slip: sums.slip_time * self.inv_dt,
        }
    }

    /// Slider velocity of a displacement step `dx` (m), m/s.
    #[inline]
    pub(crate) fn velocity(&self, dx: f64) -> f64 {
        dx * self.inv_dt
    }
}

impl WallContact for KvCoulombWall {
    #[inline]
    fn step(&mut self, x_slider: f64) -> WallSample {
        let v = self.consts.velocity(x_slider - self.x_slider);
        self.x_slider = x_slider;
        self.consts.advance(&mut self.state, v)
    }

    fn wall_displacement(&self) -> f64 {
        self.state.x_wall
    }

    fn is_slipping(&self) -> bool {
        self.state.slip
    }
}
