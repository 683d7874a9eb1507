//! From inputs (files, directory trees, file lists, frozen lists) to one sorted list of
//! files, each with its *key*.
//!
//! The key of a file found under a directory input is its path relative to that directory,
//! with `/` separators (`shots/a.ma`); the key of a file named directly (on the command
//! line or in a `--files-from` list) is the path as given, with `\` turned into `/`. Keys
//! decide shards ([`super::shard`]) and identify files across shards ([`super::merge`]),
//! so they never depend on where a tree is mounted. The list is sorted by key; a file named
//! twice is listed once; two different files with the same key (`a/x.ma` under two roots)
//! get `#2`, `#3`, ... after the key of the later ones, in path order.
//!
//! Directory walks follow no symbolic link unless asked: a link is listed as skipped
//! (with whether it points into the tree, where its target is listed anyway, or out of it).
//! With `follow_symlinks`, links are followed, loops are reported, and a file reached twice
//! is listed once. Globs and excludes apply to walks: a pattern without `/` matches a
//! file or directory name (`*.ma`), one with `/` the path relative to the root
//! (`shots/**/*.ma`); an excluded directory is not entered. Files named directly are always
//! listed.
//!
//! Paths that are not valid UTF-8 are skipped and reported (every command takes UTF-8
//! names today).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use globset::{GlobSet, GlobSetBuilder};
use serde::{Deserialize, Serialize};

use super::shard::{list_digest, Shard};

/// One file to process.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Entry {
    /// The path relative to its input root, `/` separated (see the module docs).
    pub key: String,
    /// The path as listed (before any path mapping).
    pub path: String,
}

/// An input of a run.
#[derive(Debug, Clone)]
pub enum Input {
    /// A file (listed as it is) or a directory (walked).
    Path(String),
    /// The contents of a `--files-from` list: names separated by newlines, or by NUL bytes
    /// when there is any NUL.
    FileList(Vec<u8>),
    /// A frozen list written by [`write_manifest`] (keys and paths as they were listed).
    Frozen(Vec<Entry>),
}

/// How directories are walked.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Only files whose name (or relative path, for patterns with `/`) matches one of these;
    /// all files when empty.
    pub globs: Vec<String>,
    /// Files and directories to leave out (same matching).
    pub excludes: Vec<String>,
    /// Follow symbolic links, also out of the tree.
    pub follow_symlinks: bool,
}

/// Something found but not listed, and why.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Skipped {
    pub path: String,
    pub reason: SkipReason,
}

/// Why a path was not listed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SkipReason {
    /// A symbolic link whose target is inside the tree (it is listed under its own name).
    SymlinkInsideTree,
    /// A symbolic link out of the tree (or dangling): not followed without
    /// `follow_symlinks`.
    SymlinkOutOfTree,
    /// A file reached a second time through a followed link.
    Duplicate,
    /// The path is not valid UTF-8.
    NotUtf8,
    /// Neither a regular file nor a directory (a device, a FIFO, a socket).
    NotAFile,
}

/// A directory that could not be read, a link loop, a list that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Problem {
    pub path: String,
    pub message: String,
}

/// The files of a run.
#[derive(Debug, Clone, Default)]
pub struct FileList {
    /// Sorted by key; keys are unique.
    pub entries: Vec<Entry>,
    pub skipped: Vec<Skipped>,
    pub problems: Vec<Problem>,
}

impl FileList {
    /// The digest of the whole list (see [`list_digest`]).
    pub fn digest(&self) -> String {
        list_digest(self.entries.iter().map(|e| e.key.as_str()))
    }

    /// The entries of one shard, in key order.
    pub fn shard(&self, shard: Shard) -> Vec<Entry> {
        self.entries
            .iter()
            .filter(|e| shard.contains(&e.key))
            .cloned()
            .collect()
    }
}

/// A key from a path as given: `\` becomes `/`, leading `./` go.
pub fn normalise_key(path: &str) -> String {
    let mut key = path.replace('\\', "/");
    while let Some(rest) = key.strip_prefix("./") {
        key = rest.to_string();
    }
    key
}

/// Splits a `--files-from` list: NUL-separated when it holds a NUL byte, otherwise
/// newline-separated (a `\r` before the newline goes too); empty names are ignored.
pub fn split_file_list(bytes: &[u8]) -> Vec<&[u8]> {
    let nul = bytes.contains(&0);
    bytes
        .split(|&b| if nul { b == 0 } else { b == b'\n' })
        .map(|name| {
            if nul {
                name
            } else {
                name.strip_suffix(b"\r").unwrap_or(name)
            }
        })
        .filter(|name| !name.is_empty())
        .collect()
}

