//! Animation curves: batch evaluation throughput (Hermite and Bezier, 10 and 1000 keys,
//! sorted times; unsorted and infinity for comparison) and .anim parse speed.
//!
//! Run: `cargo bench -p mayaio-benches --bench anim` (single thread; `make bench` runs all).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mayaio::anim::file::{self, AnimFile, Entry, FileCurve, Header, ReadOptions, WriteOptions};
use mayaio::anim::{Curve, CurveSettings, Infinity, Key, TangentType};

const SAMPLES: usize = 1_000_000;

/// A deterministic wiggly curve of `n` auto keys, one frame (1/24 s) apart.
fn curve(n: usize, weighted: bool, post: Infinity) -> Curve {
    let keys = (0..n)
        .map(|i| {
            let t = i as f64 / 24.0;
            let v = (i as f64 * 0.7).sin() * 10.0 + (i % 7) as f64;
            Key::new(t, v, TangentType::Auto)
        })
        .collect();
    Curve::new(
        keys,
        CurveSettings {
            weighted,
            post_infinity: post,
            ..CurveSettings::default()
        },
    )
    .expect("curve")
}

/// `SAMPLES` sorted times across the key range of `c`.
fn sorted_times(c: &Curve) -> Vec<f64> {
    let (a, b) = c.time_range().expect("keys");
    (0..SAMPLES)
        .map(|i| a + (b - a) * i as f64 / SAMPLES as f64)
        .collect()
}

fn evaluation(c: &mut Criterion) {
    let mut group = c.benchmark_group("anim_eval");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    group.sample_size(20);
    for (label, weighted) in [("hermite", false), ("bezier", true)] {
        for keys in [10, 1000] {
            let curve = curve(keys, weighted, Infinity::Constant);
            let times = sorted_times(&curve);
            let mut out = vec![0.0; times.len()];
            let evaluator = curve.evaluator();
            group.bench_function(format!("{label}_{keys}keys_sorted"), |b| {
                b.iter(|| evaluator.evaluate_into(black_box(&times), &mut out))
            });
        }
    }
    // Weighted handles away from 1/3 and 2/3: every sample solves the cubic.
    let keys = (0..1000)
        .map(|i| {
            let t = i as f64 / 24.0;
            let v = (i as f64 * 0.7).sin() * 10.0;
            let len = 0.02 + 0.06 * ((i * 37) % 11) as f64 / 10.0;
            let tangent = mayaio::anim::Tangent::new(len, len * (i as f64).cos() * 40.0);
            Key::fixed(t, v, tangent, tangent)
        })
        .collect();
    let solving = Curve::new(
        keys,
        CurveSettings {
            weighted: true,
            ..CurveSettings::default()
        },
    )
    .expect("curve");
    let times = sorted_times(&solving);
    let mut out = vec![0.0; times.len()];
    group.bench_function("bezier_1000keys_sorted_cubic_solve", |b| {
        b.iter(|| {
            solving
                .evaluator()
                .evaluate_into(black_box(&times), &mut out)
        })
    });
    let solving10 = Curve::new(solving.keys()[..10].to_vec(), *solving.settings()).expect("curve");
    let times = sorted_times(&solving10);
    group.bench_function("bezier_10keys_sorted_cubic_solve", |b| {
        b.iter(|| {
            solving10
                .evaluator()
                .evaluate_into(black_box(&times), &mut out)
        })
    });
    // Unsorted times: one search per sample.
    let c = curve(1000, false, Infinity::Constant);
    let mut times = sorted_times(&c);
    let n = times.len();
    for i in 0..n {
        times.swap(i, (i * 7919 + 13) % n);
    }
    let mut out = vec![0.0; n];
    group.bench_function("hermite_1000keys_shuffled", |b| {
        b.iter(|| c.evaluator().evaluate_into(black_box(&times), &mut out))
    });
    // Cycle infinity: fold, tick rounding, then evaluation.
    let c = curve(10, false, Infinity::Cycle);
    let (a, b) = c.time_range().expect("keys");
    let times: Vec<f64> = (0..SAMPLES)
        .map(|i| b + 10.0 * (b - a) * i as f64 / SAMPLES as f64)
        .collect();
    group.bench_function("hermite_10keys_cycle_infinity", |bn| {
        bn.iter(|| c.evaluator().evaluate_into(black_box(&times), &mut out))
    });
    group.finish();
}

/// An .anim file of 100 curves of 1000 keys (weighted and not, fixed and auto tangents).
fn anim_text() -> Vec<u8> {
    let entries = (0..100)
        .map(|i| {
            let keys = (0..1000)
                .map(|k| {
                    let t = k as f64 / 24.0;
                    let v = (k as f64 * 0.1 + i as f64).sin() * 50.0;
                    if k % 5 == 0 {
                        Key::fixed(
                            t,
                            v,
                            mayaio::anim::Tangent::new(0.1, 0.3),
                            mayaio::anim::Tangent::new(0.2, -0.1),
                        )
                    } else {
                        Key::new(t, v, TangentType::Auto)
                    }
                })
                .collect();
            let c = Curve::new(
                keys,
                CurveSettings {
                    weighted: i % 2 == 0,
                    ..CurveSettings::default()
                },
            )
            .expect("curve");
            Entry::new(
                &format!("node{i}"),
                "translate.translateX",
                FileCurve::new(c),
            )
        })
        .collect();
    let f = AnimFile {
        header: Header::default(),
        entries,
    };
    file::to_bytes(&f, &WriteOptions::default()).expect("write")
}

fn parsing(c: &mut Criterion) {
    let text = anim_text();
    let mut group = c.benchmark_group("anim_file");
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.sample_size(10);
    group.bench_function("read_100x1000_keys", |b| {
        b.iter(|| file::read_bytes(black_box(&text), &ReadOptions::default()).expect("read"))
    });
    let (parsed, _) = file::read_bytes(&text, &ReadOptions::default()).expect("read");
    group.bench_function("write_100x1000_keys", |b| {
        b.iter(|| file::to_bytes(black_box(&parsed), &WriteOptions::default()).expect("write"))
    });
    group.finish();
}

criterion_group!(benches, evaluation, parsing);
criterion_main!(benches);
