//! numpy arrays in and out: any array-like read as float64 in C order with
//! its shape checked and every entry finite, one configuration read without
//! allocating, results written straight into new numpy arrays. A request
//! for more memory than the machine has is a `MemoryError`, never an abort.

use crate::errors::{memory, raise, Class};
use crate::interrupt::interruptible;
use hyperarm::Frame;
use numpy::npyffi::{get_type_object, NpyTypes, PY_ARRAY_API};
use numpy::{Element, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::mem::MaybeUninit;
use std::sync::atomic::AtomicBool;
use std::sync::OnceLock;

/// A float64 array read from any array-like, in C order.
pub(crate) struct Input {
    /// The entries, C order.
    pub(crate) data: Vec<f64>,
    /// The shape.
    pub(crate) shape: Vec<usize>,
}

impl Input {
    /// The shape as Python writes it: `(3,)`, `(2, 5)`.
    pub(crate) fn describe(&self) -> String {
        shape_text(&self.shape)
    }
}

/// A shape as Python writes it: `(3,)`, `(2, 5)`.
pub(crate) fn shape_text(shape: &[usize]) -> String {
    format!("{shape:?}")
        .replace('[', "(")
        .replace(']', if shape.len() == 1 { ",)" } else { ")" })
}

/// The most values [`read_one`] copies into its buffer.
pub(crate) const ONE_MAX: usize = 64;

/// The machine's memory (bytes), if it can be read (Linux).
fn physical_memory() -> Option<usize> {
    static MEMORY: OnceLock<Option<usize>> = OnceLock::new();
    *MEMORY.get_or_init(|| {
        let info = std::fs::read_to_string("/proc/meminfo").ok()?;
        let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kb: usize = line.split_whitespace().nth(1)?.parse().ok()?;
        kb.checked_mul(1024)
    })
}

/// Checks that `values` float64 values fit in memory: `MemoryError` naming
/// `what` otherwise.
pub(crate) fn check_memory(what: &str, values: usize) -> PyResult<()> {
    let bytes = values.saturating_mul(std::mem::size_of::<f64>());
    match physical_memory() {
        Some(total) if bytes > total => Err(memory(what, bytes)),
        _ => Ok(()),
    }
}

/// A vector of capacity `n`, or `MemoryError` naming `what`.
pub(crate) fn vec_with_capacity(what: &str, n: usize) -> PyResult<Vec<f64>> {
    check_memory(what, n)?;
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| memory(what, n.saturating_mul(8)))?;
    Ok(v)
}

