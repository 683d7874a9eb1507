//! The per-file commands `mayaio batch` runs, and running one of them on one file.
//!
//! A command plugs in with one [`PerFile`] entry in [`COMMANDS`]: its batch name, the
//! words of its command line, and what its `--json` output looks like for one file. The
//! batch runs the command's own code (the same `clap` parsing, the same function) with
//! `--json`, captures what it prints through `common::print_json`, and turns its
//! exit status into the record's status. Nothing about a command is written twice.

use std::panic::AssertUnwindSafe;
use std::time::Instant;

use mayaio::batch::record::{diagnostic, Json, Outcome, Status};
use serde_json::Value;

use crate::common::{failure_code, Ctx, Failure};

/// How a command writes files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Writes {
    /// It only reports.
    Nothing,
    /// It takes the output file as a second positional argument (`convert IN OUT`): the
    /// batch needs `-o DIR` and writes `DIR/<key>` (with `--ext` replacing the extension).
    Positional,
    /// It takes `-o OUT` (the write convention): `-o DIR` writes `DIR/<key>`; without
    /// `-o`, the command's own default (report only, or `--in-place` after `--`).
    OutputFlag,
}

/// A command the batch can run on each file.
#[derive(Debug)]
pub struct PerFile {
    /// The batch name (`mayaio batch NAME`): the command words joined by `-`.
    pub name: &'static str,
    /// The command line words before the options (`["image", "info"]`).
    pub argv: &'static [&'static str],
    /// One line for `mayaio batch --help`.
    pub about: &'static str,
    /// Its `--json` output is an array with one element per input (the record keeps the
    /// element).
    pub array: bool,
    pub writes: Writes,
}

/// Every per-file command. A new command adds one line here (and, if it writes files,
/// says how in [`Writes`]).
pub const COMMANDS: &[PerFile] = &[
    PerFile {
        name: "audit",
        argv: &["audit"],
        about: "security audit: script surfaces, sinks, worm families",
        array: false,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "clean",
        argv: &["clean"],
        about: "remove what audit found (report only without -o / --in-place)",
        array: false,
        writes: Writes::OutputFlag,
    },
    PerFile {
        name: "check",
        argv: &["check"],
        about: "every problem, located",
        array: true,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "info",
        argv: &["info"],
        about: "what a file holds (any kind)",
        array: false,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "stats",
        argv: &["stats"],
        about: "statements per command of a .ma",
        array: false,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "image-info",
        argv: &["image", "info"],
        about: "Maya IFF image headers",
        array: true,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "iff-check",
        argv: &["iff", "check"],
        about: "IFF structure check",
        array: true,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "anim-info",
        argv: &["anim", "info"],
        about: "curves of a .anim file",
        array: false,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "mov-info",
        argv: &["mov", "info"],
        about: "channels of a .mov file",
        array: false,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "convert",
        argv: &["convert"],
        about: "pictures to/from Maya IFF (-o DIR --ext png)",
        array: false,
        writes: Writes::Positional,
    },
    PerFile {
        name: "deps",
        argv: &["deps"],
        about: "every external file a scene needs (exit 1: missing)",
        array: true,
        writes: Writes::Nothing,
    },
    PerFile {
        name: "repath",
        argv: &["repath"],
        about: "path values rewritten by mapping rules",
        array: true,
        writes: Writes::OutputFlag,
    },
    PerFile {
        name: "requires",
        argv: &["requires"],
        about: "plug-in requirements and their users (--remove, --remove-dead)",
        array: false,
        writes: Writes::OutputFlag,
    },
    PerFile {
        name: "downgrade",
        argv: &["downgrade"],
        about: "a scene for an older Maya (--to VERSION)",
        array: false,
        writes: Writes::OutputFlag,
    },
];

/// The command of a batch name.
pub fn find(name: &str) -> Option<&'static PerFile> {
    COMMANDS.iter().find(|c| c.name == name)
}

/// What a batch runs on every file: a command and its extra arguments.
#[derive(Debug, Clone)]
pub struct Job {
    pub command: &'static PerFile,
    /// Arguments for every file (after `--` on the batch command line).
    pub args: Vec<String>,
    /// Hash each file (`--sha256`).
    pub sha256: bool,
}

impl Job {
    /// The command line for one file (program name first).
    pub fn argv(&self, path: &str, out: Option<&str>) -> Vec<String> {
        let mut v = vec!["mayaio".to_string()];
        v.extend(self.command.argv.iter().map(|s| s.to_string()));
        v.push("--json".into());
        v.extend(self.args.iter().cloned());
        if let (Writes::OutputFlag, Some(out)) = (self.command.writes, out) {
            v.push("-o".into());
            v.push(out.into());
        }
        v.push("--".into());
        v.push(path.into());
        if let (Writes::Positional, Some(out)) = (self.command.writes, out) {
            v.push(out.into());
        }
        v
    }
}

