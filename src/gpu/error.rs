use std::fmt;

use crate::error::Error;

/// No usable adapter, or none matching the requested name.
pub(super) fn no_adapter(message: impl fmt::Display) -> Error {
    Error::no_adapter(format!("no GPU adapter: {message}"))
}

/// The WGSL failed to parse or validate, or does not fit the job's bindings:
/// shgen wrote it, so this is a bug.
pub(super) fn shader(message: impl fmt::Display) -> Error {
    Error::internal(format!("shader error: {message}"))
}

/// Device creation, buffer allocation, dispatch or read-back failed.
pub(super) fn device(message: impl fmt::Display) -> Error {
    Error::device(format!("GPU device error: {message}"))
}

/// A wgpu error as one line. Its own Display is a multi-line tree of the same
/// cause chain, so the chain is walked instead.
pub(super) fn one_line(error: &wgpu::Error) -> String {
    match std::error::Error::source(error) {
        Some(cause) => cause_chain(cause),
        None => collapse_whitespace(&error.to_string()),
    }
}

/// `error` and its causes joined by ": ", each with whitespace collapsed.
fn cause_chain(error: &(dyn std::error::Error + 'static)) -> String {
    let mut parts = Vec::new();
    let mut cause = Some(error);
    while let Some(current) = cause {
        parts.push(collapse_whitespace(&current.to_string()));
        cause = current.source();
    }
    parts.join(": ")
}

fn collapse_whitespace(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// naga's own diagnostic for `wgsl` as "line:column: message", if naga rejects it.
pub(super) fn naga_diagnostic(wgsl: &str) -> Option<String> {
    let module = match naga::front::wgsl::parse_str(wgsl) {
        Ok(module) => module,
        Err(error) => return Some(located(error.location(wgsl), error.message())),
    };
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    );
    let error = validator.validate(&module).err()?;
    Some(located(
        error.location(wgsl),
        &cause_chain(error.as_inner()),
    ))
}

fn located(location: Option<naga::SourceLocation>, message: &str) -> String {
    let message = collapse_whitespace(message);
    match location {
        Some(at) => format!("{}:{}: {message}", at.line_number, at.line_position),
        None => message,
    }
}
