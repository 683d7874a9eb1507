//! The `MESH` chunk of a Maya binary scene (a mesh shape's `.o` / `.ci` data): decoded into
//! the shape's own `.ma` statements — `.vt` (vertices), `.ed` (edges), `.fc` (polyFaces
//! with the `mu` UV ids) and the empty `dataPolyComponent` lists `.cd`/`.cvd`/`.pd[i]`/
//! `.hfd` Maya writes beside them — rendered by the one setAttr renderer
//! ([`set_attr_into`]) with Maya's own split (`setAttr -s 1837 ".vt"` then `.vt[0:165]`
//! ..., 166 elements or 500 faces a statement; `-type "polyFaces"` on the first `.fc`
//! statement only, as Maya's `.fc[500:999]`). One chunk writes several plugs, so it has
//! its own hook in [`super::convert`] rather than one [`crate::value::Value`].
//!
//! Payload (big-endian, after the plug and the flags byte), checked against the three
//! meshes of the `rig_example_02` pair (every value equal to the `.ma` twin) and parsed to
//! the last byte on the corpus meshes:
//!
//! | part | layout |
//! | --- | --- |
//! | vertices | u32 float count (3 per vertex), f32 x y z (the `.vt` values) |
//! | edges | u32 index count (2 per edge), u32 start and end vertex; the start's bit 31 set: a hard edge (`.ed` third number 0) |
//! | faces | u32 count (one per face vertex, `-ch`), u32 edge id; bit 31: walked backwards (`-(e+1)`), bits 30 and 29 together: the face's last edge |
//! | normals | u32 float count, f32 x y z (1e20: unset), then (when the count is not 0) a u32 0: the `.n` array as Maya's `.ma` writes it ([`Mesh::normals`]), one normal per shared normal (a vertex and its faces joined by soft edges, in order of first use), not per face-vertex; written between `.ed` and `.fc` |
//! | UV sets | u32 set count (only 1 confirmed), then per set u32 0 (its index: only 0 confirmed), name NUL (= `.uvst[0].uvsn`), u32 float count, f32 u v (= the `.uvst[0].uvsp` chunks the node also has), u32 id count (= face vertices), u32 UV id per face vertex (the `mu 0` lists) |
//! | tail | all zero: 8 bytes (Maya 8.5: nothing written), 16 (2012-2015: empty `.cd` `.cvd` `.hfd`, the twin's), 20 (2016+: also `.pd[0]`, as every 2016+ `.ma` writes) |
//! | component tags | Maya 2022+, after the 20 zero bytes: `gtag` NUL, u32 tag count, per tag its name NUL and a `CMP#` component list ([`super::geometry`]); equal to the node's own `gtag[i].gtagnm` / `.gtagcmp` chunks (all 4 corpus meshes checked), which write them: nothing more is written |
//!
//! Anything else stays opaque and is reported with its byte offset ([`Decoded::Unconfirmed`]):
//! a normals count that is not of triples or a non-zero word after the normals,
//! several or re-indexed UV sets, other face or edge bits (holes `h` are not confirmed),
//! UV ids past the UVs, a tail that is neither all zero nor followed by component tags
//! of confirmed kinds and in-range indices. The vertices are centimetres in the chunk (a
//! foot-unit file's mesh is byte for byte its cm twin's) and printed in the file's linear
//! unit, as Maya's `.ma` does (a Maya 2023 foot-unit `.ma`: its mesh's `.vt` + `.pt`
//! bounding box is centred on the transform's `.rp`, a double in feet); the digits are a
//! mesh point's of the f32 nearest the converted value (no non-cm twin confirms the last
//! digit). Every count is checked against the bytes left before anything is allocated;
//! errors name the payload offset.

use crate::ascii::format::{Stmt, Style, Token};
use crate::ascii::value::write::element_stmts_with;
use crate::ascii::value::ComponentList;
use crate::ascii::value::{set_attr_into, SetAttr, StmtSink, WriteOptions};
use crate::error::{Error, Result};
use crate::units::LinearUnit;
use crate::value::data::{PolyComponentData, PolyFaces};
use crate::value::plug::{Index, Segment};
use crate::value::{Column, ColumnKind, Elements, Numbers, PlugPath, UnitKind, Value};

use super::file::AttrChunk;
use super::value::{maya_f32s, Reader};

