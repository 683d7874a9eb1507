//! `mayaio.anim` and `mayaio.mov` for Python: curves (numpy evaluation), `.anim` files,
//! `.mov` channel files.

use mayaio::anim::file::{self, AnimFile, Entry, FileCurve, Header, WriteOptions};
use mayaio::anim::mov::{self, convert, MovData, MovWriteOptions};
use mayaio::anim::{
    json, Curve, CurveSettings, Infinity, InputKind, Key, OutputKind, Tangent, TangentType,
};
use mayaio::error::Diagnostic;
use mayaio::units::{AngularUnit, LinearUnit, TimeUnit, Units};
use numpy::ndarray::{Array2, ArrayD, IxDyn};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayDyn, PyArrayLike2, PyArrayLikeDyn};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyList, PyMapping, PyTuple};

use crate::diagnostic::PyDiagnostic;
use crate::errors::IntoPyResult;
use crate::source::{input, Source};

mod atom;
mod shape;

pub use shape::{PyEntry, PyHeader};

fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

fn tangent_type(word: &str) -> PyResult<TangentType> {
    TangentType::parse(word).ok_or_else(|| value_error(format!("unknown tangent type {word:?}")))
}

fn infinity(word: &str) -> PyResult<Infinity> {
    Infinity::parse(word).ok_or_else(|| {
        value_error(format!(
            "unknown infinity {word:?} (constant, linear, cycle, cycleRelative, oscillate)"
        ))
    })
}

fn pair(obj: &Bound<'_, PyAny>) -> PyResult<Tangent> {
    let xy: Vec<f64> = obj
        .extract()
        .map_err(|_| PyTypeError::new_err("a tangent is a pair (x, y)"))?;
    match xy.as_slice() {
        [x, y] => Ok(Tangent::new(*x, *y)),
        _ => Err(PyTypeError::new_err("a tangent is a pair (x, y)")),
    }
}

/// A key from a mapping with `time`, `value` and optional `in_type`, `out_type` (or
/// `type` for both), `in_tangent`, `out_tangent`, locks, `breakdown`, weights.
fn key_from(obj: &Bound<'_, PyAny>) -> PyResult<Key> {
    let map = obj.cast::<PyMapping>().map_err(|_| {
        PyTypeError::new_err("a key is a mapping such as {'time': 0.0, 'value': 1.0}")
    })?;
    let get = |name: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        if map.contains(name)? {
            let v = map.get_item(name)?;
            Ok((!v.is_none()).then_some(v))
        } else {
            Ok(None)
        }
    };
    let number = |name: &str| -> PyResult<f64> {
        get(name)?
            .ok_or_else(|| PyKeyError::new_err(format!("a key needs {name:?}")))?
            .extract()
    };
    let both = match get("type")? {
        Some(t) => Some(tangent_type(&t.extract::<String>()?)?),
        None => None,
    };
    let side = |name: &str| -> PyResult<TangentType> {
        match get(name)? {
            Some(t) => tangent_type(&t.extract::<String>()?),
            None => Ok(both.unwrap_or(TangentType::Auto)),
        }
    };
    let in_type = side("in_type")?;
    let out_type = side("out_type")?;
    let tangent = |name: &str, kind: TangentType| -> PyResult<Tangent> {
        match get(name)? {
            Some(t) => pair(&t),
            None if kind == TangentType::Fixed => {
                Err(value_error(format!("a fixed tangent needs {name:?}")))
            }
            None => Ok(Tangent::FLAT),
        }
    };
    let flag = |name: &str, default: bool| -> PyResult<bool> {
        get(name)?.map_or(Ok(default), |v| v.is_truthy())
    };
    let weight =
        |name: &str| -> PyResult<Option<f64>> { get(name)?.map(|v| v.extract()).transpose() };
    Ok(Key {
        time: number("time")?,
        value: number("value")?,
        in_type,
        out_type,
        in_tangent: tangent("in_tangent", in_type)?,
        out_tangent: tangent("out_tangent", out_type)?,
        tangents_locked: flag("tangents_locked", true)?,
        weights_locked: flag("weights_locked", true)?,
        breakdown: flag("breakdown", false)?,
        in_weight: weight("in_weight")?,
        out_weight: weight("out_weight")?,
    })
}

