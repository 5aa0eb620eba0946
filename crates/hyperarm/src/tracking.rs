//! Trajectory tracking by resolved rates on the equivalent arm (paper section
//! IV, eqs. 13-19), verified on the real arm's full chain.
//!
//! Per Euler step (eq. 19) of length `dt`:
//! 1. the end frame of the equivalent arm by the closed-form model (eq. 6),
//! 2. the deviations `dp = p_t - p_e` (eq. 14) and
//!    `dO = (a_e x a_t) / |a_e x a_t| phi` (eqs. 15-16, [`direction_deviation`]),
//! 3. the desired end velocity `K_p [dp; dO]` (eq. 13),
//! 4. the rates `J^+ K_p [dp; dO]` (eqs. 17-18) by the pseudo-inverse or by
//!    damped least squares ([`RateSolver`]),
//! 5. `x += rates dt` and the joint limits ([`Limits`]).
//!
//! The solver's coordinates `x` are either the paper's `(beta_i, alpha_i)`
//! ([`SolverCoordinates::Equivalent`], Jacobian of eqs. 7-12) or the real
//! arm's active angles `(theta_i1, theta_i2)` ([`SolverCoordinates::Joint`],
//! the chain-rule Jacobian, regular at the straight pose). The end frame and
//! the Jacobian come from one pass: eqs. 6-12 in closed form for the
//! equivalent coordinates; for the active angles the walk of
//! [`Arm::fk_joint_jacobian_into`], which turns every joint pair as
//! `Rz(beta') Rx(2 alpha) Rz(-beta')` (eqs. 22-23, no inverse trigonometric
//! call) and whose end position and end axis are those of the equivalent arm.
//! After every node the active angles
//! are run through the full 2 * sum(n_i)-axis chain ([`Arm::fk_joints`]) and
//! only that measurement decides whether the node was reached.
//!
//! [`Tracker`] holds every buffer a step needs: [`Tracker::step`] does not
//! allocate, [`Tracker::track`] allocates once per call and per node result.
//!
//! # The paper scenario
//! [`Arm::paper`], [`crate::paths::paper_arc`] (eq. 27, 101 nodes,
//! `a_t = +x`) and `TrackOptions::default()`: joint coordinates, 5-row task,
//! damped least squares (`lambda = 1e-4`), exact limits, `K_p = 100 1/s`,
//! `dt = 1 ms`, 0.1 s (100 steps) per node, after an approach from the
//! straight arm (`K_p = 5`, `dt = 10 ms`, 284 steps). Measured on the full
//! chain: every node reached, largest position error 1.4e-4 mm, largest
//! direction error 3.3e-7 deg (the paper: < 0.01 mm, < 0.001 deg), every real
//! joint within +-15 deg (several at exactly 15 deg). The same loop with the
//! paper's (beta, alpha) box of eq. 29 instead tracks as closely but leaves a
//! real joint beyond 15 deg (up to 18.6 deg) at all 101 nodes.
//!
//! ```
//! use hyperarm::{paper_arc, track, Arm, TrackOptions};
//! let arm = Arm::paper();
//! let nodes = &paper_arc()[..2];
//! let r = track(&arm, nodes, &TrackOptions::default()).unwrap();
//! assert!(r.ok && r.max_pos_err() < 1e-5);
//! ```

//! # Beyond the paper: secondary objectives and obstacles
//! [`track_with`] and [`Tracker::with_redundancy`] take a [`Redundancy`]:
//! weights of secondary objectives ([`Objectives`](crate::Objectives): joint limits, posture,
//! manipulability, motion) descended in the null space of the task, and
//! obstacles ([`Obstacle`](crate::Obstacle)) that the links, capsules of
//! [`Avoidance::link_radius`](crate::Avoidance::link_radius), keep [`Avoidance::clearance`](crate::Avoidance::clearance) away from. The
//! rates are solved by priority: the active clearance constraints (velocity
//! dampers on the link-obstacle distances), the task in their null space, the
//! objectives in the null space of both; joints that would cross their limit
//! in a step are saturated and the rest re-solved (saturation in the null
//! space). Every node is checked on the full chain: a contact or a node the
//! obstacles held back is a [`Failure`] with the link-obstacle pair. See
//! `docs/redundancy.md`.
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

use crate::arm::model::Arm;
use crate::error::{check_finite, short, Error, Result};
use crate::frame::Frame;
pub use crate::frame::{
    angle_between, direction_deviation, orientation_deviation, perpendicular_axis,
};
pub use crate::math::linalg::PINV_TOLERANCE;
use crate::math::linalg::{
    eig_solve5, eig_solve6, gram, gram_remove, ldl_solve, project_columns, project_out5,
    project_out6, rate_of, rates_of,
};
use crate::math::simd::fused_fn;
use crate::math::trig::wrap_angle;
use crate::paths::{unit, Node, MAX_NODES};
use crate::redundancy::objectives::{self, Manipulability, ObjectiveValues};
use crate::redundancy::obstacles::{Clearance, LinkGeometry};
pub use crate::redundancy::Redundancy;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Largest number of Euler steps per node (`node_time / dt`) and of approach
/// iterations.
pub const MAX_ITERATIONS: usize = 10_000_000;

/// Tolerance (rad) of the joint-limit checks of the results: a real active
/// angle counts as within its limit up to this much beyond it (round-off of
/// the mapping).
pub const LIMIT_TOLERANCE: f64 = 1e-12;

/// Which variables the resolved-rate loop integrates (eq. 19).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverCoordinates {
    /// The real arm's active angles `theta = (theta_i1, theta_i2)`, N pairs
    /// stored flat. End frame and Jacobian ([`Arm::joint_jacobian`], chain
    /// rule) from one walk, [`Arm::fk_joint_jacobian_into`]. Regular at the straight pose, so the approach from the straight
    /// arm converges (NOTES.md section 6). The default.
    #[default]
    Joint,
    /// The paper's equivalent coordinates `q = (beta_i, alpha_i)`; Jacobian
    /// [`Arm::jacobian`] (eqs. 7-12). At the straight pose its beta columns
    /// vanish and every bend turns about the same axis (NOTES.md section 6):
    /// the first steps can only move the end in one plane. With the exact
    /// limits enforced as constraints ([`TrackOptions::release_saturated`])
    /// it still reaches the paper arc from the straight pose (the beta
    /// columns revive as the arm bends), but a target that needs the other
    /// plane first (e.g. `p_t = (1, 0, 1.5)` m, `a_t = -z`) stalls there (a
    /// restart of the approach from a bent pose, [`ApproachOptions::restarts`],
    /// recovers), and near the limits it converges more slowly than
    /// [`SolverCoordinates::Joint`]: from 30 seeded random starts, 26 met the
    /// default tolerance on the first 5 arc nodes (Joint: 30; 99 of 100
    /// within the paper's 0.01 mm / 0.001 deg).
    Equivalent,
}

/// Which end-velocity components the rates must produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Task {
    /// 5 rows: the linear velocity and the two angular components
    /// perpendicular to the end axis `a_e`. The roll about `a_e` is free, as
    /// the paper tracks the direction only (section IV.A). This leaves the arm
    /// one more redundant degree of freedom than [`Task::Full`] and is the same
    /// for the equivalent and the real end frame (which differ by a roll about
    /// `a_e`, NOTES.md section 4). The default.
    #[default]
    Pointing,
    /// 6 rows, as printed in eqs. 17-18: linear and angular velocity, with
    /// `dO` of eq. 15 (no component along `a_e`), so the roll rate is
    /// commanded to zero. At the straight pose the roll row of the Jacobian is
    /// zero (no axis turns about the arm's own axis): the pseudo-inverse
    /// truncates it, damped least squares damps it.
    Full,
}

/// How the joint rates are resolved from the desired end velocity (eq. 18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateSolver {
    /// `J^+ = J^T (J J^T)^+`, the Moore-Penrose pseudo-inverse of eq. 18, by
    /// the eigen-decomposition of `J J^T`; eigenvalues below
    /// [`PINV_TOLERANCE`] times the largest are dropped.
    PseudoInverse,
    /// Damped least squares with a constant damping `lambda` (>= 0, in the
    /// task's units: m for the position rows, rad for the angular rows):
    /// `J^T (J J^T + lambda^2 I)^-1` by an `L D L^T` factorization (falls back to the
    /// pseudo-inverse if `J J^T + lambda^2 I` is not positive definite, i.e.
    /// `lambda = 0` at a singularity).
    DampedLeastSquares {
        /// `lambda` (>= 0, finite).
        damping: f64,
    },
    /// Damped least squares with the damping of Maciejewski and Chiaverini:
    /// `lambda^2 = max_damping^2 (1 - (sigma_min / threshold)^2)` while the
    /// smallest singular value `sigma_min` of the task Jacobian is below
    /// `threshold`, else 0 (the exact pseudo-inverse away from singularities).
    AdaptiveDamping {
        /// Largest damping, at `sigma_min = 0` (>= 0, finite).
        max_damping: f64,
        /// Singular value below which damping starts (> 0, finite).
        threshold: f64,
    },
}

/// Which joint limits the loop enforces at every step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Limits {
    /// The exact per-axis limits of eq. 28 on the real active angles: in
    /// [`SolverCoordinates::Joint`] `theta` is clamped into its box; in
    /// [`SolverCoordinates::Equivalent`] `q` is mapped to `theta`
    /// ([`Arm::joint_angles`]), clamped, and mapped back. The default.
    #[default]
    Exact,
    /// The paper's box of eq. 29 on the equivalent coordinates only:
    /// `0 <= alpha_i <= acos(cos(l1) cos(l2))` (21.09 deg for +-15 deg),
    /// `beta_i` in `(-pi, pi]`. A negative `alpha_i` is reflected
    /// (`alpha -> -alpha`, `beta_i += pi`, `beta_{i+1} -= pi`: the same arm)
    /// rather than clamped to 0. This box contains points whose real joints
    /// exceed eq. 28 (NOTES.md section 5); [`TrackResult::limit_violations`]
    /// counts the nodes where that happened.
    Eq29,
}

/// The proportional gains of eq. 13, `K_p = diag(position I3, direction I3)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Gain on the position deviation (1/s, > 0).
    pub position: f64,
    /// Gain on the direction deviation (1/s, > 0).
    pub direction: f64,
}

impl Gains {
    /// The same gain on position and direction.
    pub fn uniform(k: f64) -> Self {
        Gains {
            position: k,
            direction: k,
        }
    }
}

/// The approach from the start pose to the first node: the same loop with its
/// own gains, step and solver, until the tolerance is met, the loop stalls, or
/// `max_iterations` steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApproachOptions {
    /// Gains (1/s).
    pub gains: Gains,
    /// Euler step (s).
    pub dt: f64,
    /// Iteration cap, 1..=[`MAX_ITERATIONS`].
    pub max_iterations: usize,
    /// Rate solver.
    pub solver: RateSolver,
    /// Restarts when the approach from the start pose fails (0..=1000): first
    /// from the straight arm (if the start was another pose and the straight
    /// arm is within the limits), then from seeded pseudo-random poses within
    /// the limits of eq. 28. Resolved rates
    /// with joint limits can stall in a local minimum with several joints at
    /// their limits; a restart finds another configuration for node 0. The
    /// approach path itself is not part of the result: the arm can move from
    /// its start pose to node 0's configuration along any path inside the
    /// (convex) joint box, e.g. by [`crate::timing::resample`]. No restart
    /// when node 0 is beyond the arm's reach.
    pub restarts: usize,
}

/// Largest [`ApproachOptions::restarts`].
pub const MAX_RESTARTS: usize = 1000;

