//! What a planned motion reports: its timing, the largest deviation from
//! the task path over every sample beside the node errors, the limits it
//! keeps or breaks (which joint, cable or motor, where, by how much), the
//! joint limits and the clearance.

use super::limits::LimitKind;
use crate::redundancy::obstacles::Clearance;

/// The phase of a motion a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Phase {
    /// From the start pose to node 0 (code 0).
    #[default]
    Approach,
    /// Along the task path, node 0 to the last node (code 1).
    Path,
}

impl Phase {
    /// 0 for the approach, 1 for the path.
    pub fn code(&self) -> u8 {
        match self {
            Phase::Approach => 0,
            Phase::Path => 1,
        }
    }

    /// `approach` or `path`.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Approach => "approach",
            Phase::Path => "path",
        }
    }
}

/// Where in a motion something happens.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct At {
    /// Time from the start of the motion (s).
    pub t: f64,
    /// The phase.
    pub phase: Phase,
    /// The phase's path parameter: node index units on the path (node i at
    /// `s = i`), `0..=1` per leg on the approach.
    pub s: f64,
}

/// A limit a motion breaks: the worst sample of one quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitExcess {
    /// Which limit.
    pub kind: LimitKind,
    /// The active angle (flat, `2 i + a`) or the cable (`i k + m`).
    pub index: usize,
    /// Where it is exceeded most.
    pub at: At,
    /// The value there (signed; rad/s, rad/s^2 or m/s as
    /// [`LimitKind::unit`]).
    pub value: f64,
    /// The limit (same unit, > 0).
    pub limit: f64,
    /// `|value| / limit` (> 1).
    pub ratio: f64,
    /// How many samples exceed this limit of this quantity.
    pub samples: usize,
}

impl LimitExcess {
    /// A sentence naming the quantity, the value, the option and the place,
    /// `k` cables per segment.
    pub fn describe(&self, k: usize) -> String {
        format!(
            "{} at {:.6e} {u} beyond {} = {} {u} (x{:.4}) at t = {:.4} s ({}, s = {:.4}; {} samples beyond)",
            self.kind.describe(self.index, k),
            self.value,
            self.kind.option(),
            crate::error::short(self.limit),
            self.ratio,
            self.at.t,
            self.at.phase.name(),
            self.at.s,
            self.samples,
            u = self.kind.unit(),
        )
    }
}

/// How the limits fared over the samples.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LimitReport {
    /// The worst sample of every quantity beyond a limit, worst first.
    pub excesses: Vec<LimitExcess>,
    /// The largest `|value| / limit` over all samples and limits (0 without
    /// limits).
    pub max_ratio: f64,
    /// With fixed timing: the time per node at which every limit of the
    /// path phase holds (uniform slowing divides speeds by the factor and
    /// accelerations by its square); `None` with the time-optimal timing.
    pub required_node_time: Option<f64>,
    /// The approach duration at which every limit of the approach holds.
    pub required_approach_time: Option<f64>,
}

impl LimitReport {
    /// Whether every limit holds at every sample.
    pub fn ok(&self) -> bool {
        self.excesses.is_empty()
    }
}

/// The largest deviation of the sampled motion from the task path.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Deviation {
    /// Largest `|p - p_path(s)|` (m) over the path phase's samples, the end
    /// point by the full chain.
    pub position: f64,
    /// Where.
    pub position_at: At,
    /// Largest angle between the end z-axis (full chain) and the path's
    /// direction at the same `s` (rad).
    pub direction: f64,
    /// Where.
    pub direction_at: At,
}

/// Everything a plan measured.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionReport {
    /// Duration of the whole motion (s).
    pub duration: f64,
    /// Duration of the approach (s); the path phase starts then.
    pub approach_duration: f64,
    /// The time of every node of the path (s, from the start of the motion).
    pub node_times: Vec<f64>,
    /// The control rate the plan was checked at (Hz).
    pub rate: f64,
    /// The number of samples at that rate.
    pub samples: usize,
    /// The largest deviation from the path over those samples.
    pub deviation: Deviation,
    /// The largest full-chain position error over the tracked nodes (m).
    pub node_pos_err: f64,
    /// The largest full-chain direction error over the tracked nodes (rad).
    pub node_dir_err: f64,
    /// The tolerances (m, rad).
    pub tol_pos: f64,
    /// See `tol_pos`.
    pub tol_dir: f64,
    /// Whether every sample of the path phase is within both tolerances.
    pub within_tolerance: bool,
    /// Knots inserted between the nodes to keep the samples on the path.
    pub inserted_knots: usize,
    /// Rounds of refinement.
    pub refinement_rounds: usize,
    /// The speed and acceleration limits over the samples.
    pub limits: LimitReport,
    /// The largest excess of an active angle beyond its joint limit
    /// (eq. 28) over the samples (rad; 0 within the limits).
    pub joint_limit_excess: f64,
    /// Where, and which active angle (flat index).
    pub joint_limit_at: Option<(At, usize)>,
    /// The closest link-obstacle pair over the samples, and where (`None`
    /// without obstacles).
    pub min_clearance: Option<(Clearance, At)>,
    /// Samples nearer an obstacle than the clearance.
    pub clearance_violations: usize,
}

impl MotionReport {
    /// Whether the motion is within the tolerances, the joint limits, the
    /// speed and acceleration limits and the clearance at every sample.
    pub fn ok(&self) -> bool {
        self.within_tolerance
            && self.limits.ok()
            && self.joint_limit_at.is_none()
            && self.clearance_violations == 0
    }
}
