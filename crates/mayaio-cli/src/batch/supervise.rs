//! Supervised worker processes: `-j N` copies of the `mayaio` binary in worker mode, fed
//! one file at a time. A worker that dies on a file (abort, segfault, out-of-memory kill)
//! makes that file `crashed`; one that takes longer than the timeout is killed and the file
//! is `timeout`; either way a new worker takes its place and the batch goes on. Memory stays
//! bounded: each worker holds one file at a time, and a slow file holds up one worker only.
//!
//! Each worker has at least [`DEPTH`] requests in its pipe (more for small files, up to
//! [`MAX_DEPTH`] or [`QUEUE_BYTES`]): the next one is waiting when it answers, so it never
//! idles until the supervisor is scheduled again (on busy cores that wait cost a small
//! file's whole time). A worker answers in order; the file it works on is the first of its
//! queue, whose clock starts when the one before it is answered. When a worker dies or is
//! stopped, the first file gets the verdict and the others go back to the queue.
//!
//! Small files cost the supervisor a wake-up each unless answers and requests travel in
//! groups: a worker still writes one line per file (nothing it finished is lost when it
//! dies), but the thread reading its answers takes every line already there at once and
//! then pauses [`COALESCE`] before reading again, and the supervisor answers a group with
//! one write of the next requests. With `-j 2` on 2 cores the supervisor's wake-ups were
//! about a sixth of the batch's CPU time on 10,000 small files.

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
    /// Its size in bytes (0 when unknown): how many files a worker's queue holds.
    pub size: u64,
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
    /// The answer lines a worker wrote, as many as had arrived (at least one).
    Lines {
        slot: usize,
        gen: u64,
        lines: Vec<String>,
    },
    Stderr {
        line: String,
    },
    Exit {
        slot: usize,
        gen: u64,
    },
}

