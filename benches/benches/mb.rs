//! Maya binary scenes: the largest `.mb` of `corpus/mb-pairs/` (rig_example_02, 2.4 MB)
//! against the `.ma` Maya saved of the same scene, in the same run: the .mb structure
//! parse, the scene load of the .mb (today through its .ma form), the scene load of the
//! .ma twin, and mb -> ma conversion.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mayaio::binary::{to_ma, MbFile, TypeIds};
use mayaio::scene::schema::Schema;
use mayaio::scene::Scene;

fn bench(c: &mut Criterion) {
    let dir = mayaio_benches::shared_dir().join("corpus/mb-pairs/renaudll+omtk/omtk/examples");
    let (Ok(mb), Ok(ma)) = (
        std::fs::read(dir.join("rig_example_02.mb")),
        std::fs::read(dir.join("rig_example_02.ma")),
    ) else {
        eprintln!("mb bench: corpus/mb-pairs absent, skipped");
        return;
    };
    let mut g = c.benchmark_group("mb_rig_example_02");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Bytes(mb.len() as u64));
    g.bench_function("mb_structure_parse", |b| {
        b.iter(|| MbFile::parse(&mb).expect("parse").nodes.len())
    });
    g.bench_function("mb_to_ma", |b| {
        b.iter(|| {
            let f = MbFile::parse(&mb).expect("parse");
            to_ma(&f, "x.ma", Schema::builtin(), TypeIds::builtin())
                .expect("convert")
                .0
                .len()
        })
    });
    g.bench_function("mb_scene_load", |b| {
        b.iter(|| Scene::parse(mb.clone()).expect("scene").node_count())
    });
    g.throughput(Throughput::Bytes(ma.len() as u64));
    g.bench_function("ma_twin_scene_load", |b| {
        b.iter(|| Scene::parse(ma.clone()).expect("scene").node_count())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
