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
//! The temporary file has one fixed name per target, so a run killed mid-write (SIGKILL, power)
//! leaves at most one `.NAME.partial`, which the next write to NAME replaces; one younger than
//! [`STALE`] is taken to be another live writer's, and a per-process name is used beside it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A temporary file older than this is a dead writer's and may be replaced.
pub const STALE: Duration = Duration::from_secs(600);

/// The path a file for `path` is really written to: `path` itself, or the regular file a
/// symbolic link at `path` points to. An error if `path` exists and is not a regular file
/// (writing a device node or `/proc/self/fd/1` would replace it), or its directory does not
/// exist or cannot be written.
pub fn check_target(path: &Path) -> std::io::Result<PathBuf> {
    use std::io::{Error, ErrorKind};
    let target = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path)?,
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

/// Creates the temporary file for `target`: `.NAME.partial`, or, while a live writer (a file
/// younger than [`STALE`]) holds that, `.NAME.partial-PID`.
fn temp_for(target: &Path) -> std::io::Result<(PathBuf, std::fs::File)> {
    let name = target
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "no file name"))?
        .to_string_lossy()
        .into_owned();
    let dir = directory_of(target);
    let fixed = dir.join(format!(".{name}.partial"));
    let open_new = |p: &Path| {
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(p)
    };
    match open_new(&fixed) {
        Ok(f) => return Ok((fixed, f)),
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => return Err(e),
        Err(_) => {}
    }
    let stale = std::fs::metadata(&fixed)
        .and_then(|m| m.modified())
        .map(|t| t.elapsed().unwrap_or_default() > STALE)
        .unwrap_or(false);
    if stale {
        let _ = std::fs::remove_file(&fixed);
        if let Ok(f) = open_new(&fixed) {
            return Ok((fixed, f));
        }
    }
    let own = dir.join(format!(".{name}.partial-{}", std::process::id()));
    let f = std::fs::File::create(&own)?;
    Ok((own, f))
}

/// (temporary file, target) for an output at `path`: the target checked, the temporary file
/// created empty.
fn staged(path: &Path) -> std::io::Result<(PathBuf, PathBuf)> {
    let target = check_target(path)?;
    let (tmp, _file) = temp_for(&target)?;
    Ok((tmp, target))
}

/// Lets `write` fill a temporary file beside `path`, then renames it into place; on any error
/// the temporary file is removed and `path` is left untouched.
fn with_temp_file<E: From<std::io::Error>>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let (tmp, target) = staged(path)?;
    let result = write(&tmp).and_then(|_| std::fs::rename(&tmp, &target).map_err(E::from));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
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
    /// (temporary file, target).
    staged: Vec<(PathBuf, PathBuf)>,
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
        let (tmp, target) = staged(path)?;
        // Staged before it is written, so that a failure removes it on drop.
        self.staged.push((tmp.clone(), target));
        write(&tmp)
    }

    /// Renames every staged file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        while let Some((tmp, target)) = self.staged.first() {
            std::fs::rename(tmp, target)?;
            self.staged.remove(0);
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
