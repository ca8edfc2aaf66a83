//! `design` (the main job) and `export`: optimise when the spec asks, analyse, export DXF,
//! STL, STEP, the machining table and its G-code, plot, and write the report — all in memory; then
//! [`write_design`] writes them into a fresh directory that appears only when all is written.

use std::path::Path;

use camdesign::{DriveModel, Motion, SliderLoads};
use capsule::IdealThrust;
use capsule::stickslip::{TargetSign, WallModel};
use export::files::{CamFiles, FileSettings, FilesError};
use export::{CamBody, ExportError, gcode, step, toolpath};

use crate::format::{length_mm, to_resolution};
use crate::json::{DesignSummary, WrittenFile};
use crate::keys::{self, SpecKey};
use crate::output::{self, OutputFile};
use crate::pipeline::torque::TorqueOptions;
use crate::pipeline::{analyze, optimize, simulate, torque};
use crate::plots::{self, Trace};
use crate::report::{FileLink, Plot, PlotKind, ReportData, Verification};
use crate::spec::{Design, ExportSettings, LawKind, Spec};

/// Everything `design` or `export` writes, in memory, with the report's data.
#[derive(Debug, Clone)]
pub struct DesignOutput {
    /// The files, in the order they were made (`design.toml`, …, `report.md`).
    pub files: Vec<OutputFile>,
    /// The data `report.md` was rendered from.
    pub report: ReportData,
    /// One line: the verdict of the verification, or that none was run.
    pub verdict: String,
    /// The caveats of the report, one line each.
    pub caveats: Vec<String>,
}

/// What `camforge design` writes: optimised when the spec has `[optimize]`. `progress` is told
/// each step (`optimising`, `analysing`, …).
pub fn design(spec: &Spec, progress: &dyn Fn(&str)) -> anyhow::Result<DesignOutput> {
    build(spec, true, progress)
}

/// What `camforge export` writes: the spec's law as given.
pub fn export(spec: &Spec, progress: &dyn Fn(&str)) -> anyhow::Result<DesignOutput> {
    build(spec, false, progress)
}

/// Builds (`design` when `optimise`, else `export`) and writes the output directory `out`
/// (see [`output::write_dir`]; an existing `out` is replaced only with `force` and only when
/// camforge wrote it), and returns the summary.
pub fn write_design(
    spec: &Spec,
    out: &Path,
    force: bool,
    optimise: bool,
    progress: &dyn Fn(&str),
) -> anyhow::Result<DesignSummary> {
    output::check_out(out, force)?;
    let built = build(spec, optimise, progress)?;
    output::write_dir(out, &built.files, force)?;
    Ok(summary(&built, out, optimise))
}

/// The summary of a written output directory.
pub fn summary(built: &DesignOutput, out: &Path, optimise: bool) -> DesignSummary {
    DesignSummary {
        command: if optimise { "design" } else { "export" }.into(),
        out: out.display().to_string(),
        files: built
            .files
            .iter()
            .map(|f| WrittenFile {
                name: f.name.clone(),
                bytes: f.bytes.len(),
            })
            .collect(),
        verdict: built.verdict.clone(),
        caveats: built.caveats.clone(),
        file_notes: built.report.file_notes.clone(),
        fit_deviation_mm: built.report.fit_deviation.map(|d| d * 1e3),
    }
}

fn file(name: &str, bytes: Vec<u8>) -> OutputFile {
    OutputFile {
        name: name.into(),
        bytes,
    }
}

fn jumps_of(d: &Design) -> u32 {
    match &d.law_kind {
        LawKind::Oscar(p) => p.jumps,
        LawKind::Polyline { .. } => {
            let phases = d.law.motion_phases();
            phases
                .iter()
                .filter(|p| p.motion == Motion::Advance)
                .count()
                .max(1) as u32
        }
    }
}

