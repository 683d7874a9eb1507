//! Decoding Maya's data types from setAttr text (the types are
//! [`crate::value::data`]). Each decoder reads from a `Cursor` and checks every
//! count against the bytes present.

use super::cursor::{err, Cursor, DResult, Next};
pub use crate::value::data::*;
use crate::value::Text;

fn int32(c: &mut Cursor<'_>, what: &str) -> DResult<i32> {
    let at = c.pos;
    let v = c.i64(what)?;
    i32::try_from(v).or_else(|_| err(at, format!("{what} (32-bit)"), v.to_string()))
}

fn per_loop_ids(sets: &mut Vec<(u32, Vec<i32>)>, set: u32) -> &mut Vec<i32> {
    let p = match sets.iter().position(|(s, _)| *s == set) {
        Some(p) => p,
        None => {
            sets.push((set, Vec::new()));
            sets.len() - 1
        }
    };
    &mut sets[p].1
}

/// Reads `n` ids into `target[a..a+n]` (growing it with -1), checking `n` against the
/// current loop's length.
fn loop_ids(
    c: &mut Cursor<'_>,
    target: &mut Vec<i32>,
    loop_range: (usize, usize),
    record: &str,
) -> DResult<()> {
    let at = c.pos;
    let n = c.count("a count of ids", 2)?;
    let (a, b) = loop_range;
    if n != b - a {
        return err(
            at,
            format!(
                "{} ids in this {record} record (one per edge of its loop)",
                b - a
            ),
            n.to_string(),
        );
    }
    if target.len() < b {
        target.resize(b, -1);
    }
    for slot in &mut target[a..b] {
        *slot = int32(c, "an id")?;
    }
    Ok(())
}

/// Decodes polyFaces records until the end of the values.
pub(crate) fn poly_faces(c: &mut Cursor<'_>) -> DResult<PolyFaces> {
    let mut p = PolyFaces {
        loop_starts: vec![0],
        face_starts: vec![0],
        ..PolyFaces::default()
    };
    // The loop the next mu/mc/fc record belongs to.
    let mut current: Option<(usize, usize)> = None;
    while !c.at_values_end() {
        let (at, word) = c.word("a polyFaces record (f, h, mu, mc, fc, mf, mh)")?;
        match word {
            b"f" | b"h" => {
                if word == b"h" && p.face_count() == 0 {
                    return err(at, "an 'f' record before a hole", "'h'");
                }
                let n = c.count("an edge count", 2)?;
                let start = p.edges.len();
                p.edges.reserve(n);
                for _ in 0..n {
                    p.edges.push(int32(c, "an edge id")?);
                }
                let end = p.edges.len();
                p.loop_starts.push(end as u32);
                if word == b"f" {
                    p.face_starts.push(p.loop_count() as u32);
                } else {
                    let loops = p.loop_count() as u32;
                    if let Some(last) = p.face_starts.last_mut() {
                        *last = loops;
                    }
                }
                current = Some((start, end));
            }
            b"mu" | b"mc" | b"mf" | b"mh" | b"fc" => {
                let Some(range) = current else {
                    return err(
                        at,
                        "an 'f' record before per-loop data",
                        crate::error::describe_bytes(word),
                    );
                };
                match word {
                    b"mu" | b"mc" => {
                        let sat = c.pos;
                        let set = c.i64("a set index")?;
                        let set = u32::try_from(set)
                            .or_else(|_| err(sat, "a set index", set.to_string()))?;
                        let sets = if word == b"mu" {
                            &mut p.uv_sets
                        } else {
                            &mut p.color_sets
                        };
                        loop_ids(
                            c,
                            per_loop_ids(sets, set),
                            range,
                            if word == b"mu" { "mu" } else { "mc" },
                        )?;
                    }
                    b"fc" => {
                        let fc = p.face_colors.get_or_insert_with(Vec::new);
                        loop_ids(c, fc, range, "fc")?;
                    }
                    _ => loop_ids(c, per_loop_ids(&mut p.uv_sets, 0), range, "mf/mh")?,
                }
            }
            other => {
                return err(
                    at,
                    "a polyFaces record (f, h, mu, mc, fc, mf, mh)",
                    crate::error::describe_bytes(other),
                );
            }
        }
    }
    let total = p.edges.len();
    for (_, v) in p.uv_sets.iter_mut().chain(p.color_sets.iter_mut()) {
        v.resize(total, -1);
    }
    if let Some(fc) = &mut p.face_colors {
        fc.resize(total, -1);
    }
    Ok(p)
}

fn small_uint(c: &mut Cursor<'_>, what: &str, max: i64) -> DResult<u32> {
    let at = c.pos;
    let v = c.i64(what)?;
    if !(0..=max).contains(&v) {
        return err(at, format!("{what} (0 to {max})"), v.to_string());
    }
    Ok(v as u32)
}

