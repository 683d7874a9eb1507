//! Plain snapshot classes of the scene face: connections, references, requirements,
//! units, script nodes, edit reports and meshes. They copy what they show (small data)
//! or own numpy arrays (mesh data), so they stay valid after edits.

use mayaio::ascii::StatementId;
use mayaio::scene::mesh::Mesh;
use mayaio::scene::{EditReport, Reference, ReferenceStatus, Requirement, ScriptNode};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::prelude::*;

use super::node::PyNode;

/// One connection `source.attr -> destination.attr`.
#[pyclass(module = "mayaio.scene", name = "Connection", frozen)]
pub struct PyConnection {
    #[pyo3(get)]
    pub source: Py<PyNode>,
    #[pyo3(get)]
    pub destination: Py<PyNode>,
    /// The source attribute as written (`outColor`, `wm[0]`).
    #[pyo3(get)]
    pub source_attr: String,
    #[pyo3(get)]
    pub destination_attr: String,
    /// `node.attr` with the node's shortest unique name.
    #[pyo3(get)]
    pub source_plug: String,
    #[pyo3(get)]
    pub destination_plug: String,
    /// `-na`.
    #[pyo3(get)]
    pub next_available: bool,
    /// `-f`.
    #[pyo3(get)]
    pub force: bool,
    /// `-l on`.
    #[pyo3(get)]
    pub locked: bool,
    /// The connectAttr statement's id in this file (None for a loaded reference's).
    #[pyo3(get)]
    pub statement: Option<StatementId>,
}

#[pymethods]
impl PyConnection {
    fn __repr__(&self) -> String {
        format!(
            "Connection({:?} -> {:?})",
            self.source_plug, self.destination_plug
        )
    }
}

/// A `-rdi` preload record: (depth, namespace, reference node, path, deferred).
type PreloadTuple = (u32, Option<String>, Option<String>, String, bool);

/// A file reference (`file -r`) and what became of it.
#[pyclass(module = "mayaio.scene", name = "Reference", frozen)]
pub struct PyReference {
    /// The path as written.
    #[pyo3(get)]
    path: String,
    #[pyo3(get)]
    namespace: Option<String>,
    /// `-rpr`: the old-style renaming prefix.
    #[pyo3(get)]
    prefix: Option<String>,
    #[pyo3(get)]
    reference_node: Option<String>,
    #[pyo3(get)]
    file_type: Option<String>,
    #[pyo3(get)]
    options: Option<String>,
    #[pyo3(get)]
    deferred: bool,
    /// Where the file was found (None when not looked for or missing).
    #[pyo3(get)]
    resolved: Option<std::path::PathBuf>,
    #[pyo3(get)]
    resolved_by: Option<&'static str>,
    /// The candidate paths tried, in order.
    #[pyo3(get)]
    tried: Vec<String>,
    /// `not-loaded`, `deferred`, `loaded`, `missing`, `cycle`, `binary`, `unsupported`,
    /// `too-deep`, `failed`.
    #[pyo3(get)]
    status: &'static str,
    /// The reason for `unsupported` and `failed`.
    #[pyo3(get)]
    detail: Option<String>,
    #[pyo3(get)]
    is_binary: bool,
    /// Nested references from the `-rdi` preload records: (depth, namespace, reference
    /// node, path, deferred).
    #[pyo3(get)]
    nested: Vec<PreloadTuple>,
    /// The `file -r` statement's id.
    #[pyo3(get)]
    statement: StatementId,
}

impl From<&Reference> for PyReference {
    fn from(r: &Reference) -> Self {
        let (status, detail) = match &r.status {
            ReferenceStatus::NotLoaded => ("not-loaded", None),
            ReferenceStatus::Deferred => ("deferred", None),
            ReferenceStatus::Loaded => ("loaded", None),
            ReferenceStatus::Missing => ("missing", None),
            ReferenceStatus::Cycle => ("cycle", None),
            ReferenceStatus::Binary => ("binary", None),
            ReferenceStatus::Unsupported(s) => ("unsupported", Some(s.clone())),
            ReferenceStatus::TooDeep => ("too-deep", None),
            ReferenceStatus::Failed(s) => ("failed", Some(s.clone())),
            ReferenceStatus::Refused(s) => ("refused", Some(s.clone())),
        };
        PyReference {
            path: r.path.clone(),
            namespace: r.namespace.clone(),
            prefix: r.prefix.clone(),
            reference_node: r.reference_node.clone(),
            file_type: r.file_type.clone(),
            options: r.options.clone(),
            deferred: r.deferred,
            resolved: r.resolved.clone(),
            resolved_by: r.resolved_by,
            tried: r.tried.clone(),
            status,
            detail,
            is_binary: r.is_binary(),
            nested: r
                .nested
                .iter()
                .map(|n| {
                    (
                        n.depth,
                        n.namespace.clone(),
                        n.reference_node.clone(),
                        n.path.clone(),
                        n.deferred,
                    )
                })
                .collect(),
            statement: r.statement,
        }
    }
}

