//! Shared helpers for the benchmarks in `benches/benches/`: deterministic inputs, cached in
//! `<repo>/bench-data/` (gitignored) so that they are made once per machine.

use std::path::{Path, PathBuf};

/// `<repo>/bench-data`, created if needed.
pub fn data_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../bench-data");
    std::fs::create_dir_all(&dir).expect("create bench-data");
    dir
}

/// The shared test data folder: `$MAYAIO_SHARED`, else `<repo>/../shared`.
pub fn shared_dir() -> PathBuf {
    std::env::var_os("MAYAIO_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
}

fn ma_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            ma_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "ma") {
            out.push(p);
        }
    }
}

/// Every .ma file of the shared corpus, in path order, concatenated; `None` (said on
/// stderr) when the corpus is absent.
pub fn ma_corpus() -> Option<Vec<u8>> {
    let mut files = Vec::new();
    ma_files(&shared_dir().join("corpus/ma"), &mut files);
    files.sort();
    if files.is_empty() {
        eprintln!(
            "skipping the corpus benchmarks: no shared corpus at {}",
            shared_dir().display()
        );
        return None;
    }
    let mut all = Vec::new();
    for f in files {
        all.extend(std::fs::read(f).ok()?);
    }
    Some(all)
}

/// The peer's yardstick: maya-mel's full parse of `bytes` (unlimited budgets), returning
/// the number of top-level items so that the work cannot be optimised away.
pub fn maya_mel_full(bytes: &[u8]) -> usize {
    let text = String::from_utf8_lossy(bytes);
    let options = maya_mel::ParseOptions {
        budgets: maya_mel::ParseBudgets::unlimited(),
        ..maya_mel::ParseOptions::default()
    };
    maya_mel::parse_source_with_options(&text, options)
        .syntax
        .items
        .len()
}

/// A small deterministic generator (64-bit LCG), so inputs are the same everywhere.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next_u32(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) as u32
    }

    pub fn below(&mut self, n: u32) -> u32 {
        self.next_u32() % n.max(1)
    }
}

/// A synthetic 64-bit structured file shaped like a Maya binary scene: a `FOR8 Maya` of
/// node groups, each a few small attribute chunks, one group in 40 with a 4-64 KiB array
/// chunk. Written once to `bench-data/synthetic-<mb>m.mb`.
pub fn synthetic_for8(target_mb: u64) -> PathBuf {
    use mayaio::iff::{Tag, Width, Writer};
    let path = data_dir().join(format!("synthetic-{target_mb}m.mb"));
    if path.exists() {
        return path;
    }
    let tmp = path.with_extension("tmp");
    let file = std::fs::File::create(&tmp).expect("create synthetic file");
    let mut w = Writer::new(
        std::io::BufWriter::with_capacity(1 << 20, file),
        Width::Bits64,
    );
    let target = target_mb << 20;
    let mut rng = Lcg(0x6d61_7961);
    let types = [b"XFRM", b"MESH", b"DCAM", b"SHAD", b"ACRV", b"DGNO"];
    let attrs = [
        b"CREA", b"DBLE", b"DBL3", b"STR ", b"FLT3", b"CMPD", b"CWFL",
    ];
    let big = vec![0x5au8; 64 * 1024];
    let t = |b: &[u8; 4]| Tag::new(b);
    w.begin_group(Tag::FOR8, t(b"Maya")).expect("group");
    w.begin_group(Tag::FOR8, t(b"HEAD")).expect("group");
    w.chunk(t(b"VERS"), b"2026").expect("chunk");
    w.end_group().expect("end");
    let small = [0x11u8; 96];
    while w.position() < target {
        let ty = types[rng.below(types.len() as u32) as usize];
        w.begin_group(Tag::FOR8, t(ty)).expect("group");
        for _ in 0..3 + rng.below(8) {
            let tag = attrs[rng.below(attrs.len() as u32) as usize];
            let len = 4 + rng.below(60) as usize;
            w.chunk(t(tag), &small[..len]).expect("chunk");
        }
        if rng.below(40) == 0 {
            let len = 4096 + rng.below(60 * 1024) as usize;
            w.chunk(t(b"MESH"), &big[..len]).expect("chunk");
        }
        w.end_group().expect("end");
    }
    w.end_group().expect("end");
    w.finish().expect("finish");
    std::fs::rename(&tmp, &path).expect("rename synthetic file");
    path
}

/// A field of `/proc/self/status` in KiB (`VmRSS:`, `VmHWM:`), 0 where there is none.
pub fn status_kib(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}
