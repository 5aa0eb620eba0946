//! Conversions between numpy arrays and the core's slices, and the mapping of
//! core errors to the Python exception classes of `hyperarm.errors`.

use hyperarm::{Error, Frame};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyAnyMethods;
use std::mem::MaybeUninit;

/// Raises the `hyperarm.errors` class `class` with `message`.
pub fn raise(py: Python<'_>, class: &str, message: String) -> PyErr {
    match py
        .import("hyperarm.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|cls| cls.call1((message.clone(),)))
    {
        Ok(exc) => PyErr::from_value(exc),
        Err(_) => PyRuntimeError::new_err(message),
    }
}

/// The Python exception class of each core error variant (one to one).
pub fn error_class(e: &Error) -> &'static str {
    match e {
        Error::InvalidParameter { .. } => "InvalidParameterError",
        Error::NonFinite { .. } => "NonFiniteError",
        Error::ShapeMismatch { .. } => "ShapeError",
        Error::JointLimit { .. } => "JointLimitError",
        Error::TimeLimit { .. } => "TimeLimitError",
        _ => "HyperarmError",
    }
}

/// A core error as the matching Python exception.
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    raise(py, error_class(&e), e.to_string())
}

/// Extension: `core_result.py_err(py)?`.
pub trait IntoPyResult<T> {
    /// Maps a core error to its Python exception.
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, Error> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, e))
    }
}

/// Runs `f`, turning a Rust panic into `hyperarm.errors.InternalError`
/// (a bug: the message asks for a report) instead of letting it cross into Python.
pub fn guard<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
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
                "InternalError",
                format!("internal error in hyperarm: {what}; please report this as a bug"),
            ))
        }
    }
}

/// A float64 array read from any array-like, in C order.
pub struct Input {
    /// The entries, C order.
    pub data: Vec<f64>,
    /// The shape.
    pub shape: Vec<usize>,
}

impl Input {
    /// Number of leading (batch) dimensions when the trailing ones are `core`.
    pub fn describe(&self) -> String {
        format!("{:?}", self.shape)
            .replace('[', "(")
            .replace(']', if self.shape.len() == 1 { ",)" } else { ")" })
    }
}

/// The most values [`read_one`] copies into its buffer.
pub const ONE_MAX: usize = 64;

/// The fast path of [`read`] for the commonest call, one configuration: a
/// C-contiguous float64 array of exactly the shape `core`, at most
/// [`ONE_MAX`] values, all finite, copied into `buf` (on the caller's stack)
/// without allocating. `None` for anything else, which then goes through
/// [`read`] and its checks.
pub fn read_one<'b>(
    obj: &Bound<'_, PyAny>,
    core: &[usize],
    buf: &'b mut [f64; ONE_MAX],
) -> Option<&'b [f64]> {
    let arr = obj.cast::<PyArrayDyn<f64>>().ok()?;
    if arr.shape() != core || !arr.is_c_contiguous() || arr.len() > ONE_MAX {
        return None;
    }
    #[allow(unsafe_code)]
    // SAFETY: the GIL is held and no Python code runs while the slice is
    // copied, so nothing can resize or write the array meanwhile.
    let values = unsafe { arr.as_slice() }.ok()?;
    let one = &mut buf[..values.len()];
    one.copy_from_slice(values);
    all_finite(one).then_some(one)
}

