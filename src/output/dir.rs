//! The output directory of `design` and `export`: written into a temporary directory beside
//! the target and renamed into place, marked as camforge's so `--force` replaces only that.

use std::path::{Path, PathBuf};

use crate::error::OutputError;

/// A file of the output directory: its name (relative to the directory) and contents.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// File name, relative to the output directory.
    pub name: String,
    /// Contents.
    pub bytes: Vec<u8>,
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
pub fn write_dir(out: &Path, files: &[OutputFile], force: bool) -> anyhow::Result<()> {
    check_out(out, force)?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = out
        .file_name()
        .ok_or_else(|| OutputError(format!("--out {}: not a directory name", out.display())))?;
    let name = name.to_string_lossy();
    let tmp = super::cleanup::fresh_temp(&parent, &name, "tmp");
    let result = (|| -> std::io::Result<()> {
        // missing parents are made, like `mkdir -p` (the README's `--out out/NAME` needs it)
        std::fs::create_dir_all(&parent)?;
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp)?;
        }
        super::cleanup::create(&tmp, |p| std::fs::create_dir(p))?;
        std::fs::write(
            tmp.join(MARKER),
            b"written by camforge; `--force` may replace this directory\n",
        )?;
        for OutputFile { name: file, bytes } in files {
            std::fs::write(tmp.join(file), bytes)?;
        }
        super::cleanup::commit(&tmp, || {
            if out.exists() && force {
                std::fs::remove_dir_all(out)?;
            }
            std::fs::rename(&tmp, out)
        })
    })();
    super::cleanup::release(&tmp);
    if let Err(e) = result {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(OutputError(format!("cannot write {}: {e}", out.display())).into());
    }
    Ok(())
}
