//! Supervised worker processes: `-j N` copies of the `mayaio` binary in worker mode, fed
//! one file at a time. A worker that dies on a file (abort, segfault, out-of-memory kill)
//! makes that file `crashed`; one that takes longer than the timeout is killed and the file
//! is `timeout`; either way a new worker takes its place and the batch goes on. Memory stays
//! bounded: each worker holds one file at a time, and a slow file holds up one worker only.
//!
//! Each worker has [`DEPTH`] requests in its pipe: the next one is waiting when it answers,
//! so it never idles until the supervisor is scheduled again (on busy cores that wait cost
//! a small file's whole time). A worker answers in order; the file it works on is the first
//! of its queue, whose clock starts when the one before it is answered. When a worker dies
//! or is stopped, the first file gets the verdict and the others go back to the queue.

use std::collections::VecDeque;
use std::ffi::OsString;
use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use mayaio::batch::record::{Outcome, Raw, Status};

use super::worker::{Reply, Request, REPLY};

/// One file to hand to a worker.
#[derive(Debug, Clone)]
pub struct Task {
    /// Where the worker reads the file (after path mapping).
    pub path: String,
    /// The output file, for commands that write.
    pub out: Option<String>,
}

/// What the pool reports to its owner.
pub trait Events {
    /// Task `index` is done.
    fn done(&mut self, index: usize, outcome: Outcome<Raw>);
    /// Called about ten times a second.
    fn tick(&mut self) {}
    /// A line a worker wrote on stderr (or stray stdout).
    fn worker_text(&self, line: &str);
}

/// How workers are started.
pub struct PoolOptions {
    /// Program and leading arguments (`mayaio [globals] batch worker --command C ...`).
    pub command: Vec<OsString>,
    pub jobs: usize,
    pub timeout: Option<Duration>,
    /// Threads a worker uses inside one file (`RAYON_NUM_THREADS`).
    pub threads: usize,
}

enum Event {
    Line { slot: usize, gen: u64, line: String },
    Stderr { line: String },
    Exit { slot: usize, gen: u64 },
}

struct Slot {
    child: Option<Child>,
    stdin: Option<ChildStdin>,
    gen: u64,
    /// Tasks sent and not answered, in order: the first is being worked on, since when.
    tasks: VecDeque<(usize, Instant)>,
    tail: Arc<Mutex<VecDeque<String>>>,
}

struct Pool<'a> {
    options: &'a PoolOptions,
    tx: Sender<Event>,
    slots: Vec<Slot>,
    /// Workers that died without ever answering, in a row.
    early_deaths: usize,
    answered: bool,
}

const TAIL: usize = 12;

/// Requests each worker holds at once (one at work, the rest waiting in its pipe).
const DEPTH: usize = 2;

impl Pool<'_> {
    fn spawn(&mut self, slot: usize) -> std::io::Result<()> {
        let (program, rest) = self
            .options
            .command
            .split_first()
            .ok_or_else(|| std::io::Error::other("no worker program"))?;
        let mut command = Command::new(program);
        command
            .args(rest)
            .env("RAYON_NUM_THREADS", self.options.threads.max(1).to_string());
        if let Some(tunables) = malloc_tunables() {
            command.env("GLIBC_TUNABLES", tunables);
        }
        let mut child = command
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()?;
        let s = &mut self.slots[slot];
        s.gen += 1;
        let gen = s.gen;
        s.tail = Arc::new(Mutex::new(VecDeque::new()));
        s.stdin = child.stdin.take();
        if let Some(out) = child.stdout.take() {
            let tx = self.tx.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(out).lines() {
                    let Ok(line) = line else { break };
                    if tx.send(Event::Line { slot, gen, line }).is_err() {
                        return;
                    }
                }
                let _ = tx.send(Event::Exit { slot, gen });
            });
        }
        if let Some(err) = child.stderr.take() {
            let tx = self.tx.clone();
            let tail = s.tail.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(err).lines() {
                    let Ok(line) = line else { break };
                    if let Ok(mut t) = tail.lock() {
                        if t.len() == TAIL {
                            t.pop_front();
                        }
                        t.push_back(line.clone());
                    }
                    if tx.send(Event::Stderr { line }).is_err() {
                        return;
                    }
                }
            });
        }
        s.child = Some(child);
        s.tasks.clear();
        Ok(())
    }

    /// Sends a task; false when the worker is gone (the task is not taken).
    fn send(&mut self, slot: usize, index: usize, task: &Task) -> bool {
        let req = Request {
            id: index as u64,
            path: task.path.clone(),
            out: task.out.clone(),
        };
        let Ok(mut line) = serde_json::to_string(&req) else {
            return false;
        };
        line.push('\n');
        let s = &mut self.slots[slot];
        let Some(stdin) = s.stdin.as_mut() else {
            return false;
        };
        if stdin
            .write_all(line.as_bytes())
            .and_then(|()| stdin.flush())
            .is_err()
        {
            return false;
        }
        s.tasks.push_back((index, Instant::now()));
        true
    }

    fn kill(&mut self, slot: usize) -> Option<std::process::ExitStatus> {
        let s = &mut self.slots[slot];
        s.stdin = None;
        s.gen += 1;
        let mut child = s.child.take()?;
        let _ = child.kill();
        child.wait().ok()
    }

    /// Reaps a worker whose stdout closed.
    fn reap(&mut self, slot: usize) -> Option<std::process::ExitStatus> {
        let s = &mut self.slots[slot];
        s.stdin = None;
        let mut child = s.child.take()?;
        // Its stdout is closed: it has exited or is about to.
        let deadline = Instant::now() + Duration::from_secs(2);
        loop {
            match child.try_wait() {
                Ok(Some(status)) => return Some(status),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5))
                }
                _ => {
                    let _ = child.kill();
                    return child.wait().ok();
                }
            }
        }
    }

    fn tail(&self, slot: usize) -> String {
        self.slots[slot]
            .tail
            .lock()
            .map(|t| t.iter().cloned().collect::<Vec<_>>().join("\n"))
            .unwrap_or_default()
    }
}

