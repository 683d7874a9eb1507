//! Setting an attribute value in a Maya binary scene, byte-exact: the value (typed and in
//! the file's units, as the scene model gives it) is encoded in the layout of the
//! attribute's existing value chunk, or in a new chunk at the end of the node's group when
//! the file has none (the attribute was at its default). Everything else in the file stays
//! as it was ([`super::edit`] fixes the sizes above the change). The new payload is decoded
//! again and must give the value back before any edit is planned.

use crate::error::{Error, Result};
use crate::iff::{Tag, Width};
use crate::schema::UnitKind;
use crate::value::{Numeric, Text, Value};

use super::edit::{attr_data, encode_chunk, Edit, Edits};
use super::file::{split_attr_data, AttrChunk, MbFile, MbNode};
use super::value::{self, decode, definition, ChunkKind, ValueContext};

/// Flags of a new value chunk: "a value is written" (what Maya writes for plain values).
const NEW_CHUNK_FLAGS: u8 = 0x20;

/// The node a name or DAG path (`|grp|pCube1`, `pCube1`) names in the file.
pub fn find_node<'f, 'a>(file: &'f MbFile<'a>, name: &str) -> Result<&'f MbNode<'a>> {
    let name = name.strip_prefix(':').unwrap_or(name);
    let mut parts = name.rsplit('|');
    let leaf = parts.next().unwrap_or(name).as_bytes();
    let parent = parts.next().filter(|p| !p.is_empty()).map(str::as_bytes);
    let matches: Vec<&MbNode<'a>> = file
        .nodes
        .iter()
        .filter(|n| n.name() == leaf)
        .filter(|n| {
            parent.is_none_or(|p| {
                n.parent()
                    .is_some_and(|q| q.rsplit(|&b| b == b'|').next() == Some(p))
            })
        })
        .collect();
    match matches.as_slice() {
        [n] => Ok(n),
        [] => Err(Error::Invalid(format!("no node named {name:?} in the .mb"))),
        _ => Err(Error::Invalid(format!(
            "{} nodes named {name:?} in the .mb: give the DAG path",
            matches.len()
        ))),
    }
}

/// Plans setting `plug` (as the file writes it: `t`, `fn[0]`, `ftn`) of `node` to
/// `value`. Returns the edits and whether a new chunk was added.
pub fn set_value(
    file: &MbFile<'_>,
    node: &MbNode<'_>,
    plug: &str,
    value: &Value,
    ctx: &ValueContext<'_>,
) -> Result<(Edits, bool)> {
    let existing = file
        .chunks(node)
        .find(|c| c.plug == plug.as_bytes() && c.kind() != ChunkKind::Definition);
    let mut edits = Edits::new();
    let added = match existing {
        Some(c) => {
            let payload = encode_for(&c, value, ctx)?;
            check_round_trip(
                c.tag,
                c.plug,
                c.flags,
                &payload,
                c.payload_offset,
                value,
                ctx,
            )?;
            edits.set_payload(&c, &payload);
            false
        }
        None => {
            let tag = tag_for(value).ok_or_else(|| {
                Error::Invalid(format!(
                    "{}.{plug}: a {} value cannot be added to a .mb yet (the file has no chunk for it)",
                    node.name_text(),
                    value.type_name()
                ))
            })?;
            let probe = AttrChunk {
                offset: 0,
                tag,
                plug: plug.as_bytes(),
                flags: NEW_CHUNK_FLAGS,
                payload: &[],
                payload_offset: 0,
            };
            let payload = encode_for(&probe, value, ctx)?;
            check_round_trip(
                tag,
                plug.as_bytes(),
                NEW_CHUNK_FLAGS,
                &payload,
                0,
                value,
                ctx,
            )?;
            let data = attr_data(plug.as_bytes(), NEW_CHUNK_FLAGS, &payload);
            let align = match file.width() {
                Width::Bits32 => 4,
                Width::Bits64 => 8,
            };
            edits.push(Edit::Append {
                group: node.offset,
                block: encode_chunk(tag, &data, file.width(), align),
            });
            true
        }
    };
    Ok((edits, added))
}

/// Decodes the planned payload and compares it with the value asked for.
fn check_round_trip(
    tag: Tag,
    plug: &[u8],
    flags: u8,
    payload: &[u8],
    offset: u64,
    value: &Value,
    ctx: &ValueContext<'_>,
) -> Result<()> {
    let data = attr_data(plug, flags, payload);
    let chunk = split_attr_data(tag, 0, offset, &data);
    let back = decode(&chunk, ctx)?;
    let same = match (&back, value) {
        (Some(b), v) if b == v => true,
        (Some(b), v) => match (b.numbers(), v.numbers()) {
            (Some(x), Some(y)) => {
                x.len() == y.len()
                    && x.iter()
                        .zip(&y)
                        .all(|(p, q)| (p - q).abs() <= 1e-9 * p.abs().max(q.abs()).max(1.0))
            }
            _ => b.as_str().is_some() && b.as_str() == v.as_str(),
        },
        (None, _) => false,
    };
    if same {
        Ok(())
    } else {
        Err(Error::Invalid(format!(
            "the {} value does not read back from a {} chunk: not written",
            value.type_name(),
            tag.text()
        )))
    }
}

/// The chunk tag a new value of this kind is written with.
fn tag_for(value: &Value) -> Option<Tag> {
    let t: &[u8; 4] = match value {
        Value::Bool(_) | Value::Int(_) | Value::Enum(_) | Value::Float { .. } => b"DBLE",
        Value::Untyped(v) if v.len() == 1 => b"DBLE",
        Value::Numeric(n) if n.kind.len() > 1 => {
            value::numeric_tag(n.kind.len(), n.kind.name().starts_with("float"))?
        }
        Value::String(_) => b"STR ",
        Value::StringArray(_) => b"STR#",
        Value::Int32Array(_) => b"I32#",
        Value::DoubleArray(_) => b"DBL#",
        Value::VectorArray(_) => b"VEC#",
        Value::PointArray(_) => b"PNT#",
        Value::Matrix(_) => b"MATR",
        _ => return None,
    };
    Some(Tag::new(t))
}

