//! Decoding every setAttr value eagerly (the scene decodes them lazily; this is the worst
//! case), against the crates.io `maya-mel` parser's full parse of the same bytes, in the
//! same run:
//!
//! - `corpus`: every .ma of the shared corpus concatenated;
//! - `big_prefix`: the first 128 MiB of the generated 1 GB scene, cut at a statement end
//!   (maya-mel's full parse of the whole file needs far more memory than a benchmark should);
//! - `big`: the whole 1 GB scene, mayaio only (memory-mapped).
//!
//! "decode" = read the document (statement scan) and decode every setAttr with its context
//! (node type, addAttr definitions, currentUnit, chunk types) into typed values.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::Walker;
use mayaio::ascii::{Document, ReadOptions};
use mayaio_benches::{ma_corpus, maya_mel_full};

fn big_file() -> Option<PathBuf> {
    let dir = std::env::var_os("MAYAIO_BENCH_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../bench-data"));
    let path = dir.join("big1000.ma");
    if !path.exists() {
        eprintln!(
            "skipping the 1 GB benchmarks: {} is missing (see benches/benches/ascii.rs)",
            path.display()
        );
        return None;
    }
    Some(path)
}

/// Decodes every value; returns how many decoded (errors counted apart).
fn decode_all(doc: &Document) -> (usize, usize) {
    let mut ok = 0usize;
    let mut bad = 0usize;
    Walker::new(doc, Schema::builtin()).for_each(|_, r| match r {
        Ok(s) => ok += usize::from(s.value.is_some()),
        Err(_) => bad += 1,
    });
    (ok, bad)
}

fn options() -> ReadOptions {
    ReadOptions {
        lenient: false,
        threads: 1,
    }
}

fn bench_bytes(c: &mut Criterion, name: &str, data: &[u8], samples: usize) {
    let _ = Schema::builtin();
    let mut g = c.benchmark_group(name);
    g.sample_size(samples);
    g.measurement_time(Duration::from_secs(10));
    g.throughput(Throughput::Bytes(data.len() as u64));
    g.bench_function("mayaio_decode_every_value", |b| {
        b.iter(|| {
            let doc = Document::parse_with(data.to_vec(), &options()).expect("readable");
            decode_all(&doc)
        })
    });
    let doc = Document::parse_with(data.to_vec(), &options()).expect("readable");
    let (ok, bad) = decode_all(&doc);
    eprintln!("{name}: {ok} values decoded, {bad} errors");
    g.bench_function("mayaio_decode_values_of_read_document", |b| {
        b.iter(|| decode_all(&doc))
    });
    drop(doc);
    g.bench_function("maya_mel_full_parse", |b| b.iter(|| maya_mel_full(data)));
    g.finish();
}

fn corpus_benches(c: &mut Criterion) {
    if let Some(data) = ma_corpus() {
        bench_bytes(c, "values_corpus", &data, 20);
    }
}

fn big_benches(c: &mut Criterion) {
    let Some(path) = big_file() else { return };
    let Ok(data) = std::fs::read(&path) else {
        return;
    };
    let mut cut = (128usize << 20).min(data.len());
    while cut < data.len() && !data[..cut].ends_with(b";\n") {
        cut += 1;
    }
    bench_bytes(c, "values_big_prefix", &data[..cut], 10);
    drop(data);
    let mut g = c.benchmark_group("values_big");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(30));
    let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    g.throughput(Throughput::Bytes(len));
    g.bench_function("mayaio_decode_every_value", |b| {
        b.iter(|| {
            let doc = mayaio::ascii::read_with(
                &mayaio::io::Opener::new(),
                path.to_str().expect("utf-8 path"),
                &options(),
            )
            .expect("readable");
            decode_all(&doc)
        })
    });
    g.finish();
}

criterion_group!(benches, corpus_benches, big_benches);
criterion_main!(benches);
