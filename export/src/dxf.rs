//! DXF: the developed cam as exact lines, arcs and elliptical arcs, an end view of the ring,
//! and the key parameters as text.
//!
//! # What the drawing holds (millimetres, `$INSUNITS = 4`, AutoCAD R2000)
//!
//! In the developed plane of a radius `r`, `x = r θ` (mm, from θ = 0) against `y = h` (mm):
//!
//! | layer | content | entities |
//! | --- | --- | --- |
//! | [`LAYER_PITCH`] | the law (pitch curve, path of the follower tip's centre) at `r_p` | LINE, ARC |
//! | [`LAYER_SURFACE`] | the cam surface (law offset by the tip radius) at `r_p` | LINE, ARC |
//! | [`LAYER_SURFACE_RIN`] | the cam surface at the inner contact radius `r_in` | LINE, ELLIPSE |
//! | [`LAYER_SURFACE_ROUT`] | the cam surface at the outer contact radius `r_out` | LINE, ELLIPSE |
//! | [`LAYER_END_VIEW`] | end view of the ring: bore and outer circles, a radius at θ = 0 | CIRCLE, LINE |
//! | [`LAYER_CONTACT`] | in the end view, the circles `r_in`, `r_p`, `r_out` | CIRCLE |
//! | [`LAYER_ANNOTATION`] | the parameters (stroke, jumps, duty, radii, units) | TEXT |
//!
//! A face cam has the same `h(θ)` at every radius, so the developed plane at `r` is the pitch
//! plane scaled along x by `k = r / r_p`: a line stays a line and a circular arc of radius `R`
//! becomes an exact elliptical arc of semi-axes `k R` (along x) and `R` (along y), written as
//! an ELLIPSE (centre, major axis, ratio, start/end parameter). Nothing is approximated by a
//! polyline. The end view is centred left of the developed curves, at
//! `(−(R_out + max(5 mm, R_out / 4)), mid-lift)`, with θ counter-clockwise from +x.
//!
//! # Precision and reproducibility
//!
//! The `dxf` crate writes ASCII doubles with 12 decimals (`{:.12}`), so every coordinate in
//! mm is within 5·10⁻¹³ mm of the f64 value. The header carries no clock or random value:
//! the dates (`$TDCREATE`, `$TDUPDATE` and their UTC forms) are fixed at the DXF epoch
//! 1900-01-01 (written as the Julian day 2415021, the same in every time zone), `$TDINDWG`
//! is 0, and `$FINGERPRINTGUID` / `$VERSIONGUID` are hashes of the drawing's content;
//! handles are assigned in order. The same input gives the same file, byte for byte.
//!
//! # Structure, handles and owners
//!
//! The file holds what ezdxf's "Minimal DXF Content, DXF R13/14 and later" lists: the
//! sections HEADER (with `$ACADVER`, `$HANDSEED`), CLASSES (empty), TABLES, BLOCKS, ENTITIES
//! and OBJECTS, in this order; the tables APPID (ACAD …), BLOCK_RECORD
//! (`*MODEL_SPACE`, `*PAPER_SPACE`), DIMSTYLE (STANDARD …), LTYPE (ByBlock, ByLayer,
//! Continuous), LAYER (0 and ours), STYLE (STANDARD …), UCS and VIEW (both empty), VPORT
//! (`*ACTIVE`); the empty blocks `*MODEL_SPACE` and `*PAPER_SPACE`, each owned (330) by its
//! block record; every entity owned by the `*MODEL_SPACE` record; in OBJECTS the root
//! dictionary (owner 0) with the entry `ACAD_GROUP`, an empty dictionary it owns. As in
//! ezdxf's minimal file there are no LAYOUT objects (the block records' `340` is 0; the
//! crate's LAYOUT writer leaves out the AcDbPlotSettings part a LAYOUT needs); ezdxf builds
//! them when it loads the file.
//!
//! [`drawing`] builds what the `dxf` crate 0.6.2 can express: the tables `Drawing::new`
//! fills, the two blocks (`Drawing::add_block` also adds a second block record of each name,
//! which is removed), the entities' owner, and the two dictionaries. The crate cannot write
//! the rest: it writes no handle or owner on the `TABLE` heads, `70 = 0` as every table's
//! entry count, no owner on the table entries, the DIMSTYLE entries' handles with group code 5
//! (which in a DIMSTYLE entry means DIMBLK; its handle is 105), no CLASSES section and no
//! table without entries, each `ENDBLK` with its `BLOCK`'s handle, and no owner `330 0` on the
//! root dictionary. [`write_dxf`] repairs the crate's ASCII output pair by pair
//! (`dxf_tables.rs`): every table head gets a fresh handle from `$HANDSEED`, the owner `330 0`
//! and its true entry count, every entry the owner `330` = its table's handle right after its
//! handle; an empty CLASSES section, empty UCS and VIEW tables (in the crate's alphabetical
//! place of the tables, which keeps LTYPE before LAYER as the reference asks), fresh handles
//! on the ENDBLKs and `330 0` on the root are added, and `$HANDSEED` is bumped past the new
//! handles. Every other pair keeps the crate's bytes, so the file stays reproducible. Binary
//! DXF is not offered: the crate's binary writer has the same defects, and repairing its
//! output would take a second, binary parser of every group code's type.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::io::Write;

