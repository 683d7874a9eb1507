//! The records of a batch run, one JSON object per line (`docs/schemas/batch-record.schema.json`):
//! a [`Header`] first, then one [`FileRecord`] per file in the order the files finish,
//! then a [`Summary`] (missing when the run was killed). Every record has `record` (its
//! type) and `schema_version`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::shard::Shard;
use super::SCHEMA_VERSION;

/// What became of one file. Each status has an exit code; a run exits with the worst.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// The command succeeded and found nothing (exit 0).
    Ok,
    /// The command found a problem or a finding in the file (exit 1).
    Finding,
    /// The command could not do its job on the file: unreadable, wrong kind, bad arguments
    /// (exit 2).
    Error,
    /// The worker process died on this file (a crash, an abort, killed by the system);
    /// the batch went on with a new worker (exit 2).
    Crashed,
    /// The file took longer than `--timeout`; its worker was killed (exit 2).
    Timeout,
    /// Larger than `--max-file-size`: not processed (exit 2).
    TooLarge,
    /// Malware (`audit`, exit 3).
    Infected,
}

impl Status {
    /// Every status, in the order summaries list them.
    pub const ALL: [Status; 7] = [
        Status::Ok,
        Status::Finding,
        Status::Error,
        Status::Crashed,
        Status::Timeout,
        Status::TooLarge,
        Status::Infected,
    ];

    /// The status of a command that ended with this exit code.
    pub fn from_exit(code: i32) -> Status {
        match code {
            0 => Status::Ok,
            1 => Status::Finding,
            3 => Status::Infected,
            _ => Status::Error,
        }
    }

    /// The exit code this status contributes to the run.
    pub fn exit_code(self) -> i32 {
        match self {
            Status::Ok => 0,
            Status::Finding => 1,
            Status::Error | Status::Crashed | Status::Timeout | Status::TooLarge => 2,
            Status::Infected => 3,
        }
    }

    /// The name used in records (`ok`, `finding`, `too-large`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Finding => "finding",
            Status::Error => "error",
            Status::Crashed => "crashed",
            Status::Timeout => "timeout",
            Status::TooLarge => "too-large",
            Status::Infected => "infected",
        }
    }
}

/// The worst of two exit codes (3 infected > 2 trouble > 1 finding > 0).
pub fn worst_exit(a: i32, b: i32) -> i32 {
    a.max(b)
}

/// A list's size and digest ([`super::shard::list_digest`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ListInfo {
    pub files: u64,
    pub sha256: String,
}

/// The first record of every output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub schema_version: u32,
    /// `mayaio <version>`.
    pub tool: String,
    /// The per-file command (`check`, `image-info`, ...).
    pub command: String,
    /// Arguments given to the command for every file.
    #[serde(default)]
    pub args: Vec<String>,
    /// This output's shard (`1/1` for an unsharded run or a merged output).
    pub shard: Shard,
    /// The whole file list (all shards): the same in every shard of a run.
    pub list: ListInfo,
    /// This shard's part of the list.
    pub shard_list: ListInfo,
    /// Paths the discovery did not list (links not followed, ...), by reason.
    #[serde(default)]
    pub skipped: BTreeMap<String, u64>,
    /// Directories that could not be read, link loops.
    #[serde(default)]
    pub problems: Vec<Value>,
    /// Set on the output of `mayaio batch merge`: how many shards it combines.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_shards: Option<u32>,
}

/// A JSON value as a record carries it: parsed ([`Value`], the default) or as the exact
/// text a worker wrote ([`Raw`]), which the supervisor copies into the record unparsed.
pub trait Json: Serialize + Sized {
    /// The value of JSON text (`null` when it is not JSON).
    fn from_text(text: String) -> Self;
    /// The value of a parsed one.
    fn from_value(value: Value) -> Self;
}

impl Json for Value {
    fn from_text(text: String) -> Value {
        serde_json::from_str(&text).unwrap_or(Value::Null)
    }

    fn from_value(value: Value) -> Value {
        value
    }
}

/// JSON text kept as written (checked to be JSON, never re-encoded): serialized, it is
/// copied verbatim, so a record holds the bytes the command wrote.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Raw(Box<serde_json::value::RawValue>);

impl Raw {
    /// The JSON text.
    pub fn get(&self) -> &str {
        self.0.get()
    }

    /// The parsed value.
    pub fn to_value(&self) -> Value {
        serde_json::from_str(self.get()).unwrap_or(Value::Null)
    }
}

impl Default for Raw {
    fn default() -> Raw {
        Raw::from_value(Value::Null)
    }
}

impl PartialEq for Raw {
    fn eq(&self, other: &Raw) -> bool {
        self.get() == other.get()
    }
}

impl Json for Raw {
    fn from_text(text: String) -> Raw {
        match serde_json::value::RawValue::from_string(text) {
            Ok(raw) => Raw(raw),
            Err(_) => Raw::default(),
        }
    }

