//! `mayaio._native`: the PyO3 face of the mayaio library. Each module registers its own
//! functions and classes into one flat native module; the Python package `mayaio`
//! arranges them into `mayaio.iff`, `mayaio.image`, ... with types and docs.

use pyo3::prelude::*;

mod anim;
mod ascii;
mod audit;
mod batch;
mod cli;
mod diagnostic;
mod errors;
mod iff;
mod jobs;
mod jobs2;
mod limits;
mod source;

mod convert;
mod image;
mod scene;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    diagnostic::register(m)?;
    cli::register(m)?;
    batch::register(m)?;
    iff::register(m)?;
    ascii::register(m)?;
    anim::register(m)?;
    limits::register(m)?;
    source::register(m)?;

    image::register(m)?;
    scene::register(m)?;
    jobs::register(m)?;
    jobs2::register(m)?;
    audit::register(m)?;
    convert::register(m)?;
    Ok(())
}
