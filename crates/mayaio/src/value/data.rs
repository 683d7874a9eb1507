//! Maya's data types (the setAttr command reference's chart, checked against Maya-written
//! files): geometry (polyFaces, nurbsCurve, nurbsSurface, nurbsTrimface, mesh, lattice),
//! component lists, attribute aliases, poly component data. Layer-independent: the .ma
//! layer decodes them from setAttr text ([`crate::ascii::value::data`]), the .mb layer
//! from attribute chunks.

use super::plug::Index;
use super::text::Text;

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

/// A lattice (`-type "lattice"`): divisions in s, t, u and the points (x y z each).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Lattice {
    pub divisions: [u32; 3],
    pub points: Vec<f64>,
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

/// `-type "attributeAlias"`: `{"alias","attribute", ...}`.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize)]
pub struct AttributeAlias {
    /// (alias, attribute) pairs.
    pub pairs: Vec<(Text, Text)>,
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