impl Default for ApproachOptions {
    /// `K_p = 5`, `dt = 0.01 s`, at most 20 000 iterations, damped least squares
    /// with `lambda = 0.01` (NOTES.md section 6: converged from the straight
    /// pose in ~700 steps), up to 4 restarts.
    fn default() -> Self {
        ApproachOptions {
            gains: Gains::uniform(5.0),
            dt: 0.01,
            max_iterations: 20_000,
            solver: RateSolver::DampedLeastSquares { damping: 0.01 },
            restarts: 4,
        }
    }
}

/// Settings of [`track`]; `TrackOptions::default()` is the paper scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOptions {
    /// Solver coordinates (default [`SolverCoordinates::Joint`]).
    pub coordinates: SolverCoordinates,
    /// Task rows (default [`Task::Pointing`]).
    pub task: Task,
    /// Rate solver of the node-to-node tracking (default: damped least
    /// squares, `lambda = 1e-4`).
    pub solver: RateSolver,
    /// Joint limits (default [`Limits::Exact`]).
    pub limits: Limits,
    /// Gains of the node-to-node tracking (default 100 1/s on both).
    pub gains: Gains,
    /// Euler step (s, default 1e-3).
    pub dt: f64,
    /// Time budget per node (s, >= dt, default 0.1 as in the paper): at most
    /// `node_time / dt` steps per node (100 by default).
    pub node_time: f64,
    /// Stop a node's steps as soon as the model errors are within half the
    /// tolerances, instead of spending the whole `node_time` (default false:
    /// the paper's fixed time per node).
    pub stop_at_tolerance: bool,
    /// A node is reached when the full-chain position error is at most this
    /// (m, > 0, default 1e-6 = 0.001 mm, ten times tighter than the paper's
    /// 0.01 mm).
    pub tol_pos: f64,
    /// ... and the full-chain direction error at most this (rad, > 0,
    /// default 1e-4 deg, ten times tighter than the paper's 0.001 deg).
    pub tol_dir: f64,
    /// Start pose as real active angles (N pairs, within eq. 28, finite);
    /// `None` is the straight arm (default).
    pub start: Option<Vec<[f64; 2]>>,
    /// The approach to the first node.
    pub approach: ApproachOptions,
    /// Do not let a limit stall the loop (default true). A coordinate that
    /// sits at its limit and that the rates drive further out is taken out of
    /// the solve and the task re-solved with the others, so they do the task
    /// instead of fighting the clamp:
    /// - `Joint` with `Exact`, `Equivalent` with `Eq29` (the box is in the
    ///   solver's coordinates): its Jacobian column is removed;
    /// - `Equivalent` with `Exact` (the box is on `theta(q)`): the gradient
    ///   `d theta_k / d q` of the saturated real angle becomes a constraint and
    ///   the task is solved in its null space.
    ///
    /// With false the limits are enforced by clamping alone, which stalls
    /// near the limits (on the paper arc with `a_t = +x`, 85 of 101 nodes miss
    /// the default tolerance).
    pub release_saturated: bool,
    /// Wall-clock budget of [`Tracker::track`] (and so of [`track`] and
    /// [`track_with`]), approach included (s, finite and > 0; default `None`:
    /// no limit). The clock starts when `track` is called and is read every
    /// [`TIME_CHECK_STEPS`] Euler steps and after every node; once it is past
    /// the budget, `track` stops and returns [`Error::TimeLimit`] with the
    /// nodes done. Without it every loop is still bounded in iterations
    /// ([`MAX_ITERATIONS`], [`MAX_RESTARTS`], [`MAX_NODES`]), but the product
    /// of the caps is far beyond any useful run time. [`Tracker::step`] and
    /// [`Tracker::approach`] are not timed.
    pub time_limit: Option<f64>,
}

impl Default for TrackOptions {
    fn default() -> Self {
        TrackOptions {
            coordinates: SolverCoordinates::Joint,
            task: Task::Pointing,
            solver: RateSolver::DampedLeastSquares { damping: 1e-4 },
            limits: Limits::Exact,
            gains: Gains::uniform(100.0),
            dt: 1e-3,
            node_time: 0.1,
            stop_at_tolerance: false,
            tol_pos: 1e-6,
            tol_dir: 1e-4f64.to_radians(),
            start: None,
            approach: ApproachOptions::default(),
            release_saturated: true,
            time_limit: None,
        }
    }
}

/// [`Tracker::track`] reads the clock for [`TrackOptions::time_limit`] once
/// every this many Euler steps (and after every node): a clock read costs
/// about as much as a few arithmetic operations, a step thousands.
pub const TIME_CHECK_STEPS: usize = 64;

/// The wall-clock budget of one [`Tracker::track`] call: no allocation, the
/// clock read once every [`TIME_CHECK_STEPS`] steps.
#[derive(Debug, Clone, Copy)]
struct Budget {
    start: std::time::Instant,
    /// The limit (s); `None`: never expires.
    limit: Option<f64>,
    /// Steps since the clock was last read.
    steps: usize,
    /// Set once the limit was found exceeded, with the time elapsed (s).
    expired: Option<f64>,
}

impl Budget {
    fn new(limit: Option<f64>) -> Self {
        Budget {
            start: std::time::Instant::now(),
            limit,
            steps: 0,
            expired: None,
        }
    }

    /// Reads the clock: whether the budget is exceeded (and remembers it).
    fn check(&mut self) -> bool {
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
    fn step(&mut self) -> bool {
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
    fn error(&self, nodes_done: usize, nodes: usize) -> Error {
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

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(Error::invalid(field, v, format!("finite and > 0 {unit}")));
    }
    Ok(())
}

/// Largest `K dt` of a gain `K` and an Euler step `dt` (exclusive): with
/// the rates of eq. 18, one Euler step of eq. 19 scales the task error by
/// `1 - K dt` (to first order), so the loop overshoots for `K dt > 1` and
/// diverges for `K dt >= 2`.
pub const MAX_GAIN_STEP: f64 = 2.0;

/// Gains finite, > 0 and `K dt <` [`MAX_GAIN_STEP`] for the step `dt`
/// (the option `dt_field`, already checked finite and > 0).
fn check_gains(field: &str, g: &Gains, dt_field: &str, dt: f64) -> Result<()> {
    for (name, k) in [("position", g.position), ("direction", g.direction)] {
        let f = format!("{field}.{name}");
        positive(&f, k, "1/s")?;
        if k * dt >= MAX_GAIN_STEP {
            return Err(Error::invalid(
                f,
                short(k),
                format!(
                    "finite, > 0 and < {MAX_GAIN_STEP} / {dt_field} = {} 1/s",
                    short(MAX_GAIN_STEP / dt)
                ),
            ));
        }
    }
    Ok(())
}

fn check_solver(field: &str, s: &RateSolver) -> Result<()> {
    match *s {
        RateSolver::PseudoInverse => Ok(()),
        RateSolver::DampedLeastSquares { damping } => {
            if !damping.is_finite() || damping < 0.0 {
                return Err(Error::invalid(
                    format!("{field}.damping"),
                    damping,
                    "finite and >= 0",
                ));
            }
            Ok(())
        }
        RateSolver::AdaptiveDamping {
            max_damping,
            threshold,
        } => {
            if !max_damping.is_finite() || max_damping < 0.0 {
                return Err(Error::invalid(
                    format!("{field}.max_damping"),
                    max_damping,
                    "finite and >= 0",
                ));
            }
            positive(&format!("{field}.threshold"), threshold, "")
        }
    }
}

fn check_iterations(field: &str, n: usize) -> Result<()> {
    if n == 0 || n > MAX_ITERATIONS {
        return Err(Error::invalid(field, n, format!("in 1..={MAX_ITERATIONS}")));
    }
    Ok(())
}

impl TrackOptions {
    /// The number of Euler steps per node, `node_time / dt` rounded (to the
    /// nearest integer when within 1e-9 of it, else up).
    pub fn steps_per_node(&self) -> usize {
        let r = self.node_time / self.dt;
        let s = if (r - r.round()).abs() <= 1e-9 * r.max(1.0) {
            r.round()
        } else {
            r.ceil()
        };
        if s.is_finite() && s >= 1.0 {
            s as usize
        } else {
            1
        }
    }

    /// Checks every option against `arm`; errors name the field, the value and
    /// the rule ("dt must be finite and > 0 s, got 0").
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        positive("dt", self.dt, "s")?;
        check_gains("gains", &self.gains, "dt", self.dt)?;
        check_solver("solver", &self.solver)?;
        if !self.node_time.is_finite() || self.node_time < self.dt {
            return Err(Error::invalid(
                "node_time",
                self.node_time,
                format!("finite and >= dt = {} s", self.dt),
            ));
        }
        let r = self.node_time / self.dt;
        if r.is_nan() || r > MAX_ITERATIONS as f64 {
            return Err(Error::invalid(
                "node_time",
                self.node_time,
                format!("<= {MAX_ITERATIONS} * dt (at most {MAX_ITERATIONS} steps per node)"),
            ));
        }
        positive("tol_pos", self.tol_pos, "m")?;
        positive("tol_dir", self.tol_dir, "rad")?;
        positive("approach.dt", self.approach.dt, "s")?;
        check_gains(
            "approach.gains",
            &self.approach.gains,
            "approach.dt",
            self.approach.dt,
        )?;
        check_iterations("approach.max_iterations", self.approach.max_iterations)?;
        check_solver("approach.solver", &self.approach.solver)?;
        if self.approach.restarts > MAX_RESTARTS {
            return Err(Error::invalid(
                "approach.restarts",
                self.approach.restarts,
                format!("<= {MAX_RESTARTS}"),
            ));
        }
        if let Some(start) = &self.start {
            arm.check_theta(start).map_err(|e| rename(e, "start"))?;
            arm.check_limits(start).map_err(|e| rename(e, "start"))?;
        }
        if let Some(t) = self.time_limit {
            positive("time_limit", t, "s")?;
        }
        Ok(())
    }
}

/// Renames the field of an error from `theta` to `name`.
fn rename(e: Error, name: &str) -> Error {
    match e {
        Error::ShapeMismatch {
            expected, actual, ..
        } => Error::ShapeMismatch {
            field: name.to_string(),
            expected,
            actual,
        },
        Error::NonFinite { index, value, .. } => Error::NonFinite {
            field: name.to_string(),
            index,
            value,
        },
        Error::JointLimit {
            field,
            value,
            lower,
            upper,
        } => Error::JointLimit {
            field: field.replacen("theta", name, 1),
            value,
            lower,
            upper,
        },
        other => other,
    }
}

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
    /// [`LIMIT_TOLERANCE`]).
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

/// Everything [`track`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackResult {
    /// One entry per node, in path order.
    pub nodes: Vec<NodeResult>,
    /// Euler steps of the approach to the first node, restarts included.
    pub approach_iterations: usize,
    /// Restarts of the approach ([`ApproachOptions::restarts`]); 0 when the
    /// approach from the start pose converged.
    pub approach_restarts: usize,
    /// Whether the approach met the tolerance (by the equivalent model). If it
    /// did not, node 0 still gets its own `node_time`; only a miss of node 0
    /// is a failure (its reason then names the approach).
    pub approach_converged: bool,
    /// Number of nodes where a real active angle is outside eq. 28. Always 0
    /// with [`Limits::Exact`]; with [`Limits::Eq29`] this is the eq. 29 report.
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

/// `solve_gram5` / `solve_gram6`: `y` of `(A + damping) y = e` from `A`, the
/// task velocity and the solver.
type GramSolve<const M: usize> = fn(&[[f64; M]; M], &[f64; 6], &RateSolver) -> [f64; M];

/// Solves `(A + damping) y = e` for the task Jacobian columns `tcols` (first
/// `$m` entries used, columns with `free[k] == false` left out) and writes the
/// rates `rate_k = tcol_k . y` (0 for fixed columns). `$gname` gives `y` from
/// `A` ([`gram`] of the free columns) for the solver of eq. 18.
macro_rules! solve_rates {
    ($name:ident, $gname:ident, $ename:ident, $m:expr) => {
        fused_fn! {
            fn $name(
                tcols: &[[f64; 6]],
                free: &[bool],
                e: &[f64; 6],
                solver: &RateSolver,
                rate: &mut [f64],
            ) {
                let y = $gname(&gram::<$m>(tcols, free), e, solver);
                rates_of(&y, tcols, free, rate);
            }
        }

        #[inline(always)]
        fn $gname(g: &[[f64; $m]; $m], e: &[f64; 6], solver: &RateSolver) -> [f64; $m] {
            match *solver {
                RateSolver::PseudoInverse => $ename(g, e, None),
                RateSolver::DampedLeastSquares { damping } => {
                    ldl_solve::<$m>(g, damping * damping, e).unwrap_or_else(|| $ename(g, e, None))
                }
                RateSolver::AdaptiveDamping {
                    max_damping,
                    threshold,
                } => $ename(g, e, Some((max_damping, threshold))),
            }
        }
    };
}

solve_rates!(solve_rates5, solve_gram5, eig_solve5, 5);
solve_rates!(solve_rates6, solve_gram6, eig_solve6, 6);

fused_fn! {
    /// [`Tracker::update_paper`] compiled for the widest instructions the CPU
    /// has (the same operations; its `mul_add`s become FMA instructions).
    fn update_paper_fused(t: &mut Tracker<'_>, x: &mut [f64], target: &Node, phase: &Phase) {
        t.update_paper(x, target, phase)
    }
}

/// The resolved-rate loop with its buffers, for one arm and one set of
/// options. Build it once; [`Tracker::step`] then runs without allocating.
#[derive(Debug, Clone)]
pub struct Tracker<'a> {
    arm: &'a Arm,
    options: TrackOptions,
    /// Jacobian columns in the solver's coordinates.
    cols: Vec<[f64; 6]>,
    /// Task-space columns (5 or 6 rows used).
    tcols: Vec<[f64; 6]>,
    theta: Vec<[f64; 2]>,
    q: Vec<f64>,
    rate: Vec<f64>,
    free: Vec<bool>,
    /// The coordinates at a limit in this step (capacity 2N).
    at_limit: Vec<usize>,
    /// The coordinate the last saturating solve took out, if it took out
    /// exactly one ([`Tracker::solve_saturating`]; reset by
    /// [`Tracker::track`]).
    last_fixed: Option<usize>,
    /// Equivalent coordinates with exact limits: `d theta / d q` (2N x 2N, row
    /// major), orthonormal rows spanning the gradients of the saturated real
    /// angles, projected task columns, and scratch for the differences.
    dtheta: Vec<f64>,
    basis: Vec<f64>,
    pcols: Vec<[f64; 6]>,
    q_probe: Vec<f64>,
    theta_probe: Vec<[f64; 2]>,
    theta_now: Vec<[f64; 2]>,
    saturated: Vec<bool>,
    constrain: bool,
    /// Box of the solver's coordinates used to release saturated joints.
    lower: Vec<f64>,
    upper: Vec<f64>,
    saturable: bool,
    /// `alpha_max` of eq. 29 per segment.
    alpha_max: Vec<f64>,
    /// Frame of the last evaluation.
    frame: Frame,
    /// The direction deviation `dO` of the last evaluation (eqs. 15-16).
    d_o: Vector3<f64>,
    /// Secondary objectives and obstacles, with their buffers (`None`: the
    /// paper's loop).
    red: Option<Box<RedState>>,
    /// Factor of the objectives' null-space rates (1 in [`Tracker::step`];
    /// [`Tracker::track`] sets it per step, see [`OBJECTIVE_FRACTION`]).
    null_scale: f64,
}

