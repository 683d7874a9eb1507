//! Maya IFF image decoding on arbitrary bytes: the structure check, a full decode, a
//! region, lines, a pixel and a tile must end in pixels or a located error, never a
//! panic, a hang or an allocation beyond what the bytes justify (64 times their size).
//! Whatever decodes must survive a write and read back identically.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::image::{self, Image, ImageFile, ReadOptions, Region, TileKind, WriteOptions, Zoom};

/// Equality with depth compared bit for bit (NaN is a valid stored value).
fn same(a: &Image, b: &Image) -> bool {
    let bits = |i: &Image| {
        i.depth
            .as_ref()
            .map(|d| d.iter().map(|z| z.to_bits()).collect::<Vec<_>>())
    };
    (a.width, a.height, a.channels) == (b.width, b.height, b.channels)
        && a.pixels == b.pixels
        && bits(a) == bits(b)
}

fuzz_target!(|data: &[u8]| {
    let Ok(file) = ImageFile::new(data) else {
        return;
    };
    let info = file.info();
    let decoded = info.width as u64
        * info.height as u64
        * (info.channels.len() as u64 * u64::from(info.bits.unwrap_or(8) / 8)
            + if info.depth { 4 } else { 0 });
    assert!(
        decoded <= 64 * data.len() as u64 + 64,
        "decoded size not bounded by the input"
    );
    let Ok(img) = file.read() else {
        return;
    };
    let single = file
        .read_with(&ReadOptions {
            threads: Some(1),
            ..ReadOptions::default()
        })
        .expect("a second decode fails where the first succeeded");
    assert!(same(&single, &img), "single-threaded decode differs");
    let (w, h) = (img.width, img.height);
    let region = Region::new(w / 3, h / 2, (w - w / 3).min(5), (h - h / 2).min(3));
    let part = file
        .read_region(region)
        .expect("region of a decodable image");
    for y in 0..region.height {
        for x in 0..region.width {
            assert_eq!(part.pixel(x, y), img.pixel(region.x + x, region.y + y));
            let (a, b) = (
                part.depth_at(x, y),
                img.depth_at(region.x + x, region.y + y),
            );
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits));
        }
    }
    let _ = file.pixel(w - 1, 0).expect("pixel of a decodable image");
    for (i, line) in file.lines().take(4).enumerate() {
        assert_eq!(line.expect("line of a decodable image").y, i as u32);
    }
    if !file.tiles(TileKind::Colour).is_empty() {
        file.read_tile(TileKind::Colour, 0)
            .expect("tile of a decodable image");
    }
    let _ = file.read_with(&ReadOptions {
        zoom: Zoom::Reduce(3),
        ..ReadOptions::default()
    });
    if let Ok(bytes) = image::encode(&img, &WriteOptions::default()) {
        assert!(same(
            &image::read(&bytes).expect("our own output reads"),
            &img
        ));
    }
});
