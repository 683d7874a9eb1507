//! The one Python shape of both animation files (`AnimFile`, `AtomFile`): their common
//! header attributes (the `AnimHeader` base class), one `Entry` per attribute entry
//! (ATOM's node fields added), and one way of reading either with its diagnostics.

use mayaio::anim::atom::{AtomAttr, AtomNode, AttrData};
use mayaio::anim::file::{self, EntryPlace, FileCurve, ReadOptions, Strictness};
use mayaio::error::Diagnostic;
use numpy::PyArray1;
use pyo3::prelude::*;

use super::PyCurve;
use crate::errors::IntoPyResult;
use crate::source::input;

/// What both files' headers say: ``version`` (``animVersion`` / ``atomVersion``),
/// ``maya_version``, ``scene_file`` (ATOM's ``mayaSceneFile``; None in .anim), the stated
/// units (None when the file states none) and the clipboard or exported ranges.
#[pyclass(module = "mayaio.anim", name = "AnimHeader", subclass)]
pub struct PyHeader {
    header: file::Header,
    scene_file: Option<String>,
}

impl PyHeader {
    /// `header.anim_version` holds the file's own version (.anim or ATOM).
    pub fn new(header: file::Header, scene_file: Option<String>) -> Self {
        PyHeader { header, scene_file }
    }
}

#[pymethods]
impl PyHeader {
    /// The format's version as written (``animVersion`` or ``atomVersion``).
    #[getter]
    fn version(&self) -> &str {
        &self.header.anim_version
    }

    /// ``mayaVersion``: free text.
    #[getter]
    fn maya_version(&self) -> &str {
        &self.header.maya_version
    }

    /// ``mayaSceneFile`` (ATOM): the scene the file was exported from; None for .anim.
    #[getter]
    fn scene_file(&self) -> Option<&str> {
        self.scene_file.as_deref()
    }

    /// The stated time unit (None when the file states none).
    #[getter]
    fn time_unit(&self) -> Option<String> {
        self.header.time_unit.as_ref().map(|u| u.name().to_string())
    }

    #[getter]
    fn linear_unit(&self) -> Option<&'static str> {
        self.header.linear_unit.map(|u| u.name())
    }

    #[getter]
    fn angular_unit(&self) -> Option<&'static str> {
        self.header.angular_unit.map(|u| u.name())
    }

    /// Start of the range of time-input curves, in frames of the time unit.
    #[getter]
    fn start_time(&self) -> Option<f64> {
        self.header.start_time
    }

    #[getter]
    fn end_time(&self) -> Option<f64> {
        self.header.end_time
    }

    /// Start of the range of unitless-input curves.
    #[getter]
    fn start_unitless(&self) -> Option<f64> {
        self.header.start_unitless
    }

    #[getter]
    fn end_unitless(&self) -> Option<f64> {
        self.header.end_unitless
    }
}

/// One entry of either file: a curve on an attribute (``kind`` ``"anim"``), an .anim
/// placeholder (``"placeholder"``: no curve), or an ATOM ``"static"`` / ``"cached"`` value
/// (``values``). ``row``/``child``/``attr`` address it as the .anim clipboard does (for
/// ATOM: the node block's index, its child count and the attribute's index); ATOM entries
/// also say ``node_kind`` (``dagNode``, ``shape``, ``node``, ``animLayer``), ``depth`` and
/// ``layer`` (None elsewhere).
#[pyclass(module = "mayaio.anim", frozen, name = "Entry")]
pub struct PyEntry {
    /// `channel` ... `attr`: the library's one shape of an entry's place.
    place: EntryPlace,
    #[pyo3(get)]
    line: u32,
    #[pyo3(get)]
    kind: &'static str,
    #[pyo3(get)]
    curve: Option<Py<PyCurve>>,
    #[pyo3(get)]
    values: Option<Py<PyAny>>,
    #[pyo3(get)]
    input_unit: Option<String>,
    #[pyo3(get)]
    output_unit: Option<String>,
    #[pyo3(get)]
    tangent_angle_unit: Option<String>,
    #[pyo3(get)]
    node_kind: Option<&'static str>,
    #[pyo3(get)]
    depth: Option<u32>,
    #[pyo3(get)]
    layer: Option<String>,
}

#[pymethods]
impl PyEntry {
    #[getter]
    fn channel(&self) -> &str {
        &self.place.channel
    }

    #[getter]
    fn attribute(&self) -> Option<&str> {
        self.place.attribute.as_deref()
    }

    #[getter]
    fn leaf(&self) -> Option<&str> {
        self.place.leaf.as_deref()
    }

