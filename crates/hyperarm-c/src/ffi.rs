//! Reading the caller's pointers: NULL, alignment and length checks, each
//! failure a message naming the argument, and the boxes behind the handles.

use crate::status::{CResult, Failure, HyperarmStatus};

/// A wrong buffer length: `name` holds `len` values, `expected` are needed.
pub(crate) fn length(name: &str, len: usize, expected: usize, what: &str) -> Failure {
    Failure::new(
        HyperarmStatus::BufferLength,
        format!("{name}: expected {expected} values ({what}), got {len}"),
    )
}

fn checked<T>(p: *const T, name: &str) -> CResult<()> {
    if p.is_null() {
        return Err(Failure::null(name));
    }
    if !p.is_aligned() {
        return Err(Failure::invalid(
            name,
            format!("{p:p}"),
            &format!("aligned to {} bytes", std::mem::align_of::<T>()),
        ));
    }
    Ok(())
}

/// The `len` values at `p`, which must be exactly `expected`.
///
/// # Safety
/// `p` is NULL or points to `len` readable values that nothing writes
/// during the call.
pub(crate) unsafe fn input<'a, T>(
    p: *const T,
    len: usize,
    name: &str,
    expected: usize,
    what: &str,
) -> CResult<&'a [T]> {
    checked(p, name)?;
    if len != expected {
        return Err(length(name, len, expected, what));
    }
    // SAFETY: non-NULL, aligned, `len` values (the caller's contract).
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// The `len` writable values at `p`, which must be exactly `expected`.
///
/// # Safety
/// `p` is NULL or points to `len` writable values that nothing else reads
/// or writes during the call.
pub(crate) unsafe fn output<'a, T>(
    p: *mut T,
    len: usize,
    name: &str,
    expected: usize,
    what: &str,
) -> CResult<&'a mut [T]> {
    checked(p, name)?;
    if len != expected {
        return Err(length(name, len, expected, what));
    }
    // SAFETY: non-NULL, aligned, `len` values (the caller's contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// The value at `p`.
///
/// # Safety
/// `p` is NULL or points to a valid value that nothing writes during the
/// call.
pub(crate) unsafe fn value<'a, T>(p: *const T, name: &str) -> CResult<&'a T> {
    checked(p, name)?;
    // SAFETY: non-NULL and aligned; valid by the caller's contract.
    Ok(unsafe { &*p })
}

/// The value at `p`, to write.
///
/// # Safety
/// `p` is NULL or points to a writable value that nothing else uses during
/// the call.
pub(crate) unsafe fn place<'a, T>(p: *mut T, name: &str) -> CResult<&'a mut T> {
    checked(p, name)?;
    // SAFETY: non-NULL and aligned; valid by the caller's contract.
    Ok(unsafe { &mut *p })
}

/// Writes `value` to `*out` when `out` is not NULL (an optional output).
///
/// # Safety
/// `out` is NULL or points to a writable `T`.
pub(crate) unsafe fn write_optional<T>(out: *mut T, value: T, name: &str) -> CResult<()> {
    if !out.is_null() {
        // SAFETY: as the function's contract.
        *unsafe { place(out, name) }? = value;
    }
    Ok(())
}

/// Moves `value` to the heap and stores the handle in `*out`.
///
/// # Safety
/// `out` is a writable pointer (checked for NULL).
pub(crate) unsafe fn give<T>(out: *mut *mut T, value: T, name: &str) -> CResult<()> {
    // SAFETY: as the function's contract.
    let slot = unsafe { place(out, name) }?;
    *slot = Box::into_raw(Box::new(value));
    Ok(())
}

/// Frees a handle made by [`give`]; NULL is a no-op.
///
/// # Safety
/// `p` is NULL or a handle from [`give`] of the same type, not freed yet.
pub(crate) unsafe fn take<T>(p: *mut T) {
    if !p.is_null() {
        // SAFETY: the handle came from Box::into_raw and is freed once.
        drop(unsafe { Box::from_raw(p) });
    }
}

/// A 4x4 homogeneous matrix, row by row, into 16 values.
pub(crate) fn write_frame(frame: &hyperarm::Frame, out: &mut [f64]) {
    for (o, v) in out.iter_mut().zip(frame.to_rows().as_flattened()) {
        *o = *v;
    }
}
