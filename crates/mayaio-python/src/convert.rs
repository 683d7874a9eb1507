//! `mayaio.convert(src, dst)` for scenes: thin faces over the library's `.ma` -> `.mb`
//! writer ([`mayaio::scene::mb::write::convert`], the function `mayaio convert scene.ma
//! scene.mb` calls) and its `.mb` -> `.ma` converter ([`mayaio::binary::convert_file`],
//! `mayaio convert scene.mb scene.ma`), returning their reports as dicts.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::source::{as_name, opener, target};

fn json_to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// `src` and `dst` as names, then `f(opener, src, dst)` without the GIL; its report as a
/// dict.
fn convert_with<'py, R: serde::Serialize + Send>(
    py: Python<'py>,
    src: &Bound<'py, PyAny>,
    dst: &Bound<'py, PyAny>,
    f: impl FnOnce(&mayaio::io::Opener, &str, &str) -> mayaio::Result<R> + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let src = as_name(src)?
        .ok_or_else(|| PyTypeError::new_err("src must be a path (str or os.PathLike)"))?;
    let dst = target(dst)?;
    let opener = opener();
    let report = py.detach(|| f(&opener, &src, &dst)).py_err()?;
    json_to_py(py, &report)
}

/// Writes the Maya ASCII scene `src` as the Maya binary scene `dst` (atomically); returns
/// the report (what was written, what was not and why).
#[pyfunction]
fn scene_ma_to_mb<'py>(
    py: Python<'py>,
    src: &Bound<'py, PyAny>,
    dst: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    convert_with(py, src, dst, mayaio::scene::mb::write::convert)
}

/// Writes the Maya binary scene `src` as the Maya ASCII scene `dst` (atomically); returns
/// the report (counts written, `skipped` kinds, `problems`).
#[pyfunction]
fn scene_mb_to_ma<'py>(
    py: Python<'py>,
    src: &Bound<'py, PyAny>,
    dst: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    convert_with(py, src, dst, mayaio::binary::convert_file)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(scene_ma_to_mb, m)?)?;
    m.add_function(wrap_pyfunction!(scene_mb_to_ma, m)?)?;
    Ok(())
}