/// Reads `obj` as a float64 array. Accepts float and integer arrays of any
/// memory layout (Fortran order, strided, read-only) and nested sequences;
/// rejects other dtypes with `DTypeError` naming `name`.
pub fn read(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Input> {
    if let Ok(arr) = obj.cast::<PyArrayDyn<f64>>() {
        // C-contiguous: one copy, without the borrow tracking of readonly()
        if arr.is_c_contiguous() {
            if let Ok(data) = arr.to_vec() {
                return Ok(Input {
                    data,
                    shape: arr.shape().to_vec(),
                });
            }
        }
        let ro = arr.readonly();
        let view = ro.as_array();
        let shape = view.shape().to_vec();
        let data = match view.as_slice() {
            Some(s) => s.to_vec(),
            None => view.iter().copied().collect(),
        };
        return Ok(Input { data, shape });
    }
    let np = py.import("numpy")?;
    // dtype check for arrays of other types
    if let Ok(dtype) = obj.getattr("dtype") {
        let kind: String = dtype.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "f" | "i" | "u") {
            let dname: String = dtype.getattr("name")?.extract()?;
            return Err(raise(
                py,
                "DTypeError",
                format!("{name}: expected a real (float64) array, got dtype {dname}"),
            ));
        }
    }
    let converted = np
        .call_method1("asarray", (obj, np.getattr("float64")?))
        .map_err(|e| {
            raise(
                py,
                "DTypeError",
                format!("{name}: expected an array of numbers, could not convert it ({e})"),
            )
        })?;
    let arr = converted.cast::<PyArrayDyn<f64>>().map_err(|_| {
        raise(
            py,
            "DTypeError",
            format!("{name}: expected an array of numbers"),
        )
    })?;
    let ro = arr.readonly();
    let view = ro.as_array();
    Ok(Input {
        shape: view.shape().to_vec(),
        data: view.iter().copied().collect(),
    })
}

/// Splits `input` into a batch of items of shape `core`: returns the batch
/// shape (empty for a single item). Raises `ShapeError` naming `name`, and
/// `NonFiniteError` naming the first entry that is not finite.
pub fn batch_shape(
    py: Python<'_>,
    input: &Input,
    name: &str,
    core: &[usize],
    what: &str,
) -> PyResult<Vec<usize>> {
    let batch = batch_shape_only(py, input, name, core, what)?;
    check_finite_input(py, input, name)?;
    Ok(batch)
}

/// [`batch_shape`] without the finiteness check, for callers that check
/// blocks of the batch where they compute (then [`check_finite_input`]).
pub fn batch_shape_only(
    py: Python<'_>,
    input: &Input,
    name: &str,
    core: &[usize],
    what: &str,
) -> PyResult<Vec<usize>> {
    let nd = input.shape.len();
    let ok = nd >= core.len() && nd <= core.len() + 1 && input.shape[nd - core.len()..] == *core;
    if !ok {
        let want = format!("{core:?}")
            .replace('[', "(")
            .replace(']', if core.len() == 1 { ",)" } else { ")" });
        let batch = format!("{core:?}").replace('[', "(k, ").replace(']', ")");
        return Err(raise(
            py,
            "ShapeError",
            format!(
                "{name}: expected shape {want} or {batch} ({what}), got {}",
                input.describe()
            ),
        ));
    }
    Ok(input.shape[..nd - core.len()].to_vec())
}

/// True when every value is finite: a branch-free count (vectorised).
#[inline]
pub fn all_finite(values: &[f64]) -> bool {
    values.iter().filter(|v| !v.is_finite()).count() == 0
}

/// Raises `NonFiniteError` naming the first entry of `input` that is not
/// finite, with its index in the array.
pub fn check_finite_input(py: Python<'_>, input: &Input, name: &str) -> PyResult<()> {
    if all_finite(&input.data) {
        return Ok(());
    }
    if let Some(i) = input.data.iter().position(|v| !v.is_finite()) {
        return Err(raise(
            py,
            "NonFiniteError",
            format!(
                "{name}[{}] must be finite, got {}",
                flat_index(&input.shape, i),
                input.data[i]
            ),
        ));
    }
    Ok(())
}

fn flat_index(shape: &[usize], mut i: usize) -> String {
    let mut idx = vec![0; shape.len()];
    for (d, &s) in shape.iter().enumerate().rev() {
        if s > 0 {
            idx[d] = i % s;
            i /= s;
        }
    }
    idx.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join("][")
}

