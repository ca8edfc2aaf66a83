//! The terminal text of each command (the `--json` output is the report itself).

use camforge::format::{clean, to_resolution};
use camforge::json::*;
use camforge::spec::Design;
use capsule::stickslip::{SteadyState, WallModel};

fn radius_text(r: Option<f64>, sharp: usize) -> String {
    match r {
        None => "none".into(),
        Some(0.0) => format!(
            "0 mm ({sharp} sharp corner{})",
            if sharp == 1 { "" } else { "s" }
        ),
        Some(v) => format!("{v:.4} mm"),
    }
}

/// Human-readable report.
/// `camforge analyze`.
pub fn analyze(r: &AnalysisReport, d: &Design) -> String {
    let radii = d.law.radii();
    let mut o = String::new();
    o += &format!("camforge analyze: {} ({})\n\n", r.name, r.spec);
    let jumps = r.law.jumps.map_or(String::new(), |k| format!(", k = {k}"));
    o += &format!(
        "law        {}{jumps}, stroke {:.4} mm, mean lift {:.4} mm, r_p {:.3} mm, {} segments, {} sharp corners\n",
        r.law.family,
        r.law.stroke_mm,
        r.law.mean_lift_mm,
        r.law.pitch_radius_mm,
        r.law.segments,
        r.law.sharp_corners
    );
    if let Some(nominal) = r.law.nominal_stroke_mm
        && (r.law.stroke_mm - nominal).abs() > 1e-9
    {
        o += &format!(
            "note       the fillets cut the corners: the stroke is {:.4} mm, not the {:.4} mm of the sharp polyline\n",
            r.law.stroke_mm, nominal
        );
    }
    o += &format!("sliders    {}\n\n", r.sliders);
    o += "duty       retract    advance    dwell      asymmetry\n";
    o += &format!(
        "           {:<10.6} {:<10.6} {:<10.6} {:.6}\n\n",
        r.duty.retract, r.duty.advance, r.duty.dwell, r.duty.asymmetry
    );
    o += "slope angle (deg)   radius (mm)   steepest rise   steepest fall\n";
    for (label, s) in ["inner", "pitch", "outer"]
        .iter()
        .zip(&r.geometry.slope_angles)
    {
        o += &format!(
            "  {label:<17} {:<13.3} {:<15.3} {:.3}\n",
            s.radius_mm, s.max_rise_angle_deg, s.max_fall_angle_deg
        );
    }
    o += "\nradii of the law (developed plane at r_p)\n";
    o += &format!(
        "  smallest crest    {}\n",
        radius_text(r.geometry.min_convex_radius_mm, radii.sharp_convex)
    );
    o += &format!(
        "  smallest valley   {}\n",
        radius_text(r.geometry.min_concave_radius_mm, radii.sharp_concave)
    );
    if d.tip_radius > 0.0 {
        let sr = d.surface.radii();
        o += &format!(
            "cam surface for a tip of radius {:.4} mm\n",
            r.surface.tip_radius_mm
        );
        o += &format!(
            "  smallest crest    {}\n",
            radius_text(r.surface.min_convex_radius_mm, sr.sharp_convex)
        );
        o += &format!(
            "  smallest valley   {}\n",
            radius_text(r.surface.min_concave_radius_mm, sr.sharp_concave)
        );
    }
    o += &format!(
        "\nideal thrust (friction-limited)\n  mean {:.4} N = {} × ({} N × {:.6} − {} N)\n",
        r.ideal.mean_n, r.sliders, d.friction_limit, r.duty.asymmetry, d.loss
    );
    let i = &r.ideal;
    if let Some(nm) = i.mean_normalized {
        o += &format!("  normalised mean thrust / (n mu_k N) = {nm:.6}\n");
    }
    o += &format!(
        "  std {:.4} N, ripple cv {}, range {:.4}..{:.4} N (peak-to-peak {:.4} N), {} peaks per revolution\n",
        i.std_n,
        i.ripple_cv.map_or("n/a".to_string(), |c| format!("{c:.4}")),
        i.min_n,
        i.max_n,
        i.peak_to_peak_n,
        i.peaks_per_rev
    );
    o += &format!(
        "  sliders retracting {}..{}, advancing {}..{}\n",
        i.retracting_min, i.retracting_max, i.advancing_min, i.advancing_max
    );
    if let Some(sm) = &i.smoothed {
        o += &format!(
            "  smoothed reversal f(λ = {}): mean {:.4} N, std {:.4} N, peak-to-peak {:.4} N\n",
            sm.lambda, sm.mean_n, sm.std_n, sm.peak_to_peak_n
        );
    }
    o + &kinematics_text(&r.kinematics)
}

