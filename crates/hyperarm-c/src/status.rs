//! Status codes, the thread-local message of the last error, and the guard
//! every entry point runs its body in: it turns errors into a status and a
//! message and catches panics, so that nothing unwinds into C.

use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What a call did. Every function of the library returns one; on anything
/// but `HYPERARM_STATUS_OK` the outputs are unspecified (a state updated in
/// place is left as it was unless the function says otherwise) and
/// `hyperarm_last_error_message` tells what went wrong.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmStatus {
    /// Success.
    Ok = 0,
    /// A required pointer was NULL.
    NullPointer = 1,
    /// A buffer's length is not the one the arm needs (the message says
    /// which buffer, the length expected and the length given).
    BufferLength = 2,
    /// A parameter or option breaks a rule (the message names it, gives
    /// its value and the rule).
    InvalidParameter = 3,
    /// An input holds NaN or an infinity.
    NonFinite = 4,
    /// A joint angle lies outside its limit.
    JointLimit = 5,
    /// A URDF document is not well-formed XML or not a hyperarm chain.
    Urdf = 6,
    /// A file could not be read.
    Io = 7,
    /// A long call was stopped before its work was done.
    Interrupted = 8,
    /// A wall-clock budget ran out.
    TimeLimit = 9,
    /// A bug: the library panicked. The handle the call used may be in any
    /// state: free it.
    Panic = 10,
}

/// An error on its way to C: the status and the message.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Failure {
    pub(crate) status: HyperarmStatus,
    pub(crate) message: String,
}

/// Result of the bodies of the entry points.
pub(crate) type CResult<T> = Result<T, Failure>;

impl Failure {
    pub(crate) fn new(status: HyperarmStatus, message: impl Into<String>) -> Self {
        Failure {
            status,
            message: message.into(),
        }
    }

    /// A NULL pointer passed as `name`.
    pub(crate) fn null(name: &str) -> Self {
        Failure::new(
            HyperarmStatus::NullPointer,
            format!("{name} must not be NULL"),
        )
    }

    /// A parameter `name` of value `value` that must be `rule`.
    pub(crate) fn invalid(name: &str, value: impl hyperarm::error::Shown, rule: &str) -> Self {
        hyperarm::Error::invalid(name, value, rule).into()
    }
}

impl From<hyperarm::Error> for Failure {
    fn from(e: hyperarm::Error) -> Self {
        use hyperarm::Error as E;
        let status = match &e {
            E::InvalidParameter { .. } => HyperarmStatus::InvalidParameter,
            E::NonFinite { .. } => HyperarmStatus::NonFinite,
            E::ShapeMismatch { .. } => HyperarmStatus::BufferLength,
            E::JointLimit { .. } => HyperarmStatus::JointLimit,
            E::Interrupted { .. } => HyperarmStatus::Interrupted,
            E::TimeLimit { .. } => HyperarmStatus::TimeLimit,
            _ => HyperarmStatus::InvalidParameter,
        };
        Failure::new(status, e.to_string())
    }
}

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_last_error(message: &str) {
    LAST_ERROR.with(|m| {
        let mut m = m.borrow_mut();
        m.clear();
        m.push_str(message);
    });
}

/// Runs `body`, catching a panic: `HYPERARM_STATUS_OK`, or the failure's
/// status with its message stored for [`hyperarm_last_error_message`].
pub(crate) fn guard(body: impl FnOnce() -> CResult<()>) -> HyperarmStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => HyperarmStatus::Ok,
        Ok(Err(f)) => {
            set_last_error(&f.message);
            f.status
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".to_string());
            set_last_error(&format!("internal error (panic): {what}"));
            HyperarmStatus::Panic
        }
    }
}

