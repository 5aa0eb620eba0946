//! What an inverse-kinematics solve gives: the joint angles, the errors
//! measured on the full chain, the effort, and why a target was not
//! reached.

use std::fmt;

/// The result of one solve. Every figure is measured on the real arm's full
/// chain ([`crate::Arm::fk_joints`]) at `theta`.
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// The real active angles, N pairs `[theta_i1, theta_i2]` (rad), within
    /// the joint limits of eq. 28: the solution when `ok`, else the best
    /// configuration found (see [`IkFailure`]).
    pub theta: Vec<[f64; 2]>,
    /// The same configuration in equivalent coordinates `[beta_1, alpha_1,
    /// ...]` (rad, [`crate::Arm::equivalent`]).
    pub q: Vec<f64>,
    /// Whether `pos_err <= tol_pos` and `dir_err <= tol_dir`.
    pub ok: bool,
    /// `|p_t - p_e|` (m).
    pub pos_err: f64,
    /// The angle between the end z-axis and `a_t` (pointing target), or the
    /// angle of the rotation from the end frame to the target's (pose
    /// target); 0 for a position target (rad).
    pub dir_err: f64,
    /// Local-solver iterations spent, diagnosis included.
    pub iterations: usize,
    /// Attempts after the first (restarts from other seeds) of the solve
    /// itself.
    pub restarts: usize,
    /// Why the target was not reached (`None` when `ok`).
    pub reason: Option<IkFailure>,
    /// Wall-clock time of the solve (s); the one field that differs between
    /// two runs of the same solve.
    pub time: f64,
}

impl IkResult {
    /// An empty result for a solver to fill ([`crate::reach::IkSolver::solve_into`]).
    pub fn empty() -> Self {
        IkResult {
            theta: Vec::new(),
            q: Vec::new(),
            ok: false,
            pos_err: f64::INFINITY,
            dir_err: f64::INFINITY,
            iterations: 0,
            restarts: 0,
            reason: None,
            time: 0.0,
        }
    }
}

/// Why a target was not reached, with the figures to act on.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum IkFailure {
    /// The target position is farther from the base than the length of
    /// the straight arm: no configuration reaches it.
    BeyondReach {
        /// Distance of the target from the base (m).
        distance: f64,
        /// The arm's reach, the length of the straight arm (m).
        reach: f64,
    },
    /// The target position is within the reach but outside the workspace
    /// the joint limits (eq. 28) leave: no configuration found reaches it.
    OutsideWorkspace {
        /// Distance from the target to the nearest reachable point found
        /// (m): an upper bound of its distance to the workspace.
        distance: f64,
        /// That point (m, world frame): the end of `theta`, or the centre
        /// of the nearest reached voxel of the workspace map when that is
        /// nearer.
        nearest: [f64; 3],
    },
    /// The target position is reached, but not with the target's
    /// direction (pointing target) or rotation (pose target).
    DirectionUnreachable {
        /// The smallest error found with the position reached (rad): the
        /// angle between the end z-axis and `a_t`, or the rotation angle
        /// for a pose target; `theta` is that configuration.
        angle: f64,
        /// Whether the target was a full pose (the angle is a rotation's).
        pose: bool,
    },
    /// The budget of iterations and restarts ran out with no evidence that
    /// the target is out of reach (a workspace map that holds it, or the
    /// diagnosis turned off).
    NotConverged {
        /// Best position error (m).
        pos_err: f64,
        /// Its direction error (rad).
        dir_err: f64,
        /// Attempts made.
        attempts: usize,
    },
    /// The wall-clock budget [`crate::reach::IkOptions::time_limit`] ran
    /// out first.
    TimeLimit {
        /// The budget (s).
        limit: f64,
        /// Best position error (m).
        pos_err: f64,
        /// Its direction error (rad).
        dir_err: f64,
    },
}

impl IkFailure {
    /// A short name of the failure class: `beyond_reach`,
    /// `outside_workspace`, `direction_unreachable`, `not_converged` or
    /// `time_limit`.
    pub fn kind(&self) -> &'static str {
        match self {
            IkFailure::BeyondReach { .. } => "beyond_reach",
            IkFailure::OutsideWorkspace { .. } => "outside_workspace",
            IkFailure::DirectionUnreachable { .. } => "direction_unreachable",
            IkFailure::NotConverged { .. } => "not_converged",
            IkFailure::TimeLimit { .. } => "time_limit",
        }
    }
}

impl fmt::Display for IkFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            IkFailure::BeyondReach { distance, reach } => write!(
                f,
                "beyond reach: the target is {distance:.4} m from the base, the straight \
                 arm {reach:.4} m long; move it at least {:.4} m closer",
                distance - reach
            ),
            IkFailure::OutsideWorkspace { distance, nearest } => write!(
                f,
                "outside the workspace: within the reach but not within the joint limits; \
                 the nearest reachable point found is {distance:.4} m away, at \
                 [{:.4}, {:.4}, {:.4}] m",
                nearest[0], nearest[1], nearest[2]
            ),
            IkFailure::DirectionUnreachable { angle, pose } => write!(
                f,
                "the position is reachable but not with this {}: the closest found there \
                 is {angle:.4e} rad ({:.3} deg) from it",
                if pose { "rotation" } else { "direction" },
                angle.to_degrees()
            ),
            IkFailure::NotConverged {
                pos_err,
                dir_err,
                attempts,
            } => write!(
                f,
                "not solved in {attempts} attempts (best: position error {pos_err:.3e} m, \
                 direction error {dir_err:.3e} rad); raise max_restarts or \
                 max_iterations, or give a seed"
            ),
            IkFailure::TimeLimit {
                limit,
                pos_err,
                dir_err,
            } => write!(
                f,
                "time_limit of {limit} s ran out (best: position error {pos_err:.3e} m, \
                 direction error {dir_err:.3e} rad)"
            ),
        }
    }
}