/// The kinematics lines of `analyze`.
fn kinematics_text(k: &camforge::json::analysis::KinematicsReport) -> String {
    let mut o = format!("\nslider kinematics at {} rpm\n", clean(k.speed_rpm));
    o += &match (k.max_acceleration_m_s2, k.acceleration_sup_m_s2) {
        (Some(a), _) => format!("  peak acceleration {a:.6} m/s² (continuous)\n"),
        (None, Some(s)) => format!(
            "  acceleration steps (lines meeting arcs): up to {s:.6} m/s², impulsive jerk\n"
        ),
        (None, None) => "  acceleration impulsive at the sharp corners\n".to_string(),
    };
    if let Some(j) = k.max_jerk_m_s3 {
        o += &format!("  peak jerk {j:.6} m/s³\n");
    }
    o += &match k.rocking_moment_nm {
        Some(m) => format!(
            "  rocking moment amplitude {:.6} mN·m (exact, at {:.3}°)\n",
            m * 1e3,
            k.rocking_moment_at_deg
        ),
        None => "  rocking moment impulsive at the sharp corners\n".to_string(),
    };
    o
}

/// `camforge optimize`.
pub fn optimize(r: &OptimizeReport, d: &Design) -> String {
    let mut o = format!(
        "camforge optimize: {} — objective {}\n\n",
        d.name, r.objective
    );
    o += "k    status               value        asymmetry   bound        evaluations  search\n";
    for j in &r.per_jumps {
        let bound = j.upper_bound.or(j.lower_bound);
        o += &format!(
            "{:<4} {:<20} {:<12} {:<11} {:<12} {:<12} {}\n",
            j.jumps,
            j.status,
            j.value.map_or("—".into(), |v| format!("{v:.6}")),
            j.asymmetry.map_or("—".into(), |v| format!("{v:.6}")),
            bound.map_or("—".into(), |v| format!("{v:.6}")),
            j.evaluations,
            if j.refinements == 0 {
                "none (proven infeasible)".to_string()
            } else {
                format!("{} starts, {} refinements", j.starts, j.refinements)
            }
        );
        if let Some(m) = &j.message {
            o += &format!("     {m}\n");
        }
    }
    if let (Some(k), Some(law)) = (r.jumps, &r.law) {
        o += &format!(
            "\nbest: k = {k}, value {:.6}, preload {:.4} N\n",
            r.value.unwrap_or(f64::NAN),
            r.preload_n.unwrap_or(0.0)
        );
        o += &match (r.upper_bound.or(r.lower_bound), r.gap) {
            (Some(b), Some(g)) => format!(
                "proven bound: {} {b:.6} over every law of the family (gap {}): {}\n",
                if r.upper_bound.is_some() {
                    "at most"
                } else {
                    "at least"
                },
                camforge::format::sig_digits(g.max(0.0), 2),
                r.bound_note
            ),
            _ => format!("proven bound: none ({})\n", r.bound_note),
        };
        o += "corners (θ deg, h mm, fillet mm):\n";
        for (p, b) in law.points.iter().zip(&law.blends_mm) {
            o += &format!("  {:>12.6} {:>10.6} {:>9.6}\n", p[0], p[1], b);
        }
        if law.laws.iter().any(|l| *l != "line") {
            o += &format!("piece laws (corner i to i + 1): {}\n", law.laws.join(", "));
        }
        if !r.binding.is_empty() {
            o += "binding limits (d objective / d limit, per unit of the key: + where raising the limit helps, − where it costs):\n";
            for b in &r.binding {
                o += &format!(
                    "  {:<26} {} ({})\n",
                    b.limit,
                    b.gain_per_unit
                        .map_or("not measured".into(), |g| format!("{g:+.6}")),
                    b.source
                );
            }
        }
        o += &format!(
            "verification ({}):\n",
            if r.verified {
                "every limit holds"
            } else {
                "FAILED"
            }
        );
        for c in &r.checks {
            o += &format!(
                "  {} {:<26} {} vs {} (tolerance {})\n",
                if c.ok { "ok  " } else { "FAIL" },
                c.limit,
                camforge::format::fixed(c.value, 6),
                camforge::format::fixed(c.bound, 6),
                camforge::format::sig_digits(c.tolerance, 2)
            );
        }
    }
    o
}

