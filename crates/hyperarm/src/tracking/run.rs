//! The run loop: the approach to node 0, then at every node the Euler steps
//! for `node_time` (or until the tolerance), then the node's full-chain
//! report; within the run's wall-clock budget.

use super::budget::Budget;
use super::options::SolverCoordinates;
use super::report::{NodeRun, Verifier};
use super::result::TrackResult;
use super::tracker::Tracker;
use crate::error::Result;
use crate::paths::{checked_nodes, Node};

/// The objectives act during the first `OBJECTIVE_FRACTION` of each node's
/// Euler steps in [`Tracker::track`]; the rest of the node's steps track the
/// task alone, so that the task error the null-space motion leaves decays
/// before the node is measured. The approach to node 0 runs without them.
pub const OBJECTIVE_FRACTION: f64 = 0.5;

impl Tracker {
    /// Tracks `nodes` (see [`super::track`]) within
    /// [`super::TrackOptions::time_limit`].
    ///
    /// # Errors
    /// The errors of [`checked_nodes`]; [`crate::Error::TimeLimit`] for a
    /// run over its budget; [`crate::Error::Interrupted`] when the
    /// tracker's [`Tracker::stop_flag`] was raised meanwhile.
    pub fn track(&mut self, nodes: &[Node]) -> Result<TrackResult> {
        let nodes = checked_nodes(nodes)?;
        let stop = self.stop.flag();
        let mut budget = Budget::new(self.options.time_limit, &stop);
        let r = self.run(&nodes, &mut budget);
        // the objectives are on after a run, whatever stopped it
        self.set_objectives_active(true);
        r
    }

    fn run(&mut self, nodes: &[Node], budget: &mut Budget) -> Result<TrackResult> {
        // a run depends on its inputs only, not on an earlier one's last step
        self.saturation.last_fixed = None;
        let opts = self.options.clone();
        let spec = self.redundancy().cloned();
        let arm = self.arm.clone();
        let mut x = self.initial_state();
        let mut verifier = Verifier::new(&arm, &opts, spec.as_ref(), self.theta_of(&x)?);
        self.set_motion_reference(&x)?;
        // the approach is the paper's (objectives off, obstacle constraints on)
        self.set_objectives_active(false);
        let approach = self.restarts_within(&mut x, &nodes[0], budget);
        if budget.check() {
            return Err(budget.error(0, nodes.len()));
        }
        let mut approach_note = (!approach.converged).then(|| {
            format!(
                "approach did not converge ({} steps, {} restarts)",
                approach.iterations, approach.restarts
            )
        });
        let mut last_good = x.clone();
        let mut total = approach.iterations;
        let (mut results, mut failures) = (Vec::with_capacity(nodes.len()), Vec::new());
        for (i, target) in nodes.iter().enumerate() {
            self.set_motion_reference(&x)?;
            self.take_hold_back();
            let iterations = self.node_steps(&mut x, target, budget);
            let Some(iterations) = iterations else {
                return Err(budget.error(i, nodes.len()));
            };
            total += iterations;
            let breakdown = x.iter().any(|v| !v.is_finite());
            if breakdown {
                x.copy_from_slice(&last_good);
            } else {
                last_good.copy_from_slice(&x);
            }
            let theta = self.theta_of(&x)?;
            let q = match opts.coordinates {
                SolverCoordinates::Joint => self.q_of(&x)?,
                SolverCoordinates::Equivalent => x.clone(),
            };
            let (result, failure) = verifier.check(NodeRun {
                index: i,
                target,
                theta,
                q,
                iterations,
                approach_failed: approach_note.take(),
                breakdown,
                hold: self.take_hold_back(),
            })?;
            results.push(result);
            failures.extend(failure);
            if i + 1 < nodes.len() && budget.check() {
                return Err(budget.error(i + 1, nodes.len()));
            }
        }
        Ok(TrackResult::new(
            results,
            failures,
            approach,
            opts.node_time,
            total,
        ))
    }

    /// The Euler steps of one node: `node_time / dt` of them, or fewer with
    /// `stop_at_tolerance`, the objectives on for the first
    /// [`OBJECTIVE_FRACTION`] of them. The steps taken, or `None` once
    /// `budget` is out.
    fn node_steps(&mut self, x: &mut [f64], target: &Node, budget: &mut Budget) -> Option<usize> {
        let phase = self.options.tracking_phase();
        let steps = self.options.steps_per_node();
        let objective_steps = (OBJECTIVE_FRACTION * steps as f64).ceil() as usize;
        let stop = self.options.stop_at_tolerance;
        let (tp, td) = (self.options.tol_pos, self.options.tol_dir);
        let mut iterations = 0;
        for k in 0..steps {
            if budget.step() {
                return None;
            }
            self.set_objectives_active(k < objective_steps);
            self.evaluate(x, target);
            if stop {
                let e = self.errors(target);
                if e.pos_err <= 0.5 * tp && e.dir_err <= 0.5 * td {
                    break;
                }
            }
            self.update(x, target, &phase);
            iterations += 1;
        }
        self.set_objectives_active(true);
        Some(iterations)
    }
}