fn key_dict<'py>(py: Python<'py>, k: &Key) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", k.time)?;
    d.set_item("value", k.value)?;
    d.set_item("in_type", k.in_type.name())?;
    d.set_item("out_type", k.out_type.name())?;
    d.set_item("in_tangent", (k.in_tangent.x, k.in_tangent.y))?;
    d.set_item("out_tangent", (k.out_tangent.x, k.out_tangent.y))?;
    d.set_item("tangents_locked", k.tangents_locked)?;
    d.set_item("weights_locked", k.weights_locked)?;
    d.set_item("breakdown", k.breakdown)?;
    if let Some(w) = k.in_weight {
        d.set_item("in_weight", w)?;
    }
    if let Some(w) = k.out_weight {
        d.set_item("out_weight", w)?;
    }
    Ok(d)
}

/// An animation curve: times in seconds (or input values), values in internal units.
#[pyclass(module = "mayaio.anim", name = "Curve")]
#[derive(Clone)]
pub struct PyCurve {
    pub inner: Curve,
}

fn settings(
    weighted: bool,
    pre_infinity: &str,
    post_infinity: &str,
    input: &str,
    output: &str,
) -> PyResult<CurveSettings> {
    Ok(CurveSettings {
        weighted,
        pre_infinity: infinity(pre_infinity)?,
        post_infinity: infinity(post_infinity)?,
        input: InputKind::parse(input)
            .ok_or_else(|| value_error(format!("input {input:?}: time or unitless")))?,
        output: OutputKind::parse(output).ok_or_else(|| {
            value_error(format!(
                "output {output:?}: linear, angular, time or unitless"
            ))
        })?,
        ..CurveSettings::default()
    })
}

/// Evaluates any array-like of times (or one number) with the GIL released.
fn evaluate_any<'py>(
    py: Python<'py>,
    curve: &Curve,
    times: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    evaluate_scaled(py, curve, times, 1.0, 1.0)
}

/// Like [`evaluate_any`], with times multiplied by `time_factor` on the way in and values
/// divided by `value_factor` on the way out (file units to internal and back).
fn evaluate_scaled<'py>(
    py: Python<'py>,
    curve: &Curve,
    times: &Bound<'py, PyAny>,
    time_factor: f64,
    value_factor: f64,
) -> PyResult<Bound<'py, PyAny>> {
    if times.is_instance_of::<PyFloat>() || times.is_instance_of::<PyInt>() {
        let t: f64 = times.extract()?;
        return Ok(PyFloat::new(py, curve.evaluate(t * time_factor) / value_factor).into_any());
    }
    let array: PyArrayLikeDyn<'py, f64, AllowTypeChange> = times.extract()?;
    let view = array.as_array();
    let shape = view.shape().to_vec();
    let scaled: Vec<f64>;
    let slice = match array.as_slice() {
        Ok(slice) if time_factor == 1.0 => slice,
        _ => {
            scaled = view.iter().map(|t| t * time_factor).collect();
            &scaled
        }
    };
    let mut values = vec![0.0; slice.len()];
    py.detach(|| {
        curve.evaluator().evaluate_into_parallel(slice, &mut values);
        if value_factor != 1.0 {
            for v in &mut values {
                *v /= value_factor;
            }
        }
    });
    let result =
        ArrayD::from_shape_vec(IxDyn(&shape), values).map_err(|e| value_error(e.to_string()))?;
    Ok(PyArrayDyn::from_owned_array(py, result).into_any())
}

#[pymethods]
impl PyCurve {
    #[new]
    #[pyo3(signature = (keys, *, weighted=false, pre_infinity="constant", post_infinity="constant", input="time", output="linear"))]
    fn new(
        keys: &Bound<'_, PyAny>,
        weighted: bool,
        pre_infinity: &str,
        post_infinity: &str,
        input: &str,
        output: &str,
    ) -> PyResult<Self> {
        let keys: Vec<Key> = keys
            .try_iter()?
            .map(|k| key_from(&k?))
            .collect::<PyResult<_>>()?;
        let s = settings(weighted, pre_infinity, post_infinity, input, output)?;
        Ok(PyCurve {
            inner: Curve::new(keys, s).py_err()?,
        })
    }

