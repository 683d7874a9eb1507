//! Attribute values of a Maya binary scene: the chunk tag says how the payload is laid
//! out, the attribute's definition (the schema, or the file's own `addAttr`) what the
//! numbers mean, exactly as for an untyped `setAttr` in a `.ma` file. Values come back in
//! the file's units (what `currentUnit` / `LUNI AUNI TUNI` say), like the ASCII reader's,
//! so that a `.mb` and its `.ma` twin give equal [`Value`]s.
//!
//! Payload layouts (all big-endian), verified on the corpus pairs:
//!
//! | tag | payload |
//! | --- | --- |
//! | `DBLE` | f64 per value (bool, int, enum, float and doubles are all stored so); a `time` attribute's value is a tick count instead: i32 at 6000 ticks a second in files without a `TDUR`, else i64 at `TDUR` ticks a second (141120000) |
//! | `DBL2` `DBL3` `DBL4` | 2, 3, 4 f64 per element |
//! | `FLT2` `FLT3` | 2, 3 f32 per element |
//! | `FLGS` | u32: the multi's size (`setAttr -s N` without a value) |
//! | `STR ` | NUL-terminated string |
//! | `STR#` | u32 count, NUL-terminated strings (`stringArray`) |
//! | `I32#` | i32 per value, no count (`Int32Array`) |
//! | `DBL#` | u32 count, f64 per value (`doubleArray`) |
//! | `VEC#` | u32 count, 3 f64 per vector (`vectorArray`) |
//! | `PNT#` | u32 count, 4 f64 per point (`pointArray`) |
//! | `MATR` | 16 f64, row by row (`matrix`); or 328 bytes: an `xform` (see `xform`) |
//! | `CMPD` | the numeric leaves of a compound element, f64 each |
//! | `ATAL` | u32 count, then alias NUL plug NUL pairs (`attributeAlias`) |
//! | `ATTR` | a dynamic attribute definition (`addAttr`): kept, decoded by [`crate::binary`] later |
//! | `NRBC` `CMP#` `SECR` | nurbsCurve, componentList, subdivEdgeCrease: see [`super::geometry`] |
//! | `MESH` `NRBS` `PRNT`, plug-in data ids, unconfirmed geometry variants | kept as opaque bytes (`MESH`: mb -> ma decodes it into several plugs, [`super::mesh`]) |

use crate::ascii::value::{AttributeAlias, EnumValue, Numeric, NumericKind, Opaque, Text, Value};
use crate::error::{Error, Result};
use crate::iff::Tag;
use crate::schema::{AttrDef, AttrKind, Schema, UnitKind};
use crate::units::Units;

use super::file::AttrChunk;

/// The payload layout a chunk tag names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub enum ChunkKind {
    Doubles,
    Double2,
    Double3,
    Double4,
    Float2,
    Float3,
    Size,
    String,
    StringArray,
    Int32Array,
    DoubleArray,
    VectorArray,
    PointArray,
    Matrix,
    Compound,
    AttributeAlias,
    /// An `addAttr` definition.
    Definition,
    /// A layout kept as bytes (geometry, component lists, plug-in data ...).
    Opaque,
}

impl ChunkKind {
    pub fn of(tag: Tag) -> ChunkKind {
        // One integer match (a jump table or a few compares), not a compare per tag.
        const fn t(b: &[u8; 4]) -> u32 {
            u32::from_be_bytes(*b)
        }
        const DBLE: u32 = t(b"DBLE");
        const DBL2: u32 = t(b"DBL2");
        const DBL3: u32 = t(b"DBL3");
        const DBL4: u32 = t(b"DBL4");
        const FLT2: u32 = t(b"FLT2");
        const FLT3: u32 = t(b"FLT3");
        const FLGS: u32 = t(b"FLGS");
        const STR: u32 = t(b"STR ");
        const STRS: u32 = t(b"STR#");
        const I32S: u32 = t(b"I32#");
        const DBLS: u32 = t(b"DBL#");
        const VECS: u32 = t(b"VEC#");
        const PNTS: u32 = t(b"PNT#");
        const MATR: u32 = t(b"MATR");
        const CMPD: u32 = t(b"CMPD");
        const ATAL: u32 = t(b"ATAL");
        const ATTR: u32 = t(b"ATTR");
        match u32::from_be_bytes(tag.0) {
            DBLE => ChunkKind::Doubles,
            DBL2 => ChunkKind::Double2,
            DBL3 => ChunkKind::Double3,
            DBL4 => ChunkKind::Double4,
            FLT2 => ChunkKind::Float2,
            FLT3 => ChunkKind::Float3,
            FLGS => ChunkKind::Size,
            STR => ChunkKind::String,
            STRS => ChunkKind::StringArray,
            I32S => ChunkKind::Int32Array,
            DBLS => ChunkKind::DoubleArray,
            VECS => ChunkKind::VectorArray,
            PNTS => ChunkKind::PointArray,
            MATR => ChunkKind::Matrix,
            CMPD => ChunkKind::Compound,
            ATAL => ChunkKind::AttributeAlias,
            ATTR => ChunkKind::Definition,
            _ => ChunkKind::Opaque,
        }
    }

    /// Every tag whose layout the reader decodes.
    pub const DECODED: &'static [&'static [u8; 4]] = &[
        b"DBLE", b"DBL2", b"DBL3", b"DBL4", b"FLT2", b"FLT3", b"FLGS", b"STR ", b"STR#", b"I32#",
        b"DBL#", b"VEC#", b"PNT#", b"MATR", b"CMPD", b"ATAL",
    ];
}

