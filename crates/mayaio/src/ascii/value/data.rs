//! Maya's data types as setAttr writes them (the setAttr command reference's chart, checked
//! against Maya-written files): geometry (polyFaces, nurbsCurve, nurbsSurface,
//! nurbsTrimface, mesh, lattice), component lists, attribute aliases, poly component data.
//! Each decoder reads from a [`Cursor`] and checks every count against the bytes present.

use super::cursor::{err, Cursor, DResult, Next};
use super::plug::Index;
use super::Text;

/// Polygon faces (`-type "polyFaces"`): per face an outer loop (`f`) and holes (`h`), each a
/// list of edge ids (a negative id `-i-1` walks edge `i` backwards), with per-loop UV ids
/// per UV set (`mu`; the pre-3.0 `mf`/`mh` count as UV set 0) and colour ids (`mc` per
/// colour set, the older `fc`).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct PolyFaces {
    /// Every loop's edge ids, back to back.
    pub edges: Vec<i32>,
    /// Offsets into `edges`: loop `l` is `edges[loop_starts[l]..loop_starts[l + 1]]`.
    pub loop_starts: Vec<u32>,
    /// Offsets into the loops: face `f` has loops `face_starts[f]..face_starts[f + 1]`; the
    /// first is its boundary, the others are holes.
    pub face_starts: Vec<u32>,
    /// Per UV set index: one UV id per loop edge (aligned with `edges`), -1 where unset.
    pub uv_sets: Vec<(u32, Vec<i32>)>,
    /// Per colour set index (`mc`): one colour id per loop edge, -1 where unset.
    pub color_sets: Vec<(u32, Vec<i32>)>,
    /// `fc` colour ids, aligned with `edges`, -1 where unset.
    pub face_colors: Option<Vec<i32>>,
}

impl PolyFaces {
    pub fn face_count(&self) -> usize {
        self.face_starts.len().saturating_sub(1)
    }

    pub fn loop_count(&self) -> usize {
        self.loop_starts.len().saturating_sub(1)
    }

    /// The edge ids of loop `l`.
    pub fn loop_edges(&self, l: usize) -> &[i32] {
        match (self.loop_starts.get(l), self.loop_starts.get(l + 1)) {
            (Some(&a), Some(&b)) => self.edges.get(a as usize..b as usize).unwrap_or_default(),
            _ => &[],
        }
    }

    /// The loops of face `f` (boundary first).
    pub fn face_loops(&self, f: usize) -> std::ops::Range<usize> {
        match (self.face_starts.get(f), self.face_starts.get(f + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        }
    }

    /// The UV ids of UV set `set`, aligned with `edges`.
    pub fn uv_set(&self, set: u32) -> Option<&[i32]> {
        self.uv_sets
            .iter()
            .find(|(s, _)| *s == set)
            .map(|(_, v)| v.as_slice())
    }

    /// Appends the faces of another chunk.
    pub fn append(&mut self, other: &PolyFaces) {
        let edge_base = self.edges.len();
        let loop_base = self.loop_count() as u32;
        let edge_base32 = edge_base as u32;
        if self.loop_starts.is_empty() {
            self.loop_starts.push(0);
        }
        if self.face_starts.is_empty() {
            self.face_starts.push(0);
        }
        self.edges.extend_from_slice(&other.edges);
        self.loop_starts
            .extend(other.loop_starts.iter().skip(1).map(|&s| s + edge_base32));
        self.face_starts
            .extend(other.face_starts.iter().skip(1).map(|&s| s + loop_base));
        let total = self.edges.len();
        let merge = |mine: &mut Vec<(u32, Vec<i32>)>, theirs: &[(u32, Vec<i32>)]| {
            for (set, ids) in theirs {
                let slot = match mine.iter().position(|(s, _)| s == set) {
                    Some(p) => p,
                    None => {
                        mine.push((*set, Vec::new()));
                        mine.len() - 1
                    }
                };
                let v = &mut mine[slot].1;
                v.resize(edge_base, -1);
                v.extend_from_slice(ids);
            }
            for (_, v) in mine.iter_mut() {
                v.resize(total, -1);
            }
        };
        merge(&mut self.uv_sets, &other.uv_sets);
        merge(&mut self.color_sets, &other.color_sets);
        if self.face_colors.is_some() || other.face_colors.is_some() {
            let mine = self.face_colors.get_or_insert_with(Vec::new);
            mine.resize(edge_base, -1);
            match &other.face_colors {
                Some(t) => mine.extend_from_slice(t),
                None => mine.resize(total, -1),
            }
        }
    }
}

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

/// A NURBS curve (`-type "nurbsCurve"`): `degree spans form rational dimension`, the knots,
/// the CVs (`dimension` coordinates, plus w when rational).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NurbsCurve {
    pub degree: u32,
    pub spans: u32,
    /// 0 open, 1 closed, 2 periodic.
    pub form: i64,
    pub rational: bool,
    /// 2 (curves on surfaces, in parameter space) or 3.
    pub dimension: u32,
    pub knots: Vec<f64>,
    /// `stride()` numbers per CV.
    pub cvs: Vec<f64>,
}

