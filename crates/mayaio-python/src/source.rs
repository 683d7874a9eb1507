//! Getting bytes from what Python passes: a path (str / os.PathLike, logical names too),
//! or a bytes-like object (bytes, bytearray, memoryview).

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyString};

use crate::errors::IntoPyResult;

/// The bytes of an input, kept as a Python `bytes` object (so that chunk data can be
/// handed out as zero-copy memoryviews), and a name for messages.
pub struct Input {
    pub bytes: Py<PyBytes>,
    pub name: String,
}

/// `str` or `os.PathLike` as a logical name; anything else is not a path.
pub fn as_name(obj: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Some(s.extract::<String>()?));
    }
    if obj.hasattr("__fspath__")? {
        let p = obj.call_method0("__fspath__")?;
        if let Ok(s) = p.cast::<PyString>() {
            return Ok(Some(s.extract::<String>()?));
        }
        if let Ok(b) = p.cast::<PyBytes>() {
            return Ok(Some(String::from_utf8_lossy(b.as_bytes()).into_owned()));
        }
    }
    Ok(None)
}

/// Reads a path or takes a bytes-like object.
pub fn input(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Input> {
    if let Some(name) = as_name(obj)? {
        let data = py.detach(|| mayaio::io::read(&name)).py_err()?;
        let bytes = PyBytes::new(py, &data).unbind();
        return Ok(Input { bytes, name });
    }
    if let Ok(b) = obj.cast::<PyBytes>() {
        return Ok(Input {
            bytes: b.clone().unbind(),
            name: "<bytes>".into(),
        });
    }
    if let Ok(b) = obj.cast::<PyByteArray>() {
        return Ok(Input {
            bytes: PyBytes::new(py, &b.to_vec()).unbind(),
            name: "<bytearray>".into(),
        });
    }
    // memoryview and other buffer objects: bytes(obj) copies once.
    let copied = py.get_type::<PyBytes>().call1((obj,))?;
    let b = copied.cast_into::<PyBytes>()?;
    Ok(Input {
        bytes: b.unbind(),
        name: "<buffer>".into(),
    })
}
