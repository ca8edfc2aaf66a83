//! G-code (RS-274): the machining table as a program for a rotary axis A and an axial Z.
//!
//! # The program
//!
//! - Words: `G21` (mm), `G90` (absolute), `G94`/`G93` (feed per minute / inverse time),
//!   `G0`, `G1`, `F`, `M30`; `A` in degrees, `Z` in mm, both with [`DECIMALS`] decimals, `F`
//!   with as many more as keep [`FEED_DIGITS`] significant digits; a
//!   header of `(…)` comments (printable ASCII, no nested parentheses).
//! - `A` is the cam angle θ under the tool: the part sits on the rotary axis with its own axis
//!   on it, and `A+` must turn it so that θ under the fixed tool grows — clockwise seen from
//!   the part's +z, the sense the cam turns in use ([`crate::frame`]). `Z` is the tool centre
//!   along the cam axis from the part's bottom face: `Z = base height + axial_mm` of the
//!   table.
//! - The cut: one `G1 A… Z…` move per row of [`Table`], from `A0` to `A360`, so the straight
//!   interpolation of the controller stays within the table's tolerance of the exact offset
//!   path at `r_p` ([`crate::toolpath`]; the rounding of the words is in the budget).
//! - Feed: mixed rotary and linear moves have no common unit per minute, so the cut runs in
//!   inverse-time mode (`G93`): each move's `F` is `1 / minutes`, the minutes being the move's
//!   length in the developed plane at `r_p`, `√((r_p ΔA)² + ΔZ²)`, over the feed asked for —
//!   the tool then runs along the path at `r_p` at that feed (faster at the outer radius, by
//!   `r / r_p`, on the rotary part of a move).
//! - Approach and retract: at `G94` the tool goes up to the safe height first (`Z` = the
//!   highest tool centre of the path plus the clearance: the whole tool is then above the
//!   part), turns to `A0` there, comes down in rapid to 1 mm above the start and at the feed to
//!   the start; at the end it goes straight up to the safe height. A vertical move above a
//!   point of the path is clear of the part: the points at least the tool radius from the
//!   material under a function graph are the region above the offset path.

use std::fmt::Write as _;

use crate::error::{ExportError, Quantity};
use crate::frame::{FRAME_LINES, ascii};
pub use crate::toolpath::DECIMALS;
use crate::toolpath::{Table, rounding_error};

/// Default clearance of the safe height above the highest tool centre, m (2 mm).
pub const DEFAULT_CLEARANCE: f64 = 0.002;

/// Rapid approach stops this far above the start of the cut, m (1 mm).
const APPROACH: f64 = 0.001;

/// Default feed along the path at `r_p`, m/s (20 mm/min: a finishing pass of a 0.25 mm EDM
/// wire through the 6 mm of the example's ring, about 120 mm²/min; set it for the machine).
pub const DEFAULT_FEED: f64 = 20e-3 / 60.0;

/// What the program needs besides the table (SI: m, m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct GcodeParams {
    /// Name of the spec (its `name`), for the header.
    pub name: String,
    /// Height of the cam's base below the lowest point of the face, m: `Z = base + axial`.
    pub base_height: f64,
    /// Wire or cutter radius, m.
    pub wire_radius: f64,
    /// Spark gap, m (0 for a mill); with the wire radius, the table's offset.
    pub spark_gap: f64,
    /// Feed along the path at `r_p`, m/s.
    pub feed: f64,
    /// Clearance of the safe height above the highest tool centre, m.
    pub clearance: f64,
}

impl GcodeParams {
    /// Parameters with [`DEFAULT_FEED`] and [`DEFAULT_CLEARANCE`].
    pub fn new(name: &str, base_height: f64, wire_radius: f64, spark_gap: f64) -> GcodeParams {
        GcodeParams {
            name: name.into(),
            base_height,
            wire_radius,
            spark_gap,
            feed: DEFAULT_FEED,
            clearance: DEFAULT_CLEARANCE,
        }
    }
}

fn positive(name: &'static str, v: f64, quantity: Quantity) -> Result<(), ExportError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ExportError::InvalidInput {
            name,
            value: v,
            quantity,
            rule: "must be finite and above 0".into(),
        })
    }
}

/// A number with [`DECIMALS`] decimals, no `-0`.
fn word(v: f64) -> String {
    let s = format!("{:.*}", DECIMALS as usize, v);
    if s.trim_start_matches('-')
        .trim_matches(|c| c == '0' || c == '.')
        .is_empty()
    {
        format!("{:.*}", DECIMALS as usize, 0.0)
    } else {
        s
    }
}

/// Significant digits an `F` word keeps at least: a slow feed or a long move gives an
/// inverse-time `F` below 1, which [`DECIMALS`] decimals alone would round to `F0.00000`.
pub const FEED_DIGITS: i32 = 5;

/// An `F` word (or the header's feed): plain decimal, as RS-274 has no exponent, with
/// [`DECIMALS`] decimals or more, so that it keeps [`FEED_DIGITS`] significant digits.
fn feed_word(v: f64) -> String {
    let decimals = if v > 0.0 && v.is_finite() {
        (FEED_DIGITS - 1 - v.log10().floor() as i32).max(DECIMALS)
    } else {
        DECIMALS
    };
    format!("{:.*}", decimals as usize, v)
}

