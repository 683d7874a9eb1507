//! Parsing logical file names (flib `FLopen` conventions).

use std::fmt;
use std::path::{Path, PathBuf};

/// Where bytes come from or go to, parsed from a logical file name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LogicalName {
    /// An ordinary file.
    Path(PathBuf),
    /// `-`: standard input for reading, standard output for writing.
    Dash,
    Stdin,
    Stdout,
    Stderr,
    /// `fd:N`.
    Fd(u32),
    /// `mmap:path`.
    Mmap(PathBuf),
    /// `pipe:cmd args`, run by `sh -c`.
    Pipe(String),
    /// `host:path` or `user@host:path`, reached through `ssh`.
    Remote {
        user: Option<String>,
        host: String,
        path: String,
    },
}

impl LogicalName {
    /// Parses a name. A plain path that exists locally is always a path, even when it looks
    /// like `host:name`, so local files with colons keep working.
    pub fn parse(name: &str) -> crate::Result<LogicalName> {
        if name.is_empty() {
            return Err(crate::Error::Invalid("empty file name".into()));
        }
        match name {
            "-" => return Ok(LogicalName::Dash),
            "stdin" => return Ok(LogicalName::Stdin),
            "stdout" => return Ok(LogicalName::Stdout),
            "stderr" => return Ok(LogicalName::Stderr),
            _ => {}
        }
        if let Some(rest) = name.strip_prefix("fd:") {
            return match rest.parse::<u32>() {
                Ok(0) => Ok(LogicalName::Stdin),
                Ok(1) => Ok(LogicalName::Stdout),
                Ok(2) => Ok(LogicalName::Stderr),
                Ok(n) => Ok(LogicalName::Fd(n)),
                Err(_) => Err(crate::Error::Invalid(format!(
                    "{name}: fd: must be followed by a descriptor number"
                ))),
            };
        }
        if let Some(rest) = name.strip_prefix("mmap:") {
            return Ok(LogicalName::Mmap(PathBuf::from(rest)));
        }
        if let Some(rest) = name.strip_prefix("pipe:") {
            if rest.trim().is_empty() {
                return Err(crate::Error::Invalid(format!(
                    "{name}: pipe: needs a command"
                )));
            }
            return Ok(LogicalName::Pipe(rest.to_string()));
        }
        if name.starts_with("mem:") {
            return Err(crate::Error::Invalid(format!(
                "{name}: mem: addresses are not supported; pass in-memory bytes through the API"
            )));
        }
        // `host:path` unless a file has that name (the stat only for names that look so).
        if let Some(remote) = parse_remote(name) {
            if !Path::new(name).exists() {
                return Ok(remote);
            }
        }
        Ok(LogicalName::Path(PathBuf::from(name)))
    }

    /// The name's file-system path when it has one (for suffix checks and messages).
    pub fn path(&self) -> Option<&Path> {
        match self {
            LogicalName::Path(p) | LogicalName::Mmap(p) => Some(p),
            _ => None,
        }
    }

    /// The last component, used to decide compression by suffix.
    pub fn file_name(&self) -> Option<String> {
        match self {
            LogicalName::Path(p) | LogicalName::Mmap(p) => {
                p.file_name().map(|n| n.to_string_lossy().into_owned())
            }
            LogicalName::Remote { path, .. } => path.rsplit('/').next().map(str::to_string),
            _ => None,
        }
    }
}

/// `[user@]host:path` where host is a plausible host name of two or more characters (so
/// that `C:\file` stays a Windows path) and nothing before the colon is a path separator.
fn parse_remote(name: &str) -> Option<LogicalName> {
    let (before, path) = name.split_once(':')?;
    if path.is_empty() || before.contains('/') || before.contains('\\') {
        return None;
    }
    let (user, host) = match before.split_once('@') {
        Some((u, h)) if !u.is_empty() => (Some(u.to_string()), h),
        Some(_) => return None,
        None => (None, before),
    };
    let host_ok = host.len() >= 2
        && host
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'));
    host_ok.then(|| LogicalName::Remote {
        user,
        host: host.to_string(),
        path: path.to_string(),
    })
}

impl fmt::Display for LogicalName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LogicalName::Path(p) => write!(f, "{}", p.display()),
            LogicalName::Dash => f.write_str("-"),
            LogicalName::Stdin => f.write_str("stdin"),
            LogicalName::Stdout => f.write_str("stdout"),
            LogicalName::Stderr => f.write_str("stderr"),
            LogicalName::Fd(n) => write!(f, "fd:{n}"),
            LogicalName::Mmap(p) => write!(f, "mmap:{}", p.display()),
            LogicalName::Pipe(c) => write!(f, "pipe:{c}"),
            LogicalName::Remote { user, host, path } => match user {
                Some(u) => write!(f, "{u}@{host}:{path}"),
                None => write!(f, "{host}:{path}"),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_form() {
        let p = |s| LogicalName::parse(s).unwrap();
        assert_eq!(p("-"), LogicalName::Dash);
        assert_eq!(p("fd:0"), LogicalName::Stdin);
        assert_eq!(p("fd:7"), LogicalName::Fd(7));
        assert_eq!(p("mmap:a/b.iff"), LogicalName::Mmap("a/b.iff".into()));
        assert_eq!(p("pipe:cat x"), LogicalName::Pipe("cat x".into()));
        assert_eq!(
            p("bob@farm01:/renders/a.iff"),
            LogicalName::Remote {
                user: Some("bob".into()),
                host: "farm01".into(),
                path: "/renders/a.iff".into()
            }
        );
        assert_eq!(p("C:\\x.iff"), LogicalName::Path("C:\\x.iff".into()));
        assert_eq!(
            p("/abs/with:colon"),
            LogicalName::Path("/abs/with:colon".into())
        );
        assert_eq!(p("rel/dir:x"), LogicalName::Path("rel/dir:x".into()));
        assert!(LogicalName::parse("mem:0x1234").is_err());
        assert!(LogicalName::parse("fd:x").is_err());
        assert!(LogicalName::parse("pipe:  ").is_err());
    }
}
