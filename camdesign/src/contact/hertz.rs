//! Hertz's closed forms for a line and a point contact (Johnson, *Contact Mechanics*, 1985,
//! §4.2 and §4.3), with the subsurface shear and the surface tension of sliding.

use super::materials::Material;

/// Largest subsurface shear of a frictionless line contact, as a share of `p₀` (Johnson §4.3:
/// `τ₁ = 0.30 p₀` at depth `z = 0.78 b`).
pub const LINE_SHEAR: f64 = 0.300;
/// Its depth as a share of the half-width `b`.
pub const LINE_SHEAR_DEPTH: f64 = 0.786;
/// Largest subsurface shear of a frictionless circular point contact, as a share of `p₀`
/// (Johnson §3.4, ν = 0.3: `τ₁ = 0.31 p₀` at `z = 0.48 a`).
pub const POINT_SHEAR: f64 = 0.31;
/// Its depth as a share of the contact radius `a`.
pub const POINT_SHEAR_DEPTH: f64 = 0.48;
/// Yield onset of a line contact (Tresca): `p₀ = 1.67 σ_y` (Johnson §4.3, eq. 4.47).
pub const LINE_YIELD_ONSET: f64 = 1.67;
/// Yield onset of a point contact (von Mises, ν = 0.3): `p₀ = 1.60 σ_y` (Johnson §3.9).
pub const POINT_YIELD_ONSET: f64 = 1.60;

/// The contact modulus `E*` of two bodies: `1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂`, Pa.
pub fn contact_modulus(a: &Material, b: &Material) -> f64 {
    1.0 / (1.0 / a.plane_strain_modulus() + 1.0 / b.plane_strain_modulus())
}

/// The stresses of one Hertz contact (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzStress {
    /// Peak contact pressure `p₀`, Pa.
    pub pressure: f64,
    /// Half-width `b` of the contact strip (line), or the radius `a` of the equivalent
    /// circle (point), m: the contact's extent in the direction of sliding.
    pub half_width: f64,
    /// Largest shear stress, Pa: the subsurface `0.30 p₀` (line) or `0.31 p₀` (point), or
    /// `μ p₀` at the surface where sliding friction makes that larger (`μ ≳ 0.3`).
    pub max_shear: f64,
    /// Depth of that shear below the surface, m (0 where it is at the surface).
    pub shear_depth: f64,
    /// Tension at the trailing edge of the contact under sliding friction, `2 μ p₀`, Pa
    /// (Johnson §7.2, for the line contact; taken for the point contact too).
    pub surface_tension: f64,
}

/// The largest shear and its depth from the frictionless subsurface figure and the surface
/// shear `μ p₀` of sliding (the greater one wins).
fn shear(p0: f64, share: f64, depth: f64, mu: f64) -> (f64, f64) {
    if mu * p0 > share * p0 {
        (mu * p0, 0.0)
    } else {
        (share * p0, depth)
    }
}

/// A line contact of length `length` (m) under the normal force `force` (N), effective radius
/// `r_eff` (m) and contact modulus `e_star` (Pa), with sliding friction `mu`:
/// `b = √(4 F R* / (π L E*))`, `p₀ = 2F / (π b L)`.
pub fn line_contact(force: f64, r_eff: f64, length: f64, e_star: f64, mu: f64) -> HertzStress {
    let b = (4.0 * force * r_eff / (std::f64::consts::PI * length * e_star)).sqrt();
    let p0 = if b > 0.0 {
        2.0 * force / (std::f64::consts::PI * b * length)
    } else {
        0.0
    };
    let (max_shear, d) = shear(p0, LINE_SHEAR, LINE_SHEAR_DEPTH, mu);
    HertzStress {
        pressure: p0,
        half_width: b,
        max_shear,
        shear_depth: d * b,
        surface_tension: 2.0 * mu * p0,
    }
}