/// The program (see the [module docs](self)) for the rows of `table`, the tool path of the
/// cam surface whose lowest point is `params.base_height` above the bottom face.
///
/// Errors: a feed, clearance or base height that is not finite and above 0 (clearance and
/// base ≥ 0); wire radius and spark gap that do not add up to the table's offset.
pub fn program(table: &Table, params: &GcodeParams) -> Result<String, ExportError> {
    positive("feed", params.feed, Quantity::Speed)?;
    for (name, v) in [
        ("clearance", params.clearance),
        ("cam body base height", params.base_height),
        ("wire radius", params.wire_radius),
        ("spark gap", params.spark_gap),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(ExportError::InvalidInput {
                name,
                value: v,
                quantity: Quantity::Length,
                rule: "must be finite and at least 0".into(),
            });
        }
    }
    let offset = params.wire_radius + params.spark_gap;
    if (offset - table.tool_radius()).abs() > 1e-12 {
        return Err(ExportError::InvalidInput {
            name: "wire radius",
            value: params.wire_radius,
            quantity: Quantity::Length,
            rule: format!(
                "with the spark gap must make the table's tool radius {} mm",
                camdesign::LawError::format_mm(table.tool_radius())
            ),
        });
    }
    let rp = table.path().pitch_radius();
    let rows = table.rows();
    let base = params.base_height;
    let z = |axial: f64| (base + axial) * 1e3;
    let top = rows
        .iter()
        .map(|r| r.axial)
        .fold(f64::NEG_INFINITY, f64::max);
    let safe = z(top) + params.clearance * 1e3;
    let feed = params.feed * 60e3; // mm/min
    let rounding = rounding_error(rp, DECIMALS, DECIMALS);
    let mut p = String::with_capacity(40 * rows.len() + 2048);
    let mm = camdesign::LawError::format_mm;
    let _ = writeln!(p, "%");
    let _ = writeln!(p, "(camforge machining program: {})", ascii(&params.name));
    let header = [
        "units: mm and degrees; G21 metric, G90 absolute".to_string(),
        "A = cam angle theta under the tool, deg: rotary axis on the cam axis".into(),
        "Z = tool centre along the cam axis, mm, from the bottom face of the cam".into(),
        format!(
            "Z datum: Z = 0 at the bottom face; Z = {} + axial_mm of machining.csv",
            word(base * 1e3)
        ),
        "A+ turns the part clockwise seen from its +z: theta under the tool grows".into(),
        format!(
            "tool: wire or cutter radius {} mm, spark gap {} mm, offset {} mm",
            mm(params.wire_radius),
            mm(params.spark_gap),
            mm(offset)
        ),
        format!(
            "path: tool centre, offset normal to the surface at r_p = {} mm",
            mm(rp)
        ),
        format!(
            "tolerance: G1 moves within {} mm of the exact offset path at r_p",
            mm(table.tolerance())
        ),
        format!(
            "  chords {} mm, rounding {} mm; {} moves",
            small_mm(table.deviation() * 1e3),
            small_mm(rounding * 1e3),
            rows.len() - 1
        ),
        format!(
            "feed {} mm/min along the path at r_p, as G93 inverse time",
            feed_word(feed).trim_end_matches('0').trim_end_matches('.')
        ),
        format!(
            "safe Z {}: {} mm above the highest tool centre",
            word(safe),
            mm(params.clearance)
        ),
    ];
    for l in header.iter().map(String::as_str).chain(FRAME_LINES) {
        let _ = writeln!(p, "({})", ascii(l));
    }
    let first = rows[0];
    let _ = writeln!(p, "G21 G90 G94");
    let _ = writeln!(p, "G0 Z{}", word(safe));
    let _ = writeln!(p, "G0 A{}", word(first.theta.to_degrees()));
    let _ = writeln!(p, "G0 Z{}", word(z(first.axial) + APPROACH * 1e3));
    let _ = writeln!(p, "G1 Z{} F{}", word(z(first.axial)), feed_word(feed));
    let _ = writeln!(p, "G93");
    // the words of each row; a row that rounds to the words of the one before is left out
    let mut last = (word(first.theta.to_degrees()), word(z(first.axial)));
    let mut at = (first.theta.to_degrees(), z(first.axial));
    for r in &rows[1..] {
        let (a, zw) = (word(r.theta.to_degrees()), word(z(r.axial)));
        if (&a, &zw) == (&last.0, &last.1) {
            continue;
        }
        let next: (f64, f64) = (a.parse().unwrap_or(0.0), zw.parse().unwrap_or(0.0));
        // the move's length in the developed plane at r_p, mm, and its minutes at the feed
        let len = ((next.0 - at.0).to_radians() * rp * 1e3).hypot(next.1 - at.1);
        let _ = writeln!(p, "G1 A{a} Z{zw} F{}", feed_word(feed / len));
        last = (a, zw);
        at = next;
    }
    let _ = writeln!(p, "G94");
    let _ = writeln!(p, "G0 Z{}", word(safe));
    let _ = writeln!(p, "M30");
    let _ = writeln!(p, "%");
    Ok(p)
}

/// A small length in mm for a comment: four significant digits, plain (`0.0007394`, never
/// the machine's `7.394e-4`); `0` for zero.
fn small_mm(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return camdesign::LawError::format_number(v);
    }
    let mag = v.abs().log10().floor() as i32;
    format!("{v:.*}", (3 - mag).clamp(0, 15) as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feed_word_keeps_significant_digits() {
        assert_eq!(feed_word(20.0), "20.00000");
        assert_eq!(feed_word(0.5), "0.50000");
        assert_eq!(feed_word(0.012345678), "0.012346");
        // 1e-7 mm/min over a 0.1 mm move: F = 1e-6 per minute, not F0.00000
        assert_eq!(feed_word(1e-6), "0.0000010000");
        assert_eq!(feed_word(1e-7), "0.00000010000");
    }

    #[test]
    fn word_rounds_to_the_decimals_without_negative_zero() {
        assert_eq!(word(1.0), "1.00000");
        assert_eq!(word(-0.000001), "0.00000");
        assert_eq!(word(-1.234567), "-1.23457");
    }
}
