//! The built-in table of cam and tip materials, with the source of every figure.

/// The elastic and strength data of one material (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus `E`, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio `ν`.
    pub poisson: f64,
    /// Yield strength `σ_y` (0.2 % proof), Pa.
    pub yield_strength: f64,
    /// Allowable peak contact pressure for surface fatigue at [`crate::LIFE_REFERENCE_CYCLES`]
    /// cycles, Pa: the point the S–N line of the life estimate runs through.
    pub allowable_contact: f64,
}

/// A named entry of the built-in table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialEntry {
    /// The name a spec uses (`[materials] cam = "7075-T6"`).
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The data.
    pub material: Material,
    /// Where the figures come from; an allowable that is an estimate says so.
    pub source: &'static str,
}

const GPA: f64 = 1e9;
const MPA: f64 = 1e6;

/// The built-in materials. The elastic and yield figures are typical datasheet values (check
/// your supplier's); the allowable contact pressures of the non-ferrous materials and PEEK
/// are estimates by one stated rule (no standard gives them), so the life estimate built on
/// them is an estimate too.
///
/// The rule for those: the allowable `p_allow` is the peak pressure at which the Hertz line
/// contact's largest subsurface shear (`0.30 p₀`, Johnson 1985 §4.2) equals the shear fatigue
/// strength `σ_f / √3` (von Mises) of the material's fully reversed fatigue strength `σ_f`:
/// `p_allow = σ_f / (0.30 √3) = 1.925 σ_f`.
pub const MATERIALS: &[MaterialEntry] = &[
    MaterialEntry {
        name: "steel",
        description: "hardened steel (bearing or tool steel, about 60 HRC)",
        material: Material {
            youngs_modulus: 200.0 * GPA,
            poisson: 0.30,
            yield_strength: 1700.0 * MPA,
            allowable_contact: 1500.0 * MPA,
        },
        source: "E, ν: the usual steel figures (issue 20's test vectors); σ_y: 1700 MPa, a conservative figure for through-hardened AISI 52100 (typical 1.7–2.0 GPa); allowable: ISO 6336-5 σ_Hlim = 1500 MPa for case-hardened steel, quality MQ, at 5·10⁷ cycles",
    },
    MaterialEntry {
        name: "7075-T6",
        description: "aluminium 7075-T6 (the paper's cam: 7075, milled and EDM cut)",
        material: Material {
            youngs_modulus: 71.7 * GPA,
            poisson: 0.33,
            yield_strength: 503.0 * MPA,
            allowable_contact: 306.0 * MPA,
        },
        source: "E 71.7 GPa, ν 0.33, σ_y 503 MPa: ASM Aerospace Specification Metals datasheet of 7075-T6; allowable: estimate 1.925 σ_f with the rotating-beam fatigue strength σ_f = 159 MPa at 5·10⁸ cycles (same datasheet)",
    },
    MaterialEntry {
        name: "brass",
        description: "free-cutting brass C36000 (CuZn36Pb3), half hard",
        material: Material {
            youngs_modulus: 97.0 * GPA,
            poisson: 0.31,
            yield_strength: 310.0 * MPA,
            allowable_contact: 266.0 * MPA,
        },
        source: "E 97 GPa, ν 0.31, σ_y 310 MPa (H02): Copper Development Association datasheet of C36000; allowable: estimate 1.925 σ_f with σ_f = 138 MPa at 10⁸ cycles (same datasheet)",
    },
    MaterialEntry {
        name: "bronze",
        description: "bearing bronze C93200 (SAE 660), cast",
        material: Material {
            youngs_modulus: 100.0 * GPA,
            poisson: 0.34,
            yield_strength: 125.0 * MPA,
            allowable_contact: 212.0 * MPA,
        },
        source: "E 100 GPa, σ_y 125 MPa: Copper Development Association datasheet of C93200; ν 0.34 typical of tin bronzes; allowable: estimate 1.925 σ_f with σ_f = 110 MPa at 10⁸ cycles (same datasheet)",
    },
    MaterialEntry {
        name: "peek",
        description: "PEEK, unfilled (Victrex 450G class)",
        material: Material {
            youngs_modulus: 3.7 * GPA,
            poisson: 0.40,
            yield_strength: 98.0 * MPA,
            allowable_contact: 135.0 * MPA,
        },
        source: "E 3.7 GPa, σ_y 98 MPa (tensile, 23 °C): Victrex 450G datasheet; ν 0.40 typical; allowable: estimate 1.925 σ_f with σ_f ≈ 70 MPa at 10⁷ cycles (Victrex fatigue data, tension–tension)",
    },
    MaterialEntry {
        name: "peek-cf30",
        description: "PEEK with 30 % carbon fibre (Victrex 450CA30 class)",
        material: Material {
            youngs_modulus: 24.0 * GPA,
            poisson: 0.40,
            yield_strength: 260.0 * MPA,
            allowable_contact: 250.0 * MPA,
        },
        source: "E 24 GPa, tensile strength 260 MPa (no yield: the strength stands for it): Victrex 450CA30 datasheet; ν 0.40 typical; allowable: estimate 1.925 σ_f with σ_f ≈ 130 MPa at 10⁷ cycles (Victrex fatigue data)",
    },
];

impl Material {
    /// The built-in material of that name (exact, case-insensitive), if any.
    pub fn named(name: &str) -> Option<&'static MaterialEntry> {
        MATERIALS.iter().find(|m| m.name.eq_ignore_ascii_case(name))
    }

    /// The names of the table, for messages.
    pub fn names() -> Vec<&'static str> {
        MATERIALS.iter().map(|m| m.name).collect()
    }

    /// The plane-strain modulus `E / (1 − ν²)`, Pa.
    pub fn plane_strain_modulus(&self) -> f64 {
        self.youngs_modulus / (1.0 - self.poisson * self.poisson)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn material_table_is_sane_and_named() {
        for m in MATERIALS {
            let x = &m.material;
            assert!(x.youngs_modulus > 1e9 && x.poisson > 0.0 && x.poisson < 0.5);
            assert!(x.yield_strength > 0.0 && x.allowable_contact > 0.0);
            assert!(!m.source.is_empty());
            assert_eq!(Material::named(m.name), Some(m));
        }
        assert!(Material::named("unobtainium").is_none());
        assert_eq!(Material::named("7075-t6").unwrap().name, "7075-T6");
    }
}
