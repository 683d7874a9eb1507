//! `mayaio batch COMMAND ...`: list, shard, resume, supervise, record, summarise.

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::io::{IsTerminal, Read, Write};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use clap::{Args, CommandFactory, FromArgMatches, Parser};
use mayaio::batch::discover::{self, Entry, FileList, Input};
use mayaio::batch::mapping::PathMapping;
use mayaio::batch::merge::read_output;
use mayaio::batch::record::{
    FileMeta, FileRecord, Header, Json, ListInfo, Outcome, Raw, Record, Status, Tally,
};
use mayaio::batch::resume::Resume;
use mayaio::batch::shard::{list_digest, Shard};
use mayaio::batch::SCHEMA_VERSION;

use super::registry::{self, Job, Writes};
use super::supervise::{self, Events, PoolOptions, Task};
use super::{InputArgs, RunOptions};
use crate::common::{CmdResult, Ctx, Failure};

/// The options of `mayaio batch COMMAND`.
#[derive(Args, Debug, Clone, Default)]
pub struct RunArgs {
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub options: RunOptions,
    /// Process only shard I of N (1-based), by a stable hash of each file's key.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Write one JSON record per file, as soon as it is done, to OUT (`-`: stdout).
    #[arg(long, value_name = "OUT|-")]
    pub jsonl: Option<String>,
    /// Skip files that this earlier output reports with the same size and modification
    /// time; it is rewritten with their records and continued (unless --jsonl names
    /// another output).
    #[arg(long, value_name = "OUT.jsonl")]
    pub resume: Option<String>,
    #[command(flatten)]
    pub quiet: crate::common::QuietArg,
    /// Exit 0 once every file has its record, whatever their statuses (for farm tasks,
    /// which fail on a non-zero exit); the batch's own trouble still exits non-zero.
    #[arg(long)]
    pub no_fail: bool,
    /// Arguments given to the command for every file.
    #[arg(last = true, value_name = "COMMAND-ARGS")]
    pub args: Vec<String>,
}

#[derive(Parser, Debug)]
struct RunCli {
    #[command(flatten)]
    run: RunArgs,
}

/// The program that runs workers: this binary, or what Python set.
static WORKER_PROGRAM: std::sync::Mutex<Option<Vec<OsString>>> = std::sync::Mutex::new(None);

/// Sets the program (and leading arguments) that batch workers run, for a process whose
/// own executable is not `mayaio` (the Python interpreter running the CLI in-process).
pub fn set_worker_program(program: Vec<OsString>) {
    if let Ok(mut p) = WORKER_PROGRAM.lock() {
        *p = Some(program);
    }
}

fn worker_program() -> Result<Vec<OsString>, Failure> {
    if let Some(p) = WORKER_PROGRAM.lock().ok().and_then(|p| p.clone()) {
        return Ok(p);
    }
    if let Some(p) = std::env::var_os("MAYAIO_WORKER_EXE") {
        return Ok(vec![p]);
    }
    let exe = std::env::current_exe()
        .map_err(|e| Failure::Usage(format!("cannot find the mayaio binary for workers: {e}")))?;
    Ok(vec![exe.into_os_string()])
}

/// Lists the inputs of a run (also for `list` and the farm jobs).
pub(crate) fn discover_inputs(input: &InputArgs) -> Result<FileList, Failure> {
    let mut inputs: Vec<Input> = input.inputs.iter().cloned().map(Input::Path).collect();
    for f in &input.files_from {
        let bytes = if f == "-" {
            let mut b = Vec::new();
            std::io::stdin().read_to_end(&mut b)?;
            b
        } else {
            std::fs::read(f).map_err(|e| mayaio::Error::io(f.clone(), e))?
        };
        inputs.push(Input::FileList(bytes));
    }
    if let Some(l) = &input.list {
        let text = std::fs::read_to_string(l).map_err(|e| mayaio::Error::io(l.clone(), e))?;
        inputs.push(Input::Frozen(discover::read_manifest(&text, l)?));
    }
    if inputs.is_empty() {
        return Err(Failure::Usage(
            "no inputs: give files, directories, --files-from or --list".into(),
        ));
    }
    let options = discover::Options {
        globs: input.glob.clone(),
        excludes: input.exclude.clone(),
        follow_symlinks: input.follow_symlinks,
    };
    Ok(discover::discover(&inputs, &options)?)
}

