//! Tiles: their rectangles (file coordinates, bottom-up), the layout writers use, and the
//! coverage check that every pixel belongs to exactly one tile of each kind.
//!
//! File coordinates put y = 0 at the bottom row; every API converts to top-down rows.

use std::collections::BTreeMap;
use std::ops::{Bound, Range};

use crate::error::Error;
use crate::iff::Tag;

/// Colour tile chunk tag.
pub const RGBA: Tag = Tag(*b"RGBA");
/// Depth tile chunk tag.
pub const ZBUF: Tag = Tag(*b"ZBUF");

/// What a tile holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TileKind {
    /// An `RGBA` chunk: the colour (and alpha) samples.
    Colour,
    /// A `ZBUF` chunk: 32-bit float depth.
    Depth,
}

impl TileKind {
    pub fn tag(self) -> Tag {
        match self {
            TileKind::Colour => RGBA,
            TileKind::Depth => ZBUF,
        }
    }
}

/// How one tile is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    Raw,
    Rle,
}

/// An inclusive tile rectangle in file coordinates (y = 0 is the bottom row).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Rect {
    pub x1: u16,
    pub y1: u16,
    pub x2: u16,
    pub y2: u16,
}

impl Rect {
    pub fn width(&self) -> usize {
        usize::from(self.x2) - usize::from(self.x1) + 1
    }

    pub fn height(&self) -> usize {
        usize::from(self.y2) - usize::from(self.y1) + 1
    }

    pub fn area(&self) -> usize {
        self.width() * self.height()
    }

    /// The top row of the tile in top-down image rows.
    pub fn top_row(&self, image_height: u32) -> u32 {
        image_height - 1 - u32::from(self.y2)
    }

    /// `(x, y, width, height)` with y counted top-down.
    pub fn top_down(&self, image_height: u32) -> (u32, u32, u32, u32) {
        (
            u32::from(self.x1),
            self.top_row(image_height),
            self.width() as u32,
            self.height() as u32,
        )
    }

    pub fn encode(&self) -> [u8; 8] {
        let mut out = [0u8; 8];
        for (i, v) in [self.x1, self.y1, self.x2, self.y2].iter().enumerate() {
            out[i * 2..i * 2 + 2].copy_from_slice(&v.to_be_bytes());
        }
        out
    }

    fn overlaps_x(&self, other: &Rect) -> bool {
        self.x1 <= other.x2 && other.x1 <= self.x2
    }
}

impl std::fmt::Display for Rect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({},{})-({},{})", self.x1, self.y1, self.x2, self.y2)
    }
}

/// One tile chunk of a file.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct TileChunk {
    pub kind: TileKind,
    pub rect: Rect,
    /// Offset of the chunk header in the file.
    pub offset: u64,
    /// The encoded samples (after the 8 coordinate bytes), as a byte range of the file.
    #[serde(skip)]
    pub data: Range<usize>,
    pub encoding: Encoding,
}

impl TileChunk {
    /// File offset of the encoded samples.
    pub fn data_offset(&self) -> u64 {
        self.data.start as u64
    }
}

/// The tiles writers produce: `tile`-square tiles from (0,0), the bottom row of tiles
/// first, left to right, partial tiles at the right and top (Maya's and OpenImageIO's
/// layout and order).
pub fn grid(width: u32, height: u32, tile: u32) -> Vec<Rect> {
    let tile = tile.max(1);
    let mut out = Vec::new();
    let mut y = 0;
    while y < height {
        let mut x = 0;
        while x < width {
            out.push(Rect {
                x1: x as u16,
                y1: y as u16,
                x2: ((x + tile).min(width) - 1) as u16,
                y2: ((y + tile).min(height) - 1) as u16,
            });
            x += tile;
        }
        y += tile;
    }
    out
}

/// Number of tiles [`grid`] makes.
pub fn grid_count(width: u32, height: u32, tile: u32) -> u64 {
    let tile = u64::from(tile.max(1));
    u64::from(width).div_ceil(tile) * u64::from(height).div_ceil(tile)
}

