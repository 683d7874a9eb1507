//! Search paths for read access (flib `FLsetpath` / `FLaddpath`).

use std::path::{Path, PathBuf};

/// An ordered list of directories tried, in order, for relative names that do not exist
/// as given. Absolute names are never searched.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SearchPath {
    dirs: Vec<PathBuf>,
}

impl SearchPath {
    pub fn new() -> Self {
        Self::default()
    }

    /// Parses a list separated by the platform's separator (`:` on Unix, `;` on Windows);
    /// newlines and NUL bytes also separate, as in IFF `PATH` chunks.
    pub fn parse(list: &str) -> Self {
        let mut path = SearchPath::new();
        path.add_list(list);
        path
    }

    /// Replaces the whole path (`FLsetpath`).
    pub fn set(&mut self, dirs: impl IntoIterator<Item = PathBuf>) {
        self.dirs = dirs.into_iter().collect();
    }

    /// Appends a directory (`FLaddpath`); a directory already present is not repeated.
    pub fn add(&mut self, dir: impl Into<PathBuf>) {
        let dir = dir.into();
        if !self.dirs.contains(&dir) {
            self.dirs.push(dir);
        }
    }

    /// Appends every directory of a separated list.
    pub fn add_list(&mut self, list: &str) {
        let platform_sep = if cfg!(windows) { ';' } else { ':' };
        for dir in list.split([platform_sep, '\n', '\0']) {
            let dir = dir.trim();
            if !dir.is_empty() {
                self.add(dir);
            }
        }
    }

    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    pub fn is_empty(&self) -> bool {
        self.dirs.is_empty()
    }

    /// The first existing candidate for `name`: the name itself if it exists or is
    /// absolute, else each search directory joined with it.
    pub fn resolve(&self, name: &Path) -> Option<PathBuf> {
        if name.exists() {
            return Some(name.to_path_buf());
        }
        if name.is_absolute() {
            return None;
        }
        self.dirs
            .iter()
            .map(|d| d.join(name))
            .find(|candidate| candidate.exists())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_in_order_and_dedups() {
        let a = tempfile::tempdir().unwrap();
        let b = tempfile::tempdir().unwrap();
        std::fs::write(b.path().join("x.iff"), b"1").unwrap();
        std::fs::write(a.path().join("y.iff"), b"1").unwrap();
        std::fs::write(b.path().join("y.iff"), b"1").unwrap();
        let mut sp = SearchPath::new();
        sp.add(a.path());
        sp.add(b.path());
        sp.add(a.path());
        assert_eq!(sp.dirs().len(), 2);
        assert_eq!(sp.resolve(Path::new("x.iff")), Some(b.path().join("x.iff")));
        assert_eq!(sp.resolve(Path::new("y.iff")), Some(a.path().join("y.iff")));
        assert_eq!(sp.resolve(Path::new("z.iff")), None);
        let parsed = SearchPath::parse("/a:/b\n/c\0/a");
        assert_eq!(parsed.dirs().len(), 3);
    }
}