/// The path mapping of a run.
pub(crate) fn mapping_of(options: &RunOptions) -> Result<PathMapping, Failure> {
    let mut m = PathMapping::default();
    if let Some(f) = &options.path_mapping_rules {
        let text = std::fs::read_to_string(f).map_err(|e| mayaio::Error::io(f.clone(), e))?;
        m.add_openjd(&text, f)?;
    }
    for r in &options.map_root {
        m.add_rule(r)?;
    }
    Ok(m)
}

/// The output file of a command that writes, for one file.
pub(crate) fn output_of(options: &RunOptions, key: &str) -> Option<String> {
    let dir = options.output_dir.as_ref()?;
    let mut rel = std::path::PathBuf::from(key.replace('#', "_"));
    if let Some(ext) = &options.ext {
        rel.set_extension(ext.trim_start_matches('.'));
    }
    // Keys of files named by absolute paths: keep them under DIR.
    let rel: std::path::PathBuf = rel
        .components()
        .filter(|c| matches!(c, std::path::Component::Normal(_)))
        .collect();
    Some(
        std::path::Path::new(dir)
            .join(rel)
            .to_string_lossy()
            .into_owned(),
    )
}

/// What is decided before a file reaches a worker: too large to process.
pub(crate) fn precheck<V: Json>(
    meta: FileMeta,
    options: &RunOptions,
    path: &str,
) -> Option<Outcome<V>> {
    let (Some(max), Some(size)) = (options.max_file_size, meta.size) else {
        return None;
    };
    (size > max).then(|| {
        Outcome::batch(
            Status::TooLarge,
            "too-large",
            format!("{size} bytes, more than --max-file-size {max}"),
            path,
        )
    })
}

/// Records of `entries` run in this process on `jobs` threads, in entry order: Python's
/// local `mayaio.batch.map` (no worker processes: no timeout, no crash containment).
pub fn local_records(
    ctx: &Ctx,
    job: &Job,
    entries: &[Entry],
    options: &RunOptions,
    jobs: usize,
) -> Result<Vec<FileRecord>, Failure> {
    let mapping = mapping_of(options)?;
    let next = AtomicUsize::new(0);
    let results: Vec<std::sync::Mutex<Option<FileRecord>>> = entries
        .iter()
        .map(|_| std::sync::Mutex::new(None))
        .collect();
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(entries.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(e) = entries.get(i) else { break };
                let mapped = mapping.apply(&e.path);
                let meta = FileMeta::of(std::path::Path::new(&mapped));
                let outcome = precheck(meta, options, &mapped).unwrap_or_else(|| {
                    registry::run_one(ctx, job, &mapped, output_of(options, &e.key).as_deref())
                });
                let rec = FileRecord::new(e, Some(&mapped), meta, outcome);
                if let Ok(mut slot) = results[i].lock() {
                    *slot = Some(rec);
                }
            });
        }
    });
    Ok(results
        .into_iter()
        .filter_map(|m| m.into_inner().ok().flatten())
        .collect())
}

enum Sink {
    None,
    Stdout,
    /// The file, and when it was last flushed (None: nothing waits to be written).
    File(std::io::BufWriter<std::fs::File>, String, Option<Instant>),
}

/// How long a finished file's record may wait in the buffer: records reach the output at
/// once to the eye, without a write per file (thousands of small files a second).
const FLUSH_EVERY: Duration = Duration::from_millis(50);

