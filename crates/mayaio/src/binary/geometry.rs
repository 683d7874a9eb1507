//! Geometry data chunks of a Maya binary scene, decoded into the same typed values the
//! `.ma` reader gives for the same attribute (`-type "nurbsCurve"`, `-type
//! "componentList"`), so that mb -> ma writes them through the one setAttr renderer and the
//! scene over a `.mb` exposes them.
//!
//! Payload layouts (big-endian, after the plug and the flags byte), each confirmed against
//! the `.ma` twins in `corpus/mb-pairs` and parsed to the last byte on every corpus `.mb`:
//!
//! | tag | payload |
//! | --- | --- |
//! | `NRBC` | u32 degree, u32 spans, u32 form, u8 rational, u32 dimension, u32 knot count, f64 knots, u32 CV count, f64 x y z per CV |
//! | `CMP#` | u32 group count; per group a 4-byte kind (`CMDV` vertices, `CMDF` faces, `CMDE` edges), u32 range count, i32 start and end per range (start -1: `[*]`) |
//! | `SECR` | a subdiv's `.ecr` (`-type "subdivEdgeCrease"`): 8 zero bytes: Maya's `0 0` |
//!
//! `CMDE` is confirmed by structure (no twin has one): its one corpus chunk is the `.ics` of
//! a `polyExtrudeEdge` (an edge operation), and its indices (836 to 845) are below the edge
//! count of the file's meshes (846) and past their vertex (426) and face (420) counts. A
//! `SECR` payload is 8 zero bytes on all 541 corpus chunks (Maya 8.5 to 2010); the value is
//! the `.ma` reader's own for Maya's `setAttr ".ecr" -type "subdivEdgeCrease" 0 0`: the
//! data type's text, kept as written ([`Value::Opaque`], `is_ma_text`).
//!
//! Variants no corpus file confirms stay opaque and reported ([`decode`] gives `None`):
//! rational curves, curves of dimension 2, forms past 2 (periodic), component kinds
//! other than `CMDV`/`CMDF`/`CMDE`, and `SECR` payloads that are not 8 zero bytes. `MESH` and
//! `NRBS` are not decoded here: a mesh shape's `.ma` form is its `.vt` `.ed` `.fc` ...
//! attributes, not one value of the chunk's plug (`.o`, `.ci`): see [`super::mesh`].
//!
//! Every count is checked against the bytes left before anything is allocated, and a
//! payload must be used to its last byte; errors name the payload offset.

use crate::ascii::value::{Component, ComponentList, NurbsCurve, Opaque, Value};
use crate::error::{Error, Result};
use crate::value::Index;

use super::file::AttrChunk;
use super::value::{f64s, Reader};

/// The typed value of a geometry chunk; `Ok(None)` for tags and variants whose layout is
/// not confirmed (the caller keeps those as opaque bytes and reports them).
pub fn decode(chunk: &AttrChunk<'_>) -> Result<Option<Value>> {
    let mut r = Reader {
        data: chunk.payload,
        pos: 0,
        base: chunk.payload_offset,
    };
    let v = match &chunk.tag.0 {
        b"NRBC" => nurbs_curve(&mut r)?.map(|c| Value::NurbsCurve(Box::new(c))),
        b"CMP#" => component_list(&mut r)?.map(Value::ComponentList),
        b"SECR" => subdiv_edge_crease(&mut r)?,
        _ => return Ok(None),
    };
    if v.is_some() && r.pos != r.data.len() {
        return Err(Error::format(
            r.base + r.pos as u64,
            "the end of the geometry data".to_string(),
            format!("{} more bytes", r.data.len() - r.pos),
        ));
    }
    Ok(v)
}

/// The data types whose value [`decode`] gives as their `.ma` text ([`Value::Opaque`], as
/// the `.ma` reader keeps them): written as they are, not opaque bytes of the file.
const MA_TEXT: &[&str] = &["subdivEdgeCrease"];

/// Whether a [`Value::Opaque`] of `type_name` is a value [`decode`] gives as its `.ma`
/// text (a `subdivEdgeCrease`), written as it is, rather than a chunk's bytes kept opaque.
pub(crate) fn is_ma_text(type_name: &str) -> bool {
    MA_TEXT.contains(&type_name)
}

