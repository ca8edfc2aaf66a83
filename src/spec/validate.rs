//! Validation of the spec file into the SI [`Design`].

use super::error::{Invalid, invalid};
use super::limits::*;
use super::*;
use crate::format::show;
use camdesign::LawError;

/// The most space-filling starts `[optimize] starts` may ask for (per jump count).
pub const MAX_STARTS: i64 = 100_000;

/// The largest tether tension at the capsule `[load]` may make, N (a capsule pulls about 1 N).
pub const MAX_TETHER_N: f64 = 1000.0;

impl SpecFile {
    /// Checks every value and builds the SI design. `stem` names a design without `name`.
    pub fn validate(&self, stem: &str) -> Result<Design, Invalid> {
        let c = &self.capsule;
        if c.sliders < 1 || c.sliders as u64 > MAX_SLIDERS as u64 {
            return Err(invalid(
                "capsule.sliders",
                format!("{} must be an integer from 1 to {MAX_SLIDERS}", c.sliders),
            ));
        }
        let rp = radius_mm("capsule.pitch_radius_mm", c.pitch_radius_mm)?;
        let r_in = match c.contact_inner_radius_mm {
            Some(v) => radius_mm("capsule.contact_inner_radius_mm", v)?,
            None => rp,
        };
        let r_out = match c.contact_outer_radius_mm {
            Some(v) => radius_mm("capsule.contact_outer_radius_mm", v)?,
            None => rp,
        };
        if r_in > rp {
            return Err(invalid(
                "capsule.contact_inner_radius_mm",
                format!(
                    "{} mm must not exceed the pitch radius {} mm",
                    show(r_in),
                    show(rp)
                ),
            ));
        }
        if r_out < rp {
            return Err(invalid(
                "capsule.contact_outer_radius_mm",
                format!(
                    "{} mm must not be below the pitch radius {} mm",
                    show(r_out),
                    show(rp)
                ),
            ));
        }
        let w = &self.wall;
        let friction_limit =
            finite_at_least("wall.friction_limit_n", w.friction_limit_n, 0.0, "N")?;
        let static_limit = finite_at_least("wall.static_limit_n", w.static_limit_n, 0.0, "N")?;
        let loss = finite_at_least("wall.loss_n", w.loss_n, 0.0, "N")?;
        let smoothing = w.smoothing_lambda;
        if !(0.0..=1.0).contains(&smoothing) {
            return Err(invalid(
                "wall.smoothing_lambda",
                format!("{} must lie in [0, 1]", show(smoothing)),
            ));
        }
        let tip = m(finite_at_least(
            "follower.tip_radius_mm",
            self.follower.tip_radius_mm,
            0.0,
            "mm",
        )?);
        let tissue = Tissue {
            stiffness: finite_at_least("wall.stiffness_n_per_m", w.stiffness_n_per_m, 0.0, "N/m")?,
            damping: finite_at_least("wall.damping_n_s_per_m", w.damping_n_s_per_m, 0.0, "N·s/m")?,
            tau_retract: positive("wall.tau_retract_s", w.tau_retract_s, "s")?,
            tau_advance: positive("wall.tau_advance_s", w.tau_advance_s, "s")?,
        };
        let f = &self.follower;
        let mass = finite_at_least("follower.mass_g", f.mass_g, 0.0, "g")? / 1000.0;
        let contact_friction =
            finite_at_least("follower.contact_friction", f.contact_friction, 0.0, "")?;
        let guide_friction =
            finite_at_least("follower.guide_friction_n", f.guide_friction_n, 0.0, "N")?;
        let loads = match &self.spring {
            None => None,
            Some(sp) => Some(camdesign::SliderLoads {
                mass,
                spring_rate: finite_at_least(
                    "spring.rate_n_per_mm",
                    sp.rate_n_per_mm,
                    0.0,
                    "N/mm",
                )? * 1000.0,
                preload: finite_at_least("spring.preload_n", sp.preload_n, 0.0, "N")?,
                wall_friction: friction_limit,
                guide_friction,
                contact_friction,
            }),
        };
        let (motor, bearing_loss) = match &self.motor {
            None => (None, 0.0),
            Some(mo) => {
                let motor = camdesign::Motor {
                    stall_torque: positive("motor.stall_torque_mnm", mo.stall_torque_mnm, "mN·m")?
                        / 1000.0,
                    no_load_speed: positive("motor.no_load_rpm", mo.no_load_rpm, "rpm")?
                        * std::f64::consts::TAU
                        / 60.0,
                    gear_ratio: positive("motor.gear_ratio", mo.gear_ratio, "")?,
                    gear_efficiency: {
                        let e = mo.gear_efficiency;
                        if !(e > 0.0 && e <= 1.0) {
                            return Err(invalid(
                                "motor.gear_efficiency",
                                format!("{} must lie in (0, 1]", show(e)),
                            ));
                        }
                        e
                    },
                    max_output_torque: match mo.max_output_torque_mnm {
                        Some(v) => positive("motor.max_output_torque_mnm", v, "mN·m")? / 1000.0,
                        None => f64::MAX,
                    },
                };
                motor.validate().map_err(|e| {
                    let key = match &e {
                        camdesign::LawError::BadParameter { parameter, .. } => {
                            crate::keys::parameter_key(*parameter).unwrap_or("motor")
                        }
                        _ => "motor",
                    };
                    invalid(key, e.to_string())
                })?;
                (
                    Some(motor),
                    finite_at_least("motor.bearing_loss_mnm", mo.bearing_loss_mnm, 0.0, "mN·m")?
                        / 1000.0,
                )
            }
        };
        let speed = self.drive.speed_rpm;
        if !(speed.is_finite() && speed > 0.0 && speed <= 100_000.0) {
            return Err(invalid(
                "drive.speed_rpm",
                format!("{} rpm must lie in (0, 100000]", show(speed)),
            ));
        }
        let contact = self.contact_spec(tip, m(r_out) - m(r_in))?;
        let capsule_mass = match c.mass_g {
            Some(g) => finite_at_least("capsule.mass_g", g, 0.0, "g")? / 1000.0,
            None => 0.0,
        };
        let load = self.load()?;
        let pitch_radius = m(rp);
        let (law, law_kind) = self.law.build(pitch_radius)?;
        // With [optimize], the starting law is only a start: an undercut there is reported by
        // the commands that use it as given, not by those that replace it.
        let (surface, starting_undercut) = match law.surface(tip) {
            Ok(surface) => (surface, None),
            Err(e) if self.optimize.is_some() => (law.clone(), Some(e.to_string())),
            Err(e) => return Err(invalid("follower.tip_radius_mm", e.to_string())),
        };
        Ok(Design {
            name: self.name.clone().unwrap_or_else(|| stem.to_string()),
            sliders: c.sliders as usize,
            pitch_radius,
            inner_radius: m(r_in),
            outer_radius: m(r_out),
            law,
            law_kind,
            friction_limit,
            static_limit,
            loss,
            smoothing,
            tip_radius: tip,
            surface,
            contact,
            tissue,
            loads,
            mass,
            motor,
            bearing_loss,
            speed_rpm: speed,
            load,
            capsule_mass,
            starting_undercut,
            problem: None,
            search: optimizer::SearchSettings::default(),
            export: None,
        })
        .and_then(|mut d| {
            d.problem = self.problem(&d)?;
            d.search = self.search_settings()?;
            d.export = self.export_settings(&d)?;
            Ok(d)
        })
    }
}

