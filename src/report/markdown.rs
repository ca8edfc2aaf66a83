//! The Markdown of `report.md`: the sections, their tables and links.

use std::fmt::Write as _;

use super::{Check, Plot, PlotKind, Relation, ReportData};
use crate::format::{fixed as fx, fixed_or_dash as opt, plural, significant as sig};
use crate::json::TorqueReport;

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
    chosen_section(&mut md, d);
    law_section(&mut md, d);
    duty_section(&mut md, d);
    geometry_section(&mut md, d);
    thrust_section(&mut md, d);
    torque_section(&mut md, d);
    contact_section(&mut md, d);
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
            "mean motor torque {} mN·m, peak {} mN·m (exact)",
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
    let k = &d.analysis.kinematics;
    let peaks = match (
        k.max_acceleration_m_s2,
        k.max_jerk_m_s3,
        k.acceleration_sup_m_s2,
    ) {
        (Some(a), Some(j), _) => format!(
            "The acceleration is continuous: its peak is {} m/s² and the jerk's {} m/s³ (exact) at {} rpm.",
            sig(a),
            sig(j),
            sig(k.speed_rpm)
        ),
        (_, _, Some(s)) => format!(
            "The acceleration steps (lines meeting arcs) up to {} m/s² at {} rpm (exact); the jerk is impulsive there.",
            sig(s),
            sig(k.speed_rpm)
        ),
        _ => "The acceleration is impulsive at the sharp corners.".to_string(),
    };
    let rocking = k.rocking_moment_nm.map_or(String::new(), |m| {
        format!(
            " The sliders' inertial forces rock the capsule with a moment of amplitude {} mN·m (exact, at {}°).",
            sig(m * 1e3),
            sig(k.rocking_moment_at_deg)
        )
    });
    if k.speed_rpm > 0.0 {
        md.line(&format!("{peaks}{rocking}"));
    }
}

/// What the optimiser chose beyond the law, against what the spec said.
fn chosen_section(md: &mut Md, d: &ReportData) {
    if d.chosen.is_empty() {
        return;
    }
    md.heading(3, "Chosen by the optimiser");
    let rows: Vec<Vec<String>> = d
        .chosen
        .iter()
        .map(|c| vec![c.quantity.clone(), c.value.clone(), c.spec.clone()])
        .collect();
    md.table(&["quantity", "chosen", "the spec"], &rows);
}