use ::dxf::entities::{Arc as DxfArc, Circle, Ellipse, Entity, EntityType, Line as DxfLine, Text};
use ::dxf::enums::{AcadVersion, DictionaryDuplicateRecordHandling, DrawingUnits, Units};
use ::dxf::objects::{Dictionary, Object, ObjectType};
use ::dxf::tables::Layer;
use ::dxf::{Block, Color, Drawing, Handle, Point, Vector};
use camdesign::{Arc, Bend, CamLaw, FLAT_SLOPE, Segment};
use chrono::TimeZone;

use crate::body::{CamBody, check_same_pitch};
use crate::dxf_tables::repair;
use crate::error::{ExportError, Quantity};
use crate::plane::arc_span;

/// Layer of the pitch curve (the law) at the pitch radius.
pub const LAYER_PITCH: &str = "PITCH";
/// Layer of the cam surface at the pitch radius.
pub const LAYER_SURFACE: &str = "SURFACE";
/// Layer of the cam surface in the developed plane of the inner contact radius.
pub const LAYER_SURFACE_RIN: &str = "SURFACE_RIN";
/// Layer of the cam surface in the developed plane of the outer contact radius.
pub const LAYER_SURFACE_ROUT: &str = "SURFACE_ROUT";
/// Layer of the end view of the cam ring.
pub const LAYER_END_VIEW: &str = "END_VIEW";
/// Layer of the contact and pitch circles in the end view.
pub const LAYER_CONTACT: &str = "CONTACT";
/// Layer of the text.
pub const LAYER_ANNOTATION: &str = "ANNOTATION";

/// What the drawing needs besides the law and its surface (SI: metres).
#[derive(Debug, Clone, PartialEq)]
pub struct DxfParams {
    /// Inner contact radius `r_in` of the follower tip's footprint, m.
    pub inner_contact_radius: f64,
    /// Outer contact radius `r_out`, m.
    pub outer_contact_radius: f64,
    /// The cam ring, for the end view and the text.
    pub body: CamBody,
    /// Follower tip radius the surface was offset by, m (for the text).
    pub tip_radius: f64,
    /// First line of the text.
    pub title: String,
}

impl DxfParams {
    /// Parameters with the title "camforge face cam".
    pub fn new(
        inner_contact_radius: f64,
        outer_contact_radius: f64,
        body: CamBody,
        tip_radius: f64,
    ) -> DxfParams {
        DxfParams {
            inner_contact_radius,
            outer_contact_radius,
            body,
            tip_radius,
            title: "camforge face cam".into(),
        }
    }

    fn validate(&self) -> Result<(), ExportError> {
        let (ri, ro) = (self.inner_contact_radius, self.outer_contact_radius);
        if !(ri.is_finite() && ri > 0.0) {
            return Err(ExportError::InvalidInput {
                name: "inner contact radius",
                value: ri,
                quantity: Quantity::Length,
                rule: "must be a finite radius above 0".into(),
            });
        }
        if !(ro.is_finite() && ro >= ri) {
            return Err(ExportError::InvalidInput {
                name: "outer contact radius",
                value: ro,
                quantity: Quantity::Length,
                rule: format!(
                    "must be finite and at least the inner contact radius {} mm",
                    camdesign::LawError::format_mm(ri)
                ),
            });
        }
        if !(self.tip_radius.is_finite() && self.tip_radius >= 0.0) {
            return Err(ExportError::InvalidInput {
                name: "tip radius",
                value: self.tip_radius,
                quantity: Quantity::Length,
                rule: "must be a finite radius ≥ 0".into(),
            });
        }
        self.body.validate()
    }
}

