//! The bench references rendered so far in this run of the test binary,
//! shared between the tests that run `shgen bench`: a reference's cache file
//! is named by everything it depends on (the scene, the image size, the seed
//! and the strata), so a test that renders the same one again reads it.
//! The store lives only as long as the process, so a change to the
//! reference kernel is always rendered afresh.

use std::path::Path;
use std::sync::LazyLock;
use std::sync::atomic::{AtomicU64, Ordering};

static STORE: LazyLock<tempfile::TempDir> =
    LazyLock::new(|| tempfile::tempdir().expect("a temporary directory"));

fn is_reference(name: &str) -> bool {
    name.starts_with("reference-") && name.ends_with(".bin")
}

/// Copies every reference file of `from` that `to` lacks into `to`, each
/// through a name of its own, so that a reader never sees half a file.
fn copy_references(from: &Path, to: &Path) {
    static COPIES: AtomicU64 = AtomicU64::new(0);
    let Ok(entries) = std::fs::read_dir(from) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(text) = name.to_str() else { continue };
        if !is_reference(text) || to.join(&name).exists() {
            continue;
        }
        let partial = to.join(format!(
            ".{text}.{}",
            COPIES.fetch_add(1, Ordering::Relaxed)
        ));
        if std::fs::copy(entry.path(), &partial).is_ok() {
            std::fs::rename(&partial, to.join(&name)).expect("rename within a directory");
        }
    }
}

/// Before a bench run into `out`: the references other tests rendered.
pub fn lend(out: &Path) {
    std::fs::create_dir_all(out).expect("the bench's output directory");
    copy_references(STORE.path(), out);
}

/// After a bench run into `out`: its references, for the tests after it.
pub fn keep(out: &Path) {
    copy_references(out, STORE.path());
}
