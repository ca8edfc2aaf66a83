//! `sweep`: the paper's design-space maps of the ideal model, as CSV (and an SVG heat map).

use std::path::Path;

use capsule::sweep::{self, Lattice, SweepPoint};

use crate::error::BadArgument;
use crate::output::{self, Sink};

/// Most grid cells (CSV rows) one sweep evaluates: `jumps × sliders × points per (k, n)`.
pub const MAX_SWEEP_CELLS: u64 = 10_000_000;

/// Which map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepMap {
    /// Mean normalised thrust over the (d_ret, d_adv) triangle (paper Fig. 5a).
    DutyMap,
    /// Ripple cv over Δd (no dwell) × k × n (paper Fig. 5b), or the whole triangle.
    Ripple,
}

/// What `camforge sweep`'s flags set.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepOptions {
    /// Which map.
    pub map: SweepMap,
    /// Grid points per axis (the command line takes 2 to 2001).
    pub grid: usize,
    /// Jump counts k (see [`parse_list`]).
    pub jumps: Vec<u32>,
    /// Slider counts n.
    pub sliders: Vec<usize>,
    /// The ripple map over the whole (d_ret, d_adv) triangle, not only the dwell-free line
    /// (the duty map always covers the triangle).
    pub full_grid: bool,
}

impl SweepOptions {
    /// The lattice the options sweep.
    pub fn lattice(&self) -> Lattice {
        if self.map == SweepMap::DutyMap || self.full_grid {
            Lattice::Triangle
        } else {
            Lattice::DwellFree
        }
    }
}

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
pub fn check_cells(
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

/// The size of a sweep in grid cells (CSV rows), refused beyond [`MAX_SWEEP_CELLS`].
pub fn cells(options: &SweepOptions) -> Result<u64, BadArgument> {
    check_cells(
        options.lattice(),
        options.grid,
        options.jumps.len(),
        options.sliders.len(),
    )
}

/// Runs a sweep: checks its size, streams the CSV a chunk at a time to `out` (standard output
/// when `None`), then writes the SVG heat map to `svg`. `progress(done, total)` is told the
/// cells done.
pub fn sweep(
    options: &SweepOptions,
    out: Option<&Path>,
    svg: Option<&Path>,
    progress: &(dyn Fn(usize, u64) + Sync),
) -> anyhow::Result<()> {
    let (jumps, sliders, g) = (&options.jumps, &options.sliders, options.grid);
    if jumps.is_empty() || sliders.is_empty() {
        return Err(BadArgument(
            "a sweep needs at least one jump count and one slider count".into(),
        )
        .into());
    }
    let lattice = options.lattice();
    let total = cells(options)?;
    if let (Some(out), Some(svg)) = (out, svg)
        && same_file(out, svg)
    {
        return Err(BadArgument(format!(
            "--out and --svg are the same file {}: give each its own",
            out.display()
        ))
        .into());
    }
    let mut sink = Sink::open(out)?;
    let progress = |done: usize| progress(done, total);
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
        sweep::cells(lattice, g, jumps, sliders),
        sweep::CHUNK,
        &progress,
        |points| -> anyhow::Result<()> {
            if svg.is_some() {
                kept.extend(points.iter().filter(|p| drawn(p)));
            }
            for t in &csv_rows_parallel(points) {
                sink.write_all(t.as_bytes())?;
            }
            // with `--svg` the map still needs every point: go on, the CSV rows are dropped
            if sink.reader_gone() && svg.is_none() {
                return Err(ReaderGone.into());
            }
            Ok(())
        },
    );
    match streamed {
        Err(e) if e.is::<ReaderGone>() => return Ok(()),
        other => other?,
    }
    // the SVG first: a bad --svg path then leaves no CSV behind
    if let Some(path) = svg {
        let text = if options.map == SweepMap::Ripple && !options.full_grid {
            crate::plots::ripple_map_svg(&kept, None)?
        } else {
            crate::plots::duty_map_svg(&kept, None)?
        };
        output::write_atomic(path, text.as_bytes())?;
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
