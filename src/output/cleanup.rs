//! Temporary outputs that must not outlive the process: registered while they exist, removed
//! when SIGINT or SIGTERM arrives ([`remove_on_signals`]), and recognised by their name when a
//! process died without removing them (killed with SIGKILL, or by a power cut).
//!
//! Every temporary is named `.NAME.KIND-PID` beside its target `NAME`, where `KIND` is `tmp`
//! (a file or the output directory, renamed into place when complete) or `sweep` (a streamed
//! CSV or trace) and `PID` the writing process. Before a run creates one for `NAME`, it removes
//! the `.NAME.tmp-*` and `.NAME.sweep-*` entries whose process no longer exists (no
//! `/proc/PID`); a temporary of a live process, or of any other target, is left alone.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporaries that exist now, and whether the process is being stopped by a signal.
struct Registry {
    paths: Vec<PathBuf>,
    stopping: bool,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    paths: Vec::new(),
    stopping: false,
});

fn registry() -> std::sync::MutexGuard<'static, Registry> {
    // a panic while holding the lock leaves the list usable: recover it
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// The temporary name of kind `kind` (`tmp` or `sweep`) for the target `name` in `dir`.
pub fn temp_path(dir: &Path, name: &str, kind: &str) -> PathBuf {
    dir.join(format!(".{name}.{kind}-{}", std::process::id()))
}

/// [`temp_path`] for a new output, after removing the stale temporaries of `name` in `dir`
/// ([`remove_stale`]).
pub fn fresh_temp(dir: &Path, name: &str, kind: &str) -> PathBuf {
    remove_stale(dir, name);
    temp_path(dir, name, kind)
}

/// The error of an output refused because a signal is being handled.
fn stopping() -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::Interrupted, "stopped by a signal")
}

/// Creates the temporary `path` with `create`, registered so that a signal removes it. The
/// creation runs under the registry's lock, so a signal cannot slip between creating and
/// registering; once a signal is being handled nothing new is created (an interrupted error).
pub fn create<T>(
    path: &Path,
    create: impl FnOnce(&Path) -> std::io::Result<T>,
) -> std::io::Result<T> {
    let mut r = registry();
    if r.stopping {
        return Err(stopping());
    }
    let made = create(path)?;
    r.paths.push(path.to_path_buf());
    Ok(made)
}

/// Puts the temporary `path` into place with `rename` (which may first remove what it
/// replaces) and forgets it, under the registry's lock: a signal being handled either comes
/// first, and then nothing is renamed (an interrupted error; the handler removes the
/// temporary), or after, and then the target is complete and the handler leaves it alone.
pub fn commit(path: &Path, rename: impl FnOnce() -> std::io::Result<()>) -> std::io::Result<()> {
    let mut r = registry();
    if r.stopping {
        return Err(stopping());
    }
    let done = rename();
    r.paths.retain(|p| p != path);
    done
}

/// Forgets `path` (renamed into place, or removed by its owner).
pub fn release(path: &Path) {
    registry().paths.retain(|p| p != path);
}

/// Removes a file or a directory tree, tolerating entries created while it runs (a writer
/// still filling the directory) by trying again.
fn remove(path: &Path) {
    for _ in 0..20 {
        let gone = match std::fs::symlink_metadata(path) {
            Err(_) => true,
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(path).is_ok(),
            Ok(_) => std::fs::remove_file(path).is_ok(),
        };
        if gone {
            return;
        }
    }
}

/// Removes every registered temporary and stops new ones from being created. Returns the
/// number removed.
pub fn remove_all() -> usize {
    let mut r = registry();
    r.stopping = true;
    let paths = std::mem::take(&mut r.paths);
    for p in &paths {
        remove(p);
    }
    paths.len()
}

/// Whether `pid` names a process that exists (Linux: `/proc/PID`). Where `/proc` is not
/// mounted every process counts as alive, so nothing is removed.
fn alive(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes the temporaries for the target `name` in `dir` left by processes that no longer
/// exist. Returns the number removed; entries that cannot be read or removed are skipped.
pub fn remove_stale(dir: &Path, name: &str) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let prefix = format!(".{name}.");
    let mut removed = 0;
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(file) = file.to_str() else { continue };
        let Some(rest) = file.strip_prefix(&prefix) else {
            continue;
        };
        let pid = ["tmp-", "sweep-"]
            .iter()
            .find_map(|kind| rest.strip_prefix(kind))
            .and_then(|digits| digits.parse::<u32>().ok());
        if let Some(pid) = pid
            && !alive(pid)
        {
            remove(&entry.path());
            removed += 1;
        }
    }
    removed
}

/// Installs the handler of SIGINT and SIGTERM for a command-line program: on either, every
/// registered temporary is removed and the process then ends as the signal's default action
/// would (so the parent sees it killed by that signal). For the binary only: a library user
/// (a Python session, say) keeps its own signal handling.
pub fn remove_on_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("camforge-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                remove_all();
                // the default action of SIGINT and SIGTERM ends the process
                let _ = signal_hook::low_level::emulate_default_handler(signal);
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_temporaries_of_dead_processes_go_live_ones_stay() {
        let dir = std::env::temp_dir().join(format!("camforge-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        // a PID above the kernel's maximum (4194304) never names a process
        let dead = 4_194_305 + 17;
        std::fs::write(dir.join(format!(".s.csv.sweep-{dead}")), b"x").unwrap();
        std::fs::create_dir(dir.join(format!(".out.tmp-{dead}"))).unwrap();
        std::fs::write(dir.join(format!(".out.tmp-{dead}/cam.stl")), b"x").unwrap();
        let live = temp_path(&dir, "s.csv", "sweep");
        std::fs::write(&live, b"x").unwrap();
        std::fs::write(dir.join(format!(".other.csv.sweep-{dead}")), b"x").unwrap();
        std::fs::write(dir.join(".s.csv.sweep-notapid"), b"x").unwrap();
        assert_eq!(remove_stale(&dir, "s.csv"), 1);
        assert_eq!(remove_stale(&dir, "out"), 1);
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        let own = format!(".s.csv.sweep-{}", std::process::id());
        let mut want = vec![
            format!(".other.csv.sweep-{dead}"),
            ".s.csv.sweep-notapid".to_string(),
            own,
        ];
        want.sort();
        assert_eq!(left, want);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn registered_temporaries_are_removed_and_released_ones_kept() {
        let dir = std::env::temp_dir().join(format!("camforge-reg-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let a = temp_path(&dir, "a", "tmp");
        let b = temp_path(&dir, "b", "sweep");
        create(&a, |p| std::fs::create_dir(p)).unwrap();
        std::fs::write(a.join("x"), b"x").unwrap();
        create(&b, |p| std::fs::File::create(p)).unwrap();
        release(&b);
        // remove_all stops the process's own registry: check it on the two paths only
        let mut r = registry();
        let paths: Vec<PathBuf> = r
            .paths
            .iter()
            .filter(|p| p.starts_with(&dir))
            .cloned()
            .collect();
        r.paths.retain(|p| !p.starts_with(&dir));
        drop(r);
        assert_eq!(paths, vec![a.clone()]);
        for p in &paths {
            remove(p);
        }
        assert!(!a.exists());
        assert!(b.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
