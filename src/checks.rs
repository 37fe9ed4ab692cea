//! Invariant checks that cost time: the IR after every pass, radicands in
//! lowest terms. They run in debug builds, and in any build when the
//! environment sets `SHGEN_CHECK_IR` (the test command does, so the release
//! test run makes them too).

use std::sync::OnceLock;

/// Whether the costly invariant checks run.
pub fn enabled() -> bool {
    static ENABLED: OnceLock<bool> = OnceLock::new();
    *ENABLED.get_or_init(|| {
        cfg!(debug_assertions) || std::env::var_os("SHGEN_CHECK_IR").is_some_and(|v| v != "0")
    })
}
