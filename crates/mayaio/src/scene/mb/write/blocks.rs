//! The IFF blocks of a written `.mb`: groups opened and closed around chunks, every size
//! back-patched when its group closes. Chunks are encoded by [`crate::binary::edit`]'s
//! [`encode_chunk`] (the one chunk encoder of the `.mb` side), padded to the file's
//! alignment; a 64-bit group is its 16-byte header, its 4-byte type and its children
//! with no padding after it (its size is 4 mod 8), as Maya writes them.

use crate::iff::header::RawHeader;
use crate::iff::{Tag, Width};

use crate::binary::edit::{attr_data, encode_chunk};

/// A growing `.mb` file.
pub struct Blocks {
    out: Vec<u8>,
    width: Width,
    /// Offsets of the open groups' headers.
    open: Vec<usize>,
}

impl Blocks {
    pub fn new(width: Width) -> Blocks {
        Blocks {
            out: Vec::with_capacity(1 << 16),
            width,
            open: Vec::new(),
        }
    }

    fn align(&self) -> u8 {
        match self.width {
            Width::Bits32 => 4,
            Width::Bits64 => 8,
        }
    }

    /// Opens a group (`FOR8`/`LIS8` in 64-bit files, `FOR4`/`LIS4` in 32-bit ones) of
    /// type `kind`.
    pub fn open(&mut self, list: bool, kind: Tag) {
        let tag = match (self.width, list) {
            (Width::Bits64, false) => Tag::new(b"FOR8"),
            (Width::Bits64, true) => Tag::new(b"LIS8"),
            (Width::Bits32, false) => Tag::new(b"FOR4"),
            (Width::Bits32, true) => Tag::new(b"LIS4"),
        };
        self.open.push(self.out.len());
        RawHeader::encode(tag, [0; 4], 0, self.width, &mut self.out);
        self.out.extend_from_slice(&kind.0);
    }

    /// Closes the innermost group, writing its size.
    pub fn close(&mut self) {
        let Some(at) = self.open.pop() else { return };
        let (size_at, header) = match self.width {
            Width::Bits32 => (at + 4, 8),
            Width::Bits64 => (at + 8, 16),
        };
        if self.width == Width::Bits32 {
            // 32-bit groups are padded to their parent's alignment (4).
            let pad = (4 - (self.out.len() - at) % 4) % 4;
            self.out.resize(self.out.len() + pad, 0);
        }
        let size = (self.out.len() - at - header) as u64;
        match self.width {
            Width::Bits32 => {
                self.out[size_at..size_at + 4].copy_from_slice(&(size as u32).to_be_bytes())
            }
            Width::Bits64 => self.out[size_at..size_at + 8].copy_from_slice(&size.to_be_bytes()),
        }
    }

    /// A data chunk.
    pub fn chunk(&mut self, tag: Tag, data: &[u8]) {
        let c = encode_chunk(tag, data, self.width, self.align());
        self.out.extend_from_slice(&c);
    }

    /// An attribute chunk: plug NUL, flags, payload.
    pub fn attr(&mut self, tag: Tag, plug: &[u8], flags: u8, payload: &[u8]) {
        self.chunk(tag, &attr_data(plug, flags, payload));
    }

    /// The file, every group closed.
    pub fn finish(mut self) -> Vec<u8> {
        while !self.open.is_empty() {
            self.close();
        }
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_and_chunks_have_maya_s_sizes() {
        let mut b = Blocks::new(Width::Bits64);
        b.open(false, Tag::new(b"Maya"));
        b.open(false, Tag::new(b"HEAD"));
        b.chunk(Tag::new(b"VERS"), b"2018");
        b.close();
        let d = b.finish();
        // FOR8 .... size Maya | FOR8 .... size HEAD | VERS .... 4 2018 pad
        assert_eq!(&d[..4], b"FOR8");
        assert_eq!(
            u64::from_be_bytes(d[8..16].try_into().unwrap()),
            4 + 20 + 24
        );
        assert_eq!(&d[16..20], b"Maya");
        assert_eq!(u64::from_be_bytes(d[28..36].try_into().unwrap()), 4 + 24);
        assert_eq!(&d[40..44], b"VERS");
        assert_eq!(d.len(), 16 + 4 + 16 + 4 + 24);
    }
}