/// Copies the message of the last error of the calling thread into `buffer`
/// (`capacity` bytes, NUL-terminated, cut to fit) and returns its full
/// length in bytes without the NUL: a caller whose buffer was too small can
/// call again with a larger one. `buffer` may be NULL when `capacity` is 0
/// (to ask for the length). The message is UTF-8, one line, and stays until
/// the next failing call of the same thread; it is empty before any failure.
/// Thread-safe: every thread has its own message.
///
/// # Safety
/// `buffer` is NULL or points to `capacity` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_last_error_message(
    buffer: *mut c_char,
    capacity: usize,
) -> usize {
    catch_unwind(|| {
        LAST_ERROR.with(|m| {
            let m = m.borrow();
            let bytes = m.as_bytes();
            if !buffer.is_null() && capacity > 0 {
                let n = bytes.len().min(capacity - 1);
                // SAFETY: the caller gives `capacity` writable bytes at
                // `buffer`; n + 1 <= capacity.
                unsafe {
                    std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer.cast::<u8>(), n);
                    *buffer.add(n) = 0;
                }
            }
            bytes.len()
        })
    })
    .unwrap_or(0)
}

/// The name of a status as a static NUL-terminated string, e.g.
/// `"HYPERARM_STATUS_BUFFER_LENGTH"` (`"unknown status"` for a value that
/// is none of them). Never NULL; do not free it.
#[no_mangle]
pub extern "C" fn hyperarm_status_name(status: i32) -> *const c_char {
    let name: &'static [u8] = match status {
        0 => b"HYPERARM_STATUS_OK\0",
        1 => b"HYPERARM_STATUS_NULL_POINTER\0",
        2 => b"HYPERARM_STATUS_BUFFER_LENGTH\0",
        3 => b"HYPERARM_STATUS_INVALID_PARAMETER\0",
        4 => b"HYPERARM_STATUS_NON_FINITE\0",
        5 => b"HYPERARM_STATUS_JOINT_LIMIT\0",
        6 => b"HYPERARM_STATUS_URDF\0",
        7 => b"HYPERARM_STATUS_IO\0",
        8 => b"HYPERARM_STATUS_INTERRUPTED\0",
        9 => b"HYPERARM_STATUS_TIME_LIMIT\0",
        10 => b"HYPERARM_STATUS_PANIC\0",
        _ => b"unknown status\0",
    };
    name.as_ptr().cast()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message() -> String {
        // SAFETY: NULL with capacity 0, then a buffer of its length.
        let n = unsafe { hyperarm_last_error_message(std::ptr::null_mut(), 0) };
        let mut buf = vec![0 as c_char; n + 1];
        // SAFETY: as above.
        assert_eq!(
            unsafe { hyperarm_last_error_message(buf.as_mut_ptr(), buf.len()) },
            n
        );
        let bytes: Vec<u8> = buf[..n].iter().map(|&c| c as u8).collect();
        assert_eq!(buf[n], 0);
        String::from_utf8(bytes).unwrap_or_default()
    }

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let s = guard(|| panic!("boom {}", 7));
        assert_eq!(s, HyperarmStatus::Panic);
        assert_eq!(message(), "internal error (panic): boom 7");
    }

    #[test]
    fn errors_keep_their_message_and_a_short_buffer_is_cut() {
        let s = guard(|| Err(Failure::invalid("dt", 0, "finite and > 0 s")));
        assert_eq!(s, HyperarmStatus::InvalidParameter);
        assert_eq!(message(), "dt must be finite and > 0 s, got 0");
        let mut buf = [1 as c_char; 4];
        // SAFETY: a buffer of its length.
        let n = unsafe { hyperarm_last_error_message(buf.as_mut_ptr(), buf.len()) };
        assert_eq!(n, "dt must be finite and > 0 s, got 0".len());
        assert_eq!(buf.map(|c| c as u8), *b"dt \0");
        // a success leaves the message of the last failure
        assert_eq!(guard(|| Ok(())), HyperarmStatus::Ok);
        assert!(message().starts_with("dt must"));
    }

    #[test]
    fn every_status_has_its_name() {
        for (s, name) in [
            (HyperarmStatus::Ok, "HYPERARM_STATUS_OK"),
            (HyperarmStatus::Panic, "HYPERARM_STATUS_PANIC"),
            (HyperarmStatus::Urdf, "HYPERARM_STATUS_URDF"),
        ] {
            // SAFETY: a static NUL-terminated string.
            let c = unsafe { std::ffi::CStr::from_ptr(hyperarm_status_name(s as i32)) };
            assert_eq!(c.to_str().ok(), Some(name));
        }
    }
}
