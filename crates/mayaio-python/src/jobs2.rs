//! `mayaio.diff`, `mayaio.textconv`, `mayaio.requires`, `mayaio.downgrade`,
//! `mayaio.check_rules`: thin faces over `mayaio::jobs` (the same library calls as the
//! CLI's `diff`, `textconv`, `requires`, `downgrade` and `check --rules`; reports come back
//! as the CLI's `--json` objects).

use mayaio::jobs;
use mayaio::scene::{LoadOptions, Scene};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::source::{output_of, JobInput, Target};

fn json_to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

fn read(py: Python<'_>, input: &JobInput) -> PyResult<Scene> {
    py.detach(|| Scene::read_with(&input.opener(), &input.name, &LoadOptions::default()))
        .py_err()
}

/// Semantic diff of two scenes: the report of `mayaio diff --json`.
#[pyfunction]
#[pyo3(signature = (a, b, tolerance = 0.0))]
fn diff<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    tolerance: f64,
) -> PyResult<Bound<'py, PyAny>> {
    if tolerance.is_nan() || tolerance < 0.0 {
        return Err(PyValueError::new_err("tolerance must be a number >= 0"));
    }
    let (mut a, mut b) = (JobInput::from_py(a)?, JobInput::from_py(b)?);
    if a.name == b.name && (a.content.is_some() || b.content.is_some()) {
        // Two inputs served under one name would read the same bytes.
        a.name.push_str(" (a)");
        b.name.push_str(" (b)");
    }
    let opener = b.serve(a.opener());
    let options = jobs::diff::DiffOptions { tolerance };
    let report = py
        .detach(|| jobs::diff::diff_files(&opener, &a.name, &b.name, &options))
        .py_err()?;
    json_to_py(py, &report)
}

/// A scene as the stable lines of `mayaio textconv`.
#[pyfunction]
fn textconv(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<String> {
    let input = JobInput::from_py(path)?;
    py.detach(|| jobs::textconv::textconv_file(&input.opener(), &input.name))
        .py_err()
}

/// Plug-in requirements and their users; removals written to `output` or in place.
#[pyfunction]
#[pyo3(signature = (path, remove = Vec::new(), force = false, remove_dead = false, output = None, in_place = false))]
fn requires<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
    remove: Vec<String>,
    force: bool,
    remove_dead: bool,
    output: Option<Bound<'py, PyAny>>,
    in_place: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let input = JobInput::from_py(path)?;
    let out = output_of(&input, output.as_ref(), in_place)?;
    if out.is_some() && remove.is_empty() && !remove_dead {
        return Err(PyValueError::new_err(
            "output/in_place write an edited scene: give remove=[...] or remove_dead=True",
        ));
    }
    let mut scene = read(py, &input)?;
    let request = jobs::requires::RemoveRequest {
        plugins: remove,
        force,
        dead: remove_dead,
    };
    let run = jobs::requires::run(
        &mut scene,
        &input.name,
        &request,
        out.as_ref().map(Target::name),
    )
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if let Some(o) = &out {
        o.write_with(py, |w, name| scene.write_to(w, name))?;
    }
    json_to_py(py, &run)
}

/// A scene for an older Maya: the report of `mayaio downgrade --json`.
#[pyfunction]
#[pyo3(signature = (path, to, output = None, in_place = false))]
fn downgrade<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
    to: String,
    output: Option<Bound<'py, PyAny>>,
    in_place: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let input = JobInput::from_py(path)?;
    let out = output_of(&input, output.as_ref(), in_place)?;
    let mut scene = read(py, &input)?;
    let report = jobs::downgrade::downgrade(&mut scene, &to, &input.name)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if let Some(o) = &out {
        report
            .check_output(&input.name, &o.name())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        if !report.already {
            o.write_with(py, |w, name| scene.write_to(w, name))?;
        }
    }
    json_to_py(py, &report)
}

/// Studio rules over one scene: the findings `mayaio check --rules RULES --json` lists
/// under `rules` for it.
#[pyfunction]
fn check_rules<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
    rules: std::path::PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    let input = JobInput::from_py(path)?;
    let set =
        jobs::rules::RuleSet::read(&rules).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let findings = py
        .detach(|| set.check_file(&input.opener(), &input.name))
        .py_err()?;
    json_to_py(py, &findings)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_rules, m)?)?;
    m.add_function(wrap_pyfunction!(diff, m)?)?;
    m.add_function(wrap_pyfunction!(textconv, m)?)?;
    m.add_function(wrap_pyfunction!(requires, m)?)?;
    m.add_function(wrap_pyfunction!(downgrade, m)?)?;
    Ok(())
}
