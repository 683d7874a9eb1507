//! `Node` and `Attribute`: views of one node of a `Scene` (a scene handle and the node's
//! id), looked up again on every access so that they follow edits.

use mayaio::scene::{Attr, Direction, Node, NodeId};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyKeyError, PyLookupError, PyValueError};
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;

use super::info::{PyConnection, PyMesh, PyReference};
use super::{access, values, PyScene};
use crate::errors::IntoPyResult;

/// A node of a scene.
#[pyclass(module = "mayaio.scene", name = "Node", frozen)]
pub struct PyNode {
    pub scene: Py<PyScene>,
    pub id: NodeId,
    pub generation: u64,
}

pub fn node_obj(py: Python<'_>, scene: &Py<PyScene>, n: &Node<'_>) -> PyResult<Py<PyNode>> {
    Py::new(
        py,
        PyNode {
            scene: scene.clone_ref(py),
            id: n.id(),
            generation: n.scene().generation(),
        },
    )
}

pub fn nodes_obj(
    py: Python<'_>,
    scene: &Py<PyScene>,
    ns: &[Node<'_>],
) -> PyResult<Vec<Py<PyNode>>> {
    ns.iter().map(|n| node_obj(py, scene, n)).collect()
}

pub fn connection_obj(
    py: Python<'_>,
    scene: &Py<PyScene>,
    c: &mayaio::scene::Connection<'_>,
) -> PyResult<Py<PyConnection>> {
    let statement = c
        .statement()
        .filter(|_| c.reference_index().is_none())
        .map(|s| s.id());
    Py::new(
        py,
        PyConnection {
            source: node_obj(py, scene, &c.source())?,
            destination: node_obj(py, scene, &c.destination())?,
            source_attr: c.source_attr(),
            destination_attr: c.destination_attr(),
            source_plug: c.source_plug(),
            destination_plug: c.destination_plug(),
            next_available: c.next_available(),
            force: c.force(),
            locked: c.locked(),
            statement,
        },
    )
}

pub fn matrix_obj(py: Python<'_>, m: [[f64; 4]; 4]) -> PyResult<Py<PyAny>> {
    let flat: Vec<f64> = m.iter().flatten().copied().collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([4, 4])?
        .into_any()
        .unbind())
}

pub fn parse_direction(d: &str) -> PyResult<Direction> {
    match d {
        "upstream" | "in" | "incoming" | "inputs" => Ok(Direction::Upstream),
        "downstream" | "out" | "outgoing" | "outputs" => Ok(Direction::Downstream),
        "both" => Ok(Direction::Both),
        other => Err(PyValueError::new_err(format!(
            "direction must be 'upstream', 'downstream' or 'both', not {other:?}"
        ))),
    }
}

impl PyNode {
    /// Runs `f` on the node, failing when edits deleted it or rebuilt the scene.
    pub fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&Node<'_>) -> PyResult<R>) -> PyResult<R> {
        let s = self.scene.get().reading(py)?;
        if s.generation() != self.generation {
            return Err(PyLookupError::new_err(
                "the scene's tables were rebuilt by a reference edit since this node was \
                 looked up; look it up again by name",
            ));
        }
        let node = s
            .node(self.id)
            .ok_or_else(|| PyLookupError::new_err("the node was deleted from the scene"))?;
        f(&node)
    }

    fn attr_value(&self, py: Python<'_>, name: &str) -> PyResult<Option<Py<PyAny>>> {
        let v = self.with(py, |n| match n.attr(name) {
            Some(a) => access::value(&a).py_err(),
            None => Ok(None),
        })?;
        v.map(|v| values::value_to_py(py, v)).transpose()
    }
}

