//! The one writer of output files: atomic, all or none, with the mode a
//! plain create would give.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<()> {
    write_outputs(&[(path.to_path_buf(), bytes)])
}

/// Writes the named files into `directory`, created when missing, as
/// [`write_outputs`] does.
pub fn write_into(directory: &Path, files: &[(String, &[u8])]) -> Result<()> {
    std::fs::create_dir_all(directory)
        .map_err(|e| Error::usage(format!("cannot create {}: {e}", directory.display())))?;
    let paths: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(name, bytes)| (directory.join(name), *bytes))
        .collect();
    write_outputs(&paths)
}

/// Writes every file atomically, and none unless all could be written: each
/// goes to a temporary file beside its path first, and only then is every
/// temporary renamed into place. A new file gets the mode a plain create
/// gives (0666 less the umask); a replaced file keeps its mode.
pub fn write_outputs(files: &[(PathBuf, &[u8])]) -> Result<()> {
    let fail = |path: &Path, e: std::io::Error| {
        Error::usage(format!("cannot write {}: {e}", path.display()))
    };
    let mut written = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let directory = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut file = temporary_beside(path, directory).map_err(|e| fail(path, e))?;
        file.write_all(bytes).map_err(|e| fail(path, e))?;
        written.push((file, path));
    }
    for (file, path) in written {
        file.persist(path).map_err(|e| fail(path, e.error))?;
    }
    Ok(())
}

/// A temporary file in `directory` for `path`, with the mode `path` has,
/// or else the mode a plain create gives.
fn temporary_beside(path: &Path, directory: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let existing = std::fs::metadata(path).ok().map(|m| m.permissions());
    let mut builder = tempfile::Builder::new();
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
