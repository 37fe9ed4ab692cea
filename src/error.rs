//! The one error type of shgen: a one-line message and a kind. The kind
//! alone decides the process exit code, in [`ErrorKind::exit_code`].

use std::fmt;

/// What went wrong, as far as the caller can act on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// Bad arguments, options, files or scenes: the caller can fix the request.
    Usage,
    /// No GPU adapter, or none matching the requested name.
    NoAdapter,
    /// The device failed: creation, allocation, compilation, dispatch or read-back.
    Device,
    /// A bug in shgen: generated code that does not parse, a broken invariant.
    Internal,
}

impl ErrorKind {
    /// The process exit code of a failure of this kind: 2, 3, 1 and 1.
    pub fn exit_code(self) -> i32 {
        match self {
            ErrorKind::Usage => 2,
            ErrorKind::NoAdapter => 3,
            ErrorKind::Device | ErrorKind::Internal => 1,
        }
    }
}

/// A failure with a one-line message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// What failed, which sets the exit code.
    pub kind: ErrorKind,
    /// One line, ready to print.
    pub message: String,
}

/// shgen's results.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error whose message is one line whatever it quotes: control
    /// characters and line separators are escaped (`\n`, `\u{2028}`).
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Error {
        Error {
            kind,
            message: one_line(&message.into()),
        }
    }

    /// Bad input: arguments, files or scenes (exit 2).
    pub fn usage(message: impl Into<String>) -> Error {
        Error::new(ErrorKind::Usage, message)
    }

    /// No GPU adapter or driver to run on (exit 3).
    pub fn no_adapter(message: impl Into<String>) -> Error {
        Error::new(ErrorKind::NoAdapter, message)
    }

    /// The device failed (exit 1).
    pub fn device(message: impl Into<String>) -> Error {
        Error::new(ErrorKind::Device, message)
    }

    /// A bug in shgen (exit 1).
    pub fn internal(message: impl Into<String>) -> Error {
        Error::new(ErrorKind::Internal, message)
    }

    /// The same failure, its message after `context` and ": ".
    pub fn context(self, context: impl fmt::Display) -> Error {
        Error {
            message: one_line(&format!("{context}: {}", self.message)),
            ..self
        }
    }

    /// The process's exit code for this error: its kind's.
    pub fn exit_code(&self) -> i32 {
        self.kind.exit_code()
    }
}

/// `text` with every character that could end a line or a comment in a
/// terminal or a shader (control characters, NEL, U+2028, U+2029) escaped.
pub fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            c if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}') => {
                c.escape_default().to_string()
            }
            c => c.to_string(),
        })
        .collect()
}

/// `text` to quote in a message: whole up to 40 characters, else its first
/// 40 and how many it has, so that a huge input makes a short line.
pub fn excerpt(text: &str) -> String {
    const SHOWN: usize = 40;
    match text.char_indices().nth(SHOWN) {
        None => text.to_string(),
        Some((end, _)) => format!("{}… ({} characters)", &text[..end], text.chars().count()),
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}
