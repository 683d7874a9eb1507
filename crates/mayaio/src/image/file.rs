//! An opened image file: its structure is checked up front; pixels are decoded on demand
//! (everything, a region, a band of rows, one line at a time, one tile, one pixel).

use crate::diagnostic::Code;
use crate::error::{Diagnostic, Error, Severity};

use super::decode::{self, expand_tile, ReadOptions, Region, RowStream};
use super::header::{Bits, Channels, Compression, Header};
use super::metadata::Metadata;
use super::pixels::{DepthStats, Image, Samples};
use super::rle;
use super::structure::{self, Quirk, Structure};
use super::tiles::{self, Encoding, Rect, TileChunk, TileKind};

/// A Maya IFF image over its bytes (a `Vec`, a slice or a memory map).
pub struct ImageFile<D: AsRef<[u8]>> {
    data: D,
    structure: Structure,
    /// Undo OpenImageIO's swapped alpha bytes in 16-bit RLE tiles.
    swap_alpha: bool,
    /// Laid out like OpenImageIO's 16-bit RGBA RLE output (the fix may be forced).
    oiio_like: bool,
    /// The file's name, for errors (see [`ImageFile::set_source`]).
    source: Option<String>,
}

impl<D: AsRef<[u8]>> std::fmt::Debug for ImageFile<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let fm = &self.structure.format;
        write!(
            f,
            "ImageFile({}x{} {} {}-bit{}, {} bytes)",
            fm.width,
            fm.height,
            fm.channels.label(),
            fm.bits.bits(),
            if fm.depth { " +Z" } else { "" },
            self.structure.file_len
        )
    }
}

/// Counts and sizes of the tiles.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TileSummary {
    /// The count the header declares.
    pub declared: u16,
    pub colour: usize,
    pub depth: usize,
    pub raw: usize,
    pub rle: usize,
    /// The largest tile.
    pub tile_width: usize,
    pub tile_height: usize,
    /// True for the layout every writer uses (64x64 from (0,0), bottom row first).
    pub standard_layout: bool,
}

/// Everything about an image except its pixels.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Info {
    pub width: u32,
    pub height: u32,
    /// Channel names in the order pixels are returned (`R G B A`, `Y`, `Y A`, `A`).
    pub channels: Vec<&'static str>,
    pub layout: Channels,
    /// Bits per colour sample (`None` for depth-only images).
    pub bits: Option<u32>,
    /// True when the image has a depth (Z) buffer.
    pub depth: bool,
    /// What the header says; each tile is raw or RLE by its size.
    pub compression: Compression,
    pub pixel_aspect: f64,
    pub header: Header,
    pub tiles: TileSummary,
    pub metadata: Metadata,
    /// `FVER` as "major.minor".
    pub file_version: Option<String>,
    /// `DATE` as ISO 8601, when it parses.
    pub date_iso: Option<String>,
    pub quirks: Vec<Quirk>,
    pub warnings: Vec<Diagnostic>,
    /// Notes (unknown chunks kept, skipped blocks).
    pub notes: Vec<Diagnostic>,
    pub file_size: u64,
    /// Rows are returned top-down; the file stores them bottom-up.
    pub row_order: &'static str,
}

/// One tile, decoded.
#[derive(Debug, Clone)]
pub struct DecodedTile {
    pub kind: TileKind,
    pub rect: Rect,
    /// The tile's place in top-down coordinates.
    pub region: Region,
    pub encoding: Encoding,
    /// The tile's pixels (colour or depth), top-down.
    pub image: Image,
}

/// The values of one pixel.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PixelValue {
    pub x: u32,
    /// Top-down row.
    pub y: u32,
    /// Row in the file (bottom-up).
    pub file_row: u32,
    pub channels: Vec<&'static str>,
    pub values: Vec<u32>,
    /// Values scaled to 0..=1.
    pub normalised: Vec<f64>,
    pub depth: Option<f32>,
    /// Distance to the camera (`-1/Z`), when something was hit.
    pub distance: Option<f64>,
}