/// glibc's allocator settings for a worker (unless the user set their own): a worker
/// allocates and frees the same few hundred KiB for every file, and by default glibc gives
/// the top of the heap back to the system after each file and faults it in again for
/// the next (`brk` and page clearing were about 10% of a small file's CPU time). Keeping
/// up to 32 MiB free, growing by 4 MiB, and mapping only blocks of 1 MiB and more: a
/// worker holds at most 32 MiB it no longer uses.
pub(crate) fn malloc_tunables() -> Option<&'static str> {
    if !cfg!(all(target_os = "linux", target_env = "gnu"))
        || std::env::var_os("GLIBC_TUNABLES").is_some()
    {
        return None;
    }
    Some(MALLOC_TUNABLES)
}

/// See [`malloc_tunables`].
const MALLOC_TUNABLES: &str = "glibc.malloc.trim_threshold=33554432:\
                                   glibc.malloc.top_pad=4194304:\
                                   glibc.malloc.mmap_threshold=1048576";

fn describe(status: Option<std::process::ExitStatus>) -> String {
    let Some(status) = status else {
        return "the worker died".into();
    };
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            let name = match sig {
                4 => " (SIGILL)",
                6 => " (SIGABRT)",
                7 => " (SIGBUS)",
                9 => " (SIGKILL: killed, out of memory?)",
                11 => " (SIGSEGV)",
                _ => "",
            };
            return format!("the worker was killed by signal {sig}{name}");
        }
    }
    match status.code() {
        Some(c) => format!("the worker exited with status {c}"),
        None => "the worker died".into(),
    }
}

