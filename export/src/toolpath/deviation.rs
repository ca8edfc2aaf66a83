//! The error a tool path planned at the pitch radius leaves at other radii (see the
//! [module docs](super)).

use camdesign::{CamLaw, LiftCurve};

use crate::error::{ExportError, Quantity};
use crate::geometry::ManufacturingGeometry;
use crate::plane::distance_to_law;
use crate::tool::tool_path;

/// How far the surface cut at one radius by the table's tool path departs from the intended
/// surface, along its normal (see this module's docs for the derivation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetDeviation {
    /// The radius, m.
    pub radius: f64,
    /// Deepest cut below the intended surface (gouge), m, ≥ 0.
    pub gouge: f64,
    /// Where the gouge is deepest, rad.
    pub gouge_theta: f64,
    /// Most material left above the intended surface, m, ≥ 0.
    pub excess: f64,
    /// Where the most material is left, rad.
    pub excess_theta: f64,
}

/// The normal deviation `δ` of the cut surface from the intended one on a line of slope
/// `slope = dS/ds` (pitch plane), at the radius `scale · r_p`, for a tool of radius
/// `tool_radius` (m): `d (√((1 + m²) / (1 + m²/k²)) − 1)`; negative is a gouge.
pub fn line_deviation(slope: f64, tool_radius: f64, scale: f64) -> f64 {
    let m2 = slope * slope;
    tool_radius * (((1.0 + m2) / (1.0 + m2 / (scale * scale))).sqrt() - 1.0)
}

/// The deviation left at `radius` (m) by cutting `surface` with the path of a tool of radius
/// `tool_radius` planned at the pitch radius (see this module's docs).
pub fn offset_deviation(
    surface: &CamLaw,
    tool_radius: f64,
    radius: f64,
) -> Result<OffsetDeviation, ExportError> {
    check_radius(radius)?;
    let path = tool_path(surface, tool_radius)?;
    Ok(deviation_on(surface, &path, tool_radius, radius))
}

/// A radius the deviation is asked at: finite and above 0.
fn check_radius(radius: f64) -> Result<(), ExportError> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(ExportError::InvalidInput {
            name: "radius",
            value: radius,
            quantity: Quantity::Length,
            rule: "must be a finite radius above 0".into(),
        });
    }
    Ok(())
}

/// [`offset_deviation`] of `surface` cut along `path`, its tool path, the radius checked.
fn deviation_on(surface: &CamLaw, path: &CamLaw, tool_radius: f64, radius: f64) -> OffsetDeviation {
    let mut dev = OffsetDeviation {
        radius,
        gouge: 0.0,
        gouge_theta: 0.0,
        excess: 0.0,
        excess_theta: 0.0,
    };
    if tool_radius == 0.0 {
        return dev;
    }
    let k = radius / surface.pitch_radius();
    for g in surface.segments() {
        let n = ((g.length() / (tool_radius / 20.0)).ceil() as usize).clamp(16, 4000);
        for j in 0..=n {
            let s = g.start() + g.length() * j as f64 / n as f64;
            let d = deviation_at(path, tool_radius, k, s, g.h(s));
            let theta = surface.theta_of(s);
            if -d > dev.gouge {
                (dev.gouge, dev.gouge_theta) = (-d, theta);
            }
            if d > dev.excess {
                (dev.excess, dev.excess_theta) = (d, theta);
            }
        }
    }
    dev
}

/// [`offset_deviation`] at the inner and outer contact radii of the follower tip, in that
/// order: the worst errors the table leaves on the track the follower runs on.
pub fn contact_deviation(
    surface: &CamLaw,
    tool_radius: f64,
    inner_radius: f64,
    outer_radius: f64,
) -> Result<[OffsetDeviation; 2], ExportError> {
    Ok([
        offset_deviation(surface, tool_radius, inner_radius)?,
        offset_deviation(surface, tool_radius, outer_radius)?,
    ])
}

/// [`contact_deviation`] of a manufacturing geometry: its surface cut along the stage's exact
/// tool path ([`ManufacturingGeometry::tool_path`]) rather than an offset of its own.
pub fn contact_deviation_from(
    geometry: &ManufacturingGeometry,
    inner_radius: f64,
    outer_radius: f64,
) -> Result<[OffsetDeviation; 2], ExportError> {
    let at = |radius: f64| -> Result<OffsetDeviation, ExportError> {
        check_radius(radius)?;
        Ok(deviation_on(
            geometry.surface(),
            geometry.tool_path(),
            geometry.tool_radius(),
            radius,
        ))
    };
    Ok([at(inner_radius)?, at(outer_radius)?])
}

/// Signed clearance of the intended surface point `(s, h)` (pitch plane) from the tool at the
/// radius `k r_p`, less the same at the pitch radius, m.
pub(super) fn deviation_at(path: &CamLaw, d: f64, k: f64, s: f64, h: f64) -> f64 {
    let at_r = distance_to_law(path, k, k * s, h) - d;
    let at_pitch = distance_to_law(path, 1.0, s, h) - d;
    at_r - at_pitch
}
