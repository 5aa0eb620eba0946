//! The paper's arm (sections II-III): the model, the real arm as a full
//! chain of revolute axes, the kinematic-equivalence arm, and the exact map
//! between their coordinates.
//!
//! - [`model`]: N segments of n_i subsegments, link lengths, joint limits
//!   (eq. 28) and the base; immutable once built.
//! - [`real`]: the real arm's DH table, its full chain (eqs. 1-3) and the
//!   joint-Jacobian walk.
//! - [`equivalent`]: the equivalent arm, eq. 5 in closed form, eq. 6 and the
//!   Jacobian of eqs. 7-12.
//! - [`mapping`]: equivalent coordinates to real active angles (eqs. 20-24)
//!   with the roll correction that makes the chain exact.

pub mod equivalent;
pub mod mapping;
pub mod model;
mod pose;
pub mod real;

pub use model::{
    Arm, JointLimits, Segment, MAX_AXES, MAX_BASE_OFFSET, MAX_LINK_LENGTH, MAX_SEGMENTS,
    MAX_SUBSEGMENTS,
};
