//! The header: reproducible dates and GUIDs, metric limits and sizes.

use ::dxf::{Drawing, Point};
use camdesign::{CamLaw, Segment};
use chrono::TimeZone;

use super::DxfParams;

/// ISO-25 text height, mm: `$TEXTSIZE`, `$DIMTXT`.
pub const TEXT_MM: f64 = 2.5;

/// A4 landscape, mm.
const A4: (f64, f64) = (297.0, 210.0);

/// Sets `$TEXTSIZE` and the dimension sizes of the header and of every DIMSTYLE to ISO-25's
/// (mm), where the `dxf` crate writes the imperial defaults (0.2, 0.18, …).
pub(super) fn metric_sizes(d: &mut Drawing) {
    let h = &mut d.header;
    h.default_text_height = TEXT_MM;
    h.dimensioning_text_height = TEXT_MM;
    h.dimensioning_arrow_size = TEXT_MM;
    h.dimension_extension_line_offset = 0.625;
    h.dimension_line_increment = 3.75;
    h.dimension_extension_line_extension = 1.25;
    h.center_mark_size = TEXT_MM;
    h.dimension_line_gap = 0.625;
    h.alternate_dimensioning_scale_factor = 1.0 / 25.4;
    for s in d.dim_styles_mut() {
        s.dimensioning_text_height = TEXT_MM;
        s.dimensioning_arrow_size = TEXT_MM;
        s.dimension_extension_line_offset = 0.625;
        s.dimension_line_increment = 3.75;
        s.dimension_extension_line_extension = 1.25;
        s.center_mark_size = TEXT_MM;
        s.dimension_line_gap = 0.625;
        s.alternate_dimensioning_scale_factor = 1.0 / 25.4;
    }
}

/// `$LIMMIN`/`$LIMMAX` and `$PLIMMIN`/`$PLIMMAX`: the drawing's extents `low`..`high` (mm)
/// with a 10 mm margin, grown about their centre to A4 landscape when smaller.
pub(super) fn limits(d: &mut Drawing, low: &Point, high: &Point) {
    let (cx, cy) = (0.5 * (low.x + high.x), 0.5 * (low.y + high.y));
    let w = (high.x - low.x + 20.0).max(A4.0);
    let h = (high.y - low.y + 20.0).max(A4.1);
    let (lo, hi) = (
        Point::new(cx - 0.5 * w, cy - 0.5 * h, 0.0),
        Point::new(cx + 0.5 * w, cy + 0.5 * h, 0.0),
    );
    d.header.minimum_drawing_limits = lo.clone();
    d.header.maximum_drawing_limits = hi.clone();
    d.header.paperspace_minimum_drawing_limits = lo;
    d.header.paperspace_maximum_drawing_limits = hi;
}

/// Sets the header values that would otherwise carry the clock or a random number.
pub(super) fn fix_header(d: &mut Drawing, law: &CamLaw, surface: &CamLaw, p: &DxfParams) {
    // The dxf crate writes a local date as the Julian day of its distance from local
    // 1900-01-01 00:00, which is 2415021 exactly for that date in every time zone.
    if let Some(epoch) = chrono::Local
        .with_ymd_and_hms(1900, 1, 1, 0, 0, 0)
        .earliest()
    {
        d.header.creation_date = epoch;
        d.header.update_date = epoch;
    }
    let utc = chrono::Utc.with_ymd_and_hms(1900, 1, 1, 0, 0, 0).unwrap();
    d.header.creation_date_universal = utc;
    d.header.update_date_universal = utc;
    d.header.time_in_drawing = std::time::Duration::ZERO;
    d.header.user_elapsed_timer = std::time::Duration::ZERO;
    let mut h = Fnv::default();
    for l in [law, surface] {
        h.f64(l.pitch_radius());
        for g in l.segments() {
            match g {
                Segment::Line(x) => [x.s0, x.h0, x.s1, x.h1].iter().for_each(|&v| h.f64(v)),
                Segment::Arc(a) => [a.cs, a.ch, a.radius, a.s0, a.s1, a.bend.sign()]
                    .iter()
                    .for_each(|&v| h.f64(v)),
                Segment::Smooth(p) => {
                    let q = &p.piece;
                    [q.s0, q.h0, q.s1, q.h1, p.offset, p.s0, p.s1]
                        .iter()
                        .for_each(|&v| h.f64(v));
                    q.law.name().bytes().for_each(|b| h.f64(b as f64));
                }
            }
        }
    }
    let b = &p.body;
    for v in [
        p.inner_contact_radius,
        p.outer_contact_radius,
        p.tip_radius,
        b.inner_radius,
        b.outer_radius,
        b.base_height,
    ] {
        h.f64(v);
    }
    h.bytes(p.title.as_bytes());
    // the fitted geometry also depends on the fit tolerance (left out without smooth pieces,
    // so that those drawings keep their bytes)
    if crate::smooth::has_smooth(law) || crate::smooth::has_smooth(surface) {
        h.f64(p.fit_tolerance);
    }
    let guid = |salt: u64| {
        let (x, y) = (h.with(salt), h.with(salt ^ 0x9e37_79b9_7f4a_7c15));
        format!(
            "{:08x}-{:04x}-{:04x}-{:04x}-{:012x}",
            x >> 32,
            (x >> 16) & 0xffff,
            x & 0xffff,
            y >> 48,
            y & 0xffff_ffff_ffff
        )
    };
    if let Ok(g) = guid(1).parse() {
        d.header.fingerprint_guid = g;
    }
    if let Ok(g) = guid(2).parse() {
        d.header.version_guid = g;
    }
}

/// FNV-1a, 64 bit: a stable hash (std's hasher may change between releases).
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f64(&mut self, v: f64) {
        self.bytes(&v.to_bits().to_le_bytes());
    }
    fn with(&self, salt: u64) -> u64 {
        let mut h = Fnv(self.0);
        h.bytes(&salt.to_le_bytes());
        h.0
    }
}
