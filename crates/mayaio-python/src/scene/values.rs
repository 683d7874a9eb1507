//! Typed attribute values to Python and back.
//!
//! Bulk data (arrays, element ranges, matrices) becomes numpy arrays that take over the
//! decoded `Vec` without copying it and without one Python object per element; scalars
//! become `bool` / `int` / `float` / `str`, numeric compounds tuples, and the structured
//! data types (polyFaces, nurbsCurve ...) dicts whose bulk fields are numpy arrays too.

use mayaio::scene::value::{Numbers, Value};
use mayaio::scene::InputItem;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString, PyTuple};
use pyo3::IntoPyObjectExt;

/// A `Vec` as a numpy array of `rows` x `width` (1-D when `width` is 1), without copying.
fn shaped<T: numpy::Element>(py: Python<'_>, v: Vec<T>, width: usize) -> PyResult<Py<PyAny>> {
    if width <= 1 {
        return Ok(v.into_pyarray(py).into_any().unbind());
    }
    let rows = v.len() / width;
    let mut v = v;
    v.truncate(rows * width);
    Ok(PyArray1::from_vec(py, v)
        .reshape([rows, width])?
        .into_any()
        .unbind())
}

fn matrix(py: Python<'_>, m: Vec<f64>) -> PyResult<Py<PyAny>> {
    Ok(PyArray1::from_vec(py, m)
        .reshape([4, 4])?
        .into_any()
        .unbind())
}

fn numbers(py: Python<'_>, n: Numbers, width: usize) -> PyResult<Py<PyAny>> {
    match n {
        Numbers::Int(v) => shaped(py, v, width),
        Numbers::Float(v) => shaped(py, v, width),
    }
}

/// Serialisable small data (component lists, aliases, reference edits) as Python objects.
fn via_json<T: serde::Serialize>(py: Python<'_>, v: &T) -> PyResult<Py<PyAny>> {
    let j = serde_json::to_value(v).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    json_to_py(py, &j)
}

fn json_to_py(py: Python<'_>, j: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use serde_json::Value as J;
    Ok(match j {
        J::Null => py.None(),
        J::Bool(b) => b.into_py_any(py)?,
        J::Number(n) => match n.as_i64() {
            Some(i) => i.into_py_any(py)?,
            None => n.as_f64().unwrap_or(f64::NAN).into_py_any(py)?,
        },
        J::String(s) => s.into_py_any(py)?,
        J::Array(a) => {
            let items: PyResult<Vec<Py<PyAny>>> = a.iter().map(|x| json_to_py(py, x)).collect();
            PyList::new(py, items?)?.into_any().unbind()
        }
        J::Object(o) => {
            let d = PyDict::new(py);
            for (k, v) in o {
                d.set_item(k, json_to_py(py, v)?)?;
            }
            d.into_any().unbind()
        }
    })
}

fn dict<'py>(py: Python<'py>, type_name: &str) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("type", type_name)?;
    Ok(d)
}

fn poly_faces(py: Python<'_>, f: mayaio::scene::value::PolyFaces) -> PyResult<Py<PyAny>> {
    let d = dict(py, "polyFaces")?;
    d.set_item("edges", f.edges.into_pyarray(py))?;
    d.set_item("loop_starts", f.loop_starts.into_pyarray(py))?;
    d.set_item("face_starts", f.face_starts.into_pyarray(py))?;
    let uv = PyList::empty(py);
    for (set, ids) in f.uv_sets {
        uv.append((set, ids.into_pyarray(py)))?;
    }
    d.set_item("uv_sets", uv)?;
    let colors = PyList::empty(py);
    for (set, ids) in f.color_sets {
        colors.append((set, ids.into_pyarray(py)))?;
    }
    d.set_item("color_sets", colors)?;
    d.set_item("face_colors", f.face_colors.map(|c| c.into_pyarray(py)))?;
    Ok(d.into_any().unbind())
}

fn nurbs_curve(py: Python<'_>, c: mayaio::scene::value::NurbsCurve) -> PyResult<Py<PyAny>> {
    let d = dict(py, "nurbsCurve")?;
    d.set_item("degree", c.degree)?;
    d.set_item("spans", c.spans)?;
    d.set_item("form", c.form)?;
    d.set_item("rational", c.rational)?;
    d.set_item("dimension", c.dimension)?;
    let width = c.dimension as usize + usize::from(c.rational);
    d.set_item("knots", c.knots.into_pyarray(py))?;
    d.set_item("cvs", shaped(py, c.cvs, width.max(1))?)?;
    Ok(d.into_any().unbind())
}

