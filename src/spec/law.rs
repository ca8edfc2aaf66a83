//! The `[law]` section: the OSCAR family or a polyline, built into a [`CamLaw`].

use camdesign::{CamLaw, LawError, MotionLaw, OscarParams};

use super::error::{Invalid, invalid};
use super::limits::*;
use super::{Family, LawKind, LawSection};
use crate::format::show;

impl LawSection {
    fn reject_keys(&self, family: &str, keys: &[(&str, bool)]) -> Result<(), Invalid> {
        if let Some((k, _)) = keys.iter().find(|(_, present)| *present) {
            return Err(invalid(
                format!("law.{k}"),
                format!("is not a key of family \"{family}\""),
            ));
        }
        Ok(())
    }

    pub(crate) fn build(&self, pitch_radius: f64) -> Result<(CamLaw, LawKind), Invalid> {
        match self.family {
            Family::Oscar => self.build_oscar(pitch_radius),
            Family::Polyline => self.build_polyline(pitch_radius),
        }
    }

    fn build_oscar(&self, pitch_radius: f64) -> Result<(CamLaw, LawKind), Invalid> {
        self.reject_keys(
            "oscar",
            &[
                ("points", self.points.is_some()),
                ("blends_mm", self.blends_mm.is_some()),
                ("laws", self.laws.is_some()),
            ],
        )?;
        let rise_law = motion_law("law.rise_law", self.rise_law.as_deref())?;
        let fall_law = motion_law("law.fall_law", self.fall_law.as_deref())?;
        let jumps = self
            .jumps
            .ok_or_else(|| invalid("law.jumps", "is required for family \"oscar\""))?;
        if jumps < 1 || jumps > MAX_JUMPS as i64 {
            return Err(invalid(
                "law.jumps",
                format!("{jumps} must be an integer from 1 to {MAX_JUMPS}"),
            ));
        }
        let stroke = stroke_mm(
            "law.stroke_mm",
            self.stroke_mm
                .ok_or_else(|| invalid("law.stroke_mm", "is required for family \"oscar\""))?,
        )?;
        let per = 1.0 / jumps as f64;
        let a = self
            .advance_fraction
            .ok_or_else(|| invalid("law.advance_fraction", "is required for family \"oscar\""))?;
        if !(a.is_finite() && a > 0.0 && a < per) {
            return Err(invalid(
                "law.advance_fraction",
                format!(
                    "{} must lie strictly between 0 and 1/jumps = {} of a revolution",
                    show(a),
                    LawError::format_number(per)
                ),
            ));
        }
        let w = finite_at_least(
            "law.dwell_fraction",
            self.dwell_fraction.unwrap_or(0.0),
            0.0,
            "",
        )?;
        if a + w >= per {
            return Err(invalid(
                "law.dwell_fraction",
                format!(
                    "{}: advance + dwell = {} leaves no rise in a jump of 1/jumps = {} revolution",
                    show(w),
                    LawError::format_number(a + w),
                    LawError::format_number(per)
                ),
            ));
        }
        let blend = finite_at_least("law.blend_mm", self.blend_mm.unwrap_or(0.0), 0.0, "mm")?;
        let p = OscarParams {
            jumps: jumps as u32,
            stroke: m(stroke),
            advance_fraction: a,
            dwell_fraction: w,
            blend: m(blend),
            rise_law,
            fall_law,
        };
        let law =
            camdesign::oscar(pitch_radius, &p).map_err(|e| law_error(e, "law.blend_mm", None))?;
        Ok((law, LawKind::Oscar(p)))
    }