/// What decoding needs: the schema, the node's type, the file's units and code page.
#[derive(Clone, Copy)]
pub struct ValueContext<'a> {
    pub schema: &'a Schema,
    pub node_type: Option<&'a str>,
    pub units: &'a Units,
    pub encoding: &'static encoding_rs::Encoding,
    /// Ticks a second of the file's 64-bit `time` values (the header's `TDUR`); `None`
    /// for files without one, whose time values are 32-bit at [`OLD_TICKS`].
    pub ticks: Option<u64>,
}

/// Ticks a second of the 32-bit time values Maya writes in files with no `TDUR`.
pub const OLD_TICKS: u64 = 6000;

impl<'a> ValueContext<'a> {
    /// A context for a node of `node_type` in a file with `units`; strings as UTF-8 bytes
    /// (they are kept as written either way), time values as 32-bit ticks.
    pub fn new(schema: &'a Schema, node_type: Option<&'a str>, units: &'a Units) -> Self {
        ValueContext {
            schema,
            node_type,
            units,
            encoding: encoding_rs::UTF_8,
            ticks: None,
        }
    }

    /// The same context with the file's tick rate ([`super::MbFile::ticks_per_second`]).
    pub fn with_ticks(self, ticks: Option<u64>) -> Self {
        ValueContext { ticks, ..self }
    }

    /// How a `time` chunk of `len` payload bytes stores its tick counts: (bytes per count,
    /// ticks a second). 64-bit at the file's rate when it has one (and the payload is a
    /// whole number of them), else 32-bit at [`OLD_TICKS`].
    fn tick_layout(&self, len: usize) -> (usize, u64) {
        match self.ticks {
            Some(t) if t > 0 && len.is_multiple_of(8) => (8, t),
            _ => (4, OLD_TICKS),
        }
    }
}

/// Whether `def` is a `time` attribute, whose `DBLE` chunk holds tick counts.
pub(crate) fn is_time(def: Option<&AttrDef>) -> bool {
    def.is_some_and(|d| d.type_name == "time")
}

/// How a `time` chunk's payload holds its tick counts (bytes per count, ticks a second);
/// `None` when the payload is not a whole number of them.
fn tick_counts(payload: &[u8], ctx: &ValueContext<'_>) -> Option<(usize, u64)> {
    let (width, rate) = ctx.tick_layout(payload.len());
    (!payload.is_empty() && payload.len().is_multiple_of(width)).then_some((width, rate))
}

/// The times in seconds of tick counts laid out as [`tick_counts`] found.
fn seconds_of(payload: &[u8], (width, rate): (usize, u64)) -> Vec<f64> {
    let rate = rate as f64;
    payload
        .chunks_exact(width)
        .map(|c| match *c {
            [a, b, c, d] => f64::from(i32::from_be_bytes([a, b, c, d])) / rate,
            [a, b, c, d, e, f, g, h] => i64::from_be_bytes([a, b, c, d, e, f, g, h]) as f64 / rate,
            _ => 0.0,
        })
        .collect()
}

/// The times in seconds of a `time` chunk's tick counts; `None` when the payload is not
/// a whole number of them.
#[cfg(test)]
fn ticks_to_seconds(payload: &[u8], ctx: &ValueContext<'_>) -> Option<Vec<f64>> {
    tick_counts(payload, ctx).map(|layout| seconds_of(payload, layout))
}

/// Times in seconds as the tick counts of a `time` chunk whose payload is now `len`
/// bytes (the inverse of [`ticks_to_seconds`], rounded to the nearest tick); `None` when a
/// time does not fit the chunk's integers.
pub(crate) fn seconds_to_ticks(
    seconds: &[f64],
    len: usize,
    ctx: &ValueContext<'_>,
) -> Option<Vec<u8>> {
    let (width, rate) = ctx.tick_layout(len);
    let mut out = Vec::with_capacity(seconds.len() * width);
    for s in seconds {
        let n = (s * rate as f64).round();
        if width == 4 {
            if !(f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&n) {
                return None;
            }
            out.extend_from_slice(&(n as i32).to_be_bytes());
        } else {
            if !(-9.2e18..=9.2e18).contains(&n) {
                return None;
            }
            out.extend_from_slice(&(n as i64).to_be_bytes());
        }
    }
    Some(out)
}

/// A bounded big-endian reader over a payload; every failure names the payload offset.
pub(super) struct Reader<'a> {
    pub(super) data: &'a [u8],
    pub(super) pos: usize,
    pub(super) base: u64,
}

impl<'a> Reader<'a> {
    pub(super) fn err(&self, expected: &str) -> Error {
        Error::format(
            self.base + self.pos as u64,
            expected.to_string(),
            format!("{} bytes left in the chunk", self.data.len() - self.pos),
        )
    }

    pub(super) fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8]> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.data.len())
            .ok_or_else(|| self.err(what))?;
        let s = &self.data[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    /// An array count; Maya <= 2010 writes empty arrays with no count at all.
    fn u32_or_empty(&mut self) -> Result<u32> {
        if self.data.is_empty() {
            return Ok(0);
        }
        self.u32()
    }

    pub(super) fn u32(&mut self) -> Result<u32> {
        let b = self.take(4, "a 32-bit count")?;
        Ok(u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A count of items of `item` bytes each, checked against the bytes present so that
    /// nothing is allocated for elements that are not there.
    pub(super) fn count(&mut self, item: usize, what: &str) -> Result<usize> {
        let at = self.pos;
        let n = self.u32_or_empty()? as usize;
        let left = self.data.len() - self.pos;
        if item > 0 && n > left / item {
            self.pos = at;
            return Err(Error::format(
                self.base + at as u64,
                format!("a count of {what} that fits the chunk"),
                format!("{n} declared, room for {} in {left} bytes", left / item),
            ));
        }
        Ok(n)
    }

    pub(super) fn cstr(&mut self) -> Result<&'a [u8]> {
        let rest = &self.data[self.pos..];
        // Most strings are short (names, paths): a byte loop over the first bytes, then
        // memchr for the rest (script nodes' text runs to kilobytes). Not
        // `bytes::first_nul`: through it rig_example_02's load took 0.7 M instructions more.
        const SHORT: usize = 24;
        let n = match rest.iter().take(SHORT).position(|&b| b == 0) {
            Some(n) => Some(n),
            None => memchr::memchr(0, rest.get(SHORT..).unwrap_or_default()).map(|n| n + SHORT),
        }
        .ok_or_else(|| self.err("a NUL-terminated string"))?;
        self.pos += n + 1;
        Ok(&rest[..n])
    }

    /// `n` NUL-terminated strings, as one slice (the last NUL included).
    fn cstrs(&mut self, n: usize) -> Result<&'a [u8]> {
        let start = self.pos;
        for _ in 0..n {
            self.cstr()?;
        }
        Ok(&self.data[start..self.pos])
    }

    fn rest(&self) -> &'a [u8] {
        &self.data[self.pos..]
    }
}

