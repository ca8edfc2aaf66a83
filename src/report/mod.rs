//! The Markdown report of a design (`report.md`): the design, its figures in tables with
//! units, the verification of its limits, and links to the plots and the exported files.
//!
//! [`ReportData`] holds the other commands' own reports — `analyze`'s, `simulate`'s and
//! `torque`'s, as `camforge design` computes them — with the verification, plots, files and
//! notes ([`mod@self`], with the verdict and caveats), and [`markdown::render`] turns it into
//! Markdown; [`verification`] holds the table of checked limits. Optional parts (`None`, or an empty list)
//! leave their section out. The wording is honest about what each figure is: every table
//! marks exact (closed-form) figures apart from sampled or simulated ones, a viscoelastic run
//! that did not converge reports no numbers, and the caveats list sharp corners, stalls,
//! separation and failed limits. The output is deterministic (no dates), so it can be a
//! golden file.

mod contact;
pub mod law;
pub mod locomotion;
pub mod markdown;
pub mod verification;

pub use self::law::{Chosen, LawCorner, LawTable};
pub use self::markdown::render;
pub use self::verification::{Check, Relation, Verification};

use std::fmt::Write as _;

use crate::format::{fixed as fx, plural, significant as sig};
use crate::json::{AnalysisReport, SimulateReport, TorqueReport};

/// Everything the report states about one design.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReportData {
    /// `camforge analyze`'s report: the design (name, spec, sliders, law, capsule), wall
    /// friction, exact duty fractions, geometry and the ideal thrust (with the smoothed
    /// reversal `f(λ)` when `λ > 0`).
    pub analysis: AnalysisReport,
    /// Viscoelastic runs, `camforge simulate`'s reports (one per wall model run; empty =
    /// none). A run's numbers are ignored unless it converged.
    pub viscoelastic: Vec<SimulateReport>,
    /// `camforge torque`'s report: motor torque over a revolution, follower separation and
    /// the motor's operating point.
    pub torque: Option<TorqueReport>,
    /// The verification of the design's limits (e.g. by the optimiser's re-analysis).
    pub verification: Option<Verification>,
    /// The plots, by kind, with their paths relative to the report.
    pub plots: Vec<Plot>,
    /// Exported files (DXF, STL, machining CSV, …), paths relative to the report.
    pub files: Vec<FileLink>,
    /// Further notes for the caveats section (real warnings), one sentence or paragraph each.
    pub notes: Vec<String>,
    /// Statistics of the written files (triangle counts, volumes, path deviations), stated in
    /// the files section, one sentence each.
    pub file_notes: Vec<String>,
    /// The law's corners, fillets and pieces; `None` leaves the table out.
    pub law_table: Option<LawTable>,
    /// What the optimiser chose beyond the law (the preload, the jump count); empty when the
    /// design was not optimised.
    pub chosen: Vec<Chosen>,
    /// The frame the exported files share (origin, z datum, θ and the sense of rotation),
    /// stated under the files; `None` when nothing was exported.
    pub frame: Option<String>,
    /// The largest certified deviation of the arc splines fitted to the smooth motion-law
    /// pieces (and their offsets) in the DXF and the machining path from the exact curves, m;
    /// `None` when the law has no smooth piece or nothing was exported.
    pub fit_deviation: Option<f64>,
}

/// The kinds of plot a report places in its sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotKind {
    /// Lift, velocity, acceleration, jerk (`plots::kinematics_svg`).
    Kinematics,
    /// Slope angles (`plots::slope_svg`).
    Slope,
    /// Ideal and viscoelastic thrust (`plots::thrust_svg`).
    Thrust,
    /// Motor torque (`plots::torque_svg`).
    Torque,
    /// Duty map (`plots::duty_map_svg`).
    DutyMap,
    /// Ripple map (`plots::ripple_map_svg`).
    RippleMap,
    /// Hertz contact pressure (`plots::contact_svg`).
    ContactStress,
}

impl PlotKind {
    /// Every kind, in report order (the tests fill a report with all of them).
    pub const ALL: [PlotKind; 7] = [
        PlotKind::Kinematics,
        PlotKind::Slope,
        PlotKind::Thrust,
        PlotKind::Torque,
        PlotKind::ContactStress,
        PlotKind::DutyMap,
        PlotKind::RippleMap,
    ];

    /// The conventional file name in the output directory.
    pub fn file_name(self) -> &'static str {
        match self {
            PlotKind::Kinematics => "kinematics.svg",
            PlotKind::Slope => "slope.svg",
            PlotKind::Thrust => "thrust.svg",
            PlotKind::Torque => "torque.svg",
            PlotKind::DutyMap => "duty-map.svg",
            PlotKind::RippleMap => "ripple-map.svg",
            PlotKind::ContactStress => "contact-stress.svg",
        }
    }

    /// The image's alternative text.
    pub fn alt(self) -> &'static str {
        match self {
            PlotKind::Kinematics => "lift, velocity, acceleration and jerk",
            PlotKind::Slope => "slope angle",
            PlotKind::Thrust => "capsule thrust",
            PlotKind::Torque => "motor torque",
            PlotKind::DutyMap => "duty map",
            PlotKind::RippleMap => "ripple map",
            PlotKind::ContactStress => "contact stress",
        }
    }
}