/// The gains, step and solver of one phase (approach or tracking).
#[derive(Debug, Clone, Copy)]
struct Phase {
    gains: Gains,
    dt: f64,
    solver: RateSolver,
}

impl<'a> Tracker<'a> {
    /// Validates `options` against `arm` and allocates the buffers.
    pub fn new(arm: &'a Arm, options: TrackOptions) -> Result<Self> {
        options.validate(arm)?;
        let n = arm.segment_count();
        let dof = arm.dof();
        let mut lower = vec![f64::NEG_INFINITY; dof];
        let mut upper = vec![f64::INFINITY; dof];
        let alpha_max: Vec<f64> = arm
            .segments()
            .iter()
            .map(|s| s.limits.alpha_max_eq29())
            .collect();
        let saturable = match (options.coordinates, options.limits) {
            (SolverCoordinates::Joint, Limits::Exact) => {
                for (i, s) in arm.segments().iter().enumerate() {
                    for k in 0..2 {
                        lower[2 * i + k] = s.limits.lower[k];
                        upper[2 * i + k] = s.limits.upper[k];
                    }
                }
                true
            }
            (SolverCoordinates::Equivalent, Limits::Eq29) => {
                for (i, a) in alpha_max.iter().enumerate() {
                    upper[2 * i + 1] = *a;
                }
                true
            }
            _ => false,
        } && options.release_saturated;
        let constrain = options.release_saturated
            && options.coordinates == SolverCoordinates::Equivalent
            && options.limits == Limits::Exact;
        Ok(Tracker {
            arm,
            options,
            cols: vec![[0.0; 6]; dof],
            tcols: vec![[0.0; 6]; dof],
            theta: vec![[0.0; 2]; n],
            q: vec![0.0; dof],
            rate: vec![0.0; dof],
            free: vec![true; dof],
            at_limit: Vec::with_capacity(dof),
            last_fixed: None,
            dtheta: vec![0.0; dof * dof],
            basis: vec![0.0; dof * dof],
            pcols: vec![[0.0; 6]; dof],
            q_probe: vec![0.0; dof],
            theta_probe: vec![[0.0; 2]; n],
            theta_now: vec![[0.0; 2]; n],
            saturated: vec![false; dof],
            constrain,
            lower,
            upper,
            saturable,
            alpha_max,
            frame: Frame::identity(),
            d_o: Vector3::zeros(),
            red: None,
            null_scale: 1.0,
        })
    }

    /// [`Tracker::new`] with secondary objectives and obstacles
    /// ([`Redundancy`]); with an inactive `redundancy` (no weight, no obstacle)
    /// the same as [`Tracker::new`].
    pub fn with_redundancy(
        arm: &'a Arm,
        options: TrackOptions,
        redundancy: Redundancy,
    ) -> Result<Self> {
        let mut t = Tracker::new(arm, options)?;
        redundancy.validate(arm)?;
        if redundancy.is_active() && t.options.coordinates != SolverCoordinates::Joint {
            return Err(Error::invalid(
                "coordinates",
                "equivalent",
                "joint when secondary objectives or obstacles are given",
            ));
        }
        if redundancy.is_active() {
            t.red = Some(Box::new(RedState::new(arm, redundancy)));
        }
        Ok(t)
    }

    /// The secondary objectives and obstacles (`None` for the paper's loop).
    pub fn redundancy(&self) -> Option<&Redundancy> {
        self.red.as_ref().map(|r| &r.spec)
    }

    /// Sets the configuration the `motion` objective pulls towards (a state
    /// in the solver's coordinates); [`Tracker::track`] sets it to the start
    /// pose for the approach and to each node's start for its steps.
    pub fn set_motion_reference(&mut self, x: &[f64]) -> Result<()> {
        self.check_state(x)?;
        if let Some(r) = self.red.as_mut() {
            r.reference.copy_from_slice(x);
        }
        Ok(())
    }

    /// Turns the secondary objectives on or off for the following steps (on
    /// from [`Tracker::new`]). [`Tracker::track`] turns them off for the
    /// approach and on for the first [`OBJECTIVE_FRACTION`] of each node's
    /// steps; obstacles are avoided either way.
    pub fn set_objectives_active(&mut self, on: bool) {
        self.null_scale = if on { 1.0 } else { 0.0 };
    }

    /// Whether the secondary objectives act in the following steps
    /// ([`Tracker::set_objectives_active`]).
    pub fn objectives_active(&self) -> bool {
        self.null_scale != 0.0
    }

    /// The options.
    pub fn options(&self) -> &TrackOptions {
        &self.options
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        self.arm
    }

    /// The start state in the solver's coordinates: [`TrackOptions::start`]
    /// (or the straight arm), mapped by [`Arm::equivalent`] for
    /// [`SolverCoordinates::Equivalent`].
    pub fn initial_state(&self) -> Vec<f64> {
        let theta = self
            .options
            .start
            .clone()
            .unwrap_or_else(|| vec![[0.0; 2]; self.arm.segment_count()]);
        match self.options.coordinates {
            SolverCoordinates::Joint => theta.as_flattened().to_vec(),
            SolverCoordinates::Equivalent => {
                let mut q = vec![0.0; self.arm.dof()];
                self.arm.equivalent_into(&theta, &mut q);
                q
            }
        }
    }

    fn check_state(&self, x: &[f64]) -> Result<()> {
        let what = match self.options.coordinates {
            SolverCoordinates::Joint => "theta flattened: theta_1_1, theta_1_2, ...",
            SolverCoordinates::Equivalent => "q: beta_1, alpha_1, ...",
        };
        crate::error::check_vector("state", x, self.arm.dof(), what)
    }

    /// The real active angles of a state.
    pub fn theta_of(&mut self, x: &[f64]) -> Result<Vec<[f64; 2]>> {
        self.check_state(x)?;
        self.load_theta(x);
        Ok(self.theta.clone())
    }

    /// The equivalent coordinates of a state.
    pub fn q_of(&mut self, x: &[f64]) -> Result<Vec<f64>> {
        self.check_state(x)?;
        match self.options.coordinates {
            SolverCoordinates::Joint => {
                self.load_theta(x);
                self.arm.equivalent_into(&self.theta, &mut self.q);
                Ok(self.q.clone())
            }
            SolverCoordinates::Equivalent => Ok(x.to_vec()),
        }
    }

    /// `self.theta` from a state.
    fn load_theta(&mut self, x: &[f64]) {
        match self.options.coordinates {
            SolverCoordinates::Joint => {
                for (t, c) in self.theta.iter_mut().zip(x.chunks_exact(2)) {
                    *t = [c[0], c[1]];
                }
            }
            SolverCoordinates::Equivalent => self.arm.joint_angles_into(x, &mut self.theta),
        }
    }

    /// Evaluates the model at `x` against `target`: the end frame and the
    /// Jacobian in the solver's coordinates, in the one pass they share, kept
    /// for [`Tracker::update`]. [`SolverCoordinates::Joint`]: the real arm's
    /// walk of [`Arm::fk_joint_jacobian_into`] (its end position and end axis
    /// are those of the equivalent arm, eqs. 22-23; the active angles stay in
    /// `self.theta`); [`SolverCoordinates::Equivalent`]: eqs. 6-12,
    /// [`Arm::fk_jacobian_into`]. The vector of the direction deviation (eqs.
    /// 15-16, the task's rows) is kept too; the errors are
    /// [`Tracker::errors`].
    fn evaluate(&mut self, x: &[f64], target: &Node) {
        self.frame = match self.options.coordinates {
            SolverCoordinates::Joint => {
                self.load_theta(x);
                self.arm.fk_joint_jacobian_into(&self.theta, &mut self.cols)
            }
            SolverCoordinates::Equivalent => self.arm.fk_jacobian_into(x, &mut self.cols),
        };
        self.d_o = direction_deviation(&self.frame.z_axis(), &target.direction);
    }

