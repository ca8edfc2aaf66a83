//! The contact stress in the report: one section and one caveat, from the `contact` object of
//! `torque`'s report.

use super::ReportData;
use crate::format::{fixed as fx, significant as sig};

impl ReportData {
    /// The caveat of a contact that yields or wears out: where, how much, and what would help.
    pub(super) fn contact_caveat(&self) -> Option<String> {
        let c = self.torque.as_ref()?.contact.as_ref()?;
        let place = match c.cam_radius_mm {
            Some(r) if r > 0.0 => {
                format!("on a crest fillet ({} mm round at the surface)", fx(r, 3))
            }
            Some(r) => format!("in a valley ({} mm round at the surface)", fx(-r, 3)),
            None => "on a straight flank".into(),
        };
        if c.yields {
            Some(format!(
                "The cam yields {place} at θ = {}°: the Hertz peak pressure {} MPa exceeds the yield onset {} MPa of the weaker material ({} on {}; yield margin {}). Rounder crests (larger fillets), a larger tip, a lower preload or spring rate, or a harder cam lower it; `[limits] max_contact_stress_mpa` designs for it.",
                fx(c.max_pressure_at_deg, 2),
                sig(c.max_pressure_mpa),
                sig(c.yield_onset_mpa),
                c.tip_material,
                c.cam_material,
                fx(c.yield_margin, 3)
            ))
        } else if c.fatigue_margin < 1.0 {
            Some(format!(
                "The contact wears out early {place} at θ = {}°: {} MPa is above the allowable {} MPa, for an estimated life of {} cycles ({} h) of the {}.",
                fx(c.max_pressure_at_deg, 2),
                sig(c.max_pressure_mpa),
                sig(c.allowable_mpa),
                sig(c.life_cycles),
                c.life_hours.map_or("—".into(), sig),
                c.life_part
            ))
        } else {
            None
        }
    }
}

fn row(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

impl ReportData {
    /// The "Contact stress" section's text: its introduction and the rows of its table
    /// (figure, value), from the `contact` object of the torque report; `None` without one.
    pub(super) fn contact_text(&self) -> Option<(String, Vec<Vec<String>>)> {
        let c = self.torque.as_ref()?.contact.as_ref()?;
        let intro = format!(
            "Hertz {} contact of a {} mm {} tip ({}) on the cam ({}), E* = {} GPa, at {} rpm. \
         The largest pressure is exact (proven between the breakpoints of the law, to within \
         {} MPa); the life is an estimate (an S–N line through the allowable at 5·10⁷ cycles, \
         docs/models.md).",
            if c.contact_length_mm.is_some() {
                "line"
            } else {
                "point"
            },
            fx(c.tip_radius_mm, 3),
            c.tip_shape,
            c.tip_material,
            c.cam_material,
            sig(c.contact_modulus_gpa),
            sig(c.speed_rpm),
            sig(c.gap_mpa),
        );
        let life = if c.life_cycles == 0.0 {
            "0: it yields on the first pass".to_string()
        } else {
            format!(
                "{}{} cycles, {} h ({})",
                if c.life_capped { "≥ " } else { "" },
                sig(c.life_cycles),
                c.life_hours.map_or("—".into(), sig),
                c.life_part
            )
        };
        let rows = vec![
            row(&[
                "largest peak pressure p₀",
                &format!(
                    "{} MPa at θ = {}°",
                    sig(c.max_pressure_mpa),
                    fx(c.max_pressure_at_deg, 3)
                ),
            ]),
            row(&[
                "normal force there",
                &format!("{} N", sig(c.normal_force_n)),
            ]),
            row(&[
                "effective radius R* (cam surface)",
                &format!(
                    "{} mm ({})",
                    sig(c.effective_radius_mm),
                    c.cam_radius_mm
                        .map_or("straight".into(), |r| format!("{} mm", sig(r)))
                ),
            ]),
            row(&["half-width", &format!("{} µm", sig(c.half_width_um))]),
            row(&[
                "largest shear (depth)",
                &format!(
                    "{} MPa ({} µm)",
                    sig(c.max_shear_mpa),
                    sig(c.shear_depth_um)
                ),
            ]),
            row(&[
                "trailing-edge tension 2μp₀",
                &format!("{} MPa", sig(c.surface_tension_mpa)),
            ]),
            row(&[
                "yield onset (margin)",
                &format!(
                    "{} MPa ({}{})",
                    sig(c.yield_onset_mpa),
                    fx(c.yield_margin, 3),
                    if c.yields { ": yields" } else { "" }
                ),
            ]),
            row(&[
                "allowable (margin)",
                &format!("{} MPa ({})", sig(c.allowable_mpa), fx(c.fatigue_margin, 3)),
            ]),
            row(&["life estimate", &life]),
        ];
        Some((intro, rows))
    }
}
