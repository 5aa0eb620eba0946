//! The wall-clock budget of a run ([`super::TrackOptions::time_limit`]).

use crate::error::Error;

/// [`super::Tracker::track`] reads the clock for [`super::TrackOptions::time_limit`] once
/// every this many Euler steps (and after every node): a clock read costs
/// about as much as a few arithmetic operations, a step thousands.
pub const TIME_CHECK_STEPS: usize = 64;

/// The wall-clock budget of one [`super::Tracker::track`] call: no allocation, the
/// clock read once every [`TIME_CHECK_STEPS`] steps.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Budget {
    start: std::time::Instant,
    /// The limit (s); `None`: never expires.
    limit: Option<f64>,
    /// Steps since the clock was last read.
    steps: usize,
    /// Set once the limit was found exceeded, with the time elapsed (s).
    pub(crate) expired: Option<f64>,
}

impl Budget {
    pub(crate) fn new(limit: Option<f64>) -> Self {
        Budget {
            start: std::time::Instant::now(),
            limit,
            steps: 0,
            expired: None,
        }
    }

    /// Reads the clock: whether the budget is exceeded (and remembers it).
    pub(crate) fn check(&mut self) -> bool {
        if self.expired.is_some() {
            return true;
        }
        let Some(limit) = self.limit else {
            return false;
        };
        let elapsed = self.start.elapsed().as_secs_f64();
        if elapsed > limit {
            self.expired = Some(elapsed);
        }
        self.expired.is_some()
    }

    /// Counts one Euler step; reads the clock on every
    /// [`TIME_CHECK_STEPS`]-th. Whether the budget is exceeded.
    #[inline]
    pub(crate) fn step(&mut self) -> bool {
        if self.limit.is_none() {
            return false;
        }
        self.steps += 1;
        if self.steps >= TIME_CHECK_STEPS {
            self.steps = 0;
            return self.check();
        }
        self.expired.is_some()
    }

    /// The error of an exceeded budget after `nodes_done` of `nodes` nodes.
    pub(crate) fn error(&self, nodes_done: usize, nodes: usize) -> Error {
        Error::TimeLimit {
            field: "time_limit".into(),
            limit: self.limit.unwrap_or(f64::INFINITY),
            elapsed: self
                .expired
                .unwrap_or_else(|| self.start.elapsed().as_secs_f64()),
            nodes_done,
            nodes,
        }
    }
}