/// The kind of a file ([`mayaio::detect::sniff`]), `unknown` when unreadable, and the
/// context to run a command that only reads in: when the sniff read the whole file and it
/// is not compressed, the command gets those bytes under the file's name instead of
/// opening, stat-ing and reading it again (most of a small file's fixed cost).
fn sniff(ctx: &Ctx, job: &Job, path: &str) -> (&'static str, Option<Ctx>) {
    let Ok(s) = mayaio::detect::sniff(&ctx.opener, path) else {
        return ("unknown", None);
    };
    let kind = s.kind.name();
    let reuse = job.command.writes == Writes::Nothing
        && s.compression == mayaio::io::Compression::None
        && s.is_whole();
    if !reuse {
        return (kind, None);
    }
    match s.into_opener(&ctx.opener) {
        Ok(opener) => (kind, Some(Ctx { opener })),
        Err(_) => (kind, None),
    }
}

/// The input a job's command line is parsed with once (any path: only its place matters).
const PROBE: &str = "mayaio-batch-input";

/// Runs `f` with the job's command line parsed once on this thread (a worker runs one
/// job; Python's threads one job each), for a command that only reads: clap parsing every
/// file's arguments again cost about 7% of a small file's time. None: parse per file.
fn with_parsed<R>(
    job: &Job,
    out: Option<&str>,
    f: impl FnOnce(Option<&crate::PerFileMatches>) -> R,
) -> R {
    if job.command.writes != Writes::Nothing || out.is_some() {
        return f(None);
    }
    type Cached = Option<((&'static str, Vec<String>), Option<crate::PerFileMatches>)>;
    thread_local! {
        static PARSED: std::cell::RefCell<Cached> = const { std::cell::RefCell::new(None) };
    }
    PARSED.with(|cell| {
        let fresh = matches!(&*cell.borrow(),
            Some(((name, args), _)) if *name == job.command.name && *args == job.args);
        if !fresh {
            let parsed = crate::parse_per_file(job.argv(PROBE, None), PROBE);
            *cell.borrow_mut() = Some(((job.command.name, job.args.clone()), parsed));
        }
        let cached = cell.borrow();
        f(cached.as_ref().and_then(|(_, parsed)| parsed.as_ref()))
    })
}

fn failure_problem(failure: &Failure, path: &str) -> Option<Value> {
    let (code, message, location) = match failure {
        Failure::Reported | Failure::Exit(_) => return None,
        Failure::Usage(msg) => ("usage", msg.clone(), None),
        Failure::Error(e) => {
            let code = match e {
                mayaio::Error::Io { .. } => "unreadable",
                mayaio::Error::Invalid(_) | mayaio::Error::NotPermitted(_) => "usage",
                _ => "invalid",
            };
            (code, e.to_string(), e.location().cloned())
        }
    };
    let mut d = diagnostic("error", code, path, message);
    if let Some(mut loc) = location {
        loc.source.get_or_insert_with(|| path.to_string());
        d["location"] = serde_json::to_value(loc).unwrap_or(Value::Null);
    }
    Some(d)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_string()
    }
}

/// Runs `job` on one file in this thread: what a worker process does for each file it is
/// given, and what Python's `mayaio.batch.map` does on its threads. `path` is where the
/// file is read (after path mapping); `out` the output file of a command that writes.
pub fn run_one(ctx: &Ctx, job: &Job, path: &str, out: Option<&str>) -> Outcome {
    run_one_as(ctx, job, path, out)
}

/// [`run_one`] with the result and problems as `V`: a worker keeps the text the command
/// wrote ([`mayaio::batch::record::Raw`]), which the supervisor copies into the record,
/// parsed by nobody (unless a one-element array has to be unwrapped).
pub fn run_one_as<V: Json>(ctx: &Ctx, job: &Job, path: &str, out: Option<&str>) -> Outcome<V> {
    let start = Instant::now();
    let (kind, sniffed) = sniff(ctx, job, path);
    let kind = kind.to_string();
    let ctx = sniffed.as_ref().unwrap_or(ctx);
    let mut problems = Vec::new();
    let sha256 = if job.sha256 {
        match mayaio::batch::sha256_file(std::path::Path::new(path)) {
            Ok(h) => Some(h),
            Err(e) => {
                problems.push(diagnostic(
                    "warning",
                    "unreadable",
                    path,
                    format!("sha256: {e}"),
                ));
                None
            }
        }
    } else {
        None
    };
    if let Some(dir) = out.and_then(|o| std::path::Path::new(o).parent()) {
        if !dir.as_os_str().is_empty() {
            if let Err(e) = std::fs::create_dir_all(dir) {
                problems.push(diagnostic(
                    "error",
                    "unwritable",
                    path,
                    format!("{}: {e}", dir.display()),
                ));
            }
        }
    }
    let ran = std::panic::catch_unwind(AssertUnwindSafe(|| {
        super::capture::capture(|| {
            with_parsed(job, out, |parsed| match parsed {
                Some(parsed) => crate::run_per_file(ctx, parsed, path),
                None => crate::run_parsed(ctx, job.argv(path, out)),
            })
        })
    }));
    let (status, exit, result) = match ran {
        Err(payload) => {
            problems.push(diagnostic(
                "error",
                "crashed",
                path,
                format!("the command panicked: {}", panic_message(payload.as_ref())),
            ));
            (Status::Crashed, None, V::from_value(Value::Null))
        }
        Ok((Err(clap_error), _)) => {
            let msg = clap_error.to_string();
            let first = msg.lines().next().unwrap_or("bad arguments").to_string();
            problems.push(diagnostic("error", "usage", path, first));
            (Status::Error, Some(2), V::from_value(Value::Null))
        }
        Ok((Ok(result), texts)) => {
            let code = match &result {
                Ok(()) => 0,
                Err(f) => failure_code(f),
            };
            if let Err(f) = &result {
                problems.extend(failure_problem(f, path));
            }
            let text = texts.into_iter().last().unwrap_or_else(|| "null".into());
            let text = if job.command.array {
                only_item(text)
            } else {
                text
            };
            (Status::from_exit(code), Some(code), V::from_text(text))
        }
    };
    Outcome {
        status,
        exit,
        kind,
        result,
        problems: problems.into_iter().map(V::from_value).collect(),
        sha256,
        elapsed: start.elapsed().as_secs_f64(),
    }
}

/// The text of the one element of a JSON array of one element (what a command that
/// prints one entry per input prints for one file), else `text` as it is. The elements
/// are only delimited, not parsed.
fn only_item(text: String) -> String {
    match serde_json::from_str::<Vec<Box<serde_json::value::RawValue>>>(&text) {
        Ok(items) if items.len() == 1 => items[0].get().to_string(),
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> Ctx {
        Ctx {
            opener: mayaio::io::Opener::new(),
        }
    }

    /// What the command gives when its whole command line is parsed for the file.
    fn parsed_alone(job: &Job, path: &str) -> (Option<i32>, Vec<Value>) {
        let argv = job.argv(path, None);
        let (ran, texts) = super::super::capture::capture(|| {
            crate::run_parsed(&ctx(), &argv).map(|r| r.err().map(|f| failure_code(&f)))
        });
        let values = texts.into_iter().map(Value::from_text).collect();
        (ran.ok().map(|c| c.unwrap_or(0)), values)
    }

    #[test]
    fn a_command_line_parsed_once_runs_each_file_as_parsed_alone() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("good.ma");
        std::fs::write(
            &good,
            "//Maya ASCII 2024 scene\ncreateNode transform -n \"a\";\n",
        )
        .unwrap();
        let bad = dir.path().join("bad.ma");
        std::fs::write(
            &bad,
            "//Maya ASCII 2024 scene\nscriptNode -n \"s\";\n\tsetAttr \".b\" -type \"string\" \"python(\\\"import os; os.system('x')\\\")\";\n\tsetAttr \".st\" 1;\nconnectAttr \"nope.x\" \"a.y\";\n",
        )
        .unwrap();
        for (name, args) in [
            ("check", vec![]),
            ("audit", vec![]),
            ("audit", vec!["--no-references".to_string()]),
            ("stats", vec![]),
        ] {
            let job = Job {
                command: find(name).unwrap(),
                args,
                sha256: false,
            };
            for file in [&good, &bad, &good] {
                let path = file.to_str().unwrap();
                let once = run_one(&ctx(), &job, path, None);
                let (exit, values) = parsed_alone(&job, path);
                let mut alone = values.into_iter().last().unwrap_or(Value::Null);
                if job.command.array {
                    if let Value::Array(items) = &mut alone {
                        if items.len() == 1 {
                            alone = items.pop().unwrap();
                        }
                    }
                }
                assert_eq!(once.exit, exit, "{name} {path}");
                assert_eq!(once.result, alone, "{name} {path}");
                assert!(
                    once.result.to_string().contains("good.ma") == (file == &good)
                        || name == "stats",
                    "{name} {path}: {}",
                    once.result
                );
            }
        }
        // A command line that cannot be parsed is a usage error for each file, as before.
        let job = Job {
            command: find("check").unwrap(),
            args: vec!["--no-such-option".into()],
            sha256: false,
        };
        let o = run_one(&ctx(), &job, good.to_str().unwrap(), None);
        assert_eq!(o.exit, Some(2));
        assert_eq!(o.problems[0]["code"], "usage");
    }

    #[test]
    fn one_element_arrays_are_unwrapped_as_written() {
        assert_eq!(
            only_item(r#"[{"a":[1,2],"b":0.1}]"#.into()),
            r#"{"a":[1,2],"b":0.1}"#
        );
        assert_eq!(only_item("[1,2]".into()), "[1,2]");
        assert_eq!(only_item("[]".into()), "[]");
        assert_eq!(only_item(r#"{"a":1}"#.into()), r#"{"a":1}"#);
        assert_eq!(only_item("[".into()), "[");
    }

    #[test]
    fn workers_keep_their_heap_unless_the_user_tunes_it() {
        let t = super::super::supervise::malloc_tunables();
        if cfg!(all(target_os = "linux", target_env = "gnu"))
            && std::env::var_os("GLIBC_TUNABLES").is_none()
        {
            let t = t.unwrap();
            assert!(
                t.contains("glibc.malloc.trim_threshold=") && !t.contains(' '),
                "{t}"
            );
        } else {
            assert!(t.is_none());
        }
    }
}