/// Builds the drawing of `law` (the pitch curve) and `surface` (the cam surface,
/// `law.surface(tip_radius)`), as described in the [module docs](self).
pub fn drawing(law: &CamLaw, surface: &CamLaw, params: &DxfParams) -> Result<Drawing, ExportError> {
    check_same_pitch(law, surface)?;
    params.validate()?;
    let rp = law.pitch_radius();
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    d.header.default_drawing_units = Units::Millimeters;
    d.header.drawing_units = DrawingUnits::Metric;
    d.header.unit_precision = 6;
    fix_header(&mut d, law, surface, params);
    add_blocks_and_dictionaries(&mut d);
    for (name, color) in [
        (LAYER_PITCH, 1),
        (LAYER_SURFACE, 7),
        (LAYER_SURFACE_RIN, 3),
        (LAYER_SURFACE_ROUT, 5),
        (LAYER_END_VIEW, 4),
        (LAYER_CONTACT, 8),
        (LAYER_ANNOTATION, 2),
    ] {
        d.add_layer(Layer {
            name: name.into(),
            color: Color::from_index(color),
            ..Default::default()
        });
    }
    developed(&mut d, law, 1.0, LAYER_PITCH);
    developed(&mut d, surface, 1.0, LAYER_SURFACE);
    developed(
        &mut d,
        surface,
        params.inner_contact_radius / rp,
        LAYER_SURFACE_RIN,
    );
    developed(
        &mut d,
        surface,
        params.outer_contact_radius / rp,
        LAYER_SURFACE_ROUT,
    );
    // End view.
    let body = &params.body;
    let (lo, hi) = law.lift_range();
    let (slo, _) = surface.lift_range();
    let big = body.outer_radius * 1e3;
    let centre = (-(big + (0.25 * big).max(5.0)), 0.5 * (lo + hi) * 1e3);
    let c = Point::new(centre.0, centre.1, 0.0);
    for r in [body.inner_radius, body.outer_radius] {
        add(&mut d, LAYER_END_VIEW, circle(&c, r * 1e3));
    }
    add(
        &mut d,
        LAYER_END_VIEW,
        EntityType::Line(DxfLine::new(
            c.clone(),
            Point::new(centre.0 + big, centre.1, 0.0),
        )),
    );
    for r in [params.inner_contact_radius, rp, params.outer_contact_radius] {
        add(&mut d, LAYER_CONTACT, circle(&c, r * 1e3));
    }
    // Text, below the curves.
    let width = TAU * rp.max(params.outer_contact_radius) * 1e3;
    let height = (width / 60.0).clamp(0.5, 5.0);
    let top = (slo.min(lo) * 1e3).min(centre.1 - big) - 2.0 * height;
    let lines = annotation(law, surface, params);
    for (i, s) in lines.iter().enumerate() {
        add(
            &mut d,
            LAYER_ANNOTATION,
            EntityType::Text(Text {
                location: Point::new(centre.0 - big, top - 1.6 * height * i as f64, 0.0),
                text_height: height,
                value: s.clone(),
                ..Default::default()
            }),
        );
    }
    add(
        &mut d,
        LAYER_ANNOTATION,
        EntityType::Text(Text {
            location: Point::new(centre.0 + big + 0.5 * height, centre.1, 0.0),
            text_height: 0.6 * height,
            value: "theta = 0".into(),
            ..Default::default()
        }),
    );
    let longest = lines.iter().map(|s| s.len()).max().unwrap_or(0) as f64;
    d.header.minimum_drawing_extents =
        Point::new(centre.0 - big, top - 1.6 * height * lines.len() as f64, 0.0);
    d.header.maximum_drawing_extents = Point::new(
        width.max(centre.0 - big + 0.8 * height * longest),
        (hi * 1e3).max(centre.1 + big),
        0.0,
    );
    Ok(d)
}

/// Writes the drawing (see [`drawing`]) to `out` as ASCII DXF, with the handles, owners,
/// entry counts and empty sections and tables that the `dxf` crate leaves out (see the
/// [module docs](self#structure-handles-and-owners)).
pub fn write_dxf(
    law: &CamLaw,
    surface: &CamLaw,
    params: &DxfParams,
    out: &mut impl Write,
) -> Result<(), ExportError> {
    let d = drawing(law, surface, params)?;
    let mut ascii = Vec::new();
    d.save(&mut ascii)?;
    out.write_all(&repair(&ascii)?)?;
    Ok(())
}

/// The DXF file as bytes, see [`write_dxf`].
pub fn dxf_bytes(
    law: &CamLaw,
    surface: &CamLaw,
    params: &DxfParams,
) -> Result<Vec<u8>, ExportError> {
    let mut v = Vec::new();
    write_dxf(law, surface, params, &mut v)?;
    Ok(v)
}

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

/// Name of the model space's block record and block.
const MODEL_SPACE: &str = "*MODEL_SPACE";
/// Name of the paper space's block record and block.
const PAPER_SPACE: &str = "*PAPER_SPACE";

/// The handle of the block record `name` (0 if there is none).
fn block_record(d: &Drawing, name: &str) -> Handle {
    d.block_records()
        .find(|r| r.name == name)
        .map_or(Handle::empty(), |r| r.handle)
}

/// Adds what a DXF R13+ reader needs besides the symbol tables that `Drawing::new` fills
/// (see the [module docs](self#structure-handles-and-owners)): the empty blocks
/// `*MODEL_SPACE` and `*PAPER_SPACE`, each owned by its block record, and the root dictionary
/// with its entry `ACAD_GROUP`, an empty dictionary that the root owns.
fn add_blocks_and_dictionaries(d: &mut Drawing) {
    for (name, paper) in [(MODEL_SPACE, false), (PAPER_SPACE, true)] {
        let mut block = Block {
            name: name.into(),
            is_in_paperspace: paper,
            ..Default::default()
        };
        // `Block::set_owner` needs the drawing and one of its items borrowed mutably at once
        block.__owner_handle = block_record(d, name);
        d.add_block(block);
    }
    // `add_block` adds a block record of the block's name even when there is one: drop the
    // copies (their handles are left unused)
    let names: Vec<String> = d.block_records().map(|r| r.name.clone()).collect();
    for i in (0..names.len()).rev() {
        if names[..i].contains(&names[i]) {
            d.remove_block_record(i);
        }
    }
    let dictionary = || Dictionary {
        duplicate_record_handling: DictionaryDuplicateRecordHandling::KeepExisting,
        ..Default::default()
    };
    // the root dictionary: the first object, owner 0
    let root = d
        .add_object(Object::new(ObjectType::Dictionary(dictionary())))
        .common
        .handle;
    let mut group = Object::new(ObjectType::Dictionary(dictionary()));
    if let Some(item) = d.item_by_handle_mut(root) {
        group.common.set_owner(&item);
    }
    let group = d.add_object(group).common.handle;
    for o in d.objects_mut().filter(|o| o.common.handle == root) {
        if let ObjectType::Dictionary(dict) = &mut o.specific {
            dict.value_handles.insert("ACAD_GROUP".into(), group);
        }
    }
}

