//! Error types and exit codes.
//!
//! Every error a user can cause (a bad file, a bad option, an impossible parameter) is an
//! [`Error::Input`] and exits with code 2; it prints as one line
//! `error: <file>: <what> — <what to do>`. Anything else is a bug in vdyn and exits with 1.

use std::path::Path;

/// The error type of the vdyn library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a file, a variable, a parameter or an option. Exit code 2.
    #[error("{source_name}: {what} — {todo}")]
    Input {
        /// The file (or option) at fault.
        source_name: String,
        /// What is wrong, with the numbers a user needs.
        what: String,
        /// What to do about it.
        todo: String,
    },
    /// Bad command-line usage that clap did not catch. Exit code 2.
    #[error("{0}")]
    Usage(String),
    /// A failure that is not the user's fault (a bug, or the disk). Exit code 1.
    #[error("internal error: {0}")]
    Internal(String),
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A bad-input error naming `source` (a path or an option).
    pub fn input(
        source: impl AsRef<str>,
        what: impl Into<String>,
        todo: impl Into<String>,
    ) -> Self {
        Error::Input {
            source_name: source.as_ref().to_string(),
            what: what.into(),
            todo: todo.into(),
        }
    }

    /// A bad-input error naming a path.
    pub fn file(path: &Path, what: impl Into<String>, todo: impl Into<String>) -> Self {
        Self::input(path.display().to_string(), what, todo)
    }

    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input { .. } | Error::Usage(_) => 2,
            Error::Internal(_) => 1,
        }
    }

    /// True for errors caused by the user's input.
    pub fn is_input(&self) -> bool {
        self.exit_code() == 2
    }
}
