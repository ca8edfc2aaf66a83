//! Forces on the sliders, follower separation, cam torque with the springs' torque assist, and
//! the inertial rocking moment (DESIGN.md §4).
//!
//! # Force balance of one slider (positive = retraction, the `+h` direction)
//! The cam pushes the slider with the axial contact force
//! `F_c = F0 + k_s h + F_wall + F_guide sign(v) + m a`: the spring `F0 + k_s h` pushes it back
//! onto the cam, the wall traction on the slider opposes its motion (`F_wall = +mu_k N` while
//! it retracts, `−mu_k N` while it advances, 0 in dwell: the ideal model), the guide friction
//! likewise, and `m a` is its inertia (`a = ω² d²h/dθ²`). The cam can only push: `F_c ≥ 0`
//! is contact; where the balance asks for `F_c < 0` the slider leaves the cam, and the torque
//! below counts `F_c = 0` there (the separated flight itself is not modelled).
//!
//! # Torque
//! In the developed plane at `r_p` the slider crosses the surface, of slope angle
//! `β = atan(dh/ds)`, always in `+s` (the cam turns one way), so the friction of the tip
//! (`mu_c = tan φ_c`) always opposes that crossing. The normal force is
//! `N = F_c / (cos β − mu_c sin β)` and its tangential reaction on the cam gives the drive
//! torque `T = r_p F_c tan(β + φ_c)` with β signed: on the rise the cam lifts the slider
//! (`T > 0`), on a fall steeper than `φ_c` the spring drives the cam (`T < 0`, the assist,
//! reduced by friction: `−r_p F_c tan(|β| − φ_c)`). A slope with `β + φ_c ≥ 90°` at the inner
//! contact radius would self-lock the cam: refused. Friction torque is taken at `r_p`; the
//! guide's side load is not coupled to its friction (a constant `F_guide`).
//!
//! Without contact friction `T = F_c dh/dθ` exactly, so the motor's work per revolution is
//! the work done on the sliders: the springs return what they take (`∮ (F0 + k h) dh = 0`),
//! and what is left is the wall and guide friction `(mu_k N + F_guide) · 2H k` per slider.
//!
//! # Exactness
//! Between its breakpoints (every slider's segment ends, arc apexes, the points where
//! `β = −φ_c` and where contact is lost or regained, each shifted by `2πi/n`) the motor torque
//! is smooth; the extremes are proven there by branch and bound ([`TorqueExtremes`]) and the
//! integrals are closed form or adaptive quadrature in each segment's smooth parameter
//! (`docs/torque.md` gives the proofs). Sharp corners carry velocity jumps, whose impulses are
//! outside a rigid kinematic model: they are excluded from the torque and reported by the
//! separation analysis (a crest corner separates at any speed).
//!
//! # Rocking
//! The transverse moment of the sliders' inertial forces and its exact amplitude over a
//! revolution, by branch and bound between the same kind of breakpoints:
//! [`rocking_moment_amplitude`] (the proof is in its module's docs).

mod exact;
pub(crate) mod pieces;

#[cfg(test)]
mod regress;
mod rocking;

use std::f64::consts::TAU;

use crate::curve::LiftCurve;
use crate::error::LawError;
use crate::kinematics::Motion;
use crate::law::CamLaw;
use crate::segment::Segment;

pub use self::exact::{EXTREME_TOLERANCE, TorqueExtreme, TorqueExtremes};
use self::exact::{TorqueSweep, piece_work};
use self::pieces::{Forces, SliderPiece, slider_pieces};
pub use self::rocking::{RockingAmplitude, rocking_moment_amplitude, rocking_moment_at};

/// What loads one slider and the cam (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderLoads {
    /// Moving mass per slider `m`, kg.
    pub mass: f64,
    /// Spring rate `k_s`, N/m.
    pub spring_rate: f64,
    /// Spring preload `F0` at `h = 0`, N.
    pub preload: f64,
    /// Wall traction limit `mu_k N` (ideal model), N.
    pub wall_friction: f64,
    /// Constant guide friction, N.
    pub guide_friction: f64,
    /// Tip–cam friction coefficient `mu_c` (0 for a roller).
    pub contact_friction: f64,
}

