//! One error type for the whole crate. User mistakes are `Error`s with context
//! (file, line, key, face or vertex id); panics are bugs.

use std::path::PathBuf;

/// Everything limn can report to a user.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The scene file is malformed: parse error or invalid value. `location` is
    /// `file:line:column` where known, else the file name; `key` the dotted key path.
    #[error("{location}: {key}: {message}")]
    Scene {
        location: String,
        key: String,
        message: String,
    },
    /// A control cage is unusable (bad OBJ, bad tag, non-manifold, bad index ...).
    /// `what` names the face/vertex/edge, e.g. `face 12` or `edge (3, 7)`.
    #[error("{file}: {what}: {message}")]
    Cage {
        file: String,
        what: String,
        message: String,
    },
    /// An image could not be decoded / encoded.
    #[error("{path}: {message}")]
    Image { path: PathBuf, message: String },
    /// Bad command-line usage not caught by clap.
    #[error("{0}")]
    Usage(String),
    /// A bug or an environment failure that is not the user's fault.
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    /// Process exit code: 2 for user errors, 1 for internal failures.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Internal(_) => 1,
            _ => 2,
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    pub fn cage(file: impl Into<String>, what: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Cage {
            file: file.into(),
            what: what.into(),
            message: message.into(),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