/// `camforge torque`.
pub fn torque(r: &TorqueReport) -> String {
    let mn = |v: f64| format!("{:.2} mN·m", v * 1e3);
    let t = &r.torque;
    let mut o = format!(
        "camforge torque: {} at {} rpm ({} samples)\n\n",
        r.name,
        clean(r.rpm),
        r.samples
    );
    o += &format!(
        "motor torque at the cam    mean {} (exact: work per revolution / 2π)\n",
        mn(t.mean_nm)
    );
    o += &format!(
        "                           min {} at θ = {:.3}°, max {} at θ = {:.3}°, rms {} (exact)\n",
        mn(t.min_nm),
        t.min_at_deg,
        mn(t.max_nm),
        t.max_at_deg,
        mn(t.rms_nm)
    );
    o += &format!(
        "peak drive torque          {} with the springs' assist, {} without it\n",
        mn(t.max_nm),
        mn(t.peak_without_assist_nm)
    );
    o += &format!(
        "assist energy              {:.4} J per revolution returned by the falling sliders (motor work {:.4} J)\n",
        t.assist_energy_j, t.work_per_rev_j
    );
    if r.sharp_corners > 0 {
        o += &format!(
            "note                       {} sharp corners: their impulses are outside the rigid model and not in the torque\n",
            r.sharp_corners
        );
    }
    let s = &r.separation;
    o += &format!(
        "\nfollower contact           smallest margin {:.4} N at θ = {:.3}°\n",
        s.min_margin_n, s.at_deg
    );
    o += &format!(
        "                           highest safe speed {} ({})\n",
        s.max_safe_rpm.map_or("unlimited".to_string(), |v| format!(
            "{} rpm",
            to_resolution(v, 0.1)
        )),
        s.reason
    );
    if let Some(m) = &r.motor {
        o += "\nmotor\n";
        match m.operating_rpm {
            Some(v) => {
                o += &format!(
                    "  covers the peak demand up to {v:.2} rpm (demand {}, available {})\n",
                    mn(m.peak_demand_nm),
                    mn(m.available_nm)
                )
            }
            None => {
                o += &format!(
                    "  STALLS on the peak demand: short by {} at standstill\n",
                    mn(m.deficit_nm)
                )
            }
        }
        match m.operating_rpm_mean {
            Some(v) => {
                o += &format!(
                    "  covers the mean demand up to {v:.2} rpm (with inertia smoothing the ripple)\n"
                )
            }
            None => o += "  stalls even on the mean demand\n",
        }
        o += &format!(
            "  available at {} rpm: {} against a peak drive of {}\n",
            clean(r.rpm),
            mn(m.available_at_speed_nm),
            mn(r.torque.max_nm)
        );
        o += &format!(
            "  brake torque (the springs driving the cam): {}{}\n",
            mn(m.brake_nm),
            m.gearhead_limit_nm.map_or(String::new(), |l| format!(
                " against the gearhead's {}",
                mn(l)
            ))
        );
    }
    o += &match r.rocking.amplitude_nm {
        Some(m) => format!(
            "\nrocking moment amplitude   {:.4} mN·m at {:.3}° (inertial forces of the sliders, exact)\n",
            m * 1e3,
            r.rocking.at_deg
        ),
        None => "\nrocking moment             impulsive at the sharp corners\n".to_string(),
    };
    o
}

