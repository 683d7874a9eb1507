//! Pictures for the page: the header and metadata panel (iffInfo's facts) and decoded
//! frames as one binary blob of stored values, which the page displays without decoding
//! anything itself.
//!
//! Frame blob layout (all little-endian):
//!
//! | bytes | what |
//! |---|---|
//! | 0..4 | `MIOF` |
//! | 4..8 | `u32` length N of the JSON header |
//! | 8..8+N | JSON: `width`, `height`, `channels` (names, in sample order), `bits` (8, 16 or null), `colour_offset`, `colour_bytes`, `depth_offset`, `depth_bytes`, `depth_stats` |
//! | colour_offset.. | interleaved samples, top row first: `u8`, or `u16` little-endian |
//! | depth_offset.. | `f32` little-endian per pixel, top row first, as stored (Maya: -1/distance, 0 = no hit) |
//!
//! Offsets are multiples of 8.

use mayaio::image::{self, convert, DepthStats, FileFormat, Image, ImageFile, Samples};
use serde_json::{json, Value};

/// Reads a picture of any kind `convert` reads, fully decoded by the library.
pub fn decode(opener: &mayaio::io::Opener, name: &str) -> mayaio::Result<Image> {
    Ok(convert::load(opener, name)?.image)
}

/// The header and metadata panel: for Maya IFF everything `mayaio image info --json`
/// reports; for other formats what the picture is.
pub fn info(opener: &mayaio::io::Opener, name: &str) -> mayaio::Result<Value> {
    let data = opener.read(name)?;
    let format = FileFormat::sniff(&data);
    if format == Some(FileFormat::Iff) {
        let mut file = ImageFile::new(data).map_err(|e| e.with_source(name))?;
        file.set_source(name);
        let info = file.info();
        // Through text, so that f32 metadata reads as written (0.1, not 0.10000000149).
        let mut v: Value = serde_json::to_string(&info)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or(Value::Null);
        v["format"] = json!("iff");
        return Ok(v);
    }
    let loaded = convert::load_bytes(&data, name)?;
    let img = &loaded.image;
    let size = data.len();
    Ok(json!({
        "format": loaded.format.name(),
        "width": img.width,
        "height": img.height,
        "channels": img.channels.names(),
        "bits": img.bits().map(|b| b.bits()),
        "depth": img.depth.is_some(),
        "file_size": size,
        "warnings": loaded.warnings,
    }))
}

fn pad8(v: &mut Vec<u8>) {
    while !v.len().is_multiple_of(8) {
        v.push(0);
    }
}

/// Encodes a decoded picture as a frame blob (see the module documentation).
pub fn blob(img: &Image) -> Vec<u8> {
    let n = img.pixel_count();
    let colour_bytes = match &img.pixels {
        Some(Samples::U8(v)) => v.len(),
        Some(Samples::U16(v)) => v.len() * 2,
        None => 0,
    };
    let depth_bytes = img.depth.as_ref().map_or(0, |d| d.len() * 4);
    let stats: Option<DepthStats> = img.depth.as_deref().and_then(DepthStats::of);
    // The header's size depends on the offsets it holds: lay out with a fixed-width
    // guess, then fix the offsets once the header length is known.
    let header = |colour_offset: usize, depth_offset: usize| {
        json!({
            "width": img.width,
            "height": img.height,
            "channels": img.channels.names(),
            "bits": img.bits().map(|b| b.bits()),
            "pixels": n,
            "colour_offset": colour_offset,
            "colour_bytes": colour_bytes,
            "depth_offset": depth_offset,
            "depth_bytes": depth_bytes,
            "depth_stats": stats,
        })
        .to_string()
    };
    let mut text = header(0, 0);
    let mut colour_offset = 0;
    let mut depth_offset = 0;
    for _ in 0..3 {
        colour_offset = (8 + text.len()).div_ceil(8) * 8;
        depth_offset = (colour_offset + colour_bytes).div_ceil(8) * 8;
        text = header(colour_offset, depth_offset);
        if (8 + text.len()).div_ceil(8) * 8 == colour_offset {
            break;
        }
    }
    let mut out = Vec::with_capacity(depth_offset + depth_bytes);
    out.extend_from_slice(b"MIOF");
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(text.as_bytes());
    pad8(&mut out);
    debug_assert_eq!(out.len(), colour_offset);
    match &img.pixels {
        Some(Samples::U8(v)) => out.extend_from_slice(v),
        Some(Samples::U16(v)) => {
            for s in v {
                out.extend_from_slice(&s.to_le_bytes());
            }
        }
        None => {}
    }
    pad8(&mut out);
    if let Some(d) = &img.depth {
        for z in d {
            out.extend_from_slice(&z.to_le_bytes());
        }
    }
    out
}

/// True when a file name is a picture the viewer shows (by its extension; contents
/// decide later).
pub fn is_picture_name(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    FileFormat::from_name(&lower).is_some() || lower.ends_with(".iff") || lower.ends_with(".tdl")
}

/// Opens a Maya IFF file's structure (for the probe's exact per-pixel read).
pub fn pixel(
    opener: &mayaio::io::Opener,
    name: &str,
    x: u32,
    y: u32,
) -> mayaio::Result<mayaio::image::PixelValue> {
    image::open_with(opener, name)?.pixel(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mayaio::image::Channels;

    #[test]
    fn blob_layout() {
        let img = Image::new(
            2,
            1,
            Channels::Rgb,
            Samples::U16(vec![1, 2, 3, 4, 5, 65535]),
        )
        .unwrap()
        .with_depth(vec![-0.5, 0.0])
        .unwrap();
        let b = blob(&img);
        assert_eq!(&b[..4], b"MIOF");
        let n = u32::from_le_bytes([b[4], b[5], b[6], b[7]]) as usize;
        let h: Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
        let co = h["colour_offset"].as_u64().unwrap() as usize;
        let dof = h["depth_offset"].as_u64().unwrap() as usize;
        assert_eq!(co % 8, 0);
        assert_eq!(u16::from_le_bytes([b[co + 10], b[co + 11]]), 65535);
        assert_eq!(
            f32::from_le_bytes(b[dof..dof + 4].try_into().unwrap()),
            -0.5
        );
        assert_eq!(b.len(), dof + 8);
        assert_eq!(h["depth_stats"]["hits"], 1);
    }
}
