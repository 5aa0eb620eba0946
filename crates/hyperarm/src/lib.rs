#![doc = include_str!("../README.md")]
//!
//! ## Modules
//!
//! - [`model`]: the arm (segments, subsegments, link lengths, limits, base).
//! - [`chain`]: the real arm as a full chain of revolute axes (eqs. 1-3).
//! - [`equivalent`]: the equivalent arm, eq. 5 in closed form, eq. 6, eqs. 7-12.
//! - [`math`]: SIMD lanes (one `f64`, or four or eight lanes, bit for bit the
//!   scalar numbers), the trigonometric kernels and the small dense solvers.
//! - [`mapping`]: equivalent coordinates to real active angles (eqs. 20-24)
//!   with the roll correction that makes the chain exact.
//! - [`paths`]: the spatial arc of eqs. 25-27, lines and waypoints.
//! - [`tracking`]: resolved-rate tracking (eqs. 13-19) checked on the full chain.
//! - [`objectives`], [`obstacles`]: beyond the paper, secondary objectives in
//!   the null space of the task and obstacle avoidance ([`tracking::track_with`]).
//! - [`timing`]: time scaling of the per-node joint trajectory for a fixed-rate controller.
//! - [`cables`]: cable space (not in the paper): drive-cable lengths, their
//!   Jacobian, motor commands, and joint angles from measured cable lengths.

pub mod cables;
pub mod chain;
pub mod equivalent;
pub mod error;
pub mod frame;
pub mod mapping;
pub mod math;
pub mod model;
pub mod objectives;
pub mod obstacles;
pub mod paths;
pub mod timing;
pub mod tracking;

pub use cables::{
    CableFit, CableModel, CableRouting, CableSolveOptions, CableState, SegmentRouting,
};
/// The linear-algebra crate of the public API (vectors, matrices).
pub use nalgebra;

pub use chain::{AxisKind, DhRow};
pub use equivalent::{bend_sums, segment_transform, BendSums};
pub use error::{Error, Result};
pub use frame::Frame;
pub use model::{
    Arm, JointLimits, Segment, MAX_AXES, MAX_BASE_OFFSET, MAX_LINK_LENGTH, MAX_SEGMENTS,
    MAX_SUBSEGMENTS,
};
pub use objectives::{ObjectiveValues, Objectives};
pub use obstacles::{Avoidance, Clearance, Contact, LinkClearance, Obstacle};
pub use paths::{paper_arc, Arc, DirectionRule, Node};
pub use tracking::{
    track, track_with, ApproachOptions, Failure, Gains, Limits, NodeResult, RateSolver, Redundancy,
    SolverCoordinates, Task, TrackOptions, TrackResult, Tracker,
};
