//! What a run gives: the errors of a step, the result of each node measured
//! on the full chain, the failures and the run's totals.

use crate::paths::Node;
use crate::redundancy::objectives::ObjectiveValues;
use crate::redundancy::obstacles::Clearance;
use nalgebra::Vector3;

/// Errors of the equivalent model at the start of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepErrors {
    /// `|p_t - p_e|` (m).
    pub pos_err: f64,
    /// `phi`, the angle between `a_e` and `a_t` (rad).
    pub dir_err: f64,
}

/// The result of one node, measured on the full chain.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeResult {
    /// The target.
    pub target: Node,
    /// Equivalent coordinates `[beta_1, alpha_1, ..., beta_N, alpha_N]` (rad).
    pub q: Vec<f64>,
    /// Real active angles `[theta_i1, theta_i2]` per segment (rad).
    pub theta: Vec<[f64; 2]>,
    /// End position of the full chain driven by `theta` (m).
    pub position: Vector3<f64>,
    /// End z-axis of the full chain (unit).
    pub direction: Vector3<f64>,
    /// `|position - p_t|` (m).
    pub pos_err: f64,
    /// Angle between `direction` and `a_t` (rad).
    pub dir_err: f64,
    /// Euler steps spent on this node.
    pub iterations: usize,
    /// Whether `pos_err <= tol_pos` and `dir_err <= tol_dir`.
    pub reached: bool,
    /// Whether every real active angle lies within eq. 28 (up to
    /// [`super::LIMIT_TOLERANCE`]).
    pub within_limits: bool,
    /// Every secondary objective's value at this node (computed whether or
    /// not the objective is on; see [`ObjectiveValues`]).
    pub objectives: ObjectiveValues,
    /// The closest link-obstacle pair, by the full chain (`None` without
    /// obstacles).
    pub clearance: Option<Clearance>,
}

/// A node that failed, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Node index (0-based).
    pub node: usize,
    /// Full-chain position error (m).
    pub pos_err: f64,
    /// Full-chain direction error (rad).
    pub dir_err: f64,
    /// Why, with figures.
    pub reason: String,
    /// The link-obstacle pair that failed the node: closer than the
    /// clearance, or the closest pair while obstacle constraints kept the
    /// node from being reached (`None` otherwise).
    pub contact: Option<Clearance>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "node {}: position error {:.3e} m, direction error {:.3e} rad: {}",
            self.node, self.pos_err, self.dir_err, self.reason
        )
    }
}

/// What an approach with restarts did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Approach {
    /// Euler steps, restarts included.
    pub iterations: usize,
    /// Whether the model errors met half the tolerances.
    pub converged: bool,
    /// Restarts used (0: the approach from the start state converged).
    pub restarts: usize,
}

/// Everything [`super::track`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackResult {
    /// One entry per node, in path order.
    pub nodes: Vec<NodeResult>,
    /// Euler steps of the approach to the first node, restarts included.
    pub approach_iterations: usize,
    /// Restarts of the approach ([`super::ApproachOptions::restarts`]); 0 when the
    /// approach from the start pose converged.
    pub approach_restarts: usize,
    /// Whether the approach met the tolerance (by the equivalent model). If it
    /// did not, node 0 still gets its own `node_time`; only a miss of node 0
    /// is a failure (its reason then names the approach).
    pub approach_converged: bool,
    /// Number of nodes where a real active angle is outside eq. 28. Always 0
    /// with [`super::Limits::Exact`]; with [`super::Limits::PaperBox`] this is the eq. 29 report.
    pub limit_violations: usize,
    /// Whether every real joint of every node is within eq. 28.
    pub all_within_limits: bool,
    /// Failed nodes (not reached, out of reach, outside the joint limits).
    pub failures: Vec<Failure>,
    /// No failures: every node reached within tolerance on the full chain,
    /// every real joint within eq. 28.
    pub ok: bool,
    /// The time budget per node (s); node i is at `t = i * node_time`.
    pub node_time: f64,
    /// Euler steps, approach included.
    pub total_iterations: usize,
    /// The closest link-obstacle pair over all nodes (`None` without
    /// obstacles).
    pub min_clearance: Option<Clearance>,
}

impl TrackResult {
    /// The result of a run from its node results, failures, approach, time
    /// per node (s) and Euler steps in all.
    pub(crate) fn new(
        nodes: Vec<NodeResult>,
        failures: Vec<Failure>,
        approach: Approach,
        node_time: f64,
        total_iterations: usize,
    ) -> Self {
        let limit_violations = nodes.iter().filter(|r| !r.within_limits).count();
        let min_clearance = nodes
            .iter()
            .filter_map(|r| r.clearance)
            .min_by(|a, b| a.distance.total_cmp(&b.distance));
        TrackResult {
            nodes,
            approach_iterations: approach.iterations,
            approach_converged: approach.converged,
            approach_restarts: approach.restarts,
            limit_violations,
            all_within_limits: limit_violations == 0,
            ok: failures.is_empty(),
            failures,
            node_time,
            total_iterations,
            min_clearance,
        }
    }

    /// Largest full-chain position error over the nodes (m).
    pub fn max_pos_err(&self) -> f64 {
        self.nodes.iter().map(|n| n.pos_err).fold(0.0, f64::max)
    }
    /// Largest full-chain direction error over the nodes (rad).
    pub fn max_dir_err(&self) -> f64 {
        self.nodes.iter().map(|n| n.dir_err).fold(0.0, f64::max)
    }
    /// Mean full-chain position error (m).
    pub fn mean_pos_err(&self) -> f64 {
        self.nodes.iter().map(|n| n.pos_err).sum::<f64>() / self.nodes.len().max(1) as f64
    }
    /// Mean full-chain direction error (rad).
    pub fn mean_dir_err(&self) -> f64 {
        self.nodes.iter().map(|n| n.dir_err).sum::<f64>() / self.nodes.len().max(1) as f64
    }
    /// The real active angles of every node, flattened per node
    /// (`[theta_1_1, theta_1_2, ..., theta_N_2]`), e.g. for [`crate::timing`].
    pub fn theta_rows(&self) -> Vec<Vec<f64>> {
        self.nodes
            .iter()
            .map(|n| n.theta.as_flattened().to_vec())
            .collect()
    }
}
