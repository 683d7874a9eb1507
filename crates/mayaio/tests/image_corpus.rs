//! The Maya IFF images of the shared corpus: every one reads, KDE's match their reference
//! PNGs, the other IFF pictures are refused clearly, the hostile ones fail located.

mod common;

use std::path::PathBuf;

use mayaio::image::{self, Channels, Samples};

fn iff_dir() -> Option<PathBuf> {
    Some(common::shared()?.join("corpus/iff"))
}

const HOSTILE: &[&str] = &[
    "bad_rgba_chunk_size.iff",
    "bomb-46341.iff",
    "zbuffer_only.iff",
];

#[test]
fn every_maya_image_reads_or_fails_located() {
    let Some(dir) = iff_dir() else { return };
    for path in common::maya_images(&dir, 11) {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let result =
            image::open(path.to_str().unwrap()).and_then(|f| f.read().map(|i| (f.info(), i)));
        if HOSTILE.contains(&name.as_str()) {
            let e = result.expect_err(&name);
            let loc = e
                .location()
                .unwrap_or_else(|| panic!("{name}: {e} has no location"));
            assert!(loc.source.as_deref().unwrap().ends_with(&name), "{e}");
            eprintln!("{name}: {e}");
            continue;
        }
        let (info, img) = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        eprintln!(
            "{name}: {}x{} {:?} {:?}-bit z={} tiles {:?} warnings {:?}",
            info.width,
            info.height,
            info.channels,
            info.bits,
            info.depth,
            info.tiles,
            info.warnings
        );
        assert!(info.warnings.is_empty(), "{name}: {:?}", info.warnings);
        img.validate().unwrap();
    }
}

/// KDE's reference PNGs hold straight alpha, like the files (written by Photoshop, not by
/// Maya, whose renders are premultiplied): samples compare directly. (OpenImageIO's PNG
/// reader premultiplies by default, so a comparison through it must premultiply ours.)
#[test]
fn kde_images_match_their_reference_pngs() {
    let Some(dir) = iff_dir() else { return };
    let mut compared = 0;
    for path in common::maya_images(&dir.join("kde"), 6) {
        let png = path.with_extension("png");
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let ours = image::open(path.to_str().unwrap()).unwrap().read().unwrap();
        let reference = image::convert::load(&mayaio::io::Opener::new(), png.to_str().unwrap())
            .unwrap()
            .image;
        assert_eq!(
            (ours.width, ours.height),
            (reference.width, reference.height),
            "{name}"
        );
        assert_eq!(ours.channels, reference.channels, "{name}");
        assert_eq!(ours.bits(), reference.bits(), "{name}");
        if ours.channels.has_alpha() {
            assert_eq!(
                ours.alpha_consistent_with_premultiplied(),
                Some(false),
                "{name}: expected straight alpha in the Photoshop file"
            );
        }
        assert!(
            ours.pixels == reference.pixels,
            "{name}: samples differ from the PNG"
        );
        compared += 1;
    }
    assert_eq!(compared, 6);
}

#[test]
fn other_iff_pictures_are_refused_clearly() {
    let Some(dir) = iff_dir() else { return };
    let mut refused = 0;
    for path in common::files_with_suffix(&dir.join("kde"), &[".iff"]) {
        let bytes = std::fs::read(&path).unwrap();
        if &bytes[8..12] == b"CIMG" {
            continue;
        }
        let name = path.to_string_lossy().to_string();
        let e = image::open(&name)
            .err()
            .unwrap_or_else(|| panic!("{name} opened"));
        let text = e.to_string();
        assert!(text.contains("not a Maya IFF image"), "{text}");
        assert!(text.contains(&name), "{text}");
        refused += 1;
    }
    assert!(refused > 30, "{refused}");
    let e = image::read(b"FORM\0\0\0\x04ILBM").unwrap_err().to_string();
    assert!(
        e.contains("not a Maya IFF image: FORM ILBM, an Amiga interleaved bitmap"),
        "{e}"
    );
    let e = image::read(b"\x89PNG\r\n\x1a\n....")
        .unwrap_err()
        .to_string();
    assert!(e.contains("not an IFF file at all"), "{e}");
}

#[test]
fn the_oiio_testsuite_files() {
    let Some(dir) = iff_dir() else { return };
    let dir = dir.join("oiio-testsuite");
    let open = |n: &str| image::open(dir.join(n).to_str().unwrap());

    // 1x1 RGBA 16-bit with a float Z: raw tiles, values R=1000 G=2000 B=3000 A=4000, Z=1.5.
    let f = open("tiny_rgba16z.iff").unwrap();
    let img = f.read().unwrap();
    assert_eq!(img.channels, Channels::Rgba);
    assert_eq!(img.pixels, Some(Samples::U16(vec![1000, 2000, 3000, 4000])));
    assert_eq!(img.depth, Some(vec![1.5]));

    // A 46341x46341 header in a 336-byte file: refused before allocating 8 GB.
    let e = open("bomb-46341.iff").unwrap_err().to_string();
    assert!(e.contains("covering 4096 of 2147488281 pixels"), "{e}");

    // An RGBA chunk of size 0.
    let e = open("bad_rgba_chunk_size.iff").unwrap_err();
    assert!(e.location().unwrap().offset > 0, "{e}");

    // A depth-only header whose only tile is an RGBA chunk: no ZBUF tile covers it.
    let e = open("zbuffer_only.iff").unwrap_err().to_string();
    assert!(e.contains("ZBUF"), "{e}");
}

#[test]
fn cortex_render_metadata() {
    let Some(dir) = iff_dir() else { return };
    let f = image::open(dir.join("cortex/image.iff").to_str().unwrap()).unwrap();
    let info = f.info();
    assert_eq!((info.width, info.height), (640, 480));
    assert_eq!(info.file_version.as_deref(), Some("1.1"));
    assert_eq!(
        info.metadata.author.as_deref(),
        Some("andrewk on wrkhpd01, Linux 2.6.18-53.el5 x86_64")
    );
    assert_eq!(info.date_iso.as_deref(), Some("2009-08-18T16:07:35"));
    assert_eq!(info.tiles.colour, 80);
    assert!(info.tiles.standard_layout);
    // A Maya render: premultiplied.
    let img = f.read().unwrap();
    assert_eq!(img.alpha_consistent_with_premultiplied(), Some(true));
    // Lines, regions and tiles agree with the whole image.
    let whole = img.pixels.as_ref().unwrap();
    for line in f.lines() {
        let line = line.unwrap();
        let Some(Samples::U8(row)) = line.pixels else {
            panic!()
        };
        let Samples::U8(all) = whole else { panic!() };
        let y = line.y as usize;
        assert_eq!(row, all[y * 640 * 4..(y + 1) * 640 * 4]);
    }
    let region = f.read_region(image::Region::new(100, 30, 77, 200)).unwrap();
    for y in 0..200 {
        for x in 0..77 {
            assert_eq!(region.pixel(x, y), img.pixel(100 + x, 30 + y));
        }
    }
    let tile = f.read_tile(image::TileKind::Colour, 17).unwrap();
    let (x, y) = (tile.region.x, tile.region.y);
    assert_eq!(tile.image.pixel(5, 6), img.pixel(x + 5, y + 6));
    let p = f.pixel(320, 240).unwrap();
    assert_eq!(Some(p.values.clone()), img.pixel(320, 240));
    assert_eq!(p.file_row, 239);
}