pub(super) fn f64s(b: &[u8]) -> Vec<f64> {
    b.chunks_exact(8)
        .map(|c| f64::from_be_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect()
}

/// f32s as the doubles a `.ma` reader gives for Maya's spelling of them
/// ([`crate::ascii::text::format_f32_maya_into`]; `point`: mesh vertex and UV
/// coordinates), so that mb -> ma prints Maya's digits and the values equal the twin's.
pub(super) fn maya_f32s(b: &[u8], point: bool) -> Vec<f64> {
    b.chunks_exact(4)
        .map(|c| maya_f32(f32::from_be_bytes([c[0], c[1], c[2], c[3]]), point))
        .collect()
}

/// One of [`maya_f32s`], from Maya's digits without their text.
fn maya_f32(x: f32, point: bool) -> f64 {
    crate::ascii::text::maya_f32_value(x, point)
}

pub(super) fn f32s(b: &[u8]) -> Vec<f64> {
    b.chunks_exact(4)
        .map(|c| f64::from(f32::from_be_bytes([c[0], c[1], c[2], c[3]])))
        .collect()
}

/// The attribute definition of a chunk's plug (schema or `dynamic`).
pub fn definition<'a>(chunk: &AttrChunk<'_>, ctx: &ValueContext<'a>) -> Option<&'a AttrDef> {
    // The schema resolves the chunk's plug text itself (`uvst[0].uvsp[0:3]`: names
    // only, each a child of the one before).
    let plug = std::str::from_utf8(chunk.plug).ok()?;
    ctx.schema.attribute(ctx.node_type?, plug)
}

/// Internal units (cm, radians, seconds) to the file's, for one unit kind.
/// The data tag of `width` numbers a value (or an element) of a numeric type holds: `DBLE`
/// for one, `FLT2`/`FLT3` for floats, `DBL2`/`DBL3`/`DBL4` otherwise (doubles, longs, shorts
/// as Maya stores them); `None` for a width no tag has.
pub(crate) fn numeric_tag(width: usize, float: bool) -> Option<&'static [u8; 4]> {
    Some(match (width, float) {
        (1, _) => b"DBLE",
        (2, true) => b"FLT2",
        (3, true) => b"FLT3",
        (2, false) => b"DBL2",
        (3, false) => b"DBL3",
        (4, false) => b"DBL4",
        _ => return None,
    })
}

fn to_file(u: UnitKind, units: &Units) -> f64 {
    1.0 / u.factor(units)
}

/// Decodes a chunk's value. `Ok(None)` for chunks that carry no value (`FLGS`: only the
/// multi's size, which [`size`] gives). Errors are located at the payload byte.
pub fn decode(chunk: &AttrChunk<'_>, ctx: &ValueContext<'_>) -> Result<Option<Value>> {
    decode_as(chunk, definition(chunk, ctx), ctx)
}

/// [`decode`] with the chunk's attribute definition already looked up ([`definition`]).
pub fn decode_as(
    chunk: &AttrChunk<'_>,
    def: Option<&AttrDef>,
    ctx: &ValueContext<'_>,
) -> Result<Option<Value>> {
    decode_into(chunk, def, ctx)
}

/// What the decoder makes of a chunk's value once it has decided that it decodes: the
/// [`Value`] itself ([`decode_as`]), or only a [`Checked`] (what the converter's plan
/// needs to count statements). One decoder, one set of decisions; only whether the value
/// is built differs.
pub(crate) trait Make: Sized {
    /// A value of one of the decoder's own layouts (scalars, compounds, arrays, strings,
    /// matrices, aliases), built by `f` when wanted.
    fn layout(f: impl FnOnce() -> Value) -> Self;
    /// A value kept as bytes (`raw`), of the data type `type_name`.
    fn opaque(type_name: String, raw: &[u8]) -> Self;
    /// A value another reader has made (geometry, [`super::geometry::decode`]).
    fn made(v: Value) -> Self;
    /// The data type of a value kept as bytes; `None` for a decoded value.
    fn opaque_type(&self) -> Option<&str>;
}

impl Make for Value {
    fn layout(f: impl FnOnce() -> Value) -> Self {
        f()
    }

    fn opaque(type_name: String, raw: &[u8]) -> Self {
        Value::Opaque(Box::new(Opaque {
            type_name,
            raw: raw.to_vec(),
        }))
    }

    fn made(v: Value) -> Self {
        v
    }

    fn opaque_type(&self) -> Option<&str> {
        (self.is_opaque() && !super::geometry::is_ma_text(self.type_name()))
            .then(|| self.type_name())
    }
}