/// A plot and its path relative to the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// What it shows (decides its section).
    pub kind: PlotKind,
    /// Path relative to the report.
    pub path: String,
}

/// An exported file and its path relative to the report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileLink {
    /// What it is, e.g. `DXF: developed cam surface and end view`.
    pub label: String,
    /// Path relative to the report.
    pub path: String,
}

impl ReportData {
    pub(crate) fn plot(&self, kind: PlotKind) -> Option<&Plot> {
        self.plots.iter().find(|p| p.kind == kind)
    }

    pub(crate) fn failed_checks(&self) -> Vec<&Check> {
        self.verification
            .iter()
            .flat_map(|v| v.checks.iter().filter(|c| !c.ok))
            .collect()
    }

    /// What fails in the drive at the spec's speed, one phrase each (empty: it works, or it
    /// was not analysed): the motor cannot turn the cam at that speed or cannot start it from
    /// standstill, the springs drive the cam back through the gearhead above its limit, or
    /// the follower leaves the cam.
    pub fn drive_failures(&self) -> Vec<String> {
        let Some(t) = &self.torque else {
            return Vec::new();
        };
        let mnm = |v: f64| format!("{} mN·m", fx(v * 1e3, 2));
        let mut out = Vec::new();
        let s = &t.separation;
        if s.min_margin_n < 0.0 {
            out.push(format!(
                "the follower leaves the cam at {} rpm (contact force balance {} N at θ = {}°)",
                sig(t.rpm),
                fx(s.min_margin_n, 3),
                fx(s.at_deg, 2)
            ));
        } else if let Some(max) = s.max_safe_rpm
            && max < t.rpm
        {
            out.push(format!(
                "the follower leaves the cam above {} rpm, below the {} rpm it runs at",
                sig(max),
                sig(t.rpm)
            ));
        }
        if let Some(m) = &t.motor {
            // the torque checks are exact to a relative 1e-9
            let over = |v: f64, limit: f64| v > limit + 1e-9 * limit.abs().max(1e-3);
            if over(t.torque.max_nm, m.available_at_speed_nm) {
                out.push(format!(
                    "the motor cannot turn the cam at {} rpm (peak demand {}, {} available)",
                    sig(t.rpm),
                    mnm(t.torque.max_nm),
                    mnm(m.available_at_speed_nm)
                ));
            }
            if m.stalls {
                out.push(format!(
                    "the motor cannot start the cam (from standstill the peak demand is {}, {} \
                     available)",
                    mnm(m.peak_demand_nm),
                    mnm(m.available_nm)
                ));
            }
            if let Some(limit) = m.gearhead_limit_nm
                && over(m.brake_nm, limit)
            {
                out.push(format!(
                    "the springs drive the cam back through the gearhead with {}, above its {}",
                    mnm(m.brake_nm),
                    mnm(limit)
                ));
            }
        }
        out
    }

    /// The drive at the spec's speed in a few words when it works (`None` when it fails or
    /// was not analysed).
    fn drive_works(&self) -> Option<String> {
        let t = self.torque.as_ref()?;
        if !self.drive_failures().is_empty() {
            return None;
        }
        let mnm = |v: f64| fx(v * 1e3, 2);
        Some(match &t.motor {
            Some(m) => format!(
                "the drive works at {} rpm (peak {} of {} mN·m available, {}, contact everywhere)",
                sig(t.rpm),
                mnm(t.torque.max_nm),
                mnm(m.available_at_speed_nm),
                match m.gearhead_limit_nm {
                    Some(l) => format!(
                        "the springs' {} of the gearhead's {} mN·m",
                        mnm(m.brake_nm),
                        mnm(l)
                    ),
                    None => format!("the springs' {} mN·m (no gearhead limit)", mnm(m.brake_nm)),
                }
            ),
            None => format!(
                "contact holds at {} rpm (no [motor]: the drive torque is not checked against a motor)",
                sig(t.rpm)
            ),
        })
    }

    /// One line: the overall verdict — ✓ only when every limit holds and the drive works at
    /// the spec's speed (the motor turns and starts the cam, the gearhead takes both senses of
    /// torque, the follower keeps contact); ✗ naming what fails; or that nothing was checked.
    pub fn verdict(&self) -> String {
        let drive = self.drive_failures();
        let limits = match &self.verification {
            None if self.torque.is_none() => {
                return "not verified: no limits were checked for this design".into();
            }
            None => None,
            Some(v) if v.checks.is_empty() => None,
            Some(v) => Some(v),
        };
        let failed: Vec<String> = limits
            .iter()
            .flat_map(|v| v.checks.iter().filter(|c| !c.ok).map(|c| c.limit.clone()))
            .collect();
        if failed.is_empty() && drive.is_empty() {
            let head = match limits {
                Some(v) if v.checks.len() == 1 => "✓ the one limit holds".to_string(),
                Some(v) => format!("✓ all {} limits hold", v.checks.len()),
                None if self.verification.is_some() => "✓ no limits were set".to_string(),
                None => "✓ no limits were checked".to_string(),
            };
            return match self.drive_works() {
                Some(d) => format!("{head}, and {d}"),
                None if limits.is_none() && self.verification.is_some() => {
                    "no limits were set: nothing to verify".into()
                }
                None => head,
            };
        }
        let mut parts = Vec::new();
        if let Some(v) = limits
            && !failed.is_empty()
        {
            parts.push(format!(
                "{} of {} fail: {}",
                failed.len(),
                plural(v.checks.len(), "limit", "limits"),
                failed.join(", ")
            ));
        }
        parts.extend(drive);
        format!("✗ {}", parts.join("; "))
    }

