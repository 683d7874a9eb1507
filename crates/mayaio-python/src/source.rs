//! The one conversion from what Python passes as a file to what the library reads:
//! a path (`str`, `os.PathLike`; names that are not UTF-8 arrive as surrogate-escaped
//! `str` and are read as plain files), logical names (`-`, `name.gz`, `fd:N`, and —
//! once enabled with `mayaio.set_io_options` — `pipe:cmd` and `host:path`), file content
//! (`bytes`, `bytearray`, `memoryview`, any buffer) and binary file objects (anything
//! with `read()` returning bytes: `io.BytesIO`, `open(path, "rb")`). Every reader of the
//! binding takes its input through [`Source::from_py`]; every writer names its target
//! through [`target`].

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyMemoryView, PyString};

use crate::errors::IntoPyResult;

static ALLOW_EXEC: AtomicBool = AtomicBool::new(false);
static ALLOW_REMOTE: AtomicBool = AtomicBool::new(false);

/// The opener every read and write of the binding goes through: the library's defaults
/// plus the process-wide switches of `mayaio.set_io_options` (the CLI's `--allow-exec`
/// and `--allow-remote`).
pub fn opener() -> mayaio::io::Opener {
    mayaio::io::Opener::new()
        .allow_exec(ALLOW_EXEC.load(Ordering::Relaxed))
        .allow_remote(ALLOW_REMOTE.load(Ordering::Relaxed))
}

/// Where an input comes from.
pub enum Source {
    /// A logical name (a path, `-`, `name.gz`, `pipe:...`), valid UTF-8.
    Name(String),
    /// A path that is not valid UTF-8: always a plain file, never a logical name.
    Path(PathBuf),
    /// Content handed over: a bytes-like object, or what a file object's `read()` gave.
    Bytes { bytes: Py<PyBytes>, name: String },
}

/// The bytes of an input, kept as a Python `bytes` object (so that chunk data can be
/// handed out as zero-copy memoryviews), and a name for messages.
pub struct Input {
    pub bytes: Py<PyBytes>,
    pub name: String,
}

fn describe(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}

/// A path (`str`, `os.PathLike` of str or bytes) as a name or an OS path; None when
/// `obj` is not a path.
fn path_of(obj: &Bound<'_, PyAny>) -> PyResult<Option<Source>> {
    Ok(os_path(obj, false)?.map(|path| match path.to_str() {
        Some(s) => Source::Name(s.to_string()),
        None => Source::Path(path),
    }))
}

/// A path as `open()` takes it: `str`, `os.PathLike` (of str or bytes) and, when
/// `bytes_are_paths` (outputs: there bytes cannot be content), `bytes`; names that are not
/// UTF-8 kept byte for byte (`os.fsdecode`'s surrogateescape, encoded back). None when
/// `obj` is not a path.
fn os_path(obj: &Bound<'_, PyAny>, bytes_are_paths: bool) -> PyResult<Option<PathBuf>> {
    let is_path = obj.cast::<PyString>().is_ok()
        || obj.hasattr("__fspath__")?
        || (bytes_are_paths && obj.cast::<PyBytes>().is_ok());
    if !is_path {
        return Ok(None);
    }
    let text = obj.py().import("os")?.call_method1("fsdecode", (obj,))?;
    Ok(Some(text.extract()?))
}

/// The name of a file object (its `name` attribute, when it is a str), or `default`.
fn file_object_name(obj: &Bound<'_, PyAny>, default: &str) -> String {
    obj.getattr("name")
        .ok()
        .and_then(|n| n.extract::<String>().ok())
        .unwrap_or_else(|| default.into())
}