/// A chunk's value as [`check`] finds it, not built.
#[derive(Debug)]
pub(crate) enum Checked {
    /// One of the decoder's own layouts ([`Make::layout`]).
    Layout,
    /// Kept as bytes, of this data type (`sparse`, `compound`, a plug-in's data ...).
    Opaque(String),
    /// Made by another reader while checking (NURBS curves, component lists).
    Made(Value),
}

impl Make for Checked {
    fn layout(_: impl FnOnce() -> Value) -> Self {
        Checked::Layout
    }

    fn opaque(type_name: String, _: &[u8]) -> Self {
        Checked::Opaque(type_name)
    }

    fn made(v: Value) -> Self {
        match v {
            Value::Opaque(o) if !super::geometry::is_ma_text(&o.type_name) => {
                Checked::Opaque(o.type_name)
            }
            v => Checked::Made(v),
        }
    }

    fn opaque_type(&self) -> Option<&str> {
        match self {
            Checked::Opaque(t) => Some(t),
            _ => None,
        }
    }
}

/// The doubles of a chunk on an element range (`.g[0:21]`, `.cp[0:6]`) as the `.ma` reader
/// gives the same range: bools as bools (Maya writes `yes no`), a numeric compound of
/// schema children as its `-type` (`.cp[0:6] -type "double3"`, as the `.ma` twins write
/// a nurbsCurve's control points). `None` when the plug has no range or the numbers do not
/// make its elements (then they stay untyped numbers).
fn range_elements(
    chunk: &AttrChunk<'_>,
    def: &AttrDef,
    ctx: &ValueContext<'_>,
    v: &[f64],
) -> Option<crate::value::Elements> {
    use crate::value::{Column, ColumnKind, Elements, Index, Numbers, PlugPath};
    let plug = PlugPath::parse(&chunk.plug_text()).ok()?;
    let Some(Index::Range(a, b)) = plug.last_index() else {
        return None;
    };
    let count = usize::try_from(b.checked_sub(a)?.checked_add(1)?).ok()?;
    let node_type = ctx.node_type.unwrap_or("node");
    let (columns, typed) = match def.kind {
        AttrKind::Bool => {
            let c = Column {
                name: def.long.clone(),
                kind: ColumnKind::Bool,
                unit: def.unit,
            };
            (vec![c], false)
        }
        AttrKind::NumericCompound if !def.children.is_empty() => {
            let kids = ctx.schema.children(node_type, def);
            if kids.len() != def.children.len() || kids.iter().any(|k| k.kind != AttrKind::Float) {
                return None;
            }
            let columns = kids
                .iter()
                .map(|k| Column {
                    name: k.long.clone(),
                    kind: ColumnKind::Float,
                    unit: k.unit,
                })
                .collect();
            (columns, true)
        }
        _ => return None,
    };
    let width = columns.len();
    if v.len() != count.checked_mul(width)? {
        return None;
    }
    let data = if typed {
        let factors: Vec<f64> = columns.iter().map(|c| to_file(c.unit, ctx.units)).collect();
        Numbers::Float(
            v.iter()
                .enumerate()
                .map(|(i, x)| x * factors[i % width])
                .collect(),
        )
    } else {
        Numbers::Int(v.iter().map(|&x| i64::from(x != 0.0)).collect())
    };
    Some(Elements {
        type_name: def.type_name.clone(),
        typed,
        ranges: vec![(a, b)],
        count,
        width,
        columns,
        data,
    })
}

/// Bytes of a `MATR` chunk holding an `xform` (`bindPose1.xm[1]`).
const XFORM_BYTES: usize = 328;

/// An `xform` matrix chunk: 36 f64 in the `.ma`'s order (scale, rotate in radians,
/// rotate order, translate, shear, scale pivot and its translate, rotate pivot and its
/// translate, rotate-orient and joint-orient quaternions, inverse parent scale), 4 f64 more
/// (a quaternion: in Elf.mb that of the `rotate`; the `.ma` form has no place for it),
/// then the compensate-for-parent-scale byte and 7 unused bytes. Checked on the 22
/// `bindPose1.xm[..]` of rig_example_02 against its `.ma` twin; FOR4 files (Maya 8.5's
/// samurai_jet_graph.mb) have the same 328 bytes.
fn xform(b: &[u8]) -> crate::value::Xform {
    let d: Vec<f64> = f64s(&b[..288]);
    let v3 = |i: usize| [d[i], d[i + 1], d[i + 2]];
    let v4 = |i: usize| [d[i], d[i + 1], d[i + 2], d[i + 3]];
    crate::value::Xform {
        scale: v3(0),
        rotate: v3(3),
        rotate_order: d[6] as i64,
        translate: v3(7),
        shear: v3(10),
        scale_pivot: v3(13),
        scale_pivot_translate: v3(16),
        rotate_pivot: v3(19),
        rotate_pivot_translate: v3(22),
        rotate_orient: v4(25),
        joint_orient: v4(29),
        inverse_parent_scale: v3(33),
        compensate_for_parent_scale: b[320] != 0,
    }
}

