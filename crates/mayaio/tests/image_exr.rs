//! `convert` of every Maya IFF image of the shared corpus to OpenEXR, decoded tile by tile
//! and written block by block: the EXR read back holds the whole-image read's samples (as
//! floats, which come back as 16-bit samples exactly: v/255 * 65535 = 257 v) and its depth,
//! bit for bit; line by line reads agree with the whole image.

mod common;

use std::path::PathBuf;

use mayaio::image::{self, convert, Channels};

fn maya_images() -> Option<Vec<PathBuf>> {
    Some(common::maya_images(
        &common::shared()?.join("corpus/iff"),
        11,
    ))
}

#[test]
fn every_corpus_image_converts_to_the_same_exr_samples() {
    let Some(files) = maya_images() else { return };
    let dir = tempfile::tempdir().unwrap();
    let opener = mayaio::io::Opener::new();
    let mut converted = 0;
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let Ok(whole) = image::open(path.to_str().unwrap()).and_then(|f| f.read()) else {
            // What does not read whole does not convert either (hostile files).
            let out = dir.path().join("refused.exr");
            let src = path.to_str().unwrap();
            assert!(
                convert::convert(&opener, src, out.to_str().unwrap(), &Default::default()).is_err(),
                "{name}"
            );
            assert!(!out.exists(), "{name}: a refused conversion wrote {out:?}");
            continue;
        };
        let out = dir.path().join(format!("{name}.exr"));
        let report = convert::convert(
            &opener,
            path.to_str().unwrap(),
            out.to_str().unwrap(),
            &Default::default(),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!((report.width, report.height), (whole.width, whole.height));
        let back = convert::load(&opener, out.to_str().unwrap()).unwrap().image;
        let expected_channels = if whole.pixels.is_some() {
            whole.channels
        } else {
            Channels::None
        };
        assert_eq!(back.channels, expected_channels, "{name}");
        assert_eq!(
            back.pixels.as_ref().map(|p| p.to_u16()),
            whole.pixels.as_ref().map(|p| p.to_u16()),
            "{name}: samples"
        );
        let bits = |d: &Option<Vec<f32>>| {
            d.as_ref()
                .map(|v| v.iter().map(|z| z.to_bits()).collect::<Vec<_>>())
        };
        assert_eq!(bits(&back.depth), bits(&whole.depth), "{name}: depth");
        // Line by line (each tile decoded once) gives the same rows.
        let f = image::open(path.to_str().unwrap()).unwrap();
        let w = whole.width as usize;
        let nc = whole.channels.count();
        let mut lines = 0;
        for line in f.lines() {
            let line = line.unwrap();
            let y = line.y as usize;
            let row = |p: &image::Samples| p.to_u16()[y * w * nc..(y + 1) * w * nc].to_vec();
            assert_eq!(
                line.pixels.as_ref().map(|p| p.to_u16()),
                whole.pixels.as_ref().map(row),
                "{name}: line {y}"
            );
            let depth_row = whole.depth.as_ref().map(|d| d[y * w..(y + 1) * w].to_vec());
            assert_eq!(bits(&line.depth), bits(&depth_row), "{name}: line {y}");
            lines += 1;
        }
        assert_eq!(lines, whole.height as usize, "{name}");
        converted += 1;
    }
    assert!(converted >= 8, "{converted}");
}
