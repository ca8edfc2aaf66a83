//! [`SmoothSpan`]: the segment form of a [`Smooth`] piece — the whole piece or a clipped part
//! of it, on the pitch curve or on an exact offset of it.

use crate::curve::{LiftCurve, SlopeSplit};
use crate::line::FLAT_SLOPE;

use super::error::SmoothError;
use super::piece::Smooth;

/// Relative slack on the clip span against the piece's span (a span split at a seam and
/// shifted by a period moves its ends by a few ulps of the period).
const CLIP_SLACK: f64 = 1e-12;

/// A smooth segment of a law: the part `[s0, s1)` of the curve `Y(x)` that is the piece
/// `piece` offset by the signed normal distance `offset`.
///
/// - `offset = 0`: `Y = h`, the piece itself (the pitch curve).
/// - `offset = δ ≠ 0`: the exact parallel curve at distance `δ` along the unit normal to the
///   cam side (`δ > 0` the cam surface of a tip of radius `δ`, `δ < 0` a tool path above the
///   surface, as [`Smooth::offset_point`]), written as a graph over its own abscissa `x`
///   ([`Smooth::offset_graph`]). Only flat-ended laws (every law but
///   [`super::MotionLaw::Line`]) may be offset: their offset spans exactly `[piece.s0,
///   piece.s1]`, so the clip span lives inside it whatever the offset.
///
/// Why the whole piece is kept: a law wrapped at θ = 0, rotated by an arbitrary angle, or cut
/// at an offset's seam splits a smooth piece, and each part must still evaluate the piece's
/// own closed form (`h₀ + Δh f((s − s₀)/Δs)` with the piece's `s₀`, `Δs`), not a re-normalised
/// law (which would be a different curve). [`SmoothSpan::split_at`] and
/// [`SmoothSpan::shifted`] keep the piece and move only the clip.
///
/// Exactness: at `offset = 0` every figure is the piece's closed form. At `offset ≠ 0`, `Y`,
/// `Y′ = h′(σ)`, `Y″ = h″(σ)/(1 + δκ(σ))` and `Y‴` are closed form at the pitch abscissa `σ`
/// of `x`, which a safeguarded Newton iteration solves to full precision; the area is an
/// adaptive Gauss–Kronrod quadrature with an error estimate (see [`SmoothSpan::area_with_error`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothSpan {
    /// The whole piece (of the pitch curve) this segment is a part of.
    pub piece: Smooth,
    /// Signed normal offset `δ` from the piece, m (0 on the pitch curve; positive towards the
    /// cam).
    pub offset: f64,
    /// Start of the clip, on the abscissa of the (offset) curve, m.
    pub s0: f64,
    /// End of the clip, m.
    pub s1: f64,
}

impl SmoothSpan {
    /// The whole piece on the pitch curve.
    pub fn new(piece: Smooth) -> SmoothSpan {
        SmoothSpan {
            piece,
            offset: 0.0,
            s0: piece.s0,
            s1: piece.s1,
        }
    }

    /// The whole piece offset by `offset` (flat-ended laws; see [`SmoothSpan`]).
    pub fn offset_of(piece: Smooth, offset: f64) -> SmoothSpan {
        SmoothSpan {
            offset,
            ..SmoothSpan::new(piece)
        }
    }

    /// Checks the piece ([`Smooth::validate`]), a finite offset and clip, a clip inside the
    /// piece's span (`piece.s0 ≤ s0 < s1 ≤ piece.s1`, up to a relative `1e-12` of the
    /// abscissae), no offset of a [`super::MotionLaw::Line`] piece, and a regular offset
    /// ([`Smooth::check_offset`]).
    pub fn validate(&self) -> Result<(), SmoothError> {
        self.piece.validate()?;
        for (name, value) in [
            ("offset", self.offset),
            ("clip start", self.s0),
            ("clip end", self.s1),
        ] {
            if !value.is_finite() {
                return Err(SmoothError::InvalidInput {
                    name,
                    value,
                    rule: "must be finite",
                });
            }
        }
        if !(self.s1 > self.s0) {
            return Err(SmoothError::InvalidInput {
                name: "clip length",
                value: self.s1 - self.s0,
                rule: "the clip must run forward in s (s1 > s0)",
            });
        }
        let slack = CLIP_SLACK * (1.0 + self.piece.s0.abs().max(self.piece.s1.abs()));
        if self.s0 < self.piece.s0 - slack || self.s1 > self.piece.s1 + slack {
            return Err(SmoothError::InvalidInput {
                name: "clip",
                value: if self.s0 < self.piece.s0 {
                    self.s0
                } else {
                    self.s1
                },
                rule: "the clip must lie inside the piece's span",
            });
        }
        if self.offset != 0.0 {
            if !self.piece.law.has_flat_ends() {
                return Err(SmoothError::InvalidInput {
                    name: "offset",
                    value: self.offset,
                    rule: "a line-law piece is offset as a Line segment, not as a smooth one",
                });
            }
            self.piece.check_offset(self.offset)?;
        }
        Ok(())
    }