/// The decoder: every decision whether and how a chunk's value decodes (an error, kept as
/// bytes, or a value), the value built only as `M` wants it ([`Value`]: built,
/// [`Checked`]: not built).
pub(crate) fn decode_into<M: Make>(
    chunk: &AttrChunk<'_>,
    def: Option<&AttrDef>,
    ctx: &ValueContext<'_>,
) -> Result<Option<M>> {
    let p = chunk.payload;
    let mut r = Reader {
        data: p,
        pos: 0,
        base: chunk.payload_offset,
    };
    // Flag 0x08 with a bare 32-bit payload: only the multi's size (`setAttr -s N`).
    if chunk.flags & 0x08 != 0 && p.len() == 4 {
        return Ok(None);
    }
    let unit = def.map_or(UnitKind::None, |d| d.unit);
    let k = to_file(unit, ctx.units);
    let text = |b: &[u8]| Text::new(b.to_vec(), ctx.encoding);
    Ok(Some(match chunk.kind() {
        ChunkKind::Size => return Ok(None),
        ChunkKind::Doubles if is_time(def) => {
            let layout = tick_counts(p, ctx)
                .ok_or_else(|| r.err("whole 32- or 64-bit tick counts (time values)"))?;
            M::layout(|| {
                let seconds = seconds_of(p, layout);
                match (seconds.as_slice(), def) {
                    ([x], Some(d)) => scalar(*x, d, k),
                    _ => Value::Untyped(seconds.iter().map(|x| x * k).collect()),
                }
            })
        }
        ChunkKind::Doubles if !p.len().is_multiple_of(8) || sparse_leaf(chunk, def) => {
            // A sparse multi (`wl[0:n].w`): per element a count, then index/value pairs;
            // kept as bytes when they do not make the plug's elements.
            if is_sparse_layout(chunk) {
                M::layout(|| Value::Untyped(sparse_numbers(p)))
            } else if p.len().is_multiple_of(8) {
                M::layout(|| Value::Untyped(f64s(p)))
            } else if def.is_none() && p.len() == 4 {
                // 4 bytes are no double: a 32-bit tick count of a `time` attribute the
                // schema does not know (`rigidSolver.stm`), as every schema-known 4-byte
                // `DBLE` of the corpus is; written in the file's time unit.
                let k = to_file(UnitKind::Time, ctx.units);
                M::layout(|| {
                    let seconds = seconds_of(p, (4, OLD_TICKS));
                    Value::Untyped(seconds.iter().map(|x| x * k).collect())
                })
            } else {
                return Ok(Some(M::opaque("sparse".into(), p)));
            }
        }
        ChunkKind::Doubles => {
            M::layout(|| {
                // One value (most chunks): no list in between.
                if let Ok(b) = <[u8; 8]>::try_from(p) {
                    let x = f64::from_be_bytes(b);
                    return match def {
                        Some(d) => scalar(x, d, k),
                        None => Value::Untyped(vec![x]),
                    };
                }
                let v = f64s(p);
                if let Some(e) = def.and_then(|d| range_elements(chunk, d, ctx, &v)) {
                    return Value::Elements(Box::new(e));
                }
                match (v.as_slice(), def) {
                    ([x], Some(d)) => scalar(*x, d, k),
                    ([x], None) => Value::Untyped(vec![*x]),
                    (_, Some(d)) if d.unit != UnitKind::None => {
                        Value::Untyped(v.iter().map(|x| x * k).collect())
                    }
                    _ => Value::Untyped(v),
                }
            })
        }
        kind @ (ChunkKind::Double2
        | ChunkKind::Double3
        | ChunkKind::Double4
        | ChunkKind::Float2
        | ChunkKind::Float3) => {
            let (n, nk, floats) = match kind {
                ChunkKind::Double2 => (2, NumericKind::Double2, false),
                ChunkKind::Double3 => (3, NumericKind::Double3, false),
                ChunkKind::Double4 => (4, NumericKind::Double4, false),
                ChunkKind::Float2 => (2, NumericKind::Float2, true),
                _ => (3, NumericKind::Float3, true),
            };
            let width = if floats { 4 } else { 8 };
            if !p.len().is_multiple_of(n * width) {
                return Err(r.err(&format!("a whole number of {}", nk.name())));
            }
            M::layout(|| numbers(chunk, def, ctx, (n, nk, floats), k))
        }
        ChunkKind::String => {
            let s = r.cstr()?;
            M::layout(|| Value::String(text(s)))
        }
        ChunkKind::StringArray => {
            let n = r.count(1, "strings")?;
            let body = r.cstrs(n)?;
            M::layout(|| Value::StringArray(body.split(|&b| b == 0).take(n).map(text).collect()))
        }
        ChunkKind::Int32Array => {
            // No count: the values fill the payload (every corpus `otfva`: 88 bytes for
            // the 22 values of its `.ma` twin, whose first is 0).
            if !p.len().is_multiple_of(4) {
                return Err(r.err("a whole number of 32-bit Int32Array values"));
            }
            M::layout(|| {
                Value::Int32Array(
                    p.chunks_exact(4)
                        .map(|c| i32::from_be_bytes([c[0], c[1], c[2], c[3]]))
                        .collect(),
                )
            })
        }
        ChunkKind::DoubleArray => {
            let n = r.count(8, "doubleArray values")?;
            let b = r.take(n * 8, "doubleArray values")?;
            M::layout(|| Value::DoubleArray(f64s(b)))
        }
        ChunkKind::VectorArray => {
            let n = r.count(24, "vectorArray vectors")?;
            let b = r.take(n * 24, "vectorArray vectors")?;
            M::layout(|| Value::VectorArray(f64s(b)))
        }
        ChunkKind::PointArray => {
            let n = r.count(32, "pointArray points")?;
            let b = r.take(n * 32, "pointArray points")?;
            M::layout(|| Value::PointArray(f64s(b)))
        }
        ChunkKind::Matrix if p.len() == XFORM_BYTES => {
            let b = r.take(XFORM_BYTES, "an xform matrix")?;
            M::layout(|| Value::Xform(Box::new(xform(b))))
        }
        ChunkKind::Matrix => {
            let b = r.take(128, "16 matrix doubles")?;
            M::layout(|| {
                let mut m = [0.0; 16];
                for (x, c) in m.iter_mut().zip(b.chunks_exact(8)) {
                    *x = f64::from_be_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]);
                }
                Value::Matrix(Box::new(m))
            })
        }
        // Numeric leaves as doubles; other layouts (sparse multis such as skin weights
        // `wl[0:n].w`: a count and index/value pairs per element) are kept opaque.
        ChunkKind::Compound if def.is_some_and(|d| !d.children.is_empty()) => {
            match timed_columns(chunk, def, ctx) {
                Some(cols) => M::layout(|| Value::Untyped(timed_numbers(p, &cols))),
                None if p.len().is_multiple_of(8) => M::layout(|| Value::Untyped(f64s(p))),
                None => M::opaque("compound".into(), p),
            }
        }
        ChunkKind::Compound if p.len().is_multiple_of(8) => M::layout(|| Value::Untyped(f64s(p))),
        ChunkKind::Compound => M::opaque("compound".into(), p),
        ChunkKind::AttributeAlias => {
            let n = r.count(4, "alias pairs")?;
            let body = r.cstrs(n / 2 * 2)?;
            M::layout(|| {
                let mut parts = body.split(|&b| b == 0);
                let mut next = || text(parts.next().unwrap_or_default());
                Value::AttributeAlias(alias((0..n / 2).map(|_| (next(), next())).collect()))
            })
        }
        ChunkKind::Definition | ChunkKind::Opaque => match super::geometry::decode(chunk)? {
            Some(v) => M::made(v),
            None => M::opaque(data_type_name(chunk.tag), r.rest()),
        },
    }))
}