/// A decoded `MESH` chunk.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// x y z per vertex in the file's linear unit (the chunk holds centimetres): the f32s
    /// as the `.ma` reader gives Maya's spelling of them (`2.34218884`,
    /// [`crate::ascii::text::format_f32_maya_into`]).
    pub vertices: Vec<f64>,
    /// Start vertex, end vertex and smooth flag (`.ed`'s third number) per edge.
    pub edges: Vec<(u32, u32, bool)>,
    /// The faces, one loop each, with the UV ids of set 0.
    pub faces: PolyFaces,
    /// The empty component lists (attribute, component) the all-zero tail stands for.
    pub lists: &'static [(&'static str, &'static str)],
    /// The component tags (name, components) after the lists, Maya 2022+: the node's
    /// `gtag[i].gtagnm` / `.gtagcmp` chunks hold the same and write them, so the mesh
    /// statements do not.
    pub tags: Vec<(Vec<u8>, ComponentList)>,
    /// `.n`: x y z per normal as the `.ma` reader gives Maya's `%.8g` spelling of the
    /// file's f32s (1e20: unset, a normal Maya computes itself); empty when the block's
    /// count is 0. One normal per shared normal of the mesh (a vertex and the faces around
    /// it joined by soft edges, in order of first use by the face-vertices), as Maya's own
    /// `.ma` `.n` array, not one per face-vertex (NOTES-mb.md "Phase 7r").
    pub normals: Vec<f64>,
}

/// What a `MESH` chunk holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Decoded {
    Mesh(Box<Mesh>),
    /// A variant no pair or structural check confirms: kept opaque, reported.
    Unconfirmed {
        /// File offset of the first byte not understood.
        offset: u64,
        what: String,
    },
}

const END: u32 = 0x6000_0000;

/// A coordinate in centimetres as the f32 of the file's unit (`k`: cm to that unit), the
/// value Maya's `.ma` spells with a mesh point's digits.
fn in_unit(x: f32, k: f64) -> f32 {
    if k == 1.0 {
        x
    } else {
        (f64::from(x) * k) as f32
    }
}
const REVERSED: u32 = 0x8000_0000;

/// A decoded chunk and the bytes of its vertex coordinates and normals (f32 x y z each).
type WithBytes<'c> = (Decoded, &'c [u8], &'c [u8]);

fn unconfirmed<'c>(r: &Reader<'_>, at: usize, what: String) -> Result<WithBytes<'c>> {
    Ok((
        Decoded::Unconfirmed {
            offset: r.base + at as u64,
            what,
        },
        &[],
        &[],
    ))
}

