//! The Maya ASCII scene model for Python (`mayaio.read("shot.ma")`, `mayaio.scene`):
//! nodes, DAG, connections, references, typed values as numpy arrays, meshes, and the
//! semantic edits, all over the library's [`Scene`]. Loading releases the GIL.
//!
//! Submodules: `node` (the `Node` and `Attribute` views), `info` (snapshot classes),
//! `values` (typed values to Python and back), `access` (value decoding on the model).

mod access;
mod info;
mod node;
mod values;

use std::path::PathBuf;

use mayaio::ascii::scene::{
    ConnectOptions, LoadOptions, NewNode, NewReference, ReferenceMode, ReferenceSearch,
    ReparentOptions, RootMapping, TraverseOptions,
};
use mayaio::ascii::{ReadOptions, Scene};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::errors::IntoPyResult;
use info::{
    PyConnection, PyEditReport, PyMesh, PyReference, PyRequirement, PyScriptNode, PyUnits, PyUvSet,
};
use node::{connection_obj, node_obj, nodes_obj, parse_direction, PyAttribute, PyNode};

/// A traversal step: the node reached, its depth, the connection that led there.
type Hop = (Py<PyNode>, usize, Py<PyConnection>);
/// A relationship: kind, owner, members.
type RelationshipTuple = (String, Option<Py<PyNode>>, Vec<Py<PyNode>>);

/// A Maya ASCII scene.
#[pyclass(module = "mayaio.scene", name = "Scene")]
pub struct PyScene {
    pub scene: Scene,
}

/// A node given as a `Node` of this scene or as a name.
fn node_name(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(n) = obj.cast::<PyNode>() {
        return n.get().with(py, |n| Ok(n.path()));
    }
    obj.extract::<String>()
        .map_err(|_| PyTypeError::new_err("a node is a mayaio.scene.Node or a name (str)"))
}

fn load_options(
    references: &str,
    search_paths: Vec<PathBuf>,
    root_mappings: Vec<String>,
    variables: Option<std::collections::HashMap<String, String>>,
    schema_files: Vec<PathBuf>,
    lenient: bool,
    threads: usize,
) -> PyResult<LoadOptions> {
    // Studio attribute definitions extend the built-in schema.
    let schema = if schema_files.is_empty() {
        None
    } else {
        Some(std::sync::Arc::new(
            mayaio::ascii::schema::Schema::with_user_files(&schema_files).py_err()?,
        ))
    };
    let references = match references {
        "none" => ReferenceMode::None,
        "loaded" => ReferenceMode::Loaded,
        "all" => ReferenceMode::All,
        other => {
            return Err(PyValueError::new_err(format!(
                "references must be 'none', 'loaded' or 'all', not {other:?}"
            )))
        }
    };
    let mut mappings = Vec::new();
    for rule in &root_mappings {
        mappings.push(RootMapping::parse(rule).ok_or_else(|| {
            PyValueError::new_err(format!("root mapping {rule:?} is not FROM=TO"))
        })?);
    }
    let mut vars: Vec<(String, String)> = variables.unwrap_or_default().into_iter().collect();
    vars.sort();
    Ok(LoadOptions {
        read: ReadOptions { lenient, threads },
        references,
        search: ReferenceSearch {
            dirs: search_paths,
            mappings,
            vars,
            ..Default::default()
        },
        max_depth: 0,
        schema,
    })
}

impl PyScene {
    fn edited(&self, r: mayaio::ascii::scene::EditReport) -> PyEditReport {
        PyEditReport::new(r, None)
    }
}

