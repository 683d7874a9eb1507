//! Walking the structure of a 1 GB synthetic FOR8 file, against `cat file > /dev/null`
//! from page cache (the yardstick), in the same run.

use std::process::Command;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mayaio::iff::{self, walk, Flow, Visitor, WalkOptions};
use mayaio_benches::synthetic_for8;

struct Count(u64);

impl<'a> Visitor<'a> for Count {
    fn group_start(&mut self, _: &iff::walk::GroupStart) -> Flow {
        self.0 += 1;
        Flow::Continue
    }
    fn chunk(&mut self, _: &iff::walk::Chunk<'a>) -> Flow {
        self.0 += 1;
        Flow::Continue
    }
}

fn bench(c: &mut Criterion) {
    let mb: u64 = std::env::var("MAYAIO_BENCH_IFF_MB")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1024);
    let path = synthetic_for8(mb);
    let len = std::fs::metadata(&path).expect("stat").len();
    // Warm the page cache once.
    let _ = std::fs::read(&path).expect("read");
    let name = path.to_string_lossy().to_string();

    let mut g = c.benchmark_group(format!("iff_walk_{mb}MB"));
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .throughput(Throughput::Bytes(len));

    g.bench_function("cat_to_dev_null", |b| {
        b.iter(|| {
            let status = Command::new("sh")
                .arg("-c")
                .arg(format!("cat '{name}' > /dev/null"))
                .status()
                .expect("cat");
            assert!(status.success());
        })
    });

    g.bench_function("walk_mmap", |b| {
        b.iter(|| {
            let data = mayaio::io::read(&format!("mmap:{name}")).expect("map");
            let mut v = Count(0);
            let w = walk(&data, &WalkOptions::default(), &mut v);
            assert!(!w.stopped);
            v.0
        })
    });

    g.bench_function("check_mmap", |b| {
        b.iter(|| {
            let data = mayaio::io::read(&format!("mmap:{name}")).expect("map");
            let report = iff::check(&data);
            assert!(report.is_valid());
            report.chunks
        })
    });

    g.bench_function("stream_seek_skip", |b| {
        b.iter(|| {
            let file = std::fs::File::open(&path).expect("open");
            let mut stream = iff::StreamReader::seekable(file);
            let mut n = 0u64;
            while let Some(_ev) = stream.next_event().expect("event") {
                n += 1;
            }
            n
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
