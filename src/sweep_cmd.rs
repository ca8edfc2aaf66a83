//! `camforge sweep`: the paper's design-space maps of the ideal model, as CSV.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, StdoutLock, Write};
use std::path::{Path, PathBuf};

use camdesign::sweep::{self, Lattice, SweepPoint};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::output::{self, OutputError};

/// Most grid cells (CSV rows) one sweep evaluates: `jumps × sliders × points per (k, n)`.
pub const MAX_SWEEP_CELLS: u64 = 10_000_000;

/// Which map.
#[derive(Debug, Subcommand)]
pub enum SweepKind {
    /// Mean normalised thrust over the (d_ret, d_adv) triangle (paper Fig. 5a).
    DutyMap(SweepArgs),
    /// Ripple cv over Δd (no dwell) × k × n (paper Fig. 5b); `--full-grid` sweeps the whole
    /// (d_ret, d_adv) triangle instead.
    Ripple(RippleArgs),
}

/// Common sweep options.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Grid points per axis.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=2001))]
    pub grid: u32,
    /// Jump counts k (1 to 360): a list such as `1,2,3` or a range `1..3`.
    #[arg(long, default_value = "1,2,3")]
    pub jumps: String,
    /// Slider counts n (1 to 1000): a list such as `5,12` or a range `3..24`.
    #[arg(long, default_value = "12")]
    pub sliders: String,
    /// Write the CSV here (streamed to a temporary file, renamed when complete) instead of
    /// standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the heat map as SVG (the first k and n of the sweep).
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Ripple sweep options.
#[derive(Debug, Args)]
pub struct RippleArgs {
    /// Common options.
    #[command(flatten)]
    pub common: SweepArgs,
    /// Sweep the whole (d_ret, d_adv) triangle, not only the dwell-free line.
    #[arg(long)]
    pub full_grid: bool,
}

/// A bad command-line value (exit code 2).
#[derive(Debug)]
pub struct BadArgument(pub String);

