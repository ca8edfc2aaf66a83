//! The Markdown report of a design (`report.md`): the design, its figures in tables with
//! units, the verification of its limits, and links to the plots and the exported files.
//!
//! [`ReportData`] holds the other commands' own reports — `analyze`'s, `simulate`'s and
//! `torque`'s, as `camforge design` computes them — with the verification, plots, files and
//! notes, and [`render`] turns it into Markdown. Optional parts (`None`, or an empty list)
//! leave their section out. The wording is honest about what each figure is: every table
//! marks exact (closed-form) figures apart from sampled or simulated ones, a viscoelastic run
//! that did not converge reports no numbers, and the caveats list sharp corners, stalls,
//! separation and failed limits. The output is deterministic (no dates), so it can be a
//! golden file.

use std::fmt::Write as _;

use crate::analyze;
use crate::optimize_cmd::{BindingOut, OptimizeReport};
use crate::simulate_cmd::SimulateReport;
use crate::torque_cmd::TorqueReport;

/// Everything the report states about one design.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReportData {
    /// `camforge analyze`'s report: the design (name, spec, sliders, law, capsule), wall
    /// friction, exact duty fractions, geometry and the ideal thrust (with the smoothed
    /// reversal `f(λ)` when `λ > 0`).
    pub analysis: analyze::Report,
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
}

/// How a value must relate to its bound.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Relation {
    /// `value ≤ bound`.
    #[default]
    AtMost,
    /// `value ≥ bound`.
    AtLeast,
    /// `value = bound` (within the checker's tolerance).
    Equal,
    /// A condition without numbers (e.g. "the law builds"): value and bound are not shown.
    Condition,
}

impl Relation {
    /// The symbol: `≤`, `≥` or `=`.
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::AtMost => "≤",
            Relation::AtLeast => "≥",
            Relation::Equal => "=",
            Relation::Condition => "",
        }
    }
}

/// One verified limit. `ok` is the checker's verdict, reported as given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Check {
    /// What is limited, e.g. `steepest fall angle at r_in`.
    pub limit: String,
    /// The design's value.
    pub value: f64,
    /// The limit's bound.
    pub bound: f64,
    /// How the value must relate to the bound.
    pub relation: Relation,
    /// Unit of value and bound (`°`, `mm`, `mN·m`, or empty).
    pub unit: String,
    /// The limit holds.
    pub ok: bool,
}

impl Check {
    /// A check of the optimiser's verification (`optimize --json` `checks[]`), whose limit
    /// is a spec key of `[limits]` with value and bound in the key's unit: the relation comes
    /// from the key (`max_…` or `…_max_…` is ≤, `min_…` or `…_min_…` is ≥, `stroke_mm` is =;
    /// a key with none of these, such as `law builds (…)`, is a [`Relation::Condition`]) and
    /// the unit from its suffix (`_deg` °, `_mm` mm, `_mnm` mN·m, `_n` N).
    pub fn from_limit_key(limit: &str, value: f64, bound: f64, ok: bool) -> Check {
        let relation = if limit.starts_with("max_") || limit.contains("_max_") {
            Relation::AtMost
        } else if limit.starts_with("min_") || limit.contains("_min_") {
            Relation::AtLeast
        } else if limit == "stroke_mm" {
            Relation::Equal
        } else {
            Relation::Condition
        };
        let unit = if relation == Relation::Condition {
            ""
        } else if limit.ends_with("_deg") {
            "°"
        } else if limit.ends_with("_mm") {
            "mm"
        } else if limit.ends_with("_mnm") {
            "mN·m"
        } else if limit.ends_with("_n") {
            "N"
        } else {
            ""
        };
        Check {
            limit: limit.to_string(),
            value,
            bound,
            relation,
            unit: unit.to_string(),
            ok,
        }
    }
}

/// The verification of a design's limits.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Verification {
    /// Who checked and how, e.g. `re-analysed from scratch after optimisation`.
    pub source: String,
    /// The objective the design was optimised for (empty when it was not optimised).
    pub objective: String,
    /// The checks, in the order to show them (empty = no limits were set).
    pub checks: Vec<Check>,
    /// The limits that bind at the optimum (empty = none, or not optimised).
    pub binding: Vec<BindingOut>,
}

impl Verification {
    /// Every check holds (true for no checks).
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.ok)
    }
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
    #[cfg(test)]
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

// ---------------------------------------------------------------------------------------
// formatting

/// Fixed decimals; `—` for a non-finite value; `-0.000` shows as `0.000`.
fn fx(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".into(), |v| fx(v, decimals))
}

/// Four significant digits (for values of unknown magnitude, such as checks).
fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let r: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    if r == 0.0 {
        return "0".into();
    }
    let mag = r.abs().log10().floor() as i32;
    if !(-4..7).contains(&mag) {
        return format!("{r:.3e}");
    }
    fx(r, (3 - mag).max(0) as usize)
}

/// A table cell: `|` escaped, line breaks joined.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// Link text: brackets escaped.
fn link_text(s: &str) -> String {
    s.replace('[', "\\[").replace(']', "\\]")
}

