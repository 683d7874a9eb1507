//! `mayaio.set_inflate_limits` / `mayaio.inflate_limits`: the process-wide decompression
//! and unknown-size-source limits (the CLI's `--max-inflate` / `--max-inflate-ratio`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use mayaio::io::Limits;

/// A size as an int (bytes, 0: no limit) or a string such as "4GiB", "500M", "none".
fn size(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<u64> {
    if let Ok(n) = obj.extract::<u64>() {
        return Ok(n);
    }
    if let Ok(s) = obj.extract::<String>() {
        if let Some(n) = Limits::parse_size(&s) {
            return Ok(n);
        }
    }
    Err(PyValueError::new_err(format!(
        "{what} wants a number of bytes >= 0 or a size such as '4GiB' or 'none', not {}",
        obj.repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string())
    )))
}

/// Sets the limits every later read starts from; a limit left out (None) is kept.
#[pyfunction]
#[pyo3(signature = (max_inflate=None, max_ratio=None))]
fn set_inflate_limits(
    max_inflate: Option<&Bound<'_, PyAny>>,
    max_ratio: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let mut limits = Limits::default();
    if let Some(m) = max_inflate {
        limits.max_inflate = size(m, "max_inflate")?;
    }
    if let Some(r) = max_ratio {
        limits.max_ratio = r
            .extract::<u64>()
            .map_err(|_| PyValueError::new_err("max_ratio wants an integer >= 0 (0: no limit)"))?;
    }
    mayaio::io::set_default_limits(limits);
    Ok(())
}

/// The current limits: (max_inflate bytes, max_ratio); 0 means no limit.
#[pyfunction]
fn inflate_limits() -> (u64, u64) {
    let l = Limits::default();
    (l.max_inflate, l.max_ratio)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(set_inflate_limits, m)?)?;
    m.add_function(wrap_pyfunction!(inflate_limits, m)?)?;
    Ok(())
}
