//! One error type for the whole system: every error names the input it came from and what is
//! wrong with it, so a user can fix the file, the flag or the message that caused it.

use std::path::PathBuf;

/// Result alias used across ajar.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What went wrong, and with which input.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input (file, field, flag, message) holds a value that cannot be used.
    #[error("{input}: {fault}")]
    InvalidInput {
        /// Names the input: a file path, a field path such as `articulation.normal_base`, a flag.
        input: String,
        /// What is wrong with it.
        fault: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error (kept out of the source chain: the message already shows it).
        error: std::io::Error,
    },
    /// A request that is well formed but cannot be met (a target out of reach, a limit).
    #[error("{what}: {why}")]
    Infeasible {
        /// What was asked.
        what: String,
        /// Why it cannot be done.
        why: String,
    },
    /// The robot or its driver failed while being driven (a goal refused or aborted, a topic
    /// gone quiet, an interruption); the robot was told to stop. Not the task's fault: a stage
    /// that meets it reports the robot, not itself.
    #[error("{0}")]
    Robot(Box<Error>),
}

impl Error {
    /// Shorthand for [`Error::InvalidInput`].
    pub fn invalid(input: impl Into<String>, fault: impl Into<String>) -> Self {
        Error::InvalidInput {
            input: input.into(),
            fault: fault.into(),
        }
    }

    /// Shorthand for [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error,
        }
    }

    /// Marks `self` as the robot's or driver's fault ([`Error::Robot`]).
    pub fn of_robot(self) -> Self {
        match self {
            robot @ Error::Robot(_) => robot,
            other => Error::Robot(Box::new(other)),
        }
    }

    /// Whether this is the robot's or driver's fault.
    pub fn is_robot(&self) -> bool {
        matches!(self, Error::Robot(_))
    }

    /// Prefixes the input name with `context` (e.g. a file name around a field name).
    pub fn within(self, context: &str) -> Self {
        match self {
            Error::InvalidInput { input, fault } => Error::InvalidInput {
                input: format!("{context}: {input}"),
                fault,
            },
            Error::Infeasible { what, why } => Error::Infeasible {
                what: format!("{context}: {what}"),
                why,
            },
            Error::Robot(inner) => Error::Robot(Box::new(inner.within(context))),
            other => other,
        }
    }
}

/// Checks that every value is finite; `name` labels the input in the error.
pub fn ensure_finite(name: &str, values: &[f64]) -> Result<()> {
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(name, format!("value {bad} is not finite")));
    }
    Ok(())
}
