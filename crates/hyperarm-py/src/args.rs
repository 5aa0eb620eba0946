//! Scalar arguments read strictly, one rule for every binding: a number is
//! a real number and not a bool, an integer is an integer (not a bool, a
//! float or a string), a flag is `True` or `False`; the error names the
//! argument and shows what was given.

use crate::errors::{invalid, raise, Class};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyList, PyTuple};

/// What a strict read wants, for the message.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Want {
    /// A real number.
    Number,
    /// A real number or None.
    NumberOrNone,
    /// An integer.
    Integer,
    /// `True` or `False`.
    Flag,
    /// A string.
    Text,
}

impl Want {
    fn describe(self) -> &'static str {
        match self {
            Want::Number => "a number",
            Want::NumberOrNone => "a number or None",
            Want::Integer => "an integer",
            Want::Flag => "True or False",
            Want::Text => "a string",
        }
    }
}

/// `name must be <what>, got <value>`.
pub(crate) fn wrong(py: Python<'_>, name: &str, want: Want, v: &Bound<'_, PyAny>) -> PyErr {
    let shown = v
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    invalid(
        py,
        format!("{name} must be {}, got {shown}", want.describe()),
    )
}

/// Whether `v` is a bool (Python's or numpy's).
fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    v.is_instance_of::<PyBool>()
        || v.get_type()
            .name()
            .is_ok_and(|n| n == "bool" || n == "bool_")
}

/// A real number (a Python or numpy float or int, not a bool).
pub(crate) fn number(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if is_bool(v) || v.is_instance_of::<pyo3::types::PyString>() {
        return Err(wrong(py, name, Want::Number, v));
    }
    v.extract::<f64>()
        .map_err(|_| wrong(py, name, Want::Number, v))
}

/// An integer (a Python or numpy int, not a bool, a float or a string) in
/// `lo..=hi`: `name must be >= lo` or `<= hi, got <value>` otherwise, for
/// integers of any size.
pub(crate) fn integer_in(
    py: Python<'_>,
    name: &str,
    v: &Bound<'_, PyAny>,
    (lo, hi): (i64, i64),
) -> PyResult<i64> {
    if is_bool(v) || v.is_instance_of::<PyFloat>() || !v.hasattr("__index__").unwrap_or(false) {
        return Err(wrong(py, name, Want::Integer, v));
    }
    let shown = v.repr().map(|r| r.to_string()).unwrap_or_default();
    if v.lt(lo)? {
        return Err(invalid(py, format!("{name} must be >= {lo}, got {shown}")));
    }
    if v.gt(hi)? {
        return Err(invalid(py, format!("{name} must be <= {hi}, got {shown}")));
    }
    v.extract::<i64>()
        .map_err(|_| wrong(py, name, Want::Integer, v))
}

/// A non-negative integer as a count, at most `max`.
pub(crate) fn count(
    py: Python<'_>,
    name: &str,
    v: &Bound<'_, PyAny>,
    max: usize,
) -> PyResult<usize> {
    let max = i64::try_from(max).unwrap_or(i64::MAX);
    Ok(integer_in(py, name, v, (0, max))? as usize)
}

/// `True` or `False` (Python's or numpy's bool).
pub(crate) fn flag(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    if !is_bool(v) {
        return Err(wrong(py, name, Want::Flag, v));
    }
    v.is_truthy()
}

/// A string.
pub(crate) fn text(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    v.cast::<pyo3::types::PyString>()
        .map(|s| s.to_string())
        .map_err(|_| wrong(py, name, Want::Text, v))
}

/// A number or an integer given once or once per segment, read strictly;
/// whether it was given once.
pub(crate) fn per_segment<T: Copy>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    n: usize,
    name: &str,
    one: impl Fn(Python<'_>, &str, &Bound<'_, PyAny>) -> PyResult<T>,
) -> PyResult<(Vec<T>, bool)> {
    let is_scalar = obj.is_instance_of::<pyo3::types::PyString>()
        || !(obj.is_instance_of::<PyList>()
            || obj.is_instance_of::<PyTuple>()
            || obj.hasattr("__len__").unwrap_or(false));
    if is_scalar {
        return Ok((vec![one(py, name, obj)?; n], true));
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .and_then(|it| it.collect::<PyResult<Vec<_>>>())
        .map_err(|_| {
            invalid(
                py,
                format!("{name} must be a number or a sequence of {n} numbers (one per segment), got {obj}"),
            )
        })?;
    if items.len() != n {
        return Err(raise(
            py,
            Class::Shape,
            format!(
                "{name}: expected {n} values (one per segment), got {}",
                items.len()
            ),
        ));
    }
    let values = items
        .iter()
        .enumerate()
        .map(|(i, v)| one(py, &format!("{name}[{i}]"), v))
        .collect::<PyResult<Vec<T>>>()?;
    Ok((values, false))
}
