//! What can be set: the coordinates, task rows, rate solver, joint limits,
//! gains and steps of the resolved-rate loop (eqs. 13-19), their defaults
//! (the paper scenario) and their checks.

use crate::arm::Arm;
use crate::error::{short, Error, Result};

/// Largest number of Euler steps per node (`node_time / dt`) and of approach
/// iterations.
pub const MAX_ITERATIONS: usize = 10_000_000;

/// Largest [`ApproachOptions::restarts`].
pub const MAX_RESTARTS: usize = 1000;

/// Largest `K dt` of a gain `K` and an Euler step `dt` (exclusive): one Euler
/// step of eq. 19 scales the task error by `1 - K dt` to first order, so the
/// loop overshoots for `K dt > 1` and diverges for `K dt >= 2`.
pub const MAX_GAIN_STEP: f64 = 2.0;

/// Tolerance (rad) of the joint-limit checks of the results: a real active
/// angle counts as within its limit up to this much beyond it (round-off of
/// the mapping).
pub const LIMIT_TOLERANCE: f64 = 1e-12;

/// An option whose value is one of a few names, as the task file, the
/// command line and Python spell it.
pub trait Choice: Sized + Copy + 'static {
    /// The option's name, e.g. `coordinates`.
    const OPTION: &'static str;
    /// Every value with its name.
    const CHOICES: &'static [(&'static str, Self)];

    /// The names, in order.
    fn names() -> Vec<&'static str> {
        Self::CHOICES.iter().map(|(n, _)| *n).collect()
    }

    /// The value named `name`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option and listing the names.
    fn parse(name: &str) -> Result<Self> {
        match Self::CHOICES.iter().find(|(n, _)| *n == name) {
            Some((_, v)) => Ok(*v),
            None => Err(Error::invalid(
                Self::OPTION,
                format!("{name:?}"),
                format!("one of {:?}", Self::names()),
            )),
        }
    }
}

/// Which variables the resolved-rate loop integrates (eq. 19).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverCoordinates {
    /// The real arm's active angles `theta = (theta_i1, theta_i2)`, N pairs
    /// stored flat; end frame and chain-rule Jacobian from one walk
    /// ([`Arm::fk_joint_jacobian_into`]). Regular at the straight pose.
    #[default]
    Joint,
    /// The paper's equivalent coordinates `q = (beta_i, alpha_i)`; Jacobian
    /// of eqs. 7-12 ([`Arm::jacobian`]). Its beta columns vanish at the
    /// straight pose (`docs/tracking.md`, "Two solver coordinates").
    Equivalent,
}

impl Choice for SolverCoordinates {
    const OPTION: &'static str = "coordinates";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("joint", SolverCoordinates::Joint),
        ("equivalent", SolverCoordinates::Equivalent),
    ];
}

/// Which end-velocity components the rates must produce (the rows of the
/// task, eq. 17).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TaskRows {
    /// 5 rows: the linear velocity and the two angular components
    /// perpendicular to the end axis `a_e`; the roll about `a_e` is free, as
    /// the paper tracks the direction only (section IV.A).
    #[default]
    Pointing,
    /// 6 rows, as printed in eqs. 17-18: the roll rate is commanded to zero.
    Full,
}

impl Choice for TaskRows {
    const OPTION: &'static str = "task";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("pointing", TaskRows::Pointing), ("full", TaskRows::Full)];
}

/// The former name of [`TaskRows`].
#[deprecated(note = "renamed TaskRows")]
pub type Task = TaskRows;

/// How the joint rates are resolved from the desired end velocity (eq. 18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateSolver {
    /// `J^+ = J^T (J J^T)^+`, the Moore-Penrose pseudo-inverse of eq. 18;
    /// eigenvalues below [`crate::tracking::PINV_TOLERANCE`] times the
    /// largest are dropped.
    PseudoInverse,
    /// Damped least squares `J^T (J J^T + lambda^2 I)^-1` with a constant
    /// `lambda` (m for the position rows, rad for the angular rows); the
    /// pseudo-inverse where `J J^T + lambda^2 I` is singular.
    DampedLeastSquares {
        /// `lambda` (>= 0, finite).
        damping: f64,
    },
    /// Damped least squares with the damping of Maciejewski and Chiaverini:
    /// `lambda^2 = max_damping^2 (1 - (sigma_min / threshold)^2)` while the
    /// smallest singular value `sigma_min` is below `threshold`, else 0.
    AdaptiveDamping {
        /// Largest damping, at `sigma_min = 0` (>= 0, finite).
        max_damping: f64,
        /// Singular value below which damping starts (> 0, finite).
        threshold: f64,
    },
}

