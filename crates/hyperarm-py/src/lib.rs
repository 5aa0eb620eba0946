//! Python bindings of hyperarm: the module `hyperarm._core`.
//!
//! Conversions and error mapping only; every computation is the core's.
//! One file per concern: `arm`, `routing` and `cables` (the class `Arm`), `tracker`
//! (the class `Tracker`), `tracking`, `paths`, `redundancy` (functions),
//! `options` (the track options, read and exported once), `batch` (the
//! batch engine), `numpy_io` (arrays in and out), `args` (strict scalar
//! arguments), `errors` (the exception classes), `interrupt` (Ctrl-C),
//! `bench` (timings for `hyperarm bench`), `reach` (inverse kinematics and
//! the class `Workspace`).

mod args;
mod arm;
mod batch;
mod bench;
mod cables;
mod errors;
mod interrupt;
mod numpy_io;
mod options;
mod paths;
mod reach;
mod redundancy;
mod routing;
mod tracker;
mod tracking;

use pyo3::prelude::*;

/// The compiled core of hyperarm.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<arm::PyArm>()?;
    m.add_function(wrap_pyfunction!(errors::_panic, m)?)?;
    paths::register(m)?;
    tracking::register(m)?;
    tracker::register(m)?;
    redundancy::register(m)?;
    options::register(m)?;
    bench::register(m)?;
    reach::register(m)?;
    m.add("MAX_SEGMENTS", hyperarm::MAX_SEGMENTS)?;
    m.add("MAX_SUBSEGMENTS", hyperarm::MAX_SUBSEGMENTS)?;
    m.add("CABLE_TOLERANCE", hyperarm::cables::DEFAULT_CABLE_TOLERANCE)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
