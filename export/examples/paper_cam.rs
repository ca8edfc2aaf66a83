//! Writes the paper's single-jump cam (0.15 mm blends, 0.1 mm follower tip, ring 6–12 mm,
//! base 4 mm) as `paper_cam.dxf`, `paper_cam.stl` (2 µm) and `paper_cam_edm.csv` (0.12 mm
//! wire + gap, 0.5°) into the directory given as the first argument (default: the current
//! one), and prints the figures.
//!
//! `cargo run --release -p export --example paper_cam -- /tmp/cam`

use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;
use std::time::Instant;

use camdesign::{OscarParams, oscar};
use export::{CamBody, ExportError, dxf, stl, toolpath};

fn main() -> Result<(), ExportError> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    let law = oscar(0.010, &OscarParams::paper(1, 0.00015))?;
    let tip = 0.0001;
    let surface = law.surface(tip)?;
    let body = CamBody {
        inner_radius: 0.006,
        outer_radius: 0.012,
        base_height: 0.004,
    };
    let params = dxf::DxfParams::new(0.009, 0.011, body, tip);
    dxf::write_dxf(
        &law,
        &surface,
        &params,
        &mut BufWriter::new(File::create(dir.join("paper_cam.dxf"))?),
    )?;

    let t = Instant::now();
    let mesh = stl::tessellate(&surface, &body, export::DEFAULT_TOLERANCE)?;
    let took = t.elapsed();
    mesh.validate()?;
    mesh.write_binary(&mut BufWriter::new(File::create(
        dir.join("paper_cam.stl"),
    )?))?;
    let exact = body.exact_volume(&surface);
    println!(
        "STL at {} µm: {} triangles, {} vertices, {took:?}; smallest angle {:.2}°",
        export::DEFAULT_TOLERANCE * 1e6,
        mesh.triangles().len(),
        mesh.vertices().len(),
        mesh.min_angle().to_degrees()
    );
    println!(
        "volume {:.6} mm³, exact {:.6} mm³, error {:.3e} mm³ ({:.2e} relative; allowed {:.3e} mm³)",
        mesh.volume() * 1e9,
        exact * 1e9,
        (mesh.volume() - exact) * 1e9,
        (mesh.volume() - exact) / exact,
        stl::volume_tolerance(&surface, &body, export::DEFAULT_TOLERANCE) * 1e9
    );

    let wire = 0.00012;
    let table = toolpath::machining_table(
        &surface,
        wire,
        toolpath::DEFAULT_PATH_TOLERANCE,
        10f64.to_radians(),
    )?;
    table.write_csv(&mut BufWriter::new(File::create(
        dir.join("paper_cam_edm.csv"),
    )?))?;
    println!(
        "table: {} rows, straight moves within {:.3} µm of the exact path",
        table.rows().len(),
        table.deviation() * 1e6
    );
    let [inner, outer] = toolpath::contact_deviation(&surface, wire, 0.009, 0.011)?;
    for d in [inner, outer] {
        println!(
            "at r = {} mm: gouge {:.3} µm at θ = {:.3}°, excess {:.3} µm at θ = {:.3}°",
            d.radius * 1e3,
            d.gouge * 1e6,
            d.gouge_theta.to_degrees(),
            d.excess * 1e6,
            d.excess_theta.to_degrees()
        );
    }
    Ok(())
}
