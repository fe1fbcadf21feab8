//! Writing output files atomically: a temporary file beside the target, renamed into place, so
//! an interrupted or failed run leaves nothing half-written.
//!
//! - [`check_target`]: before any work, that a path can take a file: its directory exists and
//!   is writable, and it is not a device, a FIFO or a directory (a regular file, or a symbolic
//!   link to one, which is written through).
//! - [`write_atomic`]: one file through `.NAME.partial` beside it.
//! - [`Batch`]: several files, all or none: each is written to its temporary file, and only
//!   when all are written are they renamed into place.
//!
//! The temporary file has one fixed name per target, `.NAME.partial`, held under an exclusive
//! advisory lock while it is written: a run killed mid-write (SIGKILL, power) leaves at most
//! that one file, and the kernel releases its lock, so the next write to NAME takes the file
//! over and renames it into place. Only while another live writer holds the lock is a
//! per-process `.NAME.partial-PID` used beside it; after each successful write, such files
//! whose writer is gone (their lock can be taken) are removed, in directories of at most
//! [`SWEEP_LIMIT`] entries.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The most entries a directory may hold for a write to look through it for dead writers'
/// `.NAME.partial-PID` files (a sweep's `points/` may hold many more, and is not searched).
pub const SWEEP_LIMIT: usize = 2048;

/// The path a file for `path` is really written to: `path` itself, or the regular file a
/// symbolic link at `path` points to. An error if `path` exists and is not a regular file
/// (writing a device node or `/proc/self/fd/1` would replace it), or its directory does not
/// exist or cannot be written.
pub fn check_target(path: &Path) -> std::io::Result<PathBuf> {
    use std::io::{Error, ErrorKind};
    let target = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path).map_err(|e| {
            Error::new(
                e.kind(),
                format!(
                    "a symbolic link to {} ({e}): give a regular file's path",
                    std::fs::read_link(path)
                        .map(|t| t.display().to_string())
                        .unwrap_or_else(|_| "something that cannot be read".into())
                ),
            )
        })?,
        Ok(_) => path.to_path_buf(),
        Err(e) if e.kind() == ErrorKind::NotFound => path.to_path_buf(),
        Err(e) => return Err(e),
    };
    match std::fs::metadata(&target) {
        Ok(m) if !m.is_file() => {
            let what = if m.is_dir() {
                "a directory"
            } else {
                "not a regular file (a device, FIFO or socket)"
            };
            return Err(Error::new(
                ErrorKind::InvalidInput,
                format!("{} is {what}: give a regular file's path", target.display()),
            ));
        }
        _ => {}
    }
    let dir = directory_of(&target);
    let m = std::fs::metadata(dir).map_err(|e| {
        Error::new(
            e.kind(),
            format!("its directory {} cannot be used: {e}", dir.display()),
        )
    })?;
    if !m.is_dir() {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("{} is not a directory", dir.display()),
        ));
    }
    check_writable(dir)?;
    Ok(target)
}

/// Whether files can be created in the existing directory `dir`: a probe file is created and
/// removed (permissions alone do not say, e.g. on a read-only mount). The probe's name is the
/// process' own, so nothing of the user's in `dir` can stand in its way.
pub fn check_writable(dir: &Path) -> std::io::Result<()> {
    use std::io::Error;
    let probe = dir.join(format!(".deburr-probe-{}", std::process::id()));
    std::fs::File::create(&probe)
        .map_err(|e| Error::new(e.kind(), format!("cannot write in {}: {e}", dir.display())))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Creates the temporary file for `target` and holds its lock: `.NAME.partial` (taken over
/// from a dead writer), or, while a live writer holds that one's lock, `.NAME.partial-PID`.
fn temp_for(target: &Path) -> std::io::Result<(PathBuf, std::fs::File)> {
    let name = target
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "no file name"))?
        .to_string_lossy()
        .into_owned();
    let dir = directory_of(target);
    let fixed = dir.join(format!(".{name}.partial"));
    let open = |p: &Path| {
        std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(p)
    };
    loop {
        let f = open(&fixed)?;
        match f.try_lock() {
            Ok(()) => {
                // A writer may have renamed the file into place between our open and our lock:
                // then the path names another (or no) file, and we start again.
                if same_file(&f, &fixed) {
                    f.set_len(0)?;
                    return Ok((fixed, f));
                }
            }
            Err(std::fs::TryLockError::WouldBlock) => break,
            Err(std::fs::TryLockError::Error(e)) => return Err(e),
        }
    }
    let own = dir.join(format!(".{name}.partial-{}", std::process::id()));
    let f = std::fs::File::create(&own)?;
    f.lock()?;
    Ok((own, f))
}