impl Source {
    /// Converts what Python passed as an input; a TypeError says what is accepted.
    pub fn from_py(obj: &Bound<'_, PyAny>) -> PyResult<Source> {
        let py = obj.py();
        if let Some(p) = path_of(obj)? {
            return Ok(p);
        }
        if let Ok(b) = obj.cast::<PyBytes>() {
            return Ok(Source::Bytes {
                bytes: b.clone().unbind(),
                name: "<bytes>".into(),
            });
        }
        if let Ok(b) = obj.cast::<PyByteArray>() {
            return Ok(Source::Bytes {
                bytes: PyBytes::new(py, &b.to_vec()).unbind(),
                name: "<bytearray>".into(),
            });
        }
        if obj.hasattr("read")? {
            let data = obj.call_method0("read")?;
            let bytes = data.cast_into::<PyBytes>().map_err(|_| {
                PyTypeError::new_err(
                    "the file object's read() must return bytes: open the file in binary mode ('rb')",
                )
            })?;
            let name = file_object_name(obj, "<file>");
            return Ok(Source::Bytes {
                bytes: bytes.unbind(),
                name,
            });
        }
        // memoryview and other buffer objects (not ints: bytes(12) would be 12 zeros):
        // bytes(memoryview(obj)) copies once.
        match PyMemoryView::from(obj).and_then(|m| py.get_type::<PyBytes>().call1((m,))) {
            Ok(copied) => Ok(Source::Bytes {
                bytes: copied.cast_into::<PyBytes>()?.unbind(),
                name: "<buffer>".into(),
            }),
            Err(_) => Err(PyTypeError::new_err(format!(
                "expected a path (str or os.PathLike), file content (bytes, bytearray, \
                 memoryview) or a binary file object, not {}",
                describe(obj)
            ))),
        }
    }

    /// The name messages and diagnostics show.
    pub fn name(&self) -> String {
        match self {
            Source::Name(n) => n.clone(),
            Source::Path(p) => p.display().to_string(),
            Source::Bytes { name, .. } => name.clone(),
        }
    }

    /// The file's path, when the source is one (for references and relative names).
    pub fn path(&self) -> Option<&Path> {
        match self {
            Source::Name(n) => Some(Path::new(n)),
            Source::Path(p) => Some(p),
            Source::Bytes { .. } => None,
        }
    }

    /// The whole content, decompressed (the GIL is released while a file is read).
    pub fn data(&self, py: Python<'_>) -> PyResult<mayaio::io::Data> {
        match self {
            Source::Name(n) => py.detach(|| opener().read(n)).py_err(),
            Source::Path(p) => py.detach(|| opener().read_content_path(p)).py_err(),
            Source::Bytes { bytes, .. } => Ok(mayaio::io::Data::Owned(bytes.as_bytes(py).to_vec())),
        }
    }

    /// The content as a Python `bytes` object (no copy for `bytes` given).
    pub fn input(self, py: Python<'_>) -> PyResult<Input> {
        let name = self.name();
        match self {
            Source::Bytes { bytes, name } => Ok(Input { bytes, name }),
            other => {
                let data = other.data(py)?;
                Ok(Input {
                    bytes: PyBytes::new(py, &data).unbind(),
                    name,
                })
            }
        }
    }
}

impl Source {
    /// The input of a job function (audit, clean, deps, repath, diff, textconv,
    /// requires, downgrade): a logical name stays a name the library opens itself;
    /// content, and a file whose name is not UTF-8, are read here once and served under
    /// their name by [`JobInput::opener`].
    pub fn job(self, py: Python<'_>) -> PyResult<JobInput> {
        Ok(match self {
            Source::Name(n) => JobInput {
                file: mayaio::io::file_path(&n).map(|_| Target::Name(n.clone())),
                name: n,
                content: None,
            },
            Source::Path(p) => {
                let data = py.detach(|| opener().read_content_path(&p)).py_err()?;
                JobInput {
                    name: p.display().to_string(),
                    content: Some(Arc::new(data.into_vec())),
                    file: Some(Target::Path(p)),
                }
            }
            Source::Bytes { bytes, name } => JobInput {
                content: Some(Arc::new(bytes.as_bytes(py).to_vec())),
                name,
                file: None,
            },
        })
    }
}