/// The manufacturing files of a design: DXF, STL, machining table, and what they leave.
fn export_files(
    spec: &Spec,
    d: &Design,
    files: &mut Vec<OutputFile>,
    data: &mut ReportData,
) -> anyhow::Result<()> {
    let Some(ex) = d.export else {
        data.notes.push(
            "No [cam_body] section: no DXF, STL, STEP, machining table or G-code was written."
                .into(),
        );
        return Ok(());
    };
    let body = CamBody {
        inner_radius: ex.inner_radius,
        outer_radius: ex.outer_radius,
        base_height: ex.base_height,
    };
    let tool = ex.wire_radius + ex.spark_gap;
    // one geometry stage (a near-cusp refused at once, before any fit or tessellation would
    // run for minutes; every fit made once), then every file from it
    let settings = FileSettings {
        name: d.name.clone(),
        body,
        tip_radius: d.tip_radius,
        inner_contact_radius: d.inner_radius,
        outer_contact_radius: d.outer_radius,
        // the jumps as analysis.json states them (`law.jumps`)
        jumps: match &d.law_kind {
            LawKind::Oscar(p) => Some(p.jumps),
            LawKind::Polyline { .. } => None,
        },
        wire_radius: ex.wire_radius,
        spark_gap: ex.spark_gap,
        feed: ex.feed,
        path_tolerance: ex.path_tolerance,
        table_step: ex.table_step,
        chordal_tolerance: ex.chordal_tolerance,
        fit_tolerance: ex.fit_tolerance,
        solid_tolerance: step::DEFAULT_FIT_TOLERANCE,
    };
    let made = CamFiles::new(&d.law, &d.surface, &settings).map_err(|e| match e {
        FilesError::Export(e) | FilesError::Step(step::StepError::Body(e)) => {
            export_error(spec, d, &ex, e)
        }
        e => anyhow::anyhow!(
            "internal error: the STEP export of {} failed on input that passed the spec's checks: {e}",
            spec.path.display()
        ),
    })?;
    let CamFiles {
        geometry,
        table,
        program,
        dxf: dxf_bytes,
        mesh,
        solid,
        contact,
    } = made;
    files.push(file("machining.csv", table.to_csv().into_bytes()));
    files.push(file("machining.nc", program.into_bytes()));
    files.push(file("cam.dxf", dxf_bytes));
    data.fit_deviation = geometry.fit_deviation();
    let exact = body.exact_volume(&d.surface);
    data.file_notes.push(format!(
        "STL: {} triangles at a chordal tolerance of {} mm; volume {} mm³ against the exact {} mm³ (difference {} mm³).",
        mesh.triangles().len(),
        crate::format::mm(ex.chordal_tolerance),
        to_resolution(mesh.volume() * 1e9, 1e-3),
        to_resolution(exact * 1e9, 1e-3),
        to_resolution((mesh.volume() - exact).abs() * 1e9, 1e-3)
    ));
    files.push(file("cam.stl", mesh.to_binary_named(&d.name)));
    data.file_notes.push(format!(
        "STEP: one closed B-rep solid, {} faces (plane, cylinders, one ruled B-spline per law piece within {} of the exact face); its volume {} mm³ against the exact {} mm³.",
        3 * solid.top_faces().len() + 1,
        length_mm(solid.fit_error() * 1e3),
        to_resolution(solid.volume() * 1e9, 1e-3),
        to_resolution(exact * 1e9, 1e-3)
    ));
    files.push(file("cam.step", solid.to_step(&d.name).into_bytes()));
    data.file_notes.push(format!(
        "G-code: {} straight A–Z moves within {} mm of the exact offset path at r_p (chords {}, rounding of the words {}), at {} mm/min along the path (G93 inverse time); machining.csv holds the same points.",
        table.rows().len() - 1,
        crate::format::mm(ex.path_tolerance),
        length_mm(table.deviation() * 1e3),
        length_mm(toolpath::rounding_error(d.pitch_radius, gcode::DECIMALS, gcode::DECIMALS) * 1e3),
        crate::format::mm(ex.feed * 60.0)
    ));
    if let Some(fit) = table.fit_deviation() {
        data.file_notes.push(format!(
            "Machining path: the smooth pieces' exact tool path is fitted with arcs within {} (certified; [export] fit_tolerance_mm = {} mm), and the chords through the rows keep within the rest of the path tolerance (chords {} from the fitted path).",
            length_mm(fit * 1e3),
            crate::format::mm(ex.fit_tolerance),
            length_mm(table.chord_deviation() * 1e3)
        ));
    }
    data.frame = Some(export::frame::frame_text());
    if let Some([inner, outer]) = contact {
        data.notes.push(format!(
            "Machining table: the tool path of a {} mm wire or cutter (radius + spark gap) is planned in the developed plane at r_p; cut on a rotary axis it departs from the intended surface at the other radii: at r_in = {} mm by up to {} mm into the surface (θ = {}°) and {} mm above it, at r_out = {} mm by {} mm into and {} mm above it.",
            to_resolution(tool * 1e3, 1e-3),
            to_resolution(inner.radius * 1e3, 1e-3),
            to_resolution(inner.gouge * 1e3, 1e-4),
            to_resolution(inner.gouge_theta.to_degrees(), 1e-2),
            to_resolution(inner.excess * 1e3, 1e-4),
            to_resolution(outer.radius * 1e3, 1e-3),
            to_resolution(outer.gouge * 1e3, 1e-4),
            to_resolution(outer.excess * 1e3, 1e-4),
        ));
    }
    data.files.push(FileLink { label: "DXF: developed pitch curve and cam surface (exact lines and arcs), end view, parameters".into(), path: "cam.dxf".into() });
    data.files.push(FileLink {
        label: "STL: the cam ring as a closed solid (mm)".into(),
        path: "cam.stl".into(),
    });
    data.files.push(FileLink {
        label: "STEP: the cam ring as one closed solid (AP214, mm)".into(),
        path: "cam.step".into(),
    });
    data.files.push(FileLink {
        label: "Machining table: θ (deg) against the wire or cutter centre (mm)".into(),
        path: "machining.csv".into(),
    });
    data.files.push(FileLink {
        label: "G-code: the same path for a rotary A and an axial Z (RS-274, mm)".into(),
        path: "machining.nc".into(),
    });
    Ok(())
}

