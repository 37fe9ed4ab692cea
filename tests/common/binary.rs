//! The one runner of the real `shgen` binary, as ripgrep's tests run theirs.

use std::ffi::OsStr;
use std::process::{Command, Output};

/// `shgen` ready to run, with a runtime directory so that the Vulkan loader
/// stays quiet.
pub fn command() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_shgen"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = std::env::temp_dir().join("shgen-xdg");
        std::fs::create_dir_all(&dir).expect("temporary directory");
        command.env("XDG_RUNTIME_DIR", dir);
    }
    command
}

/// Runs `shgen args…` to completion.
pub fn shgen<S: AsRef<OsStr>>(args: &[S]) -> Output {
    command().args(args).output().expect("shgen runs")
}

/// The exit code, and stderr, which must be one line.
pub fn failure(output: &Output) -> (i32, String) {
    let text = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(text.lines().count(), 1, "one line of error, got {text:?}");
    (output.status.code().expect("an exit code"), text)
}
