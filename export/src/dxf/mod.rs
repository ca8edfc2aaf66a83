//! DXF: the developed cam as exact lines and arcs (and arcs fitted within 0.1 µm at the
//! contact radii), an end view of the ring, and the key parameters and the frame as text.
//!
//! # What the drawing holds (millimetres, `$INSUNITS = 4`, AutoCAD R2000)
//!
//! In the developed plane of a radius `r`, `x = r θ` (mm, from θ = 0) against `y = h` (mm):
//!
//! | layer | content | entities |
//! | --- | --- | --- |
//! | [`LAYER_PITCH`] | the law (pitch curve, path of the follower tip's centre) at `r_p` | LINE, ARC |
//! | [`LAYER_SURFACE`] | the cam surface (law offset by the tip radius) at `r_p` | LINE, ARC |
//! | [`LAYER_SURFACE_RIN`] | the cam surface at the inner contact radius `r_in` | LINE, ARC (fitted) |
//! | [`LAYER_SURFACE_ROUT`] | the cam surface at the outer contact radius `r_out` | LINE, ARC (fitted) |
//! | [`LAYER_END_VIEW`] | end view of the ring: bore and outer circles, a radius at θ = 0 | CIRCLE, LINE |
//! | [`LAYER_CONTACT`] | in the end view, the circles `r_in`, `r_p`, `r_out` | CIRCLE |
//! | [`LAYER_ANNOTATION`] | the parameters (stroke, jumps, duty, radii, units, frame) | TEXT |
//!
//! A face cam has the same `h(θ)` at every radius, so the developed plane at `r` is the pitch
//! plane scaled along x by `k = r / r_p`: a line stays a line and a circular arc of radius `R`
//! becomes an elliptical arc of semi-axes `k R` (along x) and `R` (along y). FreeCAD's default
//! importer draws an ELLIPSE whole whatever its end parameters, so those are written as ARCs
//! fitted within [`ARC_FIT_TOLERANCE`] (a proven bound, see `curves.rs`). A segment that the
//! law's re-wrap split at θ = 0 is one entity (drawn past `x = 2π r`); entities shorter than
//! [`MIN_ENTITY_LENGTH`] are left out. The end view is centred left of the developed curves,
//! at `(−(R_out + max(5 mm, R_out / 4)), mid-lift)`, with θ counter-clockwise from +x.
//!
//! The header is metric: `$MEASUREMENT = 1`, `$LIMMIN`/`$LIMMAX` and `$PLIMMIN`/`$PLIMMAX`
//! around the drawing with a margin, at least A4 landscape (297 × 210 mm); `$TEXTSIZE` and
//! the dimension sizes of the header and of every DIMSTYLE those of ISO-25 (2.5 mm text and
//! arrows). The text is in colour 7 (black on a white page, white on a black one), one line of
//! at most 80 characters per TEXT.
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

use std::f64::consts::TAU;
use std::io::Write;

use ::dxf::entities::{Arc as DxfArc, Circle, Entity, EntityType, Line as DxfLine, Text};
use ::dxf::enums::{AcadVersion, DrawingUnits, Units};
use ::dxf::tables::Layer;
use ::dxf::{Color, Drawing, Point};
use camdesign::CamLaw;

use crate::body::{CamBody, check_same_pitch};
use crate::error::{ExportError, Quantity};
use crate::geometry::ManufacturingGeometry;

mod annotation;
mod blocks;
mod curves;
mod header;
mod tables;

pub use self::annotation::{MAX_LINE, count_falls};
use self::blocks::{MODEL_SPACE, add_blocks_and_dictionaries, block_record};
pub use self::curves::{ARC_FIT_TOLERANCE, FIT_SAMPLES, MIN_ENTITY_LENGTH};
use self::curves::{Drawn, developed_entities};
use self::tables::repair;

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
    /// The jumps `k` of an OSCAR law, as `analysis.json` states them (`law.jumps`); `None`
    /// for other laws, which the text then does not give a `k`.
    pub jumps: Option<u32>,
    /// Tolerance of the arc-spline fit of smooth motion-law pieces, m (default
    /// [`crate::smooth::DEFAULT_FIT_TOLERANCE`], the spec's `[export] fit_tolerance_mm`);
    /// unused by a law of lines and arcs.
    pub fit_tolerance: f64,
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
            jumps: None,
            fit_tolerance: crate::smooth::DEFAULT_FIT_TOLERANCE,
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
        crate::smooth::check_fit_tolerance(self.fit_tolerance)?;
        self.body.validate()
    }
}

/// The pitch law and the surface as drawn: each with its smooth segments replaced by their
/// arc-spline fits within `params.fit_tolerance` ([`crate::smooth::fitted`]; the laws
/// themselves when they have none), and the largest certified deviation of a fitted curve
/// from the exact one, m (`None` without smooth segments).
pub fn drawn_laws(
    law: &CamLaw,
    surface: &CamLaw,
    params: &DxfParams,
) -> Result<(CamLaw, CamLaw, Option<f64>), ExportError> {
    crate::smooth::check_fit_tolerance(params.fit_tolerance)?;
    let a = crate::smooth::fitted(law, params.fit_tolerance)?;
    let b = crate::smooth::fitted(surface, params.fit_tolerance)?;
    let dev = crate::smooth::max_deviation(a.deviation, b.deviation);
    Ok((a.law, b.law, dev))
}

/// Builds the drawing of `law` (the pitch curve) and `surface` (the cam surface,
/// `law.surface(tip_radius)`), as described in the [module docs](self), fitting their smooth
/// segments itself ([`drawn_laws`]); [`drawing_from`] draws the fits of a
/// [`ManufacturingGeometry`] instead.
pub fn drawing(law: &CamLaw, surface: &CamLaw, params: &DxfParams) -> Result<Drawing, ExportError> {
    check_same_pitch(law, surface)?;
    params.validate()?;
    let (drawn_law, drawn_surface, fit) = drawn_laws(law, surface, params)?;
    Ok(draw(law, surface, &drawn_law, &drawn_surface, fit, params))
}

