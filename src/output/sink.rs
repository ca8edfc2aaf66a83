//! A CSV or trace streamed a piece at a time to a file (atomically) or standard output.

use std::fs::File;
use std::io::{BufWriter, StdoutLock, Write};
use std::path::{Path, PathBuf};

use crate::error::OutputError;

/// A CSV or trace output streamed a piece at a time: to a temporary file beside the target,
/// renamed over it by [`Sink::finish`] (so no half-written file is ever left under the final
/// name, and the temporary is removed on any failure), or to standard output.
///
/// On standard output a reader that has gone away (a closed pipe) ends the output quietly,
/// as [`print`](super::print) does: [`Sink::reader_gone`] tells the producer to stop. Every other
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
        let cannot = |e: std::io::Error| {
            OutputError(format!(
                "cannot write {}: {}",
                path.display(),
                crate::format::io_words(&e)
            ))
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let Some(name) = path.file_name() else {
            return Err(OutputError(format!("{} is not a file path", path.display())).into());
        };
        // not `write_atomic`'s temporary name: the two must never meet
        let name = name.to_string_lossy();
        let tmp = super::cleanup::fresh_temp(&dir, &name, "sweep");
        let file = super::cleanup::create(&tmp, |p| File::create(p)).map_err(cannot)?;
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
                    .and_then(|()| super::cleanup::commit(tmp, || std::fs::rename(&tmp, &path)));
                super::cleanup::release(tmp);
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
                    let _ = std::fs::remove_file(&*tmp);
                    super::cleanup::release(tmp);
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
        Err(OutputError(format!(
            "cannot write to standard output: {}",
            crate::format::io_words(&e)
        ))
        .into())
    }
}

fn file_error(e: std::io::Error, tmp: &Path, path: &Path) -> anyhow::Error {
    let _ = std::fs::remove_file(tmp);
    super::cleanup::release(tmp);
    OutputError(format!(
        "cannot write {}: {}",
        path.display(),
        crate::format::io_words(&e)
    ))
    .into()
}