/// Why a run did not settle, in words.
fn why_not_converged(r: &SimulateReport) -> String {
    let n = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4} N"));
    let revs = |k: usize| if k == 1 { "revolution" } else { "revolutions" };
    let mut o = format!(
        "NOT CONVERGED ({}) after {} {}: no mean is reported. ",
        r.status,
        r.revolutions,
        revs(r.revolutions)
    );
    o += &match r.status {
        SteadyState::Runaway => format!(
            "A slider's wall force reached {}, beyond the {} that friction and one step's \
             jump can account for.",
            n(r.peak_force_n),
            n(r.runaway_bound_n)
        ),
        SteadyState::MaxRevolutions => format!(
            "The cycle mean still changed by {} in the last revolution.",
            r.last_change_n.map_or("—".to_string(), |v| format!(
                "{} N",
                camforge::format::sig_digits(v, 2)
            ))
        ),
        SteadyState::NonFinite => "A force became NaN or infinite.".to_string(),
        SteadyState::StepSensitive => {
            "The check run at twice the steps per revolution gave another mean \
             or did not settle: the result is an artefact of the step."
                .to_string()
        }
        SteadyState::StepCapReached => format!(
            "Refinement doubled the steps per revolution up to {} (the cap on sliders × \
             steps) and the last two runs still disagreed by {}: the result depends on the step.",
            r.steps_per_rev,
            r.step_change_n.map_or("—".to_string(), |v| format!(
                "{} N",
                camforge::format::sig_digits(v, 2)
            ))
        ),
        SteadyState::Converged => String::new(),
    };
    if r.model == WallModel::Paper {
        o += " The paper's Algorithm 1 drags the wall with its stick steps at higher speeds and \
               when mu_k N is small beside mu_s N; try --model kv-coulomb.";
    }
    o + "\n"
}

/// `camforge simulate`.
pub fn simulate(r: &SimulateReport) -> String {
    let n = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4} N"));
    let mut o = format!(
        "camforge simulate: {} — model {}, {} rpm, {} steps per revolution\n\n",
        r.name,
        r.model,
        clean(r.rpm),
        r.steps_per_rev
    );
    if r.converged {
        o += &format!("steady state after {} revolutions\n", r.revolutions);
    } else {
        o += &why_not_converged(r);
    }
    o += &format!("capsule thrust Σ F_wall      {}\n", n(r.mean_thrust_n));
    o += &format!(
        "wall traction                {}\n",
        n(r.mean_wall_traction_n)
    );
    o += &format!(
        "Σ F_slider                   {}\n",
        n(r.mean_slider_force_n)
    );
    o += &format!("Σ k x_wall                   {}\n", n(r.mean_elastic_n));
    o += &format!(
        "ripple                       cv {}, half peak-to-peak {}\n",
        r.ripple_cv.map_or("—".into(), |v| format!("{v:.4}")),
        n(r.ripple_half_p2p_n)
    );
    o += &format!(
        "slip fraction                {}\n",
        r.slip_fraction.map_or("—".into(), |v| format!("{v:.4}"))
    );
    o += &format!("ideal (friction-limited)     {:.4} N\n", r.ideal_mean_n);
    o
}

