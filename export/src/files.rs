//! Every manufacturing file of one design from one geometry stage: [`CamFiles::new`] builds
//! the [`ManufacturingGeometry`] once and writes the machining table, its G-code, the DXF, the
//! STL and the STEP from it, in that order (the first refusal is the one reported).

use camdesign::CamLaw;
use thiserror::Error;

use crate::body::CamBody;
use crate::dxf::{DxfParams, dxf_bytes_from};
use crate::error::ExportError;
use crate::gcode::{GcodeParams, program};
use crate::geometry::{GeometrySettings, ManufacturingGeometry};
use crate::step::{CamSolid, StepError};
use crate::stl::{Mesh, tessellate};
use crate::toolpath::{OffsetDeviation, Table, contact_deviation_from, machining_table_from};

/// What the files of a design need besides its law and surface (SI: m, rad, m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct FileSettings {
    /// Name of the design: the DXF's title, the G-code's header, the STL's header and the
    /// STEP's product.
    pub name: String,
    /// The cam ring.
    pub body: CamBody,
    /// Follower tip radius the surface was offset by, m (for the DXF's text).
    pub tip_radius: f64,
    /// Inner contact radius `r_in` of the tip's footprint, m.
    pub inner_contact_radius: f64,
    /// Outer contact radius `r_out`, m.
    pub outer_contact_radius: f64,
    /// The jumps `k` of an OSCAR law for the DXF's text (see [`DxfParams::jumps`]).
    pub jumps: Option<u32>,
    /// Wire or cutter radius, m.
    pub wire_radius: f64,
    /// Spark gap, m (0 for a mill); the tool radius is the wire radius plus the gap.
    pub spark_gap: f64,
    /// Feed of the G-code along the path at `r_p`, m/s.
    pub feed: f64,
    /// Path tolerance of the machining table, m.
    pub path_tolerance: f64,
    /// Largest step of θ between the table's rows, rad.
    pub table_step: f64,
    /// Chordal tolerance of the STL, m.
    pub chordal_tolerance: f64,
    /// Tolerance of the arc-spline fits of smooth pieces (DXF, machining path), m.
    pub fit_tolerance: f64,
    /// Tolerance of the STEP solid, m (`step::DEFAULT_FIT_TOLERANCE`).
    pub solid_tolerance: f64,
}

impl FileSettings {
    /// The settings of the geometry stage: the tool of the wire radius plus the spark gap,
    /// and the tolerances.
    pub fn geometry(&self) -> GeometrySettings {
        GeometrySettings {
            tool_radius: self.wire_radius + self.spark_gap,
            fit_tolerance: self.fit_tolerance,
            solid_tolerance: self.solid_tolerance,
            chordal_tolerance: self.chordal_tolerance,
            path_tolerance: self.path_tolerance,
        }
    }
}

