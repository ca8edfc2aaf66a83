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
    // missing parents are made, like `mkdir -p` (the README's `--out out/NAME` needs it), and
    // removed again if the run fails (a failed run leaves nothing)
    let made = missing_ancestors(&parent);
    let result = (|| -> std::io::Result<()> {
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
        // deepest first, and only while empty: what another process put there stays
        for dir in &made {
            let _ = std::fs::remove_dir(dir);
        }
        return Err(OutputError(format!(
            "cannot write {}: {}",
            out.display(),
            crate::format::io_words(&e)
        ))
        .into());
    }
    Ok(())
}

/// The ancestors of `dir` (itself included) that do not exist, deepest first: what
/// `create_dir_all(dir)` would make.
fn missing_ancestors(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors()
        .filter(|p| !p.as_os_str().is_empty())
        .take_while(|p| std::fs::symlink_metadata(p).is_err())
        .map(Path::to_path_buf)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_dir_failure_removes_the_parents_it_made() {
        let root = std::env::temp_dir().join(format!("camforge-parents-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        let out = root.join("a/b/c");
        // a file in a subdirectory that does not exist: the write fails after the parents
        // `a` and `a/b` were made
        let files = [OutputFile {
            name: "missing/x.txt".into(),
            bytes: b"x".to_vec(),
        }];
        let err = write_dir(&out, &files, false).unwrap_err().to_string();
        assert!(err.contains("no such file"), "{err}");
        assert!(!err.contains("os error"), "{err}");
        assert!(!root.join("a").exists(), "the parent a/ was left behind");
        assert!(root.exists(), "an existing parent was removed");
        // the same output with good files: written, parents made
        let good = [OutputFile {
            name: "x.txt".into(),
            bytes: b"x".to_vec(),
        }];
        write_dir(&out, &good, false).unwrap();
        assert!(out.join("x.txt").is_file());
        std::fs::remove_dir_all(&root).unwrap();
    }
}