    /// The errors of the frame of the last [`Tracker::evaluate`] against
    /// `target`.
    fn errors(&self, target: &Node) -> StepErrors {
        StepErrors {
            pos_err: (target.position - self.frame.translation).norm(),
            dir_err: angle_between(&self.frame.z_axis(), &target.direction),
        }
    }

    /// [`Tracker::evaluate`], then [`Tracker::errors`].
    fn evaluate_errors(&mut self, x: &[f64], target: &Node) -> StepErrors {
        self.evaluate(x, target);
        self.errors(target)
    }

    /// The model errors of state `x` against `target`, no step.
    pub fn measure(&mut self, x: &[f64], target: &Node) -> Result<StepErrors> {
        self.check_state(x)?;
        Ok(self.evaluate_errors(x, target))
    }

    /// One Euler step of eq. 19 towards `target` with the tracking gains,
    /// step and solver: returns the equivalent-model errors at `x` before the
    /// step and updates `x` in place. `x` is the state in the solver's
    /// coordinates ([`Tracker::initial_state`]); `target.direction` must be a
    /// unit vector. No allocation.
    pub fn step(&mut self, x: &mut [f64], target: &Node) -> Result<StepErrors> {
        self.check_state(x)?;
        let phase = self.tracking_phase();
        let e = self.evaluate_errors(x, target);
        self.update(x, target, &phase);
        Ok(e)
    }

    fn tracking_phase(&self) -> Phase {
        Phase {
            gains: self.options.gains,
            dt: self.options.dt,
            solver: self.options.solver,
        }
    }

    fn approach_phase(&self) -> Phase {
        let a = &self.options.approach;
        Phase {
            gains: a.gains,
            dt: a.dt,
            solver: a.solver,
        }
    }

    /// Eqs. 13-19 from the frame of the last [`Tracker::evaluate`] at `x`.
    fn update(&mut self, x: &mut [f64], target: &Node, phase: &Phase) {
        // the paper's loop unless an objective acts in this step or there
        // are obstacles
        if self
            .red
            .as_ref()
            .is_some_and(|r| !r.spec.obstacles.is_empty() || self.null_scale != 0.0)
        {
            self.update_redundant(x, target, phase);
            return;
        }
        update_paper_fused(self, x, target, phase)
    }

    /// [`Tracker::update`] without secondary objectives or obstacles: the
    /// paper's loop.
    #[inline(always)]
    fn update_paper(&mut self, x: &mut [f64], target: &Node, phase: &Phase) {
        let e = self.task_rows(target, phase);
        self.free.fill(true);
        self.update_plain(x, e, phase);
    }

    /// The task columns and the desired task velocity `K_p [dp; dO]` (eqs.
    /// 13-16), in the task's rows, from the frame, Jacobian and direction
    /// deviation of the last [`Tracker::evaluate`].
    #[inline(always)]
    fn task_rows(&mut self, target: &Node, phase: &Phase) -> [f64; 6] {
        let a_e = self.frame.z_axis();
        let dp = (target.position - self.frame.translation) * phase.gains.position;
        let d_o = self.d_o * phase.gains.direction;
        let mut e = [dp[0], dp[1], dp[2], d_o[0], d_o[1], d_o[2]];
        match self.options.task {
            Task::Full => self.tcols.copy_from_slice(&self.cols),
            Task::Pointing => {
                let b1 = perpendicular_axis(&a_e);
                let b2 = a_e.cross(&b1);
                for (t, c) in self.tcols.iter_mut().zip(&self.cols) {
                    let w = Vector3::new(c[3], c[4], c[5]);
                    *t = [c[0], c[1], c[2], b1.dot(&w), b2.dot(&w), 0.0];
                }
                e[3] = b1.dot(&d_o);
                e[4] = b2.dot(&d_o);
                e[5] = 0.0;
            }
        }
        e
    }

    /// The rest of [`Tracker::update`] without secondary objectives or
    /// obstacles: the paper's loop.
    #[inline(always)]
    fn update_plain(&mut self, x: &mut [f64], e: [f64; 6], phase: &Phase) {
        match self.options.task {
            Task::Pointing => self.solve_saturating::<5>(x, &e, phase, solve_gram5),
            Task::Full => self.solve_saturating::<6>(x, &e, phase, solve_gram6),
        }
        if self.constrain {
            self.constrain_saturated(x, &e, &phase.solver);
        }
        for (xk, r) in x.iter_mut().zip(&self.rate) {
            *xk += r * phase.dt;
        }
        self.apply_limits(x);
    }

    /// The rates of [`Tracker::update_plain`]: solved with every column, then,
    /// while a coordinate at its limit is driven further out, re-solved
    /// without it (its column's share taken out of `A`, not `A` rebuilt).
    /// Before the last pass only the rates of the coordinates at a limit are
    /// needed, and only they are computed.
    ///
    /// When the only coordinate at a limit is the one the last step took out
    /// (8,531 of the 10,384 steps of the paper scenario), the solve without
    /// it comes first, and the one with every column only if that coordinate
    /// turns out to be released ([`Tracker::driven_out`]).
    #[inline(always)]
    fn solve_saturating<const M: usize>(
        &mut self,
        x: &[f64],
        e: &[f64; 6],
        phase: &Phase,
        solve: GramSolve<M>,
    ) {
        let mut a = gram::<M>(&self.tcols, &self.free);
        if !self.saturable {
            let y = solve(&a, e, &phase.solver);
            rates_of(&y, &self.tcols, &self.free, &mut self.rate);
            return;
        }
        self.at_limit.clear();
        let bounds = self.lower.iter().zip(&self.upper);
        for (k, (&xk, (&lo, &hi))) in x.iter().zip(bounds).enumerate() {
            if xk >= hi || xk <= lo {
                self.at_limit.push(k);
            }
        }
        let damped =
            matches!(phase.solver, RateSolver::DampedLeastSquares { damping } if damping > 0.0);
        let guess = match self.at_limit.as_slice() {
            &[k] if damped && self.last_fixed == Some(k) => Some(k),
            _ => None,
        };
        if let Some(k) = guess {
            // by Sherman-Morrison, with `B = A - t t^T + d2 I` (positive
            // definite) and `u = B^-1 t`, the rate of k with every column is
            // `r / (1 + t . u)`, `t . u >= 0`, where `r` is its rate without
            // it: the same sign, so the same decision as the long way
            let mut a_k = a;
            gram_remove(&mut a_k, &self.tcols[k]);
            let y = solve(&a_k, e, &phase.solver);
            if self.driven_out(x, k, rate_of(&self.tcols[k], &y)) {
                self.free[k] = false;
                rates_of(&y, &self.tcols, &self.free, &mut self.rate);
                return;
            }
        }
        let mut y = solve(&a, e, &phase.solver);
        // at most one pass per coordinate, each checked
        let mut pass = 1;
        while self.fix_saturated(x, &y, &mut a) && pass <= self.free.len() {
            y = solve(&a, e, &phase.solver);
            pass += 1;
        }
        let mut fixed = self.at_limit.iter().filter(|&&k| !self.free[k]);
        self.last_fixed = match (fixed.next(), fixed.next()) {
            (Some(&k), None) => Some(k),
            _ => None,
        };
        rates_of(&y, &self.tcols, &self.free, &mut self.rate);
    }

    /// Whether the rate `r` drives coordinate `k`, at one of its limits,
    /// further out.
    #[inline(always)]
    fn driven_out(&self, x: &[f64], k: usize, r: f64) -> bool {
        (x[k] >= self.upper[k] && r > 0.0) || (x[k] <= self.lower[k] && r < 0.0)
    }

    /// One pass of [`Tracker::solve_saturating`]: fixes the free coordinates
    /// at a limit that the rates of the solve's `y` drive further out, taking
    /// their columns out of `a`; whether there were any.
    #[inline(always)]
    fn fix_saturated<const M: usize>(
        &mut self,
        x: &[f64],
        y: &[f64; M],
        a: &mut [[f64; M]; M],
    ) -> bool {
        let mut changed = false;
        for &k in &self.at_limit {
            if self.free[k] && self.driven_out(x, k, rate_of(&self.tcols[k], y)) {
                self.free[k] = false;
                gram_remove(a, &self.tcols[k]);
                changed = true;
            }
        }
        changed
    }

    /// Equivalent coordinates with exact limits: the real active angles are
    /// functions `theta(q)` of the solver's coordinates, so a real angle at its
    /// limit is the constraint `d theta_k / d q . q_dot = 0` on the rates.
    /// While the rates drive a real angle at a limit further out, its gradient
    /// (a row of `d theta / d q`, by central differences) joins the
    /// constraints and the task is re-solved in their null space:
    /// `q_dot = (J P)^+ e`, `P = I - U^T U` with U an orthonormal basis of the
    /// gradients.
    fn constrain_saturated(&mut self, x: &mut [f64], e: &[f64; 6], solver: &RateSolver) {
        const AT_LIMIT: f64 = 1e-9;
        const H: f64 = 1e-7;
        let arm = self.arm;
        let dof = x.len();
        arm.joint_angles_into(x, &mut self.theta_now);
        let at = |t: &[[f64; 2]], k: usize| -> (bool, bool) {
            let s = &arm.segments()[k / 2].limits;
            let v = t[k / 2][k % 2];
            (
                v >= s.upper[k % 2] - AT_LIMIT,
                v <= s.lower[k % 2] + AT_LIMIT,
            )
        };
        if !(0..dof).any(|k| {
            let (hi, lo) = at(&self.theta_now, k);
            hi || lo
        }) {
            return;
        }
        // d theta / d q by central differences, row k = d theta_k / d q
        for j in 0..dof {
            self.q_probe.copy_from_slice(x);
            self.q_probe[j] = x[j] + H;
            arm.joint_angles_into(&self.q_probe, &mut self.theta_probe);
            for k in 0..dof {
                self.dtheta[k * dof + j] = self.theta_probe[k / 2][k % 2];
            }
            self.q_probe[j] = x[j] - H;
            arm.joint_angles_into(&self.q_probe, &mut self.theta_probe);
            for k in 0..dof {
                let d = self.dtheta[k * dof + j] - self.theta_probe[k / 2][k % 2];
                // theta is continuous; a jump of the wrap is not a rate
                self.dtheta[k * dof + j] = wrap_angle(d) / (2.0 * H);
            }
        }
        self.saturated.fill(false);
        let mut rank = 0;
        for _ in 0..dof {
            let mut added = false;
            for k in 0..dof {
                if self.saturated[k] {
                    continue;
                }
                let (hi, lo) = at(&self.theta_now, k);
                if !(hi || lo) {
                    continue;
                }
                let row = &self.dtheta[k * dof..(k + 1) * dof];
                let td: f64 = row.iter().zip(&self.rate).map(|(a, b)| a * b).sum();
                if !((hi && td > 0.0) || (lo && td < 0.0)) {
                    continue;
                }
                self.saturated[k] = true;
                // Gram-Schmidt against the basis so far
                let (done, rest) = self.basis.split_at_mut(rank * dof);
                let u = &mut rest[..dof];
                u.copy_from_slice(row);
                let norm0 = u.iter().map(|v| v * v).sum::<f64>().sqrt();
                for b in done.chunks_exact(dof) {
                    let d: f64 = b.iter().zip(u.iter()).map(|(a, c)| a * c).sum();
                    for (uv, bv) in u.iter_mut().zip(b) {
                        *uv -= d * bv;
                    }
                }
                let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
                if norm > 1e-9 * norm0 && norm > 0.0 {
                    for uv in u.iter_mut() {
                        *uv /= norm;
                    }
                    rank += 1;
                    added = true;
                }
            }
            if !added {
                break;
            }
            // projected columns: J P = J - sum_u (J u) u^T
            project_columns(&self.tcols, &self.basis[..rank * dof], &mut self.pcols);
            self.free.fill(true);
            match self.options.task {
                Task::Pointing => solve_rates5(&self.pcols, &self.free, e, solver, &mut self.rate),
                Task::Full => solve_rates6(&self.pcols, &self.free, e, solver, &mut self.rate),
            }
        }
    }

