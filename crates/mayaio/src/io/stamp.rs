//! Which file is which: the same file by device and inode (not by name), and what each
//! file looked like when it was read, so that a write can refuse to replace a file that
//! someone else changed in between (shared storage, two jobs on one scene).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

use super::logical::LogicalName;

/// What identifies a file's version: device, inode, size and modification time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Stamp {
    dev: u64,
    ino: u64,
    len: u64,
    mtime: Option<SystemTime>,
}

impl Stamp {
    pub(crate) fn of(meta: &std::fs::Metadata) -> Stamp {
        #[cfg(unix)]
        let (dev, ino) = {
            use std::os::unix::fs::MetadataExt;
            (meta.dev(), meta.ino())
        };
        #[cfg(not(unix))]
        let (dev, ino) = (0, 0);
        Stamp {
            dev,
            ino,
            len: meta.len(),
            mtime: meta.modified().ok(),
        }
    }

    /// What changed between `self` (then) and `now`, in words; None when nothing did.
    pub(crate) fn change(&self, now: &Stamp) -> Option<String> {
        if (self.dev, self.ino) != (now.dev, now.ino) {
            Some("it was replaced by another file".into())
        } else if self.len != now.len {
            Some(format!(
                "its size went from {} to {} bytes",
                self.len, now.len
            ))
        } else if self.mtime != now.mtime {
            Some("its modification time changed".into())
        } else {
            None
        }
    }
}

/// Files read by this process, by the path they were read by (made absolute, no file
/// system access); bounded: the oldest are forgotten.
///
/// Reading a file costs no more than its open and fstat: the canonical paths (symlinks
/// resolved) of the files read are worked out, once each, when a write next asks.
static READ: Mutex<Option<Remembered>> = Mutex::new(None);
const REMEMBERED: usize = 4096;

#[derive(Default)]
struct Remembered {
    /// Reads whose canonical path is not worked out yet: path (absolute) and stamp.
    pending: Vec<(PathBuf, Stamp)>,
    /// By canonical path (the latest read of a file, by whatever name, wins).
    canonical: HashMap<PathBuf, Stamp>,
}

/// Remembers how `path` looked when it was read.
pub(crate) fn remember(path: &Path, meta: &std::fs::Metadata) {
    if !meta.is_file() {
        return;
    }
    let Ok(key) = std::path::absolute(path) else {
        return;
    };
    if let Ok(mut map) = READ.lock() {
        let map = map.get_or_insert_with(Remembered::default);
        if map.pending.len() + map.canonical.len() >= REMEMBERED {
            map.pending.clear();
            map.canonical.clear();
        }
        map.pending.push((key, Stamp::of(meta)));
    }
}

impl Remembered {
    /// Works out the canonical paths of the pending reads, in the order they were read.
    fn settle(&mut self) {
        for (path, stamp) in self.pending.drain(..) {
            if let Ok(key) = std::fs::canonicalize(&path) {
                self.canonical.insert(key, stamp);
            }
        }
    }
}

/// How `path` looked when this process last read it (or wrote it), by whatever name.
pub(crate) fn recall(path: &Path) -> Option<Stamp> {
    let key = std::fs::canonicalize(path).ok()?;
    let mut guard = READ.lock().ok()?;
    let map = guard.as_mut()?;
    map.settle();
    map.canonical.get(&key).copied()
}

/// True when the logical names `a` and `b` are the same existing file (device and inode,
/// so `./x.ma`, `x.ma`, a symlink to it and a hard link all match; `-` and commands never
/// do).
pub fn same_file(a: &str, b: &str) -> bool {
    match (file_path(a), file_path(b)) {
        (Some(x), Some(y)) => same_path(&x, &y),
        _ => false,
    }
}

/// The file a logical name names (a path, `mmap:path`); None for `-`, descriptors,
/// commands and remote names.
pub fn file_path(name: &str) -> Option<PathBuf> {
    match LogicalName::parse(name).ok()? {
        LogicalName::Path(p) | LogicalName::Mmap(p) => Some(p),
        _ => None,
    }
}

/// True when the paths `a` and `b` are the same existing file (device and inode), for
/// names that are not UTF-8 as for any other.
pub fn same_path(a: &Path, b: &Path) -> bool {
    same_file::is_same_file(a, b).unwrap_or(false)
}

/// Refuses to write `output` when it is the file `input` (by device and inode): a command
/// whose output is another kind of file must never replace its input. An error for the
/// caller (CLI exit 2) that says what to do instead.
pub fn ensure_not_input(input: &str, output: &str) -> crate::Result<()> {
    if same_file(input, output) {
        return Err(crate::Error::Invalid(format!(
            "the output {output} is the input file {input}: write the result elsewhere"
        )));
    }
    Ok(())
}

/// Refuses to rewrite the input `input` as `output` unless `in_place` says so (as `set`
/// does): `-o` naming the input by any path, link or hard link is refused.
pub fn ensure_in_place(input: &str, output: &str, in_place: bool) -> crate::Result<()> {
    if !in_place && same_file(input, output) {
        return Err(crate::Error::Invalid(format!(
            "-o {output} is the input file {input}: use --in-place to rewrite it"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_file_by_inode_not_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.ma");
        std::fs::write(&a, b"x").unwrap();
        let a_str = a.to_str().unwrap();
        let dotted = format!("{}/./a.ma", dir.path().display());
        assert!(same_file(a_str, &dotted));
        #[cfg(unix)]
        {
            let hard = dir.path().join("hard.ma");
            std::fs::hard_link(&a, &hard).unwrap();
            assert!(same_file(a_str, hard.to_str().unwrap()));
            let soft = dir.path().join("soft.ma");
            std::os::unix::fs::symlink(&a, &soft).unwrap();
            assert!(same_file(a_str, soft.to_str().unwrap()));
        }
        let other = dir.path().join("b.ma");
        std::fs::write(&other, b"x").unwrap();
        assert!(!same_file(a_str, other.to_str().unwrap()));
        assert!(!same_file(a_str, "-"));
        assert!(!same_file(
            a_str,
            dir.path().join("new.ma").to_str().unwrap()
        ));
        assert!(ensure_not_input(a_str, &dotted).is_err());
        assert!(ensure_in_place(a_str, &dotted, true).is_ok());
        assert!(ensure_in_place(a_str, &dotted, false).is_err());
    }

    #[test]
    fn a_read_is_recalled_by_any_name_of_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("r.ma");
        std::fs::write(&a, b"one").unwrap();
        let meta = std::fs::metadata(&a).unwrap();
        let dotted = dir.path().join(".").join("r.ma");
        remember(&dotted, &meta);
        assert_eq!(recall(&a), Some(Stamp::of(&meta)));
        #[cfg(unix)]
        {
            let soft = dir.path().join("link.ma");
            std::os::unix::fs::symlink(&a, &soft).unwrap();
            std::fs::write(&a, b"longer").unwrap();
            let now = std::fs::metadata(&a).unwrap();
            // Read again through the link: the latest read is what a write compares with.
            remember(&soft, &now);
            assert_eq!(recall(&a), Some(Stamp::of(&now)));
            assert_eq!(recall(&soft), Some(Stamp::of(&now)));
        }
        assert_eq!(recall(&dir.path().join("never-read.ma")), None);
    }
}
