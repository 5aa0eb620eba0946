#![doc = include_str!("../README.md")]
//!
//! ## Modules
//!
//! - [`arm`]: the paper's arm (sections II-III): the model, the real arm as
//!   a full chain (eqs. 1-3), the equivalent arm (eqs. 4-12) and the exact
//!   mapping between them (eqs. 20-24 with the roll correction).
//! - [`paths`]: the spatial arc of eqs. 25-27, lines and waypoints;
//!   [`timing`]: time scaling of the per-node joint trajectory.
//! - [`cables`]: cable space (not in the paper): drive-cable lengths, their
//!   Jacobian, motor commands, and joint angles from measured lengths.
//! - [`tracking`]: resolved-rate tracking (eqs. 13-19) checked on the full chain.
//! - [`reach`]: beyond the paper, inverse kinematics for any position,
//!   pointing direction or pose, the workspace map, and why a target is
//!   out of reach.
//! - [`redundancy`]: beyond the paper, secondary objectives in the null
//!   space of the task and obstacle avoidance ([`tracking::track_with`]).
//! - [`math`]: SIMD lanes (one `f64`, or four or eight lanes, bit for bit the
//!   scalar numbers), the trigonometric kernels and the small dense solvers.
//! - [`frame`]: rigid frames, the elementary rotations and the direction
//!   deviation of eqs. 15-16; [`error`]: the one error type.

pub mod arm;
pub mod cables;
pub mod error;
pub mod frame;
pub mod math;
pub mod paths;
pub mod reach;
pub mod redundancy;
pub mod timing;
pub mod tracking;

pub use cables::{
    CableFit, CableModel, CableRouting, CableSolveOptions, CableState, SegmentRouting,
};
/// The linear-algebra crate of the public API (vectors, matrices).
pub use nalgebra;

pub use arm::equivalent::{bend_sums, segment_transform, BendSums};
pub use arm::real::{AxisKind, DhRow};
pub use arm::{
    Arm, JointLimits, Segment, MAX_AXES, MAX_BASE_OFFSET, MAX_LINK_LENGTH, MAX_SEGMENTS,
    MAX_SUBSEGMENTS,
};
pub use error::{Error, Result};
pub use frame::Frame;
pub use paths::{paper_arc, Arc, DirectionRule, Node};
pub use reach::{ik_many, IkFailure, IkOptions, IkResult, IkSolver, IkTarget, Workspace};
pub use redundancy::links::LinkClearance;
pub use redundancy::objectives::{ObjectiveValues, Objectives};
pub use redundancy::obstacles::{Avoidance, Clearance, Contact, Obstacle};
pub use redundancy::Redundancy;
#[allow(deprecated)]
pub use tracking::Task;
pub use tracking::{
    track, track_with, ApproachOptions, Failure, Gains, Limits, NodeResult, RateSolver,
    SolverCoordinates, TaskRows, TrackOptions, TrackResult, Tracker,
};