/// Checks that `tiles` (all of one kind, all inside the image) cover every pixel of a
/// `width` x `height` image exactly once. `group_offset` locates "missing" errors.
///
/// A sweep over rows keeps the tiles that cross the current row in a map ordered by x;
/// a new tile overlaps another exactly when it overlaps a neighbour there. Equal areas
/// and no overlap mean full coverage, so no per-pixel bitmap is ever allocated.
pub fn check_coverage(
    tiles: &[TileChunk],
    kind: TileKind,
    width: u32,
    height: u32,
    group_offset: u64,
) -> crate::Result<()> {
    // (row, is_insert, index): removals (past a tile's top) sort before insertions.
    let mut events: Vec<(u32, bool, usize)> = Vec::with_capacity(tiles.len() * 2);
    for (i, t) in tiles.iter().enumerate() {
        events.push((u32::from(t.rect.y1), true, i));
        events.push((u32::from(t.rect.y2) + 1, false, i));
    }
    events.sort_unstable();
    let mut active: BTreeMap<u16, usize> = BTreeMap::new();
    for &(_, insert, i) in &events {
        let r = tiles[i].rect;
        if !insert {
            active.remove(&r.x1);
            continue;
        }
        let before = active.range(..=r.x1).next_back().map(|(_, &j)| j);
        let after = active
            .range((Bound::Excluded(r.x1), Bound::Unbounded))
            .next()
            .map(|(_, &j)| j);
        for j in [before, after].into_iter().flatten() {
            if tiles[j].rect.overlaps_x(&r) {
                let other = &tiles[j];
                return Err(Error::format(
                    tiles[i].offset,
                    format!("{} tiles that do not overlap", kind.tag()),
                    format!(
                        "tile {} overlapping tile {} (chunk at byte {})",
                        r, other.rect, other.offset
                    ),
                ));
            }
        }
        active.insert(r.x1, i);
    }
    let covered: u64 = tiles.iter().map(|t| t.rect.area() as u64).sum();
    let total = u64::from(width) * u64::from(height);
    if covered != total {
        let missing = first_uncovered(tiles, width, height)
            .map(|(x, y)| format!("; pixel ({x},{y}) (top-down) has no tile"))
            .unwrap_or_default();
        return Err(Error::format(
            group_offset,
            format!("{} tiles covering all {width}x{height} pixels", kind.tag()),
            format!(
                "{} tiles covering {covered} of {total} pixels{missing}",
                tiles.len()
            ),
        ));
    }
    Ok(())
}

/// The first pixel no tile covers, searched within a fixed budget (the caller already
/// knows coverage is incomplete; the pixel only improves the message).
fn first_uncovered(tiles: &[TileChunk], width: u32, height: u32) -> Option<(u32, u32)> {
    let mut rows: Vec<u32> = tiles
        .iter()
        .flat_map(|t| [u32::from(t.rect.y1), u32::from(t.rect.y2) + 1])
        .chain([0])
        .filter(|&y| y < height)
        .collect();
    rows.sort_unstable();
    rows.dedup();
    let mut budget: usize = 4_000_000;
    for y in rows {
        let mut spans: Vec<(u32, u32)> = Vec::new();
        for t in tiles {
            budget = budget.checked_sub(1)?;
            if u32::from(t.rect.y1) <= y && y <= u32::from(t.rect.y2) {
                spans.push((u32::from(t.rect.x1), u32::from(t.rect.x2)));
            }
        }
        spans.sort_unstable();
        let mut next = 0u32;
        for (a, b) in spans {
            if a > next {
                break;
            }
            next = next.max(b + 1);
        }
        if next < width {
            return Some((next, height - 1 - y));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chunk(x1: u16, y1: u16, x2: u16, y2: u16, offset: u64) -> TileChunk {
        TileChunk {
            kind: TileKind::Colour,
            rect: Rect { x1, y1, x2, y2 },
            offset,
            data: 0..0,
            encoding: Encoding::Raw,
        }
    }

    fn from_grid(w: u32, h: u32) -> Vec<TileChunk> {
        grid(w, h, 64)
            .into_iter()
            .enumerate()
            .map(|(i, r)| chunk(r.x1, r.y1, r.x2, r.y2, i as u64))
            .collect()
    }

    #[test]
    fn grid_matches_maya_order() {
        let g = grid(131, 131, 64);
        assert_eq!(g.len(), 9);
        assert_eq!(
            g[1],
            Rect {
                x1: 64,
                y1: 0,
                x2: 127,
                y2: 63
            }
        );
        assert_eq!(
            g[2],
            Rect {
                x1: 128,
                y1: 0,
                x2: 130,
                y2: 63
            }
        );
        assert_eq!(
            g[8],
            Rect {
                x1: 128,
                y1: 128,
                x2: 130,
                y2: 130
            }
        );
        assert_eq!(grid_count(131, 131, 64), 9);
        assert_eq!(g[8].top_down(131), (128, 0, 3, 3));
        for (w, h) in [(1, 1), (63, 64), (65, 130), (640, 480)] {
            check_coverage(&from_grid(w, h), TileKind::Colour, w, h, 0).unwrap();
        }
    }

    #[test]
    fn finds_overlaps_and_gaps() {
        let mut t = from_grid(130, 65);
        let dup = t[1].clone();
        t.push(TileChunk { offset: 99, ..dup });
        let e = check_coverage(&t, TileKind::Colour, 130, 65, 7).unwrap_err();
        assert_eq!(e.location().unwrap().offset, 99, "{e}");
        assert!(e.to_string().contains("overlapping"), "{e}");

        let mut t = from_grid(130, 65);
        t.remove(4);
        let e = check_coverage(&t, TileKind::Colour, 130, 65, 7).unwrap_err();
        assert_eq!(e.location().unwrap().offset, 7);
        assert!(e.to_string().contains("pixel (64,0)"), "{e}");

        // Overlap that is not a duplicate, across rows.
        let t = vec![chunk(0, 0, 3, 3, 1), chunk(2, 2, 5, 5, 2)];
        assert!(check_coverage(&t, TileKind::Colour, 6, 6, 0).is_err());
        // One tile for a huge image: fails on area without allocating per pixel.
        let t = vec![chunk(0, 0, 63, 63, 1)];
        let e = check_coverage(&t, TileKind::Depth, 65535, 65535, 3).unwrap_err();
        assert!(e.to_string().contains("ZBUF"), "{e}");
    }
}
