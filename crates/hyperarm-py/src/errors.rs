//! The core's errors as the exception classes of `hyperarm.errors`: the
//! classes are imported once, each core variant maps to its own class, and
//! a panic in the core becomes `InternalError` instead of crossing into
//! Python.

use hyperarm::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyMemoryError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// The exception classes of `hyperarm.errors` the bindings raise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Class {
    /// `InvalidParameterError`: a value breaks a rule.
    InvalidParameter,
    /// `NonFiniteError`: an input holds NaN or an infinity.
    NonFinite,
    /// `ShapeError`: an array has the wrong shape.
    Shape,
    /// `DTypeError`: an array is not of real numbers.
    DType,
    /// `JointLimitError`: an angle is outside its limit.
    JointLimit,
    /// `TimeLimitError`: a run over its wall-clock budget.
    TimeLimit,
    /// `InternalError`: a bug.
    Internal,
    /// `HyperarmError`: anything else.
    Hyperarm,
}

impl Class {
    const ALL: [Class; 8] = [
        Class::InvalidParameter,
        Class::NonFinite,
        Class::Shape,
        Class::DType,
        Class::JointLimit,
        Class::TimeLimit,
        Class::Internal,
        Class::Hyperarm,
    ];

    fn name(self) -> &'static str {
        match self {
            Class::InvalidParameter => "InvalidParameterError",
            Class::NonFinite => "NonFiniteError",
            Class::Shape => "ShapeError",
            Class::DType => "DTypeError",
            Class::JointLimit => "JointLimitError",
            Class::TimeLimit => "TimeLimitError",
            Class::Internal => "InternalError",
            Class::Hyperarm => "HyperarmError",
        }
    }
}

/// The classes, imported from `hyperarm.errors` on first use.
static CLASSES: PyOnceLock<Vec<Py<PyType>>> = PyOnceLock::new();

/// The Python class of `class`.
fn class_object<'py>(py: Python<'py>, class: Class) -> PyResult<Bound<'py, PyType>> {
    let all = CLASSES.get_or_try_init(py, || {
        let module = py.import("hyperarm.errors")?;
        Class::ALL
            .iter()
            .map(|c| Ok(module.getattr(c.name())?.cast_into::<PyType>()?.unbind()))
            .collect::<PyResult<Vec<_>>>()
    })?;
    let i = Class::ALL.iter().position(|c| *c == class).unwrap_or(0);
    Ok(all[i].bind(py).clone())
}

/// The `hyperarm.errors` exception `class` with `message` (the import's own
/// error if the package cannot be imported).
pub(crate) fn raise(py: Python<'_>, class: Class, message: impl Into<String>) -> PyErr {
    let message = message.into();
    match class_object(py, class).and_then(|c| c.call1((message,))) {
        Ok(exc) => PyErr::from_value(exc),
        Err(e) => e,
    }
}

/// `InvalidParameterError(message)`.
pub(crate) fn invalid(py: Python<'_>, message: impl Into<String>) -> PyErr {
    raise(py, Class::InvalidParameter, message)
}

/// A `MemoryError` for a request of `bytes`, naming what needed them.
pub(crate) fn memory(what: &str, bytes: usize) -> PyErr {
    PyMemoryError::new_err(format!(
        "{what}: needs {} of memory, more than can be allocated",
        human_bytes(bytes)
    ))
}

/// `bytes` as a short size (`80 GB`).
fn human_bytes(bytes: usize) -> String {
    let b = bytes as f64;
    match b {
        b if b >= 1e9 => format!("{:.3} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.3} MB", b / 1e6),
        b if b >= 1e3 => format!("{:.3} kB", b / 1e3),
        b => format!("{b} bytes"),
    }
}

/// The Python exception class of each core error variant (one to one).
fn class_of(e: &Error) -> Class {
    match e {
        Error::InvalidParameter { .. } => Class::InvalidParameter,
        Error::NonFinite { .. } => Class::NonFinite,
        Error::ShapeMismatch { .. } => Class::Shape,
        Error::JointLimit { .. } => Class::JointLimit,
        Error::TimeLimit { .. } => Class::TimeLimit,
        _ => Class::Hyperarm,
    }
}

/// A core error as the matching Python exception; an interrupted call as
/// `KeyboardInterrupt`.
pub(crate) fn to_py(py: Python<'_>, e: Error) -> PyErr {
    if let Error::Interrupted { .. } = e {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    raise(py, class_of(&e), e.to_string())
}

/// `core_result.py_err(py)?`.
pub(crate) trait IntoPyResult<T> {
    /// Maps a core error to its Python exception.
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, Error> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, e))
    }
}

/// Runs `f`, turning a Rust panic into `InternalError` (a bug: the message
/// asks for a report) instead of letting it cross into Python.
pub(crate) fn guard<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(raise(
                py,
                Class::Internal,
                format!("internal error in hyperarm: {what}; please report this as a bug"),
            ))
        }
    }
}

/// `_panic(message)`: a Rust panic with `message` inside `guard()`, as any
/// binding runs the core; raises `InternalError`. For the tests of the panic
/// guard; not a public API.
#[pyfunction]
pub(crate) fn _panic(py: Python<'_>, message: &str) -> PyResult<()> {
    guard(py, || panic!("{message}"))
}