/// A new numpy array of `shape` from C-order `data`.
pub fn output<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    shape: Vec<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let internal = |what: String| {
        raise(
            py,
            "InternalError",
            format!("internal error in hyperarm: {what}; please report this as a bug"),
        )
    };
    if shape.iter().product::<usize>() != data.len() {
        let what = format!("{} values for the shape {shape:?}", data.len());
        return Err(internal(what));
    }
    if data.len() <= SMALL_OUTPUT {
        // one numpy allocation and a copy, instead of a numpy array over a
        // Python-owned container of the Rust vector
        #[allow(unsafe_code)]
        // SAFETY: the copy writes every entry (the lengths are equal)
        return Ok(unsafe {
            new_array_with(py, &shape, false, |o| {
                for (o, &v) in o.iter_mut().zip(&data) {
                    o.write(v);
                }
            })
        });
    }
    let arr = ArrayD::from_shape_vec(IxDyn(&shape), data).map_err(|e| internal(e.to_string()))?;
    Ok(arr.into_pyarray(py).into_any())
}

/// A new C-contiguous float64 numpy array of `shape` whose entries `fill`
/// writes, with the GIL released when `detach`, before Python can see it.
/// The array comes from numpy's allocator uninitialised: no zero-fill first
/// (a 25.6 MB memset for 200,000 frames), no copy after, and numpy's
/// huge-page hint for large arrays (first touching a 96 MB batch of
/// Jacobians in 4 KiB pages took longer than computing it).
///
/// # Safety
/// `fill` must write every entry of the slice it is given.
#[allow(unsafe_code)]
pub unsafe fn new_array_with<'py>(
    py: Python<'py>,
    shape: &[usize],
    detach: bool,
    fill: impl FnOnce(&mut [MaybeUninit<f64>]) + Send,
) -> Bound<'py, PyAny> {
    let len: usize = shape.iter().product();
    // SAFETY: `arr.data()` points to `len` C-contiguous f64 (nothing to
    // drop, MaybeUninit<f64> has f64's layout) that nothing else refers to
    // until the array is returned, after `fill` (the caller's promise) has
    // written them all.
    unsafe {
        let arr = PyArrayDyn::<f64>::new(py, IxDyn(shape), false);
        if len > 0 {
            let out = std::slice::from_raw_parts_mut(arr.data().cast::<MaybeUninit<f64>>(), len);
            if detach {
                py.detach(|| fill(out));
            } else {
                fill(out);
            }
        }
        arr.into_any()
    }
}

/// A new zero-filled C-contiguous float64 numpy array of `shape`, then
/// written by `fill` (with the GIL released when `detach`).
pub fn new_array<'py>(
    py: Python<'py>,
    shape: &[usize],
    detach: bool,
    fill: impl FnOnce(&mut [f64]) + Send,
) -> Bound<'py, PyAny> {
    #[allow(unsafe_code)]
    // SAFETY: every entry is written with zero before `fill` sees it, so the
    // cast to initialised f64 is sound.
    unsafe {
        new_array_with(py, shape, detach, |o| {
            for v in o.iter_mut() {
                v.write(0.0);
            }
            fill(&mut *(o as *mut [MaybeUninit<f64>] as *mut [f64]));
        })
    }
}

/// Outputs up to this many entries are copied into a fresh numpy array.
const SMALL_OUTPUT: usize = 4096;

/// Writes a frame as 16 row-major entries.
#[inline]
pub fn write_frame(out: &mut [f64], f: &Frame) {
    for (chunk, row) in out.chunks_exact_mut(4).zip(f.to_rows()) {
        chunk.copy_from_slice(&row);
    }
}

/// Writes 2N Jacobian columns as a row-major (6, 2N) block.
#[inline]
pub fn write_jacobian(out: &mut [f64], cols: &[[f64; 6]]) {
    let m = cols.len();
    for (c, col) in cols.iter().enumerate() {
        for r in 0..6 {
            out[r * m + c] = col[r];
        }
    }
}

/// Reads a (4, 4) homogeneous transform.
pub fn read_frame(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Frame> {
    let input = read(py, obj, name)?;
    if input.shape != [4, 4] {
        return Err(raise(
            py,
            "ShapeError",
            format!("{name}: expected shape (4, 4), got {}", input.describe()),
        ));
    }
    let d = &input.data;
    let mut rows = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            rows[i][j] = d[4 * i + j];
        }
    }
    if rows[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(raise(
            py,
            "InvalidParameterError",
            format!("{name} last row must be [0, 0, 0, 1], got {:?}", rows[3]),
        ));
    }
    Ok(Frame::from_rows(&rows))
}