#[pymethods]
impl PyNode {
    /// The leaf name with its namespace (`ns:pCube1`).
    #[getter]
    fn name(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |n| Ok(n.name()))
    }

    /// The node type (`transform`); None when the file never says (nodes of unloaded
    /// references).
    #[getter]
    fn r#type(&self, py: Python<'_>) -> PyResult<Option<String>> {
        self.with(py, |n| Ok(n.type_name().map(str::to_string)))
    }

    /// The namespace (`ns`; empty for the root namespace).
    #[getter]
    fn namespace(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |n| Ok(n.namespace()))
    }

    /// The full DAG path through first parents (`|group1|pCube1`); the name for DG nodes.
    #[getter]
    fn path(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |n| Ok(n.path()))
    }

    /// Every full DAG path (several for instanced nodes), at most 10,000:
    /// `path_count` says how many there are.
    #[getter]
    fn paths(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.with(py, |n| Ok(n.paths()))
    }

    /// How many full DAG paths the node has (instancing multiplies them), listed or not.
    #[getter]
    fn path_count(&self, py: Python<'_>) -> PyResult<u64> {
        self.with(py, |n| Ok(n.path_count()))
    }

    /// Levels of the first path (1: directly under the world; 1 for DG nodes).
    #[getter]
    fn depth(&self, py: Python<'_>) -> PyResult<usize> {
        self.with(py, |n| Ok(n.depth()))
    }

    /// The shortest name that resolves to this node alone.
    #[getter]
    fn short_name(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |n| Ok(n.short_name()))
    }

    /// The UUID from `rename -uid` (None when the file gives none).
    #[getter]
    fn uuid(&self, py: Python<'_>) -> PyResult<Option<String>> {
        self.with(py, |n| Ok(n.uuid()))
    }

    /// `created`, `default`, `referenced`, `unloaded` or `unknown`.
    #[getter]
    fn origin(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.with(py, |n| Ok(n.origin().name()))
    }

    #[getter]
    fn is_dag(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |n| Ok(n.is_dag()))
    }

    /// `createNode -s`.
    #[getter]
    fn is_shared(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |n| Ok(n.is_shared()))
    }

    /// `lockNode -l 1`.
    #[getter]
    fn is_locked(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |n| Ok(n.is_locked()))
    }

    /// The reference this node comes from (loaded or not).
    #[getter]
    fn reference(&self, py: Python<'_>) -> PyResult<Option<PyReference>> {
        self.with(py, |n| Ok(n.reference().map(PyReference::from)))
    }

    /// The first DAG parent (None under the world and for DG nodes).
    #[getter]
    fn parent(&self, py: Python<'_>) -> PyResult<Option<Py<PyNode>>> {
        self.with(py, |n| {
            n.parent()
                .map(|p| node_obj(py, &self.scene, &p))
                .transpose()
        })
    }

    /// Every DAG parent (several for instanced nodes).
    #[getter]
    fn parents(&self, py: Python<'_>) -> PyResult<Vec<Py<PyNode>>> {
        self.with(py, |n| nodes_obj(py, &self.scene, &n.parents()))
    }

    /// DAG children in creation order.
    #[getter]
    fn children(&self, py: Python<'_>) -> PyResult<Vec<Py<PyNode>>> {
        self.with(py, |n| nodes_obj(py, &self.scene, &n.children()))
    }

    /// Every DAG node below this one.
    fn descendants(&self, py: Python<'_>) -> PyResult<Vec<Py<PyNode>>> {
        self.with(py, |n| nodes_obj(py, &self.scene, &n.descendants()))
    }

    /// The world matrix (numpy float64 4x4, row vectors: translation in the last row),
    /// from the stored attributes, in internal units (cm, radians); None for DG nodes.
    #[getter]
    fn world_matrix(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let m = self.with(py, |n| Ok(n.world_matrix()))?;
        m.map(|m| matrix_obj(py, m)).transpose()
    }

    /// The local matrix (identity for shapes); None for DG nodes.
    #[getter]
    fn local_matrix(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let m = self.with(py, |n| Ok(n.local_matrix()))?;
        m.map(|m| matrix_obj(py, m)).transpose()
    }

    /// The value of attribute `name` (long or short name, `t` / `translate`, elements
    /// `vt[3]`, children `uvst[0].uvsn`) as the file sets it, in file units; `default`
    /// when no statement sets it.
    #[pyo3(signature = (name, default = None))]
    fn attr(
        &self,
        py: Python<'_>,
        name: &str,
        default: Option<Py<PyAny>>,
    ) -> PyResult<Option<Py<PyAny>>> {
        Ok(self.attr_value(py, name)?.or(default))
    }

    /// `node["translate"]`: what `mayaio get` shows — the file's value, else the schema's
    /// default; a KeyError when the file does not set it and there is no default.
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        let v = self.with(py, |n| {
            n.read(name, mayaio::scene::ValueUnits::File)
                .map(|r| r.value)
                .py_err()
        })?;
        match v {
            Some(v) => values::value_to_py(py, v),
            None => {
                let node = self.with(py, |n| Ok(n.name()))?;
                Err(PyKeyError::new_err(format!(
                    "{node}.{name}: the file sets no value for this attribute"
                )))
            }
        }
    }

    /// `node["translate"] = (1, 2, 3)`: `Scene.set_attr` on this node.
    fn __setitem__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let mut items = Vec::new();
        values::items_from_py(value, &mut items)?;
        let mut s = self.scene.get().editing(py)?;
        if s.generation() != self.generation {
            return Err(PyLookupError::new_err(
                "the scene's tables were rebuilt since this node was looked up; look it up \
                 again by name",
            ));
        }
        s.set_node_value(
            self.id,
            name,
            &mayaio::scene::ValueInput::Items(items),
            &mayaio::scene::SetOptions::default(),
        )
        .py_err()?;
        Ok(())
    }

    fn __contains__(&self, py: Python<'_>, name: &str) -> PyResult<bool> {
        self.with(py, |n| Ok(n.attr(name).is_some()))
    }

    /// The attribute `name` with its flags and statements (None when the file does not
    /// set it).
    fn attribute(slf: &Bound<'_, Self>, name: &str) -> PyResult<Option<PyAttribute>> {
        let py = slf.py();
        let me = slf.get();
        let found = me.with(py, |n| Ok(n.attr(name).map(|a| a.name.clone())))?;
        Ok(found.map(|name| PyAttribute {
            node: slf.clone().unbind(),
            name,
        }))
    }

    /// The names of the attributes the file sets, in order of first appearance.
    fn attributes(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.with(py, |n| {
            Ok(n.attributes().into_iter().map(|a| a.name).collect())
        })
    }

    /// Every attribute the file sets, decoded: `{name: value}` (file units).
    fn values(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let decoded = self.with(py, |n| {
            let mut out = Vec::new();
            for a in n.attributes() {
                out.push((a.name.clone(), access::value(&a).py_err()?));
            }
            Ok(out)
        })?;
        let d = pyo3::types::PyDict::new(py);
        for (k, v) in decoded {
            match v {
                Some(v) => d.set_item(k, values::value_to_py(py, v)?)?,
                None => d.set_item(k, py.None())?,
            }
        }
        Ok(d.into_any().unbind())
    }

    /// The names of the node's dynamic attributes (`addAttr`): (long, short).
    fn dynamic_attributes(&self, py: Python<'_>) -> PyResult<Vec<(String, Option<String>)>> {
        self.with(py, |n| Ok(n.dynamic_attribute_names()))
    }

    /// Connections in `direction` (`upstream`, `downstream` or `both`), optionally only
    /// those at attribute `attr` (its elements and children count).
    #[pyo3(signature = (direction = "both", attr = None))]
    fn connections(
        &self,
        py: Python<'_>,
        direction: &str,
        attr: Option<&str>,
    ) -> PyResult<Vec<Py<PyConnection>>> {
        let d = parse_direction(direction)?;
        self.with(py, |n| {
            n.connections(d, attr)
                .iter()
                .map(|c| connection_obj(py, &self.scene, c))
                .collect()
        })
    }

    /// Incoming connections (what drives this node), optionally at `attr`.
    #[pyo3(signature = (attr = None))]
    fn inputs(&self, py: Python<'_>, attr: Option<&str>) -> PyResult<Vec<Py<PyConnection>>> {
        self.connections(py, "upstream", attr)
    }

    /// Outgoing connections (what this node drives), optionally at `attr`.
    #[pyo3(signature = (attr = None))]
    fn outputs(&self, py: Python<'_>, attr: Option<&str>) -> PyResult<Vec<Py<PyConnection>>> {
        self.connections(py, "downstream", attr)
    }

    /// The polygon mesh of a mesh node that carries its own data (None otherwise).
    fn mesh(&self, py: Python<'_>) -> PyResult<Option<PyMesh>> {
        let m = self.with(py, |n| access::mesh(n).py_err())?;
        m.map(|m| PyMesh::new(py, m)).transpose()
    }

    /// The ids of this node's member statements in this file, in order.
    fn statements(&self, py: Python<'_>) -> PyResult<Vec<mayaio::ascii::StatementId>> {
        self.with(py, |n| Ok(n.statements().iter().map(|s| s.id()).collect()))
    }

    /// The scene this node belongs to.
    #[getter]
    fn scene(&self, py: Python<'_>) -> Py<PyScene> {
        self.scene.clone_ref(py)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        self.with(py, |n| {
            Ok(format!(
                "Node({:?}, type={:?})",
                n.path(),
                n.type_name().unwrap_or("?")
            ))
        })
        .unwrap_or_else(|e| format!("Node(<{e}>)"))
    }

    fn __str__(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |n| Ok(n.short_name()))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PyNode>() {
            Ok(o) => {
                let o = o.get();
                o.scene.is(&self.scene) && o.id == self.id && o.generation == self.generation
            }
            Err(_) => false,
        }
    }

    fn __hash__(&self) -> u64 {
        (self.scene.as_ptr() as u64).rotate_left(17) ^ u64::from(self.id) ^ (self.generation << 48)
    }
}