impl std::fmt::Display for BadArgument {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadArgument {}

/// Parses `1,2,5..8` (or `5..=8`) into `[1, 2, 5, 6, 7, 8]`, each within `lo..=hi`; an empty
/// item (`1,,2`, a trailing comma) is an error.
pub fn parse_list(flag: &str, text: &str, lo: u64, hi: u64) -> Result<Vec<u64>, BadArgument> {
    let bad = |why: String| BadArgument(format!("--{flag} {text:?}: {why}"));
    if text.trim().is_empty() {
        return Err(bad("give at least one value".into()));
    }
    let mut out = Vec::new();
    for (index, part) in text.split(',').map(str::trim).enumerate() {
        if part.is_empty() {
            return Err(bad(format!("item {} is empty", index + 1)));
        }
        let (a, b) = match part.split_once("..") {
            Some((a, b)) => (a.trim(), b.strip_prefix('=').unwrap_or(b).trim()),
            None => (part, part),
        };
        let a: u64 = a
            .parse()
            .map_err(|_| bad(format!("`{a}` is not a whole number")))?;
        let b: u64 = b
            .parse()
            .map_err(|_| bad(format!("`{b}` is not a whole number")))?;
        if a > b {
            return Err(bad(format!("range {a}..{b} is empty")));
        }
        if a < lo || b > hi {
            return Err(bad(format!("values must lie in {lo}..={hi}")));
        }
        out.extend(a..=b);
    }
    if out.is_empty() {
        return Err(bad("give at least one value".into()));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// A CSV or trace output streamed a piece at a time: to a temporary file beside the target,
/// renamed over it by [`Sink::finish`] (so no half-written file is ever left under the final
/// name, and the temporary is removed on any failure), or to standard output.
///
/// On standard output a reader that has gone away (a closed pipe) ends the output quietly,
/// as [`output::print`] does: [`Sink::reader_gone`] tells the producer to stop. Every other
/// write failure is an [`OutputError`] (exit code 2).
pub struct Sink {
    inner: SinkKind,
}

enum SinkKind {
    Stdout {
        out: BufWriter<StdoutLock<'static>>,
        gone: bool,
    },
    File {
        out: Option<BufWriter<File>>,
        tmp: PathBuf,
        path: PathBuf,
    },
}

impl Sink {
    /// Opens `path` (its temporary file, created at once, so a bad path fails before any
    /// work), or standard output when `path` is `None`.
    pub fn open(path: Option<&Path>) -> anyhow::Result<Sink> {
        let Some(path) = path else {
            return Ok(Sink {
                inner: SinkKind::Stdout {
                    out: BufWriter::with_capacity(1 << 16, std::io::stdout().lock()),
                    gone: false,
                },
            });
        };
        let cannot =
            |e: std::io::Error| OutputError(format!("cannot write {}: {e}", path.display()));
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let Some(name) = path.file_name() else {
            return Err(OutputError(format!("{} is not a file path", path.display())).into());
        };
        // not `write_atomic`'s temporary name: the two must never meet
        let tmp = dir.join(format!(
            ".{}.sweep-{}",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = File::create(&tmp).map_err(cannot)?;
        Ok(Sink {
            inner: SinkKind::File {
                out: Some(BufWriter::with_capacity(1 << 16, file)),
                tmp,
                path: path.to_path_buf(),
            },
        })
    }

    /// Whether standard output's reader has gone away (nothing more will be written).
    pub fn reader_gone(&self) -> bool {
        matches!(self.inner, SinkKind::Stdout { gone: true, .. })
    }

    /// Writes `bytes` (dropped quietly once the reader of standard output has gone).
    pub fn write_all(&mut self, bytes: &[u8]) -> anyhow::Result<()> {
        match &mut self.inner {
            SinkKind::Stdout { gone: true, .. } => Ok(()),
            SinkKind::Stdout { out, gone } => match out.write_all(bytes) {
                Ok(()) => Ok(()),
                Err(e) => stdout_error(e, gone),
            },
            SinkKind::File { out, tmp, path } => {
                let w = out.as_mut().expect("open until finished");
                w.write_all(bytes).map_err(|e| file_error(e, tmp, path))
            }
        }
    }

    /// Completes the output: flushes standard output, or flushes, syncs and renames the
    /// temporary file over the target.
    pub fn finish(mut self) -> anyhow::Result<()> {
        match &mut self.inner {
            SinkKind::Stdout { gone: true, .. } => Ok(()),
            SinkKind::Stdout { out, gone } => match out.flush() {
                Ok(()) => Ok(()),
                Err(e) => stdout_error(e, gone),
            },
            SinkKind::File { out, tmp, path } => {
                let w = out.take().expect("open until finished");
                let done = w
                    .into_inner()
                    .map_err(|e| e.into_error())
                    .and_then(|f| f.sync_all())
                    .and_then(|()| std::fs::rename(&tmp, &path));
                done.map_err(|e| file_error(e, tmp, path))
            }
        }
    }
}

impl Drop for Sink {
    fn drop(&mut self) {
        match &mut self.inner {
            // the buffer flushes itself, ignoring errors (already reported, or moot)
            SinkKind::Stdout { .. } => {}
            SinkKind::File { out, tmp, .. } => {
                if out.take().is_some() {
                    let _ = std::fs::remove_file(tmp);
                }
            }
        }
    }
}

fn stdout_error(e: std::io::Error, gone: &mut bool) -> anyhow::Result<()> {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        *gone = true;
        Ok(())
    } else {
        *gone = true;
        Err(OutputError(format!("cannot write to standard output: {e}")).into())
    }
}

fn file_error(e: std::io::Error, tmp: &Path, path: &Path) -> anyhow::Error {
    let _ = std::fs::remove_file(tmp);
    OutputError(format!("cannot write {}: {e}", path.display())).into()
}

/// The CSV header of a sweep.
const CSV_HEADER: &str = "jumps,sliders,retract,advance,asymmetry,mean_normalized,ripple_cv,peak_to_peak_normalized,peaks_per_rev\n";

fn csv_rows(points: &[SweepPoint]) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(points.len() * 80);
    for p in points {
        // writing to a String cannot fail
        let _ = write!(
            s,
            "{},{},{:.6},{:.6},{:.6},{:.9},",
            p.jumps,
            p.sliders,
            p.retract,
            p.advance,
            p.asymmetry(),
            p.mean_normalized
        );
        if p.ripple_cv.is_finite() {
            let _ = write!(s, "{:.9}", p.ripple_cv);
        }
        let _ = writeln!(s, ",{:.9},{}", p.peak_to_peak_normalized, p.peaks_per_rev);
    }
    s
}

/// [`csv_rows`] of a chunk on every core, in order.
fn csv_rows_parallel(points: &[SweepPoint]) -> Vec<String> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(points.len().div_ceil(4096))
        .max(1);
    if threads == 1 {
        return vec![csv_rows(points)];
    }
    std::thread::scope(|scope| {
        let parts: Vec<_> = points
            .chunks(points.len().div_ceil(threads))
            .map(|c| scope.spawn(move || csv_rows(c)))
            .collect();
        parts
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

/// Refuses a sweep of more than [`MAX_SWEEP_CELLS`] cells, naming the flags that set it.
fn check_cells(
    lattice: Lattice,
    grid: usize,
    jumps: usize,
    sliders: usize,
) -> Result<u64, BadArgument> {
    let per = lattice.points(grid);
    let cells = jumps as u64 * sliders as u64 * per;
    if cells > MAX_SWEEP_CELLS {
        let shape = match lattice {
            Lattice::Triangle => format!("{per} points of the --grid {grid} triangle"),
            Lattice::DwellFree => format!("{per} points of --grid {grid}"),
        };
        return Err(BadArgument(format!(
            "the sweep would evaluate {cells} grid cells ({jumps} --jumps × {sliders} --sliders × \
             {shape}), more than the limit of {MAX_SWEEP_CELLS}; give fewer --jumps or \
             --sliders values or a smaller --grid"
        )));
    }
    Ok(cells)
}

/// Marks the end of a sweep whose reader has gone.
#[derive(Debug)]
struct ReaderGone;

impl std::fmt::Display for ReaderGone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the reader of standard output has gone")
    }
}

impl std::error::Error for ReaderGone {}

/// Runs a sweep: checks its size, streams the CSV a chunk at a time, then writes the SVG.
pub fn run(kind: &SweepKind) -> anyhow::Result<()> {
    let (common, full, ripple) = match kind {
        SweepKind::DutyMap(a) => (a, true, false),
        SweepKind::Ripple(r) => (&r.common, r.full_grid, true),
    };
    let jumps: Vec<u32> = parse_list("jumps", &common.jumps, 1, 360)?
        .into_iter()
        .map(|v| v as u32)
        .collect();
    let sliders: Vec<usize> = parse_list("sliders", &common.sliders, 1, 1000)?
        .into_iter()
        .map(|v| v as usize)
        .collect();
    let g = common.grid as usize;
    let lattice = if full {
        Lattice::Triangle
    } else {
        Lattice::DwellFree
    };
    let cells = check_cells(lattice, g, jumps.len(), sliders.len())?;
    if let (Some(out), Some(svg)) = (&common.out, &common.svg)
        && same_file(out, svg)
    {
        return Err(BadArgument(format!(
            "--out and --svg are the same file {}: give each its own",
            out.display()
        ))
        .into());
    }
    let mut sink = Sink::open(common.out.as_deref())?;
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(cells);
        b.set_style(
            ProgressStyle::with_template("{msg} {bar:40} {pos}/{len} ({eta})")
                .expect("valid template"),
        );
        b.set_message(if ripple { "ripple sweep" } else { "duty map" });
        b
    });
    let progress = |done: usize| {
        if let Some(b) = &bar {
            b.set_position(done as u64);
        }
    };
    // the points the SVG draws: the first (k, n) of a triangle; for the dwell-free map the
    // first k over every n, or every k when there is one n (see `plots::ripple_map_svg`)
    let (k0, n0) = (jumps[0], sliders[0]);
    let drawn = |p: &SweepPoint| match lattice {
        Lattice::Triangle => p.jumps == k0 && p.sliders == n0,
        Lattice::DwellFree => sliders.len() == 1 || p.jumps == k0,
    };
    let mut kept: Vec<SweepPoint> = Vec::new();
    sink.write_all(CSV_HEADER.as_bytes())?;
    let streamed = sweep::for_each_chunk(
        sweep::cells(lattice, g, &jumps, &sliders),
        sweep::CHUNK,
        &progress,
        |points| -> anyhow::Result<()> {
            if common.svg.is_some() {
                kept.extend(points.iter().filter(|p| drawn(p)));
            }
            for t in &csv_rows_parallel(points) {
                sink.write_all(t.as_bytes())?;
            }
            // with `--svg` the map still needs every point: go on, the CSV rows are dropped
            if sink.reader_gone() && common.svg.is_none() {
                return Err(ReaderGone.into());
            }
            Ok(())
        },
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    match streamed {
        Err(e) if e.is::<ReaderGone>() => return Ok(()),
        other => other?,
    }
    // the SVG first: a bad --svg path then leaves no CSV behind
    if let Some(path) = &common.svg {
        let svg = if ripple && !full {
            crate::plots::ripple_map_svg(&kept, None)?
        } else {
            crate::plots::duty_map_svg(&kept, None)?
        };
        output::write_atomic(path, svg.as_bytes())?;
    }
    sink.finish()
}

/// Whether two output paths name the same file: equal as given, or the same file name in
/// the same (existing) directory.
fn same_file(a: &Path, b: &Path) -> bool {
    let dir = |p: &Path| {
        let d = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        d.canonicalize().ok()
    };
    a == b || (a.file_name() == b.file_name() && dir(a).is_some() && dir(a) == dir(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_list_accepts_lists_and_ranges() {
        assert_eq!(
            parse_list("n", "3..5,12", 1, 100).unwrap(),
            vec![3, 4, 5, 12]
        );
        assert_eq!(parse_list("n", "1..=2", 1, 100).unwrap(), vec![1, 2]);
        assert!(parse_list("n", "0", 1, 100).is_err());
        assert!(parse_list("n", "5..3", 1, 100).is_err());
        assert!(
            parse_list("n", "x", 1, 100)
                .unwrap_err()
                .to_string()
                .contains("not a whole number")
        );
        assert!(parse_list("n", "", 1, 100).is_err());
        assert_eq!(parse_list("n", " 2 , 1 ", 1, 100).unwrap(), vec![1, 2]);
    }

    #[test]
    fn parse_list_refuses_empty_items() {
        for (text, why) in [
            ("1,,2", "item 2 is empty"),
            ("1,2,", "item 3 is empty"),
            (",1", "item 1 is empty"),
            ("1, ,2", "item 2 is empty"),
            (" ", "give at least one value"),
            ("1..==3", "`=3` is not a whole number"),
            ("3..", "`` is not a whole number"),
        ] {
            let e = parse_list("jumps", text, 1, 360).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--jumps {text:?}: ")), "{e}");
            assert!(e.ends_with(why), "{text:?}: {e}");
        }
    }

    #[test]
    fn sweep_size_is_bounded() {
        assert_eq!(
            check_cells(Lattice::Triangle, 2001, 3, 1).unwrap(),
            6_009_003
        );
        assert_eq!(check_cells(Lattice::DwellFree, 101, 3, 22).unwrap(), 6_666);
        let e = check_cells(Lattice::Triangle, 101, 360, 1000)
            .unwrap_err()
            .to_string();
        assert!(e.contains("1854360000 grid cells"), "{e}");
        assert!(e.contains("limit of 10000000"), "{e}");
        for flag in ["--jumps", "--sliders", "--grid"] {
            assert!(e.contains(flag), "{e}");
        }
        // the largest sweep the flags allow does not overflow
        assert!(check_cells(Lattice::Triangle, 2001, 360, 1000).is_err());
    }
}
