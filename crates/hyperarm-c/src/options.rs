//! The tracking options in C layout, filled from the core's defaults and
//! read back into the core's options with every choice checked.

use crate::status::{CResult, Failure};
use hyperarm::tracking::{
    ApproachOptions, Gains, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
};

/// Values of `HyperarmTrackOptions.coordinates`: the variables the loop
/// integrates, and so the layout of a state `x` (2N values).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmCoordinates {
    /// The real active angles, `x = [theta_1_1, theta_1_2, ..., theta_N_2]`
    /// (rad; the default).
    Joint = 0,
    /// The equivalent coordinates, `x = [beta_1, alpha_1, ..., beta_N,
    /// alpha_N]` (rad).
    Equivalent = 1,
}

/// Values of `HyperarmTrackOptions.task`: the rows of the task (eq. 17).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmTask {
    /// 5 rows: position and pointing, the roll about the end axis free (the
    /// default).
    Pointing = 0,
    /// 6 rows: the roll rate commanded to zero.
    Full = 1,
}

/// Values of `HyperarmTrackOptions.limits`: the joint limits enforced.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmLimits {
    /// The exact limits of eq. 28 on the real active angles (the default).
    Exact = 0,
    /// The paper's box of eq. 29 on the equivalent coordinates.
    PaperBox = 1,
}

/// Values of `HyperarmSolver.kind`: how the rates are resolved (eq. 18).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmSolverKind {
    /// Damped least squares with the constant `damping` (m or rad).
    DampedLeastSquares = 0,
    /// The Moore-Penrose pseudo-inverse of eq. 18.
    PseudoInverse = 1,
    /// Damping of Maciejewski and Chiaverini: `max_damping` below the
    /// singular value `threshold`.
    AdaptiveDamping = 2,
}

/// The proportional gains of eq. 13 (1/s, > 0, `gain * dt < 2`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmGains {
    /// On the position deviation (1/s).
    pub position: f64,
    /// On the direction deviation (1/s).
    pub direction: f64,
}

/// A rate solver: `kind` (a `HyperarmSolverKind`) and its parameters; the
/// parameters another kind uses are ignored.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmSolver {
    /// A `HyperarmSolverKind` value.
    pub kind: u32,
    /// `lambda` of damped least squares (>= 0).
    pub damping: f64,
    /// Largest damping of the adaptive solver (>= 0).
    pub max_damping: f64,
    /// Singular value below which the adaptive solver damps (> 0).
    pub threshold: f64,
}

/// The approach from the start pose to the first node.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmApproachOptions {
    /// Gains (1/s).
    pub gains: HyperarmGains,
    /// Euler step (s, > 0).
    pub dt: f64,
    /// Step cap, 1..=10 000 000.
    pub max_iterations: usize,
    /// Rate solver.
    pub solver: HyperarmSolver,
    /// Restarts of `hyperarm_tracker_approach_restarts`, 0..=1000.
    pub restarts: usize,
}

/// The tracking options. Fill them with `hyperarm_track_options_default`
/// (the paper scenario), then change what you need: the tracker checks
/// them all when it is built and names the field of a bad one
/// (`gains.position must be ...`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmTrackOptions {
    /// A `HyperarmCoordinates` value (default joint).
    pub coordinates: u32,
    /// A `HyperarmTask` value (default pointing).
    pub task: u32,
    /// The rate solver of the node-to-node tracking (default damped least
    /// squares, `lambda = 1e-4`).
    pub solver: HyperarmSolver,
    /// A `HyperarmLimits` value (default exact).
    pub limits: u32,
    /// Gains of the tracking (1/s, default 100).
    pub gains: HyperarmGains,
    /// Euler step of `hyperarm_tracker_step` (s, > 0, default 1e-3).
    pub dt: f64,
    /// Time per node of a tracking run (s, >= dt, default 0.1).
    pub node_time: f64,
    /// Stop a node's steps at half the tolerances (default false).
    pub stop_at_tolerance: bool,
    /// Position tolerance (m, > 0, default 1e-6).
    pub tol_pos: f64,
    /// Direction tolerance (rad, > 0, default 1e-4 deg).
    pub tol_dir: f64,
    /// The approach.
    pub approach: HyperarmApproachOptions,
    /// Take a coordinate at its limit out of the solve (default true).
    pub release_saturated: bool,
    /// Wall-clock budget of a run (s, > 0), or 0 for none (the default).
    pub time_limit: f64,
}

fn solver_to_c(s: &RateSolver) -> HyperarmSolver {
    let mut c = HyperarmSolver {
        kind: HyperarmSolverKind::DampedLeastSquares as u32,
        damping: RateSolver::DAMPING,
        max_damping: RateSolver::MAX_DAMPING,
        threshold: RateSolver::THRESHOLD,
    };
    match *s {
        RateSolver::DampedLeastSquares { damping } => c.damping = damping,
        RateSolver::PseudoInverse => c.kind = HyperarmSolverKind::PseudoInverse as u32,
        RateSolver::AdaptiveDamping {
            max_damping,
            threshold,
        } => {
            c.kind = HyperarmSolverKind::AdaptiveDamping as u32;
            c.max_damping = max_damping;
            c.threshold = threshold;
        }
    }
    c
}

