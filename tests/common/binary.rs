//! The one runner of the real `shgen` binary, as ripgrep's tests run theirs.

use std::ffi::OsStr;
use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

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

/// What a run cost: its wall time, its CPU time (user and system, every
/// thread) and its peak resident memory.
pub struct Cost {
    pub wall: Duration,
    pub cpu: Duration,
    pub peak_bytes: u64,
}

/// Runs `shgen args…` to completion, and what it cost (wait4's rusage of
/// that child alone, so that other tests' children do not count).
// wait4 reaps the child, which `Child::wait` would do without its rusage.
#[allow(clippy::zombie_processes)]
pub fn shgen_measured<S: AsRef<OsStr>>(args: &[S]) -> (Output, Cost) {
    let started = Instant::now();
    let mut child = command()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("shgen runs");
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            pipe.read_to_end(&mut bytes).expect("the pipe reads");
            bytes
        })
    };
    let stdout = drain(Box::new(child.stdout.take().expect("piped")));
    let stderr = drain(Box::new(child.stderr.take().expect("piped")));
    let mut status = 0;
    // SAFETY: rusage is plain data that wait4 fills; the pid is our child's,
    // reaped here rather than by `Child::wait`.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4 on shgen");
    let output = Output {
        status: std::process::ExitStatus::from_raw(status),
        stdout: stdout.join().expect("stdout"),
        stderr: stderr.join().expect("stderr"),
    };
    let time = |t: libc::timeval| Duration::new(t.tv_sec as u64, t.tv_usec as u32 * 1000);
    let cost = Cost {
        wall: started.elapsed(),
        cpu: time(usage.ru_utime) + time(usage.ru_stime),
        // Linux gives ru_maxrss in KiB.
        peak_bytes: usage.ru_maxrss as u64 * 1024,
    };
    (output, cost)
}

/// Standard output of a run that must have succeeded (else its stderr).
pub fn success(output: &Output) -> String {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout.clone()).expect("UTF-8 output")
}

/// The exit code, and stderr, which must be one line.
pub fn failure(output: &Output) -> (i32, String) {
    let text = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(text.lines().count(), 1, "one line of error, got {text:?}");
    (output.status.code().expect("an exit code"), text)
}