/// A point contact of principal relative radii `r_x` (along the sliding) and `r_y` (across
/// it), m, under `force` (N), by the equivalent circle of radius `R_e = √(R_x R_y)` (Johnson
/// §4.2, eqs. 4.36–4.37 with the ellipticity factors `F₁ = F₂ = 1`: exact for `R_x = R_y`,
/// and within a few per cent for ratios up to about 5): `a = (3 F R_e / (4 E*))^{1/3}`,
/// `p₀ = 3F / (2π a²)`.
pub fn point_contact(force: f64, r_x: f64, r_y: f64, e_star: f64, mu: f64) -> HertzStress {
    let re = (r_x * r_y).sqrt();
    let a = (3.0 * force * re / (4.0 * e_star)).cbrt();
    let p0 = if a > 0.0 {
        3.0 * force / (2.0 * std::f64::consts::PI * a * a)
    } else {
        0.0
    };
    let (max_shear, d) = shear(p0, POINT_SHEAR, POINT_SHEAR_DEPTH, mu);
    HertzStress {
        pressure: p0,
        half_width: a,
        max_shear,
        shear_depth: d * a,
        surface_tension: 2.0 * mu * p0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn steel_on_7075() -> f64 {
        let steel = Material {
            youngs_modulus: 200e9,
            poisson: 0.30,
            yield_strength: 1.7e9,
            allowable_contact: 1.5e9,
        };
        let al = Material {
            youngs_modulus: 71.7e9,
            poisson: 0.33,
            yield_strength: 503e6,
            allowable_contact: 306e6,
        };
        contact_modulus(&steel, &al)
    }

    #[test]
    fn hertz_test_vectors_of_issue_20() {
        let e = steel_on_7075();
        assert_relative_eq!(e, 58.9e9, max_relative = 0.005);
        let l = line_contact(10.0, 1e-3, 2e-3, e, 0.0);
        assert_relative_eq!(l.half_width, 10.4e-6, max_relative = 0.005);
        assert_relative_eq!(l.pressure, 306e6, max_relative = 0.005);
        let l = line_contact(100.0, 1e-3, 2e-3, e, 0.0);
        assert_relative_eq!(l.half_width, 32.9e-6, max_relative = 0.005);
        assert_relative_eq!(l.pressure, 968e6, max_relative = 0.005);
        let p = point_contact(10.0, 1e-3, 1e-3, e, 0.0);
        assert_relative_eq!(p.pressure, 1.89e9, max_relative = 0.005);
        let p = point_contact(100.0, 1e-3, 1e-3, e, 0.0);
        assert_relative_eq!(p.pressure, 4.06e9, max_relative = 0.005);
    }

    #[test]
    fn hertz_scaling_and_shear() {
        let e = steel_on_7075();
        let (a, b) = (
            line_contact(10.0, 1e-3, 2e-3, e, 0.0),
            line_contact(40.0, 1e-3, 2e-3, e, 0.0),
        );
        assert_relative_eq!(b.pressure / a.pressure, 2.0, max_relative = 1e-12);
        let (a, b) = (
            point_contact(10.0, 1e-3, 1e-3, e, 0.0),
            point_contact(80.0, 1e-3, 1e-3, e, 0.0),
        );
        assert_relative_eq!(b.pressure / a.pressure, 2.0, max_relative = 1e-12);
        assert_relative_eq!(a.max_shear, 0.31 * a.pressure, max_relative = 1e-12);
        assert_relative_eq!(a.shear_depth, 0.48 * a.half_width, max_relative = 1e-12);
        // sliding friction: the surface shear wins above μ = 0.3, with the tension 2 μ p₀
        let s = line_contact(10.0, 1e-3, 2e-3, e, 0.4);
        assert_relative_eq!(s.max_shear, 0.4 * s.pressure, max_relative = 1e-12);
        assert_eq!(s.shear_depth, 0.0);
        assert_relative_eq!(s.surface_tension, 0.8 * s.pressure, max_relative = 1e-12);
        let s = line_contact(10.0, 1e-3, 2e-3, e, 0.1);
        assert_relative_eq!(s.max_shear, 0.30 * s.pressure, max_relative = 1e-12);
    }
}
