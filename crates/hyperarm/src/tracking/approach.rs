//! The approach from a start state to the first node: the loop with the
//! approach's gains, step and solver until the tolerances are met or it
//! stalls, and the restarts from other poses when it does.

use super::budget::Budget;
use super::result::Approach;
use super::tracker::Tracker;
use crate::error::Result;
use crate::paths::Node;

/// Steps over which the approach must lower its error by 1 % or stop.
const STALL_WINDOW: usize = 200;

impl Tracker {
    /// The approach from `x` to `target`: steps until the model errors are
    /// within half the tolerances, the loop stalls (the larger of the two
    /// errors, relative to its tolerance, fell by less than 1 % over 200
    /// steps), or `approach.max_iterations`. Returns the steps taken and
    /// whether it met the tolerances; `x` holds the state reached.
    ///
    /// # Errors
    /// [`crate::Error::ShapeMismatch`] or [`crate::Error::NonFinite`] for a
    /// bad state; [`crate::Error::Interrupted`] when the tracker's
    /// [`Tracker::stop_flag`] was raised meanwhile.
    pub fn approach(&mut self, x: &mut [f64], target: &Node) -> Result<(usize, bool)> {
        self.check_state(x)?;
        let stop = self.stop.flag();
        let mut budget = Budget::new(None, &stop);
        let r = self.approach_within(x, target, &mut budget);
        match budget.expired {
            Some(_) => Err(budget.error(0, 1)),
            None => Ok(r),
        }
    }

    /// [`Tracker::approach`], then, while it fails and `target` is within
    /// the arm's reach, again from the straight arm (when the start was
    /// another pose within the limits) and from seeded poses within eq. 28
    /// ([`crate::tracking::ApproachOptions::restarts`] in all). `x` holds the
    /// first converged state, else the one closest to the target.
    ///
    /// # Errors
    /// As [`Tracker::approach`].
    pub fn approach_with_restarts(&mut self, x: &mut [f64], target: &Node) -> Result<Approach> {
        self.check_state(x)?;
        let stop = self.stop.flag();
        let mut budget = Budget::new(None, &stop);
        let r = self.restarts_within(x, target, &mut budget);
        match budget.expired {
            Some(_) => Err(budget.error(0, 1)),
            None => Ok(r),
        }
    }

    /// The approach loop; stops early (not converged) once `budget` is out.
    pub(crate) fn approach_within(
        &mut self,
        x: &mut [f64],
        target: &Node,
        budget: &mut Budget,
    ) -> (usize, bool) {
        let phase = self.options.approach_phase();
        let (tp, td) = (self.options.tol_pos, self.options.tol_dir);
        let mut window_start = f64::INFINITY;
        for k in 0..self.options.approach.max_iterations {
            if budget.step() {
                return (k, false);
            }
            let e = self.evaluate_errors(x, target);
            if e.pos_err <= 0.5 * tp && e.dir_err <= 0.5 * td {
                return (k, true);
            }
            let m = (e.pos_err / tp).max(e.dir_err / td);
            if k % STALL_WINDOW == 0 {
                if k > 0 && (m.is_nan() || m >= 0.99 * window_start) {
                    return (k, false);
                }
                window_start = m;
            }
            self.update(x, target, &phase);
            if x.iter().any(|v| !v.is_finite()) {
                return (k + 1, false);
            }
        }
        let e = self.evaluate_errors(x, target);
        let n = self.options.approach.max_iterations;
        (n, e.pos_err <= 0.5 * tp && e.dir_err <= 0.5 * td)
    }

    /// [`Tracker::approach_with_restarts`] within `budget`.
    pub(crate) fn restarts_within(
        &mut self,
        x: &mut [f64],
        target: &Node,
        budget: &mut Budget,
    ) -> Approach {
        let (tp, td) = (self.options.tol_pos, self.options.tol_dir);
        let start = x.to_vec();
        let mut best = x.to_vec();
        let mut best_m = f64::INFINITY;
        let mut total = 0;
        let in_reach = (target.position - self.arm.base().translation).norm() <= self.arm.reach();
        let attempts = if in_reach {
            self.options.approach.restarts + 1
        } else {
            1
        };
        let mut seeds = RestartPoses::new(self);
        for attempt in 0..attempts {
            if attempt == 0 {
                x.copy_from_slice(&start);
            } else {
                seeds.next_into(self, attempt);
                self.state_into(&self.theta, x);
            }
            let (n, converged) = self.approach_within(x, target, budget);
            total += n;
            let finite = x.iter().all(|v| v.is_finite());
            if converged && finite {
                return Approach {
                    iterations: total,
                    converged: true,
                    restarts: attempt,
                };
            }
            if budget.expired.is_some() {
                return Approach {
                    iterations: total,
                    converged: false,
                    restarts: attempt,
                };
            }
            if finite {
                let e = self.evaluate_errors(x, target);
                let m = (e.pos_err / tp).max(e.dir_err / td);
                if m < best_m {
                    best_m = m;
                    best.copy_from_slice(x);
                }
            }
        }
        x.copy_from_slice(if best_m.is_finite() { &best } else { &start });
        Approach {
            iterations: total,
            converged: false,
            restarts: attempts - 1,
        }
    }
}

/// The poses the approach restarts from: the straight arm first (when the
/// start was another pose and the straight arm is within the limits), then
/// SplitMix64 draws uniform in the box of eq. 28.
struct RestartPoses {
    straight_first: bool,
    rng: u64,
}

impl RestartPoses {
    fn new(t: &Tracker) -> Self {
        let straight_first = t
            .options
            .start
            .as_ref()
            .is_some_and(|s| s.iter().flatten().any(|v| *v != 0.0))
            && t.arm
                .segments()
                .iter()
                .all(|s| s.limits.contains([0.0, 0.0]));
        RestartPoses {
            straight_first,
            rng: 0x0005_EED0_FA11_u64,
        }
    }

    /// The pose of restart `attempt` (1-based) into `t.theta`.
    fn next_into(&mut self, t: &mut Tracker, attempt: usize) {
        for (th, s) in t.theta.iter_mut().zip(t.arm.segments()) {
            for (k, v) in th.iter_mut().enumerate() {
                *v = if attempt == 1 && self.straight_first {
                    0.0
                } else {
                    let u = splitmix(&mut self.rng);
                    s.limits.lower[k] + (s.limits.upper[k] - s.limits.lower[k]) * u
                };
            }
        }
    }
}

/// SplitMix64, uniform in [0, 1).
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}