/// Adds an entity on `layer` to the model space (its owner is the `*MODEL_SPACE` record).
fn add(d: &mut Drawing, layer: &str, specific: EntityType) {
    let mut e = Entity::new(specific);
    e.common.layer = layer.into();
    let model = block_record(d, MODEL_SPACE);
    if let Some(item) = d.item_by_handle_mut(model) {
        e.common.set_owner(&item);
    }
    d.add_entity(e);
}

fn circle(c: &Point, r: f64) -> EntityType {
    EntityType::Circle(Circle::new(c.clone(), r))
}

/// Adds the segments of `law` in the developed plane of the radius `k · r_p`, mm.
fn developed(d: &mut Drawing, law: &CamLaw, k: f64, layer: &str) {
    for g in law.segments() {
        let e = match g {
            Segment::Line(l) => EntityType::Line(DxfLine::new(
                Point::new(k * l.s0 * 1e3, l.h0 * 1e3, 0.0),
                Point::new(k * l.s1 * 1e3, l.h1 * 1e3, 0.0),
            )),
            Segment::Arc(a) if k == 1.0 => EntityType::Arc(arc_entity(a)),
            Segment::Arc(a) => EntityType::Ellipse(ellipse_entity(a, k)),
        };
        add(d, layer, e);
    }
}

/// The DXF ARC of a circular arc of the pitch plane, mm and degrees: counter-clockwise from
/// the start angle, in (0°, 180°) on a crest and in (180°, 360°) in a valley.
fn arc_entity(a: &Arc) -> DxfArc {
    let (lo, hi) = arc_span(a);
    let turn = if a.bend == Bend::Concave { TAU } else { 0.0 };
    DxfArc::new(
        Point::new(a.cs * 1e3, a.ch * 1e3, 0.0),
        a.radius * 1e3,
        (lo + turn).to_degrees(),
        (hi + turn).to_degrees(),
    )
}

/// The DXF ELLIPSE of a circular arc scaled along x by `k`, mm: `P(t) = C + M cos t +
/// ratio (ẑ × M) sin t`, counter-clockwise from the start to the end parameter. The circle
/// angle φ of the arc maps to `t` by a fixed shift chosen so that no arc crosses `t = 0`:
///
/// - `k ≥ 1`: `M = (k R, 0)`, ratio `1/k`, `t = φ` (a valley: `φ + 2π`);
/// - `k < 1`: a crest `M = (0, −R)`, `t = φ + π/2`; a valley `M = (0, R)`, `t = φ + 3π/2`;
///   ratio `k`.
fn ellipse_entity(a: &Arc, k: f64) -> Ellipse {
    let (lo, hi) = arc_span(a);
    let r = a.radius * 1e3;
    let (major, ratio, shift) = match (k >= 1.0, a.bend) {
        (true, Bend::Convex) => (Vector::new(k * r, 0.0, 0.0), 1.0 / k, 0.0),
        (true, Bend::Concave) => (Vector::new(k * r, 0.0, 0.0), 1.0 / k, TAU),
        (false, Bend::Convex) => (Vector::new(0.0, -r, 0.0), k, FRAC_PI_2),
        (false, Bend::Concave) => (Vector::new(0.0, r, 0.0), k, 3.0 * FRAC_PI_2),
    };
    Ellipse {
        center: Point::new(k * a.cs * 1e3, a.ch * 1e3, 0.0),
        major_axis: major,
        normal: Vector::z_axis(),
        minor_axis_ratio: ratio,
        start_parameter: lo + shift,
        end_parameter: hi + shift,
    }
}

/// `x` m written in mm with up to 6 decimals, trailing zeros dropped.
fn mm(x: f64) -> String {
    let s = format!("{:.6}", x * 1e3);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn annotation(law: &CamLaw, surface: &CamLaw, p: &DxfParams) -> Vec<String> {
    let duty = law.duty();
    let (ri, ro) = (p.inner_contact_radius, p.outer_contact_radius);
    let radii = law.radii();
    let radius = |r: Option<f64>| r.map_or("none".to_string(), |r| format!("{} mm", mm(r)));
    vec![
        p.title.clone(),
        "units: mm; developed plane of radius r: x = r * theta (mm from theta = 0), y = lift h (mm)"
            .into(),
        format!(
            "layers: {LAYER_PITCH} (pitch curve at r_p), {LAYER_SURFACE} (cam surface at r_p), {LAYER_SURFACE_RIN} / {LAYER_SURFACE_ROUT} (surface at r_in / r_out), {LAYER_END_VIEW}, {LAYER_CONTACT}"
        ),
        format!(
            "stroke H = {} mm, jumps k = {}",
            mm(law.stroke()),
            count_falls(law)
        ),
        format!(
            "duty: retract {:.6}, advance {:.6}, dwell {:.6}; asymmetry d_ret - d_adv = {:.6}",
            duty.retract,
            duty.advance,
            duty.dwell,
            duty.asymmetry()
        ),
        format!(
            "pitch radius r_p = {} mm; contact radii r_in = {} mm, r_out = {} mm; follower tip radius {} mm",
            mm(law.pitch_radius()),
            mm(ri),
            mm(ro),
            mm(p.tip_radius)
        ),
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
            "pitch curve: smallest crest radius {}, smallest valley radius {}; surface lift {} to {} mm",
            radius(radii.min_convex),
            radius(radii.min_concave),
            mm(surface.lift_range().0),
            mm(surface.lift_range().1)
        ),
    ]
}

