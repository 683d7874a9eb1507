//! Writing Maya IFF images.
//!
//! Layout, as Maya and OpenImageIO write it: `FOR4 CIMG` holding `[FVER] TBHD (32 bytes)
//! [AUTH] [DATE] [FLDS] FOR4 TBMP [CLPZ] [ESXY] [HIST] [VERS]`; square tiles (64 by
//! default) from (0,0), the bottom row of tiles first; per tile an `RGBA` chunk then a
//! `ZBUF` chunk. A tile is stored raw when RLE would not be smaller. RLE packing is
//! byte-identical to Maya's and OpenImageIO's; OpenImageIO's two writer bugs (swapped
//! 16-bit alpha bytes in RLE tiles, raw tiles without their pad bytes) are not copied.
//! Pad bytes are zeros.

use std::io::{Seek, Write};

use crate::error::Error;
use crate::iff::{self, Tag, Width};

use super::decode::Workers;
use super::header::{Bits, Channels, Compression, Header, FLAG_ZBUFFER};
use super::metadata::Metadata;
use super::pixels::{Image, Samples};
use super::rle;
use super::structure::{CIMG, TBHD, TBMP};
use super::tiles::{self, Rect, RGBA, ZBUF};

/// How to write an image.
#[derive(Debug, Clone)]
pub struct WriteOptions {
    pub compression: Compression,
    /// Tile width and height (64 is what every writer uses).
    pub tile_size: u32,
    /// Metadata chunks to write (only what is set).
    pub metadata: Metadata,
    /// Pixel aspect ratio as numerator and denominator.
    pub aspect: (u16, u16),
    /// The header origin (`orgx`, `orgy`).
    pub origin: (i32, i32),
    /// Worker threads for encoding (`None`: all cores).
    pub threads: Option<usize>,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            compression: Compression::Rle,
            tile_size: 64,
            metadata: Metadata::default(),
            aspect: (1, 1),
            origin: (0, 0),
            threads: None,
        }
    }
}

/// One encoded tile chunk.
struct EncodedTile {
    tag: Tag,
    rect: Rect,
    payload: Vec<u8>,
}

/// The byte planes of a colour tile in file order (channels reversed; for 16-bit all
/// high bytes, then all low bytes), rows from the tile's bottom.
fn colour_planes(image: &Image, samples: &Samples, r: Rect) -> Vec<u8> {
    let nc = image.channels.count();
    let (tw, th) = (r.width(), r.height());
    let area = tw * th;
    let w = image.width as usize;
    let h = image.height as usize;
    let x1 = usize::from(r.x1);
    match samples {
        Samples::U8(v) => {
            let mut planes = vec![0u8; area * nc];
            for tr in 0..th {
                let row = h - 1 - (usize::from(r.y1) + tr);
                let src = &v[(row * w + x1) * nc..(row * w + x1 + tw) * nc];
                let at = tr * tw;
                match nc {
                    1 => planes[at..at + tw].copy_from_slice(src),
                    4 => {
                        // One pass: planes in file order are A, B, G, R.
                        let (a, rest) = planes.split_at_mut(area);
                        let (b, rest) = rest.split_at_mut(area);
                        let (g, r) = rest.split_at_mut(area);
                        let dst = a[at..at + tw]
                            .iter_mut()
                            .zip(&mut b[at..at + tw])
                            .zip(&mut g[at..at + tw])
                            .zip(&mut r[at..at + tw]);
                        for ((((a, b), g), r), px) in dst.zip(src.chunks_exact(4)) {
                            (*r, *g, *b, *a) = (px[0], px[1], px[2], px[3]);
                        }
                    }
                    _ => {
                        for c in 0..nc {
                            let dst = &mut planes[(nc - 1 - c) * area + at..][..tw];
                            for (d, px) in dst.iter_mut().zip(src.chunks_exact(nc)) {
                                *d = px[c];
                            }
                        }
                    }
                }
            }
            planes
        }
        Samples::U16(v) => {
            let mut planes = vec![0u8; area * nc * 2];
            for tr in 0..th {
                let row = h - 1 - (usize::from(r.y1) + tr);
                let src = &v[(row * w + x1) * nc..(row * w + x1 + tw) * nc];
                for c in 0..nc {
                    let (hi, lo) = planes.split_at_mut(nc * area);
                    let hi = &mut hi[(nc - 1 - c) * area + tr * tw..][..tw];
                    let lo = &mut lo[(nc - 1 - c) * area + tr * tw..][..tw];
                    for ((dh, dl), px) in hi.iter_mut().zip(lo.iter_mut()).zip(src.chunks_exact(nc))
                    {
                        let [a, b] = px[c].to_be_bytes();
                        *dh = a;
                        *dl = b;
                    }
                }
            }
            planes
        }
    }
}