/// An export error as bad input naming the spec key it comes from
/// ([`keys::export_error_key`]), at its line, or — for a mesh or a file that could not be
/// made from valid input — an internal error.
fn export_error(spec: &Spec, d: &Design, ex: &ExportSettings, e: ExportError) -> anyhow::Error {
    use ExportError as E;
    let Some(key) = keys::export_error_key(&e) else {
        return anyhow::anyhow!(
            "internal error: the export of {} failed on input that passed the spec's checks: {e}",
            spec.path.display()
        );
    };
    let mm = crate::format::mm;
    let message = if key == SpecKey::WireRadius {
        format!(
            "{} mm (with the spark gap of {} mm, a tool of radius {} mm): {e}",
            mm(ex.wire_radius),
            mm(ex.spark_gap),
            mm(ex.wire_radius + ex.spark_gap)
        )
    } else if let E::MeshTooLarge { .. } = e {
        // the triangle count grows with the steepest flank too: name it, since no
        // tolerance helps a nearly vertical one
        let steep = d
            .surface
            .max_fall_angle(ex.inner_radius)
            .max(d.surface.max_rise_angle(ex.inner_radius))
            .to_degrees();
        format!(
            "{e}, or a law with less steep flanks (the steepest is {steep:.4}° at the bore radius {} mm)",
            mm(ex.inner_radius)
        )
    } else {
        e.to_string()
    };
    spec.error_at(key.as_str(), message).into()
}

/// The links to the design and data files written so far (`design.toml`, the JSON reports).
fn data_file_links(files: &[OutputFile], optimise: bool, data: &mut ReportData) {
    for f in files {
        let label = match f.name.as_str() {
            "design.toml" if optimise => {
                "The design as a spec: the optimum's polyline law and preload (`camforge analyze` or `export` it)"
            }
            "design.toml" => "The design as a spec: the input, as read",
            "optimize.json" => "The optimiser's report (`camforge optimize --json`)",
            "analysis.json" => "The analysis (`camforge analyze --json`)",
            "torque.json" => "The torque, separation and motor analysis (`camforge torque --json`)",
            "simulate.json" => {
                "The viscoelastic runs (`camforge simulate --json`, one per wall model)"
            }
            _ => continue,
        };
        data.files.push(FileLink {
            label: label.into(),
            path: f.name.clone(),
        });
    }
}