#[pymethods]
impl PyScene {
    /// Parses .ma bytes into a scene (references resolve through `search_paths` only).
    #[staticmethod]
    #[pyo3(signature = (data, *, lenient = false, threads = 0))]
    fn parse(py: Python<'_>, data: Vec<u8>, lenient: bool, threads: usize) -> PyResult<PyScene> {
        let options = load_options(
            "none",
            Vec::new(),
            Vec::new(),
            None,
            Vec::new(),
            lenient,
            threads,
        )?;
        let scene = py
            .detach(|| {
                // .ma text or a .mb (read through its .ma form).
                Scene::parse_with(data, &options)
            })
            .py_err()?;
        Ok(PyScene { scene })
    }

    fn __repr__(&self) -> String {
        format!(
            "<mayaio.scene.Scene {} nodes, {} connections{}>",
            self.scene.node_count(),
            self.scene.connections().count(),
            self.scene
                .document()
                .name()
                .map(|n| format!(" from {n}"))
                .unwrap_or_default()
        )
    }

    /// The number of live nodes (created, default, referenced and named ones).
    fn __len__(&self) -> usize {
        self.scene.node_count()
    }

    /// `scene["pCube1"]`: Maya's name resolution (`|a|b`, `a|b`, `b`, `ns:b`, `:b`); a
    /// KeyError says why a name does not resolve (missing, ambiguous, invalid).
    fn __getitem__(slf: &Bound<'_, Self>, name: &str) -> PyResult<Py<PyNode>> {
        let py = slf.py();
        let me = slf.borrow();
        match me.scene.get(name) {
            Ok(n) => node_obj(py, &slf.clone().unbind(), &n),
            Err(e) => Err(PyKeyError::new_err(e.to_string())),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        self.scene.find(name).is_some()
    }

    /// The node `name` resolves to, or `default` when none or several do.
    #[pyo3(signature = (name, default = None))]
    fn get(
        slf: &Bound<'_, Self>,
        name: &str,
        default: Option<Py<PyAny>>,
    ) -> PyResult<Option<Py<PyAny>>> {
        let py = slf.py();
        let me = slf.borrow();
        match me.scene.find(name) {
            Some(n) => Ok(Some(node_obj(py, &slf.clone().unbind(), &n)?.into_any())),
            None => Ok(default),
        }
    }

    /// Nodes in load order, optionally of one `type` (exact type name) and whose name
    /// matches a glob (`*`, `?`; against the name with its namespace, or the DAG path
    /// when the glob has a `|`).
    #[pyo3(signature = (r#type = None, name = None))]
    fn nodes(
        slf: &Bound<'_, Self>,
        r#type: Option<&str>,
        name: Option<&str>,
    ) -> PyResult<Vec<Py<PyNode>>> {
        let py = slf.py();
        let me = slf.borrow();
        let handle = slf.clone().unbind();
        if r#type.is_none() && name.is_none() {
            let all: Vec<_> = me.scene.nodes().collect();
            return nodes_obj(py, &handle, &all);
        }
        nodes_obj(py, &handle, &me.scene.ls(r#type, name))
    }

    /// DAG nodes directly under the world, in creation order.
    fn roots(slf: &Bound<'_, Self>) -> PyResult<Vec<Py<PyNode>>> {
        let me = slf.borrow();
        nodes_obj(slf.py(), &slf.clone().unbind(), &me.scene.roots())
    }

    /// Connections: every one, or those of `node` (a Node or a name) in `direction`
    /// (`upstream`, `downstream`, `both`), optionally at attribute `attr` of it. Without
    /// a node, `attr` keeps connections whose source or destination attribute is `attr`.
    #[pyo3(signature = (node = None, attr = None, direction = "both"))]
    fn connections(
        slf: &Bound<'_, Self>,
        node: Option<&Bound<'_, PyAny>>,
        attr: Option<&str>,
        direction: &str,
    ) -> PyResult<Vec<Py<PyConnection>>> {
        let py = slf.py();
        let d = parse_direction(direction)?;
        let handle = slf.clone().unbind();
        let node = node.map(|n| node_name(py, n)).transpose()?;
        let me = slf.borrow();
        match node {
            Some(name) => {
                let n = me
                    .scene
                    .get(&name)
                    .map_err(|e| PyKeyError::new_err(e.to_string()))?;
                n.connections(d, attr)
                    .iter()
                    .map(|c| connection_obj(py, &handle, c))
                    .collect()
            }
            None => me
                .scene
                .connections()
                .filter(|c| {
                    attr.is_none_or(|a| {
                        let (s, t) = (c.source_attr(), c.destination_attr());
                        match d {
                            mayaio::ascii::scene::Direction::Upstream => t == a,
                            mayaio::ascii::scene::Direction::Downstream => s == a,
                            mayaio::ascii::scene::Direction::Both => s == a || t == a,
                        }
                    })
                })
                .map(|c| connection_obj(py, &handle, &c))
                .collect(),
        }
    }

    /// Follows connections from `node` breadth first: `(node, depth, connection)` for
    /// every node reached (each once), at most `depth` hops (0: no limit), reporting only
    /// nodes of `types` when given; `attr` restricts the first hop to that attribute.
    #[pyo3(signature = (node, direction = "downstream", depth = 0, types = None, attr = None))]
    fn traverse(
        slf: &Bound<'_, Self>,
        node: &Bound<'_, PyAny>,
        direction: &str,
        depth: usize,
        types: Option<Vec<String>>,
        attr: Option<String>,
    ) -> PyResult<Vec<Hop>> {
        let py = slf.py();
        let d = parse_direction(direction)?;
        let name = node_name(py, node)?;
        let handle = slf.clone().unbind();
        let me = slf.borrow();
        let start = me
            .scene
            .get(&name)
            .map_err(|e| PyKeyError::new_err(e.to_string()))?;
        let options = TraverseOptions {
            max_depth: depth,
            types: types.unwrap_or_default(),
            attr,
        };
        me.scene
            .traverse(start, d, &options)
            .iter()
            .map(|h| {
                Ok((
                    node_obj(py, &handle, &h.node)?,
                    h.depth,
                    connection_obj(py, &handle, &h.via)?,
                ))
            })
            .collect()
    }

    /// `relationship` statements: (kind, owner, members).
    fn relationships(slf: &Bound<'_, Self>) -> PyResult<Vec<RelationshipTuple>> {
        let py = slf.py();
        let handle = slf.clone().unbind();
        let me = slf.borrow();
        me.scene
            .relationships()
            .iter()
            .map(|r| {
                Ok((
                    r.kind.clone(),
                    r.owner.map(|o| node_obj(py, &handle, &o)).transpose()?,
                    nodes_obj(py, &handle, &r.members)?,
                ))
            })
            .collect()
    }

    /// File references (`file -r`) in file order.
    #[getter]
    fn references(&self) -> Vec<PyReference> {
        self.scene
            .references()
            .iter()
            .map(PyReference::from)
            .collect()
    }

    /// The `requires` statements.
    #[getter]
    fn requires(&self) -> Vec<PyRequirement> {
        self.scene
            .requires()
            .iter()
            .map(PyRequirement::from)
            .collect()
    }

    /// `fileInfo` key -> value.
    #[getter]
    fn file_info(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let d = PyDict::new(py);
        for f in self.scene.file_info() {
            d.set_item(&f.key, &f.value)?;
        }
        Ok(d.into_any().unbind())
    }

    /// The units in effect at the end of the file.
    #[getter]
    fn units(&self) -> PyUnits {
        PyUnits::from(&self.scene.units())
    }

    /// The Maya version of the header (`2024`).
    #[getter]
    fn version(&self) -> Option<String> {
        self.scene.version().map(str::to_string)
    }

    /// The file this scene was read from.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.scene.path().map(|p| p.to_path_buf())
    }

    /// Script nodes with their code and when Maya would run it (never run here).
    #[getter]
    fn script_nodes(&self) -> Vec<PyScriptNode> {
        self.scene
            .script_nodes()
            .iter()
            .map(PyScriptNode::from)
            .collect()
    }

    /// Problems met while building the model (unresolved names, references that could
    /// not be loaded), as located messages.
    #[getter]
    fn problems(&self) -> Vec<String> {
        self.scene
            .problems()
            .iter()
            .map(|d| d.to_string())
            .collect()
    }

    /// Node counts by type, for the nodes this file creates.
    #[getter]
    fn node_types(&self) -> std::collections::BTreeMap<String, usize> {
        self.scene.created_type_counts()
    }

    /// The number of nodes this file creates (createNode statements in effect).
    #[getter]
    fn created_count(&self) -> usize {
        self.scene.created_count()
    }

    /// The number of connectAttr statements of this file in effect.
    #[getter]
    fn connection_count(&self) -> usize {
        self.scene.own_connection_count()
    }

    /// Bumped by edits that rebuild the tables (reference edits); nodes looked up before
    /// must be looked up again.
    #[getter]
    fn generation(&self) -> u64 {
        self.scene.generation()
    }

    /// True once an edit changed the document.
    #[getter]
    fn is_modified(&self) -> bool {
        self.scene.document().is_modified()
    }

    /// The lossless statement document (`mayaio.ascii.Document`) of the current bytes: a
    /// snapshot, edits to it do not change the scene.
    #[getter]
    fn document(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let bytes = PyBytes::new(py, &py.detach(|| self.scene.to_bytes()));
        Ok(py
            .import("mayaio.ascii")?
            .call_method1("parse", (bytes,))?
            .unbind())
    }

    /// The document's bytes (the exact input when unchanged).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let bytes = py.detach(|| self.scene.to_bytes());
        PyBytes::new(py, &bytes)
    }

