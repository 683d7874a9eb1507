//! The `mayaio` console script runs the same command-line code as the Rust binary.

use pyo3::prelude::*;

/// Runs the mayaio command line with `args` (including the program name); returns the
/// exit code. The GIL is released while it runs.
#[pyfunction]
fn run_cli(py: Python<'_>, args: Vec<String>) -> i32 {
    py.detach(|| mayaio_cli::run(args))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    Ok(())
}
