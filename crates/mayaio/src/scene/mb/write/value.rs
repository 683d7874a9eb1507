//! A `setAttr`'s value as the attribute chunk Maya writes for it: the reader's tables
//! ([`crate::binary::value`], [`crate::binary::geometry`]) inverted. Numbers go in
//! Maya's internal units (cm, radians, seconds; `time` values as tick counts), as the
//! reader takes them out. Every chunk made here is decoded again by the reader before it
//! is written ([`encode_checked`]); one that does not give the value back is not written
//! but reported.
//!
//! | value | tag | payload |
//! | --- | --- | --- |
//! | bool, int, enum, float, untyped numbers | `DBLE` | f64 each (`time`: i64 ticks at 141120000 a second with a `TDUR`, else i32 at 6000) |
//! | untyped numbers of a compound | `CMPD` | f64 each |
//! | `float2` `float3` | `FLT2` `FLT3` | f32 each |
//! | `double2/3/4`, `long2/3`, `short2/3` | `DBL2` `DBL3` `DBL4` | f64 each |
//! | element ranges (`.cp[0:6] -type "double3"`, `.g[0:21]`) | by the element's width, as above | the elements back to back |
//! | `string` | `STR ` | text NUL |
//! | `stringArray` | `STR#` | u32 count, text NUL each |
//! | `Int32Array` | `I32#` | i32 each, no count |
//! | `doubleArray` `vectorArray` `pointArray` | `DBL#` `VEC#` `PNT#` | u32 count, f64 each |
//! | `matrix` | `MATR` | 16 f64 |
//! | `matrix "xform"` | `MATR` | 328 bytes: 36 f64, an identity quaternion, the compensate byte, 7 zero bytes |
//! | `attributeAlias` | `ATAL` | u32 count (alias and plug each), alias NUL plug NUL |
//! | `nurbsCurve` (non-rational, 3-D) | `NRBC` | degree, spans, form u32, rational u8, dimension u32, knots (u32 count, f64), CVs (u32 count, x y z f64) |
//! | `componentList` (`vtx` `f` `e`) | `CMP#` | u32 group count; per run of one kind `CMDV`/`CMDF`/`CMDE`, u32 range count, i32 start end (`[*]`: -1) |
//!
//! Anything else (meshes' `polyFaces`, `dataPolyComponent`, NURBS surfaces, lattices,
//! reference edits, plug-in data ...) has no chunk form here yet: reported.

use crate::iff::Tag;
use crate::schema::{AttrDef, UnitKind};
use crate::value::{Numbers, Value};

use crate::binary::file::split_attr_data;
use crate::binary::value::{self as mbvalue, ValueContext};

/// Tag and payload of a value.
pub type Encoded = (Tag, Vec<u8>);

fn f64s(v: impl IntoIterator<Item = f64>, out: &mut Vec<u8>) {
    for x in v {
        out.extend_from_slice(&x.to_be_bytes());
    }
}

fn f32s(v: impl IntoIterator<Item = f64>, out: &mut Vec<u8>) {
    for x in v {
        out.extend_from_slice(&(x as f32).to_be_bytes());
    }
}

fn count(n: usize, out: &mut Vec<u8>) -> Option<()> {
    out.extend_from_slice(&u32::try_from(n).ok()?.to_be_bytes());
    Some(())
}

fn text(t: &[u8], out: &mut Vec<u8>) -> Option<()> {
    if t.contains(&0) {
        return None;
    }
    out.extend_from_slice(t);
    out.push(0);
    Some(())
}

/// Whether a definition is a compound (its numbers go in a `CMPD`).
fn compound(def: Option<&AttrDef>) -> bool {
    def.is_some_and(|d| !d.children.is_empty() || d.type_name == "compound")
}

