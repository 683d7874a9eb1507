//! Geometry from decoded values: polygon meshes from a mesh node's `.vt` (points), `.pt`
//! (tweaks), `.ed` (edges), `.fc` (polyFaces), `.uvst[i].uvsn/.uvsp` (UV sets) and `.n`
//! (normals), and NURBS curves from `.cc`/`.cr`, as contiguous arrays.
//!
//! A face loop lists edge ids; edge `e >= 0` is walked from its first vertex to its second,
//! a negative id `-e-1` walks edge `e` backwards. The face-vertex of each loop edge is the
//! vertex it is walked from.

use crate::units::Units;
use crate::value::data::{MeshData, NurbsCurve, PolyFaces};
use crate::value::{Numbers, PlugPath, SetAttr, Value};
use crate::{Error, Result};

/// One UV set.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct UvSet {
    /// The `.uvst[i]` index.
    pub index: u32,
    /// `.uvst[i].uvsn` (empty when the file does not name it).
    pub name: String,
    /// u v per UV.
    pub uvs: Vec<f64>,
    /// One UV id per face-vertex (aligned with [`Mesh::face_vertex_indices`]), -1 where the
    /// face has no UV in this set.
    pub face_vertex_uvs: Vec<i32>,
}

/// A polygon mesh.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Mesh {
    /// x y z per vertex, in the file's linear unit, `.pt` tweaks added.
    pub points: Vec<f64>,
    /// Start and end vertex per edge.
    pub edges: Vec<i32>,
    /// The third number of each `.ed` element (Maya's edge smoothness flag: 1 smooth, 0 hard).
    pub edge_smooth: Vec<i32>,
    /// Vertices per face (boundary loops).
    pub face_vertex_counts: Vec<i32>,
    /// The vertices of every face's boundary loop, back to back.
    pub face_vertex_indices: Vec<i32>,
    /// Faces with holes: the face of each hole, its vertex count, the vertices.
    pub hole_faces: Vec<u32>,
    pub hole_vertex_counts: Vec<i32>,
    pub hole_vertex_indices: Vec<i32>,
    pub uv_sets: Vec<UvSet>,
    /// `.n`: x y z per face-vertex as stored (1e20 marks a normal Maya computes itself);
    /// empty when absent.
    pub normals: Vec<f64>,
}

/// Upper bound for a sparse index beyond the elements present (hostile `.vt[4000000000]`).
fn index_limit(present: usize) -> u64 {
    (present as u64).saturating_mul(4) + (1 << 20)
}

/// Places `width`-number elements into `target` at their indices, growing it.
fn place(
    target: &mut Vec<f64>,
    width: usize,
    plug: &PlugPath,
    value: &Value,
    add: bool,
) -> Result<()> {
    let mut put = |index: u64, values: &[f64], present: usize| -> Result<()> {
        if index > index_limit(present) {
            return Err(Error::Invalid(format!(
                "{plug}: element index {index} is out of reach"
            )));
        }
        let start = index as usize * width;
        if target.len() < start + width {
            target.resize(start + width, 0.0);
        }
        for (k, v) in values.iter().take(width).enumerate() {
            if add {
                target[start + k] += v;
            } else {
                target[start + k] = *v;
            }
        }
        Ok(())
    };
    match value {
        Value::Elements(e) => {
            if e.width != width {
                return Err(Error::Invalid(format!(
                    "{plug}: {} numbers per element, expected {width}",
                    e.width
                )));
            }
            let data = e.data.to_f64();
            for (i, index) in e.indices().enumerate().take(e.count) {
                let s = i * width;
                put(index, data.get(s..s + width).unwrap_or_default(), e.count)?;
            }
            Ok(())
        }
        Value::Numeric(n) => {
            let index = plug
                .last_index()
                .and_then(|i| i.bounds())
                .map_or(0, |b| b.0);
            put(index, n.as_slice(), 1)
        }
        Value::List(items) => {
            // Merged single-element chunks: each carries no index of its own.
            Err(Error::Invalid(format!(
                "{plug}: {} separate values; decode each statement on its own",
                items.len()
            )))
        }
        other => Err(Error::Invalid(format!(
            "{plug}: a {} value holds no elements",
            other.type_name()
        ))),
    }
}