/// Runs every task on a pool of workers; returns false when stopped by `stop`.
pub fn run(
    options: &PoolOptions,
    tasks: &[Task],
    events: &mut dyn Events,
    stop: &AtomicBool,
) -> Result<bool, String> {
    let (tx, rx): (Sender<Event>, Receiver<Event>) = channel();
    let jobs = options.jobs.max(1).min(tasks.len().max(1));
    let mut pool = Pool {
        options,
        tx,
        slots: (0..jobs)
            .map(|_| Slot {
                child: None,
                stdin: None,
                gen: 0,
                tasks: VecDeque::new(),
                tail: Arc::new(Mutex::new(VecDeque::new())),
            })
            .collect(),
        early_deaths: 0,
        answered: false,
    };
    let mut next = 0usize;
    let mut retry: VecDeque<usize> = VecDeque::new();
    let mut remaining = tasks.len();
    let spawn_error = |e: std::io::Error| {
        format!(
            "cannot start a worker ({}): {e}",
            options
                .command
                .first()
                .map(|p| p.to_string_lossy().into_owned())
                .unwrap_or_default()
        )
    };
    // Hands the next task to a worker, respawning it when it is gone.
    macro_rules! feed {
        ($slot:expr) => {{
            let slot = $slot;
            loop {
                let index = match retry.pop_front() {
                    Some(i) => i,
                    None if next < tasks.len() => {
                        next += 1;
                        next - 1
                    }
                    None => {
                        if pool.slots[slot].tasks.is_empty() {
                            pool.slots[slot].stdin = None; // no more work: let it exit
                        }
                        break;
                    }
                };
                if pool.slots[slot].child.is_none() {
                    pool.spawn(slot).map_err(spawn_error)?;
                }
                if pool.send(slot, index, &tasks[index]) {
                    break;
                }
                retry.push_front(index);
                if !pool.slots[slot].tasks.is_empty() {
                    // It died at work: its exit reports the file and requeues the rest.
                    pool.slots[slot].stdin = None;
                    break;
                }
                pool.kill(slot);
                pool.early_deaths += 1;
                if pool.early_deaths > 3 && !pool.answered {
                    return Err(format!(
                        "workers die before answering:\n{}",
                        pool.tail(slot)
                    ));
                }
            }
        }};
    }
    // Fills a worker's queue up to DEPTH.
    macro_rules! fill {
        ($slot:expr) => {{
            let slot = $slot;
            while pool.slots[slot].tasks.len() < DEPTH
                && (next < tasks.len() || !retry.is_empty())
                && (pool.slots[slot].stdin.is_some() || pool.slots[slot].child.is_none())
            {
                feed!(slot);
            }
            if pool.slots[slot].tasks.is_empty() {
                feed!(slot); // nothing left: closes its input
            }
        }};
    }
    // The files a worker still held behind the one it worked on, back to the queue front.
    macro_rules! requeue {
        ($slot:expr) => {{
            for (index, _) in pool.slots[$slot].tasks.drain(..).rev() {
                retry.push_front(index);
            }
        }};
    }
    for slot in 0..jobs {
        fill!(slot);
    }
    while remaining > 0 {
        if stop.load(Ordering::SeqCst) {
            for slot in 0..jobs {
                pool.kill(slot);
            }
            return Ok(false);
        }
        match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(Event::Stderr { line }) => events.worker_text(&line),
            Ok(Event::Line { slot, gen, line }) => {
                if gen != pool.slots[slot].gen {
                    continue;
                }
                let Some(json) = line.strip_prefix(REPLY) else {
                    events.worker_text(&line);
                    continue;
                };
                let reply: Reply = match serde_json::from_str(json) {
                    Ok(r) => r,
                    Err(e) => {
                        events.worker_text(&format!("mayaio: bad worker answer: {e}"));
                        continue;
                    }
                };
                let Some((index, _)) = pool.slots[slot].tasks.pop_front() else {
                    continue;
                };
                // The next one starts now.
                if let Some((_, since)) = pool.slots[slot].tasks.front_mut() {
                    *since = Instant::now();
                }
                if reply.id as usize != index {
                    events.worker_text("mayaio: worker answered for another file");
                }
                pool.answered = true;
                pool.early_deaths = 0;
                remaining -= 1;
                events.done(index, reply.outcome);
                fill!(slot);
            }
            Ok(Event::Exit { slot, gen }) => {
                if gen != pool.slots[slot].gen {
                    continue;
                }
                let task = pool.slots[slot].tasks.pop_front();
                requeue!(slot);
                let status = pool.reap(slot);
                if let Some((index, started)) = task {
                    let tail = pool.tail(slot);
                    if !pool.answered {
                        pool.early_deaths += 1;
                        if pool.early_deaths > 3 {
                            return Err(format!(
                                "workers die before answering ({}):\n{tail}",
                                describe(status)
                            ));
                        }
                    }
                    let mut message = describe(status);
                    if !tail.is_empty() {
                        message.push_str(": ");
                        message.push_str(&tail);
                    }
                    let mut o =
                        Outcome::batch(Status::Crashed, "crashed", message, &tasks[index].path);
                    o.elapsed = started.elapsed().as_secs_f64();
                    remaining -= 1;
                    events.done(index, o);
                    fill!(slot);
                } else if next < tasks.len() || !retry.is_empty() {
                    fill!(slot);
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => return Err("worker channel closed".into()),
        }
        if let Some(limit) = options.timeout {
            for slot in 0..jobs {
                let late =
                    matches!(pool.slots[slot].tasks.front(), Some((_, t)) if t.elapsed() > limit);
                if !late {
                    continue;
                }
                let Some((index, started)) = pool.slots[slot].tasks.pop_front() else {
                    continue;
                };
                requeue!(slot);
                pool.kill(slot);
                let mut o = Outcome::batch(
                    Status::Timeout,
                    "timeout",
                    format!(
                        "took more than {:.3} s (--timeout); its worker was stopped",
                        limit.as_secs_f64()
                    ),
                    &tasks[index].path,
                );
                o.elapsed = started.elapsed().as_secs_f64();
                remaining -= 1;
                events.done(index, o);
                fill!(slot);
            }
        }
        events.tick();
    }
    for slot in 0..jobs {
        pool.slots[slot].stdin = None;
        if let Some(mut child) = pool.slots[slot].child.take() {
            let _ = child.wait();
        }
    }
    // Drain what the workers still said on stderr.
    while let Ok(Event::Stderr { line }) = rx.try_recv() {
        events.worker_text(&line);
    }
    Ok(true)
}