impl Sink {
    fn line(&mut self, line: &str) -> Result<(), Failure> {
        let r = match self {
            Sink::None => Ok(()),
            Sink::Stdout => {
                let mut out = std::io::stdout().lock();
                out.write_all(line.as_bytes())
                    .and_then(|()| out.write_all(b"\n"))
                    .and_then(|()| out.flush())
            }
            Sink::File(w, _, since) => {
                let first = *since.get_or_insert_with(Instant::now);
                w.write_all(line.as_bytes())
                    .and_then(|()| w.write_all(b"\n"))
                    .and_then(|()| {
                        if first.elapsed() >= FLUSH_EVERY {
                            *since = None;
                            w.flush()
                        } else {
                            Ok(())
                        }
                    })
            }
        };
        self.failed(r)
    }

    /// Writes out what waits in the buffer: when it has waited [`FLUSH_EVERY`] (`all`
    /// false), or now (`all`: the run ends or stops).
    fn flush(&mut self, all: bool) -> Result<(), Failure> {
        let r = match self {
            Sink::File(w, _, since) => match since {
                Some(t) if all || t.elapsed() >= FLUSH_EVERY => {
                    *since = None;
                    w.flush()
                }
                _ => Ok(()),
            },
            _ => Ok(()),
        };
        self.failed(r)
    }

    fn failed(&self, r: std::io::Result<()>) -> Result<(), Failure> {
        r.map_err(|e| {
            let name = match self {
                Sink::File(_, n, _) => n.clone(),
                _ => "stdout".into(),
            };
            Failure::Error(mayaio::Error::io(name, e))
        })
    }
}

/// Opens the output; with a resumed output, first rewrites it with `prefix` (atomically).
fn open_sink(name: Option<&str>, prefix: &str) -> Result<Sink, Failure> {
    let Some(name) = name else {
        return Ok(Sink::None);
    };
    if name == "-" {
        let mut s = Sink::Stdout;
        if !prefix.is_empty() {
            s.line(prefix.trim_end_matches('\n'))?;
        }
        return Ok(s);
    }
    let io = |e| Failure::Error(mayaio::Error::io(name.to_string(), e));
    let path = std::path::Path::new(name);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = path.with_file_name(format!(
        ".{}.tmp{}",
        path.file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default(),
        std::process::id()
    ));
    std::fs::write(&tmp, prefix).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(io)?;
    Ok(Sink::File(
        std::io::BufWriter::with_capacity(1 << 16, file),
        name.to_string(),
        None,
    ))
}

struct Progress {
    bar: indicatif::ProgressBar,
    files_total: u64,
    files_done: u64,
    start: Instant,
}

impl Progress {
    fn new(files: u64, bytes: u64, quiet: bool) -> Progress {
        let bar = if quiet || !std::io::stderr().is_terminal() || files == 0 {
            indicatif::ProgressBar::hidden()
        } else {
            let bar = indicatif::ProgressBar::new(bytes);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:30} {binary_bytes}/{binary_total_bytes} {binary_bytes_per_sec} ETA {eta} {msg}",
            ) {
                bar.set_style(style);
            }
            bar
        };
        Progress {
            bar,
            files_total: files,
            files_done: 0,
            start: Instant::now(),
        }
    }

    fn done(&mut self, bytes: u64) {
        self.files_done += 1;
        if self.bar.is_hidden() {
            return;
        }
        self.bar.inc(bytes);
        let secs = self.start.elapsed().as_secs_f64().max(1e-9);
        self.bar.set_message(format!(
            "{}/{} files, {:.0} files/s",
            self.files_done,
            self.files_total,
            self.files_done as f64 / secs
        ));
    }
}

struct Runner<'a> {
    entries: &'a [Entry],
    tasks_entry: Vec<usize>,
    mapped: Vec<String>,
    metas: Vec<FileMeta>,
    sink: Sink,
    text: bool,
    tally: Tally,
    progress: Progress,
    quiet: bool,
    error: Option<Failure>,
}

