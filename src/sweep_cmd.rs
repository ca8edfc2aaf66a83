//! `camforge sweep`: the paper's design-space maps of the ideal model, as CSV.

use std::io::IsTerminal;
use std::path::PathBuf;

use camdesign::sweep::{self, SweepPoint};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::output;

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
    /// Jump counts k: a list such as `1,2,3` or a range `1..3`.
    #[arg(long, default_value = "1,2,3")]
    pub jumps: String,
    /// Slider counts n: a list such as `5,12` or a range `3..24`.
    #[arg(long, default_value = "12")]
    pub sliders: String,
    /// Write the CSV here (atomically) instead of standard output.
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

/// Parses `1,2,5..8` into `[1, 2, 5, 6, 7, 8]`, each within `lo..=hi`.
pub fn parse_list(flag: &str, text: &str, lo: u64, hi: u64) -> Result<Vec<u64>, BadArgument> {
    let bad = |why: String| BadArgument(format!("--{flag} {text:?}: {why}"));
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (a, b) = match part.split_once("..") {
            Some((a, b)) => (a.trim(), b.trim().trim_start_matches('=')),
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

fn csv(points: &[SweepPoint]) -> String {
    let mut s = String::with_capacity(points.len() * 80);
    s += "jumps,sliders,retract,advance,asymmetry,mean_normalized,ripple_cv,peak_to_peak_normalized,peaks_per_rev\n";
    for p in points {
        let cv = if p.ripple_cv.is_finite() {
            format!("{:.9}", p.ripple_cv)
        } else {
            String::new()
        };
        s += &format!(
            "{},{},{:.6},{:.6},{:.6},{:.9},{},{:.9},{}\n",
            p.jumps,
            p.sliders,
            p.retract,
            p.advance,
            p.asymmetry(),
            p.mean_normalized,
            cv,
            p.peak_to_peak_normalized,
            p.peaks_per_rev
        );
    }
    s
}

/// Runs a sweep.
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
    let cells = jumps.len() * sliders.len() * if full { g * (g + 1) / 2 } else { g };
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(cells as u64);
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
    let points = if full {
        sweep::duty_map(g, &jumps, &sliders, &progress)
    } else {
        sweep::ripple_map(g, &jumps, &sliders, &progress)
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(path) = &common.svg {
        let svg = if ripple && !full {
            crate::plots::ripple_map_svg(&points, None)?
        } else {
            crate::plots::duty_map_svg(&points, None)?
        };
        output::write_atomic(path, svg.as_bytes())?;
    }
    output::emit(common.out.as_deref(), &csv(&points))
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
    }
}