    /// The caveats the figures call for, followed by `notes`.
    pub fn caveats(&self) -> Vec<String> {
        let mut out = Vec::new();
        out.extend(self.contact_caveat());
        let l = &self.analysis.law;
        if l.sharp_corners > 0 {
            let mut s = format!(
                "The law has {} (radius 0): the slider's velocity jumps there, so its \
                 acceleration has impulses the kinematics plot does not draw, and the torque \
                 model leaves their impulses out.",
                plural(l.sharp_corners, "sharp corner", "sharp corners")
            );
            if l.sharp_crest_corners > 0 {
                let _ = write!(
                    s,
                    " {} a crest: a slider with mass leaves the cam there at any speed, and a \
                     rounded tip cannot follow it (undercut).",
                    if l.sharp_crest_corners == 1 {
                        "One is".to_string()
                    } else {
                        format!("{} are", l.sharp_crest_corners)
                    }
                );
            }
            s.push_str(" Blend the corners before manufacture.");
            out.push(s);
        }
        if let Some(nominal) = l.nominal_stroke_mm
            && (nominal - l.stroke_mm).abs() > 1e-9
        {
            out.push(format!(
                "The fillets cut the corners: the stroke is {} mm, not the nominal {} mm.",
                fx(l.stroke_mm, 4),
                fx(nominal, 4)
            ));
        }
        for v in self.viscoelastic.iter().filter(|v| !v.converged) {
            out.push(format!(
                "The viscoelastic `{}` run at {} rpm did not converge (status `{}` after {}): \
                 it reports no figures.",
                v.model,
                sig(v.rpm),
                v.status,
                plural(v.revolutions, "revolution", "revolutions")
            ));
        }
        if let Some(t) = &self.torque {
            let s = &t.separation;
            if s.min_margin_n < 0.0 {
                out.push(format!(
                    "At {} rpm the follower leaves the cam (contact force balance {} N at \
                     θ = {}°): the torque counts no contact force there.",
                    sig(t.rpm),
                    fx(s.min_margin_n, 3),
                    fx(s.at_deg, 2)
                ));
            } else if let Some(max) = s.max_safe_rpm
                && max < t.rpm
            {
                out.push(format!(
                    "The highest speed with contact everywhere, {} rpm, is below the \
                     operating speed {} rpm.",
                    sig(max),
                    sig(t.rpm)
                ));
            }
        }
        if let Some(m) = self.torque.as_ref().and_then(|t| t.motor.as_ref()) {
            if m.stalls {
                let capped = m
                    .gearhead_limit_nm
                    .is_some_and(|l| (m.available_nm - l).abs() <= 1e-12);
                out.push(format!(
                    "The motor cannot cover the peak torque demand: it stalls, short by {} \
                     mN·m at standstill{}{}.",
                    fx(m.deficit_nm * 1e3, 2),
                    if capped {
                        " (where the gearhead's limit, not the motor, sets what is available)"
                    } else {
                        ""
                    },
                    if m.stalls_mean {
                        ", and even the mean demand stalls it"
                    } else {
                        "; it covers the mean demand only with a flywheel evening out the peaks"
                    }
                ));
            } else if m.stalls_mean {
                out.push("Even the mean torque demand stalls the motor.".into());
            }
            if let Some(limit) = m.gearhead_limit_nm
                && m.brake_nm > limit
            {
                out.push(format!(
                    "The springs drive the cam back through the gearhead with up to {} mN·m, \
                     above its {} mN·m limit: a one-way drive or a brake must take it.",
                    fx(m.brake_nm * 1e3, 2),
                    fx(limit * 1e3, 2)
                ));
            }
        }
        for c in self.failed_checks() {
            if c.relation == Relation::Condition {
                out.push(format!("Limit not met: {}.", c.limit));
                continue;
            }
            out.push(format!(
                "Limit not met: {} is {} {}, the bound is {} {} {}.",
                c.limit,
                markdown::check_figure(c.value, &c.unit),
                c.unit,
                c.relation.symbol(),
                markdown::check_figure(c.bound, &c.unit),
                c.unit
            ));
        }
        out.extend(self.notes.iter().cloned());
        out
    }
}

#[cfg(test)]
mod tests;