fn be_u32s(b: &[u8]) -> Vec<u32> {
    b.chunks_exact(4)
        .map(|c| u32::from_be_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// A u32 count and that many u32s.
fn words(r: &mut Reader<'_>, what: &str) -> Result<Vec<u32>> {
    let n = r.count(4, what)?;
    Ok(be_u32s(r.take(n * 4, what)?))
}

/// A count of 32-bit numbers that come in groups of `per` (x y z, start end ...).
fn grouped_count(r: &mut Reader<'_>, per: usize, what: &str) -> Result<usize> {
    let at = r.pos;
    let n = r.count(4, what)?;
    if n % per != 0 {
        return Err(Error::format(
            r.base + at as u64,
            format!("a count of {what} (a multiple of {per})"),
            n.to_string(),
        ));
    }
    Ok(n)
}

/// Decodes a `MESH` chunk of a file whose linear unit is `unit`.
pub fn decode(chunk: &AttrChunk<'_>, unit: LinearUnit) -> Result<Decoded> {
    decode_with(chunk, unit, true).map(|(d, ..)| d)
}

/// [`decode`], and the vertex coordinates' and normals' bytes (f32 x y z, big-endian);
/// `values: false` leaves [`Mesh::vertices`] and [`Mesh::normals`] empty (they are written
/// from their bytes, or only counted), every count and check the same.
fn decode_with<'c>(chunk: &AttrChunk<'c>, unit: LinearUnit, values: bool) -> Result<WithBytes<'c>> {
    let mut r = Reader {
        data: chunk.payload,
        pos: 0,
        base: chunk.payload_offset,
    };
    // The file holds centimetres (a foot-unit file's mesh is byte for byte its cm twin's);
    // the `.ma` prints the file's unit.
    let k = 1.0 / unit.to_cm();
    let n = grouped_count(&mut r, 3, "x y z vertex coordinates")?;
    let coordinates = r.take(n * 4, "vertex coordinates")?;
    let vertices = if !values {
        Vec::new()
    } else if k == 1.0 {
        maya_f32s(coordinates, true)
    } else {
        coordinates
            .chunks_exact(4)
            .map(|c| {
                let x = in_unit(f32::from_be_bytes([c[0], c[1], c[2], c[3]]), k);
                crate::ascii::text::maya_f32_value(x, true)
            })
            .collect()
    };
    let vertex_count = n / 3;

    let at = r.pos;
    let n = grouped_count(&mut r, 2, "edge start and end vertices")?;
    let ends = be_u32s(r.take(n * 4, "edge vertex indices")?);
    let mut edges = Vec::with_capacity(ends.len() / 2);
    for (i, pair) in ends.chunks_exact(2).enumerate() {
        let (start, end) = (pair[0] & !REVERSED, pair[1]);
        if start as usize >= vertex_count || end as usize >= vertex_count {
            return Err(Error::format(
                r.base + (at + 4 + 8 * i) as u64,
                format!("an edge between two of the {vertex_count} vertices"),
                format!("{start} {end}"),
            ));
        }
        edges.push((start, end, pair[0] & REVERSED == 0));
    }

    let at = r.pos;
    let entries = words(&mut r, "face edge ids")?;
    let mut faces = PolyFaces {
        loop_starts: vec![0],
        face_starts: vec![0],
        ..PolyFaces::default()
    };
    faces.edges.reserve(entries.len());
    for (i, &x) in entries.iter().enumerate() {
        let edge = x & 0x1fff_ffff;
        let here = at + 4 + 4 * i;
        if edge as usize >= edges.len() {
            return Err(Error::format(
                r.base + here as u64,
                format!("an edge id below {}", edges.len()),
                edge.to_string(),
            ));
        }
        let id = edge as i32;
        faces
            .edges
            .push(if x & REVERSED != 0 { -id - 1 } else { id });
        match x & END {
            0 => {}
            END => {
                faces.loop_starts.push(faces.edges.len() as u32);
                faces.face_starts.push(faces.loop_starts.len() as u32 - 1);
            }
            bits => return unconfirmed(&r, here, format!("face edge bits {bits:#x}")),
        }
    }
    if faces.loop_starts.last().copied() != Some(faces.edges.len() as u32) {
        return unconfirmed(&r, r.pos, "a face whose last edge is not marked".into());
    }

    // Normals (`.n`): a float count (x y z each), the floats, then (when there are any)
    // a u32 0. Written as they are, one `.n` element per triple, as Maya's `.ma` does.
    let at = r.pos;
    let n = r.count(4, "normal coordinates")?;
    let normal_bytes = r.take(n * 4, "normal coordinates")?;
    if n % 3 != 0 {
        return unconfirmed(
            &r,
            at,
            format!("{n} normal coordinates (not x y z triples)"),
        );
    }
    if n > 0 {
        let after = r.pos;
        if r.u32()? != 0 {
            return unconfirmed(&r, after, "a word after the normals that is not 0".into());
        }
    }
    let normals = if values {
        maya_f32s(normal_bytes, false)
    } else {
        Vec::new()
    };
    let at = r.pos;
    let sets = r.u32()?;
    if sets != 1 {
        return unconfirmed(&r, at, format!("{sets} UV sets"));
    }
    let at = r.pos;
    if r.u32()? != 0 {
        return unconfirmed(&r, at, "a UV set index other than 0".into());
    }
    r.cstr()?;
    let uv_floats = grouped_count(&mut r, 2, "u v coordinates")?;
    r.take(uv_floats * 4, "UV coordinates")?;
    let at = r.pos;
    let ids = words(&mut r, "UV ids")?;
    if ids.len() != entries.len() {
        return Err(Error::format(
            r.base + at as u64,
            format!("one UV id per face vertex ({})", entries.len()),
            ids.len().to_string(),
        ));
    }
    if let Some(i) = ids.iter().position(|&u| u as usize >= uv_floats / 2) {
        return unconfirmed(
            &r,
            at + 4 + 4 * i,
            format!("a UV id past the {} UVs", uv_floats / 2),
        );
    }
    faces.uv_sets = vec![(0, ids.iter().map(|&u| u as i32).collect())];

    // The all-zero lists, then (Maya 2022+) the component tags `gtag`.
    let tail = &r.data[r.pos..];
    let lists_len = if tail.get(20..25) == Some(b"gtag\0".as_slice()) {
        20
    } else {
        tail.len()
    };
    let zero = tail[..lists_len].iter().all(|&b| b == 0);
    let lists: &'static [(&str, &str)] = match (zero, lists_len) {
        (true, 8) => &[],
        (true, 16) => &[("cd", "Edge"), ("cvd", "Vertex"), ("hfd", "Face")],
        (true, 20) => &[
            ("cd", "Edge"),
            ("cvd", "Vertex"),
            ("pd[0]", "UV"),
            ("hfd", "Face"),
        ],
        _ => {
            return unconfirmed(
                &r,
                r.pos,
                format!(
                    "a mesh tail of {} bytes that is not 8, 16 or 20 zero bytes",
                    tail.len()
                ),
            )
        }
    };
    r.pos += lists_len;
    let mut tags = Vec::new();
    if r.pos < r.data.len() {
        r.pos += 5;
        let counts = [vertex_count, edges.len(), faces.face_count()];
        match component_tags(&mut r, counts)? {
            Ok(t) => tags = t,
            Err(at) => return unconfirmed(&r, at, "a component tag not confirmed".into()),
        }
    }
    let mesh = Mesh {
        vertices,
        edges,
        faces,
        lists,
        tags,
        normals,
    };
    Ok((Decoded::Mesh(Box::new(mesh)), coordinates, normal_bytes))
}

/// A mesh's component tags: (name, components).
type Tags = Vec<(Vec<u8>, ComponentList)>;