/// A link destination: in angle brackets when it holds spaces or brackets (CommonMark).
fn dest(path: &str) -> String {
    if path.contains([' ', '(', ')', '<', '>']) {
        format!("<{}>", path.replace('<', "%3C").replace('>', "%3E"))
    } else {
        path.to_string()
    }
}

fn radius(v: Option<f64>) -> String {
    match v {
        None => "none".into(),
        Some(0.0) => "0 (sharp corner)".into(),
        Some(r) => format!("{} mm", fx(r, 4)),
    }
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

struct Md(String);

impl Md {
    fn line(&mut self, s: &str) {
        self.0.push_str(s);
        self.0.push('\n');
    }
    fn blank(&mut self) {
        if !self.0.ends_with("\n\n") && !self.0.is_empty() {
            self.0.push('\n');
        }
    }
    fn heading(&mut self, level: usize, title: &str) {
        self.blank();
        let _ = writeln!(self.0, "{} {title}", "#".repeat(level));
        self.0.push('\n');
    }
    fn table(&mut self, head: &[&str], rows: &[Vec<String>]) {
        self.blank();
        let _ = writeln!(self.0, "| {} |", head.join(" | "));
        let _ = writeln!(
            self.0,
            "|{}|",
            head.iter().map(|_| "---").collect::<Vec<_>>().join("|")
        );
        for r in rows {
            let cells: Vec<String> = r.iter().map(|c| cell(c)).collect();
            let _ = writeln!(self.0, "| {} |", cells.join(" | "));
        }
        self.0.push('\n');
    }
    fn image(&mut self, plot: &Plot) {
        self.blank();
        let _ = writeln!(self.0, "![{}]({})", plot.kind.alt(), dest(&plot.path));
        self.0.push('\n');
    }
}

fn row(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

// ---------------------------------------------------------------------------------------
// the report

impl ReportData {
    fn plot(&self, kind: PlotKind) -> Option<&Plot> {
        self.plots.iter().find(|p| p.kind == kind)
    }

    fn failed_checks(&self) -> Vec<&Check> {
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

/// The report as Markdown.
pub fn render(d: &ReportData) -> String {
    let mut md = Md(String::new());
    let name = d.analysis.name.trim();
    let title = if name.is_empty() {
        "camforge design report".to_string()
    } else {
        format!("{name} — camforge design report")
    };
    md.line(&format!("# {}", title.replace('\n', " ")));
    md.blank();
    md.line(&format!(
        "Spec `{}`, camforge {}. Figures marked *exact* are closed-form results from the \
         law's segments; *sampled* ones are taken over a revolution at the stated number of \
         points; *simulated* ones come from a time-stepped run.",
        d.analysis.spec.replace('`', "'"),
        env!("CARGO_PKG_VERSION")
    ));
    md.blank();
    md.line(&format!("**Verification: {}.**", d.verdict()));
    summary(&mut md, d);
    design_section(&mut md, d);
    duty_section(&mut md, d);
    geometry_section(&mut md, d);
    thrust_section(&mut md, d);
    torque_section(&mut md, d);
    maps_section(&mut md, d);
    verification_section(&mut md, d);
    files_section(&mut md, d);
    let caveats = d.caveats();
    if !caveats.is_empty() {
        md.heading(2, "Caveats");
        for c in caveats {
            md.line(&format!("- {}", c.replace('\n', " ")));
        }
    }
    let mut s = md.0;
    while s.ends_with("\n\n") {
        s.pop();
    }
    s
}

fn summary(md: &mut Md, d: &ReportData) {
    let a = &d.analysis;
    let inner = &a.geometry.slope_angles[0];
    let mut items = vec![
        format!("Δd = {} (exact)", fx(a.duty.asymmetry, 4)),
        format!("ideal mean thrust {} N (exact)", fx(a.ideal.mean_n, 4)),
        format!(
            "steepest fall {}° at r = {} mm",
            fx(inner.max_fall_angle_deg, 2),
            fx(inner.radius_mm, 3)
        ),
    ];
    for v in &d.viscoelastic {
        match (v.converged, v.mean_thrust_n) {
            (true, Some(t)) => items.push(format!(
                "viscoelastic `{}` {} N (simulated)",
                v.model,
                fx(t, 4)
            )),
            _ => items.push(format!("viscoelastic `{}` did not converge", v.model)),
        }
    }
    if let Some(t) = &d.torque {
        items.push(format!(
            "mean motor torque {} mN·m (exact), peak {} mN·m (sampled)",
            fx(t.torque.mean_nm * 1e3, 2),
            fx(t.torque.max_nm * 1e3, 2)
        ));
    }
    md.blank();
    md.line(&format!("Key figures: {}.", items.join(" · ")));
}

fn design_section(md: &mut Md, d: &ReportData) {
    let a = &d.analysis;
    let l = &a.law;
    md.heading(2, "Design");
    let family = match l.jumps {
        Some(k) => format!("{}, k = {k}", l.family),
        None => l.family.to_string(),
    };
    let stroke = match l.nominal_stroke_mm {
        Some(n) if (n - l.stroke_mm).abs() > 1e-9 => {
            format!("{} (nominal {})", fx(l.stroke_mm, 4), fx(n, 4))
        }
        _ => fx(l.stroke_mm, 4),
    };
    let tip = if a.surface.tip_radius_mm == 0.0 {
        "0 (knife edge)".to_string()
    } else {
        fx(a.surface.tip_radius_mm, 3)
    };
    let w = &a.wall;
    let [inner, _, outer] = &a.geometry.slope_angles;
    let rows = vec![
        row(&["sliders n", &a.sliders.to_string(), ""]),
        row(&["law family", &family, ""]),
        row(&["stroke (exact)", &stroke, "mm"]),
        row(&["mean lift (exact)", &fx(l.mean_lift_mm, 4), "mm"]),
        row(&["pitch radius r_p", &fx(l.pitch_radius_mm, 3), "mm"]),
        row(&[
            "contact radii r_in … r_out",
            &format!("{} … {}", fx(inner.radius_mm, 3), fx(outer.radius_mm, 3)),
            "mm",
        ]),
        row(&[
            "segments",
            &format!(
                "{} ({})",
                l.segments,
                plural(l.sharp_corners, "sharp corner", "sharp corners")
            ),
            "",
        ]),
        row(&["follower tip radius ρ", &tip, "mm"]),
        row(&[
            "wall friction μk N / μs N / loss",
            &format!(
                "{} / {} / {}",
                fx(w.friction_limit_n, 4),
                fx(w.static_limit_n, 4),
                fx(w.loss_n, 4)
            ),
            "N per slider",
        ]),
    ];
    md.table(&["quantity", "value", "unit"], &rows);
    if let Some(p) = d.plot(PlotKind::Kinematics) {
        md.line(
            "Lift, velocity, acceleration and jerk of one slider over a revolution \
             (sampled densely, with both sides of every joint):",
        );
        md.image(p);
    }
}

fn duty_section(md: &mut Md, d: &ReportData) {
    let u = &d.analysis.duty;
    md.heading(2, "Duty fractions (exact)");
    md.table(
        &[
            "retract d_ret",
            "advance d_adv",
            "dwell d_dwell",
            "asymmetry Δd",
        ],
        &[vec![
            fx(u.retract, 6),
            fx(u.advance, 6),
            fx(u.dwell, 6),
            fx(u.asymmetry, 6),
        ]],
    );
}

fn geometry_section(md: &mut Md, d: &ReportData) {
    let (g, surface) = (&d.analysis.geometry, &d.analysis.surface);
    md.heading(2, "Geometry (exact)");
    let rows: Vec<Vec<String>> = ["inner", "pitch", "outer"]
        .iter()
        .zip(&g.slope_angles)
        .map(|(label, s)| {
            vec![
                format!("{label} {} mm", fx(s.radius_mm, 3)),
                fx(s.max_rise_angle_deg, 3),
                fx(s.max_fall_angle_deg, 3),
            ]
        })
        .collect();
    md.table(
        &["contact radius", "steepest rise (°)", "steepest fall (°)"],
        &rows,
    );
    md.table(
        &[
            "smallest radius of curvature",
            "law (pitch curve)",
            "cam surface",
        ],
        &[
            vec![
                "crest (convex)".into(),
                radius(g.min_convex_radius_mm),
                radius(surface.min_convex_radius_mm),
            ],
            vec![
                "valley (concave)".into(),
                radius(g.min_concave_radius_mm),
                radius(surface.min_concave_radius_mm),
            ],
        ],
    );
    if let Some(p) = d.plot(PlotKind::Slope) {
        md.image(p);
    }
}

fn thrust_section(md: &mut Md, d: &ReportData) {
    let t = &d.analysis.ideal;
    md.heading(2, "Thrust");
    md.heading(3, "Ideal, friction-limited (exact)");
    md.line(
        "Each slider pushes +μk N while it retracts and −μk N while it advances; the capsule \
         thrust is their sum, a step function computed exactly from the switching angles.",
    );
    let rows = vec![
        row(&["mean", &fx(t.mean_n, 4), "N"]),
        row(&["mean / (n μk N)", &opt(t.mean_normalized, 4), ""]),
        row(&["standard deviation", &fx(t.std_n, 4), "N"]),
        row(&["ripple cv = std / mean", &opt(t.ripple_cv, 4), ""]),
        row(&["peak-to-peak", &fx(t.peak_to_peak_n, 4), "N"]),
        row(&[
            "min … max",
            &format!("{} … {}", fx(t.min_n, 4), fx(t.max_n, 4)),
            "N",
        ]),
        row(&["peaks per revolution", &t.peaks_per_rev.to_string(), ""]),
        row(&[
            "sliders retracting",
            &format!("{} … {}", t.retracting_min, t.retracting_max),
            "",
        ]),
        row(&[
            "sliders advancing",
            &format!("{} … {}", t.advancing_min, t.advancing_max),
            "",
        ]),
    ];
    md.table(&["quantity", "value", "unit"], &rows);
    if let Some(s) = &t.smoothed {
        md.heading(3, "Smoothed force reversal f(λ)");
        md.table(
            &[
                "λ",
                "mean (exact)",
                "std (sampled)",
                "cv (sampled)",
                "peak-to-peak (sampled)",
            ],
            &[vec![
                fx(s.lambda, 3),
                format!("{} N", fx(s.mean_n, 4)),
                format!("{} N", fx(s.std_n, 4)),
                opt(s.ripple_cv, 4),
                format!("{} N", fx(s.peak_to_peak_n, 4)),
            ]],
        );
        md.line(&format!("Sampled at {} points per revolution.", s.samples));
    }
    if !d.viscoelastic.is_empty() {
        md.heading(3, "Viscoelastic wall (simulated)");
        md.line(
            "All sliders run against a viscoelastic wall at constant cam speed until the cycle \
             mean settles (a periodic steady state); the figures are over the last revolution. \
             A run that does not settle reports none.",
        );
        let rows: Vec<Vec<String>> = d
            .viscoelastic
            .iter()
            .map(|v| {
                let ok = v.converged;
                let n = |x: Option<f64>| if ok { opt(x, 4) } else { "—".into() };
                vec![
                    format!("`{}`", v.model),
                    sig(v.rpm),
                    if ok {
                        "converged".into()
                    } else {
                        format!("did not converge ({})", v.status)
                    },
                    format!("{} × {}", v.revolutions, v.steps_per_rev),
                    n(v.mean_thrust_n),
                    n(v.mean_slider_force_n),
                    n(v.mean_elastic_n),
                    n(v.ripple_cv),
                    n(v.slip_fraction),
                ]
            })
            .collect();
        md.table(
            &[
                "model",
                "speed (rpm)",
                "status",
                "revolutions × steps",
                "thrust Σ F_wall (N)",
                "Σ F_slider (N)",
                "Σ k x_wall (N)",
                "ripple cv",
                "slip fraction",
            ],
            &rows,
        );
        for v in d.viscoelastic.iter().filter(|v| !v.converged) {
            md.line(&format!(
                "**The `{}` run did not converge** (status `{}`): its thrust is not known \
                 from this run.",
                v.model, v.status
            ));
            md.blank();
        }
    }
    if let Some(p) = d.plot(PlotKind::Thrust) {
        md.image(p);
    }
}

fn torque_section(md: &mut Md, d: &ReportData) {
    let plot = d.plot(PlotKind::Torque);
    if d.torque.is_none() && plot.is_none() {
        return;
    }
    md.heading(2, "Torque and motor");
    if let Some(r) = &d.torque {
        torque_tables(md, r);
    }
    if let Some(p) = plot {
        md.image(p);
    }
}

/// The torque, separation and motor tables of `camforge torque`'s report.
fn torque_tables(md: &mut Md, r: &TorqueReport) {
    let t = &r.torque;
    md.line(&format!(
        "At {} rpm, {} samples per revolution.",
        sig(r.rpm),
        r.samples
    ));
    let mnm = |v: f64| fx(v * 1e3, 2);
    let rows = vec![
        row(&[
            "mean motor torque",
            &mnm(t.mean_nm),
            "mN·m",
            "exact (work per revolution / 2π)",
        ]),
        row(&[
            "min … max",
            &format!("{} … {}", mnm(t.min_nm), mnm(t.max_nm)),
            "mN·m",
            "sampled",
        ]),
        row(&["rms", &mnm(t.rms_nm), "mN·m", "sampled"]),
        row(&[
            "peak without the springs' assist",
            &mnm(t.peak_without_assist_nm),
            "mN·m",
            "sampled",
        ]),
        row(&[
            "energy returned by the falling sliders",
            &fx(t.assist_energy_j, 4),
            "J per revolution",
            "exact",
        ]),
        row(&[
            "motor work",
            &fx(t.work_per_rev_j, 4),
            "J per revolution",
            "exact",
        ]),
        row(&[
            "rocking moment amplitude",
            &sig(r.rocking.amplitude_nm * 1e3),
            "mN·m",
            "sampled",
        ]),
    ];
    md.table(&["quantity", "value", "unit", "basis"], &rows);
    let s = &r.separation;
    md.heading(3, "Follower separation (exact)");
    let safe = s
        .max_safe_rpm
        .map_or("no limit".to_string(), |v| format!("{} rpm", sig(v)));
    md.table(
        &["quantity", "value"],
        &[
            vec![
                format!("smallest contact force balance at {} rpm", sig(r.rpm)),
                format!("{} N at θ = {}°", fx(s.min_margin_n, 4), fx(s.at_deg, 2)),
            ],
            vec!["highest speed with contact everywhere".into(), safe],
        ],
    );
    if !s.reason.is_empty() {
        md.line(&format!("Why: {}.", s.reason.trim_end_matches('.')));
    }
    if let Some(m) = &r.motor {
        md.heading(3, "Motor");
        let peak = match m.operating_rpm {
            Some(v) if !m.stalls => format!(
                "{} rpm (demand {} mN·m, available {} mN·m)",
                sig(v),
                fx(m.peak_demand_nm * 1e3, 2),
                fx(m.available_nm * 1e3, 2)
            ),
            _ => format!(
                "stalls: short by {} mN·m at standstill",
                fx(m.deficit_nm * 1e3, 2)
            ),
        };
        let mean = match m.operating_rpm_mean {
            Some(v) if !m.stalls_mean => format!("{} rpm", sig(v)),
            _ => "stalls".into(),
        };
        md.table(
            &["quantity", "value"],
            &[
                vec!["operating speed for the peak demand".into(), peak],
                vec![
                    "operating speed for the mean demand (with a flywheel)".into(),
                    mean,
                ],
                vec![
                    "available output torque at the spec's speed".into(),
                    format!("{} mN·m", fx(m.available_at_speed_nm * 1e3, 2)),
                ],
            ],
        );
    }
}

fn maps_section(md: &mut Md, d: &ReportData) {
    let maps: Vec<&Plot> = [PlotKind::DutyMap, PlotKind::RippleMap]
        .iter()
        .filter_map(|k| d.plot(*k))
        .collect();
    if maps.is_empty() {
        return;
    }
    md.heading(2, "Design space (ideal model, exact per grid point)");
    for p in maps {
        md.image(p);
    }
}

fn verification_section(md: &mut Md, d: &ReportData) {
    let Some(v) = &d.verification else {
        return;
    };
    md.heading(2, "Verification");
    if !v.source.is_empty() {
        md.line(&format!("Checked by: {}.", v.source.trim_end_matches('.')));
    }
    if !v.checks.is_empty() {
        let rows: Vec<Vec<String>> = v
            .checks
            .iter()
            .map(|c| {
                let unit = if c.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", c.unit)
                };
                let (value, bound) = if c.relation == Relation::Condition {
                    ("—".to_string(), "—".to_string())
                } else {
                    (
                        format!("{}{unit}", sig(c.value)),
                        format!("{} {}{unit}", c.relation.symbol(), sig(c.bound)),
                    )
                };
                vec![
                    c.limit.clone(),
                    value,
                    bound,
                    if c.ok { "✓" } else { "✗" }.to_string(),
                ]
            })
            .collect();
        md.table(&["limit", "value", "bound", "holds"], &rows);
    }
    if !v.binding.is_empty() {
        let objective = if v.objective.is_empty() {
            "the objective".to_string()
        } else {
            format!("the objective `{}`", v.objective)
        };
        md.line(&format!(
            "Binding limits: what raising each by one unit of its key would change in \
             {objective} (positive: raising the limit helps)."
        ));
        let rows: Vec<Vec<String>> = v
            .binding
            .iter()
            .map(|b| {
                let unit = Check::from_limit_key(&b.limit, 0.0, 0.0, true).unit;
                let per = if unit.is_empty() {
                    String::new()
                } else {
                    format!(" per {unit}")
                };
                vec![
                    b.limit.clone(),
                    b.gain_per_unit
                        .filter(|g| g.is_finite())
                        .map_or("not measured".to_string(), |g| format!("{}{per}", sig(g))),
                    b.source.to_string(),
                ]
            })
            .collect();
        md.table(&["binding limit", "gain per unit", "found by"], &rows);
    }
    md.blank();
    md.line(&format!("**Verdict: {}.**", d.verdict()));
}

fn files_section(md: &mut Md, d: &ReportData) {
    if d.files.is_empty() && d.plots.is_empty() {
        return;
    }
    md.heading(2, "Files");
    if !d.files.is_empty() {
        let rows: Vec<Vec<String>> = d
            .files
            .iter()
            .map(|f| {
                vec![
                    f.label.clone(),
                    format!("[{}]({})", link_text(&f.path), dest(&f.path)),
                ]
            })
            .collect();
        md.table(&["file", "link"], &rows);
    }
    if !d.plots.is_empty() {
        let links: Vec<String> = d
            .plots
            .iter()
            .map(|p| format!("[{}]({})", link_text(&p.path), dest(&p.path)))
            .collect();
        md.line(&format!("Plots (SVG): {}.", links.join(", ")));
    }
}

// ---------------------------------------------------------------------------------------
// the verification from the optimiser's report

impl Verification {
    /// The checks and binding limits of `camforge optimize`'s report.
    pub fn from_optimize(r: &OptimizeReport) -> Verification {
        Verification {
            source: format!(
                "the optimiser, re-analysing its result from scratch (status `{}`)",
                r.status
            ),
            objective: r.objective.to_string(),
            checks: r
                .checks
                .iter()
                .map(|c| Check::from_limit_key(&c.limit, c.value, c.bound, c.ok))
                .collect(),
            binding: r.binding.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::torque_cmd::{MotorReport, RockingReport, SeparationReport, TorqueSummary};

    fn minimal() -> ReportData {
        let slope =
            |radius_mm: f64, max_rise_angle_deg: f64, max_fall_angle_deg: f64| analyze::SlopeAt {
                radius_mm,
                max_rise_angle_deg,
                max_fall_angle_deg,
            };
        ReportData {
            analysis: analyze::Report {
                name: "OSCAR single-jump cam".into(),
                spec: "examples/oscar-k1.toml".into(),
                sliders: 12,
                law: analyze::LawReport {
                    family: "oscar",
                    jumps: Some(1),
                    stroke_mm: 10.0,
                    nominal_stroke_mm: Some(10.0),
                    mean_lift_mm: 5.0,
                    pitch_radius_mm: 10.0,
                    segments: 3,
                    sharp_corners: 3,
                    sharp_crest_corners: 1,
                },
                wall: analyze::WallReport {
                    friction_limit_n: 0.14,
                    static_limit_n: 0.08,
                    loss_n: 0.0,
                },
                duty: analyze::DutyReport {
                    retract: 0.909286,
                    advance: 0.085,
                    dwell: 0.005714,
                    asymmetry: 0.824286,
                },
                geometry: analyze::GeometryReport {
                    max_rise_angle_deg: 11.07,
                    max_fall_angle_deg: 64.3,
                    min_concave_radius_mm: Some(0.0),
                    min_convex_radius_mm: Some(0.0),
                    slope_angles: [
                        slope(9.0, 11.07, 64.3),
                        slope(10.0, 9.98, 61.9),
                        slope(11.0, 9.08, 59.7),
                    ],
                },
                surface: analyze::SurfaceReport {
                    tip_radius_mm: 0.0,
                    min_concave_radius_mm: Some(0.0),
                    min_convex_radius_mm: Some(0.0),
                },
                ideal: analyze::IdealReport {
                    mean_n: 1.3848,
                    mean_normalized: Some(0.8243),
                    std_n: 0.0518,
                    ripple_cv: Some(0.0374),
                    peak_to_peak_n: 0.28,
                    min_n: 1.12,
                    max_n: 1.4,
                    peaks_per_rev: 12,
                    retracting_min: 10,
                    retracting_max: 11,
                    advancing_min: 1,
                    advancing_max: 2,
                    smoothed: None,
                },
            },
            ..ReportData::default()
        }
    }

    fn filled() -> ReportData {
        let mut d = minimal();
        d.analysis.ideal.smoothed = Some(analyze::SmoothedReport {
            lambda: 0.2,
            mean_n: 1.3,
            std_n: 0.04,
            ripple_cv: Some(0.03),
            peak_to_peak_n: 0.2,
            samples: 36_000,
        });
        d.viscoelastic = vec![
            SimulateReport {
                model: "kv-coulomb".into(),
                rpm: 10.0,
                converged: true,
                status: "converged".into(),
                revolutions: 9,
                steps_per_rev: 3600,
                mean_thrust_n: Some(1.0819),
                mean_slider_force_n: Some(1.0819),
                mean_elastic_n: Some(1.0819),
                ripple_cv: Some(0.05),
                slip_fraction: Some(0.796),
                ..SimulateReport::default()
            },
            SimulateReport {
                model: "paper".into(),
                rpm: 60.0,
                converged: false,
                status: "runaway".into(),
                revolutions: 4,
                steps_per_rev: 3600,
                mean_thrust_n: Some(987.654),
                ..SimulateReport::default()
            },
        ];
        d.torque = Some(TorqueReport {
            rpm: 10.0,
            samples: 3600,
            torque: TorqueSummary {
                mean_nm: 0.0061,
                min_nm: -0.529,
                max_nm: 0.489,
                rms_nm: 0.2,
                peak_without_assist_nm: 0.6,
                assist_energy_j: 3.2,
                work_per_rev_j: 0.038,
            },
            separation: SeparationReport {
                min_margin_n: 1.5,
                at_deg: 300.0,
                max_safe_rpm: Some(0.0),
                reason: "sharp crest corner at θ = 327.4°".into(),
            },
            motor: Some(MotorReport {
                operating_rpm: None,
                stalls: true,
                peak_demand_nm: 0.489,
                available_nm: 0.1,
                deficit_nm: 0.389,
                operating_rpm_mean: Some(50.0),
                stalls_mean: false,
                available_at_speed_nm: 0.1,
            }),
            rocking: RockingReport {
                amplitude_nm: 0.001,
            },
            ..TorqueReport::default()
        });
        d.verification = Some(Verification {
            source: "re-analysed from scratch after optimisation".into(),
            objective: "asymmetry".into(),
            binding: vec![
                BindingOut {
                    limit: "max_fall_angle_deg".into(),
                    gain_per_unit: Some(0.0021),
                    source: "dual",
                },
                BindingOut {
                    limit: "max_motor_torque_mnm".into(),
                    gain_per_unit: None,
                    source: "finite-difference",
                },
            ],
            checks: vec![
                Check {
                    limit: "steepest fall angle at r_in".into(),
                    value: 64.3,
                    bound: 70.0,
                    relation: Relation::AtMost,
                    unit: "°".into(),
                    ok: true,
                },
                Check {
                    limit: "peak motor torque".into(),
                    value: 489.0,
                    bound: 100.0,
                    relation: Relation::AtMost,
                    unit: "mN·m".into(),
                    ok: false,
                },
            ],
        });
        d.plots = PlotKind::ALL
            .iter()
            .map(|&kind| Plot {
                kind,
                path: kind.file_name().into(),
            })
            .collect();
        d.files = vec![
            FileLink {
                label: "DXF: developed surface and end view".into(),
                path: "cam.dxf".into(),
            },
            FileLink {
                label: "STL: the cam ring".into(),
                path: "cam.stl".into(),
            },
            FileLink {
                label: "machining table".into(),
                path: "machining table.csv".into(),
            },
        ];
        d.notes = vec!["The motor figures are assumed, not from a datasheet.".into()];
        d
    }

    fn clean(md: &str) {
        assert!(!md.contains("NaN") && !md.contains("inf"), "{md}");
        assert!(!md.contains("\n\n\n"), "triple newline");
        assert!(!md.ends_with("\n\n"), "trailing blank line");
    }

    #[test]
    fn report_filled_has_every_section_and_link() {
        let d = filled();
        let md = render(&d);
        clean(&md);
        for h in [
            "# OSCAR single-jump cam — camforge design report",
            "## Design",
            "## Duty fractions (exact)",
            "## Geometry (exact)",
            "## Thrust",
            "### Ideal, friction-limited (exact)",
            "### Smoothed force reversal f(λ)",
            "### Viscoelastic wall (simulated)",
            "## Torque and motor",
            "### Follower separation (exact)",
            "### Motor",
            "## Design space",
            "## Verification",
            "## Files",
            "## Caveats",
        ] {
            assert!(md.contains(h), "missing {h:?}\n{md}");
        }
        for kind in PlotKind::ALL {
            let img = format!("![{}]({})", kind.alt(), kind.file_name());
            assert!(md.contains(&img), "missing {img}");
        }
        assert!(md.contains("[cam.dxf](cam.dxf)") && md.contains("[cam.stl](cam.stl)"));
        assert!(md.contains("[machining table.csv](<machining table.csv>)"));
        // verification: one pass, one fail, the verdict names the failure
        assert!(md.contains("| ✓ |") && md.contains("| ✗ |"));
        assert!(md.contains("≤ 70.00 °"));
        assert!(md.contains("**Verdict: ✗ 1 of 2 limits fail: peak motor torque.**"));
        // the failed run is marked and shows no number
        assert!(md.contains("did not converge (runaway)"));
        assert!(md.contains("**The `paper` run did not converge**"));
        assert!(!md.contains("987"), "a non-converged figure leaked");
        assert!(md.contains("1.0819"));
        // exact vs sampled
        assert!(md.contains("exact (work per revolution / 2π)") && md.contains("| sampled |"));
        assert!(md.contains("6.10") && md.contains("-529.00 … 489.00"));
        // caveats
        assert!(md.contains("3 sharp corners (radius 0)"));
        assert!(md.contains("One is a crest"));
        assert!(md.contains("it stalls, short by 389.00 mN·m"));
        assert!(md.contains("Limit not met: peak motor torque is 489.0 mN·m"));
        assert!(md.contains("assumed, not from a datasheet"));
        // binding limits with their gains
        assert!(md.contains("| max_fall_angle_deg | 0.002100 per ° | dual |"));
        assert!(md.contains("| max_motor_torque_mnm | not measured | finite-difference |"));
        assert!(md.contains("the objective `asymmetry`"));
    }

    #[test]
    fn check_relation_and_unit_from_the_limit_key() {
        let c = |k: &str| Check::from_limit_key(k, 1.0, 2.0, true);
        assert_eq!(c("max_fall_angle_deg").relation, Relation::AtMost);
        assert_eq!(c("max_fall_angle_deg").unit, "°");
        assert_eq!(c("min_blend_mm").relation, Relation::AtLeast);
        assert_eq!(c("min_blend_mm").unit, "mm");
        assert_eq!(c("preload_min_n").relation, Relation::AtLeast);
        assert_eq!(c("preload_max_n").relation, Relation::AtMost);
        assert_eq!(c("preload_max_n").unit, "N");
        assert_eq!(c("stroke_mm").relation, Relation::Equal);
        assert_eq!(c("max_motor_torque_mnm").unit, "mN·m");
        assert_eq!(c("max_ripple_cv").unit, "");
        assert_eq!(c("min_dwell_fraction").unit, "");
        let bad = Check::from_limit_key("law builds (fillet too large)", 0.0, 0.0, false);
        assert_eq!(bad.relation, Relation::Condition);
        let mut d = minimal();
        d.verification = Some(Verification {
            checks: vec![bad],
            ..Verification::default()
        });
        let md = render(&d);
        assert!(
            md.contains("| law builds (fillet too large) | — | — | ✗ |"),
            "{md}"
        );
        assert!(md.contains("Limit not met: law builds (fillet too large)."));
    }

    #[test]
    fn report_without_optional_parts_omits_them() {
        let mut d = minimal();
        d.analysis.law.sharp_corners = 0;
        d.analysis.law.sharp_crest_corners = 0;
        let md = render(&d);
        clean(&md);
        for h in [
            "## Design",
            "## Duty fractions (exact)",
            "## Geometry (exact)",
            "### Ideal, friction-limited (exact)",
        ] {
            assert!(md.contains(h), "missing {h:?}");
        }
        for absent in [
            "Smoothed",
            "Viscoelastic",
            "## Torque",
            "Separation",
            "### Motor",
            "## Design space",
            "## Verification",
            "## Files",
            "## Caveats",
            "![",
            "✓",
            "✗",
        ] {
            assert!(!md.contains(absent), "unexpected {absent:?}\n{md}");
        }
        assert!(md.contains("**Verification: not verified: no limits were checked"));
    }

    #[test]
    fn report_verdicts_and_escaping() {
        let mut d = minimal();
        d.analysis.name = "cam | test".into();
        d.verification = Some(Verification::default());
        assert_eq!(d.verdict(), "no limits were set: nothing to verify");
        d.verification = Some(Verification {
            checks: vec![Check {
                limit: "stroke".into(),
                value: 10.0,
                bound: 10.0,
                relation: Relation::Equal,
                unit: "mm".into(),
                ok: true,
            }],
            ..Verification::default()
        });
        assert_eq!(d.verdict(), "✓ the one limit holds");
        d.analysis.law.nominal_stroke_mm = Some(10.2);
        d.analysis.geometry.min_convex_radius_mm = None;
        let md = render(&d);
        clean(&md);
        assert!(md.starts_with("# cam | test — camforge design report\n"));
        assert!(md.contains("| stroke (exact) | 10.0000 (nominal 10.2000) | mm |"));
        assert!(md.contains("not the nominal 10.2000 mm"));
        assert!(md.contains("| crest (convex) | none | 0 (sharp corner) |"));
        assert!(md.contains("| stroke | 10.00 mm | = 10.00 mm | ✓ |"));
        // a table cell with a pipe is escaped
        d.files = vec![FileLink {
            label: "a | b".into(),
            path: "x.csv".into(),
        }];
        assert!(render(&d).contains("| a \\| b | [x.csv](x.csv) |"));
        // non-finite numbers render as a dash
        d.analysis.ideal.std_n = f64::NAN;
        d.analysis.ideal.mean_n = f64::INFINITY;
        clean(&render(&d));
    }

    #[test]
    fn report_from_the_commands_reports() {
        let path = std::path::Path::new("examples/oscar-torque.toml");
        let design = crate::spec::load(path).unwrap();
        let a = analyze::report(&design, path);
        // the facts the report needs beyond the figures: the filleted law's nominal stroke
        // and its sharp crests (none: every corner is filleted)
        assert_eq!(a.sliders, 12);
        assert_eq!(a.law.nominal_stroke_mm, Some(10.0));
        assert!(a.law.stroke_mm < 10.0);
        assert_eq!(a.law.sharp_crest_corners, design.law.radii().sharp_convex);
        assert_eq!(a.law.sharp_crest_corners, 0);
        let mut d = ReportData {
            analysis: a,
            ..ReportData::default()
        };
        let md = render(&d);
        clean(&md);
        assert!(md.contains("| inner 9.000 mm | 11.006 | 64.328 |"), "{md}");
        assert!(md.contains("| outer 11.000 mm |"));
        assert!(md.contains("(nominal 10.0000)") && md.contains("not the nominal 10.0000 mm"));
        assert!(!md.contains("## Torque"));
        let (t, _) = crate::torque_cmd::analyse(&design, path, None, 720, false).unwrap();
        d.torque = Some(t);
        let md = render(&d);
        clean(&md);
        assert!(md.contains("## Torque and motor") && md.contains("### Motor"));
        assert!(md.contains("### Follower separation (exact)"));
        assert!(md.contains("At 10.00 rpm, 720 samples per revolution."));
        assert!(md.contains("| rocking moment amplitude |"));
        // a sharp law: its crest corner is counted for the caveats
        let path = std::path::Path::new("examples/oscar-k1.toml");
        let design = crate::spec::load(path).unwrap();
        let a = analyze::report(&design, path);
        assert_eq!((a.law.sharp_corners, a.law.sharp_crest_corners), (3, 1));
        assert_eq!(a.law.nominal_stroke_mm, Some(a.law.stroke_mm));
    }

    #[test]
    fn report_verification_from_the_optimiser() {
        let path = std::path::Path::new("examples/oscar-optimize.toml");
        let (_, problem) = crate::optimize_cmd::load(path).unwrap();
        let result = crate::optimize_cmd::solve(path, &problem).unwrap();
        let r = crate::optimize_cmd::report(&problem, &result);
        let v = Verification::from_optimize(&r);
        assert_eq!(v.checks.len(), r.checks.len());
        assert_eq!(v.passed(), r.verified);
        let mut d = minimal();
        d.verification = Some(v);
        let md = render(&d);
        clean(&md);
        assert!(
            md.contains("| max_fall_angle_deg | 80.00 ° | ≤ 80.00 ° | ✓ |"),
            "{md}"
        );
        assert!(md.contains("| stroke_mm | 10.00 mm | = 10.00 mm | ✓ |"));
        assert!(md.contains("binding limit"));
    }
}