    #[getter]
    fn node(&self) -> Option<&str> {
        self.place.node.as_deref()
    }

    #[getter]
    fn row(&self) -> u32 {
        self.place.row
    }

    #[getter]
    fn child(&self) -> u32 {
        self.place.child
    }

    #[getter]
    fn attr(&self) -> u32 {
        self.place.attr
    }

    fn __repr__(&self) -> String {
        let p = &self.place;
        format!(
            "<mayaio.anim.Entry {} {} (row {}, child {}, attr {})>",
            self.kind, p.channel, p.row, p.child, p.attr
        )
    }
}

/// The curve and its unit fields, as every entry shows them.
struct CurveParts {
    curve: Option<Py<PyCurve>>,
    input_unit: Option<String>,
    output_unit: Option<String>,
    tangent_angle_unit: Option<String>,
}

fn curve_parts(py: Python<'_>, fc: Option<&FileCurve>) -> PyResult<CurveParts> {
    Ok(CurveParts {
        curve: fc
            .map(|f| {
                Py::new(
                    py,
                    PyCurve {
                        inner: f.curve.clone(),
                    },
                )
            })
            .transpose()?,
        input_unit: fc
            .and_then(|f| f.input_unit.as_ref())
            .map(|u| u.name().to_string()),
        output_unit: fc
            .and_then(|f| f.output_unit.as_ref())
            .map(|u| u.name().to_string()),
        tangent_angle_unit: fc
            .and_then(|f| f.tangent_angle_unit)
            .map(|u| u.name().to_string()),
    })
}

impl PyEntry {
    /// An `.anim` entry.
    pub fn of_anim(py: Python<'_>, e: &file::Entry) -> PyResult<PyEntry> {
        let c = curve_parts(py, e.curve.as_ref())?;
        Ok(PyEntry {
            place: e.place(),
            line: e.line,
            kind: if e.curve.is_some() {
                "anim"
            } else {
                "placeholder"
            },
            curve: c.curve,
            values: None,
            input_unit: c.input_unit,
            output_unit: c.output_unit,
            tangent_angle_unit: c.tangent_angle_unit,
            node_kind: None,
            depth: None,
            layer: None,
        })
    }

    /// An attribute entry of the `row`-th ATOM node block.
    pub fn of_atom(py: Python<'_>, row: u32, n: &AtomNode, a: &AtomAttr) -> PyResult<PyEntry> {
        let fc = match &a.data {
            AttrData::Curve(fc) => Some(fc),
            _ => None,
        };
        let values = match &a.data {
            AttrData::Static(words) => Some(words.clone().into_pyobject(py)?.into_any().unbind()),
            AttrData::Cached(v) => Some(PyArray1::from_slice(py, v).into_any().unbind()),
            AttrData::Curve(_) => None,
        };
        let c = curve_parts(py, fc)?;
        Ok(PyEntry {
            place: EntryPlace {
                channel: format!("{}.{}", n.name, a.leaf),
                attribute: Some(a.attribute.clone()),
                leaf: Some(a.leaf.clone()),
                node: Some(n.name.clone()),
                row,
                child: n.child_count,
                attr: a.index,
            },
            line: a.line,
            kind: a.data.keyword(),
            curve: c.curve,
            values,
            input_unit: c.input_unit,
            output_unit: c.output_unit,
            tangent_angle_unit: c.tangent_angle_unit,
            node_kind: Some(n.kind.keyword()),
            depth: Some(n.depth),
            layer: a.layer.clone(),
        })
    }
}

/// Reads either format from any source (strict unless `lenient`); the diagnostics name
/// the source.
pub fn read<T>(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    lenient: bool,
    parse: impl Fn(&[u8], &ReadOptions) -> mayaio::Result<(T, Vec<Diagnostic>)> + Send + Sync,
) -> PyResult<(T, Vec<Diagnostic>)>
where
    T: Send,
{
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
        .detach(|| parse(bytes, &options))
        .map_err(|e| e.with_source(&name))
        .py_err()?;
    for d in &mut warnings {
        d.location.source.get_or_insert_with(|| name.clone());
    }
    Ok((inner, warnings))
}

/// Values of a file's curve at `times` in the file's units (frames in, display units
/// out), `header` giving the units the curve does not state itself.
pub fn evaluate_in<'py>(
    py: Python<'py>,
    fc: &FileCurve,
    header: &mayaio::units::Units,
    times: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let units = fc.file_units(header);
    super::evaluate_scaled(
        py,
        &fc.curve,
        times,
        units.input_factor(),
        units.output_factor(),
    )
}
