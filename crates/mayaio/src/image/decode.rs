//! Decoding tiles into top-down pixel buffers: the whole image, a region, a band of rows
//! or one tile, with optional zoom and lookup-table correction.
//!
//! Tiles are decoded in batches of about one tile row: the RLE streams of a batch are
//! expanded in parallel into per-tile byte planes, then the output rows of the batch are
//! filled in parallel from those planes (each output row belongs to one task, so no
//! locking is needed). Memory in flight: the output plus one batch of planes.

use rayon::prelude::*;

use crate::error::Error;

use super::header::{Bits, Channels, Format};
use super::lut::Lut;
use super::pixels::{Image, Samples};
use super::rle;
use super::structure::Structure;
use super::tiles::{Encoding, TileChunk, TileKind};
use super::zoom::Zoom;

/// A rectangle of the picture in top-down coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Region {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Region {
    pub fn new(x: u32, y: u32, width: u32, height: u32) -> Region {
        Region {
            x,
            y,
            width,
            height,
        }
    }

    /// Checks that the region is non-empty and inside a `w` x `h` image.
    pub fn check(&self, w: u32, h: u32) -> crate::Result<()> {
        let fits = self.width > 0
            && self.height > 0
            && u64::from(self.x) + u64::from(self.width) <= u64::from(w)
            && u64::from(self.y) + u64::from(self.height) <= u64::from(h);
        if fits {
            Ok(())
        } else {
            Err(Error::Invalid(format!(
                "region {}x{} at ({},{}) is not inside the {w}x{h} image",
                self.width, self.height, self.x, self.y
            )))
        }
    }
}

/// What to decode and how.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    /// Worker threads: `None` uses rayon's global pool (all cores), `Some(1)` decodes on
    /// the calling thread only.
    pub threads: Option<usize>,
    /// Decode only this part (top-down coordinates).
    pub region: Option<Region>,
    /// Integer reduction or enlargement applied to what is decoded.
    pub zoom: Zoom,
    /// Lookup tables applied to colour samples while decoding.
    pub lut: Option<Lut>,
    /// Decode colour samples (when the file has them).
    pub colour: bool,
    /// Decode depth (when the file has it).
    pub depth: bool,
    /// Most pixels one read may produce or decode (the region, and the result after
    /// zoom); 0 means no limit. Default [`DEFAULT_MAX_PIXELS`]. With it, a hostile header
    /// cannot make a read allocate more than the budget's output plus one tile's planes.
    pub max_pixels: u64,
}

/// Default [`ReadOptions::max_pixels`]: 2^28 pixels (16384 x 16384; 1 GiB of 8-bit RGBA).
pub const DEFAULT_MAX_PIXELS: u64 = 1 << 28;
/// Most bytes a decoded pixel takes: four 16-bit samples and a 32-bit depth.
const BYTES_PER_PIXEL: u64 = 12;
/// Most worker threads a read or write may ask for.
pub const MAX_THREADS: usize = 256;

/// Checks a requested thread count (`None` / 0: all cores).
pub fn check_threads(threads: Option<usize>) -> crate::Result<()> {
    match threads {
        Some(n) if n > MAX_THREADS => Err(Error::Invalid(format!(
            "threads={n}: at most {MAX_THREADS} worker threads (None or 0 uses every core)"
        ))),
        _ => Ok(()),
    }
}