struct Slot {
    child: Option<Child>,
    stdin: Option<ChildStdin>,
    gen: u64,
    /// Tasks sent and not answered, in order: the first is being worked on, since when.
    tasks: VecDeque<(usize, Instant)>,
    /// The bytes of the files in `tasks`.
    queued: u64,
    /// Requests not yet written to the worker (the last `unsent` of `tasks`).
    pending: Vec<u8>,
    unsent: usize,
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

/// Requests each worker holds at least (one at work, the rest waiting in its pipe).
const DEPTH: usize = 2;

/// Requests a worker holds at most, while their files add up to less than [`QUEUE_BYTES`]:
/// enough small files that a worker does not run dry while its answers wait [`COALESCE`],
/// few enough that at the end no worker sits on a long queue while the others idle.
const MAX_DEPTH: usize = 16;

/// See [`MAX_DEPTH`].
const QUEUE_BYTES: u64 = 4 << 20;

/// How long the thread reading a worker's answers waits after handing on what it read:
/// the answers written meanwhile come in one read, to the supervisor in one wake-up.
/// Windows sleeps in steps of about 15 ms, longer than a queue of small files lasts: no
/// pause there.
const COALESCE: Duration = if cfg!(unix) {
    Duration::from_millis(1)
} else {
    Duration::ZERO
};

/// Reads a worker's stdout: every complete line already read at once, then a pause
/// ([`COALESCE`]); the end of the stream (or text that is not UTF-8) ends it.
fn read_answers(out: impl std::io::Read, slot: usize, gen: u64, tx: &Sender<Event>) {
    let mut reader = BufReader::with_capacity(1 << 16, out);
    loop {
        let mut lines = Vec::new();
        let mut end = false;
        loop {
            let mut line = String::new();
            match reader.read_line(&mut line) {
                Ok(0) | Err(_) => {
                    end = true;
                    break;
                }
                Ok(_) => {}
            }
            if line.ends_with('\n') {
                line.pop();
                if line.ends_with('\r') {
                    line.pop();
                }
            }
            lines.push(line);
            if !reader.buffer().contains(&b'\n') {
                break;
            }
        }
        if !lines.is_empty() && tx.send(Event::Lines { slot, gen, lines }).is_err() {
            return;
        }
        if end {
            break;
        }
        if !COALESCE.is_zero() {
            std::thread::sleep(COALESCE);
        }
    }
    let _ = tx.send(Event::Exit { slot, gen });
}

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
            std::thread::spawn(move || read_answers(out, slot, gen, &tx));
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
        s.queued = 0;
        s.pending.clear();
        s.unsent = 0;
        Ok(())
    }

    /// True when the worker's queue takes one more file.
    fn wants(&self, slot: usize) -> bool {
        let s = &self.slots[slot];
        s.tasks.len() < DEPTH || (s.tasks.len() < MAX_DEPTH && s.queued < QUEUE_BYTES)
    }

    /// Queues a task for the worker (written by [`Pool::flush`]); false when the worker is
    /// gone (the task is not taken).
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
        if s.stdin.is_none() {
            return false;
        }
        s.pending.extend_from_slice(line.as_bytes());
        s.unsent += 1;
        s.queued += task.size;
        s.tasks.push_back((index, Instant::now()));
        true
    }

    /// Writes the queued requests in one go. When the worker is gone, the tasks they
    /// carried are taken back and returned (in order).
    fn flush(&mut self, slot: usize, tasks: &[Task]) -> Result<(), Vec<usize>> {
        let s = &mut self.slots[slot];
        let unsent = std::mem::take(&mut s.unsent);
        if unsent == 0 {
            return Ok(());
        }
        let written = match s.stdin.as_mut() {
            Some(stdin) => stdin
                .write_all(&s.pending)
                .and_then(|()| stdin.flush())
                .is_ok(),
            None => false,
        };
        s.pending.clear();
        if written {
            return Ok(());
        }
        let keep = s.tasks.len().saturating_sub(unsent);
        let back: Vec<usize> = s.tasks.drain(keep..).map(|(i, _)| i).collect();
        for &i in &back {
            s.queued = s.queued.saturating_sub(tasks[i].size);
        }
        Err(back)
    }

    /// Takes the first task off a worker's queue (answered, or given its verdict).
    fn pop(&mut self, slot: usize, tasks: &[Task]) -> Option<(usize, Instant)> {
        let s = &mut self.slots[slot];
        let first = s.tasks.pop_front()?;
        s.queued = s.queued.saturating_sub(tasks[first.0].size);
        Some(first)
    }

    fn kill(&mut self, slot: usize) -> Option<std::process::ExitStatus> {
        let s = &mut self.slots[slot];
        s.stdin = None;
        s.gen += 1;
        s.pending.clear();
        s.unsent = 0;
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

    /// A worker that could not take its requests. One that died at work is left to its
    /// exit, which reports the file and requeues the rest (`Ok(true)`: stop feeding it);
    /// one that died before it started is killed and counted (`Ok(false)`: respawn and
    /// try again), and a batch whose workers keep dying before any answer gives up.
    fn lost(&mut self, slot: usize) -> Result<bool, String> {
        if !self.slots[slot].tasks.is_empty() {
            self.slots[slot].stdin = None;
            return Ok(true);
        }
        self.kill(slot);
        self.early_deaths += 1;
        if self.early_deaths > 3 && !self.answered {
            return Err(format!(
                "workers die before answering:\n{}",
                self.tail(slot)
            ));
        }
        Ok(false)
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
                queued: 0,
                pending: Vec::new(),
                unsent: 0,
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
                if pool.lost(slot)? {
                    break;
                }
            }
        }};
    }
    // Fills a worker's queue (`Pool::wants`) and writes the new requests in one go.
    macro_rules! fill {
        ($slot:expr) => {{
            let slot = $slot;
            loop {
                while pool.wants(slot)
                    && (next < tasks.len() || !retry.is_empty())
                    && (pool.slots[slot].stdin.is_some() || pool.slots[slot].child.is_none())
                {
                    feed!(slot);
                }
                if pool.slots[slot].tasks.is_empty() {
                    feed!(slot); // nothing left: closes its input
                }
                let Err(back) = pool.flush(slot, tasks) else {
                    break;
                };
                for &index in back.iter().rev() {
                    retry.push_front(index);
                }
                if pool.lost(slot)? {
                    break;
                }
            }
        }};
    }
    // The files a worker still held behind the one it worked on, back to the queue front.
    macro_rules! requeue {
        ($slot:expr) => {{
            for (index, _) in pool.slots[$slot].tasks.drain(..).rev() {
                retry.push_front(index);
            }
            pool.slots[$slot].queued = 0;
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
            Ok(Event::Lines { slot, gen, lines }) => {
                if gen != pool.slots[slot].gen {
                    continue;
                }
                for line in lines {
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
                    let Some((index, _)) = pool.pop(slot, tasks) else {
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
                }
                fill!(slot);
            }
            Ok(Event::Exit { slot, gen }) => {
                if gen != pool.slots[slot].gen {
                    continue;
                }
                let task = pool.pop(slot, tasks);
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
                let Some((index, started)) = pool.pop(slot, tasks) else {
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