impl RateSolver {
    /// The names of the solvers: `dls`, `pinv`, `adaptive`.
    pub const NAMES: [&'static str; 3] = ["dls", "pinv", "adaptive"];

    /// The default damping of `dls` (m or rad).
    pub const DAMPING: f64 = 1e-4;
    /// The default `max_damping` of `adaptive`.
    pub const MAX_DAMPING: f64 = 0.05;
    /// The default `threshold` of `adaptive`.
    pub const THRESHOLD: f64 = 0.05;

    /// The name of this solver (one of [`RateSolver::NAMES`]).
    pub fn name(&self) -> &'static str {
        match self {
            RateSolver::DampedLeastSquares { .. } => "dls",
            RateSolver::PseudoInverse => "pinv",
            RateSolver::AdaptiveDamping { .. } => "adaptive",
        }
    }

    /// The solver `name` with its parameters (defaults where `None`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a name not in [`RateSolver::NAMES`].
    pub fn from_name(
        name: &str,
        damping: Option<f64>,
        max_damping: Option<f64>,
        threshold: Option<f64>,
    ) -> Result<Self> {
        match name {
            "dls" => Ok(RateSolver::DampedLeastSquares {
                damping: damping.unwrap_or(Self::DAMPING),
            }),
            "pinv" => Ok(RateSolver::PseudoInverse),
            "adaptive" => Ok(RateSolver::AdaptiveDamping {
                max_damping: max_damping.unwrap_or(Self::MAX_DAMPING),
                threshold: threshold.unwrap_or(Self::THRESHOLD),
            }),
            _ => Err(Error::invalid(
                "solver",
                format!("{name:?}"),
                format!("one of {:?}", Self::NAMES),
            )),
        }
    }
}

/// Which joint limits the loop enforces at every step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Limits {
    /// The exact per-axis limits of eq. 28 on the real active angles.
    #[default]
    Exact,
    /// The paper's box of eq. 29 on the equivalent coordinates only:
    /// `0 <= alpha_i <=` [`crate::JointLimits::paper_alpha_max`] (21.09 deg
    /// for +-15 deg), `beta_i` in `(-pi, pi]`. It holds configurations whose
    /// real joints exceed eq. 28; [`crate::TrackResult::limit_violations`]
    /// counts the nodes where that happened.
    PaperBox,
}

#[allow(non_upper_case_globals)]
impl Limits {
    /// The former name of [`Limits::PaperBox`].
    #[deprecated(note = "renamed Limits::PaperBox")]
    pub const Eq29: Limits = Limits::PaperBox;
}

impl Choice for Limits {
    const OPTION: &'static str = "limits";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("exact", Limits::Exact), ("eq29", Limits::PaperBox)];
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
    /// Restarts when the approach fails (0..=[`MAX_RESTARTS`]): from the
    /// straight arm, then from seeded poses within eq. 28; none when node 0
    /// is beyond the arm's reach.
    pub restarts: usize,
}