fn int_elements(plug: &PlugPath, value: &Value, width: usize) -> Result<Vec<(u64, Vec<i64>)>> {
    match value {
        Value::Elements(e) if e.width == width => {
            let ints: Vec<i64> = match &e.data {
                Numbers::Int(v) => v.clone(),
                Numbers::Float(v) => v.iter().map(|&x| x as i64).collect(),
            };
            Ok(e.indices()
                .take(e.count)
                .enumerate()
                .map(|(i, index)| {
                    (
                        index,
                        ints.get(i * width..(i + 1) * width)
                            .unwrap_or_default()
                            .to_vec(),
                    )
                })
                .collect())
        }
        Value::Numeric(n) if n.as_slice().len() == width => {
            let index = plug
                .last_index()
                .and_then(|i| i.bounds())
                .map_or(0, |b| b.0);
            Ok(vec![(
                index,
                n.as_slice().iter().map(|&x| x as i64).collect(),
            )])
        }
        other => Err(Error::Invalid(format!(
            "{plug}: {} is not a list of {width}-number elements",
            other.type_name()
        ))),
    }
}

#[derive(Default)]
struct Parts {
    points: Vec<f64>,
    tweaks: Vec<f64>,
    edges: Vec<(u64, Vec<i64>)>,
    faces: Option<PolyFaces>,
    normals: Vec<f64>,
    uv_names: Vec<(u32, String)>,
    uv_points: Vec<(u32, Vec<f64>)>,
}