impl Runner<'_> {
    fn record(&mut self, entry_index: usize, outcome: Outcome<Raw>) {
        let e = &self.entries[entry_index];
        let meta = self.metas[entry_index];
        let rec = FileRecord::new(e, Some(&self.mapped[entry_index]), meta, outcome);
        self.tally.add(rec.status, rec.size);
        self.progress.done(rec.size.unwrap_or(0));
        if self.text && rec.status != Status::Ok {
            let problems: Vec<serde_json::Value> = rec.problems.iter().map(Raw::to_value).collect();
            let why = first_message(&problems, &rec.result.to_value());
            let line = format!("{}: {}{why}", rec.path, rec.status.name());
            self.progress.bar.suspend(|| println!("{line}"));
        }
        if self.error.is_none() {
            if let Err(f) = self.sink.line(&rec.to_line()) {
                self.error = Some(f);
            }
        }
    }
}

/// The first message of a record (its own problems, else the result's), for text output.
fn first_message(problems: &[serde_json::Value], result: &serde_json::Value) -> String {
    let from = |v: &serde_json::Value| {
        v.get("message")
            .and_then(|m| m.as_str())
            .map(|m| format!(": {}", m.lines().next().unwrap_or("")))
    };
    problems
        .first()
        .and_then(from)
        .or_else(|| {
            result
                .get("problems")
                .and_then(|p| p.as_array())
                .and_then(|p| {
                    p.iter()
                        .find(|d| d.get("severity").and_then(|s| s.as_str()) == Some("error"))
                })
                .and_then(from)
        })
        .unwrap_or_default()
}

impl Events for Runner<'_> {
    fn done(&mut self, index: usize, outcome: Outcome<Raw>) {
        let entry = self.tasks_entry[index];
        self.record(entry, outcome);
    }

    fn tick(&mut self) {
        if self.error.is_none() {
            if let Err(f) = self.sink.flush(false) {
                self.error = Some(f);
            }
        }
    }

    fn worker_text(&self, line: &str) {
        if !self.quiet {
            self.progress.bar.suspend(|| eprintln!("{line}"));
        }
    }
}

fn human_bytes(n: u64) -> String {
    let n = n as f64;
    if n >= 1e9 {
        format!("{:.2} GB", n / 1e9)
    } else if n >= 1e6 {
        format!("{:.1} MB", n / 1e6)
    } else if n >= 1e3 {
        format!("{:.1} kB", n / 1e3)
    } else {
        format!("{n} B")
    }
}