fn solver_of(field: &str, s: &HyperarmSolver) -> CResult<RateSolver> {
    match s.kind {
        0 => Ok(RateSolver::DampedLeastSquares { damping: s.damping }),
        1 => Ok(RateSolver::PseudoInverse),
        2 => Ok(RateSolver::AdaptiveDamping {
            max_damping: s.max_damping,
            threshold: s.threshold,
        }),
        k => Err(Failure::invalid(
            &format!("{field}.kind"),
            k,
            "a HyperarmSolverKind: 0 (damped least squares), 1 (pseudo-inverse) or 2 (adaptive)",
        )),
    }
}

fn gains_to_c(g: &Gains) -> HyperarmGains {
    HyperarmGains {
        position: g.position,
        direction: g.direction,
    }
}

fn gains_of(g: &HyperarmGains) -> Gains {
    Gains {
        position: g.position,
        direction: g.direction,
    }
}

/// One of a few values of a `u32` field.
fn choice<T: Copy>(field: &str, v: u32, values: &[T], names: &str) -> CResult<T> {
    values
        .get(v as usize)
        .copied()
        .ok_or_else(|| Failure::invalid(field, v, names))
}

impl From<&TrackOptions> for HyperarmTrackOptions {
    fn from(o: &TrackOptions) -> Self {
        let a = &o.approach;
        HyperarmTrackOptions {
            coordinates: match o.coordinates {
                SolverCoordinates::Joint => HyperarmCoordinates::Joint as u32,
                SolverCoordinates::Equivalent => HyperarmCoordinates::Equivalent as u32,
            },
            task: match o.task {
                TaskRows::Pointing => HyperarmTask::Pointing as u32,
                TaskRows::Full => HyperarmTask::Full as u32,
            },
            solver: solver_to_c(&o.solver),
            limits: match o.limits {
                Limits::Exact => HyperarmLimits::Exact as u32,
                Limits::PaperBox => HyperarmLimits::PaperBox as u32,
            },
            gains: gains_to_c(&o.gains),
            dt: o.dt,
            node_time: o.node_time,
            stop_at_tolerance: o.stop_at_tolerance,
            tol_pos: o.tol_pos,
            tol_dir: o.tol_dir,
            approach: HyperarmApproachOptions {
                gains: gains_to_c(&a.gains),
                dt: a.dt,
                max_iterations: a.max_iterations,
                solver: solver_to_c(&a.solver),
                restarts: a.restarts,
            },
            release_saturated: o.release_saturated,
            time_limit: o.time_limit.unwrap_or(0.0),
        }
    }
}

impl HyperarmTrackOptions {
    /// The core's options with the start pose `start` (checked by the
    /// tracker); an unknown choice is an error naming the field.
    pub(crate) fn to_core(self, start: Option<Vec<[f64; 2]>>) -> CResult<TrackOptions> {
        let a = &self.approach;
        Ok(TrackOptions {
            coordinates: choice(
                "coordinates",
                self.coordinates,
                &[SolverCoordinates::Joint, SolverCoordinates::Equivalent],
                "a HyperarmCoordinates: 0 (joint) or 1 (equivalent)",
            )?,
            task: choice(
                "task",
                self.task,
                &[TaskRows::Pointing, TaskRows::Full],
                "a HyperarmTask: 0 (pointing) or 1 (full)",
            )?,
            solver: solver_of("solver", &self.solver)?,
            limits: choice(
                "limits",
                self.limits,
                &[Limits::Exact, Limits::PaperBox],
                "a HyperarmLimits: 0 (exact) or 1 (paper box)",
            )?,
            gains: gains_of(&self.gains),
            dt: self.dt,
            node_time: self.node_time,
            stop_at_tolerance: self.stop_at_tolerance,
            tol_pos: self.tol_pos,
            tol_dir: self.tol_dir,
            start,
            approach: ApproachOptions {
                gains: gains_of(&a.gains),
                dt: a.dt,
                max_iterations: a.max_iterations,
                solver: solver_of("approach.solver", &a.solver)?,
                restarts: a.restarts,
            },
            release_saturated: self.release_saturated,
            time_limit: (self.time_limit != 0.0).then_some(self.time_limit),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_go_there_and_back() {
        let core = TrackOptions::default();
        let c = HyperarmTrackOptions::from(&core);
        assert_eq!(c.to_core(None), Ok(core));
        let other = TrackOptions {
            coordinates: SolverCoordinates::Equivalent,
            task: TaskRows::Full,
            limits: Limits::PaperBox,
            solver: RateSolver::AdaptiveDamping {
                max_damping: 0.1,
                threshold: 0.2,
            },
            time_limit: Some(3.0),
            ..TrackOptions::default()
        };
        let c = HyperarmTrackOptions::from(&other);
        assert_eq!(c.to_core(None), Ok(other));
    }

    #[test]
    fn an_unknown_choice_names_its_field() {
        let mut c = HyperarmTrackOptions::from(&TrackOptions::default());
        c.approach.solver.kind = 9;
        let e = c.to_core(None).expect_err("kind 9");
        assert!(
            e.message
                .starts_with("approach.solver.kind must be a HyperarmSolverKind"),
            "{}",
            e.message
        );
        c.approach.solver.kind = 0;
        c.limits = 2;
        let e = c.to_core(None).expect_err("limits 2");
        assert!(e.message.ends_with("got 2"), "{}", e.message);
    }
}