/// An attribute of a node as the file sets it: its setAttr statements, flags and value.
#[pyclass(module = "mayaio.scene", name = "Attribute", frozen)]
pub struct PyAttribute {
    node: Py<PyNode>,
    /// The attribute as asked for.
    #[pyo3(get)]
    name: String,
}

impl PyAttribute {
    fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&Attr<'_>) -> PyResult<R>) -> PyResult<R> {
        let name = self.name.clone();
        self.node.get().with(py, |n| {
            let a = n.attr(&name).ok_or_else(|| {
                PyLookupError::new_err(format!("{}.{name} is no longer set", n.name()))
            })?;
            f(&a)
        })
    }
}

#[pymethods]
impl PyAttribute {
    #[getter]
    fn node(&self, py: Python<'_>) -> Py<PyNode> {
        self.node.clone_ref(py)
    }

    /// The value in file units (what `currentUnit` said).
    #[getter]
    fn value(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let v = self.with(py, |a| access::value(a).py_err())?;
        v.map(|v| values::value_to_py(py, v)).transpose()
    }

    /// The value in internal units (cm, radians, seconds).
    #[getter]
    fn internal_value(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let v = self.with(py, |a| {
            let groups = access::decode(a).py_err()?;
            let units = a.units();
            Ok(groups
                .into_iter()
                .rev()
                .find_map(|g| g.internal_value(&units)))
        })?;
        v.map(|v| values::value_to_py(py, v)).transpose()
    }

