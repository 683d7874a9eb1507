//! Reading batch outputs and combining shard outputs into one.
//!
//! [`merge`] checks that the outputs are the shards of one run (same command, shard count
//! and list digest), that every shard `1..=N` is there exactly once, that each holds
//! exactly the files of its part of the list (count and digest), that no file is reported
//! twice, and that no shard was interrupted. The merged output has the file records of
//! every shard sorted by key, so that it is the same however the work was split.

use std::collections::{BTreeMap, HashMap};

use serde_json::Value;

use super::record::{FileRecord, Header, ListInfo, Record, Status, Summary, Tally};
use super::shard::{list_digest, shard_of, Shard};
use super::SCHEMA_VERSION;

/// One file record as read back: the fields merge and resume use, and the whole record
/// (kept as it is, fields of later versions included).
#[derive(Debug, Clone, PartialEq)]
pub struct FileLine {
    pub key: String,
    pub path: String,
    pub status: Status,
    pub size: Option<u64>,
    pub mtime_ns: Option<i128>,
    pub elapsed: f64,
    pub value: Value,
}

impl FileLine {
    fn from_value(value: Value) -> Option<FileLine> {
        let rec: FileRecord = serde_json::from_value(value.clone()).ok()?;
        Some(FileLine {
            key: rec.key,
            path: rec.path,
            status: rec.status,
            size: rec.size,
            mtime_ns: rec.mtime_ns,
            elapsed: rec.elapsed,
            value,
        })
    }

    /// The record as one JSON line.
    pub fn to_line(&self) -> String {
        serde_json::to_string(&self.value).unwrap_or_default()
    }
}

/// A batch output as read back.
#[derive(Debug, Clone, Default)]
pub struct Output {
    pub name: String,
    pub header: Option<Header>,
    pub files: Vec<FileLine>,
    pub summary: Option<Summary>,
    /// 1-based numbers of lines that are not records (a line cut short by a kill).
    pub bad_lines: Vec<usize>,
}

/// Parses an output (JSON lines). Lines that do not parse are counted, not fatal: the last
/// line of an output whose writer was killed may be cut short.
pub fn read_output(text: &str, name: &str) -> Output {
    let mut out = Output {
        name: name.to_string(),
        ..Output::default()
    };
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let Ok(value) = serde_json::from_str::<Value>(line) else {
            out.bad_lines.push(i + 1);
            continue;
        };
        match value.get("record").and_then(Value::as_str) {
            Some("file") => match FileLine::from_value(value) {
                Some(f) => out.files.push(f),
                None => out.bad_lines.push(i + 1),
            },
            Some("header") | Some("summary") => match serde_json::from_value::<Record>(value) {
                Ok(Record::Header(h)) if out.header.is_none() => out.header = Some(h),
                Ok(Record::Summary(s)) => out.summary = Some(s),
                _ => out.bad_lines.push(i + 1),
            },
            _ => out.bad_lines.push(i + 1),
        }
    }
    out
}

/// The result of [`merge`].
#[derive(Debug, Clone)]
pub struct Merged {
    pub header: Header,
    /// Sorted by key.
    pub files: Vec<FileLine>,
    pub summary: Summary,
    /// Everything that makes the merge incomplete or inconsistent; empty when it is whole.
    pub problems: Vec<String>,
}

impl Merged {
    /// The merged output as JSON lines.
    pub fn to_jsonl(&self) -> String {
        let mut out = Record::Header(self.header.clone()).to_line();
        out.push('\n');
        for f in &self.files {
            out.push_str(&f.to_line());
            out.push('\n');
        }
        out.push_str(&Record::Summary(self.summary.clone()).to_line());
        out.push('\n');
        out
    }

    /// The `n` slowest files, slowest first.
    pub fn slowest(&self, n: usize) -> Vec<&FileLine> {
        let mut v: Vec<&FileLine> = self.files.iter().collect();
        v.sort_by(|a, b| b.elapsed.total_cmp(&a.elapsed).then(a.key.cmp(&b.key)));
        v.truncate(n);
        v
    }

    /// The exit code of the merge: the worst file status, and 2 when it is incomplete.
    pub fn exit_code(&self) -> i32 {
        if self.problems.is_empty() {
            self.summary.exit
        } else {
            self.summary.exit.max(2)
        }
    }
}