/// The value of a `DBL2`..`DBL4`, `FLT2`, `FLT3` chunk whose payload is a whole number of
/// `n`-tuples of `kind` (`floats`: f32), in the file's units (`k`: the unit factor).
fn numbers(
    chunk: &AttrChunk<'_>,
    def: Option<&AttrDef>,
    ctx: &ValueContext<'_>,
    (n, nk, floats): (usize, NumericKind, bool),
    k: f64,
) -> Value {
    let unit = def.map_or(UnitKind::None, |d| d.unit);
    let width = if floats { 4 } else { 8 };
    // f32s in Maya's digits when no unit factor comes in between; a mesh's UVs
    // (`.uvst[i].uvsp`) are spelled as its points.
    let maya = floats && k == 1.0;
    let leaf = chunk.plug.rsplit(|&b| b == b'.').next().unwrap_or_default();
    let uvs = maya && ctx.node_type == Some("mesh") && leaf.starts_with(b"uvsp");
    // The schema may name the exact compound type (long3 stored as doubles ...).
    let nk = def
        .and_then(|d| NumericKind::parse(&d.type_name))
        .filter(|d| d.len() == n)
        .unwrap_or(nk);
    let scale = |x: f64| if unit != UnitKind::None { x * k } else { x };
    if chunk.payload.len() == n * width {
        // One element (most chunks): straight into the value, no list in between.
        let mut values = [0.0; 4];
        for (v, c) in values.iter_mut().zip(chunk.payload.chunks_exact(width)) {
            *v = scale(match *c {
                [a, b, c, d] if maya => maya_f32(f32::from_be_bytes([a, b, c, d]), uvs),
                [a, b, c, d] => f64::from(f32::from_be_bytes([a, b, c, d])),
                [a, b, c, d, e, f, g, h] => f64::from_be_bytes([a, b, c, d, e, f, g, h]),
                _ => 0.0,
            });
        }
        Value::Numeric(Numeric {
            kind: nk,
            values,
            unit,
        })
    } else {
        if !floats {
            let e = def.and_then(|d| range_elements(chunk, d, ctx, &f64s(chunk.payload)));
            if let Some(e) = e {
                return Value::Elements(Box::new(e));
            }
        }
        let mut v = if maya {
            maya_f32s(chunk.payload, uvs)
        } else if floats {
            f32s(chunk.payload)
        } else {
            f64s(chunk.payload)
        };
        v.iter_mut().for_each(|x| *x = scale(*x));
        Value::Untyped(v)
    }
}

fn alias(pairs: Vec<(Text, Text)>) -> AttributeAlias {
    AttributeAlias { pairs }
}

/// The Maya data type a chunk tag holds, for opaque values.
pub fn data_type_name(tag: Tag) -> String {
    match &tag.0 {
        b"MESH" => "mesh".into(),
        b"NRBC" => "nurbsCurve".into(),
        b"NRBS" => "nurbsSurface".into(),
        b"CMP#" => "componentList".into(),
        b"ATTR" => "addAttr".into(),
        _ if tag.is_valid() => tag.text().trim_end().to_string(),
        _ => tag.hex(),
    }
}

fn scalar(x: f64, d: &AttrDef, k: f64) -> Value {
    match d.kind {
        AttrKind::Bool => Value::Bool(x != 0.0),
        AttrKind::Int => Value::Int(x as i64),
        AttrKind::Enum => {
            let index = x as i64;
            Value::Enum(EnumValue {
                index,
                name: d.enum_name(index).map(str::to_string),
            })
        }
        AttrKind::Float => Value::Float {
            value: if d.unit == UnitKind::None { x } else { x * k },
            unit: d.unit,
        },
        _ => Value::Untyped(vec![x]),
    }
}

/// How many elements the last index of a chunk's plug names (`ktv[0:457]`: 458,
/// `wl[0:9].w`: 10, `wl[3].w`: 1); `None` for a plug without an index.
fn plug_elements(plug: &[u8]) -> Option<usize> {
    let open = plug.iter().rposition(|&b| b == b'[')?;
    let close = open + plug.get(open..)?.iter().position(|&b| b == b']')?;
    let inside = std::str::from_utf8(plug.get(open + 1..close)?).ok()?;
    let (a, b) = inside.split_once(':').unwrap_or((inside, inside));
    let (a, b): (usize, usize) = (a.parse().ok()?, b.parse().ok()?);
    b.checked_sub(a)?.checked_add(1)
}