/// Decides whether a 16-bit RGBA file carries OpenImageIO's swapped alpha bytes.
///
/// Structure and packing cannot tell: a correct writer with OpenImageIO's layout (this
/// one) produces the same chunks and the same RLE packing. So the file must look written
/// that way (chunk order, header, zero padding, tile layout, packing re-encoded byte for
/// byte) and the alpha content must say which byte order is meant:
/// 1. premultiplied colour never exceeds alpha: if only one byte order keeps every pixel
///    consistent, that order is meant;
/// 2. otherwise smooth alpha has a quiet high-byte plane and a busy low-byte plane (the
///    low byte wraps as the value ramps): a "high" plane much busier than the "low" one
///    is swapped, and the reverse is stored as meant.
///
/// When neither test decides (hard edges in straight alpha), the bytes are taken as
/// stored and a note says so.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AlphaVerdict {
    NotOiio,
    Stored,
    Swapped,
    Undecided,
}

fn oiio_alpha_verdict(data: &[u8], s: &Structure) -> AlphaVerdict {
    let f = &s.format;
    if f.bits != Bits::Sixteen || f.channels != Channels::Rgba || !s.looks_like_oiio() {
        return AlphaVerdict::NotOiio;
    }
    let all_rle: Vec<&TileChunk> = s
        .colour_tiles
        .iter()
        .filter(|t| t.encoding == Encoding::Rle)
        .collect();
    if all_rle.is_empty() {
        return AlphaVerdict::NotOiio;
    }
    // Up to 32 tiles spread over the picture decide; a full second decode of a large
    // file would be a waste.
    let step = all_rle.len().div_ceil(32);
    let rle_tiles: Vec<&TileChunk> = all_rle.into_iter().step_by(step).collect();
    let (mut over_stored, mut over_swapped) = (0u64, 0u64);
    let (mut busy_hi, mut busy_lo) = (0u64, 0u64);
    let mut asymmetric = false;
    for (i, t) in rle_tiles.iter().enumerate() {
        // OpenImageIO writes 64x64 tiles; a huge tile is not its layout (and expanding it
        // here would allocate before any read asked for pixels).
        if t.rect.area() > 1 << 16 {
            return AlphaVerdict::NotOiio;
        }
        let Ok(planes) = expand_tile(data, t, 8) else {
            return AlphaVerdict::NotOiio;
        };
        if i < 8 {
            let mut again = Vec::with_capacity(t.data.len());
            rle::encode_planes(&planes, t.rect.area(), &mut again);
            if again != data[t.data.clone()] {
                return AlphaVerdict::NotOiio;
            }
        }
        let a = t.rect.area();
        let plane = |k: usize| &planes[k * a..(k + 1) * a];
        // File order: A B G R high bytes, then A B G R low bytes.
        let (a_hi, a_lo) = (plane(0), plane(4));
        let busy = |p: &[u8]| {
            p.windows(2)
                .map(|w| u64::from(w[0].abs_diff(w[1])))
                .sum::<u64>()
        };
        busy_hi += busy(a_hi);
        busy_lo += busy(a_lo);
        asymmetric |= a_hi != a_lo;
        // The colour planes hoisted out of the pixel loop, and the largest of the three
        // taken without an iterator: LLVM left `(1..4).map(..).max()` as one call per
        // pixel (131,072 calls, 11 M instructions per 512x512 image, 1.45x the decode).
        let (r, g, b) = (
            (plane(3), plane(7)),
            (plane(2), plane(6)),
            (plane(1), plane(5)),
        );
        let word = |(hi, lo): (&[u8], &[u8]), px: usize| u16::from_be_bytes([hi[px], lo[px]]);
        for px in 0..a {
            let colour = word(b, px).max(word(g, px)).max(word(r, px));
            if colour > u16::from_be_bytes([a_hi[px], a_lo[px]]) {
                over_stored += 1;
            }
            if colour > u16::from_be_bytes([a_lo[px], a_hi[px]]) {
                over_swapped += 1;
            }
        }
    }
    if !asymmetric {
        // Every alpha value reads the same either way.
        return AlphaVerdict::Stored;
    }
    match (over_stored, over_swapped) {
        (0, n) if n > 0 => AlphaVerdict::Stored,
        (n, 0) if n > 0 => AlphaVerdict::Swapped,
        _ if busy_hi > 2 * busy_lo + 256 => AlphaVerdict::Swapped,
        _ if busy_lo > 2 * busy_hi + 256 => AlphaVerdict::Stored,
        _ => AlphaVerdict::Undecided,
    }
}