pub(crate) fn counts_text(counts: &BTreeMap<Status, u64>) -> String {
    Status::ALL
        .iter()
        .filter_map(|s| counts.get(s).map(|n| format!("{n} {}", s.name())))
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn run(_ctx: &Ctx, words: &[String], globals: &[String]) -> CmdResult {
    let name = words[0].clone();
    let Some(command) = registry::find(&name) else {
        return Err(Failure::Usage(format!("no per-file command '{name}'")));
    };
    // Once per process: the names live as long as it.
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    let cli = RunCli::command()
        .name(leak(format!("batch {name}")))
        .bin_name(leak(format!("mayaio batch {name}")))
        .about(format!(
            "Run `mayaio {} --json` on many files ({}).",
            command.argv.join(" "),
            command.about
        ));
    let matches = match cli.try_get_matches_from(words) {
        Ok(m) => m,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return Ok(());
        }
        Err(e) => return Err(Failure::Usage(e.to_string().trim_end().to_string())),
    };
    let args = RunCli::from_arg_matches(&matches)
        .map_err(|e| Failure::Usage(e.to_string()))?
        .run;
    if command.writes == Writes::Positional && args.options.output_dir.is_none() {
        return Err(Failure::Usage(format!(
            "batch {name} writes a file per input: give -o DIR (and --ext EXT)"
        )));
    }
    let started = Instant::now();
    let list = discover_inputs(&args.input)?;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let mine: Vec<Entry> = list.shard(shard);
    let mapping = mapping_of(&args.options)?;
    let mut skipped: BTreeMap<String, u64> = BTreeMap::new();
    for s in &list.skipped {
        let key = serde_json::to_value(s.reason)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        *skipped.entry(key).or_default() += 1;
    }
    let header = Header {
        schema_version: SCHEMA_VERSION,
        tool: format!("mayaio {}", env!("CARGO_PKG_VERSION")),
        command: name.clone(),
        args: args.args.clone(),
        shard,
        list: ListInfo {
            files: list.entries.len() as u64,
            sha256: list.digest(),
        },
        shard_list: ListInfo {
            files: mine.len() as u64,
            sha256: list_digest(mine.iter().map(|e| e.key.as_str())),
        },
        skipped: skipped.clone(),
        problems: list
            .problems
            .iter()
            .map(|p| {
                mayaio::batch::record::diagnostic("error", "unlisted", &p.path, p.message.clone())
            })
            .collect(),
        merged_shards: None,
    };
    if !args.quiet.quiet {
        for p in &list.problems {
            eprintln!("mayaio: {}: {}", p.path, p.message);
        }
        let out_of_tree = skipped.get("symlink-out-of-tree").copied().unwrap_or(0);
        if out_of_tree > 0 {
            eprintln!(
                "mayaio: {out_of_tree} symbolic link(s) out of the tree not followed (--follow-symlinks)"
            );
        }
    }
    // What an earlier output already reports.
    let resume = match &args.resume {
        Some(r) => match std::fs::read_to_string(r) {
            Ok(text) => {
                let old = read_output(&text, r);
                if let Some(h) = &old.header {
                    if h.command != name || h.args != args.args {
                        return Err(Failure::Usage(format!(
                            "{r} is the output of `batch {} {}`, not of `batch {name} {}`",
                            h.command,
                            h.args.join(" "),
                            args.args.join(" ")
                        )));
                    }
                }
                Resume::new(old)
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Resume::default(),
            Err(e) => return Err(Failure::Error(mayaio::Error::io(r.clone(), e))),
        },
        None => Resume::default(),
    };
    let mapped: Vec<String> = mine.iter().map(|e| mapping.apply(&e.path)).collect();
    let metas: Vec<FileMeta> = mapped
        .iter()
        .map(|p| FileMeta::of(std::path::Path::new(p)))
        .collect();
    let mut prefix = Record::Header(header).to_line();
    prefix.push('\n');
    let mut tally = Tally::default();
    let mut todo: Vec<usize> = Vec::new();
    let mut resumed = 0u64;
    for (i, e) in mine.iter().enumerate() {
        match resume.done(&e.path, metas[i]) {
            Some(old) => {
                prefix.push_str(&old.to_line());
                prefix.push('\n');
                tally.add(old.status, old.size);
                resumed += 1;
            }
            None => todo.push(i),
        }
    }
    let out_name = args.jsonl.clone().or_else(|| args.resume.clone());
    let sink = open_sink(out_name.as_deref(), &prefix)?;
    let text = out_name.is_none();
    let bytes_todo: u64 = todo.iter().map(|&i| metas[i].size.unwrap_or(0)).sum();
    let mut runner = Runner {
        entries: &mine,
        tasks_entry: Vec::new(),
        mapped: mapped.clone(),
        metas: metas.clone(),
        sink,
        text,
        tally,
        progress: Progress::new(todo.len() as u64, bytes_todo, args.quiet.quiet),
        quiet: args.quiet.quiet,
        error: None,
    };
    // Too large: decided here. The rest go to workers, largest first (so that one big file
    // does not finish last on its own).
    let mut work: Vec<usize> = Vec::new();
    for &i in &todo {
        match precheck(metas[i], &args.options, &mapped[i]) {
            Some(o) => runner.record(i, o),
            None => work.push(i),
        }
    }
    work.sort_by(|&a, &b| {
        metas[b]
            .size
            .unwrap_or(0)
            .cmp(&metas[a].size.unwrap_or(0))
            .then(a.cmp(&b))
    });
    let tasks: Vec<Task> = work
        .iter()
        .map(|&i| Task {
            path: mapped[i].clone(),
            out: output_of(&args.options, &mine[i].key),
            size: metas[i].size.unwrap_or(0),
        })
        .collect();
    runner.tasks_entry = work;
    let stop = Arc::new(AtomicBool::new(false));
    let signal = Arc::new(AtomicUsize::new(0));
    stop_on_signals(&stop, &signal);
    let mut completed = true;
    if !tasks.is_empty() {
        let mut command_line = worker_program()?;
        command_line.extend(globals.iter().map(OsString::from));
        command_line.extend(
            ["batch", "worker", "--command", name.as_str()]
                .iter()
                .map(OsString::from),
        );
        if args.options.sha256 {
            command_line.push("--sha256".into());
        }
        command_line.push("--".into());
        command_line.extend(args.args.iter().map(OsString::from));
        let jobs = args
            .options
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let pool = PoolOptions {
            command: command_line,
            jobs,
            timeout: args.options.timeout.map(Duration::from_secs_f64),
            threads: args.options.worker_threads.unwrap_or(1),
        };
        completed = supervise::run(&pool, &tasks, &mut runner, &stop).map_err(Failure::Usage)?;
    }
    runner.progress.bar.finish_and_clear();
    if let Some(f) = runner.error.take() {
        return Err(f);
    }
    let elapsed = started.elapsed().as_secs_f64();
    let mut summary = runner.tally.summary(elapsed, !completed, resumed);
    if !list.problems.is_empty() {
        summary.exit = summary.exit.max(2);
    }
    if !completed {
        // 128 + the signal, as a shell reports it: 130 SIGINT, 143 SIGTERM, 129 SIGHUP.
        let sig = match signal.load(Ordering::SeqCst) {
            0 => 2,
            n => n.min(127),
        };
        summary.exit = 128 + sig as i32;
    }
    let exit = if args.no_fail && completed {
        if list.problems.is_empty() {
            0
        } else {
            2
        }
    } else {
        summary.exit
    };
    runner
        .sink
        .line(&Record::Summary(summary.clone()).to_line())?;
    runner.sink.flush(true)?;
    if !args.quiet.quiet {
        let rate = |n: f64| n / elapsed.max(1e-9);
        eprintln!(
            "mayaio batch {name}{}: {} files ({}) in {:.2} s ({:.0} files/s, {}/s): {}{}{}",
            if shard.count > 1 {
                format!(" shard {shard}")
            } else {
                String::new()
            },
            summary.files,
            human_bytes(summary.bytes),
            elapsed,
            rate(runner.progress.files_done as f64),
            human_bytes(rate(bytes_todo as f64) as u64),
            counts_text(&summary.counts),
            if resumed > 0 {
                format!(" ({resumed} from the resumed output)")
            } else {
                String::new()
            },
            if completed { "" } else { "; interrupted" },
        );
    }
    match exit {
        0 => Ok(()),
        code => Err(Failure::Exit(code)),
    }
}

/// SIGINT, SIGTERM and SIGHUP (Ctrl-C elsewhere) stop a run cleanly: the workers are
/// stopped, every record so far is flushed, the summary says `interrupted`. `signal` gets
/// the signal's number. Replaces the CLI's exit-at-once cleanup handler, which batch runs do
/// not install (`crate::run`).
#[cfg(unix)]
fn stop_on_signals(stop: &Arc<AtomicBool>, signal: &Arc<AtomicUsize>) {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    for sig in [SIGINT, SIGTERM, SIGHUP] {
        // The number first: the run reads it once it sees `stop`.
        let _ = signal_hook::flag::register_usize(sig, signal.clone(), sig as usize);
        let _ = signal_hook::flag::register(sig, stop.clone());
    }
}

#[cfg(not(unix))]
fn stop_on_signals(stop: &Arc<AtomicBool>, signal: &Arc<AtomicUsize>) {
    let (stop, signal) = (stop.clone(), signal.clone());
    // Fails when a handler is already set (a second batch in one process): Ctrl-C then
    // keeps its default action.
    let _ = ctrlc::set_handler(move || {
        signal.store(2, Ordering::SeqCst);
        stop.store(true, Ordering::SeqCst);
    });
}
