//! The `mayaio` console script runs the same command-line code as the Rust binary.

use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// Runs the mayaio command line with `args` (including the program name); returns the
/// exit code. The GIL is released while it runs.
#[pyfunction]
fn run_cli(py: Python<'_>, args: Vec<String>) -> i32 {
    py.detach(|| mayaio_cli::run(args))
}

/// The kind of a file (`"maya-ascii"`, `"iff-image"`, `"anim"`, ...) from its first bytes
/// (decompressed) and its name; `source` is a path, content or a binary file object.
#[pyfunction]
fn detect_kind(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<&'static str> {
    Ok(sniff(py, path, false)?.0)
}

/// [`detect_kind`], and for a stream (`pipe:`, `-`, `fd:N`, a FIFO: not a regular file)
/// its whole content from the same one read, for the reader that comes next (None for a
/// file, content and file objects, which can be read again).
#[pyfunction]
fn sniff_kind(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
) -> PyResult<(&'static str, Option<Py<PyBytes>>)> {
    sniff(py, path, true)
}

fn sniff(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    hand_on: bool,
) -> PyResult<(&'static str, Option<Py<PyBytes>>)> {
    let src = crate::source::Source::from_py(path)?;
    let crate::source::Source::Name(n) = &src else {
        let kind = mayaio::detect::detect(&src.name(), &src.data(py)?);
        return Ok((kind.name(), None));
    };
    // The library's one sniffing (a bounded prefix, read once, decompressed).
    let opener = crate::source::opener();
    let sniffed = py
        .detach(|| mayaio::detect::sniff(&opener, n))
        .map_err(crate::errors::to_py)?;
    let kind = sniffed.kind.name();
    if !hand_on || sniffed.is_regular() {
        return Ok((kind, None));
    }
    let data = py
        .detach(|| sniffed.into_data(&opener))
        .map_err(crate::errors::to_py)?;
    Ok((kind, Some(PyBytes::new(py, &data).unbind())))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(detect_kind, m)?)?;
    m.add_function(wrap_pyfunction!(sniff_kind, m)?)?;
    Ok(())
}
