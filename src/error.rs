//! The one error type of the crate.

use ash::vk;

/// Everything that can go wrong, each variant naming what the user has to look at.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be parsed; `line` is 1-based when known.
    #[error("{path}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Load {
        path: String,
        line: Option<usize>,
        message: String,
    },
    /// A scene value or flag is out of range; the message names the key or flag.
    #[error("{0}")]
    Invalid(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// A Vulkan call failed; `call` names it.
    #[error("Vulkan call {call} failed: {result}")]
    Vulkan {
        call: &'static str,
        result: vk::Result,
    },
    /// No usable Vulkan loader or device.
    #[error("{0}")]
    NoDevice(String),
    /// The chosen backend does not implement what the scene or the options use (another
    /// backend does); the message names the feature and the backends that have it.
    #[error("{0}")]
    Unsupported(String),
    /// An invariant of the program itself failed (a bug, not a bad input).
    #[error("internal error: {0}")]
    Internal(String),
    /// Encoding the output image failed.
    #[error("{path}: cannot encode image: {message}")]
    Encode { path: String, message: String },
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(message: impl Into<String>) -> Self {
        Error::Invalid(message.into())
    }

    /// Shorthand for [`Error::Unsupported`].
    pub fn unsupported(message: impl Into<String>) -> Self {
        Error::Unsupported(message.into())
    }

    /// Shorthand for [`Error::Internal`].
    pub fn internal(message: impl Into<String>) -> Self {
        Error::Internal(message.into())
    }

    /// Shorthand for [`Error::Load`].
    pub fn load(path: impl Into<String>, line: Option<usize>, message: impl Into<String>) -> Self {
        Error::Load {
            path: path.into(),
            line,
            message: message.into(),
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