/// What the optimiser chose beyond the law: the jump count and the preload, against the spec.
fn chosen_values(
    problem: &optimizer::Problem,
    best: &optimizer::JumpResult,
    rounded: &optimize::RoundedDesign,
    spec_preload: Option<f64>,
) -> Vec<crate::report::Chosen> {
    use crate::format::{sig_digits, to_resolution};
    let mut out = Vec::new();
    let l = &problem.limits;
    let preload_spec = if l.preload_min < l.preload_max {
        format!(
            "range {} … {} N (start {} N)",
            to_resolution(l.preload_min, 1e-4),
            to_resolution(l.preload_max, 1e-4),
            spec_preload.map_or("—".into(), |p| to_resolution(p, 1e-4))
        )
    } else {
        format!("fixed {} N", to_resolution(l.preload_min, 1e-4))
    };
    out.push(crate::report::Chosen {
        quantity: "spring preload F0".into(),
        value: format!("{} N", to_resolution(rounded.preload_n, 1e-4)),
        spec: preload_spec,
    });
    out.push(crate::report::Chosen {
        quantity: "jumps per revolution k".into(),
        value: best.jumps.to_string(),
        spec: format!(
            "tried {}",
            problem
                .jumps
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    });
    if let Some(v) = best.value {
        out.push(crate::report::Chosen {
            quantity: format!("objective `{}`", problem.objective.as_str()),
            value: sig_digits(v, 6),
            spec: "the optimum".into(),
        });
    }
    out
}

/// The law table of a spec's own law (`export`, or `design` without `[optimize]`): its corners
/// from the OSCAR family's parameters or the polyline's points.
fn spec_law_table(spec: &Spec, d: &Design) -> Option<crate::report::LawTable> {
    let tau = std::f64::consts::TAU;
    let (corners, fillets, laws) = match &d.law_kind {
        LawKind::Oscar(p) => {
            let k = p.jumps.max(1) as usize;
            let per = 1.0 / k as f64;
            let rise = per - p.advance_fraction - p.dwell_fraction;
            let mut c = Vec::new();
            let mut laws = Vec::new();
            for j in 0..k {
                let base = j as f64 * per;
                c.push((base * tau, 0.0));
                laws.push(p.rise_law);
                c.push(((base + rise) * tau, p.stroke));
                laws.push(p.fall_law);
                if p.dwell_fraction > 0.0 {
                    c.push(((base + rise + p.advance_fraction) * tau, 0.0));
                    laws.push(camdesign::MotionLaw::Line);
                }
            }
            let fillets = vec![p.blend; c.len()];
            (c, fillets, laws)
        }
        LawKind::Polyline { .. } => {
            let doc: toml::Table = spec.source.parse().ok()?;
            let law = doc.get("law")?.as_table()?;
            let num = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
            let points: Vec<(f64, f64)> = law
                .get("points")?
                .as_array()?
                .iter()
                .filter_map(|p| {
                    let p = p.as_array()?;
                    Some((num(p.first()?)?.to_radians(), num(p.get(1)?)? / 1000.0))
                })
                .collect();
            let fillets: Vec<f64> = match (law.get("blends_mm"), law.get("blend_mm")) {
                (Some(b), _) => b
                    .as_array()?
                    .iter()
                    .filter_map(num)
                    .map(|b| b / 1000.0)
                    .collect(),
                (None, Some(b)) => vec![num(b)? / 1000.0; points.len()],
                _ => vec![0.0; points.len()],
            };
            let laws: Vec<camdesign::MotionLaw> = law
                .get("laws")
                .and_then(|l| l.as_array())
                .map(|l| {
                    l.iter()
                        .map(|n| {
                            n.as_str()
                                .and_then(|s| s.parse().ok())
                                .unwrap_or(camdesign::MotionLaw::Line)
                        })
                        .collect()
                })
                .unwrap_or_default();
            (points, fillets, laws)
        }
    };
    Some(crate::report::LawTable::new(
        &corners,
        &fillets,
        &laws,
        &d.law,
        d.inner_radius,
    ))
}

/// Everything `design` (`optimise`) or `export` writes, in memory.
pub fn build(spec: &Spec, optimise: bool, progress: &dyn Fn(&str)) -> anyhow::Result<DesignOutput> {
    let mut d = spec.design.clone();
    let mut verification: Option<Verification> = None;
    let mut files: Vec<OutputFile> = Vec::new();
    let law_table: Option<crate::report::LawTable>;
    let mut chosen = Vec::new();
    if let (true, Some(problem)) = (optimise, d.problem.clone()) {
        progress("optimising");
        let result = optimize::solve(spec, &problem)?;
        let rep = optimize::report(&problem, &result);
        let Some(i) = result.best else {
            return Err(optimize::infeasible(spec, &result));
        };
        let best = &result.per_jumps[i];
        // design.toml holds the optimum rounded (and verified again): the report is of it
        let rounded = optimize::round_design(&problem, best);
        d.law = rounded
            .law
            .clone()
            .or_else(|| best.law.clone())
            .expect("a verified optimum has its law");
        d.law_kind = LawKind::Polyline {
            corners: best.corners.len(),
        };
        d.surface = d.law.surface(d.tip_radius).map_err(|e| {
            spec.error_at(
                SpecKey::TipRadius.as_str(),
                format!("the optimum cannot be followed by the tip: {e}"),
            )
        })?;
        let spec_preload = d.loads.map(|l| l.preload);
        if let Some(l) = d.loads.as_mut() {
            l.preload = rounded.preload_n;
        }
        let mut v = Verification::from_optimize(&rep);
        v.checks = rounded
            .checks
            .iter()
            .map(|c| crate::report::Check::from_limit_key(&c.limit, c.value, c.bound, c.ok))
            .collect();
        v.source = format!(
            "the optimiser (status `{}`), then again from scratch on the design as design.toml \
             writes it",
            rep.status.as_str()
        );
        verification = Some(v);
        chosen = chosen_values(&problem, best, &rounded, spec_preload);
        let mut table = crate::report::LawTable::new(
            &rounded.corners(),
            &rounded.fillets(),
            &rounded.laws,
            &d.law,
            d.inner_radius,
        );
        table.rounding = rounded.resolution_text();
        law_table = Some(table);
        files.push(file(
            "design.toml",
            optimize::emitted_spec(&spec.source, &rounded, "design")?.into_bytes(),
        ));
        files.push(file(
            "optimize.json",
            serde_json::to_string_pretty(&rep)?.into_bytes(),
        ));
    } else {
        spec.require_starting_surface()?;
        files.push(file("design.toml", spec.source.as_bytes().to_vec()));
        law_table = spec_law_table(spec, &d);
    }
    progress("analysing");
    let analysis = analyze::report(&d, &spec.path);
    files.push(file(
        "analysis.json",
        serde_json::to_string_pretty(&analysis)?.into_bytes(),
    ));
    let mut data = ReportData {
        analysis,
        verification,
        law_table,
        chosen,
        ..ReportData::default()
    };
    // viscoelastic runs at the operating speed
    let rpm = d.speed_rpm;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let (kv, kv_run) = simulate::run(
        spec,
        &d,
        WallModel::KvCoulomb,
        rpm,
        3600,
        TargetSign::SliderVelocity,
        true,
    )?;
    let (paper, paper_run) = simulate::run(
        spec,
        &d,
        WallModel::Paper,
        rpm,
        3600,
        TargetSign::SliderVelocity,
        true,
    )?;
    // torque
    match d.loads {
        Some(_) => {
            let (t, _) = torque::analyse(
                spec,
                &d,
                &TorqueOptions {
                    rpm: None,
                    samples: 3600,
                },
                false,
            )?;
            files.push(file(
                "torque.json",
                serde_json::to_string_pretty(&t)?.into_bytes(),
            ));
            data.torque = Some(t);
        }
        None => {
            data.notes
                .push("No [spring] section: no torque, separation or motor analysis.".into());
        }
    }
    progress("plotting");
    let mut plot = |kind: PlotKind, svg: String, files: &mut Vec<OutputFile>| {
        files.push(file(kind.file_name(), svg.into_bytes()));
        data.plots.push(Plot {
            kind,
            path: kind.file_name().into(),
        });
    };
    plot(
        PlotKind::Kinematics,
        plots::kinematics_svg(&d.law, omega)?,
        &mut files,
    );
    let limits = d.problem.as_ref().map(|p| {
        (
            p.limits.max_rise_angle.to_degrees(),
            p.limits.max_fall_angle.to_degrees(),
        )
    });
    plot(
        PlotKind::Slope,
        plots::slope_svg(
            &d.law,
            [d.inner_radius, d.pitch_radius, d.outer_radius],
            limits,
        )?,
        &mut files,
    );
    let ideal = IdealThrust::new(&d.law, d.sliders, d.friction_limit, d.loss);
    let mut traces = Vec::new();
    for (rep, run, label) in [
        (&kv, &kv_run, "kv-coulomb Σ F_wall"),
        (&paper, &paper_run, "paper Σ F_wall"),
    ] {
        if rep.converged {
            traces.push(Trace {
                theta: run.trace.theta(),
                values: run.trace.wall_sum(),
                label,
            });
        }
    }
    plot(
        PlotKind::Thrust,
        plots::thrust_svg(&ideal, &traces)?,
        &mut files,
    );
    if let Some(loads) = d.loads {
        let model = DriveModel::new(
            &d.law,
            d.sliders,
            SliderLoads { ..loads },
            d.bearing_loss,
            d.inner_radius,
        )
        .map_err(|e| torque::drive_error(spec, &e))?;
        let mt = model.motor_torque(omega, 3600);
        let without = plots::torque_without_assist(&model, omega, &mt.theta, d.bearing_loss);
        plot(
            PlotKind::Torque,
            plots::torque_svg(&mt, Some(&without))?,
            &mut files,
        );
        if let Some(c) = data.torque.as_ref().and_then(|t| t.contact.as_ref()) {
            let svg = plots::contact_svg(c)?;
            plot(PlotKind::ContactStress, svg, &mut files);
        }
    }
    let k = jumps_of(&d);
    let duty = d.law.duty();
    let map = capsule::sweep::duty_map(51, &[k], &[d.sliders], &|_| {});
    plot(
        PlotKind::DutyMap,
        plots::duty_map_svg(&map, Some((duty.retract, duty.advance)))?,
        &mut files,
    );
    let sliders: Vec<usize> = (3..=24).collect();
    let ripple = capsule::sweep::ripple_map(101, &[k], &sliders, &|_| {});
    plot(
        PlotKind::RippleMap,
        plots::ripple_map_svg(&ripple, Some(duty.asymmetry()))?,
        &mut files,
    );
    files.push(file(
        "simulate.json",
        serde_json::to_string_pretty(&crate::json::simulate::DesignSimulations {
            paper: paper.clone(),
            kv_coulomb: kv.clone(),
        })?
        .into_bytes(),
    ));
    data.viscoelastic = vec![kv, paper];
    progress("running the free capsule");
    let gait = super::locomote::locomote_design(
        spec,
        &d,
        &super::locomote::LocomoteOptions {
            curve: 8,
            ..Default::default()
        },
    )?;
    files.push(file(
        "locomotion.json",
        serde_json::to_string_pretty(&gait)?.into_bytes(),
    ));
    let curve = |m: &crate::json::locomote::ModelLocomotion| -> Vec<(f64, f64)> {
        m.curve
            .iter()
            .map(|p| (p.load_n, p.speed_mm_s.map_or(f64::NAN, |v| v * 1e-3)))
            .collect()
    };
    let (kv_curve, paper_curve) = (curve(&gait.models.kv_coulomb), curve(&gait.models.paper));
    files.push(file(
        "speed-load.svg",
        plots::speed_load_svg(&[
            plots::SpeedLoad {
                label: "kv-coulomb",
                points: &kv_curve,
                stall_n: gait.models.kv_coulomb.stall_load_n,
            },
            plots::SpeedLoad {
                label: "paper",
                points: &paper_curve,
                stall_n: gait.models.paper.stall_load_n,
            },
        ])?
        .into_bytes(),
    ));
    data.files.push(FileLink {
        label: "Free capsule: speed, stall load and speed–load curve of both wall models (JSON)"
            .into(),
        path: "locomotion.json".into(),
    });
    data.files.push(FileLink {
        label: "Free capsule: speed against load (plot)".into(),
        path: "speed-load.svg".into(),
    });
    data.notes.push(crate::report::locomotion::line(&gait));
    progress("exporting DXF, STL, STEP, the machining table and G-code");
    data_file_links(&files, optimise, &mut data);
    export_files(spec, &d, &mut files, &mut data)?;
    let report = crate::report::render(&data);
    files.push(file("report.md", report.into_bytes()));
    Ok(DesignOutput {
        verdict: data.verdict(),
        caveats: data.caveats(),
        files,
        report: data,
    })
}
