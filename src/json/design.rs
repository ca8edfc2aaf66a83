//! The summary of `camforge design` and `camforge export`: what was written, and the verdict.

use serde::Serialize;

/// One file of the output directory.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct WrittenFile {
    /// File name, relative to the output directory.
    pub name: String,
    /// Its size, bytes.
    pub bytes: usize,
}

/// What `design` or `export` wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSummary {
    /// `design` or `export`.
    pub command: String,
    /// The output directory.
    pub out: String,
    /// The files written (the marker file aside), in the order they were made.
    pub files: Vec<WrittenFile>,
    /// One line: the verdict of the verification, or that none was run.
    pub verdict: String,
    /// The caveats of the report (real warnings), one line each.
    pub caveats: Vec<String>,
    /// Statistics of the written files (triangles, volumes, path deviations), one line each,
    /// as the report's files section states them.
    pub file_notes: Vec<String>,
    /// The largest certified deviation, mm, of the arc splines fitted to the smooth
    /// motion-law pieces (and their offsets) in the DXF and the machining path from the exact
    /// curves; `null` when the law has no smooth piece (or nothing was exported).
    pub fit_deviation_mm: Option<f64>,
}
