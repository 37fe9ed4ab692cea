//! The one reader of the files a user names (scenes, zh tables, probes,
//! maps, shaders): only regular files, of bounded size, so that a FIFO
//! never blocks and `/dev/zero` is never read into memory. Every failure
//! is a one-line usage error naming the file.

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result, one_line};

/// The most bytes of a text input (a scene, a zh table, a probe, a shader).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// The usage error of a file that cannot be read.
fn unreadable(path: &Path, error: std::io::Error) -> Error {
    Error::usage(one_line(&format!(
        "cannot read {}: {error}",
        path.display()
    )))
}

/// Whether `path` is a regular file (after symbolic links), or why not.
pub fn regular_file(path: &Path) -> Result<std::fs::Metadata> {
    let name = path.display();
    let metadata = std::fs::metadata(path).map_err(|e| unreadable(path, e))?;
    if !metadata.is_file() {
        return Err(Error::usage(one_line(&format!(
            "{name} is not a regular file"
        ))));
    }
    Ok(metadata)
}

/// The bytes of the regular file `path`, at most `limit` of them.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let name = path.display();
    let too_large = || {
        Error::usage(one_line(&format!(
            "{name} is larger than the {} MiB shgen reads",
            limit >> 20
        )))
    };
    if regular_file(path)?.len() > limit {
        return Err(too_large());
    }
    let file = std::fs::File::open(path).map_err(|e| unreadable(path, e))?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| unreadable(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file `path`, at most [`MAX_TEXT_BYTES`].
pub fn read_text(path: &Path) -> Result<String> {
    String::from_utf8(read_bytes(path, MAX_TEXT_BYTES)?)
        .map_err(|_| Error::usage(one_line(&format!("{} is not UTF-8 text", path.display()))))
}
