//! Units of a recording: exact power-of-two scales that bring its time step, displacement and
//! force to order one, so that neither the fit nor the model trace depends on the units the
//! recording is written in (the thresholds and squares inside the fit assume order one).

use super::*;

/// Exponents of the scales: `Δt ≈ 2^t`, `max |x| ≈ 2^x`, `max |F| ≈ 2^f` (0 for a column of
/// zeros). Dividing by a power of two is exact while the result stays a normal number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Scales {
    pub(super) t: i32,
    pub(super) x: i32,
    pub(super) f: i32,
}

/// `2^e` for `e` in the normal range.
fn pow2(e: i32) -> f64 {
    let e = e.clamp(-1022, 1023);
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// `v · 2^e`: exact unless the result leaves the range of normal numbers.
pub(super) fn ldexp(mut v: f64, mut e: i32) -> f64 {
    while e > 1000 {
        v *= pow2(1000);
        e -= 1000;
    }
    while e < -1000 {
        v *= pow2(-1000);
        e += 1000;
    }
    v * pow2(e)
}

/// The exponent of the power of two nearest to `m` on a log scale (0 unless `m` is positive
/// and finite).
fn exponent(m: f64) -> i32 {
    if m > 0.0 && m.is_finite() {
        // |log2 m| ≤ 1075: the cast is exact
        m.log2().round() as i32
    } else {
        0
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

impl Scales {
    /// The scales of a checked recording.
    pub(super) fn of(rec: &Recording) -> Scales {
        Scales {
            t: exponent(rec.dt()),
            x: exponent(max_abs(&rec.displacement)),
            f: exponent(max_abs(&rec.force)),
        }
    }

    /// `rec` in the scaled units (time step, displacement and force of order one).
    pub(super) fn normalise(&self, rec: &Recording) -> Recording {
        let by = |v: &[f64], e: i32| v.iter().map(|y| ldexp(*y, -e)).collect();
        Recording {
            time: by(&rec.time, self.t),
            displacement: by(&rec.displacement, self.x),
            force: by(&rec.force, self.f),
        }
    }

    /// Wall parameters from SI to the scaled units.
    pub(super) fn params_to_unit(&self, p: &WallParams) -> WallParams {
        WallParams {
            stiffness: ldexp(p.stiffness, self.x - self.f),
            damping: ldexp(p.damping, self.x - self.f - self.t),
            static_limit: ldexp(p.static_limit, -self.f),
            friction_limit: ldexp(p.friction_limit, -self.f),
            tau_retract: ldexp(p.tau_retract, -self.t),
            tau_advance: ldexp(p.tau_advance, -self.t),
        }
    }

    /// A fit in the scaled units back in the recording's units; refused if a figure is not
    /// a finite double there.
    pub(super) fn unscale(&self, u: TissueFit) -> Result<TissueFit, TissueError> {
        let (t, x, f) = (self.t, self.x, self.f);
        let (k, c) = (f - x, f + t - x);
        let p = &u.params;
        let out = TissueFit {
            params: WallParams {
                stiffness: ldexp(p.stiffness, k),
                damping: ldexp(p.damping, c),
                static_limit: ldexp(p.static_limit, f),
                friction_limit: ldexp(p.friction_limit, f),
                tau_retract: ldexp(p.tau_retract, t),
                tau_advance: ldexp(p.tau_advance, t),
            },
            stiffness_se: ldexp(u.stiffness_se, k),
            damping_se: ldexp(u.damping_se, c),
            friction_limit_retract_n: ldexp(u.friction_limit_retract_n, f),
            friction_limit_advance_n: ldexp(u.friction_limit_advance_n, f),
            stick_rmse_n: ldexp(u.stick_rmse_n, f),
            slip_rmse_n: ldexp(u.slip_rmse_n, f),
            rmse_n: ldexp(u.rmse_n, f),
            force_range_n: ldexp(u.force_range_n, f),
            noise_n: ldexp(u.noise_n, f),
            dt_s: ldexp(u.dt_s, t),
            ..u
        };
        let q = &out.params;
        let figures = [
            ("k_tissue", q.stiffness, u.params.stiffness, k),
            ("c_tissue", q.damping, u.params.damping, c),
            ("mu_s N", q.static_limit, u.params.static_limit, f),
            ("mu_k N", q.friction_limit, u.params.friction_limit, f),
            ("tau_ret", q.tau_retract, u.params.tau_retract, t),
            ("tau_adv", q.tau_advance, u.params.tau_advance, t),
            (
                "the standard error of k_tissue",
                out.stiffness_se,
                u.stiffness_se,
                k,
            ),
            (
                "the standard error of c_tissue",
                out.damping_se,
                u.damping_se,
                c,
            ),
            ("the RMSE", out.rmse_n, u.rmse_n, f),
        ];
        for (quantity, value, unit, e) in figures {
            if !value.is_finite() {
                return Err(TissueError::OutOfRange {
                    quantity,
                    log10: unit.abs().log10() + f64::from(e) * std::f64::consts::LOG10_2,
                });
            }
        }
        Ok(out)
    }
}