    /// Enforces the limits on a state after a step.
    fn apply_limits(&mut self, x: &mut [f64]) {
        let arm = self.arm;
        match (self.options.coordinates, self.options.limits) {
            (SolverCoordinates::Joint, Limits::Exact) => {
                for (c, s) in x.chunks_exact_mut(2).zip(arm.segments()) {
                    let t = s.limits.clamp([c[0], c[1]]);
                    c.copy_from_slice(&t);
                }
            }
            (SolverCoordinates::Equivalent, Limits::Exact) => {
                arm.joint_angles_into(x, &mut self.theta);
                for (t, s) in self.theta.iter_mut().zip(arm.segments()) {
                    *t = s.limits.clamp(*t);
                }
                arm.equivalent_into(&self.theta, x);
            }
            (SolverCoordinates::Joint, Limits::Eq29) => {
                self.load_theta(x);
                arm.equivalent_into(&self.theta, &mut self.q);
                for (qi, amax) in self.q.chunks_exact_mut(2).zip(&self.alpha_max) {
                    qi[1] = qi[1].min(*amax);
                }
                arm.joint_angles_into(&self.q, &mut self.theta);
                x.copy_from_slice(self.theta.as_flattened());
            }
            (SolverCoordinates::Equivalent, Limits::Eq29) => {
                let n = self.alpha_max.len();
                for i in 0..n {
                    if x[2 * i + 1] < 0.0 {
                        // Rz(b) S(-a) = Rz(b + pi) S(a) Rz(-pi)
                        x[2 * i + 1] = -x[2 * i + 1];
                        x[2 * i] += PI;
                        if i + 1 < n {
                            x[2 * i + 2] -= PI;
                        }
                    }
                    x[2 * i + 1] = x[2 * i + 1].min(self.alpha_max[i]);
                }
                for i in 0..n {
                    x[2 * i] = wrap_angle(x[2 * i]);
                }
            }
        }
    }

    /// The approach from `x` to `target`: steps until the model errors are
    /// within the tolerances, the loop stalls (the larger of the two errors,
    /// relative to its tolerance, fell by less than 1 % over 200 steps), or
    /// `approach.max_iterations`. Returns the steps taken and whether it met
    /// the tolerances.
    pub fn approach(&mut self, x: &mut [f64], target: &Node) -> Result<(usize, bool)> {
        self.check_state(x)?;
        Ok(self.approach_unchecked(x, target, &mut Budget::new(None)))
    }