/// `camforge locomote`.
pub fn locomote(r: &camforge::json::LocomoteReport) -> String {
    let f = |v: Option<f64>, unit: &str, digits: usize| {
        v.map_or("—".to_string(), |v| format!("{v:.digits$} {unit}"))
    };
    let mut o = format!(
        "camforge locomote: {} — {} rpm, load {:.4} N (+ {:.4} N per mm/s), capsule {} g\n\n\
         kinematic                    {:.4} mm/s, {:.4} mm per revolution\n",
        r.name,
        r.rpm,
        r.load_n,
        r.viscous_n_per_mm_s,
        r.mass_g,
        r.kinematic_speed_mm_s,
        r.kinematic_mm_per_rev
    );
    for (name, m) in [
        ("kv-coulomb", &r.models.kv_coulomb),
        ("paper", &r.models.paper),
    ] {
        o += &format!(
            "\n{name}: {} after {} revolutions at {} steps\n",
            m.status, m.revolutions, m.steps_per_rev
        );
        o += &format!(
            "  speed                      {}, {} ({} of kinematic)\n",
            f(m.speed_mm_s, "mm/s", 4),
            f(m.mm_per_rev, "mm per revolution", 4),
            m.speed_ratio.map_or("—".into(), |v| format!("{v:.4}"))
        );
        o += &format!(
            "  slip fraction              {}\n",
            m.slip_fraction.map_or("—".into(), |v| format!("{v:.4}"))
        );
        o += &format!(
            "  stall load                 {} (± {:.4} N); clamped thrust {}\n",
            f(m.stall_load_n, "N", 4),
            m.stall_tolerance_n,
            f(m.clamped_thrust_n, "N", 4)
        );
        o += &format!(
            "  power                      {}; efficiency {}\n",
            f(m.power_mw, "mW", 4),
            m.efficiency.map_or("—".into(), |v| format!("{v:.4}"))
        );
        o += &format!(
            "  {:.0} mm in                 {}\n",
            r.length_mm,
            f(m.traverse_time_min, "min", 2)
        );
        for p in &m.curve {
            o += &format!(
                "    load {:.4} N → {}\n",
                p.load_n,
                f(p.speed_mm_s, "mm/s", 4)
            );
        }
        if let Some(t) = &m.target {
            o += &format!(
                "  target speed needs         {} ({}); the motor gives up to {}\n",
                f(t.rpm, "rpm", 3),
                f(t.speed_mm_s, "mm/s", 4),
                f(t.motor_max_rpm, "rpm", 3)
            );
        }
    }
    o
}

/// `camforge fit-tissue`.
pub fn fit(r: &FitReport) -> String {
    format!(
        "camforge fit-tissue: {} ({} samples, dt {} s)\n\n\
         [wall]                       # fitted; paste into a spec\n\
         stiffness_n_per_m = {:.4}    # ± {:.4}\n\
         damping_n_s_per_m = {:.4}    # ± {:.4}\n\
         friction_limit_n = {:.5}\n\
         static_limit_n = {:.5}\n\
         tau_retract_s = {:.5}\n\
         tau_advance_s = {:.5}\n\n\
         re-simulated with the paper's model: RMSE {:.5} N, NRMSE {:.2} % of the force range ({} stick and {} slip samples used)\n",
        r.recording,
        r.samples,
        r.dt_s,
        r.stiffness_n_per_m,
        r.stiffness_se_n_per_m,
        r.damping_n_s_per_m,
        r.damping_se_n_s_per_m,
        r.friction_limit_n,
        r.static_limit_n,
        r.tau_retract_s,
        r.tau_advance_s,
        r.rmse_n,
        r.nrmse_percent,
        r.stick_samples,
        r.slip_samples
    )
}

/// `camforge design` and `camforge export`: the files written and the verdict.
pub fn design(s: &DesignSummary) -> String {
    let mut text = format!("camforge {}: wrote {}\n", s.command, s.out);
    for f in &s.files {
        text += &format!("  {:<16} {:>9} bytes\n", f.name, f.bytes);
    }
    text += &format!("\n{}\n", s.verdict);
    for c in &s.caveats {
        text += &format!("{c}\n");
    }
    if !s.file_notes.is_empty() {
        text += "\nFiles:\n";
        for n in &s.file_notes {
            text += &format!("  {n}\n");
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_convergence_is_explained() {
        let r = SimulateReport {
            model: WallModel::Paper,
            status: SteadyState::Runaway,
            revolutions: 1,
            peak_force_n: Some(0.8578),
            runaway_bound_n: Some(0.8076),
            ..SimulateReport::default()
        };
        let text = why_not_converged(&r);
        assert!(
            text.starts_with("NOT CONVERGED (runaway) after 1 revolution: "),
            "{text}"
        );
        assert!(
            text.contains("reached 0.8578 N, beyond the 0.8076 N"),
            "{text}"
        );
        assert!(text.contains("try --model kv-coulomb"));
        let r = SimulateReport {
            model: WallModel::KvCoulomb,
            status: SteadyState::MaxRevolutions,
            revolutions: 200,
            last_change_n: Some(2e-5),
            ..SimulateReport::default()
        };
        let text = why_not_converged(&r);
        assert!(text.contains("after 200 revolutions"), "{text}");
        assert!(text.contains("still changed by 2.0 × 10⁻⁵ N"), "{text}");
        assert!(!text.contains("kv-coulomb;"));
    }
}
