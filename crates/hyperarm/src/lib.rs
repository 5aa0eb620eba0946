//! # hyperarm
//!
//! Kinematics and trajectory planning of hybrid active and passive
//! cable-driven segmented hyper-redundant manipulators by *kinematic
//! equivalence* (Hu, Yang, Xu, Mu, Peng, Liang): every segment of n universal
//! joints, of which only the first is driven, is replaced by a roll `beta` and
//! n equal bends `alpha`, so an arm of N segments is planned with 2N variables
//! in closed form and mapped back exactly to the real joints.
//!
//! - [`model`]: the arm (segments, subsegments, link lengths, limits, base).
//! - [`chain`]: the real arm as a full chain of revolute axes (eqs. 1-3).
//! - [`equivalent`]: the equivalent arm, eq. 5 in closed form, eq. 6, eqs. 7-12.
//! - [`mapping`]: equivalent coordinates to real active angles (eqs. 20-24)
//!   with the roll correction that makes the chain exact.
//! - [`paths`]: the spatial arc of eqs. 25-27, lines and waypoints.
//! - [`tracking`]: resolved-rate tracking (eqs. 13-19) checked on the full chain.
//! - [`timing`]: time scaling of the per-node joint trajectory for a fixed-rate controller.
//! - [`cables`]: cable space (not in the paper): drive-cable lengths, their
//!   Jacobian, motor commands, and joint angles from measured cable lengths.
//!
//! ```
//! use hyperarm::Arm;
//! let arm = Arm::paper();                     // 5 x 6, L = 0.1 m, +-15 deg
//! let q = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];
//! let eq = arm.fk(&q).unwrap();               // 2N = 10 closed-form products
//! let theta = arm.joint_angles(&q).unwrap();  // the real active angles
//! let real = arm.fk_joints(&theta).unwrap();  // the 60-axis chain
//! assert!((eq.translation - real.translation).norm() < 1e-12);
//! ```

pub mod cables;
pub mod chain;
pub mod equivalent;
pub mod error;
pub mod frame;
pub mod mapping;
pub mod model;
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
pub use model::{Arm, JointLimits, Segment, MAX_AXES, MAX_SEGMENTS, MAX_SUBSEGMENTS};
pub use paths::{paper_arc, Arc, DirectionRule, Node};
pub use tracking::{
    track, ApproachOptions, Failure, Gains, Limits, NodeResult, RateSolver, SolverCoordinates,
    Task, TrackOptions, TrackResult, Tracker,
};
