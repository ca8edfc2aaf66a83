//! `camforge design` (the main job) and `camforge export`: optimise when the spec asks, analyse,
//! export DXF, STL and the machining table, plot, and write the report — all into a fresh
//! directory that appears only when everything is written.

use std::path::{Path, PathBuf};

use camdesign::stickslip::{TargetSign, WallModel};
use camdesign::{DriveModel, IdealThrust, Motion, SliderLoads};
use export::{CamBody, ExportError, dxf, stl, toolpath};

use crate::analyze;
use crate::optimize_cmd::{self, Infeasible};
use crate::output::OutputError;
use crate::plots::{self, Trace};
use crate::report::{FileLink, Plot, PlotKind, ReportData, Verification};
use crate::simulate_cmd;
use crate::spec::{self, Design, LawKind, SpecError};
use crate::torque_cmd;

/// Options of `camforge design` and `camforge export`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// The TOML spec file.
    pub spec: PathBuf,
    /// Output directory (created; must not exist unless `--force`).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
}

/// Files to write, by name relative to the output directory.
type Files = Vec<(String, Vec<u8>)>;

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
    d: &Design,
    path: &Path,
    files: &mut Files,
    data: &mut ReportData,
) -> anyhow::Result<()> {
    let Some(ex) = d.export else {
        data.notes
            .push("No [cam_body] section: no DXF, STL or machining table was written.".into());
        return Ok(());
    };
    let body = CamBody {
        inner_radius: ex.inner_radius,
        outer_radius: ex.outer_radius,
        base_height: ex.base_height,
    };
    let tool = ex.wire_radius + ex.spark_gap;
    let table = toolpath::machining_table(&d.surface, tool, ex.table_step)
        .map_err(|e| export_error(path, d, &ex, e))?;
    files.push(("machining.csv".into(), table.to_csv().into_bytes()));
    let mut params = dxf::DxfParams::new(d.inner_radius, d.outer_radius, body, d.tip_radius);
    params.title = d.name.clone();
    let dxf_bytes =
        dxf::dxf_bytes(&d.law, &d.surface, &params).map_err(|e| export_error(path, d, &ex, e))?;
    files.push(("cam.dxf".into(), dxf_bytes));
    let mesh = stl::tessellate(&d.surface, &body, ex.chordal_tolerance)
        .map_err(|e| export_error(path, d, &ex, e))?;
    mesh.validate().map_err(|e| export_error(path, d, &ex, e))?;
    let exact = body.exact_volume(&d.surface);
    data.notes.push(format!(
        "STL: {} triangles at a chordal tolerance of {} mm; volume {:.6} mm³ against the exact {:.6} mm³ (difference {:.2e} mm³).",
        mesh.triangles().len(),
        camdesign::LawError::format_mm(ex.chordal_tolerance),
        mesh.volume() * 1e9,
        exact * 1e9,
        (mesh.volume() - exact).abs() * 1e9
    ));
    files.push(("cam.stl".into(), mesh.to_binary()));
    if tool > 0.0 {
        let [inner, outer] =
            toolpath::contact_deviation(&d.surface, tool, d.inner_radius, d.outer_radius)
                .map_err(|e| export_error(path, d, &ex, e))?;
        data.notes.push(format!(
            "Machining table: the tool path of a {:.3} mm wire or cutter (radius + spark gap) is planned in the developed plane at r_p; cut on a rotary axis it departs from the intended surface at the other radii: at r_in = {:.3} mm by up to {:.4} mm into the surface (θ = {:.2}°) and {:.4} mm above it, at r_out = {:.3} mm by {:.4} mm into and {:.4} mm above it. The table's linear interpolation between rows adds at most {:.2e} mm.",
            tool * 1e3,
            inner.radius * 1e3,
            inner.gouge * 1e3,
            inner.gouge_theta.to_degrees(),
            inner.excess * 1e3,
            outer.radius * 1e3,
            outer.gouge * 1e3,
            outer.excess * 1e3,
            table.interpolation_error() * 1e3
        ));
    }
    data.files.push(FileLink { label: "DXF: developed pitch curve and cam surface (exact lines and arcs), end view, parameters".into(), path: "cam.dxf".into() });
    data.files.push(FileLink {
        label: "STL: the cam ring as a closed solid (mm)".into(),
        path: "cam.stl".into(),
    });
    data.files.push(FileLink {
        label: "Machining table: θ (deg) against the wire or cutter centre (mm)".into(),
        path: "machining.csv".into(),
    });
    Ok(())
}

