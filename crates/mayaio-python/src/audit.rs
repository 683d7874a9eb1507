//! `mayaio.audit` and `mayaio.clean`: the library's scene security audit, records as dicts
//! (the `mayaio audit --json` schema, docs/audit.md).

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::errors::IntoPyResult;
use crate::source::{JobInput, Target};
use mayaio::audit::{self, clean};

fn to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

fn options(rules: Option<Vec<PathBuf>>, follow_references: bool) -> PyResult<audit::Options> {
    Ok(audit::Options {
        rules: audit::RulePack::with_files(&rules.unwrap_or_default()).py_err()?,
        follow_references,
        ..audit::Options::default()
    })
}

/// Audits a path (str, bytes, os.PathLike), content (bytes, a binary file object; `name`
/// picks the kind: .ma, .mb, .mel, .py) or a `mayaio.scene.Scene`.
#[pyfunction]
#[pyo3(signature = (source, *, name = None, rules = None, follow_references = true))]
fn audit_source<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    name: Option<String>,
    rules: Option<Vec<PathBuf>>,
    follow_references: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let opts = options(rules, follow_references)?;
    if !source.hasattr("read")? && source.hasattr("to_bytes")? && source.hasattr("path")? {
        // A mayaio Scene: its current statements.
        let b = source.call_method0("to_bytes")?;
        let data = b.cast_into::<PyBytes>()?.as_bytes().to_vec();
        let name = name.unwrap_or_else(|| "<scene>.ma".to_string());
        let r = py
            .detach(|| audit::audit_bytes(&data, &name, &opts))
            .py_err()?;
        return to_py(py, &r);
    }
    let input = JobInput::from_py(source)?;
    let r = match (&input.file, &input.content) {
        // A file by name: the library opens it (streamed, references followed).
        (Some(Target::Name(n)), None) => py.detach(|| audit::audit_path(n, &opts)).py_err()?,
        (file, _) => {
            let data = input.data(py)?;
            let shown = name.unwrap_or_else(|| input.name.clone());
            py.detach(|| match file {
                Some(Target::Path(p)) => audit::audit_bytes_at(&data, p, &opts),
                _ => audit::audit_bytes(&data, &shown, &opts),
            })
            .py_err()?
        }
    };
    to_py(py, &r)
}

/// Cleans a scene (report only unless `in_place` or `output`).
#[pyfunction]
#[pyo3(signature = (source, *, in_place = false, output = None, backup_dir = None, neutralize = false, approve = None, rules = None))]
#[allow(clippy::too_many_arguments)]
fn clean_file<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    in_place: bool,
    output: Option<Bound<'py, PyAny>>,
    backup_dir: Option<PathBuf>,
    neutralize: bool,
    approve: Option<Vec<String>>,
    rules: Option<Vec<PathBuf>>,
) -> PyResult<Bound<'py, PyAny>> {
    let opts = options(rules, false)?;
    let input = JobInput::from_py(source)?;
    let target = output.as_ref().map(Target::from_py).transpose()?;
    if let (Some(Target::Name(file)), None, None | Some(Target::Name(_))) =
        (&input.file, &input.content, &target)
    {
        // A file by name, written to a name or in place: the library's whole clean
        // (backup, checks).
        let copts = clean::CleanOptions {
            in_place,
            output: target.as_ref().map(|t| PathBuf::from(t.name())),
            backup_dir,
            neutralize,
            approved: approve,
        };
        let r = py
            .detach(|| clean::clean_file(file, &opts, &copts))
            .py_err()?;
        return to_py(py, &r);
    }
    if in_place {
        return Err(PyValueError::new_err(format!(
            "in_place=True (with its backup) rewrites a file named by a UTF-8 path; {} is \
             not one: give output=",
            input.name
        )));
    }
    let target = crate::source::output_of(&input, output.as_ref(), false)?;
    let data = input.data(py)?;
    let (cleaned, mut report) = py
        .detach(|| {
            clean::check_approved(&data, &input.name, approve.as_deref())?;
            clean::clean_bytes(&data, &input.name, &opts, neutralize)
        })
        .py_err()?;
    if let (Some(bytes), Some(t)) = (cleaned, target) {
        t.write(py, &bytes)?;
        report.written = Some(t.name());
    }
    to_py(py, &report)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(audit_source, m)?)?;
    m.add_function(wrap_pyfunction!(clean_file, m)?)?;
    Ok(())
}
