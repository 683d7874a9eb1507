//! One Maya ASCII operation on one file, timed, for the system-level comparisons of
//! `benches/python/ascii_system.py` (run under `/usr/bin/time -v` for peak memory, next to
//! `wc -l` and `cp` on the same file).
//!
//! ```text
//! ascii_probe scan FILE [THREADS]   whole-document read (statement records), no writing
//! ascii_probe parse FILE            whole-document read, then every statement parsed
//! ascii_probe stream FILE           streaming read in constant memory
//! ascii_probe write FILE OUT        whole-document read, unchanged atomic write (fsync)
//! ascii_probe write-plain FILE OUT  whole-document read, unchanged plain write (like cp)
//! ```
//! `PROBE_READ=1` reads files into memory with `read` instead of the default guarded
//! memory map (the read-strategy comparison of `benches/python/hardening.py`).
//! Prints `read_seconds operation_seconds bytes statements` on stdout: the read (or the
//! whole stream), then what follows it (parse or write; 0 for `scan` and `stream`).

use std::time::Instant;

use mayaio::ascii::{self, ReadOptions, StatementReader};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(mode), Some(file)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: ascii_probe scan|parse|stream|write FILE [THREADS|OUT]");
        std::process::exit(2);
    };
    let mut opener = mayaio::io::Opener::new();
    if std::env::var_os("PROBE_READ").is_some() {
        opener = opener.mmap_threshold(u64::MAX);
    }
    let started = Instant::now();
    let mut read_done = None;
    let (bytes, statements) = match mode.as_str() {
        "scan" | "parse" | "write" | "write-plain" => {
            let threads = match (mode.as_str(), args.get(3)) {
                ("scan", Some(t)) => t.parse().unwrap_or(1),
                _ => 1,
            };
            let options = ReadOptions {
                lenient: false,
                threads,
            };
            let doc = ascii::read_with(&opener, file, &options).unwrap_or_else(|e| fail(e));
            read_done = Some(Instant::now());
            if mode == "parse" {
                let mut args = 0usize;
                for s in doc.statements() {
                    args += s.parse().unwrap_or_else(|e| fail(e)).args.len();
                }
                std::hint::black_box(args);
            }
            let out = args.get(3).map(String::as_str).unwrap_or("/dev/null");
            if mode == "write" {
                doc.write(out).unwrap_or_else(|e| fail(e));
            }
            if mode == "write-plain" {
                let mut f =
                    std::fs::File::create(out).unwrap_or_else(|e| fail(mayaio::Error::io(out, e)));
                doc.write_to(&mut f)
                    .unwrap_or_else(|e| fail(mayaio::Error::io(out, e)));
            }
            (doc.source().len(), doc.len())
        }
        "stream" => {
            let mut r = StatementReader::open_with(&opener, file).unwrap_or_else(|e| fail(e));
            let mut bytes = 0usize;
            while let Some(s) = r.next_statement().unwrap_or_else(|e| fail(e)) {
                bytes += s.leading.len() + s.text.len();
            }
            bytes += r.trailing().len();
            (bytes, r.count() as usize)
        }
        other => {
            eprintln!("unknown mode {other}");
            std::process::exit(2);
        }
    };
    let end = Instant::now();
    let read_end = read_done.unwrap_or(end);
    let read = (read_end - started).as_secs_f64();
    let op = (end - read_end).as_secs_f64();
    println!("{read:.6} {op:.6} {bytes} {statements}");
}

fn fail(e: mayaio::Error) -> ! {
    eprintln!("ascii_probe: {e}");
    std::process::exit(1);
}