/// The component tags after `gtag\0`: u32 count, per tag its name NUL and a `CMP#`
/// component list (the node's own `gtag[i].gtagnm` / `.gtagcmp` chunks hold the same, and
/// write them). `Err(offset)` when a list has a kind [`super::geometry`] does not confirm,
/// an index past the mesh's `counts` (vertices, edges, faces) or bytes after the last tag.
fn component_tags(
    r: &mut Reader<'_>,
    counts: [usize; 3],
) -> Result<std::result::Result<Tags, usize>> {
    // Smallest tag: an empty name and a group count.
    let n = r.count(5, "component tags")?;
    let mut tags = Vec::with_capacity(n);
    for _ in 0..n {
        let name = r.cstr()?.to_vec();
        let at = r.pos;
        let Some(list) = super::geometry::component_list(r)? else {
            return Ok(Err(at));
        };
        let inside = list.components.iter().all(|c| {
            let count = match c.name.as_str() {
                "vtx" => counts[0],
                "e" => counts[1],
                "f" => counts[2],
                _ => 0,
            };
            c.indices.iter().all(|i| match *i {
                Index::Single(a) | Index::Range(_, a) => (a as usize) < count,
                Index::All => true,
            })
        });
        if !inside {
            return Ok(Err(at));
        }
        tags.push((name, list));
    }
    if r.pos != r.data.len() {
        return Ok(Err(r.pos));
    }
    Ok(Ok(tags))
}

/// `.name` or `.name[i]` (`pd[0]`).
fn plug(text: &str) -> PlugPath {
    let text = text.trim_start_matches('.');
    let (name, indices) = match text.split_once('[') {
        Some((n, i)) => (
            n,
            i.trim_end_matches(']')
                .parse()
                .map(|i| vec![Index::Single(i)])
                .unwrap_or_default(),
        ),
        None => (text, Vec::new()),
    };
    PlugPath {
        node: None,
        segments: vec![Segment {
            name: name.to_string(),
            indices,
        }],
    }
}

fn columns(kind: ColumnKind, n: usize) -> Vec<Column> {
    (0..n)
        .map(|i| Column {
            name: i.to_string(),
            kind,
            unit: UnitKind::None,
        })
        .collect()
}

/// `setAttr -s N ".name"` (and `-ch`) alone, as Maya writes before a split value.
fn size_stmt<S: StmtSink + ?Sized>(
    sink: &mut S,
    name: &str,
    size: u64,
    capacity: Option<u64>,
    style: &Style,
) {
    SetAttr {
        size: Some(size),
        capacity_hint: capacity,
        ..SetAttr::empty(plug(name))
    }
    .write_into(sink, style);
}

/// One value of the mesh at `name`, through the one setAttr renderer.
fn set<S: StmtSink + ?Sized>(
    sink: &mut S,
    name: &str,
    value: &Value,
    opts: &WriteOptions,
    style: &Style,
) {
    let p = plug(name);
    let text = if sink.tokens() {
        p.to_string()
    } else {
        String::new()
    };
    set_attr_into(sink, &p, &text, value, opts, style);
}

/// The numbers of [`elements`]: built, or a mesh's f32 coordinates as the file has them
/// (written from their bytes with Maya's digits, [`Token::F32`]).
enum Triples<'a> {
    Numbers(Numbers),
    /// The bytes and the factor from centimetres to the file's unit (1 for normals).
    F32(&'a [u8], f64),
}

/// Triples (x y z, or start end smooth) at `name`, split as Maya does: one statement with
/// `-s` when they fit (166 triples), else a size statement and the ranges.
fn elements<S: StmtSink + ?Sized>(
    sink: &mut S,
    name: &str,
    type_name: &str,
    data: Triples<'_>,
    kind: ColumnKind,
    style: &Style,
) {
    let width = 3;
    let (count, data, raw) = match data {
        Triples::Numbers(d) => (d.len() / width, d, None),
        Triples::F32(b, k) => (
            b.len() / (4 * width),
            Numbers::Float(Vec::new()),
            Some((b, k)),
        ),
    };
    let per = 500 / width;
    let e = Elements {
        type_name: type_name.into(),
        typed: false,
        ranges: vec![(0, count.saturating_sub(1) as u64)],
        count,
        width,
        columns: columns(kind, width),
        data,
    };
    let mut opts = WriteOptions::default();
    if count > per {
        size_stmt(sink, name, count as u64, None, style);
    } else {
        opts.size = Some(count as u64);
    }
    if count == 0 {
        return;
    }
    match raw {
        None => set(sink, name, &Value::Elements(Box::new(e)), &opts, style),
        // What `set` writes for these elements, each value from its 4 bytes.
        Some((b, k)) => element_stmts_with(sink, &plug(name), &e, &opts, |sink, range| {
            let bytes = b.get(range.start * 12..range.end * 12).unwrap_or_default();
            for c in bytes.chunks_exact(4) {
                sink.arg(Token::F32 {
                    value: in_unit(f32::from_be_bytes([c[0], c[1], c[2], c[3]]), k),
                    point: true,
                });
            }
        }),
    }
}