fn floats(c: &mut Cursor<'_>, n: usize, what: &str) -> DResult<Vec<f64>> {
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        v.push(c.f64(what)?);
    }
    Ok(v)
}

pub(crate) fn nurbs_curve(c: &mut Cursor<'_>) -> DResult<NurbsCurve> {
    let degree = small_uint(c, "a degree", 64)?;
    let spans = small_uint(c, "a span count", i32::MAX as i64)?;
    let form = c.i64("a form (0 open, 1 closed, 2 periodic)")?;
    let rational = c.bool("the rational flag")?;
    let at = c.pos;
    let dimension = small_uint(c, "a dimension", 3)?;
    if dimension < 2 {
        return err(at, "a dimension of 2 or 3", dimension.to_string());
    }
    let nk = c.count("a knot count", 2)?;
    let knots = floats(c, nk, "a knot")?;
    let stride = dimension as usize + usize::from(rational);
    let ncv = c.count("a CV count", 2 * stride)?;
    let cvs = floats(c, ncv * stride, "a CV coordinate")?;
    Ok(NurbsCurve {
        degree,
        spans,
        form,
        rational,
        dimension,
        knots,
        cvs,
    })
}

pub(crate) fn nurbs_surface(c: &mut Cursor<'_>) -> DResult<NurbsSurface> {
    let u_degree = small_uint(c, "a u degree", 64)?;
    let v_degree = small_uint(c, "a v degree", 64)?;
    let u_form = c.i64("a u form")?;
    let v_form = c.i64("a v form")?;
    let rational = c.bool("the rational flag")?;
    let nu = c.count("a u knot count", 2)?;
    let u_knots = floats(c, nu, "a u knot")?;
    let nv = c.count("a v knot count", 2)?;
    let v_knots = floats(c, nv, "a v knot")?;
    let mut trim = None;
    let word = match c.peek() {
        Next::String => {
            let save = c.pos;
            let (_, _, s) = c.string("TRIM or NOTRIM", false)?;
            let w = s.into_owned();
            if w != b"TRIM" && w != b"NOTRIM" {
                c.pos = save;
            }
            Some(w)
        }
        Next::Bare => {
            let save = c.pos;
            let (_, w) = c.word("a CV count")?;
            if w != b"TRIM" && w != b"NOTRIM" {
                c.pos = save;
            }
            Some(w.to_vec())
        }
        _ => None,
    };
    match word.as_deref() {
        Some(b"TRIM") => trim = Some(true),
        Some(b"NOTRIM") => trim = Some(false),
        _ => {}
    }
    let stride = 3 + usize::from(rational);
    let ncv = c.count("a CV count", 2 * stride)?;
    let cvs = floats(c, ncv * stride, "a CV coordinate")?;
    Ok(NurbsSurface {
        u_degree,
        v_degree,
        u_form,
        v_form,
        rational,
        u_knots,
        v_knots,
        trim,
        cvs,
    })
}

fn curves(c: &mut Cursor<'_>) -> DResult<Vec<NurbsCurve>> {
    let n = c.count("a curve count", 12)?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(nurbs_curve(c)?);
    }
    Ok(out)
}

pub(crate) fn nurbs_trimface(c: &mut Cursor<'_>) -> DResult<NurbsTrimface> {
    let flip_normal = c.bool("the flipNormal flag")?;
    let nb = c.count("a boundary count", 4)?;
    let mut boundaries = Vec::with_capacity(nb);
    for _ in 0..nb {
        let kind = c.i64("a boundary type")?;
        let ne = c.count("a trim edge count", 4)?;
        let mut edge_flags = Vec::with_capacity(ne);
        for _ in 0..ne {
            edge_flags.push(c.i64("an edge flag")?);
        }
        let mut edges = Vec::with_capacity(ne);
        for _ in 0..ne {
            let curves3 = curves(c)?;
            let tolerance = c.f64("an edge tolerance")?;
            let reversed = c.i64("the edge's reversed flag")?;
            let continuity = c.i64("the edge's continuity code")?;
            let param_curves = curves(c)?;
            let tail = [c.f64("a number")?, c.f64("a number")?];
            edges.push(TrimEdge {
                curves: curves3,
                tolerance,
                reversed,
                continuity,
                param_curves,
                tail,
            });
        }
        boundaries.push(TrimBoundary {
            kind,
            edge_flags,
            edges,
        });
    }
    Ok(NurbsTrimface {
        flip_normal,
        boundaries,
    })
}

fn keyword<'a>(c: &mut Cursor<'a>, what: &str) -> DResult<(usize, Vec<u8>)> {
    match c.peek() {
        Next::String | Next::Paren => {
            let (at, _, s) = c.string(what, false)?;
            Ok((at, s.into_owned()))
        }
        _ => {
            let (at, w) = c.word(what)?;
            Ok((at, w.to_vec()))
        }
    }
}