impl SpecFile {
    /// The load of `[load]`, SI: each part in its range, and a tether whose capstan tension
    /// `F_0 e^{μ_t θ}` stays finite.
    fn load(&self) -> Result<capsule::locomotion::Load, Invalid> {
        let l = &self.load;
        if !l.drag_n.is_finite() {
            return Err(invalid(
                "load.drag_n",
                format!("{} N must be a finite force", show(l.drag_n)),
            ));
        }
        let load = capsule::locomotion::Load {
            drag: l.drag_n,
            // N per mm/s = 1000 N·s/m
            viscous: finite_at_least(
                "load.viscous_n_per_mm_s",
                l.viscous_n_per_mm_s,
                0.0,
                "N/(mm/s)",
            )? * 1000.0,
            tether_base: finite_at_least("load.tether_base_n", l.tether_base_n, 0.0, "N")?,
            tether_wrap: finite_at_least("load.tether_wrap_deg", l.tether_wrap_deg, 0.0, "°")?
                .to_radians(),
            tether_friction: finite_at_least("load.tether_friction", l.tether_friction, 0.0, "")?,
        };
        let t = load.tether();
        if !(t.is_finite() && t <= MAX_TETHER_N) {
            return Err(invalid(
                "load.tether_wrap_deg",
                format!(
                    "{}° with tether_friction {} gives a tether tension of {} N at the capsule, more than {MAX_TETHER_N} N: check the wrap angle and the friction",
                    show(l.tether_wrap_deg),
                    show(l.tether_friction),
                    show(t)
                ),
            ));
        }
        Ok(load)
    }

