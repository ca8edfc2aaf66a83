//! Output files written atomically: to a temporary file beside the target, then renamed, so
//! no half-written file is ever left under the final name; streamed outputs ([`Sink`]); the
//! output directory of `design` ([`write_dir`], with its marker and the `--force` rules).

use std::io::Write;
use std::path::Path;

use anyhow::Context;

pub use self::dir::{MARKER, OutputFile, check_out, write_dir};
pub use self::sink::Sink;
use crate::error::OutputError;

pub mod cleanup;
mod dir;
mod sink;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file path", path.display()))?;
    let name = name.to_string_lossy();
    let tmp = cleanup::fresh_temp(&dir, &name, "tmp");
    let result = (|| -> std::io::Result<()> {
        let mut f = cleanup::create(&tmp, |p| std::fs::File::create(p))?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        cleanup::commit(&tmp, || std::fs::rename(&tmp, path))
    })();
    cleanup::release(&tmp);
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(OutputError(format!(
            "cannot write {}: {}",
            path.display(),
            crate::format::io_words(&e)
        ))
        .into());
    }
    Ok(())
}

/// Writes to `path`, or to standard output when `path` is `None` (see [`print()`]).
pub fn emit(path: Option<&Path>, text: &str) -> anyhow::Result<()> {
    match path {
        Some(p) => write_atomic(p, text.as_bytes()),
        None => print(text),
    }
}

/// Writes `text` to standard output and flushes it. A reader that has gone away (a closed
/// pipe, as `camforge analyze … | head` does) is not an error: the rest is dropped quietly,
/// as other command-line tools do. Any other failure (a full disk, say) is an
/// [`OutputError`] (exit code 2), never a panic as `println!` would give.
pub fn print(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(OutputError(format!(
            "cannot write to standard output: {}",
            crate::format::io_words(&e)
        ))
        .into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_atomic_replaces_and_leaves_no_temp() {
        let dir = std::env::temp_dir().join(format!("camforge-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        assert!(write_atomic(&dir.join("missing/x.csv"), b"x").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