    /// A curve from arrays of times and values with one tangent type for every key.
    #[staticmethod]
    #[pyo3(signature = (times, values, *, tangent="auto", weighted=false, pre_infinity="constant", post_infinity="constant", input="time", output="linear"))]
    #[allow(clippy::too_many_arguments)]
    fn from_arrays(
        times: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
        values: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
        tangent: &str,
        weighted: bool,
        pre_infinity: &str,
        post_infinity: &str,
        input: &str,
        output: &str,
    ) -> PyResult<Self> {
        let kind = tangent_type(tangent)?;
        if kind == TangentType::Fixed {
            return Err(value_error(
                "from_arrays needs a computed tangent type; build fixed keys with Curve(keys=...)",
            ));
        }
        let (t, v) = (times.as_array(), values.as_array());
        if t.len() != v.len() {
            return Err(value_error(format!(
                "{} times but {} values",
                t.len(),
                v.len()
            )));
        }
        let keys = t
            .iter()
            .zip(v.iter())
            .map(|(&t, &v)| Key::new(t, v, kind))
            .collect();
        let s = settings(weighted, pre_infinity, post_infinity, input, output)?;
        Ok(PyCurve {
            inner: Curve::new(keys, s).py_err()?,
        })
    }

    /// Values at `times` (a number, or any array-like: the result has its shape).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        times: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        evaluate_any(py, &self.inner, times)
    }

    fn __call__<'py>(
        &self,
        py: Python<'py>,
        times: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        evaluate_any(py, &self.inner, times)
    }

    /// The keys as dictionaries (tangent vectors resolved).
    #[getter]
    fn keys<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let items = self
            .inner
            .keys()
            .iter()
            .map(|k| key_dict(py, k))
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, items)
    }

    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.keys().iter().map(|k| k.time).collect())
    }

    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.keys().iter().map(|k| k.value).collect())
    }

    /// In-tangent vectors, shape (keys, 2).
    #[getter]
    fn in_tangents<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        tangents(py, &self.inner, true)
    }

    /// Out-tangent vectors, shape (keys, 2).
    #[getter]
    fn out_tangents<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        tangents(py, &self.inner, false)
    }

    #[getter]
    fn in_types(&self) -> Vec<&'static str> {
        self.inner.keys().iter().map(|k| k.in_type.name()).collect()
    }

    #[getter]
    fn out_types(&self) -> Vec<&'static str> {
        self.inner
            .keys()
            .iter()
            .map(|k| k.out_type.name())
            .collect()
    }

    #[getter]
    fn weighted(&self) -> bool {
        self.inner.is_weighted()
    }

    #[setter]
    fn set_weighted(&mut self, weighted: bool) {
        self.inner.set_weighted(weighted);
    }

    #[getter]
    fn pre_infinity(&self) -> &'static str {
        self.inner.pre_infinity().name()
    }

    #[setter]
    fn set_pre_infinity(&mut self, mode: &str) -> PyResult<()> {
        let post = self.inner.post_infinity();
        self.inner.set_infinity(infinity(mode)?, post);
        Ok(())
    }

    #[getter]
    fn post_infinity(&self) -> &'static str {
        self.inner.post_infinity().name()
    }

    #[setter]
    fn set_post_infinity(&mut self, mode: &str) -> PyResult<()> {
        let pre = self.inner.pre_infinity();
        self.inner.set_infinity(pre, infinity(mode)?);
        Ok(())
    }

    #[getter]
    fn input(&self) -> &'static str {
        self.inner.input().name()
    }

    #[getter]
    fn output(&self) -> &'static str {
        self.inner.output().name()
    }

    #[getter]
    fn time_range(&self) -> Option<(f64, f64)> {
        self.inner.time_range()
    }

    #[getter]
    fn value_range(&self) -> Option<(f64, f64)> {
        self.inner.value_range()
    }

    /// True when slow, fast, clamped, plateau or autoCustom tangents are in use (their
    /// vectors are documented approximations of Maya's).
    #[getter]
    fn approximate_tangents(&self) -> bool {
        self.inner.has_approximate_tangents()
    }

    /// Inserts a key (a mapping like the constructor's); returns its index.
    fn insert_key(&mut self, key: &Bound<'_, PyAny>) -> PyResult<usize> {
        self.inner.insert_key(key_from(key)?).py_err()
    }

    /// Removes key `index` and returns it as a dictionary.
    fn remove_key<'py>(&mut self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyDict>> {
        let k = self.inner.remove_key(index).py_err()?;
        key_dict(py, &k)
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .extract::<PyRef<'_, PyCurve>>()
            .is_ok_and(|o| o.inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let range = self
            .inner
            .time_range()
            .map_or(String::new(), |(a, b)| format!(", {a}..{b}"));
        format!(
            "<mayaio.anim.Curve {} keys{range}, {}{}, {} / {}>",
            self.inner.len(),
            self.inner.output().name(),
            if self.inner.is_weighted() {
                ", weighted"
            } else {
                ""
            },
            self.inner.pre_infinity().name(),
            self.inner.post_infinity().name()
        )
    }
}

