//! The one error type of the library and its [`Category`]; located diagnostics for
//! checkers and the [`Location`] both use live in [`crate::diagnostic`] (re-exported here).
//!
//! Every error that comes from input bytes carries a [`Location`]: the source (a path or a
//! logical name such as `mem:` or `stdin`), the byte offset, and for text formats the
//! 1-based line and column. Parsers usually do not know the name of what they parse; the
//! caller that opened the source fills it in with [`Error::with_source`].

pub use crate::diagnostic::{Code, Diagnostic, Location, Severity};

/// A problem found in input bytes: where, what was expected and what was there instead.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FormatError {
    pub location: Location,
    pub expected: String,
    pub found: String,
}

/// The library's error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input is not what the format allows.
    #[error("{}: expected {}, found {}", .0.location, .0.expected, .0.found)]
    Format(Box<FormatError>),
    /// The input uses a part of the format this library does not implement.
    #[error("{location}: {what} is not supported")]
    Unsupported { location: Location, what: String },
    /// Reading or writing failed at the operating-system level.
    #[error("{name}: {source}")]
    Io {
        name: String,
        #[source]
        source: std::io::Error,
    },
    /// The operation needs a capability the caller did not enable (running commands,
    /// remote access). Nothing was executed.
    #[error("{0}")]
    NotPermitted(String),
    /// The caller passed something unusable (not a problem in a file).
    #[error("{0}")]
    Invalid(String),
}

/// The library's result.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error at a byte offset of the input.
    pub fn format(offset: u64, expected: impl Into<String>, found: impl Into<String>) -> Self {
        Error::Format(Box::new(FormatError {
            location: Location::at(offset),
            expected: expected.into(),
            found: found.into(),
        }))
    }

    /// An error at a full location.
    pub fn format_at(
        location: Location,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Self {
        Error::Format(Box::new(FormatError {
            location,
            expected: expected.into(),
            found: found.into(),
        }))
    }

    /// An unsupported feature at a byte offset.
    pub fn unsupported(offset: u64, what: impl Into<String>) -> Self {
        Error::Unsupported {
            location: Location::at(offset),
            what: what.into(),
        }
    }

    /// An I/O error on a named source. An `io::Error` that carries a located error of
    /// this crate (a corrupt compressed stream, a limit crossed inside a reader) gives that
    /// error back, named.
    pub fn io(name: impl Into<String>, source: std::io::Error) -> Self {
        let name = name.into();
        if !source.get_ref().is_some_and(|inner| inner.is::<Error>()) {
            return Error::Io { name, source };
        }
        let kind = source.kind();
        match source.into_inner().map(|inner| inner.downcast::<Error>()) {
            Some(Ok(e)) => e.with_source(&name),
            Some(Err(other)) => Error::Io {
                name,
                source: std::io::Error::new(kind, other),
            },
            None => Error::Io {
                name,
                source: std::io::Error::from(kind),
            },
        }
    }

    /// Names the source of a located error, unless it already has a name.
    pub fn with_source(mut self, name: &str) -> Self {
        if let Some(location) = self.location_mut() {
            if location.source.is_none() {
                location.source = Some(name.to_string());
            }
        }
        self
    }

    /// Moves a located error by `base` bytes (for errors found inside an embedded block).
    pub fn offset_by(mut self, base: u64) -> Self {
        if let Some(location) = self.location_mut() {
            location.offset += base;
        }
        self
    }

    /// The location, for errors that come from input bytes.
    pub fn location(&self) -> Option<&Location> {
        match self {
            Error::Format(e) => Some(&e.location),
            Error::Unsupported { location, .. } => Some(location),
            _ => None,
        }
    }

    fn location_mut(&mut self) -> Option<&mut Location> {
        match self {
            Error::Format(e) => Some(&mut e.location),
            Error::Unsupported { location, .. } => Some(location),
            _ => None,
        }
    }

    /// What kind of failure this is: the one classification that the CLI's exit codes and
    /// Python's exception classes both come from.
    pub fn category(&self) -> Category {
        match self {
            Error::Format(_) => Category::Input,
            Error::Unsupported { .. } => Category::Unsupported,
            Error::Io { source, .. } if source.kind() == std::io::ErrorKind::BrokenPipe => {
                Category::Closed
            }
            Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
                Category::NotFound
            }
            Error::Io { .. } => Category::Io,
            Error::NotPermitted(_) => Category::NotPermitted,
            Error::Invalid(_) => Category::Usage,
        }
    }

    /// True when the error is about the input's content (a finding in an input), as
    /// opposed to usage or I/O trouble.
    pub fn is_input_error(&self) -> bool {
        self.category().is_finding()
    }
}

/// The kinds of [`Error`], from [`Error::category`].
///
/// | category | CLI exit | Python exception |
/// |---|---|---|
/// | `Input` | 1 | `mayaio.FormatError` (a `ValueError`) |
/// | `Unsupported` | 1 | `mayaio.UnsupportedError` (a `FormatError`) |
/// | `Usage` | 2 | `ValueError` |
/// | `NotPermitted` | 2 | `PermissionError` |
/// | `NotFound` | 2 | `FileNotFoundError` |
/// | `Io` | 2 | `OSError` |
/// | `Closed` | 0 (the reader stopped: `mayaio ... \| head`) | `BrokenPipeError` |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Category {
    /// The input is not what its format allows.
    Input,
    /// The input uses a part of the format this library does not implement.
    Unsupported,
    /// The caller passed something unusable (bad arguments, an impossible value).
    Usage,
    /// A capability the caller did not enable (running commands, remote access).
    NotPermitted,
    /// A named input does not exist.
    NotFound,
    /// Reading or writing failed at the operating-system level.
    Io,
    /// The output was closed by its reader (a broken pipe).
    Closed,
}

impl Category {
    /// True for a finding in an input (exit status 1), false for trouble (exit status 2).
    pub fn is_finding(self) -> bool {
        matches!(self, Category::Input | Category::Unsupported)
    }
}

/// Describes up to 16 bytes for "found ..." parts of messages: printable tags as text,
/// anything else as hex.
pub fn describe_bytes(bytes: &[u8]) -> String {
    let shown = &bytes[..bytes.len().min(16)];
    let printable = !shown.is_empty() && shown.iter().all(|b| (0x20..0x7f).contains(b));
    let mut text = if printable {
        format!("\"{}\"", String::from_utf8_lossy(shown))
    } else {
        let hex: Vec<String> = shown.iter().map(|b| format!("{b:02x}")).collect();
        format!("bytes {}", hex.join(" "))
    };
    if bytes.len() > shown.len() {
        text.push_str(" ...");
    }
    if bytes.is_empty() {
        text = "end of input".to_string();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_source_offset_and_line() {
        let e =
            Error::format_at(Location::text(10, 2, 5), "';'", "end of file").with_source("a.ma");
        assert_eq!(
            e.to_string(),
            "a.ma:2:5 (byte 10): expected ';', found end of file"
        );
        let e = Error::format(7, "a tag", describe_bytes(&[0, 1])).with_source("x.iff");
        assert_eq!(
            e.to_string(),
            "x.iff: byte 7: expected a tag, found bytes 00 01"
        );
    }

    #[test]
    fn with_source_keeps_an_existing_name() {
        let e = Error::format(0, "a", "b")
            .with_source("inner")
            .with_source("outer");
        assert_eq!(e.location().unwrap().source.as_deref(), Some("inner"));
    }
}