/// A decoded value as a Python object (takes the value so that arrays move, not copy).
pub fn value_to_py(py: Python<'_>, v: Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Bool(b) => b.into_py_any(py)?,
        Value::Int(i) => i.into_py_any(py)?,
        Value::Float { value, .. } => value.into_py_any(py)?,
        Value::Enum(e) => e.index.into_py_any(py)?,
        Value::String(t) => t.text().into_py_any(py)?,
        Value::Numeric(n) => {
            if n.kind.is_int() {
                let v: Vec<i64> = n.as_slice().iter().map(|&x| x as i64).collect();
                PyTuple::new(py, v)?.into_any().unbind()
            } else {
                PyTuple::new(py, n.as_slice())?.into_any().unbind()
            }
        }
        Value::Matrix(m) => matrix(py, m.to_vec())?,
        Value::Xform(x) => matrix(py, x.to_matrix().to_vec())?,
        Value::Int32Array(v) => v.into_pyarray(py).into_any().unbind(),
        Value::Int64Array(v) => v.into_pyarray(py).into_any().unbind(),
        Value::DoubleArray(v) => v.into_pyarray(py).into_any().unbind(),
        Value::FloatArray(v) => v.into_pyarray(py).into_any().unbind(),
        Value::PointArray(v) => shaped(py, v, 4)?,
        Value::VectorArray(v) => shaped(py, v, 3)?,
        Value::MatrixArray(v) => {
            let n = v.len() / 16;
            let mut v = v;
            v.truncate(n * 16);
            PyArray1::from_vec(py, v)
                .reshape([n, 4, 4])?
                .into_any()
                .unbind()
        }
        Value::StringArray(v) => {
            let items: Vec<String> = v.iter().map(|t| t.text().into_owned()).collect();
            PyList::new(py, items)?.into_any().unbind()
        }
        Value::Elements(e) => {
            let e = *e;
            numbers(py, e.data, e.width)?
        }
        Value::Sparse(s) => {
            let s = *s;
            let d = dict(py, &s.type_name)?;
            d.set_item("ranges", s.ranges)?;
            d.set_item("counts", s.counts.into_pyarray(py))?;
            d.set_item("indices", s.indices.into_pyarray(py))?;
            d.set_item("values", shaped(py, s.values, s.width)?)?;
            d.into_any().unbind()
        }
        Value::List(items) => {
            let items: PyResult<Vec<Py<PyAny>>> =
                items.into_iter().map(|x| value_to_py(py, x)).collect();
            PyList::new(py, items?)?.into_any().unbind()
        }
        Value::Untyped(v) => {
            if v.len() == 1 {
                v[0].into_py_any(py)?
            } else {
                PyTuple::new(py, v)?.into_any().unbind()
            }
        }
        Value::Opaque(o) => PyBytes::new(py, &o.raw).into_any().unbind(),
        Value::PolyFaces(f) => poly_faces(py, *f)?,
        Value::NurbsCurve(c) => nurbs_curve(py, *c)?,
        Value::NurbsSurface(s) => {
            let s = *s;
            let d = dict(py, "nurbsSurface")?;
            d.set_item("u_degree", s.u_degree)?;
            d.set_item("v_degree", s.v_degree)?;
            d.set_item("u_form", s.u_form)?;
            d.set_item("v_form", s.v_form)?;
            d.set_item("rational", s.rational)?;
            d.set_item("trim", s.trim)?;
            d.set_item("u_knots", s.u_knots.into_pyarray(py))?;
            d.set_item("v_knots", s.v_knots.into_pyarray(py))?;
            d.set_item("cvs", shaped(py, s.cvs, if s.rational { 4 } else { 3 })?)?;
            d.into_any().unbind()
        }
        Value::Mesh(m) => {
            let m = *m;
            let d = dict(py, "mesh")?;
            d.set_item("vertices", shaped(py, m.vertices, 3)?)?;
            d.set_item("normals", shaped(py, m.normals, 3)?)?;
            d.set_item("uvs", shaped(py, m.uvs, 2)?)?;
            d.set_item("edges", shaped(py, m.edges, 2)?)?;
            d.set_item("edge_smooth", m.edge_smooth)?;
            match m.faces {
                Some(f) => d.set_item("faces", poly_faces(py, f)?)?,
                None => d.set_item("faces", py.None())?,
            }
            d.into_any().unbind()
        }
        Value::Lattice(l) => {
            let l = *l;
            let d = dict(py, "lattice")?;
            d.set_item("divisions", l.divisions)?;
            d.set_item("points", shaped(py, l.points, 3)?)?;
            d.into_any().unbind()
        }
        Value::DataPolyComponent(c) => {
            let c = *c;
            let d = dict(py, "dataPolyComponent")?;
            d.set_item("format", c.format)?;
            d.set_item("component", c.component)?;
            d.set_item("indices", c.indices.into_pyarray(py))?;
            d.set_item("values", c.values.into_pyarray(py))?;
            d.into_any().unbind()
        }
        Value::Sphere(r) => r.into_py_any(py)?,
        Value::Cone { angle, cap } => (angle, cap).into_py_any(py)?,
        Value::ReflectanceRgb(c) | Value::SpectrumRgb(c) => (c[0], c[1], c[2]).into_py_any(py)?,
        other @ (Value::ComponentList(_)
        | Value::AttributeAlias(_)
        | Value::NurbsTrimface(_)
        | Value::ReferenceEdits(_)
        | Value::SceneEdits(_)) => {
            let j = via_json(py, &other)?;
            // `{"type": ..., "value": ...}`: hand out the value with its type beside it.
            let b = j.bind(py);
            match b.cast::<PyDict>() {
                Ok(d) => match d.get_item("value")? {
                    Some(inner) => {
                        if let Ok(inner) = inner.cast::<PyDict>() {
                            inner.set_item("type", other.type_name())?;
                        }
                        inner.unbind()
                    }
                    None => j,
                },
                Err(_) => j,
            }
        }
    })
}