fn tangents<'py>(py: Python<'py>, c: &Curve, inward: bool) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut a = Array2::<f64>::zeros((c.len(), 2));
    for (i, k) in c.keys().iter().enumerate() {
        let t = if inward { k.in_tangent } else { k.out_tangent };
        a[[i, 0]] = t.x;
        a[[i, 1]] = t.y;
    }
    Ok(PyArray2::from_owned_array(py, a))
}

/// An `.anim` file: header fields, entries, curves by channel name.
#[pyclass(module = "mayaio.anim", name = "AnimFile", extends = PyHeader)]
pub struct PyAnimFile {
    inner: AnimFile,
    warnings: Vec<Diagnostic>,
}

fn parse_unit<U>(
    what: &str,
    name: Option<&str>,
    parse: impl Fn(&str) -> Option<U>,
) -> PyResult<Option<U>> {
    name.map(|n| {
        parse(n).ok_or_else(|| value_error(format!("{what} {n:?} is not a unit Maya knows")))
    })
    .transpose()
}

/// Builds an `AnimFile` from `(channel, Curve)` pairs.
fn build_file(
    curves: &Bound<'_, PyAny>,
    time_unit: Option<&str>,
    linear_unit: Option<&str>,
    angular_unit: Option<&str>,
    anim_version: &str,
    maya_version: &str,
) -> PyResult<AnimFile> {
    let items: Vec<Bound<'_, PyAny>> = if let Ok(map) = curves.cast::<PyMapping>() {
        map.items()?.iter().collect()
    } else {
        curves.try_iter()?.collect::<PyResult<_>>()?
    };
    let mut entries = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let tuple = item.cast::<PyTuple>().map_err(|_| {
            PyTypeError::new_err("curves: a mapping of channel to Curve, or (channel, Curve) pairs")
        })?;
        let name: String = tuple.get_item(0)?.extract()?;
        let curve: PyRef<'_, PyCurve> = tuple.get_item(1)?.extract()?;
        let (node, attr) = name.rsplit_once('.').unwrap_or(("", &name));
        let mut e = Entry::new(node, attr, FileCurve::new(curve.inner.clone()));
        if node.is_empty() {
            e.node = None;
            e.leaf = None;
        }
        e.attr = i as u32;
        entries.push(e);
    }
    Ok(AnimFile {
        header: Header {
            anim_version: anim_version.to_string(),
            maya_version: maya_version.to_string(),
            time_unit: parse_unit("time_unit", time_unit, TimeUnit::parse)?,
            linear_unit: parse_unit("linear_unit", linear_unit, LinearUnit::parse)?,
            angular_unit: parse_unit("angular_unit", angular_unit, AngularUnit::parse)?,
            ..Header::default()
        },
        entries,
    })
}