/// Encodes `value` (in the file's units) for an attribute of definition `def`; `None`
/// when it has no chunk form here.
pub fn encode(value: &Value, def: Option<&AttrDef>, ctx: &ValueContext<'_>) -> Option<Encoded> {
    let def_unit = def.map_or(UnitKind::None, |d| d.unit);
    let k = |u: UnitKind| {
        if u == UnitKind::None {
            1.0
        } else {
            u.factor(ctx.units)
        }
    };
    let t = Tag::new;
    let mut out = Vec::new();
    if mbvalue::is_time(def) {
        let seconds: Vec<f64> = match value {
            Value::Float { value, .. } => vec![*value * k(UnitKind::Time)],
            Value::Int(i) => vec![*i as f64 * k(UnitKind::Time)],
            Value::Untyped(v) => v.iter().map(|x| x * k(UnitKind::Time)).collect(),
            _ => return None,
        };
        let width = if ctx.ticks.is_some() { 8 } else { 4 };
        let p = mbvalue::seconds_to_ticks(&seconds, seconds.len() * width, ctx)?;
        return Some((t(b"DBLE"), p));
    }
    let tag: &[u8; 4] = match value {
        Value::Bool(b) => {
            f64s([f64::from(u8::from(*b))], &mut out);
            b"DBLE"
        }
        Value::Int(i) => {
            f64s([*i as f64], &mut out);
            b"DBLE"
        }
        Value::Enum(e) => {
            f64s([e.index as f64], &mut out);
            b"DBLE"
        }
        Value::Float { value, unit } => {
            let u = if *unit == UnitKind::None {
                def_unit
            } else {
                *unit
            };
            f64s([value * k(u)], &mut out);
            b"DBLE"
        }
        Value::Untyped(v) if compound(def) => {
            // The reader gives a compound's numbers as they are stored.
            f64s(v.iter().copied(), &mut out);
            b"CMPD"
        }
        Value::Untyped(v) => {
            let f = k(def_unit);
            f64s(v.iter().map(|x| x * f), &mut out);
            b"DBLE"
        }
        Value::Numeric(n) => {
            let u = if n.unit == UnitKind::None {
                def_unit
            } else {
                n.unit
            };
            let f = k(u);
            let vals = n.as_slice().iter().map(|x| x * f);
            let float = n.kind.name().starts_with("float");
            if n.kind.len() < 2 {
                return None;
            }
            let tag = mbvalue::numeric_tag(n.kind.len(), float)?;
            if float {
                f32s(vals, &mut out);
            } else {
                f64s(vals, &mut out);
            }
            tag
        }
        // An element of a compound multi given as bare numbers (a ramp's `.covm[0]  0 1 1`):
        // Maya stores its children's numbers as they are in one `CMPD` per element. A range
        // of several such elements has no single chunk here (not written, reported).
        Value::Elements(e) if e.type_name == "compound" && !e.typed => {
            if e.count != 1 {
                return None;
            }
            f64s(e.data.to_f64(), &mut out);
            b"CMPD"
        }
        Value::Elements(e) => {
            let w = e.width.max(1);
            let factors: Vec<f64> = (0..w)
                .map(|i| k(e.columns.get(i).map_or(def_unit, |c| c.unit)))
                .collect();
            let data = e.data.to_f64();
            let vals = data.iter().enumerate().map(|(i, x)| x * factors[i % w]);
            // f32 elements (`.uvst[0].uvsp` float2, `.pt` float3) whether the statement
            // said `-type` or the schema typed them.
            let float = e.type_name.starts_with("float")
                || def.is_some_and(|d| d.type_name.starts_with("float"));
            let tag = mbvalue::numeric_tag(w, float)?;
            if float {
                f32s(vals, &mut out);
            } else if matches!(e.data, Numbers::Int(_)) && w == 1 {
                f64s(data.iter().copied(), &mut out);
            } else {
                f64s(vals, &mut out);
            }
            tag
        }
        Value::String(s) => {
            text(&s.bytes, &mut out)?;
            b"STR "
        }
        Value::StringArray(v) => {
            count(v.len(), &mut out)?;
            for s in v {
                text(&s.bytes, &mut out)?;
            }
            b"STR#"
        }
        Value::Int32Array(v) => {
            for x in v {
                out.extend_from_slice(&x.to_be_bytes());
            }
            b"I32#"
        }
        Value::DoubleArray(v) => {
            count(v.len(), &mut out)?;
            f64s(v.iter().copied(), &mut out);
            b"DBL#"
        }
        Value::VectorArray(v) if v.len() % 3 == 0 => {
            count(v.len() / 3, &mut out)?;
            f64s(v.iter().copied(), &mut out);
            b"VEC#"
        }
        Value::PointArray(v) if v.len() % 4 == 0 => {
            count(v.len() / 4, &mut out)?;
            f64s(v.iter().copied(), &mut out);
            b"PNT#"
        }
        Value::Matrix(m) => {
            f64s(m.iter().copied(), &mut out);
            b"MATR"
        }
        Value::Xform(x) => {
            let v = x.to_values();
            f64s(v.iter().take(36).copied(), &mut out);
            f64s([0.0, 0.0, 0.0, 1.0], &mut out);
            out.push(u8::from(x.compensate_for_parent_scale));
            out.extend_from_slice(&[0; 7]);
            b"MATR"
        }
        Value::AttributeAlias(a) => {
            count(a.pairs.len() * 2, &mut out)?;
            for (alias, plug) in &a.pairs {
                text(&alias.bytes, &mut out)?;
                text(&plug.bytes, &mut out)?;
            }
            b"ATAL"
        }
        Value::NurbsCurve(c) if !c.rational && c.dimension == 3 && c.cvs.len() % 3 == 0 => {
            for x in [c.degree, c.spans, u32::try_from(c.form).ok()?] {
                out.extend_from_slice(&x.to_be_bytes());
            }
            out.push(0);
            out.extend_from_slice(&c.dimension.to_be_bytes());
            count(c.knots.len(), &mut out)?;
            f64s(c.knots.iter().copied(), &mut out);
            count(c.cvs.len() / 3, &mut out)?;
            f64s(c.cvs.iter().copied(), &mut out);
            b"NRBC"
        }
        Value::ComponentList(l) => {
            component_list(l, &mut out)?;
            b"CMP#"
        }
        _ => return None,
    };
    Some((t(tag), out))
}