/// What a job function reads: see [`Source::job`].
pub struct JobInput {
    /// The name the library reads and reports show: the logical name, the lossy form of
    /// a name that is not UTF-8, or a file object's name (`<bytes>`, `<file>`).
    pub name: String,
    /// The bytes, when they were read here (content, a name that is not UTF-8).
    pub content: Option<Arc<Vec<u8>>>,
    /// The input file itself, when there is one (what `in_place` replaces).
    pub file: Option<Target>,
}

impl JobInput {
    /// Converts a job function's input argument.
    pub fn from_py(obj: &Bound<'_, PyAny>) -> PyResult<JobInput> {
        Source::from_py(obj)?.job(obj.py())
    }

    /// `o` serving this input's content under its name.
    pub fn serve(&self, o: mayaio::io::Opener) -> mayaio::io::Opener {
        match &self.content {
            Some(bytes) => o.with_content(&self.name, bytes.clone()),
            None => o,
        }
    }

    /// The binding's [`opener`], serving this input's content.
    pub fn opener(&self) -> mayaio::io::Opener {
        self.serve(opener())
    }

    /// The path of the input file (None for content): where references and relative
    /// paths resolve from.
    pub fn path(&self) -> Option<&Path> {
        match &self.file {
            Some(Target::Name(n)) => Some(Path::new(n)),
            Some(Target::Path(p)) => Some(p),
            _ => None,
        }
    }

    /// The whole (decompressed) input.
    pub fn data(&self, py: Python<'_>) -> PyResult<mayaio::io::Data> {
        match &self.content {
            Some(bytes) => Ok(mayaio::io::Data::Owned(bytes.to_vec())),
            None => py.detach(|| opener().read(&self.name)).py_err(),
        }
    }
}

/// Where a job function writes: a logical name (`.gz` compresses), a path that is not
/// UTF-8 (written as it is), or a binary file object (its `write()` gets the bytes).
pub enum Target {
    Name(String),
    Path(PathBuf),
    File { file: Py<PyAny>, name: String },
}

impl Target {
    /// Converts an `output` argument: a path (str, bytes, os.PathLike) or an object with
    /// `write()`.
    pub fn from_py(obj: &Bound<'_, PyAny>) -> PyResult<Target> {
        if let Some(p) = os_path(obj, true)? {
            return Ok(match p.to_str() {
                Some(s) => Target::Name(s.to_string()),
                None => Target::Path(p),
            });
        }
        if obj.hasattr("write")? {
            return Ok(Target::File {
                name: file_object_name(obj, "<file>"),
                file: obj.clone().unbind(),
            });
        }
        Err(PyTypeError::new_err(format!(
            "the output must be a path (str, bytes or os.PathLike) or a binary file object \
             with write(), not {}",
            describe(obj)
        )))
    }

    /// The name reports show (and that chooses a scene's form: `.ma` or `.mb`).
    pub fn name(&self) -> String {
        match self {
            Target::Name(n) => n.clone(),
            Target::Path(p) => p.display().to_string(),
            Target::File { name, .. } => name.clone(),
        }
    }

    /// True when this output is the file `input` reads (by device and inode).
    fn is_file_of(&self, input: &JobInput) -> bool {
        let mine = match self {
            Target::Name(n) => mayaio::io::file_path(n),
            Target::Path(p) => Some(p.clone()),
            Target::File { .. } => None,
        };
        match (mine, input.path()) {
            (Some(a), Some(b)) => mayaio::io::same_path(&a, b),
            _ => false,
        }
    }

