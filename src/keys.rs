//! The spec keys that errors found after loading are blamed on, and the one table from a
//! library's named input to the key it came from.
//!
//! The spec loader checks what it can; what the libraries still refuse (a drive model that
//! self-locks, a tool that does not fit the surface, a mesh too large) names its input by a
//! fixed name (`LawError::InvalidInput { name, .. }`, `ExportError::InvalidInput { name, ..
//! }`). [`INPUT_KEYS`] maps each such name to its [`SpecKey`]; a name missing from it is a
//! camforge bug (an internal error), never blamed on an unrelated key.

use camdesign::LawError;
use capsule::CapsuleError;
use export::ExportError;

/// A spec key (or section) an error is blamed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SpecKey {
    /// `[optimize]`.
    Optimize,
    /// `[limits]`.
    Limits,
    /// `[spring]`.
    Spring,
    /// `[wall]`.
    Wall,
    /// `[law]`.
    Law,
    /// `[export]`.
    Export,
    /// `capsule.pitch_radius_mm`.
    PitchRadius,
    /// `capsule.contact_inner_radius_mm`.
    ContactInnerRadius,
    /// `capsule.contact_outer_radius_mm`.
    ContactOuterRadius,
    /// `follower.tip_radius_mm`.
    TipRadius,
    /// `follower.mass_g`.
    Mass,
    /// `follower.guide_friction_n`.
    GuideFriction,
    /// `follower.contact_friction`.
    ContactFriction,
    /// `follower.crown_radius_mm`.
    CrownRadius,
    /// `[materials]`.
    Materials,
    /// `spring.rate_n_per_mm`.
    SpringRate,
    /// `spring.preload_n`.
    Preload,
    /// `wall.friction_limit_n`.
    WallFriction,
    /// `wall.static_limit_n`.
    WallStatic,
    /// `wall.stiffness_n_per_m`.
    WallStiffness,
    /// `wall.damping_n_s_per_m`.
    WallDamping,
    /// `wall.tau_retract_s`.
    TauRetract,
    /// `wall.tau_advance_s`.
    TauAdvance,
    /// `motor.bearing_loss_mnm`.
    BearingLoss,
    /// `cam_body.inner_radius_mm`.
    BodyInnerRadius,
    /// `cam_body.outer_radius_mm`.
    BodyOuterRadius,
    /// `cam_body.base_height_mm`.
    BaseHeight,
    /// `export.table_step_deg`.
    TableStep,
    /// `export.chordal_tolerance_mm`.
    ChordalTolerance,
    /// `export.wire_radius_mm`.
    WireRadius,
    /// `export.path_tolerance_mm`.
    PathTolerance,
    /// `export.fit_tolerance_mm`.
    FitTolerance,
    /// `export.feed_mm_per_min`.
    Feed,
}

impl SpecKey {
    /// The dotted key as the spec writes it.
    pub fn as_str(self) -> &'static str {
        use SpecKey as K;
        match self {
            K::Optimize => "optimize",
            K::Limits => "limits",
            K::Spring => "spring",
            K::Wall => "wall",
            K::Law => "law",
            K::Export => "export",
            K::PitchRadius => "capsule.pitch_radius_mm",
            K::ContactInnerRadius => "capsule.contact_inner_radius_mm",
            K::ContactOuterRadius => "capsule.contact_outer_radius_mm",
            K::TipRadius => "follower.tip_radius_mm",
            K::Mass => "follower.mass_g",
            K::GuideFriction => "follower.guide_friction_n",
            K::ContactFriction => "follower.contact_friction",
            K::CrownRadius => "follower.crown_radius_mm",
            K::Materials => "materials",
            K::SpringRate => "spring.rate_n_per_mm",
            K::Preload => "spring.preload_n",
            K::WallFriction => "wall.friction_limit_n",
            K::WallStatic => "wall.static_limit_n",
            K::WallStiffness => "wall.stiffness_n_per_m",
            K::WallDamping => "wall.damping_n_s_per_m",
            K::TauRetract => "wall.tau_retract_s",
            K::TauAdvance => "wall.tau_advance_s",
            K::BearingLoss => "motor.bearing_loss_mnm",
            K::BodyInnerRadius => "cam_body.inner_radius_mm",
            K::BodyOuterRadius => "cam_body.outer_radius_mm",
            K::BaseHeight => "cam_body.base_height_mm",
            K::TableStep => "export.table_step_deg",
            K::ChordalTolerance => "export.chordal_tolerance_mm",
            K::WireRadius => "export.wire_radius_mm",
            K::PathTolerance => "export.path_tolerance_mm",
            K::FitTolerance => "export.fit_tolerance_mm",
            K::Feed => "export.feed_mm_per_min",
        }
    }
}