impl Mesh {
    /// A mesh from the decoded values of a mesh node's setAttr statements (any order;
    /// chunks placed by their indices). Attributes other than the ones above are ignored.
    pub fn from_values<'a>(
        values: impl IntoIterator<Item = (&'a PlugPath, &'a Value)>,
    ) -> Result<Mesh> {
        let mut parts = Parts::default();
        for (plug, value) in values {
            let segs = &plug.segments;
            let leaf = plug.leaf();
            match (segs.len(), leaf) {
                (1, "vt" | "vrts") => place(&mut parts.points, 3, plug, value, false)?,
                (1, "pt" | "pnts") => place(&mut parts.tweaks, 3, plug, value, false)?,
                (1, "n" | "normals") => place(&mut parts.normals, 3, plug, value, false)?,
                (1, "ed" | "edge") => parts.edges.extend(int_elements(plug, value, 3)?),
                (1, "fc" | "face") => match value {
                    Value::PolyFaces(f) => match &mut parts.faces {
                        Some(acc) => acc.append(f),
                        None => parts.faces = Some((**f).clone()),
                    },
                    other => {
                        return Err(Error::Invalid(format!(
                            "{plug}: {} where polyFaces belong",
                            other.type_name()
                        )))
                    }
                },
                (2, "uvsn" | "uvSetName" | "uvsp" | "uvSetPoints")
                    if matches!(segs[0].name.as_str(), "uvst" | "uvSet") =>
                {
                    let set = segs[0].index().and_then(|i| i.bounds()).map_or(0, |b| b.0);
                    let set = u32::try_from(set)
                        .map_err(|_| Error::Invalid(format!("{plug}: UV set index too large")))?;
                    if leaf.starts_with("uvsn") || leaf == "uvSetName" {
                        if let Some(name) = value.as_str() {
                            parts.uv_names.push((set, name.into_owned()));
                        }
                    } else {
                        let slot = match parts.uv_points.iter().position(|(s, _)| *s == set) {
                            Some(p) => p,
                            None => {
                                parts.uv_points.push((set, Vec::new()));
                                parts.uv_points.len() - 1
                            }
                        };
                        place(&mut parts.uv_points[slot].1, 2, plug, value, false)?;
                    }
                }
                _ => {}
            }
        }
        Mesh::assemble(parts)
    }

    /// [`Mesh::from_values`] over decoded statements.
    pub fn from_set_attrs<'a>(attrs: impl IntoIterator<Item = &'a SetAttr>) -> Result<Mesh> {
        Mesh::from_values(
            attrs
                .into_iter()
                .filter_map(|s| s.value.as_ref().map(|v| (&s.plug, v))),
        )
    }

    /// A mesh from `-type "mesh"` data (vertices, edges and faces when present).
    pub fn from_mesh_data(m: &MeshData) -> Result<Mesh> {
        let edges = m
            .edges
            .chunks(2)
            .enumerate()
            .map(|(i, p)| {
                let smooth = m.edge_smooth.get(i).copied().unwrap_or(false);
                (
                    i as u64,
                    vec![
                        p[0] as i64,
                        p.get(1).copied().unwrap_or(0) as i64,
                        i64::from(smooth),
                    ],
                )
            })
            .collect();
        let mut mesh = Mesh::assemble(Parts {
            points: m.vertices.clone(),
            edges,
            faces: m.faces.clone(),
            ..Parts::default()
        })?;
        if !m.uvs.is_empty() {
            let fv = mesh
                .uv_sets
                .iter()
                .find(|s| s.index == 0)
                .map(|s| s.face_vertex_uvs.clone())
                .unwrap_or_else(|| vec![-1; mesh.face_vertex_indices.len()]);
            mesh.uv_sets.retain(|s| s.index != 0);
            mesh.uv_sets.insert(
                0,
                UvSet {
                    index: 0,
                    name: "map1".into(),
                    uvs: m.uvs.clone(),
                    face_vertex_uvs: fv,
                },
            );
        }
        Ok(mesh)
    }

    fn assemble(parts: Parts) -> Result<Mesh> {
        let mut mesh = Mesh {
            points: parts.points,
            normals: parts.normals,
            ..Mesh::default()
        };
        // Tweaks move points (both in the file's linear unit).
        if !parts.tweaks.is_empty() {
            if parts.tweaks.len() > mesh.points.len() {
                mesh.points.resize(parts.tweaks.len(), 0.0);
            }
            for (p, t) in mesh.points.iter_mut().zip(&parts.tweaks) {
                *p += t;
            }
        }
        // Edges, placed by index.
        let n_edges = parts.edges.iter().map(|(i, _)| i + 1).max().unwrap_or(0);
        if n_edges > index_limit(parts.edges.len()) {
            return Err(Error::Invalid(format!(
                "edge index {} is out of reach",
                n_edges - 1
            )));
        }
        mesh.edges = vec![0; 2 * n_edges as usize];
        mesh.edge_smooth = vec![0; n_edges as usize];
        let nv = mesh.points.len() / 3;
        for (i, e) in &parts.edges {
            let i = *i as usize;
            for k in 0..2 {
                let v = e.get(k).copied().unwrap_or(0);
                if v < 0 || v as usize >= nv.max(1) && nv > 0 {
                    return Err(Error::Invalid(format!(
                        "edge {i} uses vertex {v}; the mesh has {nv} vertices"
                    )));
                }
                mesh.edges[2 * i + k] = v as i32;
            }
            mesh.edge_smooth[i] = e.get(2).copied().unwrap_or(0) as i32;
        }
        let Some(faces) = parts.faces else {
            return Ok(mesh);
        };
        // Face loops to vertices, boundary and holes apart.
        let ne = n_edges as i64;
        let vertex_of = |id: i32| -> Result<i32> {
            let (e, backwards) = if id >= 0 {
                (id as i64, false)
            } else {
                (-(id as i64) - 1, true)
            };
            if e >= ne {
                return Err(Error::Invalid(format!(
                    "a face uses edge {e}; the mesh has {ne} edges"
                )));
            }
            let e = e as usize;
            Ok(if backwards {
                mesh.edges[2 * e + 1]
            } else {
                mesh.edges[2 * e]
            })
        };
        let mut boundary_fv = Vec::with_capacity(faces.edges.len());
        let mut boundary_uv_pos: Vec<usize> = Vec::with_capacity(faces.edges.len());
        for f in 0..faces.face_count() {
            for (k, l) in faces.face_loops(f).enumerate() {
                let a = faces.loop_starts[l] as usize;
                let edges = faces.loop_edges(l);
                if k == 0 {
                    mesh.face_vertex_counts.push(edges.len() as i32);
                    for (j, &id) in edges.iter().enumerate() {
                        boundary_fv.push(vertex_of(id)?);
                        boundary_uv_pos.push(a + j);
                    }
                } else {
                    mesh.hole_faces.push(f as u32);
                    mesh.hole_vertex_counts.push(edges.len() as i32);
                    for &id in edges {
                        mesh.hole_vertex_indices.push(vertex_of(id)?);
                    }
                }
            }
        }
        mesh.face_vertex_indices = boundary_fv;
        // UV sets: names and points by .uvst index, ids from the faces' mu records.
        let mut indices: Vec<u32> = parts.uv_names.iter().map(|(s, _)| *s).collect();
        indices.extend(parts.uv_points.iter().map(|(s, _)| *s));
        indices.extend(faces.uv_sets.iter().map(|(s, _)| *s));
        indices.sort_unstable();
        indices.dedup();
        for set in indices {
            let ids = faces.uv_set(set);
            let face_vertex_uvs = match ids {
                Some(ids) => boundary_uv_pos
                    .iter()
                    .map(|&p| ids.get(p).copied().unwrap_or(-1))
                    .collect(),
                None => vec![-1; mesh.face_vertex_indices.len()],
            };
            mesh.uv_sets.push(UvSet {
                index: set,
                name: parts
                    .uv_names
                    .iter()
                    .rev()
                    .find(|(s, _)| *s == set)
                    .map(|(_, n)| n.clone())
                    .unwrap_or_default(),
                uvs: parts
                    .uv_points
                    .iter()
                    .find(|(s, _)| *s == set)
                    .map(|(_, v)| v.clone())
                    .unwrap_or_default(),
                face_vertex_uvs,
            });
        }
        Ok(mesh)
    }

    pub fn vertex_count(&self) -> usize {
        self.points.len() / 3
    }

    pub fn face_count(&self) -> usize {
        self.face_vertex_counts.len()
    }

    pub fn edge_count(&self) -> usize {
        self.edges.len() / 2
    }

    /// The same mesh with points in centimetres.
    pub fn to_internal(&self, units: &Units) -> Mesh {
        let k = units.linear.to_cm();
        let mut m = self.clone();
        for p in m.points.iter_mut() {
            *p *= k;
        }
        m
    }

    /// Topology problems: faces whose loops do not close (each edge must start where the
    /// previous one ended), vertex ids out of range, UV ids out of range. Empty when the
    /// mesh is consistent.
    pub fn problems(&self, faces: Option<&PolyFaces>) -> Vec<String> {
        let mut out = Vec::new();
        let nv = self.vertex_count() as i32;
        for &v in self
            .face_vertex_indices
            .iter()
            .chain(&self.hole_vertex_indices)
        {
            if v < 0 || v >= nv {
                out.push(format!("face-vertex {v} is not one of the {nv} vertices"));
                break;
            }
        }
        if let Some(f) = faces {
            for l in 0..f.loop_count() {
                let edges = f.loop_edges(l);
                let ends: Vec<(i32, i32)> = edges
                    .iter()
                    .map(|&id| {
                        let (e, back) = if id >= 0 {
                            (id as usize, false)
                        } else {
                            ((-(id as i64) - 1) as usize, true)
                        };
                        let a = self.edges.get(2 * e).copied().unwrap_or(-1);
                        let b = self.edges.get(2 * e + 1).copied().unwrap_or(-1);
                        if back {
                            (b, a)
                        } else {
                            (a, b)
                        }
                    })
                    .collect();
                for k in 0..ends.len() {
                    let next = ends[(k + 1) % ends.len()];
                    if ends[k].1 != next.0 {
                        out.push(format!("loop {l} does not close at edge {}", edges[k]));
                        break;
                    }
                }
            }
        }
        let counted: i64 = self.face_vertex_counts.iter().map(|&c| c as i64).sum();
        if counted != self.face_vertex_indices.len() as i64 {
            out.push("face vertex counts do not add up to the face-vertex list".into());
        }
        for set in &self.uv_sets {
            let n = (set.uvs.len() / 2) as i32;
            if !set.uvs.is_empty() {
                if let Some(bad) = set.face_vertex_uvs.iter().find(|&&u| u >= n) {
                    out.push(format!("UV set {} uses UV {bad} of {n}", set.index));
                }
            }
        }
        out
    }
}