    fn export_settings(&self, d: &Design) -> Result<Option<ExportSettings>, Invalid> {
        let e = &self.export;
        let tol = e.chordal_tolerance_mm;
        if !(tol.is_finite()
            && (MIN_CHORDAL_TOLERANCE_MM..=MAX_CHORDAL_TOLERANCE_MM).contains(&tol))
        {
            return Err(invalid(
                "export.chordal_tolerance_mm",
                format!(
                    "{} mm must lie from {MIN_CHORDAL_TOLERANCE_MM} mm to {MAX_CHORDAL_TOLERANCE_MM} mm{}",
                    show(tol),
                    if tol < MIN_CHORDAL_TOLERANCE_MM {
                        " (an STL stores f32 millimetres: a finer tolerance is noise)"
                    } else {
                        ""
                    }
                ),
            ));
        }
        let wire = finite_at_least("export.wire_radius_mm", e.wire_radius_mm, 0.0, "mm")?;
        let gap = finite_at_least("export.spark_gap_mm", e.spark_gap_mm, 0.0, "mm")?;
        let step = e.table_step_deg;
        if !(step.is_finite() && (MIN_TABLE_STEP_DEG..=MAX_TABLE_STEP_DEG).contains(&step)) {
            return Err(invalid(
                "export.table_step_deg",
                format!(
                    "{}° must lie from {MIN_TABLE_STEP_DEG}° to {MAX_TABLE_STEP_DEG}°",
                    show(step)
                ),
            ));
        }
        let path_tol = e.path_tolerance_mm;
        if !(path_tol.is_finite()
            && (MIN_PATH_TOLERANCE_MM..=MAX_PATH_TOLERANCE_MM).contains(&path_tol))
        {
            return Err(invalid(
                "export.path_tolerance_mm",
                format!(
                    "{} mm must lie from {MIN_PATH_TOLERANCE_MM} mm to {MAX_PATH_TOLERANCE_MM} mm",
                    show(path_tol)
                ),
            ));
        }
        let fit_tol = e.fit_tolerance_mm;
        if !(fit_tol.is_finite()
            && (MIN_FIT_TOLERANCE_MM..=MAX_FIT_TOLERANCE_MM).contains(&fit_tol))
        {
            return Err(invalid(
                "export.fit_tolerance_mm",
                format!(
                    "{} mm must lie from {MIN_FIT_TOLERANCE_MM} mm to {MAX_FIT_TOLERANCE_MM} mm",
                    show(fit_tol)
                ),
            ));
        }
        // the machining path's chords and the fit of its smooth pieces share the path
        // tolerance less the rounding budget (`export::toolpath::machining_table_fitted`)
        let budget = (1.0 - export::toolpath::ROUNDING_BUDGET) * path_tol;
        if export::smooth::has_smooth(&d.surface) && !(fit_tol < budget) {
            return Err(invalid(
                "export.fit_tolerance_mm",
                format!(
                    "{} mm must be below {} mm, three quarters of export.path_tolerance_mm = {} mm: the machining path's chords need the rest",
                    show(fit_tol),
                    show(budget),
                    show(path_tol)
                ),
            ));
        }
        let feed = e.feed_mm_per_min;
        if !(feed.is_finite() && (MIN_FEED_MM_PER_MIN..=MAX_FEED_MM_PER_MIN).contains(&feed)) {
            return Err(invalid(
                "export.feed_mm_per_min",
                format!(
                    "{} mm/min must lie in [{MIN_FEED_MM_PER_MIN}, {MAX_FEED_MM_PER_MIN}] mm/min, the feeds a machine cuts at",
                    show(feed)
                ),
            ));
        }
        let Some(b) = &self.cam_body else {
            return Ok(None);
        };
        let ri = radius_mm("cam_body.inner_radius_mm", b.inner_radius_mm)?;
        let ro = radius_mm("cam_body.outer_radius_mm", b.outer_radius_mm)?;
        if ro <= ri {
            return Err(invalid(
                "cam_body.outer_radius_mm",
                format!(
                    "{} mm must exceed the bore radius {} mm",
                    show(ro),
                    show(ri)
                ),
            ));
        }
        let (cin, cout) = (d.inner_radius * 1000.0, d.outer_radius * 1000.0);
        let footprint = format!(
            "the sliders' contact footprint {}–{} mm",
            LawError::format_number(cin),
            LawError::format_number(cout)
        );
        if ri > cin + 1e-9 {
            return Err(invalid(
                "cam_body.inner_radius_mm",
                format!("{} mm: the bore must not cut into {footprint}", show(ri)),
            ));
        }
        if ro < cout - 1e-9 {
            return Err(invalid(
                "cam_body.outer_radius_mm",
                format!("{} mm: the ring must reach beyond {footprint}", show(ro)),
            ));
        }
        let base = positive("cam_body.base_height_mm", b.base_height_mm, "mm")?;
        // The STL export's check, here, so that `analyze` already refuses it: the top face
        // `base + surface(θ)` must stay `MIN_WALL` above the bottom. With [optimize] and a
        // starting law the tip cannot follow, the surface is not known: the law lowered by
        // the tip radius stands for it.
        let lowered = if d.starting_undercut.is_some() {
            d.tip_radius
        } else {
            0.0
        };
        let body = export::CamBody {
            inner_radius: m(ri),
            outer_radius: m(ro),
            base_height: m(base) - lowered,
        };
        if let Err(export::ExportError::BaseTooLow {
            lowest_mm,
            theta_deg,
            min_wall_mm,
            needed_mm,
            ..
        }) = body.check_surface(&d.surface)
        {
            let f = LawError::format_number;
            return Err(invalid(
                "cam_body.base_height_mm",
                format!(
                    "{} mm is too low: the cam face comes down to {} mm above the bottom of the ring at θ = {}°, and the ring must be at least {} mm thick everywhere; use a base height of at least {} mm",
                    show(base),
                    f(lowest_mm),
                    LawError::format_theta(theta_deg),
                    f(min_wall_mm),
                    f(needed_mm + lowered * 1000.0)
                ),
            ));
        }
        Ok(Some(ExportSettings {
            inner_radius: m(ri),
            outer_radius: m(ro),
            base_height: m(base),
            // the bounds agree with the export's up to the last bit of the conversion
            chordal_tolerance: m(tol).max(export::stl::MIN_TOLERANCE),
            wire_radius: m(wire),
            spark_gap: m(gap),
            table_step: step.to_radians().max(export::toolpath::MIN_STEP),
            path_tolerance: m(path_tol).clamp(
                export::toolpath::MIN_PATH_TOLERANCE,
                export::toolpath::MAX_PATH_TOLERANCE,
            ),
            fit_tolerance: m(fit_tol).clamp(
                export::smooth::MIN_FIT_TOLERANCE,
                export::smooth::MAX_FIT_TOLERANCE,
            ),
            feed: feed * 1e-3 / 60.0,
        }))
    }