/// Whether a `DBLE` chunk sets a multi leaf over a range of its parent's elements
/// (`wl[0:9].w`, the leaf `w` itself a multi, without an index): a sparse multi.
fn sparse_leaf(chunk: &AttrChunk<'_>, def: Option<&AttrDef>) -> bool {
    def.is_some_and(|d| d.multi) && chunk.plug.last() != Some(&b']') && chunk.plug.contains(&b'[')
}

/// Whether a sparse multi's chunk (`wl[0:n].w`) is exactly, for each of the plug's
/// elements, a 32-bit count, then that many 32-bit indices each followed by its double.
fn is_sparse_layout(chunk: &AttrChunk<'_>) -> bool {
    let Some(n) = plug_elements(chunk.plug) else {
        return false;
    };
    let p = chunk.payload;
    let mut at = 0usize;
    for _ in 0..n {
        let Some(b) = p.get(at..at + 4) else {
            return false;
        };
        let k = u32::from_be_bytes([b[0], b[1], b[2], b[3]]) as usize;
        match k.checked_mul(12).and_then(|x| x.checked_add(4 + at)) {
            Some(next) if next <= p.len() => at = next,
            _ => return false,
        }
    }
    at == p.len()
}

/// A sparse multi's payload (checked by [`is_sparse_layout`]) as the numbers its `.ma`
/// statement writes: per element the count, then each entry's index and value.
fn sparse_numbers(p: &[u8]) -> Vec<f64> {
    let mut out = Vec::with_capacity(p.len() / 6);
    let mut at = 0usize;
    let u32_at = |at: usize| {
        p.get(at..at + 4)
            .map_or(0, |b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    };
    while at + 4 <= p.len() {
        let k = u32_at(at) as usize;
        out.push(k as f64);
        at += 4;
        for _ in 0..k {
            out.push(f64::from(u32_at(at)));
            out.extend(p.get(at + 4..at + 12).map(f64s).unwrap_or_default());
            at += 12;
        }
    }
    out
}

/// How one child of a compound element is stored: a tick count of `usize` bytes at
/// `u64` ticks a second, or a double; each times its unit factor to the file's units.
#[derive(Debug, Clone, Copy)]
enum TimedColumn {
    Ticks(usize, u64, f64),
    Double(f64),
}

/// The children's layout of a compound multi's chunk whose children include a `time`
/// (an animation curve's `ktv[0:n]`: per key the time as a tick count, then the value),
/// when the payload is exactly the plug's elements of it; `None` for any other compound
/// or payload (32-bit counts without a `TDUR`, as [`ValueContext::tick_layout`]).
fn timed_columns(
    chunk: &AttrChunk<'_>,
    def: Option<&AttrDef>,
    ctx: &ValueContext<'_>,
) -> Option<Vec<TimedColumn>> {
    let (def, node_type) = (def?, ctx.node_type?);
    let (width, rate) = ctx.tick_layout(8);
    let mut cols = Vec::with_capacity(def.children.len());
    let mut bytes = 0usize;
    for c in &def.children {
        let c = ctx.schema.attribute(node_type, c)?;
        let k = to_file(c.unit, ctx.units);
        let col = match c.type_name.as_str() {
            "time" => TimedColumn::Ticks(width, rate, k),
            "double" | "doubleLinear" | "doubleAngle" => TimedColumn::Double(k),
            _ => return None,
        };
        bytes += if let TimedColumn::Ticks(w, ..) = col {
            w
        } else {
            8
        };
        cols.push(col);
    }
    let any_time = cols.iter().any(|c| matches!(c, TimedColumn::Ticks(..)));
    let n = plug_elements(chunk.plug)?;
    (any_time && bytes > 0 && n.checked_mul(bytes) == Some(chunk.payload.len())).then_some(cols)
}

/// The numbers of a compound multi's chunk laid out as [`timed_columns`] found: times
/// in the file's time unit, values in its units.
fn timed_numbers(p: &[u8], cols: &[TimedColumn]) -> Vec<f64> {
    let mut out = Vec::with_capacity(p.len() / 6);
    let mut at = 0usize;
    'elements: while at < p.len() {
        for c in cols {
            let (w, x) = match *c {
                TimedColumn::Ticks(w, rate, k) => match p.get(at..at + w) {
                    Some(b) => (
                        w,
                        seconds_of(b, (w, rate)).first().copied().unwrap_or(0.0) * k,
                    ),
                    None => break 'elements,
                },
                TimedColumn::Double(k) => match p.get(at..at + 8) {
                    Some(b) => (8, f64s(b).first().copied().unwrap_or(0.0) * k),
                    None => break 'elements,
                },
            };
            out.push(x);
            at += w;
        }
    }
    out
}