impl std::fmt::Display for SpecKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The one table: the name a library gives an input (`InvalidInput { name, .. }` of
/// `camdesign` and `export`) → the spec key it comes from.
pub const INPUT_KEYS: &[(&str, SpecKey)] = &[
    // camdesign: the drive model (`SliderLoads::validate`, `DriveModel::new`)
    ("mass", SpecKey::Mass),
    ("spring rate", SpecKey::SpringRate),
    ("preload", SpecKey::Preload),
    ("wall friction", SpecKey::WallFriction),
    ("guide friction", SpecKey::GuideFriction),
    ("contact friction", SpecKey::ContactFriction),
    ("bearing loss", SpecKey::BearingLoss),
    // camdesign: the law and its surface
    ("pitch radius", SpecKey::PitchRadius),
    ("tip radius", SpecKey::TipRadius),
    // camdesign: the contact stress (`ContactModel::new`)
    ("crown radius", SpecKey::CrownRadius),
    ("material", SpecKey::Materials),
    // export: the cam body, the DXF, the STL and the machining table
    ("cam body inner radius", SpecKey::BodyInnerRadius),
    ("cam body outer radius", SpecKey::BodyOuterRadius),
    ("cam body base height", SpecKey::BaseHeight),
    ("inner contact radius", SpecKey::ContactInnerRadius),
    ("outer contact radius", SpecKey::ContactOuterRadius),
    ("table step", SpecKey::TableStep),
    ("tessellation tolerance", SpecKey::ChordalTolerance),
    ("path tolerance", SpecKey::PathTolerance),
    ("fit tolerance", SpecKey::FitTolerance),
    ("feed", SpecKey::Feed),
];

/// The spec key of a library's named input, from [`INPUT_KEYS`]; `None` for a name the table
/// does not hold.
pub fn input_key(name: &str) -> Option<SpecKey> {
    INPUT_KEYS.iter().find(|(n, _)| *n == name).map(|&(_, k)| k)
}

/// The spec key a drive-model error (`DriveModel::new`) comes from: its named input, or the
/// law for any other error; `None` for an input name missing from [`INPUT_KEYS`].
pub fn drive_error_key(e: &LawError) -> Option<SpecKey> {
    match e {
        LawError::InvalidInput { name, .. } => input_key(name),
        _ => Some(SpecKey::Law),
    }
}

/// The spec key of a builder or motor parameter a `LawError::BadParameter` names; `None`
/// for a parameter the spec does not give.
pub fn parameter_key(p: camdesign::Parameter) -> Option<&'static str> {
    use camdesign::Parameter as P;
    Some(match p {
        P::StallTorque => "motor.stall_torque_mnm",
        P::NoLoadSpeed => "motor.no_load_rpm",
        P::GearRatio => "motor.gear_ratio",
        P::GearEfficiency => "motor.gear_efficiency",
        P::MaxOutputTorque => "motor.max_output_torque_mnm",
        P::AdvanceFraction => "law.advance_fraction",
        P::DwellFraction => "law.dwell_fraction",
        _ => return None,
    })
}