/// A `mayaio.ascii.Word` (a bareword such as polyFaces' `f`): its text.
fn word_text(obj: &Bound<'_, PyAny>) -> Option<String> {
    let ty = obj.get_type();
    let name = ty.name().ok()?;
    if name.extract::<String>().ok()? != "Word" {
        return None;
    }
    obj.getattr("text").ok()?.extract::<String>().ok()
}

/// Most items one value may hold (a guard against runaway iterators).
const MAX_ITEMS: usize = 1 << 28;

/// A Python value for `set_attr` as input items, typed by the attribute in the library
/// ([`mayaio::scene::Scene::set_value`]): bool, int, float, str (text: numbers, enum
/// labels, strings), bytes (a string's bytes in the file's code page),
/// `mayaio.ascii.Word`, and sequences or numpy arrays of those (flattened in order).
pub fn items_from_py(obj: &Bound<'_, PyAny>, out: &mut Vec<InputItem>) -> PyResult<()> {
    if out.len() >= MAX_ITEMS {
        return Err(PyValueError::new_err("too many values"));
    }
    if let Some(w) = word_text(obj) {
        out.push(InputItem::Text(w));
        return Ok(());
    }
    if let Ok(s) = obj.cast::<PyString>() {
        out.push(InputItem::Text(s.extract::<String>()?));
        return Ok(());
    }
    if let Ok(b) = obj.cast::<PyBytes>() {
        out.push(InputItem::Bytes(b.as_bytes().to_vec()));
        return Ok(());
    }
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        out.push(InputItem::Bool(obj.extract::<bool>()?));
        return Ok(());
    }
    if obj.is_instance_of::<pyo3::types::PyInt>() {
        let i = obj
            .extract::<i64>()
            .map_err(|_| PyValueError::new_err("an integer past 64 bits"))?;
        out.push(InputItem::Int(i));
        return Ok(());
    }
    if obj.is_instance_of::<pyo3::types::PyFloat>() {
        out.push(InputItem::Float(obj.extract::<f64>()?));
        return Ok(());
    }
    // numpy arrays: integers stay integers, booleans booleans, the rest goes through
    // float64.
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, i64>>() {
        out.extend(a.as_array().iter().map(|&v| InputItem::Int(v)));
        return Ok(());
    }
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, i32>>() {
        out.extend(a.as_array().iter().map(|&v| InputItem::Int(v.into())));
        return Ok(());
    }
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, bool>>() {
        out.extend(a.as_array().iter().map(|&v| InputItem::Bool(v)));
        return Ok(());
    }
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, f64>>() {
        out.extend(a.as_array().iter().map(|&v| InputItem::Float(v)));
        return Ok(());
    }
    if obj.hasattr("dtype")? && obj.hasattr("shape")? {
        // Other numpy dtypes (float32, uint8 ...): convert once to float64.
        let f = obj.call_method1("astype", ("float64",))?;
        let a = f.extract::<PyReadonlyArrayDyn<'_, f64>>()?;
        out.extend(a.as_array().iter().map(|&v| InputItem::Float(v)));
        return Ok(());
    }
    if let Ok(f) = obj.extract::<f64>() {
        out.push(InputItem::Float(f));
        return Ok(());
    }
    if let Ok(iter) = obj.try_iter() {
        for item in iter {
            items_from_py(&item?, out)?;
        }
        return Ok(());
    }
    Err(PyTypeError::new_err(format!(
        "cannot write a {} as an attribute value (use bool, int, float, str, bytes, \
         mayaio.ascii.Word, or sequences / numpy arrays of them)",
        obj.get_type().name()?
    )))
}