    fn from_value(value: Value) -> Raw {
        Raw::from_text(serde_json::to_string(&value).unwrap_or_else(|_| "null".into()))
    }
}

/// One file's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileRecord<V = Value> {
    /// The path as listed (before path mapping).
    pub path: String,
    /// The key: the path relative to its input root (see [`super::discover`]).
    pub key: String,
    pub schema_version: u32,
    /// Where the file was read, when path mapping changed the path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mapped_path: Option<String>,
    /// Bytes on disk (`None` when the file could not be examined).
    pub size: Option<u64>,
    /// Modification time, nanoseconds since the Unix epoch.
    pub mtime_ns: Option<i128>,
    /// The SHA-256 of the file's bytes, when asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
    /// The file's kind by content (`maya-ascii`, `iff-image`, ... `unknown`).
    pub kind: String,
    pub status: Status,
    /// The command's exit code on this file alone (`None` when it did not finish).
    pub exit: Option<i32>,
    /// What the command prints with `--json` for this file alone (`null` when nothing).
    pub result: V,
    /// What went wrong that the result does not say: the command's error message, a crash,
    /// a timeout (located diagnostics: severity, code, location, message).
    pub problems: Vec<V>,
    /// Seconds the file took.
    pub elapsed: f64,
}

/// The last record of a run or merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub schema_version: u32,
    /// File records written (including those kept from a resumed output).
    pub files: u64,
    /// Files per status.
    pub counts: BTreeMap<Status, u64>,
    /// Bytes of the files processed.
    pub bytes: u64,
    /// Wall-clock seconds of the run (the sum of the shards' for a merge).
    pub elapsed: f64,
    /// Stopped by Ctrl-C (or a signal) before every file was done.
    pub interrupted: bool,
    /// The run's exit code (the worst status, see [`Status::exit_code`]).
    pub exit: i32,
    /// Files skipped because an earlier output already reports them (`--resume`).
    #[serde(default)]
    pub resumed: u64,
}

/// Any record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "record", rename_all = "kebab-case")]
pub enum Record {
    Header(Header),
    File(FileRecord),
    Summary(Summary),
}

impl Record {
    /// One JSON line (without the newline).
    pub fn to_line(&self) -> String {
        line_of(self)
    }
}

/// A file record of any [`Json`] as [`Record::File`] writes it (serializing only).
#[derive(Serialize)]
#[serde(tag = "record", rename_all = "kebab-case")]
enum FileLine<'a, V> {
    File(&'a FileRecord<V>),
}

impl<V: Serialize> FileRecord<V> {
    /// The record's JSON line, the bytes of [`Record::File`]'s (without the newline).
    pub fn to_line(&self) -> String {
        line_of(&FileLine::File(self))
    }
}

fn line_of(record: &impl Serialize) -> String {
    serde_json::to_string(record).unwrap_or_else(|e| {
        format!("{{\"record\":\"error\",\"schema_version\":{SCHEMA_VERSION},\"message\":\"{e}\"}}")
    })
}

/// Size and modification time of a file (what `--resume` compares).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FileMeta {
    pub size: Option<u64>,
    pub mtime_ns: Option<i128>,
}

impl FileMeta {
    /// Reads a file's metadata (following links); `None`s when it cannot.
    pub fn of(path: &std::path::Path) -> FileMeta {
        match std::fs::metadata(path) {
            Ok(m) => FileMeta {
                size: Some(m.len()),
                mtime_ns: m.modified().ok().map(|t| {
                    match t.duration_since(std::time::UNIX_EPOCH) {
                        Ok(d) => d.as_nanos() as i128,
                        Err(e) => -(e.duration().as_nanos() as i128),
                    }
                }),
            },
            Err(_) => FileMeta::default(),
        }
    }
}

/// What running the command on one file gave (from a worker, or in-process).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome<V = Value> {
    pub status: Status,
    pub exit: Option<i32>,
    pub kind: String,
    #[serde(default)]
    pub result: V,
    #[serde(default)]
    pub problems: Vec<V>,
    #[serde(default)]
    pub sha256: Option<String>,
    pub elapsed: f64,
}

impl<V: Json> Outcome<V> {
    /// An outcome the batch itself decided (crash, timeout, too large): one diagnostic.
    pub fn batch(status: Status, code: &str, message: impl Into<String>, path: &str) -> Self {
        Outcome {
            status,
            exit: None,
            kind: "unknown".into(),
            result: V::from_value(Value::Null),
            problems: vec![V::from_value(diagnostic(
                "error",
                code,
                path,
                message.into(),
            ))],
            sha256: None,
            elapsed: 0.0,
        }
    }
}

/// A diagnostic as records carry it (the shape of [`crate::error::Diagnostic`]).
pub fn diagnostic(severity: &str, code: &str, path: &str, message: String) -> Value {
    serde_json::json!({
        "severity": severity,
        "code": code,
        "location": {"source": path, "offset": 0, "line": null, "column": null},
        "message": message,
    })
}