/// Sets the header values that would otherwise carry the clock or a random number.
fn fix_header(d: &mut Drawing, law: &CamLaw, surface: &CamLaw, p: &DxfParams) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{LiftCurve, OscarParams, oscar, polyline};
    use std::f64::consts::PI;
    use std::io::Cursor;

    const RP: f64 = 0.010;
    const BODY: CamBody = CamBody {
        inner_radius: 0.006,
        outer_radius: 0.012,
        base_height: 0.004,
    };

    fn paper(blend: f64, jumps: u32) -> CamLaw {
        oscar(RP, &OscarParams::paper(jumps, blend)).unwrap()
    }

    fn load(bytes: &[u8]) -> Drawing {
        Drawing::load(&mut Cursor::new(bytes)).unwrap()
    }

    fn on<'a>(d: &'a Drawing, layer: &'a str) -> impl Iterator<Item = &'a EntityType> {
        d.entities()
            .filter(move |e| e.common.layer == layer)
            .map(|e| &e.specific)
    }

    /// Geometry read back from one entity, mm: start, end, and (for arcs) centre and radius
    /// of the circle in the pitch plane (ellipses unscaled by `k`).
    struct Piece {
        start: (f64, f64),
        end: (f64, f64),
        circle: Option<((f64, f64), f64)>,
    }

    fn piece(e: &EntityType, k: f64) -> Piece {
        match e {
            EntityType::Line(l) => Piece {
                start: (l.p1.x, l.p1.y),
                end: (l.p2.x, l.p2.y),
                circle: None,
            },
            EntityType::Arc(a) => {
                let at = |deg: f64| {
                    let t = deg.to_radians();
                    (
                        a.center.x + a.radius * t.cos(),
                        a.center.y + a.radius * t.sin(),
                    )
                };
                let (p, q) = (at(a.start_angle), at(a.end_angle));
                // counter-clockwise: a crest (upper half) runs from its right end
                let (start, end) = if p.0 < q.0 { (p, q) } else { (q, p) };
                Piece {
                    start,
                    end,
                    circle: Some(((a.center.x, a.center.y), a.radius)),
                }
            }
            EntityType::Ellipse(e) => {
                let (m, c) = (&e.major_axis, &e.center);
                let minor = (-m.y * e.minor_axis_ratio, m.x * e.minor_axis_ratio);
                let at = |t: f64| {
                    (
                        c.x + m.x * t.cos() + minor.0 * t.sin(),
                        c.y + m.y * t.cos() + minor.1 * t.sin(),
                    )
                };
                let (p, q) = (at(e.start_parameter), at(e.end_parameter));
                let (start, end) = if p.0 < q.0 { (p, q) } else { (q, p) };
                // the semi-axis along y is the circle's radius
                let ry = if m.x.abs() > 0.0 {
                    m.x.hypot(m.y) * e.minor_axis_ratio
                } else {
                    m.x.hypot(m.y)
                };
                assert!(e.end_parameter > e.start_parameter);
                assert!(e.minor_axis_ratio <= 1.0);
                Piece {
                    start,
                    end,
                    circle: Some(((c.x / k, c.y), ry)),
                }
            }
            other => panic!("unexpected entity {other:?}"),
        }
    }

    /// Every segment of `law`, scaled by `k`, comes back from the layer within `tol` mm.
    fn assert_layer(d: &Drawing, layer: &str, law: &CamLaw, k: f64, tol: f64) {
        let got: Vec<Piece> = on(d, layer).map(|e| piece(e, k)).collect();
        assert_eq!(got.len(), law.segments().len(), "layer {layer}");
        let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs().max((a.1 - b.1).abs());
        for (p, g) in got.iter().zip(law.segments()) {
            let start = (k * g.start() * 1e3, g.h_start() * 1e3);
            let end = (k * g.end() * 1e3, g.h_end() * 1e3);
            assert!(
                close(p.start, start) < tol,
                "{layer}: start {:?} vs {start:?}",
                p.start
            );
            assert!(
                close(p.end, end) < tol,
                "{layer}: end {:?} vs {end:?}",
                p.end
            );
            match (g, p.circle) {
                (Segment::Line(_), None) => {}
                (Segment::Arc(a), Some((c, r))) => {
                    assert!(close(c, (a.cs * 1e3, a.ch * 1e3)) < tol, "{layer}: centre");
                    assert!((r - a.radius * 1e3).abs() < tol, "{layer}: radius");
                }
                _ => panic!("{layer}: entity kind does not match the segment"),
            }
        }
    }

    #[test]
    fn dxf_round_trip_rebuilds_every_segment() {
        let law = oscar(
            RP,
            &OscarParams {
                jumps: 2,
                stroke: 0.010,
                advance_fraction: 0.085,
                dwell_fraction: 0.03,
                blend: 0.0015,
            },
        )
        .unwrap();
        let tip = 0.0005;
        let surface = law.surface(tip).unwrap();
        let p = DxfParams::new(0.009, 0.011, BODY, tip);
        let tol = 1e-9;
        let d = load(&dxf_bytes(&law, &surface, &p).unwrap());
        assert_eq!(d.header.version, AcadVersion::R2000);
        assert_eq!(d.header.default_drawing_units, Units::Millimeters);
        assert_layer(&d, LAYER_PITCH, &law, 1.0, tol);
        assert_layer(&d, LAYER_SURFACE, &surface, 1.0, tol);
        assert_layer(&d, LAYER_SURFACE_RIN, &surface, 0.9, tol);
        assert_layer(&d, LAYER_SURFACE_ROUT, &surface, 1.1, tol);
        let kinds = |layer| {
            on(&d, layer)
                .map(|e| match e {
                    EntityType::Line(_) => 'L',
                    EntityType::Arc(_) => 'A',
                    EntityType::Ellipse(_) => 'E',
                    EntityType::Circle(_) => 'C',
                    EntityType::Text(_) => 'T',
                    _ => '?',
                })
                .collect::<String>()
        };
        assert!(kinds(LAYER_PITCH).contains('A') && !kinds(LAYER_PITCH).contains('E'));
        assert!(kinds(LAYER_SURFACE_RIN).contains('E') && !kinds(LAYER_SURFACE_RIN).contains('A'));
        assert_eq!(kinds(LAYER_END_VIEW), "CCL");
        assert_eq!(kinds(LAYER_CONTACT), "CCC");
        let radii: Vec<f64> = on(&d, LAYER_END_VIEW)
            .filter_map(|e| match e {
                EntityType::Circle(c) => Some(c.radius),
                _ => None,
            })
            .collect();
        assert_eq!(radii, vec![6.0, 12.0]);
        let text: Vec<String> = on(&d, LAYER_ANNOTATION)
            .filter_map(|e| match e {
                EntityType::Text(t) => Some(t.value.clone()),
                _ => None,
            })
            .collect();
        let all = text.join("\n");
        assert!(all.contains("stroke H = 9.594583 mm, jumps k = 2"), "{all}");
        assert!(all.contains("asymmetry d_ret - d_adv = "), "{all}");
        assert!(
            all.contains("r_in = 9 mm, r_out = 11 mm; follower tip radius 0.5 mm"),
            "{all}"
        );
        assert!(all.contains("units: mm"), "{all}");
    }

    #[test]
    fn dxf_single_arc_law_matches_closed_form() {
        // rise to a crest at θ = π and fall back, one fillet of radius R at the crest
        let (hh, r) = (0.008, 0.004);
        let law = polyline(RP, &[(0.0, 0.0), (PI, hh)], &[0.0, r]).unwrap();
        assert_eq!(
            law.segments()
                .iter()
                .filter(|g| matches!(g, Segment::Arc(_)))
                .count(),
            1
        );
        let alpha = (hh / (PI * RP)).atan();
        let (cs, ch) = (PI * RP * 1e3, (hh - r / alpha.cos()) * 1e3);
        let p = DxfParams::new(0.008, 0.0125, BODY, 0.0);
        let d = load(&dxf_bytes(&law, &law, &p).unwrap());
        let arcs: Vec<&DxfArc> = on(&d, LAYER_PITCH)
            .filter_map(|e| match e {
                EntityType::Arc(a) => Some(a),
                _ => None,
            })
            .collect();
        assert_eq!(arcs.len(), 1);
        let a = arcs[0];
        assert!((a.center.x - cs).abs() < 1e-9 && (a.center.y - ch).abs() < 1e-9);
        assert!((a.radius - r * 1e3).abs() < 1e-12);
        assert!((a.start_angle - (90.0 - alpha.to_degrees())).abs() < 1e-9);
        assert!((a.end_angle - (90.0 + alpha.to_degrees())).abs() < 1e-9);
        // at r_in = 8 mm (k = 0.8) and r_out = 12.5 mm (k = 1.25): exact elliptical arcs
        for (layer, k) in [(LAYER_SURFACE_RIN, 0.8), (LAYER_SURFACE_ROUT, 1.25)] {
            let e = on(&d, layer)
                .find_map(|e| match e {
                    EntityType::Ellipse(e) => Some(e.clone()),
                    _ => None,
                })
                .unwrap();
            assert!((e.center.x - k * cs).abs() < 1e-9 && (e.center.y - ch).abs() < 1e-9);
            let (t0, major, ratio) = if k >= 1.0 {
                (FRAC_PI_2, (k * r * 1e3, 0.0), 1.0 / k)
            } else {
                (PI, (0.0, -r * 1e3), k)
            };
            assert!((e.major_axis.x - major.0).abs() < 1e-12);
            assert!((e.major_axis.y - major.1).abs() < 1e-12);
            assert!((e.minor_axis_ratio - ratio).abs() < 1e-12);
            assert!((e.start_parameter - (t0 - alpha)).abs() < 1e-12);
            assert!((e.end_parameter - (t0 + alpha)).abs() < 1e-12);
        }
    }

    #[test]
    fn dxf_is_reproducible_r2000_in_mm() {
        let law = paper(0.00015, 1);
        let surface = law.surface(0.0001).unwrap();
        let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
        let a = dxf_bytes(&law, &surface, &p).unwrap();
        let b = dxf_bytes(&law, &surface, &p).unwrap();
        assert_eq!(a, b);
        let text = String::from_utf8(a).unwrap();
        assert!(text.contains("$ACADVER\r\n  1\r\nAC1015\r\n"));
        assert!(text.contains("$INSUNITS\r\n 70\r\n     4\r\n"));
        assert!(text.contains("$TDCREATE\r\n 40\r\n2415021.0\r\n"));
        assert!(text.contains("$TDUUPDATE\r\n 40\r\n2415021.0\r\n"));
        assert!(!text.contains("LWPOLYLINE"));
        // another design gets another fingerprint
        let other = paper(0.0002, 1);
        let c = String::from_utf8(dxf_bytes(&other, &other, &p).unwrap()).unwrap();
        let guid = |t: &str| {
            let i = t.find("$FINGERPRINTGUID").unwrap();
            t[i..i + 70].to_string()
        };
        assert_ne!(guid(&text), guid(&c));
        assert_eq!(guid(&text), guid(&String::from_utf8(b).unwrap()));
    }

    /// The pairs of an ASCII DXF: (code line, value line) as written.
    fn raw_pairs(bytes: &[u8]) -> Vec<(String, String)> {
        let text = std::str::from_utf8(bytes).unwrap();
        let lines: Vec<&str> = text.strip_suffix("\r\n").unwrap().split("\r\n").collect();
        assert!(lines.len().is_multiple_of(2));
        lines
            .chunks(2)
            .map(|c| (c[0].to_string(), c[1].to_string()))
            .collect()
    }

    #[test]
    fn dxf_has_the_blocks_and_dictionaries_of_r13_and_entities_in_model_space() {
        let law = paper(0.00015, 1);
        let surface = law.surface(0.0001).unwrap();
        let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
        let built = drawing(&law, &surface, &p).unwrap();
        let names: Vec<&str> = built.block_records().map(|r| r.name.as_str()).collect();
        assert_eq!(
            names,
            [MODEL_SPACE, PAPER_SPACE],
            "no copies of the records"
        );
        // read back, too (the crate's reader adds a record per block it reads: not checked)
        for d in [built, load(&dxf_bytes(&law, &surface, &p).unwrap())] {
            let blocks: Vec<(&str, Handle, bool)> = d
                .blocks()
                .map(|b| (b.name.as_str(), b.__owner_handle, b.is_in_paperspace))
                .collect();
            let (model, paper) = (block_record(&d, MODEL_SPACE), block_record(&d, PAPER_SPACE));
            assert_eq!(
                blocks,
                [(MODEL_SPACE, model, false), (PAPER_SPACE, paper, true)]
            );
            assert!(d.blocks().all(|b| b.entities.is_empty()));
            assert!(d.entities().all(|e| e.common.__owner_handle == model));
            let objects: Vec<&Object> = d.objects().collect();
            assert_eq!(objects.len(), 2);
            let (root, group) = (objects[0], objects[1]);
            assert_eq!(root.common.__owner_handle, Handle::empty());
            assert_eq!(group.common.__owner_handle, root.common.handle);
            match (&root.specific, &group.specific) {
                (ObjectType::Dictionary(r), ObjectType::Dictionary(g)) => {
                    assert_eq!(r.value_handles.len(), 1);
                    assert_eq!(r.value_handles["ACAD_GROUP"], group.common.handle);
                    assert!(g.value_handles.is_empty());
                }
                other => panic!("two dictionaries expected: {other:?}"),
            }
        }
    }

    #[test]
    fn dxf_repair_adds_only_handles_owners_counts_and_empty_structure() {
        let law = paper(0.00015, 1);
        let surface = law.surface(0.0001).unwrap();
        let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
        let mut raw = Vec::new();
        drawing(&law, &surface, &p).unwrap().save(&mut raw).unwrap();
        let fixed = dxf_bytes(&law, &surface, &p).unwrap();
        let (raw, fixed) = (raw_pairs(&raw), raw_pairs(&fixed));
        let hex = |v: &str| u64::from_str_radix(v, 16).unwrap();
        let seed_of = |p: &[(String, String)]| {
            let i = p.iter().position(|(_, v)| v == "$HANDSEED").unwrap();
            hex(&p[i + 1].1)
        };
        let is = |x: &(String, String), code: &str, value: &str| x.0.trim() == code && x.1 == value;
        // the sections: the crate writes no CLASSES section when it has no classes
        let sections = |p: &[(String, String)]| -> Vec<String> {
            p.windows(2)
                .filter(|w| is(&w[0], "0", "SECTION"))
                .map(|w| w[1].1.clone())
                .collect()
        };
        assert_eq!(
            sections(&raw),
            ["HEADER", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS"]
        );
        assert_eq!(
            sections(&fixed),
            [
                "HEADER", "CLASSES", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS"
            ]
        );
        // the tables as the repair leaves them: name, handle, owner, count, entry owners
        let mut tables = Vec::new();
        let mut i = 0;
        while i < fixed.len() {
            if !is(&fixed[i], "0", "TABLE") {
                i += 1;
                continue;
            }
            let head: Vec<&(String, String)> = fixed[i + 1..]
                .iter()
                .take_while(|(c, _)| c.trim() != "0")
                .collect();
            let codes: Vec<&str> = head.iter().map(|(c, _)| c.trim()).collect();
            assert_eq!(codes, ["2", "5", "330", "100", "70"], "the R2000 order");
            let (name, handle) = (head[0].1.clone(), head[1].1.clone());
            assert_eq!(head[2].1, "0");
            let mut owners = Vec::new();
            let mut j = i + 1 + head.len();
            while fixed[j].1 != "ENDTAB" {
                let code = if name == "DIMSTYLE" { "105" } else { "  5" };
                assert_eq!(fixed[j + 1].0, code, "{name}: the entry's handle");
                assert_eq!(fixed[j + 2].0, "330", "{name}: the owner after the handle");
                owners.push(fixed[j + 2].1.clone());
                j += 1 + fixed[j + 1..]
                    .iter()
                    .position(|(c, _)| c.trim() == "0")
                    .unwrap();
            }
            tables.push((
                name,
                handle,
                head[4].1.trim().parse::<usize>().unwrap(),
                owners,
            ));
            i = j;
        }
        let names: Vec<&str> = tables.iter().map(|t| t.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "APPID",
                "BLOCK_RECORD",
                "DIMSTYLE",
                "LTYPE",
                "LAYER",
                "STYLE",
                "UCS",
                "VIEW",
                "VPORT"
            ],
            "the crate's order, UCS and VIEW (empty) in their places"
        );
        let (old_seed, new_seed) = (seed_of(&raw), seed_of(&fixed));
        // nine table heads and two ENDBLKs get fresh handles
        assert_eq!(new_seed, old_seed + 11);
        for (k, (name, handle, count, owners)) in tables.iter().enumerate() {
            // fresh handles from the old $HANDSEED, in file order
            assert_eq!(hex(handle), old_seed + k as u64, "{name}");
            assert_eq!(*count, owners.len(), "{name}");
            assert!(owners.iter().all(|o| o == handle), "{name}: {owners:?}");
        }
        let count = |t: &str| tables.iter().find(|x| x.0 == t).unwrap().2;
        assert_eq!(count("LAYER"), 8); // 0 and the seven of the drawing
        assert_eq!(count("BLOCK_RECORD"), 2);
        assert_eq!(count("DIMSTYLE"), 2);
        assert_eq!((count("UCS"), count("VIEW")), (0, 0));
        // undoing the repair gives the crate's file, pair by pair and byte by byte: first drop
        // what it adds whole, the CLASSES section and the empty UCS and VIEW tables
        let mut kept = Vec::new();
        let mut k = 0;
        while k < fixed.len() {
            let end = match &fixed[k..] {
                [a, b, ..] if is(a, "0", "SECTION") && b.1 == "CLASSES" => "ENDSEC",
                [a, b, ..] if is(a, "0", "TABLE") && (b.1 == "UCS" || b.1 == "VIEW") => "ENDTAB",
                _ => {
                    kept.push(fixed[k].clone());
                    k += 1;
                    continue;
                }
            };
            k += 1 + fixed[k..].iter().position(|x| is(x, "0", end)).unwrap();
        }
        let mut back: Vec<(String, String)> = Vec::new();
        let (mut head, mut in_tables, mut root_owner) = (false, false, false);
        let mut block = String::new();
        for (k, (c, v)) in kept.iter().enumerate() {
            let after = |value: &str| k > 0 && is(&kept[k - 1], "0", value);
            if c.trim() == "0" {
                head = v == "TABLE";
            }
            in_tables |= c.trim() == "2" && v == "TABLES";
            in_tables &= !(c.trim() == "0" && v == "ENDSEC");
            root_owner |= c.trim() == "2" && v == "OBJECTS";
            match c.trim() {
                "330" if in_tables => {}
                "330" if root_owner && v == "0" => root_owner = false,
                "5" if head => {}
                "70" if head => back.push((c.clone(), "     0".to_string())),
                "105" => back.push(("  5".to_string(), v.clone())),
                "5" if hex(v) == new_seed => back.push((c.clone(), format!("{old_seed:X}"))),
                "5" if after("BLOCK") => {
                    block = v.clone();
                    back.push((c.clone(), v.clone()));
                }
                "5" if after("ENDBLK") => back.push((c.clone(), block.clone())),
                _ => back.push((c.clone(), v.clone())),
            }
        }
        assert_eq!(back, raw);
    }

    #[test]
    fn dxf_counts_jumps_and_rejects_bad_input() {
        for k in 1..=3 {
            assert_eq!(count_falls(&paper(0.0, k)), k as usize);
            assert_eq!(count_falls(&paper(0.0003, k)), k as usize);
        }
        let law = paper(0.0003, 1);
        let other = oscar(
            0.011,
            &OscarParams {
                jumps: 1,
                stroke: 0.01,
                advance_fraction: 0.085,
                dwell_fraction: 0.01,
                blend: 0.0,
            },
        )
        .unwrap();
        let p = DxfParams::new(0.009, 0.011, BODY, 0.0);
        assert!(matches!(
            dxf_bytes(&law, &other, &p),
            Err(ExportError::PitchMismatch { .. })
        ));
        let bad = DxfParams::new(0.011, 0.009, BODY, 0.0);
        let e = dxf_bytes(&law, &law, &bad).unwrap_err().to_string();
        assert!(e.contains("outer contact radius"), "{e}");
        assert_eq!(mm(0.009), "9");
        assert_eq!(mm(0.0001234567), "0.123457");
        assert_eq!(mm(-1e-12), "0");
        let _ = law.segments()[0].length();
    }
}