impl SliderLoads {
    /// Checks every value is finite and ≥ 0.
    pub fn validate(&self) -> Result<(), LawError> {
        for (name, v) in [
            ("mass", self.mass),
            ("spring rate", self.spring_rate),
            ("preload", self.preload),
            ("wall friction", self.wall_friction),
            ("guide friction", self.guide_friction),
            ("contact friction", self.contact_friction),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(LawError::InvalidInput {
                    name,
                    value: v,
                    rule: "must be a finite number ≥ 0".into(),
                });
            }
        }
        Ok(())
    }

    fn motion_force(&self, m: Motion) -> f64 {
        (self.wall_friction + self.guide_friction) * m.sign()
    }
}

/// One slider's contact force and torque at a point of the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    /// Axial force balance `F0 + k h + F_wall + F_guide sign v + m a`, N (negative = separation).
    pub balance: f64,
    /// Contact force `max(balance, 0)`, N.
    pub contact: f64,
    /// Drive torque on the cam, N·m.
    pub torque: f64,
}

/// Where the follower is closest to leaving the cam.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowerSeparation {
    /// Smallest force balance over the revolution at the given speed, N (negative = separation).
    pub min_margin: f64,
    /// Cam angle of it, rad.
    pub at_theta: f64,
    /// Highest cam speed with contact everywhere, rad/s: `None` when no crest limits it
    /// (contact at every speed), `Some(0.0)` when it separates at any speed.
    pub max_safe_omega: Option<f64>,
    /// Why the limit is what it is, in words.
    pub reason: String,
    /// Angle where the speed limit binds, rad.
    pub limit_theta: Option<f64>,
}

/// Torque of the motor over one revolution.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorTorque {
    /// Sample angles `2πj/samples`, rad.
    pub theta: Vec<f64>,
    /// Motor torque at the samples (sum over sliders plus bearing loss), N·m.
    pub torque: Vec<f64>,
    /// Exact mean (work per revolution / 2π), N·m.
    pub mean: f64,
    /// Exact smallest motor torque (proven extreme), N·m.
    pub min: f64,
    /// Exact largest motor torque (peak drive torque with the assist), N·m.
    pub max: f64,
    /// Exact root mean square (an integral), N·m.
    pub rms: f64,
    /// Exact peak drive torque without the assist: negative slider torques clipped to 0, N·m.
    pub peak_without_assist: f64,
    /// Energy the falling sliders return to the cam per revolution, J (exact).
    pub assist_energy: f64,
    /// Work per revolution, J (exact).
    pub work_per_rev: f64,
}

/// The motor torque with its proven extremes and the error estimates of its integrals.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueReport {
    /// The sampled series and every exact figure.
    pub series: MotorTorque,
    /// The extremes with their angles and proven gaps.
    pub extremes: TorqueExtremes,
    /// Number of intervals of θ between breakpoints.
    pub breakpoints: usize,
    /// Error estimate of the work per revolution (quadrature on arcs with tip friction), J.
    pub work_error: f64,
    /// Error estimate of `∫ T² dθ`, N²·m²·rad.
    pub square_error: f64,
}

/// The force and torque model of a capsule: `n` identical sliders on one law.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveModel<'a> {
    law: &'a CamLaw,
    sliders: usize,
    loads: SliderLoads,
    bearing_loss: f64,
}