/// Encodes `value` in the layout of chunk `c` (values in the file's units are stored in
/// Maya's internal ones, as [`decode`] reads them).
pub fn encode_for(c: &AttrChunk<'_>, value: &Value, ctx: &ValueContext<'_>) -> Result<Vec<u8>> {
    let def = definition(c, ctx);
    let unit = def.map_or(UnitKind::None, |d| d.unit);
    let factor = unit.factor(ctx.units);
    let internal = |x: f64| {
        if unit == UnitKind::None {
            x
        } else {
            x * factor
        }
    };
    let mismatch = || {
        Error::Invalid(format!(
            "a {} value does not fit the {} chunk of .{}",
            value.type_name(),
            c.tag.text(),
            c.plug_text()
        ))
    };
    if c.kind() == ChunkKind::Doubles && value::is_time(def) {
        let seconds = match value {
            Value::Float { value, .. } => vec![internal(*value)],
            Value::Int(i) => vec![internal(*i as f64)],
            Value::Untyped(v) => v.iter().map(|x| internal(*x)).collect(),
            _ => return Err(mismatch()),
        };
        return value::seconds_to_ticks(&seconds, c.payload.len(), ctx).ok_or_else(|| {
            Error::Invalid(format!(
                "a time past the tick range of the chunk of .{}",
                c.plug_text()
            ))
        });
    }
    let mut out = Vec::new();
    let f64s = |v: &[f64], out: &mut Vec<u8>| {
        for x in v {
            out.extend_from_slice(&x.to_be_bytes());
        }
    };
    let count = |n: usize, out: &mut Vec<u8>| -> Result<()> {
        let n =
            u32::try_from(n).map_err(|_| Error::Invalid("an array past 2^32 elements".into()))?;
        out.extend_from_slice(&n.to_be_bytes());
        Ok(())
    };
    match (c.kind(), value) {
        (ChunkKind::Doubles, Value::Bool(b)) => f64s(&[f64::from(u8::from(*b))], &mut out),
        (ChunkKind::Doubles, Value::Int(i)) => f64s(&[*i as f64], &mut out),
        (ChunkKind::Doubles, Value::Enum(e)) => f64s(&[e.index as f64], &mut out),
        (ChunkKind::Doubles, Value::Float { value, .. }) => f64s(&[internal(*value)], &mut out),
        (ChunkKind::Doubles | ChunkKind::Compound, Value::Untyped(v)) => {
            let v: Vec<f64> = v.iter().map(|x| internal(*x)).collect();
            f64s(&v, &mut out)
        }
        (
            k @ (ChunkKind::Double2
            | ChunkKind::Double3
            | ChunkKind::Double4
            | ChunkKind::Float2
            | ChunkKind::Float3),
            Value::Numeric(Numeric { kind, values, .. }),
        ) => {
            let n = match k {
                ChunkKind::Double2 | ChunkKind::Float2 => 2,
                ChunkKind::Double3 | ChunkKind::Float3 => 3,
                _ => 4,
            };
            if kind.len() != n {
                return Err(mismatch());
            }
            for x in &values[..n] {
                let x = internal(*x);
                if matches!(k, ChunkKind::Float2 | ChunkKind::Float3) {
                    out.extend_from_slice(&(x as f32).to_be_bytes());
                } else {
                    out.extend_from_slice(&x.to_be_bytes());
                }
            }
        }
        (ChunkKind::String, Value::String(t)) => push_text(t, &mut out)?,
        (ChunkKind::StringArray, Value::StringArray(v)) => {
            count(v.len(), &mut out)?;
            for t in v {
                push_text(t, &mut out)?;
            }
        }
        (ChunkKind::Int32Array, Value::Int32Array(v)) => {
            for x in v {
                out.extend_from_slice(&x.to_be_bytes());
            }
        }
        (ChunkKind::DoubleArray, Value::DoubleArray(v)) => {
            count(v.len(), &mut out)?;
            f64s(v, &mut out);
        }
        (ChunkKind::VectorArray, Value::VectorArray(v)) if v.len() % 3 == 0 => {
            count(v.len() / 3, &mut out)?;
            f64s(v, &mut out);
        }
        (ChunkKind::PointArray, Value::PointArray(v)) if v.len() % 4 == 0 => {
            count(v.len() / 4, &mut out)?;
            f64s(v, &mut out);
        }
        (ChunkKind::Matrix, Value::Matrix(m)) => f64s(&m[..], &mut out),
        // An xform chunk (binary/value.rs `xform`): its extra quaternion and unused bytes
        // are kept as they are.
        (ChunkKind::Matrix, Value::Xform(x)) if c.payload.len() == 328 => {
            let (extra, unused) = (&c.payload[288..320], &c.payload[321..]);
            f64s(&x.to_values()[..36], &mut out);
            out.extend_from_slice(extra);
            out.push(u8::from(x.compensate_for_parent_scale));
            out.extend_from_slice(unused);
        }
        _ => return Err(mismatch()),
    }
    Ok(out)
}

fn push_text(t: &Text, out: &mut Vec<u8>) -> Result<()> {
    if t.bytes.contains(&0) {
        return Err(Error::Invalid(
            "a string value cannot hold a NUL byte".into(),
        ));
    }
    out.extend_from_slice(&t.bytes);
    out.push(0);
    Ok(())
}
