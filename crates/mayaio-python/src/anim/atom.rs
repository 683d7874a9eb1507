//! ATOM files for Python (`mayaio.anim.read_atom`, `mayaio.anim.AtomFile`).

use mayaio::anim::atom::{self, AtomFile, AttrData, Conversion};
use mayaio::anim::file::{ReadOptions, Strictness, WriteOptions};
use mayaio::error::Diagnostic;
use mayaio::units::Units;
use numpy::PyArray1;
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use super::{evaluate_scaled, warning, PyAnimFile, PyCurve, PyWarning};
use crate::errors::IntoPyResult;
use crate::source::{as_name, input};

/// An ATOM file: header, node blocks with their curves, static and baked values.
#[pyclass(module = "mayaio.anim", name = "AtomFile")]
pub struct PyAtomFile {
    inner: AtomFile,
    warnings: Vec<Diagnostic>,
}

fn skipped(conv: &Conversion) -> Vec<(String, String)> {
    conv.skipped.clone()
}

/// What a conversion could not carry over, as `(what, why)` pairs.
type Losses = Vec<(String, String)>;

#[pymethods]
impl PyAtomFile {
    /// An ATOM file from an `AnimFile` clipboard (one node block per clipboard row, every
    /// node a `dagNode`), and what could not be carried over as `(what, why)` pairs.
    #[staticmethod]
    fn from_anim(
        py: Python<'_>,
        anim: PyRef<'_, PyAnimFile>,
    ) -> PyResult<(Py<PyAtomFile>, Losses)> {
        let (inner, conv) = AtomFile::from_anim_file(&anim.inner);
        let file = Py::new(
            py,
            PyAtomFile {
                inner,
                warnings: Vec::new(),
            },
        )?;
        Ok((file, skipped(&conv)))
    }

    #[getter]
    fn atom_version(&self) -> String {
        self.inner.header.atom_version.clone()
    }

    #[getter]
    fn maya_version(&self) -> String {
        self.inner.header.maya_version.clone()
    }

    /// `mayaSceneFile`: the scene the file was exported from.
    #[getter]
    fn scene_file(&self) -> Option<String> {
        self.inner.header.scene_file.clone()
    }

    #[getter]
    fn time_unit(&self) -> Option<String> {
        self.inner
            .header
            .time_unit
            .as_ref()
            .map(|u| u.name().to_string())
    }