/// The drawing of a design's manufacturing geometry: its pitch law and cam surface, drawn
/// from the stage's arc-spline fits ([`ManufacturingGeometry::pitch_fit`],
/// [`ManufacturingGeometry::surface_fit`]) — the same file as [`drawing`] of its law and
/// surface. `params.fit_tolerance` is not read: the stage's fit tolerance is the one drawn
/// and stated.
pub fn drawing_from(
    geometry: &ManufacturingGeometry,
    params: &DxfParams,
) -> Result<Drawing, ExportError> {
    let params = DxfParams {
        fit_tolerance: geometry.fit_tolerance(),
        ..params.clone()
    };
    params.validate()?;
    Ok(draw(
        geometry.law(),
        geometry.surface(),
        &geometry.pitch_fit().law,
        &geometry.surface_fit().law,
        geometry.drawing_deviation(),
        &params,
    ))
}

/// The drawing of `law` and `surface` (exact, for the end view and the text) whose curves
/// are `drawn_law` and `drawn_surface` (their fits, certified within `fit`), the inputs
/// checked.
fn draw(
    law: &CamLaw,
    surface: &CamLaw,
    drawn_law: &CamLaw,
    drawn_surface: &CamLaw,
    fit: Option<f64>,
    params: &DxfParams,
) -> Drawing {
    let rp = law.pitch_radius();
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    d.header.default_drawing_units = Units::Millimeters;
    d.header.drawing_units = DrawingUnits::Metric;
    d.header.unit_precision = 6;
    header::fix_header(&mut d, law, surface, params);
    header::metric_sizes(&mut d);
    add_blocks_and_dictionaries(&mut d);
    for (name, color) in [
        (LAYER_PITCH, 1),
        (LAYER_SURFACE, 7),
        (LAYER_SURFACE_RIN, 3),
        (LAYER_SURFACE_ROUT, 5),
        (LAYER_END_VIEW, 4),
        (LAYER_CONTACT, 8),
        (LAYER_ANNOTATION, 7),
    ] {
        d.add_layer(Layer {
            name: name.into(),
            color: Color::from_index(color),
            ..Default::default()
        });
    }
    let right = [
        developed(&mut d, drawn_law, 1.0, LAYER_PITCH),
        developed(&mut d, drawn_surface, 1.0, LAYER_SURFACE),
        developed(
            &mut d,
            drawn_surface,
            params.inner_contact_radius / rp,
            LAYER_SURFACE_RIN,
        ),
        developed(
            &mut d,
            drawn_surface,
            params.outer_contact_radius / rp,
            LAYER_SURFACE_ROUT,
        ),
    ]
    .into_iter()
    .fold(0.0, f64::max);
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
    let lines = annotation::lines(law, surface, params, fit);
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
    let longest = lines.iter().map(|s| s.chars().count()).max().unwrap_or(0) as f64;
    let low = Point::new(centre.0 - big, top - 1.6 * height * lines.len() as f64, 0.0);
    let high = Point::new(
        width
            .max(right)
            .max(centre.0 - big + 0.8 * height * longest),
        (hi * 1e3).max(centre.1 + big),
        0.0,
    );
    header::limits(&mut d, &low, &high);
    d.header.minimum_drawing_extents = low;
    d.header.maximum_drawing_extents = high;
    d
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
    save(&drawing(law, surface, params)?, out)
}

/// Writes the drawing of a manufacturing geometry ([`drawing_from`]) to `out` as ASCII DXF,
/// as [`write_dxf`] does.
pub fn write_dxf_from(
    geometry: &ManufacturingGeometry,
    params: &DxfParams,
    out: &mut impl Write,
) -> Result<(), ExportError> {
    save(&drawing_from(geometry, params)?, out)
}

/// The DXF file of a manufacturing geometry as bytes, see [`write_dxf_from`].
pub fn dxf_bytes_from(
    geometry: &ManufacturingGeometry,
    params: &DxfParams,
) -> Result<Vec<u8>, ExportError> {
    let mut v = Vec::new();
    write_dxf_from(geometry, params, &mut v)?;
    Ok(v)
}

/// Writes `d` as ASCII DXF with its handles, owners and tables repaired.
fn save(d: &Drawing, out: &mut impl Write) -> Result<(), ExportError> {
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

/// Adds the curve of `law` in the developed plane of the radius `k · r_p`, mm; returns the
/// largest x of an entity's end, mm (past `2π r` where a segment crosses θ = 0).
fn developed(d: &mut Drawing, law: &CamLaw, k: f64, layer: &str) -> f64 {
    let mut right: f64 = 0.0;
    for e in developed_entities(law, k) {
        let (_, q) = e.ends();
        right = right.max(q[0] * 1e3);
        let specific = match e {
            Drawn::Line { p0, p1 } => EntityType::Line(DxfLine::new(
                Point::new(p0[0] * 1e3, p0[1] * 1e3, 0.0),
                Point::new(p1[0] * 1e3, p1[1] * 1e3, 0.0),
            )),
            Drawn::Arc {
                centre,
                radius,
                start,
                end,
                ..
            } => EntityType::Arc(DxfArc::new(
                Point::new(centre[0] * 1e3, centre[1] * 1e3, 0.0),
                radius * 1e3,
                start.to_degrees(),
                end.to_degrees(),
            )),
        };
        add(d, layer, specific);
    }
    right
}

#[cfg(test)]
mod tests;