    /// Writes the (edited) document atomically; `.gz` names are compressed.
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let name = path.to_string_lossy().into_owned();
        py.detach(|| self.scene.write(&name)).py_err()
    }

    // ----- edits -----

    /// Sets `node.attr` to `value` (file units): a scalar, str, `mayaio.ascii.Word`, or a
    /// sequence / numpy array of them (flattened), with an optional `-type`
    /// (`double3` is implied for 3 numbers on the known compounds like `t`).
    #[pyo3(signature = (node, attr, value, *, r#type = None))]
    fn set_attr(
        slf: &Bound<'_, Self>,
        node: &Bound<'_, PyAny>,
        attr: &str,
        value: &Bound<'_, PyAny>,
        r#type: Option<&str>,
    ) -> PyResult<PyEditReport> {
        let name = node_name(slf.py(), node)?;
        let encoding = slf.borrow().scene.document().encoding();
        let mut args = Vec::new();
        values::args_from_py(value, encoding, &mut args)?;
        let mut me = slf.borrow_mut();
        let r = me.scene.set_attr(&name, attr, r#type, &args).py_err()?;
        Ok(me.edited(r))
    }

    /// Creates a node (`createNode type -n name [-p parent] [-s]`, `rename -uid`); the
    /// report's `node` is the new node.
    #[pyo3(signature = (r#type, name, *, parent = None, shared = false, uuid = None))]
    fn create_node(
        slf: &Bound<'_, Self>,
        r#type: &str,
        name: &str,
        parent: Option<&Bound<'_, PyAny>>,
        shared: bool,
        uuid: Option<String>,
    ) -> PyResult<PyEditReport> {
        let py = slf.py();
        let parent = parent.map(|p| node_name(py, p)).transpose()?;
        let new = NewNode {
            type_name: r#type.to_string(),
            name: name.to_string(),
            parent,
            shared,
            uuid,
        };
        let (id, r) = slf.borrow_mut().scene.create_node(&new).py_err()?;
        let generation = slf.borrow().scene.generation();
        let node = Py::new(
            py,
            PyNode {
                scene: slf.clone().unbind(),
                id,
                generation,
            },
        )?;
        Ok(PyEditReport::new(r, Some(node)))
    }

    /// Deletes a node and every statement that refers to it (attributes, connections,
    /// relationship members, selects, children not reparented elsewhere).
    fn delete_node(slf: &Bound<'_, Self>, node: &Bound<'_, PyAny>) -> PyResult<PyEditReport> {
        let name = node_name(slf.py(), node)?;
        let mut me = slf.borrow_mut();
        let r = me.scene.delete_node(&name).py_err()?;
        Ok(me.edited(r))
    }

    /// Renames a node; every statement that names it is updated.
    fn rename_node(
        slf: &Bound<'_, Self>,
        node: &Bound<'_, PyAny>,
        new_name: &str,
    ) -> PyResult<PyEditReport> {
        let name = node_name(slf.py(), node)?;
        let mut me = slf.borrow_mut();
        let r = me.scene.rename_node(&name, new_name).py_err()?;
        Ok(me.edited(r))
    }

    /// Renames a namespace (nodes, plugs, references, reference edits).
    fn rename_namespace(&mut self, old: &str, new: &str) -> PyResult<PyEditReport> {
        let r = self.scene.rename_namespace(old, new).py_err()?;
        Ok(self.edited(r))
    }

    /// Moves `node` under `parent` (None: the world); `add` makes an instance instead,
    /// `relative` keeps the local transform (`parent -r`).
    #[pyo3(signature = (node, parent, *, add = false, relative = false))]
    fn reparent(
        slf: &Bound<'_, Self>,
        node: &Bound<'_, PyAny>,
        parent: Option<&Bound<'_, PyAny>>,
        add: bool,
        relative: bool,
    ) -> PyResult<PyEditReport> {
        let py = slf.py();
        let name = node_name(py, node)?;
        let parent = parent.map(|p| node_name(py, p)).transpose()?;
        let mut me = slf.borrow_mut();
        let r = me
            .scene
            .reparent(&name, parent.as_deref(), ReparentOptions { add, relative })
            .py_err()?;
        Ok(me.edited(r))
    }

    /// `connectAttr src dst` (plugs `node.attr`); `force` replaces an existing input.
    #[pyo3(signature = (source, destination, *, force = false, lock = false, next_available = false))]
    fn connect(
        &mut self,
        source: &str,
        destination: &str,
        force: bool,
        lock: bool,
        next_available: bool,
    ) -> PyResult<PyEditReport> {
        let options = ConnectOptions {
            force,
            lock,
            next_available,
        };
        let r = self.scene.connect(source, destination, options).py_err()?;
        Ok(self.edited(r))
    }

    /// Removes the connection `src -> dst`.
    fn disconnect(&mut self, source: &str, destination: &str) -> PyResult<PyEditReport> {
        let r = self.scene.disconnect(source, destination).py_err()?;
        Ok(self.edited(r))
    }

    /// Adds (or replaces) a `requires` line.
    #[pyo3(signature = (plugin, version, *, node_types = Vec::new(), data_types = Vec::new()))]
    fn add_requires(
        &mut self,
        plugin: &str,
        version: &str,
        node_types: Vec<String>,
        data_types: Vec<String>,
    ) -> PyResult<PyEditReport> {
        let nt: Vec<&str> = node_types.iter().map(String::as_str).collect();
        let dt: Vec<&str> = data_types.iter().map(String::as_str).collect();
        let r = self
            .scene
            .add_requires(plugin, version, &nt, &dt)
            .py_err()?;
        Ok(self.edited(r))
    }

    /// Removes the `requires` line of `plugin`.
    fn remove_requires(&mut self, plugin: &str) -> PyResult<PyEditReport> {
        let r = self.scene.remove_requires(plugin).py_err()?;
        Ok(self.edited(r))
    }

    /// Sets (or adds) a `fileInfo` entry.
    fn set_file_info(&mut self, key: &str, value: &str) -> PyResult<PyEditReport> {
        let r = self.scene.set_file_info(key, value).py_err()?;
        Ok(self.edited(r))
    }

    /// Removes a `fileInfo` entry.
    fn remove_file_info(&mut self, key: &str) -> PyResult<PyEditReport> {
        let r = self.scene.remove_file_info(key).py_err()?;
        Ok(self.edited(r))
    }

    /// Adds a file reference (preload record, `file -r`, reference node). Rebuilds the
    /// scene's tables: look nodes up again afterwards.
    #[pyo3(signature = (path, namespace, *, reference_node = None, file_type = None, deferred = false, options = None))]
    fn add_reference(
        &mut self,
        path: PathBuf,
        namespace: &str,
        reference_node: Option<String>,
        file_type: Option<String>,
        deferred: bool,
        options: Option<String>,
    ) -> PyResult<PyEditReport> {
        let new = NewReference {
            path: path.to_string_lossy().into_owned(),
            namespace: namespace.to_string(),
            reference_node,
            file_type,
            deferred,
            options,
        };
        let r = self.scene.add_reference(&new).py_err()?;
        Ok(self.edited(r))
    }

    /// Points a reference (by reference node, namespace or path) at another file.
    fn retarget_reference(&mut self, key: &str, new_path: PathBuf) -> PyResult<PyEditReport> {
        let r = self
            .scene
            .retarget_reference(key, &new_path.to_string_lossy())
            .py_err()?;
        Ok(self.edited(r))
    }

    /// Removes a reference (by reference node, namespace or path) and its statements.
    fn remove_reference(&mut self, key: &str) -> PyResult<PyEditReport> {
        let r = self.scene.remove_reference(key).py_err()?;
        Ok(self.edited(r))
    }
}