    /// The search budget of `[optimize]`: `starts` from 1 to [`MAX_STARTS`].
    fn search_settings(&self) -> Result<optimizer::SearchSettings, Invalid> {
        let starts = match self.optimize.as_ref().and_then(|o| o.starts) {
            None => None,
            Some(n) if (1..=MAX_STARTS).contains(&n) => Some(n as usize),
            Some(n) => {
                return Err(invalid(
                    "optimize.starts",
                    format!("{n} must be a whole number from 1 to {MAX_STARTS}"),
                ));
            }
        };
        Ok(optimizer::SearchSettings { starts })
    }

    /// The optimisation problem of `[optimize]` and `[limits]`, if asked.
    fn problem(&self, d: &Design) -> Result<Option<optimizer::Problem>, Invalid> {
        let Some(o) = &self.optimize else {
            return Ok(None);
        };
        let l = self
            .limits
            .as_ref()
            .ok_or_else(|| invalid("optimize", "needs a [limits] section"))?;
        let objective = match o.objective.as_str() {
            "asymmetry" => optimizer::Objective::Asymmetry,
            "ideal-thrust" => optimizer::Objective::IdealThrust,
            "viscoelastic-thrust" => optimizer::Objective::ViscoelasticThrust,
            "min-ripple" => optimizer::Objective::MinRipple,
            "min-peak-torque" => optimizer::Objective::MinPeakTorque,
            "min-rocking" => optimizer::Objective::MinRocking,
            other => {
                return Err(invalid(
                    "optimize.objective",
                    format!(
                        "unknown objective \"{other}\": expected asymmetry, ideal-thrust, viscoelastic-thrust, min-ripple, min-peak-torque or min-rocking"
                    ),
                ));
            }
        };
        // checked whatever the family: a value the oscar family ignores is still a mistake
        if !(2..=12).contains(&o.fall_segments) {
            return Err(invalid(
                "optimize.fall_segments",
                format!("{} must be an integer from 2 to 12", o.fall_segments),
            ));
        }
        let family = match o.family.as_str() {
            "oscar" => optimizer::Family::Oscar,
            "fall-chain" => optimizer::Family::FallChain {
                segments: o.fall_segments as usize,
            },
            other => {
                return Err(invalid(
                    "optimize.family",
                    format!("unknown family \"{other}\": expected oscar or fall-chain"),
                ));
            }
        };
        // the motion laws of the oscar family come from the starting [law]
        let laws = match &d.law_kind {
            LawKind::Oscar(p) => optimizer::JumpLaws {
                rise: p.rise_law,
                fall: p.fall_law,
            },
            LawKind::Polyline { .. } => optimizer::JumpLaws::default(),
        };
        if !laws.is_lines() && family != optimizer::Family::Oscar {
            let key = if laws.fall != camdesign::MotionLaw::Line {
                "law.fall_law"
            } else {
                "law.rise_law"
            };
            return Err(invalid(
                key,
                "the optimiser's fall-chain family is a chain of lines: smooth rise and fall laws belong to its oscar family (optimize.family = \"oscar\")",
            ));
        }
        let jumps: Vec<i64> = match &o.jumps {
            None => vec![1, 2, 3],
            Some(JumpsSpec::One(k)) => vec![*k],
            Some(JumpsSpec::Many(v)) => v.clone(),
        };
        if jumps.is_empty() || jumps.iter().any(|&k| !(1..=MAX_JUMPS as i64).contains(&k)) {
            return Err(invalid(
                "optimize.jumps",
                format!("{jumps:?}: give jump counts from 1 to {MAX_JUMPS}"),
            ));
        }
        let (smin, smax) = match (l.stroke_mm, l.stroke_min_mm, l.stroke_max_mm) {
            (Some(s), None, None) => (stroke_mm("limits.stroke_mm", s)?, s),
            (None, Some(a), Some(b)) => {
                let a = stroke_mm("limits.stroke_min_mm", a)?;
                let b = stroke_mm("limits.stroke_max_mm", b)?;
                if b < a {
                    return Err(invalid(
                        "limits.stroke_max_mm",
                        format!(
                            "{} mm must not be below stroke_min_mm = {} mm",
                            show(b),
                            show(a)
                        ),
                    ));
                }
                (a, b)
            }
            _ => {
                return Err(invalid(
                    "limits",
                    "give either stroke_mm, or both stroke_min_mm and stroke_max_mm",
                ));
            }
        };
        let angle = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v < 90.0 {
                Ok(v.to_radians())
            } else {
                Err(invalid(
                    key,
                    format!("{}° must lie strictly between 0 and 90", show(v)),
                ))
            }
        };
        let max_fall = angle("limits.max_fall_angle_deg", l.max_fall_angle_deg)?;
        let max_rise = angle("limits.max_rise_angle_deg", l.max_rise_angle_deg)?;
        let min_blend = m(finite_at_least(
            "limits.min_blend_mm",
            l.min_blend_mm,
            0.0,
            "mm",
        )?);
        let radius_margin = m(finite_at_least(
            "limits.min_radius_margin_mm",
            l.min_radius_margin_mm,
            0.0,
            "mm",
        )?);
        let w = finite_at_least("limits.min_dwell_fraction", l.min_dwell_fraction, 0.0, "")?;
        if w >= 1.0 {
            return Err(invalid(
                "limits.min_dwell_fraction",
                format!("{} must be below 1", show(w)),
            ));
        }
        let preload0 = d.loads.map_or(0.0, |x| x.preload);
        let pmin = finite_at_least(
            "limits.preload_min_n",
            l.preload_min_n.unwrap_or(preload0),
            0.0,
            "N",
        )?;
        let pmax = finite_at_least(
            "limits.preload_max_n",
            l.preload_max_n.unwrap_or(pmin.max(preload0)),
            0.0,
            "N",
        )?;
        if pmax < pmin {
            return Err(invalid(
                "limits.preload_max_n",
                format!(
                    "{} N must not be below preload_min_n = {} N",
                    show(pmax),
                    show(pmin)
                ),
            ));
        }
        let rpm = l.speed_rpm.unwrap_or(d.speed_rpm);
        if !(rpm.is_finite() && rpm > 0.0 && rpm <= 100_000.0) {
            return Err(invalid(
                "limits.speed_rpm",
                format!("{} rpm must lie in (0, 100000]", show(rpm)),
            ));
        }
        let omega = rpm * std::f64::consts::TAU / 60.0;
        let torque = match l.max_motor_torque_mnm {
            Some(t) => Some(positive("limits.max_motor_torque_mnm", t, "mN·m")? / 1000.0),
            None => d.motor.map(|mo| mo.available(omega)),
        };
        let brake = match l.max_brake_torque_mnm {
            Some(t) => Some(positive("limits.max_brake_torque_mnm", t, "mN·m")? / 1000.0),
            // a motor without a gearhead limit stores it as f64::MAX: no brake limit then
            None => d
                .motor
                .map(|mo| mo.max_output_torque)
                .filter(|t| *t < f64::MAX),
        };
        let ripple = match l.max_ripple_cv {
            Some(v) => Some(positive("limits.max_ripple_cv", v, "")?),
            None => None,
        };
        let margin = match l.min_separation_margin_n {
            Some(v) => Some(finite_at_least(
                "limits.min_separation_margin_n",
                v,
                0.0,
                "N",
            )?),
            None => None,
        };
        let rocking = match l.max_rocking_moment_mnm {
            Some(v) => Some(positive("limits.max_rocking_moment_mnm", v, "mN·m")? / 1000.0),
            None => None,
        };
        let max_contact = match l.max_contact_stress_mpa {
            Some(v) => Some(positive("limits.max_contact_stress_mpa", v, "MPa")? * 1e6),
            None => None,
        };
        let min_yield = match l.min_yield_margin {
            Some(v) => Some(positive("limits.min_yield_margin", v, "")?),
            None => None,
        };
        if (max_contact.is_some() || min_yield.is_some()) && d.loads.is_none() {
            return Err(invalid(
                "limits",
                "the contact stress limits need a [spring] section: the spring loads the contact",
            ));
        }
        let mass = d.mass;
        if (rocking.is_some() || objective == optimizer::Objective::MinRocking) && !(mass > 0.0) {
            return Err(invalid(
                "follower.mass_g",
                format!(
                    "{} g: the rocking moment is the sliders' mass times their acceleration; give the follower its mass for {}",
                    show(self.follower.mass_g),
                    if objective == optimizer::Objective::MinRocking {
                        "optimize.objective = \"min-rocking\""
                    } else {
                        "limits.max_rocking_moment_mnm"
                    }
                ),
            ));
        }
        let needs_spring = torque.is_some()
            || brake.is_some()
            || margin.is_some()
            || objective == optimizer::Objective::MinPeakTorque;
        if needs_spring && d.loads.is_none() {
            return Err(invalid(
                "limits",
                "the torque and separation limits need a [spring] section",
            ));
        }
        let loads = d.loads.unwrap_or(camdesign::SliderLoads {
            mass,
            spring_rate: 0.0,
            preload: 0.0,
            wall_friction: d.friction_limit,
            guide_friction: 0.0,
            contact_friction: 0.0,
        });
        Ok(Some(optimizer::Problem {
            capsule: optimizer::Capsule {
                sliders: d.sliders,
                pitch_radius: d.pitch_radius,
                inner_radius: d.inner_radius,
                tip_radius: d.tip_radius,
                loads,
                bearing_loss: d.bearing_loss,
                wall_loss: d.loss,
                omega,
                wall: d.wall_params(),
                contact: d.contact.as_ref().ok().map(|c| optimizer::ContactSetup {
                    tip: c.tip,
                    materials: c.materials(),
                }),
            },
            limits: optimizer::Limits {
                stroke_min: m(smin),
                stroke_max: m(smax),
                max_fall_angle: max_fall,
                max_rise_angle: max_rise,
                min_blend,
                min_radius_margin: radius_margin,
                min_dwell_fraction: w,
                preload_min: pmin,
                preload_max: pmax,
                max_motor_torque: torque,
                max_brake_torque: brake,
                max_ripple_cv: ripple,
                min_separation_margin: margin,
                max_rocking_moment: rocking,
                max_contact_stress: max_contact,
                min_yield_margin: min_yield,
            },
            objective,
            family,
            laws,
            jumps: jumps.into_iter().map(|k| k as u32).collect(),
        }))
    }
}