    /// Writes through `write(w, name)`: a file atomically (mode kept, `.gz` names
    /// compressed), or into the file object's `write()` once `write` succeeded.
    pub fn write_with<F>(&self, py: Python<'_>, write: F) -> PyResult<()>
    where
        F: FnOnce(&mut dyn Write, &str) -> mayaio::Result<()> + Send,
    {
        let name = self.name();
        let Target::File { file, .. } = self else {
            return py
                .detach(|| {
                    let mut out = match self {
                        Target::Path(p) => opener().create_path(p),
                        _ => opener().create(&name),
                    }?;
                    write(&mut out, &name)?;
                    out.commit()
                })
                .py_err();
        };
        let mut buf = Vec::new();
        py.detach(|| write(&mut buf, &name)).py_err()?;
        file.bind(py)
            .call_method1("write", (PyBytes::new(py, &buf),))?;
        Ok(())
    }

    /// Writes `bytes` (see [`Target::write_with`]).
    pub fn write(&self, py: Python<'_>, bytes: &[u8]) -> PyResult<()> {
        self.write_with(py, |w, name| {
            w.write_all(bytes).map_err(|e| mayaio::Error::io(name, e))
        })
    }
}

/// The output of the write convention: None (report only), `output` (refused when it is
/// the input file), or with `in_place` the input file itself (refused for content).
pub fn output_of(
    input: &JobInput,
    output: Option<&Bound<'_, PyAny>>,
    in_place: bool,
) -> PyResult<Option<Target>> {
    match (output, in_place) {
        (Some(_), true) => Err(PyValueError::new_err(
            "give output or in_place=True, not both",
        )),
        (Some(o), false) => {
            let t = Target::from_py(o)?;
            if t.is_file_of(input) {
                return Err(PyValueError::new_err(format!(
                    "output {} is the input file: use in_place=True to rewrite it",
                    t.name()
                )));
            }
            Ok(Some(t))
        }
        (None, true) => match &input.file {
            Some(Target::Name(n)) => Ok(Some(Target::Name(n.clone()))),
            Some(Target::Path(p)) => Ok(Some(Target::Path(p.clone()))),
            _ => Err(PyValueError::new_err(format!(
                "in_place=True rewrites a file: {} is not one (content, a file object or a stream); give output=",
                input.name
            ))),
        },
        (None, false) => Ok(None),
    }
}

/// Reads a path, a logical name, content or a binary file object.
pub fn input(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Input> {
    Source::from_py(obj)?.input(py)
}

/// A logical name given as `str` or `os.PathLike`; None for anything else.
pub fn as_name(obj: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    match path_of(obj)? {
        Some(Source::Name(n)) => Ok(Some(n)),
        Some(Source::Path(p)) => Err(not_utf8(&p)),
        _ => Ok(None),
    }
}

fn not_utf8(p: &Path) -> PyErr {
    PyValueError::new_err(format!(
        "{}: file names that are not valid UTF-8 can be read, not written to or named here",
        p.display()
    ))
}

/// The logical name a writer writes to (`str` or `os.PathLike`; `.gz` compresses).
pub fn target(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    as_name(obj)?.ok_or_else(|| {
        PyTypeError::new_err(format!(
            "the target must be a path (str or os.PathLike), not {}",
            describe(obj)
        ))
    })
}

/// Allows what the CLI allows with `--allow-exec` (`pipe:` names, filters) and
/// `--allow-remote` (`host:path` through ssh), for every later read and write of this
/// process; a switch left as None is kept. Both are off by default.
#[pyfunction]
#[pyo3(signature = (*, allow_exec=None, allow_remote=None))]
fn set_io_options(allow_exec: Option<bool>, allow_remote: Option<bool>) {
    if let Some(yes) = allow_exec {
        ALLOW_EXEC.store(yes, Ordering::Relaxed);
    }
    if let Some(yes) = allow_remote {
        ALLOW_REMOTE.store(yes, Ordering::Relaxed);
    }
}

/// The current switches: ``{"allow_exec": bool, "allow_remote": bool}``.
#[pyfunction]
fn io_options(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("allow_exec", ALLOW_EXEC.load(Ordering::Relaxed))?;
    d.set_item("allow_remote", ALLOW_REMOTE.load(Ordering::Relaxed))?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(set_io_options, m)?)?;
    m.add_function(wrap_pyfunction!(io_options, m)?)?;
    Ok(())
}