    #[getter]
    fn linear_unit(&self) -> Option<&'static str> {
        self.inner.header.linear_unit.map(|u| u.name())
    }

    #[getter]
    fn angular_unit(&self) -> Option<&'static str> {
        self.inner.header.angular_unit.map(|u| u.name())
    }

    #[getter]
    fn start_time(&self) -> Option<f64> {
        self.inner.header.start_time
    }

    #[getter]
    fn end_time(&self) -> Option<f64> {
        self.inner.header.end_time
    }

    /// `animLayers { ... }`, in file order.
    #[getter]
    fn layers(&self) -> Vec<String> {
        self.inner.layers.clone()
    }

    /// The embedded edits file (`offlineFileData`), byte for byte, or None.
    #[getter]
    fn offline_data<'py>(&self, py: Python<'py>) -> Option<Bound<'py, pyo3::types::PyBytes>> {
        self.inner
            .offline_data
            .as_ref()
            .map(|d| pyo3::types::PyBytes::new(py, d))
    }

    /// The node blocks in file order, as dicts: `kind` (dagNode, shape, node, animLayer),
    /// `name`, `depth`, `children`, `line`, and `attributes`, each a dict with `attribute`,
    /// `leaf`, `index`, `layer`, `kind` (static, cached, anim), `line` and either `values`
    /// (static: the words as written; cached: a float64 array, file units) or `curve`.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for n in &self.inner.nodes {
            let d = PyDict::new(py);
            d.set_item("kind", n.kind.keyword())?;
            d.set_item("name", &n.name)?;
            d.set_item("depth", n.depth)?;
            d.set_item("children", n.child_count)?;
            d.set_item("line", n.line)?;
            let attrs = PyList::empty(py);
            for a in &n.attributes {
                let ad = PyDict::new(py);
                ad.set_item("attribute", &a.attribute)?;
                ad.set_item("leaf", &a.leaf)?;
                ad.set_item("index", a.index)?;
                ad.set_item("layer", &a.layer)?;
                ad.set_item("kind", a.data.keyword())?;
                ad.set_item("line", a.line)?;
                match &a.data {
                    AttrData::Static(words) => ad.set_item("values", words)?,
                    AttrData::Cached(values) => {
                        ad.set_item("values", PyArray1::from_slice(py, values))?
                    }
                    AttrData::Curve(fc) => ad.set_item(
                        "curve",
                        Py::new(
                            py,
                            PyCurve {
                                inner: fc.curve.clone(),
                            },
                        )?,
                    )?,
                }
                attrs.append(ad)?;
            }
            d.set_item("attributes", attrs)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Every curve as `(channel, Curve)` in file order (`node.leaf`; nothing is merged,
    /// also when two blocks name the same node).
    #[getter]
    fn curves(&self, py: Python<'_>) -> PyResult<Vec<(String, Py<PyCurve>)>> {
        self.inner
            .curves()
            .map(|c| {
                Ok((
                    c.channel(),
                    Py::new(
                        py,
                        PyCurve {
                            inner: c.curve.curve.clone(),
                        },
                    )?,
                ))
            })
            .collect()
    }

    /// What the reader warned about (empty for a clean file).
    #[getter]
    fn warnings(&self) -> Vec<PyWarning> {
        self.warnings
            .iter()
            .filter(|d| d.severity >= mayaio::error::Severity::Warning)
            .map(warning)
            .collect()
    }

    fn __getitem__(&self, channel: &str) -> PyResult<PyCurve> {
        self.inner
            .curves()
            .find(|c| c.channel() == channel)
            .map(|c| PyCurve {
                inner: c.curve.curve.clone(),
            })
            .ok_or_else(|| PyKeyError::new_err(channel.to_string()))
    }

    fn __len__(&self) -> usize {
        self.inner.curves().count()
    }

    /// Values of `channel` at `times` in the file's units (frames in, display units out).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        channel: &str,
        times: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let c = self
            .inner
            .curves()
            .find(|c| c.channel() == channel)
            .ok_or_else(|| PyKeyError::new_err(channel.to_string()))?;
        let units = c
            .curve
            .file_units(&self.inner.header.units(&Units::default()));
        evaluate_scaled(
            py,
            &c.curve.curve,
            times,
            units.input_factor(),
            units.output_factor(),
        )
    }

    /// The curves as an `AnimFile` clipboard, and what has no `.anim` form (static and
    /// baked values, animation layers) as `(what, why)` pairs.
    fn to_anim(&self, py: Python<'_>) -> PyResult<(Py<PyAnimFile>, Losses)> {
        let (inner, conv) = self.inner.to_anim_file();
        let file = Py::new(
            py,
            PyAnimFile {
                inner,
                warnings: Vec::new(),
            },
        )?;
        Ok((file, skipped(&conv)))
    }

    /// The file as ATOM text (Maya's layout).
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        let bytes = atom::to_bytes(&self.inner, &WriteOptions::default()).py_err()?;
        Ok(pyo3::types::PyBytes::new(py, &bytes))
    }

    /// Writes the file (atomically).
    fn write(&self, py: Python<'_>, target: &Bound<'_, PyAny>) -> PyResult<()> {
        let name = as_name(target)?.ok_or_else(|| PyTypeError::new_err("target must be a path"))?;
        py.detach(|| atom::write(&name, &self.inner, &WriteOptions::default()))
            .py_err()
    }

    fn __repr__(&self) -> String {
        let (curves, statics, cached) = self.inner.counts();
        format!(
            "<mayaio.anim.AtomFile atomVersion {}, {} nodes, {curves} curves, {statics} static, {cached} cached>",
            self.inner.header.atom_version,
            self.inner.nodes.len()
        )
    }
}

#[pyfunction]
#[pyo3(signature = (source, *, lenient=false))]
fn atom_read(py: Python<'_>, source: &Bound<'_, PyAny>, lenient: bool) -> PyResult<PyAtomFile> {
    let input = input(py, source)?;
    let bytes = input.bytes.as_bytes(py);
    let options = ReadOptions {
        strictness: if lenient {
            Strictness::Lenient
        } else {
            Strictness::Strict
        },
        ..ReadOptions::default()
    };
    let name = input.name.clone();
    let (inner, mut warnings) = py
        .detach(|| atom::read_bytes(bytes, &options))
        .map_err(|e| e.with_source(&name))
        .py_err()?;
    for d in &mut warnings {
        d.location.source.get_or_insert_with(|| name.clone());
    }
    Ok(PyAtomFile { inner, warnings })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAtomFile>()?;
    m.add_function(wrap_pyfunction!(atom_read, m)?)?;
    Ok(())
}