/// `.n` as Maya's `.ma` writes a mesh's normals: `-type "float3"` on every statement, 166
/// normals a statement (`setAttr -s 13530 ".n"` then `setAttr ".n[0:165]" -type "float3"
/// ...`; one `setAttr -s 3 ".n[0:2]" -type "float3"` when they fit), each f32 `%.8g`
/// (`1e+20` unset). Nothing when there are none.
fn normal_stmts<S: StmtSink + ?Sized>(sink: &mut S, data: Triples<'_>, style: &Style) {
    let count = match &data {
        Triples::Numbers(d) => d.len() / 3,
        Triples::F32(b, _) => b.len() / 12,
    };
    if count == 0 {
        return;
    }
    let per = 500 / 3;
    let mut opts = WriteOptions::default();
    if count > per {
        size_stmt(sink, ".n", count as u64, None, style);
    } else {
        opts.size = Some(count as u64);
    }
    let p = plug(".n");
    for first in (0..count).step_by(per) {
        let len = per.min(count - first);
        let e = Elements {
            type_name: "float3".into(),
            typed: true,
            ranges: vec![(first as u64, (first + len - 1) as u64)],
            count: len,
            width: 3,
            columns: columns(ColumnKind::Float, 3),
            data: Numbers::Float(Vec::new()),
        };
        element_stmts_with(sink, &p, &e, &opts, |sink, range| {
            let (a, b) = (3 * (first + range.start), 3 * (first + range.end));
            match &data {
                Triples::F32(bytes, _) => {
                    let bytes = bytes.get(4 * a..4 * b).unwrap_or_default();
                    for c in bytes.chunks_exact(4) {
                        sink.arg(Token::F32 {
                            value: f32::from_be_bytes([c[0], c[1], c[2], c[3]]),
                            point: false,
                        });
                    }
                }
                Triples::Numbers(Numbers::Float(v)) => {
                    for x in v.get(a..b).unwrap_or_default() {
                        sink.arg(Token::Float(*x));
                    }
                }
                Triples::Numbers(_) => {}
            }
        });
    }
}

impl Mesh {
    /// The shape's setAttr statements for this mesh, in Maya's order and split.
    pub fn statements(&self, style: &Style) -> Vec<Stmt> {
        let mut out = Vec::new();
        self.clone().write_into(&mut out, style);
        out
    }

    /// [`Self::statements`] sent to `sink` (the converter's `.ma` bytes, or a count of
    /// statements), rendered as they go, nothing built in between.
    pub fn write_into<S: StmtSink + ?Sized>(self, sink: &mut S, style: &Style) {
        self.write_with(None, sink, style);
    }

    /// [`Self::write_into`], the vertices and normals from `bytes` (their f32s in the
    /// file, and the factor from centimetres to the file's unit for the vertices) when
    /// given, else from [`Self::vertices`] and [`Self::normals`].
    fn write_with<S: StmtSink + ?Sized>(
        self,
        bytes: Option<(&[u8], &[u8], f64)>,
        sink: &mut S,
        style: &Style,
    ) {
        let Mesh {
            vertices,
            edges,
            faces,
            lists,
            normals,
            ..
        } = self;
        let (vt, n) = match bytes {
            Some((v, n, k)) => (Triples::F32(v, k), Triples::F32(n, 1.0)),
            None => (
                Triples::Numbers(Numbers::Float(vertices)),
                Triples::Numbers(Numbers::Float(normals)),
            ),
        };
        elements(sink, ".vt", "float3", vt, ColumnKind::Float, style);
        let ed: Vec<i64> = edges
            .iter()
            .flat_map(|&(a, b, smooth)| [i64::from(a), i64::from(b), i64::from(smooth)])
            .collect();
        elements(
            sink,
            ".ed",
            "long3",
            Triples::Numbers(Numbers::Int(ed)),
            ColumnKind::Int,
            style,
        );
        normal_stmts(sink, n, style);
        let count = faces.face_count();
        if count > 0 {
            let mut opts = WriteOptions::default();
            let capacity = faces.edges.len() as u64;
            if count > 500 {
                size_stmt(sink, ".fc", count as u64, Some(capacity), style);
                opts.capacity_on_size = true;
            } else {
                opts.size = Some(count as u64);
            }
            set(
                sink,
                ".fc",
                &Value::PolyFaces(Box::new(faces)),
                &opts,
                style,
            );
        }
        for (name, component) in lists {
            let v = Value::DataPolyComponent(Box::new(PolyComponentData {
                format: "Index_Data".into(),
                component: (*component).into(),
                indices: Vec::new(),
                values: Vec::new(),
            }));
            set(sink, name, &v, &WriteOptions::default(), style);
        }
    }
}