impl ReadOptions {
    /// Checks the options against a `width` x `height` image before anything is decoded:
    /// the region is inside, the thread count is sane, and neither the decoded region nor
    /// the zoomed result exceeds [`ReadOptions::max_pixels`].
    pub fn validate(&self, width: u32, height: u32) -> crate::Result<()> {
        check_threads(self.threads)?;
        let region = self.region.unwrap_or(Region::new(0, 0, width, height));
        region.check(width, height)?;
        let budget = self.max_pixels;
        let decoded = u64::from(region.width) * u64::from(region.height);
        if budget > 0 && decoded > budget {
            return Err(Error::Invalid(format!(
                "decoding {}x{} = {decoded} pixels exceeds the pixel budget of {budget} (max_pixels)",
                region.width, region.height
            )));
        }
        let (zw, zh) = self.zoom.size(region.width, region.height);
        let zoomed = u64::from(zw) * u64::from(zh);
        // Whatever the budget (0: none), the result must be addressable: at most
        // BYTES_PER_PIXEL bytes a pixel within isize::MAX (a zoom of 55555552 on a small
        // image overflowed the allocation: found by fuzzing the Python parameters).
        let addressable = zoomed
            .checked_mul(BYTES_PER_PIXEL)
            .is_some_and(|b| b <= isize::MAX as u64);
        let too_big =
            zw == u32::MAX || zh == u32::MAX || !addressable || (budget > 0 && zoomed > budget);
        if too_big {
            return Err(Error::Invalid(format!(
                "zoom {:?} of {}x{} gives {zw}x{zh} pixels, beyond the pixel budget of {budget} (max_pixels)",
                self.zoom, region.width, region.height
            )));
        }
        Ok(())
    }
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            threads: None,
            region: None,
            zoom: Zoom::None,
            lut: None,
            colour: true,
            depth: true,
            max_pixels: DEFAULT_MAX_PIXELS,
        }
    }
}

/// Runs `f` on `threads` workers (a dedicated pool) or on rayon's global pool.
pub(crate) fn with_threads<R: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> R + Send,
) -> crate::Result<R> {
    match threads {
        None | Some(0) => Ok(f()),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|pool| pool.install(f))
            .map_err(|e| Error::Invalid(format!("cannot start {n} decoding threads: {e}"))),
    }
}

/// A worker pool for code that must stay on the calling thread between parallel steps
/// (the encoder writes in order between batches).
pub(crate) struct Workers {
    pool: Option<rayon::ThreadPool>,
}

impl Workers {
    pub fn new(threads: Option<usize>) -> crate::Result<Workers> {
        let pool = match threads {
            None | Some(0) | Some(1) => None,
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| Error::Invalid(format!("cannot start {n} threads: {e}")))?,
            ),
        };
        Ok(Workers { pool })
    }

    /// Maps `f` over `items` in parallel (in order), or sequentially for one thread.
    pub fn map<T: Sync, R: Send>(
        &self,
        threads: Option<usize>,
        items: &[T],
        f: impl Fn(&T) -> R + Sync + Send,
    ) -> Vec<R> {
        if threads == Some(1) {
            return items.iter().map(f).collect();
        }
        match &self.pool {
            Some(pool) => pool.install(|| items.par_iter().map(&f).collect()),
            None => items.par_iter().map(&f).collect(),
        }
    }
}

/// How one tile's samples reach the output.
#[derive(Clone, Copy)]
pub(crate) struct TileCodec {
    pub channels: usize,
    pub bits: Bits,
    /// The last channel is alpha (lookup tables leave it alone when there is one table).
    pub alpha: bool,
    /// Swap the bytes of the alpha channel of RLE tiles (OpenImageIO's 16-bit bug).
    pub swap_alpha_rle: bool,
}

impl TileCodec {
    /// The codec of the image `f`, and which of its planes `options` want decoded: colour
    /// (when the file has any) and depth (when it has it).
    fn plan(f: &Format, swap_alpha_rle: bool, options: &ReadOptions) -> (TileCodec, bool, bool) {
        let codec = TileCodec {
            channels: f.channels.count(),
            bits: f.bits,
            alpha: f.channels.has_alpha(),
            swap_alpha_rle,
        };
        let want_colour = options.colour && f.channels != Channels::None;
        let want_depth = options.depth && f.depth;
        (codec, want_colour, want_depth)
    }
}

/// Expands an RLE tile into its byte planes (file order), with located errors.
pub(crate) fn expand_tile(data: &[u8], tile: &TileChunk, planes: usize) -> crate::Result<Vec<u8>> {
    let mut out = Vec::new();
    expand_tile_into(data, tile, planes, &mut out)?;
    Ok(out)
}