/// Raw colour tile bytes: pixel-interleaved, channels reversed, 16-bit big-endian.
fn colour_raw(image: &Image, samples: &Samples, r: Rect) -> Vec<u8> {
    let nc = image.channels.count();
    let (tw, th) = (r.width(), r.height());
    let w = image.width as usize;
    let h = image.height as usize;
    let x1 = usize::from(r.x1);
    let mut out = Vec::with_capacity(tw * th * nc * samples.bits().bytes());
    for tr in 0..th {
        let row = h - 1 - (usize::from(r.y1) + tr);
        match samples {
            Samples::U8(v) => {
                let src = &v[(row * w + x1) * nc..(row * w + x1 + tw) * nc];
                let start = out.len();
                out.resize(start + src.len(), 0);
                let dst = &mut out[start..];
                match nc {
                    4 => super::pixels::reverse_quads(src, dst),
                    3 => {
                        for (o, px) in dst.chunks_exact_mut(3).zip(src.chunks_exact(3)) {
                            o.copy_from_slice(&[px[2], px[1], px[0]]);
                        }
                    }
                    _ => {
                        for (o, px) in dst.chunks_exact_mut(nc).zip(src.chunks_exact(nc)) {
                            for (d, s) in o.iter_mut().zip(px.iter().rev()) {
                                *d = *s;
                            }
                        }
                    }
                }
            }
            Samples::U16(v) => {
                for px in v[(row * w + x1) * nc..(row * w + x1 + tw) * nc].chunks_exact(nc) {
                    for s in px.iter().rev() {
                        out.extend_from_slice(&s.to_be_bytes());
                    }
                }
            }
        }
    }
    out
}

fn depth_planes(image: &Image, depth: &[f32], r: Rect) -> Vec<u8> {
    let (tw, th) = (r.width(), r.height());
    let area = tw * th;
    let w = image.width as usize;
    let h = image.height as usize;
    let mut planes = vec![0u8; area * 4];
    for tr in 0..th {
        let row = h - 1 - (usize::from(r.y1) + tr);
        let src = &depth[row * w + usize::from(r.x1)..][..tw];
        for (i, z) in src.iter().enumerate() {
            for (k, b) in z.to_be_bytes().into_iter().enumerate() {
                planes[k * area + tr * tw + i] = b;
            }
        }
    }
    planes
}

fn depth_raw(image: &Image, depth: &[f32], r: Rect) -> Vec<u8> {
    let (tw, th) = (r.width(), r.height());
    let w = image.width as usize;
    let h = image.height as usize;
    let mut out = Vec::with_capacity(tw * th * 4);
    for tr in 0..th {
        let row = h - 1 - (usize::from(r.y1) + tr);
        for z in &depth[row * w + usize::from(r.x1)..][..tw] {
            out.extend_from_slice(&z.to_be_bytes());
        }
    }
    out
}

/// RLE when it is smaller, raw otherwise (Maya's and OpenImageIO's rule).
fn choose(
    planes: Vec<u8>,
    plane_len: usize,
    raw: impl FnOnce() -> Vec<u8>,
    compression: Compression,
) -> Vec<u8> {
    if compression == Compression::Rle {
        let mut packed = Vec::with_capacity(planes.len() / 2 + 16);
        rle::encode_planes(&planes, plane_len, &mut packed);
        if packed.len() < planes.len() {
            return packed;
        }
    }
    raw()
}

fn encode_tile(image: &Image, r: Rect, compression: Compression) -> Vec<EncodedTile> {
    let mut out = Vec::with_capacity(2);
    if let Some(samples) = &image.pixels {
        let payload = match compression {
            Compression::Rle => choose(
                colour_planes(image, samples, r),
                r.area(),
                || colour_raw(image, samples, r),
                compression,
            ),
            Compression::None => colour_raw(image, samples, r),
        };
        out.push(EncodedTile {
            tag: RGBA,
            rect: r,
            payload,
        });
    }
    if let Some(depth) = &image.depth {
        let payload = match compression {
            Compression::Rle => choose(
                depth_planes(image, depth, r),
                r.area(),
                || depth_raw(image, depth, r),
                compression,
            ),
            Compression::None => depth_raw(image, depth, r),
        };
        out.push(EncodedTile {
            tag: ZBUF,
            rect: r,
            payload,
        });
    }
    out
}

