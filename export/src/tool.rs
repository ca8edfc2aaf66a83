//! The tool-centre path of a cam surface, robust to joints that land on the seam θ = 0.

use camdesign::{CamLaw, LawError, LiftCurve, Segment};

/// Pieces shorter than this along `s` (m) are rounding, not geometry, when a law is rotated.
const SLIVER: f64 = 1e-12;

/// The path of the centre of a tool of radius `d` (m) cutting `surface`: its offset up by `d`
/// ([`CamLaw::offset_up`]).
///
/// `offset_up` re-wraps the offset chain onto `[0, 2π r_p)` and refuses the sliver of
/// length ~1e-16 m it leaves when an offset joint lands within rounding of the seam. That
/// happens whenever the tool is as large as the follower tip (the path is then the pitch
/// curve, whose joint at θ = 0 the surface's re-wrap had split). Then the path is computed on
/// the surface rotated so that its seam falls in the middle of its longest segment, and
/// rotated back; a piece of the rotation shorter than 1e-12 m is merged into its neighbour
/// (its ends move by at most that, far inside the laws' 1e-9 m joint tolerance).
pub(crate) fn tool_path(surface: &CamLaw, d: f64) -> Result<CamLaw, LawError> {
    let direct = surface.offset_up(d);
    let Err(first_error) = direct else {
        return direct;
    };
    let Some(longest) = surface
        .segments()
        .iter()
        .max_by(|a, b| a.length().total_cmp(&b.length()))
    else {
        return Err(first_error);
    };
    let alpha = 0.5 * (longest.start() + longest.end());
    let rotated = match rotate(surface, alpha) {
        Ok(r) => r,
        Err(_) => return Err(first_error),
    };
    match rotated.offset_up(d) {
        Ok(path) => rotate(&path, surface.period() - alpha).or(Err(first_error)),
        Err(_) => Err(first_error),
    }
}

/// The law `g(s) = f(s + a)`: rotated so that its abscissa `a` (m, in `[0, period)`) becomes 0.
pub(crate) fn rotate(law: &CamLaw, a: f64) -> Result<CamLaw, LawError> {
    let period = law.period();
    let mut head: Vec<Segment> = Vec::new(); // from a to the period, shifted by −a
    let mut tail: Vec<Segment> = Vec::new(); // from 0 to a, shifted by period − a
    for g in law.segments() {
        if g.end() <= a + SLIVER {
            tail.push(g.shifted(period - a));
        } else if g.start() >= a - SLIVER {
            head.push(g.shifted(-a));
        } else {
            let (x, y) = g.split_at(a);
            tail.push(x.shifted(period - a));
            head.push(y.shifted(-a));
        }
    }
    head.extend(tail);
    CamLaw::new(law.pitch_radius(), head)
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{OscarParams, oscar};

    #[test]
    fn rotate_there_and_back_is_the_law() {
        let law = oscar(0.010, &OscarParams::paper(2, 0.0002)).unwrap();
        let p = law.period();
        for a in [0.3 * p, law.segments()[2].start(), 0.0] {
            let r = rotate(&law, a).unwrap();
            let back = rotate(&r, (p - a) % p).unwrap();
            for k in 0..1000 {
                let th = std::f64::consts::TAU * k as f64 / 1000.0;
                let shifted = (th + a / law.pitch_radius()) % std::f64::consts::TAU;
                assert!((r.h(th) - law.h(shifted)).abs() < 1e-12);
                assert!((back.h(th) - law.h(th)).abs() < 1e-12);
            }
        }
    }
}