/// A subdiv's `.ecr`: the 8 zero bytes of a subdiv without creases are Maya's
/// `-type "subdivEdgeCrease" 0 0`; any other payload is not confirmed (`None`).
fn subdiv_edge_crease(r: &mut Reader<'_>) -> Result<Option<Value>> {
    let b = r.take(r.data.len(), "edge crease data")?;
    if b != [0u8; 8] {
        return Ok(None);
    }
    Ok(Some(Value::Opaque(Box::new(Opaque {
        type_name: MA_TEXT[0].into(),
        raw: b"0 0".to_vec(),
    }))))
}

impl Reader<'_> {
    fn u8(&mut self, what: &str) -> Result<u8> {
        Ok(self.take(1, what)?[0])
    }

    fn i32(&mut self) -> Result<i32> {
        let b = self.take(4, "a 32-bit index")?;
        Ok(i32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn doubles(&mut self, n: usize, what: &str) -> Result<Vec<f64>> {
        let bytes = n.checked_mul(8).ok_or_else(|| self.err(what))?;
        Ok(f64s(self.take(bytes, what)?))
    }
}

fn nurbs_curve(r: &mut Reader<'_>) -> Result<Option<NurbsCurve>> {
    let degree = r.u32()?;
    let spans = r.u32()?;
    let form = r.u32()?;
    let rational = r.u8("the rational flag")?;
    let dimension = r.u32()?;
    if rational != 0 || dimension != 3 || form > 2 {
        return Ok(None);
    }
    let nk = r.count(8, "knots")?;
    let knots = r.doubles(nk, "knots")?;
    let stride = 3;
    let ncv = r.count(8 * stride, "CVs")?;
    let cvs = r.doubles(ncv * stride, "CVs")?;
    Ok(Some(NurbsCurve {
        degree,
        spans,
        form: i64::from(form),
        rational: false,
        dimension,
        knots,
        cvs,
    }))
}

pub(super) fn component_list(r: &mut Reader<'_>) -> Result<Option<ComponentList>> {
    // Smallest group: its kind and a range count.
    let groups = r.count(8, "component groups")?;
    let mut components = Vec::new();
    for _ in 0..groups {
        let name = match r.take(4, "a component kind")? {
            b"CMDV" => "vtx",
            b"CMDF" => "f",
            b"CMDE" => "e",
            _ => return Ok(None),
        };
        let n = r.count(8, "component ranges")?;
        components.reserve(n);
        for _ in 0..n {
            let at = r.pos;
            let (start, end) = (r.i32()?, r.i32()?);
            // Made as `Component::parse` makes them of the text (tested), without the parse.
            let (text, index) = match (start, end) {
                (-1, _) => (format!("{name}[*]"), Index::All),
                (s, e) if s == e && s >= 0 => (format!("{name}[{s}]"), Index::Single(s as u64)),
                (s, e) if 0 <= s && s < e => {
                    (format!("{name}[{s}:{e}]"), Index::Range(s as u64, e as u64))
                }
                _ => {
                    return Err(Error::format(
                        r.base + at as u64,
                        "a component range (start <= end, or -1 for all)".to_string(),
                        format!("{start}:{end}"),
                    ))
                }
            };
            components.push(Component {
                text,
                name: name.to_string(),
                indices: vec![index],
            });
        }
    }
    Ok(Some(ComponentList { components }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iff::Tag;
    use crate::value::DecodeContext;

    fn chunk<'a>(tag: &[u8; 4], payload: &'a [u8]) -> AttrChunk<'a> {
        AttrChunk {
            offset: 100,
            tag: Tag(*tag),
            plug: b"cc",
            flags: 0x20,
            payload,
            payload_offset: 120,
        }
    }

    fn be(words: &[u32]) -> Vec<u8> {
        words.iter().flat_map(|w| w.to_be_bytes()).collect()
    }

    fn curve(knots: u32, cvs: u32, cv_doubles: usize) -> Vec<u8> {
        let mut p = be(&[1, 1, 0]);
        p.push(0);
        p.extend(be(&[3, knots]));
        p.extend(std::iter::repeat_n(0u8, 8 * knots as usize));
        p.extend(be(&[cvs]));
        p.extend(std::iter::repeat_n(0u8, 8 * cv_doubles));
        p
    }

    #[test]
    fn a_curve_decodes_to_its_last_byte() {
        let p = curve(2, 2, 6);
        let Some(Value::NurbsCurve(c)) = decode(&chunk(b"NRBC", &p)).unwrap() else {
            panic!("not a curve")
        };
        assert_eq!(
            (c.degree, c.spans, c.knots.len(), c.cv_count()),
            (1, 1, 2, 2)
        );
    }

    #[test]
    fn a_billion_declared_cvs_is_a_located_error() {
        let mut p = curve(2, 0, 0);
        let at = p.len() - 4;
        p[at..].copy_from_slice(&1_000_000_000u32.to_be_bytes());
        let e = decode(&chunk(b"NRBC", &p)).unwrap_err().to_string();
        assert!(e.contains(&(120 + at).to_string()), "{e}");
        // And a truncated knot vector.
        let p = curve(2, 2, 6);
        assert!(decode(&chunk(b"NRBC", &p[..30])).is_err());
        // Bytes past the data.
        let mut p = curve(2, 2, 6);
        p.push(7);
        assert!(decode(&chunk(b"NRBC", &p)).is_err());
    }

    #[test]
    fn unconfirmed_curves_stay_opaque() {
        let mut p = curve(2, 2, 8);
        p[12] = 1; // rational
        assert_eq!(decode(&chunk(b"NRBC", &p)).unwrap(), None);
    }

    #[test]
    fn component_lists_and_their_hostile_forms() {
        let mut p = be(&[2]);
        p.extend(b"CMDV");
        p.extend(be(&[1, u32::MAX, 1847]));
        p.extend(b"CMDF");
        p.extend(be(&[2, 3, 5, 7, 7]));
        let Some(Value::ComponentList(l)) = decode(&chunk(b"CMP#", &p)).unwrap() else {
            panic!("not a component list")
        };
        let t: Vec<_> = l.components.iter().map(|c| c.text.as_str()).collect();
        assert_eq!(t, ["vtx[*]", "f[3:5]", "f[7]"]);
        for c in &l.components {
            assert_eq!(*c, Component::parse(&c.text), "{}", c.text);
        }
        // A billion groups, a billion ranges, a reversed range, an unknown kind.
        assert!(decode(&chunk(b"CMP#", &be(&[1_000_000_000]))).is_err());
        let mut q = be(&[1]);
        q.extend(b"CMDF");
        q.extend(be(&[1_000_000_000, 1, 2]));
        assert!(decode(&chunk(b"CMP#", &q)).is_err());
        let mut q = be(&[1]);
        q.extend(b"CMDF");
        q.extend(be(&[1, 5, 2]));
        let e = decode(&chunk(b"CMP#", &q)).unwrap_err().to_string();
        assert!(e.contains("132"), "{e}");
        let mut q = be(&[1]);
        q.extend(b"CMDU");
        q.extend(be(&[1, 5, 6]));
        assert_eq!(decode(&chunk(b"CMP#", &q)).unwrap(), None);
        // Edges (a polyExtrudeEdge's `.ics`): one group a range, as Maya writes them.
        let mut q = be(&[2]);
        for (a, b) in [(836, 836), (844, 845)] {
            q.extend(b"CMDE");
            q.extend(be(&[1, a, b]));
        }
        let Some(Value::ComponentList(l)) = decode(&chunk(b"CMP#", &q)).unwrap() else {
            panic!("not a component list")
        };
        let t: Vec<_> = l.components.iter().map(|c| c.text.as_str()).collect();
        assert_eq!(t, ["e[836]", "e[844:845]"]);
    }

    #[test]
    fn a_subdiv_without_creases_is_mayas_text() {
        let v = decode(&chunk(b"SECR", &[0; 8])).unwrap().unwrap();
        let Value::Opaque(o) = &v else {
            panic!("{v:?}")
        };
        assert_eq!(
            (o.type_name.as_str(), o.raw.as_slice()),
            ("subdivEdgeCrease", &b"0 0"[..])
        );
        assert!(is_ma_text(v.type_name()) && !is_ma_text("SECR"));
        // The `.ma` reader gives the same value for Maya's statement.
        let units = crate::units::Units::default();
        let ctx = DecodeContext::new(crate::schema::Schema::builtin(), &units)
            .with_node_type(Some("subdiv"));
        let text = b"setAttr \".ecr\" -type \"subdivEdgeCrease\" 0 0\n\t\t\n\t\t;";
        let ma = crate::ascii::value::decode_set_attr_bytes(text, &ctx).unwrap();
        assert_eq!(ma.value, Some(v));
        // Creases, a short or a long payload: not confirmed, kept opaque; never a panic.
        let mut p = [0u8; 8];
        p[3] = 1;
        assert_eq!(decode(&chunk(b"SECR", &p)).unwrap(), None);
        assert_eq!(decode(&chunk(b"SECR", &[0; 4])).unwrap(), None);
        assert_eq!(decode(&chunk(b"SECR", &[0; 12])).unwrap(), None);
        assert_eq!(decode(&chunk(b"SECR", &[])).unwrap(), None);
    }
}
