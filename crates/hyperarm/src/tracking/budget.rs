//! The budget of a run: its wall clock ([`super::TrackOptions::time_limit`])
//! and a stop flag another thread can raise (an interrupt, Ctrl-C).

use crate::error::Error;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// A run reads its clock (for [`super::TrackOptions::time_limit`]) and its
/// stop flag once every this many Euler steps (and after every node): a read
/// costs about as much as a few arithmetic operations, a step thousands.
pub const TIME_CHECK_STEPS: usize = 64;

/// The budget of one long call: no allocation, the clock and the flag read
/// once every [`TIME_CHECK_STEPS`] steps.
#[derive(Debug)]
pub(crate) struct Budget<'a> {
    start: Instant,
    /// The limit (s); `None`: never expires.
    limit: Option<f64>,
    /// Raised by another thread to stop the call.
    stop: &'a AtomicBool,
    /// Steps since the clock was last read.
    steps: usize,
    /// Why the call stops, once it must.
    pub(crate) expired: Option<Expired>,
}

/// Why a budget ran out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Expired {
    /// The wall clock passed the limit, with the time elapsed (s).
    Time(f64),
    /// The stop flag was raised.
    Stopped,
}

impl<'a> Budget<'a> {
    /// A budget of `limit` seconds (none for `None`) and the flag `stop`.
    pub(crate) fn new(limit: Option<f64>, stop: &'a AtomicBool) -> Self {
        Budget {
            start: Instant::now(),
            limit,
            stop,
            steps: 0,
            expired: None,
        }
    }

    /// Reads the flag and the clock: whether the call must stop (and
    /// remembers why). A raised flag is lowered once seen.
    pub(crate) fn check(&mut self) -> bool {
        if self.expired.is_some() {
            return true;
        }
        if self.stop.swap(false, Ordering::Relaxed) {
            self.expired = Some(Expired::Stopped);
            return true;
        }
        let Some(limit) = self.limit else {
            return false;
        };
        let elapsed = self.start.elapsed().as_secs_f64();
        if elapsed > limit {
            self.expired = Some(Expired::Time(elapsed));
        }
        self.expired.is_some()
    }

    /// Counts one Euler step; reads the flag and the clock on every
    /// [`TIME_CHECK_STEPS`]-th. Whether the call must stop.
    #[inline]
    pub(crate) fn step(&mut self) -> bool {
        self.steps += 1;
        if self.steps >= TIME_CHECK_STEPS {
            self.steps = 0;
            return self.check();
        }
        self.expired.is_some()
    }

    /// The error of a call stopped after `nodes_done` of `nodes` nodes.
    pub(crate) fn error(&self, nodes_done: usize, nodes: usize) -> Error {
        match self.expired {
            Some(Expired::Stopped) => Error::Interrupted { nodes_done, nodes },
            time => Error::TimeLimit {
                field: "time_limit".into(),
                limit: self.limit.unwrap_or(f64::INFINITY),
                elapsed: match time {
                    Some(Expired::Time(t)) => t,
                    _ => self.start.elapsed().as_secs_f64(),
                },
                nodes_done,
                nodes,
            },
        }
    }
}