impl PyAnimFile {
    fn units(&self) -> Units {
        self.inner.header.units(&Units::default())
    }

    /// The Python object, its header (the `AnimHeader` base) taken from `inner`.
    pub fn create(
        py: Python<'_>,
        inner: AnimFile,
        warnings: Vec<Diagnostic>,
    ) -> PyResult<Py<PyAnimFile>> {
        let header = PyHeader::new(inner.header.clone(), None);
        Py::new(
            py,
            PyClassInitializer::from(header).add_subclass(PyAnimFile { inner, warnings }),
        )
    }
}

#[pymethods]
impl PyAnimFile {
    /// A file from `{channel: Curve}` (or `(channel, Curve)` pairs); channels are
    /// `node.attribute` (or just an attribute name).
    #[new]
    #[pyo3(signature = (curves, *, time_unit="film", linear_unit="cm", angular_unit="deg", anim_version="1.1", maya_version="2024"))]
    fn new(
        curves: &Bound<'_, PyAny>,
        time_unit: Option<&str>,
        linear_unit: Option<&str>,
        angular_unit: Option<&str>,
        anim_version: &str,
        maya_version: &str,
    ) -> PyResult<PyClassInitializer<Self>> {
        let inner = build_file(
            curves,
            time_unit,
            linear_unit,
            angular_unit,
            anim_version,
            maya_version,
        )?;
        let header = PyHeader::new(inner.header.clone(), None);
        Ok(PyClassInitializer::from(header).add_subclass(PyAnimFile {
            inner,
            warnings: Vec::new(),
        }))
    }

    /// `animVersion` (the same as `version`).
    #[getter]
    fn anim_version(&self) -> String {
        self.inner.header.anim_version.clone()
    }

    /// Every entry, placeholders included, in file order.
    #[getter]
    fn entries(&self, py: Python<'_>) -> PyResult<Vec<PyEntry>> {
        self.inner
            .entries
            .iter()
            .map(|e| PyEntry::of_anim(py, e))
            .collect()
    }

    /// The curves by channel name (`node.attr`), in file order. They are copies: editing
    /// one does not change the file (build a new `AnimFile` to write edits).
    #[getter]
    fn curves<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (e, fc) in self.inner.curves() {
            d.set_item(
                e.channel(),
                Py::new(
                    py,
                    PyCurve {
                        inner: fc.curve.clone(),
                    },
                )?,
            )?;
        }
        Ok(d)
    }

    /// What the reader warned about (empty for a clean file).
    #[getter]
    fn warnings(&self) -> Vec<PyDiagnostic> {
        PyDiagnostic::warnings(&self.warnings)
    }

    fn __getitem__(&self, channel: &str) -> PyResult<PyCurve> {
        self.inner
            .find(channel)
            .map(|(_, fc)| PyCurve {
                inner: fc.curve.clone(),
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
        let (_, fc) = self
            .inner
            .find(channel)
            .ok_or_else(|| PyKeyError::new_err(channel.to_string()))?;
        shape::evaluate_in(py, fc, &self.units(), times)
    }

    /// The file as `.anim` text.
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        let bytes = file::to_bytes(&self.inner, &WriteOptions::default()).py_err()?;
        Ok(pyo3::types::PyBytes::new(py, &bytes))
    }

    /// The file in mayaio's JSON form (seconds and internal units).
    fn to_json(&self) -> String {
        json::to_string(&self.inner)
    }

    /// Writes the file (atomically).
    fn write(&self, py: Python<'_>, target: &Bound<'_, PyAny>) -> PyResult<()> {
        let name = crate::source::target(target)?;
        py.detach(|| file::write(&name, &self.inner, &WriteOptions::default()))
            .py_err()
    }

    fn __repr__(&self) -> String {
        format!(
            "<mayaio.anim.AnimFile animVersion {}, {} curves, {} entries>",
            self.inner.header.anim_version,
            self.inner.curves().count(),
            self.inner.entries.len()
        )
    }
}

