//! Trajectory tracking by resolved rates on the equivalent arm (paper
//! section IV, eqs. 13-19), verified on the real arm's full chain.
//!
//! Per Euler step (eq. 19) of length `dt`: the end frame and the Jacobian
//! in the solver's coordinates (eq. 6 and eqs. 7-12, or the real arm's walk
//! in the active angles), the deviations `dp = p_t - p_e` (eq. 14) and
//! `dO = (a_e x a_t) / |a_e x a_t| phi` (eqs. 15-16), the desired end
//! velocity `K_p [dp; dO]` (eq. 13), the rates (eqs. 17-18) and
//! `x += rates dt` with the joint limits. After every node the active angles
//! are run through the full 2 * sum(n_i)-axis chain and only that
//! measurement decides whether the node was reached. `docs/tracking.md`
//! has the loop, the choices the paper leaves open and the figures of the
//! paper scenario.
//!
//! - [`options`]: what can be set, and the defaults (the paper scenario);
//! - [`result`]: what a run gives;
//! - [`tracker`]: one step, and the buffers it keeps (no allocation);
//! - `rates`, `saturation`: the rates of eq. 18 and the joint limits;
//! - `prioritised`, `constraints`: the step with secondary objectives and
//!   obstacles, by priority (`docs/redundancy.md`);
//! - [`approach`]: from the start pose to node 0, with restarts;
//! - `report`: a node measured on the full chain, and why it failed;
//! - `run`: the schedule of a run ([`Tracker::track`]); `budget`: its clock.
//!
//! ```
//! use hyperarm::{paper_arc, track, Arm, TrackOptions};
//! let arm = Arm::paper();
//! let nodes = &paper_arc()[..2];
//! let r = track(&arm, nodes, &TrackOptions::default()).unwrap();
//! assert!(r.ok && r.max_pos_err() < 1e-5);
//! ```
//!
//! With secondary objectives and obstacles ([`Redundancy`]):
//!
//! ```
//! use hyperarm::{paper_arc, track_with, Arm, Avoidance, Objectives, Obstacle, Redundancy, TrackOptions};
//! let arm = Arm::paper();
//! let red = Redundancy {
//!     objectives: Objectives { joint_limits: 1.0, ..Default::default() },
//!     obstacles: vec![Obstacle::sphere([-0.9, 0.1, 1.0], 0.05)],
//!     avoidance: Avoidance { link_radius: 0.03, clearance: 0.02, ..Default::default() },
//! };
//! let r = track_with(&arm, &paper_arc()[..3], &TrackOptions::default(), &red).unwrap();
//! assert!(r.ok && r.min_clearance.unwrap().distance >= 0.02);
//! ```

pub mod approach;
pub(crate) mod budget;
mod constraints;
pub mod options;
mod prioritised;
mod rates;
mod report;
pub mod result;
mod run;
mod saturation;
pub mod tracker;

pub use crate::frame::{
    angle_between, direction_deviation, orientation_deviation, perpendicular_axis,
};
pub use crate::math::linalg::PINV_TOLERANCE;
pub use crate::redundancy::Redundancy;
pub use budget::TIME_CHECK_STEPS;
pub use constraints::MAX_JOINT_STEP;
#[allow(deprecated)]
pub use options::Task;
pub use options::{
    ApproachOptions, Choice, Gains, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
    LIMIT_TOLERANCE, MAX_GAIN_STEP, MAX_ITERATIONS, MAX_RESTARTS,
};
pub use prioritised::{HoldBack, MAX_CORRECTIONS, MAX_NULL_STEP, MAX_STEP_HALVINGS};
pub use result::{Approach, Failure, NodeResult, StepErrors, TrackResult};
pub use run::OBJECTIVE_FRACTION;
pub use tracker::Tracker;

use crate::arm::Arm;
use crate::error::Result;
use crate::paths::Node;

/// Tracks `nodes` with the arm: the approach from the start pose to node 0,
/// then at every node the Euler steps of eqs. 13-19 for `node_time` (or until
/// the tolerance, [`TrackOptions::stop_at_tolerance`]), then the full-chain
/// check of the node.
///
/// A node that is not reached, lies out of reach, or has a real joint
/// outside eq. 28 is listed in [`TrackResult::failures`] and makes
/// [`TrackResult::ok`] false; every loop is bounded.
///
/// # Errors
/// Invalid options or nodes; [`crate::Error::TimeLimit`] for a run over
/// [`TrackOptions::time_limit`].
pub fn track(arm: &Arm, nodes: &[Node], options: &TrackOptions) -> Result<TrackResult> {
    Tracker::new(arm, options.clone())?.track(nodes)
}

/// [`track`] with secondary objectives and obstacles ([`Redundancy`]), the
/// rates solved by priority (clearance constraints, the task, the
/// objectives); a node whose closest link is nearer an obstacle than the
/// clearance fails, as does a node the constraints keep the arm from
/// reaching. With `Redundancy::default()` it is [`track`].
///
/// # Errors
/// As [`track`], and invalid objectives, obstacles or avoidance settings.
pub fn track_with(
    arm: &Arm,
    nodes: &[Node],
    options: &TrackOptions,
    redundancy: &Redundancy,
) -> Result<TrackResult> {
    Tracker::with_redundancy(arm, options.clone(), redundancy.clone())?.track(nodes)
}