/// The curve a nurbsCurve node stores (`.cc`, the cached curve, or `.cr`), if any.
pub fn nurbs_curve_from_values<'a>(
    values: impl IntoIterator<Item = (&'a PlugPath, &'a Value)>,
) -> Option<NurbsCurve> {
    let mut create = None;
    for (plug, value) in values {
        if let Value::NurbsCurve(c) = value {
            match plug.leaf() {
                "cc" | "cached" => return Some((**c).clone()),
                "cr" | "create" => create = Some((**c).clone()),
                _ => {}
            }
        }
    }
    create
}

impl NurbsCurve {
    /// The CVs as x y z (2D curves get z = 0; the w of rational curves is dropped).
    pub fn points(&self) -> Vec<[f64; 3]> {
        let s = self.stride().max(1);
        self.cvs
            .chunks(s)
            .map(|c| {
                [
                    c.first().copied().unwrap_or(0.0),
                    c.get(1).copied().unwrap_or(0.0),
                    if self.dimension >= 3 {
                        c.get(2).copied().unwrap_or(0.0)
                    } else {
                        0.0
                    },
                ]
            })
            .collect()
    }

    /// The weights of a rational curve (1 for every CV otherwise).
    pub fn weights(&self) -> Vec<f64> {
        let s = self.stride().max(1);
        if !self.rational {
            return vec![1.0; self.cv_count()];
        }
        self.cvs
            .chunks(s)
            .map(|c| c.last().copied().unwrap_or(1.0))
            .collect()
    }
}