    fn build_polyline(&self, pitch_radius: f64) -> Result<(CamLaw, LawKind), Invalid> {
        self.reject_keys(
            "polyline",
            &[
                ("jumps", self.jumps.is_some()),
                ("stroke_mm", self.stroke_mm.is_some()),
                ("advance_fraction", self.advance_fraction.is_some()),
                ("dwell_fraction", self.dwell_fraction.is_some()),
                ("rise_law", self.rise_law.is_some()),
                ("fall_law", self.fall_law.is_some()),
            ],
        )?;
        let pts = self
            .points
            .as_ref()
            .ok_or_else(|| invalid("law.points", "is required for family \"polyline\""))?;
        if pts.len() < 2 || pts.len() > MAX_CORNERS {
            return Err(invalid(
                "law.points",
                format!(
                    "has {} corners; a closed polyline needs 2 to {MAX_CORNERS}",
                    pts.len()
                ),
            ));
        }
        if let Some(i) = pts.iter().position(|p| p.len() != 2) {
            return Err(invalid(
                format!("law.points[{i}]"),
                format!(
                    "corner {i} has {} number{}: a corner is two numbers, [θ in degrees, h in mm]",
                    pts[i].len(),
                    if pts[i].len() == 1 { "" } else { "s" }
                ),
            ));
        }
        let blends: Vec<f64> = match (&self.blend_mm, &self.blends_mm) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "law.blends_mm",
                    "give either blend_mm or blends_mm, not both",
                ));
            }
            (Some(b), None) => vec![finite_at_least("law.blend_mm", *b, 0.0, "mm")?; pts.len()],
            (None, Some(v)) => {
                if v.len() != pts.len() {
                    return Err(invalid(
                        "law.blends_mm",
                        format!(
                            "has {} radii but law.points has {} corners: give one per corner",
                            v.len(),
                            pts.len()
                        ),
                    ));
                }
                v.iter()
                    .enumerate()
                    .map(|(i, &b)| finite_at_least(&format!("law.blends_mm[{i}]"), b, 0.0, "mm"))
                    .collect::<Result<_, _>>()?
            }
            (None, None) => vec![0.0; pts.len()],
        };
        if let Some(i) = pts.iter().position(|p| p[1] > MAX_LENGTH_MM) {
            return Err(invalid(
                format!("law.points[{i}]"),
                format!(
                    "h = {} mm is beyond the sanity limit of {MAX_LENGTH_MM} mm",
                    pts[i][1]
                ),
            ));
        }
        let corners: Vec<(f64, f64)> = pts.iter().map(|p| (p[0].to_radians(), m(p[1]))).collect();
        let fillets: Vec<f64> = blends.iter().map(|&b| m(b)).collect();
        let blend_key = if self.blends_mm.is_some() {
            "law.blends_mm"
        } else {
            "law.blend_mm"
        };
        let laws = match &self.laws {
            None => vec![MotionLaw::Line; pts.len()],
            Some(names) => {
                if names.len() != pts.len() {
                    return Err(invalid(
                        "law.laws",
                        format!(
                            "has {} motion law{} but law.points has {} corners, so the polyline has {} pieces (piece i from corner i to corner i + 1, the last closing to 360°): give one law per piece",
                            names.len(),
                            if names.len() == 1 { "" } else { "s" },
                            pts.len(),
                            pts.len()
                        ),
                    ));
                }
                names
                    .iter()
                    .enumerate()
                    .map(|(i, n)| motion_law(&format!("law.laws[{i}]"), Some(n)))
                    .collect::<Result<_, _>>()?
            }
        };
        let law = camdesign::polyline_with_laws(pitch_radius, &corners, &fillets, &laws).map_err(
            |e| {
                // a fillet refused next to a smooth piece is the blend's fault, not the corner's
                if let LawError::BadCorner { corner, .. } = &e {
                    let n = laws.len();
                    let next_to_smooth = laws[*corner % n].has_flat_ends()
                        || laws[(*corner + n - 1) % n].has_flat_ends();
                    if next_to_smooth && fillets[*corner % n] >= camdesign::MIN_FILLET_RADIUS {
                        let key = if self.blends_mm.is_some() {
                            format!("law.blends_mm[{corner}]")
                        } else {
                            "law.blend_mm".to_string()
                        };
                        return invalid(key, e.to_string());
                    }
                }
                law_error(e, blend_key, Some("law.points"))
            },
        )?;
        Ok((law, LawKind::Polyline { corners: pts.len() }))
    }
}

/// The motion law named `name` at `key` (`line` when the key is absent), or an error listing
/// the valid names.
fn motion_law(key: &str, name: Option<&str>) -> Result<MotionLaw, Invalid> {
    let Some(name) = name else {
        return Ok(MotionLaw::Line);
    };
    name.parse::<MotionLaw>().map_err(|_| {
        let valid: Vec<String> = MotionLaw::ALL
            .iter()
            .map(|l| format!("\"{}\"", l.name()))
            .collect();
        let names: Vec<&str> = MotionLaw::ALL.iter().map(|l| l.name()).collect();
        let hint = super::words::did_you_mean(name, &names)
            .map_or(String::new(), |near| format!(" (did you mean \"{near}\"?)"));
        invalid(
            key,
            format!(
                "unknown motion law \"{name}\"{hint}: expected one of {}",
                valid.join(", ")
            ),
        )
    })
}

/// Attaches a builder error to the spec key it comes from.
fn law_error(e: LawError, blend_key: &str, points_key: Option<&str>) -> Invalid {
    if let LawError::BadParameter { parameter, .. } = &e
        && let Some(key) = crate::keys::parameter_key(*parameter)
    {
        return invalid(key, e.to_string());
    }
    let key = match (&e, points_key) {
        (
            LawError::FilletTooLarge {
                first,
                second,
                first_radius_mm,
                ..
            },
            _,
        ) => {
            if blend_key.ends_with("blends_mm") {
                let c = if *first_radius_mm > 0.0 {
                    first
                } else {
                    second
                };
                format!("{blend_key}[{c}]")
            } else {
                blend_key.to_string()
            }
        }
        (LawError::BadCorner { corner, .. }, Some(p)) => format!("{p}[{corner}]"),
        // the oscar family's corners are not in the spec: its blend is what a corner refuses
        (LawError::BadCorner { .. }, None) => blend_key.to_string(),
        (_, Some(p)) => p.to_string(),
        (_, None) => "law".to_string(),
    };
    invalid(key, e.to_string())
}
