//! Maya IFF image decode and encode (criterion). Images are generated here,
//! deterministically: a 4096x4096 RGBA 8-bit RLE render (gradients, noise, flat areas), a
//! 2048x2048 RGBA 16-bit + Z image, and a 4096x4096 raw image; all threads and one.
//! The Python peer comparison (OpenImageIO) is benches/python/image_vs_oiio.py.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mayaio::image::{
    self, Channels, Compression, Image, ImageFile, ReadOptions, Samples, WriteOptions,
};

/// A premultiplied render: sky gradient, a shaded disc, a flat floor, film grain.
fn render(size: u32, sixteen: bool) -> Image {
    let (w, h) = (size as usize, size as usize);
    let top = if sixteen { 65535.0 } else { 255.0 };
    let mut seed = 0x2545_f491u32;
    let mut grain = move || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        (seed % 1000) as f32 / 1000.0 * 0.02 - 0.01
    };
    let mut v = Vec::with_capacity(w * h * 4);
    for y in 0..h {
        for x in 0..w {
            let (u, t) = (x as f32 / w as f32, y as f32 / h as f32);
            let alpha = ((u + t - 0.15) * 8.0).clamp(0.0, 1.0);
            let mut c = [0.25 + 0.35 * t, 0.35 + 0.3 * t, 0.6 + 0.3 * (1.0 - t)];
            let floor = t > 0.7;
            if floor {
                c = [0.3, 0.28, 0.25];
            }
            let d = ((x as f32 - 0.45 * w as f32).hypot(y as f32 - 0.45 * h as f32))
                / (0.25 * w as f32);
            if d < 1.0 {
                let s = (1.0 - d).sqrt();
                c = [0.9 * s, 0.4 * s, 0.2 * s];
            }
            let g = if floor { 0.0 } else { grain() };
            for k in c {
                v.push((((k + g) * alpha).clamp(0.0, alpha) * top).round() as u32);
            }
            v.push((alpha * top).round() as u32);
        }
    }
    let samples = if sixteen {
        Samples::U16(v.iter().map(|&s| s as u16).collect())
    } else {
        Samples::U8(v.iter().map(|&s| s as u8).collect())
    };
    let img = Image::new(size, size, Channels::Rgba, samples).unwrap();
    if sixteen {
        let depth = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32, (i / w) as f32);
                -1.0 / (5.0 + 20.0 * y / h as f32 + 2.0 * (x / 37.0).sin())
            })
            .collect();
        img.with_depth(depth).unwrap()
    } else {
        img
    }
}

fn cases() -> Vec<(&'static str, Image, Compression)> {
    let quick = std::env::var_os("MAYAIO_BENCH_QUICK").is_some();
    let s = if quick { 4 } else { 1 };
    vec![
        ("render8-rle", render(4096 / s, false), Compression::Rle),
        ("rgba16z-rle", render(2048 / s, true), Compression::Rle),
        ("raw8", render(4096 / s, false), Compression::None),
    ]
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("image");
    group.sample_size(10);
    for (name, img, compression) in cases() {
        let options = WriteOptions {
            compression,
            ..WriteOptions::default()
        };
        let bytes = image::encode(&img, &options).unwrap();
        let decoded = img.pixel_count()
            * (img.channels.count() * img.bits().map_or(0, |b| b.bytes())
                + if img.depth.is_some() { 4 } else { 0 });
        group.throughput(Throughput::Bytes(decoded as u64));
        for threads in [None, Some(1)] {
            let label = if threads.is_some() {
                "1-thread"
            } else {
                "all-threads"
            };
            group.bench_with_input(
                BenchmarkId::new(format!("decode/{name}"), label),
                &bytes,
                |b, bytes| {
                    let read = ReadOptions {
                        threads,
                        ..ReadOptions::default()
                    };
                    b.iter(|| {
                        ImageFile::new(&bytes[..])
                            .unwrap()
                            .read_with(&read)
                            .unwrap()
                    })
                },
            );
            let options = WriteOptions {
                threads,
                ..options.clone()
            };
            group.bench_with_input(
                BenchmarkId::new(format!("encode/{name}"), label),
                &img,
                |b, img| b.iter(|| image::encode(img, &options).unwrap()),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