impl<'a> DriveModel<'a> {
    /// Builds the model, refusing loads out of range and slopes that would self-lock the cam at
    /// the inner contact radius `inner_radius` (m).
    pub fn new(
        law: &'a CamLaw,
        sliders: usize,
        loads: SliderLoads,
        bearing_loss: f64,
        inner_radius: f64,
    ) -> Result<DriveModel<'a>, LawError> {
        loads.validate()?;
        if let Some(g) = law
            .segments()
            .iter()
            .find(|g| matches!(g, Segment::Smooth(p) if p.offset != 0.0))
        {
            return Err(LawError::InvalidInput {
                name: "cam law",
                value: law.theta_of(g.start()).to_degrees(),
                rule: "the force and torque model takes a pitch law, not an offset surface or tool path (the value is the offset piece's start, in degrees)".into(),
            });
        }
        if !(bearing_loss.is_finite() && bearing_loss >= 0.0) {
            return Err(LawError::InvalidInput {
                name: "bearing loss",
                value: bearing_loss,
                rule: "must be ≥ 0".into(),
            });
        }
        let phi = loads.contact_friction.atan();
        let rise = law.max_rise_angle(inner_radius);
        if rise + phi >= std::f64::consts::FRAC_PI_2 {
            // find where
            let r = law.pitch_radius();
            let (at, _) = law.segments().iter().fold((0.0, 0.0), |(at, best), g| {
                let m = g.max_rise_slope();
                if m > best {
                    (g.start() / r, m)
                } else {
                    (at, best)
                }
            });
            return Err(LawError::InvalidInput {
                name: "contact friction",
                value: loads.contact_friction,
                rule: format!(
                    "the cam self-locks: the rise near θ = {:.3}° is {:.3}° steep at the inner radius {:.3} mm and the friction angle is {:.3}°, together ≥ 90°",
                    at.to_degrees(),
                    rise.to_degrees(),
                    inner_radius * 1e3,
                    phi.to_degrees()
                ),
            });
        }
        Ok(DriveModel {
            law,
            sliders: sliders.max(1),
            loads,
            bearing_loss,
        })
    }

    /// Contact force and torque of a slider at law abscissa `s` of segment `g` (no phase).
    fn state_at(&self, g: &Segment, s: f64, motion: Motion, omega: f64) -> ContactState {
        let l = &self.loads;
        let r = self.law.pitch_radius();
        let h = g.h(s);
        let slope = g.dh(s);
        let acc = omega * omega * r * r * g.d2h(s);
        let balance = l.preload + l.spring_rate * h + l.motion_force(motion) + l.mass * acc;
        let contact = balance.max(0.0);
        let mu = l.contact_friction;
        // tan(β + φ) = (tan β + μ) / (1 − μ tan β)
        let torque = r * contact * (slope + mu) / (1.0 - mu * slope);
        ContactState {
            balance,
            contact,
            torque,
        }
    }

    /// One slider's state at cam angle θ (the slider at phase 0).
    pub fn slider_state(&self, theta: f64, omega: f64) -> ContactState {
        let (i, s) = self.law.locate(theta);
        let g = &self.law.segments()[i];
        self.state_at(g, s, pieces::motion_of(g, s), omega)
    }

    /// The pieces of one slider's law at speed `omega`, with its force coefficients.
    pub(crate) fn slider_pieces(&self, omega: f64) -> (Vec<SliderPiece>, Forces) {
        let f = Forces::new(&self.loads, omega, self.law.pitch_radius());
        (slider_pieces(self.law.segments(), &f), f)
    }

    /// Follower separation at cam speed `omega` (rad/s), exact from the segments.
    ///
    /// On every piece (a segment cut at its apex and torque-sign points) the balance
    /// `A + k h + m ω² r_p² h''` is monotone: on a line `h'' = 0` and `h` is linear; on a crest
    /// arc `h = h_c + R cos α` and `h'' = −1/(R cos³ α)` both fall with `|α|`, on a valley both
    /// rise. So its smallest value is at a piece end, and those are all evaluated.
    pub fn separation(&self, omega: f64) -> FollowerSeparation {
        let r = self.law.pitch_radius();
        let l = &self.loads;
        let mut min_margin = f64::INFINITY;
        let mut at_theta = 0.0;
        let mut omega2_limit = f64::INFINITY;
        let mut limit_theta = None;
        let mut reason = String::from("no crest curvature: contact holds at every speed");
        let mut at_rest_fails = false;
        let (pieces, f) = self.slider_pieces(omega);
        for p in &pieces {
            let g = p.seg;
            if let Segment::Smooth(_) = g {
                // not monotone: the smallest balance and the speed limit by branch and bound
                let (b, s) = f.smooth_balance_min(&g, p.s0, p.s1, p.motion);
                if b < min_margin {
                    min_margin = b;
                    at_theta = s / r;
                }
                let (w2, at, static_fails) = self.smooth_speed_limit(&g, p, omega2_limit);
                at_rest_fails |= static_fails;
                if let Some(s) = at
                    && w2 < omega2_limit
                {
                    omega2_limit = w2;
                    limit_theta = Some(s / r);
                    reason = format!("crest curvature at θ = {:.3}°", (s / r).to_degrees());
                }
                continue;
            }
            for s in [p.s0, p.s1] {
                // evaluate at the piece's ends with the piece's own motion
                let balance = f.balance(&g, s, p.motion);
                if balance < min_margin {
                    min_margin = balance;
                    at_theta = s / r;
                }
                let a_static = l.preload + l.spring_rate * g.h(s) + l.motion_force(p.motion);
                if a_static < 0.0 {
                    at_rest_fails = true;
                }
                let b = l.mass * r * r * g.d2h(s);
                if b < 0.0 && a_static >= 0.0 {
                    let w2 = a_static / -b;
                    if w2 < omega2_limit {
                        omega2_limit = w2;
                        limit_theta = Some(s / r);
                        reason = format!("crest curvature at θ = {:.3}°", (s / r).to_degrees());
                    }
                }
            }
        }
        if let Some(c) = self.law.corners().iter().find(|c| c.is_convex())
            && l.mass > 0.0
        {
            omega2_limit = 0.0;
            limit_theta = Some(c.s / r);
            reason = format!(
                "sharp crest corner at θ = {:.3}°: the slider's velocity jumps there, so it leaves the cam at any speed; blend the corner",
                (c.s / r).to_degrees()
            );
        }
        if at_rest_fails {
            omega2_limit = 0.0;
            reason = "the spring force does not cover the wall and guide friction on the fall: the slider leaves the cam at any speed; raise the preload".into();
        }
        let max_safe_omega = omega2_limit.is_finite().then(|| omega2_limit.sqrt());
        FollowerSeparation {
            min_margin,
            at_theta: at_theta.rem_euclid(TAU),
            max_safe_omega,
            reason,
            limit_theta,
        }
    }

    /// The largest `ω²` (rad²/s²) up to which the slider keeps contact on the smooth piece `p`
    /// of segment `g`, at most `cap`, with the abscissa that limits it (`None` if the piece
    /// does not lower it below `cap`), and whether the static balance fails somewhere on it.
    /// The balance `A(s) + ω² B(s)` (`A` static, `B = m r_p² h''`) has a smallest value over
    /// the piece that is concave and non-increasing in `ω²` once it is negative, so its zero
    /// is found by bisection on `ω²` (to a relative 1e-10; the limit returned is the lower
    /// end, where contact is proven), each step a certified sign
    /// ([`Forces::smooth_balance_holds`] at that speed).
    fn smooth_speed_limit(
        &self,
        g: &Segment,
        p: &SliderPiece,
        cap: f64,
    ) -> (f64, Option<f64>, bool) {
        let r = self.law.pitch_radius();
        let forces = |w2: f64| Forces::new(&self.loads, w2.sqrt(), r);
        let holds = |w2: f64| forces(w2).smooth_balance_holds(g, p.s0, p.s1, p.motion);
        if !holds(0.0) {
            return (0.0, None, true);
        }
        if self.loads.mass == 0.0 {
            return (f64::INFINITY, None, false);
        }
        // an upper bracket: the cap, or growing until contact is lost
        let mut hi = if cap.is_finite() { cap } else { 1.0 };
        let mut grow = 0;
        while holds(hi) {
            if cap.is_finite() || grow > 120 {
                return (hi, None, false); // contact holds up to the cap (or at every speed)
            }
            hi *= 16.0;
            grow += 1;
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if hi - lo <= 1e-10 * hi || mid <= lo || mid >= hi {
                break;
            }
            if holds(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let at = forces(hi).smooth_balance_min(g, p.s0, p.s1, p.motion).1;
        (lo, Some(at), false)
    }

    /// The exact extremes of the motor torque at cam speed `omega` (rad/s): minimum, maximum
    /// and the peak without the assist, each with its angle, proven to
    /// [`EXTREME_TOLERANCE`] (relative) by branch and bound between the breakpoints. Costs
    /// one sweep over the `n × pieces` breakpoints plus a few evaluations on the pieces near
    /// an extreme, each over only the sliders then on an arc.
    pub fn torque_extremes(&self, omega: f64) -> TorqueExtremes {
        let (pieces, f) = self.slider_pieces(omega);
        TorqueSweep::new(&pieces, f, self.sliders, self.bearing_loss).extremes()
    }

    /// The exact peak drive torque (the maximum of the motor torque) and the exact brake torque
    /// (its minimum: negative where the springs drive the cam) at cam speed `omega`, each
    /// proven to [`EXTREME_TOLERANCE`]; what a torque limit needs, without the clipped peak.
    pub fn peak_drive_and_brake(&self, omega: f64) -> (TorqueExtreme, TorqueExtreme) {
        let (pieces, f) = self.slider_pieces(omega);
        TorqueSweep::new(&pieces, f, self.sliders, self.bearing_loss).drive_and_brake()
    }

    /// The exact peak drive torque alone (see [`DriveModel::peak_drive_and_brake`]).
    pub fn peak_drive(&self, omega: f64) -> TorqueExtreme {
        let (pieces, f) = self.slider_pieces(omega);
        TorqueSweep::new(&pieces, f, self.sliders, self.bearing_loss).extreme(1.0, false)
    }

    /// The exact brake torque alone: the minimum of the motor torque (see
    /// [`DriveModel::peak_drive_and_brake`]).
    pub fn peak_brake(&self, omega: f64) -> TorqueExtreme {
        let (pieces, f) = self.slider_pieces(omega);
        TorqueSweep::new(&pieces, f, self.sliders, self.bearing_loss).extreme(-1.0, false)
    }

    /// Motor torque over one revolution at cam speed `omega`: the series sampled at
    /// `samples` angles (for plots and traces), every figure exact (see [`TorqueReport`]).
    pub fn motor_torque(&self, omega: f64, samples: usize) -> MotorTorque {
        self.torque_report(omega, samples).series
    }

    /// Motor torque with its exact extremes and their angles; `samples` only sets the
    /// sampled series.
    pub fn torque_report(&self, omega: f64, samples: usize) -> TorqueReport {
        let n = self.sliders;
        let per = samples.max(1).div_ceil(n);
        let m = per * n;
        let theta: Vec<f64> = (0..m).map(|j| TAU * j as f64 / m as f64).collect();
        let single: Vec<ContactState> =
            theta.iter().map(|&t| self.slider_state(t, omega)).collect();
        let mut torque = vec![self.bearing_loss; m];
        for i in 0..n {
            let shift = i * per;
            for j in 0..m {
                torque[j] += single[(j + m - shift) % m].torque;
            }
        }
        let (pieces, f) = self.slider_pieces(omega);
        let (work, work_error) = piece_work(&pieces, &f);
        let work1: f64 = work.iter().sum();
        let assist1: f64 = work.iter().map(|w| (-w).max(0.0)).sum();
        let sweep = TorqueSweep::new(&pieces, f, n, self.bearing_loss);
        let extremes = sweep.extremes();
        let (square, square_error) = sweep.square_integral();
        let work_per_rev = n as f64 * work1 + self.bearing_loss * TAU;
        TorqueReport {
            series: MotorTorque {
                theta,
                torque,
                mean: work_per_rev / TAU,
                min: extremes.min.value,
                max: extremes.max.value,
                rms: (square.max(0.0) / TAU).sqrt(),
                peak_without_assist: extremes.peak_without_assist.value,
                assist_energy: n as f64 * assist1,
                work_per_rev,
            },
            extremes,
            breakpoints: sweep.len(),
            work_error: n as f64 * work_error,
            square_error,
        }
    }

    /// The law.
    pub fn law(&self) -> &'a CamLaw {
        self.law
    }

    /// The loads.
    pub fn loads(&self) -> &SliderLoads {
        &self.loads
    }

    /// Number of sliders.
    pub fn sliders(&self) -> usize {
        self.sliders
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OscarParams, oscar};
    use approx::assert_relative_eq;

    fn law(k: u32, blend: f64) -> CamLaw {
        oscar(
            0.010,
            &OscarParams {
                jumps: k,
                stroke: 0.010,
                advance_fraction: 0.085,
                dwell_fraction: 0.02,
                blend,
                rise_law: crate::MotionLaw::Line,
                fall_law: crate::MotionLaw::Line,
            },
        )
        .unwrap()
    }

    fn loads() -> SliderLoads {
        SliderLoads {
            mass: 0.0,
            spring_rate: 5000.0,
            preload: 2.0,
            wall_friction: 0.0,
            guide_friction: 0.0,
            contact_friction: 0.0,
        }
    }

    #[test]
    fn torque_is_spring_energy_derivative_without_losses() {
        for blend in [0.0, 0.0008] {
            let lw = law(2, blend);
            let m = DriveModel::new(&lw, 12, loads(), 0.0, 0.009).unwrap();
            let t = m.motor_torque(1.0, 3600);
            let x0 = 2.0 / 5000.0;
            let energy = |th: f64| -> f64 {
                (0..12)
                    .map(|i| 0.5 * 5000.0 * (x0 + lw.h(th - crate::slider_phase(i, 12))).powi(2))
                    .sum()
            };
            let e = 1e-7;
            for j in (0..3600).step_by(7) {
                let th = t.theta[j] + 0.3e-3; // off the sample grid's corners
                let direct: f64 = (0..12)
                    .map(|i| m.slider_state(th - crate::slider_phase(i, 12), 1.0).torque)
                    .sum();
                let fd = (energy(th + e) - energy(th - e)) / (2.0 * e);
                assert_relative_eq!(direct, fd, epsilon = 1e-6, max_relative = 1e-6);
            }
            assert!(t.mean.abs() < 1e-12, "mean {}", t.mean);
            assert!(t.max > 0.1 && t.min < -0.1, "the springs swing the torque");
        }
    }

    #[test]
    fn mean_torque_with_wall_friction_is_friction_work() {
        for (k, blend) in [(1, 0.0), (3, 0.0), (2, 0.0005)] {
            let lw = law(k, blend);
            let l = SliderLoads {
                wall_friction: 0.14,
                ..loads()
            };
            let m = DriveModel::new(&lw, 12, l, 0.0, 0.009).unwrap();
            let t = m.motor_torque(1.0, 3600);
            let travel = 2.0 * lw.stroke() * k as f64;
            assert_relative_eq!(t.mean, 12.0 * 0.14 * travel / TAU, max_relative = 1e-10);
        }
    }

    #[test]
    fn power_balance_with_every_loss() {
        let lw = law(1, 0.0008);
        let l = SliderLoads {
            mass: 0.0015,
            spring_rate: 5000.0,
            preload: 2.0,
            wall_friction: 0.14,
            guide_friction: 0.02,
            contact_friction: 0.1,
        };
        let omega = 3.0;
        let m = DriveModel::new(&lw, 12, l, 0.001, 0.009).unwrap();
        let t = m.motor_torque(omega, 3600);
        // dissipated power: wall + guide friction over the travel, contact friction
        // μ N V_slide with N = F_c / (cos β − μ sin β), V_slide = ω r_p / cos β, bearing loss
        let r = lw.pitch_radius();
        let steps = 400_000;
        let mut contact_loss = 0.0;
        for j in 0..steps {
            let th = TAU * (j as f64 + 0.5) / steps as f64;
            let st = m.slider_state(th, omega);
            let beta = (lw.dh_dtheta(th) / r).atan();
            contact_loss +=
                0.1 * st.contact * omega * r / (beta.cos() * (beta.cos() - 0.1 * beta.sin()));
        }
        contact_loss /= steps as f64;
        let travel = 2.0 * lw.stroke();
        let friction = (0.14 + 0.02) * travel * omega / TAU;
        let dissipated = 12.0 * (friction + contact_loss) + 0.001 * omega;
        assert_relative_eq!(t.mean * omega, dissipated, max_relative = 1e-5);
        // the sampled mean agrees with the exact one
        let sampled = t.torque.iter().sum::<f64>() / t.torque.len() as f64;
        assert_relative_eq!(sampled, t.mean, max_relative = 2e-3);
    }

    #[test]
    fn assist_energy_and_clipped_peak() {
        let lw = law(1, 0.0008);
        let m = DriveModel::new(&lw, 12, loads(), 0.0, 0.009).unwrap();
        let t = m.motor_torque(1.0, 3600);
        // frictionless: the fall returns exactly the spring energy stored on the rise
        let x0 = 2.0 / 5000.0;
        let stored = 12.0
            * (0.5 * 5000.0 * (x0 + 0.01f64.min(lw.stroke())).powi(2) - 0.5 * 5000.0 * x0 * x0);
        assert_relative_eq!(t.assist_energy, stored, max_relative = 1e-9);
        // without the assist the peak is the rising sliders' alone: a brute force (dense
        // samples, then a golden-section refinement around the best) meets the exact figure
        let clipped = |th: f64| -> f64 {
            (0..12)
                .map(|i| {
                    m.slider_state(th - crate::slider_phase(i, 12), 1.0)
                        .torque
                        .max(0.0)
                })
                .sum()
        };
        let steps = 36_000;
        let w = TAU / steps as f64;
        let best = (0..steps)
            .map(|j| j as f64 * w)
            .max_by(|a, b| clipped(*a).total_cmp(&clipped(*b)))
            .unwrap();
        let (mut lo, mut hi) = (best - w, best + w);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if clipped(x1) < clipped(x2) {
                lo = x1;
            } else {
                hi = x2;
            }
        }
        let direct = clipped(best).max(clipped(0.5 * (lo + hi)));
        assert!(
            t.peak_without_assist >= direct * (1.0 - 1e-12),
            "{} < {direct}",
            t.peak_without_assist
        );
        assert_relative_eq!(t.peak_without_assist, direct, max_relative = 1e-9);
        assert!(
            t.peak_without_assist > t.max + 0.01,
            "the assist lowers the peak"
        );
    }

    #[test]
    fn separation_closed_form_on_a_crest() {
        let lw = law(1, 0.0008);
        let l = SliderLoads {
            mass: 0.0015,
            wall_friction: 0.14,
            guide_friction: 0.02,
            ..loads()
        };
        let m = DriveModel::new(&lw, 12, l, 0.0, 0.009).unwrap();
        let sep = m.separation(1.0);
        let w = sep.max_safe_omega.unwrap();
        // at the limit speed the balance touches zero, just above it is negative
        let at = |omega: f64| m.separation(omega).min_margin;
        assert!(at(0.999 * w) > 0.0);
        assert!(at(1.001 * w) < 0.0);
        // dense brute force: no sampled balance below the reported minimum
        let omega = 0.9 * w;
        let rep = m.separation(omega);
        for j in 0..200_000 {
            let th = TAU * (j as f64 + 0.5) / 200_000.0;
            assert!(m.slider_state(th, omega).balance >= rep.min_margin - 1e-9);
        }
    }

    #[test]
    fn separation_at_any_speed_on_sharp_crest_or_weak_spring() {
        let sharp = law(1, 0.0);
        let l = SliderLoads {
            mass: 0.0015,
            ..loads()
        };
        let sep = DriveModel::new(&sharp, 12, l, 0.0, 0.009)
            .unwrap()
            .separation(1.0);
        assert_eq!(sep.max_safe_omega, Some(0.0));
        assert!(sep.reason.contains("sharp crest"), "{}", sep.reason);
        let weak = SliderLoads {
            preload: 0.0,
            spring_rate: 0.0,
            wall_friction: 0.14,
            ..l
        };
        let sep = DriveModel::new(&law(1, 0.0008), 12, weak, 0.0, 0.009)
            .unwrap()
            .separation(1.0);
        assert_eq!(sep.max_safe_omega, Some(0.0));
        assert!(sep.min_margin < 0.0);
        // without mass nothing limits the speed
        let sep = DriveModel::new(&law(1, 0.0008), 12, loads(), 0.0, 0.009)
            .unwrap()
            .separation(1.0);
        assert_eq!(sep.max_safe_omega, None);
    }

    #[test]
    fn self_locking_is_refused() {
        let steep = oscar(
            0.004,
            &OscarParams {
                jumps: 3,
                stroke: 0.010,
                advance_fraction: 0.3,
                dwell_fraction: 0.0,
                blend: 0.0,
                rise_law: crate::MotionLaw::Line,
                fall_law: crate::MotionLaw::Line,
            },
        )
        .unwrap();
        let l = SliderLoads {
            contact_friction: 0.8,
            ..loads()
        };
        let e = DriveModel::new(&steep, 12, l, 0.0, 0.003).unwrap_err();
        assert!(e.to_string().contains("self-locks"), "{e}");
        assert!(DriveModel::new(&steep, 12, loads(), 0.0, 0.003).is_ok());
    }
}