impl Default for ApproachOptions {
    /// `K_p = 5 1/s`, `dt = 0.01 s`, at most 20 000 steps, damped least
    /// squares with `lambda = 0.01`, up to 4 restarts.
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

/// Settings of [`crate::tracking::track`]; `TrackOptions::default()` is the
/// paper scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOptions {
    /// Solver coordinates (default [`SolverCoordinates::Joint`]).
    pub coordinates: SolverCoordinates,
    /// Task rows (default [`TaskRows::Pointing`]).
    pub task: TaskRows,
    /// Rate solver of the node-to-node tracking (default damped least
    /// squares, `lambda = 1e-4`).
    pub solver: RateSolver,
    /// Joint limits (default [`Limits::Exact`]).
    pub limits: Limits,
    /// Gains of the node-to-node tracking (1/s, default 100 on both).
    pub gains: Gains,
    /// Euler step (s, > 0, default 1e-3).
    pub dt: f64,
    /// Time per node (s, >= dt, default 0.1 as in the paper): at most
    /// `node_time / dt` steps per node.
    pub node_time: f64,
    /// Stop a node's steps once the model errors are within half the
    /// tolerances (default false: the paper's fixed time per node).
    pub stop_at_tolerance: bool,
    /// A node is reached when the full-chain position error is at most this
    /// (m, > 0, default 1e-6, ten times tighter than the paper's 0.01 mm).
    pub tol_pos: f64,
    /// ... and the full-chain direction error at most this (rad, > 0,
    /// default 1e-4 deg, ten times tighter than the paper's 0.001 deg).
    pub tol_dir: f64,
    /// Start pose as real active angles (N pairs within eq. 28); `None` is
    /// the straight arm (default).
    pub start: Option<Vec<[f64; 2]>>,
    /// The approach to the first node.
    pub approach: ApproachOptions,
    /// Take a coordinate at its limit that the rates drive further out out of
    /// the solve, and re-solve the task with the others (default true);
    /// false: clamping alone, which stalls near the limits.
    pub release_saturated: bool,
    /// Wall-clock budget of a whole [`crate::tracking::Tracker::track`] run,
    /// approach included (s, finite and > 0; default `None`: no limit).
    pub time_limit: Option<f64>,
}

impl Default for TrackOptions {
    fn default() -> Self {
        TrackOptions {
            coordinates: SolverCoordinates::Joint,
            task: TaskRows::Pointing,
            solver: RateSolver::DampedLeastSquares {
                damping: RateSolver::DAMPING,
            },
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

/// The gains, step and solver of one phase (approach or tracking).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Phase {
    pub(crate) gains: Gains,
    pub(crate) dt: f64,
    pub(crate) solver: RateSolver,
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

    /// The node-to-node phase.
    pub(crate) fn tracking_phase(&self) -> Phase {
        Phase {
            gains: self.gains,
            dt: self.dt,
            solver: self.solver,
        }
    }

    /// The approach phase.
    pub(crate) fn approach_phase(&self) -> Phase {
        Phase {
            gains: self.approach.gains,
            dt: self.approach.dt,
            solver: self.approach.solver,
        }
    }

    /// Checks every option against `arm`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`], [`Error::ShapeMismatch`],
    /// [`Error::NonFinite`] or [`Error::JointLimit`] naming the field, the
    /// value and the rule ("dt must be finite and > 0 s, got 0").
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
        self.validate_approach()?;
        if let Some(start) = &self.start {
            arm.check_theta(start)
                .and_then(|_| arm.check_limits(start))
                .map_err(|e| e.renamed("theta", "start"))?;
        }
        if let Some(t) = self.time_limit {
            positive("time_limit", t, "s")?;
        }
        Ok(())
    }

    fn validate_approach(&self) -> Result<()> {
        let a = &self.approach;
        positive("approach.dt", a.dt, "s")?;
        check_gains("approach.gains", &a.gains, "approach.dt", a.dt)?;
        if a.max_iterations == 0 || a.max_iterations > MAX_ITERATIONS {
            return Err(Error::invalid(
                "approach.max_iterations",
                a.max_iterations,
                format!("in 1..={MAX_ITERATIONS}"),
            ));
        }
        check_solver("approach.solver", &a.solver)?;
        if a.restarts > MAX_RESTARTS {
            return Err(Error::invalid(
                "approach.restarts",
                a.restarts,
                format!("<= {MAX_RESTARTS}"),
            ));
        }
        Ok(())
    }
}

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(Error::invalid(field, v, format!("finite and > 0 {unit}")));
    }
    Ok(())
}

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
    let non_negative = |name: &str, v: f64| {
        if !v.is_finite() || v < 0.0 {
            return Err(Error::invalid(
                format!("{field}.{name}"),
                v,
                "finite and >= 0",
            ));
        }
        Ok(())
    };
    match *s {
        RateSolver::PseudoInverse => Ok(()),
        RateSolver::DampedLeastSquares { damping } => non_negative("damping", damping),
        RateSolver::AdaptiveDamping {
            max_damping,
            threshold,
        } => {
            non_negative("max_damping", max_damping)?;
            positive(&format!("{field}.threshold"), threshold, "")
        }
    }
}