impl<D: AsRef<[u8]>> ImageFile<D> {
    /// Parses and checks the structure; fails on anything that is not a readable image.
    pub fn new(data: D) -> crate::Result<ImageFile<D>> {
        let mut structure = structure::parse(data.as_ref())?;
        crate::io::check_bytes(data.as_ref(), "<input>")?;
        let verdict = oiio_alpha_verdict(data.as_ref(), &structure);
        match verdict {
            AlphaVerdict::Swapped => {
                structure.quirks.push(Quirk::OiioAlphaByteOrder);
                structure.diagnostics.push(Diagnostic::warning(
                    Code::OiioAlphaByteOrder,
                    structure.tbmp_offset,
                    "16-bit RGBA RLE tiles from OpenImageIO's writer, which stores alpha low byte first; alpha read in the right order",
                ));
            }
            AlphaVerdict::Undecided => structure.diagnostics.push(Diagnostic::new(
                Severity::Info,
                Code::OiioAlphaUndecided,
                crate::Location::at(structure.tbmp_offset),
                "laid out like OpenImageIO's 16-bit RGBA RLE writer, which swaps alpha bytes; the content does not tell whether this file does, so alpha is read as stored (force the fix with set_oiio_alpha_fix)",
            )),
            AlphaVerdict::NotOiio | AlphaVerdict::Stored => {}
        }
        let oiio_like = verdict != AlphaVerdict::NotOiio;
        Ok(ImageFile {
            data,
            structure,
            swap_alpha: verdict == AlphaVerdict::Swapped,
            oiio_like,
            source: None,
        })
    }

    pub fn bytes(&self) -> &[u8] {
        self.data.as_ref()
    }

    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    pub fn width(&self) -> u32 {
        self.structure.format.width
    }

    pub fn height(&self) -> u32 {
        self.structure.format.height
    }

    /// Forces OpenImageIO's alpha byte-order fix on or off for 16-bit RGBA RLE files
    /// laid out as its writer lays them out (it is decided from content by default).
    /// Returns false when the file is not such a file (nothing changes).
    pub fn set_oiio_alpha_fix(&mut self, on: bool) -> bool {
        if !self.oiio_like {
            return false;
        }
        self.swap_alpha = on;
        true
    }

    /// True when OpenImageIO's alpha byte-order fix is applied.
    pub fn oiio_alpha_fix(&self) -> bool {
        self.swap_alpha
    }

    /// Names a source in every diagnostic (call with the file name after opening).
    pub fn set_source(&mut self, name: &str) {
        self.source = Some(name.to_string());
        for d in &mut self.structure.diagnostics {
            d.location.source.get_or_insert_with(|| name.to_string());
        }
    }