/// The multi's size of a `FLGS` chunk (`setAttr -s N`).
pub fn size(chunk: &AttrChunk<'_>) -> Option<u32> {
    let p = chunk.payload;
    (chunk.kind() == ChunkKind::Size || chunk.flags & 0x08 != 0)
        .then(|| p.get(..4))
        .flatten()
        .map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_values_are_tick_counts_both_ways() {
        let units = Units::default();
        let old = ValueContext::new(Schema::builtin(), Some("time"), &units);
        let new = old.with_ticks(Some(141_120_000));
        // Frame 1 at film (24 fps): 250 ticks of 1/6000 s, or 5880000 of 1/141120000 s.
        let four = 250i32.to_be_bytes();
        let eight = 5_880_000i64.to_be_bytes();
        assert_eq!(ticks_to_seconds(&four, &old), Some(vec![1.0 / 24.0]));
        assert_eq!(ticks_to_seconds(&four, &new), Some(vec![1.0 / 24.0]));
        assert_eq!(ticks_to_seconds(&eight, &new), Some(vec![1.0 / 24.0]));
        // Without a TDUR, 8 bytes are two 32-bit counts (a time multi's elements).
        assert_eq!(ticks_to_seconds(&eight, &old).map(|v| v.len()), Some(2));
        assert_eq!(ticks_to_seconds(&[0; 3], &new), None);
        assert_eq!(
            seconds_to_ticks(&[1.0 / 24.0], 4, &new),
            Some(four.to_vec())
        );
        assert_eq!(
            seconds_to_ticks(&[1.0 / 24.0], 8, &new),
            Some(eight.to_vec())
        );
        assert_eq!(seconds_to_ticks(&[1e9], 4, &old), None);
        let def = Schema::builtin().attribute("time", "o");
        assert!(is_time(def));
        assert!(!is_time(Schema::builtin().attribute("transform", "tx")));
    }

    fn chunk<'a>(tag: &[u8; 4], plug: &'a [u8], payload: &'a [u8]) -> AttrChunk<'a> {
        AttrChunk {
            offset: 0,
            tag: Tag::new(tag),
            plug,
            flags: 0x20,
            payload,
            payload_offset: 0,
        }
    }

    fn numbers_of(c: &AttrChunk<'_>, node_type: &str) -> Vec<f64> {
        let units = Units::default();
        let ctx = ValueContext::new(Schema::builtin(), Some(node_type), &units);
        match decode(c, &ctx) {
            Ok(Some(Value::Untyped(v))) => v,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn sparse_multis_decode_as_their_ma_numbers() {
        // `wl[0:1].w`: element 0 has 2 entries (index 0: 0.25, index 3: 0.75), element 1
        // has 1 (index 1: 1.0): per element a 32-bit count, then index and double.
        let mut p = Vec::new();
        p.extend(2u32.to_be_bytes());
        p.extend(0u32.to_be_bytes());
        p.extend(0.25f64.to_be_bytes());
        p.extend(3u32.to_be_bytes());
        p.extend(0.75f64.to_be_bytes());
        p.extend(1u32.to_be_bytes());
        p.extend(1u32.to_be_bytes());
        p.extend(1.0f64.to_be_bytes());
        let c = chunk(b"DBLE", b"wl[0:1].w", &p);
        assert_eq!(
            numbers_of(&c, "skinCluster"),
            vec![2.0, 0.0, 0.25, 3.0, 0.75, 1.0, 1.0, 1.0]
        );
        // A whole number of doubles (one entry in each of two elements: 16 bytes each) is
        // still sparse when the leaf is a multi.
        let mut q = Vec::new();
        for (i, w) in [(2u32, 1.0f64), (0, 0.5)] {
            q.extend(1u32.to_be_bytes());
            q.extend(i.to_be_bytes());
            q.extend(w.to_be_bytes());
        }
        let c = chunk(b"DBLE", b"wl[0:1].w", &q);
        assert_eq!(
            numbers_of(&c, "skinCluster"),
            vec![1.0, 2.0, 1.0, 1.0, 0.0, 0.5]
        );
        // Counts that overrun the payload (and not a whole number of doubles): bytes.
        let c = chunk(b"DBLE", b"wl[0:2].w", &p[..p.len() - 2]);
        let units = Units::default();
        let ctx = ValueContext::new(Schema::builtin(), Some("skinCluster"), &units);
        assert!(matches!(decode(&c, &ctx), Ok(Some(Value::Opaque(_)))));
    }

    #[test]
    fn a_lone_32_bit_double_chunk_is_a_tick_count() {
        // `rigidSolver1.stm` (Maya 8.5 to 2010; the schema's `startTime`, a time): 250 ticks
        // of 1/6000 s, frame 1 at film; written in the file's time unit.
        let ticks = 250u32.to_be_bytes();
        let c = chunk(b"DBLE", b"stm", &ticks);
        let units = Units::default();
        let ctx = ValueContext::new(Schema::builtin(), Some("rigidSolver"), &units);
        match decode(&c, &ctx) {
            Ok(Some(Value::Float { value, unit })) => {
                assert_eq!((value, unit), (1.0, UnitKind::Time));
            }
            other => panic!("{other:?}"),
        }
        // Without a definition (an attribute no schema has) the same 4 bytes are a tick
        // count too.
        let c = chunk(b"DBLE", b"zzstm", &ticks);
        assert_eq!(numbers_of(&c, "rigidSolver"), vec![1.0]);
        // 6 or 12 bytes of an undefined attribute: not confirmed, kept as bytes.
        for n in [6, 12] {
            let p = vec![0u8; n];
            let c = chunk(b"DBLE", b"zzstm", &p);
            assert!(
                matches!(decode(&c, &ctx), Ok(Some(Value::Opaque(_)))),
                "{n}"
            );
        }
    }

    #[test]
    fn animation_keys_of_32_bit_files_are_ticks_and_doubles() {
        // `ktv[0:1]` of an animCurveTA without a TDUR: per key a 32-bit tick count (1/6000
        // s) and the value in radians; written in frames (film) and degrees.
        let mut p = Vec::new();
        for (t, v) in [(250_250i32, 0.0f64), (252_750, std::f64::consts::PI)] {
            p.extend(t.to_be_bytes());
            p.extend(v.to_be_bytes());
        }
        let c = chunk(b"CMPD", b"ktv[0:1]", &p);
        let v = numbers_of(&c, "animCurveTA");
        assert_eq!(v.len(), 4);
        assert!(
            (v[0] - 1001.0).abs() < 1e-9 && (v[2] - 1011.0).abs() < 1e-9,
            "{v:?}"
        );
        assert!(v[1] == 0.0 && (v[3] - 180.0).abs() < 1e-9, "{v:?}");
        // 16 bytes a key (Maya 8.5's doubles): not this layout, doubles as before.
        let q = [0u8; 32];
        let c = chunk(b"CMPD", b"ktv[0:1]", &q);
        assert_eq!(numbers_of(&c, "animCurveTA").len(), 4);
    }
}