#[pyfunction]
#[pyo3(signature = (source, *, lenient=false))]
fn anim_read(py: Python<'_>, source: &Bound<'_, PyAny>, lenient: bool) -> PyResult<Py<PyAnimFile>> {
    let (inner, warnings) = shape::read(py, source, lenient, file::read_bytes)?;
    PyAnimFile::create(py, inner, warnings)
}

#[pyfunction]
fn anim_from_json(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Py<PyAnimFile>> {
    let text: Vec<u8> = match source.extract::<String>() {
        Ok(s) if s.trim_start().starts_with('{') => s.into_bytes(),
        _ => input(py, source)?.bytes.as_bytes(py).to_vec(),
    };
    let inner = json::from_slice(&text).py_err()?;
    PyAnimFile::create(py, inner, Vec::new())
}

/// A `.mov` file as a (rows, channels) float64 array.
#[pyfunction]
fn mov_read<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let input = input(py, source)?;
    let name = input.name.clone();
    let bytes = input.bytes.as_bytes(py);
    let data = py
        .detach(|| mov::read_bytes(bytes))
        .map_err(|e| e.with_source(&name))
        .py_err()?;
    mov_array(py, &data)
}

fn mov_array<'py>(py: Python<'py>, data: &MovData) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((data.rows(), data.channels()), data.values().to_vec())
        .map_err(|e| value_error(e.to_string()))?;
    Ok(PyArray2::from_owned_array(py, a))
}

fn mov_data(data: PyArrayLike2<'_, f64, AllowTypeChange>) -> PyResult<MovData> {
    let view = data.as_array();
    let channels = view.ncols();
    MovData::new(channels, view.iter().copied().collect()).py_err()
}

#[pyfunction]
#[pyo3(signature = (data, *, precision=None))]
fn mov_to_bytes<'py>(
    py: Python<'py>,
    data: PyArrayLike2<'py, f64, AllowTypeChange>,
    precision: Option<usize>,
) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
    let data = mov_data(data)?;
    Ok(pyo3::types::PyBytes::new(
        py,
        &mov::to_bytes(&data, &MovWriteOptions { precision }),
    ))
}

#[pyfunction]
#[pyo3(signature = (target, data, *, precision=None))]
fn mov_write(
    py: Python<'_>,
    target: &Bound<'_, PyAny>,
    data: PyArrayLike2<'_, f64, AllowTypeChange>,
    precision: Option<usize>,
) -> PyResult<()> {
    let name = crate::source::target(target)?;
    let data = mov_data(data)?;
    py.detach(|| mov::write(&name, &data, &MovWriteOptions { precision }))
        .py_err()
}

fn units_from(time_unit: &str, linear_unit: &str, angular_unit: &str) -> PyResult<Units> {
    Ok(Units {
        time: parse_unit("time_unit", Some(time_unit), TimeUnit::parse)?
            .unwrap_or_else(TimeUnit::film),
        linear: parse_unit("linear_unit", Some(linear_unit), LinearUnit::parse)?
            .unwrap_or(LinearUnit::Centimeter),
        angular: parse_unit("angular_unit", Some(angular_unit), AngularUnit::parse)?
            .unwrap_or(AngularUnit::Degree),
    })
}