/// Reads a scene; references are loaded as `references` asks (`none`, `loaded`, `all`).
#[pyfunction]
#[pyo3(signature = (path, *, references = "none", search_paths = Vec::new(), root_mappings = Vec::new(), variables = None, schema_files = Vec::new(), lenient = false, threads = 0))]
#[allow(clippy::too_many_arguments)] // mirrors the keyword arguments of mayaio.scene.read
fn read_scene(
    py: Python<'_>,
    path: PathBuf,
    references: &str,
    search_paths: Vec<PathBuf>,
    root_mappings: Vec<String>,
    variables: Option<std::collections::HashMap<String, String>>,
    schema_files: Vec<PathBuf>,
    lenient: bool,
    threads: usize,
) -> PyResult<PyScene> {
    let options = load_options(
        references,
        search_paths,
        root_mappings,
        variables,
        schema_files,
        lenient,
        threads,
    )?;
    let name = path.to_string_lossy().into_owned();
    let scene = py
        .detach(|| Scene::read_with(&mayaio::io::Opener::new(), &name, &options))
        .py_err()?;
    Ok(PyScene { scene })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // The native module is flat: prefixed names; `mayaio.scene` gives them their own.
    m.add("SceneScene", py.get_type::<PyScene>())?;
    m.add("SceneNode", py.get_type::<PyNode>())?;
    m.add("SceneAttribute", py.get_type::<PyAttribute>())?;
    m.add("SceneConnection", py.get_type::<PyConnection>())?;
    m.add("SceneReference", py.get_type::<PyReference>())?;
    m.add("SceneRequirement", py.get_type::<PyRequirement>())?;
    m.add("SceneUnits", py.get_type::<PyUnits>())?;
    m.add("SceneScriptNode", py.get_type::<PyScriptNode>())?;
    m.add("SceneEditReport", py.get_type::<PyEditReport>())?;
    m.add("SceneMesh", py.get_type::<PyMesh>())?;
    m.add("SceneUvSet", py.get_type::<PyUvSet>())?;
    m.add_function(wrap_pyfunction!(read_scene, m)?)?;
    Ok(())
}
