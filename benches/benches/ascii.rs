//! Maya ASCII: mayaio's statement scan (single and multi-threaded), full statement parse,
//! streaming read and unchanged write, against the crates.io `maya-mel` parser (full and
//! light parses) on the same inputs in the same run:
//!
//! - `corpus`: every .ma of the shared corpus concatenated;
//! - `big`: the ~1 GB scene of `gen_bigma.py --target-mb 1000` (made on first use into
//!   `$MAYAIO_BENCH_DATA`, default `../bench-data` beside the repository).
//!
//! System-level figures (peak RSS, `wc -l` and `cp` on the same file) come from
//! `benches/python/ascii_system.py`.

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mayaio::ascii::{Document, ReadOptions, StatementReader};
use mayaio_benches::{ma_corpus, maya_mel_full, shared_dir};

/// The 1 GB scene, generated when missing.
pub fn big_file() -> Option<PathBuf> {
    let dir = std::env::var_os("MAYAIO_BENCH_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../bench-data"));
    let path = dir.join("big1000.ma");
    if !path.exists() {
        std::fs::create_dir_all(&dir).ok()?;
        let tool = shared_dir().join("tools/gen_bigma.py");
        eprintln!("generating {} with {}", path.display(), tool.display());
        let ok = std::process::Command::new("python3")
            .arg(&tool)
            .args(["--target-mb", "1000", "--out"])
            .arg(&path)
            .status()
            .is_ok_and(|s| s.success());
        if !ok {
            eprintln!(
                "skipping the 1 GB benchmarks: could not generate {}",
                path.display()
            );
            return None;
        }
    }
    Some(path)
}

fn options(threads: usize) -> ReadOptions {
    ReadOptions {
        lenient: false,
        threads,
    }
}

fn maya_mel_light(bytes: &[u8]) -> usize {
    let text = String::from_utf8_lossy(bytes);
    let options = maya_mel::parser::LightParseOptions {
        budgets: maya_mel::ParseBudgets::unlimited(),
        ..maya_mel::parser::LightParseOptions::default()
    };
    maya_mel::parser::parse_light_source_with_options(&text, options)
        .source
        .items
        .len()
}

/// The benchmarks of one input: bytes in memory (copied into each document, as maya-mel
/// copies its input too), or a file (memory-mapped by each read, as `mayaio` does).
fn bench_input(
    c: &mut Criterion,
    group_name: &str,
    data: &[u8],
    file: Option<&Path>,
    samples: usize,
    mel: bool,
) {
    let read = |threads: usize| -> Document {
        match file {
            Some(path) => mayaio::ascii::read_with(
                &mayaio::io::Opener::new(),
                path.to_str().expect("utf-8 path"),
                &options(threads),
            ),
            None => Document::parse_with(data.to_vec(), &options(threads)),
        }
        .expect("readable")
    };
    let mut g = c.benchmark_group(group_name);
    g.sample_size(samples);
    g.measurement_time(Duration::from_secs(if samples <= 10 { 20 } else { 10 }));
    g.throughput(Throughput::Bytes(data.len() as u64));
    g.bench_function("mayaio_scan", |b| b.iter(|| read(1).len()));
    g.bench_with_input(BenchmarkId::new("mayaio_scan_threads", 2), &2, |b, &t| {
        b.iter(|| read(t).len())
    });
    g.bench_function("mayaio_parse_every_statement", |b| {
        b.iter(|| {
            let doc = read(1);
            doc.statements()
                .map(|s| s.parse().map_or(0, |p| p.args.len() + p.flags.len()))
                .sum::<usize>()
        })
    });
    g.bench_function("mayaio_stream", |b| {
        b.iter(|| {
            let mut r = StatementReader::new(data);
            let mut n = 0usize;
            while let Ok(Some(s)) = r.next_statement() {
                n += s.text.len();
            }
            n
        })
    });
    let doc = read(1);
    g.bench_function("mayaio_write_unchanged", |b| {
        let mut out = Vec::with_capacity(data.len());
        b.iter(|| {
            out.clear();
            doc.write_to(&mut out).expect("vec write");
            out.len()
        })
    });
    drop(doc);
    if mel {
        g.bench_function("maya_mel_full_parse", |b| b.iter(|| maya_mel_full(data)));
        g.bench_function("maya_mel_light_parse", |b| b.iter(|| maya_mel_light(data)));
    }
    g.finish();
}

fn corpus_benches(c: &mut Criterion) {
    if let Some(data) = ma_corpus() {
        bench_input(c, "ascii_corpus", &data, None, 20, true);
    }
}

fn big_benches(c: &mut Criterion) {
    let Some(path) = big_file() else { return };
    let Ok(data) = std::fs::read(&path) else {
        return;
    };
    // maya-mel's full parse of 1 GB needs tens of GB; its figures on this input come from
    // a 128 MiB prefix cut at a statement boundary (see BENCHMARKS.md).
    bench_input(c, "ascii_big", &data, Some(&path), 10, false);
    let mut cut = (128usize << 20).min(data.len());
    while cut < data.len() && !data[..cut].ends_with(b";\n") {
        cut += 1;
    }
    bench_input(c, "ascii_big_prefix", &data[..cut], None, 10, true);
}

criterion_group!(benches, corpus_benches, big_benches);
criterion_main!(benches);