    /// True when the clip is the whole piece.
    pub fn is_whole(&self) -> bool {
        self.s0 == self.piece.s0 && self.s1 == self.piece.s1
    }

    /// The same segment moved by `ds` along `s` (piece and clip).
    pub fn shifted(&self, ds: f64) -> SmoothSpan {
        SmoothSpan {
            piece: self.piece.shifted(ds),
            offset: self.offset,
            s0: self.s0 + ds,
            s1: self.s1 + ds,
        }
    }

    /// Splits the clip at `s` into two clips of the same piece and offset.
    pub fn split_at(&self, s: f64) -> (SmoothSpan, SmoothSpan) {
        (SmoothSpan { s1: s, ..*self }, SmoothSpan { s0: s, ..*self })
    }

    /// The same clip of the curve offset by `delta` more (parallel curves compose: the offset
    /// by `δ₂` of the offset by `δ₁` is the offset by `δ₁ + δ₂` of the piece). The clip is
    /// moved with the curve: its ends are the abscissae of the offset points of the current
    /// ends' pitch points. Call [`SmoothSpan::validate`] on the result to know it is regular.
    pub fn offset_by(&self, delta: f64) -> SmoothSpan {
        let total = self.offset + delta;
        let x_of = |x: f64| {
            if self.is_end(x) {
                return x; // the flat ends are fixed points of every offset
            }
            let sigma = self.sigma(x);
            self.piece.offset_point(sigma, total).0
        };
        SmoothSpan {
            piece: self.piece,
            offset: total,
            s0: x_of(self.s0),
            s1: x_of(self.s1),
        }
    }

    fn is_end(&self, x: f64) -> bool {
        x == self.piece.s0 || x == self.piece.s1
    }

    /// The pitch abscissa `σ` whose offset point has abscissa `x` (`x` itself at offset 0).
    pub fn sigma(&self, x: f64) -> f64 {
        if self.offset == 0.0 || self.is_end(x) {
            x
        } else {
            self.piece.offset_graph(x, self.offset).0
        }
    }

    /// `σ`, `1 + δκ(σ)` and the pitch derivatives at `σ`.
    fn at(&self, x: f64) -> (f64, f64, [f64; 3]) {
        let sigma = self.sigma(x);
        let p = &self.piece;
        let d = [p.dh(sigma), p.d2h(sigma), p.d3h(sigma)];
        let stretch = if self.offset == 0.0 {
            1.0
        } else {
            1.0 + self.offset * p.curvature(sigma)
        };
        (sigma, stretch, d)
    }

    /// Steepest `|dY/dx|` over the clip (exact): `|h′|` peaks at the piece's midpoint and
    /// falls monotonically on either side, so its sup over a clip is at the clip's point
    /// nearest the midpoint.
    pub fn steepest_slope(&self) -> f64 {
        let mid = 0.5 * (self.piece.s0 + self.piece.s1);
        let (a, b) = (self.sigma(self.s0), self.sigma(self.s1));
        if a <= mid && mid <= b {
            self.piece.steepest_slope()
        } else {
            let nearest = if mid < a { a } else { b };
            self.piece.dh(nearest).abs()
        }
    }

    /// Largest `|h''|` over the clip of a pitch span (offset 0), exact: `|f''|` is monotone
    /// between the law's [`super::MotionLaw::acceleration_breaks`], so the sup is at a clip
    /// end or a break inside. Returns the value (1/m) and where; `None` for an offset span.
    pub fn peak_d2h(&self) -> Option<(f64, f64)> {
        self.peak_over(&self.piece.law.acceleration_breaks(), |s| {
            self.piece.d2h(s).abs()
        })
    }

    /// Largest `|h'''|` over the clip of a pitch span (offset 0), exact, as
    /// [`SmoothSpan::peak_d2h`] with [`super::MotionLaw::jerk_breaks`] (1/m², and where). The
    /// one-sided values at the piece's ends count (`h'''` steps there against a dwell for
    /// most laws).
    pub fn peak_d3h(&self) -> Option<(f64, f64)> {
        self.peak_over(&self.piece.law.jerk_breaks(), |s| self.piece.d3h(s).abs())
    }