/// The law: its corners, fillets and pieces, the spans and the steepest slopes.
fn law_section(md: &mut Md, d: &ReportData) {
    let Some(l) = &d.law_table else {
        return;
    };
    md.heading(2, "Law");
    md.line(&format!(
        "Corners of the sharp polyline (the fillets round them), and the piece from each corner \
         to the next (the last closing to 360°); slope angles at the inner contact radius r_in = \
         {} mm.",
        fx(l.inner_radius_mm, 3)
    ));
    let rows: Vec<Vec<String>> = l
        .corners
        .iter()
        .enumerate()
        .map(|(i, c)| {
            vec![
                i.to_string(),
                fx(c.theta_deg, 4),
                fx(c.h_mm, 4),
                if c.fillet_mm == 0.0 {
                    "0 (sharp)".into()
                } else {
                    fx(c.fillet_mm, 4)
                },
                format!("{} {}", c.motion, c.law),
                fx(c.span_deg, 3),
                if c.motion == "dwell" {
                    "0".into()
                } else {
                    fx(c.steepest_deg, 3)
                },
            ]
        })
        .collect();
    md.table(
        &[
            "corner",
            "θ (°)",
            "h (mm)",
            "fillet (mm)",
            "piece to the next corner",
            "span (°)",
            "steepest slope (°)",
        ],
        &rows,
    );
    md.table(
        &["quantity", "value", "unit"],
        &[
            row(&[
                "rise span per revolution (exact)",
                &fx(l.rise_span_deg, 3),
                "°",
            ]),
            row(&[
                "fall span per revolution (exact)",
                &fx(l.fall_span_deg, 3),
                "°",
            ]),
            row(&[
                "dwell per revolution (exact)",
                &fx(l.dwell_span_deg, 3),
                "°",
            ]),
            row(&[
                "steepest fall at r_in (exact)",
                &fx(l.steepest_fall_deg, 3),
                "°",
            ]),
            row(&[
                "steepest rise at r_in (exact)",
                &fx(l.steepest_rise_deg, 3),
                "°",
            ]),
        ],
    );
    if !l.rounding.is_empty() {
        md.line(&format!("Rounding: {}.", l.rounding.trim_end_matches('.')));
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
             Each run is checked at twice its steps per revolution; where the two disagree the \
             steps are doubled until two successive runs agree (the step change is the last \
             difference, the steps those of the finest run). A run that does not settle reports \
             none.",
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
                    v.step_change_n
                        .map_or("—".into(), |x| crate::format::sig_digits(x, 2)),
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
                "step change (N)",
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

/// The contact stress: its text (from the torque report's `contact`) and the plot.
fn contact_section(md: &mut Md, d: &ReportData) {
    let text = d.contact_text();
    let plot = d.plot(PlotKind::ContactStress);
    if text.is_none() && plot.is_none() {
        return;
    }
    md.heading(2, "Contact stress");
    if let Some((intro, rows)) = text {
        md.line(&intro);
        md.table(&["figure", "value"], &rows);
    }
    if let Some(p) = plot {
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
        "At {} rpm; the extremes and integrals are exact (between the breakpoints of every \
         slider's law, with a proven error bound), the plotted series has {} samples per revolution.",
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
            "peak drive torque",
            &format!("{} at θ = {}°", mnm(t.max_nm), fx(t.max_at_deg, 2)),
            "mN·m",
            "exact",
        ]),
        row(&[
            "least torque (negative: the springs drive the cam, through the gearhead)",
            &format!("{} at θ = {}°", mnm(t.min_nm), fx(t.min_at_deg, 2)),
            "mN·m",
            "exact",
        ]),
        row(&["rms", &mnm(t.rms_nm), "mN·m", "exact"]),
        row(&[
            "peak without the springs' assist",
            &format!(
                "{} at θ = {}°",
                mnm(t.peak_without_assist_nm),
                fx(t.peak_without_assist_at_deg, 2)
            ),
            "mN·m",
            "exact",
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
            &r.rocking
                .amplitude_nm
                .map_or("impulsive (sharp corners)".to_string(), |m| sig(m * 1e3)),
            "mN·m",
            "exact",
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
                    format!(
                        "{} mN·m against a peak drive of {} mN·m",
                        fx(m.available_at_speed_nm * 1e3, 2),
                        fx(r.torque.max_nm * 1e3, 2)
                    ),
                ],
                vec![
                    "brake torque (the springs driving the cam)".into(),
                    match m.gearhead_limit_nm {
                        Some(l) => format!(
                            "{} mN·m against the gearhead's {} mN·m",
                            fx(m.brake_nm * 1e3, 2),
                            fx(l * 1e3, 2)
                        ),
                        None => {
                            format!("{} mN·m (no gearhead limit given)", fx(m.brake_nm * 1e3, 2))
                        }
                    },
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

/// A checked figure: four significant digits, and `0` below the resolution its unit is known
/// to (0.001°, 0.0001 mm, 0.01 mN·m, 0.0001 N, 10⁻⁶ for a fraction), so a vanished dwell of
/// 1.6 × 10⁻⁸ reads 0.
pub(crate) fn check_figure(v: f64, unit: &str) -> String {
    let resolution = match unit {
        "°" => 1e-3,
        "mm" => 1e-4,
        "mN·m" => 1e-2,
        "N" => 1e-4,
        _ => 1e-6,
    };
    if v.abs() < resolution {
        "0".into()
    } else {
        sig(v)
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
    if !v.optimality.is_empty() {
        md.line(&format!(
            "Optimality: {}.",
            v.optimality.trim_end_matches('.')
        ));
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
                        format!("{}{unit}", check_figure(c.value, &c.unit)),
                        format!(
                            "{} {}{unit}",
                            c.relation.symbol(),
                            check_figure(c.bound, &c.unit)
                        ),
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
    if d.files.is_empty() && d.plots.is_empty() && d.file_notes.is_empty() {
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
        md.blank();
    }
    if let Some(frame) = &d.frame {
        md.line(&format!("Frame of the DXF, STL, STEP and G-code: {frame}"));
        md.blank();
    }
    if let Some(dev) = d.fit_deviation {
        md.line(&format!(
            "Smooth motion-law pieces: the DXF and the machining path draw arc splines (tangent-continuous lines and arcs) within {} of the exact curves (`fit_deviation_mm`, certified); the STL and everything else use the exact law.",
            crate::format::length_mm(dev * 1e3)
        ));
        md.blank();
    }
    for n in &d.file_notes {
        md.line(&format!("- {}", n.replace('\n', " ")));
    }
}

// ---------------------------------------------------------------------------------------
// the verification from the optimiser's report
