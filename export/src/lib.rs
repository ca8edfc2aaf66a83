//! export: DXF drawings, STL and STEP solids, machining tables and G-code of cam laws
//! (DESIGN.md §6; the files and their hand checks: docs/export.md).
//!
//! Everything inside is SI (metres, radians); the files are in millimetres and degrees, and
//! say so (`$INSUNITS = 4` in the DXF, `theta_deg,axial_mm` in the CSV, mm in the STL's
//! header and the STEP's units, `G21` in the G-code), and state their frame ([`frame`]).
//!
//! - [`dxf`]: the developed pitch curve and cam surface as exact LINE and ARC entities (and,
//!   at the contact radii, ARCs fitted within 0.1 µm to the elliptical arcs), an end view of
//!   the ring, and the key parameters as text; reproducible byte for byte.
//! - [`stl`]: the cam ring as a closed, outward-facing 2-manifold mesh, tessellated
//!   adaptively to a chordal tolerance.
//! - [`step`]: the cam ring as one closed B-rep solid (STEP AP214): exact plane and
//!   cylinders, one ruled B-spline face per law piece.
//! - [`toolpath`]: the tool-centre path of a wire EDM or a 4-axis mill with a rotary axis, θ
//!   against axial position, spaced to a path tolerance, as CSV; and the error that path
//!   leaves away from the pitch radius. [`gcode`] writes the same rows as an RS-274 program.
//! - [`frame`]: the part frame every file states.
//!
//! ```
//! use camdesign::{oscar, MotionLaw, OscarParams};
//! use export::{CamBody, dxf, gcode, stl, toolpath};
//!
//! // The paper's single-jump cam with 0.15 mm blends, r_p = 10 mm, a 0.1 mm follower tip.
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714,
//!     blend: 0.00015, rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
//! }).unwrap();
//! let surface = law.surface(0.0001).unwrap();
//! let body = CamBody { inner_radius: 0.006, outer_radius: 0.012, base_height: 0.004 };
//!
//! let mesh = stl::tessellate(&surface, &body, 20e-6).unwrap();
//! mesh.validate().unwrap();
//! let exact = body.exact_volume(&surface);
//! assert!((mesh.volume() - exact).abs() < stl::volume_tolerance(&surface, &body, 20e-6));
//!
//! let params = dxf::DxfParams::new(0.009, 0.011, body, 0.0001);
//! let bytes = dxf::dxf_bytes(&law, &surface, &params).unwrap();
//! assert_eq!(bytes, dxf::dxf_bytes(&law, &surface, &params).unwrap()); // reproducible
//!
//! // a 0.1 mm wire with a 0.02 mm spark gap; straight moves within 1 µm of the exact path
//! let table = toolpath::machining_table(&surface, 0.00012, 1e-6, 10f64.to_radians()).unwrap();
//! assert!(table.to_csv().starts_with("theta_deg,axial_mm\n"));
//! assert!(table.deviation() <= 1e-6);
//! let nc = gcode::program(&table, &gcode::GcodeParams::new("cam", 0.004, 0.0001, 0.00002))
//!     .unwrap();
//! assert!(nc.contains("G21 G90"));
//! ```

mod body;
pub mod dxf;
mod error;
pub mod files;
pub mod frame;
pub mod gcode;
pub mod geometry;
mod plane;
pub mod smooth;
pub mod step;
pub mod stl;
mod tool;
pub mod toolpath;

pub use crate::body::{CamBody, MIN_WALL};
pub use crate::error::{ExportError, Quantity};
pub use crate::geometry::{GeometrySettings, ManufacturingGeometry};

/// Default chordal tolerance of the STL tessellation, m (2 µm).
pub const DEFAULT_TOLERANCE: f64 = 2e-6;