/// Whether the open file `f` is the file at `path` now.
fn same_file(f: &std::fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (f.metadata(), std::fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (f, path);
        true
    }
}

/// Removes the `.NAME.partial-PID` files beside `target` whose writer is gone (their lock can
/// be taken), in a directory of at most [`SWEEP_LIMIT`] entries; errors are ignored.
fn sweep_dead_partials(target: &Path) {
    let (Some(name), dir) = (target.file_name(), directory_of(target)) else {
        return;
    };
    let prefix = format!(".{}.partial-", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut seen = 0;
    let mut dead = Vec::new();
    for e in entries.flatten() {
        seen += 1;
        if seen > SWEEP_LIMIT {
            return;
        }
        let file = e.file_name();
        if !file.to_string_lossy().starts_with(&prefix) {
            continue;
        }
        let path = e.path();
        if let Ok(f) = std::fs::OpenOptions::new().write(true).open(&path) {
            if f.try_lock().is_ok() && same_file(&f, &path) {
                dead.push((path, f));
            }
        }
    }
    for (path, _held) in dead {
        let _ = std::fs::remove_file(path);
    }
}

/// (temporary file, its open handle holding the lock, target) for an output at `path`: the
/// target checked, the temporary file created empty.
fn staged(path: &Path) -> std::io::Result<(PathBuf, std::fs::File, PathBuf)> {
    let target = check_target(path)?;
    let (tmp, file) = temp_for(&target)?;
    Ok((tmp, file, target))
}

/// Lets `write` fill a temporary file beside `path`, then renames it into place; on any error
/// the temporary file is removed and `path` is left untouched.
fn with_temp_file<E: From<std::io::Error>>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let (tmp, lock, target) = staged(path)?;
    let result = write(&tmp).and_then(|_| std::fs::rename(&tmp, &target).map_err(E::from));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    drop(lock);
    if result.is_ok() {
        sweep_dead_partials(&target);
    }
    result
}

/// Writes `bytes` to `path` through a temporary file in the same directory.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    with_temp_file(path, |tmp| fill(tmp, bytes))
}

/// Fills the (already created) temporary file `tmp` with `bytes`, flushed to disk.
fn fill(tmp: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::OpenOptions::new().write(true).open(tmp)?;
    f.write_all(bytes)?;
    f.sync_all()
}

/// Several output files written all or none: [`Batch::add`] writes each to its temporary file,
/// [`Batch::commit`] renames them all into place; dropped uncommitted, the temporary files are
/// removed and no target is touched.
#[derive(Debug, Default)]
pub struct Batch {
    /// (temporary file, target), each temporary file's handle holding its lock.
    staged: Vec<(PathBuf, PathBuf)>,
    locks: Vec<std::fs::File>,
}

impl Batch {
    /// Stages `bytes` for `path`.
    pub fn add(&mut self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        self.add_with(path, |tmp| fill(tmp, bytes))
    }

    /// Stages what `write` puts into the temporary file it is given for `path`.
    pub fn add_with<E: From<std::io::Error>>(
        &mut self,
        path: &Path,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<(), E> {
        let (tmp, lock, target) = staged(path)?;
        // Staged before it is written, so that a failure removes it on drop.
        self.staged.push((tmp.clone(), target));
        self.locks.push(lock);
        write(&tmp)
    }

    /// Renames every staged file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        let mut done = Vec::new();
        while let Some((tmp, target)) = self.staged.first() {
            std::fs::rename(tmp, target)?;
            done.push(self.staged.remove(0).1);
        }
        self.locks.clear();
        for target in done {
            sweep_dead_partials(&target);
        }
        Ok(())
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        for (tmp, _) in &self.staged {
            let _ = std::fs::remove_file(tmp);
        }
    }
}