impl<V> FileRecord<V> {
    /// The record of `entry` from its metadata and outcome.
    pub fn new(
        entry: &super::discover::Entry,
        mapped: Option<&str>,
        meta: FileMeta,
        outcome: Outcome<V>,
    ) -> FileRecord<V> {
        FileRecord {
            path: entry.path.clone(),
            key: entry.key.clone(),
            schema_version: SCHEMA_VERSION,
            mapped_path: mapped.filter(|m| *m != entry.path).map(str::to_string),
            size: meta.size,
            mtime_ns: meta.mtime_ns,
            sha256: outcome.sha256,
            kind: outcome.kind,
            status: outcome.status,
            exit: outcome.exit,
            result: outcome.result,
            problems: outcome.problems,
            elapsed: outcome.elapsed,
        }
    }
}

/// Counts per status and the worst exit code, accumulated record by record.
#[derive(Debug, Clone, Default)]
pub struct Tally {
    pub counts: BTreeMap<Status, u64>,
    pub files: u64,
    pub bytes: u64,
    pub exit: i32,
}

impl Tally {
    pub fn add(&mut self, status: Status, size: Option<u64>) {
        *self.counts.entry(status).or_default() += 1;
        self.files += 1;
        self.bytes += size.unwrap_or(0);
        self.exit = worst_exit(self.exit, status.exit_code());
    }

    pub fn summary(&self, elapsed: f64, interrupted: bool, resumed: u64) -> Summary {
        Summary {
            schema_version: SCHEMA_VERSION,
            files: self.files,
            counts: self.counts.clone(),
            bytes: self.bytes,
            elapsed,
            interrupted,
            exit: self.exit,
            resumed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_and_exit_codes() {
        assert_eq!(Status::from_exit(0), Status::Ok);
        assert_eq!(Status::from_exit(1), Status::Finding);
        assert_eq!(Status::from_exit(2), Status::Error);
        assert_eq!(Status::from_exit(3), Status::Infected);
        assert_eq!(Status::TooLarge.exit_code(), 2);
        let mut t = Tally::default();
        t.add(Status::Ok, Some(3));
        t.add(Status::Finding, Some(4));
        assert_eq!(t.exit, 1);
        t.add(Status::Timeout, None);
        assert_eq!((t.exit, t.files, t.bytes), (2, 3, 7));
        for s in Status::ALL {
            let text = serde_json::to_string(&s).unwrap();
            assert_eq!(text, format!("\"{}\"", s.name()));
        }
    }

    #[test]
    fn records_round_trip_as_tagged_lines() {
        let entry = super::super::discover::Entry {
            key: "a.ma".into(),
            path: "/p/a.ma".into(),
        };
        let outcome = Outcome::batch(Status::Timeout, "timeout", "took more than 1 s", "/p/a.ma");
        let rec = Record::File(FileRecord::new(&entry, None, FileMeta::default(), outcome));
        let line = rec.to_line();
        assert!(
            line.starts_with("{\"record\":\"file\",\"path\":\"/p/a.ma\""),
            "{line}"
        );
        let back: Record = serde_json::from_str(&line).unwrap();
        assert_eq!(back, rec);
    }

    /// A worker's result text goes into the record as it is: the same bytes as the
    /// record of the parsed value (what the supervisor wrote before it passed them on).
    #[test]
    fn raw_results_make_the_bytes_of_parsed_ones() {
        let entry = super::super::discover::Entry {
            key: "a.ma".into(),
            path: "/p/a.ma".into(),
        };
        let text = r#"{"statements":3,"ratio":0.1,"big":1e300,"s":"\u00e9\"\n","problems":[{"a":[1,2.5,null,true]}],"z":-0.0}"#;
        let value: Value = serde_json::from_str(text).unwrap();
        fn of<V>(result: V, problems: Vec<V>) -> Outcome<V> {
            Outcome {
                status: Status::Finding,
                exit: Some(1),
                kind: "maya-ascii".into(),
                result,
                problems,
                sha256: None,
                elapsed: 0.25,
            }
        }
        let parsed = FileRecord::new(
            &entry,
            None,
            FileMeta::default(),
            of(value.clone(), vec![value.clone()]),
        );
        let raw_text = serde_json::to_string(&value).unwrap();
        let raw = FileRecord::new(
            &entry,
            None,
            FileMeta::default(),
            of(
                Raw::from_text(raw_text.clone()),
                vec![Raw::from_text(raw_text)],
            ),
        );
        assert_eq!(raw.to_line(), Record::File(parsed.clone()).to_line());
        assert_eq!(parsed.to_line(), Record::File(parsed).to_line());
        // Not JSON: null, as a parse would give.
        assert_eq!(Raw::from_text("{".into()).get(), "null");
        // The worker's reply round-trips with the text untouched.
        let o: Outcome<Raw> = of(Raw::from_text(text.into()), Vec::new());
        let back: Outcome<Raw> = serde_json::from_str(&serde_json::to_string(&o).unwrap()).unwrap();
        assert_eq!(back.result.get(), text);
    }
}