#[pymethods]
impl PyReference {
    /// True when the referenced file was read and its nodes are in the scene.
    #[getter]
    fn loaded(&self) -> bool {
        self.status == "loaded"
    }

    fn __repr__(&self) -> String {
        format!(
            "Reference({:?}, namespace={:?}, status={:?})",
            self.path, self.namespace, self.status
        )
    }
}

/// A `requires` statement.
#[pyclass(module = "mayaio.scene", name = "Requirement", frozen)]
pub struct PyRequirement {
    /// `maya` or the plug-in's name.
    #[pyo3(get)]
    plugin: String,
    #[pyo3(get)]
    version: String,
    #[pyo3(get)]
    node_types: Vec<String>,
    #[pyo3(get)]
    data_types: Vec<String>,
    #[pyo3(get)]
    statement: StatementId,
}

impl From<&Requirement> for PyRequirement {
    fn from(r: &Requirement) -> Self {
        PyRequirement {
            plugin: r.plugin.clone(),
            version: r.version.clone(),
            node_types: r.node_types.clone(),
            data_types: r.data_types.clone(),
            statement: r.statement,
        }
    }
}

#[pymethods]
impl PyRequirement {
    fn __repr__(&self) -> String {
        format!("Requirement({:?}, {:?})", self.plugin, self.version)
    }
}

/// The units `currentUnit` sets (Maya's defaults without one: cm, deg, film).
#[pyclass(module = "mayaio.scene", name = "Units", frozen)]
pub struct PyUnits {
    /// `cm`, `mm`, `m`, `in`, `ft` ...
    #[pyo3(get)]
    linear: &'static str,
    /// `deg`, `rad` ...
    #[pyo3(get)]
    angular: &'static str,
    /// `film`, `ntsc`, `pal`, `60fps` ...
    #[pyo3(get)]
    time: String,
    /// Frames per second of the time unit.
    #[pyo3(get)]
    fps: f64,
}

impl From<&mayaio::units::Units> for PyUnits {
    fn from(u: &mayaio::units::Units) -> Self {
        PyUnits {
            linear: u.linear.name(),
            angular: u.angular.name(),
            time: u.time.name().to_string(),
            fps: u.time.fps(),
        }
    }
}

#[pymethods]
impl PyUnits {
    fn __repr__(&self) -> String {
        format!(
            "Units(linear={:?}, angular={:?}, time={:?})",
            self.linear, self.angular, self.time
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.linear == other.linear && self.angular == other.angular && self.time == other.time
    }
}

/// A script node's code and when Maya would run it. Listed, never run.
#[pyclass(module = "mayaio.scene", name = "ScriptNode", frozen)]
pub struct PyScriptNode {
    #[pyo3(get)]
    name: String,
    /// `.b`: code Maya runs when the file opens (per `timing`).
    #[pyo3(get)]
    before: Option<String>,
    /// `.a`: code Maya runs when the file closes.
    #[pyo3(get)]
    after: Option<String>,
    /// `demand`, `open-close`, `gui-open-close`, ... (`.st`).
    #[pyo3(get)]
    timing: String,
    /// `mel` or `python`.
    #[pyo3(get)]
    language: &'static str,
    /// True when opening the file in Maya would run `before`.
    #[pyo3(get)]
    runs_on_open: bool,
}

impl From<&ScriptNode> for PyScriptNode {
    fn from(s: &ScriptNode) -> Self {
        let timing = serde_json::to_value(s.timing)
            .ok()
            .map(|v| match v {
                serde_json::Value::String(s) => s,
                other => other.to_string(),
            })
            .unwrap_or_default();
        PyScriptNode {
            name: s.name.clone(),
            before: s.before.clone(),
            after: s.after.clone(),
            timing,
            language: s.language,
            runs_on_open: s.runs_on_open,
        }
    }
}

#[pymethods]
impl PyScriptNode {
    fn __repr__(&self) -> String {
        format!(
            "ScriptNode({:?}, language={:?}, timing={:?}, runs_on_open={})",
            self.name, self.language, self.timing, self.runs_on_open
        )
    }
}

/// What an edit did: the ids of the statements it changed, inserted and deleted.
#[pyclass(module = "mayaio.scene", name = "EditReport", frozen)]
pub struct PyEditReport {
    #[pyo3(get)]
    changed: Vec<StatementId>,
    #[pyo3(get)]
    inserted: Vec<StatementId>,
    #[pyo3(get)]
    deleted: Vec<StatementId>,
    /// The node `create_node` made.
    #[pyo3(get)]
    node: Option<Py<PyNode>>,
}

impl PyEditReport {
    pub fn new(r: EditReport, node: Option<Py<PyNode>>) -> Self {
        PyEditReport {
            changed: r.changed,
            inserted: r.inserted,
            deleted: r.deleted,
            node,
        }
    }
}

#[pymethods]
impl PyEditReport {
    fn __repr__(&self) -> String {
        format!(
            "EditReport(changed={:?}, inserted={:?}, deleted={:?})",
            self.changed, self.inserted, self.deleted
        )
    }

