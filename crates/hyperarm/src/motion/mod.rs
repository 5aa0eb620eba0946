//! Motion a controller can run (beyond the paper): one continuous, timed
//! trajectory from the start pose through every node of a task path, C2 in
//! the active angles, within speed and acceleration limits of the joints,
//! the drive cables and their motors, and on the task path between the
//! nodes as well as at them, sampled at a control rate or at any time.
//!
//! The paper stops at joint angles per node, 0.1 s apart (section V.B).
//! Here:
//!
//! - [`path`]: the task path between the nodes (arc, line, polyline or
//!   spline through waypoints; directions fixed, tangent or interpolated);
//! - [`spline`]: the C2 cubic spline through the node angles in `s`;
//!   `refine`: knots inserted where it leaves the path's tolerance;
//! - [`limits`]: the limits and how they read along `theta(s)`;
//! - [`topp`]: the time-optimal parameterisation (TOPP-RA) on a grid in `s`;
//!   `optimal`: the phase's grid, rows and repair; `blend`: the C2 time
//!   law through its profile;
//!   `fixed`: a fixed time per node, with or without stops;
//! - [`timelaw`]: the C2 time law `s(t)`;
//! - `plan`: the planner ([`Planner`]); `verify`: the check of every sample;
//! - [`trajectory`], [`sample`], [`axes`]: the result and its samples;
//! - [`report`]: what a plan measured.
//!
//! The call of a control loop is two steps: plan once
//! ([`Planner::new`], then [`Planner::plan_nodes`] with the node angles of a
//! tracking run, or [`plan_motion`] for both), then at every tick
//! [`Motion::sample`] at the time `t` into a buffer made once by
//! [`Motion::new_sample`] (no allocation; `t` in `[0, duration]`).
//!
//! `docs/motion.md` has the method, its guarantees and the measured
//! figures.
//!
//! ```
//! use hyperarm::motion::{plan_motion, MotionOptions, TaskPath};
//! use hyperarm::{Arm, Redundancy, TrackOptions};
//! let arm = Arm::paper();
//! let path = TaskPath::paper();
//! let (_, motion) = plan_motion(&arm, &path, &TrackOptions::default(), &Redundancy::default(), &MotionOptions::default()).unwrap();
//! let r = motion.report();
//! assert!(r.within_tolerance && r.deviation.position <= 1e-5);
//! let mut x = motion.new_sample();
//! motion.sample(5.0, &mut x).unwrap();
//! ```

pub mod axes;
mod blend;
pub mod columns;
mod fixed;
pub mod limits;
mod optimal;
pub mod options;
pub mod path;
mod plan;
mod refine;
pub mod report;
pub mod sample;
pub mod spline;
pub mod timelaw;
pub mod topp;
pub mod trajectory;
mod verify;

pub use axes::AxisTrajectory;
pub use blend::{BLEND_FRACTION, REST_STRETCH};
pub use columns::{Column, MotionSamples, SampleColumns, COLUMNS};
pub use fixed::{DEFAULT_APPROACH_SPEED, QUINTIC_PEAK, QUINTIC_PEAK_ACCEL};
pub use limits::{Bound, LimitKind, MotionLimits};
pub use optimal::{LIMIT_MARGIN, MAX_REPAIRS, MAX_SLOWDOWNS, REPAIR_MARGIN, SLOWDOWN_MARGIN};
pub use options::{
    MotionOptions, Timing, TimingKind, MAX_MOTION_SAMPLES, MAX_RATE, MAX_REFINEMENTS,
    MAX_SUBDIVISIONS,
};
pub use path::{great_circle, Interpolation, TaskPath, MAX_NODE_TURN};
pub use plan::Planner;
pub use refine::{MAX_CORRECTION_STEPS, MIN_KNOT_INTERVAL};
pub use report::{At, Deviation, LimitExcess, LimitReport, MotionReport, Phase};
pub use sample::{MotionSample, SAMPLE_CHUNK};
pub use spline::CubicSpline;
pub use timelaw::TimeLaw;
pub use topp::{ToppProblem, ToppProfile};
pub use trajectory::{Motion, PhasePlan};

use crate::arm::Arm;
use crate::error::Result;
use crate::redundancy::Redundancy;
use crate::tracking::{TrackOptions, TrackResult};

/// Tracks `path`'s nodes with `track` and `redundancy`, then plans the
/// motion with `options` ([`Planner::track_and_plan`]).
///
/// # Errors
/// The errors of [`Planner::new`] and [`Planner::track_and_plan`].
pub fn plan_motion(
    arm: &Arm,
    path: &TaskPath,
    track: &TrackOptions,
    redundancy: &Redundancy,
    options: &MotionOptions,
) -> Result<(TrackResult, Motion)> {
    Planner::new(arm, track.clone(), redundancy.clone(), options.clone())?.track_and_plan(path)
}
