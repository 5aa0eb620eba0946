//! A planned motion: two phases, each a path `theta(s)` of the active angles
//! (a C2 cubic spline, [`super::spline`]) timed by a C2 time law `s(t)`
//! ([`super::timelaw`]); the approach from the start pose to node 0, then
//! the task path through every node to the last.

use super::path::TaskPath;
use super::report::{MotionReport, Phase};
use super::spline::CubicSpline;
use super::timelaw::TimeLaw;
use super::topp::{ToppProblem, ToppProfile};
use crate::arm::Arm;
use crate::cables::CableModel;
use crate::error::{short, Error, Result};
use crate::redundancy::obstacles::{Avoidance, Obstacle};

/// One phase: its path in the active angles and its time law.
#[derive(Debug, Clone, PartialEq)]
pub struct PhasePlan {
    /// `theta(s)`, 2N values (flat `theta_1_1, theta_1_2, ...`), through the
    /// knots.
    pub spline: CubicSpline,
    /// `s(t)`, `t` from the start of the phase.
    pub law: TimeLaw,
    /// When the phase starts in the motion (s).
    pub start: f64,
    /// For the path phase, whether each knot is a node (else a knot
    /// inserted by refinement); for the approach, whether it is the start
    /// pose, a via pose or node 0 (all true).
    pub is_node: Vec<bool>,
    /// The time-optimal problem solved for this phase and its profile
    /// (`None` with fixed timing or an empty phase).
    pub topp: Option<(ToppProblem, ToppProfile)>,
}

impl PhasePlan {
    /// The phase's duration (s).
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }
}

/// Obstacles a motion's samples are checked against.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ObstacleCheck {
    pub(crate) obstacles: Vec<Obstacle>,
    pub(crate) avoidance: Avoidance,
}

/// The end poses the plan's check evaluated on the full chain at every
/// sample of its rate, in order ([`super::sample::MotionSample::pose`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CheckedPoses {
    pub(crate) rate: f64,
    pub(crate) poses: Vec<[f64; 8]>,
}

/// A motion from the start pose through every node of a task path: sample
/// it at any time ([`Motion::sample`]) or at a control rate
/// ([`Motion::samples`]). Immutable.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub(crate) cables: CableModel,
    pub(crate) path: TaskPath,
    pub(crate) approach: PhasePlan,
    pub(crate) path_phase: PhasePlan,
    pub(crate) obstacles: Option<ObstacleCheck>,
    pub(crate) report: MotionReport,
    /// The poses of the check, when it covered every sample of its rate.
    pub(crate) checked: Option<CheckedPoses>,
}

impl Motion {
    /// The arm.
    pub fn arm(&self) -> &Arm {
        self.cables.arm()
    }

    /// The cable model the cable and motor commands come from.
    pub fn cables(&self) -> &CableModel {
        &self.cables
    }

    /// The task path.
    pub fn path(&self) -> &TaskPath {
        &self.path
    }

    /// The approach phase.
    pub fn approach(&self) -> &PhasePlan {
        &self.approach
    }

    /// The path phase.
    pub fn path_phase(&self) -> &PhasePlan {
        &self.path_phase
    }

    /// What the plan measured.
    pub fn report(&self) -> &MotionReport {
        &self.report
    }

    /// The duration of the motion (s).
    pub fn duration(&self) -> f64 {
        self.path_phase.start + self.path_phase.duration()
    }

    /// The phase at time `t` (s): the path phase from its start on.
    pub(crate) fn phase_at(&self, t: f64) -> (Phase, &PhasePlan) {
        if t < self.path_phase.start {
            (Phase::Approach, &self.approach)
        } else {
            (Phase::Path, &self.path_phase)
        }
    }

    /// Checks a sample time: finite and within `[0, duration]`.
    pub(crate) fn check_time(&self, t: f64) -> Result<()> {
        let d = self.duration();
        if !(t >= 0.0 && t <= d) {
            return Err(Error::invalid(
                "t",
                short(t),
                format!("in [0, {d}] s (the motion's duration)"),
            ));
        }
        Ok(())
    }
}
