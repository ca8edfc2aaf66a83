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

pub mod locomotion;
pub mod markdown;
pub mod verification;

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
    /// Further notes for the caveats section, one sentence or paragraph each.
    pub notes: Vec<String>,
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
}

impl PlotKind {
    /// Every kind, in report order (the tests fill a report with all of them).
    pub const ALL: [PlotKind; 6] = [
        PlotKind::Kinematics,
        PlotKind::Slope,
        PlotKind::Thrust,
        PlotKind::Torque,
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

    /// One line: the overall verdict of the verification, or that none was run.
    pub fn verdict(&self) -> String {
        match &self.verification {
            None => "not verified: no limits were checked for this design".into(),
            Some(v) if v.checks.is_empty() => "no limits were set: nothing to verify".into(),
            Some(v) if v.passed() && v.checks.len() == 1 => "✓ the one limit holds".into(),
            Some(v) if v.passed() => format!("✓ all {} limits hold", v.checks.len()),
            Some(v) => {
                let failed: Vec<String> = v
                    .checks
                    .iter()
                    .filter(|c| !c.ok)
                    .map(|c| c.limit.clone())
                    .collect();
                format!(
                    "✗ {} of {} fail: {}",
                    failed.len(),
                    plural(v.checks.len(), "limit", "limits"),
                    failed.join("; ")
                )
            }
        }
    }

    /// The caveats the figures call for, followed by `notes`.
    pub fn caveats(&self) -> Vec<String> {
        let mut out = Vec::new();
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
                out.push(format!(
                    "The motor cannot cover the peak torque demand: it stalls, short by {} \
                     mN·m at standstill{}.",
                    fx(m.deficit_nm * 1e3, 2),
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
                sig(c.value),
                c.unit,
                c.relation.symbol(),
                sig(c.bound),
                c.unit
            ));
        }
        out.extend(self.notes.iter().cloned());
        out
    }
}

#[cfg(test)]
mod tests;