/// Curves keyed from the columns of a (rows, channels) array.
#[pyfunction]
#[pyo3(signature = (data, outputs, *, start=1.0, time_unit="film", linear_unit="cm", angular_unit="deg", tangent="linear"))]
#[allow(clippy::too_many_arguments)]
fn mov_to_curves(
    data: PyArrayLike2<'_, f64, AllowTypeChange>,
    outputs: Vec<String>,
    start: f64,
    time_unit: &str,
    linear_unit: &str,
    angular_unit: &str,
    tangent: &str,
) -> PyResult<Vec<PyCurve>> {
    let data = mov_data(data)?;
    let outputs = outputs
        .iter()
        .map(|o| {
            OutputKind::parse(o).ok_or_else(|| {
                value_error(format!("output {o:?}: linear, angular, time or unitless"))
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let units = units_from(time_unit, linear_unit, angular_unit)?;
    let curves =
        convert::to_curves(&data, &outputs, start, &units, tangent_type(tangent)?).py_err()?;
    Ok(curves.into_iter().map(|inner| PyCurve { inner }).collect())
}

/// Curves sampled at frames into a (frames, curves) array of display-unit values.
#[pyfunction]
#[pyo3(signature = (curves, frames, *, time_unit="film", linear_unit="cm", angular_unit="deg"))]
fn mov_sample<'py>(
    py: Python<'py>,
    curves: Vec<PyRef<'py, PyCurve>>,
    frames: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    time_unit: &str,
    linear_unit: &str,
    angular_unit: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let units = units_from(time_unit, linear_unit, angular_unit)?;
    let frames: Vec<f64> = frames.as_array().iter().copied().collect();
    let refs: Vec<&Curve> = curves.iter().map(|c| &c.inner).collect();
    let data = convert::sample(&refs, &frames, &units).py_err()?;
    mov_array(py, &data)
}

/// The animCurve nodes of a Maya ASCII scene (path or bytes), each as a dict: `name`,
/// `node_type`, `curve` (a `Curve`, internal units), `driven` (dicts with `plug`,
/// `channel`, `node`, `attribute`, `leaf`, `connected`), `input` (the plug feeding
/// `.input`, or None) and `units` (what `.ktv` is written in).
#[pyfunction]
fn anim_scene_curves<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let src = Source::from_py(source)?;
    let path = src.path().map(std::path::Path::to_path_buf);
    let input = src.input(py)?;
    let name = input.name.clone();
    let bytes = input.bytes.as_bytes(py).to_vec();
    type Curves = (Vec<mayaio::anim::scene::SceneCurve>, Vec<(String, String)>);
    let (curves, warnings) = py
        .detach(|| -> mayaio::Result<Curves> {
            let doc = mayaio::ascii::Document::parse(bytes)?;
            let scene = mayaio::scene::Scene::from_document_with(
                doc,
                &mayaio::scene::LoadOptions::default(),
                path.as_deref(),
            );
            let warnings = mayaio::anim::scene::tangent_warnings(&scene);
            Ok((mayaio::anim::scene::curves(&scene)?, warnings))
        })
        .map_err(|e| e.with_source(&name))
        .py_err()?;
    let out = PyList::empty(py);
    for c in curves {
        let d = PyDict::new(py);
        d.set_item("name", &c.name)?;
        let mine: Vec<&str> = warnings
            .iter()
            .filter(|(n, _)| *n == c.name)
            .map(|(_, w)| w.as_str())
            .collect();
        d.set_item("warnings", mine)?;
        d.set_item("node_type", &c.node_type)?;
        let driven = PyList::empty(py);
        for p in &c.driven {
            let pd = PyDict::new(py);
            pd.set_item("plug", p.plug())?;
            pd.set_item("channel", p.channel())?;
            pd.set_item("node", &p.node)?;
            pd.set_item("attribute", &p.attribute)?;
            pd.set_item("leaf", &p.leaf)?;
            pd.set_item("connected", &p.connected)?;
            driven.append(pd)?;
        }
        d.set_item("driven", driven)?;
        d.set_item("input", &c.input)?;
        let units = PyDict::new(py);
        units.set_item("time", c.units.time.name())?;
        units.set_item("linear", c.units.linear.name())?;
        units.set_item("angular", c.units.angular.name())?;
        d.set_item("units", units)?;
        d.set_item("curve", Py::new(py, PyCurve { inner: c.curve })?)?;
        out.append(d)?;
    }
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(anim_scene_curves, m)?)?;
    m.add_class::<PyCurve>()?;
    m.add_class::<PyEntry>()?;
    m.add_class::<PyHeader>()?;
    m.add_class::<PyAnimFile>()?;
    m.add_function(wrap_pyfunction!(anim_read, m)?)?;
    m.add_function(wrap_pyfunction!(anim_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(mov_read, m)?)?;
    m.add_function(wrap_pyfunction!(mov_write, m)?)?;
    m.add_function(wrap_pyfunction!(mov_to_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(mov_to_curves, m)?)?;
    m.add_function(wrap_pyfunction!(mov_sample, m)?)?;
    atom::register(m)?;
    Ok(())
}