    /// The value's Maya type (`double3`, `polyFaces`, `string` ...), None when unknown.
    #[getter]
    fn r#type(&self, py: Python<'_>) -> PyResult<Option<String>> {
        self.with(py, |a| {
            let groups = access::decode(a).py_err()?;
            Ok(groups.last().and_then(|g| {
                g.type_name
                    .clone()
                    .or_else(|| g.value.as_ref().map(|v| v.type_name().to_string()))
            }))
        })
    }

    /// True when neither the schema nor the file's addAttr defines the attribute.
    #[getter]
    fn unknown(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |a| {
            Ok(access::decode(a)
                .py_err()?
                .iter()
                .all(|g| g.unknown_attribute))
        })
    }

    /// The plugs the statements write, as written (`vt[0:7]`).
    #[getter]
    fn plugs(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.with(py, |a| Ok(a.plugs()))
    }

    /// `-k`, `-l`, `-cb`, `-av`, `-s`, `-type` as the statements set them.
    #[getter]
    fn flags(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let f = self.with(py, |a| Ok(a.flags()))?;
        let d = pyo3::types::PyDict::new(py);
        d.set_item("keyable", f.keyable)?;
        d.set_item("locked", f.locked)?;
        d.set_item("channel_box", f.channel_box)?;
        d.set_item("altered_value", f.altered_value)?;
        d.set_item("size", f.size)?;
        d.set_item("type", f.type_name)?;
        d.into_py_any(py)
    }

    /// The setAttr statements' ids, in file order.
    #[getter]
    fn statements(&self, py: Python<'_>) -> PyResult<Vec<mayaio::ascii::StatementId>> {
        self.with(py, |a| Ok(a.statements.iter().map(|s| s.id()).collect()))
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let node = self
            .node
            .get()
            .with(py, |n| Ok(n.name()))
            .unwrap_or_default();
        format!("Attribute({node}.{})", self.name)
    }
}