    /// True when the edit touched no statement.
    #[getter]
    fn is_empty(&self) -> bool {
        self.changed.is_empty() && self.inserted.is_empty() && self.deleted.is_empty()
    }
}

/// One UV set of a mesh.
#[pyclass(module = "mayaio.scene", name = "UvSet", frozen)]
pub struct PyUvSet {
    /// The `.uvst[i]` index.
    #[pyo3(get)]
    index: u32,
    /// `.uvst[i].uvsn` (empty when the file does not name it).
    #[pyo3(get)]
    name: String,
    /// float64 (N, 2): u v per UV.
    #[pyo3(get)]
    uvs: Py<PyAny>,
    /// int32, one UV id per face-vertex (aligned with `face_vertex_indices`), -1 where the
    /// face has no UV in this set.
    #[pyo3(get)]
    face_vertex_uvs: Py<PyAny>,
}

#[pymethods]
impl PyUvSet {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let n = self.uvs.bind(py).len()?;
        Ok(format!("UvSet({}, {:?}, {n} uvs)", self.index, self.name))
    }
}

/// A polygon mesh as numpy arrays (file units; `.pt` tweaks added to the points).
#[pyclass(module = "mayaio.scene", name = "Mesh", frozen)]
pub struct PyMesh {
    /// float64 (N, 3).
    #[pyo3(get)]
    points: Py<PyAny>,
    /// int32 (E, 2): start and end vertex per edge.
    #[pyo3(get)]
    edges: Py<PyAny>,
    /// int32 (E,): 1 smooth, 0 hard.
    #[pyo3(get)]
    edge_smooth: Py<PyAny>,
    /// int32 (F,): vertices per face.
    #[pyo3(get)]
    face_vertex_counts: Py<PyAny>,
    /// int32: the vertices of every face's boundary loop, back to back.
    #[pyo3(get)]
    face_vertex_indices: Py<PyAny>,
    /// Holes: the face of each hole (uint32), its vertex count and its vertices (int32).
    #[pyo3(get)]
    hole_faces: Py<PyAny>,
    #[pyo3(get)]
    hole_vertex_counts: Py<PyAny>,
    #[pyo3(get)]
    hole_vertex_indices: Py<PyAny>,
    #[pyo3(get)]
    uv_sets: Vec<Py<PyUvSet>>,
    /// float64 (M, 3): `.n` per face-vertex as stored (1e20 marks a normal Maya computes
    /// itself); empty when absent.
    #[pyo3(get)]
    normals: Py<PyAny>,
    face_count: usize,
    vertex_count: usize,
}

fn rows<T: numpy::Element>(py: Python<'_>, v: Vec<T>, width: usize) -> PyResult<Py<PyAny>> {
    let n = v.len() / width;
    let mut v = v;
    v.truncate(n * width);
    Ok(PyArray1::from_vec(py, v)
        .reshape([n, width])?
        .into_any()
        .unbind())
}

impl PyMesh {
    pub fn new(py: Python<'_>, m: Mesh) -> PyResult<Self> {
        let face_count = m.face_count();
        let vertex_count = m.vertex_count();
        let mut uv_sets = Vec::with_capacity(m.uv_sets.len());
        for s in m.uv_sets {
            uv_sets.push(Py::new(
                py,
                PyUvSet {
                    index: s.index,
                    name: s.name,
                    uvs: rows(py, s.uvs, 2)?,
                    face_vertex_uvs: s.face_vertex_uvs.into_pyarray(py).into_any().unbind(),
                },
            )?);
        }
        Ok(PyMesh {
            points: rows(py, m.points, 3)?,
            edges: rows(py, m.edges, 2)?,
            edge_smooth: m.edge_smooth.into_pyarray(py).into_any().unbind(),
            face_vertex_counts: m.face_vertex_counts.into_pyarray(py).into_any().unbind(),
            face_vertex_indices: m.face_vertex_indices.into_pyarray(py).into_any().unbind(),
            hole_faces: m.hole_faces.into_pyarray(py).into_any().unbind(),
            hole_vertex_counts: m.hole_vertex_counts.into_pyarray(py).into_any().unbind(),
            hole_vertex_indices: m.hole_vertex_indices.into_pyarray(py).into_any().unbind(),
            uv_sets,
            normals: rows(py, m.normals, 3)?,
            face_count,
            vertex_count,
        })
    }
}

#[pymethods]
impl PyMesh {
    #[getter]
    fn face_count(&self) -> usize {
        self.face_count
    }

    #[getter]
    fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    fn __repr__(&self) -> String {
        format!(
            "Mesh({} vertices, {} faces)",
            self.vertex_count, self.face_count
        )
    }
}