/// The fast path of [`read`] for the commonest call, one configuration: a
/// C-contiguous float64 array of exactly the shape `core`, at most
/// [`ONE_MAX`] values, all finite, copied into `buf` (on the caller's stack)
/// without allocating. `None` for anything else, which then goes through
/// [`read`] and its checks.
pub(crate) fn read_one<'b>(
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
/// memory layout (Fortran order, strided, broadcast, read-only) and nested
/// sequences; rejects other dtypes (bools included) with `DTypeError`
/// naming `name`; a copy larger than the memory is a `MemoryError`.
pub(crate) fn read(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Input> {
    if let Ok(arr) = obj.cast::<PyArrayDyn<f64>>() {
        return copy_array(name, arr);
    }
    let np = py.import("numpy")?;
    let arr = match obj.getattr("dtype") {
        Ok(dtype) => {
            let kind: String = dtype.getattr("kind")?.extract()?;
            if !matches!(kind.as_str(), "f" | "i" | "u") {
                let dname: String = dtype.getattr("name")?.extract()?;
                return Err(raise(
                    py,
                    Class::DType,
                    format!("{name}: expected a real (float64) array, got dtype {dname}"),
                ));
            }
            np.call_method1("asarray", (obj, np.getattr("float64")?))?
        }
        Err(_) => {
            let a = np.call_method1("asarray", (obj,)).map_err(|e| {
                raise(
                    py,
                    Class::DType,
                    format!("{name}: expected an array of numbers, could not convert it ({e})"),
                )
            })?;
            let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
            if !matches!(kind.as_str(), "f" | "i" | "u") {
                let what = if kind == "b" {
                    "numbers, got True/False values".to_string()
                } else {
                    format!("an array of numbers, got {}", obj.repr()?)
                };
                return Err(raise(py, Class::DType, format!("{name}: expected {what}")));
            }
            np.call_method1("asarray", (a, np.getattr("float64")?))?
        }
    };
    let arr = arr.cast::<PyArrayDyn<f64>>().map_err(|_| {
        raise(
            py,
            Class::DType,
            format!("{name}: expected an array of numbers"),
        )
    })?;
    copy_array(name, arr)
}

/// The entries of a float64 array in C order, whatever its strides.
fn copy_array(name: &str, arr: &Bound<'_, PyArrayDyn<f64>>) -> PyResult<Input> {
    let shape = arr.shape().to_vec();
    let mut data = vec_with_capacity(name, arr.len())?;
    if arr.is_c_contiguous() {
        #[allow(unsafe_code)]
        // SAFETY: the GIL is held and no Python code runs during the copy.
        if let Ok(s) = unsafe { arr.as_slice() } {
            data.extend_from_slice(s);
            return Ok(Input { data, shape });
        }
    }
    let ro = arr.readonly();
    data.extend(ro.as_array().iter().copied());
    Ok(Input { data, shape })
}

/// Splits `input` into a batch of items of shape `core`: returns the batch
/// shape (empty for a single item). Raises `ShapeError` naming `name`, and
/// `NonFiniteError` naming the first entry that is not finite.
pub(crate) fn batch_shape(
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
pub(crate) fn batch_shape_only(
    py: Python<'_>,
    input: &Input,
    name: &str,
    core: &[usize],
    what: &str,
) -> PyResult<Vec<usize>> {
    let nd = input.shape.len();
    let ok = nd >= core.len() && nd <= core.len() + 1 && input.shape[nd - core.len()..] == *core;
    if !ok {
        let batch = format!("{core:?}").replace('[', "(k, ").replace(']', ")");
        return Err(raise(
            py,
            Class::Shape,
            format!(
                "{name}: expected shape {} or {batch} ({what}), got {}",
                shape_text(core),
                input.describe()
            ),
        ));
    }
    Ok(input.shape[..nd - core.len()].to_vec())
}

/// True when every value is finite: a branch-free count (vectorised).
#[inline]
pub(crate) fn all_finite(values: &[f64]) -> bool {
    values.iter().filter(|v| !v.is_finite()).count() == 0
}

/// Raises `NonFiniteError` naming the first entry of `input` that is not
/// finite, with its index in the array.
pub(crate) fn check_finite_input(py: Python<'_>, input: &Input, name: &str) -> PyResult<()> {
    if all_finite(&input.data) {
        return Ok(());
    }
    if let Some(i) = input.data.iter().position(|v| !v.is_finite()) {
        return Err(raise(
            py,
            Class::NonFinite,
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

/// One configuration of shape `core` from `obj` (any array-like; checked
/// shape and finiteness; a batch is a `ShapeError`).
pub(crate) fn read_single(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    core: &[usize],
    what: &str,
) -> PyResult<Vec<f64>> {
    let input = read(py, obj, name)?;
    let batch = batch_shape(py, &input, name, core, what)?;
    if !batch.is_empty() {
        return Err(raise(
            py,
            Class::Shape,
            format!(
                "{name}: expected shape {} (one configuration), got {}",
                shape_text(core),
                input.describe()
            ),
        ));
    }
    Ok(input.data)
}

/// [`read_single`] of one configuration of shape `core`, copied into `buf`
/// without allocating when it takes [`read_one`]'s fast path, else read
/// into `owned`; the values, to update in place if need be.
pub(crate) fn read_single_into<'b>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    (name, core, what): (&str, &[usize], &str),
    buf: &'b mut [f64; ONE_MAX],
    owned: &'b mut Vec<f64>,
) -> PyResult<&'b mut [f64]> {
    if read_one(obj, core, buf).is_some() {
        return Ok(&mut buf[..core.iter().product::<usize>()]);
    }
    *owned = read_single(py, obj, name, core, what)?;
    Ok(owned)
}

/// A flat slice of pairs as pairs, without copying.
pub(crate) fn as_pairs(flat: &[f64]) -> &[[f64; 2]] {
    flat.as_chunks::<2>().0
}

/// A flat slice of pairs as a vector of pairs.
pub(crate) fn pairs(flat: &[f64]) -> Vec<[f64; 2]> {
    as_pairs(flat).to_vec()
}

/// A (3,) vector named `name`.
pub(crate) fn vec3(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<hyperarm::nalgebra::Vector3<f64>> {
    let v = read_single(py, obj, name, &[3], "a 3-vector, m")?;
    Ok(hyperarm::nalgebra::Vector3::new(v[0], v[1], v[2]))
}

/// Where the filling of a new array runs.
#[derive(Clone, Copy)]
pub(crate) enum Run<'s> {
    /// On this thread, the GIL held.
    Here,
    /// On this thread, the GIL released.
    Detached,
    /// On a worker thread, the GIL released, stopped through the flag by a
    /// Python signal ([`interruptible`]).
    Interruptible(&'s AtomicBool),
}

/// A new C-contiguous float64 numpy array of `shape` whose entries `fill`
/// writes as `run` says, before Python can see it. The array comes from
/// numpy's allocator uninitialised: no zero-fill first, no copy after; a
/// failed allocation is numpy's `MemoryError`.
///
/// # Safety
/// `fill` must write every entry of the slice it is given.
#[allow(unsafe_code)]
pub(crate) unsafe fn new_array_with<'py>(
    py: Python<'py>,
    shape: &[usize],
    run: Run<'_>,
    fill: impl FnOnce(&mut [MaybeUninit<f64>]) + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let len = shape
        .iter()
        .try_fold(1usize, |a, &b| a.checked_mul(b))
        .unwrap_or(usize::MAX);
    check_memory("the result", len)?;
    let mut dims: Vec<numpy::npyffi::npy_intp> = shape.iter().map(|&d| d as _).collect();
    // SAFETY: the arguments describe a new C-contiguous float64 array that
    // numpy allocates (no data pointer, no strides, no base object); a null
    // result is numpy's error, fetched by from_owned_ptr_or_err.
    let arr = unsafe {
        let ptr = PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            get_type_object(py, NpyTypes::PyArray_Type),
            f64::get_dtype(py).into_dtype_ptr(),
            dims.len() as std::os::raw::c_int,
            dims.as_mut_ptr(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            0,
            std::ptr::null_mut(),
        );
        Bound::from_owned_ptr_or_err(py, ptr)?.cast_into_unchecked::<PyArrayDyn<f64>>()
    };
    if len > 0 {
        // SAFETY: `arr.data()` points to `len` C-contiguous f64 (nothing to
        // drop, MaybeUninit<f64> has f64's layout) that nothing else refers
        // to until the array is returned, after `fill` (the caller's
        // promise) has written them all.
        let out =
            unsafe { std::slice::from_raw_parts_mut(arr.data().cast::<MaybeUninit<f64>>(), len) };
        match run {
            Run::Here => fill(out),
            Run::Detached => py.detach(|| fill(out)),
            Run::Interruptible(stop) => interruptible(py, stop, || fill(out))?,
        }
    }
    Ok(arr.into_any())
}

/// A new zero-filled C-contiguous float64 numpy array of `shape`, then
/// written by `fill` (with the GIL released when `detach`).
pub(crate) fn new_array<'py>(
    py: Python<'py>,
    shape: &[usize],
    detach: bool,
    fill: impl FnOnce(&mut [f64]) + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let run = if detach { Run::Detached } else { Run::Here };
    #[allow(unsafe_code)]
    // SAFETY: every entry is written with zero before `fill` sees it, so the
    // cast to initialised f64 is sound.
    unsafe {
        new_array_with(py, shape, run, |o| {
            for v in o.iter_mut() {
                v.write(0.0);
            }
            fill(&mut *(o as *mut [MaybeUninit<f64>] as *mut [f64]));
        })
    }
}

/// New zero-filled C-contiguous float64 numpy arrays of `shapes`, then
/// written together by `fill` with the GIL released, before Python can
/// see them: for results made in one pass over several columns. numpy
/// zero-fills large arrays by `calloc` (pages the kernel zeroes when they
/// are first written), so each entry is written once.
pub(crate) fn new_arrays<'py, const K: usize>(
    py: Python<'py>,
    shapes: [&[usize]; K],
    fill: impl FnOnce([&mut [f64]; K]) -> hyperarm::Result<()> + Send,
) -> PyResult<[Bound<'py, PyAny>; K]> {
    for s in &shapes {
        check_memory("the result", s.iter().product())?;
    }
    let arrays = shapes.map(|s| PyArrayDyn::<f64>::zeros(py, s, false));
    let internal = |what: &str| {
        raise(
            py,
            Class::Internal,
            format!("internal error in hyperarm: {what}; please report this as a bug"),
        )
    };
    {
        let mut views = Vec::with_capacity(K);
        for a in &arrays {
            views.push(
                a.try_readwrite()
                    .map_err(|_| internal("a new array is borrowed"))?,
            );
        }
        let mut slices = Vec::with_capacity(K);
        for v in &mut views {
            slices.push(
                v.as_slice_mut()
                    .map_err(|_| internal("a new array is not contiguous"))?,
            );
        }
        let slices: [&mut [f64]; K] = slices
            .try_into()
            .map_err(|_| internal("the arrays are miscounted"))?;
        crate::errors::IntoPyResult::py_err(py.detach(|| fill(slices)), py)?;
    }
    Ok(arrays.map(Bound::into_any))
}

/// A new numpy array of `shape` from C-order `data` (a copy).
pub(crate) fn output<'py>(
    py: Python<'py>,
    data: &[f64],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    if shape.iter().product::<usize>() != data.len() {
        return Err(raise(
            py,
            Class::Internal,
            format!(
                "internal error in hyperarm: {} values for the shape {shape:?}; please report this as a bug",
                data.len()
            ),
        ));
    }
    new_array(py, shape, false, |o| o.copy_from_slice(data))
}

/// Writes a frame as 16 row-major entries.
#[inline]
pub(crate) fn write_frame(out: &mut [f64], f: &Frame) {
    for (chunk, row) in out.chunks_exact_mut(4).zip(f.to_rows()) {
        chunk.copy_from_slice(&row);
    }
}

/// Writes 2N Jacobian columns as a row-major (6, 2N) block.
#[inline]
pub(crate) fn write_jacobian(out: &mut [f64], cols: &[[f64; 6]]) {
    let m = cols.len();
    for (c, col) in cols.iter().enumerate() {
        for r in 0..6 {
            out[r * m + c] = col[r];
        }
    }
}

/// Frames as a (k, 4, 4) array.
pub(crate) fn frames_out<'py>(py: Python<'py>, frames: &[Frame]) -> PyResult<Bound<'py, PyAny>> {
    new_array(py, &[frames.len(), 4, 4], false, |o| {
        for (o, f) in o.chunks_exact_mut(16).zip(frames) {
            write_frame(o, f);
        }
    })
}

/// One frame as a (4, 4) array.
pub(crate) fn frame_out<'py>(py: Python<'py>, f: &Frame) -> PyResult<Bound<'py, PyAny>> {
    new_array(py, &[4, 4], false, |o| write_frame(o, f))
}

/// Reads a (4, 4) homogeneous transform.
pub(crate) fn read_frame(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Frame> {
    let input = read(py, obj, name)?;
    if input.shape != [4, 4] {
        return Err(raise(
            py,
            Class::Shape,
            format!("{name}: expected shape (4, 4), got {}", input.describe()),
        ));
    }
    check_finite_input(py, &input, name)?;
    let d = &input.data;
    let rows: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| d[4 * i + j]));
    if rows[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(raise(
            py,
            Class::InvalidParameter,
            format!("{name} last row must be [0, 0, 0, 1], got {:?}", rows[3]),
        ));
    }
    Ok(Frame::from_rows(&rows))
}
