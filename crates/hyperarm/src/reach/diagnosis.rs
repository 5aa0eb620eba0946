//! Why a target was not reached: beyond the arm's reach, within it but
//! outside the joint-limited workspace, or reachable in position but not
//! with the target's direction (or rotation).
//!
//! After the search failed: a position-only search (from the best
//! configuration of the failed search, then the seeds); if it reaches the
//! position, the direction is reachable nowhere the searches looked, and
//! the closest direction is sought along the positions that reach the
//! target: local solves with the orientation weighted ever less (the mean
//! segment length, then / 10, / 100, / 1000), each followed by a
//! position-only solve, from the position solution and from the failed
//! search's best. A workspace map, when given, tells a target it holds
//! (reachable: the budget ran out) from one it does not, and gives its
//! nearest reached voxel.

use super::local::{measure, Stop};
use super::result::IkFailure;
use super::search::Search;
use super::target::IkTarget;
use super::workspace::Workspace;
use crate::tracking::budget::Budget;

/// The orientation weights of the closest-direction stages, relative to
/// the mean segment length.
const DIRECTION_WEIGHTS: [f64; 4] = [1.0, 0.1, 0.01, 0.001];

/// The end of a diagnosis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Verdict {
    /// A stage found a solution after all (in `search.best`).
    Solved,
    /// Why not; `search.best` is the configuration to report.
    Failed(IkFailure),
}

/// A target farther from the base than the reach: one position-only
/// attempt for the configuration to report (`search.best`).
pub(crate) fn beyond_reach(
    s: &mut Search,
    target: &IkTarget,
    distance: f64,
    budget: &mut Budget,
) -> IkFailure {
    let pos = target.without_orientation();
    let task = s.task(&pos, 3, s.scale);
    s.attempts(&task, None, 1, budget);
    IkFailure::BeyondReach {
        distance,
        reach: s.arm.reach(),
    }
}

/// Why the search of `target`, whose best configuration is in
/// `search.best`, failed.
pub(crate) fn diagnose(
    s: &mut Search,
    target: &IkTarget,
    workspace: Option<&Workspace>,
    budget: &mut Budget,
) -> Verdict {
    let attempts = 1 + s.options.max_restarts;
    let pos = target.without_orientation();
    if target.rows() > 3 {
        let first = std::mem::take(&mut s.scratch[0]);
        let mut first = first;
        first.copy_from_slice(&s.best);
        let task = s.task(&pos, 3, s.scale);
        let (found, _) = s.attempts(&task, Some(&first), attempts, budget);
        s.scratch[0] = first;
        if found {
            return closest_direction(s, target, budget);
        }
    }
    let (e, frame) = measure(&s.arm, &pos, &s.best);
    let (mut pos_err, dir_err) = (e.pos, measure(&s.arm, target, &s.best).0.dir);
    let mut nearest: [f64; 3] = frame.translation.into();
    if let Some(w) = workspace {
        if w.contains(target.position()) {
            return Verdict::Failed(IkFailure::NotConverged {
                pos_err,
                dir_err,
                attempts,
            });
        }
        if let Some((c, d)) = w.nearest(target.position()) {
            if d < pos_err {
                (nearest, pos_err) = (c, d);
            }
        }
    }
    Verdict::Failed(IkFailure::OutsideWorkspace {
        distance: pos_err,
        nearest,
    })
}

/// The closest direction to the target's among the positions that reach
/// it (`search.best` holds one, `search.scratch[0]` the failed search's
/// best), by the stages of the module doc.
fn closest_direction(s: &mut Search, target: &IkTarget, budget: &mut Budget) -> Verdict {
    let pos = target.without_orientation();
    let rows = target.rows();
    let mut solution = std::mem::take(&mut s.scratch[1]);
    solution.copy_from_slice(&s.best);
    let mut best_angle = measure(&s.arm, target, &solution).0.dir;
    for start in 0..2 {
        let from = if start == 0 { &solution } else { &s.scratch[0] };
        s.local.start_from(from);
        for w in DIRECTION_WEIGHTS {
            let weighted = s.task(target, rows, s.scale * w);
            s.descend(&weighted, None, budget);
            let task = s.task(&pos, 3, s.scale);
            let (stop, _) = s.descend(&task, None, budget);
            if s.timed_out {
                break;
            }
            if stop != Stop::Converged || !s.verify(&task).within(s.tol(), 1.0) {
                continue;
            }
            let e = measure(&s.arm, target, &s.local.theta).0;
            if e.within(s.tol(), 1.0) {
                s.best.copy_from_slice(&s.local.theta);
                s.scratch[1] = solution;
                return Verdict::Solved;
            }
            if e.dir < best_angle {
                best_angle = e.dir;
                s.best.copy_from_slice(&s.local.theta);
            }
        }
    }
    s.scratch[1] = solution;
    Verdict::Failed(IkFailure::DirectionUnreachable {
        angle: best_angle,
        pose: rows == 6,
    })
}