    fn peak_over(&self, breaks: &[f64], g: impl Fn(f64) -> f64) -> Option<(f64, f64)> {
        if self.offset != 0.0 {
            return None;
        }
        let p = &self.piece;
        let l = p.s1 - p.s0;
        let mut best = (g(self.s0), self.s0);
        let mut take = |s: f64| {
            let v = g(s);
            if v > best.0 {
                best = (v, s);
            }
        };
        take(self.s1);
        for &u in breaks {
            let s = p.s0 + u * l;
            if s > self.s0 && s < self.s1 {
                take(s);
            }
        }
        Some(best)
    }

    /// `∫ Y dx` over the clip with an error estimate, m²: closed form at offset 0 (error 0,
    /// `h₀ Δx + Δh Δs (F(u₁) − F(u₀))` with [`super::MotionLaw::integral`]); at offset `δ`
    /// `∫ Y(σ) x′(σ) dσ` with `x′ = 1 + δκ` over the pitch span of the clip, by adaptive
    /// Gauss–Kronrod split at the law's knots (the integrand is analytic between them), with
    /// its error estimate (not a proven bound).
    pub fn area_with_error(&self) -> (f64, f64) {
        let p = &self.piece;
        if self.offset == 0.0 {
            if self.is_whole() {
                return (p.area(), 0.0);
            }
            let l = p.s1 - p.s0;
            let u = |s: f64| (s - p.s0) / l;
            let fa = p.law.integral(u(self.s0));
            let fb = p.law.integral(u(self.s1));
            return (p.h0 * (self.s1 - self.s0) + p.rise() * l * (fb - fa), 0.0);
        }
        let (a, b) = (self.sigma(self.s0), self.sigma(self.s1));
        let delta = self.offset;
        let f = |sigma: f64| {
            let (_, y) = p.offset_point(sigma, delta);
            y * (1.0 + delta * p.curvature(sigma))
        };
        let l = p.s1 - p.s0;
        let mut cuts = vec![a];
        for &k in p.law.knots() {
            let s = p.s0 + k * l;
            if s > a && s < b {
                cuts.push(s);
            }
        }
        cuts.push(b);
        let spans: Vec<(f64, f64)> = cuts.windows(2).map(|w| (w[0], w[1])).collect();
        let (values, error) = crate::quad::integrate_all(&spans, &|_, x| f(x), 1e-14);
        let value = values.iter().sum();
        (value, error)
    }
}

impl LiftCurve for SmoothSpan {
    fn start(&self) -> f64 {
        self.s0
    }
    fn end(&self) -> f64 {
        self.s1
    }
    fn h(&self, s: f64) -> f64 {
        if self.offset == 0.0 {
            self.piece.h(s)
        } else {
            self.piece.offset_graph(s, self.offset).1
        }
    }
    fn dh(&self, s: f64) -> f64 {
        self.piece.dh(self.sigma(s))
    }
    fn d2h(&self, s: f64) -> f64 {
        let (_, stretch, d) = self.at(s);
        d[1] / stretch
    }
    fn d3h(&self, s: f64) -> f64 {
        let (_, stretch, d) = self.at(s);
        if self.offset == 0.0 {
            return d[2];
        }
        // Y‴ = [h‴ (1 + δκ) − h″ δ κ′] / (1 + δκ)³, κ′ = h‴/w³ − 3 h′ h″²/w⁵, w = √(1 + h′²)
        let w2 = 1.0 + d[0] * d[0];
        let w3 = w2 * w2.sqrt();
        let dk = d[2] / w3 - 3.0 * d[0] * d[1] * d[1] / (w3 * w2);
        (d[2] * stretch - d[1] * self.offset * dk) / (stretch * stretch * stretch)
    }
    fn curvature(&self, s: f64) -> f64 {
        let sigma = self.sigma(s);
        if self.offset == 0.0 {
            self.piece.curvature(sigma)
        } else {
            self.piece.offset_curvature(sigma, self.offset)
        }
    }
    fn slope_split(&self) -> SlopeSplit {
        // The slope of the offset curve is the pitch slope at σ: one sign over the clip.
        let len = self.length();
        if self.piece.steepest_slope() <= FLAT_SLOPE {
            SlopeSplit {
                flat: len,
                ..Default::default()
            }
        } else if self.piece.rise() > 0.0 {
            SlopeSplit {
                rising: len,
                ..Default::default()
            }
        } else {
            SlopeSplit {
                falling: len,
                ..Default::default()
            }
        }
    }
    fn max_rise_slope(&self) -> f64 {
        if self.piece.rise() > 0.0 && self.piece.steepest_slope() > FLAT_SLOPE {
            self.steepest_slope()
        } else {
            0.0
        }
    }
    fn max_fall_slope(&self) -> f64 {
        if self.piece.rise() < 0.0 && self.piece.steepest_slope() > FLAT_SLOPE {
            self.steepest_slope()
        } else {
            0.0
        }
    }
    fn area(&self) -> f64 {
        self.area_with_error().0
    }
}