    /// The approach loop; stops early (not converged) once `budget` is
    /// exceeded.
    fn approach_unchecked(
        &mut self,
        x: &mut [f64],
        target: &Node,
        budget: &mut Budget,
    ) -> (usize, bool) {
        const WINDOW: usize = 200;
        let phase = self.approach_phase();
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
            if k % WINDOW == 0 {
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

    /// The approach with restarts ([`ApproachOptions::restarts`]): leaves in
    /// `x` the first converged state, else the one closest to the target (by
    /// the larger error relative to its tolerance). Returns the steps in all,
    /// whether it converged and the restarts used. Stops (not converged) once
    /// `budget` is exceeded.
    fn approach_with_restarts(
        &mut self,
        x: &mut [f64],
        target: &Node,
        budget: &mut Budget,
    ) -> (usize, bool, usize) {
        let (tp, td) = (self.options.tol_pos, self.options.tol_dir);
        let start = x.to_vec();
        let mut best = x.to_vec();
        let mut best_m = f64::INFINITY;
        let mut total = 0;
        let in_reach = (target.position - self.arm.base().translation).norm() <= self.arm.reach();
        // the first restart is from the straight arm, unless the start was
        // that already or the limits exclude it
        let straight_first = self
            .options
            .start
            .as_ref()
            .is_some_and(|s| s.iter().flatten().any(|v| *v != 0.0))
            && self
                .arm
                .segments()
                .iter()
                .all(|s| s.limits.contains([0.0, 0.0]));
        let mut rng = 0x0005_EED0_FA11_u64;
        let attempts = if in_reach {
            self.options.approach.restarts + 1
        } else {
            1
        };
        for attempt in 0..attempts {
            if attempt == 0 {
                x.copy_from_slice(&start);
            } else {
                for (t, s) in self.theta.iter_mut().zip(self.arm.segments()) {
                    for (k, v) in t.iter_mut().enumerate() {
                        *v = if attempt == 1 && straight_first {
                            0.0
                        } else {
                            let u = splitmix(&mut rng);
                            s.limits.lower[k] + (s.limits.upper[k] - s.limits.lower[k]) * u
                        };
                    }
                }
                match self.options.coordinates {
                    SolverCoordinates::Joint => x.copy_from_slice(self.theta.as_flattened()),
                    SolverCoordinates::Equivalent => self.arm.equivalent_into(&self.theta, x),
                }
            }
            let (n, converged) = self.approach_unchecked(x, target, budget);
            total += n;
            if converged && x.iter().all(|v| v.is_finite()) {
                return (total, true, attempt);
            }
            if budget.expired.is_some() {
                return (total, false, attempt);
            }
            if x.iter().all(|v| v.is_finite()) {
                let e = self.evaluate_errors(x, target);
                let m = (e.pos_err / tp).max(e.dir_err / td);
                if m < best_m {
                    best_m = m;
                    best.copy_from_slice(x);
                }
            }
        }
        if best_m.is_finite() {
            x.copy_from_slice(&best);
        } else {
            x.copy_from_slice(&start);
        }
        (total, false, attempts - 1)
    }

    /// Tracks `nodes` (see [`track`]), within [`TrackOptions::time_limit`].
    pub fn track(&mut self, nodes: &[Node]) -> Result<TrackResult> {
        let mut budget = Budget::new(self.options.time_limit);
        let nodes = check_nodes(nodes)?;
        // a run depends on its inputs only, not on an earlier one's last step
        self.last_fixed = None;
        let opts = self.options.clone();
        let arm = self.arm;
        let phase = self.tracking_phase();
        let steps = opts.steps_per_node();
        let mut x = self.initial_state();
        let mut last_good = x.clone();
        let mut failures = Vec::new();
        let mut results = Vec::with_capacity(nodes.len());
        let base = arm.base().translation;
        let reach = arm.reach();
        let start_theta = self.theta_of(&x)?;
        let mut previous = start_theta;
        let spec = self.red.as_ref().map(|r| r.spec.clone());
        let mut manip = Manipulability::new(arm);
        let mut geom = LinkGeometry::new(arm);
        if let Some(r) = self.red.as_mut() {
            r.reference.copy_from_slice(&x);
        }

        // the approach is the paper's (objectives off, obstacle constraints on)
        self.null_scale = 0.0;
        let (approach_iterations, approach_converged, approach_restarts) =
            self.approach_with_restarts(&mut x, &nodes[0], &mut budget);
        if budget.check() {
            self.null_scale = 1.0;
            return Err(budget.error(0, nodes.len()));
        }
        last_good.copy_from_slice(&x);
        let mut total = approach_iterations;
        let mut approach_note = if approach_converged {
            None
        } else {
            Some(format!(
                "approach did not converge ({approach_iterations} steps, {approach_restarts} restarts)"
            ))
        };

        for (i, target) in nodes.iter().enumerate() {
            let mut reasons: Vec<String> = Vec::new();
            let approach_failed = approach_note.take();
            let dist = (target.position - base).norm();
            if dist > reach {
                reasons.push(format!(
                    "out of reach: distance from the base {dist:.6} m > arm reach {reach:.6} m"
                ));
            }
            if let Some(r) = self.red.as_mut() {
                r.reference.copy_from_slice(&x);
                r.blocked_steps = 0;
                r.blocked_closest = None;
            }
            let mut iterations = 0;
            let objective_steps = (OBJECTIVE_FRACTION * steps as f64).ceil() as usize;
            for k in 0..steps {
                if budget.step() {
                    self.null_scale = 1.0;
                    return Err(budget.error(i, nodes.len()));
                }
                self.null_scale = if k < objective_steps { 1.0 } else { 0.0 };
                self.evaluate(&x, target);
                if opts.stop_at_tolerance {
                    let e = self.errors(target);
                    if e.pos_err <= 0.5 * opts.tol_pos && e.dir_err <= 0.5 * opts.tol_dir {
                        break;
                    }
                }
                self.update(&mut x, target, &phase);
                iterations += 1;
            }
            self.null_scale = 1.0;
            total += iterations;
            if x.iter().any(|v| !v.is_finite()) {
                reasons.push("numerical breakdown (non-finite joint values); state reset to the previous node".into());
                x.copy_from_slice(&last_good);
            } else {
                last_good.copy_from_slice(&x);
            }
            // verification on the full chain
            self.load_theta(&x);
            let theta = self.theta.clone();
            let q = match opts.coordinates {
                SolverCoordinates::Joint => {
                    arm.equivalent_into(&theta, &mut self.q);
                    self.q.clone()
                }
                SolverCoordinates::Equivalent => x.clone(),
            };
            let real = arm.fk_joints(&theta)?;
            let position = real.translation;
            let direction = real.z_axis();
            let pos_err = (position - target.position).norm();
            let dir_err = angle_between(&direction, &target.direction);
            let reached = pos_err <= opts.tol_pos && dir_err <= opts.tol_dir;
            // the worst real active angle beyond eq. 28, and how many are
            let mut worst: Option<(f64, usize, usize, f64, f64, f64)> = None;
            let mut beyond = 0;
            for (si, (t, s)) in theta.iter().zip(arm.segments()).enumerate() {
                for (k, &v) in t.iter().enumerate() {
                    let (lo, hi) = (s.limits.lower[k], s.limits.upper[k]);
                    let excess = (lo - v).max(v - hi);
                    if excess > LIMIT_TOLERANCE {
                        beyond += 1;
                        if worst.is_none_or(|w| excess > w.0) {
                            worst = Some((excess, si, k, v, lo, hi));
                        }
                    }
                }
            }
            let within_limits = worst.is_none();
            if let Some((_, si, k, v, lo, hi)) = worst {
                reasons.push(format!(
                    "real joint theta[{si}][{k}] = {:.4} deg outside its limit [{:.4}, {:.4}] deg of eq. 28 ({beyond} active angles beyond their limits)",
                    v.to_degrees(),
                    lo.to_degrees(),
                    hi.to_degrees()
                ));
            }
            // objectives and clearance, on the full chain
            let flat = theta.as_flattened();
            let preferred = spec
                .as_ref()
                .and_then(|s| s.objectives.posture.as_ref())
                .map(|(_, p)| p.as_flattened());
            let objective_values = ObjectiveValues {
                joint_limits: objectives::joint_limit_value(arm, flat),
                posture: match preferred {
                    Some(p) => objectives::rms_difference(flat, p),
                    None => objectives::rms_difference(flat, &vec![0.0; flat.len()]),
                },
                manipulability: manip.evaluate(arm, &theta, None),
                motion: objectives::distance(flat, previous.as_flattened()),
            };
            previous.copy_from_slice(&theta);
            let mut contact = None;
            let clearance = match &spec {
                Some(s) if !s.obstacles.is_empty() => {
                    geom.update(arm, &theta);
                    geom.closest(&s.obstacles, s.avoidance.link_radius)
                }
                _ => None,
            };
            if let (Some(c), Some(s)) = (clearance, &spec) {
                if c.distance < s.avoidance.clearance {
                    reasons.push(format!(
                        "contact: link {} is {:.4e} m from obstacle {} ({}), below the clearance {} m",
                        c.link,
                        c.distance,
                        c.obstacle,
                        s.obstacles[c.obstacle].kind(),
                        s.avoidance.clearance
                    ));
                    contact = Some(c);
                }
            }
            if !reached {
                // the approach only matters if node 0 is missed in the end
                let approach_missed = approach_failed.is_some();
                reasons.extend(approach_failed);
                let mut why = format!("not reached in {iterations} steps:");
                if pos_err > opts.tol_pos {
                    why += &format!(
                        " position error {pos_err:.3e} m > tol_pos {:.3e} m",
                        opts.tol_pos
                    );
                }
                if dir_err > opts.tol_dir {
                    why += &format!(
                        " direction error {dir_err:.3e} rad > tol_dir {:.3e} rad",
                        opts.tol_dir
                    );
                }
                let at_limit = self.joints_at_limits(&theta);
                if at_limit > 0 {
                    why += &format!(" ({at_limit} active angles at their limits)");
                }
                let blocked = self.red.as_ref().is_some_and(|r| r.blocked_steps > 0);
                if at_limit == 0 && !blocked && !approach_missed && dist <= reach {
                    why += &format!(
                        " (no limit or obstacle held it back: a node_time longer than {} s gives each node more steps)",
                        opts.node_time
                    );
                }
                if let (Some(r), Some(s)) = (self.red.as_ref(), &spec) {
                    if let (true, Some(c)) = (r.blocked_steps > 0, r.blocked_closest) {
                        why += &format!(
                            " (held back by obstacles: clearance constraints active in {} of {iterations} steps, {} at the last; closest: link {} at {:.4e} m from obstacle {} ({}))",
                            r.blocked_steps,
                            r.last_active,
                            c.link,
                            c.distance,
                            c.obstacle,
                            s.obstacles[c.obstacle].kind()
                        );
                        contact = contact.or(Some(c));
                    }
                }
                reasons.push(why);
            }
            if !reasons.is_empty() {
                failures.push(Failure {
                    node: i,
                    pos_err,
                    dir_err,
                    reason: reasons.join("; "),
                    contact,
                });
            }
            results.push(NodeResult {
                target: *target,
                q,
                theta,
                position,
                direction,
                pos_err,
                dir_err,
                iterations,
                reached,
                within_limits,
                objectives: objective_values,
                clearance,
            });
            if i + 1 < nodes.len() && budget.check() {
                self.null_scale = 1.0;
                return Err(budget.error(i + 1, nodes.len()));
            }
        }
        let limit_violations = results.iter().filter(|r| !r.within_limits).count();
        let min_clearance = results
            .iter()
            .filter_map(|r| r.clearance)
            .min_by(|a, b| a.distance.total_cmp(&b.distance));
        Ok(TrackResult {
            nodes: results,
            approach_iterations,
            approach_converged,
            approach_restarts,
            limit_violations,
            all_within_limits: limit_violations == 0,
            ok: failures.is_empty(),
            failures,
            node_time: opts.node_time,
            total_iterations: total,
            min_clearance,
        })
    }

    fn joints_at_limits(&self, theta: &[[f64; 2]]) -> usize {
        theta
            .iter()
            .zip(self.arm.segments())
            .map(|(t, s)| {
                (0..2)
                    .filter(|&k| {
                        t[k] >= s.limits.upper[k] - LIMIT_TOLERANCE
                            || t[k] <= s.limits.lower[k] + LIMIT_TOLERANCE
                    })
                    .count()
            })
            .sum()
    }
}

/// Largest Euclidean norm (rad) of the null-space motion of the secondary
/// objectives in one Euler step: `|theta_dot_0| dt` is scaled down to this.
/// It keeps a steep gradient (`ln w` near a singularity, large weights) from
/// throwing the arm about; the task and the limits are not affected.
pub const MAX_NULL_STEP: f64 = 0.01;

/// With obstacles, the largest change (rad) of any active angle in one Euler
/// step: larger rates are scaled down (all together, so their direction is
/// kept). The paper's loop has no such cap.
pub const MAX_JOINT_STEP: f64 = 0.05;

/// With obstacles, how often the rates of a step that would end a
/// link-obstacle pair closer than `clearance` (or closer than it was, for a
/// pair already that close) are solved again with the second-order loss of
/// the distance added to the constraints.
pub const MAX_CORRECTIONS: usize = 3;

/// With obstacles, how often such a step is then halved before it is
/// dropped.
pub const MAX_STEP_HALVINGS: usize = 16;

/// The objectives act during the first `OBJECTIVE_FRACTION` of each node's
/// Euler steps in [`Tracker::track`]; the rest of the node's steps track the
/// task alone, so that the task error the null-space motion leaves (second
/// order in the step, from the curvature of the kinematics) decays before
/// the node is measured. The approach to node 0 runs without them.
pub const OBJECTIVE_FRACTION: f64 = 0.5;

/// The buffers of the secondary objectives and the obstacle constraints.
#[derive(Debug, Clone)]
struct RedState {
    spec: Redundancy,
    objectives_on: bool,
    /// The links at the state (at `geom_at`, if `geom_valid`) and at the
    /// trial step; an accepted trial's become the state's.
    geom: LinkGeometry,
    geom_at: Vec<[f64; 2]>,
    geom_valid: bool,
    trial_geom: LinkGeometry,
    manip: Manipulability,
    /// Null-space rates of the objectives, scratch for gradients.
    z: Vec<f64>,
    grad: Vec<f64>,
    /// The `motion` objective's reference (flat theta).
    reference: Vec<f64>,
    /// Candidate constraints: rows (dof each), bounds, pairs; `ncand` used.
    cand_g: Vec<f64>,
    cand_b: Vec<f64>,
    cand: Vec<Clearance>,
    ncand: usize,
    /// Active constraints (indices into the candidates).
    active: Vec<usize>,
    /// Orthonormal rows spanning the active constraints and the coordinates
    /// of the constrained rates along them.
    basis: Vec<f64>,
    coef: Vec<f64>,
    rate_c: Vec<f64>,
    row: Vec<f64>,
    /// Rates of the joints taken out of the solve (saturated).
    fixed: Vec<f64>,
    /// The rates of the full solve while those of the constraints alone are
    /// found, and the configuration a step would reach.
    full: Vec<f64>,
    trial: Vec<[f64; 2]>,
    /// The distance each candidate would reach in the trial step.
    cand_new: Vec<f64>,
    /// A ball around each obstacle, to skip the pairs that are far apart.
    bounds: Vec<(Vector3<f64>, f64)>,
    /// The closest pair and the number of active constraints of the last step.
    closest: Option<Clearance>,
    last_active: usize,
    /// Steps with an active constraint since the last reset, and the closest
    /// pair in them.
    blocked_steps: usize,
    blocked_closest: Option<Clearance>,
}

impl RedState {
    fn new(arm: &Arm, spec: Redundancy) -> Self {
        let dof = arm.dof();
        let pairs = (arm.axis_count() / 2) * spec.obstacles.len();
        RedState {
            objectives_on: spec.objectives.is_active(),
            geom: LinkGeometry::new(arm),
            geom_at: vec![[0.0; 2]; arm.segment_count()],
            geom_valid: false,
            trial_geom: LinkGeometry::new(arm),
            manip: Manipulability::new(arm),
            z: vec![0.0; dof],
            grad: vec![0.0; dof],
            reference: vec![0.0; dof],
            cand_g: vec![0.0; pairs * dof],
            cand_b: vec![0.0; pairs],
            cand: vec![
                Clearance {
                    distance: 0.0,
                    link: 0,
                    obstacle: 0
                };
                pairs
            ],
            ncand: 0,
            active: Vec::with_capacity(dof),
            basis: vec![0.0; dof * dof],
            coef: vec![0.0; dof],
            rate_c: vec![0.0; dof],
            row: vec![0.0; dof],
            fixed: vec![0.0; dof],
            full: vec![0.0; dof],
            trial: vec![[0.0; 2]; arm.segments().len()],
            cand_new: vec![0.0; pairs],
            bounds: spec.obstacles.iter().map(|o| o.bounding_sphere()).collect(),
            closest: None,
            last_active: 0,
            blocked_steps: 0,
            blocked_closest: None,
            spec,
        }
    }

    /// `z = -sum weight grad h` of the objectives at `theta`, scaled to at most
    /// [`MAX_NULL_STEP`] per step.
    fn objective_rates(&mut self, arm: &Arm, theta: &[[f64; 2]], dt: f64, scale: f64) {
        self.z.fill(0.0);
        if !self.objectives_on || scale == 0.0 {
            return;
        }
        let flat = theta.as_flattened();
        let o = &self.spec.objectives;
        if o.joint_limits > 0.0 {
            objectives::joint_limit_gradient(arm, flat, &mut self.grad);
            for (z, g) in self.z.iter_mut().zip(&self.grad) {
                *z -= o.joint_limits * g;
            }
        }
        if let Some((w, post)) = &o.posture {
            if *w > 0.0 {
                for ((z, t), p) in self.z.iter_mut().zip(flat).zip(post.as_flattened()) {
                    *z -= w * (t - p);
                }
            }
        }
        if o.manipulability > 0.0 {
            self.manip.evaluate(arm, theta, Some(&mut self.grad));
            for (z, g) in self.z.iter_mut().zip(&self.grad) {
                *z += o.manipulability * g;
            }
        }
        if o.motion > 0.0 {
            for ((z, t), r) in self.z.iter_mut().zip(flat).zip(&self.reference) {
                *z -= o.motion * (t - r);
            }
        }
        for z in &mut self.z {
            *z *= scale;
        }
        let n = self.z.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !n.is_finite() {
            self.z.fill(0.0);
        } else if n * dt > MAX_NULL_STEP {
            let k = MAX_NULL_STEP / (n * dt);
            for z in &mut self.z {
                *z *= k;
            }
        }
    }

    /// The clearances at `theta`; the pairs closer than `clearance +
    /// activation` become candidate constraints
    /// `grad(d) . theta_dot >= -gain (d - clearance - margin)`.
    fn collect_constraints(&mut self, arm: &Arm, theta: &[[f64; 2]]) {
        self.ncand = 0;
        self.closest = None;
        if self.spec.obstacles.is_empty() {
            return;
        }
        let dof = self.z.len();
        let av = self.spec.avoidance;
        let hold = av.clearance + av.margin;
        // the links of an accepted trial step are those of the state
        let (at, now) = (self.geom_at.as_flattened(), theta.as_flattened());
        let same = at.iter().zip(now).all(|(a, b)| a.to_bits() == b.to_bits());
        if !(self.geom_valid && same) {
            self.geom.update(arm, theta);
            self.geom_at.copy_from_slice(theta);
            self.geom_valid = true;
        }
        for k in 0..self.geom.links() {
            let (p0, p1) = self.geom.link(k);
            let (mid, half) = ((p0 + p1) * 0.5, 0.5 * (p1 - p0).norm());
            for (j, o) in self.spec.obstacles.iter().enumerate() {
                // a lower bound of the clearance from the bounding balls
                let (bc, br) = self.bounds[j];
                let low = (mid - bc).norm() - half - br - av.link_radius;
                if low >= hold + av.activation && self.closest.is_some_and(|b| low >= b.distance) {
                    continue;
                }
                let c = self.geom.contact(k, o, av.link_radius);
                let pair = Clearance {
                    distance: c.distance,
                    link: k,
                    obstacle: j,
                };
                if self.closest.is_none_or(|b| c.distance < b.distance) {
                    self.closest = Some(pair);
                }
                if c.distance < hold + av.activation {
                    let n = self.ncand;
                    self.geom.gradient(
                        k,
                        &c.point,
                        &c.normal,
                        &mut self.cand_g[n * dof..(n + 1) * dof],
                    );
                    self.cand_b[n] = -av.gain * (c.distance - hold);
                    self.cand[n] = pair;
                    self.ncand += 1;
                }
            }
        }
    }
}

impl RedState {
    /// By how much `rate` falls short of candidate `c`: `b_c - g_c . rate`
    /// (> 0: violated), and what is let pass: round-off, and as much as
    /// would move the damper's target by a thousandth of the margin.
    fn shortfall_tol(&self, c: usize, rate: &[f64]) -> (f64, f64) {
        let dof = rate.len();
        let g = &self.cand_g[c * dof..(c + 1) * dof];
        let (mut gd, mut size) = (0.0, 0.0);
        for (a, r) in g.iter().zip(rate) {
            gd += a * r;
            size += (a * r).abs();
        }
        let b = self.cand_b[c];
        let av = &self.spec.avoidance;
        (b - gd, 1e-9 * (b.abs() + size) + 1e-3 * av.gain * av.margin)
    }

    fn shortfall(&self, c: usize, rate: &[f64]) -> f64 {
        self.shortfall_tol(c, rate).0
    }

    /// With obstacles, the factor (<= 1) that scales `rate` so that no
    /// joint moves more than [`MAX_JOINT_STEP`] in a step of `dt` (the task
    /// solved in the null space of the constraints can be near-singular,
    /// where the damped least squares rates become large), and no point of
    /// the arm more than half the activation distance (so that no link
    /// crosses the band where the constraints act in one step); 1 without.
    fn step_scale(&self, rate: &[f64], dt: f64) -> f64 {
        let mut k = 1.0;
        if !self.spec.obstacles.is_empty() {
            let top = rate.iter().fold(0.0f64, |m, r| m.max(r.abs())) * dt;
            if top > MAX_JOINT_STEP {
                k = MAX_JOINT_STEP / top;
            }
            let band = 0.5 * self.spec.avoidance.activation;
            // the walk's speeds only where the bound does not settle it
            if self.geom.point_speed_bound(rate) * dt * k > band {
                let reach = self.geom.max_point_speed(rate) * dt * k;
                if reach > band {
                    k *= band / reach;
                }
            }
        }
        k
    }

    /// Whether `rate` violates a candidate constraint beyond round-off.
    fn violates(&self, rate: &[f64]) -> bool {
        (0..self.ncand).any(|c| {
            let (v, tol) = self.shortfall_tol(c, rate);
            v > tol
        })
    }

    /// The largest `s` in [0, 1] for which `rate + s (full - rate)` meets
    /// every candidate constraint that `rate` meets, and falls short of the
    /// others by no more than `rate` does.
    fn blend_factor(&self, rate: &[f64]) -> f64 {
        let mut s = 1.0f64;
        for c in 0..self.ncand {
            let (a, tol) = self.shortfall_tol(c, rate);
            let (f, _) = self.shortfall_tol(c, &self.full);
            // shortfalls: -a at s = 0, -f at s = 1 (as excesses a, f below)
            let (a, f) = (-a, -f);
            let lo = a.min(0.0) - tol;
            if f < lo {
                s = s.min((a - lo) / (a - f));
            }
        }
        s.clamp(0.0, 1.0)
    }

    /// Whether the configuration in `trial` keeps every link-obstacle pair
    /// at least `clearance` apart, or, for a pair that was closer at the
    /// start of the step (a candidate), no closer than then. The new
    /// distances of the candidates that fail go to `cand_new` (others: inf).
    fn keeps_clearance(&mut self, arm: &Arm) -> bool {
        let av = self.spec.avoidance;
        self.trial_geom.update(arm, &self.trial);
        let mut ok = true;
        // the candidates are in link-major order, as the pairs below
        let mut next = 0;
        for k in 0..self.trial_geom.links() {
            let (p0, p1) = self.trial_geom.link(k);
            let (mid, half) = ((p0 + p1) * 0.5, 0.5 * (p1 - p0).norm());
            for (j, o) in self.spec.obstacles.iter().enumerate() {
                let mut need = av.clearance;
                let mut slot = None;
                if next < self.ncand && self.cand[next].link == k && self.cand[next].obstacle == j {
                    need = need.min(self.cand[next].distance);
                    self.cand_new[next] = f64::INFINITY;
                    slot = Some(next);
                    next += 1;
                }
                let need = need - 1e-12;
                let (bc, br) = self.bounds[j];
                if (mid - bc).norm() - half - br - av.link_radius >= need {
                    continue;
                }
                let d = self.trial_geom.contact(k, o, av.link_radius).distance;
                if d < need {
                    ok = false;
                    if let Some(c) = slot {
                        self.cand_new[c] = d;
                    }
                }
            }
        }
        ok
    }

    /// The trial step was taken: its links are the state's.
    fn accept_trial(&mut self) {
        std::mem::swap(&mut self.geom, &mut self.trial_geom);
        self.geom_at.copy_from_slice(&self.trial);
        self.geom_valid = true;
    }

    /// After a step of `h * rate` that failed [`RedState::keeps_clearance`]:
    /// every failing candidate asks in addition for what the curvature of
    /// the distance lost over the step (its linear prediction minus the
    /// distance reached, per second). Whether any did.
    fn correct(&mut self, rate: &[f64], h: f64) -> bool {
        let dof = rate.len();
        let mut any = false;
        for c in 0..self.ncand {
            let d_new = self.cand_new[c];
            if !d_new.is_finite() {
                continue;
            }
            let g = &self.cand_g[c * dof..(c + 1) * dof];
            let gd: f64 = g.iter().zip(rate).map(|(a, r)| a * r).sum();
            let lost = self.cand[c].distance + h * gd - d_new;
            if lost > 0.0 {
                self.cand_b[c] += lost / h;
                any = true;
            }
        }
        any
    }
}

impl Tracker<'_> {
    /// One step with secondary objectives and obstacle constraints, by
    /// priority: (1) the active clearance constraints, (2) the task in their
    /// null space, (3) the objectives in the null space of both; joints at a
    /// limit that the rates drive further out are taken out of all three
    /// (as in the paper's loop), and the clamp of eq. 28 follows the step.
    fn update_redundant(&mut self, x: &mut [f64], target: &Node, phase: &Phase) {
        let e = self.task_rows(target, phase);
        let Some(mut red) = self.red.take() else {
            return;
        };
        red.objective_rates(self.arm, &self.theta, phase.dt, self.null_scale);
        red.collect_constraints(self.arm, &self.theta);
        let mut k = self.redundant_rates(x, &e, phase, &mut red);
        if red.last_active > 0 {
            red.blocked_steps += 1;
            if let Some(c) = red.closest {
                if red.blocked_closest.is_none_or(|b| c.distance < b.distance) {
                    red.blocked_closest = Some(c);
                }
            }
        }
        if !red.spec.obstacles.is_empty() {
            // the constraints are linear, the distances are not: the step
            // (after the clamp of the limits) is measured; where it would end
            // a pair closer than the clearance (or than it was, for a pair
            // already closer) the constraints ask in addition for what the
            // curvature lost (a second-order correction) and the rates are
            // solved again, then the step is halved; no step at all if none
            // is accepted
            let (mut corrections, mut halvings) = (0, 0);
            loop {
                for ((t, xk), r) in red
                    .trial
                    .as_flattened_mut()
                    .iter_mut()
                    .zip(x.iter())
                    .zip(&self.rate)
                {
                    *t = xk + k * r * phase.dt;
                }
                self.apply_limits(red.trial.as_flattened_mut());
                if red.keeps_clearance(self.arm) {
                    x.copy_from_slice(red.trial.as_flattened());
                    red.accept_trial();
                    self.red = Some(red);
                    return;
                }
                if corrections < MAX_CORRECTIONS && k > 0.0 && red.correct(&self.rate, k * phase.dt)
                {
                    corrections += 1;
                    k = self.redundant_rates(x, &e, phase, &mut red);
                } else if halvings < MAX_STEP_HALVINGS {
                    halvings += 1;
                    k *= 0.5;
                } else {
                    k = 0.0;
                    break;
                }
            }
        }
        self.red = Some(red);
        for (xk, r) in x.iter_mut().zip(&self.rate) {
            *xk += k * r * phase.dt;
        }
        self.apply_limits(x);
    }

    /// The rates of a step with obstacles into `self.rate`, and the factor
    /// (<= 1, [`RedState::step_scale`]) the step is scaled by.
    fn redundant_rates(
        &mut self,
        x: &[f64],
        e: &[f64; 6],
        phase: &Phase,
        red: &mut RedState,
    ) -> f64 {
        self.constrained_rates(x, e, phase, red, true);
        // a step that will be scaled down is scaled in the task first and
        // solved again: the joints saturate, and the constraints are met,
        // at the step actually taken
        let k = red.step_scale(&self.rate, phase.dt);
        if k < 1.0 {
            let ek = e.map(|v| v * k);
            self.constrained_rates(x, &ek, phase, red, true);
        }
        red.last_active = red.active.len();
        if red.violates(&self.rate) {
            // the saturated joints left too few free ones for the
            // constraints (or a dependent active row was dropped): blend
            // towards the rates of the constraints alone, as far as every
            // candidate holds (task scaling)
            red.full.copy_from_slice(&self.rate);
            self.constrained_rates(x, e, phase, red, false);
            let s = red.blend_factor(&self.rate);
            for (r, f) in self.rate.iter_mut().zip(&red.full) {
                *r += s * (f - *r);
            }
        }
        red.step_scale(&self.rate, phase.dt)
    }

    /// The active-set loop: the prioritised rates into `self.rate`, with
    /// the joints that would cross a limit in this step saturated and the
    /// violated candidate constraints added one at a time. Without `task`,
    /// the rates of the constraints (and the saturated joints) alone.
    fn constrained_rates(
        &mut self,
        x: &[f64],
        e: &[f64; 6],
        phase: &Phase,
        red: &mut RedState,
        task: bool,
    ) {
        let dof = x.len();
        self.free.fill(true);
        red.fixed.fill(0.0);
        red.active.clear();
        let passes = 2 * dof + 2;
        for _ in 0..passes {
            self.solve_prioritised(e, &phase.solver, red, task);
            let mut changed = false;
            if self.saturable {
                // saturation in the null space: a joint whose rate would take
                // it beyond its limit within this step is given the rate that
                // reaches the limit (0 at the limit) and the rest re-solved
                let bounds = self.lower.iter().zip(&self.upper);
                for ((((f, fx), &r), &xk), (&lo, &hi)) in self
                    .free
                    .iter_mut()
                    .zip(red.fixed.iter_mut())
                    .zip(&self.rate)
                    .zip(x.iter())
                    .zip(bounds)
                {
                    let (rlo, rhi) = ((lo - xk) / phase.dt, (hi - xk) / phase.dt);
                    if *f && (r > rhi || r < rlo) {
                        *f = false;
                        *fx = if r > rhi { rhi.max(0.0) } else { rlo.min(0.0) };
                        changed = true;
                    }
                }
            }
            if !changed && red.active.len() < dof {
                let mut worst: Option<usize> = None;
                let mut worst_v = 0.0;
                for c in 0..red.ncand {
                    if red.active.contains(&c) {
                        continue;
                    }
                    let v = red.shortfall(c, &self.rate);
                    if v > 1e-12 * (1.0 + red.cand_b[c].abs()) && v > worst_v {
                        worst_v = v;
                        worst = Some(c);
                    }
                }
                if let Some(c) = worst {
                    red.active.push(c);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }

    /// The prioritised rates for the current free set and active constraints
    /// into `self.rate`.
    fn solve_prioritised(
        &mut self,
        e: &[f64; 6],
        solver: &RateSolver,
        red: &mut RedState,
        task: bool,
    ) {
        let dof = self.rate.len();
        // (1) orthonormal basis of the active rows (free columns), and the
        // least-norm rates that meet them: g_i . rate_c = b_i
        let mut rank = 0;
        for &c in &red.active {
            let g = &red.cand_g[c * dof..(c + 1) * dof];
            // what the saturated joints already do
            let mut rhs = red.cand_b[c];
            for ((r, &gk), (&f, &fx)) in red
                .row
                .iter_mut()
                .zip(g)
                .zip(self.free.iter().zip(&red.fixed))
            {
                *r = if f { gk } else { 0.0 };
                if !f {
                    rhs -= gk * fx;
                }
            }
            let norm0 = red.row.iter().map(|v| v * v).sum::<f64>().sqrt();
            for j in 0..rank {
                let u = &red.basis[j * dof..(j + 1) * dof];
                let d: f64 = u.iter().zip(&red.row).map(|(a, b)| a * b).sum();
                for (r, uv) in red.row.iter_mut().zip(u) {
                    *r -= d * uv;
                }
                rhs -= d * red.coef[j];
            }
            let norm = red.row.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > 1e-9 * norm0 && norm > 0.0 {
                let u = &mut red.basis[rank * dof..(rank + 1) * dof];
                for (uv, r) in u.iter_mut().zip(&red.row) {
                    *uv = r / norm;
                }
                red.coef[rank] = rhs / norm;
                rank += 1;
            }
        }
        red.rate_c.fill(0.0);
        for j in 0..rank {
            let u = &red.basis[j * dof..(j + 1) * dof];
            for (r, uv) in red.rate_c.iter_mut().zip(u) {
                *r += red.coef[j] * uv;
            }
        }
        // (2) the task in the null space of the constraints: columns of J P
        // with P = I - U^T U, and what the constrained rates already do
        project_columns(&self.tcols, &red.basis[..rank * dof], &mut self.pcols);
        let mut e2 = *e;
        for ((t, &f), &fx) in self.tcols.iter().zip(&self.free).zip(&red.fixed) {
            if !f && fx != 0.0 {
                for r in 0..6 {
                    e2[r] -= t[r] * fx;
                }
            }
        }
        if rank > 0 {
            for (t, rc) in self.tcols.iter().zip(&red.rate_c) {
                for r in 0..6 {
                    e2[r] -= t[r] * rc;
                }
            }
        }
        match self.options.task {
            _ if !task => self.rate.fill(0.0),
            Task::Pointing => solve_rates5(&self.pcols, &self.free, &e2, solver, &mut self.rate),
            Task::Full => solve_rates6(&self.pcols, &self.free, &e2, solver, &mut self.rate),
        }
        // (3) the objectives in the null space of both
        if task && red.objectives_on && self.null_scale != 0.0 {
            red.row.copy_from_slice(&red.z);
            for b in red.basis[..rank * dof].chunks_exact(dof) {
                let d: f64 = b
                    .iter()
                    .zip(&red.row)
                    .zip(&self.free)
                    .map(|((u, z), f)| if *f { u * z } else { 0.0 })
                    .sum();
                for (z, u) in red.row.iter_mut().zip(b) {
                    *z -= d * u;
                }
            }
            match self.options.task {
                Task::Pointing => project_out5(&self.pcols, &self.free, &mut red.row),
                Task::Full => project_out6(&self.pcols, &self.free, &mut red.row),
            }
            for (r, z) in self.rate.iter_mut().zip(&red.row) {
                *r += z;
            }
        }
        if rank > 0 {
            for (r, c) in self.rate.iter_mut().zip(&red.rate_c) {
                *r += c;
            }
        }
        for ((r, &f), &fx) in self.rate.iter_mut().zip(&self.free).zip(&red.fixed) {
            if !f {
                *r = fx;
            }
        }
    }
}

/// SplitMix64, uniform in [0, 1): the seeded restarts of the approach.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Checks the nodes (1..=[`MAX_NODES`], finite positions, finite non-zero
/// directions) and returns them with unit directions.
fn check_nodes(nodes: &[Node]) -> Result<Vec<Node>> {
    if nodes.is_empty() {
        return Err(Error::invalid("nodes (count)", 0, ">= 1"));
    }
    if nodes.len() > MAX_NODES {
        return Err(Error::invalid(
            "nodes (count)",
            nodes.len(),
            format!("<= {MAX_NODES}"),
        ));
    }
    nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            check_finite(&format!("nodes[{i}].position"), n.position.as_slice())?;
            Ok(Node {
                position: n.position,
                direction: unit(&format!("nodes[{i}].direction"), &n.direction)?,
            })
        })
        .collect()
}

/// Tracks `nodes` with the arm: the approach from the start pose to node 0,
/// then at every node the Euler steps of eqs. 13-19 for `node_time` (or until
/// the tolerance, [`TrackOptions::stop_at_tolerance`]), then the full-chain
/// check of the node.
///
/// Returns `Err` for invalid input (options, nodes) and, with
/// [`TrackOptions::time_limit`], for a run that exceeds its wall-clock budget
/// ([`Error::TimeLimit`]). A node that is not reached, lies out of reach, or
/// has a real joint outside eq. 28 is listed in [`TrackResult::failures`] and
/// makes [`TrackResult::ok`] false; every loop is bounded.
pub fn track(arm: &Arm, nodes: &[Node], options: &TrackOptions) -> Result<TrackResult> {
    Tracker::new(arm, options.clone())?.track(nodes)
}

/// [`track`] with secondary objectives and obstacles ([`Redundancy`]): the
/// same loop, with the rates solved by priority (clearance constraints, the
/// task, the objectives); a node whose closest link is nearer an obstacle
/// than [`Avoidance::clearance`](crate::Avoidance::clearance) fails, as does a node the constraints keep
/// the arm from reaching. With `Redundancy::default()` it is [`track`].
pub fn track_with(
    arm: &Arm,
    nodes: &[Node],
    options: &TrackOptions,
    redundancy: &Redundancy,
) -> Result<TrackResult> {
    Tracker::with_redundancy(arm, options.clone(), redundancy.clone())?.track(nodes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rates of the paper's loop the long way: every rate computed in
    /// every pass, every coordinate checked.
    fn reference_rates(t: &mut Tracker<'_>, x: &[f64], node: &Node) -> Vec<f64> {
        t.evaluate(x, node);
        let phase = t.tracking_phase();
        let e = t.task_rows(node, &phase);
        match t.options.task {
            Task::Pointing => reference_passes::<5>(t, x, &e, &phase, solve_gram5),
            Task::Full => reference_passes::<6>(t, x, &e, &phase, solve_gram6),
        }
    }

    fn reference_passes<const M: usize>(
        t: &Tracker<'_>,
        x: &[f64],
        e: &[f64; 6],
        phase: &Phase,
        solve: GramSolve<M>,
    ) -> Vec<f64> {
        let dof = x.len();
        let mut free = vec![true; dof];
        let mut rate = vec![0.0; dof];
        let mut a = gram::<M>(&t.tcols, &free);
        for _ in 0..=dof {
            rates_of(&solve(&a, e, &phase.solver), &t.tcols, &free, &mut rate);
            let mut changed = false;
            for k in 0..dof {
                let out =
                    (x[k] >= t.upper[k] && rate[k] > 0.0) || (x[k] <= t.lower[k] && rate[k] < 0.0);
                if free[k] && out {
                    free[k] = false;
                    gram_remove(&mut a, &t.tcols[k]);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        rate
    }

    /// One step of `t` from `x` towards `node`: its rates are those of
    /// [`reference_rates`] bit for bit. Leaves `t` and `x` stepped.
    fn check_saturating_step(t: &mut Tracker<'_>, x: &mut [f64], node: &Node, what: &str) {
        let reference = reference_rates(&mut t.clone(), x, node);
        t.step(x, node).expect("valid state");
        let bits = |v: &[f64]| v.iter().map(|r| r.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&t.rate),
            bits(&reference),
            "{what}: not the long way's rates"
        );
    }

    #[test]
    fn the_saturating_solve_is_the_long_way() {
        let arm = Arm::paper();
        let nodes = crate::paper_arc();
        for task in [Task::Pointing, Task::Full] {
            let options = TrackOptions {
                task,
                ..TrackOptions::default()
            };
            let mut t = Tracker::new(&arm, options).expect("valid options");
            let mut x = t.initial_state();
            t.approach(&mut x, &nodes[0]).expect("valid state");
            let mut saturated = 0;
            for i in 0..1500 {
                let node = &nodes[(i / 100) % nodes.len()];
                check_saturating_step(&mut t, &mut x, node, &format!("{task:?}, step {i}"));
                if t.free.contains(&false) {
                    saturated += 1;
                }
            }
            // the loop does saturate
            assert!(saturated > 500, "{task:?}: {saturated}");
            // states with many coordinates at a limit, some driven inwards
            let mut next = crate::math::simd::test_numbers(0x0005_eed0_fa11);
            for trial in 0..300 {
                for (xk, (&lo, &hi)) in x.iter_mut().zip(t.lower.iter().zip(&t.upper)) {
                    let u = next();
                    *xk = if u < -0.3 {
                        lo
                    } else if u > 0.3 {
                        hi
                    } else {
                        0.5 * (lo + hi) + u * (hi - lo)
                    };
                }
                let node = &nodes[(trial * 7) % nodes.len()];
                check_saturating_step(&mut t, &mut x, node, &format!("{task:?}, trial {trial}"));
            }
            // one coordinate at a limit, taken out in the last step: the
            // solve without it first, kept if the coordinate is still driven
            // out, else the long way
            let (mut kept, mut released) = (0, 0);
            for trial in 0..300 {
                let k = trial % x.len();
                for (xk, (&lo, &hi)) in x.iter_mut().zip(t.lower.iter().zip(&t.upper)) {
                    *xk = 0.5 * (lo + hi) + 0.4 * next() * (hi - lo);
                }
                x[k] = if trial % 3 == 0 {
                    t.lower[k]
                } else {
                    t.upper[k]
                };
                t.last_fixed = Some(k);
                let node = &nodes[(trial * 13) % nodes.len()];
                check_saturating_step(
                    &mut t,
                    &mut x,
                    node,
                    &format!("{task:?}, one at a limit, trial {trial}"),
                );
                if t.free[k] {
                    released += 1;
                } else {
                    kept += 1;
                }
            }
            assert!(
                kept > 50 && released > 50,
                "{task:?}: {kept} kept, {released} released"
            );
        }
    }
}
