//! The hidden worker mode (`mayaio batch worker`): the supervisor starts `-j N` of these
//! (the same binary) and feeds them one file at a time over stdin; each answers with one
//! line on stdout. A file that crashes or hangs its worker costs that worker only.
//!
//! Protocol, one JSON object per line: requests `{"id": N, "path": P, "out": O|null}`;
//! answers [`REPLY`] then `{"id": N, "outcome": Outcome}`. Other stdout lines (none are
//! expected) are passed on to the user as text.
//!
//! For tests only, `MAYAIO_BATCH_FAULT` (read by workers alone) makes a worker fail on
//! purpose on files whose path contains a text: `crash:TEXT` aborts the process,
//! `hang:TEXT` sleeps forever, `panic:TEXT` panics in the command; several separated by
//! commas.

use std::io::{BufRead, Write};

use clap::Args;
use serde::{Deserialize, Serialize};

use mayaio::batch::record::{Outcome, Raw, Status};

use super::registry::{self, Job};
use crate::common::{CmdResult, Ctx, Failure};

/// The marker that starts every answer line.
pub const REPLY: &str = "\u{1e}mayaio-reply ";

/// The environment variable of the test-only fault hook.
pub const FAULT_VAR: &str = "MAYAIO_BATCH_FAULT";

#[derive(Args, Debug, Clone)]
pub struct WorkerArgs {
    /// The per-file command.
    #[arg(long)]
    pub command: String,
    #[arg(long)]
    pub sha256: bool,
    /// Arguments for every file.
    #[arg(last = true)]
    pub args: Vec<String>,
}

#[derive(Debug, Serialize, Deserialize)]
pub struct Request {
    pub id: u64,
    pub path: String,
    pub out: Option<String>,
}

/// An answer. Workers and the supervisor carry the command's result as the text it wrote
/// ([`Raw`]): nobody parses and re-encodes it on the way to the record.
#[derive(Debug, Serialize, Deserialize)]
pub struct Reply {
    pub id: u64,
    pub outcome: Outcome<Raw>,
}

fn fault(path: &str) {
    let Ok(spec) = std::env::var(FAULT_VAR) else {
        return;
    };
    for item in spec.split(',') {
        let Some((what, text)) = item.split_once(':') else {
            continue;
        };
        if text.is_empty() || !path.contains(text) {
            continue;
        }
        match what {
            "crash" => std::process::abort(),
            "hang" => loop {
                std::thread::sleep(std::time::Duration::from_secs(3600));
            },
            "panic" => panic!("fault injected for {path}"),
            _ => {}
        }
    }
}

pub fn run(ctx: &Ctx, args: WorkerArgs) -> CmdResult {
    // Ctrl-C (and a farm's SIGTERM / SIGHUP) goes to the whole process group: the
    // supervisor decides what stops, and stops its workers itself.
    ignore_stop_signals();
    let command = registry::find(&args.command)
        .ok_or_else(|| Failure::Usage(format!("no per-file command '{}'", args.command)))?;
    let job = Job {
        command,
        args: args.args,
        sha256: args.sha256,
    };
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut answer = Vec::new();
    for line in stdin.lock().lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let req: Request = serde_json::from_str(&line)
            .map_err(|e| Failure::Usage(format!("worker request: {e}")))?;
        let outcome = if std::env::var_os(FAULT_VAR).is_some() {
            let path = req.path.clone();
            let ran = std::panic::catch_unwind(|| fault(&path));
            match ran {
                Ok(()) => registry::run_one_as(ctx, &job, &req.path, req.out.as_deref()),
                Err(_) => Outcome::batch(
                    Status::Crashed,
                    "crashed",
                    "the command panicked: fault injected",
                    &req.path,
                ),
            }
        } else {
            registry::run_one_as(ctx, &job, &req.path, req.out.as_deref())
        };
        let reply = Reply {
            id: req.id,
            outcome,
        };
        // One write per answer, whatever its length (stdout's line buffer would write a
        // long one in three).
        answer.clear();
        answer.extend_from_slice(REPLY.as_bytes());
        serde_json::to_writer(&mut answer, &reply)
            .map_err(|e| Failure::Usage(format!("worker reply: {e}")))?;
        answer.push(b'\n');
        let mut out = stdout.lock();
        out.write_all(&answer)?;
        out.flush()?;
    }
    Ok(())
}

#[cfg(unix)]
fn ignore_stop_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let ignored = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM, SIGHUP] {
        let _ = signal_hook::flag::register(sig, ignored.clone());
    }
}

#[cfg(not(unix))]
fn ignore_stop_signals() {
    let _ = ctrlc::set_handler(|| {});
}
