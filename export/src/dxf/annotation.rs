//! The text of the drawing: parameters, units, frame, jumps.

use camdesign::{Bend, CamLaw, FLAT_SLOPE, LiftCurve, Segment};

use super::{
    DxfParams, LAYER_CONTACT, LAYER_END_VIEW, LAYER_PITCH, LAYER_SURFACE, LAYER_SURFACE_RIN,
    LAYER_SURFACE_ROUT,
};

/// Number of falls (advances) per revolution: for the OSCAR family, the jumps `k`.
pub fn count_falls(law: &CamLaw) -> usize {
    // signs of dh/ds along the revolution, +1 rise, −1 fall, dwells left out
    let mut signs: Vec<i8> = Vec::new();
    for g in law.segments() {
        match g {
            Segment::Line(l) => {
                let m = l.slope();
                if m > FLAT_SLOPE {
                    signs.push(1);
                } else if m < -FLAT_SLOPE {
                    signs.push(-1);
                }
            }
            // monotone: one sign
            Segment::Smooth(p) => {
                let split = p.slope_split();
                if split.rising > 0.0 {
                    signs.push(1);
                } else if split.falling > 0.0 {
                    signs.push(-1);
                }
            }
            Segment::Arc(a) => {
                let (first, then) = match a.bend {
                    Bend::Convex => (1, -1),
                    Bend::Concave => (-1, 1),
                };
                if a.cs > a.s0 {
                    signs.push(first);
                }
                if a.cs < a.s1 {
                    signs.push(then);
                }
            }
        }
    }
    let n = signs.len();
    (0..n)
        .filter(|&i| signs[i] == -1 && signs[(i + n - 1) % n] != -1)
        .count()
}

/// `x` m written in mm with up to 6 decimals, trailing zeros dropped.
pub(super) fn mm(x: f64) -> String {
    let s = format!("{:.6}", x * 1e3);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Longest line of the text, characters (LibreCAD and FreeCAD clip longer TEXT lines on a
/// page).
pub const MAX_LINE: usize = 80;

/// The lines of the text, each at most [`MAX_LINE`] characters (a longer title is cut).
pub(super) fn lines(
    law: &CamLaw,
    surface: &CamLaw,
    p: &DxfParams,
    fit: Option<f64>,
) -> Vec<String> {
    let duty = law.duty();
    let (ri, ro) = (p.inner_contact_radius, p.outer_contact_radius);
    let radii = law.radii();
    let radius = |r: Option<f64>| r.map_or("none".to_string(), |r| format!("{} mm", mm(r)));
    let jumps = match p.jumps {
        Some(k) => format!("jumps k = {k}"),
        None => format!(
            "no jump count (not an OSCAR law); falls: {}",
            count_falls(law)
        ),
    };
    let mut out: Vec<String> = vec![
        p.title.chars().take(MAX_LINE).collect(),
        "units: mm; developed plane at radius r: x = r * theta, y = lift h".into(),
        "  (x in mm from theta = 0; y = 0 the law's zero, z = base height + y)".into(),
        format!(
            "layers: {LAYER_PITCH} (pitch curve at r_p), {LAYER_SURFACE} (cam surface at r_p),"
        ),
        format!(
            "  {LAYER_SURFACE_RIN} / {LAYER_SURFACE_ROUT} (surface at r_in / r_out, arcs within 0.1 um),"
        ),
        format!("  {LAYER_END_VIEW} (seen from +z), {LAYER_CONTACT}"),
        format!("stroke H = {} mm; {jumps}", mm(law.stroke())),
        format!(
            "duty: retract {:.6}, advance {:.6}, dwell {:.6}",
            duty.retract, duty.advance, duty.dwell
        ),
        format!("asymmetry d_ret - d_adv = {:.6}", duty.asymmetry()),
        format!(
            "pitch radius r_p = {} mm; contact radii r_in = {} mm, r_out = {} mm",
            mm(law.pitch_radius()),
            mm(ri),
            mm(ro)
        ),
        format!("follower tip radius {} mm", mm(p.tip_radius)),
        format!(
            "cam body: bore radius {} mm, outer radius {} mm, base height {} mm",
            mm(p.body.inner_radius),
            mm(p.body.outer_radius),
            mm(p.body.base_height)
        ),
        format!(
            "steepest slope at r_in: fall {:.4} deg, rise {:.4} deg",
            law.max_fall_angle(ri).to_degrees(),
            law.max_rise_angle(ri).to_degrees()
        ),
        format!(
            "pitch curve: smallest crest radius {}, smallest valley radius {}",
            radius(radii.min_convex),
            radius(radii.min_concave)
        ),
        format!(
            "surface lift {} to {} mm",
            mm(surface.lift_range().0),
            mm(surface.lift_range().1)
        ),
    ];
    if let Some(dev) = fit {
        out.push(format!(
            "smooth pieces: arc splines within {} mm of the exact curves (certified)",
            mm(dev)
        ));
    }
    out.extend(crate::frame::FRAME_LINES.iter().map(|l| l.to_string()));
    out
}