/// The spec key a stick–slip error comes from: the wall parameter it names, or `[wall]` for
/// any other error of the run.
pub fn wall_error_key(e: &CapsuleError) -> SpecKey {
    use capsule::stickslip::WallParameter as W;
    match e {
        CapsuleError::InvalidWallParameter { parameter, .. } => match parameter {
            W::Stiffness => SpecKey::WallStiffness,
            W::Damping => SpecKey::WallDamping,
            W::StaticLimit => SpecKey::WallStatic,
            W::FrictionLimit => SpecKey::WallFriction,
            W::TauRetract => SpecKey::TauRetract,
            W::TauAdvance => SpecKey::TauAdvance,
            _ => SpecKey::Wall,
        },
        _ => SpecKey::Wall,
    }
}

/// The spec key an export error comes from; `None` when the export failed on input the spec
/// checks should have refused (an internal error).
///
/// The spec loader checks every setting the exports check (ranges, the base height against
/// the surface), so what is left is geometry: a tool that does not fit the cam surface
/// (`export.wire_radius_mm`, with the spark gap it adds), a mesh beyond the triangle limit
/// (`export.chordal_tolerance_mm`), and a near-cusp of the cam surface
/// (`follower.tip_radius_mm`) or of the tool path (`export.wire_radius_mm`). The named inputs
/// are backstops.
pub fn export_error_key(e: &ExportError) -> Option<SpecKey> {
    use ExportError as E;
    match e {
        E::BaseTooLow { .. } => Some(SpecKey::BaseHeight),
        E::MeshTooLarge { .. } => Some(SpecKey::ChordalTolerance),
        E::Law(_) | E::Gouge { .. } => Some(SpecKey::WireRadius),
        E::NearCusp { tool: true, .. } => Some(SpecKey::WireRadius),
        E::NearCusp { tool: false, .. } => Some(SpecKey::TipRadius),
        E::InvalidInput { name, .. } => Some(input_key(name).unwrap_or(SpecKey::Export)),
        // an arc-spline fit the tolerance could not certify within its budget
        E::SmoothFit(camdesign::smooth::LawFitError::Fit { .. }) => Some(SpecKey::FitTolerance),
        E::SmoothFit(_) => Some(SpecKey::Law),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_drive_input_has_its_own_key() {
        let loads = camdesign::SliderLoads {
            mass: 0.001,
            spring_rate: 100.0,
            preload: 0.1,
            wall_friction: 0.14,
            guide_friction: 0.0,
            contact_friction: 0.0,
        };
        let bad = [
            ("mass", SpecKey::Mass),
            ("spring rate", SpecKey::SpringRate),
            ("preload", SpecKey::Preload),
            ("wall friction", SpecKey::WallFriction),
            ("guide friction", SpecKey::GuideFriction),
            ("contact friction", SpecKey::ContactFriction),
        ];
        for (i, (name, key)) in bad.iter().enumerate() {
            let mut l = loads;
            let slot = [
                &mut l.mass,
                &mut l.spring_rate,
                &mut l.preload,
                &mut l.wall_friction,
                &mut l.guide_friction,
                &mut l.contact_friction,
            ];
            *slot.into_iter().nth(i).unwrap() = -1.0;
            let e = l.validate().unwrap_err();
            assert!(matches!(&e, LawError::InvalidInput { name: n, .. } if n == name));
            assert_eq!(drive_error_key(&e), Some(*key), "{name}");
        }
    }

    #[test]
    fn an_unknown_input_blames_no_key() {
        let e = LawError::InvalidInput {
            name: "flux capacitance",
            value: 1.0,
            rule: "must be 0".into(),
        };
        assert_eq!(drive_error_key(&e), None);
    }

    #[test]
    fn table_names_and_keys_are_unique() {
        for (i, (n, k)) in INPUT_KEYS.iter().enumerate() {
            for (m, l) in &INPUT_KEYS[i + 1..] {
                assert_ne!(n, m);
                assert_ne!(k, l, "{n} and {m}");
            }
        }
    }
}