struct Matcher {
    names: GlobSet,
    paths: GlobSet,
    empty: bool,
}

impl Matcher {
    fn new(patterns: &[String]) -> crate::Result<Matcher> {
        let mut names = GlobSetBuilder::new();
        let mut paths = GlobSetBuilder::new();
        for p in patterns {
            let glob = globset::GlobBuilder::new(p)
                .literal_separator(true)
                .backslash_escape(false)
                .build()
                .map_err(|e| crate::Error::Invalid(format!("glob '{p}': {e}")))?;
            if p.contains('/') {
                paths.add(glob);
            } else {
                names.add(glob);
            }
        }
        let build = |b: GlobSetBuilder| {
            b.build()
                .map_err(|e| crate::Error::Invalid(format!("globs: {e}")))
        };
        Ok(Matcher {
            names: build(names)?,
            paths: build(paths)?,
            empty: patterns.is_empty(),
        })
    }

    fn matches(&self, rel: &str) -> bool {
        let name = rel.rsplit('/').next().unwrap_or(rel);
        self.names.is_match(name) || self.paths.is_match(rel)
    }
}

struct Walker<'a> {
    options: &'a Options,
    globs: Matcher,
    excludes: Matcher,
    out: Vec<Entry>,
    skipped: Vec<Skipped>,
    problems: Vec<Problem>,
    seen_real: HashSet<PathBuf>,
}

fn display(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

impl Walker<'_> {
    fn input(&mut self, name: &str) {
        let path = Path::new(name);
        match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => self.walk(name),
            // Missing and unreadable files are listed: the command reports them per file.
            _ => self.out.push(Entry {
                key: normalise_key(name),
                path: name.to_string(),
            }),
        }
    }

    fn walk(&mut self, root: &str) {
        let root_path = Path::new(root);
        let real_root = std::fs::canonicalize(root_path).ok();
        let mut it = walkdir::WalkDir::new(root_path)
            .follow_links(self.options.follow_symlinks)
            .sort_by_file_name()
            .into_iter();
        while let Some(next) = it.next() {
            let entry = match next {
                Ok(entry) => entry,
                Err(e) => {
                    let path = e.path().map(display).unwrap_or_else(|| root.to_string());
                    self.problems.push(Problem {
                        path,
                        message: e.to_string(),
                    });
                    continue;
                }
            };
            if entry.depth() == 0 {
                continue;
            }
            let Some(path) = entry.path().to_str() else {
                self.skipped.push(Skipped {
                    path: display(entry.path()),
                    reason: SkipReason::NotUtf8,
                });
                if entry.file_type().is_dir() {
                    it.skip_current_dir();
                }
                continue;
            };
            let rel = match entry.path().strip_prefix(root_path) {
                Ok(rel) => rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy())
                    .collect::<Vec<_>>()
                    .join("/"),
                Err(_) => normalise_key(path),
            };
            let is_dir = entry.file_type().is_dir();
            if !self.excludes.empty && self.excludes.matches(&rel) {
                if is_dir {
                    it.skip_current_dir();
                }
                continue;
            }
            if entry.path_is_symlink() && !self.options.follow_symlinks {
                let inside = match (&real_root, std::fs::canonicalize(entry.path())) {
                    (Some(root), Ok(target)) => target.starts_with(root),
                    _ => false,
                };
                self.skipped.push(Skipped {
                    path: path.to_string(),
                    reason: if inside {
                        SkipReason::SymlinkInsideTree
                    } else {
                        SkipReason::SymlinkOutOfTree
                    },
                });
                continue;
            }
            if is_dir {
                continue;
            }
            if !entry.file_type().is_file() {
                self.skipped.push(Skipped {
                    path: path.to_string(),
                    reason: SkipReason::NotAFile,
                });
                continue;
            }
            if !self.globs.empty && !self.globs.matches(&rel) {
                continue;
            }
            if self.options.follow_symlinks {
                let real = std::fs::canonicalize(entry.path())
                    .unwrap_or_else(|_| entry.path().to_path_buf());
                if !self.seen_real.insert(real) {
                    self.skipped.push(Skipped {
                        path: path.to_string(),
                        reason: SkipReason::Duplicate,
                    });
                    continue;
                }
            }
            self.out.push(Entry {
                key: rel,
                path: path.to_string(),
            });
        }
    }
}