impl NurbsCurve {
    /// Numbers per CV.
    pub fn stride(&self) -> usize {
        self.dimension as usize + usize::from(self.rational)
    }

    pub fn cv_count(&self) -> usize {
        self.cvs.len() / self.stride().max(1)
    }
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

/// A NURBS surface (`-type "nurbsSurface"`): degrees and forms in u and v, the rational
/// flag, both knot vectors, an optional `TRIM`/`NOTRIM` word, the CVs (x y z, plus w when
/// rational), u fastest... as Maya lists them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NurbsSurface {
    pub u_degree: u32,
    pub v_degree: u32,
    pub u_form: i64,
    pub v_form: i64,
    pub rational: bool,
    pub u_knots: Vec<f64>,
    pub v_knots: Vec<f64>,
    /// `Some(true)` for `TRIM`, `Some(false)` for `NOTRIM`, `None` when absent.
    pub trim: Option<bool>,
    pub cvs: Vec<f64>,
}

impl NurbsSurface {
    pub fn stride(&self) -> usize {
        3 + usize::from(self.rational)
    }

    pub fn cv_count(&self) -> usize {
        self.cvs.len() / self.stride()
    }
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

/// One trim edge of a [`TrimBoundary`]: its curves in 3D, three numbers Maya writes after
/// them (the edge tolerance, a reversed flag and a continuity code), its curves in the
/// surface's parameter space (2D), and two closing numbers. Field meanings past the curves
/// rest on the setAttr chart and on Maya-written files, not on an exhaustive reference.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrimEdge {
    pub curves: Vec<NurbsCurve>,
    pub tolerance: f64,
    pub reversed: i64,
    pub continuity: i64,
    pub param_curves: Vec<NurbsCurve>,
    pub tail: [f64; 2],
}

/// One boundary of a trimmed face.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrimBoundary {
    /// The boundary type code.
    pub kind: i64,
    /// One flag per edge, as written before the edges.
    pub edge_flags: Vec<i64>,
    pub edges: Vec<TrimEdge>,
}

/// A trimmed NURBS face (`-type "nurbsTrimface"`): `flipNormal boundaryCount`, then the
/// boundaries.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NurbsTrimface {
    pub flip_normal: bool,
    pub boundaries: Vec<TrimBoundary>,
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

/// Mesh data (`-type "mesh"`): vertices (`"v"`), normals (`"vn"`), UVs (`"vt"`), edges
/// (`"e"`, start and end vertex and `"smooth"`/`"hard"`), and faces when polyFaces
/// records follow.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct MeshData {
    /// x y z per vertex.
    pub vertices: Vec<f64>,
    /// x y z per normal.
    pub normals: Vec<f64>,
    /// u v per UV.
    pub uvs: Vec<f64>,
    /// Start and end vertex per edge.
    pub edges: Vec<i32>,
    /// Per edge: true for smooth, false for hard.
    pub edge_smooth: Vec<bool>,
    pub faces: Option<PolyFaces>,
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

/// A lattice (`-type "lattice"`): divisions in s, t, u and the points (x y z each).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Lattice {
    pub divisions: [u32; 3],
    pub points: Vec<f64>,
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

/// One component of a componentList (`vtx[0:19]`, `f[3]`, `e[*]`).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Component {
    /// As written.
    pub text: String,
    /// The component name (`vtx`, `f`, `e`, `map`, `vtxFace` ...): the whole text when it
    /// has no index part.
    pub name: String,
    pub indices: Vec<Index>,
}

impl Component {
    pub fn parse(text: &str) -> Component {
        match super::plug::PlugPath::parse(&format!(".{text}")) {
            Ok(p) if p.segments.len() == 1 => {
                let s = &p.segments[0];
                Component {
                    text: text.to_string(),
                    name: s.name.clone(),
                    indices: s.indices.clone(),
                }
            }
            _ => Component {
                text: text.to_string(),
                name: text.to_string(),
                indices: Vec::new(),
            },
        }
    }
}

/// `-type "componentList"`: `count {"component"}`.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize)]
pub struct ComponentList {
    pub components: Vec<Component>,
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

/// `-type "attributeAlias"`: `{"alias","attribute", ...}`.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize)]
pub struct AttributeAlias {
    /// (alias, attribute) pairs.
    pub pairs: Vec<(Text, Text)>,
}

pub(crate) fn attribute_alias(
    c: &mut Cursor<'_>,
    encoding: &'static encoding_rs::Encoding,
) -> DResult<AttributeAlias> {
    let (start, raw) = c.braces()?;
    let mut inner = Cursor::new(c.text, start + 1);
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

/// `-type "dataPolyComponent"`: `Index_Data <component> count {index value}` (crease
/// values per edge or vertex, pinned UVs, holes).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PolyComponentData {
    /// `Index_Data`.
    pub format: String,
    /// `Edge`, `Vertex`, `Face`, `UV`.
    pub component: String,
    pub indices: Vec<i64>,
    pub values: Vec<f64>,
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
