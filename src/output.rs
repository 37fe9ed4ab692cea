//! The one writer of output files: all or none, with the mode a plain
//! create would give.
//!
//! Every file is first written to a temporary beside its path; only when
//! all are written is each renamed into place, a file it replaces first
//! moved aside. If any step fails, the files already renamed are removed,
//! the replaced ones put back, and a folder made for them removed, so that
//! a failure leaves what was there. An output path that is a symbolic link
//! is replaced by a regular file, as a rename does; the link's target is
//! left alone. Any other existing path that is not a regular file (a
//! folder, a device, a FIFO, a socket) is refused and left alone, as are
//! two outputs that name one file. Commands run [`check_outputs`] and
//! [`check_output_folder`] before their work, so that a bad path fails at
//! once; the writers check again.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Writes `bytes` to `path`, as [`write_outputs`] does.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<()> {
    write_outputs(&[(path.to_path_buf(), bytes)])
}

/// Writes the named files into `directory`, created when missing (and
/// removed again if the writes fail), as [`write_outputs`] does.
pub fn write_into(directory: &Path, files: &[(String, &[u8])]) -> Result<()> {
    check_output_folder(directory)?;
    let created = first_missing_ancestor(directory);
    std::fs::create_dir_all(directory)
        .map_err(|e| Error::usage(format!("cannot create {}: {e}", directory.display())))?;
    let paths: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(name, bytes)| (directory.join(name), *bytes))
        .collect();
    let written = write_outputs(&paths);
    if written.is_err()
        && let Some(created) = created
    {
        // Only folders this call made, and only while empty.
        let mut folder = directory.to_path_buf();
        while folder.starts_with(&created) && std::fs::remove_dir(&folder).is_ok() {
            if !folder.pop() {
                break;
            }
        }
    }
    written
}

/// The outermost folder of `directory` that does not exist yet.
fn first_missing_ancestor(directory: &Path) -> Option<PathBuf> {
    let mut missing = None;
    for ancestor in directory.ancestors() {
        if ancestor.as_os_str().is_empty() || ancestor.exists() {
            break;
        }
        missing = Some(ancestor.to_path_buf());
    }
    missing
}

/// Checks that `directory` can receive outputs: missing (it is created
/// then), or a folder.
pub fn check_output_folder(directory: &Path) -> Result<()> {
    match std::fs::metadata(directory) {
        Ok(metadata) if !metadata.is_dir() => Err(Error::usage(format!(
            "cannot write into {}: it is not a folder",
            directory.display()
        ))),
        _ => Ok(()),
    }
}

/// Checks that every path of `paths` can be an output, before anything is
/// made: its folder exists, the path is missing, a regular file or a
/// symbolic link (replaced, its target left alone) to anything but a
/// folder, and no two paths name the same file (compared with their
/// folders canonicalised, so `x.json` and `./x.json` are one).
pub fn check_outputs(paths: &[&Path]) -> Result<()> {
    let refuse =
        |path: &Path, why: &str| Error::usage(format!("cannot write {}: {why}", path.display()));
    let mut seen: Vec<(PathBuf, &Path)> = Vec::with_capacity(paths.len());
    for &path in paths {
        if path.is_dir() {
            return Err(refuse(path, "it is a folder"));
        }
        match std::fs::symlink_metadata(path) {
            Ok(m) if !m.is_file() && !m.file_type().is_symlink() => {
                return Err(refuse(path, "it exists and is not a regular file"));
            }
            _ => {}
        }
        let folder = folder_of(path);
        if !folder.is_dir() {
            return Err(refuse(
                path,
                &format!("its folder {} does not exist", folder.display()),
            ));
        }
        let identity = identity(path);
        if let Some((_, first)) = seen.iter().find(|(other, _)| *other == identity) {
            return Err(Error::usage(format!(
                "cannot write both {} and {}: they name the same file",
                first.display(),
                path.display()
            )));
        }
        seen.push((identity, path));
    }
    Ok(())
}

/// The folder that holds `path`: `.` for a bare name.
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The file `path` names: its folder canonicalised, then its name (the
/// name itself is not followed, as a link there is replaced, not written
/// through).
fn identity(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match (absolute.parent(), absolute.file_name()) {
        (Some(folder), Some(name)) => folder
            .canonicalize()
            .map(|folder| folder.join(name))
            .unwrap_or(absolute),
        _ => absolute,
    }
}

/// Writes every file, all or none (see the module's documentation). A new
/// file gets the mode a plain create gives (0666 less the umask); a
/// replaced file keeps its mode.
pub fn write_outputs(files: &[(PathBuf, &[u8])]) -> Result<()> {
    let fail = |path: &Path, e: std::io::Error| {
        Error::usage(format!("cannot write {}: {e}", path.display()))
    };
    let paths: Vec<&Path> = files.iter().map(|(path, _)| path.as_path()).collect();
    check_outputs(&paths)?;
    let mut written = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let mut file = temporary_beside(path).map_err(|e| fail(path, e))?;
        file.write_all(bytes).map_err(|e| fail(path, e))?;
        written.push((file.into_temp_path(), path));
    }
    // Commit: each replaced file moved aside, then the new one renamed in.
    let mut committed: Vec<(&PathBuf, Option<tempfile::TempPath>)> = Vec::new();
    for (temporary, path) in written {
        let step = (|| {
            let backup = match std::fs::symlink_metadata(path) {
                Ok(_) => {
                    let backup = temporary_beside(path)?.into_temp_path();
                    std::fs::rename(path, &backup)?;
                    Some(backup)
                }
                Err(_) => None,
            };
            if let Err(e) = std::fs::rename(&temporary, path) {
                if let Some(backup) = &backup {
                    let _ = std::fs::rename(backup, path);
                }
                return Err(e);
            }
            Ok(backup)
        })();
        match step {
            Ok(backup) => committed.push((path, backup)),
            Err(e) => {
                roll_back(committed);
                return Err(fail(path, e));
            }
        }
    }
    // The backups are removed as they drop.
    Ok(())
}

/// Undoes the renames of `committed`: each new file removed, and the file
/// it replaced put back.
fn roll_back(committed: Vec<(&PathBuf, Option<tempfile::TempPath>)>) {
    for (path, backup) in committed.into_iter().rev() {
        let _ = std::fs::remove_file(path);
        if let Some(backup) = backup {
            let _ = std::fs::rename(&backup, path);
        }
    }
}

/// A temporary file beside `path`, with the mode `path` has, or else the
/// mode a plain create gives.
fn temporary_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let directory = folder_of(path);
    let existing = std::fs::metadata(path).ok().map(|m| m.permissions());
    let mut builder = tempfile::Builder::new();
    builder.prefix(".shgen-");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // The open applies the umask to this mode, as a plain create does.
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let file = builder.tempfile_in(directory)?;
    if let Some(permissions) = existing {
        file.as_file().set_permissions(permissions)?;
    }
    Ok(file)
}