/// Lists the files of `inputs` (see the module docs).
pub fn discover(inputs: &[Input], options: &Options) -> crate::Result<FileList> {
    let mut w = Walker {
        options,
        globs: Matcher::new(&options.globs)?,
        excludes: Matcher::new(&options.excludes)?,
        out: Vec::new(),
        skipped: Vec::new(),
        problems: Vec::new(),
        seen_real: HashSet::new(),
    };
    for input in inputs {
        match input {
            Input::Path(name) => w.input(name),
            Input::FileList(bytes) => {
                for name in split_file_list(bytes) {
                    match std::str::from_utf8(name) {
                        Ok(name) => w.input(name),
                        Err(_) => w.skipped.push(Skipped {
                            path: String::from_utf8_lossy(name).into_owned(),
                            reason: SkipReason::NotUtf8,
                        }),
                    }
                }
            }
            Input::Frozen(entries) => w.out.extend(entries.iter().cloned()),
        }
    }
    let mut entries = w.out;
    entries.sort_by(|a, b| a.key.cmp(&b.key).then_with(|| a.path.cmp(&b.path)));
    entries.dedup();
    // The same key for different files: number the later ones.
    let mut unique: Vec<Entry> = Vec::with_capacity(entries.len());
    let mut taken: HashSet<String> = entries.iter().map(|e| e.key.clone()).collect();
    let mut i = 0;
    while i < entries.len() {
        let mut j = i + 1;
        while j < entries.len() && entries[j].key == entries[i].key {
            j += 1;
        }
        unique.push(entries[i].clone());
        let mut n = 2;
        for e in &entries[i + 1..j] {
            let mut key = format!("{}#{n}", e.key);
            while taken.contains(&key) {
                n += 1;
                key = format!("{}#{n}", e.key);
            }
            taken.insert(key.clone());
            unique.push(Entry {
                key,
                path: e.path.clone(),
            });
            n += 1;
        }
        i = j;
    }
    unique.sort_by(|a, b| a.key.cmp(&b.key));
    Ok(FileList {
        entries: unique,
        skipped: w.skipped,
        problems: w.problems,
    })
}

/// The first line of a frozen list.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ManifestHeader {
    record: String,
    schema_version: u32,
    sha256: String,
    files: u64,
}

/// A frozen list: a JSON line `{"record":"list","schema_version","sha256","files"}`, then
/// one `{"key","path"}` line per file, in key order.
pub fn write_manifest(entries: &[Entry]) -> String {
    let header = ManifestHeader {
        record: "list".into(),
        schema_version: super::SCHEMA_VERSION,
        sha256: list_digest(entries.iter().map(|e| e.key.as_str())),
        files: entries.len() as u64,
    };
    let mut out = serde_json::to_string(&header).unwrap_or_default();
    out.push('\n');
    for e in entries {
        out.push_str(&serde_json::to_string(e).unwrap_or_default());
        out.push('\n');
    }
    out
}

