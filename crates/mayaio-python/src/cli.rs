//! The `mayaio` console script runs the same command-line code as the Rust binary.

use pyo3::prelude::*;

/// Runs the mayaio command line with `args` (including the program name); returns the
/// exit code. The GIL is released while it runs.
#[pyfunction]
fn run_cli(py: Python<'_>, args: Vec<String>) -> i32 {
    py.detach(|| mayaio_cli::run(args))
}

/// The kind of a file (`"maya-ascii"`, `"iff-image"`, `"anim"`, ...) from its first bytes
/// (decompressed) and its name.
#[pyfunction]
fn detect_kind(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<&'static str> {
    let name = crate::source::as_name(path)?
        .ok_or_else(|| pyo3::exceptions::PyTypeError::new_err("detect_kind needs a path"))?;
    let head = py
        .detach(|| -> mayaio::Result<Vec<u8>> {
            use std::io::Read;
            let mut head = Vec::new();
            mayaio::io::Opener::new()
                .reader(&name)?
                .take(4096)
                .read_to_end(&mut head)
                .map_err(|e| mayaio::Error::io(name.clone(), e))?;
            Ok(head)
        })
        .map_err(crate::errors::to_py)?;
    Ok(mayaio::detect::detect(&name, &head).name())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(detect_kind, m)?)?;
    Ok(())
}
