//! Maps `mayaio::Error` to Python exceptions that keep the location.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    mayaio,
    FormatError,
    PyValueError,
    "A file is not what its format allows. Attributes: source, offset, line, column, expected, found."
);

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("FormatError", m.py().get_type::<FormatError>())?;
    Ok(())
}

/// Converts a library error into the matching Python exception.
pub fn to_py(e: mayaio::Error) -> PyErr {
    let message = e.to_string();
    match e {
        mayaio::Error::Format(f) => {
            let (expected, found) = (f.expected.clone(), f.found.clone());
            located(message, &f.location, Some(expected), Some(found))
        }
        mayaio::Error::Unsupported { location, .. } => located(message, &location, None, None),
        mayaio::Error::Io { source, .. } => {
            if source.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(message)
            } else {
                PyOSError::new_err(message)
            }
        }
        mayaio::Error::NotPermitted(_) => PyPermissionError::new_err(message),
        mayaio::Error::Invalid(_) => PyValueError::new_err(message),
    }
}

fn located(
    message: String,
    loc: &mayaio::Location,
    expected: Option<String>,
    found: Option<String>,
) -> PyErr {
    Python::attach(|py| {
        let err = FormatError::new_err(message);
        let value = err.value(py);
        let _ = value.setattr("source", loc.source.clone());
        let _ = value.setattr("offset", loc.offset);
        let _ = value.setattr("line", loc.line);
        let _ = value.setattr("column", loc.column);
        let _ = value.setattr("expected", expected);
        let _ = value.setattr("found", found);
        err
    })
}

/// `?`-friendly conversion.
pub trait IntoPyResult<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for mayaio::Result<T> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
