//! Block headers in the two widths Maya uses, and the special "unknown size" values.

use super::tag::Tag;

/// The size will be back-patched once the block is written (flib `FL_szFile`).
pub const SZ_FILE: u32 = 0x8000_0001;
/// The size will never be written: the block ends with a marker (flib `FL_szFifo`).
pub const SZ_FIFO: u32 = 0x8000_0002;
/// Marker size of `EOVC` (and of old-style `GEND`) (flib `FL_szUnknown`).
pub const SZ_UNKNOWN: u32 = 0x8000_0000;

/// Header width of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Width {
    /// `tag, u32 size` — images, nCache, .mb up to Maya 2013, classic IFF.
    #[serde(rename = "32")]
    Bits32,
    /// `tag, 4 ignored bytes, u64 size` — .mb since Maya 2014 and 64-bit nCache.
    #[serde(rename = "64")]
    Bits64,
}

impl Width {
    pub fn header_len(self) -> usize {
        match self {
            Width::Bits32 => 8,
            Width::Bits64 => 16,
        }
    }

    /// Bytes of a size field alone (used after `GEND 0` for the compatibility word).
    pub fn size_len(self) -> usize {
        match self {
            Width::Bits32 => 4,
            Width::Bits64 => 8,
        }
    }

    pub fn bits(self) -> u32 {
        match self {
            Width::Bits32 => 32,
            Width::Bits64 => 64,
        }
    }
}

/// A size field as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SizeField {
    Known(u64),
    /// `szFile`: never back-patched.
    File,
    /// `szFifo`: ends with a marker.
    Fifo,
    /// `szUnknown`.
    Unknown,
}

impl SizeField {
    /// Interprets a raw size. In 64-bit files a value that also fits the space left is a
    /// real size (a 2 GiB chunk is possible there); otherwise the flib special values are
    /// recognised in their 32-bit form, sign-extended, or with the top bit of 64.
    pub fn classify(raw: u64, room: u64, width: Width) -> SizeField {
        let special = match width {
            Width::Bits32 => Some(raw),
            Width::Bits64 if raw <= room => None,
            Width::Bits64 => match raw {
                0x8000_0000..=0x8000_0002 => Some(raw),
                0xffff_ffff_8000_0000..=0xffff_ffff_8000_0002 => Some(raw & 0xffff_ffff),
                0x8000_0000_0000_0000..=0x8000_0000_0000_0002 => Some(0x8000_0000 | (raw & 0xff)),
                _ => None,
            },
        };
        match special.map(|s| s as u32) {
            Some(SZ_FILE) => SizeField::File,
            Some(SZ_FIFO) => SizeField::Fifo,
            Some(SZ_UNKNOWN) => SizeField::Unknown,
            _ => SizeField::Known(raw),
        }
    }

    pub fn known(self) -> Option<u64> {
        match self {
            SizeField::Known(n) => Some(n),
            _ => None,
        }
    }

    /// The raw value a writer puts in the header. In 64-bit files the special values get
    /// the top bit of the 64-bit field so that no real size can be mistaken for them.
    pub fn raw(self, width: Width) -> u64 {
        let special = |v: u32| match width {
            Width::Bits32 => u64::from(v),
            Width::Bits64 => (1 << 63) | u64::from(v & 0xff),
        };
        match self {
            SizeField::Known(n) => n,
            SizeField::File => special(SZ_FILE),
            SizeField::Fifo => special(SZ_FIFO),
            SizeField::Unknown => special(SZ_UNKNOWN),
        }
    }

    /// True for the raw forms of `szUnknown` (end markers), whatever the room.
    pub fn is_unknown_marker(raw: u64) -> bool {
        matches!(
            raw,
            0x8000_0000 | 0xffff_ffff_8000_0000 | 0x8000_0000_0000_0000
        )
    }
}

impl serde::Serialize for SizeField {
    /// Known sizes as numbers, special values by their flib names.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            SizeField::Known(n) => s.serialize_u64(*n),
            SizeField::File => s.serialize_str("szFile"),
            SizeField::Fifo => s.serialize_str("szFifo"),
            SizeField::Unknown => s.serialize_str("szUnknown"),
        }
    }
}

