//! The scene model: loading every statement, node, DAG link and connection (values lazy)
//! of the shared corpus concatenated and of the 1 GB generated scene, against the crates.io
//! `maya-mel` parser's full parse of the same bytes in the same run; and decoding every
//! node's values eagerly to their typed form.
//!
//! maya-mel's full parse of the whole 1 GB file needs tens of GB of memory, so as in the
//! `ascii` benchmark its figure on that input comes from the first 128 MiB (cut at a
//! statement end), and mayaio is measured on the same prefix too.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mayaio::ascii::{Document, ReadOptions};
use mayaio::scene::{LoadOptions, Scene};
use mayaio_benches::{ma_corpus, maya_mel_full};

fn big_file() -> Option<PathBuf> {
    let dir = std::env::var_os("MAYAIO_BENCH_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../bench-data"));
    let path = dir.join("big1000.ma");
    if path.exists() {
        Some(path)
    } else {
        eprintln!(
            "skipping the 1 GB benchmarks: {} is missing (the ascii benchmark makes it)",
            path.display()
        );
        None
    }
}

fn one_thread() -> LoadOptions {
    LoadOptions {
        read: ReadOptions {
            lenient: false,
            threads: 1,
        },
        ..LoadOptions::default()
    }
}

fn load(bytes: &[u8], options: &LoadOptions) -> Scene {
    let doc = Document::parse_with(bytes.to_vec(), &options.read).expect("readable");
    Scene::from_document_with(doc, options, None)
}

/// Every value of every node decoded to its typed form (chunk runs concatenated, units
/// and addAttr definitions applied) on `threads` threads: the eager decode.
fn decode_all(scene: &Scene, threads: usize) -> usize {
    scene
        .decode_all(threads, |_, values| {
            values.iter().filter(|(_, r)| r.is_ok()).count()
        })
        .iter()
        .sum()
}

fn bench_bytes(c: &mut Criterion, name: &str, data: &[u8], samples: usize) {
    let mut g = c.benchmark_group(name);
    g.sample_size(samples);
    g.measurement_time(Duration::from_secs(if samples <= 10 { 20 } else { 10 }));
    g.throughput(Throughput::Bytes(data.len() as u64));
    let single = one_thread();
    g.bench_function("mayaio_scene_load", |b| {
        b.iter(|| load(data, &single).node_count())
    });
    g.bench_function("mayaio_scene_load_threads", |b| {
        b.iter(|| load(data, &LoadOptions::default()).node_count())
    });
    g.bench_function("mayaio_scene_load_decode_all", |b| {
        b.iter(|| decode_all(&load(data, &single), 1))
    });
    g.bench_function("mayaio_scene_load_decode_all_threads", |b| {
        b.iter(|| decode_all(&load(data, &LoadOptions::default()), 0))
    });
    g.bench_function("maya_mel_full_parse", |b| b.iter(|| maya_mel_full(data)));
    g.finish();
}

fn corpus_benches(c: &mut Criterion) {
    if let Some(data) = ma_corpus() {
        bench_bytes(c, "scene_corpus", &data, 20);
    }
}

fn big_benches(c: &mut Criterion) {
    let Some(path) = big_file() else { return };
    let name = path.to_string_lossy().into_owned();
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let mut g = c.benchmark_group("scene_big");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(40));
    g.throughput(Throughput::Bytes(size));
    let opener = mayaio::io::Opener::new();
    g.bench_function("mayaio_scene_read_mmap", |b| {
        b.iter(|| {
            Scene::read_with(&opener, &name, &one_thread())
                .expect("readable")
                .node_count()
        })
    });
    g.bench_function("mayaio_scene_read_mmap_threads", |b| {
        b.iter(|| {
            Scene::read_with(&opener, &name, &LoadOptions::default())
                .expect("readable")
                .node_count()
        })
    });
    g.finish();
    let Ok(data) = std::fs::read(&path) else {
        return;
    };
    let mut cut = (128usize << 20).min(data.len());
    while cut < data.len() && !data[..cut].ends_with(b";\n") {
        cut += 1;
    }
    bench_bytes(c, "scene_big_prefix", &data[..cut], 10);
}

criterion_group!(benches, corpus_benches, big_benches);
criterion_main!(benches);