pub(crate) fn mesh_data(c: &mut Cursor<'_>) -> DResult<MeshData> {
    let mut m = MeshData::default();
    while !c.at_values_end() {
        let save = c.pos;
        let (at, k) = keyword(c, "a mesh section (\"v\", \"vn\", \"vt\", \"e\")")?;
        match k.as_slice() {
            b"v" | b"vn" => {
                let n = c.count("a count", 6)?;
                let v = floats(c, 3 * n, "a coordinate")?;
                if k == b"v" {
                    m.vertices = v;
                } else {
                    m.normals = v;
                }
            }
            b"vt" => {
                let n = c.count("a UV count", 4)?;
                m.uvs = floats(c, 2 * n, "a UV coordinate")?;
            }
            b"e" => {
                let n = c.count("an edge count", 8)?;
                m.edges.reserve(2 * n);
                for _ in 0..n {
                    m.edges.push(int32(c, "a vertex id")?);
                    m.edges.push(int32(c, "a vertex id")?);
                    let (wat, w) = keyword(c, "\"smooth\" or \"hard\"")?;
                    match w.as_slice() {
                        b"smooth" => m.edge_smooth.push(true),
                        b"hard" => m.edge_smooth.push(false),
                        other => {
                            return err(
                                wat,
                                "\"smooth\" or \"hard\"",
                                crate::error::describe_bytes(other),
                            )
                        }
                    }
                }
            }
            b"f" | b"h" | b"mu" | b"mc" | b"fc" | b"mf" | b"mh" => {
                c.pos = save;
                m.faces = Some(poly_faces(c)?);
            }
            other => {
                return err(
                    at,
                    "a mesh section (\"v\", \"vn\", \"vt\", \"e\")",
                    crate::error::describe_bytes(other),
                )
            }
        }
    }
    Ok(m)
}

pub(crate) fn lattice(c: &mut Cursor<'_>) -> DResult<Lattice> {
    let s = small_uint(c, "an s division count", i32::MAX as i64)?;
    let t = small_uint(c, "a t division count", i32::MAX as i64)?;
    let u = small_uint(c, "a u division count", i32::MAX as i64)?;
    let n = c.count("a point count", 6)?;
    Ok(Lattice {
        divisions: [s, t, u],
        points: floats(c, 3 * n, "a point coordinate")?,
    })
}

pub(crate) fn component_list(c: &mut Cursor<'_>) -> DResult<ComponentList> {
    let n = c.count("a component count", 3)?;
    let mut components = Vec::with_capacity(n);
    for _ in 0..n {
        let (_, _, s) = c.string("a component (\"vtx[0:3]\")", true)?;
        components.push(Component::parse(&String::from_utf8_lossy(&s)));
    }
    Ok(ComponentList { components })
}

pub(crate) fn attribute_alias(
    c: &mut Cursor<'_>,
    encoding: &'static encoding_rs::Encoding,
) -> DResult<AttributeAlias> {
    let (start, raw) = c.braces()?;
    let mut inner = Cursor::new(c.text, start + 1).in_code_page(c.cp);
    inner.end = start + raw.len() - 1;
    let mut strings = Vec::new();
    loop {
        match inner.peek() {
            Next::End => break,
            Next::Comma => inner.pos += 1,
            _ => {
                let (_, _, s) = inner.string("an alias or attribute name", false)?;
                strings.push(Text::new(s.into_owned(), encoding));
            }
        }
    }
    if strings.len() % 2 != 0 {
        return err(
            start,
            "alias and attribute names in pairs",
            format!("{} names", strings.len()),
        );
    }
    let mut pairs = Vec::with_capacity(strings.len() / 2);
    let mut it = strings.into_iter();
    while let (Some(a), Some(b)) = (it.next(), it.next()) {
        pairs.push((a, b));
    }
    Ok(AttributeAlias { pairs })
}

pub(crate) fn poly_component(c: &mut Cursor<'_>) -> DResult<PolyComponentData> {
    let (at, format) = c.word("Index_Data")?;
    if format != b"Index_Data" {
        return err(at, "Index_Data", crate::error::describe_bytes(format));
    }
    let (_, component) = c.word("a component kind (Edge, Vertex, Face, UV)")?;
    let n = c.count("an entry count", 4)?;
    let mut indices = Vec::with_capacity(n);
    let mut values = Vec::with_capacity(n);
    for _ in 0..n {
        indices.push(c.i64("a component index")?);
        values.push(c.f64("a value")?);
    }
    Ok(PolyComponentData {
        format: "Index_Data".into(),
        component: String::from_utf8_lossy(component).into_owned(),
        indices,
        values,
    })
}
