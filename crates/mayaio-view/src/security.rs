//! What keeps the viewer to itself: the access token, the `Host` allow-list (against DNS
//! rebinding), and the roots that confine every file it opens.

use std::path::{Component, Path, PathBuf};

/// A random access token: 32 bytes from the operating system, as 64 hex digits.
pub fn new_token() -> std::io::Result<String> {
    let mut bytes = [0u8; 32];
    getrandom::fill(&mut bytes).map_err(|e| std::io::Error::other(e.to_string()))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Compares two tokens in time that depends only on their lengths.
pub fn same_token(given: &str, expected: &str) -> bool {
    let (a, b) = (given.as_bytes(), expected.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// The `Host` header values the server answers to: its own address with its port
/// (`127.0.0.1:8080`, and `localhost:8080` / `[::1]:8080` for loopback binds), and the
/// `--bind` name.
#[derive(Debug, Clone)]
pub struct HostAllow {
    allowed: Vec<String>,
}

impl HostAllow {
    pub fn new(bind_name: &str, addr: std::net::SocketAddr) -> HostAllow {
        let port = addr.port();
        let mut allowed = vec![format!("{}:{port}", host_of(addr.ip()))];
        let named = if bind_name.contains(':') && !bind_name.starts_with('[') {
            format!("[{bind_name}]:{port}")
        } else {
            format!("{bind_name}:{port}")
        };
        allowed.push(named);
        if addr.ip().is_loopback() {
            allowed.push(format!("localhost:{port}"));
            allowed.push(format!("127.0.0.1:{port}"));
            allowed.push(format!("[::1]:{port}"));
        }
        for a in &mut allowed {
            a.make_ascii_lowercase();
        }
        allowed.sort();
        allowed.dedup();
        HostAllow { allowed }
    }

    /// True when a request's `Host` header names this server.
    pub fn permits(&self, host: Option<&str>) -> bool {
        match host {
            Some(h) => {
                let h = h.trim().to_ascii_lowercase();
                self.allowed.contains(&h)
            }
            None => false,
        }
    }

    pub fn names(&self) -> &[String] {
        &self.allowed
    }
}

fn host_of(ip: std::net::IpAddr) -> String {
    match ip {
        std::net::IpAddr::V4(v4) => v4.to_string(),
        std::net::IpAddr::V6(v6) => format!("[{v6}]"),
    }
}

/// Why a path was refused.
#[derive(Debug, thiserror::Error)]
pub enum PathRefused {
    #[error("'{0}': '..', '.' and empty components are not accepted")]
    Traversal(String),
    #[error("'{0}' is not inside the paths given to `mayaio view`")]
    Outside(String),
    #[error("'{0}': {1}")]
    Missing(String, std::io::Error),
}

/// The directories and files given on the command line; every file the server opens must
/// resolve (symlinks followed) to one of them or to something inside a directory among
/// them.
#[derive(Debug, Clone, Default)]
pub struct Roots {
    /// Canonical paths: directories (anything below them is allowed) ...
    dirs: Vec<PathBuf>,
    /// ... and single files (only themselves).
    files: Vec<PathBuf>,
}

impl Roots {
    /// Adds a root (a directory, or a file); the path must exist.
    pub fn add(&mut self, path: &Path) -> std::io::Result<PathBuf> {
        let canon = std::fs::canonicalize(path)?;
        if canon.is_dir() {
            self.dirs.push(canon.clone());
        } else {
            self.files.push(canon.clone());
        }
        Ok(canon)
    }

    /// True when the canonical path `canon` is a root file or lies under a root directory.
    pub fn contains(&self, canon: &Path) -> bool {
        self.files.iter().any(|f| f == canon) || self.dirs.iter().any(|d| canon.starts_with(d))
    }

    /// Resolves a path a client asked for (relative to a root directory, or absolute) to
    /// a canonical path inside the roots. `..`, `.` and empty components are refused before
    /// anything touches the file system; symlinks are followed and the target must be
    /// inside the roots too.
    pub fn resolve(&self, requested: &str) -> Result<PathBuf, PathRefused> {
        let p = Path::new(requested);
        let bad = requested.is_empty()
            || requested.contains('\0')
            || requested
                .split(['/', '\\'])
                .skip(1)
                .any(|c| c.is_empty() || c == "." || c == "..")
            || p.components()
                .any(|c| matches!(c, Component::ParentDir | Component::CurDir));
        if bad {
            return Err(PathRefused::Traversal(requested.to_string()));
        }
        let candidates: Vec<PathBuf> = if p.is_absolute() {
            vec![p.to_path_buf()]
        } else {
            self.dirs
                .iter()
                .map(|d| d.join(p))
                .chain(
                    self.files
                        .iter()
                        .filter(|f| f.file_name().is_some_and(|n| n == p.as_os_str()))
                        .cloned(),
                )
                .collect()
        };
        let mut last_err = None;
        for c in candidates {
            match std::fs::canonicalize(&c) {
                Ok(canon) if self.contains(&canon) => return Ok(canon),
                Ok(_) => return Err(PathRefused::Outside(requested.to_string())),
                Err(e) => last_err = Some(e),
            }
        }
        match last_err {
            Some(e) => Err(PathRefused::Missing(requested.to_string(), e)),
            None => Err(PathRefused::Outside(requested.to_string())),
        }
    }

    /// How a canonical path is shown to clients: relative to the root directory holding
    /// it (or the file name of a root file); never an absolute path outside the roots.
    pub fn display(&self, canon: &Path) -> String {
        if let Some(d) = self
            .dirs
            .iter()
            .filter(|d| canon.starts_with(d))
            .max_by_key(|d| d.as_os_str().len())
        {
            let rel = canon.strip_prefix(d).unwrap_or(canon);
            let base = d.file_name().map(|n| n.to_string_lossy().to_string());
            return match (base, rel.as_os_str().is_empty()) {
                (Some(b), true) => b,
                (Some(b), false) => format!("{b}/{}", rel.to_string_lossy()),
                (None, _) => rel.to_string_lossy().to_string(),
            };
        }
        canon
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens() {
        let a = new_token().unwrap();
        let b = new_token().unwrap();
        assert_eq!(a.len(), 64);
        assert_ne!(a, b);
        assert!(same_token(&a, &a.clone()));
        assert!(!same_token(&a, &b));
        assert!(!same_token("", &a));
    }

    #[test]
    fn hosts() {
        let addr: std::net::SocketAddr = "127.0.0.1:8123".parse().unwrap();
        let h = HostAllow::new("127.0.0.1", addr);
        assert!(h.permits(Some("127.0.0.1:8123")));
        assert!(h.permits(Some("LOCALHOST:8123")));
        assert!(!h.permits(Some("127.0.0.1")));
        assert!(!h.permits(Some("evil.example:8123")));
        assert!(!h.permits(Some("127.0.0.1:8124")));
        assert!(!h.permits(None));
        let addr: std::net::SocketAddr = "0.0.0.0:80".parse().unwrap();
        let h = HostAllow::new("farm12", addr);
        assert!(h.permits(Some("farm12:80")));
        assert!(!h.permits(Some("localhost:80")));
    }

    #[test]
    fn confinement() {
        let dir = tempfile::tempdir().unwrap();
        let inside = dir.path().join("in");
        std::fs::create_dir(&inside).unwrap();
        std::fs::write(inside.join("a.iff"), b"x").unwrap();
        std::fs::write(dir.path().join("secret.txt"), b"x").unwrap();
        let mut roots = Roots::default();
        roots.add(&inside).unwrap();
        assert!(roots.resolve("a.iff").is_ok());
        assert!(matches!(
            roots.resolve("../secret.txt"),
            Err(PathRefused::Traversal(_))
        ));
        assert!(matches!(
            roots.resolve(&dir.path().join("secret.txt").to_string_lossy()),
            Err(PathRefused::Outside(_))
        ));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.path().join("secret.txt"), inside.join("link")).unwrap();
            assert!(matches!(
                roots.resolve("link"),
                Err(PathRefused::Outside(_))
            ));
        }
        assert!(matches!(
            roots.resolve("nope"),
            Err(PathRefused::Missing(..))
        ));
    }
}
