//! Long calls that Ctrl-C (or any Python signal handler that raises) stops:
//! the work runs on a scoped thread with the GIL released while the calling
//! thread checks Python's signals every [`POLL`]; on an exception it raises
//! the work's stop flag, waits for the work to return, and raises the
//! signal's exception.

use crate::errors::{raise, Class};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::time::Duration;

/// How often a long call checks Python's signals.
pub(crate) const POLL: Duration = Duration::from_millis(20);

/// Runs `work` with the GIL released, stoppable through `stop` by a Python
/// signal: its result, or the signal handler's exception once `work`, told
/// by `stop`, has returned.
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let mut interrupt: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = channel();
            s.spawn(move || {
                let _ = tx.send(work());
            });
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(v) => return Some(v),
                    Err(RecvTimeoutError::Disconnected) => return None,
                    Err(RecvTimeoutError::Timeout) => {
                        if interrupt.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                interrupt = Some(e);
                                stop.store(true, Ordering::Relaxed);
                            }
                        }
                    }
                }
            }
        })
    });
    if let Some(e) = interrupt {
        // the work saw the flag (and lowered it) or finished first
        stop.store(false, Ordering::Relaxed);
        return Err(e);
    }
    result.ok_or_else(|| {
        raise(
            py,
            Class::Internal,
            "internal error in hyperarm: a worker thread stopped; please report this as a bug",
        )
    })
}
