use std::fmt;

/// Why a GPU operation failed. Displays as one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GpuError {
    /// No usable adapter, or none matching the requested name.
    NoAdapter(String),
    /// The WGSL failed to parse or validate, or does not fit the job's bindings.
    Shader(String),
    /// Device creation, buffer allocation, dispatch or read-back failed.
    Device(String),
}

impl GpuError {
    /// Process exit code for the CLI: 3 when no adapter is available, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        match self {
            GpuError::NoAdapter(_) => 3,
            GpuError::Shader(_) | GpuError::Device(_) => 1,
        }
    }
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(message) => write!(f, "no GPU adapter: {message}"),
            GpuError::Shader(message) => write!(f, "shader error: {message}"),
            GpuError::Device(message) => write!(f, "GPU device error: {message}"),
        }
    }
}

impl std::error::Error for GpuError {}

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
