//! `mayaio.deps` / `mayaio.repath`'s native half: the library's `jobs::deps` and
//! `jobs::repath`, reports handed over as JSON (the same records `mayaio deps --json` and
//! `mayaio repath --json` print), typed on the Python side.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use mayaio::jobs::deps::{self, AssetReferences, DepsOptions, Listings, Registry};
use mayaio::jobs::repath;
use mayaio::scene::resolve::{PathRules, RootMapping};

use crate::source::JobInput;

fn json(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))
}

fn registry_of(files: &[PathBuf]) -> PyResult<Registry> {
    let mut r = Registry::builtin();
    for f in files {
        r.add_file(f).map_err(crate::errors::to_py)?;
    }
    Ok(r)
}

/// Dependencies of scenes: `(reports JSON, asset_references YAML)`. `source` is a path
/// (str, bytes, os.PathLike), the scene's bytes or a binary file object.
#[pyfunction]
#[pyo3(signature = (source, project=None, sidecars=false, missing_only=false, registry=Vec::new(), variables=Vec::new(), map_root=Vec::new(), no_environment=false))]
#[allow(clippy::too_many_arguments)]
fn jobs_deps(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    project: Option<PathBuf>,
    sidecars: bool,
    missing_only: bool,
    registry: Vec<PathBuf>,
    variables: Vec<(String, String)>,
    map_root: Vec<String>,
    no_environment: bool,
) -> PyResult<(String, String)> {
    let mut options = DepsOptions {
        registry: registry_of(&registry)?,
        sidecars,
        missing_only,
        ..DepsOptions::default()
    };
    options.search.vars = variables;
    options.search.no_environment = no_environment;
    for m in &map_root {
        options
            .search
            .mappings
            .push(RootMapping::parse(m).ok_or_else(|| {
                PyValueError::new_err(format!("a mapping is FROM=TO, not {m:?}"))
            })?);
    }
    if let Some(p) = &project {
        options.project = Some(deps::Project::open(p).map_err(crate::errors::to_py)?);
    }
    let input = JobInput::from_py(source)?;
    if let (Some(bytes), None) = (&input.content, &input.file) {
        // Content has no folder: relative paths resolve through the rules only.
        let bytes = bytes.to_vec();
        let r = py
            .detach(|| deps::deps_bytes(bytes, &options))
            .map_err(crate::errors::to_py)?;
        let yaml = AssetReferences::of(std::slice::from_ref(&r), &[]).to_yaml();
        return Ok((json(&r)?, yaml));
    }
    let name = &input.name;
    let r = py
        .detach(|| {
            let mut listings = Listings::default();
            deps::deps_file(&input.opener(), name, &options, &mut listings)
        })
        .map_err(crate::errors::to_py)?;
    let yaml = AssetReferences::of(std::slice::from_ref(&r), &[deps::scene_path(name)]).to_yaml();
    Ok((json(&r)?, yaml))
}

/// Repaths a scene: the report as JSON, and the new bytes when `output` is None and not
/// in place (a report only otherwise: the bytes went to the file).
#[pyfunction]
#[pyo3(signature = (source, maps=Vec::new(), rules_json=Vec::new(), output=None, in_place=false, registry=Vec::new()))]
fn jobs_repath(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    maps: Vec<String>,
    rules_json: Vec<String>,
    output: Option<Bound<'_, PyAny>>,
    in_place: bool,
    registry: Vec<PathBuf>,
) -> PyResult<(String, Option<Vec<u8>>)> {
    let mut rules = PathRules::default();
    for m in &maps {
        rules.add_map(m).map_err(crate::errors::to_py)?;
    }
    for (i, j) in rules_json.iter().enumerate() {
        rules
            .add_json(j, &format!("rules[{i}]"))
            .map_err(crate::errors::to_py)?;
    }
    if rules.is_empty() {
        return Err(PyValueError::new_err("repath needs rules: maps or rules"));
    }
    let registry = registry_of(&registry)?;
    let input = JobInput::from_py(source)?;
    let target = crate::source::output_of(&input, output.as_ref(), in_place)?;
    let data = input.data(py)?;
    let (bytes, report) = py
        .detach(|| repath::repath_bytes(data, &input.name, &rules, &registry))
        .map_err(crate::errors::to_py)?;
    match target {
        Some(t) => {
            if !(in_place && report.changes.is_empty()) {
                t.write(py, &bytes)?;
            }
            Ok((json(&report)?, None))
        }
        None => Ok((json(&report)?, Some(bytes))),
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(jobs_deps, m)?)?;
    m.add_function(wrap_pyfunction!(jobs_repath, m)?)?;
    Ok(())
}