/// `vtx[3]`, `f[2:5]`, `e[*]` as (kind tag, start, end).
fn component(text: &str) -> Option<(&'static [u8; 4], i32, i32)> {
    let (name, rest) = text.split_once('[')?;
    let spec = rest.strip_suffix(']')?;
    let kind: &'static [u8; 4] = match name {
        "vtx" => b"CMDV",
        "f" => b"CMDF",
        "e" => b"CMDE",
        _ => return None,
    };
    let (a, b) = match spec {
        "*" => (-1, -1),
        s => match s.split_once(':') {
            Some((a, b)) => (a.parse().ok()?, b.parse().ok()?),
            None => {
                let a = s.parse().ok()?;
                (a, a)
            }
        },
    };
    Some((kind, a, b))
}

fn component_list(l: &crate::value::ComponentList, out: &mut Vec<u8>) -> Option<()> {
    let parts: Vec<_> = l
        .components
        .iter()
        .map(|c| component(&c.text))
        .collect::<Option<_>>()?;
    type Ranges = Vec<(i32, i32)>;
    let mut groups: Vec<(&[u8; 4], Ranges)> = Vec::new();
    for (kind, a, b) in parts {
        match groups.last_mut() {
            Some((k, ranges)) if *k == kind => ranges.push((a, b)),
            _ => groups.push((kind, vec![(a, b)])),
        }
    }
    count(groups.len(), out)?;
    for (kind, ranges) in groups {
        out.extend_from_slice(kind);
        count(ranges.len(), out)?;
        for (a, b) in ranges {
            out.extend_from_slice(&a.to_be_bytes());
            out.extend_from_slice(&b.to_be_bytes());
        }
    }
    Some(())
}

/// Why a value was not written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NotWritten {
    /// No chunk form for this data type here.
    NoLayout,
    /// The chunk made does not read back as the value.
    NoRoundTrip,
}

/// [`encode`], then the reader's decode of the chunk (plug, flags as they will be
/// written) compared with the value: numbers to 1e-9 relative (f32 chunks to their f32
/// precision), strings and everything else equal.
pub fn encode_checked(
    value: &Value,
    def: Option<&AttrDef>,
    plug: &[u8],
    flags: u8,
    ctx: &ValueContext<'_>,
) -> Result<Encoded, NotWritten> {
    let (tag, payload) = encode(value, def, ctx).ok_or(NotWritten::NoLayout)?;
    let data = crate::binary::edit::attr_data(plug, flags, &payload);
    let chunk = split_attr_data(tag, 0, 0, &data);
    let back = mbvalue::decode_as(&chunk, def, ctx).map_err(|_| NotWritten::NoRoundTrip)?;
    let f32 = matches!(&tag.0, b"FLT2" | b"FLT3");
    if back.as_ref().is_some_and(|b| same(b, value, f32)) {
        Ok((tag, payload))
    } else {
        Err(NotWritten::NoRoundTrip)
    }
}

/// Two values equal as a reader of either file sees them.
pub fn same(a: &Value, b: &Value, f32: bool) -> bool {
    if a == b {
        return true;
    }
    let tol = if f32 { 1e-6 } else { 1e-9 };
    let close = |p: f64, q: f64| (p - q).abs() <= tol * p.abs().max(q.abs()).max(1.0);
    match (a, b) {
        (Value::String(x), Value::String(y)) => x.bytes == y.bytes,
        (Value::StringArray(x), Value::StringArray(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.bytes == q.bytes)
        }
        (Value::Xform(x), Value::Xform(y)) => {
            let (p, q) = (x.to_values(), y.to_values());
            x.compensate_for_parent_scale == y.compensate_for_parent_scale
                && p.len() == q.len()
                && p.iter().zip(&q).all(|(s, t)| close(*s, *t))
        }
        (Value::NurbsCurve(x), Value::NurbsCurve(y)) => {
            (x.degree, x.spans, x.form, x.dimension, x.rational)
                == (y.degree, y.spans, y.form, y.dimension, y.rational)
                && x.knots.len() == y.knots.len()
                && x.cvs.len() == y.cvs.len()
                && x.knots.iter().zip(&y.knots).all(|(s, t)| close(*s, *t))
                && x.cvs.iter().zip(&y.cvs).all(|(s, t)| close(*s, *t))
        }
        (Value::ComponentList(x), Value::ComponentList(y)) => {
            let t = |l: &crate::value::ComponentList| {
                l.components
                    .iter()
                    .map(|c| c.text.replace(' ', ""))
                    .collect::<Vec<_>>()
            };
            t(x) == t(y)
        }
        (Value::AttributeAlias(x), Value::AttributeAlias(y)) => x == y,
        (Value::Int32Array(x), Value::Int32Array(y)) => x == y,
        _ => match (a.numbers(), b.numbers()) {
            (Some(x), Some(y)) => {
                x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| close(*p, *q))
            }
            _ => false,
        },
    }
}