/// [`expand_tile`] into a reused buffer (resized; every byte is overwritten).
fn expand_tile_into(
    data: &[u8],
    tile: &TileChunk,
    planes: usize,
    out: &mut Vec<u8>,
) -> crate::Result<()> {
    let src = &data[tile.data.clone()];
    let plane_len = tile.rect.area();
    out.resize(planes * plane_len, 0);
    let used = rle::decode_planes(src, out, plane_len).map_err(|e| {
        let (expected, found) = e.describe();
        Error::format(
            tile.data_offset() + e.offset() as u64,
            format!("{expected} of tile {}", tile.rect),
            found,
        )
    })?;
    if used != src.len() {
        return Err(Error::format(
            tile.data_offset() + used as u64,
            format!(
                "the end of the {} tile {} after its {planes} RLE planes",
                tile.kind.tag(),
                tile.rect
            ),
            format!("{} more bytes", src.len() - used),
        ));
    }
    Ok(())
}

/// Where a decoded tile's bytes are: expanded planes or the raw chunk data.
enum TileBytes<'a> {
    Planes(&'a [u8]),
    Raw(&'a [u8]),
}

/// Output rows of one kind: colour samples or depth.
enum Target<'o> {
    U8(&'o mut [u8]),
    U16(&'o mut [u16]),
    F32(&'o mut [f32]),
}

struct Span {
    /// Output columns [out_x, out_x + len) take tile columns [tile_x, tile_x + len).
    out_x: usize,
    tile_x: usize,
    len: usize,
    /// Tile row counted from the tile's bottom (plane order).
    tile_row: usize,
}

#[allow(clippy::too_many_arguments)]
fn emit_colour8(
    bytes: &TileBytes,
    tw: usize,
    th: usize,
    nc: usize,
    s: &Span,
    out: &mut [u8],
    lut: Option<&Lut>,
    alpha: bool,
) {
    let out = &mut out[s.out_x * nc..(s.out_x + s.len) * nc];
    let first = s.tile_row * tw + s.tile_x;
    match bytes {
        TileBytes::Planes(planes) => {
            let area = tw * th;
            // Plane k holds channel nc - 1 - k (the file stores channels reversed).
            let plane = |c: usize| &planes[(nc - 1 - c) * area + first..][..s.len];
            match nc {
                4 => {
                    let rgba = plane(0).iter().zip(plane(1)).zip(plane(2)).zip(plane(3));
                    for (o, (((&r, &g), &b), &a)) in out.chunks_exact_mut(4).zip(rgba) {
                        o.copy_from_slice(&[r, g, b, a]);
                    }
                }
                3 => {
                    let rgb = plane(0).iter().zip(plane(1)).zip(plane(2));
                    for (o, ((&r, &g), &b)) in out.chunks_exact_mut(3).zip(rgb) {
                        o.copy_from_slice(&[r, g, b]);
                    }
                }
                1 => out.copy_from_slice(plane(0)),
                _ => {
                    for c in 0..nc {
                        for (o, &v) in out.iter_mut().skip(c).step_by(nc).zip(plane(c)) {
                            *o = v;
                        }
                    }
                }
            }
        }
        TileBytes::Raw(raw) => {
            // Pixel-interleaved with the channels reversed (A B G R).
            let src = &raw[first * nc..(first + s.len) * nc];
            match nc {
                4 => super::pixels::reverse_quads(src, out),
                3 => {
                    for (o, px) in out.chunks_exact_mut(3).zip(src.chunks_exact(3)) {
                        o.copy_from_slice(&[px[2], px[1], px[0]]);
                    }
                }
                1 => out.copy_from_slice(src),
                _ => {
                    for (o, px) in out.chunks_exact_mut(nc).zip(src.chunks_exact(nc)) {
                        for (c, v) in o.iter_mut().enumerate() {
                            *v = px[nc - 1 - c];
                        }
                    }
                }
            }
        }
    }
    if let Some(lut) = lut {
        lut.apply_u8(out, nc, alpha);
    }
}

#[allow(clippy::too_many_arguments)]
fn emit_colour16(
    bytes: &TileBytes,
    tw: usize,
    th: usize,
    nc: usize,
    s: &Span,
    out: &mut [u16],
    lut: Option<&Lut>,
    alpha: bool,
    swap_alpha: Option<usize>,
) {
    let out = &mut out[s.out_x * nc..(s.out_x + s.len) * nc];
    let first = s.tile_row * tw + s.tile_x;
    match bytes {
        TileBytes::Planes(planes) => {
            let area = tw * th;
            for c in 0..nc {
                let mut hi = &planes[(nc - 1 - c) * area + first..][..s.len];
                let mut lo = &planes[(2 * nc - 1 - c) * area + first..][..s.len];
                if swap_alpha == Some(c) {
                    std::mem::swap(&mut hi, &mut lo);
                }
                for (o, (&h, &l)) in out.chunks_exact_mut(nc).zip(hi.iter().zip(lo)) {
                    o[c] = u16::from_be_bytes([h, l]);
                }
            }
        }
        TileBytes::Raw(raw) => {
            let src = &raw[first * nc * 2..(first + s.len) * nc * 2];
            for (o, px) in out.chunks_exact_mut(nc).zip(src.chunks_exact(nc * 2)) {
                for (c, v) in o.iter_mut().enumerate() {
                    let i = (nc - 1 - c) * 2;
                    *v = u16::from_be_bytes([px[i], px[i + 1]]);
                }
            }
        }
    }
    if let Some(lut) = lut {
        lut.apply_u16(out, nc, alpha);
    }
}

fn emit_depth(bytes: &TileBytes, tw: usize, th: usize, s: &Span, out: &mut [f32]) {
    let out = &mut out[s.out_x..s.out_x + s.len];
    let first = s.tile_row * tw + s.tile_x;
    match bytes {
        TileBytes::Planes(planes) => {
            let area = tw * th;
            let p = |k: usize| &planes[k * area + first..][..s.len];
            let bytes = p(0).iter().zip(p(1)).zip(p(2)).zip(p(3));
            for (o, (((&a, &b), &c), &d)) in out.iter_mut().zip(bytes) {
                *o = f32::from_be_bytes([a, b, c, d]);
            }
        }
        TileBytes::Raw(raw) => {
            let src = &raw[first * 4..(first + s.len) * 4];
            for (o, b) in out.iter_mut().zip(src.chunks_exact(4)) {
                *o = f32::from_be_bytes([b[0], b[1], b[2], b[3]]);
            }
        }
    }
}

/// Decodes the tiles of `kind` that meet `region` into `target` (the region's rows, top
/// down, `row_len` elements each).
#[allow(clippy::too_many_arguments)]
fn decode_kind(
    data: &[u8],
    structure: &Structure,
    kind: TileKind,
    region: Region,
    codec: TileCodec,
    lut: Option<&Lut>,
    target: Target<'_>,
    parallel: bool,
) -> crate::Result<()> {
    let f = &structure.format;
    let h = f.height;
    // File rows covered by the region (inclusive), bottom-up.
    let region_top_file = h - 1 - region.y;
    let region_bottom_file = h - region.y - region.height;
    let rx0 = region.x;
    let rx1 = region.x + region.width - 1;
    let mut tiles: Vec<&TileChunk> = structure
        .tiles(kind)
        .iter()
        .filter(|t| {
            u32::from(t.rect.x1) <= rx1
                && u32::from(t.rect.x2) >= rx0
                && u32::from(t.rect.y1) <= region_top_file
                && u32::from(t.rect.y2) >= region_bottom_file
        })
        .collect();
    // Top of the picture first, so that batches follow the output rows.
    tiles.sort_by_key(|t| (std::cmp::Reverse(t.rect.y2), t.rect.x1));
    let planes = match kind {
        TileKind::Colour => codec.channels * codec.bits.bytes(),
        TileKind::Depth => 4,
    };
    let per_pixel = match kind {
        TileKind::Colour => codec.channels,
        TileKind::Depth => 1,
    };
    let row_len = region.width as usize * per_pixel;
    let budget = (region.width as usize * 64).max(1);
    let mut target = target;
    let mut scratch: Vec<Vec<u8>> = Vec::new();
    let mut start = 0;
    while start < tiles.len() {
        let mut end = start;
        let mut area = 0usize;
        while end < tiles.len() && (end == start || area + tiles[end].rect.area() <= budget) {
            area += tiles[end].rect.area();
            end += 1;
        }
        let batch = &tiles[start..end];
        start = end;
        // Scratch planes are reused from batch to batch (no zeroing, no reallocation).
        if scratch.len() < batch.len() {
            scratch.resize_with(batch.len(), Vec::new);
        }
        let expand = |(t, buf): (&&TileChunk, &mut Vec<u8>)| -> crate::Result<()> {
            match t.encoding {
                Encoding::Raw => Ok(()),
                Encoding::Rle => expand_tile_into(data, t, planes, buf),
            }
        };
        let bufs = &mut scratch[..batch.len()];
        if parallel {
            batch
                .par_iter()
                .zip(bufs.par_iter_mut())
                .try_for_each(expand)?;
        } else {
            batch.iter().zip(bufs.iter_mut()).try_for_each(expand)?;
        }
        let decoded: Vec<TileBytes> = batch
            .iter()
            .zip(scratch.iter())
            .map(|(t, buf)| match t.encoding {
                Encoding::Raw => TileBytes::Raw(&data[t.data.clone()]),
                Encoding::Rle => TileBytes::Planes(&buf[..]),
            })
            .collect();
        // Output rows (region-relative, top-down) this batch touches.
        let top = batch
            .iter()
            .map(|t| h - 1 - u32::from(t.rect.y2).min(region_top_file))
            .min()
            .unwrap_or(region.y);
        let bottom = batch
            .iter()
            .map(|t| h - 1 - u32::from(t.rect.y1).max(region_bottom_file))
            .max()
            .unwrap_or(region.y);
        let (r0, r1) = ((top - region.y) as usize, (bottom - region.y) as usize + 1);
        let fill = |(i, row): (usize, RowMut<'_>)| {
            let image_row = region.y + (r0 + i) as u32;
            let file_row = h - 1 - image_row;
            let mut row = row;
            for (t, bytes) in batch.iter().zip(&decoded) {
                let r = t.rect;
                if file_row < u32::from(r.y1) || file_row > u32::from(r.y2) {
                    continue;
                }
                let x0 = u32::from(r.x1).max(rx0);
                let x1 = u32::from(r.x2).min(rx1);
                let span = Span {
                    out_x: (x0 - rx0) as usize,
                    tile_x: (x0 - u32::from(r.x1)) as usize,
                    len: (x1 - x0 + 1) as usize,
                    tile_row: (file_row - u32::from(r.y1)) as usize,
                };
                let (tw, th) = (r.width(), r.height());
                match &mut row {
                    RowMut::U8(o) => {
                        emit_colour8(bytes, tw, th, codec.channels, &span, o, lut, codec.alpha)
                    }
                    RowMut::U16(o) => {
                        let swap = (codec.swap_alpha_rle && matches!(bytes, TileBytes::Planes(_)))
                            .then(|| codec.channels - 1);
                        emit_colour16(
                            bytes,
                            tw,
                            th,
                            codec.channels,
                            &span,
                            o,
                            lut,
                            codec.alpha,
                            swap,
                        )
                    }
                    RowMut::F32(o) => emit_depth(bytes, tw, th, &span, o),
                }
            }
        };
        macro_rules! fill_rows {
            ($out:expr, $variant:ident) => {{
                let rows = &mut $out[r0 * row_len..r1 * row_len];
                for_each_row(rows, row_len, parallel, |i, r| {
                    fill((i, RowMut::$variant(r)))
                });
            }};
        }
        match &mut target {
            Target::U8(out) => fill_rows!(out, U8),
            Target::U16(out) => fill_rows!(out, U16),
            Target::F32(out) => fill_rows!(out, F32),
        }
    }
    Ok(())
}

/// Runs `fill(i, row)` over the rows of `rows` (`row_len` elements each), in parallel or not.
fn for_each_row<T: Send>(
    rows: &mut [T],
    row_len: usize,
    parallel: bool,
    fill: impl Fn(usize, &mut [T]) + Sync + Send,
) {
    if parallel {
        rows.par_chunks_mut(row_len)
            .enumerate()
            .for_each(|(i, r)| fill(i, r));
    } else {
        rows.chunks_mut(row_len)
            .enumerate()
            .for_each(|(i, r)| fill(i, r));
    }
}

enum RowMut<'o> {
    U8(&'o mut [u8]),
    U16(&'o mut [u16]),
    F32(&'o mut [f32]),
}

/// Decodes a region of an image whose structure is known.
pub fn decode(
    data: &[u8],
    structure: &Structure,
    swap_alpha_rle: bool,
    options: &ReadOptions,
) -> crate::Result<Image> {
    let f: &Format = &structure.format;
    options.validate(f.width, f.height)?;
    let region = options
        .region
        .unwrap_or(Region::new(0, 0, f.width, f.height));
    if let Some(lut) = &options.lut {
        lut.check(f.bits, f.channels)?;
    }
    let parallel = options.threads != Some(1);
    let n = region.width as usize * region.height as usize;
    let (codec, want_colour, want_depth) = TileCodec::plan(f, swap_alpha_rle, options);
    let image = with_threads(options.threads, || -> crate::Result<Image> {
        let pixels = if want_colour {
            let len = n * codec.channels;
            let lut = options.lut.as_ref();
            Some(match f.bits {
                Bits::Eight => {
                    let mut v = vec![0u8; len];
                    decode_kind(
                        data,
                        structure,
                        TileKind::Colour,
                        region,
                        codec,
                        lut,
                        Target::U8(&mut v),
                        parallel,
                    )?;
                    Samples::U8(v)
                }
                Bits::Sixteen => {
                    let mut v = vec![0u16; len];
                    decode_kind(
                        data,
                        structure,
                        TileKind::Colour,
                        region,
                        codec,
                        lut,
                        Target::U16(&mut v),
                        parallel,
                    )?;
                    Samples::U16(v)
                }
            })
        } else {
            None
        };
        let depth = if want_depth {
            let mut v = vec![0f32; n];
            decode_kind(
                data,
                structure,
                TileKind::Depth,
                region,
                codec,
                None,
                Target::F32(&mut v),
                parallel,
            )?;
            Some(v)
        } else {
            None
        };
        Ok(Image {
            width: region.width,
            height: region.height,
            channels: if pixels.is_some() {
                f.channels
            } else {
                Channels::None
            },
            pixels,
            depth,
        })
    })??;
    if image.pixels.is_none() && image.depth.is_none() {
        return Err(Error::Invalid(
            "nothing to decode: the options exclude every channel the file has".into(),
        ));
    }
    options.zoom.apply(image)
}

/// The tiles of one kind still to come and those being read, for [`RowStream`].
struct Streamed<'a> {
    kind: TileKind,
    planes: usize,
    /// Tiles not expanded yet, in the order of their top rows (top-down).
    waiting: Vec<&'a TileChunk>,
    next: usize,
    /// Expanded tiles that still hold rows to give (RLE planes; empty for raw tiles).
    active: Vec<(&'a TileChunk, Vec<u8>)>,
    /// Tiles expanded so far (each once).
    expanded: usize,
}

impl<'a> Streamed<'a> {
    fn new(structure: &'a Structure, kind: TileKind, codec: TileCodec) -> Streamed<'a> {
        let mut waiting: Vec<&TileChunk> = structure.tiles(kind).iter().collect();
        waiting.sort_by_key(|t| (std::cmp::Reverse(t.rect.y2), t.rect.x1));
        let planes = match kind {
            TileKind::Colour => codec.channels * codec.bits.bytes(),
            TileKind::Depth => 4,
        };
        Streamed {
            kind,
            planes,
            waiting,
            next: 0,
            active: Vec::new(),
            expanded: 0,
        }
    }

    /// Expands every tile whose top row is above `end` (top-down, exclusive), keeping
    /// the tiles held at once within `budget` pixels (0: no limit).
    fn activate(
        &mut self,
        data: &[u8],
        height: u32,
        end: u32,
        budget: u64,
        parallel: bool,
    ) -> crate::Result<()> {
        let start = self.next;
        while self.next < self.waiting.len() && self.waiting[self.next].rect.top_row(height) < end {
            self.next += 1;
        }
        let new = &self.waiting[start..self.next];
        if new.is_empty() {
            return Ok(());
        }
        let held: u64 = self
            .active
            .iter()
            .map(|(t, _)| t.rect.area() as u64)
            .chain(new.iter().map(|t| t.rect.area() as u64))
            .sum();
        if budget > 0 && held > budget {
            return Err(Error::Invalid(format!(
                "decoding the {} tiles that cross row {} holds {held} pixels at once, beyond the pixel budget of {budget} (max_pixels)",
                self.kind.tag(),
                end.saturating_sub(1)
            )));
        }
        let planes = self.planes;
        let expand = |t: &&'a TileChunk| -> crate::Result<(&'a TileChunk, Vec<u8>)> {
            let mut buf = Vec::new();
            if t.encoding == Encoding::Rle {
                expand_tile_into(data, t, planes, &mut buf)?;
            }
            Ok((*t, buf))
        };
        let expanded: crate::Result<Vec<_>> = if parallel && new.len() > 1 {
            new.par_iter().map(expand).collect()
        } else {
            new.iter().map(expand).collect()
        };
        self.active.extend(expanded?);
        self.expanded += new.len();
        Ok(())
    }

    /// Fills top-down rows `y0..y0 + rows.len() / row_len` of the full width from the
    /// active tiles.
    // The arguments are the per-band call's inputs, each used once; a struct for one
    // private call site would only rename them.
    #[allow(clippy::too_many_arguments)]
    fn fill(
        &self,
        data: &[u8],
        height: u32,
        y0: u32,
        codec: TileCodec,
        target: Target<'_>,
        row_len: usize,
        parallel: bool,
    ) {
        let fill = |(i, row): (usize, RowMut<'_>)| {
            let file_row = height - 1 - (y0 + i as u32);
            let mut row = row;
            for (t, buf) in &self.active {
                let r = t.rect;
                if file_row < u32::from(r.y1) || file_row > u32::from(r.y2) {
                    continue;
                }
                let bytes = match t.encoding {
                    Encoding::Raw => TileBytes::Raw(&data[t.data.clone()]),
                    Encoding::Rle => TileBytes::Planes(&buf[..]),
                };
                let span = Span {
                    out_x: usize::from(r.x1),
                    tile_x: 0,
                    len: r.width(),
                    tile_row: (file_row - u32::from(r.y1)) as usize,
                };
                let (tw, th) = (r.width(), r.height());
                let nc = codec.channels;
                match &mut row {
                    RowMut::U8(o) => emit_colour8(&bytes, tw, th, nc, &span, o, None, codec.alpha),
                    RowMut::U16(o) => {
                        let swap = (codec.swap_alpha_rle && matches!(bytes, TileBytes::Planes(_)))
                            .then(|| nc - 1);
                        emit_colour16(&bytes, tw, th, nc, &span, o, None, codec.alpha, swap)
                    }
                    RowMut::F32(o) => emit_depth(&bytes, tw, th, &span, o),
                }
            }
        };
        macro_rules! fill_rows {
            ($out:expr, $variant:ident) => {{
                for_each_row($out, row_len, parallel, |i, r| {
                    fill((i, RowMut::$variant(r)))
                });
            }};
        }
        match target {
            Target::U8(out) => fill_rows!(out, U8),
            Target::U16(out) => fill_rows!(out, U16),
            Target::F32(out) => fill_rows!(out, F32),
        }
    }

    /// Drops the tiles whose last row is above `end` (top-down, exclusive).
    fn retire(&mut self, height: u32, end: u32) {
        self.active
            .retain(|(t, _)| height - 1 - u32::from(t.rect.y1) >= end);
    }
}

/// Full-width rows of a whole image, top down, decoded tile by tile: each tile is expanded
/// once, when the first of its rows is asked for, and dropped after its last row. Memory:
/// the tiles that cross the rows asked for (one row of tiles in the usual grid), never
/// more than the pixel budget, plus the rows handed out. No zoom, no lookup tables.
pub struct RowStream<'a> {
    data: &'a [u8],
    width: u32,
    height: u32,
    channels: Channels,
    bits: Bits,
    codec: TileCodec,
    colour: Option<Streamed<'a>>,
    depth: Option<Streamed<'a>>,
    next: u32,
    budget: u64,
    parallel: bool,
    source: String,
}

impl<'a> RowStream<'a> {
    /// Rows of colour (when `colour` and the file has it) and depth (when `depth` and the
    /// file has it); at most `max_pixels` pixels of tiles held at once (0: no limit).
    pub(crate) fn new(
        data: &'a [u8],
        structure: &'a Structure,
        swap_alpha_rle: bool,
        options: &ReadOptions,
        source: &str,
    ) -> crate::Result<RowStream<'a>> {
        check_threads(options.threads)?;
        let f = &structure.format;
        let (codec, want_colour, want_depth) = TileCodec::plan(f, swap_alpha_rle, options);
        if !want_colour && !want_depth {
            return Err(Error::Invalid(
                "nothing to decode: the options exclude every channel the file has".into(),
            ));
        }
        Ok(RowStream {
            data,
            width: f.width,
            height: f.height,
            channels: if want_colour {
                f.channels
            } else {
                Channels::None
            },
            bits: f.bits,
            codec,
            colour: want_colour.then(|| Streamed::new(structure, TileKind::Colour, codec)),
            depth: want_depth.then(|| Streamed::new(structure, TileKind::Depth, codec)),
            next: 0,
            budget: options.max_pixels,
            parallel: options.threads != Some(1),
            source: source.to_string(),
        })
    }

    /// The top-down row the next call starts at.
    pub fn position(&self) -> u32 {
        self.next
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colour layout of the rows ([`Channels::None`] when colour is not decoded).
    pub fn channels(&self) -> Channels {
        self.channels
    }

    /// True when the rows carry depth.
    pub fn has_depth(&self) -> bool {
        self.depth.is_some()
    }

    fn kinds(&self) -> impl Iterator<Item = &Streamed<'a>> {
        self.colour.iter().chain(&self.depth)
    }

    /// Pixels of the tiles held decoded now (what the stream costs beyond its rows).
    pub fn held_pixels(&self) -> u64 {
        self.kinds()
            .flat_map(|s| &s.active)
            .map(|(t, _)| t.rect.area() as u64)
            .sum()
    }

    /// Tiles decoded so far; each tile is decoded once.
    pub fn tiles_decoded(&self) -> usize {
        self.kinds().map(|s| s.expanded).sum()
    }

    /// The next `count` rows (fewer at the bottom; an error past it) as an image of the
    /// full width.
    pub fn next_rows(&mut self, count: u32) -> crate::Result<Image> {
        let y0 = self.next;
        let count = count.min(self.height - y0);
        if count == 0 {
            return Err(Error::Invalid(format!(
                "no rows left: the image has {} rows",
                self.height
            )));
        }
        let end = y0 + count;
        let (data, height, budget, parallel) = (self.data, self.height, self.budget, self.parallel);
        let n = self.width as usize * count as usize;
        let codec = self.codec;
        let pixels = match &mut self.colour {
            Some(s) => {
                s.activate(data, height, end, budget, parallel)?;
                let row_len = self.width as usize * codec.channels;
                let samples = match self.bits {
                    Bits::Eight => {
                        let mut v = vec![0u8; n * codec.channels];
                        s.fill(
                            data,
                            height,
                            y0,
                            codec,
                            Target::U8(&mut v),
                            row_len,
                            parallel,
                        );
                        Samples::U8(v)
                    }
                    Bits::Sixteen => {
                        let mut v = vec![0u16; n * codec.channels];
                        s.fill(
                            data,
                            height,
                            y0,
                            codec,
                            Target::U16(&mut v),
                            row_len,
                            parallel,
                        );
                        Samples::U16(v)
                    }
                };
                s.retire(height, end);
                Some(samples)
            }
            None => None,
        };
        let depth = match &mut self.depth {
            Some(s) => {
                s.activate(data, height, end, budget, parallel)?;
                let mut v = vec![0f32; n];
                let row_len = self.width as usize;
                s.fill(
                    data,
                    height,
                    y0,
                    codec,
                    Target::F32(&mut v),
                    row_len,
                    parallel,
                );
                s.retire(height, end);
                Some(v)
            }
            None => None,
        };
        self.next = end;
        // A file that shrank under its memory map decoded zeros: an error.
        crate::io::check_bytes(data, &self.source)?;
        Ok(Image {
            width: self.width,
            height: count,
            channels: self.channels,
            pixels,
            depth,
        })
    }
}