/// The header an image is written with.
pub fn header_for(image: &Image, options: &WriteOptions) -> crate::Result<Header> {
    image.validate()?;
    let tile = options.tile_size;
    if tile == 0 || tile > 65536 {
        return Err(Error::Invalid(format!(
            "tile size {tile} is not in 1..=65536"
        )));
    }
    if image.width > 65536 || image.height > 65536 {
        return Err(Error::Invalid(format!(
            "{}x{} is too large: Maya IFF tile coordinates are 16-bit (at most 65536 pixels a side)",
            image.width, image.height
        )));
    }
    let count = tiles::grid_count(image.width, image.height, tile);
    let tiles = u16::try_from(count).map_err(|_| {
        Error::Invalid(format!(
            "{}x{} in {tile}x{tile} tiles makes {count} tiles; the header holds at most 65535 (use a larger tile size)",
            image.width, image.height
        ))
    })?;
    let mut flags = image.channels.flags();
    if image.depth.is_some() {
        flags |= FLAG_ZBUFFER;
    }
    let bytes = match image.bits() {
        Some(Bits::Sixteen) => 1,
        _ => 0,
    };
    Ok(Header {
        width: image.width,
        height: image.height,
        aspect_num: options.aspect.0,
        aspect_den: options.aspect.1,
        flags,
        bytes,
        tiles,
        compression_code: options.compression.code(),
        origin: Some(options.origin),
        size: 32,
    })
}

/// Writes `image` through an IFF writer on any seekable output; returns the output.
pub fn write_to<W: Write + Seek>(
    image: &Image,
    options: &WriteOptions,
    out: W,
) -> crate::Result<W> {
    let header = header_for(image, options)?;
    if image.channels == Channels::None && image.pixels.is_some() {
        return Err(Error::Invalid("colour samples without channels".into()));
    }
    let mut w = iff::Writer::new(out, Width::Bits32);
    w.begin_group(Tag::FOR4, CIMG)?;
    for (tag, data) in options.metadata.chunks_before_header() {
        w.chunk(tag, &data)?;
    }
    w.chunk(TBHD, &header.encode())?;
    for (tag, data) in options.metadata.chunks_before_pixels() {
        w.chunk(tag, &data)?;
    }
    w.begin_group(Tag::FOR4, TBMP)?;
    let rects = tiles::grid(image.width, image.height, options.tile_size);
    // One row of tiles at a time: encoded in parallel, written in order.
    let per_row = image.width.div_ceil(options.tile_size).max(1) as usize;
    let compression = options.compression;
    super::decode::check_threads(options.threads)?;
    let workers = Workers::new(options.threads)?;
    for row in rects.chunks(per_row) {
        let encoded = workers.map(options.threads, row, |&r| {
            encode_tile(image, r, compression)
        });
        for t in encoded.into_iter().flatten() {
            w.begin_chunk_sized(t.tag, 8 + t.payload.len() as u64)?;
            w.write(&t.rect.encode())?;
            w.write(&t.payload)?;
            w.end_chunk()?;
        }
    }
    w.end_group()?;
    for (tag, data) in options.metadata.chunks_after_pixels() {
        w.chunk(tag, &data)?;
    }
    w.end_group()?;
    w.finish()
}

/// The bytes of `image` as a Maya IFF file.
pub fn encode(image: &Image, options: &WriteOptions) -> crate::Result<Vec<u8>> {
    // Room for the raw size up front: pages are only committed as they are written, and
    // the buffer is never copied while it grows.
    let raw = image
        .pixels
        .as_ref()
        .map_or(0, |p| p.len() * p.bits().bytes())
        + image.depth.as_ref().map_or(0, |d| d.len() * 4);
    let out = std::io::Cursor::new(Vec::with_capacity(raw + raw / 64 + 4096));
    Ok(write_to(image, options, out)?.into_inner())
}

/// Writes `image` to a logical file name, atomically for paths.
pub fn write_file(name: &str, image: &Image, options: &WriteOptions) -> crate::Result<()> {
    write_with(&crate::io::Opener::new(), name, image, options)
}

/// [`write_file`] through a configured opener.
pub fn write_with(
    opener: &crate::io::Opener,
    name: &str,
    image: &Image,
    options: &WriteOptions,
) -> crate::Result<()> {
    let mut out = opener.create(name)?;
    if out.is_seekable() {
        let out = write_to(image, options, out)?;
        out.commit()
    } else {
        let bytes = encode(image, options)?;
        out.write_all(&bytes).map_err(|e| Error::io(name, e))?;
        out.commit()
    }
}
