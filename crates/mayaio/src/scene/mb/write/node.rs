//! A node group's head: the `CREA` chunk of a `createNode`, the `SLCT` chunk of a
//! `select -ne`.
//!
//! `CREA`: flags u8, name NUL, [parent NUL], [16-byte UUID]. Flag bits, from every `CREA`
//! of the pairs against their `.ma` (`mb-pairs/`, Maya 2014-2018):
//!
//! | bit | meaning |
//! | --- | --- |
//! | `0x01` | `-s` (shared) |
//! | `0x04` | a DAG node (`camera`, `mesh`, `nurbsCurve`, every transform) |
//! | `0x08` | a transform (`transform`, `joint`, constraints, `ikHandle`, `ikEffector`) |
//! | `0x80` | the node has a UUID and no parent (the reader's sign that the 16 bytes after the name are no parent) |
//!
//! The UUID (`rename -uid "A5BD23A6-48DF-6FAD-85B3-A7BF4D6B7858"`) is stored as four
//! little-endian 32-bit words (`a6 23 bd a5 ad 6f df 48 ...`), the reader's
//! [`crate::binary::file::uuid_text`] inverted.

use crate::schema::Schema;

/// `rename -uid` text to its 16 stored bytes; `None` when it is not 32 hex digits in
/// Maya's 8-4-4-4-12 groups.
pub fn uuid_bytes(text: &str) -> Option<[u8; 16]> {
    let groups: Vec<&str> = text.split('-').collect();
    if groups.iter().map(|g| g.len()).collect::<Vec<_>>() != [8, 4, 4, 4, 12] {
        return None;
    }
    let hex: String = groups.concat();
    if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let mut out = [0u8; 16];
    for (i, word) in out.chunks_exact_mut(4).enumerate() {
        let w = u32::from_str_radix(&hex[i * 8..i * 8 + 8], 16).ok()?;
        word.copy_from_slice(&w.to_le_bytes());
    }
    Some(out)
}

/// The `CREA` flags of a node of `node_type`.
pub fn crea_flags(
    schema: &Schema,
    node_type: &str,
    shared: bool,
    has_parent: bool,
    has_uuid: bool,
) -> u8 {
    let mut f = 0u8;
    if shared {
        f |= 0x01;
    }
    if schema.is_a(node_type, "dagNode") {
        f |= 0x04;
    }
    if schema.is_a(node_type, "transform") {
        f |= 0x08;
    }
    if has_uuid && !has_parent {
        f |= 0x80;
    }
    f
}

/// A `CREA` chunk's data.
pub fn crea(flags: u8, name: &[u8], parent: Option<&[u8]>, uuid: Option<&[u8; 16]>) -> Vec<u8> {
    let mut d = Vec::with_capacity(name.len() + 24);
    d.push(flags);
    d.extend_from_slice(name);
    d.push(0);
    if let Some(p) = parent {
        d.extend_from_slice(p);
        d.push(0);
    }
    if let Some(u) = uuid {
        d.extend_from_slice(u);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uuid_text_round_trips_through_the_reader() {
        let b = uuid_bytes("A5BD23A6-48DF-6FAD-85B3-A7BF4D6B7858").unwrap();
        assert_eq!(
            b,
            [
                0xa6, 0x23, 0xbd, 0xa5, 0xad, 0x6f, 0xdf, 0x48, 0xbf, 0xa7, 0xb3, 0x85, 0x58, 0x78,
                0x6b, 0x4d
            ]
        );
        assert_eq!(
            crate::binary::file::uuid_text(&b),
            "A5BD23A6-48DF-6FAD-85B3-A7BF4D6B7858"
        );
        assert!(uuid_bytes("not-a-uuid").is_none());
    }

    #[test]
    fn crea_flags_are_maya_s() {
        let s = Schema::builtin();
        assert_eq!(crea_flags(s, "transform", true, false, true), 0x8d);
        assert_eq!(crea_flags(s, "camera", true, true, true), 0x05);
        assert_eq!(crea_flags(s, "transform", false, false, false), 0x0c);
        assert_eq!(crea_flags(s, "lightLinker", true, false, true), 0x81);
        assert_eq!(crea_flags(s, "network", false, false, false), 0x00);
    }
}