/// Reads a frozen list, checking its count and digest.
pub fn read_manifest(text: &str, name: &str) -> crate::Result<Vec<Entry>> {
    let bad = |line: usize, what: String| {
        crate::Error::Invalid(format!("{name}:{line}: not a mayaio file list: {what}"))
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, first) = lines.next().ok_or_else(|| bad(1, "empty".into()))?;
    let header: ManifestHeader = serde_json::from_str(first).map_err(|e| bad(1, e.to_string()))?;
    if header.record != "list" {
        return Err(bad(
            1,
            format!("record '{}', expected 'list'", header.record),
        ));
    }
    let mut entries = Vec::new();
    for (i, line) in lines {
        entries.push(serde_json::from_str::<Entry>(line).map_err(|e| bad(i + 1, e.to_string()))?);
    }
    let digest = list_digest(entries.iter().map(|e| e.key.as_str()));
    if entries.len() as u64 != header.files || digest != header.sha256 {
        return Err(bad(
            1,
            format!(
                "it says {} files with digest {}, it holds {} with digest {digest} (edited or truncated)",
                header.files,
                header.sha256,
                entries.len()
            ),
        ));
    }
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touch(p: &Path) {
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).unwrap();
        }
        std::fs::write(p, b"x").unwrap();
    }

    fn keys(l: &FileList) -> Vec<&str> {
        l.entries.iter().map(|e| e.key.as_str()).collect()
    }

    #[test]
    fn walk_globs_excludes_and_keys() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("proj");
        for f in [
            "a.ma",
            "b.iff",
            "shots/s1/c.ma",
            "shots/tmp/d.ma",
            "cache/e.ma",
        ] {
            touch(&root.join(f));
        }
        let root_s = root.to_str().unwrap().to_string();
        let opts = Options {
            globs: vec!["*.ma".into()],
            excludes: vec!["tmp".into(), "cache/*".into()],
            follow_symlinks: false,
        };
        let l = discover(&[Input::Path(root_s.clone())], &opts).unwrap();
        assert_eq!(keys(&l), ["a.ma", "shots/s1/c.ma"]);
        assert!(l.entries[1].path.ends_with("c.ma"));
        // A file named directly is listed whatever the globs; its key is its path.
        let b = root.join("b.iff").to_str().unwrap().to_string();
        let l2 = discover(&[Input::Path(b.clone())], &opts).unwrap();
        assert_eq!(keys(&l2), [normalise_key(&b).as_str()]);
        // A list of names, NUL separated, with a directory in it.
        let mut list = Vec::new();
        list.extend_from_slice(root_s.as_bytes());
        list.push(0);
        list.extend_from_slice(b.as_bytes());
        list.push(0);
        let l3 = discover(&[Input::FileList(list)], &Options::default()).unwrap();
        assert_eq!(l3.entries.len(), 6);
    }

    #[test]
    fn same_key_under_two_roots_and_duplicates() {
        let dir = tempfile::tempdir().unwrap();
        touch(&dir.path().join("r1/x.ma"));
        touch(&dir.path().join("r2/x.ma"));
        let r1 = dir.path().join("r1").to_str().unwrap().to_string();
        let r2 = dir.path().join("r2").to_str().unwrap().to_string();
        let inputs = [
            Input::Path(r2.clone()),
            Input::Path(r1.clone()),
            Input::Path(r1.clone()),
        ];
        let l = discover(&inputs, &Options::default()).unwrap();
        assert_eq!(keys(&l), ["x.ma", "x.ma#2"]);
        assert!(l.entries[0].path.contains("r1"));
    }

    #[cfg(unix)]
    #[test]
    fn symlinks_not_followed_out_of_the_tree() {
        let dir = tempfile::tempdir().unwrap();
        touch(&dir.path().join("outside/o.ma"));
        touch(&dir.path().join("tree/in.ma"));
        std::os::unix::fs::symlink(dir.path().join("outside"), dir.path().join("tree/out"))
            .unwrap();
        std::os::unix::fs::symlink(
            dir.path().join("tree/in.ma"),
            dir.path().join("tree/alias.ma"),
        )
        .unwrap();
        let tree = dir.path().join("tree").to_str().unwrap().to_string();
        let l = discover(&[Input::Path(tree.clone())], &Options::default()).unwrap();
        assert_eq!(keys(&l), ["in.ma"]);
        let reasons: Vec<SkipReason> = l.skipped.iter().map(|s| s.reason).collect();
        assert!(reasons.contains(&SkipReason::SymlinkOutOfTree));
        assert!(reasons.contains(&SkipReason::SymlinkInsideTree));
        let opts = Options {
            follow_symlinks: true,
            ..Options::default()
        };
        let l = discover(&[Input::Path(tree)], &opts).unwrap();
        // in.ma once (alias.ma is the same file), and the file out of the tree.
        assert_eq!(l.entries.len(), 2, "{:?}", l.entries);
        assert!(l.entries.iter().any(|e| e.key == "out/o.ma"));
    }

    #[test]
    fn manifest_round_trip_and_tamper() {
        let entries = vec![
            Entry {
                key: "a.ma".into(),
                path: "/p/a.ma".into(),
            },
            Entry {
                key: "b.ma".into(),
                path: "/p/b.ma".into(),
            },
        ];
        let text = write_manifest(&entries);
        assert_eq!(read_manifest(&text, "l").unwrap(), entries);
        let cut: String = text.lines().take(2).map(|l| format!("{l}\n")).collect();
        assert!(read_manifest(&cut, "l").is_err());
    }

    #[test]
    fn file_list_splitting() {
        assert_eq!(split_file_list(b"a\r\nb\n\nc"), [&b"a"[..], b"b", b"c"]);
        assert_eq!(split_file_list(b"a b\0c\nd\0"), [&b"a b"[..], b"c\nd"]);
    }
}