    pub fn info(&self) -> Info {
        let s = &self.structure;
        let f = &s.format;
        let all: Vec<&TileChunk> = s.colour_tiles.iter().chain(&s.depth_tiles).collect();
        let grid = tiles::grid(f.width, f.height, 64);
        let standard = |t: &[TileChunk]| {
            t.is_empty()
                || (t.len() == grid.len() && t.iter().zip(&grid).all(|(a, b)| a.rect == *b))
        };
        let (warnings, notes): (Vec<_>, Vec<_>) = s
            .diagnostics
            .iter()
            .cloned()
            .partition(|d| d.severity >= Severity::Warning);
        Info {
            width: f.width,
            height: f.height,
            channels: f.channels.names().to_vec(),
            layout: f.channels,
            bits: (f.channels != Channels::None).then(|| f.bits.bits()),
            depth: f.depth,
            compression: f.compression,
            pixel_aspect: s.header.pixel_aspect(),
            header: s.header.clone(),
            tiles: TileSummary {
                declared: s.header.tiles,
                colour: s.colour_tiles.len(),
                depth: s.depth_tiles.len(),
                raw: all.iter().filter(|t| t.encoding == Encoding::Raw).count(),
                rle: all.iter().filter(|t| t.encoding == Encoding::Rle).count(),
                tile_width: all.iter().map(|t| t.rect.width()).max().unwrap_or(0),
                tile_height: all.iter().map(|t| t.rect.height()).max().unwrap_or(0),
                standard_layout: standard(&s.colour_tiles) && standard(&s.depth_tiles),
            },
            metadata: s.metadata.clone(),
            file_version: s.metadata.version_text(),
            date_iso: s.metadata.date_iso(),
            quirks: s.quirks.clone(),
            warnings,
            notes,
            file_size: s.file_len,
            row_order: "top-down",
        }
    }

    /// Decodes with options (region, zoom, lookup tables, threads).
    pub fn read_with(&self, options: &ReadOptions) -> crate::Result<Image> {
        let image = decode::decode(self.bytes(), &self.structure, self.swap_alpha, options);
        // A file that shrank under its memory map decoded zeros: an error, whatever came out.
        crate::io::check_bytes(self.bytes(), self.source.as_deref().unwrap_or("<input>"))?;
        image
    }

    /// Decodes the whole image.
    pub fn read(&self) -> crate::Result<Image> {
        self.read_with(&ReadOptions::default())
    }

    /// Decodes a region given in top-down coordinates, touching only its tiles.
    pub fn read_region(&self, region: Region) -> crate::Result<Image> {
        self.read_with(&ReadOptions {
            region: Some(region),
            ..ReadOptions::default()
        })
    }

    /// Decodes `count` full rows starting at top-down row `y`.
    pub fn read_rows(&self, y: u32, count: u32) -> crate::Result<Image> {
        self.read_region(Region::new(0, y, self.width(), count))
    }

    /// Top-down row bands that line up with tile rows: decoding band by band touches
    /// every tile once. Each band is `(first row, row count)`.
    pub fn bands(&self) -> Vec<(u32, u32)> {
        let h = self.height();
        let mut cuts: Vec<u32> = self
            .structure
            .colour_tiles
            .iter()
            .chain(&self.structure.depth_tiles)
            .flat_map(|t| [t.rect.top_row(h), h - u32::from(t.rect.y1)])
            .chain([0, h])
            .collect();
        cuts.sort_unstable();
        cuts.dedup();
        cuts.windows(2).map(|w| (w[0], w[1] - w[0])).collect()
    }

