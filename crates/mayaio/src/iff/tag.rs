//! Four-byte tags, group kinds and alignment.

use std::fmt;

/// A four-byte IFF tag such as `FOR4`, `TBHD` or `CIMG`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Tag(pub [u8; 4]);

/// What a group is for (EA IFF 85 and flib): an ordered struct, an unordered collection, an
/// ordered set of forms sharing properties, or those shared properties.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum GroupKind {
    Form,
    Cat,
    List,
    Prop,
}

impl GroupKind {
    pub fn name(self) -> &'static str {
        match self {
            GroupKind::Form => "FORM",
            GroupKind::Cat => "CAT",
            GroupKind::List => "LIST",
            GroupKind::Prop => "PROP",
        }
    }
}

impl Tag {
    pub const FORM: Tag = Tag(*b"FORM");
    pub const CAT: Tag = Tag(*b"CAT ");
    pub const LIST: Tag = Tag(*b"LIST");
    pub const PROP: Tag = Tag(*b"PROP");
    pub const FOR4: Tag = Tag(*b"FOR4");
    pub const CAT4: Tag = Tag(*b"CAT4");
    pub const LIS4: Tag = Tag(*b"LIS4");
    pub const PRO4: Tag = Tag(*b"PRO4");
    pub const FOR8: Tag = Tag(*b"FOR8");
    pub const CAT8: Tag = Tag(*b"CAT8");
    pub const LIS8: Tag = Tag(*b"LIS8");
    pub const PRO8: Tag = Tag(*b"PRO8");
    /// End of a group of unknown size.
    pub const GEND: Tag = Tag(*b"GEND");
    /// End of a chunk of unknown size (fifo files).
    pub const EOVC: Tag = Tag(*b"EOVC");
    /// Search path for includes.
    pub const PATH: Tag = Tag(*b"PATH");
    /// Include other files.
    pub const INCL: Tag = Tag(*b"INCL");

    pub const fn new(bytes: &[u8; 4]) -> Tag {
        Tag(*bytes)
    }

    /// The first four bytes of `s` as a tag.
    pub fn from_slice(s: &[u8]) -> Option<Tag> {
        s.get(..4).and_then(|b| b.try_into().ok()).map(Tag)
    }

    /// Parses text such as `"TBHD"`; a shorter name is padded with spaces (`"CAT"`).
    pub fn parse(s: &str) -> Option<Tag> {
        let b = s.as_bytes();
        if b.is_empty() || b.len() > 4 {
            return None;
        }
        let mut t = [b' '; 4];
        t[..b.len()].copy_from_slice(b);
        let tag = Tag(t);
        tag.is_valid().then_some(tag)
    }

    pub fn bytes(&self) -> [u8; 4] {
        self.0
    }

    /// IFF tags are printable ASCII (0x20..=0x7e) and do not start with a space.
    pub fn is_valid(&self) -> bool {
        self.0[0] != b' ' && self.0.iter().all(|b| (0x20..=0x7e).contains(b))
    }

    /// True for the top-level group types of files Maya writes itself (`Maya` scenes,
    /// `CACH` / `MYCH` nCache). Inside such a file a node's group type is the node type's
    /// 4-byte type id and a plug-in data value's chunk tag the data type's id: any four
    /// bytes, often not printable (`58 00 03 00`).
    pub fn is_maya_file_type(&self) -> bool {
        matches!(&self.0, b"Maya" | b"CACH" | b"MYCH")
    }

    /// The tag as eight hex digits (`58000300`), how tools show type ids.
    pub fn hex(&self) -> String {
        format!("{:08x}", u32::from_be_bytes(self.0))
    }

    /// The group kind for group tags (`FORM`, `CAT4`, `LIS8`, ...).
    pub fn group_kind(&self) -> Option<GroupKind> {
        Some(match &self.0 {
            b"FORM" | b"FOR4" | b"FOR8" => GroupKind::Form,
            b"CAT " | b"CAT4" | b"CAT8" => GroupKind::Cat,
            b"LIST" | b"LIS4" | b"LIS8" => GroupKind::List,
            b"PROP" | b"PRO4" | b"PRO8" => GroupKind::Prop,
            _ => return None,
        })
    }

    /// The alignment a group tag asks for: 2, 4 or 8 bytes.
    pub fn group_alignment(&self) -> Option<u8> {
        self.group_kind()?;
        Some(match self.0[3] {
            b'4' => 4,
            b'8' => 8,
            _ => 2,
        })
    }

    /// The group tag of a kind and alignment.
    pub fn group(kind: GroupKind, align: u8) -> Tag {
        match (kind, align) {
            (GroupKind::Form, 4) => Tag::FOR4,
            (GroupKind::Form, 8) => Tag::FOR8,
            (GroupKind::Form, _) => Tag::FORM,
            (GroupKind::Cat, 4) => Tag::CAT4,
            (GroupKind::Cat, 8) => Tag::CAT8,
            (GroupKind::Cat, _) => Tag::CAT,
            (GroupKind::List, 4) => Tag::LIS4,
            (GroupKind::List, 8) => Tag::LIS8,
            (GroupKind::List, _) => Tag::LIST,
            (GroupKind::Prop, 4) => Tag::PRO4,
            (GroupKind::Prop, 8) => Tag::PRO8,
            (GroupKind::Prop, _) => Tag::PROP,
        }
    }

    /// The tag as text; bytes outside printable ASCII appear as `\xNN`.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for &b in &self.0 {
            if (0x20..=0x7e).contains(&b) && b != b'\\' {
                s.push(b as char);
            } else {
                s.push_str(&format!("\\x{b:02x}"));
            }
        }
        s
    }
}

impl fmt::Display for Tag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text())
    }
}

impl fmt::Debug for Tag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Tag({:?})", self.text())
    }
}

impl serde::Serialize for Tag {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.text())
    }
}

impl From<&[u8; 4]> for Tag {
    fn from(b: &[u8; 4]) -> Tag {
        Tag(*b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_and_alignments() {
        assert_eq!(Tag::CAT.group_kind(), Some(GroupKind::Cat));
        assert_eq!(Tag::CAT.group_alignment(), Some(2));
        assert_eq!(Tag::LIS4.group_alignment(), Some(4));
        assert_eq!(Tag::PRO8.group_alignment(), Some(8));
        assert_eq!(Tag::new(b"TBHD").group_kind(), None);
        assert_eq!(Tag::group(GroupKind::Prop, 4), Tag::PRO4);
        assert_eq!(Tag::parse("CAT"), Some(Tag::CAT));
        assert!(Tag::parse(" AB").is_none());
        assert!(!Tag([0, 1, 2, 3]).is_valid());
        assert_eq!(Tag([b'A', 0, b'\\', b'Z']).text(), "A\\x00\\x5cZ");
        assert_eq!(Tag([0x58, 0, 3, 0]).hex(), "58000300");
        assert!(Tag(*b"Maya").is_maya_file_type() && !Tag(*b"CIMG").is_maya_file_type());
    }
}
