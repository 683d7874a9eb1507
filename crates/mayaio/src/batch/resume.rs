//! `--resume`: which files an earlier output already reports.
//!
//! A file counts as done when the earlier output has a record for the same path with the
//! same size and modification time (both known). Its record is kept as it was; every other
//! file is processed again.

use std::collections::HashMap;

use super::merge::{FileLine, Output};
use super::record::FileMeta;

/// The done files of an earlier output, by path.
#[derive(Debug, Default)]
pub struct Resume {
    done: HashMap<String, FileLine>,
}

impl Resume {
    pub fn new(output: Output) -> Resume {
        let mut done = HashMap::new();
        for f in output.files {
            done.insert(f.path.clone(), f);
        }
        Resume { done }
    }

    /// The earlier record of `path`, when the file has not changed since.
    pub fn done(&self, path: &str, meta: FileMeta) -> Option<&FileLine> {
        let f = self.done.get(path)?;
        let same = f.size.is_some()
            && f.mtime_ns.is_some()
            && f.size == meta.size
            && f.mtime_ns == meta.mtime_ns;
        same.then_some(f)
    }

    /// How many records the earlier output holds.
    pub fn len(&self) -> usize {
        self.done.len()
    }

    pub fn is_empty(&self) -> bool {
        self.done.is_empty()
    }
}