/// Combines the outputs of the shards of one run (see the module docs).
pub fn merge(outputs: Vec<Output>) -> Merged {
    let mut problems = Vec::new();
    let mut first: Option<Header> = None;
    let mut by_index: BTreeMap<u32, String> = BTreeMap::new();
    let mut files: Vec<FileLine> = Vec::new();
    let mut elapsed = 0.0;
    let mut interrupted = false;
    let mut resumed = 0;
    for out in outputs {
        let Some(h) = out.header.clone() else {
            problems.push(format!(
                "{}: no header record (not a mayaio batch output)",
                out.name
            ));
            continue;
        };
        if !out.bad_lines.is_empty() {
            problems.push(format!(
                "{}: {} line(s) that are not records (first at line {})",
                out.name,
                out.bad_lines.len(),
                out.bad_lines[0]
            ));
        }
        if let Some(f) = &first {
            if f.command != h.command || f.shard.count != h.shard.count || f.list != h.list {
                problems.push(format!(
                    "{}: from another run ({} over {} shards of list {}, expected {} over {} shards of list {})",
                    out.name, h.command, h.shard.count, short(&h.list.sha256), f.command,
                    f.shard.count, short(&f.list.sha256)
                ));
                continue;
            }
        } else {
            first = Some(h.clone());
        }
        if let Some(other) = by_index.get(&h.shard.index) {
            problems.push(format!(
                "shard {} given twice ({other} and {}); the second is left out",
                h.shard, out.name
            ));
            continue;
        }
        by_index.insert(h.shard.index, out.name.clone());
        match &out.summary {
            None => problems.push(format!(
                "shard {} ({}): no summary record: the run did not finish",
                h.shard, out.name
            )),
            Some(s) => {
                if s.interrupted {
                    problems.push(format!("shard {} ({}): interrupted", h.shard, out.name));
                }
                interrupted |= s.interrupted;
                elapsed += s.elapsed;
                resumed += s.resumed;
            }
        }
        let mut keys: Vec<&str> = out.files.iter().map(|f| f.key.as_str()).collect();
        keys.sort_unstable();
        let digest = list_digest(keys.iter().copied());
        if keys.len() as u64 != h.shard_list.files || digest != h.shard_list.sha256 {
            let diff = h.shard_list.files as i64 - keys.len() as i64;
            let what = if diff > 0 {
                format!("{diff} of its {} files are missing", h.shard_list.files)
            } else {
                format!(
                    "{} records for its {} files, not the files of its list",
                    keys.len(),
                    h.shard_list.files
                )
            };
            problems.push(format!("shard {} ({}): {what}", h.shard, out.name));
        }
        for f in &out.files {
            if h.shard.count > 1 && shard_of(&f.key, h.shard.count) != h.shard.index {
                problems.push(format!(
                    "shard {} ({}): {} belongs to shard {}/{}",
                    h.shard,
                    out.name,
                    f.key,
                    shard_of(&f.key, h.shard.count),
                    h.shard.count
                ));
            }
        }
        files.extend(out.files);
    }
    let Some(first) = first else {
        problems.push("no shard outputs".into());
        return Merged {
            header: empty_header(),
            files,
            summary: Tally::default().summary(0.0, false, 0),
            problems,
        };
    };
    for i in 1..=first.shard.count {
        if !by_index.contains_key(&i) {
            problems.push(format!("shard {i}/{} is missing", first.shard.count));
        }
    }
    files.sort_by(|a, b| a.key.cmp(&b.key));
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for f in &files {
        *seen.entry(f.key.as_str()).or_default() += 1;
    }
    let mut dups: Vec<(&str, usize)> = seen.into_iter().filter(|(_, n)| *n > 1).collect();
    dups.sort_unstable();
    for (key, n) in dups.iter().take(20) {
        problems.push(format!("{key} is reported {n} times"));
    }
    if dups.len() > 20 {
        problems.push(format!(
            "... {} more files reported more than once",
            dups.len() - 20
        ));
    }
    let all_keys: Vec<&str> = files.iter().map(|f| f.key.as_str()).collect();
    let whole = all_keys.len() as u64 == first.list.files
        && list_digest(all_keys.iter().copied()) == first.list.sha256;
    if !whole && problems.is_empty() {
        problems.push(format!(
            "the records are not the files of the list ({} records, {} files listed)",
            all_keys.len(),
            first.list.files
        ));
    }
    let mut tally = Tally::default();
    for f in &files {
        tally.add(f.status, f.size);
    }
    let header = Header {
        shard: Shard::ALL,
        shard_list: first.list.clone(),
        merged_shards: Some(first.shard.count),
        ..first
    };
    Merged {
        header,
        files,
        summary: tally.summary(elapsed, interrupted, resumed),
        problems,
    }
}

