//! Validation of the contact-stress inputs: `[follower] tip_shape`, `crown_radius_mm` and
//! `[materials]`, into the tip geometry and the materials of [`camdesign::ContactModel`].

use camdesign::{ContactMaterials, Material, TipGeometry, TipShape};

use super::error::{Invalid, invalid};
use super::limits::{m, radius_mm};
use super::words::did_you_mean;
use super::{MaterialsSection, SpecFile, TipShapeName};
use crate::format::show;

/// The cam material when `[materials] cam` is not given.
pub const DEFAULT_CAM_MATERIAL: &str = "7075-T6";
/// The tip material when `[materials] tip` is not given.
pub const DEFAULT_TIP_MATERIAL: &str = "steel";

/// One material as the spec chose it.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialChoice {
    /// The table's name, with `(modified)` when an explicit figure overrides one of it.
    pub name: String,
    /// The source of the figures (the table's, or "given in the spec").
    pub source: String,
    /// The figures, SI.
    pub material: Material,
}

/// The contact-stress inputs of a design, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSpec {
    /// The tip's radius and shape.
    pub tip: TipGeometry,
    /// The shape's spec word (`cylinder`, `sphere`, `crowned-cylinder`).
    pub shape_name: &'static str,
    /// The cam's material.
    pub cam: MaterialChoice,
    /// The tip's material.
    pub tip_material: MaterialChoice,
}

impl ContactSpec {
    /// The materials for the model.
    pub fn materials(&self) -> ContactMaterials {
        ContactMaterials {
            cam: self.cam.material,
            tip: self.tip_material.material,
        }
    }
}

/// A named material with the spec's overrides of `part` (`cam` or `tip`).
fn material(
    part: &str,
    name: Option<&str>,
    default: &str,
    overrides: [Option<f64>; 4],
) -> Result<MaterialChoice, Invalid> {
    let key = format!("materials.{part}");
    let name = name.unwrap_or(default);
    let entry = Material::named(name).ok_or_else(|| {
        let names = Material::names();
        let near = did_you_mean(name, &names)
            .map_or(String::new(), |n| format!("did you mean \"{n}\"? "));
        invalid(
            &key,
            format!(
                "unknown material \"{name}\": {near}(the table has {}; or give {part}_youngs_modulus_gpa, {part}_poisson, {part}_yield_mpa and {part}_allowable_contact_mpa)",
                names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
            ),
        )
    })?;
    let mut mat = entry.material;
    let [e, nu, sy, allow] = overrides;
    let positive = |suffix: &str, v: f64, unit: &str| {
        if v.is_finite() && v > 0.0 && v <= 1e6 {
            Ok(v)
        } else {
            Err(invalid(
                format!("materials.{part}_{suffix}"),
                format!(
                    "{} {unit} must be a finite number above 0 (and at most 1e6)",
                    show(v)
                ),
            ))
        }
    };
    if let Some(v) = e {
        mat.youngs_modulus = positive("youngs_modulus_gpa", v, "GPa")? * 1e9;
    }
    if let Some(v) = nu {
        if !(v.is_finite() && (0.0..0.5).contains(&v)) {
            return Err(invalid(
                format!("materials.{part}_poisson"),
                format!("{} must lie in [0, 0.5)", show(v)),
            ));
        }
        mat.poisson = v;
    }
    if let Some(v) = sy {
        mat.yield_strength = positive("yield_mpa", v, "MPa")? * 1e6;
    }
    if let Some(v) = allow {
        mat.allowable_contact = positive("allowable_contact_mpa", v, "MPa")? * 1e6;
    }
    let modified = overrides.iter().any(|o| o.is_some());
    Ok(MaterialChoice {
        name: if modified {
            format!("{} (modified)", entry.name)
        } else {
            entry.name.to_string()
        },
        source: if modified {
            format!(
                "{}; the spec's explicit figures replace the table's",
                entry.source
            )
        } else {
            entry.source.to_string()
        },
        material: mat,
    })
}

impl SpecFile {
    /// The contact-stress inputs: `Err` with the reason (naming the key) where the follower
    /// is a knife edge or a cylinder has no contact band; a spec error then where a contact
    /// limit of `[optimize]` needs the stress, or where a value is out of range.
    pub(crate) fn contact_spec(
        &self,
        tip_radius: f64,
        band: f64,
    ) -> Result<Result<ContactSpec, String>, Invalid> {
        let f = &self.follower;
        let crown = match f.crown_radius_mm {
            None => None,
            Some(v) => {
                if f.tip_shape == TipShapeName::Sphere {
                    return Err(invalid(
                        "follower.crown_radius_mm",
                        "a crown belongs to a cylinder tip: a sphere's crown is its radius (remove the key, or set tip_shape = \"cylinder\")",
                    ));
                }
                Some(m(radius_mm("follower.crown_radius_mm", v)?))
            }
        };
        let empty = MaterialsSection::default();
        let ms = self.materials.as_ref().unwrap_or(&empty);
        let cam = material(
            "cam",
            ms.cam.as_deref(),
            DEFAULT_CAM_MATERIAL,
            [
                ms.cam_youngs_modulus_gpa,
                ms.cam_poisson,
                ms.cam_yield_mpa,
                ms.cam_allowable_contact_mpa,
            ],
        )?;
        let tip_material = material(
            "tip",
            ms.tip.as_deref(),
            DEFAULT_TIP_MATERIAL,
            [
                ms.tip_youngs_modulus_gpa,
                ms.tip_poisson,
                ms.tip_yield_mpa,
                ms.tip_allowable_contact_mpa,
            ],
        )?;
        // a contact limit needs the stress (an error without it); the reports only note why
        // they have none
        let asked = self.optimize.is_some()
            && self.limits.as_ref().is_some_and(|l| {
                l.max_contact_stress_mpa.is_some() || l.min_yield_margin.is_some()
            });
        if !(tip_radius > 0.0) {
            let why = "follower.tip_radius_mm = 0 is a knife edge: its Hertz contact stress is unbounded; give the tip its radius for a contact stress".to_string();
            return if asked {
                Err(invalid("follower.tip_radius_mm", why))
            } else {
                Ok(Err(why))
            };
        }
        let (shape, shape_name) = match (f.tip_shape, crown) {
            (TipShapeName::Sphere, _) => (
                TipShape::Point {
                    transverse_radius: tip_radius,
                },
                "sphere",
            ),
            (TipShapeName::Cylinder, Some(c)) => (
                TipShape::Point {
                    transverse_radius: c,
                },
                "crowned-cylinder",
            ),
            (TipShapeName::Cylinder, None) => {
                if !(band > 0.0) {
                    let why = "a cylinder tip makes a line contact over the contact band, and capsule.contact_outer_radius_mm equals contact_inner_radius_mm (no band): widen the band, or set follower.tip_shape = \"sphere\" or a crown_radius_mm".to_string();
                    return if asked {
                        Err(invalid("capsule.contact_outer_radius_mm", why))
                    } else {
                        Ok(Err(why))
                    };
                }
                (TipShape::Cylinder { length: band }, "cylinder")
            }
        };
        Ok(Ok(ContactSpec {
            tip: TipGeometry {
                radius: tip_radius,
                shape,
            },
            shape_name,
            cam,
            tip_material,
        }))
    }
}
