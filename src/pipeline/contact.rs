//! The contact stress of a design at a speed, for the `contact` object of `torque` and
//! `analyze` ([`ContactJson`]).

use camdesign::{ContactModel, DriveModel, TipShape};

use crate::json::ContactJson;
use crate::spec::{Design, LawKind};

/// Samples of the pressure series when the caller has no sample count of its own.
pub const CONTACT_SAMPLES: usize = 720;

/// The contact stress of `d` on its drive model at `rpm` with `samples` series points:
/// `Ok(None)` where the design has no contact inputs (a knife edge: see
/// [`Design::contact`]), `Err` where the contact model refuses it (the message names why).
pub fn contact_report(
    d: &Design,
    drive: &DriveModel,
    rpm: f64,
    samples: usize,
) -> Result<Option<ContactJson>, camdesign::LawError> {
    let Ok(spec) = &d.contact else {
        return Ok(None);
    };
    let model = ContactModel::new(drive, spec.tip, spec.materials())?;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let periods = match &d.law_kind {
        LawKind::Oscar(p) => p.jumps as usize,
        LawKind::Polyline { .. } => 1,
    };
    let r = model.report(omega, samples, periods);
    let s = &r.at_max.stress;
    Ok(Some(ContactJson {
        max_pressure_mpa: r.max.pressure * 1e-6,
        max_pressure_at_deg: r.max.at_theta.to_degrees(),
        gap_mpa: r.max.gap * 1e-6,
        half_width_um: s.half_width * 1e6,
        max_shear_mpa: s.max_shear * 1e-6,
        shear_depth_um: s.shear_depth * 1e6,
        surface_tension_mpa: s.surface_tension * 1e-6,
        normal_force_n: r.at_max.normal_force,
        effective_radius_mm: r.at_max.effective_radius * 1e3,
        cam_radius_mm: r.at_max.cam_radius.map(|v| v * 1e3),
        contact_modulus_gpa: r.contact_modulus * 1e-9,
        yield_onset_mpa: r.yield_onset * 1e-6,
        yield_margin: r.yield_margin,
        yields: r.yield_margin < 1.0,
        allowable_mpa: r.allowable * 1e-6,
        fatigue_margin: r.fatigue_margin,
        life_cycles: r.life.cycles,
        life_hours: r.life.hours,
        life_part: r.life.part.into(),
        life_capped: r.life.capped,
        speed_rpm: rpm,
        tip_shape: spec.shape_name.into(),
        tip_radius_mm: spec.tip.radius * 1e3,
        contact_length_mm: match spec.tip.shape {
            TipShape::Cylinder { length } => Some(length * 1e3),
            TipShape::Point { .. } => None,
        },
        cam_material: spec.cam.name.clone(),
        tip_material: spec.tip_material.name.clone(),
        theta_deg: r.theta.iter().map(|t| t.to_degrees()).collect(),
        pressure_mpa: r.pressure.iter().map(|p| p * 1e-6).collect(),
    }))
}