/// Why the files of a design could not be made.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FilesError {
    /// The geometry, the table, the G-code, the DXF or the STL was refused.
    #[error(transparent)]
    Export(#[from] ExportError),
    /// The STEP solid was refused.
    #[error("STEP: {0}")]
    Step(#[from] StepError),
}

/// The manufacturing files of one design, in memory, with the geometry they were written
/// from.
#[derive(Debug, Clone)]
pub struct CamFiles {
    /// The stage every file was written from.
    pub geometry: ManufacturingGeometry,
    /// The machining table (`Table::to_csv` is the CSV).
    pub table: Table,
    /// The table as an RS-274 program.
    pub program: String,
    /// The DXF file.
    pub dxf: Vec<u8>,
    /// The STL mesh, validated (`Mesh::to_binary_named` is the file).
    pub mesh: Mesh,
    /// The STEP solid (`CamSolid::to_step` is the file).
    pub solid: CamSolid,
    /// The deviation the table's path leaves at the contact radii `[r_in, r_out]`; `None`
    /// when the tool radius is 0.
    pub contact: Option<[OffsetDeviation; 2]>,
}

impl CamFiles {
    /// Builds the geometry of `law` (the pitch curve) and `surface` (its offset by the tip)
    /// once ([`ManufacturingGeometry::new`]) and writes every file from it: the same files as
    /// [`crate::toolpath::machining_table_fitted`], [`crate::gcode::program`],
    /// [`crate::dxf::dxf_bytes`], [`crate::stl::tessellate`] and [`CamSolid::new`] of the same
    /// inputs.
    pub fn new(
        law: &CamLaw,
        surface: &CamLaw,
        settings: &FileSettings,
    ) -> Result<CamFiles, FilesError> {
        let geometry = ManufacturingGeometry::new(law, surface, &settings.geometry())?;
        let s = settings;
        let table = machining_table_from(&geometry, s.path_tolerance, s.table_step)?;
        let mut nc = GcodeParams::new(&s.name, s.body.base_height, s.wire_radius, s.spark_gap);
        nc.feed = s.feed;
        let program = program(&table, &nc)?;
        let mut params = DxfParams::new(
            s.inner_contact_radius,
            s.outer_contact_radius,
            s.body,
            s.tip_radius,
        );
        params.title = s.name.clone();
        params.fit_tolerance = s.fit_tolerance;
        params.jumps = s.jumps;
        let dxf = dxf_bytes_from(&geometry, &params)?;
        let mesh = tessellate(geometry.surface(), &s.body, s.chordal_tolerance)?;
        mesh.validate()?;
        let solid = CamSolid::from_geometry(&geometry, &s.body)?;
        let contact = if geometry.tool_radius() > 0.0 {
            Some(contact_deviation_from(
                &geometry,
                s.inner_contact_radius,
                s.outer_contact_radius,
            )?)
        } else {
            None
        };
        Ok(CamFiles {
            geometry,
            table,
            program,
            dxf,
            mesh,
            solid,
            contact,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{MotionLaw, OscarParams, oscar};

    use crate::{dxf, gcode, step, stl, toolpath};

    /// The files of [`CamFiles::new`] are, byte for byte, those each writer makes on its own.
    #[test]
    fn cam_files_are_the_files_each_writer_makes_alone() {
        let smooth = oscar(
            0.010,
            &OscarParams {
                jumps: 2,
                stroke: 0.004,
                advance_fraction: 0.15,
                dwell_fraction: 0.02,
                blend: 0.0,
                rise_law: MotionLaw::Cycloidal,
                fall_law: MotionLaw::ModifiedSine,
            },
        )
        .unwrap();
        let lines = oscar(0.010, &OscarParams::paper(2, 0.0002)).unwrap();
        for law in [smooth, lines] {
            let surface = law.surface(0.0001).unwrap();
            let s = FileSettings {
                name: "cam".into(),
                body: CamBody {
                    inner_radius: 0.006,
                    outer_radius: 0.012,
                    base_height: 0.004,
                },
                tip_radius: 0.0001,
                inner_contact_radius: 0.009,
                outer_contact_radius: 0.011,
                jumps: Some(2),
                wire_radius: 0.0001,
                spark_gap: 0.00002,
                feed: gcode::DEFAULT_FEED,
                path_tolerance: 1e-6,
                table_step: 10f64.to_radians(),
                chordal_tolerance: 2e-6,
                fit_tolerance: crate::smooth::DEFAULT_FIT_TOLERANCE,
                solid_tolerance: step::DEFAULT_FIT_TOLERANCE,
            };
            let files = CamFiles::new(&law, &surface, &s).unwrap();
            let tool = s.wire_radius + s.spark_gap;
            let table = toolpath::machining_table_fitted(
                &surface,
                tool,
                s.path_tolerance,
                s.fit_tolerance,
                s.table_step,
            )
            .unwrap();
            assert_eq!(files.table, table);
            let nc = GcodeParams::new("cam", 0.004, s.wire_radius, s.spark_gap);
            assert_eq!(files.program, gcode::program(&table, &nc).unwrap());
            let mut params = DxfParams::new(0.009, 0.011, s.body, 0.0001);
            params.title = "cam".into();
            params.jumps = Some(2);
            assert_eq!(files.dxf, dxf::dxf_bytes(&law, &surface, &params).unwrap());
            let (_, _, drawn) = dxf::drawn_laws(&law, &surface, &params).unwrap();
            assert_eq!(files.geometry.drawing_deviation(), drawn);
            assert_eq!(
                files.geometry.fit_deviation(),
                crate::smooth::max_deviation(drawn, table.fit_deviation())
            );
            let mesh = stl::tessellate(&surface, &s.body, s.chordal_tolerance).unwrap();
            assert_eq!(
                files.mesh.to_binary_named("cam"),
                mesh.to_binary_named("cam")
            );
            let solid = step::CamSolid::new(&surface, &s.body, s.solid_tolerance).unwrap();
            assert_eq!(files.solid.to_step("cam"), solid.to_step("cam"));
            assert_eq!(
                files.contact.unwrap(),
                toolpath::contact_deviation(&surface, tool, 0.009, 0.011).unwrap()
            );
        }
    }
}