    /// Every line, top-down, decoding each tile once (the IL library's line mode, without
    /// tile management); see [`ImageFile::rows`].
    pub fn lines(&self) -> Lines<'_> {
        match self.rows(&ReadOptions::default()) {
            Ok(rows) => Lines {
                rows: Some(rows),
                failed: None,
            },
            Err(e) => Lines {
                rows: None,
                failed: Some(e),
            },
        }
    }

    /// Full-width rows top-down, a few at a time, each tile decoded once and dropped after
    /// its last row: memory stays at the tiles crossing the rows asked for (within
    /// `options.max_pixels`; region, zoom and lookup tables are not applied).
    pub fn rows(&self, options: &ReadOptions) -> crate::Result<RowStream<'_>> {
        RowStream::new(
            self.bytes(),
            &self.structure,
            self.swap_alpha,
            options,
            self.source.as_deref().unwrap_or("<input>"),
        )
    }

    /// The tiles of one kind, in file order.
    pub fn tiles(&self, kind: TileKind) -> &[TileChunk] {
        self.structure.tiles(kind)
    }

    /// Decodes tile `index` of `kind` (file order).
    pub fn read_tile(&self, kind: TileKind, index: usize) -> crate::Result<DecodedTile> {
        let tile = self.tiles(kind).get(index).ok_or_else(|| {
            Error::Invalid(format!(
                "tile {index} does not exist: the image has {} {} tiles",
                self.tiles(kind).len(),
                kind.tag()
            ))
        })?;
        let (x, y, w, h) = tile.rect.top_down(self.height());
        let region = Region::new(x, y, w, h);
        let image = self.read_with(&ReadOptions {
            region: Some(region),
            colour: kind == TileKind::Colour,
            depth: kind == TileKind::Depth,
            threads: Some(1),
            ..ReadOptions::default()
        })?;
        Ok(DecodedTile {
            kind,
            rect: tile.rect,
            region,
            encoding: tile.encoding,
            image,
        })
    }

    /// Every channel at pixel (x, y), y top-down; decodes only the tiles holding it.
    pub fn pixel(&self, x: u32, y: u32) -> crate::Result<PixelValue> {
        let (w, h) = (self.width(), self.height());
        if x >= w || y >= h {
            return Err(Error::Invalid(format!(
                "pixel ({x},{y}) is outside the {w}x{h} image (x 0..{}, y 0..{} from the top)",
                w - 1,
                h - 1
            )));
        }
        let img = self.read_with(&ReadOptions {
            region: Some(Region::new(x, y, 1, 1)),
            threads: Some(1),
            ..ReadOptions::default()
        })?;
        let f = &self.structure.format;
        let values = img.pixel(0, 0).unwrap_or_default();
        let max = f64::from(f.bits.max_value());
        let depth = img.depth_at(0, 0);
        Ok(PixelValue {
            x,
            y,
            file_row: h - 1 - y,
            channels: f.channels.names().to_vec(),
            normalised: values.iter().map(|&v| f64::from(v) / max).collect(),
            values,
            depth,
            distance: depth.and_then(super::pixels::distance),
        })
    }

    /// Statistics of the depth buffer (decodes only `ZBUF` tiles); `None` without one.
    pub fn depth_stats(&self) -> crate::Result<Option<DepthStats>> {
        if !self.structure.format.depth {
            return Ok(None);
        }
        let img = self.read_with(&ReadOptions {
            colour: false,
            ..ReadOptions::default()
        })?;
        Ok(img.depth.as_deref().and_then(DepthStats::of))
    }
}

/// One line of an image.
#[derive(Debug, Clone)]
pub struct Line {
    /// Top-down row.
    pub y: u32,
    pub pixels: Option<Samples>,
    pub depth: Option<Vec<f32>>,
}

/// Iterator over lines; see [`ImageFile::lines`].
pub struct Lines<'f> {
    rows: Option<RowStream<'f>>,
    failed: Option<Error>,
}

impl Iterator for Lines<'_> {
    type Item = crate::Result<Line>;

    fn next(&mut self) -> Option<Self::Item> {
        if let Some(e) = self.failed.take() {
            return Some(Err(e));
        }
        let rows = self.rows.as_mut()?;
        let y = rows.position();
        if y >= rows.height() {
            self.rows = None;
            return None;
        }
        match rows.next_rows(1) {
            Ok(img) => Some(Ok(Line {
                y,
                pixels: img.pixels,
                depth: img.depth,
            })),
            Err(e) => {
                self.rows = None;
                Some(Err(e))
            }
        }
    }
}
