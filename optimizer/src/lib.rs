//! optimizer: the best manufacturable cam law under stroke, reversal-angle, radius, preload,
//! separation, ripple and motor-torque limits (DESIGN.md §5).
//!
//! # The problem
//! For each jump count `k`, a law of `k` identical jumps — a dwell, a straight rise, a fall of
//! one line (`oscar`) or of `m` lines (`fall-chain`), circular fillets at every corner — is
//! chosen to maximise the duty asymmetry `Δd` (or another objective) subject to the limits.
//!
//! - **Convex core** ([`lp`]): with the slope angles fixed, lengths, heights and fillet radii
//!   enter the duty fractions, stroke, slope limits, fillet fits, dwell and separation bounds
//!   linearly; a small dense simplex method ([`simplex`]) solves that LP to an exact,
//!   KKT-checked vertex (Clarabel where it gives no checked optimum, and for the certificate of
//!   an infeasible LP), and the angles are updated from its solution until they settle
//!   (sequential LP). Its duals give `d objective / d limit` of each linear
//!   limit; a primal-infeasibility certificate names the conflicting limits.
//! - **Nonlinear layer** ([`search`]): a Nelder–Mead search (argmin) over what the LP cannot
//!   see — the fall's shape (its slope relative to the limit for `oscar`, the exponent `p` of
//!   the spring-balancing profile `(F0 + k h)^(−p)` for `fall-chain`) and the spring preload —
//!   scoring each point by building the law, analysing it (the exact peak drive and brake
//!   torques, separation, ripple, viscoelastic thrust) and keeping the best point that meets
//!   every limit. It is deterministic (two fixed start simplexes, a fixed iteration budget) and
//!   stops with a typed reason ([`SearchStop`]).
//! - **Verification** ([`verify`]): the winner is rebuilt from its corners and fillets as a
//!   polyline law (exactly what `--emit-spec` writes), re-analysed from scratch, and every limit
//!   checked with a stated tolerance (on the torque limits a negative one: the proven error
//!   bound of the exact extreme, so a ✓ holds for the true extreme); an unverified design is
//!   never reported.
//! - **Bound** ([`bound`]): a proven upper bound on `Δd` over every law of the family under the
//!   geometric limits (branch and bound over the slope angles, certified by weak duality), so
//!   a result can say how far it is from the best any design could do, and an infeasible jump
//!   count comes with a proof.

pub mod bound;
mod contact;
mod error;
pub mod lp;
mod outcome;
mod problem;
mod rocking;
pub mod search;
pub mod simplex;
mod smooth_jump;
mod verify;

pub use crate::bound::{AsymmetryBound, asymmetry_bound};
pub use crate::error::OptimizeError;
pub use crate::outcome::{JumpStatus, SearchStop};
pub use crate::problem::{
    Capsule, ContactSetup, DEFAULT_RADIUS_MARGIN, Family, JumpLaws, Limits, Objective, Problem,
};
pub use crate::rocking::rocking_amplitude;
pub use crate::search::{
    Binding, Check, DEFAULT_STARTS, DEFAULT_STARTS_PEAK_TORQUE, JumpResult, ObjectiveBound,
    OptimizeResult, SearchSettings, optimize, optimize_with,
};
pub use crate::verify::verify;