/// An export error as bad input naming the spec key it comes from, at its line, or — for a
/// mesh or a file that could not be made from valid input — an internal error.
///
/// The spec loader checks every setting the exports check (ranges, the base height against
/// the surface), so what is left here is geometry: a tool that does not fit the cam surface
/// (`export.wire_radius_mm`, with the spark gap it adds) and a mesh beyond the triangle limit
/// (`export.chordal_tolerance_mm`). The other keys are backstops.
fn export_error(
    path: &Path,
    d: &Design,
    ex: &spec::ExportSettings,
    e: ExportError,
) -> anyhow::Error {
    use ExportError as E;
    let key = match &e {
        E::BaseTooLow { .. } => "cam_body.base_height_mm",
        E::MeshTooLarge { .. } => "export.chordal_tolerance_mm",
        E::Law(_) | E::Gouge { .. } => "export.wire_radius_mm",
        E::InvalidInput { name, .. } => match *name {
            "table step" => "export.table_step_deg",
            "tessellation tolerance" => "export.chordal_tolerance_mm",
            "cam body inner radius" => "cam_body.inner_radius_mm",
            "cam body outer radius" => "cam_body.outer_radius_mm",
            "cam body base height" => "cam_body.base_height_mm",
            "inner contact radius" => "capsule.contact_inner_radius_mm",
            "outer contact radius" => "capsule.contact_outer_radius_mm",
            "tip radius" => "follower.tip_radius_mm",
            _ => "export",
        },
        _ => {
            return anyhow::anyhow!(
                "internal error: the export of {} failed on input that passed the spec's checks: {e}",
                path.display()
            );
        }
    };
    let mm = camdesign::LawError::format_mm;
    let message = if key == "export.wire_radius_mm" {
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
    SpecError::at_key(path, key, message).into()
}

/// Everything `design` writes, in memory.
pub fn build(path: &Path, optimise: bool) -> anyhow::Result<(Files, String)> {
    let spinner = crate::progress::Spinner::start("loading the spec");
    let mut d = spec::load(path)?;
    let mut verification: Option<Verification> = None;
    let mut files: Files = Vec::new();
    if let (true, Some(problem)) = (optimise, d.problem.clone()) {
        spinner.say("optimising");
        let result = optimize_cmd::solve(path, &problem)?;
        let rep = optimize_cmd::report(&problem, &result);
        let Some(i) = result.best else {
            let why: Vec<String> = result
                .per_jumps
                .iter()
                .map(|j| format!("k = {}: {}", j.jumps, j.message.clone().unwrap_or_default()))
                .collect();
            return Err(Infeasible(format!(
                "no design meets the limits of {}: {}",
                path.display(),
                why.join("; ")
            ))
            .into());
        };
        let best = &result.per_jumps[i];
        d.law = best.law.clone().expect("a verified optimum has its law");
        d.law_kind = LawKind::Polyline {
            corners: best.corners.len(),
        };
        d.surface = d.law.surface(d.tip_radius).map_err(|e| {
            SpecError::at_key(
                path,
                "follower.tip_radius_mm",
                format!("the optimum cannot be followed by the tip: {e}"),
            )
        })?;
        if let Some(l) = d.loads.as_mut() {
            l.preload = best.preload;
        }
        verification = Some(Verification::from_optimize(&rep));
        let src = std::fs::read_to_string(path)?;
        files.push((
            "design.toml".into(),
            optimize_cmd::emitted_spec(&src, best)?.into_bytes(),
        ));
        files.push((
            "optimize.json".into(),
            serde_json::to_string_pretty(&rep)?.into_bytes(),
        ));
    } else {
        d.require_starting_surface(path)?;
        files.push(("design.toml".into(), std::fs::read(path)?));
    }
    spinner.say("analysing");
    let analysis = analyze::report(&d, path);
    files.push((
        "analysis.json".into(),
        serde_json::to_string_pretty(&analysis)?.into_bytes(),
    ));
    let mut data = ReportData {
        analysis,
        verification,
        ..ReportData::default()
    };
    // viscoelastic runs at the operating speed
    let rpm = d.speed_rpm;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let (kv, kv_run) = simulate_cmd::simulate(
        &d,
        path,
        WallModel::KvCoulomb,
        rpm,
        3600,
        TargetSign::SliderVelocity,
    )?;
    let (paper, paper_run) = simulate_cmd::simulate(
        &d,
        path,
        WallModel::Paper,
        rpm,
        3600,
        TargetSign::SliderVelocity,
    )?;
    // torque
    match d.loads {
        Some(_) => {
            let (t, _) = torque_cmd::analyse(&d, path, None, 3600, false)?;
            files.push((
                "torque.json".into(),
                serde_json::to_string_pretty(&t)?.into_bytes(),
            ));
            data.torque = Some(t);
        }
        None => {
            data.notes
                .push("No [spring] section: no torque, separation or motor analysis.".into());
        }
    }
    spinner.say("plotting");
    let mut plot = |kind: PlotKind, svg: String, files: &mut Files| {
        files.push((kind.file_name().into(), svg.into_bytes()));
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
        .map_err(|e| SpecError::at_key(path, torque_cmd::drive_error_key(&e), e.to_string()))?;
        let mt = model.motor_torque(omega, 3600);
        let without = plots::torque_without_assist(&model, omega, &mt.theta, d.bearing_loss);
        plot(
            PlotKind::Torque,
            plots::torque_svg(&mt, Some(&without))?,
            &mut files,
        );
    }
    let k = jumps_of(&d);
    let duty = d.law.duty();
    let map = camdesign::sweep::duty_map(51, &[k], &[d.sliders], &|_| {});
    plot(
        PlotKind::DutyMap,
        plots::duty_map_svg(&map, Some((duty.retract, duty.advance)))?,
        &mut files,
    );
    let sliders: Vec<usize> = (3..=24).collect();
    let ripple = camdesign::sweep::ripple_map(101, &[k], &sliders, &|_| {});
    plot(
        PlotKind::RippleMap,
        plots::ripple_map_svg(&ripple, Some(duty.asymmetry()))?,
        &mut files,
    );
    data.viscoelastic = vec![kv, paper];
    spinner.say("exporting DXF, STL and the machining table");
    export_files(&d, path, &mut files, &mut data)?;
    let report = crate::report::render(&data);
    files.push(("report.md".into(), report.into_bytes()));
    let summary = format!("{}\n{}", data.verdict(), data.caveats().join("\n"));
    Ok((files, summary))
}

/// The file that marks a directory as camforge's output: only such a directory is replaced
/// by `--force`.
pub const MARKER: &str = ".camforge-output";

/// Checks `--out` before any work: its parent, if it exists, must be a directory (missing
/// parents are created when writing); an existing path must be a
/// directory camforge wrote (or an empty one) and `--force` given.
pub fn check_out(out: &Path, force: bool) -> Result<(), OutputError> {
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if parent.exists() && !parent.is_dir() {
        return Err(OutputError(format!(
            "--out {}: {} is not a directory",
            out.display(),
            parent.display()
        )));
    }
    if out.exists() {
        if !out.is_dir() {
            return Err(OutputError(format!(
                "--out {}: it exists and is not a directory",
                out.display()
            )));
        }
        if !force {
            return Err(OutputError(format!(
                "--out {}: the directory exists; pass --force to replace it",
                out.display()
            )));
        }
        let empty = std::fs::read_dir(out)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !empty && !out.join(MARKER).is_file() {
            return Err(OutputError(format!(
                "--out {}: the directory was not written by camforge (no {MARKER}); --force only replaces camforge's own output",
                out.display()
            )));
        }
    }
    Ok(())
}

/// Writes the files into a temporary directory beside `out` and renames it into place.
pub fn write_dir(out: &Path, files: &Files, force: bool) -> anyhow::Result<()> {
    check_out(out, force)?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = out
        .file_name()
        .ok_or_else(|| OutputError(format!("--out {}: not a directory name", out.display())))?;
    let tmp = parent.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> std::io::Result<()> {
        // missing parents are made, like `mkdir -p` (the README's `--out out/NAME` needs it)
        std::fs::create_dir_all(&parent)?;
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp)?;
        }
        std::fs::create_dir(&tmp)?;
        std::fs::write(
            tmp.join(MARKER),
            b"written by camforge; `--force` may replace this directory\n",
        )?;
        for (file, bytes) in files {
            std::fs::write(tmp.join(file), bytes)?;
        }
        if out.exists() && force {
            std::fs::remove_dir_all(out)?;
        }
        std::fs::rename(&tmp, out)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(OutputError(format!("cannot write {}: {e}", out.display())).into());
    }
    Ok(())
}

/// Runs `design` (`optimise = true`) or `export` (`false`).
pub fn run(a: &DesignArgs, optimise: bool) -> anyhow::Result<()> {
    check_out(&a.out, a.force)?;
    let (files, summary) = build(&a.spec, optimise)?;
    write_dir(&a.out, &files, a.force)?;
    let mut text = format!(
        "camforge {}: wrote {}\n",
        if optimise { "design" } else { "export" },
        a.out.display()
    );
    for (name, bytes) in &files {
        text += &format!("  {:<16} {:>9} bytes\n", name, bytes.len());
    }
    text += &format!("\n{summary}\n");
    crate::output::print(&text)
}
