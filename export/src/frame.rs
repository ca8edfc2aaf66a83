//! The part frame every exported file states, in one place.
//!
//! Derivation of the sense of rotation: slider `i` of `n` sees the lift `h(θ − φ_i)`,
//! `φ_i = 2π i / n`, with the cam angle `θ = ω t` growing (DESIGN.md §1). A slider fixed at the
//! angle `ψ` of the housing sees the body angle `ψ − α(t)` when the cam has turned by `α`
//! (counter-clockwise positive, seen from +z). `ψ_i − α(t) = ω t − φ_i` for all `t` asks
//! `α = −ω t` and `ψ_i = −φ_i`: the cam turns clockwise seen from +z (the body angle under a
//! fixed slider grows), and slider `i` sits `φ_i` clockwise of slider 0 — the sliders are
//! numbered in the sense the cam turns, so each feature of the face reaches slider `i`
//! `φ_i / ω` after slider 0. A law run the other way round is the mirrored law (a fast rise and
//! a slow fall): the sense matters.

/// The frame, one sentence per item, each at most 80 characters.
pub const FRAME_LINES: [&str; 5] = [
    "frame: origin on the cam axis; z = 0 the bottom face, +z toward the followers",
    "theta = 0 along +x; theta counter-clockwise seen from +z; millimetres",
    "top face: z = base height + cam surface(theta), the same at every radius",
    "in use the cam turns clockwise seen from +z (theta under a slider grows)",
    "sliders are numbered in that sense: slider i lags slider 0 by 360 i / n deg",
];

/// [`FRAME_LINES`] as one paragraph.
pub fn frame_text() -> String {
    let mut s = String::new();
    for (i, l) in FRAME_LINES.iter().enumerate() {
        if i > 0 {
            s.push_str("; ");
        }
        s.push_str(l);
    }
    s.push('.');
    s
}

/// Printable ASCII of `s` for files that take nothing else (STL header, G-code comments):
/// `θ` becomes `theta`, parentheses become brackets (a G-code comment cannot hold them), any
/// other character outside `' '..='~'` becomes `?`.
pub fn ascii(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            'θ' => out.push_str("theta"),
            '(' => out.push('['),
            ')' => out.push(']'),
            ' '..='~' => out.push(c),
            _ => out.push('?'),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_lines_fit_80_characters_and_say_the_sense() {
        assert!(FRAME_LINES.iter().all(|l| l.len() <= 80 && l.is_ascii()));
        let t = frame_text();
        assert!(t.contains("theta = 0 along +x; theta counter-clockwise seen from +z"));
        assert!(t.contains("turns clockwise seen from +z"));
    }

    #[test]
    fn ascii_replaces_what_the_files_cannot_hold() {
        assert_eq!(ascii("cam (θ) é"), "cam [theta] ?");
    }
}