fn short(digest: &str) -> &str {
    &digest[..digest.len().min(12)]
}

fn empty_header() -> Header {
    Header {
        schema_version: SCHEMA_VERSION,
        tool: String::new(),
        command: String::new(),
        args: Vec::new(),
        shard: Shard::ALL,
        list: ListInfo {
            files: 0,
            sha256: list_digest([]),
        },
        shard_list: ListInfo {
            files: 0,
            sha256: list_digest([]),
        },
        skipped: BTreeMap::new(),
        problems: Vec::new(),
        merged_shards: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::discover::Entry;
    use crate::batch::record::{FileMeta, Outcome};

    /// The outputs of a run over `keys` split `n` ways.
    fn run(keys: &[&str], n: u32) -> Vec<Output> {
        let all = ListInfo {
            files: keys.len() as u64,
            sha256: list_digest(keys.iter().copied()),
        };
        (1..=n)
            .map(|i| {
                let shard = Shard { index: i, count: n };
                let mine: Vec<&str> = keys.iter().copied().filter(|k| shard.contains(k)).collect();
                let header = Header {
                    shard,
                    list: all.clone(),
                    shard_list: ListInfo {
                        files: mine.len() as u64,
                        sha256: list_digest(mine.iter().copied()),
                    },
                    command: "check".into(),
                    ..empty_header()
                };
                let mut text = Record::Header(header).to_line() + "\n";
                let mut tally = Tally::default();
                for k in mine.iter().rev() {
                    let e = Entry {
                        key: k.to_string(),
                        path: format!("/p/{k}"),
                    };
                    let o = Outcome {
                        status: Status::Ok,
                        exit: Some(0),
                        kind: "maya-ascii".into(),
                        result: Value::Null,
                        problems: vec![],
                        sha256: None,
                        elapsed: 0.5,
                    };
                    text +=
                        &Record::File(FileRecord::new(&e, None, FileMeta::default(), o)).to_line();
                    text.push('\n');
                    tally.add(Status::Ok, None);
                }
                text += &Record::Summary(tally.summary(1.0, false, 0)).to_line();
                read_output(&text, &format!("s{i}.jsonl"))
            })
            .collect()
    }

    const KEYS: [&str; 9] = [
        "a.ma", "b.ma", "c/d.ma", "e.iff", "f.anim", "g.ma", "h.ma", "i.mb", "j.ma",
    ];

    #[test]
    fn whole_merges_are_sorted_and_equal() {
        let one = merge(run(&KEYS, 1));
        assert!(one.problems.is_empty(), "{:?}", one.problems);
        for n in [2, 7] {
            let m = merge(run(&KEYS, n));
            assert!(m.problems.is_empty(), "{n}: {:?}", m.problems);
            assert_eq!(m.to_jsonl(), {
                let mut o = one.clone();
                o.header.merged_shards = Some(n);
                o.summary.elapsed = n as f64;
                o.to_jsonl()
            });
            assert_eq!(m.exit_code(), 0);
        }
    }

    #[test]
    fn missing_and_duplicated_shards() {
        let mut outs = run(&KEYS, 3);
        let dup = outs[0].clone();
        outs.push(dup);
        let m = merge(outs);
        assert!(
            m.problems.iter().any(|p| p.contains("given twice")),
            "{:?}",
            m.problems
        );
        assert_eq!(m.files.len(), KEYS.len());
        let mut outs = run(&KEYS, 3);
        outs.remove(1);
        let m = merge(outs);
        assert!(
            m.problems.iter().any(|p| p == "shard 2/3 is missing"),
            "{:?}",
            m.problems
        );
        assert_eq!(m.exit_code(), 2);
        // A record lost from a shard.
        let mut outs = run(&KEYS, 2);
        outs[0].files.pop();
        let m = merge(outs);
        assert!(
            m.problems.iter().any(|p| p.contains("missing")),
            "{:?}",
            m.problems
        );
    }
}
