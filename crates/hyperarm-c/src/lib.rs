//! The C ABI of hyperarm: the arm (from parameters or a hyperarm URDF), the
//! forward kinematics of both models, the mapping between them, the
//! resolved-rate tracker (`step` allocation-free, `approach`; obstacles
//! optional), the paper's path and planned motions (limits per joint or
//! cable, obstacles) sampled at any time (allocation-free), for control
//! loops written in C or C++. The header
//! `include/hyperarm.h` is generated from this crate by cbindgen;
//! `docs/c-api.md` tells how to build, link and call it.
//!
//! Every entry point returns a [`HyperarmStatus`] (or is a free function
//! that cannot fail), checks its pointers and buffer lengths, and runs its
//! body under [`std::panic::catch_unwind`]: nothing unwinds into C.
// The whole crate is the boundary to C: raw pointers are read here, each
// behind a NULL, alignment and length check (ffi.rs).
#![allow(unsafe_code)]

pub mod arm;
mod ffi;
pub mod limits;
pub mod motion;
pub mod obstacles;
pub mod options;
pub mod paths;
pub mod status;
pub mod tracker;
pub mod urdf;

#[cfg(test)]
mod alloc_tests;

pub use arm::{HyperarmArm, HyperarmErrors, HyperarmSegment};
pub use limits::{HyperarmLimit, HyperarmMotionLimits};
pub use motion::{
    HyperarmInterpolation, HyperarmMotion, HyperarmMotionOptions, HyperarmMotionPoint,
    HyperarmMotionReport, HyperarmTiming,
};
pub use obstacles::{HyperarmAvoidance, HyperarmObstacle, HyperarmObstacleKind};
pub use options::{
    HyperarmApproachOptions, HyperarmCoordinates, HyperarmGains, HyperarmLimits, HyperarmSolver,
    HyperarmSolverKind, HyperarmTask, HyperarmTrackOptions,
};
pub use paths::HyperarmNode;
pub use status::HyperarmStatus;
pub use tracker::{HyperarmApproach, HyperarmStopFlag, HyperarmTracker};