/// One block header as read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawHeader {
    pub tag: Tag,
    /// Bytes 4..8 of a 64-bit header (often garbage in Maya's files); zero in 32-bit.
    pub reserved: [u8; 4],
    pub raw_size: u64,
}

impl RawHeader {
    /// Reads a header at `pos`, if the bytes are there.
    pub fn read(data: &[u8], pos: usize, width: Width) -> Option<RawHeader> {
        let h = data.get(pos..pos.checked_add(width.header_len())?)?;
        let tag = Tag([h[0], h[1], h[2], h[3]]);
        Some(match width {
            Width::Bits32 => RawHeader {
                tag,
                reserved: [0; 4],
                raw_size: u64::from(u32::from_be_bytes([h[4], h[5], h[6], h[7]])),
            },
            Width::Bits64 => RawHeader {
                tag,
                reserved: [h[4], h[5], h[6], h[7]],
                raw_size: u64::from_be_bytes([
                    h[8], h[9], h[10], h[11], h[12], h[13], h[14], h[15],
                ]),
            },
        })
    }

    /// Encodes a header.
    pub fn encode(tag: Tag, reserved: [u8; 4], size: u64, width: Width, out: &mut Vec<u8>) {
        out.extend_from_slice(&tag.0);
        match width {
            Width::Bits32 => out.extend_from_slice(&(size as u32).to_be_bytes()),
            Width::Bits64 => {
                out.extend_from_slice(&reserved);
                out.extend_from_slice(&size.to_be_bytes());
            }
        }
    }
}

/// Works out the header width from the first block. A group is 32-bit when bytes 8..12
/// hold a valid tag (its type); in a 64-bit header those bytes are the high half of the
/// size, which is never printable, and the type sits at 16..20. Without either, 8-aligned
/// groups (`FOR8`, Maya's 64-bit files) are taken as 64-bit and everything else as 32-bit.
/// Needs only the first 20 bytes, so it works on streams.
pub fn detect_width(data: &[u8]) -> Width {
    let Some(tag) = Tag::from_slice(data) else {
        return Width::Bits32;
    };
    let Some(align) = tag.group_alignment() else {
        return Width::Bits32;
    };
    let valid_at = |at: usize| {
        data.get(at..at + 4)
            .and_then(Tag::from_slice)
            .is_some_and(|t| t.is_valid())
    };
    if valid_at(8) {
        Width::Bits32
    } else if valid_at(16) || align == 8 {
        Width::Bits64
    } else {
        Width::Bits32
    }
}

/// Rounds `n` up to a multiple of `align` (1, 2, 4 or 8); `None` on overflow.
pub fn round_up(n: u64, align: u8) -> Option<u64> {
    let a = u64::from(align.max(1));
    n.checked_add(a - 1).map(|v| v / a * a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn width_detection() {
        let mut mb = b"FOR8\x4f\x7f\0\0".to_vec();
        mb.extend_from_slice(&8u64.to_be_bytes());
        mb.extend_from_slice(b"Maya\0\0\0\0");
        assert_eq!(detect_width(&mb), Width::Bits64);
        let mut classic = b"FOR8".to_vec();
        classic.extend_from_slice(&4u32.to_be_bytes());
        classic.extend_from_slice(b"TEST");
        assert_eq!(detect_width(&classic), Width::Bits32);
        assert_eq!(detect_width(b"FOR4\0\0\0\x04CIMG"), Width::Bits32);
    }

    #[test]
    fn special_sizes() {
        assert_eq!(
            SizeField::classify(0x8000_0002, 10, Width::Bits32),
            SizeField::Fifo
        );
        assert_eq!(
            SizeField::classify(0x8000_0001, 10, Width::Bits64),
            SizeField::File
        );
        assert_eq!(
            SizeField::classify(0x8000_0001, 1 << 40, Width::Bits64),
            SizeField::Known(0x8000_0001)
        );
        assert_eq!(
            SizeField::classify(0xffff_ffff_8000_0002, 10, Width::Bits64),
            SizeField::Fifo
        );
        assert_eq!(round_up(5, 4), Some(8));
        assert_eq!(round_up(u64::MAX, 8), None);
    }
}