/// A `MESH` chunk's statements sent to `sink` (the converter's `.ma` bytes, the vertex
/// coordinates written from their bytes; or only counted when the sink takes no tokens),
/// or where and why it is not decoded (the converter reports it). A written mesh may
/// come with where and what of it is not written, also reported: nothing at present (every
/// part of a decoded chunk is written).
pub fn write_into<S: StmtSink + ?Sized>(
    chunk: &AttrChunk<'_>,
    unit: LinearUnit,
    sink: &mut S,
    style: &Style,
) -> std::result::Result<Option<(u64, String)>, (u64, String)> {
    match decode_with(chunk, unit, false) {
        Ok((Decoded::Mesh(m), coordinates, normals)) => {
            m.write_with(
                Some((coordinates, normals, 1.0 / unit.to_cm())),
                sink,
                style,
            );
            Ok(None)
        }
        Ok((Decoded::Unconfirmed { offset, what }, ..)) => Err((
            offset,
            format!("mesh data with {what} at byte {offset}, a layout not confirmed yet"),
        )),
        Err(e) => Err((chunk.offset, e.to_string())),
    }
}

/// The statements of a `MESH` chunk, or where and why it is not decoded.
pub fn to_stmts(
    chunk: &AttrChunk<'_>,
    unit: LinearUnit,
    style: &Style,
) -> std::result::Result<Vec<Stmt>, (u64, String)> {
    let mut out = Vec::new();
    write_into(chunk, unit, &mut out, style)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iff::Tag;

    fn chunk(payload: &[u8]) -> AttrChunk<'_> {
        AttrChunk {
            offset: 100,
            tag: Tag(*b"MESH"),
            plug: b"o",
            flags: 0x20,
            payload,
            payload_offset: 120,
        }
    }

    fn be(words: &[u32]) -> Vec<u8> {
        words.iter().flat_map(|w| w.to_be_bytes()).collect()
    }

    /// One triangle: 3 vertices, 3 edges, one face, 3 UVs, `tail` zero bytes.
    fn triangle(tail: usize) -> Vec<u8> {
        let mut p = be(&[9]);
        for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            p.extend(v.to_be_bytes());
        }
        p.extend(be(&[6, 0, 1, 0x8000_0001, 2, 2, 0]));
        p.extend(be(&[3, 0, 1, 2 | END]));
        p.extend(be(&[0, 1, 0]));
        p.extend(b"map1\0");
        p.extend(be(&[6]));
        p.extend(std::iter::repeat_n(0u8, 24));
        p.extend(be(&[3, 0, 1, 2]));
        p.extend(std::iter::repeat_n(0u8, tail));
        p
    }

    fn mesh(p: &[u8]) -> Mesh {
        match decode(&chunk(p), LinearUnit::Centimeter).unwrap() {
            Decoded::Mesh(m) => *m,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_triangle_gives_maya_statements() {
        let m = mesh(&triangle(16));
        assert_eq!(m.edges, vec![(0, 1, true), (1, 2, false), (2, 0, true)]);
        assert_eq!(m.faces.edges, vec![0, 1, 2]);
        let text: Vec<String> = m
            .statements(&Style::default())
            .iter()
            .map(|s| String::from_utf8(s.to_bytes(&Style::default())).unwrap())
            .collect();
        assert!(text[0].starts_with("setAttr -s 3 \".vt[0:2]\""), "{text:?}");
        assert!(
            text[1].starts_with("setAttr -s 3 \".ed[0:2]\""),
            "{}",
            text[1]
        );
        assert!(text[1].contains(" 0 1 1 1 2 0 2 0 1"), "{}", text[1]);
        assert!(text[2].starts_with("setAttr -s 1 -ch 3 \".fc[0]\" -type \"polyFaces\""));
        assert!(text[2].contains("f 3 0 1 2"), "{}", text[2]);
        assert!(text[2].contains("mu 0 3 0 1 2"), "{}", text[2]);
        assert_eq!(text.len(), 6);
        assert!(text[3].contains(".cd\" -type \"dataPolyComponent\" Index_Data Edge 0"));
        assert_eq!(mesh(&triangle(8)).lists.len(), 0);
        assert_eq!(mesh(&triangle(20)).lists.len(), 4);
    }

    /// The triangle's 20 zero bytes, then `gtag` and `tags` (name, CMDF face range).
    fn tagged(tags: &[(&str, u32, u32)]) -> Vec<u8> {
        let mut p = triangle(20);
        p.extend(b"gtag\0");
        p.extend(be(&[tags.len() as u32]));
        for (name, a, b) in tags {
            p.extend(name.as_bytes());
            p.push(0);
            p.extend(be(&[1]));
            p.extend(b"CMDF");
            p.extend(be(&[1, *a, *b]));
        }
        p
    }

    #[test]
    fn component_tags_decode_and_bad_ones_stay_opaque() {
        let m = mesh(&tagged(&[("top", 0, 0), ("all", 0, 0)]));
        assert_eq!(m.lists.len(), 4);
        let names: Vec<_> = m.tags.iter().map(|(n, _)| n.as_slice()).collect();
        assert_eq!(names, [b"top".as_slice(), b"all"]);
        assert_eq!(m.tags[0].1.components[0].text, "f[0]");
        // The statements are the untagged mesh's: the node's gtag chunks write the tags.
        let style = Style::default();
        assert_eq!(m.statements(&style), mesh(&triangle(20)).statements(&style));
        let opaque = |p: &[u8]| {
            matches!(
                decode(&chunk(p), LinearUnit::Centimeter),
                Ok(Decoded::Unconfirmed { .. })
            )
        };
        // A face past the mesh's one face, a byte after the last tag, an unknown kind.
        assert!(opaque(&tagged(&[("top", 0, 1)])));
        let mut p = tagged(&[("top", 0, 0)]);
        p.push(0);
        assert!(opaque(&p));
        let mut p = tagged(&[("top", 0, 0)]);
        let at = p.len() - 16;
        p[at..at + 4].copy_from_slice(b"CMDU");
        assert!(opaque(&p));
        // A billion declared tags: a located error.
        let mut p = triangle(20);
        p.extend(b"gtag\0");
        let at = p.len();
        p.extend(be(&[1_000_000_000]));
        let e = decode(&chunk(&p), LinearUnit::Centimeter).unwrap_err();
        assert_eq!(e.location().map(|l| l.offset), Some(120 + at as u64));
    }

    #[test]
    fn hostile_meshes_are_located_errors() {
        // A billion declared vertices in a 20-byte chunk.
        let mut p = be(&[1_000_000_002]);
        p.extend([0u8; 16]);
        let at = |p: &[u8]| {
            let e = decode(&chunk(p), LinearUnit::Centimeter).unwrap_err();
            e.location().map(|l| l.offset)
        };
        assert_eq!(at(&p), Some(120));
        // A billion edges, faces or UV ids after a valid start.
        let good = triangle(16);
        for word in [40usize, 68, 84, 101, 129] {
            let mut p = good.clone();
            p[word..word + 4].copy_from_slice(&1_000_000_000u32.to_be_bytes());
            let e = decode(&chunk(&p), LinearUnit::Centimeter);
            assert!(
                e.is_err() || matches!(e, Ok(Decoded::Unconfirmed { .. })),
                "{word}: {e:?}"
            );
        }
        // Truncated anywhere: an error or unconfirmed, never a panic.
        for n in 0..good.len() {
            let _ = decode(&chunk(&good[..n]), LinearUnit::Centimeter);
        }
        // An edge to a vertex that is not there.
        let mut p = good.clone();
        p[44..48].copy_from_slice(&7u32.to_be_bytes());
        assert_eq!(at(&p), Some(164));
    }

    /// A statement's text with its spacing and line breaks reduced to single spaces.
    fn one_line(b: &[u8]) -> String {
        String::from_utf8_lossy(b)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The triangle with a normals block of 3 normals (`set`: the first one's x is 0).
    fn with_normals(set: bool) -> Vec<u8> {
        let good = triangle(16);
        // The normals count is the u32 after the faces: 9 floats, 3 edges, 3 face edges.
        let at = 4 + 36 + 4 + 24 + 4 + 12;
        assert_eq!(good[at..at + 4], [0; 4]);
        let mut p = good[..at].to_vec();
        p.extend(be(&[9]));
        for i in 0..9 {
            let x = if set && i == 0 { 0.0f32 } else { 1e20 };
            p.extend(x.to_be_bytes());
        }
        p.extend(be(&[0]));
        p.extend(&good[at + 4..]);
        p
    }

    #[test]
    fn normals_are_written_as_maya_writes_n() {
        let style = Style::default();
        let text = |p: &[u8]| -> Vec<String> {
            let mut out = Vec::new();
            let left = write_into(&chunk(p), LinearUnit::Centimeter, &mut out, &style);
            assert_eq!(left, Ok(None));
            out.iter().map(|s| one_line(&s.to_bytes(&style))).collect()
        };
        // Unset normals (1e20) are written as they are, between `.ed` and `.fc`.
        let m = mesh(&with_normals(false));
        assert_eq!(m.normals, vec![1e20; 9]);
        let unset = text(&with_normals(false));
        assert_eq!(unset.len(), 7, "{unset:?}");
        assert!(
            unset[2].starts_with("setAttr -s 3 \".n[0:2]\" -type \"float3\" 1e+20 1e+20"),
            "{}",
            unset[2]
        );
        assert!(unset[3].contains(".fc[0]"), "{}", unset[3]);
        // A set one: its f32 `%.8g`, the others unset; the values' statements equal the
        // bytes' (`Mesh::statements` against the converter's path).
        let set = text(&with_normals(true));
        assert!(
            set[2].contains("float3\" 0 1e+20 1e+20 1e+20"),
            "{}",
            set[2]
        );
        let m = mesh(&with_normals(true));
        assert_eq!(m.normals[0], 0.0);
        let from_values: Vec<String> = m
            .statements(&style)
            .iter()
            .map(|s| one_line(&s.to_bytes(&style)))
            .collect();
        assert_eq!(from_values, set);
        // Without normals: no `.n`.
        assert!(text(&triangle(16)).iter().all(|s| !s.contains(".n")));
        // The u32 after them not 0, a count not of triples: opaque, located at the word.
        let mut p = with_normals(false);
        p[84 + 40..84 + 44].copy_from_slice(&[0, 0, 0, 1]);
        assert!(matches!(
            decode(&chunk(&p), LinearUnit::Centimeter),
            Ok(Decoded::Unconfirmed { offset: 244, .. })
        ));
        let mut p = with_normals(false);
        p[84..88].copy_from_slice(&8u32.to_be_bytes());
        assert!(matches!(
            decode(&chunk(&p), LinearUnit::Centimeter),
            Ok(Decoded::Unconfirmed { offset: 204, .. })
        ));
        let p = with_normals(false);
        for n in 84..130 {
            let _ = decode(&chunk(&p[..n]), LinearUnit::Centimeter);
        }
        // A billion declared normals: a located error.
        let mut p = with_normals(false);
        p[84..88].copy_from_slice(&1_000_000_000u32.to_be_bytes());
        let e = decode(&chunk(&p), LinearUnit::Centimeter).unwrap_err();
        assert_eq!(e.location().map(|l| l.offset), Some(204));
    }

    /// In a file whose unit is not cm, the vertices are printed in it (the chunk holds cm).
    #[test]
    fn vertices_are_printed_in_the_files_unit() {
        let p = triangle(16);
        let m = match decode(&chunk(&p), LinearUnit::Meter).unwrap() {
            Decoded::Mesh(m) => m,
            other => panic!("{other:?}"),
        };
        // 1 cm in metres: the f32 0.0099999998 (its `%.8g`).
        assert_eq!(m.vertices[3], 0.0099999998);
        let style = Style::default();
        let mut out = Vec::new();
        write_into(&chunk(&p), LinearUnit::Foot, &mut out, &style).unwrap();
        let vt = one_line(&out[0].to_bytes(&style));
        // 1 cm in feet: the f32 0.0328084007, spelled `%.8g` (below 1).
        assert!(
            vt.ends_with("0 0 0 0.032808401 0 0 0 0.032808401 0;"),
            "{vt}"
        );
    }

    /// 400 normals: `setAttr -s 400 ".n"`, then three statements of at most 166, each
    /// with `-type "float3"` (Maya's split).
    #[test]
    fn many_normals_split_as_maya_does() {
        let good = triangle(16);
        let at = 4 + 36 + 4 + 24 + 4 + 12;
        let mut p = good[..at].to_vec();
        p.extend(be(&[1200]));
        for i in 0..1200 {
            p.extend((i as f32 * 0.5).to_be_bytes());
        }
        p.extend(be(&[0]));
        p.extend(&good[at + 4..]);
        let style = Style::default();
        let mut out = Vec::new();
        write_into(&chunk(&p), LinearUnit::Centimeter, &mut out, &style).unwrap();
        let text: Vec<String> = out.iter().map(|s| one_line(&s.to_bytes(&style))).collect();
        let n: Vec<&String> = text.iter().filter(|s| s.contains("\".n")).collect();
        assert_eq!(n.len(), 4, "{n:?}");
        assert_eq!(n[0], "setAttr -s 400 \".n\";");
        assert!(n[1].starts_with("setAttr \".n[0:165]\" -type \"float3\" 0 0.5 1 "));
        assert!(n[2].starts_with("setAttr \".n[166:331]\" -type \"float3\" 249 "));
        assert!(n[3].starts_with("setAttr \".n[332:399]\" -type \"float3\" 498 "));
        // (Maya ends these lists `599.5;`; the writer's typed float3 ends ` ;`: style.)
        assert!(
            n[3].trim_end_matches(';').trim_end().ends_with("599.5"),
            "{}",
            n[3]
        );
    }

    #[test]
    fn unconfirmed_variants_stay_opaque() {
        let good = triangle(16);
        let is_opaque =
            |p: &[u8], unit| matches!(decode(&chunk(p), unit), Ok(Decoded::Unconfirmed { .. }));
        assert!(!is_opaque(&good, LinearUnit::Meter));
        assert!(is_opaque(&triangle(12), LinearUnit::Centimeter));
        let mut tail = good.clone();
        let last = tail.len() - 1;
        tail[last] = 1;
        assert!(is_opaque(&tail, LinearUnit::Centimeter));
        // A hole bit alone on a face edge.
        let mut hole = good.clone();
        hole[80..84].copy_from_slice(&(2 | 0x2000_0000u32).to_be_bytes());
        assert!(is_opaque(&hole, LinearUnit::Centimeter));
    }
}
