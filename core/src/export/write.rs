//! Puts the exported files into a directory all together or not at all: they are
//! written into a fresh temporary directory beside the target first, then moved into
//! place by renames (one rename of the whole directory when the target does not exist
//! yet). On any failure nothing of the export is left behind.

use super::File;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Writes `files` into `dir` (created if missing; existing files of the same names are
/// replaced) and returns their paths.
pub fn write_all(dir: &Path, files: &[File]) -> Result<Vec<PathBuf>> {
    let staging = staging_dir(dir)?;
    let result = stage(&staging, files).and_then(|_| commit(&staging, dir, files));
    // Only the staging directory (and whatever of it is still there) is removed here.
    let _ = std::fs::remove_dir_all(&staging);
    result
}

/// An output-directory error naming the path and the cause.
fn unwritable(dir: &Path, cause: &std::io::Error) -> Error {
    Error::input(
        "--out",
        format!("cannot write the controller into \"{}\" ({cause})", dir.display()),
        "give a directory you can write to (it is created if its parent exists)",
    )
}

/// A new, empty directory next to `dir` (same file system, so renames are moves).
fn staging_dir(dir: &Path) -> Result<PathBuf> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = dir.file_name().map_or_else(|| "export".into(), |n| n.to_string_lossy().into_owned());
    let mut last = None;
    for attempt in 0..100 {
        let path = parent.join(format!(".{base}.export-{}-{attempt}", std::process::id()));
        match std::fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(unwritable(dir, &e)),
        }
    }
    Err(unwritable(dir, &last.unwrap_or_else(|| std::io::Error::other("no free temporary name"))))
}

fn stage(staging: &Path, files: &[File]) -> Result<()> {
    for f in files {
        std::fs::write(staging.join(&f.name), &f.contents).map_err(|e| unwritable(staging, &e))?;
    }
    Ok(())
}

/// Moves the staged files into `dir`; on a failure, takes back the ones already moved.
fn commit(staging: &Path, dir: &Path, files: &[File]) -> Result<Vec<PathBuf>> {
    let targets: Vec<PathBuf> = files.iter().map(|f| dir.join(&f.name)).collect();
    if !dir.exists() {
        std::fs::rename(staging, dir).map_err(|e| unwritable(dir, &e))?;
        return Ok(targets);
    }
    if !dir.is_dir() {
        let cause = std::io::Error::other("it is a file, not a directory");
        return Err(unwritable(dir, &cause));
    }
    for (i, (f, target)) in files.iter().zip(&targets).enumerate() {
        if let Err(e) = std::fs::rename(staging.join(&f.name), target) {
            for done in &targets[..i] {
                let _ = std::fs::remove_file(done);
            }
            return Err(unwritable(dir, &e));
        }
    }
    Ok(targets)
}
